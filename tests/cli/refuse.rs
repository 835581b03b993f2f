//! Designs that cannot work are refused at `synth` in the design's words (issue 25): what meets
//! what, where, and the field to change — never a solver's failure or a wrong answer later.

use crate::{hvvt, variant};

/// Runs `synth` on `spec` into a fresh directory; the exit code and stderr, and whether
/// anything was written.
fn synth(spec: &std::path::Path, dir: &std::path::Path) -> (Option<i32>, String, bool) {
    let out = dir.join("out");
    let o = hvvt(&["synth", spec.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
        out.exists(),
    )
}

/// A guide that touches the cam's base pitch circle at P1 (its centre on the line C → P1) is a
/// dead point of the reference configuration: the synthesis motion, which starts 4 % of the
/// cam lift below the base circle, cannot be followed. Said as a dead point on the guide, not
/// as a cam lift to reduce.
#[test]
fn a_dead_point_at_the_reference_is_named_as_one() {
    let d = tempfile::tempdir().unwrap();
    let spec = variant(d.path(), "[guide]", "[guide]\ncenter = [40.0, 53.0]");
    let (code, err, wrote) = synth(&spec, d.path());
    assert_eq!(code, Some(2), "{err}");
    assert!(!wrote);
    assert!(
        err.contains("variant.toml:")
            && err.contains("guide.center: the reference configuration is a dead point")
            && err.contains("the guide and the cam's base pitch circle touch")
            && err.contains("cam.max_lift is not the cause")
            && !err.contains("reduce cam.max_lift"),
        "{err}"
    );
}
