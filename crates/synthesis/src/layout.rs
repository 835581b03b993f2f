//! The resolved kinematic layout (docs/conventions.md) and the closed-form positions of the mechanism
//! along the synthesis motions.
//!
//! Every point is in the head frame in the reference configuration: both rollers on their
//! disks' base circles, valve closed. The lever frame is the head frame there, so a lever pose
//! is the rigid motion that carries reference coordinates to the current ones.

use crate::disk::{StaticEccentric, StaticEccentricInput};
use crate::{SynthesisError, Transfer};
use hvvt_geometry::{Circle, Point, Rigid, Rot, Vec2};

/// Sense of rotation of a disk, seen in the head frame (y up).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sense {
    /// Counter-clockwise.
    Ccw,
    /// Clockwise.
    Cw,
}

impl Sense {
    /// +1 for counter-clockwise, −1 for clockwise.
    #[inline]
    pub fn sign(self) -> f64 {
        match self {
            Sense::Ccw => 1.0,
            Sense::Cw => -1.0,
        }
    }

    /// "ccw" or "cw".
    pub fn name(self) -> &'static str {
        match self {
            Sense::Ccw => "ccw",
            Sense::Cw => "cw",
        }
    }
}

/// A rotating disk (cam or eccentric) and its roller on the lever.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disk {
    /// Shaft centre.
    pub center: Point,
    /// Sense of rotation.
    pub sense: Sense,
    /// Base (zero-lift) circle radius of the contour, mm.
    pub base_radius: f64,
    /// Maximum lift of the roller centre above the base pitch circle, mm.
    pub max_lift: f64,
    /// Roller radius, mm.
    pub roller_radius: f64,
}

impl Disk {
    /// Radius of the base pitch circle: base radius plus roller radius.
    #[inline]
    pub fn base_pitch_radius(&self) -> f64 {
        self.base_radius + self.roller_radius
    }
}

/// The roller finger follower.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rocker {
    /// Pivot on the lash adjuster.
    pub pivot: Point,
    /// Roller centre with the valve closed, P3(0).
    pub roller_center: Point,
    /// Roller radius, mm.
    pub roller_radius: f64,
    /// Centre of the circular pad on the valve tip with the valve closed, Q(0).
    pub pad_center: Point,
    /// Pad radius, mm (for drawings; the lift is exact for any pad radius on a flat tip).
    pub pad_radius: f64,
}

/// Which lever point the circular guide carries (issue 13).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Guided {
    /// G = P1: the guide roller on the cam-roller axle (HVVT, UniValve).
    CamRoller,
    /// G = P2: the guide roller on the eccentric-roller axle (UpValve): with the eccentric at a
    /// fixed lift P2 is a fixed pivot.
    EccentricRoller,
    /// A third lever point, a gate roller running in the circular guide (VALVETRONIC-type): the
    /// pose comes from a 3 × 3 Newton system.
    Separate,
}

impl Guided {
    /// "cam roller", "eccentric roller" or "gate roller".
    pub fn name(self) -> &'static str {
        match self {
            Guided::CamRoller => "cam roller",
            Guided::EccentricRoller => "eccentric roller",
            Guided::Separate => "gate roller",
        }
    }
}

/// Steps of the continuation from the reference configuration of the gate-roller pose: at
/// most this much lift (mm) or control angle (rad) per step.
const GATE_STEP_MM: f64 = 0.5;
const GATE_STEP_RAD: f64 = 0.035;
/// Residual of the gate-roller pose solve, mm.
pub const GATE_TOL: f64 = 1e-12;

/// The resolved layout of one HVVT valve train.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// Camshaft ("opening cam") disk; its roller axle is P1.
    pub cam: Disk,
    /// Eccentric shaft ("closing cam") disk; its roller axle is P2.
    pub eccentric: Disk,
    /// Cam roller axle P1 in the reference configuration.
    pub p1: Point,
    /// Eccentric roller axle P2 in the reference configuration.
    pub p2: Point,
    /// The guide point G in the reference configuration (P1, P2 or a gate roller).
    pub guide_point: Point,
    /// Which lever point G is.
    pub guided: Guided,
    /// The circular guide of G: centre O_g, radius R_g.
    pub guide: Circle,
    /// The rocker.
    pub rocker: Rocker,
    /// Unit valve opening direction u.
    pub valve_direction: Vec2,
    /// Maximum valve lift V_max, mm.
    pub valve_max_lift: f64,
    /// Transfer law of the working curve.
    pub transfer: Transfer,
    /// `Some` for a static eccentric (UniValve): the eccentric circle, turned to a control
    /// angle. Then `eccentric.base_radius` is the circle's lowest point about the shaft centre
    /// (radius − eccentricity) and `eccentric.max_lift` twice the eccentricity, and no H2 is
    /// derived.
    pub static_eccentric: Option<StaticEccentric>,
}

/// Everything a layout can be given; `None` fields are derived (docs/conventions.md: Synthesis).
#[derive(Clone, Debug, PartialEq)]
pub struct LayoutInput {
    /// Cam disk; `max_lift` is required.
    pub cam: Disk,
    /// Eccentric disk; `max_lift` is `eccentric_max_lift` below.
    pub eccentric: Disk,
    /// Eccentric maximum lift H2: derived from the zero-lift corners when `None`, checked when
    /// given.
    pub eccentric_max_lift: Option<f64>,
    /// P1.
    pub p1: Point,
    /// P2.
    pub p2: Point,
    /// Guide point G: P1 when `None` or equal to P1 (within [`LAYOUT_TOLERANCE`]), P2 when
    /// equal to P2, otherwise a separate gate roller on the lever.
    pub guide_point: Option<Point>,
    /// Guide centre; defaults to the closed rocker-roller centre (zero-lift principle).
    pub guide_center: Option<Point>,
    /// Guide radius; derived as |G − O_g| when omitted, checked when given.
    pub guide_radius: Option<f64>,
    /// The rocker.
    pub rocker: Rocker,
    /// Valve opening direction (normalised here).
    pub valve_direction: Vec2,
    /// V_max.
    pub valve_max_lift: f64,
    /// Transfer law.
    pub transfer: Transfer,
    /// A static eccentric (UniValve) instead of a rotating one; `eccentric.base_radius` and
    /// `eccentric_max_lift` are then unused.
    pub static_eccentric: Option<StaticEccentricInput>,
}

