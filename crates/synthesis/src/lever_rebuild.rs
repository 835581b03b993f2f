//! The intermediate lever as made: points on its working curve (a CMM's, or points along the
//! drawing that went to the shop) turned back into the rocker-roller pitch curve the mechanism
//! runs on, and the rocker contact on it.
//!
//! **Datum.** The lever frame is the frame the working curve is synthesised in: the head frame
//! in the reference configuration (docs/conventions.md), in which the lever's roller axles sit at P1 (= G,
//! the guide point) and P2 and the drawing `lever.dxf` is drawn. A lever as made is described
//! by its working contour's normal deviation `d(t)` from the nominal one, as a function of the
//! nominal contour's parameter `t` ([`WorkingDatum`]): `t ∈ [−1, 0]` the zero-lift arc about G
//! (from `span` radians before the transition up to it, as [`WorkingCurve::contour`]),
//! `t = u ∈ [0, u_max]` the lift area. `d > 0` is material added on the roller side.
//!
//! **Pitch curve.** The as-made contour `c(t) = N(t) + d(t)·n(t)` (N the nominal contour, n its
//! unit normal toward the roller) moved by the roller radius along its own normal toward the
//! roller, `W(t) = c(t) + r3·n_c(t)`, with `c′ = N′ + d′n + d·n′` exact for the nominal part
//! (on the arc `n′` is the arc's, on the lift area `n′ = κ·N_p′` from the pitch spline). With
//! `d ≡ 0` it is the nominal pitch curve itself: on the zero-lift arc, the circle of radius R_g
//! about G, so the roller standing at P3(0) (which the guide keeps at R_g from G) touches it
//! with the valve closed whatever the lever does. A bump `d > 0` under the roller there
//! pushes it off P3(0): lift where the nominal has none.

use crate::{Layout, RockerContact, SynthesisError, WorkingCurve};
use hvvt_geometry::{
    roots, wrap_angle, CubicSpline, Ends, GeometryError, ParamCurve, Point, Rigid, Rot,
    SplineCurve, Vec2,
};

/// Coarse samples of the lift area used to start the foot-point Newton solves.
const COARSE: usize = 400;

/// How far back along the zero-lift arc (in units of its nominal span) a point still counts as
/// on the arc; beyond, it belongs to some other edge of the part.
const ARC_REACH: f64 = 2.0;

/// The foot of a point on the nominal working contour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Foot {
    /// Nominal contour parameter: `t < 0` on the zero-lift arc, `t ≥ 0` the lift area's `u`.
    pub t: f64,
    /// Signed normal distance of the point from the contour, mm (positive on the roller side).
    pub distance: f64,
    /// Unit normal of the contour there, toward the roller.
    pub normal: Vec2,
}

/// The nominal working contour as the datum of a lever as made (module doc).
#[derive(Clone, Debug)]
pub struct WorkingDatum {
    curve: WorkingCurve,
    span: f64,
    coarse: Vec<(f64, Point)>,
}

impl WorkingDatum {
    /// The datum of `curve` with its zero-lift arc reaching `span` radians back from the
    /// transition (as drawn: [`WorkingCurve::zero_lift_span`]).
    pub fn new(curve: &WorkingCurve, span: f64) -> WorkingDatum {
        let coarse = (0..=COARSE)
            .map(|k| {
                let u = curve.u_max * k as f64 / COARSE as f64;
                (u, curve.pitch.eval(u))
            })
            .collect();
        WorkingDatum {
            curve: curve.clone(),
            span,
            coarse,
        }
    }

    /// The nominal working curve.
    pub fn curve(&self) -> &WorkingCurve {
        &self.curve
    }

    /// Span of the zero-lift arc, radians.
    pub fn span(&self) -> f64 {
        self.span
    }

    /// The guide point G, the centre of the zero-lift arc and the pivot of the registration.
    pub fn guide_point(&self) -> Point {
        self.curve.center
    }

