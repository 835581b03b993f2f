//! Rigid kinetostatics of the valve train (docs/loads.md): at each position the valve, rocker and
//! lever equations solved in that order for the pad force, N3, N1, N2 and the guide reaction,
//! with springs, inertia and gravity; drive torques of both shafts; Hertz stress at every line
//! contact; the ω² split `N = N₀ + ω²·N₂` and the limit speed of each contact.
//!
//! Conventions (beyond docs/conventions.md): forces in N, compressive-positive; torques in N·m, positive
//! when the shaft must be driven in its own sense of rotation; stresses in MPa; speeds in cam
//! rpm (engine rpm = 2 × cam rpm) or rad/s. Velocities and accelerations of every body follow
//! from the exact θ-derivatives of [`Motion`] with `d/dt = ω·d/dθ`, `d²/dt² = ω²·d²/dθ²`.
//!
//! Choices the design brief leaves open:
//! - With the rocker roller on the zero-lift arc the valve is closed and the pad force is the
//!   spring preload (minus the valve's weight along u with gravity): the force at which it
//!   would just lift, continuous with the lift area at the transition.
//! - Inertias are about each body's centroid; the rocker's about its pivot follows by the
//!   parallel-axis theorem. Roller spin inertia is left out (the rollers' mass is in their body).
//! - The guide is a two-sided slot: N_G acts at G (P1, P2 or a gate roller; docs/layouts.md), is
//!   reported (positive toward O_g) but is not a separating contact, and is frictionless (a gate
//!   roller's rolling resistance is not modelled).
//! - Friction is first order: rolling resistance `f·N` at each roller dissipates
//!   `f·N·Ω_rel` (Ω_rel the roller's spin relative to the body it rolls on), which with the
//!   bearing torques is added to the total drive torque; it does not change the normal forces.
//!   The pad slides on the valve tip without friction here.

mod family;
mod input;
mod motion;
mod solve;
#[cfg(test)]
pub(crate) mod tests;

pub use family::{DesignLimit, LoadsFamily, TorqueComparison, TorquePoint};
pub use input::{
    Body, ContactWidths, Friction, LeverSpring, LoadsInput, Material, Materials, SpringCurve,
    ValveTrain,
};
pub use motion::Motion;
pub use solve::{
    limit_omega, omega_of_rpm, rpm_of_omega, Contact, Extreme, ForceExtremes, Forces, HertzFactors,
    Kinetostatics, LimitSpeeds, LoadsRun, LoadsSummary, LoadsSweep, SplitForces, StressExtremes,
    Stresses, TorqueStats,
};
