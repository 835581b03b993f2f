//! Kinematic simulation of an HVVT valve train (docs/conventions.md: Simulation): the forward contact solve — lever
//! pose and rocker angle from cam angle and phase — with continuation, and runs over a whole
//! revolution with valve lift, velocity, acceleration and jerk, duration, acceleration extremes
//! and zero-lift integrity.
//!
//! Conventions: cam angle θ and eccentric angle θ_e in each disk's own sense from its own zero;
//! phase φ with θ_e = θ + φ; derivatives per cam radian (mm/rad, mm/rad², mm/rad³); durations
//! in crank degrees (2 × cam degrees).
//!
//! Architecture invariant: no file formats and no I/O; everything comes in as synthesised
//! geometry from `hvvt-synthesis`.

pub mod analysis;
pub mod asmade;
mod body_rows;
mod branch;
pub mod dynamics;
mod error;
pub mod events;
pub mod family;
pub mod lift_table;
pub mod limits;
pub mod loads;
pub mod measured;
pub mod pair_optimise;
pub mod par;
pub mod roundtrip;
mod run;
pub mod superposed;
pub mod timing;
pub mod windows;

pub use error::KinematicsError;
pub use events::{find_events, from_main, seat_acceleration, Event};
pub use family::{simulate_family, Comparison, Family, FamilyPoint, Swept};
pub use limits::{Bound, DynamicsLimits, Evaluation, LimitRow, Limits, LoadLimits, Outlines};
pub use run::{branch_derivatives, stencil_error_factor, Run, RunOptions, Summary};
pub use timing::{EngineTiming, Side, Stroke};
pub use windows::{phase_windows, EventWindow, MainWindow, PhaseWindows, WindowOptions};

use hvvt_geometry::{roots, Circle, GeometryError, Point, PolarCurve, Rigid, Rot, Vec2};
use hvvt_synthesis::lever_rebuild::WorkingAsMade;
use hvvt_synthesis::{Guided, Layout, RockerContact, WorkingCurve};

/// How the eccentric roller is driven.
#[derive(Clone, Debug)]
pub enum Eccentric {
    /// A rotating disk (HVVT) with this pitch curve, turning synchronously with the cam; its
    /// angle is θ + φ.
    Rotating(PolarCurve),
    /// A static eccentric (UniValve): a pitch circle of radius `pitch_radius` whose centre sits
    /// `offset` from the shaft centre at control angle 0, turned to the control angle (which
    /// takes the place of the phase) in the eccentric's sense.
    Static {
        /// Centre offset at control angle 0, mm (eccentric frame).
        offset: Vec2,
        /// Pitch-circle radius (eccentric circle plus roller), mm.
        pitch_radius: f64,
    },
}

/// Continuation state: the previous solution, used as the start of the next solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hint {
    /// Head-frame polar angle of P1 about the cam centre.
    pub cam: f64,
    /// Head-frame polar angle of P2 about the eccentric centre.
    pub eccentric: f64,
    /// Lift-area parameter of the last rocker contact.
    pub u: f64,
}

/// One solved position of the mechanism.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    /// Cam roller axle, head frame.
    pub p1: Point,
    /// Eccentric roller axle, head frame.
    pub p2: Point,
    /// Lever pose (lever frame → head frame).
    pub pose: Rigid,
    /// The rocker contact and valve lift.
    pub contact: RockerContact,
}

/// |P(ψ) − about|² − radius² and its derivative in ψ, for P(ψ) the point of the pitch curve
/// `pitch` at disk angle ψ, turned by `turn` about `center`: the meet of a roller axle on its
/// pitch curve with a circle, as [`pitch_at_distance`] and the branch scan solve it.
#[inline]
fn pitch_meet(
    pitch: &PolarCurve,
    center: Point,
    turn: f64,
    about: Point,
    radius: f64,
) -> impl Fn(f64) -> (f64, f64) + Copy + '_ {
    move |psi: f64| {
        let (r, dr) = pitch.radius_d1(psi);
        let e = Vec2::from_angle(psi + turn);
        let p = center + e * r - about;
        (
            p.length_squared() - radius * radius,
            2.0 * p.dot(e * dr + e.perp() * r),
        )
    }
}

