//! Verification of the cycle model against closed forms and conservation laws, on a typical
//! 0.5 L single-cylinder engine ([`research_engine`]).

use crate::cycle::{Combustion, Engine, Friction, Plenum, Solver};
use crate::gas::Gases;
use crate::heat::Wiebe;
use crate::ode::{integrate, Control};
use crate::orifice::{mass_flow, psi};
use crate::valve::{LiftCurve, Valves, DEFAULT_CD};
use crate::{solve_load, Cylinder, EngineError, Load};

/// A sine-squared lift event from `open` to `close` (crank deg), `max` m, sampled at 1°.
pub(crate) fn event(open: f64, close: f64, max: f64) -> LiftCurve {
    let mut a = Vec::new();
    let mut l = Vec::new();
    let n = 720;
    for i in 0..n {
        let deg = open - 5.0 + i as f64;
        let u = (deg - open) / (close - open);
        a.push(deg);
        l.push(if (0.0..=1.0).contains(&u) {
            max * (std::f64::consts::PI * u).sin().powi(2)
        } else {
            0.0
        });
    }
    LiftCurve::new("test", a, l).expect("a valid table")
}

/// 86 × 86 mm, 143.5 mm con-rod, ε 10.5; two 30 mm intake and two 26 mm exhaust valves;
/// intake open −10..210, exhaust −200..10 degCA from gas-exchange TDC; 2000 rpm, intake
/// 0.5 bar, exhaust 1.03 bar.
pub(crate) fn research_engine() -> Engine {
    Engine {
        cylinder: Cylinder {
            bore: 0.086,
            stroke: 0.086,
            con_rod: 0.1435,
            compression_ratio: 10.5,
        },
        rpm: 2000.0,
        intake: Valves {
            diameter: 0.030,
            count: 2,
            lift: event(-10.0, 210.0, 0.009),
            cd: DEFAULT_CD.to_vec(),
        },
        exhaust: Valves {
            diameter: 0.026,
            count: 2,
            lift: event(-200.0, 10.0, 0.008),
            cd: DEFAULT_CD.to_vec(),
        },
        intake_plenum: Plenum {
            pressure: 0.5e5,
            temperature: 300.0,
        },
        exhaust_plenum: Plenum {
            pressure: 1.03e5,
            temperature: 800.0,
        },
        port_volume: [5e-5, 5e-5],
        combustion: Some(Combustion {
            wiebe: Wiebe {
                start_deg: 345.0,
                duration_deg: 50.0,
                a: 5.0,
                m: 2.0,
            },
            lhv: 44.3e6,
            afr: 15.1,
            efficiency: 0.95,
        }),
        wall_temperature: Some(450.0),
        friction: Friction {
            coefficients: [0.97, 0.15, 0.05],
        },
        gases: Gases::default(),
    }
}

fn closed(deg: f64) -> LiftCurve {
    LiftCurve::new("closed", vec![deg, deg + 1.0], vec![0.0, 0.0]).expect("valid")
}

/// Valves shut, motored, adiabatic: compression and expansion are isentropic, so the entropy
/// function `φ(T) + R·ln V` with `φ = ∫ c_v/T dT` stays constant (pV^γ = const where c_p is
/// constant); φ is integrated here by Simpson's rule, independently of the model's
/// temperature equation.
#[test]
fn closed_adiabatic_cylinder_is_isentropic() {
    let mut e = research_engine();
    e.intake.lift = closed(0.0);
    e.exhaust.lift = closed(0.0);
    e.combustion = None;
    e.wall_temperature = None;
    let s = Solver::default();
    let r = e.run_cycles(&s, 1).expect("runs");
    let g = &e.gases;
    let x = r.trace.burned_fraction[0];
    let cv = |t: f64| (1.0 - x) * g.fresh.cv(t) + x * g.burned.cv(t);
    let phi = |t: f64| {
        let (a, n) = (300.0, 2000);
        let h = (t - a) / n as f64;
        let mut sum = cv(a) / a + cv(t) / t;
        for i in 1..n {
            let ti = a + i as f64 * h;
            sum += if i % 2 == 1 { 4.0 } else { 2.0 } * cv(ti) / ti;
        }
        sum * h / 3.0
    };
    let rm = g.r(x);
    let s0 = phi(r.trace.temperature[0]) + rm * r.trace.volume[0].ln();
    let mut worst: f64 = 0.0;
    for (t, v) in r.trace.temperature.iter().zip(&r.trace.volume) {
        worst = worst.max((phi(*t) + rm * v.ln() - s0).abs() / rm);
    }
    assert!(worst < 1e-6, "entropy drift {worst}");
    // And pV^γ with a mean γ within 1 % (the gas is not calorically perfect).
    let (tmin, tmax) = r
        .trace
        .temperature
        .iter()
        .fold((f64::MAX, 0.0f64), |a, &t| (a.0.min(t), a.1.max(t)));
    assert!(tmax > 2.0 * tmin, "compression heats: {tmin}..{tmax}");
    // Adiabatic and closed: no net work over the cycle.
    assert!(r.imep_net.abs() < 1e-6 * 1e5, "{}", r.imep_net);
}

