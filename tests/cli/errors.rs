//! Bad input: one clear message naming the field (file:line:column) or the cam angle, exit
//! code 2, no panic, no output.

use crate::{hvvt, profile, variant};

fn fails_cleanly(args: &[&str], out_dir: &std::path::Path, needles: &[&str]) {
    let o = hvvt(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "stderr: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for n in needles {
        assert!(err.contains(n), "expected {n:?} in: {err}");
    }
    assert!(
        !out_dir.exists() || std::fs::read_dir(out_dir).unwrap().next().is_none(),
        "partial output in {}",
        out_dir.display()
    );
}

#[test]
fn a_negative_radius_names_the_field_and_its_line() {
    let d = tempfile::tempdir().unwrap();
    let spec = variant(
        d.path(),
        "base_radius = 16.0             # contour",
        "base_radius = -16.0            # contour",
    );
    let out = d.path().join("out");
    fails_cleanly(
        &["synth", spec.to_str().unwrap(), "-o", out.to_str().unwrap()],
        &out,
        &["variant.toml:", "cam.base_radius", "positive"],
    );
}

#[test]
fn a_missing_field_and_a_wrong_type_give_line_and_column() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    let spec = variant(d.path(), "max_lift = 9.0 ", "max_lift = \"nine\" ");
    fails_cleanly(
        &["synth", spec.to_str().unwrap(), "-o", out.to_str().unwrap()],
        &out,
        &["variant.toml:", "invalid type"],
    );
    let spec = variant(
        d.path(),
        "roller_radius = 8.0\nbore_diameter = 17.0           # modular",
        "bore_diameter = 17.0           # modular",
    );
    fails_cleanly(
        &["synth", spec.to_str().unwrap(), "-o", out.to_str().unwrap()],
        &out,
        &["roller_radius"],
    );
}

#[test]
fn a_roller_off_its_base_circle_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    let spec = variant(
        d.path(),
        "cam_roller = [22.0, 53.0]",
        "cam_roller = [22.0, 54.0]",
    );
    fails_cleanly(
        &["synth", spec.to_str().unwrap(), "-o", out.to_str().unwrap()],
        &out,
        &["lever.cam_roller", "base circle"],
    );
}

#[test]
fn a_wrong_eccentric_lift_reports_the_margin() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    let spec = variant(
        d.path(),
        "roller_radius = 8.0\nbore_diameter = 17.0\n\n[eccentric.lift]",
        "roller_radius = 8.0\nbore_diameter = 17.0\nmax_lift = 4.0\n\n[eccentric.lift]",
    );
    fails_cleanly(
        &["synth", spec.to_str().unwrap(), "-o", out.to_str().unwrap()],
        &out,
        &["eccentric.max_lift", "margin"],
    );
}

#[test]
fn a_lever_that_jams_is_refused() {
    // A cam lift that pushes the roller off the guide: the circles no longer meet.
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    let spec = variant(d.path(), "max_lift = 8.0   ", "max_lift = 80.0  ");
    fails_cleanly(
        &["synth", spec.to_str().unwrap(), "-o", out.to_str().unwrap()],
        &out,
        &["cam.max_lift", "jams"],
    );
}

#[test]
fn segment_errors_name_the_segment() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    let spec = variant(
        d.path(),
        "{ kind = \"plateau\", duration = 140.0 }",
        "{ kind = \"plateau\", duration = 130.0 }",
    );
    fails_cleanly(
        &["synth", spec.to_str().unwrap(), "-o", out.to_str().unwrap()],
        &out,
        &["cam", "360"],
    );
    let spec = variant(
        d.path(),
        "{ kind = \"plateau\", duration = 140.0 }",
        "{ kind = \"rise\", law = \"4-5-6\", duration = 140.0 }",
    );
    fails_cleanly(
        &["synth", spec.to_str().unwrap(), "-o", out.to_str().unwrap()],
        &out,
        &["variant.toml:", "segment 2", "4-5-6-7"],
    );
}

#[test]
fn bad_options_exit_2() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    let spec = profile("opening-duration.toml");
    let s = spec.to_str().unwrap();
    fails_cleanly(
        &["simulate", s, "--phase", "abc", "-o", out.to_str().unwrap()],
        &out,
        &["--phase"],
    );
    fails_cleanly(
        &["simulate", s, "--step", "0.7", "-o", out.to_str().unwrap()],
        &out,
        &["step"],
    );
    fails_cleanly(
        &["simulate", "/nonexistent.toml", "-o", out.to_str().unwrap()],
        &out,
        &["cannot read"],
    );
    fails_cleanly(&["frobnicate"], &out, &["unrecognized"]);
}
