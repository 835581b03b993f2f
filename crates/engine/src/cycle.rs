//! The cylinder over one four-stroke cycle and the cycles repeated until periodic.
//!
//! The control volumes: the cylinder (fresh and burned mass, temperature) and one port per
//! side, a well-mixed volume at its plenum's pressure with a fixed mass (its volume filled
//! at the plenum state). Gas leaving the cylinder through a valve mixes into that side's
//! port and displaces port gas into the plenum; gas entering the cylinder comes from the port
//! at the port's composition and temperature, the port being refilled from the plenum. So
//! burned gas pushed back into the intake port returns first, and fresh charge blown through
//! into the exhaust port comes back when the exhaust flow reverses: backflow and rebreathed
//! exhaust count with their composition.
//!
//! Energy of the cylinder with sensible internal energies `U = m_f·u_f(T) + m_b·u_b(T)`:
//! `dU/dθ = Σ h_in·dm_in − h·dm_out + dQ_c − dQ_w − p·dV`, solved for dT/dθ. Integrated in
//! crank angle by [`crate::ode`] from the trapping angle (the start of combustion, or
//! [`MOTORED_TRAP_DEG`]) over 720°, and repeated from the end state until two successive
//! cycles' start states differ by less than the cycle tolerance.

use crate::crank::Cylinder;
use crate::error::check;
use crate::gas::{Gases, T_RANGE};
use crate::heat::{woschni_h, Wiebe};
use crate::ode::{integrate, Control};
use crate::orifice::mass_flow;
use crate::valve::Valves;
use crate::EngineError;

/// Where a motored cycle counts its trapped charge, crank degrees from gas-exchange TDC
/// (30° before firing TDC).
pub const MOTORED_TRAP_DEG: f64 = 330.0;
/// Most cycles [`Solver::max_cycles`] may ask for.
pub const MAX_CYCLES: usize = 200;

/// A plenum: a reservoir at fixed pressure and temperature.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plenum {
    /// Pressure, Pa.
    pub pressure: f64,
    /// Temperature, K.
    pub temperature: f64,
}

/// Fuel and heat release.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Combustion {
    /// The burn: start, duration, Wiebe parameters.
    pub wiebe: Wiebe,
    /// Lower heating value of the fuel, J/kg.
    pub lhv: f64,
    /// Stoichiometric air–fuel ratio (the mixture is stoichiometric: the fuel is the fresh
    /// charge's mass over `1 + afr`).
    pub afr: f64,
    /// Combustion efficiency: the share of the fuel's heat released.
    pub efficiency: f64,
}

/// Total friction mean effective pressure `c₀ + c₁·(n/1000) + c₂·(n/1000)²`, bar, n in rpm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Friction {
    /// Coefficients `[c₀, c₁, c₂]`, bar.
    pub coefficients: [f64; 3],
}

impl Friction {
    /// FMEP at `rpm`, Pa.
    pub fn fmep(&self, rpm: f64) -> f64 {
        let n = rpm / 1000.0;
        let c = self.coefficients;
        1e5 * (c[0] + c[1] * n + c[2] * n * n)
    }
}

/// One cylinder and what surrounds it.
#[derive(Clone, Debug, PartialEq)]
pub struct Engine {
    /// Geometry.
    pub cylinder: Cylinder,
    /// Crankshaft speed, rpm.
    pub rpm: f64,
    /// The intake valves.
    pub intake: Valves,
    /// The exhaust valves.
    pub exhaust: Valves,
    /// Intake plenum (fresh charge).
    pub intake_plenum: Plenum,
    /// Exhaust plenum (burned gas).
    pub exhaust_plenum: Plenum,
    /// Port volumes `[intake, exhaust]`, m³ (the buffer of backflow, [`crate::cycle`]).
    pub port_volume: [f64; 2],
    /// Heat release; `None`: motored.
    pub combustion: Option<Combustion>,
    /// Wall temperature for Woschni's heat transfer, K; `None`: adiabatic walls.
    pub wall_temperature: Option<f64>,
    /// Friction, for BMEP.
    pub friction: Friction,
    /// The gas properties.
    pub gases: Gases,
}

