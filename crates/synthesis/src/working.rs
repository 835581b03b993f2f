//! The working curve of the intermediate lever (docs/conventions.md: Synthesis) and the rocker-roller contact on
//! it.
//!
//! The curve is handled through its *pitch curve*: the path of the rocker-roller centre in the
//! lever frame. The roller touches the working curve exactly when its centre lies on that
//! path; the contour is the path offset toward G by the roller radius (the envelope of the
//! roller circles).
//!
//! - Zero-lift area: the pitch arc about G of radius R_g (contour radius R_g − r3). The closed
//!   roller centre P3(0) is the guide centre, so it stays on this arc whatever the lever does.
//! - Lift area: the roller-centre path along the synthesis motion (eccentric at maximum, cam
//!   lift h1 = u·H1 for u from 0 to 1, valve lift V_max·T(u)), as a C2 spline in u.

use crate::{Layout, SynthesisError};
use hvvt_geometry::{roots, Ends, GeometryError, ParamCurve, Point, Rigid, Rot, SplineCurve, Vec2};

/// Parameter padding beyond `[0, 1]` on each side, so that the natural spline ends (accurate
/// only to O(h²)) lie outside the used range.
const PAD: f64 = 0.04;

/// Distance along the zero-lift arc, mm, within which a roller at the transition point counts
/// as on the arc.
const TRANSITION_TOL: f64 = 1e-12;

/// The synthesised working curve, in the lever frame.
#[derive(Clone, Debug)]
pub struct WorkingCurve {
    /// Roller-centre path of the lift area, parameter u = h1/H1 on `[−PAD, 1 + PAD]`.
    pub pitch: SplineCurve,
    /// Centre of the zero-lift arc: the guide point G in the lever frame.
    pub center: Point,
    /// Pitch radius of the zero-lift arc, R_g.
    pub arc_pitch_radius: f64,
    /// The rocker-roller radius r3.
    pub roller_radius: f64,
    /// The transition point (pitch), w(0).
    pub transition: Point,
    /// Polar angle of the transition point about G.
    pub transition_angle: f64,
    /// +1 when the lift area runs counter-clockwise about G as u grows, −1 otherwise.
    pub direction: f64,
    /// Angle between the zero-lift arc and the lift area at the transition, radians (0 for a
    /// ramp transfer law; the corner a linear law leaves).
    pub corner: f64,
    /// Sign of the pitch curve's left normal that points toward G (the contour side).
    pub toward_center: f64,
    /// Upper end of the usable parameter range (beyond it the contact runs off the curve).
    pub u_max: f64,
}

/// The working-curve contour as one curve, for drawings: the zero-lift arc on `t ∈ [−1, 0]`
/// (from `span` radians before the transition up to it), then the lift-area contour on
/// `t ∈ [0, u_end]`. Tangent-continuous at `t = 0` when the transfer law has a ramp.
#[derive(Clone, Copy, Debug)]
pub struct WorkingContour<'a> {
    curve: &'a WorkingCurve,
    span: f64,
    u_end: f64,
}

impl WorkingContour<'_> {
    fn arc_angle(&self, t: f64) -> f64 {
        self.curve.transition_angle + self.curve.direction * self.span * t
    }
}

impl ParamCurve for WorkingContour<'_> {
    fn domain(&self) -> (f64, f64) {
        (-1.0, self.u_end)
    }
    fn eval(&self, t: f64) -> Point {
        if t < 0.0 {
            self.curve.center
                + Vec2::from_angle(self.arc_angle(t)) * self.curve.arc_contour_radius()
        } else {
            self.curve.contour_point(t)
        }
    }
    fn deriv(&self, t: f64) -> Vec2 {
        if t < 0.0 {
            Vec2::from_angle(self.arc_angle(t)).perp()
                * (self.curve.arc_contour_radius() * self.curve.direction * self.span)
        } else {
            hvvt_geometry::Offset {
                curve: &self.curve.pitch,
                distance: self.curve.toward_center * self.curve.roller_radius,
            }
            .deriv(t)
        }
    }
    fn deriv2(&self, t: f64) -> Vec2 {
        if t < 0.0 {
            -Vec2::from_angle(self.arc_angle(t))
                * (self.curve.arc_contour_radius() * (self.span * self.span))
        } else {
            hvvt_geometry::Offset {
                curve: &self.curve.pitch,
                distance: self.curve.toward_center * self.curve.roller_radius,
            }
            .deriv2(t)
        }
    }
}

