//! Independent truths of the dynamics model: closed-form single-degree-of-freedom responses,
//! the spring chain's eigenvalues against the lumped and the continuous closed forms, energy
//! conservation without damping, low-speed convergence to the static deflection, and the rigid
//! limit against the loads limit speed.

use super::stepper::Stepper;
use super::*;
use crate::loads::tests::{reference_design, reference_loads};
use crate::loads::{omega_of_rpm, Kinetostatics, LoadsInput, SpringCurve, ValveTrain};
use crate::Mechanism;
use std::f64::consts::{PI, TAU};
use std::sync::OnceLock;

fn mechanism() -> &'static Mechanism {
    static M: OnceLock<Mechanism> = OnceLock::new();
    M.get_or_init(|| Mechanism::from_design(reference_design()))
}

fn loads() -> &'static LoadsInput {
    static L: OnceLock<LoadsInput> = OnceLock::new();
    L.get_or_init(reference_loads)
}

/// A valve of `mass` kg on a linear spring with no spring mass.
fn valve(mass: f64, preload: f64, rate: f64) -> ValveTrain {
    ValveTrain {
        valve_mass: mass,
        retainer_mass: 0.0,
        keys_mass: 0.0,
        spring_mass: 0.0,
        spring: SpringCurve::Linear { preload, rate },
        installed_length: None,
        coil_bind_length: None,
    }
}

fn sdof_input(train_damping: f64, spring_damping: f64, tolerance: f64) -> DynamicsInput {
    DynamicsInput {
        train: TrainStiffness::Given { stiffness: 20.0 },
        train_damping,
        spring_masses: 0,
        spring_damping,
        seat_stiffness: 5000.0,
        seat_damping: 0.5,
        step: 0.5f64.to_radians(),
        tolerance,
        max_revolutions: 40,
        bounce_threshold: 1e-3,
    }
}

#[test]
fn step_response_matches_the_closed_form() {
    // Valve 70 g, spring 30 N/mm without preload, train 20 N/mm undamped, spring damping 0.1
    // on the valve: the train steps to X = 2 mm at t = 0 with the valve at rest on its seat.
    let input = sdof_input(0.0, 0.1, 1e-7);
    let m = Model::new(&valve(0.07, 0.0, 30.0), 0.0, &input, 20.0).expect("model");
    assert_eq!(m.seat_offset, 0.0);
    let x_step = 2.0;
    let exc = Excitation::from_fn(720, |_| (x_step, 0.0, 0.0));
    let rpm = 60.0; // one revolution per second
    let mut state = m.rest_state();
    let states = integrate_revolution(&m, &exc, rpm, 8, &mut state);
    let k: f64 = 50.0e3; // N/m
    let wn = (k / 0.07).sqrt();
    let c = m.segment_damping * 1e3; // N·s/m
    let zeta = c / (2.0 * (k * 0.07).sqrt());
    assert!((zeta - 0.1 * (30.0f64 / 50.0).sqrt()).abs() < 1e-12);
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let x_eq = 20.0 * x_step / 50.0;
    let dt = 1.0 / 720.0;
    let mut worst = 0.0f64;
    for (i, s) in states.iter().enumerate() {
        let t = i as f64 * dt;
        let exact = x_eq
            * (1.0
                - (-zeta * wn * t).exp()
                    * ((wd * t).cos() + zeta / (1.0 - zeta * zeta).sqrt() * (wd * t).sin()));
        worst = worst.max((s[0] - exact).abs());
    }
    // RK4 at ω_n·Δt = 845/5760 = 0.15: local error (0.15)⁵/120 per step on a 0.8 mm
    // amplitude, summed over the decaying response.
    assert!(worst < 2e-5, "step response off by {worst:e} mm");
    // Fourth order: halving the step cuts the error 16-fold.
    let mut state = m.rest_state();
    let fine = integrate_revolution(&m, &exc, rpm, 16, &mut state);
    let mut worst_fine = 0.0f64;
    for (i, s) in fine.iter().enumerate() {
        let t = i as f64 * dt;
        let exact = x_eq
            * (1.0
                - (-zeta * wn * t).exp()
                    * ((wd * t).cos() + zeta / (1.0 - zeta * zeta).sqrt() * (wd * t).sin()));
        worst_fine = worst_fine.max((s[0] - exact).abs());
    }
    let order = (worst / worst_fine).log2();
    assert!((3.7..4.3).contains(&order), "observed order {order}");
}

