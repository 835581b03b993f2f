//! The paper's design strategies as profiles (issue 5): what each promises, over its own phase
//! range, against the input curves it was synthesised from.

use crate::{hvvt, profile};
use hvvt::spec::Loaded;
use hvvt_kinematics::{Mechanism, Run, RunOptions};
use hvvt_synthesis::Design;

fn load(name: &str) -> (Design, Mechanism, Vec<f64>) {
    let loaded = Loaded::read(&profile(name)).unwrap();
    let design = loaded.synthesize().unwrap();
    let mech = Mechanism::from_design(&design);
    let sim = &loaded.spec.simulation;
    let [from, to] = sim.phase.unwrap();
    let n = ((to - from) / sim.phase_step).round() as usize;
    let phases = (0..=n).map(|k| from + k as f64 * sim.phase_step).collect();
    (design, mech, phases)
}

fn runs(design: &Design, mech: &Mechanism, phases: &[f64]) -> Vec<Run> {
    let opts = RunOptions {
        event: design.event_window(),
        ..RunOptions::default()
    };
    phases
        .iter()
        .map(|p| Run::simulate(mech, p.to_radians(), &opts).unwrap())
        .collect()
}

/// Largest lift over cam angles `[a, b]` degrees.
fn max_lift_in(r: &Run, a: f64, b: f64) -> f64 {
    r.cam_angle
        .iter()
        .zip(&r.lift)
        .filter(|(t, _)| (a..=b).contains(&t.to_degrees()))
        .map(|(_, &v)| v)
        .fold(0.0, f64::max)
}

#[test]
fn second_event_cuts_the_second_event_and_leaves_the_main_event() {
    let (design, mech, phases) = load("second-event.toml");
    let runs = runs(&design, &mech, &phases);
    let mut worst_main = (0.0f64, 0.0, 0.0);
    let mut second = Vec::new();
    for r in &runs {
        // Main event, cam angles 0°..130°: the cam's input curve (the eccentric on its plateau).
        for (t, v) in r.cam_angle.iter().zip(&r.lift) {
            let d = (v - design.cam_lift.eval(*t).v).abs();
            if t.to_degrees() <= 130.0 && d > worst_main.0 {
                worst_main = (d, t.to_degrees(), r.phase.to_degrees());
            }
        }
        second.push(max_lift_in(r, 160.0, 230.0));
    }
    let (worst, at, phase) = worst_main;
    eprintln!("second event: main event worst deviation {worst:.3e} mm at cam {at:.1}°, phase {phase}°; second-event lift by phase {second:.4?}");
    // The promise is 1 µm; the round trip holds it to the solver tolerance.
    assert!(worst < 1e-6, "main event moved by {worst} mm");
    let full = 1.5;
    assert!(
        (second[0] - full).abs() < 1e-3,
        "at the first phase: {}",
        second[0]
    );
    assert!(
        *second.last().unwrap() <= 0.01,
        "at the last phase: {second:?}"
    );
    for w in second.windows(2) {
        assert!(w[1] <= w[0] + 1e-9, "not monotonic: {second:?}");
    }
    // The cut is gradual, not a switch: some phases give a partial second event.
    assert!(
        second
            .iter()
            .filter(|&&s| s > 0.05 && s < full - 0.05)
            .count()
            >= 3
    );
}

#[test]
fn lift_reduction_sets_lift_and_duration_together_within_the_acceleration_limits() {
    let (design, mech, phases) = load("lift-reduction.toml");
    let runs = runs(&design, &mech, &phases);
    for w in runs.windows(2) {
        let (a, b) = (&w[0].summary, &w[1].summary);
        assert!(
            b.max_lift < a.max_lift - 0.1,
            "lift not falling: {a:?} {b:?}"
        );
        assert!(
            b.duration_degca < a.duration_degca,
            "duration not falling: {a:?} {b:?}"
        );
    }
    let last = runs.last().unwrap().summary;
    assert!((1.0..=2.0).contains(&last.max_lift), "{last:?}");
    assert!(runs[0].summary.max_lift > 7.0);
    for r in &runs {
        let s = r.summary;
        // The paper's limits: +70 mm/rad² closing, -26 mm/rad² (valve spring).
        assert!(s.acc_max <= 70.0 && s.acc_min >= -26.0, "{s:?}");
        assert!(s.unwanted_lift.unwrap() < 1e-6, "{s:?}");
    }
}

#[test]
fn every_profile_synthesises_simulates_and_checks() {
    for (name, check_code) in [
        ("opening-duration.toml", 0),
        ("lift-reduction.toml", 0),
        ("second-event.toml", 1),
    ] {
        let d = tempfile::tempdir().unwrap();
        let spec = profile(name);
        let spec = spec.to_str().unwrap();
        let out = d.path().to_str().unwrap();
        for args in [
            vec!["synth", spec, "-o", out],
            vec!["simulate", spec, "-o", out],
        ] {
            let o = hvvt(&args);
            assert!(
                o.status.success(),
                "{name}: {args:?}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
        }
        let o = hvvt(&["check", spec]);
        assert_eq!(
            o.status.code(),
            Some(check_code),
            "{name}: {}",
            String::from_utf8_lossy(&o.stdout)
        );
    }
}

#[test]
fn at_equal_partial_lift_univalve_opens_longer_than_the_lift_reduction_design() {
    // The paper's Figure 13 comparison at 2 mm partial lift: 104 degCA HVVT, 160 UniValve.
    // Its files go to a temporary directory: tests never write into the checkout.
    let d = tempfile::tempdir().unwrap();
    let o = hvvt(&[
        "compare",
        profile("lift-reduction.toml").to_str().unwrap(),
        profile("univalve.toml").to_str().unwrap(),
        "-o",
        d.path().to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let at = &v["at_lift"];
    assert_eq!(at["lift_mm"].as_f64(), Some(2.0));
    let d: Vec<f64> = at["duration_degca"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let ratio = at["ratio_b_over_a"].as_f64().unwrap();
    eprintln!(
        "at 2 mm: HVVT lift reduction {:.1} degCA, UniValve {:.1} degCA, ratio {ratio:.3}",
        d[0], d[1]
    );
    assert!(d[1] > d[0], "UniValve {} vs HVVT {}", d[1], d[0]);
    assert!((ratio - d[1] / d[0]).abs() < 1e-12);
    // Within 10 % of the paper's figures.
    assert!(
        (d[0] - 104.0).abs() < 10.4 && (d[1] - 160.0).abs() < 16.0,
        "{d:?}"
    );
}
