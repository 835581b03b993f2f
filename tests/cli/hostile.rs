//! Hostile input closed as classes (issue 25, item 4): every speed bounded, fixed-size arrays
//! read exactly, every section validated by every command, an output set that would replace
//! one of the command's inputs refused, values quoted short, numeric flags refused by name.
//! Each case exits 2 with nothing written (or the input unchanged), and no panic.

use crate::{hvvt, profile};
use std::path::{Path, PathBuf};

/// `profiles/lift-reduction.toml` (it has `[loads]`) with `from` replaced by `to`, or with
/// `to` appended when `from` is empty.
fn loads_variant(dir: &Path, from: &str, to: &str) -> PathBuf {
    let src = std::fs::read_to_string(profile("lift-reduction.toml")).unwrap();
    let text = if from.is_empty() {
        format!("{src}\n{to}\n")
    } else {
        assert!(src.contains(from), "lift-reduction.toml has no {from:?}");
        src.replacen(from, to, 1)
    };
    let p = dir.join("m.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// Runs `args`, expects exit 2 with every needle on stderr and no panic; returns stderr.
fn refused(args: &[&str], needles: &[&str]) -> String {
    let o = hvvt(args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: expected {n:?} in: {err}");
    }
    err
}

fn empty_or_absent(dir: &Path) -> bool {
    !dir.exists() || std::fs::read_dir(dir).unwrap().next().is_none()
}

#[test]
fn single_speeds_and_speed_ranges_are_bounded() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    let spec = profile("lift-reduction.toml");
    let s = spec.to_str().unwrap();
    let o = out.to_str().unwrap();
    for rpm in ["1e160", "1e8", "30001", "inf"] {
        refused(&["loads", s, "--rpm", rpm, "-o", o], &["--rpm", rpm]);
    }
    assert!(empty_or_absent(&out));
    let m = loads_variant(d.path(), "speed = [500.0, 2500.0]", "speed = [500.0, 1e9]");
    refused(
        &["synth", m.to_str().unwrap(), "-o", o],
        &["m.toml:", "loads.speed", "at most 30000"],
    );
    assert!(empty_or_absent(&out));
}

#[test]
fn fixed_size_arrays_with_more_elements_are_refused_not_truncated() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    let o = out.to_str().unwrap();
    for (from, to) in [
        ("speed = [500.0, 2500.0]", "speed = [500.0, 1000.0, 2500.0]"),
        ("centroid = [22.0, 36.0]", "centroid = [22.0, 36.0, 1e300]"),
    ] {
        let m = loads_variant(d.path(), from, to);
        refused(
            &["loads", m.to_str().unwrap(), "-o", o],
            &["m.toml:", "exactly 2 numbers", "got 3"],
        );
    }
    let m = loads_variant(
        d.path(),
        "speed = [500.0, 2500.0]",
        "speed = [500.0, 2500.0]\ngravity = [0.0, -9.81, 1e300]",
    );
    refused(
        &["check", m.to_str().unwrap()],
        &["m.toml:", "exactly 2 numbers", "got 3"],
    );
    let m = loads_variant(
        d.path(),
        "spring = { preload = 250.0, rate = 30.0 }",
        "spring = { table = [[0.0, 250.0, 1.0], [10.0, 550.0, 1.0]] }",
    );
    refused(
        &["loads", m.to_str().unwrap(), "-o", o],
        &["m.toml:", "point 0", "exactly 2 numbers"],
    );
    assert!(empty_or_absent(&out));
}

#[test]
fn every_command_validates_the_optimise_section() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    let o = out.to_str().unwrap();
    let m = loads_variant(d.path(), "", "[optimise]\nlaw = \"bogus\"");
    let s = m.to_str().unwrap();
    for args in [
        vec!["synth", s, "-o", o],
        vec!["check", s],
        vec!["simulate", s, "--phase", "100", "-o", o],
        vec!["optimise", s, "--pair", "--evaluations", "1"],
    ] {
        refused(&args, &["m.toml:", "optimise.law", "unknown law \"bogus\""]);
    }
    let m = loads_variant(d.path(), "", "[optimise]\ncontinuity = \"C7\"");
    refused(
        &["check", m.to_str().unwrap()],
        &["optimise.continuity", "\"C7\""],
    );
    assert!(empty_or_absent(&out));
}

#[test]
fn an_output_set_that_would_replace_an_input_is_refused_and_the_input_kept() {
    let d = tempfile::tempdir().unwrap();
    let x = d.path().join("X");
    std::fs::create_dir(&x).unwrap();
    let spec_text = std::fs::read(profile("lift-reduction.toml")).unwrap();
    // The spec saved under the name of a file the command writes into X.
    for (name, args) in [
        (
            "loads.json",
            vec!["loads", "--rpm", "1000", "--phase", "100"],
        ),
        ("lift_tables.json", vec!["lift-table", "--phase", "100"]),
    ] {
        let input = x.join(name);
        std::fs::write(&input, &spec_text).unwrap();
        let mut a = vec![args[0], input.to_str().unwrap()];
        a.extend(&args[1..]);
        a.extend(["-o", x.to_str().unwrap()]);
        let probe = hvvt(&a);
        let err = String::from_utf8_lossy(&probe.stderr);
        assert_eq!(probe.status.code(), Some(2), "{a:?}: {err}");
        assert!(err.contains("is this run's input"), "{err}");
        assert_eq!(std::fs::read(&input).unwrap(), spec_text, "{name} replaced");
        let left: Vec<_> = std::fs::read_dir(&x).unwrap().collect();
        assert_eq!(left.len(), 1, "{name}: partial output beside the input");
        std::fs::remove_file(&input).unwrap();
    }
}

#[test]
fn a_negative_count_is_refused_by_its_flag() {
    let spec = profile("lift-reduction.toml");
    refused(
        &[
            "optimise",
            spec.to_str().unwrap(),
            "--pair",
            "--evaluations",
            "-1",
        ],
        &["--evaluations", "-1"],
    );
}

#[test]
fn a_huge_value_is_quoted_short() {
    let d = tempfile::tempdir().unwrap();
    let dxf = d.path().join("cam.dxf");
    let huge = "9".repeat(10_000_000);
    std::fs::write(
        &dxf,
        format!(
            "0\nSECTION\n2\nENTITIES\n0\nLINE\n8\nCONTOUR\n10\n{huge}\n20\n0\n0\nENDSEC\n0\nEOF\n"
        ),
    )
    .unwrap();
    let spec = profile("opening-duration.toml");
    let err = refused(
        &[
            "inspect",
            spec.to_str().unwrap(),
            "--cam",
            dxf.to_str().unwrap(),
        ],
        &["cam.dxf"],
    );
    assert!(err.len() < 2000, "a {} byte message", err.len());
    // A value repeated in a spec error is cut too.
    let m = loads_variant(
        d.path(),
        "",
        &format!("[optimise]\ncurve = \"{}\"", "c".repeat(100_000)),
    );
    let err = refused(
        &["check", m.to_str().unwrap()],
        &["optimise.curve", "bytes in all"],
    );
    assert!(err.len() < 2000, "a {} byte message", err.len());
}