#[test]
fn harmonic_response_matches_the_closed_form() {
    // x_k = 5 + sin(4θ) at 1000 rpm: Ω = 4ω, below the 845 rad/s resonance.
    let input = sdof_input(0.05, 0.05, 1e-8 * 10.0);
    let m = Model::new(&valve(0.07, 0.0, 30.0), 0.0, &input, 20.0).expect("model");
    let exc = Excitation::from_fn(720, |t| {
        (
            5.0 + (4.0 * t).sin(),
            4.0 * (4.0 * t).cos(),
            -16.0 * (4.0 * t).sin(),
        )
    });
    let rpm = 1000.0;
    let run = simulate(&m, &exc, rpm, &input, 0.3).expect("run");
    assert!(run.periodic, "residual {}", run.periodic_residual);
    assert!(run.summary.separations.is_empty());
    let w = omega_of_rpm(rpm);
    let big_w = 4.0 * w;
    let (kt, kk, mass) = (20.0e3, 50.0e3, 0.07);
    let (ct, c) = (
        m.train_damping * 1e3,
        (m.train_damping + m.segment_damping) * 1e3,
    );
    // H = (k_t + iΩc_t)/(K − mΩ² + iΩc).
    let (nr, ni) = (kt, big_w * ct);
    let (dr, di) = (kk - mass * big_w * big_w, big_w * c);
    let den = dr * dr + di * di;
    let (hr, hi) = ((nr * dr + ni * di) / den, (ni * dr - nr * di) / den);
    let mean = kt * 5.0 / kk;
    let mut worst = 0.0f64;
    for (th, x) in run.cam_angle.iter().zip(&run.lift) {
        let ph = 4.0 * th;
        let exact = mean + hr * ph.sin() + hi * ph.cos();
        worst = worst.max((x - exact).abs());
    }
    let amplitude = (hr * hr + hi * hi).sqrt();
    assert!(amplitude > 0.5, "amplitude {amplitude}");
    assert!(worst < 1e-5, "harmonic response off by {worst:e} mm");
    assert!(run.error_estimate <= input.tolerance);
}

#[test]
fn surge_frequencies_match_both_closed_forms() {
    let spring = |n: usize| {
        let mut v = valve(0.045, 250.0, 30.0);
        v.spring_mass = 0.045;
        let input = DynamicsInput {
            spring_masses: n,
            ..DynamicsInput::default()
        };
        Model::new(&v, 0.0, &input, 5000.0).expect("model")
    };
    // Continuous fixed–fixed spring: f₁ = ½√(k/m).
    let f_cont = 0.5 * (30.0e3f64 / 0.045).sqrt();
    let mut errors = Vec::new();
    for n in [4usize, 9, 19] {
        let m = spring(n);
        let f = m.surge_frequencies();
        assert_eq!(f.len(), n);
        // The lumped chain's own closed form: ω_j = 2√(k_seg/m_node)·sin(jπ/(2(n+1))).
        for (j, fj) in f.iter().enumerate() {
            let w = 2.0
                * (m.segment_rate * 1e3 / m.node_mass).sqrt()
                * ((j + 1) as f64 * PI / (2.0 * (n + 1) as f64)).sin();
            assert!(
                (fj - w / TAU).abs() < 1e-9 * fj,
                "n = {n}, mode {j}: {fj} Hz against {}",
                w / TAU
            );
        }
        errors.push((f_cont - f[0]) / f_cont);
    }
    // Second order in the segment length: (n+1) doubles, the error falls 4-fold.
    assert!(errors.iter().all(|&e| e > 0.0 && e < 0.02), "{errors:?}");
    let r1 = errors[0] / errors[1];
    let r2 = errors[1] / errors[2];
    assert!(
        (3.8..4.2).contains(&r1) && (3.8..4.2).contains(&r2),
        "{r1} {r2}"
    );
}

