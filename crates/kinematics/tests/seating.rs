//! The valve seats acceleration-continuously where the eccentric cuts an event at partial cam
//! lift (issue 17), on the layout of `profiles/second-event.toml` built here in code.

#![allow(clippy::unwrap_used)] // integration tests may unwrap, as tests/cli
use hvvt_geometry::{Point, Vec2};
use hvvt_kinematics::{phase_windows, Mechanism, Run, RunOptions, WindowOptions};
use hvvt_synthesis::law::Law;
use hvvt_synthesis::lift::{LiftCurve, Segment};
use hvvt_synthesis::{Design, DesignInput, Disk, LayoutInput, Rocker, Sense, Transfer};

fn seg_rise(d: f64, to: Option<f64>) -> Segment {
    Segment::Rise {
        law: Law::Poly4567,
        duration_deg: d,
        to_mm: to,
    }
}
fn seg_fall(d: f64) -> Segment {
    Segment::Fall {
        law: Law::Poly4567,
        duration_deg: d,
        to_mm: None,
    }
}

/// `profiles/second-event.toml` with the given transfer law.
fn second_event(transfer: Transfer) -> Mechanism {
    let disk = |c: [f64; 2], sense, max_lift| Disk {
        center: Point::new(c[0], c[1]),
        sense,
        base_radius: 16.0,
        max_lift,
        roller_radius: 8.0,
    };
    let layout = LayoutInput {
        cam: disk([-2.0, 53.0], Sense::Ccw, 8.0),
        eccentric: disk([45.182219831, 26.788342918], Sense::Cw, f64::NAN),
        eccentric_max_lift: None,
        p1: Point::new(22.0, 53.0),
        p2: Point::new(22.0, 33.0),
        guide_point: None,
        guide_center: None,
        guide_radius: None,
        rocker: Rocker {
            pivot: Point::new(0.0, 12.0),
            roller_center: Point::new(22.0, 8.0),
            roller_radius: 8.0,
            pad_center: Point::new(40.0, 0.0),
            pad_radius: 10.0,
        },
        valve_direction: Vec2::new(0.0, -1.0),
        valve_max_lift: 9.0,
        transfer,
        static_eccentric: None,
    };
    let cam = LiftCurve::from_segments(
        "cam",
        9.0,
        &[
            seg_rise(65.0, None),
            seg_fall(65.0),
            Segment::Dwell { duration_deg: 40.0 },
            seg_rise(25.0, Some(1.5)),
            seg_fall(25.0),
            Segment::Dwell {
                duration_deg: 140.0,
            },
        ],
    )
    .unwrap();
    let ecc = LiftCurve::from_segments(
        "eccentric",
        9.0,
        &[
            seg_rise(45.0, None),
            Segment::Plateau {
                duration_deg: 220.0,
            },
            seg_fall(40.0),
            Segment::Dwell { duration_deg: 55.0 },
        ],
    )
    .unwrap();
    let design = Design::synthesize(&DesignInput {
        layout,
        cam_lift: cam,
        eccentric_lift: ecc,
        step: 0.1f64.to_radians(),
        working_intervals: 1000,
    })
    .unwrap();
    Mechanism::from_design(&design)
}

/// Seating of the second event at `phase_deg`: (acceleration at the last lifted sample, largest
/// |jerk| within ±1° of seating, |du/dθ| of the contact there (per rad), the seating cam angle,
/// the event's seat step: the lifted branch's acceleration extrapolated to the seat).
fn seating(mech: &Mechanism, phase_deg: f64) -> (f64, f64, f64, f64, f64) {
    let opts = RunOptions::default();
    let run = Run::simulate(mech, phase_deg.to_radians(), &opts).unwrap();
    let n = run.lift.len();
    // The second event's seating: the last lifted sample between cam 165° and 260° (the
    // second event runs over 170°..220°, the main event ends at 130°).
    let i = (1650..2600).rev().find(|&i| run.lift[i] > 0.0).unwrap();
    assert_eq!(run.lift[i + 1], 0.0);
    let jerk = (i - 10..=i + 10)
        .map(|k| run.jerk[k % n].abs())
        .fold(0.0, f64::max);
    // du/dθ of the contact at the last lifted sample, from the solves either side.
    let h = opts.step;
    let u_at = |theta: f64| {
        let mut hint = mech.reference_hint();
        // Continuation from 1° earlier, where the contact is well inside the lift area.
        for k in (1..=10).rev() {
            mech.solve(theta - k as f64 * h, phase_deg.to_radians(), &mut hint)
                .unwrap();
        }
        mech.solve(theta, phase_deg.to_radians(), &mut hint)
            .unwrap()
            .contact
            .u
            .unwrap()
    };
    let t = run.cam_angle[i];
    let u_dot = ((u_at(t) - u_at(t - h)) / h).abs();
    let event = run
        .events
        .iter()
        .find(|e| (e.lifted_deg.1 - t.to_degrees()).abs() < 1e-9)
        .unwrap();
    let step = event.seat_acc_close.unwrap();
    (run.acceleration[i], jerk, u_dot, t.to_degrees(), step)
}