/// Integration settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solver {
    /// Relative local error per step ([`crate::ode::integrate`]).
    pub rtol: f64,
    /// Periodicity: the largest relative change of the start state (masses against the
    /// reference mass, temperatures, port states) between two cycles.
    pub cycle_tolerance: f64,
    /// Most cycles.
    pub max_cycles: usize,
    /// Largest step, crank degrees.
    pub max_step_deg: f64,
}

impl Default for Solver {
    fn default() -> Self {
        Solver {
            rtol: 1e-7,
            cycle_tolerance: 1e-5,
            max_cycles: 60,
            max_step_deg: 2.0,
        }
    }
}

/// Traces of the periodic cycle at the integrator's accepted steps.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    /// Crank angle, degrees from gas-exchange TDC, increasing (from the trapping angle over
    /// 720°).
    pub crank_deg: Vec<f64>,
    /// Cylinder volume, m³.
    pub volume: Vec<f64>,
    /// Cylinder pressure, Pa.
    pub pressure: Vec<f64>,
    /// Cylinder temperature, K.
    pub temperature: Vec<f64>,
    /// Burned-gas mass fraction in the cylinder.
    pub burned_fraction: Vec<f64>,
    /// Mass flow through the intake valves, kg/s, positive into the cylinder.
    pub intake_flow: Vec<f64>,
    /// Mass flow through the exhaust valves, kg/s, positive out of the cylinder.
    pub exhaust_flow: Vec<f64>,
}

/// What one operating point gives (the periodic cycle).
#[derive(Clone, Debug, PartialEq)]
pub struct CycleResult {
    /// Mass in the cylinder at trapping (both valves closed), kg.
    pub trapped_mass: f64,
    /// Fresh charge in it, kg.
    pub trapped_fresh: f64,
    /// Residual (burned) gas mass fraction at trapping.
    pub residual_fraction: f64,
    /// Trapped fresh charge over the intake plenum's density times the displacement.
    pub volumetric_efficiency: f64,
    /// Net mass through the intake valves per cycle over the same reference.
    pub delivery_ratio: f64,
    /// Gross IMEP (compression and expansion strokes), Pa.
    pub imep_gross: f64,
    /// Net IMEP (the whole cycle), Pa.
    pub imep_net: f64,
    /// Pumping mean effective pressure, `imep_gross − imep_net`, Pa (positive: work spent).
    pub pmep: f64,
    /// Friction mean effective pressure, Pa.
    pub fmep: f64,
    /// Brake mean effective pressure `imep_net − fmep`, Pa.
    pub bmep: f64,
    /// Largest cylinder pressure, Pa, and its crank angle (deg).
    pub peak_pressure: (f64, f64),
    /// Masses per cycle through the valves, kg: intake in, intake backflow, exhaust out,
    /// exhaust backflow (rebreathed), fresh charge lost through the exhaust valves.
    pub flows: ValveFlows,
    /// Heat released, J per cycle.
    pub heat_released: f64,
    /// Heat to the walls, J per cycle.
    pub wall_heat: f64,
    /// Mass conservation over the last cycle: |Δm − Σ valve flows| over the reference mass.
    pub mass_error: f64,
    /// Energy conservation over the last cycle: |ΔU + ΔH_ports − (boundary enthalpy + Q_c −
    /// Q_w − W)| over the heat released (or the reference mass × 1 MJ/kg when motored).
    pub energy_error: f64,
    /// Cycles run until periodic.
    pub cycles: usize,
    /// Integrator steps of the last cycle.
    pub steps: usize,
    /// The periodic cycle's traces.
    pub trace: Trace,
}

/// Masses through the valves over one cycle, kg.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ValveFlows {
    /// Into the cylinder through the intake valves.
    pub intake_in: f64,
    /// Back out through the intake valves.
    pub intake_back: f64,
    /// Out through the exhaust valves.
    pub exhaust_out: f64,
    /// Back in through the exhaust valves (rebreathed).
    pub exhaust_back: f64,
    /// Fresh charge leaving through the exhaust valves.
    pub fresh_lost: f64,
}

// State layout.
const MF: usize = 0;
const MB: usize = 1;
const TT: usize = 2;
const IB: usize = 3;
const IH: usize = 4;
const EB: usize = 5;
const EH: usize = 6;
const W: usize = 7;
const QW: usize = 8;
const QC: usize = 9;
const EBD: usize = 10;
const I_IN: usize = 11;
const I_OUT: usize = 12;
const E_OUT: usize = 13;
const E_IN: usize = 14;
const F_LOST: usize = 15;
const N: usize = 16;