#[test]
fn energy_is_conserved_without_damping() {
    let mut v = valve(0.055, 250.0, 30.0);
    v.spring_mass = 0.045;
    let input = DynamicsInput {
        train: TrainStiffness::Given { stiffness: 2000.0 },
        train_damping: 0.0,
        spring_masses: 6,
        spring_damping: 0.0,
        seat_damping: 0.0,
        seat_stiffness: 20_000.0,
        ..DynamicsInput::default()
    };
    let m = Model::new(&v, -9.81, &input, 2000.0).expect("model");
    // The train steps to 0.3 mm: the valve is knocked off its seat, rings on the chain and
    // lands again (every contact opens and closes).
    let exc = Excitation::from_fn(3600, |_| (0.3, 0.0, 0.0));
    let drift = |substeps: usize| {
        let mut state = m.rest_state();
        let e0 = m.energy(&state, 0.3);
        let states = integrate_revolution(&m, &exc, 600.0, substeps, &mut state);
        let lifted = states.iter().any(|s| s[0] > 0.0);
        let seated = states.iter().skip(10).any(|s| s[0] < 0.0);
        assert!(lifted && seated, "the contacts must open and close");
        let d = states
            .iter()
            .map(|s| (m.energy(s, 0.3) - e0).abs())
            .fold(0.0, f64::max);
        (d, e0)
    };
    let (d4, e0) = drift(4);
    let (d16, _) = drift(16);
    // Conserved up to the integration error: RK4 is fourth order between the contact changes;
    // the kinks of the one-sided contacts bring it down (1.7 measured), above first order.
    assert!(d16 < 1e-5 * e0, "energy drift {d16:e} N·mm of {e0}");
    assert!(
        d4 / d16 > 4.0,
        "drift {d4:e} → {d16:e}: not converging at first order"
    );
}

#[test]
fn excitation_interpolant_meets_its_bound() {
    let n = 36;
    let exc = Excitation::from_fn(n, |t| (t.sin(), t.cos(), -t.sin()));
    // Coarse enough that the bound stands above rounding.
    let h = TAU / n as f64;
    let bound = h.powi(6) / 46080.0;
    let mut worst = 0.0f64;
    for k in 0..4 * n {
        let t = (k as f64 + 0.37) * h / 4.0;
        let (x, d1, d2) = exc.at(t);
        worst = worst.max((x - t.sin()).abs());
        assert!((d1 - t.cos()).abs() < 1e-6 && (d2 + t.sin()).abs() < 1e-4);
    }
    assert!(
        worst <= bound * 1.0001 && worst > bound * 1e-3,
        "{worst:e} vs {bound:e}"
    );
}

fn ks() -> Kinetostatics<'static> {
    Kinetostatics::new(mechanism(), loads()).expect("loads")
}

