//! The core pipeline against independent truths: the input curves (round trip), the
//! zero-lift principle, the zero-lift corners, and the opening-duration strategy's promises.

use crate::reference;
use hvvt_kinematics::{Run, RunOptions};
use std::f64::consts::TAU;

/// Off-grid cam angles: between the synthesis knots, so that the spline is really tested.
fn off_grid(from_deg: f64, to_deg: f64) -> impl Iterator<Item = f64> {
    let n = ((to_deg - from_deg) / 0.1).round() as usize;
    (0..n).map(move |k| (from_deg + (k as f64 + 0.37) * 0.1).to_radians())
}

#[test]
fn round_trip_reproduces_the_cam_flank_with_the_eccentric_at_maximum() {
    let (design, mech) = reference();
    // At phase 100° the eccentric holds its plateau (h2 = H2, eccentric angles 67°..207°, cam
    // angles −33°..107°) over the whole cam rise 0°..67°.
    let phase = 100f64.to_radians();
    let mut hint = mech.reference_hint();
    let mut worst = 0.0f64;
    for theta in off_grid(0.0, 67.0) {
        let s = mech.solve(theta, phase, &mut hint).unwrap();
        let want = design.cam_lift.eval(theta).v;
        worst = worst.max((s.contact.lift - want).abs());
    }
    eprintln!("cam flank round trip: worst deviation {worst:.3e} mm");
    assert!(worst < 1e-4, "worst {worst:e} mm");
}

#[test]
fn round_trip_reproduces_the_eccentric_flank_with_the_cam_at_maximum() {
    let (design, mech) = reference();
    // At phase 100° the eccentric's fall (eccentric angle 207°..274°) happens at cam angles
    // 107°..174°, inside the cam's plateau (67°..207°).
    let phase = 100f64.to_radians();
    let mut hint = mech.reference_hint();
    let mut worst = 0.0f64;
    for theta in off_grid(70.0, 205.0) {
        let s = mech.solve(theta, phase, &mut hint).unwrap();
        let want = design.eccentric_lift.eval(theta + phase).v;
        worst = worst.max((s.contact.lift - want).abs());
    }
    eprintln!("eccentric flank round trip: worst deviation {worst:.3e} mm");
    assert!(worst < 1e-4, "worst {worst:e} mm");
}

#[test]
fn zero_lift_arc_gives_exactly_zero_lift_wherever_it_is_in_contact() {
    let (_, mech) = reference();
    let mut on_arc = 0;
    for phase_deg in [65.0, 100.0, 140.0, 160.0] {
        let phase = f64::to_radians(phase_deg);
        let mut hint = mech.reference_hint();
        for k in 0..3600 {
            let theta = (k as f64 + 0.5) * TAU / 3600.0;
            let s = mech.solve(theta, phase, &mut hint).unwrap();
            if s.contact.u.is_none() {
                on_arc += 1;
                assert_eq!(
                    s.contact.lift,
                    0.0,
                    "phase {phase_deg}° cam {:.2}°",
                    theta.to_degrees()
                );
                // And the rocker roller really is where the valve is closed.
                let p3 = mech.layout.rocker_roller_at(s.contact.rot);
                assert_eq!(p3, mech.layout.rocker.roller_center);
            }
        }
    }
    assert!(
        on_arc > 1000,
        "the zero-lift arc was hardly in contact ({on_arc} positions)"
    );
}

#[test]
fn derived_eccentric_lift_closes_both_zero_lift_corners() {
    let (design, _) = reference();
    let l = &design.layout;
    let at = |h1: f64, h2: f64| {
        l.pose_at(h1, h2)
            .unwrap()
            .inverse()
            .apply(l.rocker.roller_center)
    };
    let a = at(0.0, l.eccentric.max_lift);
    let b = at(l.cam.max_lift, 0.0);
    eprintln!(
        "H2 = {:.9} mm, corner gap {:.3e} mm",
        l.eccentric.max_lift,
        a.distance(b)
    );
    assert!(a.distance(b) < 1e-6);
    // Both corners sit on the transition point of the working curve.
    assert!(a.distance(design.working.transition) < 1e-6);
}

