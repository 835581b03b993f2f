//! The README's examples, executed: every `cargo run --release -- ARGS` line the README shows
//! (indented four spaces or inside a fenced block) runs the built `hvvt` with `ARGS` from the
//! repository root, every output path moved into a temporary directory, and must exit as
//! stated (0 unless a marker says otherwise) without a panic.
//!
//! Printed output is compared only where the README says whose it is, with a marker placed
//! directly before the fenced block (blank lines between are allowed):
//!
//! ```text
//! <!-- output of: hvvt ARGS [| stderr] [| exit N] [| spec + [table] key = value, key = value] -->
//! ```
//!
//! `ARGS` must be a command the README shows, unless `spec +` derives a variant: then the first
//! `*.toml` argument is copied with that table appended (the prose says which spec was used).
//! The block is compared line by line against stdout (`stderr`: against stderr): a line that is
//! `...` or `…` alone stands for any number of lines, a `…` inside a line for any text within
//! it, and timing figures (`398 ms`, `2.4 s`) are masked on both sides. A fenced block without
//! a language tag that is neither a marked output nor a list of commands fails the test, so no
//! printed output escapes the comparison.
//!
//! Also: the file table after "`synth` (and `demo`) write:" lists exactly the files `demo`
//! writes, and its rows not marked "`demo` only" exactly the files `synth` writes.

use super::root;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Commands the README shows that this test does not run, with the reason.
const SKIPPED: &[(&str, &str)] = &[
    (
        "cargo test --workspace",
        "the test suite itself (this test is part of it)",
    ),
    (
        "cargo bench --features bench --bench contact",
        "a benchmark: minutes of measurement, no output to compare",
    ),
    (
        "cargo run --example design_in_code",
        "an example: .ci/run runs every example",
    ),
    (
        "cargo run --example phase_sweep",
        "an example: .ci/run runs every example",
    ),
    (
        "cargo run --example check_limits",
        "an example: .ci/run runs every example",
    ),
    (
        "cargo run --example export_dxf",
        "an example: .ci/run runs every example",
    ),
    (
        "cargo run --example second_event",
        "an example: .ci/run runs every example",
    ),
    (
        "cargo run --example inspect_parts",
        "an example: .ci/run runs every example",
    ),
    (
        "cargo run --example dynamics_map",
        "an example: .ci/run runs every example",
    ),
    (
        "cargo run --example pair_search",
        "an example: .ci/run runs every example",
    ),
    (
        "cargo run --example round_trip",
        "an example: .ci/run runs every example",
    ),
    (
        "cargo run --example engine_loop",
        "an example: .ci/run runs every example",
    ),
    (
        "cargo run --example tolerance_stack",
        "an example: .ci/run runs every example",
    ),
    (
        "cargo run --release --example perf_check",
        "an example: .ci/run runs every example",
    ),
];

/// The output directory (or file) each subcommand writes when `-o` is not given.
const DEFAULT_OUTPUT: &[(&str, &str)] = &[
    ("synth", "out"),
    ("simulate", "out"),
    ("report", "out/report.html"),
    ("compare", "out"),
    ("demo", "hvvt-demo"),
];

/// The flags whose value is an output path.
const OUTPUT_FLAGS: &[&str] = &["-o", "--output", "--dxf", "--png"];

/// An expected output block.
#[derive(Debug)]
struct Expected {
    /// README line of the marker (1-based).
    line: usize,
    stderr: bool,
    lines: Vec<String>,
}

/// One run of `hvvt`: the README's command lines and markers with the same arguments (and spec
/// variant) share it.
#[derive(Debug, Default)]
struct Case {
    /// README line where the case first appears (1-based).
    line: usize,
    args: Vec<String>,
    /// `[table] key = value, …` appended to the spec, for a variant the prose describes.
    spec_append: Option<String>,
    exit: i32,
    /// Shown as a command line in the README (not only derived by a marker).
    shown: bool,
    expected: Vec<Expected>,
}