    fn arc_angle(&self, t: f64) -> f64 {
        self.curve.transition_angle + self.curve.direction * self.span * t
    }

    /// Nominal contour point, roller-side unit normal, the contour's derivative and the
    /// normal's derivative in `t`.
    fn frame(&self, t: f64) -> (Point, Vec2, Vec2, Vec2) {
        self.frame_of(t, t < 0.0)
    }

    /// As [`WorkingDatum::frame`] on the arc's circle (`arc`) or the lift area's curve,
    /// continued past `t = 0` (the samples of a rebuilt pitch reach beyond their region's ends
    /// so that the spline's natural ends lie outside it).
    fn frame_of(&self, t: f64, arc: bool) -> (Point, Vec2, Vec2, Vec2) {
        let wc = &self.curve;
        if arc {
            let e = Vec2::from_angle(self.arc_angle(t));
            let w = wc.direction * self.span;
            let r = wc.arc_contour_radius();
            (wc.center + e * r, e, e.perp() * (w * r), e.perp() * w)
        } else {
            let (jx, jy) = wc.pitch.jets(t);
            let p1 = Vec2::new(jx.d1, jy.d1);
            let p2 = Vec2::new(jx.d2, jy.d2);
            let speed = p1.length();
            let kappa = p1.cross(p2) / (speed * speed * speed);
            // Roller side: away from G, i.e. against the pitch's toward-centre normal.
            let n = p1.perp() * (-wc.toward_center / speed);
            let n1 = p1 * (wc.toward_center * kappa);
            let c = Point::new(jx.v, jy.v) - n * wc.roller_radius;
            let c1 = p1 - n1 * wc.roller_radius;
            (c, n, c1, n1)
        }
    }

    /// The nominal contour point at `t`.
    pub fn point(&self, t: f64) -> Point {
        self.frame(t).0
    }

    /// The nominal contour's roller-side unit normal at `t`.
    pub fn normal(&self, t: f64) -> Vec2 {
        self.frame(t).1
    }

    /// The foot of `q` on the nominal contour: on the zero-lift arc (reaching twice its span
    /// back) or on the lift area (`0 ≤ u ≤ u_max`), whichever is nearer; `None` when neither
    /// foot is interior.
    ///
    /// # Tolerance
    ///
    /// The lift-area foot is a Newton solve on the pitch spline converged to 1e-13 in `u`
    /// (the contour and its pitch share their normals): its distance is exact to rounding.
    pub fn foot(&self, q: Point) -> Option<Foot> {
        let wc = &self.curve;
        let v = q - wc.center;
        let t_arc = wc.direction * wrap_angle(v.angle() - wc.transition_angle) / self.span;
        // A point at the transition itself may fall either side of it by rounding.
        let arc = (-ARC_REACH..=1e-12).contains(&t_arc).then(|| Foot {
            t: t_arc.min(-f64::MIN_POSITIVE),
            distance: v.length() - wc.arc_contour_radius(),
            normal: v.normalize(),
        });
        let lift = self.lift_foot(q);
        match (arc, lift) {
            (Some(a), Some(l)) => Some(if a.distance.abs() <= l.distance.abs() {
                a
            } else {
                l
            }),
            (a, l) => a.or(l),
        }
    }

    fn lift_foot(&self, q: Point) -> Option<Foot> {
        let wc = &self.curve;
        let start = self
            .coarse
            .iter()
            .min_by(|a, b| a.1.distance(q).total_cmp(&b.1.distance(q)))
            .map_or(0.0, |s| s.0);
        let g = |u: f64| {
            let (jx, jy) = wc.pitch.jets(u);
            let r = Point::new(jx.v, jy.v) - q;
            let d1 = Vec2::new(jx.d1, jy.d1);
            let d2 = Vec2::new(jx.d2, jy.d2);
            (r.dot(d1), d1.length_squared() + r.dot(d2))
        };
        let step = 1.0 / COARSE as f64;
        let root = roots::newton(g, start, 1e-13, f64::INFINITY, step, 60).ok()?;
        if !(-1e-12..=wc.u_max).contains(&root.x) {
            return None;
        }
        let u = root.x.max(0.0);
        let (c, n, _, _) = self.frame(u);
        Some(Foot {
            t: u,
            distance: (q - c).dot(n),
            normal: n,
        })
    }
}