fn usable_runs() -> Vec<Run> {
    let (design, mech) = reference();
    let opts = RunOptions {
        event: design.event_window(),
        ..RunOptions::default()
    };
    (65..=140)
        .step_by(5)
        .map(|p| Run::simulate(mech, f64::from(p).to_radians(), &opts).unwrap())
        .collect()
}

#[test]
fn opening_duration_keeps_maximum_lift_and_moves_duration_monotonically() {
    let (design, _) = reference();
    let runs = usable_runs();
    let vmax = design.layout.valve_max_lift;
    for r in &runs {
        assert!(
            (r.summary.max_lift - vmax).abs() < 1e-6,
            "phase {}: max lift {}",
            r.summary.phase_deg,
            r.summary.max_lift
        );
    }
    for w in runs.windows(2) {
        // θ_e = θ + φ: a larger phase closes earlier, so the duration falls strictly.
        assert!(
            w[1].summary.duration_degca < w[0].summary.duration_degca - 1.0,
            "{:?} vs {:?}",
            w[0].summary,
            w[1].summary
        );
    }
}

#[test]
fn opening_duration_does_not_superimpose_accelerations() {
    let (design, _) = reference();
    let (cmin, cmax) = design.cam_lift.acceleration_extremes();
    let (emin, emax) = design.eccentric_lift.acceleration_extremes();
    let (want_min, want_max) = (cmin.min(emin), cmax.max(emax));
    for r in usable_runs() {
        let s = r.summary;
        assert!(
            ((s.acc_max - want_max) / want_max).abs() < 0.01,
            "phase {}: a_max {} vs {}",
            s.phase_deg,
            s.acc_max,
            want_max
        );
        assert!(
            ((s.acc_min - want_min) / want_min).abs() < 0.01,
            "phase {}: a_min {} vs {}",
            s.phase_deg,
            s.acc_min,
            want_min
        );
        assert!(
            s.unwanted_lift.unwrap() < 1e-6,
            "phase {}: unwanted {:?}",
            s.phase_deg,
            s.unwanted_lift
        );
    }
}

#[test]
fn a_phase_with_overlapping_flanks_reports_unwanted_lift() {
    let (design, mech) = reference();
    let opts = RunOptions {
        event: design.event_window(),
        ..RunOptions::default()
    };
    // At 160° the eccentric rises (cam angles 200°..267°) while the cam falls (207°..274°).
    let r = Run::simulate(mech, 160f64.to_radians(), &opts).unwrap();
    let u = r.summary.unwanted_lift.unwrap();
    eprintln!(
        "phase 160°: unwanted lift {u:.3} mm at cam {:?}°",
        r.summary.unwanted_at_deg
    );
    assert!(u > 0.1, "unwanted lift {u}");
    let at = r.summary.unwanted_at_deg.unwrap();
    assert!(
        (200.0..274.0).contains(&at),
        "unwanted lift at {at}°, not in the overlap"
    );
}

#[test]
fn derivatives_match_the_input_law_on_the_cam_flank() {
    // Velocity and acceleration by the run's stencils against the analytic law (the
    // acceleration spline), over the cam rise 1°..66°.
    let (design, mech) = reference();
    let r = Run::simulate(mech, 100f64.to_radians(), &RunOptions::default()).unwrap();
    for i in 10..660 {
        let j = design.cam_lift.eval(r.cam_angle[i]);
        assert!(
            (r.velocity[i] - j.d1).abs() < 1e-4,
            "velocity at {}: {} vs {}",
            i,
            r.velocity[i],
            j.d1
        );
        assert!(
            (r.acceleration[i] - j.d2).abs() < 2e-3,
            "acceleration at {}: {} vs {}",
            i,
            r.acceleration[i],
            j.d2
        );
        assert!(
            (r.jerk[i] - j.d3).abs() < 0.5,
            "jerk at {}: {} vs {}",
            i,
            r.jerk[i],
            j.d3
        );
    }
}
