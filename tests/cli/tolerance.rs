//! `hvvt tolerance` (docs/tolerances.md): the files it writes, the JSON against the stacks it
//! states, and bad input refused with the field or flag named, exit 2, nothing written.

use super::{hvvt, profile};

#[test]
fn tolerance_writes_its_set_and_the_json_is_consistent() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("tol");
    let dxf = dir.path().join("dxf");
    let spec = profile("lift-reduction.toml");
    let o = hvvt(&[
        "tolerance",
        spec.to_str().unwrap(),
        "--phase",
        "140",
        "--samples",
        "20",
        "-o",
        out.to_str().unwrap(),
        "--dxf",
        dxf.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "tolerance.txt",
        "tolerance.json",
        "tolerance_sensitivity.csv",
        "tolerance_stacks.csv",
        "tolerance_spread.svg",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let p = &v["phases"][0]["figures"]["max_lift"];
    // The RSS is the root sum of squares of sensitivity × tolerance, the worst case their sum.
    let (mut rss, mut wc) = (0.0f64, 0.0f64);
    for (k, t) in v["tolerances"].as_object().unwrap() {
        let s = p["sensitivity"][k].as_f64().unwrap() * t.as_f64().unwrap();
        rss += s * s;
        wc += s.abs();
    }
    assert!((rss.sqrt() - p["rss"].as_f64().unwrap()).abs() < 1e-12);
    assert!((wc - p["worst_case"].as_f64().unwrap()).abs() < 1e-12);
    // The lash lowers the lift one for one.
    assert!((p["sensitivity"]["lash"].as_f64().unwrap() + 1.0).abs() < 1e-6);
    let a = &v["allocation"];
    let target = a["target_mm"].as_f64().unwrap();
    assert!((target - 0.05 * a["lift_mm"].as_f64().unwrap()).abs() < 1e-12);
    assert!((a["scale"].as_f64().unwrap() * p["rss"].as_f64().unwrap() - target).abs() < 1e-9);
    // The drawings carry the allocated profile tolerance of their contour.
    for (part, key) in [
        ("cam_disc.dxf", "cam_profile"),
        ("eccentric_disc.dxf", "eccentric_profile"),
        ("lever.dxf", "lever_profile"),
    ] {
        let text = std::fs::read_to_string(dxf.join(part)).unwrap();
        let t = a["tolerances"][key].as_f64().unwrap();
        let note = format!("PROFILE TOLERANCE +/-{t:.4} MM NORMAL TO THE CONTOUR");
        assert!(text.contains(&note), "{part} lacks {note}");
    }
    let svg = std::fs::read_to_string(out.join("tolerance_spread.svg")).unwrap();
    assert!(svg.starts_with("<svg") || svg.contains("<svg"));
}

#[test]
fn tolerance_refuses_bad_input_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("tol");
    let spec = profile("lift-reduction.toml");
    let s = spec.to_str().unwrap();
    for (args, want) in [
        (vec!["--samples", "1"], "--samples 1"),
        (vec!["--spread", "0"], "--spread 0"),
        (vec!["--spread", "nan"], "--spread NaN"),
        (
            vec!["--samples", "20000", "--phase", "75:140:1"],
            "assembly runs",
        ),
    ] {
        let mut a = vec!["tolerance", s, "-o", out.to_str().unwrap()];
        a.extend(args);
        let o = hvvt(&a);
        assert_eq!(o.status.code(), Some(2), "{a:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(want), "{a:?}: {err}");
        assert!(!out.exists(), "{a:?} wrote output");
    }
    for (field, value, want) in [
        ("cam_profile", "-0.01", "tolerances.cam_profile"),
        ("assembly_angle", "9", "tolerances.assembly_angle"),
        ("spread", "100", "tolerances.spread"),
        ("samples", "1", "tolerances.samples"),
        ("colour", "1", "colour"),
    ] {
        let text = std::fs::read_to_string(&spec).unwrap()
            + &format!("\n[tolerances]\n{field} = {value}\n");
        let bad = dir.path().join(format!("bad-{field}.toml"));
        std::fs::write(&bad, text).unwrap();
        let o = hvvt(&[
            "tolerance",
            bad.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "{field}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(want), "{field}: {err}");
        // Located as file:line:column.
        assert!(
            err.contains(&format!("bad-{field}.toml:")),
            "{field}: {err}"
        );
        assert!(!out.exists());
    }
}

/// UniValve over a control range that ends at zero lift: the shut phase is studied (lift 0, no
/// timing) and the smallest lift that opens the valve is called out.
#[test]
fn tolerance_of_a_range_that_ends_shut() {
    let dir = tempfile::tempdir().unwrap();
    let spec = profile("univalve.toml");
    let o = hvvt(&[
        "tolerance",
        spec.to_str().unwrap(),
        "--control",
        "60:90:30",
        "--samples",
        "0",
        "-o",
        dir.path().join("t").to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["smallest_lift_phase_deg"], 60.0);
    let shut = &v["phases"][1]["figures"];
    assert!(shut["max_lift"]["nominal"].as_f64().unwrap().abs() < 1e-9);
    assert!(shut["open_0.3"]["nominal"].is_null());
}
