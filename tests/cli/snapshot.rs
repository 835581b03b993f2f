//! Byte-for-byte snapshots of what the commands write and print on the shipped profiles.
//!
//! Each case runs the binary from the repository root (so paths in the output are the relative
//! ones a user types) into a temporary directory, and records the exit code, stdout, stderr and
//! every file written: its name, size and a 64-bit FNV-1a hash of its bytes (the outputs are
//! megabytes of CSV; a hash keeps the snapshot small, and on a mismatch the test keeps the new
//! outputs in a directory it names, so the difference can be read). The output directory is
//! shown as `$OUT`. Wall-clock figures (the optimiser's "… ms") are masked.
//!
//! The snapshots in `tests/snapshots/` were taken before the engineering moved from the binary
//! into the libraries (issue 9); they hold the promise that the move changed no output. A change
//! that means to alter an output rewrites them with `HVVT_UPDATE_SNAPSHOTS=1 cargo test --test
//! cli snapshot` and says so in its commit.

use crate::root;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

/// FNV-1a, 64 bit: a stable hash (std's `DefaultHasher` may change between Rust releases).
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

fn files_under(dir: &Path, base: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd {
        let p = e.unwrap().path();
        if p.is_dir() {
            files_under(&p, base, out);
        } else {
            out.push(p.strip_prefix(base).unwrap().to_path_buf());
        }
    }
}

/// Masks what changes from run to run: the output directory, elapsed times and the progress
/// lines that only a slow machine prints.
fn normalise(text: &str, out: &Path) -> String {
    let text = text.replace(out.to_str().unwrap(), "$OUT");
    text.lines()
        .filter_map(|l| {
            // "solver: 31051 iterations, 50634 evaluations, 398 ms" → "… ms" masked.
            match l.rfind(", ") {
                Some(k) if l.ends_with(" ms") && l.contains("solver:") => {
                    Some(format!("{}, <elapsed> ms", &l[..k]))
                }
                _ if l.contains("\"elapsed_s\":") => Some("  \"elapsed_s\": <elapsed>,".into()),
                // Progress lines appear only when a solve takes over a second.
                _ if l.starts_with("optimise: ") && l.contains(" iteration ") => None,
                _ => Some(l.to_string()),
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Runs one case and renders its snapshot text.
fn render(args: &[&str], out: &Path) -> String {
    let args: Vec<String> = args
        .iter()
        .map(|a| a.replace("$OUT", out.to_str().unwrap()))
        .collect();
    let o = Command::new(env!("CARGO_BIN_EXE_hvvt"))
        .args(&args)
        .current_dir(root())
        .output()
        .expect("hvvt runs");
    let mut s = String::new();
    let shown: Vec<String> = args
        .iter()
        .map(|a| a.replace(out.to_str().unwrap(), "$OUT"))
        .collect();
    writeln!(s, "$ hvvt {}", shown.join(" ")).unwrap();
    writeln!(s, "exit: {:?}", o.status.code()).unwrap();
    writeln!(
        s,
        "--- stdout\n{}",
        normalise(&String::from_utf8_lossy(&o.stdout), out)
    )
    .unwrap();
    writeln!(
        s,
        "--- stderr\n{}",
        normalise(&String::from_utf8_lossy(&o.stderr), out)
    )
    .unwrap();
    let mut files = Vec::new();
    files_under(out, out, &mut files);
    files.sort();
    writeln!(s, "--- files").unwrap();
    for f in files {
        let bytes = std::fs::read(out.join(&f)).unwrap();
        writeln!(s, "{} {} {:016x}", f.display(), bytes.len(), fnv1a(&bytes)).unwrap();
    }
    s
}

/// Compares (or, with `HVVT_UPDATE_SNAPSHOTS=1`, rewrites) the snapshot `name`.
fn snapshot(name: &str, args: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let got = render(args, &out);
    let path = root().join("tests/snapshots").join(format!("{name}.snap"));
    if std::env::var_os("HVVT_UPDATE_SNAPSHOTS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &got).unwrap();
        return;
    }
    let want = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e} (HVVT_UPDATE_SNAPSHOTS=1 writes it)",
            path.display()
        )
    });
    if got != want {
        let kept = dir.keep();
        let diff: Vec<String> = want
            .lines()
            .zip(got.lines())
            .filter(|(a, b)| a != b)
            .take(12)
            .map(|(a, b)| format!("- {a}\n+ {b}"))
            .collect();
        panic!(
            "snapshot {name} differs (outputs kept in {}; line counts {} → {}):\n{}",
            kept.display(),
            want.lines().count(),
            got.lines().count(),
            diff.join("\n")
        );
    }
}

