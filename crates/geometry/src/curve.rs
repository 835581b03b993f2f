//! Parametric and polar curves, their curvature, offsets and envelopes.

use crate::{CubicSpline, Ends, GeometryError, Jet, Point, Vec2};

/// A curve `t ↦ c(t)` with exact first and second derivatives.
///
/// Sign conventions: the tangent is `c′(t)`; the *left normal* is the tangent turned a quarter
/// turn counter-clockwise (for a counter-clockwise closed curve it points inward); curvature
/// is positive where the curve turns left (counter-clockwise).
pub trait ParamCurve {
    /// The parameter interval `[t0, t1]`.
    fn domain(&self) -> (f64, f64);
    /// The point at `t`.
    fn eval(&self, t: f64) -> Point;
    /// `dc/dt`.
    fn deriv(&self, t: f64) -> Vec2;
    /// `d²c/dt²`.
    fn deriv2(&self, t: f64) -> Vec2;

    /// Signed curvature `κ = (x′y″ − y′x″)/(x′² + y′²)^{3/2}`, 1/mm.
    fn curvature(&self, t: f64) -> f64 {
        let d = self.deriv(t);
        let dd = self.deriv2(t);
        d.cross(dd) / d.length_squared().powf(1.5)
    }

    /// The unit left normal at `t`.
    fn left_normal(&self, t: f64) -> Vec2 {
        self.deriv(t).perp().normalize()
    }

    /// The point at signed distance `d` along the left normal: the offset curve, and also the
    /// envelope branch of the family of circles of radius `|d|` centred on the curve (docs/conventions.md,
    /// Geometry). The offset is regular where `1 − d·κ > 0`; it has a cusp where `d·κ = 1`.
    fn offset_point(&self, t: f64, d: f64) -> Point {
        self.eval(t) + self.left_normal(t) * d
    }

    /// Signed curvature of the offset at distance `d` along the left normal:
    /// `κ_d = κ / (1 − d κ)` (infinite at a cusp).
    fn offset_curvature(&self, t: f64, d: f64) -> f64 {
        let k = self.curvature(t);
        k / (1.0 - d * k)
    }
}

/// Curvature of the polar curve `r(ψ)` from `r, r′, r″`:
/// `κ = (r² + 2r′² − r r″)/(r² + r′²)^{3/2}` (positive: convex, seen from the pole).
#[inline]
pub fn curvature_polar(r: f64, r1: f64, r2: f64) -> f64 {
    (r * r + 2.0 * r1 * r1 - r * r2) / (r * r + r1 * r1).powf(1.5)
}

/// A closed curve star-shaped about the origin, given as a periodic radius function `ρ(ψ)` of
/// the polar angle: a periodic C2 cubic spline through `(ψ_i, ρ_i)`.
#[derive(Clone, Debug)]
pub struct PolarCurve {
    radius: CubicSpline,
}

impl PolarCurve {
    /// The periodic interpolant through points given by polar angle (any branch, strictly
    /// increasing, spanning less than a full turn) and radius.
    ///
    /// # Errors
    ///
    /// As [`CubicSpline::new`]; also radii that are not positive.
    pub fn new(angles: &[f64], radii: &[f64]) -> Result<PolarCurve, GeometryError> {
        if radii.iter().any(|&r| !(r > 0.0)) {
            return Err(GeometryError::InvalidArgument(
                "polar curve: radius must be positive",
            ));
        }
        Ok(PolarCurve {
            radius: CubicSpline::new(angles, radii, Ends::Periodic(std::f64::consts::TAU))?,
        })
    }

    /// Radius and its first three derivatives with respect to the polar angle.
    #[inline]
    pub fn radius(&self, psi: f64) -> Jet {
        self.radius.jet(psi)
    }

    /// Radius and `dρ/dψ` only (the contact solve's inner loop).
    #[inline]
    pub fn radius_d1(&self, psi: f64) -> (f64, f64) {
        self.radius.value_d1(psi)
    }

