//! All-or-nothing output sets: when the last file of a command's set cannot be written (a
//! directory stands where it goes), the command exits 2, writes no file of the set, and a file
//! that existed before is unchanged after it. Files get the mode the umask gives.

use crate::{hvvt, profile};
use std::path::Path;

/// A light copy of a shipped profile (1° steps, two phases, a 10 µm fit, no outlines) so that
/// the debug build runs each command in about a second.
fn light(dir: &Path, name: &str) -> std::path::PathBuf {
    let src = std::fs::read_to_string(profile(name)).unwrap();
    let text: Vec<String> = src
        .lines()
        .filter(|l| !l.starts_with("outline"))
        .map(|l| match l.split('=').next().unwrap_or("").trim() {
            "step" => "step = 1.0".into(),
            "phase" => "phase = [100.0, 120.0]".into(),
            "phase_step" => "phase_step = 20.0".into(),
            "tolerance" => "tolerance = 0.01".into(),
            _ => l.to_string(),
        })
        .collect();
    let p = dir.join(name);
    std::fs::write(&p, text.join("\n") + "\n").unwrap();
    p
}

fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Runs `args` with `out` holding `kept` (an earlier output of the same name, old contents)
/// and a directory at `last`; asserts the run failed, named `last`, and changed nothing.
fn last_file_fails(args: &[&str], out: &Path, kept: &str, last: &str) {
    std::fs::create_dir_all(out).unwrap();
    std::fs::write(out.join(kept), "old contents\n").unwrap();
    std::fs::create_dir(out.join(last)).unwrap();
    let o = hvvt(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(last) && err.contains("cannot write"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(
        std::fs::read_to_string(out.join(kept)).unwrap(),
        "old contents\n",
        "{kept} was changed"
    );
    let mut want = vec![kept.to_string(), last.to_string()];
    want.sort();
    assert_eq!(listing(out), want, "partial output or staging files left");
    assert!(listing(&out.join(last)).is_empty());
}

#[test]
fn synth_writes_all_or_nothing() {
    let d = tempfile::tempdir().unwrap();
    let spec = light(d.path(), "opening-duration.toml");
    let out = d.path().join("out");
    let args = ["synth", spec.to_str().unwrap(), "-o", out.to_str().unwrap()];
    last_file_fails(&args, &out, "cam_contour.csv", "lever.svg");
}

#[test]
fn simulate_writes_all_or_nothing() {
    let d = tempfile::tempdir().unwrap();
    let spec = light(d.path(), "opening-duration.toml");
    let out = d.path().join("out");
    let args = [
        "simulate",
        spec.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ];
    last_file_fails(&args, &out, "lift_phase_100.0.csv", "lift_phase_120.0.csv");
}

#[test]
fn export_with_points_writes_all_or_nothing() {
    let d = tempfile::tempdir().unwrap();
    let spec = light(d.path(), "opening-duration.toml");
    let out = d.path().join("out");
    let args = [
        "export",
        spec.to_str().unwrap(),
        "--dxf",
        out.to_str().unwrap(),
        "--point-spacing",
        "0.5",
    ];
    last_file_fails(&args, &out, "cam_disc.dxf", "working_curve_points.csv");
}

#[test]
fn compare_writes_all_or_nothing() {
    let d = tempfile::tempdir().unwrap();
    let a = light(d.path(), "lift-reduction.toml");
    let b = light(d.path(), "univalve.toml");
    let out = d.path().join("out");
    let args = [
        "compare",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ];
    last_file_fails(&args, &out, "compare.csv", "compare.json");
}

#[test]
fn demo_writes_all_or_nothing() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    let args = ["demo", "-o", out.to_str().unwrap()];
    last_file_fails(&args, &out, "design.toml", "summary.json");
}

#[test]
fn report_png_renders_into_the_set_and_writes_all_or_nothing() {
    // Rendered in-process (resvg): no browser needed, so this never skips.
    let d = tempfile::tempdir().unwrap();
    let spec = light(d.path(), "opening-duration.toml");
    let out = d.path().join("out");
    let html = out.join("report.html");
    let png = out.join("png");
    let args = [
        "report",
        spec.to_str().unwrap(),
        "-o",
        html.to_str().unwrap(),
        "--png",
        png.to_str().unwrap(),
    ];
    last_file_fails(&args, &png, "layout.png", "zero-lift.png");
    assert!(!html.exists(), "the report was written without its PNGs");
    // With the way clear, every figure is a PNG (no SVG in the PNG directory).
    std::fs::remove_dir(png.join("zero-lift.png")).unwrap();
    let o = hvvt(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let names = listing(&png);
    assert!(names.iter().all(|n| n.ends_with(".png")), "{names:?}");
    for n in &names {
        let bytes = std::fs::read(png.join(n)).unwrap();
        assert!(bytes.starts_with(b"\x89PNG"), "{n} is not a PNG");
        // IHDR: a picture of the figure's size, not an empty one.
        let dim = |k: usize| u32::from_be_bytes(bytes[k..k + 4].try_into().unwrap());
        assert!(
            dim(16) >= 100 && dim(20) >= 100,
            "{n}: {} x {} px",
            dim(16),
            dim(20)
        );
    }
}

#[cfg(unix)]
#[test]
fn outputs_get_the_mode_the_umask_gives() {
    use std::os::unix::fs::PermissionsExt;
    let d = tempfile::tempdir().unwrap();
    let spec = light(d.path(), "opening-duration.toml");
    let out = d.path().join("out");
    let o = hvvt(&[
        "simulate",
        spec.to_str().unwrap(),
        "--phase",
        "100",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // A file created the ordinary way in the same process tree shows the umask's mode.
    let plain = d.path().join("plain");
    std::fs::write(&plain, "").unwrap();
    let want = std::fs::metadata(&plain).unwrap().permissions().mode() & 0o777;
    let got = std::fs::metadata(out.join("lift_phase_100.0.csv"))
        .unwrap()
        .permissions()
        .mode()
        & 0o777;
    assert_eq!(got, want, "{got:o} against the umask's {want:o}");
}
