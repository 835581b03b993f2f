//! The `[dynamics]` section of the spec (docs/dynamics.md, docs/spec.md, "`[dynamics]`"): the
//! train, spring-chain and seat parameters, the integration settings, the speed range and the
//! limits `hvvt check` holds the dynamics to; raw fields, located errors, and the conversion
//! into the library's [`DynamicsInput`] and [`DynamicsLimits`].

// Field by field, with units, in docs/spec.md; the raw structs mirror it one to one.
#![allow(missing_docs)]

use crate::spec::{Loaded, SpecError};
use crate::spec_loads::speed_range;
use hvvt_kinematics::dynamics::{DynamicsInput, TrainStiffness};
use hvvt_kinematics::limits::DynamicsLimits;
use hvvt_kinematics::KinematicsError;
use serde::Deserialize;

/// Default largest bounce height, mm.
pub use hvvt_kinematics::dynamics::DEFAULT_BOUNCE_HEIGHT;
/// Default largest lift loss at the maximum, mm.
pub use hvvt_kinematics::dynamics::DEFAULT_LIFT_LOSS;
/// Default largest seating velocity, m/s (the library's, docs/dynamics.md).
pub use hvvt_kinematics::dynamics::DEFAULT_SEATING_VELOCITY;

/// `[dynamics]`: every field optional (defaults in docs/spec.md).
#[derive(Debug, Deserialize, Clone, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DynamicsSpec {
    /// N/mm at the valve; without it the stiffness is derived.
    pub train_stiffness: Option<f64>,
    pub rocker_stiffness: Option<f64>,
    pub lever_stiffness: Option<f64>,
    pub train_damping: Option<f64>,
    pub spring_masses: Option<i64>,
    pub spring_damping: Option<f64>,
    pub seat_stiffness: Option<f64>,
    pub seat_damping: Option<f64>,
    /// Degrees.
    pub step: Option<f64>,
    /// mm.
    pub tolerance: Option<f64>,
    pub max_revolutions: Option<i64>,
    /// mm.
    pub bounce_threshold: Option<f64>,
    /// `[from, to]` cam rpm; default `loads.speed`.
    #[serde(default, deserialize_with = "crate::bounds::xy_opt")]
    pub speed: Option<[f64; 2]>,
    pub speed_step: Option<f64>,
    #[serde(default)]
    pub limits: DynamicsLimitsSpec,
}

/// `[dynamics.limits]`.
#[derive(Debug, Deserialize, Clone, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DynamicsLimitsSpec {
    /// m/s.
    pub seating_velocity: Option<f64>,
    /// mm.
    pub bounce_height: Option<f64>,
    /// mm.
    pub lift_loss: Option<f64>,
    /// Longest separation, cam degrees.
    pub separation: Option<f64>,
}

/// The resolved `[dynamics]`.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedDynamics {
    /// What the model needs.
    pub input: DynamicsInput,
    /// The limits and the speeds they are checked over.
    pub limits: DynamicsLimits,
}

fn count(v: i64, lo: i64, hi: usize) -> Result<usize, String> {
    if v >= lo && v <= hi as i64 {
        Ok(v as usize)
    } else {
        Err(format!("{v}: must lie in {lo}..={hi}"))
    }
}

