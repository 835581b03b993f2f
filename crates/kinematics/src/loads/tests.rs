//! Independent checks of the kinetostatics: power balance, zero mean drive torque, virtual
//! work at rest, Hertz against the textbook, limit speed against bisection, and closed forms.

use super::*;
use crate::{Mechanism, State};
use hvvt_geometry::{Point, Vec2};
use hvvt_synthesis::accel::AccelerationLaw;
use hvvt_synthesis::law::{EndJerk, Law};
use hvvt_synthesis::lift::{LiftCurve, Segment};
use hvvt_synthesis::{Design, DesignInput, Disk, LayoutInput, Rocker, Sense, Transfer};
use std::f64::consts::TAU;
use std::sync::OnceLock;

/// Valve acceleration shape and knots of the reference flanks (profiles/opening-duration.toml).
const SHAPE: [f64; 11] = [
    0.998686912518617,
    1.0,
    1.0559028681565599,
    0.0,
    -0.9105624298312631,
    -0.9995400728113574,
    -1.0083228893928384,
    -1.0,
    -1.0019910281033384,
    -0.96811287001652,
    -0.8424114092977852,
];
const KNOTS: [f64; 11] = [
    0.09601228549216193,
    0.19202457098432385,
    0.2880368564764858,
    0.3840491419686477,
    0.46104299922256675,
    0.5380368564764858,
    0.6150307137304047,
    0.6920245709843238,
    0.7690184282382428,
    0.8460122854921619,
    0.923006142746081,
];

/// The lift curve of both disks of the reference: acceleration-law rise, 140° plateau,
/// mirrored fall, base dwell.
fn reference_curve(name: &str) -> LiftCurve {
    let rise = AccelerationLaw::from_valve_shape(Some(&KNOTS), &SHAPE, EndJerk::Zero, false)
        .expect("rise law");
    let fall_shape: Vec<f64> = SHAPE.iter().rev().copied().collect();
    let fall_knots: Vec<f64> = KNOTS.iter().rev().map(|k| 1.0 - k).collect();
    let fall =
        AccelerationLaw::from_valve_shape(Some(&fall_knots), &fall_shape, EndJerk::Zero, true)
            .expect("fall law");
    LiftCurve::from_segments(
        name,
        9.0,
        &[
            Segment::Rise {
                law: Law::acceleration(rise),
                duration_deg: 67.034013,
                to_mm: None,
            },
            Segment::Plateau {
                duration_deg: 140.0,
            },
            Segment::Fall {
                law: Law::acceleration(fall),
                duration_deg: 67.034013,
                to_mm: None,
            },
            Segment::Dwell {
                duration_deg: 85.931974,
            },
        ],
    )
    .expect("reference lift curve")
}

/// The design of `profiles/opening-duration.toml`, built in code (kept in step with it).
pub(crate) fn reference_design() -> &'static Design {
    static D: OnceLock<Design> = OnceLock::new();
    D.get_or_init(|| reference_design_guided(None))
}

/// The reference design with its lever guided at `guide_point` (None: G = P1).
pub(crate) fn reference_design_guided(guide_point: Option<Point>) -> Design {
    {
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
            guide_point,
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
        Design::synthesize(&DesignInput {
            layout,
            cam_lift: reference_curve("cam"),
            eccentric_lift: reference_curve("eccentric"),
            step: 0.1f64.to_radians(),
            working_intervals: 1000,
        })
        .expect("reference design synthesises")
    }
}

fn reference_mechanism() -> &'static Mechanism {
    static M: OnceLock<Mechanism> = OnceLock::new();
    M.get_or_init(|| Mechanism::from_design(reference_design()))
}

/// Plausible loads of a single-cylinder research engine (see the module docs of the report).
pub(crate) fn reference_loads() -> LoadsInput {
    LoadsInput {
        valve: ValveTrain {
            valve_mass: 0.045,
            retainer_mass: 0.008,
            keys_mass: 0.002,
            spring_mass: 0.045,
            spring: SpringCurve::Linear {
                preload: 250.0,
                rate: 30.0,
            },
            installed_length: Some(38.0),
            coil_bind_length: Some(26.0),
        },
        rocker: Body {
            mass: 0.05,
            centroid: Point::new(22.0, 6.0),
            inertia: 10.0,
        },
        lever: Body {
            mass: 0.12,
            centroid: Point::new(22.0, 36.0),
            inertia: 25.0,
        },
        lever_springs: reference_springs(),
        widths: ContactWidths {
            cam_roller: 8.0,
            eccentric_roller: 8.0,
            rocker_roller: 8.0,
            pad: 6.0,
        },
        materials: Materials::default(),
        friction: None,
        gravity: None,
        margin: 50.0,
    }
}

