//! A 0-D gas-exchange model of one cylinder (docs/engine.md): slider-crank volume, valves as
//! compressible isentropic orifices, plenums, a well-mixed buffer per port for backflow,
//! fresh charge and burned gas with temperature-dependent properties, Wiebe heat release,
//! Woschni wall heat, cycles repeated until periodic; trapped mass, residual gas, volumetric
//! efficiency and mean effective pressures per operating point, and a load target met by the
//! intake pressure.
//!
//! The engine knows nothing about cams: valve lifts come in as lift against crank angle
//! ([`LiftCurve`]), crank angles in degrees from gas-exchange TDC (firing TDC at 360°).

pub mod crank;
pub mod cycle;
mod error;
pub mod gas;
pub mod heat;
pub mod load;
pub mod ode;
pub mod orifice;
pub mod sweep;
pub mod valve;

pub use crank::Cylinder;
pub use cycle::{Combustion, CycleResult, Engine, Friction, Plenum, Solver, Trace, ValveFlows};
pub use error::EngineError;
pub use gas::Gases;
pub use heat::Wiebe;
pub use load::{solve_load, Load, LoadResult};
pub use sweep::{run_all, window, OperatingPoint, Window};
pub use valve::{LiftCurve, Valves, DEFAULT_CD};

#[cfg(test)]
mod tests;
