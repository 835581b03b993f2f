//! Seeded mutation test of every command on hostile specs and flags (issue 14).
//!
//! The shipped profiles, made light (1° steps, two or three phases, no body outlines, a 10 µm
//! fit: one valid run of every command takes about a second in the debug profile, not minutes),
//! are mutated — numbers set to extremes (NaN, ±inf, 0, −1, 1e308, 1e-308, …), arrays given a
//! third element, lines deleted, duplicated, swapped, strings replaced — and every command runs
//! on each mutant as a subprocess in a temporary directory, with hostile flags besides. Each run
//! must:
//!
//! - not panic (no "panicked" on stderr) and not die by a signal; finish within the per-run
//!   timeout (a hang fails the test, it does not stall CI);
//! - exit 0, 1 or 2;
//! - on exit 2: write no file, and say where (file:line:column or a field, a flag, an angle);
//! - on exit 0 or 1: print and write no NaN or infinity.
//!
//! `HVVT_FUZZ_CASES` (default 300) and `HVVT_FUZZ_SEED` (default 14) set the budget and the seed
//! for longer local runs: `HVVT_FUZZ_CASES=5000 HVVT_FUZZ_SEED=7 cargo test --test cli fuzz`.
//! Every mutant that failed once is kept in `tests/fixtures/fuzz/` and run first.

use crate::root;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Longest one subprocess may run.
const TIMEOUT: Duration = Duration::from_secs(60);

/// xorshift64*: small, seeded, stable across platforms.
struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn pick<'a>(&mut self, v: &[&'a str]) -> &'a str {
        v[self.below(v.len())]
    }
}

const EXTREMES: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "0.0",
    "-0.0",
    "-1.0",
    "1e308",
    "-1e308",
    "1e-308",
    "1e-9",
    "1e9",
    "0.5",
    "360.0",
    "1000.0",
    "2.0",
    "-200.0",
    "[1.0, 2.0, 3.0]",
    "[]",
    "\"x\"",
];

const FLAG_VALUES: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "0",
    "-0.1",
    "-1",
    "1e308",
    "1e-308",
    "1e-9",
    "7",
    "0.5",
    "100:100.3:0.05",
    "100:90",
    "1:2:3:4",
    "-1e308:1e308:1e-300",
    "abc",
    "",
];

/// The shipped profiles, made light enough to run every command on hundreds of mutants.
fn bases() -> Vec<(String, String)> {
    [
        "opening-duration",
        "second-event",
        "lift-reduction",
        "univalve",
        // The guide on P2 (two rotating disks) and a gate roller (the 3 × 3 Newton pose).
        "hvvt-upvalve",
        "valvetronic-type",
        // `[engine]` and the polynomial law.
        "exhaust-second-event",
    ]
    .iter()
    .map(|name| {
        let src =
            std::fs::read_to_string(root().join("profiles").join(format!("{name}.toml"))).unwrap();
        let light: Vec<String> = src
            .lines()
            .filter(|l| !l.starts_with("outline"))
            .map(|l| {
                let key = l.split('=').next().unwrap_or("").trim();
                match key {
                    "step" => "step = 1.0".to_string(),
                    "phase_step" => "phase_step = 20.0".to_string(),
                    "control_step" => "control_step = 30.0".to_string(),
                    "tolerance" => "tolerance = 0.01".to_string(),
                    _ => l.to_string(),
                }
            })
            .collect();
        let mut text = light.join("\n") + "\n";
        if *name == "lift-reduction" {
            // A table transfer law (PCHIP) for the mutations to reach.
            text = text
                .replace(
                    "transfer = \"ramp\"",
                    "transfer = \"table\"\ntable = [[0.0, 0.0], [0.1, 0.0125], [0.5, 0.45], [1.0, 1.0]]",
                )
                .replace("ramp = 0.1 ", "# ramp = 0.1 ");
        }
        if *name == "opening-duration" {
            // A [dynamics] section for the mutations to reach (check runs it at one speed).
            text += "\n[dynamics]\ntrain_damping = 0.05\nspring_masses = 4\nseat_stiffness = 50000.0\nseat_damping = 0.3\nspeed = [2000.0, 2000.0]\n\n[dynamics.limits]\nseating_velocity = 1.0\nbounce_height = 0.05\n";
        }
        (name.to_string(), text)
    })
    .collect()
}