/// The two lever springs of the reference: a compression spring pressing the cam roller axle
/// toward the cam (along −x, the cam normal at the reference configuration) and a tension
/// spring pulling the eccentric roller axle toward the eccentric centre.
fn reference_springs() -> Vec<LeverSpring> {
    let p2 = Point::new(22.0, 33.0);
    let e = Point::new(45.182219831, 26.788342918);
    let toward_e = (e - p2).normalize();
    vec![
        LeverSpring::Linear {
            lever_point: Point::new(22.0, 53.0),
            head_point: Point::new(52.0, 53.0),
            preload: 150.0,
            rate: 10.0,
        },
        LeverSpring::Linear {
            lever_point: p2,
            head_point: p2 + toward_e * 40.0,
            preload: -200.0,
            rate: 8.0,
        },
    ]
}

/// The UniValve comparison of `profiles/univalve.toml`: static eccentric, conventional cam.
fn univalve_mechanism() -> &'static Mechanism {
    static M: OnceLock<Mechanism> = OnceLock::new();
    M.get_or_init(|| univalve_guided(None))
}

/// The UniValve layout with its lever guided at `guide_point` (None: G = P1).
fn univalve_guided(guide_point: Option<Point>) -> Mechanism {
    Mechanism::from_design(&univalve_design(guide_point))
}

/// The UniValve design of `profiles/univalve.toml` guided at `guide_point` (None: G = P1).
pub(crate) fn univalve_design(guide_point: Option<Point>) -> Design {
    {
        let law = Law::parse("cam", Some(0), "4-5-6-7").expect("law");
        let cam_lift = LiftCurve::from_segments(
            "cam",
            9.0,
            &[
                Segment::Rise {
                    law: law.clone(),
                    duration_deg: 95.0,
                    to_mm: None,
                },
                Segment::Fall {
                    law,
                    duration_deg: 95.0,
                    to_mm: None,
                },
                Segment::Dwell {
                    duration_deg: 170.0,
                },
            ],
        )
        .expect("cam lift");
        let angles: Vec<f64> = (0..8).map(|k| k as f64 * 45.0).collect();
        let eccentric_lift = LiftCurve::from_table("eccentric", &angles, &[9.0; 8]).expect("table");
        let layout = LayoutInput {
            cam: Disk {
                center: Point::new(-2.0, 53.0),
                sense: Sense::Ccw,
                base_radius: 16.0,
                max_lift: 8.0,
                roller_radius: 8.0,
            },
            eccentric: Disk {
                center: Point::new(46.0, 33.0),
                sense: Sense::Cw,
                base_radius: f64::NAN,
                max_lift: f64::NAN,
                roller_radius: 8.0,
            },
            eccentric_max_lift: None,
            p1: Point::new(22.0, 53.0),
            p2: Point::new(22.0, 33.0),
            guide_point,
            guide_center: None,
            guide_radius: None,
            rocker: Rocker {
                pivot: Point::new(0.0, 0.0),
                roller_center: Point::new(22.0, 8.0),
                roller_radius: 8.0,
                pad_center: Point::new(40.0, 0.0),
                pad_radius: 10.0,
            },
            valve_direction: Vec2::new(0.0, -1.0),
            valve_max_lift: 9.0,
            transfer: Transfer::Ramp { u_r: 0.9 },
            static_eccentric: Some(hvvt_synthesis::disk::StaticEccentricInput {
                offset: Vec2::new(-1.7, 2.95),
                radius: None,
                control: (0.0, 90f64.to_radians()),
            }),
        };
        Design::synthesize(&DesignInput {
            layout,
            cam_lift,
            eccentric_lift,
            step: 0.1f64.to_radians(),
            working_intervals: 1000,
        })
        .expect("UniValve design synthesises")
    }
}

/// Motions of a whole revolution at `phase` in `n` steps.
fn motions(mech: &Mechanism, phase: f64, n: usize) -> Vec<Motion> {
    let mut hint = mech.reference_hint();
    (0..n)
        .map(|i| {
            let theta = i as f64 * TAU / n as f64;
            let s = mech.solve(theta, phase, &mut hint).expect("solve");
            mech.motion(theta, phase, &s)
        })
        .collect()
}