/// The points of a lever file that lie on the working curve: those whose nominal foot is
/// on the drawn range (`−1 ≤ t ≤ 1`: the zero-lift arc's drawn span to full lift; beyond
/// either end the lever body's straight runout continues the contour, docs/lever.md) and
/// within `capture` mm of it. Returns them with the
/// count left out (a drawing of the whole lever has flanks, runouts, bores and a back the
/// working curve is no part of).
pub fn working_points(points: &[Point], datum: &WorkingDatum, capture: f64) -> (Vec<Point>, usize) {
    let kept: Vec<Point> = points
        .iter()
        .copied()
        .filter(|&p| {
            datum
                .foot(p)
                .is_some_and(|f| (-1.0..=1.0).contains(&f.t) && f.distance.abs() <= capture)
        })
        .collect();
    let left = points.len() - kept.len();
    (kept, left)
}

/// A natural cubic spline of the deviation over one region, continued along its end
/// tangents beyond the points (so that the as-made normal stays continuous there).
#[derive(Clone, Debug)]
struct Deviation {
    spline: CubicSpline,
    lo: f64,
    hi: f64,
}

impl Deviation {
    fn new(region: &str, mut pts: Vec<(f64, f64)>) -> Result<Deviation, SynthesisError> {
        if pts.len() < 8 {
            return Err(SynthesisError::layout(
                "lever",
                format!(
                    "{} points on the {region}: at least 8 are needed (does the file hold the whole working curve?)",
                    pts.len()
                ),
            ));
        }
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        if let Some(w) = pts.windows(2).find(|w| !(w[1].0 > w[0].0)) {
            return Err(SynthesisError::layout(
                "lever",
                format!(
                    "two points at the same place of the {region} (nominal parameter {:.9}): the points must follow the working curve once",
                    w[0].0
                ),
            ));
        }
        let (ts, ds): (Vec<f64>, Vec<f64>) = pts.into_iter().unzip();
        let spline = CubicSpline::new(&ts, &ds, Ends::Natural)
            .map_err(|e| SynthesisError::geometry(format!("{region} deviation spline"), e))?;
        Ok(Deviation {
            lo: ts[0],
            hi: ts[ts.len() - 1],
            spline,
        })
    }

    /// `(d, d′)` at `t`.
    fn at(&self, t: f64) -> (f64, f64) {
        let end = |e: f64| {
            let (d, d1) = self.spline.value_d1(e);
            (d + d1 * (t - e), d1)
        };
        if t < self.lo {
            end(self.lo)
        } else if t > self.hi {
            end(self.hi)
        } else {
            self.spline.value_d1(t)
        }
    }
}

/// The rocker-roller pitch curve of a lever as made, in the lever frame: the zero-lift arc's
/// region and the lift area's, each a C2 spline in the nominal parameter (module doc).
#[derive(Clone, Debug)]
pub struct WorkingAsMade {
    /// Pitch curve over the zero-lift arc's region, `t ∈ [t_lo, 0]`.
    pub arc: SplineCurve,
    /// Pitch curve over the lift area, `u ∈ [0, u_max]`.
    pub lift: SplineCurve,
    /// The nominal parameters the points covered: `(first, last)`.
    pub covered: (f64, f64),
    /// Largest |d| of the points, mm, and the nominal parameter where it is.
    pub max_deviation: (f64, f64),
    center: Point,
    transition_angle: f64,
    direction: f64,
    toward_center: f64,
    span: f64,
    u_max: f64,
    t_lo: f64,
    snap: f64,
    coarse: Vec<(f64, Point)>,
}