/// The polar angle ψ (disk frame) at which the pitch curve `pitch`, turned by `turn` about
/// `center`, passes at `radius` from `about`: a roller axle on its pitch curve at a given
/// distance from another lever point or on the guide circle. Newton in ψ from the head-frame
/// angle `hint`, to |P − about|² within 2·radius·[`DIST_TOL`] of radius² (P within
/// [`DIST_TOL`] of the circle).
#[inline]
fn pitch_at_distance(
    pitch: &PolarCurve,
    center: Point,
    turn: f64,
    about: Point,
    radius: f64,
    hint: f64,
) -> Result<f64, GeometryError> {
    roots::newton(
        pitch_meet(pitch, center, turn, about, radius),
        hint - turn,
        ANGLE_TOL,
        2.0 * radius * DIST_TOL,
        MAX_STEP,
        MAX_ITER,
    )
    .map(|r| r.x)
}

/// A synthesised mechanism ready to simulate.
#[derive(Clone, Debug)]
pub struct Mechanism {
    /// The layout.
    pub layout: Layout,
    /// The working curve.
    pub working: WorkingCurve,
    /// The cam pitch curve (cam frame, about the cam centre).
    pub cam: PolarCurve,
    /// The eccentric drive.
    pub eccentric: Eccentric,
    /// The lever's working curve as made, when one replaces the synthesised one in the
    /// contact solve (`asmade::as_made`). Only the solve reads it: the curvature, pressure
    /// angle and load analyses keep reading `working`.
    pub working_as_made: Option<WorkingAsMade>,
}

/// Newton settings of the roller solves: residual 1e-12 mm in distance.
const DIST_TOL: f64 = 1e-12;
const ANGLE_TOL: f64 = 1e-13;
const MAX_STEP: f64 = 0.1;
const MAX_ITER: usize = 40;

impl Mechanism {
    /// The mechanism of a synthesised design: both disks rotating (HVVT), or a static
    /// eccentric circle when the layout has one (UniValve; the phase argument of the solve is
    /// then the control angle).
    pub fn from_design(design: &hvvt_synthesis::Design) -> Mechanism {
        let eccentric = match design.layout.static_eccentric {
            Some(se) => Eccentric::Static {
                offset: se.offset,
                pitch_radius: se.radius + design.layout.eccentric.roller_radius,
            },
            None => Eccentric::Rotating(design.eccentric.pitch.clone()),
        };
        Mechanism {
            layout: design.layout.clone(),
            working: design.working.clone(),
            cam: design.cam.pitch.clone(),
            eccentric,
            working_as_made: None,
        }
    }

    /// Whether the eccentric is static (the phase is a control angle).
    pub fn is_static(&self) -> bool {
        matches!(self.eccentric, Eccentric::Static { .. })
    }

    /// The hint for the reference configuration: the rollers where the layout puts them.
    pub fn reference_hint(&self) -> Hint {
        let l = &self.layout;
        Hint {
            cam: (l.p1 - l.cam.center).angle(),
            eccentric: (l.p2 - l.eccentric.center).angle(),
            u: 0.0,
        }
    }

    /// The forward contact solve at cam angle `theta` and phase `phase` (radians; for a static
    /// eccentric `phase` is its control angle), starting from `hint` and updating it.
    ///
    /// # Tolerance
    ///
    /// Each roller centre lies on its pitch curve within 1e-12 mm; the rocker roller centre on
    /// the working pitch curve within 1e-12 mm.
    ///
    /// # Branch
    ///
    /// Every position is on the branch the reference configuration is assembled in (each meet
    /// on the reference side of its line of centres; a gate-roller lever in its reference
    /// assembly mode). A continuation that lands on another branch, or a Newton solve that
    /// does not converge, is solved again by bracketing every meet (or, for a gate roller, by
    /// continuation from the reference configuration) before it is refused: the solve never
    /// switches roots silently.
    ///
    /// # Errors
    ///
    /// [`KinematicsError::Solve`] naming the stage (cam roller, eccentric roller, rocker
    /// contact), the cam angle, the phase and the solver's diagnostics; a position with no
    /// meet on the reference branch.
    #[inline]
    pub fn solve(&self, theta: f64, phase: f64, hint: &mut Hint) -> Result<State, KinematicsError> {
        let l = &self.layout;
        let err = self.solve_error(theta, phase);
        let (p1, p2, pose) = self.lever_position(theta, phase, hint)?;
        let contact = match &self.working_as_made {
            Some(w) => w.rocker_contact(l, &pose, hint.u),
            None => self.working.rocker_contact(l, &pose, hint.u),
        }
        .map_err(|e| err("rocker contact", e))?;
        if let Some(u) = contact.u {
            hint.u = u;
        }
        Ok(State {
            p1,
            p2,
            pose,
            contact,
        })
    }

