//! Arc fitting: a smooth curve approximated by a tangent-continuous chain of circular arcs
//! (biarcs), with straight lines where the curve is straight.
//!
//! [`fit_arcs`] walks along the curve and, from each knot, takes the longest span whose biarc
//! stays within the caller's tolerance (a greedy march with a doubling-then-bisection search
//! for the span end). A *biarc* joins two knots `P0, P1` with unit tangents `T0, T1` by two
//! arcs that meet tangentially at a junction `J`; this module uses the equal-leg biarc
//! (`|Q0 − P0| = |P1 − Q1|` for the control points `Q0 = P0 + d·T0`, `Q1 = P1 − d·T1`,
//! `J = (Q0 + Q1)/2`). Adjacent arcs that lie on one circle (for example on a circular part
//! of the curve) and collinear lines are merged afterwards, so a circular arc of the curve
//! comes out as one arc. [`fit_arcs_with_breaks`] forces knots where the curvature jumps (the
//! end of a circular part), so that the circular part is not shared with a span of the flank.
//!
//! # Tolerance
//!
//! The deviation of each arc is measured against the exact curve, not only at the knots. The
//! curve span a biarc stands for is split at the parameter where the curve crosses the common
//! normal of the two arcs at `J`; on each sub-span the fitter maximises the distance of the
//! curve point `c(t)` from the arc's circle, `| |c(t) − C| − r |`, computed in a form that stays
//! accurate for nearly straight arcs. It also checks that `c(t)` advances monotonically along
//! the arc on that sub-span. Under that condition the radial distance is the Hausdorff distance
//! between the curve sub-span and the arc: every curve point is that close to the arc, and every
//! arc point to the curve.
//!
//! The maximum comes from [`SAMPLES`] samples per sub-span, with every sampled local maximum
//! refined by golden-section search to far below a nanometre. It is exact to rounding unless
//! the error function has a peak narrower than the sample spacing that no sample sees. For a C²
//! curve the error of a biarc along its short span is smooth and has only a few extrema, so the
//! sampling does not miss them in practice. It is a dense-sampling bound, not an interval
//! bound. [`ArcPath::max_deviation`] is the largest such maximum over all segments, and it is
//! always at most the requested tolerance.
//!
//! Tangent continuity is exact by construction up to rounding (about 1e-15 rad): both arcs of
//! a biarc share the tangent at `J`, and consecutive biarcs share the curve tangent at their
//! common knot. Lines are used only where an arc would turn less than [`LINE_SWEEP`] rad, so
//! the kink that replacing a very flat arc by its chord introduces is below that angle.

use crate::roots::{bracketed, golden_max};
use crate::{GeometryError, ParamCurve, Point, Vec2};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Samples per arc sub-span of the dense deviation search (see the module's `# Tolerance`).
pub const SAMPLES: usize = 32;

/// An arc whose sweep is at most this many radians is written as its chord, a line.
pub const LINE_SWEEP: f64 = 1e-10;

/// Largest sweep of one arc of a biarc, rad (before merging).
const MAX_PIECE_SWEEP: f64 = FRAC_PI_2;

/// Largest sweep of an arc after merging arcs on a common circle, rad.
const MAX_MERGED_SWEEP: f64 = PI;

/// One element of an [`ArcPath`]: a circular arc or a straight line, with its drawing
/// direction from `start` to `end`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Segment {
    /// A circular arc from `start` to `end` about `center`.
    Arc {
        /// Centre of the circle.
        center: Point,
        /// Radius, mm (positive).
        radius: f64,
        /// First point in drawing direction.
        start: Point,
        /// Last point in drawing direction.
        end: Point,
        /// Whether the arc turns counter-clockwise from `start` to `end`.
        ccw: bool,
    },
    /// A straight line from `start` to `end`.
    Line {
        /// First point.
        start: Point,
        /// Last point.
        end: Point,
    },
}

impl Segment {
    /// The first point in drawing direction.
    pub fn start(&self) -> Point {
        match *self {
            Segment::Arc { start, .. } | Segment::Line { start, .. } => start,
        }
    }

    /// The last point in drawing direction.
    pub fn end(&self) -> Point {
        match *self {
            Segment::Arc { end, .. } | Segment::Line { end, .. } => end,
        }
    }

    /// Signed sweep angle, rad: positive counter-clockwise, in `(−2π, 2π)`; zero for a line.
    pub fn sweep(&self) -> f64 {
        match *self {
            Segment::Line { .. } => 0.0,
            Segment::Arc {
                center,
                start,
                end,
                ccw,
                ..
            } => {
                let (a, b) = (start - center, end - center);
                let phi = a.cross(b).atan2(a.dot(b));
                if ccw && phi <= 0.0 {
                    phi + TAU
                } else if !ccw && phi >= 0.0 {
                    phi - TAU
                } else {
                    phi
                }
            }
        }
    }

    /// Length, mm.
    pub fn length(&self) -> f64 {
        match *self {
            Segment::Line { start, end } => start.distance(end),
            Segment::Arc { radius, .. } => radius * self.sweep().abs(),
        }
    }