    /// The point at polar angle `psi`.
    #[inline]
    pub fn point(&self, psi: f64) -> Point {
        (Vec2::from_angle(psi) * self.radius.value(psi)).to_point()
    }

    /// Signed curvature at polar angle `psi` (positive convex).
    pub fn curvature_at(&self, psi: f64) -> f64 {
        let j = self.radius(psi);
        curvature_polar(j.v, j.d1, j.d2)
    }

    /// The knot angles the curve was built on.
    pub fn knot_angles(&self) -> &[f64] {
        self.radius.knots()
    }
}

impl ParamCurve for PolarCurve {
    fn domain(&self) -> (f64, f64) {
        self.radius.domain()
    }
    fn eval(&self, t: f64) -> Point {
        self.point(t)
    }
    fn deriv(&self, t: f64) -> Vec2 {
        let j = self.radius(t);
        let e = Vec2::from_angle(t);
        e * j.d1 + e.perp() * j.v
    }
    fn deriv2(&self, t: f64) -> Vec2 {
        let j = self.radius(t);
        let e = Vec2::from_angle(t);
        e * (j.d2 - j.v) + e.perp() * (2.0 * j.d1)
    }
}

/// The offset of a curve at signed distance `distance` along its left normal (the envelope of
/// circles of that radius centred on the curve), as a curve in its own right.
///
/// `deriv` is exact: `c′(1 − dκ)`. `deriv2` differentiates `deriv` by a central difference with
/// step `1e-6` of the parameter range.
///
/// # Tolerance
///
/// `deriv2` is accurate to O(h²) of the base curve's fourth derivative; nothing else is
/// approximated. The offset is regular only where `1 − dκ > 0`.
#[derive(Clone, Copy, Debug)]
pub struct Offset<'a, C: ?Sized> {
    /// The base curve.
    pub curve: &'a C,
    /// Signed distance along the left normal, mm.
    pub distance: f64,
}

impl<C: ParamCurve + ?Sized> ParamCurve for Offset<'_, C> {
    fn domain(&self) -> (f64, f64) {
        self.curve.domain()
    }
    fn eval(&self, t: f64) -> Point {
        self.curve.offset_point(t, self.distance)
    }
    fn deriv(&self, t: f64) -> Vec2 {
        self.curve.deriv(t) * (1.0 - self.distance * self.curve.curvature(t))
    }
    fn deriv2(&self, t: f64) -> Vec2 {
        let (a, b) = self.domain();
        let h = 1e-6 * (b - a);
        (self.deriv(t + h) - self.deriv(t - h)) * (0.5 / h)
    }
}

/// A parametric curve through points `p_i` at parameters `t_i`: one cubic spline per
/// coordinate.
#[derive(Clone, Debug)]
pub struct SplineCurve {
    x: CubicSpline,
    y: CubicSpline,
}

impl SplineCurve {
    /// The interpolant with the given end conditions.
    ///
    /// # Errors
    ///
    /// As [`CubicSpline::new`].
    pub fn new(ts: &[f64], points: &[Point], ends: Ends) -> Result<SplineCurve, GeometryError> {
        let xs: Vec<f64> = points.iter().map(|p| p.x).collect();
        let ys: Vec<f64> = points.iter().map(|p| p.y).collect();
        Ok(SplineCurve {
            x: CubicSpline::new(ts, &xs, ends)?,
            y: CubicSpline::new(ts, &ys, ends)?,
        })
    }

    /// Point and first derivative at `t` (the contact solve's inner loop).
    #[inline]
    pub fn point_d1(&self, t: f64) -> (Point, Vec2) {
        let ((x, dx), (y, dy)) = self.x.value_d1_with(&self.y, t);
        (Point::new(x, y), Vec2::new(dx, dy))
    }

    /// Jets of both coordinates at `t`.
    #[inline]
    pub fn jets(&self, t: f64) -> (Jet, Jet) {
        (self.x.jet(t), self.y.jet(t))
    }

    /// The parameters the curve was built on (a curve rebuilt through its own points at these
    /// parameters, with the same ends, is the same curve).
    pub fn knots(&self) -> &[f64] {
        self.x.knots()
    }
}

