//! The UniValve comparison profile: a static eccentric turned to a control angle.

use crate::{hvvt, profile, root};
use hvvt::spec::Loaded;
use hvvt_kinematics::{Mechanism, Run, RunOptions};

fn univalve() -> (hvvt_synthesis::Design, Mechanism) {
    let loaded = Loaded::read(&profile("univalve.toml")).unwrap();
    let design = loaded.synthesize().unwrap();
    let mech = Mechanism::from_design(&design);
    (design, mech)
}

#[test]
fn lift_and_duration_fall_together_with_the_control_angle() {
    let (design, mech) = univalve();
    assert!(mech.is_static());
    let opts = RunOptions {
        event: design.event_window(),
        ..RunOptions::default()
    };
    let mut last: Option<(f64, f64)> = None;
    for k in 0..=18 {
        let g = 5.0 * k as f64;
        let run = Run::simulate(&mech, g.to_radians(), &opts).unwrap();
        let s = run.summary;
        eprintln!(
            "control {g:5.1}°: max lift {:.6} mm, duration {:.3} degCA",
            s.max_lift, s.duration_degca
        );
        // Zero-lift integrity: nothing outside the cam's event, exactly 0 on the base circle.
        assert!(s.unwanted_lift.unwrap() < 1e-9, "control {g}: {s:?}");
        let i_base = run
            .cam_angle
            .iter()
            .position(|a| a.to_degrees() > 270.0)
            .unwrap();
        for v in &run.lift[i_base..] {
            assert_eq!(*v, 0.0, "control {g}: lift on the base circle");
        }
        if let Some((l0, d0)) = last {
            if l0 > 0.0 {
                assert!(s.max_lift < l0, "lift not falling at {g}°");
            } else {
                assert_eq!(s.max_lift, 0.0);
            }
            if l0 > 0.3 {
                assert!(s.duration_degca < d0, "duration not falling at {g}°");
            } else {
                assert!(s.duration_degca <= d0);
            }
        }
        last = Some((s.max_lift, s.duration_degca));
    }
    // The ends: full lift at 0°, shut at 90° (past the derived zero-lift angle).
    let full = Run::simulate(&mech, 0.0, &opts).unwrap().summary;
    assert!((full.max_lift - 9.0).abs() < 1e-6, "{full:?}");
    assert_eq!(last.unwrap().0, 0.0);
}

#[test]
fn at_the_full_lift_setting_the_valve_follows_the_cam_input() {
    let (design, mech) = univalve();
    let opts = RunOptions::default();
    let run = Run::simulate(&mech, 0.0, &opts).unwrap();
    let mut worst: f64 = 0.0;
    for (i, &a) in run.cam_angle.iter().enumerate() {
        worst = worst.max((run.lift[i] - design.cam_lift.eval(a).v).abs());
    }
    eprintln!("round trip at control angle 0: worst {worst:.3e} mm");
    assert!(worst < 1e-4, "worst {worst}");
}

#[test]
fn the_zero_lift_angle_is_derived_and_shuts_the_valve() {
    let (design, mech) = univalve();
    let d = design
        .derivations
        .iter()
        .find(|d| d.field == "eccentric.zero_lift_angle")
        .unwrap();
    assert_eq!(d.unit, "deg");
    assert!(d.value > 60.0 && d.value < 90.0, "{d:?}");
    let run = Run::simulate(&mech, (d.value + 0.5).to_radians(), &RunOptions::default()).unwrap();
    assert_eq!(run.summary.max_lift, 0.0);
}

