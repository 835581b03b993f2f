//! The round trip of a synthesis: the forward solve, run along the motions the disks were
//! synthesised from, must give back the input curves.
//!
//! The synthesis builds the cam from the lift wanted with the eccentric held at its maximum,
//! and a rotating eccentric from the lift wanted with the cam held at its maximum. Running
//! [`Mechanism::solve`] along those same motions — continued from the reference configuration,
//! on the branch the synthesis assembled (module `branch`) — must reproduce both curves at
//! every synthesised disk angle. A design whose forward solve cannot (a meet that folds through
//! a dead point, a roller that leaves the working curve, a guide or gate the lever cannot
//! reach) would give a wrong or no answer in `simulate`; [`round_trip`] finds it at synthesis
//! and says it in the design's words.
//!
//! The path, all of it one continuation from the reference configuration (both rollers on
//! their base circles):
//!
//! - a rotating eccentric (HVVT): with the cam at 0°, the eccentric turned to an angle where it
//!   is at full lift (the middle of its full-lift samples); then the **cam leg**, the cam turned
//!   through its synthesis grid with the eccentric held there; at the middle of the cam's
//!   full-lift samples the **eccentric leg**, the eccentric turned once round with the cam held;
//! - a static eccentric: the cam leg at the full-lift control angle 0, then the control angle
//!   swept from 0 to both ends of `eccentric.control` with the cam at full lift and on its base
//!   circle, and a whole cam revolution at both ends of the control range (the synthesis
//!   motion does not use those, but every command runs them; a roller driven off the working
//!   curve shows there).

use crate::{Hint, KinematicsError, Mechanism};
use hvvt_geometry::GeometryError;
use hvvt_synthesis::{Design, SynthesisError};

/// The round-trip tolerance every command holds a synthesis to, mm: the largest difference
/// between the valve lift of the forward solve and the input curve at a synthesised disk
/// angle. With the ramp laws what is left there is the rounding of the pose and contact solves
/// (1e-12 mm each) through the lever ratios: measured at most 1.1e-10 mm on the shipped
/// profiles (`cargo run --example round_trip profiles/*.toml`). A `"table"` transfer law is
/// only C1 (PCHIP), and the C2 spline of the working curve leaves up to 8.0e-7 mm at its
/// points (measured: `lift-reduction.toml` with the table [[0, 0], [0.1, 0.0125], [0.5, 0.45],
/// [1, 1]]). 1e-5 mm holds both with a margin and is 20 times below the finest arc-fit
/// tolerance (2e-4 mm); a lever on the wrong branch misses by millimetres.
pub const TOLERANCE: f64 = 1e-5;

/// Step of the control-angle sweeps of a static eccentric, rad (0.25°).
const CONTROL_STEP: f64 = 0.25 * std::f64::consts::PI / 180.0;

/// One leg of the round trip: the largest lift difference and where.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Leg {
    /// Largest |forward lift − input lift| over the leg, mm.
    pub worst_mm: f64,
    /// The moving disk's angle there, degrees.
    pub at_deg: f64,
    /// The held disk's angle (for a static eccentric, the control angle), degrees.
    pub held_deg: f64,
    /// Positions compared.
    pub positions: usize,
}

/// What the round trip measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoundTrip {
    /// The cam leg (the eccentric at full lift).
    pub cam: Leg,
    /// The eccentric leg (the cam at full lift); `None` for a static eccentric.
    pub eccentric: Option<Leg>,
    /// Positions solved along the way, the compared ones included.
    pub solves: usize,
}