/// How a derived or checked layout value came about.
#[derive(Clone, Debug, PartialEq)]
pub struct Derivation {
    /// Spec field, e.g. `eccentric.max_lift`.
    pub field: &'static str,
    /// The value used, in `unit`.
    pub value: f64,
    /// `"mm"`, or `"deg"` for an angle.
    pub unit: &'static str,
    /// The given value when the spec had one (then `value` is the derived one and the two
    /// agree within `tolerance`).
    pub given: Option<f64>,
    /// Agreement required between given and derived, mm.
    pub tolerance: f64,
}

/// Given-vs-derived agreement for points and radii, mm.
pub const LAYOUT_TOLERANCE: f64 = 1e-6;

fn positive(field: &str, v: f64) -> Result<(), SynthesisError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(SynthesisError::layout(
            field,
            format!("must be a positive length in mm, got {v}"),
        ))
    }
}

fn finite_point(field: &str, p: Point) -> Result<(), SynthesisError> {
    if p.is_finite() {
        Ok(())
    } else {
        Err(SynthesisError::layout(
            field,
            "must be finite coordinates in mm",
        ))
    }
}

/// Resolves a static eccentric: offset finite, control range finite and ordered, radius
/// derived from P2 or checked against it.
fn resolve_static(
    i: &LayoutInput,
    se: &StaticEccentricInput,
) -> Result<StaticEccentric, SynthesisError> {
    if !(se.offset.x.is_finite() && se.offset.y.is_finite()) {
        return Err(SynthesisError::layout(
            "eccentric.offset",
            "must be finite coordinates in mm",
        ));
    }
    let (a, b) = se.control;
    if !(a.is_finite() && b.is_finite()) || b < a {
        return Err(SynthesisError::layout(
            "eccentric.control",
            "must be a finite range [from, to] with from <= to, degrees",
        ));
    }
    if (b - a) > std::f64::consts::TAU {
        return Err(SynthesisError::layout(
            "eccentric.control",
            "spans more than a whole turn",
        ));
    }
    let m0 = i.eccentric.center + se.offset;
    let rho = i.p2.distance(m0);
    let derived = rho - i.eccentric.roller_radius;
    let radius = match se.radius {
        Some(r) => {
            positive("eccentric.radius", r)?;
            if (r + i.eccentric.roller_radius - rho).abs() > LAYOUT_TOLERANCE {
                return Err(SynthesisError::layout(
                    "lever.eccentric_roller",
                    format!(
                        "the eccentric roller must sit on the eccentric circle at control angle 0: |P2 − (E + offset)| = {rho:.6} mm, eccentric.radius + eccentric.roller_radius = {:.6} mm",
                        r + i.eccentric.roller_radius
                    ),
                ));
            }
            r
        }
        None => {
            if !(derived > 0.0) {
                return Err(SynthesisError::layout(
                    "eccentric.radius",
                    format!("derived as |P2 − (E + offset)| − roller radius = {derived:.6} mm: P2 lies inside the roller's reach of the circle centre"),
                ));
            }
            derived
        }
    };
    let out = StaticEccentric {
        offset: se.offset,
        radius,
        control: se.control,
    };
    if !(out.eccentricity() < radius) {
        return Err(SynthesisError::layout(
            "eccentric.offset",
            format!(
                "the eccentricity {:.6} mm must be smaller than the eccentric circle radius {radius:.6} mm",
                out.eccentricity()
            ),
        ));
    }
    Ok(out)
}