impl Loaded {
    /// The `[dynamics]` section resolved (its defaults where the section is absent but the
    /// command asks for dynamics), with the speeds from `loads_speeds` unless it gives its own.
    ///
    /// # Errors
    ///
    /// The first field out of range, located as `file:line:column: dynamics.…: why`.
    pub fn dynamics(&self, loads_speeds: &[f64]) -> Result<ResolvedDynamics, SpecError> {
        let empty = DynamicsSpec::default();
        let d = self.spec.dynamics.as_ref().unwrap_or(&empty);
        let def = DynamicsInput::default();
        let (def_rocker, def_lever) = match def.train {
            TrainStiffness::Derived { rocker, lever } => (rocker, lever),
            TrainStiffness::Given { .. } => (15_000.0, 20_000.0),
        };
        let train = match d.train_stiffness {
            Some(k) => {
                for (f, given) in [
                    ("dynamics.rocker_stiffness", d.rocker_stiffness.is_some()),
                    ("dynamics.lever_stiffness", d.lever_stiffness.is_some()),
                ] {
                    if given {
                        return Err(self.error(
                            f,
                            "does not apply with dynamics.train_stiffness given (give the train's \
                             stiffness, or the rocker's and the lever's for a derived one)",
                        ));
                    }
                }
                TrainStiffness::Given { stiffness: k }
            }
            None => TrainStiffness::Derived {
                rocker: d.rocker_stiffness.unwrap_or(def_rocker),
                lever: d.lever_stiffness.unwrap_or(def_lever),
            },
        };
        let spring_masses = match d.spring_masses {
            Some(n) => count(n, 0, hvvt_kinematics::dynamics::MAX_SPRING_MASSES)
                .map_err(|e| self.error("dynamics.spring_masses", e))?,
            None => def.spring_masses,
        };
        let max_revolutions = match d.max_revolutions {
            Some(n) => count(n, 2, hvvt_kinematics::dynamics::MAX_REVOLUTIONS)
                .map_err(|e| self.error("dynamics.max_revolutions", e))?,
            None => def.max_revolutions,
        };
        let step_deg = d.step.unwrap_or(def.step.to_degrees());
        if !crate::bounds::step_ok(step_deg, crate::bounds::MAX_SIMULATION_STEP_DEG) {
            return Err(self.error(
                "dynamics.step",
                format!(
                    "{step_deg:?}°: must divide 360° and lie in [{}°, {}°]",
                    crate::bounds::MIN_STEP_DEG,
                    crate::bounds::MAX_SIMULATION_STEP_DEG
                ),
            ));
        }
        let input = DynamicsInput {
            train,
            train_damping: d.train_damping.unwrap_or(def.train_damping),
            spring_masses,
            spring_damping: d.spring_damping.unwrap_or(def.spring_damping),
            seat_stiffness: d.seat_stiffness.unwrap_or(def.seat_stiffness),
            seat_damping: d.seat_damping.unwrap_or(def.seat_damping),
            step: step_deg.to_radians(),
            tolerance: d.tolerance.unwrap_or(def.tolerance),
            max_revolutions,
            bounce_threshold: d.bounce_threshold.unwrap_or(def.bounce_threshold),
        };
        input.validate().map_err(|e| self.dynamics_error(e))?;
        let speeds = match d.speed {
            Some(r) => {
                let step = d
                    .speed_step
                    .unwrap_or(crate::spec_loads::DEFAULT_SPEED_STEP);
                if !(step.is_finite() && step > 0.0) {
                    return Err(self.error(
                        "dynamics.speed_step",
                        format!("{step} rpm must be positive"),
                    ));
                }
                let v =
                    speed_range(r[0], r[1], step).map_err(|e| self.error("dynamics.speed", e))?;
                if v.len() > MAX_DYNAMICS_SPEEDS {
                    return Err(self.error(
                        "dynamics.speed",
                        format!(
                            "{} speeds: at most {MAX_DYNAMICS_SPEEDS} (each is a periodic integration)",
                            v.len()
                        ),
                    ));
                }
                v
            }
            None => {
                if d.speed_step.is_some() {
                    return Err(self.error(
                        "dynamics.speed_step",
                        "needs dynamics.speed = [from, to] beside it",
                    ));
                }
                loads_speeds.to_vec()
            }
        };
        if speeds.iter().any(|&s| !(s > 0.0 && s <= MAX_DYNAMICS_RPM)) {
            return Err(self.error(
                if d.speed.is_some() {
                    "dynamics.speed"
                } else {
                    "loads.speed"
                },
                format!(
                    "the dynamics needs cam speeds in (0, {MAX_DYNAMICS_RPM}] rpm (0 rpm has no \
                     periodic response)"
                ),
            ));
        }
        let l = &d.limits;
        let nonneg = |f: &str, v: f64, unit: &str| {
            if v.is_finite() && v >= 0.0 {
                Ok(v)
            } else {
                Err(self.error(f, format!("{v:?}{unit}: must be a finite bound ≥ 0")))
            }
        };
        let limits = DynamicsLimits {
            seating_velocity: nonneg(
                "dynamics.limits.seating_velocity",
                l.seating_velocity.unwrap_or(DEFAULT_SEATING_VELOCITY),
                " m/s",
            )?,
            bounce_height: nonneg(
                "dynamics.limits.bounce_height",
                l.bounce_height.unwrap_or(DEFAULT_BOUNCE_HEIGHT),
                " mm",
            )?,
            lift_loss: nonneg(
                "dynamics.limits.lift_loss",
                l.lift_loss.unwrap_or(DEFAULT_LIFT_LOSS),
                " mm",
            )?,
            separation: nonneg(
                "dynamics.limits.separation",
                l.separation
                    .unwrap_or(hvvt_kinematics::dynamics::DEFAULT_SEPARATION),
                "°",
            )?,
            speeds_rpm: speeds,
        };
        Ok(ResolvedDynamics { input, limits })
    }

    /// `[dynamics]` checked when the spec is read: it needs `[loads]`, and every field its
    /// range.
    ///
    /// # Errors
    ///
    /// The first field out of range, located.
    pub fn validate_dynamics(&self) -> Result<(), SpecError> {
        if self.spec.dynamics.is_none() {
            return Ok(());
        }
        let Some(l) = &self.spec.loads else {
            return Err(self.error(
                "dynamics",
                "needs a [loads] section (masses, spring, contact widths: docs/spec.md)",
            ));
        };
        // The loads speeds as the fallback: their own errors are the loads section's.
        let speeds = speed_range(
            l.speed[0],
            l.speed[1],
            l.speed_step
                .unwrap_or(crate::spec_loads::DEFAULT_SPEED_STEP),
        )
        .unwrap_or_default();
        self.dynamics(&speeds).map(|_| ())
    }

    /// A library dynamics error, located at its field.
    pub fn dynamics_error(&self, e: KinematicsError) -> SpecError {
        match e {
            KinematicsError::Dynamics { field, reason } => self.error(&field, reason),
            other => SpecError {
                message: format!("{}: {other}", self.path.display()),
            },
        }
    }
}

/// Highest cam speed of the dynamics, rpm (60 000 engine rpm: beyond any valve train).
pub const MAX_DYNAMICS_RPM: f64 = 30_000.0;
/// Most speeds of one dynamics sweep.
pub const MAX_DYNAMICS_SPEEDS: usize = 100;