#[test]
fn synth_simulate_and_export_work_on_the_static_eccentric() {
    let d = tempfile::tempdir().unwrap();
    let spec = profile("univalve.toml");
    let out = d.path().join("synth");
    let o = hvvt(&["synth", spec.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "cam_disc.dxf",
        "eccentric_disc.dxf",
        "lever.dxf",
        "layout.json",
        "eccentric_contour.csv",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    assert!(!out.join("eccentric_input.csv").exists());
    let layout: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("layout.json")).unwrap()).unwrap();
    assert_eq!(layout["eccentric"]["kind"], "static");
    // The eccentric disc is a plain circle: two exact arcs.
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("eccentric disc: 2 arcs"), "{err}");
    let sim = d.path().join("sim");
    let o = hvvt(&[
        "simulate",
        spec.to_str().unwrap(),
        "--control",
        "0:60:30",
        "-o",
        sim.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(table.contains("control°"), "{table}");
    assert!(sim.join("lift_control_30.0.csv").exists());
    let o = hvvt(&[
        "simulate",
        spec.to_str().unwrap(),
        "--json",
        "-o",
        sim.to_str().unwrap(),
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["control_angles"].as_array().unwrap().len(), 19);
    assert!(v["control_angles"][0]["control_deg"].is_number());
}

fn univalve_variant(dir: &std::path::Path, from: &str, to: &str) -> std::path::PathBuf {
    let src = std::fs::read_to_string(root().join("profiles/univalve.toml")).unwrap();
    assert!(src.contains(from), "univalve.toml has no {from:?}");
    let p = dir.join("uv.toml");
    std::fs::write(&p, src.replacen(from, to, 1)).unwrap();
    p
}

fn fails_with(spec: &std::path::Path, out: &std::path::Path, needles: &[&str]) {
    let o = hvvt(&["synth", spec.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    for n in needles {
        assert!(err.contains(n), "expected {n:?} in: {err}");
    }
    assert!(!out.exists(), "partial output");
}

#[test]
fn a_control_range_that_lifts_on_the_base_circle_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    // Negative control angles turn the lever past the transition: lift on the base circle.
    let spec = univalve_variant(d.path(), "control = [0.0, 90.0]", "control = [-20.0, 90.0]");
    fails_with(
        &spec,
        &out,
        &["uv.toml:", "eccentric.control", "base circle"],
    );
}

#[test]
fn static_and_rotating_fields_do_not_mix() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    let spec = univalve_variant(
        d.path(),
        "kind = \"static\"",
        "kind = \"static\"\nmax_lift = 4.0",
    );
    fails_with(&spec, &out, &["eccentric.max_lift", "static"]);
    let spec = univalve_variant(
        d.path(),
        "offset = [-1.7, 2.95]",
        "offset = [-1.7, 2.95]\nradius = 14.0",
    );
    fails_with(&spec, &out, &["lever.eccentric_roller", "eccentric circle"]);
    let spec = univalve_variant(d.path(), "offset = [-1.7, 2.95]", "");
    fails_with(&spec, &out, &["eccentric.offset", "missing"]);
    let spec = univalve_variant(
        d.path(),
        "threshold = 0.3",
        "threshold = 0.3\nphase = [0.0, 10.0]",
    );
    fails_with(&spec, &out, &["simulation.phase", "control"]);
}

#[test]
fn outlines_are_parsed_and_validated() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    let spec = univalve_variant(
        d.path(),
        "pad_radius = 10.0",
        "pad_radius = 10.0\noutline = [[-5.0, -5.0], [45.0, -5.0], [45.0, 12.0], [-5.0, 8.0]]",
    );
    let l = Loaded::read(&spec).unwrap();
    let hvvt_kinematics::Outlines { lever, rocker } = l.outlines();
    assert!(lever.is_none());
    assert_eq!(rocker.unwrap().len(), 4);
    let spec = univalve_variant(
        d.path(),
        "pad_radius = 10.0",
        "pad_radius = 10.0\noutline = [[-5.0, -5.0], [45.0, -5.0]]",
    );
    fails_with(&spec, &out, &["uv.toml:", "rocker.outline", "at least 3"]);
    let spec = univalve_variant(
        d.path(),
        "eccentric_roller = [22.0, 33.0]",
        "eccentric_roller = [22.0, 33.0]\noutline = [[0.0, 0.0], [1.0, 0.0], [1.0, nan]]",
    );
    fails_with(&spec, &out, &["lever.outline[2]", "finite"]);
}
