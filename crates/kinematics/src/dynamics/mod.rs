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

pub use family::{limit_rows, DynamicsFamily};
pub use input::{
    DynamicsInput, TrainStiffness, MAX_REVOLUTIONS, MAX_SPRING_MASSES, MAX_STIFFNESS,
    MIN_STIFFNESS, MIN_TOLERANCE,
};
pub use model::{Contacts, Excitation, Model, StateForces};
pub use run::{integrate_revolution, simulate, DynamicsRun, DynamicsSummary, Interval, MAX_STEPS};
pub use stiffness::{derive_train_stiffness, line_contact_stiffness, StiffnessParts};

use crate::loads::Kinetostatics;
use crate::KinematicsError;

/// The dynamics of one mechanism with its loads and dynamics input: the model resolved once,
/// runs at any phase and speed.
#[derive(Clone, Debug)]
pub struct Dynamics<'a> {
    ks: Kinetostatics<'a>,
    input: DynamicsInput,
    model: Model,
    stiffness: Option<StiffnessParts>,
}

impl<'a> Dynamics<'a> {
    /// Resolves the model: the train stiffness as given, or derived at `reference_phase`
    /// (radians) from the contacts and the rocker and lever stiffness.
    ///
    /// # Errors
    ///
    /// An invalid loads or dynamics input; a failed solve while deriving the stiffness.
    pub fn new(
        ks: Kinetostatics<'a>,
        input: DynamicsInput,
        reference_phase: f64,
    ) -> Result<Dynamics<'a>, KinematicsError> {
        input.validate()?;
        let (k, stiffness) = match input.train {
            input::TrainStiffness::Given { stiffness } => (stiffness, None),
            input::TrainStiffness::Derived { rocker, lever } => {
                let parts =
                    derive_train_stiffness(&ks, reference_phase, input.step, rocker, lever)?;
                (parts.reduced, Some(parts))
            }
        };
        let l = &ks.mechanism().layout;
        let g = ks.input().gravity.map_or(0.0, |g| g.dot(l.valve_direction));
        let model = Model::new(&ks.input().valve, g, &input, k)?;
        Ok(Dynamics {
            ks,
            input,
            model,
            stiffness,
        })
    }

    /// The resolved model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The dynamics input.
    pub fn input(&self) -> &DynamicsInput {
        &self.input
    }

    /// How the train stiffness was derived (`None` when given).
    pub fn stiffness(&self) -> Option<&StiffnessParts> {
        self.stiffness.as_ref()
    }

    /// The excitation at `phase` (radians).
    ///
    /// # Errors
    ///
    /// A failed contact solve.
    pub fn excitation(&self, phase: f64) -> Result<Excitation, KinematicsError> {
        Excitation::kinematic(&self.ks, phase, self.input.step)
    }

    /// The periodic revolution at `phase` (radians) and `rpm` (cam rpm), with `threshold` (mm)
    /// for the timing figures.
    ///
    /// # Errors
    ///
    /// As [`Dynamics::excitation`] and [`simulate`].
    pub fn run(
        &self,
        phase: f64,
        rpm: f64,
        threshold: f64,
    ) -> Result<DynamicsRun, KinematicsError> {
        simulate(
            &self.model,
            &self.excitation(phase)?,
            rpm,
            &self.input,
            threshold,
        )
    }
}