/// Largest |dynamic − quasi-static lift| where the quasi-static lift exceeds 0.5 mm over the
/// first revolution from rest at cam angle 0 (the reference opens there), undamped train and
/// spring, spring preload `preload`.
fn low_speed_error(preload: f64, rpm: f64) -> f64 {
    let k_t = 500.0;
    let input = DynamicsInput {
        train: TrainStiffness::Given { stiffness: k_t },
        train_damping: 0.0,
        spring_masses: 0,
        spring_damping: 0.0,
        seat_stiffness: 5000.0,
        seat_damping: 0.5,
        step: 0.2f64.to_radians(),
        ..DynamicsInput::default()
    };
    let phase = 100f64.to_radians();
    let mut v = loads().valve.clone();
    v.spring = SpringCurve::Linear {
        preload,
        rate: 30.0,
    };
    let m = Model::new(&v, 0.0, &input, k_t).expect("model");
    let exc = Excitation::kinematic(&ks(), phase, input.step).expect("excitation");
    assert_eq!(exc.lift_at(0), 0.0);
    // ω_max·Δt = 0.1.
    let w = omega_of_rpm(rpm);
    let substeps = (input.step * m.frequency_bound(&input) / (w * 0.1)).ceil() as usize;
    let mut state = m.rest_state();
    let states = integrate_revolution(&m, &exc, rpm, substeps, &mut state);
    let mut worst = 0.0f64;
    for (i, s) in states.iter().enumerate() {
        let xk = exc.lift_at(i);
        // k_t(x_k − ℓ) = P + kℓ: the kinematic lift minus the static deflection F/k_t.
        let qs = (k_t * xk - preload) / (k_t + 30.0);
        if qs > 0.5 {
            let f = preload + 30.0 * qs;
            assert!((xk - f / k_t - qs).abs() < 1e-12);
            worst = worst.max((s[0] - m.seat_offset - qs).abs());
        }
    }
    worst
}

#[test]
fn low_speed_converges_to_the_static_deflection() {
    // Without preload the valve lifts where the kinematic lift starts with zero velocity: the
    // deviation is the inertia term m·ω²·v″/K and what the acceleration steps of the law ring
    // up, both second order in the speed.
    let e: Vec<f64> = [100.0, 200.0, 400.0]
        .iter()
        .map(|&r| low_speed_error(0.0, r))
        .collect();
    let p1 = (e[1] / e[0]).log2();
    let p2 = (e[2] / e[1]).log2();
    assert!(
        (1.8..2.2).contains(&p1) && (1.8..2.2).contains(&p2),
        "{e:?}: {p1} {p2}"
    );
    // With the 250 N preload the valve lifts only once the train carries it, at v = P/k_t
    // where the kinematic lift already moves: the quasi-static path has a kink there, and the
    // free vibration it starts (amplitude Δv/ω_n) is first order in the speed.
    let e: Vec<f64> = [100.0, 200.0, 400.0]
        .iter()
        .map(|&r| low_speed_error(250.0, r))
        .collect();
    let p1 = (e[1] / e[0]).log2();
    let p2 = (e[2] / e[1]).log2();
    assert!(
        (0.9..1.2).contains(&p1) && (0.9..1.2).contains(&p2),
        "{e:?}: {p1} {p2}"
    );
}

