//! Kinematic layout and synthesis of an HVVT valve train: input lift curves and motion laws,
//! the working curve of the intermediate lever, the eccentric maximum lift from the zero-lift
//! corners, and the cam and eccentric pitch curves and contours.
//!
//! Architecture invariant: no file formats and no I/O here; all quantities in mm and radians in
//! the head frame of `../shared/DESIGN.md` §2.

mod error;
pub mod law;
pub mod lift;

pub use error::SynthesisError;
