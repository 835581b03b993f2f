//! The one error type of the engine crate.

use std::fmt;

/// What went wrong in an engine run.
#[derive(Clone, Debug, PartialEq)]
pub enum EngineError {
    /// An input is out of range.
    Input {
        /// The field, as a dotted path, e.g. `engine.bore`.
        field: String,
        /// Why.
        reason: String,
    },
    /// The integration could not meet its tolerance (step size underflow, a state that left
    /// the range of the property fits).
    Integration {
        /// Crank angle, degrees from gas-exchange TDC.
        crank_deg: f64,
        /// Why.
        reason: String,
    },
    /// The cycles did not become periodic within the cycle bound.
    NotPeriodic {
        /// Cycles run.
        cycles: usize,
        /// The last cycle-to-cycle change (the largest relative change of the criterion).
        change: f64,
        /// The tolerance asked for.
        tolerance: f64,
    },
    /// The design cannot trap a charge: a valve is open while the cylinder must be closed.
    Design {
        /// Why, in the words of the design, with what to change.
        reason: String,
    },
    /// A load target that no intake pressure in the allowed range reaches.
    OutOfReach {
        /// The target quantity, e.g. "BMEP".
        what: &'static str,
        /// The target, bar.
        target_bar: f64,
        /// The range of intake pressures tried, bar.
        pressure_bar: [f64; 2],
        /// The quantity at those pressures, bar.
        reached_bar: [f64; 2],
    },
}

impl fmt::Display for EngineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EngineError::Input { field, reason } => write!(f, "{field}: {reason}"),
            EngineError::Integration { crank_deg, reason } => {
                write!(f, "engine cycle at crank {crank_deg:.3}° ATDC: {reason}")
            }
            EngineError::NotPeriodic {
                cycles,
                change,
                tolerance,
            } => write!(
                f,
                "engine cycle not periodic after {cycles} cycles: last change {change:.3e} \
                 against the tolerance {tolerance:.1e} (raise engine.max_cycles or the \
                 tolerance)"
            ),
            EngineError::Design { reason } => write!(f, "{reason}"),
            EngineError::OutOfReach {
                what,
                target_bar,
                pressure_bar,
                reached_bar,
            } => write!(
                f,
                "{what} {target_bar} bar out of reach: intake pressures {:.3}..{:.3} bar give \
                 {what} {:.3}..{:.3} bar (change the target, the speed or the valve timing)",
                pressure_bar[0], pressure_bar[1], reached_bar[0], reached_bar[1]
            ),
        }
    }
}

impl std::error::Error for EngineError {}

/// `Err(Input)` unless `v` is finite and within `[lo, hi]`.
pub(crate) fn check(field: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<(), EngineError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(EngineError::Input {
            field: field.to_string(),
            reason: format!("{v:?} {unit}: must lie in [{lo}, {hi}] {unit}"),
        })
    }
}