/// Potential energy of every spring and of gravity at a position, N·mm (0 in the reference
/// configuration), from positions only.
fn potential(mech: &Mechanism, input: &LoadsInput, s: &State) -> f64 {
    let l = &mech.layout;
    let mut e = input.valve.spring.energy(s.contact.lift);
    for sp in &input.lever_springs {
        e += match *sp {
            LeverSpring::Linear {
                lever_point,
                head_point,
                preload,
                rate,
            } => {
                let d = s.pose.apply(lever_point).distance(head_point)
                    - lever_point.distance(head_point);
                0.5 * rate * d * d - preload * d
            }
            LeverSpring::Torsion { preload, rate } => {
                let a = s.pose.rot.angle();
                (0.5 * rate * a * a - preload * a) * 1e3
            }
        };
    }
    if let Some(g) = input.gravity {
        let a = l.rocker.pivot;
        let rc = a + s.contact.rot.apply(input.rocker.centroid - a);
        let lc = s.pose.apply(input.lever.centroid);
        e -= input.valve.effective_mass() * g.dot(l.valve_direction) * s.contact.lift
            + input.rocker.mass * g.dot(rc - input.rocker.centroid)
            + input.lever.mass * g.dot(lc - input.lever.centroid);
    }
    e
}

/// dE/dθ from the velocities and accelerations: (static part, part per ω²), N·mm per rad.
fn energy_rate(mech: &Mechanism, input: &LoadsInput, m: &Motion) -> (f64, f64) {
    let l = &mech.layout;
    let mut stat = input.valve.spring.force(m.lift) * m.lift_d1;
    for sp in &input.lever_springs {
        stat += match *sp {
            LeverSpring::Linear {
                lever_point,
                head_point,
                preload,
                rate,
            } => {
                let (x, v, _) = m.lever_point(lever_point);
                let d = x - head_point;
                let len = d.length();
                let f = preload + rate * (lever_point.distance(head_point) - len);
                -f * d.dot(v) / len
            }
            LeverSpring::Torsion { preload, rate } => {
                -(preload - rate * m.lever_angle) * m.lever_angle_d1 * 1e3
            }
        };
    }
    let (_, rv, ra) = m.rocker_point(l, input.rocker.centroid);
    let (_, lv, la) = m.lever_point(input.lever.centroid);
    if let Some(g) = input.gravity {
        stat -= input.valve.effective_mass() * g.dot(l.valve_direction) * m.lift_d1
            + input.rocker.mass * g.dot(rv)
            + input.lever.mass * g.dot(lv);
    }
    let i_a = input.rocker.inertia
        + input.rocker.mass * (input.rocker.centroid - l.rocker.pivot).length_squared();
    // Kinetic energy rate per ω²: Σ m v·a + I ω α, in kg·mm²/s² → N·mm (1e-3).
    let kin = 1e-3
        * (input.valve.effective_mass() * m.lift_d1 * m.lift_d2
            + i_a * m.rocker_angle_d1 * m.rocker_angle_d2
            + input.lever.mass * lv.dot(la)
            + input.lever.inertia * m.lever_angle_d1 * m.lever_angle_d2);
    let _ = ra;
    (stat, kin)
}

/// Drive power per unit cam speed, N·mm per rad: T_c + T_e·(ω_e/ω).
fn drive(f: &Forces, rotating: bool) -> f64 {
    1e3 * (f.cam_torque + if rotating { f.eccentric_torque } else { 0.0 })
}

fn check_power_balance(mech: &Mechanism, input: &LoadsInput, phase: f64) -> f64 {
    let ks = Kinetostatics::new(mech, input).expect("valid");
    let ms = motions(mech, phase, 3600);
    let rotating = !mech.is_static();
    let splits: Vec<SplitForces> = ms.iter().map(|m| ks.split(m, None)).collect();
    let peak = splits
        .iter()
        .map(|s| drive(&s.static_part, rotating).abs())
        .fold(0.0, f64::max);
    let peak2 = splits
        .iter()
        .map(|s| drive(&s.inertial, rotating).abs())
        .fold(0.0, f64::max);
    let mut worst: f64 = 0.0;
    for (m, s) in ms.iter().zip(&splits) {
        let (e0, e2) = energy_rate(mech, input, m);
        let r0 = (drive(&s.static_part, rotating) - e0).abs() / peak;
        let r2 = (drive(&s.inertial, rotating) - e2).abs() / peak2;
        worst = worst.max(r0).max(r2);
        assert!(
            r0 < 1e-9 && r2 < 1e-9,
            "θ = {:.1}°: static {} vs {e0}, inertial {} vs {e2}",
            m.theta.to_degrees(),
            drive(&s.static_part, rotating),
            drive(&s.inertial, rotating)
        );
    }
    worst
}