    /// The point at fraction `s ∈ [0, 1]` of the way along the segment (by length).
    pub fn point_at(&self, s: f64) -> Point {
        match *self {
            Segment::Line { start, end } => start.lerp(end, s),
            Segment::Arc { center, start, .. } => {
                center + (start - center).rotate(s * self.sweep())
            }
        }
    }

    /// The unit tangent (drawing direction) at fraction `s ∈ [0, 1]` of the way along.
    pub fn tangent_at(&self, s: f64) -> Vec2 {
        match *self {
            Segment::Line { start, end } => (end - start).normalize(),
            Segment::Arc { center, ccw, .. } => {
                let t = (self.point_at(s) - center).normalize().perp();
                if ccw {
                    t
                } else {
                    -t
                }
            }
        }
    }

    /// The unit tangent at the start, computed from the segment's own geometry.
    pub fn start_tangent(&self) -> Vec2 {
        match *self {
            Segment::Line { start, end } => (end - start).normalize(),
            Segment::Arc {
                center, start, ccw, ..
            } => {
                let t = (start - center).normalize().perp();
                if ccw {
                    t
                } else {
                    -t
                }
            }
        }
    }

    /// The unit tangent at the end, computed from the segment's own geometry.
    pub fn end_tangent(&self) -> Vec2 {
        match *self {
            Segment::Line { start, end } => (end - start).normalize(),
            Segment::Arc {
                center, end, ccw, ..
            } => {
                let t = (end - center).normalize().perp();
                if ccw {
                    t
                } else {
                    -t
                }
            }
        }
    }

    /// The same segment drawn the other way.
    pub fn reversed(&self) -> Segment {
        match *self {
            Segment::Line { start, end } => Segment::Line {
                start: end,
                end: start,
            },
            Segment::Arc {
                center,
                radius,
                start,
                end,
                ccw,
            } => Segment::Arc {
                center,
                radius,
                start: end,
                end: start,
                ccw: !ccw,
            },
        }
    }

    /// The polyline bulge `tan(sweep/4)` (positive counter-clockwise; zero for a line).
    pub fn bulge(&self) -> f64 {
        (self.sweep() / 4.0).tan()
    }

    /// Euclidean distance from `p` to the segment (the arc or line itself, not its circle).
    pub fn distance_to(&self, p: Point) -> f64 {
        match *self {
            Segment::Line { start, end } => {
                let d = end - start;
                let den = d.length_squared();
                let u = if den > 0.0 {
                    ((p - start).dot(d) / den).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                p.distance(start + d * u)
            }
            Segment::Arc {
                center,
                radius,
                start,
                end,
                ..
            } => {
                let sweep = self.sweep();
                let (a, b) = (start - center, p - center);
                let mut phi = a.cross(b).atan2(a.dot(b));
                if sweep > 0.0 && phi < 0.0 {
                    phi += TAU;
                } else if sweep < 0.0 && phi > 0.0 {
                    phi -= TAU;
                }
                if phi.abs() <= sweep.abs() {
                    (b.length() - radius).abs()
                } else {
                    p.distance(start).min(p.distance(end))
                }
            }
        }
    }
}

/// A chain of [`Segment`]s, each starting exactly (bitwise) where the previous one ends; for a
/// closed path the last segment ends exactly where the first starts.
///
/// # Tolerance
///
/// `max_deviation` is the fitter's measured deviation from the exact curve (see the module's
/// `# Tolerance`): the largest distance, mm, between a curve point and the arc or line that
/// stands for it, found by dense sampling with local refinement. It never exceeds the tolerance
/// the path was fitted to.
#[derive(Clone, Debug, PartialEq)]
pub struct ArcPath {
    /// The segments in drawing order.
    pub segments: Vec<Segment>,
    /// Whether the last segment ends at the first one's start.
    pub closed: bool,
    /// Measured deviation from the fitted curve, mm (zero for a path not made by a fit).
    pub max_deviation: f64,
}

impl ArcPath {
    /// Number of arcs.
    pub fn arc_count(&self) -> usize {
        self.segments
            .iter()
            .filter(|s| matches!(s, Segment::Arc { .. }))
            .count()
    }

    /// Number of lines.
    pub fn line_count(&self) -> usize {
        self.segments.len() - self.arc_count()
    }

    /// Total length, mm.
    pub fn length(&self) -> f64 {
        self.segments.iter().map(Segment::length).sum()
    }

    /// First point (`None` for an empty path).
    pub fn start(&self) -> Option<Point> {
        self.segments.first().map(Segment::start)
    }

    /// Last point (`None` for an empty path).
    pub fn end(&self) -> Option<Point> {
        self.segments.last().map(Segment::end)
    }