impl Layout {
    /// Resolves and checks a layout: radii positive, rollers on their base circles, G on the
    /// guide, the zero-lift corners closable; derives what is omitted.
    ///
    /// # Errors
    ///
    /// [`SynthesisError::Layout`] naming the spec field and the reason.
    pub fn resolve(input: &LayoutInput) -> Result<(Layout, Vec<Derivation>), SynthesisError> {
        let i = input;
        for (f, v) in [
            ("cam.base_radius", i.cam.base_radius),
            ("cam.max_lift", i.cam.max_lift),
            ("cam.roller_radius", i.cam.roller_radius),
            ("eccentric.roller_radius", i.eccentric.roller_radius),
            ("rocker.roller_radius", i.rocker.roller_radius),
            ("rocker.pad_radius", i.rocker.pad_radius),
            ("valve.max_lift", i.valve_max_lift),
        ] {
            positive(f, v)?;
        }
        if i.static_eccentric.is_none() {
            positive("eccentric.base_radius", i.eccentric.base_radius)?;
        }
        if let Some(h2) = i.eccentric_max_lift {
            if i.static_eccentric.is_some() {
                return Err(SynthesisError::layout(
                    "eccentric.max_lift",
                    "a static eccentric has no maximum lift H2 (its circle and offset fix P2)",
                ));
            }
            positive("eccentric.max_lift", h2)?;
        }
        for (f, p) in [
            ("cam.center", i.cam.center),
            ("eccentric.center", i.eccentric.center),
            ("lever.cam_roller", i.p1),
            ("lever.eccentric_roller", i.p2),
            ("rocker.pivot", i.rocker.pivot),
            ("rocker.roller_center", i.rocker.roller_center),
            ("rocker.pad_center", i.rocker.pad_center),
        ] {
            finite_point(f, p)?;
        }
        let ulen = i.valve_direction.length();
        if !(ulen.is_finite() && ulen > 0.0) {
            return Err(SynthesisError::layout(
                "valve.direction",
                "must be a non-zero vector",
            ));
        }
        if let Some(u_r) = i.transfer.ramp_share() {
            if !(u_r > 0.0 && u_r < 1.0) {
                return Err(SynthesisError::layout(
                    "working_curve.ramp",
                    format!("ramp share of the cam lift must lie in (0, 1), got {u_r}"),
                ));
            }
        }
        let (g, guided) = match i.guide_point {
            None => (i.p1, Guided::CamRoller),
            Some(g) if g.distance(i.p1) <= LAYOUT_TOLERANCE => (i.p1, Guided::CamRoller),
            Some(g) if g.distance(i.p2) <= LAYOUT_TOLERANCE => (i.p2, Guided::EccentricRoller),
            Some(g) => {
                finite_point("lever.guide_point", g)?;
                (g, Guided::Separate)
            }
        };
        let d1 = i.p1.distance(i.cam.center);
        if (d1 - i.cam.base_pitch_radius()).abs() > LAYOUT_TOLERANCE {
            return Err(SynthesisError::layout(
                "lever.cam_roller",
                format!(
                    "the cam roller must sit on the base circle in the reference configuration: |P1 − C| = {d1:.6} mm, cam.base_radius + cam.roller_radius = {:.6} mm",
                    i.cam.base_pitch_radius()
                ),
            ));
        }
        let stat = match i.static_eccentric {
            Some(se) => Some(resolve_static(i, &se)?),
            None => None,
        };
        let d2 = i.p2.distance(i.eccentric.center);
        if stat.is_none() && (d2 - i.eccentric.base_pitch_radius()).abs() > LAYOUT_TOLERANCE {
            return Err(SynthesisError::layout(
                "lever.eccentric_roller",
                format!(
                    "the eccentric roller must sit on the base circle in the reference configuration: |P2 − E| = {d2:.6} mm, eccentric.base_radius + eccentric.roller_radius = {:.6} mm",
                    i.eccentric.base_pitch_radius()
                ),
            ));
        }
        if i.p1.distance(i.p2) < LAYOUT_TOLERANCE {
            return Err(SynthesisError::layout(
                "lever.eccentric_roller",
                "coincides with the cam roller axle",
            ));
        }
        let mut derived = Vec::new();
        let guide_center = i.guide_center.unwrap_or(i.rocker.roller_center);
        let r_g = g.distance(guide_center);
        if let Some(given) = i.guide_radius {
            positive("guide.radius", given)?;
            if (given - r_g).abs() > LAYOUT_TOLERANCE {
                return Err(SynthesisError::layout(
                    "guide.radius",
                    format!("given {given:.6} mm, but the guide point lies {r_g:.6} mm from the guide centre"),
                ));
            }
        }
        derived.push(Derivation {
            field: "guide.radius",
            value: r_g,
            given: i.guide_radius,
            tolerance: LAYOUT_TOLERANCE,
            unit: "mm",
        });
        if guided == Guided::Separate && r_g <= i.rocker.roller_radius {
            return Err(SynthesisError::layout(
                "lever.guide_point",
                format!("the gate roller lies {r_g:.3} mm from the guide centre: the zero-lift arc about it needs more than the rocker roller radius {:.3} mm", i.rocker.roller_radius),
            ));
        }
        if r_g <= i.rocker.roller_radius {
            return Err(SynthesisError::layout(
                "guide.radius",
                format!("{r_g:.3} mm leaves no zero-lift arc (must exceed rocker.roller_radius)"),
            ));
        }
        let eccentric = match &stat {
            Some(se) => Disk {
                base_radius: se.radius - se.eccentricity(),
                max_lift: 2.0 * se.eccentricity(),
                ..i.eccentric
            },
            None => Disk {
                max_lift: i.eccentric_max_lift.unwrap_or(f64::NAN),
                ..i.eccentric
            },
        };
        let mut layout = Layout {
            cam: i.cam,
            eccentric,
            p1: i.p1,
            p2: i.p2,
            guide_point: g,
            guided,
            guide: Circle::new(guide_center, r_g),
            rocker: i.rocker,
            valve_direction: i.valve_direction * (1.0 / ulen),
            valve_max_lift: i.valve_max_lift,
            transfer: i.transfer.clone(),
            static_eccentric: stat,
        };
        // The rocker must be able to reach V_max.
        layout
            .rocker_angle_for_lift(layout.valve_max_lift)
            .map_err(|_| {
                SynthesisError::layout(
                    "valve.max_lift",
                    format!(
                        "{} mm is beyond what the rocker can open",
                        layout.valve_max_lift
                    ),
                )
            })?;
        // Both synthesis end positions must exist.
        if guided == Guided::CamRoller {
            layout
                .p1_at(0.0)
                .map_err(|e| SynthesisError::layout("guide", e.to_string()))?;
            layout.p1_at(layout.cam.max_lift).map_err(|_| {
                SynthesisError::layout(
                    "cam.max_lift",
                    format!(
                        "the lever jams at full cam lift: {}",
                        layout.jam_reason(layout.cam.max_lift, 0.0)
                    ),
                )
            })?;
        } else if stat.is_none() {
            layout
                .pose_at(0.0, 0.0)
                .map_err(|e| SynthesisError::layout("guide", e.to_string()))?;
            layout.pose_at(layout.cam.max_lift, 0.0).map_err(|_| {
                SynthesisError::layout(
                    "cam.max_lift",
                    format!(
                        "the lever jams at full cam lift: {}",
                        layout.jam_reason(layout.cam.max_lift, 0.0)
                    ),
                )
            })?;
        }
        if let Some(se) = stat {
            derived.push(Derivation {
                field: "eccentric.radius",
                value: se.radius,
                given: i.static_eccentric.and_then(|x| x.radius),
                tolerance: LAYOUT_TOLERANCE,
                unit: "mm",
            });
            layout.synthesis_pose(0.0).map_err(|e| {
                SynthesisError::layout("eccentric", format!("the lever cannot close: {e}"))
            })?;
            layout.synthesis_pose(layout.cam.max_lift).map_err(|e| {
                SynthesisError::layout(
                    "cam.max_lift",
                    format!("the lever jams at full cam lift on the static eccentric: {e}"),
                )
            })?;
            if let Some(g) = layout.zero_lift_control_angle()? {
                derived.push(Derivation {
                    field: "eccentric.zero_lift_angle",
                    value: g.to_degrees(),
                    given: None,
                    tolerance: 1e-9,
                    unit: "deg",
                });
            }
            return Ok((layout, derived));
        }
        let h2 = layout.corner_eccentric_lift()?;
        if let Some(given) = i.eccentric_max_lift {
            if (given - h2).abs() > LAYOUT_TOLERANCE {
                return Err(SynthesisError::layout(
                    "eccentric.max_lift",
                    format!(
                        "given {given:.6} mm, but the zero-lift corners need {h2:.6} mm (margin {:+.6} mm)",
                        given - h2
                    ),
                ));
            }
        }
        layout.eccentric.max_lift = h2;
        derived.push(Derivation {
            field: "eccentric.max_lift",
            value: h2,
            given: i.eccentric_max_lift,
            tolerance: LAYOUT_TOLERANCE,
            unit: "mm",
        });
        Ok((layout, derived))
    }

    /// |P2 − P1|, the lever's roller-axle distance.
    #[inline]
    pub fn axle_distance(&self) -> f64 {
        self.p1.distance(self.p2)
    }

    /// Which intersection of the lift circle with the guide P1 takes (left of C → O_g or right),
    /// fixed by the reference configuration.
    #[inline]
    fn p1_side(&self) -> f64 {
        (self.guide.center - self.cam.center).cross(self.p1 - self.cam.center)
    }

    #[inline]
    fn p2_side(&self) -> f64 {
        (self.eccentric.center - self.p1).cross(self.p2 - self.p1)
    }

