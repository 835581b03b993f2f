//! What the dynamics model needs beyond the loads input: train stiffness and damping, the
//! spring chain, the seat, and the integration settings (docs/dynamics.md).

use crate::KinematicsError;

/// The stiffness of the valve train between the kinematic excitation and the valve, reduced
/// to the valve axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TrainStiffness {
    /// Given as one number, N/mm at the valve.
    Given {
        /// N/mm.
        stiffness: f64,
    },
    /// Derived: Hertz line-contact stiffness at the four contacts in series with the rocker's
    /// and the lever's bending stiffness, each reduced to the valve by the squared force ratio
    /// of the rigid kinetostatics (docs/dynamics.md, "Train stiffness").
    Derived {
        /// Rocker (finger follower) bending stiffness at the pad, along the valve axis, N/mm.
        rocker: f64,
        /// Intermediate lever bending stiffness at the rocker roller, along the working-curve
        /// normal, N/mm.
        lever: f64,
    },
}

/// The dynamics input (docs/dynamics.md, docs/spec.md, "`[dynamics]`").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicsInput {
    /// Train stiffness.
    pub train: TrainStiffness,
    /// Damping ratio of the train on the valve mass, `c = 2ζ√(k·m_v)`.
    pub train_damping: f64,
    /// Masses of the valve-spring chain (0: a massless spring with a third of its mass on the
    /// valve, as the rigid loads model).
    pub spring_masses: usize,
    /// Damping ratio of each spring segment on its mass.
    pub spring_damping: f64,
    /// Valve seat stiffness, N/mm.
    pub seat_stiffness: f64,
    /// Damping ratio of the seat on the valve mass.
    pub seat_damping: f64,
    /// Output and excitation grid step in cam angle, radians (must divide the revolution).
    pub step: f64,
    /// Accuracy asked of the valve lift, mm: the step-halving estimate and the periodicity
    /// residual must both fall below it.
    pub tolerance: f64,
    /// Most revolutions integrated to reach the periodic response.
    pub max_revolutions: usize,
    /// Height the valve must rise above its seat to count as a bounce, mm.
    pub bounce_threshold: f64,
}

/// Most spring-chain masses.
pub const MAX_SPRING_MASSES: usize = 32;
/// Most revolutions.
pub const MAX_REVOLUTIONS: usize = 100;
/// Smallest accuracy asked, mm.
pub const MIN_TOLERANCE: f64 = 1e-7;
/// The smallest stiffness accepted, N/mm: below it the seat or train sinks by the preload's
/// hundreds of millimetres, nothing of a valve train.
pub const MIN_STIFFNESS: f64 = 1.0;
/// The largest stiffness accepted, N/mm: far beyond any valve train, and small enough that the
/// step the stability rule asks for stays within the work bound at ordinary speeds.
pub const MAX_STIFFNESS: f64 = 1e7;

impl Default for DynamicsInput {
    fn default() -> DynamicsInput {
        DynamicsInput {
            train: TrainStiffness::Derived {
                rocker: 15_000.0,
                lever: 20_000.0,
            },
            train_damping: 0.05,
            spring_masses: 8,
            spring_damping: 0.05,
            seat_stiffness: 50_000.0,
            seat_damping: 0.3,
            step: 0.1f64.to_radians(),
            tolerance: 1e-3,
            max_revolutions: 20,
            bounce_threshold: 0.01,
        }
    }
}

fn bad(field: &str, reason: String) -> KinematicsError {
    KinematicsError::Dynamics {
        field: field.to_string(),
        reason,
    }
}

fn stiffness(field: &str, v: f64) -> Result<(), KinematicsError> {
    if v.is_finite() && (MIN_STIFFNESS..=MAX_STIFFNESS).contains(&v) {
        Ok(())
    } else {
        Err(bad(
            field,
            format!("must lie in [{MIN_STIFFNESS}, {MAX_STIFFNESS:e}] N/mm, got {v}"),
        ))
    }
}

fn ratio(field: &str, v: f64) -> Result<(), KinematicsError> {
    if v.is_finite() && (0.0..=10.0).contains(&v) {
        Ok(())
    } else {
        Err(bad(
            field,
            format!("must be a damping ratio from 0 to 10, got {v}"),
        ))
    }
}

impl DynamicsInput {
    /// Checks every field against its bound.
    ///
    /// # Errors
    ///
    /// [`KinematicsError::Dynamics`] naming the field (`dynamics.seat_stiffness`, …) and why.
    pub fn validate(&self) -> Result<(), KinematicsError> {
        match self.train {
            TrainStiffness::Given { stiffness: k } => stiffness("dynamics.train_stiffness", k)?,
            TrainStiffness::Derived { rocker, lever } => {
                stiffness("dynamics.rocker_stiffness", rocker)?;
                stiffness("dynamics.lever_stiffness", lever)?;
            }
        }
        ratio("dynamics.train_damping", self.train_damping)?;
        ratio("dynamics.spring_damping", self.spring_damping)?;
        ratio("dynamics.seat_damping", self.seat_damping)?;
        stiffness("dynamics.seat_stiffness", self.seat_stiffness)?;
        if self.spring_masses > MAX_SPRING_MASSES {
            return Err(bad(
                "dynamics.spring_masses",
                format!(
                    "at most {MAX_SPRING_MASSES} masses, got {}",
                    self.spring_masses
                ),
            ));
        }
        let n_f = std::f64::consts::TAU / self.step;
        let n = n_f.round();
        if !(self.step > 0.0) || (n_f - n).abs() > 1e-9 * n_f || !(36.0..=36_000.0).contains(&n) {
            return Err(bad(
                "dynamics.step",
                format!(
                    "{}° must divide 360° into 36 to 36000 steps",
                    self.step.to_degrees()
                ),
            ));
        }
        if !(self.tolerance.is_finite() && self.tolerance >= MIN_TOLERANCE && self.tolerance <= 1.0)
        {
            return Err(bad(
                "dynamics.tolerance",
                format!(
                    "must lie in [{MIN_TOLERANCE:e}, 1] mm, got {}",
                    self.tolerance
                ),
            ));
        }
        if !(2..=MAX_REVOLUTIONS).contains(&self.max_revolutions) {
            return Err(bad(
                "dynamics.max_revolutions",
                format!(
                    "must lie in 2..={MAX_REVOLUTIONS}, got {}",
                    self.max_revolutions
                ),
            ));
        }
        if !(self.bounce_threshold.is_finite() && (0.0..=1.0).contains(&self.bounce_threshold)) {
            return Err(bad(
                "dynamics.bounce_threshold",
                format!("must lie in [0, 1] mm, got {}", self.bounce_threshold),
            ));
        }
        Ok(())
    }
}
