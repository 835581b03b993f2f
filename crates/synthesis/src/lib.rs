//! Kinematic layout and synthesis of an HVVT valve train: input lift curves and motion laws
//! (closed-form ones, the acceleration-based law of [`accel`] and the polynomial law of
//! [`polylaw`]), input-curve optimisation for
//! the longest plateau under the acceleration, jerk and curvature limits ([`optimise`]),
//! the working curve of the intermediate lever, the eccentric maximum lift from the zero-lift
//! corners, and the cam and eccentric pitch curves and contours.
//!
//! Architecture invariant: no file formats and no I/O here; all quantities in mm and radians in
//! the head frame of docs/conventions.md.

pub mod accel;
mod design;
pub mod disk;
mod error;
pub mod law;
mod layout;
pub mod lever_body;
pub mod lever_rebuild;
pub mod lift;
pub mod optimise;
pub mod polylaw;
pub mod pose;
pub mod ramp;
pub mod rebuild;
pub mod simplex;
mod transfer;
mod working;

pub use design::{Design, DesignInput};
pub use disk::{lift_at, synthesize_cam, synthesize_eccentric, DiskProfile, PitchSample, Which};
pub use error::SynthesisError;
pub use layout::{
    Derivation, Disk, Guided, Layout, LayoutInput, Rocker, Sense, GATE_TOL, LAYOUT_TOLERANCE,
};
pub use transfer::{Transfer, TransferTable};
pub use working::{RockerContact, WorkingContour, WorkingCurve};