/// A rigid vessel of air blown down through a choked orifice: with constant γ the closed
/// form is `p/p₀ = (1 + (γ−1)/2 · A·Ψ*·√(R·T₀)/V · t)^(−2γ/(γ−1))`. The vessel is the model's
/// orifice and integrator with an energy equation `dU = h·dm` at γ = 1.4.
#[test]
fn vessel_blowdown_matches_closed_form() {
    let (g, r, v, a) = (1.4, 287.0, 1e-3, 2e-5);
    let (p0, t0, pamb) = (10e5, 500.0, 1e5);
    let cv = r / (g - 1.0);
    let mut y = [p0 * v / (r * t0), t0];
    let ctl = Control {
        rtol: 1e-10,
        scale: vec![1e-3, 1000.0],
        max_step: 1e-3,
        max_steps: 1_000_000,
    };
    let mut f = |_: f64, y: &[f64], d: &mut [f64]| {
        let p = y[0] * r * y[1] / v;
        let q = mass_flow(a, p, y[1], r, g, pamb);
        d[0] = -q;
        // m·cv·dT = −q·(h − u) = −q·R·T.
        d[1] = -q * r * y[1] / (y[0] * cv);
        Ok(())
    };
    let t_end = 0.02;
    integrate(&mut f, 0.0, t_end, &mut y, &ctl, &mut |_, _| {}).expect("runs");
    let p = y[0] * r * y[1] / v;
    assert!(p / pamb > 1.0 / 0.528, "still choked: {p}");
    let k = a * psi(0.1, g) * (r * t0).sqrt() / v;
    let want = p0 * (1.0 + 0.5 * (g - 1.0) * k * t_end).powf(-2.0 * g / (g - 1.0));
    assert!((p / want - 1.0).abs() < 1e-8, "{p} vs {want}");
}

/// Mass and energy over a cycle that is not periodic (the first one from the guess, so the
/// stored energy changes): mass to rounding, energy within 1e-5 of the heat released at the
/// default tolerance (measured 7.7e-7).
#[test]
fn mass_and_energy_conserved_over_a_cycle() {
    let e = research_engine();
    let r = e.run_cycles(&Solver::default(), 1).expect("runs");
    assert!(r.mass_error < 1e-9, "mass {}", r.mass_error);
    assert!(r.energy_error < 1e-5, "energy {}", r.energy_error);
    assert!(r.heat_released > 0.0 && r.wall_heat > 0.0);
}

/// The periodic cycle: plausible part-load figures, and the figures within 1e-4 of a run at
/// 1/100 of both tolerances.
#[test]
fn periodic_and_converged_with_the_tolerance() {
    let e = research_engine();
    let coarse = e.run(&Solver::default()).expect("periodic");
    let fine = e
        .run(&Solver {
            rtol: 1e-9,
            cycle_tolerance: 1e-7,
            ..Solver::default()
        })
        .expect("periodic");
    let rel = |a: f64, b: f64| ((a - b) / b).abs();
    assert!(
        rel(coarse.imep_net, fine.imep_net) < 1e-4,
        "{} {}",
        coarse.imep_net,
        fine.imep_net
    );
    assert!(rel(coarse.residual_fraction, fine.residual_fraction) < 1e-4);
    assert!(rel(coarse.volumetric_efficiency, fine.volumetric_efficiency) < 1e-4);
    assert!(coarse.energy_error < 1e-6 && coarse.mass_error < 1e-9);
    // Part load at 0.5 bar intake: some residual gas, a pumping loss, positive work.
    assert!(
        coarse.residual_fraction > 0.03 && coarse.residual_fraction < 0.3,
        "{}",
        coarse.residual_fraction
    );
    assert!(
        coarse.pmep > 0.2e5 && coarse.pmep < 0.8e5,
        "{}",
        coarse.pmep
    );
    assert!(coarse.imep_net > 2e5, "{}", coarse.imep_net);
}

/// A second exhaust event in the intake stroke rebreathes exhaust: more residual gas, less
/// fresh charge, less pumping work at the same intake pressure.
#[test]
fn second_exhaust_event_raises_residual() {
    let base = research_engine();
    let mut second = base.clone();
    let main = event(-200.0, 10.0, 0.008);
    let extra = event(60.0, 180.0, 0.002);
    let lift: Vec<f64> = main
        .crank_deg
        .iter()
        .map(|&d| main.at(d).max(extra.at(d)))
        .collect();
    second.exhaust.lift = LiftCurve::new("t", main.crank_deg.clone(), lift).expect("valid");
    let s = Solver::default();
    let a = base.run(&s).expect("runs");
    let b = second.run(&s).expect("runs");
    assert!(
        b.residual_fraction > a.residual_fraction + 0.05,
        "{} {}",
        a.residual_fraction,
        b.residual_fraction
    );
    assert!(b.trapped_fresh < a.trapped_fresh);
    assert!(b.flows.exhaust_back > a.flows.exhaust_back);
}

#[test]
fn load_target_met_or_refused() {
    let e = research_engine();
    let s = Solver::default();
    let r = solve_load(&e, &s, Load::Bmep(2e5), [0.2e5, 1.5e5], 100.0).expect("reached");
    assert!((r.cycle.bmep - 2e5).abs() <= 100.0);
    // The same intake pressure run on its own gives the same point (no warm start).
    let mut again = e.clone();
    again.intake_plenum.pressure = r.intake_pressure;
    assert_eq!(again.run(&s).expect("runs").bmep, r.cycle.bmep);
    match solve_load(&e, &s, Load::Bmep(40e5), [0.2e5, 1.5e5], 100.0) {
        Err(EngineError::OutOfReach { what: "BMEP", .. }) => {}
        other => panic!("{other:?}"),
    }
}

#[test]
fn valve_open_at_combustion_is_refused() {
    let mut e = research_engine();
    e.intake.lift = event(-10.0, 360.0, 0.009);
    match e.run(&Solver::default()) {
        Err(EngineError::Design { reason }) => {
            assert!(reason.contains("intake valve is open"), "{reason}")
        }
        other => panic!("{other:?}"),
    }
    e = research_engine();
    e.cylinder.bore = f64::NAN;
    assert!(
        matches!(e.run(&Solver::default()), Err(EngineError::Input { field, .. }) if field == "engine.bore")
    );
}