impl ParamCurve for SplineCurve {
    fn domain(&self) -> (f64, f64) {
        self.x.domain()
    }
    fn eval(&self, t: f64) -> Point {
        Point::new(self.x.value(t), self.y.value(t))
    }
    fn deriv(&self, t: f64) -> Vec2 {
        Vec2::new(self.x.value_d1(t).1, self.y.value_d1(t).1)
    }
    fn deriv2(&self, t: f64) -> Vec2 {
        Vec2::new(self.x.jet(t).d2, self.y.jet(t).d2)
    }
}

/// A point of [`chord_points`]: the parameter and the point on the curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChordPoint {
    /// Curve parameter.
    pub t: f64,
    /// The point `c(t)`, exactly on the curve.
    pub point: Point,
}

/// Points along `curve` from its start, each exactly on the curve and at chord distance
/// `spacing` from the one before (the last stretch to the end may be shorter; a closed curve,
/// whose end is its start, does not repeat the start). For CSV point lists at a fixed spacing,
/// e.g. for a CMM or an EDM controller that takes points.
///
/// Each next point is the *first* crossing of the circle of radius `spacing` about the last
/// one: the curve is marched in steps of a quarter of `spacing` (by its speed) until the chord
/// exceeds `spacing`, then the crossing is solved in that step.
///
/// # Tolerance
///
/// Every chord but the last is `spacing` within `tolerance` mm. The points themselves carry no
/// approximation: they are evaluations of the curve.
///
/// # Errors
///
/// [`GeometryError::InvalidArgument`] for a spacing or tolerance that is not finite and
/// positive, or a curve that does not move; the root finder's error if a crossing does not
/// converge.
pub fn chord_points<C: ParamCurve + ?Sized>(
    curve: &C,
    spacing: f64,
    tolerance: f64,
) -> Result<Vec<ChordPoint>, GeometryError> {
    if !(spacing.is_finite() && spacing > 0.0) {
        return Err(GeometryError::InvalidArgument(
            "spacing must be finite and positive",
        ));
    }
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(GeometryError::InvalidArgument(
            "tolerance must be finite and positive",
        ));
    }
    let (t0, t1) = curve.domain();
    let start = curve.eval(t0);
    let closed = start.distance(curve.eval(t1)) <= tolerance;
    let mut out = vec![ChordPoint {
        t: t0,
        point: start,
    }];
    let (mut t, mut p) = (t0, start);
    loop {
        let chord = |s: f64| curve.eval(s).distance(p) - spacing;
        // March to the first step whose chord exceeds the spacing.
        let mut lo = t;
        let mut hi = None;
        while lo < t1 {
            let speed = curve.deriv(lo).length();
            if !(speed > 0.0) {
                return Err(GeometryError::InvalidArgument("the curve does not move"));
            }
            let next = (lo + 0.25 * spacing / speed).min(t1);
            if chord(next) >= 0.0 {
                hi = Some(next);
                break;
            }
            lo = next;
        }
        // No crossing before the end: on a closed curve the last chord, back to the start, is
        // the short one.
        let Some(hi) = hi else { break };
        let root = crate::roots::bracketed(
            |s| {
                let d = curve.eval(s) - p;
                let len = d.length();
                (len - spacing, d.dot(curve.deriv(s)) / len)
            },
            lo,
            hi,
            1e-15 * (t1 - t0).abs().max(1.0),
            tolerance,
            200,
        )?;
        t = root.x;
        p = curve.eval(t);
        out.push(ChordPoint { t, point: p });
    }
    if !closed {
        let end = curve.eval(t1);
        if end.distance(p) > tolerance {
            out.push(ChordPoint { t: t1, point: end });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// An ellipse as a polar curve about its centre: r(ψ) = ab/√((b cosψ)² + (a sinψ)²).
    fn ellipse_radius(a: f64, b: f64, psi: f64) -> f64 {
        a * b / ((b * psi.cos()).powi(2) + (a * psi.sin()).powi(2)).sqrt()
    }

    #[test]
    fn polar_circle_has_curvature_one_over_r() {
        let n = 72;
        let ang: Vec<f64> = (0..n).map(|i| i as f64 * TAU / n as f64).collect();
        let c = PolarCurve::new(&ang, &vec![12.5; n]).unwrap();
        for k in 0..50 {
            let psi = k as f64 * 0.13;
            assert!((c.curvature_at(psi) - 1.0 / 12.5).abs() < 1e-14);
            assert!((ParamCurve::curvature(&c, psi) - 1.0 / 12.5).abs() < 1e-14);
        }
    }

    #[test]
    fn ellipse_curvature_matches_closed_form() {
        let (a, b) = (20.0, 14.0);
        // Curvature needs r″, which a cubic spline carries to O(h²): 0.05° knots give 1e-6.
        let n = 7200;
        let ang: Vec<f64> = (0..n).map(|i| i as f64 * TAU / n as f64).collect();
        let r: Vec<f64> = ang.iter().map(|&p| ellipse_radius(a, b, p)).collect();
        let c = PolarCurve::new(&ang, &r).unwrap();
        for k in 0..100 {
            let psi = 0.05 + k as f64 * 0.061;
            let p = c.point(psi);
            // Exact curvature of x²/a² + y²/b² = 1 at (x, y): ab / (b²x²/a² + a²y²/b²)^{3/2}
            let exact =
                a * b / ((b * b * p.x * p.x / (a * a)) + (a * a * p.y * p.y / (b * b))).powf(1.5);
            let got = c.curvature_at(psi);
            assert!(
                ((got - exact) / exact).abs() < 1e-6,
                "psi {psi}: {got} vs {exact}"
            );
        }
    }

    #[test]
    fn offset_of_circle_is_concentric_circle() {
        let n = 720;
        let ts: Vec<f64> = (0..n).map(|i| i as f64 * TAU / n as f64).collect();
        let pts: Vec<Point> = ts
            .iter()
            .map(|&t| Point::new(10.0 * t.cos(), 10.0 * t.sin()))
            .collect();
        let c = SplineCurve::new(&ts, &pts, Ends::Periodic(TAU)).unwrap();
        for k in 0..40 {
            let t = k as f64 * 0.157;
            // Left normal of a CCW circle points to the centre: offset by +3 gives radius 7.
            let q = c.offset_point(t, 3.0);
            assert!((q.to_vec2().length() - 7.0).abs() < 1e-6);
            assert!((c.offset_curvature(t, 3.0) * 7.0 - 1.0).abs() < 1e-5);
        }
    }

    #[test]
    fn chord_points_on_a_circle_have_the_closed_form_spacing() {
        // Circle of radius 10 as a polar curve: chords of 0.5 mm subtend 2·asin(0.025).
        let r = 10.0;
        let n = 64;
        let psi: Vec<f64> = (0..n)
            .map(|k| k as f64 * std::f64::consts::TAU / n as f64)
            .collect();
        let c = PolarCurve::new(&psi, &vec![r; n]).unwrap();
        let pts = chord_points(&c, 0.5, 1e-10).unwrap();
        let step = 2.0 * (0.5f64 / (2.0 * r)).asin();
        let want = (std::f64::consts::TAU / step).ceil() as usize;
        assert_eq!(pts.len(), want);
        for w in pts.windows(2) {
            assert!((w[0].point.distance(w[1].point) - 0.5).abs() < 1e-10);
            assert!((w[1].t - w[0].t - step).abs() < 1e-9);
        }
        // The closing chord back to the start is no longer than the spacing.
        let last = pts.last().unwrap().point;
        assert!(last.distance(pts[0].point) <= 0.5 + 1e-10);
        for q in &pts {
            assert!((q.point.to_vec2().length() - r).abs() < 1e-9);
        }
        assert!(chord_points(&c, 0.0, 1e-9).is_err());
        assert!(chord_points(&c, 0.5, f64::NAN).is_err());
    }
}
