//! The study against independent truths: the nominal figures against the kinematics run,
//! closed forms (lash, assembly angle), Richardson extrapolation of large-step re-solves, the
//! RSS stack against the Monte Carlo, the allocation sampled.

use super::*;
use hvvt_geometry::{Point, Vec2};
use hvvt_kinematics::{Mechanism, Run, RunOptions};
use hvvt_synthesis::law::Law;
use hvvt_synthesis::lift::{LiftCurve, Segment};
use hvvt_synthesis::{Design, DesignInput, Disk, LayoutInput, Rocker, Sense, Transfer};
use std::sync::OnceLock;

/// The reference layout (examples/design_in_code.rs) with 93° 4-5-6-7 flanks.
fn nominal() -> &'static Nominal {
    static N: OnceLock<Nominal> = OnceLock::new();
    N.get_or_init(|| {
        let event = |name: &str| {
            LiftCurve::from_segments(
                name,
                9.0,
                &[
                    Segment::Rise {
                        law: Law::Poly4567,
                        duration_deg: 93.0,
                        to_mm: None,
                    },
                    Segment::Plateau {
                        duration_deg: 120.0,
                    },
                    Segment::Fall {
                        law: Law::Poly4567,
                        duration_deg: 93.0,
                        to_mm: None,
                    },
                    Segment::Dwell { duration_deg: 54.0 },
                ],
            )
            .expect("lift curve")
        };
        let layout = LayoutInput {
            cam: Disk {
                center: Point::new(-2.0, 53.0),
                sense: Sense::Ccw,
                base_radius: 16.0,
                max_lift: 8.0,
                roller_radius: 8.0,
            },
            eccentric: Disk {
                center: Point::new(45.182219831, 26.788342918),
                sense: Sense::Cw,
                base_radius: 16.0,
                max_lift: f64::NAN,
                roller_radius: 8.0,
            },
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
            transfer: Transfer::Ramp { u_r: 0.1 },
            static_eccentric: None,
        };
        let design = Design::synthesize(&DesignInput {
            layout,
            cam_lift: event("cam"),
            eccentric_lift: event("eccentric"),
            step: 0.5f64.to_radians(),
            working_intervals: 200,
        })
        .expect("design");
        Nominal {
            mechanism: Mechanism::from_design(&design),
            lash: 0.0,
        }
    })
}

/// A phase where both disks' flanks shape the event (lift 8.94 mm, one event).
const PHASE: f64 = 140.0;
/// A phase on the plateau: the cam opens, the eccentric closes.
const PLATEAU: f64 = 100.0;

fn opts() -> FigureOptions {
    FigureOptions::default()
}

fn at(phase_deg: f64) -> Phase {
    nominal().phase(phase_deg, &opts()).unwrap()
}