/// The pitch curve of the lever whose working contour passes through `points` (lever frame,
/// registered, on the working curve: [`working_points`]), for the datum's rocker roller,
/// sampled every `spacing` mm of nominal contour; `snap` (mm) is how far inside the as-made
/// arc's pitch the closed roller centre may sit and still count as touching it (rounding).
///
/// # Tolerance
///
/// Exact for the points given: the error is the deviation spline's between them (of order
/// `J·h²` at a joint of the drawing's arcs, `J` the jump of `d″`, for points `h` apart) plus
/// the pitch spline's between its samples `spacing` apart (`κ³·spacing⁴`). With the points on
/// the nominal contour (`d ≡ 0`) the zero-lift arc's pitch is the circle of R_g about G to
/// rounding, and with `snap` above that rounding (1e-9 mm) the valve stays exactly closed
/// there. Beyond the points' first and last parameter the deviation continues along its end
/// tangent (the drawing ends at `u = 1`, full lift; an as-made contact may pass it by its
/// error).
///
/// # Errors
///
/// Fewer than 8 points on either region, two points at one nominal parameter, a spacing or
/// snap that is not positive, a pitch curve that turns back (undercut: the roller cannot
/// follow a concave dip narrower than itself).
pub fn pitch_from_working(
    points: &[Point],
    datum: &WorkingDatum,
    spacing: f64,
    snap: f64,
) -> Result<WorkingAsMade, SynthesisError> {
    let bad = |reason: String| SynthesisError::layout("lever", reason);
    if !(spacing > 0.0 && spacing.is_finite() && snap > 0.0 && snap.is_finite()) {
        return Err(bad(format!(
            "pitch spacing {spacing} mm and snap {snap} mm must be positive"
        )));
    }
    let (mut on_arc, mut on_lift) = (Vec::new(), Vec::new());
    let mut max_dev = (0.0f64, 0.0);
    let mut covered = (f64::INFINITY, f64::NEG_INFINITY);
    for (i, &p) in points.iter().enumerate() {
        let f = datum.foot(p).ok_or_else(|| {
            bad(format!(
                "point {} ({}, {}) is on no part of the working curve",
                i + 1,
                p.x,
                p.y
            ))
        })?;
        if f.distance.abs() > max_dev.0 {
            max_dev = (f.distance.abs(), f.t);
        }
        covered = (covered.0.min(f.t), covered.1.max(f.t));
        if f.t < 0.0 {
            on_arc.push((f.t, f.distance));
        } else {
            on_lift.push((f.t, f.distance));
        }
    }
    let dev_arc = Deviation::new("zero-lift arc", on_arc)?;
    let dev_lift = Deviation::new("lift area", on_lift)?;
    let wc = datum.curve();
    let r3 = wc.roller_radius;
    let pitch_at = |t: f64, dev: &Deviation, on_arc: bool| {
        let (n_pt, n, n_d1, n_n1) = datum.frame_of(t, on_arc);
        let (d, d1) = dev.at(t);
        let c = n_pt + n * d;
        let c1 = n_d1 + n * d1 + n_n1 * d;
        // The roller-side normal of the as-made contour: c′ turned the way n lies.
        let mut nc = c1.perp().normalize();
        if nc.dot(n) < 0.0 {
            nc = -nc;
        }
        c + nc * r3
    };
    let t_lo = dev_arc.lo.min(-1.0);
    let arc_len = -t_lo * datum.span() * wc.arc_pitch_radius;
    let lift_len: f64 = datum
        .coarse
        .windows(2)
        .map(|w| w[0].1.distance(w[1].1))
        .sum();
    // A natural spline's end is only O(h²) accurate: the samples run PAD_SAMPLES beyond each
    // end of the region.
    const PAD_SAMPLES: usize = 8;
    let sample = |lo: f64, hi: f64, len: f64, dev: &Deviation, on_arc: bool, what: &str| {
        let n = ((len / spacing).ceil() as usize).clamp(64, 400_000);
        let h = (hi - lo) / n as f64;
        let ts: Vec<f64> = (0..=n + 2 * PAD_SAMPLES)
            .map(|k| lo + h * (k as f64 - PAD_SAMPLES as f64))
            .collect();
        let pts: Vec<Point> = ts.iter().map(|&t| pitch_at(t, dev, on_arc)).collect();
        for (k, w) in pts.windows(2).enumerate() {
            let nominal = datum.frame_of(ts[k], on_arc).2;
            if !((w[1] - w[0]).dot(nominal) > 0.0) {
                return Err(bad(format!(
                    "the pitch curve turns back on the {what} at nominal parameter {:.5} (undercut: the rocker roller cannot follow the working curve there)",
                    ts[k]
                )));
            }
        }
        SplineCurve::new(&ts, &pts, Ends::Natural)
            .map_err(|e| SynthesisError::geometry(format!("{what} pitch spline"), e))
    };
    let arc = sample(t_lo, 0.0, arc_len, &dev_arc, true, "zero-lift arc")?;
    let lift = sample(0.0, wc.u_max, lift_len, &dev_lift, false, "lift area")?;
    let coarse = (0..=COARSE)
        .map(|k| {
            let u = wc.u_max * k as f64 / COARSE as f64;
            (u, lift.eval(u))
        })
        .collect();
    Ok(WorkingAsMade {
        arc,
        lift,
        covered,
        max_deviation: max_dev,
        center: wc.center,
        transition_angle: wc.transition_angle,
        direction: wc.direction,
        toward_center: wc.toward_center,
        span: datum.span(),
        u_max: wc.u_max,
        t_lo,
        snap,
        coarse,
    })
}