/// Where the rocker roller touches the lever.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RockerContact {
    /// Lift-area parameter of the contact; `None` on the zero-lift arc.
    pub u: Option<f64>,
    /// Rocker rotation from the closed position.
    pub rot: Rot,
    /// Valve lift, mm.
    pub lift: f64,
}

/// Point of the synthesis motion at parameter `u`: lever pose (cam lift u·H1, eccentric at
/// maximum — a static eccentric at its full-lift control angle 0) and the roller centre in the
/// head frame.
fn synthesis_point(layout: &Layout, u: f64) -> Result<(Rigid, Point), GeometryError> {
    let pose = layout.synthesis_pose(u * layout.cam.max_lift)?;
    let v = layout.valve_max_lift * layout.transfer.value(u);
    let alpha = layout.rocker_angle_for_lift(v)?;
    Ok((pose, layout.rocker_roller_at(Rot::new(alpha))))
}

/// A jam of the synthesis motion below the cam's base circle (it starts at −[`PAD`] of the
/// cam lift, so that the working curve runs on past its transition point): the reference
/// configuration sits on, or within that much cam lift of, a dead point of the linkage — two
/// of its circles touch there instead of crossing. Named as what it is, with the field whose
/// circle touches, instead of as a lift that is too large.
fn dead_point_at_reference(
    layout: &Layout,
    h1: f64,
    eccentric: &str,
    reason: &str,
) -> SynthesisError {
    let cam_on_guide = layout.guided == crate::Guided::CamRoller && layout.p1_at(h1).is_err();
    let (field, touch) = if cam_on_guide {
        ("guide.center", "the guide and the cam's base pitch circle")
    } else if layout.guided == crate::Guided::CamRoller {
        (
            "eccentric.center",
            "the circle of the lever arm about P1 and the eccentric's pitch circle",
        )
    } else {
        (
            "lever.guide_point",
            "the guide, the cam's and the eccentric's circles",
        )
    };
    SynthesisError::layout(
        field,
        format!(
            "the reference configuration is a dead point of the linkage, or within {:.0} % of the \
             cam lift of one: {touch} touch at the reference instead of crossing, so the lever \
             cannot follow the synthesis motion (cam rising with {eccentric}, from {h1:.3} mm — \
             it starts {:.0} % of the cam lift below the base circle so that the working curve \
             runs on past its transition point): {reason}. Move {field} so that they cross at an \
             angle at the reference (cam.max_lift is not the cause)",
            100.0 * PAD,
            100.0 * PAD,
            reason = reason.split("; reduce").next().unwrap_or(reason),
        ),
    )
}

impl WorkingCurve {
    /// Synthesises the lift area with `intervals` spline pieces per unit of u.
    ///
    /// # Errors
    ///
    /// The lever jams along the synthesis motion, or the rocker cannot reach the lift.
    pub fn synthesize(layout: &Layout, intervals: usize) -> Result<WorkingCurve, SynthesisError> {
        let n = intervals.max(50);
        let pad = (PAD * n as f64).ceil() as usize;
        let mut ts = Vec::with_capacity(n + 2 * pad + 1);
        let mut pts = Vec::with_capacity(ts.capacity());
        for k in 0..=(n + 2 * pad) {
            let u = (k as f64 - pad as f64) / n as f64;
            let (pose, p3) = synthesis_point(layout, u).map_err(|e| {
                let h1 = u * layout.cam.max_lift;
                if layout.synthesis_pose(h1).is_err() {
                    // The usual cause: a lift too large for the lever's reach. Say which parts
                    // part company, not which circles.
                    let (eccentric, reason) = if layout.static_eccentric.is_some() {
                        (
                            "the static eccentric at control angle 0".to_string(),
                            layout.static_jam_reason(h1),
                        )
                    } else {
                        (
                            format!(
                                "the eccentric at its full lift {:.3} mm",
                                layout.eccentric.max_lift
                            ),
                            layout.jam_reason(h1, layout.eccentric.max_lift),
                        )
                    };
                    if h1 < 0.0 {
                        return dead_point_at_reference(layout, h1, &eccentric, &reason);
                    }
                    SynthesisError::layout(
                        "cam.max_lift",
                        format!(
                            "the lever jams along the synthesis motion (cam rising with \
                             {eccentric}) at cam lift {h1:.3} mm of {:.3} mm: {reason}",
                            layout.cam.max_lift,
                        ),
                    )
                } else {
                    SynthesisError::geometry(
                        format!("working-curve synthesis at cam lift {h1:.4} mm"),
                        e,
                    )
                }
            })?;
            ts.push(u);
            pts.push(pose.inverse().apply(p3));
        }
        let pitch = SplineCurve::new(&ts, &pts, Ends::Natural)
            .map_err(|e| SynthesisError::geometry("working-curve spline", e))?;
        let center = layout.guide_point;
        let transition = pitch.eval(0.0);
        let d0 = pitch.deriv(0.0);
        let radial = transition - center;
        let direction = radial.cross(d0).signum();
        // Arc tangent at the transition, pointing the way the lift area goes.
        let arc_tangent = radial.perp() * direction;
        let corner = arc_tangent.cross(d0).atan2(arc_tangent.dot(d0)).abs();
        let toward_center = if pitch.left_normal(0.5).dot(center - pitch.eval(0.5)) > 0.0 {
            1.0
        } else {
            -1.0
        };
        Ok(WorkingCurve {
            pitch,
            center,
            arc_pitch_radius: layout.guide.radius,
            roller_radius: layout.rocker.roller_radius,
            transition,
            transition_angle: radial.angle(),
            direction,
            corner,
            toward_center,
            u_max: 1.0 + 0.5 * PAD,
        })
    }