    /// P1 at cam lift `h1` (roller centre on the circle of radius base pitch + h1 about C, and on
    /// the guide): exact closed form.
    ///
    /// # Errors
    ///
    /// The circles do not meet (the lever leaves the guide: a jam).
    pub fn p1_at(&self, h1: f64) -> Result<Point, hvvt_geometry::GeometryError> {
        let lift = Circle::new(self.cam.center, self.cam.base_pitch_radius() + h1);
        Ok(lift.intersect(&self.guide)?.on_side(self.p1_side()))
    }

    /// P2 at eccentric lift `h2` with P1 at `p1`: exact closed form.
    ///
    /// # Errors
    ///
    /// The circles do not meet.
    pub fn p2_at(&self, p1: Point, h2: f64) -> Result<Point, hvvt_geometry::GeometryError> {
        let lever = Circle::new(p1, self.axle_distance());
        let lift = Circle::new(
            self.eccentric.center,
            self.eccentric.base_pitch_radius() + h2,
        );
        let m = lever.intersect(&lift)?;
        // Side of the line P1 → E that P2 lies on, as in the reference configuration.
        let side = self.p2_side();
        let e = self.eccentric.center - p1;
        Ok(if e.cross(m.left - p1).signum() == side.signum() {
            m.left
        } else {
            m.right
        })
    }

    /// The pitch circle P2 rides on with a static eccentric at control angle `gamma`
    /// (radians): centre E + offset turned by s_e·γ, radius circle + roller. `None` for a
    /// rotating eccentric.
    pub fn static_pitch_circle(&self, gamma: f64) -> Option<Circle> {
        self.static_eccentric.map(|se| {
            Circle::new(
                self.eccentric.center + se.offset_at(self.eccentric.sense, gamma),
                se.radius + self.eccentric.roller_radius,
            )
        })
    }

    /// P2 on the circle `circle` with P1 at `p1`: the meet of the circle of the axle distance
    /// about P1 with `circle`, on the side of the line P1 → circle centre that the reference
    /// configuration has (with `reference_center` the circle's centre there).
    ///
    /// # Errors
    ///
    /// The circles do not meet.
    pub fn p2_on(
        &self,
        p1: Point,
        circle: &Circle,
        reference_center: Point,
    ) -> Result<Point, hvvt_geometry::GeometryError> {
        let m = Circle::new(p1, self.axle_distance()).intersect(circle)?;
        let side = (reference_center - self.p1).cross(self.p2 - self.p1);
        let e = circle.center - p1;
        Ok(if e.cross(m.left - p1).signum() == side.signum() {
            m.left
        } else {
            m.right
        })
    }

    /// The lever pose at cam lift `h1` with a static eccentric at control angle `gamma`
    /// (radians).
    ///
    /// # Errors
    ///
    /// A jam, or a rotating eccentric (no static circle).
    pub fn pose_static(&self, h1: f64, gamma: f64) -> Result<Rigid, hvvt_geometry::GeometryError> {
        let (Some(c), Some(c0)) = (
            self.static_pitch_circle(gamma),
            self.static_pitch_circle(0.0),
        ) else {
            return Err(hvvt_geometry::GeometryError::InvalidArgument(
                "not a static eccentric",
            ));
        };
        if self.guided != Guided::CamRoller {
            let cam = |t: f64| Circle::new(self.cam.center, self.cam.base_pitch_radius() + t * h1);
            return match self.guided {
                Guided::EccentricRoller => self.pose_guided_p2(&cam(1.0), &c, c0.center),
                _ => {
                    let n = ((h1.abs() / GATE_STEP_MM).max(gamma.abs() / GATE_STEP_RAD))
                        .ceil()
                        .max(1.0) as usize;
                    self.pose_gate_continued(n, |t| {
                        let ct = self
                            .static_pitch_circle(t * gamma)
                            .unwrap_or(Circle::new(c.center, c.radius));
                        (cam(t), ct)
                    })
                }
            };
        }
        let p1 = self.p1_at(h1)?;
        let p2 = self.p2_on(p1, &c, c0.center)?;
        Ok(self.lever_pose(p1, p2))
    }

    /// G = P2: P2 where the guide meets the eccentric circle `ecc` (on the side of the line
    /// from the circle's centre to O_g the reference configuration has, with `ecc_ref` the
    /// circle's centre there), then P1 where the circle of the axle distance about P2 meets
    /// `cam` (on the reference side of the line P2 → C). Exact closed form.
    ///
    /// # Errors
    ///
    /// The circles do not meet (a jam).
    pub fn pose_guided_p2(
        &self,
        cam: &Circle,
        ecc: &Circle,
        ecc_ref: Point,
    ) -> Result<Rigid, hvvt_geometry::GeometryError> {
        let side2 = (self.guide.center - ecc_ref).cross(self.p2 - ecc_ref);
        let p2 = ecc.intersect(&self.guide)?.on_side(side2);
        let p1 = self.p1_about_p2(p2, cam)?;
        Ok(self.lever_pose(p1, p2))
    }

    /// P1 at the axle distance from `p2` on the circle `cam`, on the side of the line P2 → C
    /// the reference configuration has (G = P2).
    ///
    /// # Errors
    ///
    /// The circles do not meet.
    pub fn p1_about_p2(
        &self,
        p2: Point,
        cam: &Circle,
    ) -> Result<Point, hvvt_geometry::GeometryError> {
        let side1 = (self.cam.center - self.p2).cross(self.p1 - self.p2);
        Ok(Circle::new(p2, self.axle_distance())
            .intersect(cam)?
            .on_side(side1))
    }

    /// The gate-roller pose with P1 on the circle `cam`, P2 on `ecc` and G on the guide,
    /// refined from `hint` by [`crate::pose::solve_three`].
    ///
    /// # Tolerance
    ///
    /// All three constraints hold within [`GATE_TOL`] mm.
    ///
    /// # Errors
    ///
    /// The Newton solve fails (its diagnostics).
    pub fn pose_gate(
        &self,
        cam: &Circle,
        ecc: &Circle,
        hint: Rigid,
    ) -> Result<Rigid, hvvt_geometry::GeometryError> {
        let guide = self.guide;
        crate::pose::solve_three(
            [self.guide_point, self.p1, self.p2],
            |i, p| match i {
                0 => crate::pose::on_circle(p, guide.center, guide.radius),
                1 => crate::pose::on_circle(p, cam.center, cam.radius),
                _ => crate::pose::on_circle(p, ecc.center, ecc.radius),
            },
            hint,
            GATE_TOL,
            60,
        )
    }