    /// Points along the path at most `spacing` mm apart (measured along each segment), each
    /// segment's end points included; shared joints appear once. A closed path does not repeat
    /// its first point at the end.
    ///
    /// A non-positive or non-finite `spacing` gives only the joints.
    pub fn sample(&self, spacing: f64) -> Vec<Point> {
        let mut out = Vec::new();
        if let Some(p) = self.start() {
            out.push(p);
        }
        let n_seg = self.segments.len();
        for (i, seg) in self.segments.iter().enumerate() {
            let n = if spacing > 0.0 && spacing.is_finite() {
                ((seg.length() / spacing).ceil() as usize).max(1)
            } else {
                1
            };
            for k in 1..n {
                out.push(seg.point_at(k as f64 / n as f64));
            }
            if !(self.closed && i + 1 == n_seg) {
                out.push(seg.end());
            }
        }
        out
    }

    /// Signed enclosed area, mm² (positive for a counter-clockwise closed path): the shoelace
    /// sum over chords plus each arc's circular segment.
    pub fn signed_area(&self) -> f64 {
        let mut a = 0.0;
        for seg in &self.segments {
            let (s, e) = (seg.start(), seg.end());
            a += 0.5 * (s.x * e.y - e.x * s.y);
            if let Segment::Arc { radius, .. } = *seg {
                let th = seg.sweep();
                a += 0.5 * radius * radius * (th - th.sin());
            }
        }
        a
    }

    /// The same path drawn the other way (joints stay bitwise shared).
    pub fn reversed(&self) -> ArcPath {
        ArcPath {
            segments: self.segments.iter().rev().map(Segment::reversed).collect(),
            closed: self.closed,
            max_deviation: self.max_deviation,
        }
    }

    /// Euclidean distance from `p` to the nearest segment (infinite for an empty path).
    pub fn distance_to(&self, p: Point) -> f64 {
        self.segments
            .iter()
            .map(|s| s.distance_to(p))
            .fold(f64::INFINITY, f64::min)
    }

    /// The largest angle, rad, between the end tangent of a segment and the start tangent of
    /// the next (including the closing joint of a closed path), from the segments' own geometry.
    pub fn max_joint_angle(&self) -> f64 {
        let n = self.segments.len();
        let joints = if self.closed { n } else { n.saturating_sub(1) };
        (0..joints)
            .map(|i| {
                let a = self.segments[i].end_tangent();
                let b = self.segments[(i + 1) % n].start_tangent();
                a.cross(b).atan2(a.dot(b)).abs()
            })
            .fold(0.0, f64::max)
    }