    /// The error of a solve stage at cam angle `theta` and phase `phase` (radians).
    fn solve_error(
        &self,
        theta: f64,
        phase: f64,
    ) -> impl Fn(&'static str, GeometryError) -> KinematicsError {
        let control = self.is_static();
        move |stage, source| KinematicsError::Solve {
            stage,
            cam_angle_deg: theta.to_degrees(),
            phase_deg: phase.to_degrees(),
            control,
            source,
        }
    }

    /// The roller axles P1, P2 and the lever pose at cam angle `theta` and phase `phase`
    /// (radians), from `hint` and updating it: [`Mechanism::solve`] without the rocker
    /// contact, for a caller that finds the contact its own way (a tolerance study's assembly).
    ///
    /// # Tolerance
    ///
    /// As [`Mechanism::solve`].
    ///
    /// # Errors
    ///
    /// As [`Mechanism::solve`], for the roller stages.
    #[inline]
    pub fn lever_position(
        &self,
        theta: f64,
        phase: f64,
        hint: &mut Hint,
    ) -> Result<(Point, Point, Rigid), KinematicsError> {
        let l = &self.layout;
        let err = self.solve_error(theta, phase);
        let rollers = match l.guided {
            Guided::CamRoller => self.rollers_guided_p1(theta, phase, hint, &err),
            Guided::EccentricRoller => self.rollers_guided_p2(theta, phase, hint, &err),
            Guided::Separate => self.rollers_gate(theta, phase, hint, &err),
        };
        // The branch check (module `branch`): a meet on the other side of its line of centres,
        // or a Newton solve that gave up, is solved again the slow way before it is refused.
        let (p1, p2) = match rollers {
            Ok((p1, p2)) if self.off_branch(theta, phase, p1, p2).is_none() => (p1, p2),
            first => self.rollers_on_branch(theta, phase, hint, first, &err)?,
        };
        Ok((p1, p2, l.lever_pose(p1, p2)))
    }