fn key(args: &[String], spec_append: Option<&str>) -> String {
    format!("{} | {}", args.join(" "), spec_append.unwrap_or(""))
}

/// The fenced blocks' ranges and the README's cases.
fn parse(readme: &str) -> BTreeMap<String, Case> {
    let lines: Vec<&str> = readme.lines().collect();
    let mut cases: BTreeMap<String, Case> = BTreeMap::new();
    let mut in_fence = false;
    let mut fence_marked = false;
    let mut fence_start = 0;
    let mut fence_has_text = false;
    let mut fence_commands_only = true;
    let mut i = 0;
    while i < lines.len() {
        let raw = lines[i];
        let t = raw.trim();
        if t.starts_with("```") {
            if in_fence {
                in_fence = false;
                assert!(
                    fence_marked || !fence_has_text || fence_commands_only,
                    "README.md:{}: a fenced block without a language tag or an \
                     `<!-- output of: … -->` marker: say whose output it is",
                    fence_start + 1
                );
            } else {
                in_fence = true;
                fence_start = i;
                // A language tag (```toml) marks a block that is not printed output.
                fence_marked = t.len() > 3;
                fence_has_text = false;
                fence_commands_only = true;
            }
            i += 1;
            continue;
        }
        if let Some(m) = t
            .strip_prefix("<!-- output of:")
            .and_then(|m| m.strip_suffix("-->"))
        {
            assert!(
                !in_fence,
                "README.md:{}: a marker inside a fenced block",
                i + 1
            );
            let mut parts = m.split(" | ").map(str::trim);
            let cmd = parts.next().unwrap_or_default();
            let cmd = cmd
                .strip_prefix("hvvt ")
                .unwrap_or_else(|| panic!("README.md:{}: marker must name `hvvt ARGS`", i + 1));
            let args = split_args(cmd, i + 1);
            let (mut stderr, mut exit, mut spec_append) = (false, None, None);
            for p in parts {
                if p == "stderr" {
                    stderr = true;
                } else if let Some(n) = p.strip_prefix("exit ") {
                    exit = Some(n.parse::<i32>().expect("exit N"));
                } else if let Some(s) = p.strip_prefix("spec + ") {
                    spec_append = Some(s.to_string());
                } else {
                    panic!("README.md:{}: unknown marker clause {p:?}", i + 1);
                }
            }
            // The block: the next non-blank line opens it.
            let mut j = i + 1;
            while j < lines.len() && lines[j].trim().is_empty() {
                j += 1;
            }
            assert!(
                j < lines.len() && lines[j].trim() == "```",
                "README.md:{}: a marker must be followed by a fenced block without language",
                i + 1
            );
            let mut k = j + 1;
            let mut block = Vec::new();
            while k < lines.len() && lines[k].trim() != "```" {
                block.push(lines[k].to_string());
                k += 1;
            }
            assert!(k < lines.len(), "README.md:{}: unclosed block", j + 1);
            let c = cases
                .entry(key(&args, spec_append.as_deref()))
                .or_insert_with(|| Case {
                    line: i + 1,
                    args: args.clone(),
                    spec_append: spec_append.clone(),
                    exit: 0,
                    ..Case::default()
                });
            if let Some(e) = exit {
                c.exit = e;
            }
            c.expected.push(Expected {
                line: i + 1,
                stderr,
                lines: block,
            });
            i = k + 1;
            continue;
        }
        let command = if in_fence {
            fence_has_text |= !t.is_empty();
            Some(t)
        } else if raw.starts_with("    ") && !t.is_empty() {
            Some(t)
        } else {
            None
        };
        if let Some(c) = command {
            if let Some(rest) = c.strip_prefix("cargo run --release -- ") {
                let args = split_args(rest, i + 1);
                let e = cases.entry(key(&args, None)).or_insert_with(|| Case {
                    line: i + 1,
                    args,
                    ..Case::default()
                });
                e.shown = true;
            } else if c.starts_with("cargo ") {
                assert!(
                    SKIPPED.iter().any(|(s, _)| *s == c),
                    "README.md:{}: `{c}` is neither `cargo run --release -- …` nor in SKIPPED",
                    i + 1
                );
            } else if in_fence {
                fence_commands_only = false;
            }
        }
        i += 1;
    }
    assert!(!in_fence, "README.md: unclosed fenced block");
    for c in cases.values() {
        assert!(
            c.shown || c.spec_append.is_some(),
            "README.md:{}: the marker names `hvvt {}`, which the README does not show",
            c.line,
            c.args.join(" ")
        );
    }
    cases
}