    /// The largest distance between the end of a segment and the start of the next (including
    /// the closing joint of a closed path). Zero for a path from [`fit_arcs`].
    pub fn max_joint_gap(&self) -> f64 {
        let n = self.segments.len();
        let joints = if self.closed { n } else { n.saturating_sub(1) };
        (0..joints)
            .map(|i| {
                self.segments[i]
                    .end()
                    .distance(self.segments[(i + 1) % n].start())
            })
            .fold(0.0, f64::max)
    }
}

/// Whether `x` is finite and positive (false for NaN).
fn positive(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

/// A piece of the fit: a circle arc (or line, `k == 0`) from `s` with unit tangent `t` and
/// signed curvature `k` to `e`, standing for the curve on `[ta, tb]`.
#[derive(Clone, Copy, Debug)]
struct Piece {
    s: Point,
    t: Vec2,
    k: f64,
    e: Point,
    ta: f64,
    tb: f64,
    dev: f64,
}

impl Piece {
    /// Signed sweep from the tangent-chord angle.
    fn sweep(&self) -> f64 {
        let u = self.e - self.s;
        2.0 * self.t.cross(u).atan2(self.t.dot(u))
    }

    /// The unit tangent at the end: the start tangent reflected in the chord.
    fn end_tangent(&self) -> Vec2 {
        let u = (self.e - self.s).normalize();
        u * (2.0 * self.t.dot(u)) - self.t
    }

    fn to_segment(self) -> Segment {
        if self.k == 0.0 {
            Segment::Line {
                start: self.s,
                end: self.e,
            }
        } else {
            let n = self.t.perp();
            Segment::Arc {
                center: self.s + n * (1.0 / self.k),
                radius: 1.0 / self.k.abs(),
                start: self.s,
                end: self.e,
                ccw: self.k > 0.0,
            }
        }
    }
}

/// The arc from `s` with unit tangent `t` through `e` (a line when it would sweep less than
/// [`LINE_SWEEP`]).
fn arc_through(s: Point, t: Vec2, e: Point, ta: f64, tb: f64) -> Option<Piece> {
    let u = e - s;
    let uu = u.length_squared();
    if !positive(uu) {
        return None;
    }
    let mut p = Piece {
        s,
        t,
        k: 2.0 * t.cross(u) / uu,
        e,
        ta,
        tb,
        dev: 0.0,
    };
    if p.sweep().abs() <= LINE_SWEEP {
        p.k = 0.0;
    }
    Some(p)
}

/// Distance of `q` from the circle (or line, `k = 0`) through `s` with unit tangent `t` and
/// signed curvature `k`: `|D| / (1 + √(1 + kD))` with `D = k|u|² − 2 u·n`, `u = q − s` — the
/// exact `| |q − C| − r |` without the cancellation of subtracting two large numbers.
fn circle_distance(s: Point, t: Vec2, k: f64, q: Point) -> f64 {
    let u = q - s;
    let d = k * u.length_squared() - 2.0 * u.dot(t.perp());
    d.abs() / (1.0 + (1.0 + k * d).max(0.0).sqrt())
}

/// Maximises the distance of the curve on `[ta, tb]` from the piece's circle; `None` when the
/// curve does not advance monotonically along the piece.
fn piece_deviation<C: ParamCurve + ?Sized>(curve: &C, p: &Piece, ta: f64, tb: f64) -> Option<f64> {
    let n = SAMPLES;
    let h = (tb - ta) / n as f64;
    let dist = |t: f64| circle_distance(p.s, p.t, p.k, curve.eval(t));
    let mut g = [0.0f64; SAMPLES + 1];
    for (i, gi) in g.iter_mut().enumerate() {
        let t = if i == n { tb } else { ta + h * i as f64 };
        let q = curve.eval(t);
        // Direction of travel along the arc at the angular position of q: T + k·perp(q − s).
        let along = p.t + (q - p.s).perp() * p.k;
        if curve.deriv(t).dot(along) <= 0.0 {
            return None;
        }
        *gi = circle_distance(p.s, p.t, p.k, q);
        if !gi.is_finite() {
            return None;
        }
    }
    let mut best = g.iter().cloned().fold(0.0, f64::max);
    for i in 0..=n {
        let left = if i > 0 { g[i - 1] } else { f64::NEG_INFINITY };
        let right = if i < n { g[i + 1] } else { f64::NEG_INFINITY };
        if g[i] >= left && g[i] >= right && g[i] > 0.0 {
            let lo = ta + h * (i.max(1) - 1) as f64;
            let hi = (ta + h * (i + 1).min(n) as f64).min(tb);
            best = best.max(golden_max(dist, lo, hi, 1e-15 * (1.0 + lo.abs()), 48).value);
        }
    }
    Some(best)
}

/// The curve's knot data: point and unit tangent.
#[derive(Clone, Copy, Debug)]
struct Knot {
    t: f64,
    p: Point,
    tan: Vec2,
}

/// The biarc between two knots with its measured deviation, or `None` when it is degenerate,
/// turns too far, or the curve does not follow it monotonically.
fn biarc<C: ParamCurve + ?Sized>(curve: &C, a: &Knot, b: &Knot) -> Option<[Piece; 2]> {
    let v = b.p - a.p;
    let vv = v.length_squared();
    if !positive(vv) {
        return None;
    }
    let tsum = a.tan + b.tan;
    let vt = v.dot(tsum);
    let aa = 2.0 * (1.0 - a.tan.dot(b.tan));
    let den = vt + (vt * vt + aa * vv).max(0.0).sqrt();
    if !positive(den) {
        return None;
    }
    let d = vv / den;
    if !positive(d) {
        return None;
    }
    let q0 = a.p + a.tan * d;
    let q1 = b.p - b.tan * d;
    let j = q0.lerp(q1, 0.5);
    let mut p1 = arc_through(a.p, a.tan, j, a.t, b.t)?;
    let tj = p1.end_tangent();
    let mut p2 = arc_through(j, tj, b.p, a.t, b.t)?;
    if p1.sweep().abs() > MAX_PIECE_SWEEP || p2.sweep().abs() > MAX_PIECE_SWEEP {
        return None;
    }
    // Split the curve span where it crosses the common normal at J.
    let f = |t: f64| (tj.dot(curve.eval(t) - j), tj.dot(curve.deriv(t)));
    let x_tol = 1e-12 * (b.t - a.t) + 4.0 * f64::EPSILON * (a.t.abs() + b.t.abs());
    let tm = bracketed(f, a.t, b.t, x_tol, 0.0, 200).ok()?.x;
    if !(tm > a.t && tm < b.t) {
        return None;
    }
    p1.tb = tm;
    p2.ta = tm;
    p1.dev = piece_deviation(curve, &p1, a.t, tm)?;
    p2.dev = piece_deviation(curve, &p2, tm, b.t)?;
    Some([p1, p2])
}

fn knot<C: ParamCurve + ?Sized>(curve: &C, t: f64) -> Result<Knot, GeometryError> {
    let p = curve.eval(t);
    let d = curve.deriv(t);
    let len = d.length();
    if !positive(len) || !p.is_finite() {
        return Err(GeometryError::InvalidArgument(
            "arc fit: the curve is singular or not finite at a knot",
        ));
    }
    Ok(Knot {
        t,
        p,
        tan: d * (1.0 / len),
    })
}

/// Fits the curve on `[t0, t1]` with a tangent-continuous chain of arcs (lines where it is
/// straight) within `tolerance` mm, using as few segments as the greedy longest-span march
/// allows. The path follows increasing `t`.
///
/// For `closed == true` the curve must close on itself (`c(t1) = c(t0)` within the tolerance,
/// with the same tangent direction); the path then starts and ends at exactly the same point
/// `c(t0)` with the tangent there.
///
/// # Tolerance
///
/// Every segment lies within `tolerance` of the curve span it stands for and vice versa, as
/// measured by dense sampling with refinement (see the module's `# Tolerance`); the result's
/// `max_deviation` is the largest measured value. Joints are shared bitwise and tangent to
/// rounding.
///
/// # Errors
///
/// [`GeometryError::InvalidArgument`] for a tolerance that is not finite and positive, an empty
/// or non-finite interval, a curve that is singular at a knot, or a `closed` curve that does
/// not close; [`GeometryError::NoConvergence`] when no span, however short, meets the tolerance
/// (a tolerance below the rounding of the curve, or a corner or cusp in the curve).
pub fn fit_arcs<C: ParamCurve + ?Sized>(
    curve: &C,
    t0: f64,
    t1: f64,
    closed: bool,
    tolerance: f64,
) -> Result<ArcPath, GeometryError> {
    let (first, last) = end_knots(curve, t0, t1, closed, tolerance)?;
    fit_with_breaks(curve, first, last, &[], closed, tolerance)
}

/// Fits the curve on `[t0, t1]` like [`fit_arcs`], with knots forced at the parameters
/// `breaks` (those inside `(t0, t1)`; sorted here). Use a break where the curve's curvature
/// jumps — for example where a circular arc of the curve ends and a flank begins: the
/// circular part then comes out as a single arc (when it sweeps at most π).
///
/// # Tolerance
///
/// As [`fit_arcs`].
///
/// # Errors
///
/// As [`fit_arcs`]; also a non-finite break.
pub fn fit_arcs_with_breaks<C: ParamCurve + ?Sized>(
    curve: &C,
    t0: f64,
    t1: f64,
    breaks: &[f64],
    closed: bool,
    tolerance: f64,
) -> Result<ArcPath, GeometryError> {
    if breaks.iter().any(|b| !b.is_finite()) {
        return Err(GeometryError::InvalidArgument(
            "arc fit: a break is not finite",
        ));
    }
    let (first, last) = end_knots(curve, t0, t1, closed, tolerance)?;
    fit_with_breaks(curve, first, last, breaks, closed, tolerance)
}

fn fit_with_breaks<C: ParamCurve + ?Sized>(
    curve: &C,
    first: Knot,
    last: Knot,
    breaks: &[f64],
    closed: bool,
    tolerance: f64,
) -> Result<ArcPath, GeometryError> {
    let mut inner: Vec<f64> = breaks
        .iter()
        .copied()
        .filter(|&b| b > first.t && b < last.t)
        .collect();
    inner.sort_by(f64::total_cmp);
    inner.dedup();
    let mut pieces: Vec<Piece> = Vec::new();
    let mut a = first;
    for b in inner {
        let k = knot(curve, b)?;
        fit_span(curve, a, k, tolerance, &mut pieces)?;
        a = k;
    }
    fit_span(curve, a, last, tolerance, &mut pieces)?;
    let pieces = merge(curve, pieces, tolerance);
    let max_deviation = pieces.iter().map(|p| p.dev).fold(0.0, f64::max);
    Ok(ArcPath {
        segments: pieces.into_iter().map(Piece::to_segment).collect(),
        closed,
        max_deviation,
    })
}

/// Checks the arguments of a fit and returns its end knots (for a closed fit the last knot is
/// the first one at parameter `t1`, so the path closes bitwise).
fn end_knots<C: ParamCurve + ?Sized>(
    curve: &C,
    t0: f64,
    t1: f64,
    closed: bool,
    tolerance: f64,
) -> Result<(Knot, Knot), GeometryError> {
    if !positive(tolerance) {
        return Err(GeometryError::InvalidArgument(
            "arc fit: tolerance must be finite and positive",
        ));
    }
    if !(t0.is_finite() && t1.is_finite() && t1 > t0) {
        return Err(GeometryError::InvalidArgument(
            "arc fit: parameter interval must be finite and non-empty",
        ));
    }
    let first = knot(curve, t0)?;
    let last = if closed {
        let end = knot(curve, t1)?;
        if end.p.distance(first.p) > tolerance || end.tan.dot(first.tan) < 1.0 - 1e-9 {
            return Err(GeometryError::InvalidArgument(
                "arc fit: a closed fit needs a curve that closes with a common tangent",
            ));
        }
        Knot { t: t1, ..first }
    } else {
        knot(curve, t1)?
    };
    Ok((first, last))
}

/// The greedy longest-span march from knot `first` to knot `last`.
fn fit_span<C: ParamCurve + ?Sized>(
    curve: &C,
    first: Knot,
    last: Knot,
    tolerance: f64,
    pieces: &mut Vec<Piece>,
) -> Result<(), GeometryError> {
    let (t0, t1) = (first.t, last.t);
    let span = t1 - t0;
    let min_span = span * 1e-9;
    let mut a = first;
    let mut h = span / 8.0;
    let at = |t: f64| -> Result<Knot, GeometryError> {
        if t >= t1 {
            Ok(last)
        } else {
            knot(curve, t)
        }
    };
    let ok = |p: &Option<[Piece; 2]>| matches!(p, Some([x, y]) if x.dev <= tolerance && y.dev <= tolerance);
    while a.t < t1 {
        let mut cand = (a.t + h).min(t1);
        let mut good: Option<(Knot, [Piece; 2])> = None;
        let mut bad: Option<f64> = None;
        // Grow while feasible.
        loop {
            let b = at(cand)?;
            let fit = biarc(curve, &a, &b);
            if ok(&fit) {
                if let Some(f) = fit {
                    good = Some((b, f));
                }
                if cand >= t1 {
                    break;
                }
                cand = (a.t + 2.0 * (cand - a.t)).min(t1);
            } else {
                bad = Some(cand);
                break;
            }
        }
        // Shrink until feasible.
        while good.is_none() {
            let hi = bad.unwrap_or(cand);
            let c = a.t + 0.5 * (hi - a.t);
            if c - a.t < min_span {
                let residual = biarc(curve, &a, &at(hi)?)
                    .map(|[x, y]| x.dev.max(y.dev))
                    .unwrap_or(f64::INFINITY);
                return Err(GeometryError::NoConvergence {
                    hint: a.t,
                    last: hi,
                    residual,
                    iterations: pieces.len(),
                });
            }
            let b = at(c)?;
            let fit = biarc(curve, &a, &b);
            if ok(&fit) {
                if let Some(f) = fit {
                    good = Some((b, f));
                }
            } else {
                bad = Some(c);
            }
        }
        // Bisect between the last feasible and the first infeasible end.
        if let (Some(mut hi), Some((ref mut gk, ref mut gf))) = (bad, good.as_mut()) {
            for _ in 0..12 {
                if hi - gk.t <= 0.01 * (gk.t - a.t) {
                    break;
                }
                let c = 0.5 * (gk.t + hi);
                let b = at(c)?;
                let fit = biarc(curve, &a, &b);
                match fit {
                    Some(f) if ok(&fit) => {
                        *gk = b;
                        *gf = f;
                    }
                    _ => hi = c,
                }
            }
        }
        let Some((b, f)) = good else {
            break;
        };
        h = b.t - a.t;
        pieces.extend_from_slice(&f);
        a = b;
    }
    Ok(())
}

/// Fits a closed curve over its whole domain: `fit_arcs(curve, t0, t1, true, tolerance)`.
///
/// # Tolerance
///
/// As [`fit_arcs`].
///
/// # Errors
///
/// As [`fit_arcs`].
pub fn fit_closed<C: ParamCurve + ?Sized>(
    curve: &C,
    tolerance: f64,
) -> Result<ArcPath, GeometryError> {
    let (t0, t1) = curve.domain();
    fit_arcs(curve, t0, t1, true, tolerance)
}

/// Merges neighbouring pieces on one circle (or one line) when the merged piece still meets the
/// tolerance and keeps the tangent at its far end.
fn merge<C: ParamCurve + ?Sized>(curve: &C, pieces: Vec<Piece>, tolerance: f64) -> Vec<Piece> {
    let mut out: Vec<Piece> = Vec::with_capacity(pieces.len());
    for p in pieces {
        if let Some(q) = out.last() {
            let same_circle = if q.k == 0.0 && p.k == 0.0 {
                true
            } else {
                q.k * p.k > 0.0 && (q.k - p.k).abs() <= 1e-9 * q.k.abs()
            };
            if same_circle {
                if let Some(mut m) = arc_through(q.s, q.t, p.e, q.ta, p.tb) {
                    let te = m.end_tangent();
                    let tp = p.end_tangent();
                    let kink = te.cross(tp).atan2(te.dot(tp)).abs();
                    if (m.k == 0.0) == (q.k == 0.0)
                        && kink <= 1e-12
                        && m.sweep().abs() <= MAX_MERGED_SWEEP
                    {
                        if let Some(dev) = piece_deviation(curve, &m, q.ta, p.tb) {
                            if dev <= tolerance {
                                m.dev = dev;
                                if let Some(l) = out.last_mut() {
                                    *l = m;
                                }
                                continue;
                            }
                        }
                    }
                }
            }
        }
        out.push(p);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::PolarCurve;
    use proptest::prelude::*;

    /// An exact analytic closed or open curve: x = a cos t + Σ…, y = b sin t + Σ….
    struct Fourier {
        /// (k, ax, bx, ay, by): x += ax cos kt + bx sin kt, y += ay cos kt + by sin kt
        terms: Vec<(f64, f64, f64, f64, f64)>,
        domain: (f64, f64),
    }

    impl ParamCurve for Fourier {
        fn domain(&self) -> (f64, f64) {
            self.domain
        }
        fn eval(&self, t: f64) -> Point {
            let mut p = Point::ORIGIN;
            for &(k, ax, bx, ay, by) in &self.terms {
                let (s, c) = (k * t).sin_cos();
                p.x += ax * c + bx * s;
                p.y += ay * c + by * s;
            }
            p
        }
        fn deriv(&self, t: f64) -> Vec2 {
            let mut v = Vec2::ZERO;
            for &(k, ax, bx, ay, by) in &self.terms {
                let (s, c) = (k * t).sin_cos();
                v.x += k * (-ax * s + bx * c);
                v.y += k * (-ay * s + by * c);
            }
            v
        }
        fn deriv2(&self, t: f64) -> Vec2 {
            let mut v = Vec2::ZERO;
            for &(k, ax, bx, ay, by) in &self.terms {
                let (s, c) = (k * t).sin_cos();
                v.x -= k * k * (ax * c + bx * s);
                v.y -= k * k * (ay * c + by * s);
            }
            v
        }
    }

    fn ellipse(a: f64, b: f64) -> Fourier {
        Fourier {
            terms: vec![(1.0, a, 0.0, 0.0, b)],
            domain: (0.0, TAU),
        }
    }

    /// Independent check, curve → path: dense curve points, distance to the nearest segment.
    fn curve_to_path<C: ParamCurve + ?Sized>(c: &C, t0: f64, t1: f64, path: &ArcPath) -> f64 {
        let n = 20_000;
        (0..=n)
            .map(|i| path.distance_to(c.eval(t0 + (t1 - t0) * i as f64 / n as f64)))
            .fold(0.0, f64::max)
    }

    /// Independent check, path → curve: dense path points, distance to the curve (dense
    /// search for the nearest parameter, then Newton on (c − p)·c′ = 0).
    fn path_to_curve<C: ParamCurve + ?Sized>(c: &C, t0: f64, t1: f64, path: &ArcPath) -> f64 {
        let m = 4000;
        let ts: Vec<f64> = (0..=m)
            .map(|i| t0 + (t1 - t0) * i as f64 / m as f64)
            .collect();
        let cs: Vec<Point> = ts.iter().map(|&t| c.eval(t)).collect();
        let mut worst: f64 = 0.0;
        for seg in &path.segments {
            for k in 0..=16 {
                let p = seg.point_at(k as f64 / 16.0);
                let (mut bi, mut bd) = (0, f64::INFINITY);
                for (i, q) in cs.iter().enumerate() {
                    let d = q.distance(p);
                    if d < bd {
                        (bi, bd) = (i, d);
                    }
                }
                let mut t = ts[bi];
                for _ in 0..20 {
                    let (q, d1, d2) = (c.eval(t), c.deriv(t), c.deriv2(t));
                    let f = (q - p).dot(d1);
                    let df = d1.dot(d1) + (q - p).dot(d2);
                    if df <= 0.0 {
                        break;
                    }
                    t = (t - f / df).clamp(t0, t1);
                }
                worst = worst.max(bd.min(c.eval(t).distance(p)));
            }
        }
        worst
    }

    fn check_chain(path: &ArcPath) {
        let n = path.segments.len();
        for i in 0..n - 1 {
            assert_eq!(
                path.segments[i].end(),
                path.segments[i + 1].start(),
                "joint {i}"
            );
        }
        if path.closed {
            assert_eq!(path.segments[n - 1].end(), path.segments[0].start());
        }
        assert!(
            path.max_joint_angle() < 1e-9,
            "joint angle {}",
            path.max_joint_angle()
        );
        assert_eq!(path.max_joint_gap(), 0.0);
    }

    #[test]
    fn circle_fits_as_few_arcs_of_its_radius() {
        let n = 90;
        let ang: Vec<f64> = (0..n).map(|i| i as f64 * TAU / n as f64).collect();
        let c = PolarCurve::new(&ang, &vec![17.5; n]).unwrap();
        let path = fit_closed(&c, 0.0005).unwrap();
        println!("circle r 17.5 at 0.0005 mm: {} arcs", path.arc_count());
        check_chain(&path);
        assert!(path.segments.len() <= 4, "{} segments", path.segments.len());
        for s in &path.segments {
            match *s {
                Segment::Arc { radius, ccw, .. } => {
                    assert!((radius - 17.5).abs() < 1e-9);
                    assert!(ccw);
                }
                Segment::Line { .. } => panic!("line in a circle"),
            }
        }
        assert!((path.length() - TAU * 17.5).abs() < 1e-9);
        assert!((path.signed_area() - PI * 17.5 * 17.5).abs() < 1e-7);
    }

    #[test]
    fn ellipse_at_half_a_micron() {
        let e = ellipse(25.0, 16.0);
        let tol = 0.0005;
        let path = fit_closed(&e, tol).unwrap();
        check_chain(&path);
        let indep = curve_to_path(&e, 0.0, TAU, &path);
        let back = path_to_curve(&e, 0.0, TAU, &path);
        println!(
            "ellipse 25 x 16 at {tol} mm: {} arcs, {} lines, fitter max deviation {:.3e} mm, \
             independent curve->path {:.3e}, path->curve {:.3e}",
            path.arc_count(),
            path.line_count(),
            path.max_deviation,
            indep,
            back
        );
        assert!(path.max_deviation <= tol);
        assert!(indep <= tol * (1.0 + 1e-9), "{indep}");
        assert!(back <= tol * (1.0 + 1e-9), "{back}");
        assert!(path.arc_count() > 8 && path.arc_count() < 400);
        assert!(path.signed_area() > 0.0);
    }

    #[test]
    fn straight_curve_gives_a_line_and_circular_part_one_arc() {
        // A straight open curve.
        let line = Fourier {
            terms: vec![(0.0, 1.0, 0.0, 2.0, 0.0), (1e-9, 0.0, 3e9, 0.0, 1e9)],
            domain: (0.0, 10.0),
        };
        let p = fit_arcs(&line, 0.0, 10.0, false, 0.001).unwrap();
        assert_eq!(p.segments.len(), 1, "{:?}", p.segments);
        assert_eq!(p.line_count(), 1);
        // A 120° arc of a circle as an open curve.
        let c = ellipse(12.0, 12.0);
        let p = fit_arcs(&c, 0.3, 0.3 + TAU / 3.0, false, 0.0005).unwrap();
        assert_eq!(p.segments.len(), 1, "{:?}", p.segments);
        check_chain(&p);
    }

    #[test]
    fn bad_tolerance_is_rejected() {
        let e = ellipse(3.0, 2.0);
        for tol in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                fit_closed(&e, tol),
                Err(GeometryError::InvalidArgument(_))
            ));
        }
        // Not closed.
        assert!(fit_arcs(&e, 0.0, 3.0, true, 0.001).is_err());
    }