    /// The working-curve contour point at lift-area parameter `u` (pitch offset toward G).
    pub fn contour_point(&self, u: f64) -> Point {
        self.pitch
            .offset_point(u, self.toward_center * self.roller_radius)
    }

    /// The rocker contact for a lever pose. `hint` is the lift-area parameter of the previous
    /// contact (continuation); 0 is a fine start when there is none.
    ///
    /// # Tolerance
    ///
    /// The roller centre lies on the pitch curve within 1e-12 mm (Newton residual in distance).
    ///
    /// # Errors
    ///
    /// The solve does not converge (diagnostics attached), or the contact runs off the end of
    /// the lift area.
    #[inline]
    pub fn rocker_contact(
        &self,
        layout: &Layout,
        pose: &Rigid,
        hint: f64,
    ) -> Result<RockerContact, GeometryError> {
        let inv = pose.inverse();
        let p30 = layout.rocker.roller_center;
        let p3_lever = inv.apply(p30);
        let side = self.direction * (self.transition - self.center).cross(p3_lever - self.center);
        let along = (self.transition - self.center).dot(p3_lever - self.center);
        // On the arc, or within 1e-12 mm (along the arc) of the transition point: rounding in
        // the pose must not lift the valve where the roller sits exactly at the transition (a
        // static eccentric at full lift on the cam's base circle).
        if side <= TRANSITION_TOL * self.arc_pitch_radius && along > 0.0 {
            return Ok(RockerContact {
                u: None,
                rot: Rot::IDENTITY,
                lift: 0.0,
            });
        }
        let a = inv.apply(layout.rocker.pivot);
        let arm = p30 - layout.rocker.pivot;
        let l2 = arm.length_squared();
        let f = |u: f64| {
            let (w, dw) = self.pitch.point_d1(u);
            let r = w - a;
            (r.length_squared() - l2, 2.0 * r.dot(dw))
        };
        let scale = l2.sqrt();
        let f_tol = 2e-12 * scale;
        let contact_at = |u: f64| {
            let p3 = pose.apply(self.pitch.eval(u));
            let rot =
                Rot::between_unit(arm * (1.0 / scale), (p3 - layout.rocker.pivot).normalize());
            RockerContact {
                u: Some(u),
                rot,
                lift: layout.valve_lift(rot),
            }
        };
        match roots::newton(f, hint.clamp(0.0, self.u_max), 1e-14, f_tol, 0.05, 40) {
            Ok(root) if (-1e-9..=self.u_max).contains(&root.x) => Ok(contact_at(root.x)),
            // A poor hint (a jump in the input, the first contact of a run): scan the lift area
            // for every crossing of the rocker circle and take the one that opens the valve
            // furthest — the roller cannot sit inside the lever.
            _ => {
                const SCAN: usize = 64;
                let mut best: Option<RockerContact> = None;
                let mut last: Option<GeometryError> = None;
                let (mut a0, mut f0) = (0.0, f(0.0).0);
                for k in 1..=SCAN {
                    let b0 = self.u_max * k as f64 / SCAN as f64;
                    let fb = f(b0).0;
                    if f0.signum() != fb.signum() {
                        match roots::bracketed(f, a0, b0, 1e-15, f_tol, 100) {
                            Ok(r) => {
                                let c = contact_at(r.x);
                                if best.is_none_or(|b| c.lift > b.lift) {
                                    best = Some(c);
                                }
                            }
                            Err(e) => last = Some(e),
                        }
                    }
                    (a0, f0) = (b0, fb);
                }
                best.ok_or(last.unwrap_or(GeometryError::NotBracketed {
                    a: 0.0,
                    b: self.u_max,
                    fa: f(0.0).0,
                    fb: f0,
                }))
            }
        }
    }