/// What one cycle holds fixed: the trapped reference state and the crank angles where the
/// heat terms switch.
struct CycleRef {
    trap_deg: f64,
    fresh0: f64,
    p_r: f64,
    v_r: f64,
    t_r: f64,
    gamma_r: f64,
    /// First valve opening after trapping (ends Woschni's combustion term).
    first_open_deg: f64,
}

/// Flow rates at one state, kg/s: intake (+ in), exhaust (+ out).
struct Rates {
    intake: f64,
    exhaust: f64,
}

impl Engine {
    /// Checks every input.
    ///
    /// # Errors
    ///
    /// [`EngineError::Input`] naming the field.
    pub fn validate(&self) -> Result<(), EngineError> {
        self.cylinder.validate()?;
        check("engine.speed", self.rpm, 100.0, 20_000.0, "rpm")?;
        self.intake.validate("engine.intake")?;
        self.exhaust.validate("engine.exhaust")?;
        for (f, p) in [
            ("engine.intake_plenum", &self.intake_plenum),
            ("engine.exhaust_plenum", &self.exhaust_plenum),
        ] {
            check(&format!("{f}.pressure"), p.pressure, 5e3, 1e7, "Pa")?;
            check(
                &format!("{f}.temperature"),
                p.temperature,
                250.0,
                1500.0,
                "K",
            )?;
        }
        for (f, v) in [
            ("engine.intake.port_volume", self.port_volume[0]),
            ("engine.exhaust.port_volume", self.port_volume[1]),
        ] {
            check(f, v, 1e-8, 0.1, "m³")?;
        }
        if let Some(c) = &self.combustion {
            check(
                "engine.combustion.start",
                c.wiebe.start_deg,
                180.0,
                540.0,
                "deg",
            )?;
            check(
                "engine.combustion.duration",
                c.wiebe.duration_deg,
                5.0,
                180.0,
                "deg",
            )?;
            check("engine.combustion.wiebe_a", c.wiebe.a, 0.5, 20.0, "")?;
            check("engine.combustion.wiebe_m", c.wiebe.m, 0.0, 10.0, "")?;
            check("engine.combustion.lhv", c.lhv, 1e6, 1.5e8, "J/kg")?;
            check("engine.combustion.afr", c.afr, 1.0, 100.0, "")?;
            check("engine.combustion.efficiency", c.efficiency, 0.0, 1.0, "")?;
        }
        if let Some(t) = self.wall_temperature {
            check("engine.wall_temperature", t, 250.0, 1200.0, "K")?;
        }
        for c in self.friction.coefficients {
            check("engine.friction", c, -10.0, 10.0, "bar")?;
        }
        Ok(())
    }

    /// The trapping angle: the start of combustion, or [`MOTORED_TRAP_DEG`].
    pub fn trap_deg(&self) -> f64 {
        self.combustion
            .map_or(MOTORED_TRAP_DEG, |c| c.wiebe.start_deg)
    }

    /// The reference mass: intake-plenum density times the displacement, kg.
    pub fn reference_mass(&self) -> f64 {
        let p = &self.intake_plenum;
        p.pressure / (self.gases.fresh.r * p.temperature) * self.cylinder.displacement()
    }

    fn port_mass(&self, side: usize) -> f64 {
        let (p, x) = self.plenum(side);
        p.pressure * self.port_volume[side] / (self.gases.r(x) * p.temperature)
    }

    fn plenum(&self, side: usize) -> (&Plenum, f64) {
        if side == 0 {
            (&self.intake_plenum, 0.0)
        } else {
            (&self.exhaust_plenum, 1.0)
        }
    }

