//! Valve-train dynamics at speed (docs/dynamics.md): a lumped-mass model driven by the
//! kinematic valve lift through an elastic, damped, one-sided train contact; the valve spring
//! as a chain of masses with its surge modes; an elastic, damped, one-sided seat. Integrated
//! over cam angle at constant speed with fixed-step RK4 until periodic, the step halved until
//! the lift is within the tolerance asked.
//!
//! The figures of a periodic revolution: lift loss at the maximum, the timing shift at the
//! duration threshold, separation intervals, seating velocity, bounce count and height, the
//! spring's surge amplitude, and the contact forces of the cam, eccentric and rocker roller
//! recovered from the dynamic pad force through the rigid kinetostatics of [`crate::loads`].
//!
//! What it leaves out (docs/dynamics.md, "Limits of the model"): the train's own inertia is
//! rigid (its kinematic inertia loads are in the contact forces, not a degree of freedom), a
//! separation inside the train (cam, eccentric or rocker roller) is reported but not followed,
//! the spring's coils do not clash, and the camshaft turns at constant speed.

mod family;
mod input;
mod model;
mod run;
mod stepper;
mod stiffness;
#[cfg(test)]
mod tests;
mod verdict;

pub use family::{limit_rows, DynamicsFamily};
pub use input::{
    DynamicsInput, TrainStiffness, MAX_REVOLUTIONS, MAX_SPRING_MASSES, MAX_STIFFNESS,
    MIN_STIFFNESS, MIN_TOLERANCE,
};
pub use model::{Contacts, Excitation, Model, StateForces};
pub use run::{integrate_revolution, simulate, DynamicsRun, DynamicsSummary, Interval, MAX_STEPS};
pub use stiffness::{derive_train_stiffness, line_contact_stiffness, StiffnessParts};
pub use verdict::{
    default_limits, verdict_rows, DEFAULT_BOUNCE_HEIGHT, DEFAULT_LIFT_LOSS,
    DEFAULT_SEATING_VELOCITY, DEFAULT_SEPARATION,
};

use crate::loads::Kinetostatics;
use crate::KinematicsError;

/// The dynamics of one mechanism with its loads and dynamics input: the input checked once,
/// runs at any phase and speed. A derived train stiffness is derived at each phase from that
/// phase's own positions ([`Dynamics::at`]), so a phase's result never depends on which other
/// phases are run.
#[derive(Clone, Debug)]
pub struct Dynamics<'a> {
    ks: Kinetostatics<'a>,
    input: DynamicsInput,
    /// The model at the given train stiffness, or at 1 N/mm to be replaced per phase: its
    /// masses, spring and seat do not depend on the phase.
    base: Model,
}

/// The model of one phase: its excitation, its train stiffness and the model built on it.
#[derive(Clone, Debug)]
pub struct PhaseDynamics {
    /// The phase (or control angle), radians.
    pub phase: f64,
    /// The kinematic excitation at the phase.
    pub excitation: Excitation,
    /// The model with the phase's train stiffness.
    pub model: Model,
    /// How the train stiffness was derived at this phase (`None` when given).
    pub stiffness: Option<StiffnessParts>,
}

impl PhaseDynamics {
    /// The periodic revolution at `rpm` (cam rpm), with `threshold` (mm) for the timing
    /// figures.
    ///
    /// # Errors
    ///
    /// As [`simulate`].
    pub fn run(
        &self,
        rpm: f64,
        input: &DynamicsInput,
        threshold: f64,
    ) -> Result<DynamicsRun, KinematicsError> {
        simulate(&self.model, &self.excitation, rpm, input, threshold)
    }
}

impl<'a> Dynamics<'a> {
    /// Checks the input and resolves what does not depend on the phase.
    ///
    /// # Errors
    ///
    /// An invalid loads or dynamics input.
    pub fn new(
        ks: Kinetostatics<'a>,
        input: DynamicsInput,
    ) -> Result<Dynamics<'a>, KinematicsError> {
        input.validate()?;
        let k = match input.train {
            TrainStiffness::Given { stiffness } => stiffness,
            TrainStiffness::Derived { .. } => input::MIN_STIFFNESS,
        };
        let l = &ks.mechanism().layout;
        let g = ks.input().gravity.map_or(0.0, |g| g.dot(l.valve_direction));
        let base = Model::new(&ks.input().valve, g, &input, k)?;
        Ok(Dynamics { ks, input, base })
    }

    /// The dynamics input.
    pub fn input(&self) -> &DynamicsInput {
        &self.input
    }

    /// The valve spring's fixed–fixed surge frequencies, Hz ([`Model::surge_frequencies`]; they
    /// do not depend on the phase).
    pub fn surge_frequencies(&self) -> Vec<f64> {
        self.base.surge_frequencies()
    }

    /// The excitation at `phase` (radians).
    ///
    /// # Errors
    ///
    /// A failed contact solve.
    pub fn excitation(&self, phase: f64) -> Result<Excitation, KinematicsError> {
        Excitation::kinematic(&self.ks, phase, self.input.step)
    }

    /// The model at `phase` (radians): the excitation and the train stiffness, given or
    /// derived at this phase's largest kinematic lift.
    ///
    /// # Errors
    ///
    /// A failed contact solve; a train stiffness that cannot be derived.
    pub fn at(&self, phase: f64) -> Result<PhaseDynamics, KinematicsError> {
        let excitation = self.excitation(phase)?;
        let (model, stiffness) = match self.input.train {
            TrainStiffness::Given { .. } => (self.base.clone(), None),
            TrainStiffness::Derived { rocker, lever } => {
                let parts =
                    derive_train_stiffness(&self.ks, phase, self.input.step, rocker, lever)?;
                (self.base.with_train_stiffness(parts.reduced)?, Some(parts))
            }
        };
        Ok(PhaseDynamics {
            phase,
            excitation,
            model,
            stiffness,
        })
    }

    /// The periodic revolution at `phase` (radians) and `rpm` (cam rpm), with `threshold` (mm)
    /// for the timing figures.
    ///
    /// # Errors
    ///
    /// As [`Dynamics::at`] and [`simulate`].
    pub fn run(
        &self,
        phase: f64,
        rpm: f64,
        threshold: f64,
    ) -> Result<DynamicsRun, KinematicsError> {
        self.at(phase)?.run(rpm, &self.input, threshold)
    }
}
