//! `hvvt compare`: two families on the Figure-13 axes, the table behind the plots, the duration
//! at equal partial lift and its ratio.

use crate::{hvvt, profile, root};

fn hvvt_side() -> std::path::PathBuf {
    // A fixture that sweeps the reference layout past its usable range (lift reduction): it
    // stays put while profiles/lift-reduction.toml is being designed.
    root().join("tests/fixtures/compare-hvvt.toml")
}

#[test]
fn compare_prints_the_table_and_writes_the_plots() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("cmp");
    let a = hvvt_side();
    let b = profile("univalve.toml");
    let o = hvvt(&[
        "compare",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    eprintln!("{text}");
    assert!(
        text.contains("phase°") && text.contains("control°"),
        "{text}"
    );
    assert!(text.contains("closing acc mm/rad²"));
    assert!(text.contains("duration at 2 mm partial lift"), "{text}");
    for f in [
        "compare_lift_duration.svg",
        "compare_closing_acceleration.svg",
        "compare.csv",
        "compare.json",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    let svg = std::fs::read_to_string(out.join("compare_lift_duration.svg")).unwrap();
    assert!(svg.contains("data-series-count=\"2\""), "two families");
    assert!(svg.contains("UniValve"));
}

#[test]
fn compare_json_has_both_families_and_the_ratio() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("cmp");
    let a = hvvt_side();
    let b = profile("univalve.toml");
    let o = hvvt(&[
        "compare",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--json",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let designs = v["designs"].as_array().unwrap();
    assert_eq!(designs.len(), 2);
    assert_eq!(designs[0]["sweep"], "phase");
    assert_eq!(designs[1]["sweep"], "control");
    for d in designs {
        let p = &d["points"].as_array().unwrap()[0];
        for k in [
            "angle_deg",
            "max_lift_mm",
            "duration_degca",
            "closing_acc_mm_per_rad2",
        ] {
            assert!(p.get(k).is_some(), "{k}");
        }
    }
    // UniValve: lift and duration fall together over the control range.
    let pts = designs[1]["points"].as_array().unwrap();
    for w in pts.windows(2) {
        let (l0, l1) = (
            w[0]["max_lift_mm"].as_f64().unwrap(),
            w[1]["max_lift_mm"].as_f64().unwrap(),
        );
        let (d0, d1) = (
            w[0]["duration_degca"].as_f64().unwrap(),
            w[1]["duration_degca"].as_f64().unwrap(),
        );
        assert!(l1 < l0 || l0 == 0.0, "lift {l0} -> {l1}");
        assert!(d1 < d0 || (l0 <= 0.3 && d1 <= d0), "duration {d0} -> {d1}");
    }
    // At equal partial lift UniValve opens longer than HVVT (the paper: 160 vs 104 degCA).
    let at = &v["at_lift"];
    assert_eq!(at["lift_mm"], 2.0);
    let da = at["duration_degca"][0].as_f64().unwrap();
    let db = at["duration_degca"][1].as_f64().unwrap();
    let r = at["ratio_b_over_a"].as_f64().unwrap();
    eprintln!("at 2 mm: HVVT {da:.1} degCA, UniValve {db:.1} degCA, ratio {r:.3}");
    assert!(db > da, "{da} vs {db}");
    assert!((r - db / da).abs() < 1e-12);
}

#[test]
fn bad_input_exits_2_naming_the_field_and_writes_nothing() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("cmp");
    let bad = d.path().join("bad.toml");
    let src = std::fs::read_to_string(profile("univalve.toml")).unwrap();
    std::fs::write(
        &bad,
        src.replacen("control = [0.0, 90.0]", "control = [90.0, 0.0]", 1),
    )
    .unwrap();
    let a = hvvt_side();
    for (args, needle) in [
        (
            vec![
                "compare",
                a.to_str().unwrap(),
                bad.to_str().unwrap(),
                "-o",
                out.to_str().unwrap(),
            ],
            "eccentric.control",
        ),
        (
            vec![
                "compare",
                a.to_str().unwrap(),
                a.to_str().unwrap(),
                "--at-lift",
                "-1",
                "-o",
                out.to_str().unwrap(),
            ],
            "--at-lift",
        ),
    ] {
        let o = hvvt(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(needle), "expected {needle} in {err}");
        assert!(err.contains("bad.toml:") || needle == "--at-lift", "{err}");
        assert!(!out.exists(), "partial output");
    }
}