    /// The gate-roller pose reached by continuation from the reference configuration: `n`
    /// steps along `circles(t)` (cam and eccentric circles, t from 0, the reference, to 1), each
    /// solve starting from the last, so that the lever stays on the branch it is assembled in.
    fn pose_gate_continued(
        &self,
        n: usize,
        circles: impl Fn(f64) -> (Circle, Circle),
    ) -> Result<Rigid, hvvt_geometry::GeometryError> {
        let mut pose = Rigid::IDENTITY;
        for k in 1..=n {
            let (c, e) = circles(k as f64 / n as f64);
            pose = self.pose_gate(&c, &e, pose)?;
        }
        Ok(pose)
    }

    /// The lever pose along the synthesis motion at cam lift `h1`: the eccentric at maximum
    /// lift H2 (rotating) or at its full-lift control angle 0 (static).
    ///
    /// # Errors
    ///
    /// A jam.
    pub fn synthesis_pose(&self, h1: f64) -> Result<Rigid, hvvt_geometry::GeometryError> {
        if self.static_eccentric.is_some() {
            self.pose_static(h1, 0.0)
        } else {
            self.pose_at(h1, self.eccentric.max_lift)
        }
    }

    /// With a static eccentric: the smallest control angle in (0°, 180°] (radians) at which the
    /// cam at full lift leaves the rocker roller exactly at the transition point — from there on
    /// the valve stays closed (the analogue of HVVT's zero-lift corners). `None` when no control
    /// angle up to 180° gets there, or for a rotating eccentric.
    ///
    /// # Tolerance
    ///
    /// The roller's lever-frame angle matches the transition's within 1e-13 rad.
    ///
    /// # Errors
    ///
    /// A jam on the way.
    pub fn zero_lift_control_angle(&self) -> Result<Option<f64>, SynthesisError> {
        if self.static_eccentric.is_none() {
            return Ok(None);
        }
        let target = (self.rocker.roller_center - self.guide_point).angle();
        let h1 = self.cam.max_lift;
        let f = |g: f64| -> Result<f64, hvvt_geometry::GeometryError> {
            let pose = self.pose_static(h1, g)?;
            Ok(hvvt_geometry::wrap_angle(
                self.roller_angle_in_lever(&pose) - target,
            ))
        };
        let jam = |g: f64, e: hvvt_geometry::GeometryError| {
            SynthesisError::layout(
                "eccentric.control",
                format!(
                    "the lever jams at full cam lift and control angle {:.2}°: {e}",
                    g.to_degrees()
                ),
            )
        };
        let f0 = f(0.0).map_err(|e| jam(0.0, e))?;
        let step = 0.5f64.to_radians();
        let (mut lo, mut flo) = (0.0, f0);
        for k in 1..=360 {
            let g = k as f64 * step;
            let fg = match f(g) {
                Ok(v) => v,
                // The circles no longer meet far from the full-lift setting: no zero-lift angle.
                Err(_) => return Ok(None),
            };
            if fg.signum() != flo.signum() {
                let d = |x: f64| {
                    let v = f(x).unwrap_or(f64::NAN);
                    let dx = 1e-7;
                    let dv = (f(x + dx).unwrap_or(f64::NAN) - f(x - dx).unwrap_or(f64::NAN))
                        / (2.0 * dx);
                    (v, dv)
                };
                let root = hvvt_geometry::roots::bracketed(d, lo, g, 1e-14, 1e-13, 200)
                    .map_err(|e| SynthesisError::geometry("zero-lift control angle", e))?;
                return Ok(Some(root.x));
            }
            lo = g;
            flo = fg;
        }
        Ok(None)
    }

    /// The lever pose with the cam roller axle at `p1` and the eccentric roller axle at `p2`.
    #[inline]
    pub fn lever_pose(&self, p1: Point, p2: Point) -> Rigid {
        let d = self.axle_distance();
        let rot = Rot::between_unit((self.p2 - self.p1) * (1.0 / d), (p2 - p1) * (1.0 / d));
        Rigid::carrying(self.p1, p1, rot)
    }

    /// The lever pose at cam lift `h1` and eccentric lift `h2`.
    ///
    /// # Errors
    ///
    /// A jam: the lever cannot reach that position.
    pub fn pose_at(&self, h1: f64, h2: f64) -> Result<Rigid, hvvt_geometry::GeometryError> {
        if self.guided != Guided::CamRoller {
            let cam = |t: f64| Circle::new(self.cam.center, self.cam.base_pitch_radius() + t * h1);
            let ecc = |t: f64| {
                Circle::new(
                    self.eccentric.center,
                    self.eccentric.base_pitch_radius() + t * h2,
                )
            };
            return match self.guided {
                Guided::EccentricRoller => {
                    self.pose_guided_p2(&cam(1.0), &ecc(1.0), self.eccentric.center)
                }
                _ => {
                    let n = (h1.abs().max(h2.abs()) / GATE_STEP_MM).ceil().max(1.0) as usize;
                    self.pose_gate_continued(n, |t| (cam(t), ecc(t)))
                }
            };
        }
        let p1 = self.p1_at(h1)?;
        let p2 = self.p2_at(p1, h2)?;
        Ok(self.lever_pose(p1, p2))
    }

    /// The rocker-roller centre P3(α) for rocker angle α (counter-clockwise positive).
    #[inline]
    pub fn rocker_roller_at(&self, rot: Rot) -> Point {
        self.rocker.pivot + rot.apply(self.rocker.roller_center - self.rocker.pivot)
    }

    /// Valve lift for a rocker rotation: `v = (Q(α) − Q(0)) · u`, exact for a circular pad on a
    /// flat valve tip.
    #[inline]
    pub fn valve_lift(&self, rot: Rot) -> f64 {
        let q = self.rocker.pad_center - self.rocker.pivot;
        (rot.apply(q) - q).dot(self.valve_direction)
    }

    /// The rocker angle that gives valve lift `v` (the branch through α = 0).
    ///
    /// # Errors
    ///
    /// The rocker cannot reach that lift.
    pub fn rocker_angle_for_lift(&self, v: f64) -> Result<f64, hvvt_geometry::GeometryError> {
        let q = self.rocker.pad_center - self.rocker.pivot;
        let a = q.dot(self.valve_direction);
        let b = q.perp().dot(self.valve_direction);
        let r = a.hypot(b);
        let c = (v + a) / r;
        if !(-1.0..=1.0).contains(&c) {
            return Err(hvvt_geometry::GeometryError::InvalidArgument(
                "valve lift beyond the rocker's reach",
            ));
        }
        let phi0 = b.atan2(a);
        // At v = 0, c·r = a and acos(c) = |φ0|: the branch through zero.
        Ok(phi0 - phi0.signum() * c.acos())
    }

