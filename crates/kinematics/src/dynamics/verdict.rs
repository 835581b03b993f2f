//! The dynamics verdict of a design at its speeds: the rows `hvvt check` holds the dynamics to,
//! with the documented defaults (docs/dynamics.md, "Defaults") where the spec gives no
//! `[dynamics]` section.

use super::{limit_rows, Dynamics, DynamicsFamily, DynamicsInput};
use crate::limits::{DynamicsLimits, LimitRow};
use crate::loads::{Kinetostatics, LoadsInput};
use crate::{KinematicsError, Mechanism, Swept};

/// Default largest seating velocity, m/s.
pub const DEFAULT_SEATING_VELOCITY: f64 = 1.0;
/// Default largest bounce height above the seat after seating, mm.
pub const DEFAULT_BOUNCE_HEIGHT: f64 = 0.05;
/// Default largest lift loss at the maximum, mm.
pub const DEFAULT_LIFT_LOSS: f64 = 0.3;
/// Default longest separation during the event, cam degrees.
pub const DEFAULT_SEPARATION: f64 = 0.0;

/// The documented default limits at `speeds_rpm` (cam rpm).
pub fn default_limits(speeds_rpm: &[f64]) -> DynamicsLimits {
    DynamicsLimits {
        seating_velocity: DEFAULT_SEATING_VELOCITY,
        bounce_height: DEFAULT_BOUNCE_HEIGHT,
        lift_loss: DEFAULT_LIFT_LOSS,
        separation: DEFAULT_SEPARATION,
        speeds_rpm: speeds_rpm.to_vec(),
    }
}

/// The dynamics rows of `hvvt check` for `mech` at every phase of `phases_deg` (degrees) and
/// every speed of `limits`, with the model `input` — [`DynamicsInput::default`]
/// (docs/dynamics.md, "Defaults for a verdict") where the spec gives none — and the masses and
/// spring of `loads`; `threshold` (mm) is the duration threshold; on up to `threads` threads.
/// The same rows [`crate::limits::Evaluation::add_dynamics`] adds to an evaluation, for a
/// caller that has no `[dynamics]` section to read.
///
/// # Errors
///
/// An invalid loads or dynamics input, a failed solve or run.
pub fn verdict_rows(
    mech: &Mechanism,
    loads: &LoadsInput,
    input: Option<&DynamicsInput>,
    limits: &DynamicsLimits,
    phases_deg: &[f64],
    threshold: f64,
    threads: usize,
) -> Result<(Vec<LimitRow>, DynamicsFamily), KinematicsError> {
    let ks = Kinetostatics::new(mech, loads)?;
    let dynamics = Dynamics::new(ks, input.copied().unwrap_or_default())?;
    let fam = DynamicsFamily::compute(
        &dynamics,
        phases_deg,
        &limits.speeds_rpm,
        threshold,
        threads,
    )?;
    let rows = limit_rows(&fam, limits, Swept::of(mech).noun());
    Ok((rows, fam))
}