    /// Refuses a design whose valves are open where the charge must be trapped: at the
    /// trapping angle and over the combustion.
    fn check_trapping(&self) -> Result<(), EngineError> {
        let from = self.trap_deg();
        let to = from + self.combustion.map_or(0.0, |c| c.wiebe.duration_deg);
        let n = ((to - from) / 0.25).ceil().max(1.0) as usize;
        for i in 0..=n {
            let deg = from + (to - from) * i as f64 / n as f64;
            for (name, v) in [("intake", &self.intake), ("exhaust", &self.exhaust)] {
                if v.area(deg) > 0.0 {
                    return Err(EngineError::Design {
                        reason: format!(
                            "the {name} valve is open at crank {deg:.2}° ATDC ({:.4} mm), \
                             where the charge must be trapped (from the {} at {from:.1}° to \
                             {to:.1}°): close it before then, or start combustion later",
                            v.lift.at(deg) * 1e3,
                            if self.combustion.is_some() {
                                "start of combustion"
                            } else {
                                "trapping angle"
                            },
                        ),
                    });
                }
            }
        }
        Ok(())
    }

    /// The first start state: plenum states in the ports; in the cylinder a charge of 90 %
    /// of the reference mass with 10 % burned gas, compressed from the intake temperature.
    fn first_state(&self) -> Vec<f64> {
        let mut y = vec![0.0; N];
        let m = 0.9 * self.reference_mass();
        y[MF] = 0.9 * m;
        y[MB] = 0.1 * m;
        let (v_trap, _) = self.cylinder.volume(self.trap_deg());
        let (v_bdc, _) = self.cylinder.volume(180.0);
        y[TT] = (self.intake_plenum.temperature * (v_bdc / v_trap).powf(0.35)).min(1500.0);
        for side in 0..2 {
            let (p, x) = self.plenum(side);
            let mp = self.port_mass(side);
            y[IB + 2 * side] = x * mp;
            y[IH + 2 * side] = mp * self.gases.h(x, p.temperature);
        }
        y
    }

    fn cycle_ref(&self, y: &[f64]) -> CycleRef {
        let trap = self.trap_deg();
        let m = y[MF] + y[MB];
        let x = y[MB] / m;
        let (v, _) = self.cylinder.volume(trap);
        let mut first_open = trap + 720.0;
        let mut deg = trap;
        while deg < trap + 720.0 {
            if self.intake.area(deg) > 0.0 || self.exhaust.area(deg) > 0.0 {
                first_open = deg;
                break;
            }
            deg += 0.05;
        }
        CycleRef {
            trap_deg: trap,
            fresh0: y[MF],
            p_r: m * self.gases.r(x) * y[TT] / v,
            v_r: v,
            t_r: y[TT],
            gamma_r: self.gases.gamma(x, y[TT]),
            first_open_deg: first_open,
        }
    }

    /// Port temperature and burned fraction of side `side` in state `y`.
    fn port(&self, side: usize, y: &[f64], deg: f64) -> Result<(f64, f64), EngineError> {
        let mp = self.port_mass(side);
        let x = (y[IB + 2 * side] / mp).clamp(0.0, 1.0);
        let h = y[IH + 2 * side] / mp;
        let hint = self.plenum(side).0.temperature;
        let t = self.gases.t_of_h(x, h, hint).map_err(|e| match e {
            EngineError::Integration { reason, .. } => EngineError::Integration {
                crank_deg: deg,
                reason,
            },
            other => other,
        })?;
        Ok((t, x))
    }