/// Runs the round trip of `design` and holds it to `tol` mm.
///
/// # Tolerance
///
/// Passes when the forward valve lift matches the input curve within `tol` mm at every
/// synthesised disk angle of both legs; [`TOLERANCE`] is what the synthesis guarantees.
///
/// # Errors
///
/// [`KinematicsError::Synthesis`] holding a [`SynthesisError::Layout`] that names the spec field
/// to change, says where (cam, eccentric or control angle) and what meets what: a forward solve
/// that fails or leaves the branch along the path, a lift that differs by more than `tol`, or
/// `tol` not positive.
pub fn round_trip(design: &Design, tol: f64) -> Result<RoundTrip, KinematicsError> {
    if !(tol > 0.0) {
        return Err(KinematicsError::Option {
            field: "tolerance",
            reason: "must be a positive lift in mm".into(),
        });
    }
    let mech = Mechanism::from_design(design);
    let mut trip = Trip {
        mech: &mech,
        design,
        hint: mech.reference_hint(),
        solves: 0,
    };
    let cam_top = middle_of_top(&design.cam.samples);
    if mech.is_static() {
        let cam = trip.cam_leg(0.0, None, tol)?.0;
        trip.control_sweeps(cam_top)?;
        return Ok(RoundTrip {
            cam,
            eccentric: None,
            solves: trip.solves,
        });
    }
    let ecc_top = middle_of_top(&design.eccentric.samples);
    // Assemble at the eccentric's full lift with the cam at 0°.
    for s in design
        .eccentric
        .samples
        .iter()
        .take_while(|s| s.angle <= ecc_top)
    {
        trip.solve(0.0, s.angle, Motion::Assembly)?;
    }
    let (cam, at_top) = trip.cam_leg(ecc_top, Some(cam_top), tol)?;
    trip.hint = at_top.unwrap_or(trip.hint);
    let eccentric = trip.eccentric_leg(cam_top, ecc_top, tol)?;
    Ok(RoundTrip {
        cam,
        eccentric: Some(eccentric),
        solves: trip.solves,
    })
}

/// The disk angle in the middle of a disk's full-lift samples, rad.
fn middle_of_top(samples: &[hvvt_synthesis::PitchSample]) -> f64 {
    let top = samples.iter().map(|s| s.lift).fold(f64::MIN, f64::max);
    let at: Vec<f64> = samples
        .iter()
        .filter(|s| s.lift >= top - 1e-12 * top.abs().max(1.0))
        .map(|s| s.angle)
        .collect();
    at.get(at.len() / 2).copied().unwrap_or(0.0)
}

/// Which motion a position belongs to, for the refusal's words.
#[derive(Clone, Copy)]
enum Motion {
    /// The eccentric turned to its full lift with the cam at 0°.
    Assembly,
    /// The cam turned with the eccentric held at full lift (`false`: a static eccentric at
    /// control angle 0).
    Cam(bool),
    /// The eccentric turned with the cam held at full lift.
    Eccentric,
    /// A static eccentric's control angle swept, or the cam turned at an end of its range.
    Control,
}

struct Trip<'a> {
    mech: &'a Mechanism,
    design: &'a Design,
    hint: Hint,
    solves: usize,
}