impl WorkingAsMade {
    /// The pitch point at nominal parameter `t` and its derivative.
    pub fn pitch_d1(&self, t: f64) -> (Point, Vec2) {
        if t < 0.0 {
            self.arc.point_d1(t)
        } else {
            self.lift.point_d1(t)
        }
    }

    /// Whether the closed roller centre `p3` (lever frame) stands clear of the lever or on it
    /// (within `snap`): then the valve stays closed.
    fn clear(&self, p3: Point) -> bool {
        let v = p3 - self.center;
        let t_nom = self.direction * wrap_angle(v.angle() - self.transition_angle) / self.span;
        if (self.t_lo..=0.0).contains(&t_nom) {
            // The arc region is star-shaped about G: compare radii at the roller's angle.
            let target = v.angle();
            let g = |t: f64| {
                let (w, dw) = self.arc.point_d1(t);
                let a = w - self.center;
                (
                    self.direction * wrap_angle(a.angle() - target),
                    self.direction * a.cross(dw) / a.length_squared(),
                )
            };
            return match roots::newton(g, t_nom, 1e-15, 1e-15, 0.05, 60) {
                Ok(r) if (self.t_lo..=0.0).contains(&r.x) => {
                    let rad = (self.arc.eval(r.x) - self.center).length();
                    v.length() >= rad - self.snap
                }
                // The roller's angle lies past the as-made arc's end: the lift area's side.
                _ => self.clear_of_lift(p3),
            };
        }
        self.clear_of_lift(p3)
    }

    /// `p3` on the roller side of the lift area's pitch (its foot interior).
    fn clear_of_lift(&self, p3: Point) -> bool {
        let start = self
            .coarse
            .iter()
            .min_by(|a, b| a.1.distance(p3).total_cmp(&b.1.distance(p3)))
            .map_or(0.0, |s| s.0);
        let g = |u: f64| {
            let (jx, jy) = self.lift.jets(u);
            let r = Point::new(jx.v, jy.v) - p3;
            let d1 = Vec2::new(jx.d1, jy.d1);
            let d2 = Vec2::new(jx.d2, jy.d2);
            (r.dot(d1), d1.length_squared() + r.dot(d2))
        };
        match roots::newton(g, start, 1e-13, f64::INFINITY, 1.0 / COARSE as f64, 60) {
            Ok(r) if r.x > 0.0 && r.x <= self.u_max => {
                let (w, dw) = self.lift.point_d1(r.x);
                // Roller side: against the pitch's toward-G normal.
                let away = -self.toward_center * dw.perp().normalize().dot(p3 - w);
                away >= -self.snap
            }
            // In the corner's gap below the transition or beyond the end: inside.
            _ => false,
        }
    }