#[test]
fn nominal_figures_match_the_kinematics_run() {
    let f = figures(nominal(), &Deviation::NOMINAL, &at(PHASE), &opts()).unwrap();
    let run = Run::simulate(
        &nominal().mechanism,
        PHASE.to_radians(),
        &RunOptions {
            step: 0.05f64.to_radians(),
            ..RunOptions::default()
        },
    )
    .unwrap();
    // The run's maximum is its largest grid value: below the refined one by up to v″h²/8.
    assert!((f[0].unwrap() - run.summary.max_lift).abs() < 1e-5);
    // The run's duration is interpolated on its 0.05° grid.
    assert!((f[3].unwrap() - run.summary.duration_degca).abs() < 0.01);
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// The lash lowers every lift by itself: ∂max/∂lash = −1, and the opening moves by the lash
/// over the lift's slope there, `2·(180/π)/v′` degCA per mm.
#[test]
fn lash_sensitivity_is_the_closed_form() {
    let s = slope(nominal(), Dim::Lash, 1e-3, &at(PHASE), &opts()).unwrap();
    assert!(close(s[0].unwrap(), -1.0, 1e-6), "{:?}", s[0]);
    let f = figures(nominal(), &Deviation::NOMINAL, &at(PHASE), &opts()).unwrap();
    let run = Run::simulate(
        &nominal().mechanism,
        PHASE.to_radians(),
        &RunOptions {
            step: 0.01f64.to_radians(),
            ..RunOptions::default()
        },
    )
    .unwrap();
    for (k, idx) in [(0usize, 1usize), (1, 4)] {
        let theta = f[idx].unwrap() / 2.0;
        let i = (theta.rem_euclid(360.0) / 0.01).round() as usize % run.lift.len();
        let dv = run.velocity[i];
        let want = 2.0 * 180.0 / std::f64::consts::PI / dv;
        let got = s[idx].unwrap();
        assert!(
            (got - want).abs() < 2e-3 * want.abs(),
            "threshold {}: {got} against {want}",
            THRESHOLDS[k]
        );
    }
}

/// On the plateau the cam opens and the eccentric closes: the closing turns with the
/// eccentric (θ_e = θ + φ) by −2 degCA per degree of assembly angle, the opening not at all.
#[test]
fn assembly_angle_moves_the_closing_alone() {
    let s = slope(nominal(), Dim::Assembly, 1e-3, &at(PLATEAU), &opts()).unwrap();
    for (o, want) in [
        (1, 0.0),
        (2, -2.0),
        (3, -2.0),
        (4, 0.0),
        (5, -2.0),
        (6, -2.0),
    ] {
        assert!(
            close(s[o].unwrap(), want, 1e-5),
            "{}: {:?}",
            Output::ALL[o].key(),
            s[o]
        );
    }
}

/// The small-step slope against full re-solves at a quarter of the tolerance and half of it
/// (at this phase some figures change slope abruptly between half the default tolerance and the
/// whole of it, a kink no Taylor series spans; docs/tolerances.md): Richardson's
/// `(4·D(t) − D(2t))/3` removes the second-order term and must give the slope back, and the
/// large-step difference must differ from the slope by no more than its second-order share.
#[test]
fn slopes_agree_with_large_step_resolves_to_second_order() {
    let t = Tolerances::default();
    let s = sensitivity(nominal(), &at(PHASE), &opts()).unwrap();
    for d in Dim::ALL {
        let ti = 0.25 * t.get(d);
        let d1 = slope(nominal(), d, ti, &at(PHASE), &opts()).unwrap();
        let d2 = slope(nominal(), d, 2.0 * ti, &at(PHASE), &opts()).unwrap();
        for o in 0..OUTPUTS {
            let (Some(s0), Some(a), Some(b)) = (s[o][d.index()], d1[o], d2[o]) else {
                panic!("{} of {} undefined", Output::ALL[o].key(), d.key());
            };
            let ext = (4.0 * a - b) / 3.0;
            let scale = s0.abs().max(1e-3);
            assert!(
                (ext - s0).abs() <= 1e-3 * scale + 1e-5,
                "{} / {}: slope {s0}, re-solves {a} at {ti}, {b} at {}, extrapolated {ext}",
                Output::ALL[o].key(),
                d.key(),
                2.0 * ti
            );
            assert!(
                (a - s0).abs() <= 0.5 * (b - a).abs() + 1e-3 * scale + 1e-5,
                "{} / {}: not second order: slope {s0}, {a}, {b}",
                Output::ALL[o].key(),
                d.key()
            );
        }
    }
}

/// For small tolerances the population's σ is the RSS stack's σ (t/3 per dimension) within
/// the sampling error of σ, 3 standard errors.
#[test]
fn monte_carlo_matches_rss_for_small_tolerances() {
    let t = Tolerances::default().scaled(0.2);
    let s = sensitivity(nominal(), &at(PHASE), &opts()).unwrap();
    let st = stacks(&s, &t);
    let pop = monte_carlo(nominal(), &t, &at(PHASE), 300, 7, &opts()).unwrap();
    assert_eq!(pop.failed.0, 0);
    for ((o, sp), stack) in Output::ALL.iter().zip(pop.spread).zip(st) {
        let sp = sp.unwrap();
        let want = stack.unwrap().rss / 3.0;
        assert!(
            (sp.sigma - want).abs() <= 3.0 * sp.sigma_error + 1e-9,
            "{}: σ {} ± {} against RSS/3 {want}",
            o.key(),
            sp.sigma,
            sp.sigma_error
        );
    }
}

/// The allocated tolerances, sampled, hold the requested ±5 % of the lift (3σ) within the
/// sampling error.
#[test]
fn allocated_tolerances_hold_the_spread() {
    let t = Tolerances::default();
    let so = StudyOptions {
        figures: opts(),
        samples: 0,
        seed: 11,
    };
    let study = study_phase(nominal(), &t, PHASE, &so).unwrap();
    let a = allocate(
        nominal(),
        &study,
        &t,
        0.05,
        &StudyOptions { samples: 300, ..so },
    )
    .unwrap();
    let sp = a.check.as_ref().unwrap().spread[0].unwrap();
    assert!(
        3.0 * sp.sigma <= a.target() + 3.0 * 3.0 * sp.sigma_error,
        "3σ {} against ±{}",
        3.0 * sp.sigma,
        a.target()
    );
    // And the linear stack of the allocation is the target exactly.
    let rss = stacks(&study.sensitivity, &a.tolerances)[0].unwrap().rss;
    assert!(close(rss, a.target(), 1e-12 * a.target()));
}

/// A sample depends on its seed and index only.
#[test]
fn samples_are_reproducible_streams() {
    let t = Tolerances::default();
    assert_eq!(study::sample(&t, 3, 17), study::sample(&t, 3, 17));
    assert_ne!(study::sample(&t, 3, 17), study::sample(&t, 3, 18));
    assert_ne!(study::sample(&t, 3, 17), study::sample(&t, 4, 17));
}

/// A study over two phases calls out the one with the smaller lift and allocates there (a
/// phase where the valve stays shut is left out: tests/cli/tolerance.rs, UniValve at 90°).
#[test]
fn the_smallest_lift_of_the_phases_is_called_out() {
    let so = StudyOptions {
        figures: opts(),
        samples: 0,
        seed: 1,
    };
    let t = Tolerances::default();
    let r = study(nominal(), &t, &[PHASE, PLATEAU], 0.05, &so).unwrap();
    assert_eq!(r.smallest, 0);
    assert!(r.phases[0].nominal[0].unwrap() < r.phases[1].nominal[0].unwrap());
    assert_eq!(r.allocation.phase_deg, PHASE);
}