impl Trip<'_> {
    /// The valve lift at cam angle `theta` and eccentric angle `ecc` (the control angle for a
    /// static eccentric), continued from the last position.
    fn solve(&mut self, theta: f64, ecc: f64, motion: Motion) -> Result<f64, KinematicsError> {
        self.solves += 1;
        let phase = if self.mech.is_static() {
            ecc
        } else {
            ecc - theta
        };
        self.mech
            .solve(theta, phase, &mut self.hint)
            .map(|s| s.contact.lift)
            .map_err(|e| refusal(self.design, motion, theta, ecc, e))
    }

    /// The cam turned through its grid with the eccentric at `ecc` (held); the hint at the cam
    /// angle `keep` when given.
    fn cam_leg(
        &mut self,
        ecc: f64,
        keep: Option<f64>,
        tol: f64,
    ) -> Result<(Leg, Option<Hint>), KinematicsError> {
        let held = !self.mech.is_static();
        let mut leg = Leg {
            worst_mm: 0.0,
            at_deg: 0.0,
            held_deg: ecc.to_degrees(),
            positions: 0,
        };
        let mut kept = None;
        for s in &self.design.cam.samples {
            let lift = self.solve(s.angle, ecc, Motion::Cam(held))?;
            let want = self.design.cam_lift.eval(s.angle).v;
            leg.note(lift, want, s.angle);
            if keep == Some(s.angle) {
                kept = Some(self.hint);
            }
        }
        leg.hold(self.design, "cam", tol)?;
        Ok((leg, kept))
    }

    /// The eccentric turned once round from `from` with the cam held at `cam`.
    fn eccentric_leg(&mut self, cam: f64, from: f64, tol: f64) -> Result<Leg, KinematicsError> {
        let samples = &self.design.eccentric.samples;
        let start = samples.iter().position(|s| s.angle >= from).unwrap_or(0);
        let mut leg = Leg {
            worst_mm: 0.0,
            at_deg: 0.0,
            held_deg: cam.to_degrees(),
            positions: 0,
        };
        let tau = std::f64::consts::TAU;
        for k in 0..samples.len() {
            let s = samples[(start + k) % samples.len()];
            let ecc = if start + k >= samples.len() {
                s.angle + tau
            } else {
                s.angle
            };
            let lift = self.solve(cam, ecc, Motion::Eccentric)?;
            let want = self.design.eccentric_lift.eval(s.angle).v;
            leg.note(lift, want, s.angle);
        }
        leg.hold(self.design, "eccentric", tol)?;
        Ok(leg)
    }

    /// A static eccentric: the control angle swept from 0 to both ends of its range with the
    /// cam at full lift (`cam_top`) and on its base circle, and a cam revolution at each end.
    fn control_sweeps(&mut self, cam_top: f64) -> Result<(), KinematicsError> {
        let Some(se) = self.design.layout.static_eccentric else {
            return Ok(());
        };
        let start = self.hint;
        let base = base_angle(&self.design.cam.samples);
        for end in [se.control.0, se.control.1] {
            for cam in [cam_top, base] {
                self.hint = start;
                // Reach the held cam angle at control angle 0, then sweep.
                for s in self
                    .design
                    .cam
                    .samples
                    .iter()
                    .take_while(|s| s.angle <= cam)
                {
                    self.solve(s.angle, 0.0, Motion::Cam(false))?;
                }
                let n = ((end.abs() / CONTROL_STEP).ceil() as usize).max(1);
                for k in 1..=n {
                    self.solve(cam, end * k as f64 / n as f64, Motion::Control)?;
                }
            }
            // A whole cam revolution at this end of the range, from the base circle.
            for s in self
                .design
                .cam
                .samples
                .iter()
                .filter(|s| s.angle >= base)
                .chain(self.design.cam.samples.iter().filter(|s| s.angle < base))
            {
                self.solve(s.angle, end, Motion::Control)?;
            }
        }
        Ok(())
    }
}

/// A cam angle on the cam's base circle (the first sample of least lift), rad.
fn base_angle(samples: &[hvvt_synthesis::PitchSample]) -> f64 {
    samples
        .iter()
        .min_by(|a, b| a.lift.total_cmp(&b.lift))
        .map_or(0.0, |s| s.angle)
}

impl Leg {
    fn note(&mut self, lift: f64, want: f64, at: f64) {
        self.positions += 1;
        let d = (lift - want).abs();
        if !(d <= self.worst_mm) {
            self.worst_mm = d;
            self.at_deg = at.to_degrees();
        }
    }

    /// The leg held to `tol`.
    fn hold(&self, design: &Design, disk: &str, tol: f64) -> Result<(), KinematicsError> {
        if self.worst_mm <= tol {
            return Ok(());
        }
        let other = if disk == "cam" { "eccentric" } else { "cam" };
        let held = if design.layout.static_eccentric.is_some() {
            "the static eccentric at control angle 0".to_string()
        } else {
            format!(
                "the {other} held at full lift ({other} angle {:.2}°)",
                self.held_deg
            )
        };
        Err(design_error(
            "working_curve.intervals",
            format!(
                "the forward solve does not give back the {disk}'s input curve: with {held} the \
                 valve lift at {disk} angle {:.2}° differs from the input by {:.3e} mm (round-trip \
                 tolerance {tol:.1e} mm); the working curve is too coarse for this lift: raise \
                 working_curve.intervals",
                self.at_deg, self.worst_mm
            ),
        ))
    }
}