    /// The right-hand side: d/dθ of the state, per crank degree.
    fn rhs(&self, r: &CycleRef, deg: f64, y: &[f64], d: &mut [f64]) -> Result<Rates, EngineError> {
        let g = &self.gases;
        let (mf, mb, t) = (y[MF], y[MB], y[TT]);
        let m = mf + mb;
        if !(m > 0.0 && (T_RANGE[0]..=T_RANGE[1]).contains(&t)) {
            return Err(EngineError::Integration {
                crank_deg: deg,
                reason: format!(
                    "cylinder state left the model's range (mass {m:.3e} kg, {t:.1} K; the \
                     property fits hold over {}..{} K)",
                    T_RANGE[0], T_RANGE[1]
                ),
            });
        }
        let x = (mb / m).clamp(0.0, 1.0);
        let (v, dv) = self.cylinder.volume(deg);
        let p = m * g.r(x) * t / v;
        let dt = 1.0 / (6.0 * self.rpm); // s per crank degree
        d.iter_mut().for_each(|v| *v = 0.0);
        let mut dmf = 0.0;
        let mut dmb = 0.0;
        let mut enthalpy_in = 0.0;
        let h_cyl = g.h(x, t);
        let mut rates = [0.0; 2];
        let mut any_open = false;
        for side in 0..2 {
            let valves = if side == 0 {
                &self.intake
            } else {
                &self.exhaust
            };
            let area = valves.area(deg);
            if area <= 0.0 {
                continue;
            }
            any_open = true;
            let (pl, xp) = self.plenum(side);
            let (tp, xport) = self.port(side, y, deg)?;
            let mp = self.port_mass(side);
            let hp = y[IH + 2 * side] / mp;
            let (ib, ih) = (IB + 2 * side, IH + 2 * side);
            if p < pl.pressure {
                let q = mass_flow(area, pl.pressure, tp, g.r(xport), g.gamma(xport, tp), p) * dt;
                dmf += q * (1.0 - xport);
                dmb += q * xport;
                enthalpy_in += q * hp;
                d[ib] += q * (xp - xport);
                let h_pl = g.h(xp, pl.temperature);
                d[ih] += q * (h_pl - hp);
                d[EBD] += q * h_pl;
                rates[side] = q / dt;
                d[if side == 0 { I_IN } else { E_IN }] += q;
            } else {
                let q = mass_flow(area, p, t, g.r(x), g.gamma(x, t), pl.pressure) * dt;
                dmf -= q * (1.0 - x);
                dmb -= q * x;
                enthalpy_in -= q * h_cyl;
                d[ib] += q * (x - xport);
                d[ih] += q * (h_cyl - hp);
                d[EBD] -= q * hp;
                rates[side] = -q / dt;
                d[if side == 0 { I_OUT } else { E_OUT }] += q;
                if side == 1 {
                    d[F_LOST] += q * (1.0 - x);
                }
            }
        }
        let mut qc = 0.0;
        if let Some(c) = &self.combustion {
            let (_, rate) = c.wiebe.fraction(deg);
            if rate > 0.0 {
                let burn = r.fresh0 * rate;
                dmf -= burn;
                dmb += burn;
                qc = c.efficiency * burn / (1.0 + c.afr) * c.lhv;
            }
        }
        let mut qw = 0.0;
        if let Some(tw) = self.wall_temperature {
            let sp = self.cylinder.mean_piston_speed(self.rpm);
            let c1 = if any_open { 6.18 } else { 2.28 };
            let mut w = c1 * sp;
            if self.combustion.is_some() && deg >= r.trap_deg && deg < r.first_open_deg {
                let p_mot = r.p_r * (r.v_r / v).powf(r.gamma_r);
                w += 3.24e-3 * self.cylinder.displacement() * r.t_r / (r.p_r * r.v_r) * (p - p_mot);
            }
            let h = woschni_h(self.cylinder.bore, p, t, w);
            qw = h * self.cylinder.wall_area(v) * (t - tw) * dt;
        }
        let work = p * dv;
        let du = enthalpy_in + qc - qw - work;
        let cv = mf.max(0.0) * g.fresh.cv(t) + mb.max(0.0) * g.burned.cv(t);
        d[MF] = dmf;
        d[MB] = dmb;
        d[TT] = (du - g.fresh.u(t) * dmf - g.burned.u(t) * dmb) / cv;
        d[W] = work;
        d[QW] = qw;
        d[QC] = qc;
        Ok(Rates {
            intake: rates[0],
            exhaust: -rates[1],
        })
    }

    /// Internal energy of the cylinder plus the enthalpy of the ports, J.
    fn stored_energy(&self, y: &[f64]) -> f64 {
        let g = &self.gases;
        y[MF] * g.fresh.u(y[TT]) + y[MB] * g.burned.u(y[TT]) + y[IH] + y[EH]
    }