/// Replaces one number (or a whole value) on a random value line.
fn mutate_value(lines: &mut [String], rng: &mut Rng) {
    let candidates: Vec<usize> = (0..lines.len())
        .filter(|&i| {
            let l = lines[i].trim_start();
            !l.starts_with('#') && l.contains('=')
        })
        .collect();
    if candidates.is_empty() {
        return;
    }
    let i = candidates[rng.below(candidates.len())];
    let line = lines[i].clone();
    // The spans of the numbers on the line (outside comments).
    let code = line.split('#').next().unwrap_or("");
    let bytes = code.as_bytes();
    let mut spans = Vec::new();
    let mut k = code.find('=').map_or(0, |e| e + 1);
    while k < bytes.len() {
        if bytes[k].is_ascii_digit()
            || (bytes[k] == b'-' && k + 1 < bytes.len() && bytes[k + 1].is_ascii_digit())
        {
            let s = k;
            k += 1;
            while k < bytes.len()
                && (bytes[k].is_ascii_alphanumeric() || b".-+_".contains(&bytes[k]))
            {
                k += 1;
            }
            spans.push((s, k));
        } else {
            k += 1;
        }
    }
    let to = rng.pick(EXTREMES);
    lines[i] = if spans.is_empty() || rng.below(5) == 0 {
        // The whole value.
        let eq = code.find('=').unwrap_or(0);
        format!("{} {to}", &line[..=eq])
    } else {
        let (s, e) = spans[rng.below(spans.len())];
        format!("{}{to}{}", &line[..s], &line[e..])
    };
}

fn mutant(base: &str, rng: &mut Rng) -> String {
    let mut lines: Vec<String> = base.lines().map(str::to_string).collect();
    let n = 1 + rng.below(3);
    for _ in 0..n {
        let len = lines.len();
        match rng.below(10) {
            0..=5 => mutate_value(&mut lines, rng),
            6 => {
                lines.remove(rng.below(len));
            }
            7 => {
                let i = rng.below(len);
                let l = lines[i].clone();
                lines.insert(i, l);
            }
            8 => lines.swap(rng.below(len), rng.below(len)),
            _ => {
                let i = rng.below(len);
                lines[i] = lines[i]
                    .replace("\"ccw\"", "\"up\"")
                    .replace("\"ramp\"", "\"linear\"")
                    .replace("\"static\"", "\"rotating\"")
                    .replace("\"acceleration\"", "\"4-5-6-7\"");
            }
        }
    }
    lines.join("\n") + "\n"
}

/// Every file under `dir`.
fn files_under(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let p = e.path();
        if p.is_dir() {
            files_under(&p, out);
        } else {
            out.push(p);
        }
    }
}

/// Whether a text holds a NaN or an infinity as a token.
fn non_finite(text: &str) -> Option<String> {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '.' || c == '+' || c == '-'))
        .map(|t| t.trim_start_matches(['+', '-']))
        .find(|t| matches!(t.to_ascii_lowercase().as_str(), "nan" | "inf" | "infinity"))
        .map(str::to_string)
}