/// Phases where the eccentric's closing flank cuts the second event (the profile: 1.49 mm at
/// 70° down to 0.03 mm at 90°).
const CUTTING: [f64; 4] = [70.0, 75.0, 80.0, 85.0];

#[test]
fn ramp_seats_with_continuous_acceleration_and_its_own_jerk() {
    let t = Transfer::SeatingRamp { u_r: 0.1 };
    let j_law = t.max_third_derivative().unwrap();
    let mech = second_event(t);
    for phase in CUTTING {
        let (a, j, u_dot, at, seat) = seating(&mech, phase);
        // The bound: near seating T′ = T″ = 0, so v‴ → V_max·T‴(0)·u̇³, the law's largest T‴.
        let bound = 9.0 * j_law * u_dot.powi(3);
        println!("ramp phase {phase}: seat {at:.1}°, a {a:.3}, |j| {j:.1}, u̇ {u_dot:.4}, bound {bound:.1}");
        // Acceleration continuous: at the last lifted sample (within one step of seating) it is
        // at most the bound's jerk over two steps.
        assert!(
            a.abs() <= bound * 2.0 * 0.1f64.to_radians(),
            "phase {phase}: a {a}, bound {bound}"
        );
        assert!(j <= 1.25 * bound, "phase {phase}: |j| {j} against {bound}");
        // No step at the seat: the branch's acceleration extrapolated there is within one step
        // of the bound's jerk (the derivatives are one-sided next to the seat, so a step would
        // show here, not as a jerk spike).
        assert!(
            seat.abs() <= bound * 0.1f64.to_radians(),
            "phase {phase}: seat step {seat}, bound {bound}"
        );
    }
}

#[test]
fn cubic_ramp_seats_with_an_acceleration_step() {
    // The contrast that makes the test above able to fail: T″(0) = 2m/u_r ≠ 0 leaves an
    // acceleration step V_max·T″(0)·u̇² at seating.
    let mech = second_event(Transfer::Ramp { u_r: 0.1 });
    for phase in CUTTING {
        let (a, j, u_dot, at, seat) = seating(&mech, phase);
        let step = 9.0 * 2.0 / ((1.0 - 0.1 / 3.0) * 0.1) * u_dot * u_dot;
        println!("cubic phase {phase}: seat {at:.1}°, a {a:.3}, |j| {j:.1}, u̇ {u_dot:.4}, step {step:.1}");
        assert!(a > 0.5 * step, "phase {phase}: a {a}, step {step}");
        // The event reports the step (the closed form uses u̇ one sample before the seat), and
        // the jerk near the seat is the branch's own: a central stencil across the step gave
        // about step / h there (7.5e5 at phase 70°).
        assert!(
            (seat / step - 1.0).abs() < 0.05,
            "phase {phase}: seat step {seat}, {step}"
        );
        assert!(
            j < 0.1 * step / 0.1f64.to_radians(),
            "phase {phase}: |j| {j}"
        );
    }
}

#[test]
fn windows_of_the_second_event_design() {
    let mech = second_event(Transfer::SeatingRamp { u_r: 0.1 });
    let w = phase_windows(
        &mech,
        &WindowOptions {
            range_deg: (50.0, 130.0),
            coarse_step_deg: 5.0,
            tolerance_deg: 0.05,
            reference_deg: 100.0,
            main_tolerance_mm: 1e-3,
            lift_tolerance_mm: 1e-3,
            unwanted_limit_mm: 0.01,
            run: RunOptions::default(),
        },
    )
    .unwrap();
    println!("{:#?}", (w.main, &w.others, &w.unwanted_deg));
    // The main event: 9 mm, unchanged over the whole range.
    assert!((w.main.reference.max_lift - 9.0).abs() < 1e-6);
    assert_eq!((w.main.from_deg, w.main.to_deg), (50.0, 130.0));
    assert!(w.main.max_deviation_mm <= 1e-3);
    // One other event, 1.5 mm, cut from full to zero as the phase grows.
    assert_eq!(w.others.len(), 1);
    let s = w.others[0];
    assert!((s.full_lift_mm - 1.5).abs() < 1e-3, "{s:?}");
    assert!(
        s.full_deg < s.zero_deg && s.full_deg > 50.0 && s.zero_deg < 100.0,
        "{s:?}"
    );
    assert!(w.unwanted_deg.is_empty());
}