#[test]
fn rigid_limit_separates_at_the_loads_limit_speed() {
    // A train and seat 100 times stiffer than the reference's, well damped: the eccentric
    // roller's force with the dynamic pad force falls to the 50 N margin where the rigid
    // kinetostatics put the limit speed.
    let phase = 115f64.to_radians();
    let k = ks();
    let limit = k.run(phase, 0.1f64.to_radians()).expect("loads").limit;
    let input = DynamicsInput {
        train: TrainStiffness::Given { stiffness: 1e6 },
        train_damping: 0.7,
        spring_masses: 0,
        spring_damping: 0.0,
        seat_stiffness: 1e6,
        seat_damping: 0.7,
        step: 0.1f64.to_radians(),
        tolerance: 1e-4,
        max_revolutions: 10,
        bounce_threshold: 1e-3,
    };
    let dynamics = Dynamics::new(k, input).expect("model");
    let at = dynamics.at(phase).expect("excitation");
    let min_ecc = |rpm: f64| {
        let run = at.run(rpm, &input, 0.3).expect("run");
        run.summary.min_contact.expect("contacts")[1].value
    };
    let (mut lo, mut hi) = (2000.0, 3500.0);
    assert!(min_ecc(lo) > 50.0 && min_ecc(hi) < 50.0);
    for _ in 0..12 {
        let mid = 0.5 * (lo + hi);
        if min_ecc(mid) > 50.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let dyn_limit = 0.5 * (lo + hi);
    let rigid = limit.eccentric.value;
    assert!(
        (dyn_limit - rigid).abs() < 0.005 * rigid,
        "dynamic {dyn_limit} rpm against rigid {rigid} rpm"
    );
}

#[test]
fn pad_response_is_the_linear_part_of_the_forces() {
    // Two loads inputs that differ only in the spring preload: every force differs by the
    // preload step times the pad response.
    let mech = mechanism();
    let a = loads().clone();
    let mut b = a.clone();
    b.valve.spring = SpringCurve::Linear {
        preload: 300.0,
        rate: 30.0,
    };
    let (ka, kb) = (
        Kinetostatics::new(mech, &a).expect("a"),
        Kinetostatics::new(mech, &b).expect("b"),
    );
    let phase = 100f64.to_radians();
    let mut hint = mech.reference_hint();
    for i in 0..72 {
        let th = i as f64 * 5f64.to_radians();
        let s = mech.solve(th, phase, &mut hint).expect("solve");
        let m = mech.motion(th, phase, &s);
        let (fa, fb) = (ka.forces_at(&m, 200.0), kb.forces_at(&m, 200.0));
        let r = ka.pad_response(&m);
        let dp = fb.pad - fa.pad;
        assert!((dp - 50.0).abs() < 1e-9);
        for (x, y, z) in [
            (fa.cam, fb.cam, r.cam),
            (fa.eccentric, fb.eccentric, r.eccentric),
            (fa.rocker, fb.rocker, r.rocker),
            (fa.guide, fb.guide, r.guide),
            (fa.cam_torque, fb.cam_torque, r.cam_torque),
        ] {
            assert!(
                (y - x - dp * z).abs() < 1e-9 * (1.0 + y.abs()),
                "{th}: {x} {y} {z}"
            );
        }
    }
}

#[test]
fn derived_stiffness_is_the_series_of_its_parts() {
    let k = ks();
    let p = derive_train_stiffness(
        &k,
        100f64.to_radians(),
        0.5f64.to_radians(),
        15_000.0,
        20_000.0,
    )
    .expect("stiffness");
    assert_eq!(p.ratios[3], 1.0);
    let c: f64 = p
        .contacts
        .iter()
        .zip(&p.ratios)
        .map(|(k, r)| r * r / k)
        .sum::<f64>()
        + 1.0 / p.rocker
        + p.ratios[2] * p.ratios[2] / p.lever;
    assert!((p.reduced - 1.0 / c).abs() < 1e-9 * p.reduced);
    // The train is softer than its stiffest part and every contact is far stiffer than the
    // rocker (Hertz line contacts of steel: 10⁵ N/mm and more).
    assert!(p.reduced < p.rocker);
    assert!(
        p.contacts.iter().all(|&c| c > 5e4 && c < 5e6),
        "{:?}",
        p.contacts
    );
    // Roark's approach by hand for the pad: 10 mm on a flat (100 mm), 6 mm wide, steel.
    let e = 115_384.615_384_615_4;
    let f = 400.0;
    let r_star = 1.0 / (1.0 / 10.0 + 1.0 / 100.0);
    let a = (4.0 * f * r_star / (PI * 6.0 * e)).sqrt();
    let delta = f / (PI * 6.0 * e) * (2.0 / 3.0 + (20.0 / a).ln() + (200.0 / a).ln());
    let by_hand = f / delta;
    assert!((line_contact_stiffness(f, 6.0, 10.0, 100.0, e) - by_hand).abs() < 1e-6 * by_hand);
}

/// A valve in free flight on its spring (no preload, so its rest is on the geometric seat,
/// where the train at zero lift just touches it) falls onto a damped seat. Closed forms: the
/// impact velocity `−ω_f·A` and time `π/(2ω_f)` of the free harmonic motion about the seat,
/// then the damped SDOF with seat and train springs in parallel, where the seat damper's force
/// jumps from 0 to `c_s·|v|` at the impact. With the contact changes located, all three
/// converge at RK4's fourth order.
#[test]
fn free_flight_impact_and_seat_damper_match_the_closed_forms() {
    let (mass, rate, k_t) = (0.06, 30.0, 4000.0);
    let input = DynamicsInput {
        train: TrainStiffness::Given { stiffness: k_t },
        train_damping: 0.0,
        spring_masses: 0,
        spring_damping: 0.0,
        seat_stiffness: 50_000.0,
        seat_damping: 0.3,
        ..DynamicsInput::default()
    };
    let m = Model::new(&valve(mass, 0.0, rate), 0.0, &input, k_t).expect("model");
    assert_eq!(m.seat_offset, 0.0);
    let exc = Excitation::from_fn(360, |_| (0.0, 0.0, 0.0));
    let x0 = 2.0;
    let w_f = (rate * 1e3 / mass).sqrt();
    let t_imp = 0.5 * PI / w_f;
    let v_imp = -w_f * x0;
    // On the seat: m ẍ + c_s ẋ + (k_s + k + k_t) x = 0 from x = 0, ẋ = v_imp.
    let k_all = (input.seat_stiffness + rate + k_t) * 1e3;
    let w = (k_all / mass).sqrt();
    let zeta = m.seat_damping * 1e3 / (2.0 * (k_all * mass).sqrt());
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let t_seat = 0.5 * PI / wd; // a quarter of a damped period: still pressed on the seat
    let b = v_imp / wd;
    let x = |t: f64| (-zeta * w * t).exp() * b * (wd * t).sin();
    let t_end = t_imp + t_seat;
    let errors = |steps: usize| {
        let omega = 10.0;
        let mut st = Stepper::new(&m, &exc, omega);
        let mut state = vec![x0, 0.0];
        let mut c = st.contacts(&state, 0.0);
        assert_eq!((c.train, c.seat), (false, false), "starts in free flight");
        let dt = t_end / steps as f64;
        let mut impact = None;
        let mut e = st.excitation(0.0);
        for i in 0..steps {
            e = st.advance(i as f64 * dt * omega, dt, &mut state, &mut c, e, |ev| {
                if ev.contact == 1 && ev.closed {
                    impact.get_or_insert((ev.theta / omega, ev.v));
                }
            });
        }
        let (t, v) = impact.expect("the valve meets the seat");
        assert!(
            c.seat && c.train && state[0] < 0.0,
            "on the seat at the end"
        );
        [
            (t - t_imp).abs() / t_imp,
            (v - v_imp).abs() / v_imp.abs(),
            (state[0] - x(t_seat)).abs() / b.abs(),
        ]
    };
    let coarse = errors(400);
    let fine = errors(800);
    for (k, name) in ["impact time", "impact velocity", "position on the seat"]
        .iter()
        .enumerate()
    {
        assert!(fine[k] < 1e-6, "{name}: relative error {:e}", fine[k]);
        let order = (coarse[k] / fine[k]).log2();
        assert!(
            order > 3.5 || fine[k] < 1e-12,
            "{name}: observed order {order:.2} ({:e} → {:e})",
            coarse[k],
            fine[k]
        );
    }
}

/// The reference at phase 100° and the weak-spring variant (80 N + 10 N/mm, bouncing at
/// 2000 rpm): the stated error of a run at the default tolerance bounds its true error,
/// measured against a run at 1e-7 mm; both responses are periodic (judged on the model, the
/// integrator no longer cycles), and the seating velocity agrees to the stated error's order.
#[test]
fn stated_error_bounds_the_true_error() {
    let mut weak = loads().clone();
    weak.valve.spring = SpringCurve::Linear {
        preload: 80.0,
        rate: 10.0,
    };
    let input = DynamicsInput::default();
    let truth = DynamicsInput {
        tolerance: MIN_TOLERANCE,
        ..input
    };
    let phase = 100f64.to_radians();
    for (what, l, rpm) in [
        ("reference", loads(), 2500.0),
        ("weak spring", &weak, 2000.0),
    ] {
        let k = Kinetostatics::new(mechanism(), l).expect("loads");
        let at = Dynamics::new(k, input)
            .expect("model")
            .at(phase)
            .expect("phase");
        let run = at.run(rpm, &input, 0.3).expect("run");
        let reference = at.run(rpm, &truth, 0.3).expect("reference run");
        let err = run
            .lift
            .iter()
            .zip(&reference.lift)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            err <= run.error_estimate && run.error_estimate <= input.tolerance,
            "{what}: true error {err:e} mm, stated {:e}",
            run.error_estimate
        );
        assert!(run.periodic && reference.periodic, "{what}: periodic");
        let seat = |r: &DynamicsRun| r.summary.seating_velocity.expect("seats").value;
        assert!(
            (seat(&run) - seat(&reference)).abs() < 1e-3 * seat(&reference),
            "{what}: seating {} against {} m/s",
            seat(&run),
            seat(&reference)
        );
    }
}