    /// Runs one cycle from `y` (the start state at the trapping angle), in place; returns the
    /// steps and the pumping work (J, over the exhaust and intake strokes) and fills `trace`.
    fn one_cycle(
        &self,
        s: &Solver,
        y: &mut [f64],
        trace: Option<&mut Trace>,
    ) -> Result<(usize, f64), EngineError> {
        let r = self.cycle_ref(y);
        let m_ref = self.reference_mass();
        let scale = {
            let h = 1e6 * m_ref;
            let mut sc = vec![h; N];
            for i in [MF, MB, I_IN, I_OUT, E_OUT, E_IN, F_LOST] {
                sc[i] = m_ref;
            }
            sc[TT] = 1000.0;
            sc[IB] = self.port_mass(0);
            sc[EB] = self.port_mass(1);
            sc[IH] = self.port_mass(0) * 3e5;
            sc[EH] = self.port_mass(1) * 3e5;
            sc
        };
        let ctl = Control {
            rtol: s.rtol,
            scale,
            max_step: s.max_step_deg,
            max_steps: 2_000_000,
        };
        y[W..N].iter_mut().for_each(|q| *q = 0.0);
        let from = r.trap_deg;
        let mut cuts = vec![from, from + 720.0, 540.0, 900.0, r.first_open_deg];
        if let Some(c) = &self.combustion {
            cuts.push(from + c.wiebe.duration_deg);
        }
        cuts.retain(|&c| c >= from && c <= from + 720.0);
        cuts.sort_by(f64::total_cmp);
        cuts.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        let mut states: Vec<(f64, Vec<f64>)> = Vec::new();
        let keep = trace.is_some();
        if keep {
            states.push((from, y.to_vec()));
        }
        let mut f = |deg: f64, y: &[f64], d: &mut [f64]| self.rhs(&r, deg, y, d).map(|_| ());
        let mut steps = 0;
        let mut w_at = Vec::new();
        for seg in cuts.windows(2) {
            steps += integrate(&mut f, seg[0], seg[1], y, &ctl, &mut |deg, y| {
                if keep {
                    states.push((deg, y.to_vec()));
                }
            })?;
            w_at.push((seg[1], y[W]));
        }
        if let Some(tr) = trace {
            let mut d = vec![0.0; N];
            for (deg, st) in &states {
                let rates = self.rhs(&r, *deg, st, &mut d)?;
                let m = st[MF] + st[MB];
                let x = st[MB] / m;
                let (v, _) = self.cylinder.volume(*deg);
                tr.crank_deg.push(*deg);
                tr.volume.push(v);
                tr.pressure.push(m * self.gases.r(x) * st[TT] / v);
                tr.temperature.push(st[TT]);
                tr.burned_fraction.push(x);
                tr.intake_flow.push(rates.intake);
                tr.exhaust_flow.push(rates.exhaust);
            }
        }
        // Work of the pumping loop: between 540° and 900° (exhaust and intake strokes).
        let w_at_deg = |deg: f64| {
            w_at.iter()
                .find(|(a, _)| (a - deg).abs() < 1e-9)
                .map(|p| p.1)
        };
        let pump = match (w_at_deg(540.0), w_at_deg(900.0)) {
            (Some(a), Some(b)) => b - a,
            _ => f64::NAN,
        };
        Ok((steps, pump))
    }

    /// The periodic cycle of this operating point.
    ///
    /// # Tolerance
    ///
    /// Each step's local error is within `solver.rtol` ([`crate::ode::integrate`]); the start
    /// states of the last two cycles differ by less than `solver.cycle_tolerance` (relative,
    /// masses against [`Engine::reference_mass`]). The crate's tests measure what these give:
    /// mass conserved to rounding and energy within 1e-5 of the heat released over a cycle at
    /// the default tolerances, and IMEP,
    /// residual fraction and volumetric efficiency within 1e-4 (relative) of a run at 1/100
    /// of both tolerances.
    ///
    /// # Errors
    ///
    /// Invalid inputs ([`EngineError::Input`]), a valve open where the charge must be
    /// trapped ([`EngineError::Design`]), an integration failure, or no periodic state within
    /// `solver.max_cycles` ([`EngineError::NotPeriodic`]).
    pub fn run(&self, solver: &Solver) -> Result<CycleResult, EngineError> {
        self.validate()?;
        check("engine.rtol", solver.rtol, 1e-12, 1e-3, "")?;
        check(
            "engine.cycle_tolerance",
            solver.cycle_tolerance,
            1e-10,
            1e-2,
            "",
        )?;
        check("engine.max_step", solver.max_step_deg, 0.01, 10.0, "deg")?;
        if !(2..=MAX_CYCLES).contains(&solver.max_cycles) {
            return Err(EngineError::Input {
                field: "engine.max_cycles".into(),
                reason: format!("{}: must lie in 2..={MAX_CYCLES}", solver.max_cycles),
            });
        }
        self.check_trapping()?;
        let mut y = self.first_state();
        let mut change = f64::INFINITY;
        for cycle in 1..=solver.max_cycles {
            let start = y.clone();
            let mut trace = Trace::default();
            let (steps, pump) = self.one_cycle(solver, &mut y, Some(&mut trace))?;
            change = self.change(&start, &y);
            if change < solver.cycle_tolerance && cycle >= 2 {
                return Ok(self.result(&start, &y, cycle, (steps, pump), trace));
            }
        }
        Err(EngineError::NotPeriodic {
            cycles: solver.max_cycles,
            change,
            tolerance: solver.cycle_tolerance,
        })
    }