fn split_args(s: &str, line: usize) -> Vec<String> {
    assert!(
        !s.contains(['"', '\'', '\\', '$', '`']),
        "README.md:{line}: quoting in a command is not supported by this test: {s}"
    );
    s.split_whitespace().map(str::to_string).collect()
}

/// `args` with every output path under `tmp` (the default one added where none is given).
fn rewrite_outputs(args: &[String], tmp: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut has_output = false;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        out.push(a.clone());
        if OUTPUT_FLAGS.contains(&a.as_str()) {
            let v = it.next().expect("output flag has a value");
            assert!(
                Path::new(v).is_relative() && !v.contains(".."),
                "output path {v} must be relative"
            );
            if a == "-o" || a == "--output" {
                has_output = true;
            }
            out.push(tmp.join(v).to_string_lossy().into_owned());
        }
        assert!(
            !a.starts_with("--output=") && !a.starts_with("--dxf=") && !a.starts_with("--png="),
            "write output flags as `--flag VALUE`: {a}"
        );
    }
    if !has_output {
        let sub = args.first().map(String::as_str).unwrap_or_default();
        if let Some((_, d)) = DEFAULT_OUTPUT.iter().find(|(s, _)| *s == sub) {
            out.push("-o".into());
            out.push(tmp.join(d).to_string_lossy().into_owned());
        }
    }
    out
}

/// Timing figures (`398 ms`, ` 2.4 s`, with the padding before them) as `… ms`, `… s`.
fn mask_timing(s: &str) -> String {
    let b: Vec<char> = s.chars().collect();
    let mut out = String::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() && (i == 0 || !(b[i - 1].is_alphanumeric() || b[i - 1] == '.')) {
            let mut j = i;
            while j < b.len() && (b[j].is_ascii_digit() || b[j] == '.') {
                j += 1;
            }
            let rest: String = b[j..].iter().collect();
            let unit = ["ms", "s"].into_iter().find(|u| {
                rest.strip_prefix(' ')
                    .and_then(|r| r.strip_prefix(u))
                    .is_some_and(|r| !r.starts_with(|c: char| c.is_alphanumeric()))
            });
            if unit.is_some() {
                while out.ends_with(' ') {
                    out.pop();
                }
                out.push_str(" …");
                i = j;
                continue;
            }
            out.extend(&b[i..j]);
            i = j;
            continue;
        }
        out.push(b[i]);
        i += 1;
    }
    out
}

/// One expected line against one printed line: `…` matches any text within the line.
fn line_matches(pattern: &str, actual: &str) -> bool {
    let p = mask_timing(pattern.trim_end());
    let a = mask_timing(actual.trim_end());
    let parts: Vec<&str> = p.split('…').collect();
    if parts.len() == 1 {
        return p == a;
    }
    let (first, last) = (parts[0], parts[parts.len() - 1]);
    if !a.starts_with(first) {
        return false;
    }
    let mut pos = first.len();
    for mid in &parts[1..parts.len() - 1] {
        match a[pos..].find(mid) {
            Some(k) => pos += k + mid.len(),
            None => return false,
        }
    }
    a.len() - pos >= last.len() && a.ends_with(last)
}

fn is_elision(l: &str) -> bool {
    matches!(l.trim(), "..." | "…")
}

/// The block against the printed lines, `...` lines eliding any number of lines.
fn block_matches(pattern: &[String], actual: &[&str]) -> bool {
    match pattern.split_first() {
        None => actual.is_empty(),
        Some((p, rest)) if is_elision(p) => {
            (0..=actual.len()).any(|k| block_matches(rest, &actual[k..]))
        }
        Some((p, rest)) => actual
            .split_first()
            .is_some_and(|(a, ar)| line_matches(p, a) && block_matches(rest, ar)),
    }
}