/// A phase's result does not depend on the sweep it is part of: the train stiffness is
/// derived at each phase, and runs are independent of the threads.
#[test]
fn a_phase_gives_one_result_whatever_the_sweep() {
    let dynamics = Dynamics::new(ks(), DynamicsInput::default()).expect("model");
    let alone = DynamicsFamily::compute(&dynamics, &[100.0], &[2500.0], 0.3, 1).expect("alone");
    let swept = DynamicsFamily::compute(&dynamics, &[65.0, 100.0, 140.0], &[2500.0], 0.3, 2)
        .expect("sweep");
    assert_eq!(alone.runs[0][0], swept.runs[1][0]);
    assert_eq!(alone.train_stiffness[0], swept.train_stiffness[1]);
    for (p, k) in swept.phases_deg.iter().zip(&swept.train_stiffness) {
        let own = derive_train_stiffness(
            &ks(),
            p.to_radians(),
            0.1f64.to_radians(),
            15_000.0,
            20_000.0,
        )
        .expect("stiffness");
        assert_eq!(*k, own.reduced, "phase {p}: derived at its own positions");
    }
}

/// The verdict with the documented defaults: the reference passes at 2500 rpm, phase 100°,
/// with the rows' values those of the run; the weak spring fails the bounce and separation
/// rows at 2000 rpm.
#[test]
fn verdict_rows_judge_with_the_documented_defaults() {
    let limits = default_limits(&[2500.0]);
    let (rows, fam) =
        verdict_rows(mechanism(), loads(), None, &limits, &[100.0], 0.3, 1).expect("verdict");
    let names: Vec<&str> = rows.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "dynamics.seating_velocity",
            "dynamics.bounce_height",
            "dynamics.lift_loss",
            "dynamics.separation"
        ]
    );
    let run = &fam.runs[0][0];
    let seat = run.summary.seating_velocity.expect("seats").value;
    assert_eq!(rows[0].value, Some(seat));
    assert!(
        rows.iter().all(|r| r.value.is_some_and(|v| v <= r.limit)),
        "{rows:?}"
    );
    let mut weak = loads().clone();
    weak.valve.spring = SpringCurve::Linear {
        preload: 80.0,
        rate: 10.0,
    };
    let (rows, _) = verdict_rows(
        mechanism(),
        &weak,
        None,
        &default_limits(&[2000.0]),
        &[100.0],
        0.3,
        1,
    )
    .expect("verdict");
    let failed: Vec<&str> = rows
        .iter()
        .filter(|r| r.value.is_some_and(|v| v > r.limit))
        .map(|r| r.name.as_str())
        .collect();
    assert!(
        failed.contains(&"dynamics.bounce_height") && failed.contains(&"dynamics.separation"),
        "{failed:?}"
    );
}