    /// Polar angle, about G, of the closed rocker-roller centre seen in the lever frame of
    /// `pose`: where on the zero-lift circle the roller sits.
    #[inline]
    pub fn roller_angle_in_lever(&self, pose: &Rigid) -> f64 {
        let p3 = pose.inverse().apply(self.rocker.roller_center);
        (p3 - self.guide_point).angle()
    }

    /// Which parts part company when the lever cannot follow the cam to lift `h1` with a static
    /// eccentric at its full-lift control angle 0 (the synthesis motion), said in the layout's
    /// terms; for a rotating eccentric, [`Layout::jam_reason`] at its full lift.
    pub fn static_jam_reason(&self, h1: f64) -> String {
        let Some(c) = self.static_pitch_circle(0.0) else {
            return self.jam_reason(h1, self.eccentric.max_lift);
        };
        let circle = format!(
            "the eccentric circle's pitch circle at control angle 0 ({:.3} mm about ({:.3}, {:.3}): \
             the circle plus the roller)",
            c.radius, c.center.x, c.center.y
        );
        if self.guided != Guided::CamRoller {
            return format!(
                "at cam lift {h1:.3} mm the lever cannot keep its guide point G ({}) on the guide \
                 with P2 on {circle}; reduce cam.max_lift, or move the guide or the shafts",
                self.guided.name()
            );
        }
        let Ok(p1) = self.p1_at(h1) else {
            // The cam roller leaves the guide: the eccentric plays no part in it.
            return self.jam_reason(h1, 0.0);
        };
        format!(
            "at cam lift {h1:.3} mm P1 moves to ({:.3}, {:.3}) and P2 can no longer sit on {circle}: \
             {}",
            p1.x,
            p1.y,
            self.p2_out_of_reach(p1, c.center, c.radius, "the circle's centre")
        )
    }

    /// Why P2 cannot lie both on the lever (the lever arm from P1) and on the pitch circle of
    /// radius `radius` about `center` (named `centre`): P1 too far from it, or too close.
    fn p2_out_of_reach(&self, p1: Point, center: Point, radius: f64, centre: &str) -> String {
        let arm = self.axle_distance();
        let d = p1.distance(center);
        if d > arm + radius {
            format!(
                "P1 is then {d:.3} mm from {centre}, more than the lever arm P1→P2 ({arm:.3} mm) plus \
                 the eccentric's pitch radius ({radius:.3} mm): the cam's lift pulls the lever off the \
                 eccentric; move E towards where P1 goes, lengthen the lever arm, or reduce cam.max_lift"
            )
        } else {
            format!(
                "P1 is then {d:.3} mm from {centre}, closer than the difference of the lever arm \
                 P1→P2 ({arm:.3} mm) and the eccentric's pitch radius ({radius:.3} mm): the lever folds \
                 over the eccentric; move E away from P1's path or reduce the lifts"
            )
        }
    }

    /// Which circle pair fails when the lever cannot reach cam lift `h1` and eccentric lift
    /// `h2`, said in the layout's terms (what parts, how far apart, what to change) rather than
    /// as two circles that do not meet.
    pub fn jam_reason(&self, h1: f64, h2: f64) -> String {
        let r_cam = self.cam.base_pitch_radius() + h1;
        if self.guided != Guided::CamRoller {
            let r_ecc = self.eccentric.base_pitch_radius() + h2;
            return match self.pose_at(h1, h2) {
                Ok(_) => {
                    format!("the lever reaches cam lift {h1:.3} mm and eccentric lift {h2:.3} mm")
                }
                Err(e) => format!(
                    "at cam lift {h1:.3} mm and eccentric lift {h2:.3} mm the lever cannot keep \
                     its guide point G ({}, ({:.3}, {:.3})) on the guide ({:.3} mm about ({:.3}, \
                     {:.3})), P1 {r_cam:.3} mm from C and P2 {r_ecc:.3} mm from E ({e}); reduce \
                     the lifts, or move the guide point or the shafts so that the guide crosses \
                     the path G takes",
                    self.guided.name(),
                    self.guide_point.x,
                    self.guide_point.y,
                    self.guide.radius,
                    self.guide.center.x,
                    self.guide.center.y
                ),
            };
        }
        let p1 = match self.p1_at(h1) {
            Ok(p1) => p1,
            Err(_) => {
                let d = self.cam.center.distance(self.guide.center);
                let how = if d > r_cam + self.guide.radius {
                    "the cam roller is lifted off the guide"
                } else {
                    "the cam's lift circle and the guide lie one inside the other"
                };
                return format!(
                    "at {h1:.3} mm of cam lift the cam roller centre P1 must lie {r_cam:.3} mm from C \
                     and on the guide ({:.3} mm about ({:.3}, {:.3}), {d:.3} mm from C): {how}; reduce \
                     cam.max_lift or move the guide so that it crosses the cam's lift circles",
                    self.guide.radius, self.guide.center.x, self.guide.center.y
                );
            }
        };
        if self.p2_at(p1, h2).is_ok() {
            return format!("the lever reaches cam lift {h1:.3} mm and eccentric lift {h2:.3} mm");
        }
        let r_ecc = self.eccentric.base_pitch_radius() + h2;
        let how = self.p2_out_of_reach(p1, self.eccentric.center, r_ecc, "E");
        format!(
            "at cam lift {h1:.3} mm P1 moves to ({:.3}, {:.3}) and the eccentric roller at lift \
             {h2:.3} mm can no longer sit on the lever: {how}",
            p1.x, p1.y
        )
    }

    /// Angle between the eccentric's line of action on P2 (E → P2) and the lever normal at P2,
    /// rad in [0, π/2]: 0 when the eccentric pushes P2 square to the lever P1 → P2, where its
    /// lift turns the lever most.
    fn eccentric_action_angle(&self) -> f64 {
        let lever = (self.p2 - self.p1).normalize();
        let action = (self.p2 - self.eccentric.center).normalize();
        lever.dot(action).abs().clamp(0.0, 1.0).asin()
    }