#[test]
fn demo() {
    snapshot("demo", &["demo", "-o", "$OUT"]);
}

#[test]
fn synth_reference() {
    snapshot(
        "synth-opening-duration",
        &["synth", "profiles/opening-duration.toml", "-o", "$OUT"],
    );
}

#[test]
fn simulate_every_profile() {
    for (name, extra) in [
        ("opening-duration", &["--phase", "65:140:25"][..]),
        ("second-event", &["--phase", "50:130:20"][..]),
        ("lift-reduction", &[][..]),
        ("univalve", &["--control", "0:90:30"][..]),
    ] {
        let spec = format!("profiles/{name}.toml");
        let mut args = vec!["simulate", spec.as_str(), "-o", "$OUT"];
        args.extend_from_slice(extra);
        snapshot(&format!("simulate-{name}"), &args);
        args.push("--json");
        snapshot(&format!("simulate-{name}-json"), &args);
    }
}

#[test]
fn export_both_formats() {
    snapshot(
        "export-r12-points",
        &[
            "export",
            "profiles/opening-duration.toml",
            "--dxf",
            "$OUT",
            "--point-spacing",
            "0.5",
        ],
    );
    snapshot(
        "export-r2000-polylines",
        &[
            "export",
            "profiles/univalve.toml",
            "--dxf",
            "$OUT",
            "--format",
            "r2000",
            "--polylines",
        ],
    );
}

#[test]
fn check_every_profile() {
    for name in [
        "opening-duration",
        "second-event",
        "lift-reduction",
        "univalve",
    ] {
        let spec = format!("profiles/{name}.toml");
        snapshot(&format!("check-{name}"), &["check", spec.as_str()]);
    }
    snapshot(
        "check-clearance-json",
        &["check", "tests/fixtures/check-clearance.toml", "--json"],
    );
}

#[test]
fn report_reference() {
    snapshot(
        "report-opening-duration",
        &[
            "report",
            "profiles/opening-duration.toml",
            "--phase",
            "65:140:25",
            "-o",
            "$OUT/report.html",
        ],
    );
    snapshot(
        "report-univalve",
        &["report", "profiles/univalve.toml", "-o", "$OUT/report.html"],
    );
}

#[test]
fn compare_lift_reduction_with_univalve() {
    let args = [
        "compare",
        "profiles/lift-reduction.toml",
        "profiles/univalve.toml",
        "-o",
        "$OUT",
    ];
    snapshot("compare", &args);
    let mut json = args.to_vec();
    json.push("--json");
    snapshot("compare-json", &json);
}

#[test]
fn optimise_closed_form_and_json() {
    snapshot(
        "optimise-4567",
        &[
            "optimise",
            "profiles/opening-duration.toml",
            "--law",
            "4-5-6-7",
        ],
    );
    snapshot(
        "optimise-best-json",
        &[
            "optimise",
            "profiles/opening-duration.toml",
            "--law",
            "best",
            "--json",
        ],
    );
}

#[test]
fn errors_keep_their_messages() {
    snapshot(
        "error-missing-spec",
        &["synth", "profiles/no-such.toml", "-o", "$OUT"],
    );
    snapshot(
        "error-bad-step",
        &[
            "simulate",
            "profiles/opening-duration.toml",
            "--step",
            "7",
            "-o",
            "$OUT",
        ],
    );
    snapshot(
        "error-bad-tolerance",
        &[
            "export",
            "profiles/opening-duration.toml",
            "--dxf",
            "$OUT",
            "--tolerance",
            "0",
        ],
    );
    snapshot(
        "error-optimise-event",
        &[
            "optimise",
            "profiles/opening-duration.toml",
            "--event",
            "10",
        ],
    );
}

#[test]
fn tolerance_lift_reduction_at_its_smallest_lift() {
    snapshot(
        "tolerance",
        &[
            "tolerance",
            "profiles/lift-reduction.toml",
            "--phase",
            "140",
            "--samples",
            "20",
            "-o",
            "$OUT",
        ],
    );
}
