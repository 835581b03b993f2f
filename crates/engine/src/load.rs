//! A load target met by the intake plenum pressure: a bracketed one-dimensional root solve
//! (the Illinois variant of regula falsi) on the periodic cycle's BMEP or net IMEP.

use crate::cycle::{CycleResult, Engine, Solver};
use crate::EngineError;

/// The quantity a load target sets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Load {
    /// Brake mean effective pressure, Pa.
    Bmep(f64),
    /// Net indicated mean effective pressure, Pa.
    Imep(f64),
}

impl Load {
    fn name(&self) -> &'static str {
        match self {
            Load::Bmep(_) => "BMEP",
            Load::Imep(_) => "IMEP",
        }
    }
    fn target(&self) -> f64 {
        match self {
            Load::Bmep(v) | Load::Imep(v) => *v,
        }
    }
    fn of(&self, r: &CycleResult) -> f64 {
        match self {
            Load::Bmep(_) => r.bmep,
            Load::Imep(_) => r.imep_net,
        }
    }
}

/// The operating point that meets a load target.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadResult {
    /// The intake plenum pressure found, Pa.
    pub intake_pressure: f64,
    /// The periodic cycle there.
    pub cycle: CycleResult,
    /// Periodic cycles evaluated.
    pub evaluations: usize,
}

/// The intake pressure within `range` (Pa) at which `load` is met within `tol` (Pa).
///
/// # Tolerance
///
/// Stops when `|quantity − target| ≤ tol`; the quantity itself carries the cycle's own error
/// ([`Engine::run`]), so `tol` below about 1e-4 of the target asks for more than the cycle
/// gives.
///
/// # Errors
///
/// [`EngineError::OutOfReach`] when the target lies outside what the ends of `range` give,
/// [`EngineError::NotPeriodic`] style failures of a cycle, [`EngineError::Input`] for a bad
/// range or tolerance, and [`EngineError::Integration`] after 60 iterations without
/// convergence.
pub fn solve_load(
    engine: &Engine,
    solver: &Solver,
    load: Load,
    range: [f64; 2],
    tol: f64,
) -> Result<LoadResult, EngineError> {
    if !(range[0].is_finite() && range[1].is_finite() && range[0] > 0.0 && range[1] > range[0]) {
        return Err(EngineError::Input {
            field: "engine.load.pressure_range".into(),
            reason: format!("{range:?} Pa: needs 0 < low < high"),
        });
    }
    if !(tol.is_finite() && tol > 0.0) {
        return Err(EngineError::Input {
            field: "engine.load.tolerance".into(),
            reason: format!("{tol:?} Pa: must be positive"),
        });
    }
    let target = load.target();
    let eval = |p: f64| -> Result<(f64, CycleResult), EngineError> {
        let mut e = engine.clone();
        e.intake_plenum.pressure = p;
        let r = e.run(solver)?;
        Ok((load.of(&r) - target, r))
    };

    let (mut a, mut b) = (range[0], range[1]);
    let (mut fa, ra) = eval(a)?;
    let (mut fb, rb) = eval(b)?;
    if fa.abs() <= tol {
        return Ok(LoadResult {
            intake_pressure: a,
            cycle: ra,
            evaluations: 2,
        });
    }
    if fb.abs() <= tol {
        return Ok(LoadResult {
            intake_pressure: b,
            cycle: rb,
            evaluations: 2,
        });
    }
    if fa.signum() == fb.signum() {
        return Err(EngineError::OutOfReach {
            what: load.name(),
            target_bar: target / 1e5,
            pressure_bar: [a / 1e5, b / 1e5],
            reached_bar: [(fa + target) / 1e5, (fb + target) / 1e5],
        });
    }
    let mut side = 0;
    for evaluations in 3..63 {
        let c = (a * fb - b * fa) / (fb - fa);
        let (fc, rc) = eval(c)?;
        if fc.abs() <= tol {
            return Ok(LoadResult {
                intake_pressure: c,
                cycle: rc,
                evaluations,
            });
        }
        if fc.signum() == fb.signum() {
            b = c;
            fb = fc;
            if side == -1 {
                fa /= 2.0;
            }
            side = -1;
        } else {
            a = c;
            fa = fc;
            if side == 1 {
                fb /= 2.0;
            }
            side = 1;
        }
    }
    Err(EngineError::Integration {
        crank_deg: f64::NAN,
        reason: format!(
            "{} target {} bar: no convergence in 60 iterations",
            load.name(),
            target / 1e5
        ),
    })
}