    fn star(r0: f64, amps: &[(f64, f64)]) -> PolarCurve {
        let n = 360;
        let ang: Vec<f64> = (0..n).map(|i| i as f64 * TAU / n as f64).collect();
        let r: Vec<f64> = ang
            .iter()
            .map(|&p| {
                r0 + amps
                    .iter()
                    .enumerate()
                    .map(|(k, &(a, ph))| a * ((k + 2) as f64 * p + ph).cos())
                    .sum::<f64>()
            })
            .collect();
        PolarCurve::new(&ang, &r).unwrap()
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

        #[test]
        fn random_star_curves_fit_within_tolerance(
            r0 in 10.0f64..40.0,
            amps in proptest::collection::vec((0.0f64..0.04, 0.0f64..TAU), 1..4),
            tol_exp in -3.5f64..-2.0,
        ) {
            let amps: Vec<(f64, f64)> = amps.iter().map(|&(a, p)| (a * r0, p)).collect();
            let c = star(r0, &amps);
            let tol = 10f64.powf(tol_exp);
            let path = fit_closed(&c, tol).unwrap();
            check_chain(&path);
            let (t0, t1) = c.domain();
            prop_assert!(path.max_deviation <= tol);
            let indep = curve_to_path(&c, t0, t1, &path);
            prop_assert!(indep <= tol * (1.0 + 1e-9), "curve->path {} > {}", indep, tol);
            let back = path_to_curve(&c, t0, t1, &path);
            prop_assert!(back <= tol * (1.0 + 1e-9), "path->curve {} > {}", back, tol);
            prop_assert!(path.signed_area() > 0.0);
        }

        #[test]
        fn random_open_curves_fit_within_tolerance(
            coef in proptest::collection::vec(-1.5f64..1.5, 8),
            t0 in 0.0f64..3.0,
            len in 0.5f64..4.0,
            tol_exp in -3.5f64..-2.0,
        ) {
            // A large first harmonic keeps the curve regular; small higher ones bend it.
            let c = Fourier {
                terms: vec![
                    (1.0, 20.0, 0.0, 0.0, 14.0),
                    (2.0, coef[0], coef[1], coef[2], coef[3]),
                    (3.0, 0.3 * coef[4], 0.3 * coef[5], 0.3 * coef[6], 0.3 * coef[7]),
                ],
                domain: (t0, t0 + len),
            };
            let tol = 10f64.powf(tol_exp);
            let path = fit_arcs(&c, t0, t0 + len, false, tol).unwrap();
            check_chain(&path);
            prop_assert_eq!(path.start(), Some(c.eval(t0)));
            prop_assert_eq!(path.end(), Some(c.eval(t0 + len)));
            prop_assert!(path.max_deviation <= tol);
            let indep = curve_to_path(&c, t0, t0 + len, &path);
            prop_assert!(indep <= tol * (1.0 + 1e-9), "curve->path {} > {}", indep, tol);
            let back = path_to_curve(&c, t0, t0 + len, &path);
            prop_assert!(back <= tol * (1.0 + 1e-9), "path->curve {} > {}", back, tol);
        }
    }
}