    /// G = P1 (HVVT, UniValve): P1 on the cam pitch curve and the guide, then P2 at the axle
    /// distance on the eccentric.
    #[inline]
    fn rollers_guided_p1(
        &self,
        theta: f64,
        phase: f64,
        hint: &mut Hint,
        err: &impl Fn(&'static str, GeometryError) -> KinematicsError,
    ) -> Result<(Point, Point), KinematicsError> {
        let l = &self.layout;
        // P1: on the cam pitch curve turned by s_c·θ, and on the guide circle.
        let c = l.cam.center;
        let turn_c = l.cam.sense.sign() * theta;
        let psi1 = pitch_at_distance(
            &self.cam,
            c,
            turn_c,
            l.guide.center,
            l.guide.radius,
            hint.cam,
        )
        .map_err(|e| err("cam roller on the guide", e))?;
        let p1 = self.cam.point(psi1).to_vec2().rotate(turn_c);
        let p1 = c + p1;
        hint.cam = psi1 + turn_c;
        // P2: at the axle distance from P1, on the eccentric pitch curve.
        let e_c = l.eccentric.center;
        let d12 = l.axle_distance();
        let p2 = match &self.eccentric {
            Eccentric::Rotating(pitch) => {
                let turn_e = l.eccentric.sense.sign() * (theta + phase);
                let psi2 = pitch_at_distance(pitch, e_c, turn_e, p1, d12, hint.eccentric)
                    .map_err(|e| err("eccentric roller", e))?;
                hint.eccentric = psi2 + turn_e;
                e_c + Vec2::from_angle(psi2 + turn_e) * pitch.radius_d1(psi2).0
            }
            Eccentric::Static {
                offset,
                pitch_radius,
            } => {
                let center = e_c + offset.rotate(l.eccentric.sense.sign() * phase);
                let m = Circle::new(p1, d12)
                    .intersect(&Circle::new(center, *pitch_radius))
                    .map_err(|e| err("eccentric roller", e))?;
                // The side of the line P1 → circle centre that P2 takes in the reference
                // configuration (as `Layout::p2_on`).
                let side = (e_c + *offset - l.p1).cross(l.p2 - l.p1);
                let e = center - p1;
                let p2 = if e.cross(m.left - p1).signum() == side.signum() {
                    m.left
                } else {
                    m.right
                };
                hint.eccentric = (p2 - e_c).angle();
                p2
            }
        };
        Ok((p1, p2))
    }

    /// G = P2 (UpValve-type): P2 on the eccentric and the guide — a Newton solve in the
    /// eccentric's polar angle for a rotating eccentric, the closed-form meet of two circles
    /// for a static one — then P1 at the axle distance on the cam pitch curve.
    #[inline]
    fn rollers_guided_p2(
        &self,
        theta: f64,
        phase: f64,
        hint: &mut Hint,
        err: &impl Fn(&'static str, GeometryError) -> KinematicsError,
    ) -> Result<(Point, Point), KinematicsError> {
        let l = &self.layout;
        let e_c = l.eccentric.center;
        let og = l.guide.center;
        let p2 = match &self.eccentric {
            Eccentric::Rotating(pitch) => {
                let turn_e = l.eccentric.sense.sign() * (theta + phase);
                let psi2 =
                    pitch_at_distance(pitch, e_c, turn_e, og, l.guide.radius, hint.eccentric)
                        .map_err(|e| err("eccentric roller on the guide", e))?;
                hint.eccentric = psi2 + turn_e;
                e_c + Vec2::from_angle(psi2 + turn_e) * pitch.radius_d1(psi2).0
            }
            Eccentric::Static {
                offset,
                pitch_radius,
            } => {
                let center = e_c + offset.rotate(l.eccentric.sense.sign() * phase);
                let side = (og - (e_c + *offset)).cross(l.p2 - (e_c + *offset));
                let p2 = Circle::new(center, *pitch_radius)
                    .intersect(&l.guide)
                    .map_err(|e| err("eccentric roller on the guide", e))?
                    .on_side(side);
                hint.eccentric = (p2 - e_c).angle();
                p2
            }
        };
        // P1: at the axle distance from P2, on the cam pitch curve turned by s_c·θ.
        let c = l.cam.center;
        let turn_c = l.cam.sense.sign() * theta;
        let d12 = l.axle_distance();
        let psi1 = pitch_at_distance(&self.cam, c, turn_c, p2, d12, hint.cam)
            .map_err(|e| err("cam roller", e))?;
        hint.cam = psi1 + turn_c;
        let p1 = c + Vec2::from_angle(psi1 + turn_c) * self.cam.radius_d1(psi1).0;
        Ok((p1, p2))
    }

    /// A separate gate roller (VALVETRONIC-type): the pose from the three constraints at once
    /// (G on the guide, P1 on the cam pitch curve, P2 on the eccentric's), by the Newton system
    /// of [`hvvt_synthesis::pose::solve_three`] started from the rollers of the hint.
    fn rollers_gate(
        &self,
        theta: f64,
        phase: f64,
        hint: &mut Hint,
        err: &impl Fn(&'static str, GeometryError) -> KinematicsError,
    ) -> Result<(Point, Point), KinematicsError> {
        let l = &self.layout;
        let c = l.cam.center;
        let e_c = l.eccentric.center;
        let turn_c = l.cam.sense.sign() * theta;
        let turn_e = l.eccentric.sense.sign() * (theta + phase);
        // Residual of a point on a polar pitch curve turned by `turn` about `center`: radial
        // distance |q| − ρ(ψ), and its gradient.
        let on_pitch = |pitch: &PolarCurve, center: Point, turn: f64, p: Point| {
            let q = p - center;
            let len2 = q.length_squared();
            let len = len2.sqrt();
            let (r, dr) = pitch.radius_d1(q.angle() - turn);
            (len - r, q * (1.0 / len) - q.perp() * (dr / len2))
        };
        let static_center = match &self.eccentric {
            Eccentric::Static {
                offset,
                pitch_radius,
            } => Some((
                e_c + offset.rotate(l.eccentric.sense.sign() * phase),
                *pitch_radius,
            )),
            Eccentric::Rotating(_) => None,
        };
        let ecc_point = |angle: f64| match &self.eccentric {
            Eccentric::Rotating(pitch) => {
                e_c + Vec2::from_angle(angle) * pitch.radius_d1(angle - turn_e).0
            }
            // The point of the static circle on the ray from E at the hinted angle (E lies
            // inside the circle): the previous P2, not a point at the reference distance.
            Eccentric::Static { .. } => {
                let (center, rho) = static_center.unwrap_or((e_c, l.p2.distance(e_c)));
                let (d, w) = (Vec2::from_angle(angle), center - e_c);
                let dw = d.dot(w);
                let t = dw + (dw * dw - w.length_squared() + rho * rho).max(0.0).sqrt();
                e_c + d * t
            }
        };
        let p1h = c + Vec2::from_angle(hint.cam) * self.cam.radius_d1(hint.cam - turn_c).0;
        let p2h = ecc_point(hint.eccentric);
        let rot = Rot::between_unit((l.p2 - l.p1).normalize(), (p2h - p1h).normalize());
        let start = Rigid::carrying(l.p1, p1h, rot);
        let guide = l.guide;
        let pose = hvvt_synthesis::pose::solve_three(
            [l.guide_point, l.p1, l.p2],
            |i, p| match i {
                0 => hvvt_synthesis::pose::on_circle(p, guide.center, guide.radius),
                1 => on_pitch(&self.cam, c, turn_c, p),
                _ => match (&self.eccentric, static_center) {
                    (_, Some((center, radius))) => {
                        hvvt_synthesis::pose::on_circle(p, center, radius)
                    }
                    (Eccentric::Rotating(pitch), None) => on_pitch(pitch, e_c, turn_e, p),
                    // A static eccentric always has its circle.
                    (Eccentric::Static { .. }, None) => (f64::NAN, Vec2::ZERO),
                },
            },
            start,
            DIST_TOL,
            MAX_ITER,
        )
        .map_err(|e| err("lever pose on the gate", e))?;
        let p1 = pose.apply(l.p1);
        let p2 = pose.apply(l.p2);
        hint.cam = (p1 - c).angle();
        hint.eccentric = (p2 - e_c).angle();
        Ok((p1, p2))
    }

    /// The position at cam angle `theta` and phase `phase` (radians), reached by continuation
    /// from the reference configuration in steps of at most 0.5° (for one position, e.g. a
    /// drawing, without a run before it).
    ///
    /// # Errors
    ///
    /// As [`Mechanism::solve`], at the first step that fails.
    pub fn solve_from_reference(&self, theta: f64, phase: f64) -> Result<State, KinematicsError> {
        let mut hint = self.reference_hint();
        let steps = (theta / 0.5f64.to_radians()).ceil().max(1.0) as usize;
        let mut state = self.solve(0.0, phase, &mut hint)?;
        for k in 1..=steps {
            state = self.solve(theta * k as f64 / steps as f64, phase, &mut hint)?;
        }
        Ok(state)
    }

    /// The lever pose for given roller axles (a convenience for drawings).
    pub fn pose(&self, p1: Point, p2: Point) -> Rigid {
        self.layout.lever_pose(p1, p2)
    }

    /// The rocker rotation of a state.
    pub fn rocker_rotation(state: &State) -> Rot {
        state.contact.rot
    }
}