/// The result of one case.
struct Ran {
    tmp: tempfile::TempDir,
    args: Vec<String>,
}

fn run_case(c: &Case) -> Result<Ran, String> {
    let tmp = tempfile::tempdir().unwrap();
    let mut args = c.args.clone();
    if let Some(append) = &c.spec_append {
        let (table, fields) = append
            .split_once(']')
            .map(|(t, f)| (format!("{t}]"), f))
            .expect("spec + [table] key = value, …");
        let spec = args
            .iter_mut()
            .find(|a| a.ends_with(".toml"))
            .expect("a spec argument to vary");
        let mut text = std::fs::read_to_string(root().join(&*spec)).unwrap();
        text.push('\n');
        text.push_str(table.trim());
        text.push('\n');
        for f in fields.split(", ") {
            text.push_str(f.trim());
            text.push('\n');
        }
        let p = tmp.path().join(&*spec);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(&p, text).unwrap();
        *spec = p.to_string_lossy().into_owned();
    }
    let args = rewrite_outputs(&args, tmp.path());
    let t0 = std::time::Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_hvvt"))
        .args(&args)
        .current_dir(root())
        .output()
        .expect("hvvt runs");
    let secs = t0.elapsed().as_secs_f64();
    let prefix = format!("{}{}", tmp.path().display(), std::path::MAIN_SEPARATOR);
    let strip = |b: &[u8]| String::from_utf8_lossy(b).replace(&prefix, "");
    let (stdout, stderr) = (strip(&out.stdout), strip(&out.stderr));
    let shown = format!(
        "README.md:{}: hvvt {}{}",
        c.line,
        c.args.join(" "),
        c.spec_append
            .as_ref()
            .map(|s| format!(" (spec + {s})"))
            .unwrap_or_default()
    );
    eprintln!("{shown}: {secs:.1} s");
    let mut errors = Vec::new();
    if stderr.contains("panicked at") {
        errors.push("panicked".to_string());
    }
    if out.status.code() != Some(c.exit) {
        errors.push(format!(
            "exit {:?}, the README says {}",
            out.status.code(),
            c.exit
        ));
    }
    for e in &c.expected {
        let (name, text) = if e.stderr {
            ("stderr", &stderr)
        } else {
            ("stdout", &stdout)
        };
        let printed: Vec<&str> = text.lines().collect();
        if !block_matches(&e.lines, &printed) {
            errors.push(format!(
                "{name} does not match the block at README.md:{}\n--- README\n{}\n--- printed\n{}",
                e.line,
                e.lines.join("\n"),
                text.trim_end()
            ));
        }
    }
    if errors.is_empty() {
        Ok(Ran { tmp, args })
    } else {
        Err(format!(
            "{shown}\n{}\n--- stderr\n{}",
            errors.join("\n"),
            stderr.trim_end()
        ))
    }
}

/// The patterns of the file table after "`synth` (and `demo`) write:", and whether the row
/// is marked "`demo` only".
fn file_table(readme: &str) -> Vec<(String, bool)> {
    let start = readme
        .find("`synth` (and `demo`) write:")
        .expect("README has the synth/demo file table");
    let mut rows = Vec::new();
    for l in readme[start..]
        .lines()
        .skip(1)
        .skip_while(|l| l.trim().is_empty())
        .take_while(|l| l.starts_with('|'))
        .skip(2)
    {
        let mut cells = l.trim_matches('|').split(" | ");
        let first = cells.next().unwrap_or_default();
        let demo_only = cells
            .next()
            .unwrap_or_default()
            .trim()
            .starts_with("`demo` only");
        let names: Vec<&str> = first.split('`').skip(1).step_by(2).collect();
        let (exts, stems): (Vec<&str>, Vec<&str>) = names.iter().partition(|n| n.starts_with('.'));
        for s in &stems {
            rows.push(((*s).to_string(), demo_only));
            for e in &exts {
                let base = s.rsplit_once('.').map_or(*s, |(b, _)| b);
                rows.push((format!("{base}{e}"), demo_only));
            }
        }
    }
    assert!(!rows.is_empty(), "the file table has rows");
    rows
}