#[test]
fn power_balance_at_every_position() {
    let mech = reference_mechanism();
    let mut input = reference_loads();
    let mut worst: f64 = 0.0;
    for phase in [65.0f64, 100.0, 140.0] {
        worst = worst.max(check_power_balance(mech, &input, phase.to_radians()));
    }
    // With gravity and a torsion spring as well.
    input.gravity = Some(Vec2::new(0.0, -9.81));
    input.lever_springs.push(LeverSpring::Torsion {
        preload: -0.5,
        rate: 2.0,
    });
    worst = worst.max(check_power_balance(mech, &input, 100f64.to_radians()));
    println!("power balance, reference: worst residual {worst:.2e} of the peak");
}

#[test]
fn power_balance_static_eccentric() {
    let mech = univalve_mechanism();
    let mut input = reference_loads();
    input.gravity = Some(Vec2::new(0.0, -9.81));
    let mut worst: f64 = 0.0;
    for control in [0.0f64, 40.0, 80.0] {
        worst = worst.max(check_power_balance(mech, &input, control.to_radians()));
    }
    println!("power balance, UniValve: worst residual {worst:.2e} of the peak");
}

/// The other guide points (issue 13): the UpValve-type lever (G = P2) on the reference HVVT and
/// on UniValve, and a gate roller between the axles on UniValve (the layouts of
/// `profiles/hvvt-upvalve.toml`, `upvalve.toml`, `valvetronic-type.toml`).
fn other_guides() -> &'static [(&'static str, Mechanism)] {
    static M: OnceLock<Vec<(&'static str, Mechanism)>> = OnceLock::new();
    M.get_or_init(|| {
        let p2 = Point::new(22.0, 33.0);
        vec![
            (
                "HVVT, G = P2",
                Mechanism::from_design(&reference_design_guided(Some(p2))),
            ),
            ("UniValve, G = P2", univalve_guided(Some(p2))),
            (
                "UniValve, gate roller",
                univalve_guided(Some(Point::new(22.0, 43.0))),
            ),
        ]
    })
}

#[test]
fn power_balance_for_every_guide_point() {
    // The guide reaction at G and the derivatives of the general constraints: the drive power
    // equals the rate of spring and kinetic energy at every position, as for G = P1.
    let mut input = reference_loads();
    input.gravity = Some(Vec2::new(0.0, -9.81));
    for (name, mech) in other_guides() {
        let mut worst: f64 = 0.0;
        for phase in [10.0f64, 60.0] {
            let phase = if mech.is_static() {
                phase
            } else {
                phase + 55.0
            };
            worst = worst.max(check_power_balance(mech, &input, phase.to_radians()));
        }
        println!("power balance, {name}: worst residual {worst:.2e} of the peak");
    }
}

#[test]
fn derivatives_for_every_guide_point() {
    // The general guide's exact derivatives against central differences of its forward solve
    // (the G = P2 meets and the gate roller's Newton pose).
    let h = 1e-6;
    for (name, mech) in other_guides() {
        let phase = if mech.is_static() { 40f64 } else { 100.0 }.to_radians();
        let mut hint = mech.reference_hint();
        let mut compared = 0;
        for i in 0..180 {
            let theta = (i as f64 + 0.5) * TAU / 180.0;
            let s = mech.solve(theta, phase, &mut hint).expect("solve");
            let m = mech.motion(theta, phase, &s);
            let (mut hp, mut hm) = (hint, hint);
            let sp = mech.solve(theta + h, phase, &mut hp).expect("+");
            let sm = mech.solve(theta - h, phase, &mut hm).expect("-");
            let (mp, mm) = (
                mech.motion(theta + h, phase, &sp),
                mech.motion(theta - h, phase, &sm),
            );
            if mp.on_arc != m.on_arc || mm.on_arc != m.on_arc {
                continue;
            }
            compared += 1;
            let close = |a: f64, b: f64, what: &str| {
                assert!(
                    (a - b).abs() < 1e-5 * (1.0 + b.abs()),
                    "{name}, θ {:.2}°, {what}: {a} vs {b}",
                    theta.to_degrees()
                )
            };
            close(m.p1_d1.x, (sp.p1.x - sm.p1.x) / (2.0 * h), "P1′x");
            close(m.p1_d1.y, (sp.p1.y - sm.p1.y) / (2.0 * h), "P1′y");
            close(m.p2_d1.x, (sp.p2.x - sm.p2.x) / (2.0 * h), "P2′x");
            close(m.p2_d1.y, (sp.p2.y - sm.p2.y) / (2.0 * h), "P2′y");
            close(m.p1_d2.y, (mp.p1_d1.y - mm.p1_d1.y) / (2.0 * h), "P1″y");
            close(m.p2_d2.x, (mp.p2_d1.x - mm.p2_d1.x) / (2.0 * h), "P2″x");
            close(
                m.lever_angle_d2,
                (mp.lever_angle_d1 - mm.lever_angle_d1) / (2.0 * h),
                "φ″",
            );
            close(
                m.lift_d1,
                (sp.contact.lift - sm.contact.lift) / (2.0 * h),
                "v′",
            );
            close(m.lift_d2, (mp.lift_d1 - mm.lift_d1) / (2.0 * h), "v″");
        }
        assert!(compared > 150, "{name}: {compared} positions compared");
    }
}

#[test]
fn mean_drive_torque_vanishes_without_friction() {
    let mech = reference_mechanism();
    let input = reference_loads();
    let ks = Kinetostatics::new(mech, &input).expect("valid");
    for phase in [65.0f64, 100.0, 140.0] {
        let run = ks
            .run(phase.to_radians(), 0.1f64.to_radians())
            .expect("run");
        let sweep = run.at_speed(3000.0);
        let mean = sweep.summary.total_torque.mean;
        let mean_abs = sweep.total_torque.iter().map(|t| t.abs()).sum::<f64>()
            / sweep.total_torque.len() as f64;
        println!(
            "phase {phase}: mean total torque {mean:.3e} N·m, mean |T| {mean_abs:.3} N·m, cam mean {:.4}, eccentric mean {:.4}",
            sweep.summary.cam_torque.mean, sweep.summary.eccentric_torque.mean
        );
        assert!(
            mean.abs() < 1e-6 * mean_abs,
            "phase {phase}: mean {mean} of {mean_abs}"
        );
    }
}

#[test]
fn static_torque_is_the_virtual_work_of_the_springs() {
    let mech = reference_mechanism();
    let mut input = reference_loads();
    input.gravity = Some(Vec2::new(0.0, -9.81));
    let ks = Kinetostatics::new(mech, &input).expect("valid");
    let phase = 100f64.to_radians();
    let h = 1e-5;
    let mut hint = mech.reference_hint();
    let mut worst: f64 = 0.0;
    let mut peak: f64 = 0.0;
    let mut rows = Vec::new();
    for i in 0..720 {
        let theta = (i as f64 + 0.25) * TAU / 720.0;
        let s = mech.solve(theta, phase, &mut hint).expect("solve");
        let m = mech.motion(theta, phase, &s);
        let t = drive(&ks.forces_at(&m, 0.0), true);
        let (mut hp, mut hm) = (hint, hint);
        let sp = mech.solve(theta + h, phase, &mut hp).expect("solve +");
        let sm = mech.solve(theta - h, phase, &mut hm).expect("solve -");
        let fd = (potential(mech, &input, &sp) - potential(mech, &input, &sm)) / (2.0 * h);
        peak = peak.max(t.abs());
        rows.push((theta, t, fd));
    }
    for (theta, t, fd) in rows {
        let r = (t - fd).abs() / peak;
        worst = worst.max(r);
        assert!(
            r < 1e-7,
            "θ = {:.2}°: T {t} vs dU/dθ {fd}",
            theta.to_degrees()
        );
    }
    println!("static virtual work: worst |T − dU/dθ| {worst:.2e} of the peak {peak:.1} N·mm");
}

/// Johnson, *Contact Mechanics* (1985), §4.2 eq. (4.45), as Shigley's *Mechanical Engineering
/// Design* §3-19 (cylinders in contact) writes it: half-width
/// `b = √(2F/(πl) · ((1−ν₁²)/E₁ + (1−ν₂²)/E₂) / (1/d₁ + 1/d₂))`, `p_max = 2F/(π b l)`.
fn shigley_p_max(f: f64, l: f64, d1: f64, d2: f64, e: f64, nu: f64) -> f64 {
    let inv_d2 = if d2.is_infinite() { 0.0 } else { 1.0 / d2 };
    let b = (2.0 * f / (std::f64::consts::PI * l) * (2.0 * (1.0 - nu * nu) / e)
        / (1.0 / d1 + inv_d2))
        .sqrt();
    2.0 * f / (std::f64::consts::PI * b * l)
}

#[test]
fn hertz_matches_the_textbook() {
    // Steel on steel: E* = 115.4 GPa.
    let e_star = Material::STEEL.contact_modulus(Material::STEEL);
    assert!((e_star - 115_384.615_384_6).abs() < 1e-6, "{e_star}");
    // The classic cylinder on a flat: a steel roller of 8 mm radius, 10 mm wide, 1000 N:
    // p_max = √(1000·115384.6/(π·10·8)) = 677.57 MPa (half-width 0.0940 mm).
    let p = shigley_p_max(1000.0, 10.0, 16.0, f64::INFINITY, 210_000.0, 0.3);
    assert!((p - 677.57).abs() < 0.01, "{p}");
    // Through the solver: at the reference configuration the cam roller (r 8) sits on the
    // 16 mm base circle and the pad (r 10) on the flat tip.
    let mech = reference_mechanism();
    let input = reference_loads();
    let ks = Kinetostatics::new(mech, &input).expect("valid");
    let mut hint = mech.reference_hint();
    let (theta, phase) = (300f64.to_radians(), 30f64.to_radians());
    let s = mech.solve(theta, phase, &mut hint).expect("solve");
    let m = mech.motion(theta, phase, &s);
    let h = ks.hertz(&m);
    for (force, factor, width, d1, d2) in [
        (1000.0, h.cam, 8.0, 16.0, 32.0),
        (700.0, h.pad, 6.0, 20.0, f64::INFINITY),
        (500.0, h.eccentric, 8.0, 16.0, 32.0),
    ] {
        let ours = (force * factor).sqrt();
        let book = shigley_p_max(force, width, d1, d2, 210_000.0, 0.3);
        assert!((ours - book).abs() < 1e-9 * book, "{ours} vs {book}");
    }
}

#[test]
fn limit_speed_matches_bisection_on_the_direct_solve() {
    let mech = reference_mechanism();
    let input = reference_loads();
    let ks = Kinetostatics::new(mech, &input).expect("valid");
    let phase = 100f64.to_radians();
    let run = ks.run(phase, 1f64.to_radians()).expect("run");
    let ms = motions(mech, phase, 360);
    let mut found = 0;
    for c in Contact::ALL {
        let lim = run.limit.of(c);
        if !lim.value.is_finite() {
            continue;
        }
        found += 1;
        // Smallest force over the revolution at ω, solved directly at that speed.
        let worst = |w: f64| {
            ms.iter()
                .map(|m| c.of(&ks.forces_at(m, w)))
                .fold(f64::INFINITY, f64::min)
                - input.margin
        };
        let (mut lo, mut hi) = (0.0, 5000.0);
        assert!(
            worst(lo) > 0.0 && worst(hi) < 0.0,
            "{}: not bracketed",
            c.name()
        );
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if worst(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let bisected = rpm_of_omega(0.5 * (lo + hi));
        println!(
            "{}: limit {:.6} rpm at {:.1}° (closed form), {bisected:.6} rpm (bisection)",
            c.name(),
            lim.value,
            lim.at_deg
        );
        assert!(
            (lim.value - bisected).abs() < 1e-9 * bisected,
            "{}: {} vs {bisected}",
            c.name(),
            lim.value
        );
    }
    assert!(found > 0, "no contact has a finite limit speed");
}

#[test]
fn reference_configuration_by_hand() {
    // Both rollers on their base circles (θ = 300°, phase 30°: both disks in their base dwell),
    // valve closed, at rest. Rocker: pivot A = (0, 12), roller P3 = (22, 8), pad Q = (40, 0),
    // u = (0, −1): pad arm (Q − A) × u = −40 mm; the working-curve normal at P3 is along
    // P3 − G = (0, −45), arm (P3 − A) × n3 = −22 mm, so N3 = 250 N · 40/22. The lever: N3 pushes
    // it along +y through G = P1, which only the guide (along −y at P1) can hold; the cam
    // spring (150 N along −x at P1) is held by N1 alone (n1 = +x), the eccentric spring
    // (200 N toward E at P2) by N2 alone.
    let mech = reference_mechanism();
    let input = reference_loads();
    let ks = Kinetostatics::new(mech, &input).expect("valid");
    let mut hint = mech.reference_hint();
    let (theta, phase) = (300f64.to_radians(), 30f64.to_radians());
    let s = mech.solve(theta, phase, &mut hint).expect("solve");
    assert!(s.p1.distance(Point::new(22.0, 53.0)) < 1e-9 && s.contact.lift == 0.0);
    let m = mech.motion(theta, phase, &s);
    let mut springs = [0.0; 2];
    let f = ks.split(&m, Some(&mut springs)).static_part;
    let n3 = 250.0 * 40.0 / 22.0;
    for (got, want, what) in [
        (f.pad, 250.0, "pad"),
        (f.rocker, n3, "N3"),
        (f.guide, n3, "N_G"),
        (f.cam, 150.0, "N1"),
        (f.eccentric, 200.0, "N2"),
        (springs[0], 150.0, "cam spring"),
        (springs[1], -200.0, "eccentric spring"),
    ] {
        assert!((got - want).abs() < 1e-6, "{what}: {got} vs {want}");
    }
    // Both contact normals pass through the shaft centres: no torque.
    assert!(f.cam_torque.abs() < 1e-9 && f.eccentric_torque.abs() < 1e-9);
}

#[test]
fn rocker_ratio_holds_in_the_lift_area() {
    // A massless rocker is a lever of ratio |(Q − A) × u| / |(P3 − A) × n3| at every position.
    let mech = reference_mechanism();
    let mut input = reference_loads();
    input.rocker.mass = 0.0;
    input.rocker.inertia = 0.0;
    let ks = Kinetostatics::new(mech, &input).expect("valid");
    let l = &mech.layout;
    let mut lifted = 0;
    for m in motions(mech, 100f64.to_radians(), 360) {
        let f = ks.forces_at(&m, omega_of_rpm(2500.0));
        let a = l.rocker.pivot;
        let q = m.state.contact.rot.apply(l.rocker.pad_center - a);
        let ratio = q.cross(l.valve_direction) / (m.p3 - a).cross(m.n3);
        assert!((f.rocker - ratio * f.pad).abs() < 1e-9 * f.pad.abs().max(1.0));
        if m.lift > 1.0 {
            lifted += 1;
            // Pad force: spring plus valve inertia, m_v·v″·ω².
            let w2 = omega_of_rpm(2500.0).powi(2);
            let want = 250.0 + 30.0 * m.lift + input.valve.effective_mass() * m.lift_d2 * w2 * 1e-3;
            assert!((f.pad - want).abs() < 1e-9 * want);
        }
    }
    assert!(lifted > 50);
}

#[test]
fn derivatives_agree_with_differences_of_the_solve() {
    // The analytic velocities against central differences of the forward solve; the
    // accelerations against differences of the analytic velocities. The pitch splines' third
    // derivative jumps at every knot (0.1° apart), so a difference straddling a knot errs by
    // O(h), measured 6e-7 relative at h = 1e-6 (6e-6 at 1e-5: linear in h, as it must be);
    // rounding adds 1e-12 mm / h ≈ 1e-6 mm/rad to the velocities.
    let mech = reference_mechanism();
    let phase = 100f64.to_radians();
    let h = 1e-6;
    let mut hint = mech.reference_hint();
    for i in 0..360 {
        let theta = (i as f64 + 0.5) * TAU / 360.0;
        let s = mech.solve(theta, phase, &mut hint).expect("solve");
        let m = mech.motion(theta, phase, &s);
        let (mut hp, mut hm) = (hint, hint);
        let sp = mech.solve(theta + h, phase, &mut hp).expect("+");
        let sm = mech.solve(theta - h, phase, &mut hm).expect("-");
        let (mp, mm) = (
            mech.motion(theta + h, phase, &sp),
            mech.motion(theta - h, phase, &sm),
        );
        if mp.on_arc != m.on_arc || mm.on_arc != m.on_arc {
            continue;
        }
        let close = |a: f64, b: f64, what: &str| {
            assert!(
                (a - b).abs() < 1e-5 * (1.0 + b.abs()),
                "θ {:.2}°, {what}: {a} vs {b}",
                theta.to_degrees()
            )
        };
        close(
            m.lift_d1,
            (sp.contact.lift - sm.contact.lift) / (2.0 * h),
            "v′",
        );
        close(m.lift_d2, (mp.lift_d1 - mm.lift_d1) / (2.0 * h), "v″");
        close(m.p1_d1.x, (sp.p1.x - sm.p1.x) / (2.0 * h), "P1′x");
        close(m.p2_d1.y, (sp.p2.y - sm.p2.y) / (2.0 * h), "P2′y");
        close(m.p1_d2.y, (mp.p1_d1.y - mm.p1_d1.y) / (2.0 * h), "P1″y");
        close(m.p2_d2.x, (mp.p2_d1.x - mm.p2_d1.x) / (2.0 * h), "P2″x");
        close(
            m.lever_angle_d2,
            (mp.lever_angle_d1 - mm.lever_angle_d1) / (2.0 * h),
            "φ″",
        );
        close(
            m.rocker_angle_d2,
            (mp.rocker_angle_d1 - mm.rocker_angle_d1) / (2.0 * h),
            "α″",
        );
    }
}

#[test]
fn validation_names_the_field() {
    let mut i = reference_loads();
    i.valve.valve_mass = 0.0;
    let e = i.validate().unwrap_err();
    assert_eq!(
        e.to_string(),
        "loads.valve.valve_mass: must be finite, > 0 and at most 1e6 kg, got 0"
    );
    let mut i = reference_loads();
    i.lever_springs[1] = LeverSpring::Linear {
        lever_point: Point::new(1.0, 1.0),
        head_point: Point::new(2.0, 2.0),
        preload: 0.0,
        rate: -1.0,
    };
    assert!(i
        .validate()
        .unwrap_err()
        .to_string()
        .starts_with("loads.lever_springs[1].rate"));
    let mut i = reference_loads();
    i.valve.spring = SpringCurve::Table {
        lift: vec![0.0, 5.0, 4.0],
        force: vec![250.0, 400.0, 380.0],
    };
    assert!(i
        .validate()
        .unwrap_err()
        .to_string()
        .starts_with("loads.valve.spring.table[2]"));
    let mut i = reference_loads();
    i.materials.pad.poisson = 0.5;
    assert!(i
        .validate()
        .unwrap_err()
        .to_string()
        .starts_with("loads.materials.pad.poisson"));
    let mut i = reference_loads();
    i.valve.coil_bind_length = Some(40.0);
    assert!(i
        .validate()
        .unwrap_err()
        .to_string()
        .starts_with("loads.valve.coil_bind_length"));
    assert!(reference_loads().validate().is_ok());
}

#[test]
fn spring_table_interpolates_and_integrates() {
    let t = SpringCurve::Table {
        lift: vec![0.0, 4.0, 10.0],
        force: vec![250.0, 370.0, 610.0],
    };
    assert_eq!(t.force(2.0), 310.0);
    assert_eq!(t.force(7.0), 490.0);
    // Beyond the table: the last piece continued (40 N/mm).
    assert_eq!(t.force(11.0), 650.0);
    // ∫₀⁷: 4·(250+370)/2 + 3·(370+490)/2.
    assert!((t.energy(7.0) - (1240.0 + 1290.0)).abs() < 1e-9);
    let lin = SpringCurve::Linear {
        preload: 250.0,
        rate: 30.0,
    };
    assert!((lin.energy(9.0) - (2250.0 + 1215.0)).abs() < 1e-9);
}

#[test]
fn reference_figures() {
    // With friction the mean total drive torque is the mean friction torque (the frictionless
    // part averages to zero); the figures print with --nocapture.
    let mech = reference_mechanism();
    let mut input = reference_loads();
    input.friction = Some(Friction {
        cam_roller: 0.01,
        eccentric_roller: 0.01,
        rocker_roller: 0.01,
        cam_bearing: 0.05,
        eccentric_bearing: 0.05,
    });
    let ks = Kinetostatics::new(mech, &input).expect("valid");
    for phase in [65.0f64, 100.0, 140.0] {
        let run = ks
            .run(phase.to_radians(), 0.1f64.to_radians())
            .expect("run");
        for rpm in [1000.0, 2000.0, 3000.0] {
            let sweep = run.at_speed(rpm);
            let s = sweep.summary;
            let mean_friction =
                sweep.friction_torque.iter().sum::<f64>() / sweep.friction_torque.len() as f64;
            assert!(mean_friction > 0.1);
            let mean_abs = sweep.total_torque.iter().map(|t| t.abs()).sum::<f64>()
                / sweep.total_torque.len() as f64;
            // The frictionless mean is zero within 1e-6 of the mean |T| (see the test above).
            assert!(
                (s.total_torque.mean - mean_friction).abs() < 1e-6 * mean_abs,
                "{} vs {mean_friction}",
                s.total_torque.mean
            );
            println!(
                "phase {phase} rpm {rpm}: min pad {:.0}@{:.1} N1 {:.0}@{:.1} N2 {:.0}@{:.1} N3 {:.0}@{:.1} NG {:.0}..{:.0}; p cam {:.0} ecc {:.0} rocker {:.0} pad {:.0} MPa; Tc {:.2}/{:.2}/{:.3} Te {:.2}/{:.2}/{:.3} total max {:.2} mean {:.3} N·m; limit {} {:.0} rpm @ {:.1}; coil {:?}",
                s.min_force.pad.value, s.min_force.pad.at_deg,
                s.min_force.cam.value, s.min_force.cam.at_deg,
                s.min_force.eccentric.value, s.min_force.eccentric.at_deg,
                s.min_force.rocker.value, s.min_force.rocker.at_deg,
                s.min_force.guide.value, s.max_guide.value,
                s.max_stress.cam.value, s.max_stress.eccentric.value, s.max_stress.rocker.value, s.max_stress.pad.value,
                s.cam_torque.max.value, s.cam_torque.min.value, s.cam_torque.mean,
                s.eccentric_torque.max.value, s.eccentric_torque.min.value, s.eccentric_torque.mean,
                s.total_torque.max.value, s.total_torque.mean,
                s.limit.overall.0.name(), s.limit.overall.1.value, s.limit.overall.1.at_deg,
                s.coil_bind_margin,
            );
        }
        let l = run.limit;
        println!(
            "phase {phase}: limits pad {:.0} cam {:.0} eccentric {:.0} rocker {:.0} rpm",
            l.pad.value, l.cam.value, l.eccentric.value, l.rocker.value
        );
    }
}