    /// Runs `cycles` cycles from the first guess without asking for periodicity (for the
    /// conservation tests on a cycle that is not periodic).
    ///
    /// # Errors
    ///
    /// As [`Engine::run`].
    pub fn run_cycles(&self, solver: &Solver, cycles: usize) -> Result<CycleResult, EngineError> {
        self.validate()?;
        self.check_trapping()?;
        let mut y = self.first_state();
        let mut out = None;
        for c in 1..=cycles.max(1) {
            let start = y.clone();
            let mut trace = Trace::default();
            let work = self.one_cycle(solver, &mut y, Some(&mut trace))?;
            out = Some(self.result(&start, &y, c, work, trace));
        }
        out.ok_or_else(|| EngineError::Input {
            field: "cycles".into(),
            reason: "at least one".into(),
        })
    }

    fn change(&self, a: &[f64], b: &[f64]) -> f64 {
        let m_ref = self.reference_mass();
        let mut c: f64 = 0.0;
        c = c.max((a[MF] - b[MF]).abs() / m_ref);
        c = c.max((a[MB] - b[MB]).abs() / m_ref);
        c = c.max((a[TT] - b[TT]).abs() / a[TT]);
        for side in 0..2 {
            let mp = self.port_mass(side);
            c = c.max((a[IB + 2 * side] - b[IB + 2 * side]).abs() / mp);
            c = c.max((a[IH + 2 * side] - b[IH + 2 * side]).abs() / (mp * 3e5));
        }
        c
    }

    fn result(
        &self,
        start: &[f64],
        end: &[f64],
        cycles: usize,
        (steps, pump): (usize, f64),
        trace: Trace,
    ) -> CycleResult {
        let vd = self.cylinder.displacement();
        let m_ref = self.reference_mass();
        let m = start[MF] + start[MB];
        let imep_net = end[W] / vd;
        let pmep = -pump / vd;
        let imep_gross = imep_net + pmep;
        let fmep = self.friction.fmep(self.rpm);
        let flows = ValveFlows {
            intake_in: end[I_IN],
            intake_back: end[I_OUT],
            exhaust_out: end[E_OUT],
            exhaust_back: end[E_IN],
            fresh_lost: end[F_LOST],
        };
        let dm = end[MF] + end[MB] - m;
        let net = flows.intake_in - flows.intake_back - flows.exhaust_out + flows.exhaust_back;
        let de = self.stored_energy(end) - self.stored_energy(start);
        let balance = end[EBD] + end[QC] - end[QW] - end[W];
        let e_scale = if end[QC] > 0.0 { end[QC] } else { 1e6 * m_ref };
        let (mut pk, mut pk_at) = (0.0, 0.0);
        for (p, a) in trace.pressure.iter().zip(&trace.crank_deg) {
            if *p > pk {
                pk = *p;
                pk_at = *a;
            }
        }
        CycleResult {
            trapped_mass: m,
            trapped_fresh: start[MF],
            residual_fraction: start[MB] / m,
            volumetric_efficiency: start[MF] / m_ref,
            delivery_ratio: (flows.intake_in - flows.intake_back) / m_ref,
            imep_gross,
            imep_net,
            pmep,
            fmep,
            bmep: imep_net - fmep,
            peak_pressure: (pk, pk_at),
            flows,
            heat_released: end[QC],
            wall_heat: end[QW],
            mass_error: (dm - net).abs() / m_ref,
            energy_error: (de - balance).abs() / e_scale,
            cycles,
            steps,
            trace,
        }
    }
}