/// `name` against a table pattern: `<…>` stands for any non-empty text.
fn name_matches(pattern: &str, name: &str) -> bool {
    match pattern.split_once('<') {
        None => pattern == name,
        Some((pre, rest)) => {
            let post = rest.split_once('>').map_or("", |(_, p)| p);
            name.len() > pre.len() + post.len() && name.starts_with(pre) && name.ends_with(post)
        }
    }
}

fn files_under(dir: &Path) -> Vec<String> {
    let mut v = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                v.push(p.strip_prefix(dir).unwrap().to_string_lossy().into_owned());
            }
        }
    }
    v.sort();
    v
}

/// The files of `dir` against the table's patterns (each file listed, each pattern written).
fn check_table(what: &str, dir: &Path, patterns: &[&str]) -> Vec<String> {
    let files = files_under(dir);
    let mut errors = Vec::new();
    for f in &files {
        if !patterns.iter().any(|p| name_matches(p, f)) {
            errors.push(format!(
                "`{what}` writes {f}, which the README's file table does not list"
            ));
        }
    }
    for p in patterns {
        if !files.iter().any(|f| name_matches(p, f)) {
            errors.push(format!(
                "the README's file table lists {p}, which `{what}` does not write"
            ));
        }
    }
    errors
}

/// The output directory (the value of `-o`) of a run.
fn output_dir(ran: &Ran) -> PathBuf {
    let i = ran.args.iter().position(|a| a == "-o").expect("-o");
    let p = PathBuf::from(&ran.args[i + 1]);
    assert!(p.starts_with(ran.tmp.path()));
    p
}

#[test]
fn readme_commands_run_and_print_what_the_readme_shows() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let cases = parse(&readme);
    for (s, why) in SKIPPED {
        eprintln!("not run: `{s}`: {why}");
    }
    let t0 = std::time::Instant::now();
    let results: Vec<(&Case, Result<Ran, String>)> = std::thread::scope(|s| {
        let handles: Vec<_> = cases
            .values()
            .map(|c| (c, s.spawn(move || run_case(c))))
            .collect();
        handles
            .into_iter()
            .map(|(c, h)| (c, h.join().expect("case thread")))
            .collect()
    });
    eprintln!(
        "{} README cases in {:.1} s",
        results.len(),
        t0.elapsed().as_secs_f64()
    );
    let mut errors: Vec<String> = Vec::new();
    let mut ran_of = BTreeMap::new();
    for (c, r) in results {
        match r {
            Ok(ran) => {
                ran_of.insert(c.args.first().cloned().unwrap_or_default(), ran);
            }
            Err(e) => errors.push(e),
        }
    }

    let table = file_table(&readme);
    let all: Vec<&str> = table.iter().map(|(p, _)| p.as_str()).collect();
    let synth: Vec<&str> = table
        .iter()
        .filter(|(_, demo_only)| !demo_only)
        .map(|(p, _)| p.as_str())
        .collect();
    for (what, patterns) in [("demo", &all), ("synth", &synth)] {
        match ran_of.get(what) {
            Some(ran) => errors.extend(check_table(what, &output_dir(ran), patterns)),
            None => errors.push(format!("no successful `{what}` case in the README")),
        }
    }
    assert!(errors.is_empty(), "\n{}", errors.join("\n\n"));
}