/// The columns of a CSV output where NaN is the documented "no value" (the zero-lift arc has
/// no lift-area parameter `u`; a member that never opens has no duration or closing
/// acceleration), blanked; other files unchanged.
fn without_documented_gaps(name: &str, text: &str) -> String {
    let gaps: &[&str] = match name {
        "working_curve.csv" => &["u"],
        "compare.csv" => &["duration_degca", "closing_acc_mm_per_rad2"],
        _ => return text.to_string(),
    };
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let blank: Vec<bool> = header.iter().map(|h| gaps.contains(h)).collect();
    lines
        .map(|l| {
            l.split(',')
                .zip(&blank)
                .map(|(v, b)| if *b && v == "NaN" { "" } else { v })
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Whether an error message says where: file:line:column, a spec field, a flag or an angle.
fn located(err: &str) -> bool {
    let b = err.as_bytes();
    let line_col = err
        .match_indices(".toml:")
        .any(|(i, m)| b.get(i + m.len()).is_some_and(u8::is_ascii_digit));
    let field = err.match_indices(".toml: ").any(|(i, m)| {
        let rest = &err[i + m.len()..];
        let word: String = rest
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || "._[]".contains(*c))
            .collect();
        word.contains('.') && rest[word.len()..].starts_with(':')
    });
    // A section the command needs and the spec lacks: the place is the file and the section.
    let section = err.contains(".toml: ") && err.contains("the spec has no [");
    line_col
        || field
        || section
        || err.contains(" --")
        || err.contains("'--")
        || err.contains("hvvt: --")
        || err.contains(" angle ")
}

/// Runs the binary with a timeout; `None` when it had to be killed.
fn run(args: &[String], cwd: &Path) -> Option<(Option<i32>, String, String)> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_hvvt"))
        .args(args)
        .current_dir(cwd)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("hvvt runs");
    let out = child.stdout.take();
    let err = child.stderr.take();
    let read = |r: Option<std::process::ChildStdout>| {
        std::thread::spawn(move || {
            let mut s = String::new();
            if let Some(mut r) = r {
                let _ = std::io::Read::read_to_string(&mut r, &mut s);
            }
            s
        })
    };
    let t_out = read(out);
    let t_err = std::thread::spawn(move || {
        let mut s = String::new();
        if let Some(mut r) = err {
            let _ = std::io::Read::read_to_string(&mut r, &mut s);
        }
        s
    });
    let start = Instant::now();
    let status = loop {
        if let Some(st) = child.try_wait().expect("wait") {
            break Some(st);
        }
        if start.elapsed() > TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let (o, e) = (t_out.join().unwrap(), t_err.join().unwrap());
    status.map(|s| (s.code(), o, e))
}

/// The command lines run on one mutant `spec` (relative to the case directory).
fn command_lines(rng: &mut Rng) -> Vec<Vec<String>> {
    let v = |a: &[&str]| a.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let mut cmds = vec![
        v(&["synth", "m.toml", "-o", "out"]),
        v(&["simulate", "m.toml", "-o", "out"]),
        v(&["export", "m.toml", "--dxf", "out", "--point-spacing", "0.5"]),
        v(&["check", "m.toml"]),
        v(&["dynamics", "m.toml", "-o", "out", "--rpm", "2000"]),
        v(&["loads", "m.toml", "-o", "out", "--rpm", "2000"]),
        v(&["report", "m.toml", "-o", "out/report.html"]),
        v(&["optimise", "m.toml", "--law", "4-5-6-7"]),
        v(&["optimise", "m.toml", "--pair", "--evaluations", "1"]),
        v(&["compare", "m.toml", "m.toml", "-o", "out"]),
        v(&[
            "lift-table",
            "m.toml",
            "--phase",
            "100",
            "--format",
            "openwam",
            "-o",
            "out",
        ]),
        v(&[
            "compare-measured",
            "m.toml",
            "--measured",
            "meas.csv",
            "--phase",
            "100",
            "-o",
            "out",
        ]),
        v(&["inspect", "m.toml", "--cam", "cam.csv", "--phase", "100"]),
    ];
    // One hostile flag value on a command that takes it.
    let f = rng.pick(FLAG_VALUES);
    cmds.push(match rng.below(6) {
        0 => v(&["simulate", "m.toml", "-o", "out", "--step", f]),
        1 => v(&["simulate", "m.toml", "-o", "out", "--phase", f]),
        2 => v(&["simulate", "m.toml", "-o", "out", "--threshold", f]),
        3 => v(&["export", "m.toml", "--dxf", "out", "--tolerance", f]),
        4 => v(&["export", "m.toml", "--dxf", "out", "--point-spacing", f]),
        _ => v(&["optimise", "m.toml", "--law", "4-5-6-7", "--event", f]),
    });
    // `windows` reads the spec too; the same hostile value as its tolerance (no new draw, so
    // the seeded mutants stay what they were).
    cmds.push(v(&["windows", "m.toml"]));
    cmds.push(v(&["windows", "m.toml", "--tolerance", f]));
    cmds
}

/// A plausible measured lift (a sine bump over 240 degCA) for `compare-measured`.
const MEASURED: &str = "crank_angle_deg,lift_mm\n0,0\n30,1.1\n60,3.9\n90,7.1\n120,8.9\n150,8.9\n180,7.1\n210,3.9\n240,1.1\n270,0\n";

/// A round disc of 20 mm as CMM points for `inspect --cam`.
fn cam_points() -> String {
    let mut s = String::from("x_mm,y_mm\n");
    for k in 0..720 {
        let a = (k as f64 / 2.0).to_radians();
        s += &format!("{},{}\n", 20.0 * a.cos(), 20.0 * a.sin());
    }
    s
}

/// Runs every command line on `spec_text` in a fresh directory; the failures found.
fn exercise(label: &str, spec_text: &str, rng: &mut Rng) -> Vec<String> {
    let mut failures = Vec::new();
    for args in command_lines(rng) {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("m.toml"), spec_text).unwrap();
        std::fs::write(dir.path().join("meas.csv"), MEASURED).unwrap();
        std::fs::write(dir.path().join("cam.csv"), cam_points()).unwrap();
        let shown = args.join(" ");
        let Some((code, stdout, stderr)) = run(&args, dir.path()) else {
            failures.push(format!(
                "{label}: `hvvt {shown}` hung (killed after {TIMEOUT:?})"
            ));
            continue;
        };
        let mut fail = |what: String| failures.push(format!("{label}: `hvvt {shown}`: {what}"));
        if stderr.contains("panicked") {
            fail(format!("panicked: {stderr}"));
            continue;
        }
        let mut files = Vec::new();
        files_under(&dir.path().join("out"), &mut files);
        match code {
            None => fail("killed by a signal".into()),
            Some(2) => {
                if !files.is_empty() {
                    fail(format!("exit 2 but wrote {files:?}"));
                }
                if !located(&stderr) {
                    fail(format!("exit 2 without a place: {stderr}"));
                }
            }
            Some(0 | 1) => {
                if let Some(t) = non_finite(&stdout) {
                    fail(format!("`{t}` on stdout"));
                }
                for f in &files {
                    let text = String::from_utf8_lossy(&std::fs::read(f).unwrap()).into_owned();
                    let name = f.file_name().unwrap().to_string_lossy().into_owned();
                    if let Some(t) = non_finite(&without_documented_gaps(&name, &text)) {
                        fail(format!("`{t}` in {}", f.display()));
                    }
                }
            }
            Some(c) => fail(format!("exit code {c}: {stderr}")),
        }
    }
    failures
}

fn env_u64(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

#[test]
fn hostile_specs_and_flags_never_panic_hang_or_write_partial_output() {
    let cases = env_u64("HVVT_FUZZ_CASES", 300) as usize;
    let seed = env_u64("HVVT_FUZZ_SEED", 14);
    let bases = bases();
    let failures = Mutex::new(Vec::new());
    // The kept regression cases first, then the seeded mutants; two workers.
    let mut kept: Vec<PathBuf> = std::fs::read_dir(root().join("tests/fixtures/fuzz"))
        .map(|rd| rd.flatten().map(|e| e.path()).collect())
        .unwrap_or_default();
    kept.sort();
    for p in &kept {
        let text = std::fs::read_to_string(p).unwrap();
        let mut rng = Rng::new(seed);
        let f = exercise(&p.display().to_string(), &text, &mut rng);
        failures.lock().unwrap().extend(f);
    }
    let next = AtomicUsize::new(0);
    let start = Instant::now();
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                if k >= cases {
                    break;
                }
                let mut rng = Rng::new(seed ^ (k as u64).wrapping_mul(0x1000_0000_01b3));
                let (name, base) = &bases[rng.below(bases.len())];
                let text = mutant(base, &mut rng);
                let f = exercise(&format!("seed {seed} case {k} ({name})"), &text, &mut rng);
                if !f.is_empty() {
                    let keep = std::env::temp_dir().join(format!("hvvt-fuzz-{seed}-{k}.toml"));
                    let _ = std::fs::write(&keep, &text);
                    let mut all = failures.lock().unwrap();
                    all.push(format!("mutant kept in {}", keep.display()));
                    all.extend(f);
                }
            });
        }
    });
    let failures = failures.into_inner().unwrap();
    eprintln!(
        "fuzz: {cases} mutants (seed {seed}) and {} kept cases in {:.1} s",
        kept.len(),
        start.elapsed().as_secs_f64()
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_located_check_knows_a_place_from_none() {
    assert!(located("hvvt: a/m.toml:12:3: cam.base_radius: bad"));
    assert!(located("hvvt: m.toml: cam.max_lift: missing"));
    assert!(located("hvvt: --step -0.1: must divide 360°"));
    assert!(!located("hvvt: arc fit: solver did not converge"));
    assert!(located(
        "hvvt: m.toml: loads: the spec has no [loads] section"
    ));
    assert_eq!(non_finite("1.5,NaN,2"), Some("NaN".into()));
    assert_eq!(non_finite("x,-inf"), Some("inf".into()));
    assert_eq!(non_finite("information, finite 1e308"), None);
}

/// Hostile files where a command reads one (issue 25): a FIFO with no writer, /dev/zero, a
/// sparse 20 GiB file, a symlink to a directory, a DXF with a NaN and one with 10⁶ entities, a
/// ragged CSV and a 10⁷-row one. Every read must end — refused within the timeout, exit 2, the
/// path or its flag named, nothing written, no panic.
#[test]
fn hostile_files_are_refused_in_time_and_in_place() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = std::fs::read_to_string(root().join("profiles/opening-duration.toml")).unwrap();
    std::fs::write(d.join("m.toml"), spec).unwrap();
    let fifo = d.join("fifo");
    let made = Command::new("mkfifo").arg(&fifo).status();
    assert!(made.is_ok_and(|s| s.success()), "mkfifo");
    let sparse = d.join("sparse.toml");
    std::fs::File::create(&sparse)
        .unwrap()
        .set_len(20 << 30)
        .unwrap();
    std::os::unix::fs::symlink(d, d.join("dirlink")).unwrap();
    let line = |a: &str| format!("0\nLINE\n8\n0\n10\n{a}\n20\n0\n11\n1\n21\n1\n");
    let dxf = |body: String| format!("0\nSECTION\n2\nENTITIES\n{body}0\nENDSEC\n0\nEOF\n");
    std::fs::write(d.join("nan.dxf"), dxf(line("nan") + &line("0"))).unwrap();
    std::fs::write(d.join("many.dxf"), dxf(line("0").repeat(1_000_000))).unwrap();
    std::fs::write(
        d.join("ragged.csv"),
        "crank_angle_deg,lift_mm\n0,0\n10,1,5\n20\n",
    )
    .unwrap();
    let mut rows = String::from("crank_angle_deg,lift_mm\n");
    rows.push_str(&"0,0\n".repeat(10_000_000));
    std::fs::write(d.join("rows.csv"), rows).unwrap();
    let path = |n: &str| d.join(n).display().to_string();
    let s = |a: &[&str]| a.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    let mut failures = Vec::new();
    let specs = [
        path("fifo"),
        "/dev/zero".into(),
        path("sparse.toml"),
        path("dirlink"),
    ];
    let mut runs: Vec<(Vec<String>, String)> = specs
        .iter()
        .map(|p| (s(&["synth", p, "-o", "out"]), p.clone()))
        .collect();
    for f in [
        "fifo",
        "nan.dxf",
        "many.dxf",
        "ragged.csv",
        "rows.csv",
        "dirlink",
    ] {
        let f = path(f);
        let m = "m.toml";
        runs.push((
            s(&[
                "compare-measured",
                m,
                "--measured",
                &f,
                "--phase",
                "100",
                "-o",
                "out",
            ]),
            "--measured".into(),
        ));
        runs.push((
            s(&["inspect", m, "--cam", &f, "--phase", "100"]),
            "--cam".into(),
        ));
    }
    runs.push((
        s(&["inspect", "m.toml", "--cam", "/dev/zero", "--phase", "100"]),
        "--cam".into(),
    ));
    for (args, place) in runs {
        let shown = args.join(" ");
        let Some((code, _, stderr)) = run(&args, d) else {
            failures.push(format!("`hvvt {shown}` hung"));
            continue;
        };
        let mut files = Vec::new();
        files_under(&d.join("out"), &mut files);
        if code != Some(2)
            || stderr.contains("panicked")
            || !stderr.contains(&place)
            || !files.is_empty()
        {
            failures.push(format!(
                "`hvvt {shown}`: exit {code:?}, wrote {files:?}: {stderr}"
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