    /// How far the zero-lift arc must reach back from the transition point, radians: the
    /// roller's lever-frame angle at the extreme positions of the cycle (both disks on base,
    /// each alone at maximum; with a static eccentric: cam on base and at full lift at both ends
    /// of the control range) plus a 5° margin.
    ///
    /// # Errors
    ///
    /// A jam at one of those positions.
    pub fn zero_lift_span(&self, layout: &Layout) -> Result<f64, GeometryError> {
        let mut span: f64 = 0.0;
        let mut poses = Vec::new();
        match layout.static_eccentric {
            // Cam on base and at full lift, at both ends of the control range (and at the
            // full-lift setting).
            Some(se) => {
                for h1 in [0.0, layout.cam.max_lift] {
                    for g in [se.control.0, se.control.1, 0.0] {
                        poses.push(layout.pose_static(h1, g)?);
                    }
                }
            }
            None => {
                for (h1, h2) in [
                    (0.0, 0.0),
                    (layout.cam.max_lift, 0.0),
                    (0.0, layout.eccentric.max_lift),
                ] {
                    poses.push(layout.pose_at(h1, h2)?);
                }
            }
        }
        for pose in &poses {
            let a = layout.roller_angle_in_lever(pose);
            span = span.max(self.direction * hvvt_geometry::wrap_angle(self.transition_angle - a));
        }
        Ok(span + 5f64.to_radians())
    }

    /// The contour as one curve (zero-lift arc reaching `span` radians back, lift area up to
    /// `u_end`), for drawings.
    pub fn contour(&self, span: f64, u_end: f64) -> WorkingContour<'_> {
        WorkingContour {
            curve: self,
            span,
            u_end: u_end.min(self.u_max),
        }
    }

    /// The contour of the zero-lift arc: centre G, radius R_g − r3.
    pub fn arc_contour_radius(&self) -> f64 {
        self.arc_pitch_radius - self.roller_radius
    }

    /// Unit direction from G to the transition point.
    pub fn transition_direction(&self) -> Vec2 {
        (self.transition - self.center).normalize()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::tests::reference_input;

    #[test]
    fn synthesis_motion_gives_the_prescribed_lift() {
        let (l, _) = Layout::resolve(&reference_input()).unwrap();
        let wc = WorkingCurve::synthesize(&l, 1000).unwrap();
        // Between knots, along the synthesis motion, the contact must give V_max·u.
        let mut hint = 0.0;
        for k in 1..1000 {
            let u = (k as f64 + 0.37) / 1000.0;
            let pose = l.pose_at(u * l.cam.max_lift, l.eccentric.max_lift).unwrap();
            let c = wc.rocker_contact(&l, &pose, hint).unwrap();
            hint = c.u.unwrap_or(0.0);
            assert!(
                (c.lift - l.valve_max_lift * u).abs() < 1e-7,
                "u {u}: lift {}",
                c.lift
            );
        }
    }

    #[test]
    fn zero_lift_corners_give_zero_lift() {
        let (l, _) = Layout::resolve(&reference_input()).unwrap();
        let wc = WorkingCurve::synthesize(&l, 1000).unwrap();
        // Cam on its base circle: no lift whatever the eccentric does; eccentric on its base
        // circle: no lift whatever the cam does.
        for k in 0..=50 {
            let s = k as f64 / 50.0;
            for (h1, h2) in [(0.0, s * l.eccentric.max_lift), (s * l.cam.max_lift, 0.0)] {
                let pose = l.pose_at(h1, h2).unwrap();
                let c = wc.rocker_contact(&l, &pose, 0.0).unwrap();
                assert!(c.lift.abs() < 1e-9, "h1 {h1} h2 {h2}: lift {}", c.lift);
            }
        }
        assert!(wc.corner > 0.0);
    }
}