#[test]
fn readme_matcher_elides_and_masks() {
    let pat = |s: &str| s.lines().map(str::to_string).collect::<Vec<_>>();
    assert!(block_matches(&pat("a\n...\nd"), &["a", "b", "c", "d"]));
    assert!(block_matches(&pat("a\n…\nb"), &["a", "b"]));
    assert!(!block_matches(&pat("a\nd"), &["a", "b", "d"]));
    assert!(line_matches("x: 1.0 s  it 5", "x:  12.3 s  it 5"));
    assert!(line_matches(
        "solver: 3 iterations, 398 ms",
        "solver: 3 iterations, 1234 ms"
    ));
    assert!(!line_matches(
        "solver: 3 iterations",
        "solver: 4 iterations"
    ));
    assert!(line_matches(
        "flanks leave … (rise",
        "flanks leave no plateau (rise"
    ));
    assert!(line_matches("prefix …", "prefix and anything"));
    assert!(!line_matches("a … z", "a b y"));
    assert_eq!(mask_timing("9.000 mm, 0.3 s, 2s"), "9.000 mm, … s, 2s");
}

/// The README's table of design strategies quotes, for each profile, the main event (a row
/// that starts "second event": the second event) at the first and last phase or control angle
/// of its range; those figures must be what `simulate` prints, so the table cannot go stale
/// when a profile is redesigned (it had, twice). A row that quotes a duration (degCA) must
/// quote the first member's to 0.1 degCA and, when the last member opens, the last one's; a
/// row that quotes a lift in mm must quote the first member's to 0.01 mm (trailing zeros
/// dropped).
#[test]
fn strategy_table_quotes_what_simulate_measures() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let start = readme
        .find("## The paper's design strategies, and UniValve")
        .expect("README has the strategies section");
    let rows: Vec<&str> = readme[start..]
        .lines()
        .skip_while(|l| !l.starts_with("| `profiles/"))
        .take_while(|l| l.starts_with("| `profiles/"))
        .collect();
    assert!(rows.len() >= 8, "the table has a row per profile: {rows:?}");
    let mut errors = Vec::new();
    // simulate writes its lift tables; into a temporary directory, never the checkout's out/.
    let scratch = tempfile::tempdir().unwrap();
    for row in rows {
        let file = row
            .trim_start_matches("| `")
            .split('`')
            .next()
            .unwrap()
            .to_string();
        let measured = row.trim_end_matches('|').rsplit('|').next().unwrap().trim();
        let o = crate::hvvt(&[
            "simulate",
            root().join(&file).to_str().unwrap(),
            "--json",
            "-o",
            scratch.path().to_str().unwrap(),
        ]);
        assert!(
            o.status.success(),
            "{file}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let members = v["phases"]
            .as_array()
            .or_else(|| v["control_angles"].as_array())
            .unwrap_or_else(|| panic!("{file}: no phases or control angles"));
        // A row about a second event quotes that event (the largest other one), else the main.
        let second = measured.starts_with("second event");
        let main = |m: &serde_json::Value| -> Option<(f64, f64)> {
            let e = m["events"]
                .as_array()?
                .iter()
                .filter(|e| (e["main"] == true) != second)
                .max_by(|a, b| {
                    let l = |e: &serde_json::Value| e["max_lift_mm"].as_f64().unwrap_or(0.0);
                    l(a).total_cmp(&l(b))
                })?;
            Some((e["max_lift_mm"].as_f64()?, e["duration_degca"].as_f64()?))
        };
        let first = main(&members[0]).unwrap_or_else(|| panic!("{file}: first member closed"));
        let last = main(&members[members.len() - 1]);
        let mut want = Vec::new();
        if measured.contains("degCA") {
            want.push(format!("{:.1}", first.1));
            if let Some(l) = last {
                want.push(format!("{:.1}", l.1));
            }
        }
        if measured.contains(" mm") {
            // To 0.01 mm, trailing zeros dropped as the table writes them (9, 1.5, 8.55).
            let mm = format!("{:.2}", first.0);
            want.push(format!(
                "{} mm",
                mm.trim_end_matches('0').trim_end_matches('.')
            ));
        }
        for w in want {
            if !measured.contains(&w) {
                errors.push(format!(
                    "{file}: the README row says «{measured}», simulate gives {w}"
                ));
            }
        }
    }
    assert!(errors.is_empty(), "{}", errors.join("\n"));
}