    /// The rocker contact for a lever pose, as [`WorkingCurve::rocker_contact`]: the valve
    /// closed when the closed roller centre stands clear of the lever, else the crossing of
    /// the rocker-roller circle with the pitch curve that opens the valve furthest. `hint` is
    /// the previous contact's nominal parameter.
    ///
    /// # Tolerance
    ///
    /// The roller centre lies on the pitch curve within 1e-12 mm (Newton residual in distance).
    ///
    /// # Errors
    ///
    /// No crossing while the roller centre is inside the lever (the contact runs off the
    /// rebuilt curve), or a solve that does not converge.
    pub fn rocker_contact(
        &self,
        layout: &Layout,
        pose: &Rigid,
        hint: f64,
    ) -> Result<RockerContact, GeometryError> {
        let inv = pose.inverse();
        let p30 = layout.rocker.roller_center;
        let p3 = inv.apply(p30);
        let closed = RockerContact {
            u: None,
            rot: Rot::IDENTITY,
            lift: 0.0,
        };
        if self.clear(p3) {
            return Ok(closed);
        }
        let a = inv.apply(layout.rocker.pivot);
        let arm = p30 - layout.rocker.pivot;
        let l2 = arm.length_squared();
        let scale = l2.sqrt();
        let f_tol = 2e-12 * scale;
        let f = |t: f64| {
            let (w, dw) = self.pitch_d1(t);
            let r = w - a;
            (r.length_squared() - l2, 2.0 * r.dot(dw))
        };
        let contact_at = |t: f64| {
            let p = pose.apply(self.pitch_d1(t).0);
            let rot = Rot::between_unit(arm * (1.0 / scale), (p - layout.rocker.pivot).normalize());
            RockerContact {
                u: Some(t),
                rot,
                lift: layout.valve_lift(rot),
            }
        };
        let (lo, hi) = (self.t_lo, self.u_max);
        // Newton within the region the hint lies in (the pieces meet at t = 0, possibly in a
        // corner, so a step must not cross it).
        let region = if hint < 0.0 {
            (lo, -f64::MIN_POSITIVE)
        } else {
            (0.0, hi)
        };
        if let Ok(root) = roots::newton(f, hint.clamp(region.0, region.1), 1e-14, f_tol, 0.05, 40) {
            if (region.0 - 1e-9..=region.1).contains(&root.x) {
                let c = contact_at(root.x);
                if c.lift > 0.0 {
                    return Ok(c);
                }
            }
        }
        // Scan both regions for every crossing and take the one that opens the valve furthest.
        const SCAN: usize = 128;
        let mut best: Option<RockerContact> = None;
        let mut last: Option<GeometryError> = None;
        for (r0, r1) in [(lo, 0.0), (0.0, hi)] {
            let side = |t: f64| {
                if r0 < 0.0 {
                    t.min(-f64::MIN_POSITIVE)
                } else {
                    t
                }
            };
            let (mut a0, mut f0) = (r0, f(side(r0)).0);
            for k in 1..=SCAN {
                let b0 = r0 + (r1 - r0) * k as f64 / SCAN as f64;
                let fb = f(side(b0)).0;
                if f0.signum() != fb.signum() {
                    match roots::bracketed(|t| f(side(t)), a0, b0, 1e-15, f_tol, 100) {
                        Ok(r) => {
                            let c = contact_at(side(r.x));
                            if best.is_none_or(|b| c.lift > b.lift) {
                                best = Some(c);
                            }
                        }
                        Err(e) => last = Some(e),
                    }
                }
                (a0, f0) = (b0, fb);
            }
        }
        // The pieces meet at t = 0, in a corner when the transfer law has no ramp: a roller
        // centre circle that passes between them touches the corner itself.
        let (f_arc, f_lift) = (f(-f64::MIN_POSITIVE).0, f(0.0).0);
        if f_arc.signum() != f_lift.signum() {
            let c = contact_at(0.0);
            if best.is_none_or(|b| c.lift > b.lift) {
                best = Some(c);
            }
        }
        match best {
            Some(c) if c.lift > 0.0 => Ok(c),
            Some(_) => Ok(closed),
            None => Err(last.unwrap_or(GeometryError::NotBracketed {
                a: lo,
                b: hi,
                fa: f(lo).0,
                fb: f(hi).0,
            })),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::tests::reference_input;
    use hvvt_geometry::Circle;

    fn reference() -> (Layout, WorkingCurve, WorkingDatum) {
        let (l, _) = Layout::resolve(&reference_input()).unwrap();
        let wc = WorkingCurve::synthesize(&l, 1000).unwrap();
        let span = wc.zero_lift_span(&l).unwrap();
        let datum = WorkingDatum::new(&wc, span);
        (l, wc, datum)
    }

    /// Points on the nominal contour, `n` on the arc and `n` on the lift area up to u = 1 (as
    /// drawn), each moved along the normal by `bump(t)`.
    fn points(datum: &WorkingDatum, n: usize, bump: impl Fn(f64) -> f64) -> Vec<Point> {
        let arc = (0..n).map(|k| -1.0 + k as f64 / n as f64);
        let lift = (0..=n).map(|k| k as f64 / n as f64);
        arc.chain(lift)
            .map(|t| datum.point(t) + datum.normal(t) * bump(t))
            .collect()
    }

    /// The nominal contour's points rebuild to the nominal pitch: the circle of R_g about G on
    /// the arc, the synthesised pitch spline on the lift area; and the valve stays exactly
    /// closed wherever the nominal keeps it closed.
    #[test]
    fn the_nominal_contour_rebuilds_to_the_nominal_pitch() {
        let (l, wc, datum) = reference();
        let made = pitch_from_working(&points(&datum, 3000, |_| 0.0), &datum, 0.005, 1e-9).unwrap();
        let mut worst = (0.0f64, 0.0f64);
        for k in 0..=2000 {
            let t = -1.0 + k as f64 / 2000.0;
            let r = (made.pitch_d1(t.min(-1e-12)).0 - wc.center).length();
            worst.0 = worst.0.max((r - wc.arc_pitch_radius).abs());
            let u = k as f64 / 2000.0;
            worst.1 = worst.1.max(made.pitch_d1(u).0.distance(wc.pitch.eval(u)));
        }
        assert!(worst.0 < 1e-12 && worst.1 < 1e-9, "{worst:?}");
        // Zero-lift corners: exactly closed, as the nominal.
        for k in 0..=40 {
            let s = k as f64 / 40.0;
            for (h1, h2) in [(0.0, s * l.eccentric.max_lift), (s * l.cam.max_lift, 0.0)] {
                let pose = l.pose_at(h1, h2).unwrap();
                let c = made.rocker_contact(&l, &pose, 0.0).unwrap();
                assert_eq!(c.lift, 0.0, "h1 {h1} h2 {h2}");
                assert_eq!(wc.rocker_contact(&l, &pose, 0.0).unwrap().lift, 0.0);
            }
        }
        // Along the synthesis motion: the nominal lift.
        let mut hint = 0.0;
        for k in 1..200 {
            let u = (k as f64 + 0.37) / 200.0;
            let pose = l.pose_at(u * l.cam.max_lift, l.eccentric.max_lift).unwrap();
            let c = made.rocker_contact(&l, &pose, hint).unwrap();
            hint = c.u.unwrap();
            let nominal = wc.rocker_contact(&l, &pose, u).unwrap();
            assert!(
                (c.lift - nominal.lift).abs() < 1e-9,
                "u {u}: {} vs {}",
                c.lift,
                nominal.lift
            );
        }
    }

    /// A bump of height a with a flat top on the zero-lift arc under the closed roller (both
    /// disks on base): the roller must stand on the circle of R_g + a about G, so the lift is
    /// that of the rocker circle's intersection with it (closed form); a dip instead leaves
    /// the valve closed.
    #[test]
    fn a_bump_on_the_zero_lift_arc_lifts_the_valve_by_the_closed_form() {
        let (l, wc, datum) = reference();
        let pose = l.pose_at(0.0, 0.0).unwrap();
        let p3 = pose.inverse().apply(l.rocker.roller_center);
        let f = datum.foot(p3).unwrap();
        assert!(
            f.t < -0.4 && f.distance.abs() - wc.roller_radius < 1e-9,
            "{f:?}"
        );
        let a = 0.01;
        // Flanks wide enough for the roller to follow (a narrower one is refused as undercut).
        let flat = 0.1;
        let edge = 0.3;
        let bump = |t: f64| {
            let x = (t - f.t).abs();
            if x <= flat {
                a
            } else if x < edge {
                a * (std::f64::consts::FRAC_PI_2 * (x - flat) / (edge - flat))
                    .cos()
                    .powi(2)
            } else {
                0.0
            }
        };
        let made = pitch_from_working(&points(&datum, 3000, bump), &datum, 0.005, 1e-9).unwrap();
        let c = made.rocker_contact(&l, &pose, f.t).unwrap();
        // Closed form, in the lever frame: the rocker circle about the pivot through P3(0)
        // meets the circle of R_g + a about G.
        let inv = pose.inverse();
        let pivot = inv.apply(l.rocker.pivot);
        let arm = (l.rocker.roller_center - l.rocker.pivot).length();
        let m = Circle::new(pivot, arm)
            .intersect(&Circle::new(wc.center, wc.arc_pitch_radius + a))
            .unwrap();
        let truth = [m.left, m.right]
            .iter()
            .map(|&q| {
                let rot = Rot::between_unit(
                    (l.rocker.roller_center - l.rocker.pivot).normalize(),
                    (pose.apply(q) - l.rocker.pivot).normalize(),
                );
                l.valve_lift(rot)
            })
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(truth > 0.3 * a, "closed form {truth}");
        assert!(
            (c.lift - truth).abs() < 1e-9,
            "lift {} against {truth}",
            c.lift
        );
        let dip =
            pitch_from_working(&points(&datum, 3000, |t| -bump(t)), &datum, 0.005, 1e-9).unwrap();
        assert_eq!(dip.rocker_contact(&l, &pose, f.t).unwrap().lift, 0.0);
    }

    #[test]
    fn bad_point_sets_are_refused_with_the_reason() {
        let (_, _, datum) = reference();
        let only_lift: Vec<Point> = (0..100).map(|k| datum.point(k as f64 / 100.0)).collect();
        let e = pitch_from_working(&only_lift, &datum, 0.005, 1e-9).unwrap_err();
        assert!(e.to_string().contains("zero-lift arc"), "{e}");
        let mut twice = points(&datum, 100, |_| 0.0);
        twice.push(twice[150]);
        let e = pitch_from_working(&twice, &datum, 0.005, 1e-9).unwrap_err();
        assert!(e.to_string().contains("same place"), "{e}");
        let far = vec![Point::new(1e3, 1e3); 20];
        assert!(pitch_from_working(&far, &datum, 0.005, 1e-9).is_err());
        let (kept, left) = working_points(&far, &datum, 0.5);
        assert!(kept.is_empty() && left == 20);
    }
}