    /// Why an eccentric on this side of the lever cannot close the zero-lift corners, and where
    /// its centre would work: mirrored across the lever line P1 → P2, its lift turns the lever
    /// the other way (the turning comes from the component of E → P2 across the lever).
    fn wrong_side_reason(&self, f0: f64, slope: f64) -> String {
        let d = (self.p2 - self.p1).normalize();
        let e = self.eccentric.center - self.p1;
        let mirrored = self.p1 + d * (2.0 * d.dot(e)) - e;
        let side = if d.cross(e) > 0.0 { "left" } else { "right" };
        format!(
            "no eccentric lift closes the zero-lift corners: with E ({:.3}, {:.3}) on the {side} \
             of the lever line P1 → P2 the eccentric's lift turns the lever against the cam's (the \
             roller moves {:.3}°/mm away from the {:.3}° the corners need, instead of towards it); \
             put E on the other side of P2, e.g. mirrored across the lever line at ({:.3}, {:.3})",
            self.eccentric.center.x,
            self.eccentric.center.y,
            (slope.abs()).to_degrees(),
            f0.abs().to_degrees(),
            mirrored.x,
            mirrored.y,
        )
    }

    /// The eccentric maximum lift H2 that puts the rocker roller at the same point of the
    /// working curve at both zero-lift corners, (h1 = 0, h2 = H2) and (h1 = H1, h2 = 0)
    /// (docs/conventions.md: Synthesis).
    ///
    /// # Tolerance
    ///
    /// The corner angles agree within 1e-13 rad, i.e. the roller positions within
    /// 1e-13·R_g mm (far below the 1e-6 mm the issue asks for).
    ///
    /// # Errors
    ///
    /// No eccentric lift closes the corners, or the lever jams on the way.
    pub fn corner_eccentric_lift(&self) -> Result<f64, SynthesisError> {
        let pose_b = self.pose_at(self.cam.max_lift, 0.0).map_err(|_| {
            SynthesisError::layout(
                "cam.max_lift",
                format!(
                    "the lever jams at full cam lift: {}",
                    self.jam_reason(self.cam.max_lift, 0.0)
                ),
            )
        })?;
        let target = self.roller_angle_in_lever(&pose_b);
        let p1a = self.p1;
        let f = |h2: f64| -> Result<f64, hvvt_geometry::GeometryError> {
            let pose = if self.guided == Guided::CamRoller {
                let p2 = self.p2_at(p1a, h2)?;
                self.lever_pose(p1a, p2)
            } else {
                self.pose_at(0.0, h2)?
            };
            Ok(hvvt_geometry::wrap_angle(
                self.roller_angle_in_lever(&pose) - target,
            ))
        };
        // Scan outward for a sign change: the angle changes monotonically with h2 in a sane
        // layout; the scan also finds where the lever jams.
        let f0 = f(0.0).map_err(|e| SynthesisError::layout("eccentric", e.to_string()))?;
        if f0 == 0.0 {
            return Err(SynthesisError::layout(
                "eccentric.max_lift",
                "full cam lift alone leaves the roller at the transition: the eccentric has nothing to do",
            ));
        }
        let step = 0.05 * self.eccentric.base_pitch_radius().max(self.cam.max_lift);
        let h_probe = step * 0.1;
        // Which way a little eccentric lift turns the roller, before scanning: a layout whose
        // eccentric turns the lever against the cam's lift never closes the corners, and the
        // scan would only find the jam far away, saying nothing about the cause.
        let f_probe = f(h_probe).map_err(|e| {
            SynthesisError::layout(
                "eccentric.center",
                format!(
                    "the lever jams as soon as the eccentric lifts ({h_probe:.3} mm: {e}): the \
                     eccentric roller cannot move away from E along its lever circle about P1"
                ),
            )
        })?;
        if (f_probe - f0) * f0 >= 0.0 {
            let reason = if self.guided == Guided::CamRoller {
                self.wrong_side_reason(f0, (f_probe - f0) / h_probe)
            } else {
                format!(
                    "no eccentric lift closes the zero-lift corners: with the guide on the {} \
                     the eccentric's lift turns the roller {:.3}°/mm away from the {:.3}° the \
                     corners need, instead of towards it; put E on the other side of P2 or \
                     move the guide point",
                    self.guided.name(),
                    ((f_probe - f0) / h_probe).abs().to_degrees(),
                    f0.abs().to_degrees()
                )
            };
            return Err(SynthesisError::layout("eccentric.center", reason));
        }
        let (mut lo, mut flo) = (0.0, f0);
        let mut hi = f64::NAN;
        for k in 1..=400 {
            // k·step·0.1 exactly as before: the bracket (and so the root's last bits) stays put.
            let h = k as f64 * step * 0.1;
            let fh = match f(h) {
                Ok(v) => v,
                Err(e) => {
                    return Err(SynthesisError::layout(
                        "eccentric.center",
                        format!(
                            "no eccentric lift closes the zero-lift corners: the eccentric turns the \
                             lever the right way but has turned the roller only {:.3}° of the {:.3}° \
                             the cam's full lift turns it when the lever jams at {h:.3} mm of \
                             eccentric lift ({e}); bring E's line of action on P2 closer to \
                             perpendicular to the lever P1→P2 (today {:.1}° from it), or lengthen \
                             the lever arm P1→P2, or reduce cam.max_lift",
                            (f0 - flo).abs().to_degrees(),
                            f0.abs().to_degrees(),
                            self.eccentric_action_angle().to_degrees(),
                        ),
                    ))
                }
            };
            if fh.signum() != flo.signum() {
                hi = h;
                break;
            }
            lo = h;
            flo = fh;
        }
        if hi.is_nan() {
            return Err(SynthesisError::layout(
                "eccentric.center",
                format!(
                    "no eccentric lift up to {:.3} mm closes the zero-lift corners: the eccentric \
                     turns the roller only {:.3}° of the {:.3}° the cam's full lift turns it",
                    400.0 * h_probe,
                    (f0 - flo).abs().to_degrees(),
                    f0.abs().to_degrees()
                ),
            ));
        }
        let g = |h: f64| {
            let v = f(h).unwrap_or(f64::NAN);
            let dh = 1e-7;
            let d = (f(h + dh).unwrap_or(f64::NAN) - f(h - dh).unwrap_or(f64::NAN)) / (2.0 * dh);
            (v, d)
        };
        let root = hvvt_geometry::roots::bracketed(g, lo, hi, 1e-14, 1e-13, 200).map_err(|e| {
            SynthesisError::geometry("eccentric maximum lift from the zero-lift corners", e)
        })?;
        Ok(root.x)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// The reference layout of `profiles/opening-duration.toml`, kept in step with it.
    pub(crate) fn reference_input() -> LayoutInput {
        LayoutInput {
            cam: Disk {
                center: Point::new(-2.0, 53.0),
                sense: Sense::Ccw,
                base_radius: 16.0,
                max_lift: 8.0,
                roller_radius: 8.0,
            },
            eccentric: Disk {
                center: Point::new(46.0, 33.0),
                sense: Sense::Cw,
                base_radius: 16.0,
                max_lift: f64::NAN,
                roller_radius: 8.0,
            },
            eccentric_max_lift: None,
            p1: Point::new(22.0, 53.0),
            p2: Point::new(22.0, 33.0),
            guide_point: None,
            guide_center: None,
            guide_radius: None,
            rocker: Rocker {
                pivot: Point::new(0.0, 0.0),
                roller_center: Point::new(22.0, 8.0),
                roller_radius: 8.0,
                pad_center: Point::new(40.0, 0.0),
                pad_radius: 10.0,
            },
            valve_direction: Vec2::new(0.0, -1.0),
            valve_max_lift: 9.0,
            transfer: Transfer::Linear,
            static_eccentric: None,
        }
    }

    /// The reference with the eccentric centre moved to `e`, its base radius kept so that P2
    /// stays on the base pitch circle.
    fn with_eccentric_at(e: Point) -> LayoutInput {
        let mut i = reference_input();
        i.eccentric.center = e;
        i.eccentric.base_radius = e.distance(i.p2) - i.eccentric.roller_radius;
        i
    }

    #[test]
    fn an_eccentric_on_the_wrong_side_is_told_where_to_go() {
        // Mirrored across the lever line x = 22: its lift turns the lever against the cam's.
        let err = Layout::resolve(&with_eccentric_at(Point::new(-2.0, 33.0)))
            .expect_err("no corners can close");
        let SynthesisError::Layout { field, reason } = err else {
            panic!("not a layout error: {err:?}")
        };
        assert_eq!(field, "eccentric.center");
        assert!(
            reason.contains("turns the lever against the cam's"),
            "{reason}"
        );
        assert!(
            reason.contains("put E on the other side of P2, e.g. mirrored across the lever line at (46.000, 33.000)"),
            "{reason}"
        );
        // The advice works: the suggested centre is the reference, which resolves.
        assert!(Layout::resolve(&with_eccentric_at(Point::new(46.0, 33.0))).is_ok());
    }

    #[test]
    fn a_lever_pulled_off_the_eccentric_says_so() {
        // E far below and left: at full cam lift P1 leaves the eccentric roller's reach.
        let err = Layout::resolve(&with_eccentric_at(Point::new(10.0, 12.0))).expect_err("jams");
        let SynthesisError::Layout { field, reason } = err else {
            panic!("not a layout error: {err:?}")
        };
        assert_eq!(field, "cam.max_lift");
        assert!(
            reason.contains("pulls the lever off the eccentric"),
            "{reason}"
        );
        assert!(!reason.contains("do not meet"), "{reason}");
    }

    #[test]
    fn derived_h2_closes_both_corners() {
        let (l, _) = Layout::resolve(&reference_input()).unwrap();
        let a = l.pose_at(0.0, l.eccentric.max_lift).unwrap();
        let b = l.pose_at(l.cam.max_lift, 0.0).unwrap();
        let pa = a.inverse().apply(l.rocker.roller_center);
        let pb = b.inverse().apply(l.rocker.roller_center);
        assert!(pa.distance(pb) < 1e-6, "corners {pa:?} vs {pb:?}");
        assert!(
            l.eccentric.max_lift > 0.5 && l.eccentric.max_lift < 15.0,
            "H2 = {}",
            l.eccentric.max_lift
        );
    }

    #[test]
    fn the_gate_newton_meets_the_closed_forms_of_both_roller_guides() {
        for g in [None, Some(Point::new(22.0, 33.0))] {
            let mut i = reference_input();
            i.guide_point = g;
            let (l, _) = Layout::resolve(&i).unwrap();
            let mut n = l.clone();
            n.guided = Guided::Separate;
            for a in 0..=8 {
                for b in 0..=8 {
                    let h1 = f64::from(a) * l.cam.max_lift / 8.0;
                    let h2 = f64::from(b) * l.eccentric.max_lift / 8.0;
                    let pc = l.pose_at(h1, h2).unwrap();
                    let pn = n.pose_at(h1, h2).unwrap();
                    for p in [l.p1, l.p2, l.rocker.roller_center] {
                        assert!(pc.apply(p).distance(pn.apply(p)) < 1e-9, "{g:?} {h1} {h2}");
                    }
                    // Substituted back into its three constraints.
                    let rg = pn.apply(n.guide_point).distance(n.guide.center) - n.guide.radius;
                    let r1 = pn.apply(n.p1).distance(n.cam.center) - n.cam.base_pitch_radius() - h1;
                    let r2 = pn.apply(n.p2).distance(n.eccentric.center)
                        - n.eccentric.base_pitch_radius()
                        - h2;
                    for r in [rg, r1, r2] {
                        assert!(r.abs() <= 1e-12, "{g:?} {h1} {h2}: {r:e}");
                    }
                }
            }
            let h2 = n.corner_eccentric_lift().unwrap();
            assert!((h2 - l.eccentric.max_lift).abs() < 1e-9, "{g:?}: {h2}");
        }
    }

    #[test]
    fn rocker_angle_inverts_valve_lift() {
        let (l, _) = Layout::resolve(&reference_input()).unwrap();
        for k in 0..=20 {
            let v = k as f64 * 0.45;
            let a = l.rocker_angle_for_lift(v).unwrap();
            assert!((l.valve_lift(Rot::new(a)) - v).abs() < 1e-12);
        }
        assert_eq!(l.rocker_angle_for_lift(0.0).unwrap(), 0.0);
    }

    #[test]
    fn inconsistent_inputs_name_their_field() {
        let mut i = reference_input();
        i.cam.base_radius = -1.0;
        assert!(
            matches!(Layout::resolve(&i), Err(SynthesisError::Layout { field, .. }) if field == "cam.base_radius")
        );
        let mut i = reference_input();
        i.p1 = Point::new(22.0, 54.0);
        assert!(
            matches!(Layout::resolve(&i), Err(SynthesisError::Layout { field, .. }) if field == "lever.cam_roller")
        );
        let mut i = reference_input();
        i.eccentric_max_lift = Some(1.0);
        let e = Layout::resolve(&i).unwrap_err();
        assert!(e.to_string().contains("eccentric.max_lift"), "{e}");
    }
}