/// A design-level refusal naming the spec field to change.
fn design_error(field: &str, reason: String) -> KinematicsError {
    KinematicsError::Synthesis {
        what: "round trip",
        source: SynthesisError::layout(field, reason),
    }
}

/// A forward solve that failed along the path, said in the design's words: where (which disk
/// turned, which held, the control angle of a static eccentric), what meets what, and the
/// field to change.
fn refusal(
    design: &Design,
    motion: Motion,
    theta: f64,
    ecc: f64,
    e: KinematicsError,
) -> KinematicsError {
    let KinematicsError::Solve { stage, source, .. } = e else {
        return e;
    };
    let deg = |a: f64| a.to_degrees();
    let ecc_deg = deg(hvvt_geometry::wrap_angle(ecc).rem_euclid(std::f64::consts::TAU));
    let where_ = match motion {
        Motion::Assembly => format!(
            "turning the eccentric to its full lift with the cam at 0° (eccentric angle {ecc_deg:.2}°)"
        ),
        Motion::Cam(true) => format!(
            "along the cam's synthesis motion (the eccentric held at full lift, eccentric angle \
             {ecc_deg:.2}°) at cam angle {:.2}°",
            deg(theta)
        ),
        Motion::Cam(false) => format!(
            "along the cam's synthesis motion (the static eccentric at control angle 0) at cam \
             angle {:.2}°",
            deg(theta)
        ),
        Motion::Eccentric => format!(
            "along the eccentric's synthesis motion (the cam held at full lift, cam angle \
             {:.2}°) at eccentric angle {ecc_deg:.2}°",
            deg(theta)
        ),
        Motion::Control => format!(
            "at control angle {:.2}° with the cam at cam angle {:.2}°",
            deg(ecc),
            deg(theta)
        ),
    };
    let off_branch =
        matches!(source, GeometryError::InvalidArgument(m) if m.contains("dead point"));
    let l = &design.layout;
    let guide = l.guided.name();
    let (field, what) = match stage {
        "rocker contact" if matches!(motion, Motion::Control) => (
            "eccentric.control",
            format!(
                "the rocker roller runs off the end of the lever's working curve (its lift area \
                 ends 2 % of the cam lift beyond full lift): the control angle turns the lever \
                 further into the lift area than the synthesis motion goes; narrow \
                 eccentric.control to the side that lowers the lift (0° is full lift), or \
                 reverse eccentric.sense ({source})"
            ),
        ),
        "rocker contact" => (
            "cam.max_lift",
            format!(
                "the rocker roller finds no contact on the lever's working curve (it runs off \
                 the lift area); reduce the lifts or move the rocker ({source})"
            ),
        ),
        s if off_branch => (
            if s.starts_with("cam") {
                "cam.center"
            } else {
                "eccentric.center"
            },
            format!(
                "the {s} meet has no solution on the side of the line of centres the lever is \
                 assembled in: the two meets merge (a dead point of the linkage, the lever arm \
                 and the {} normal in line) and the lever would have to fold the other way; move \
                 {} so that the lever arm crosses the {} at an angle",
                if s.starts_with("cam") {
                    "cam's"
                } else {
                    "eccentric's"
                },
                if s.starts_with("cam") {
                    "cam.center"
                } else {
                    "eccentric.center"
                },
                if s.starts_with("cam") {
                    "cam"
                } else {
                    "eccentric"
                },
            ),
        ),
        "lever pose on the gate" => (
            "lever.guide_point",
            format!(
                "the lever cannot hold its gate roller on the guide with P1 on the cam and P2 on \
                 the eccentric ({guide}): {source}; move lever.guide_point or the guide"
            ),
        ),
        s => (
            if s.starts_with("cam") {
                "cam.center"
            } else {
                "eccentric.center"
            },
            format!(
                "the {s} cannot be placed ({guide}): {source}; move the shaft centres or the \
                 guide so that the lever reaches both disks"
            ),
        ),
    };
    design_error(field, format!("{where_}: {what}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::loads::tests::{reference_design_guided, univalve_design};
    use hvvt_geometry::Point;

    #[test]
    fn the_reference_round_trips_for_the_guide_on_p1_and_on_p2() {
        for g in [None, Some(Point::new(22.0, 33.0))] {
            let d = reference_design_guided(g);
            let t = round_trip(&d, TOLERANCE).expect("round trip");
            let e = t.eccentric.expect("a rotating eccentric has its leg");
            // Every synthesised angle of both legs compared (0.1°: 3600 each).
            assert_eq!((t.cam.positions, e.positions), (3600, 3600));
            assert!(t.cam.worst_mm < 1e-10 && e.worst_mm < 1e-10, "{t:?}");
            // A tolerance below what is there refuses, naming the field to change.
            let err = round_trip(&d, 1e-30).unwrap_err().to_string();
            assert!(
                err.contains("working_curve.intervals") && err.contains("cam angle"),
                "{err}"
            );
        }
    }

    /// A hint on the other meet of the cam roller (G = P2: P1 where the circle of the lever arm
    /// about P2 meets the cam on the far side of the line P2 → C) converges there in the plain
    /// Newton solve; `solve` must still give the assembled lever, the one continuation from the
    /// reference reaches.
    #[test]
    fn a_hint_on_the_other_meet_does_not_switch_the_branch() {
        let d = reference_design_guided(Some(Point::new(22.0, 33.0)));
        let m = Mechanism::from_design(&d);
        let (theta, phase) = (30f64.to_radians(), 100f64.to_radians());
        let truth = m.solve_from_reference(theta, phase).expect("continued");
        let l = &m.layout;
        // The mirror of P1 across the line P2 → C: near the other meet.
        let (p2, c) = (truth.p2, l.cam.center);
        let axis = (c - p2).normalize();
        let q = truth.p1 - p2;
        let mirror = p2 + axis * (2.0 * q.dot(axis)) - q;
        let bad = Hint {
            cam: (mirror - c).angle(),
            ..m.reference_hint()
        };
        let err = |_: &'static str, e: GeometryError| KinematicsError::Geometry {
            what: "test",
            source: e,
        };
        let mut h = bad;
        let (p1_fast, p2_fast) = m
            .rollers_guided_p2(theta, phase, &mut h, &err)
            .expect("the plain Newton converges");
        assert!(
            p1_fast.distance(truth.p1) > 1.0,
            "the plain solve found the other meet"
        );
        assert_eq!(
            m.off_branch(theta, phase, p1_fast, p2_fast),
            Some("cam roller")
        );
        let mut h = bad;
        let s = m.solve(theta, phase, &mut h).expect("solve");
        assert!(
            s.p1.distance(truth.p1) < 1e-9,
            "{:?} vs {:?}",
            s.p1,
            truth.p1
        );
        assert!((s.contact.lift - truth.contact.lift).abs() < 1e-9);
        // Eccentric angle 130° lies on its full-lift plateau (67°..207°): the lift is the cam's
        // input curve there (4.0 mm), where the other meet gave a lever on the zero-lift arc.
        let want = d.cam_lift.eval(theta).v;
        assert!(
            want > 3.0 && (s.contact.lift - want).abs() < 1e-8,
            "{} vs {want}",
            s.contact.lift
        );
    }

    /// A control range that turns the lever further into the lift area than the synthesis
    /// motion goes (here below the full-lift setting 0°) drives the rocker roller off the end of
    /// the working curve at full cam lift: refused on `eccentric.control`, in control angles.
    #[test]
    fn a_control_range_that_runs_the_roller_off_the_curve_is_refused_in_control_angles() {
        let mut d = univalve_design(None);
        assert!(round_trip(&d, TOLERANCE).is_ok());
        if let Some(se) = d.layout.static_eccentric.as_mut() {
            se.control.0 = -20f64.to_radians();
        }
        let err = round_trip(&d, TOLERANCE).unwrap_err().to_string();
        assert!(
            err.contains("eccentric.control: at control angle -")
                && err.contains("runs off the end of the lever's working curve")
                && !err.contains("phase"),
            "{err}"
        );
    }
}
