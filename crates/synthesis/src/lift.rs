//! Input lift curves over a whole revolution.
//!
//! A [`LiftCurve`] is the desired lift of one disk (cam or eccentric) as a function of the disk's
//! own angle θ over one revolution, periodic in 2π. Angles are radians in the API; durations a
//! user writes are degrees of the disk's own angle (not crank angle).
//!
//! Two forms:
//!
//! - **segments** ([`LiftCurve::from_segments`]): rises, falls and dwells laid end to end from
//!   θ = 0, each rise or fall a [`Law`] scaled by its lift step and duration; evaluation is
//!   exact from the law. The curve starts at θ = 0 with lift 0 (the disk's zero is where its
//!   curve starts) and must close at lift 0 after 360°.
//! - **table** ([`LiftCurve::from_table`]): a periodic C2 cubic spline through measured or
//!   tabulated points.

use crate::law::Law;
use crate::SynthesisError;
use hvvt_geometry::{CubicSpline, Ends, Jet};
use std::f64::consts::TAU;

/// Tolerance on the sum of the segment durations, degrees.
const DURATION_SUM_TOL_DEG: f64 = 1e-9;

/// Fewest points a table curve may have.
const MIN_TABLE_POINTS: usize = 8;

/// One segment of a lift curve given by segments. Durations are degrees of the disk's own
/// angle and must be positive.
///
/// A rise or fall takes any [`Law`], including an acceleration-based one
/// ([`Law::Acceleration`]); a fall evaluates its law as given (`h = h₀ + Δ s(u)` with `Δ < 0`),
/// so the fall mirroring a rise uses the rise's [`Law::reversed`].
#[derive(Clone, Debug, PartialEq)]
pub enum Segment {
    /// Holds the current lift (at zero lift: the base dwell; at the top: the plateau).
    Dwell {
        /// Duration, degrees.
        duration_deg: f64,
    },
    /// The same as [`Segment::Dwell`]; the name spec users write for a dwell at the top.
    Plateau {
        /// Duration, degrees.
        duration_deg: f64,
    },
    /// A rise from the current lift to `to_mm` (default: the curve's maximum lift).
    Rise {
        /// The motion law.
        law: Law,
        /// Duration, degrees.
        duration_deg: f64,
        /// Lift at the end of the rise, mm; `None` for the curve's maximum lift.
        to_mm: Option<f64>,
    },
    /// A fall from the current lift to `to_mm` (default: 0).
    Fall {
        /// The motion law.
        law: Law,
        /// Duration, degrees.
        duration_deg: f64,
        /// Lift at the end of the fall, mm; `None` for zero lift.
        to_mm: Option<f64>,
    },
}

impl Segment {
    /// The segment's duration, degrees.
    pub fn duration_deg(&self) -> f64 {
        match *self {
            Segment::Dwell { duration_deg }
            | Segment::Plateau { duration_deg }
            | Segment::Rise { duration_deg, .. }
            | Segment::Fall { duration_deg, .. } => duration_deg,
        }
    }

    /// The segment's motion law (`None` for a dwell or plateau).
    pub fn law(&self) -> Option<Law> {
        match self {
            Segment::Rise { law, .. } | Segment::Fall { law, .. } => Some(law.clone()),
            Segment::Dwell { .. } | Segment::Plateau { .. } => None,
        }
    }

    /// The word for the segment in messages: `dwell`, `plateau`, `rise` or `fall`.
    fn word(&self) -> &'static str {
        match self {
            Segment::Dwell { .. } => "dwell",
            Segment::Plateau { .. } => "plateau",
            Segment::Rise { .. } => "rise",
            Segment::Fall { .. } => "fall",
        }
    }
}

/// What a [`Piece`] of a lift curve does.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PieceKind {
    /// Lift increases.
    Rise,
    /// Lift decreases.
    Fall,
    /// Lift is constant (a base dwell or a plateau).
    Dwell,
}

/// A stretch of a lift curve: `[start_rad, end_rad)` of the disk angle, lift from `from_mm` to
/// `to_mm` (equal for a dwell).
#[derive(Clone, Debug, PartialEq)]
pub struct Piece {
    /// Rise, fall or dwell.
    pub kind: PieceKind,
    /// Start angle, rad, in `[0, 2π)`.
    pub start_rad: f64,
    /// End angle, rad, in `(0, 2π]`; greater than `start_rad`.
    pub end_rad: f64,
    /// Lift at the start, mm.
    pub from_mm: f64,
    /// Lift at the end, mm.
    pub to_mm: f64,
    /// The motion law of a rise or fall of a segment curve (`None` for dwells and tables).
    pub law: Option<Law>,
}

impl Piece {
    /// The piece's duration, rad.
    pub fn duration_rad(&self) -> f64 {
        self.end_rad - self.start_rad
    }
}

/// The two representations of a lift curve.
#[derive(Clone, Debug)]
enum Repr {
    Segments {
        segments: Vec<Segment>,
        /// One piece per segment, tiling `[0, 2π]` exactly.
        pieces: Vec<Piece>,
        max_lift: f64,
    },
    Table {
        spline: CubicSpline,
        /// The table's knots, rad (without the closing knot).
        knots: Vec<f64>,
        /// The table's lifts, mm.
        lifts: Vec<f64>,
        min_lift: f64,
        max_lift: f64,
        acc: (f64, f64),
    },
}

/// An input lift curve over one revolution of a disk, periodic in 2π.
#[derive(Clone, Debug)]
pub struct LiftCurve {
    name: String,
    repr: Repr,
}

/// An [`SynthesisError::InputCurve`].
fn err(curve: &str, segment: Option<usize>, reason: String) -> SynthesisError {
    SynthesisError::InputCurve {
        curve: curve.to_string(),
        segment,
        reason,
    }
}

/// A number for a message: at most 9 decimals, trailing zeros dropped.
fn num(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    let s = format!("{x:.9}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

impl LiftCurve {
    /// A lift curve from segments laid end to end from θ = 0 at lift 0.
    ///
    /// `curve` names the curve in errors (`cam`, `eccentric`). `max_lift_mm` is the curve's
    /// maximum lift (H1 or H2): the default target of a rise, and some segment must reach it.
    /// A curve may hold several events (e.g. a main event and a lower second event).
    ///
    /// The durations must add up to 360° within 1e-9°; the pieces are scaled by `360°/sum` so
    /// that they tile the revolution exactly.
    ///
    /// # Errors
    ///
    /// [`SynthesisError::InputCurve`] naming the 0-based segment where one is at fault: a
    /// non-positive or non-finite duration, a rise that does not rise or goes above the maximum
    /// lift, a fall that does not fall or goes below zero, a last segment that does not close the
    /// curve at lift 0; with no segment: no segments, a non-positive maximum lift, durations not
    /// adding up to 360°, the maximum lift never reached.
    pub fn from_segments(
        curve: &str,
        max_lift_mm: f64,
        segments: &[Segment],
    ) -> Result<LiftCurve, SynthesisError> {
        if !(max_lift_mm.is_finite() && max_lift_mm > 0.0) {
            return Err(err(
                curve,
                None,
                format!(
                    "the maximum lift must be positive and finite, not {} mm",
                    num(max_lift_mm)
                ),
            ));
        }
        if segments.is_empty() {
            return Err(err(curve, None, "the curve has no segments".to_string()));
        }
        // Levels and durations, segment by segment.
        let mut level = 0.0f64;
        let mut reached = 0.0f64;
        let mut levels = Vec::with_capacity(segments.len());
        let mut sum = 0.0f64;
        for (i, seg) in segments.iter().enumerate() {
            let d = seg.duration_deg();
            if !(d.is_finite() && d > 0.0) {
                return Err(err(
                    curve,
                    Some(i),
                    format!(
                        "the {} duration must be positive and finite, not {}°",
                        seg.word(),
                        num(d)
                    ),
                ));
            }
            sum += d;
            let to = match *seg {
                Segment::Dwell { .. } | Segment::Plateau { .. } => level,
                Segment::Rise { to_mm, .. } => {
                    let to = to_mm.unwrap_or(max_lift_mm);
                    if !to.is_finite() {
                        return Err(err(curve, Some(i), format!("rise to {} mm", num(to))));
                    }
                    if to <= level {
                        return Err(err(
                            curve,
                            Some(i),
                            format!(
                                "rise to {} mm from {} mm is not a rise",
                                num(to),
                                num(level)
                            ),
                        ));
                    }
                    if to > max_lift_mm {
                        return Err(err(
                            curve,
                            Some(i),
                            format!(
                                "rise to {} mm goes above the curve's maximum lift {} mm",
                                num(to),
                                num(max_lift_mm)
                            ),
                        ));
                    }
                    to
                }
                Segment::Fall { to_mm, .. } => {
                    let to = to_mm.unwrap_or(0.0);
                    if !to.is_finite() {
                        return Err(err(curve, Some(i), format!("fall to {} mm", num(to))));
                    }
                    if to >= level {
                        return Err(err(
                            curve,
                            Some(i),
                            format!(
                                "fall to {} mm from {} mm is not a fall",
                                num(to),
                                num(level)
                            ),
                        ));
                    }
                    if to < 0.0 {
                        return Err(err(
                            curve,
                            Some(i),
                            format!("fall to {} mm goes below zero lift", num(to)),
                        ));
                    }
                    to
                }
            };
            levels.push((level, to));
            reached = reached.max(to);
            level = to;
        }
        if (sum - 360.0).abs() > DURATION_SUM_TOL_DEG {
            return Err(err(
                curve,
                None,
                format!("durations add up to {}°, not 360°", num(sum)),
            ));
        }
        if level != 0.0 {
            let last = segments.len() - 1;
            return Err(err(
                curve,
                Some(last),
                format!(
                    "the curve ends at {} mm after 360°; it must close at 0 mm (end with a fall to 0)",
                    num(level)
                ),
            ));
        }
        if reached < max_lift_mm {
            return Err(err(
                curve,
                None,
                format!(
                    "no segment reaches the maximum lift {} mm (the highest lift is {} mm)",
                    num(max_lift_mm),
                    num(reached)
                ),
            ));
        }
        // Pieces tiling [0, 2π] exactly.
        let mut pieces = Vec::with_capacity(segments.len());
        let mut cum = 0.0f64;
        let n = segments.len();
        for (i, (seg, &(from, to))) in segments.iter().zip(&levels).enumerate() {
            let start = TAU * cum / sum;
            cum += seg.duration_deg();
            let end = if i + 1 == n { TAU } else { TAU * cum / sum };
            let kind = match seg {
                Segment::Dwell { .. } | Segment::Plateau { .. } => PieceKind::Dwell,
                Segment::Rise { .. } => PieceKind::Rise,
                Segment::Fall { .. } => PieceKind::Fall,
            };
            pieces.push(Piece {
                kind,
                start_rad: start,
                end_rad: end,
                from_mm: from,
                to_mm: to,
                law: seg.law(),
            });
        }
        Ok(LiftCurve {
            name: curve.to_string(),
            repr: Repr::Segments {
                segments: segments.to_vec(),
                pieces,
                max_lift: max_lift_mm,
            },
        })
    }

    /// A lift curve as the periodic C2 cubic spline through a table of points.
    ///
    /// `angles_deg` strictly increasing within `[0°, 360°)`, `lifts_mm` non-negative, at least 8
    /// points, some lift positive. Between the points the spline may undershoot below zero next
    /// to sharp corners of the data; [`LiftCurve::min_lift`] reports it.
    ///
    /// # Errors
    ///
    /// [`SynthesisError::InputCurve`] with no segment (the reason names the 0-based point):
    /// lengths differ, fewer than 8 points, non-finite values, angles outside `[0, 360)` or not
    /// strictly increasing, a negative lift, no positive lift.
    pub fn from_table(
        curve: &str,
        angles_deg: &[f64],
        lifts_mm: &[f64],
    ) -> Result<LiftCurve, SynthesisError> {
        if angles_deg.len() != lifts_mm.len() {
            return Err(err(
                curve,
                None,
                format!(
                    "the table has {} angles but {} lifts",
                    angles_deg.len(),
                    lifts_mm.len()
                ),
            ));
        }
        if angles_deg.len() < MIN_TABLE_POINTS {
            return Err(err(
                curve,
                None,
                format!(
                    "the table has {} points; at least {MIN_TABLE_POINTS} are needed",
                    angles_deg.len()
                ),
            ));
        }
        for (i, (&a, &h)) in angles_deg.iter().zip(lifts_mm).enumerate() {
            if !(a.is_finite() && (0.0..360.0).contains(&a)) {
                return Err(err(
                    curve,
                    None,
                    format!("point {i}: angle {}° is not within [0°, 360°)", num(a)),
                ));
            }
            if i > 0 && a <= angles_deg[i - 1] {
                return Err(err(
                    curve,
                    None,
                    format!(
                        "point {i}: angle {}° does not follow {}° (angles must increase strictly)",
                        num(a),
                        num(angles_deg[i - 1])
                    ),
                ));
            }
            if !(h.is_finite() && h >= 0.0) {
                return Err(err(
                    curve,
                    None,
                    format!(
                        "point {i} (angle {}°): lift {} mm is not a finite non-negative lift",
                        num(a),
                        num(h)
                    ),
                ));
            }
        }
        if !lifts_mm.iter().any(|&h| h > 0.0) {
            return Err(err(curve, None, "the table never lifts".to_string()));
        }
        let knots: Vec<f64> = angles_deg.iter().map(|a| a.to_radians()).collect();
        let spline = CubicSpline::new(&knots, lifts_mm, Ends::Periodic(TAU)).map_err(|e| {
            err(
                curve,
                None,
                format!("the table cannot be interpolated: {e}"),
            )
        })?;
        let (min_lift, max_lift, acc) = spline_extremes(&spline);
        Ok(LiftCurve {
            name: curve.to_string(),
            repr: Repr::Table {
                spline,
                knots,
                lifts: lifts_mm.to_vec(),
                min_lift,
                max_lift,
                acc,
            },
        })
    }

    /// The curve's name as given (`cam`, `eccentric`).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Lift and its first three derivatives at the disk angle `theta_rad` (any real; periodic in
    /// 2π): mm, mm/rad, mm/rad², mm/rad³.
    ///
    /// For segments exact from the law: `h = h₀ + Δ s(u)`, `h′ = Δ s′/β`, `h″ = Δ s″/β²`,
    /// `h‴ = Δ s‴/β³` with `u = (θ − θ₀)/β`. At a joint the piece starting there is evaluated
    /// (so one-sided values of the later piece).
    pub fn eval(&self, theta_rad: f64) -> Jet {
        match &self.repr {
            Repr::Segments { pieces, .. } => {
                let mut t = theta_rad.rem_euclid(TAU);
                if t >= TAU {
                    t = 0.0;
                }
                let i = pieces
                    .partition_point(|p| p.start_rad <= t)
                    .saturating_sub(1);
                let Some(p) = pieces.get(i) else {
                    return Jet::new(f64::NAN, f64::NAN, f64::NAN, f64::NAN);
                };
                match &p.law {
                    None => Jet::new(p.from_mm, 0.0, 0.0, 0.0),
                    Some(law) => {
                        let beta = p.duration_rad();
                        let dh = p.to_mm - p.from_mm;
                        let j = law.eval((t - p.start_rad) / beta);
                        Jet::new(
                            p.from_mm + dh * j.v,
                            dh * j.d1 / beta,
                            dh * j.d2 / (beta * beta),
                            dh * j.d3 / (beta * beta * beta),
                        )
                    }
                }
            }
            Repr::Table { spline, .. } => spline.jet(theta_rad),
        }
    }

    /// The maximum lift, mm: for segments the given maximum (which some segment reaches); for a
    /// table the exact maximum of the spline.
    pub fn max_lift(&self) -> f64 {
        match &self.repr {
            Repr::Segments { max_lift, .. } => *max_lift,
            Repr::Table { max_lift, .. } => *max_lift,
        }
    }

    /// The minimum lift, mm: 0 for segments; for a table the exact minimum of the spline (may be
    /// slightly negative where the spline undershoots).
    pub fn min_lift(&self) -> f64 {
        match &self.repr {
            Repr::Segments { .. } => 0.0,
            Repr::Table { min_lift, .. } => *min_lift,
        }
    }

    /// The segments the curve was built from (`None` for a table).
    pub fn segments(&self) -> Option<&[Segment]> {
        match &self.repr {
            Repr::Segments { segments, .. } => Some(segments),
            Repr::Table { .. } => None,
        }
    }

    /// The table points `(angles in rad, lifts in mm)` the curve was built from (`None` for
    /// segments).
    pub fn table(&self) -> Option<(&[f64], &[f64])> {
        match &self.repr {
            Repr::Segments { .. } => None,
            Repr::Table { knots, lifts, .. } => Some((knots, lifts)),
        }
    }

    /// The curve's pieces in order, tiling `[0, 2π]`.
    ///
    /// For segments: one piece per segment (index for index; a plateau is a
    /// [`PieceKind::Dwell`]). For a table: maximal runs of table intervals whose end lifts
    /// increase, decrease or are equal (within 1e-9 mm), split at 0; `from_mm` and `to_mm` are
    /// the spline's values at the piece ends. The spline between equal points may ripple
    /// slightly, so a table's "dwell" is only as flat as its data.
    pub fn pieces(&self) -> Vec<Piece> {
        match &self.repr {
            Repr::Segments { pieces, .. } => pieces.clone(),
            Repr::Table {
                spline,
                knots,
                lifts,
                ..
            } => table_pieces(spline, knots, lifts),
        }
    }

    /// The dwell pieces at the top (the plateaus), in order: for segments those at the maximum
    /// lift; for a table those at the largest table lift (within 1e-9 mm; the spline itself may
    /// overshoot it slightly next to the plateau).
    pub fn plateaus(&self) -> Vec<Piece> {
        let top = match &self.repr {
            Repr::Segments { max_lift, .. } => *max_lift,
            Repr::Table { lifts, .. } => lifts.iter().fold(0.0f64, |m, &h| m.max(h)),
        };
        let tol = 1e-9 * top.max(1.0);
        self.pieces()
            .into_iter()
            .filter(|p| {
                p.kind == PieceKind::Dwell
                    && (p.from_mm - top).abs() <= tol
                    && (p.to_mm - top).abs() <= tol
            })
            .collect()
    }

    /// The extreme accelerations `(min, max)`, mm/rad².
    ///
    /// For segments exact from the laws' coefficients: each rise or fall of step `Δ` over `β`
    /// rad contributes `Δ·Ca/β²` with both signs of `Ca` (0 is always attained). For a table the
    /// exact extremes of the spline's piecewise linear second derivative.
    pub fn acceleration_extremes(&self) -> (f64, f64) {
        match &self.repr {
            Repr::Segments { pieces, .. } => {
                let (mut lo, mut hi) = (0.0f64, 0.0f64);
                for p in pieces {
                    if let Some(law) = &p.law {
                        let c = law.coefficients();
                        let beta = p.duration_rad();
                        let dh = p.to_mm - p.from_mm;
                        let (a, b) = (dh * c.ca_max / (beta * beta), dh * c.ca_min / (beta * beta));
                        lo = lo.min(a.min(b));
                        hi = hi.max(a.max(b));
                    }
                }
                (lo, hi)
            }
            Repr::Table { acc, .. } => *acc,
        }
    }
}

/// Exact extremes of a periodic cubic spline over one period: (min value, max value, (min
/// second derivative, max second derivative)).
///
/// Each piece is a cubic; it is reconstructed from the jet at its midpoint (robust against
/// the piece lookup at the knots), its value extremes are at the ends or at the real roots of
/// its derivative inside, its second derivative is linear.
fn spline_extremes(spline: &CubicSpline) -> (f64, f64, (f64, f64)) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut alo, mut ahi) = (f64::INFINITY, f64::NEG_INFINITY);
    for w in spline.knots().windows(2) {
        let half = 0.5 * (w[1] - w[0]);
        let j = spline.jet(w[0] + half);
        let f = |t: f64| j.v + t * (j.d1 + t * (0.5 * j.d2 + t * j.d3 / 6.0));
        let mut cand = vec![-half, half];
        // f′(t) = d1 + d2 t + d3/2 t².
        let (qa, qb, qc) = (0.5 * j.d3, j.d2, j.d1);
        if qa.abs() > 1e-300 {
            let disc = qb * qb - 4.0 * qa * qc;
            if disc >= 0.0 {
                let sq = disc.sqrt();
                // Numerically stable roots.
                let q = -0.5 * (qb + qb.signum() * sq);
                if q != 0.0 {
                    cand.push(q / qa);
                    cand.push(qc / q);
                } else {
                    cand.push(0.0);
                }
            }
        } else if qb.abs() > 1e-300 {
            cand.push(-qc / qb);
        }
        for t in cand {
            if (-half..=half).contains(&t) {
                let v = f(t);
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        for t in [-half, half] {
            let a = j.d2 + j.d3 * t;
            alo = alo.min(a);
            ahi = ahi.max(a);
        }
    }
    (lo, hi, (alo, ahi))
}

/// The pieces of a table curve (see [`LiftCurve::pieces`]).
fn table_pieces(spline: &CubicSpline, knots: &[f64], lifts: &[f64]) -> Vec<Piece> {
    let n = knots.len();
    let top = lifts.iter().fold(0.0f64, |m, &h| m.max(h));
    let tol = 1e-9 * top.max(1.0);
    let class = |a: f64, b: f64| {
        if (b - a).abs() <= tol {
            PieceKind::Dwell
        } else if b > a {
            PieceKind::Rise
        } else {
            PieceKind::Fall
        }
    };
    // Intervals in [0, 2π]: the wrap interval (last knot → first knot + 2π) is split at 0.
    let wrap = class(lifts[n - 1], lifts[0]);
    let mut spans: Vec<(PieceKind, f64, f64)> = Vec::with_capacity(n + 1);
    if knots[0] > 0.0 {
        spans.push((wrap, 0.0, knots[0]));
    }
    for i in 0..n - 1 {
        spans.push((class(lifts[i], lifts[i + 1]), knots[i], knots[i + 1]));
    }
    spans.push((wrap, knots[n - 1], TAU));
    let mut pieces: Vec<Piece> = Vec::new();
    for (kind, a, b) in spans {
        match pieces.last_mut() {
            Some(p) if p.kind == kind => p.end_rad = b,
            _ => pieces.push(Piece {
                kind,
                start_rad: a,
                end_rad: b,
                from_mm: 0.0,
                to_mm: 0.0,
                law: None,
            }),
        }
    }
    for p in &mut pieces {
        p.from_mm = spline.value(p.start_rad);
        p.to_mm = spline.value(p.end_rad);
    }
    pieces
}

#[cfg(test)]
mod tests {
    use super::*;

    const H: f64 = 9.0;

    /// Rise 120°, plateau 40°, fall 120°, base dwell 80°.
    fn plateau_curve(rise: &Law, fall: &Law) -> LiftCurve {
        LiftCurve::from_segments(
            "cam",
            H,
            &[
                Segment::Rise {
                    law: rise.clone(),
                    duration_deg: 120.0,
                    to_mm: None,
                },
                Segment::Plateau { duration_deg: 40.0 },
                Segment::Fall {
                    law: fall.clone(),
                    duration_deg: 120.0,
                    to_mm: None,
                },
                Segment::Dwell { duration_deg: 80.0 },
            ],
        )
        .expect("valid curve")
    }

    fn input_error(r: Result<LiftCurve, SynthesisError>) -> (String, Option<usize>, String) {
        match r {
            Err(SynthesisError::InputCurve {
                curve,
                segment,
                reason,
            }) => (curve, segment, reason),
            other => panic!("expected an input-curve error, got {other:?}"),
        }
    }

    #[test]
    fn segments_evaluate_to_the_scaled_law() {
        for law in Law::ALL {
            let c = plateau_curve(&law, &law);
            let beta = 120f64.to_radians();
            for k in 0..1000 {
                let t = k as f64 / 1000.0 * TAU;
                let deg = t.to_degrees();
                // (start of the flank, lift at its start, lift step), or a dwell's lift.
                let flank = if deg < 120.0 {
                    Ok((0.0, 0.0, H))
                } else if deg < 160.0 {
                    Err(H)
                } else if deg < 280.0 {
                    Ok((160f64.to_radians(), H, -H))
                } else {
                    Err(0.0)
                };
                let want = match flank {
                    Ok((t0, h0, dh)) => {
                        let s = law.eval((t - t0) / beta);
                        Jet::new(
                            h0 + dh * s.v,
                            dh * s.d1 / beta,
                            dh * s.d2 / beta.powi(2),
                            dh * s.d3 / beta.powi(3),
                        )
                    }
                    Err(h) => Jet::new(h, 0.0, 0.0, 0.0),
                };
                let got = c.eval(t);
                assert!((got.v - want.v).abs() < 1e-12, "{law} at {deg}°");
                assert!((got.d1 - want.d1).abs() < 1e-11, "{law} at {deg}°");
                assert!((got.d2 - want.d2).abs() < 1e-10, "{law} at {deg}°");
                assert!((got.d3 - want.d3).abs() < 1e-9, "{law} at {deg}°");
                // Periodic.
                for m in [-2.0, 1.0, 3.0] {
                    let p = c.eval(t + m * TAU);
                    assert!((p.v - got.v).abs() < 1e-9 && (p.d1 - got.d1).abs() < 1e-8);
                }
            }
            assert_eq!((c.min_lift(), c.max_lift()), (0.0, H));
            assert_eq!(c.eval(0.0).v, 0.0);
            assert!((c.eval(TAU - 1e-15).v).abs() < 1e-12);
        }
    }

    #[test]
    fn joints_are_c1_and_c2_where_the_law_allows() {
        for law in Law::ALL {
            let c = plateau_curve(&law, &law);
            for p in c.pieces() {
                let x = p.start_rad;
                let (l, r) = (c.eval(x - 1e-11), c.eval(x + 1e-11));
                assert!((l.v - r.v).abs() < 1e-9, "{law}: lift at {x}");
                assert!((l.d1 - r.d1).abs() < 1e-8, "{law}: velocity at {x}");
                if law.zero_end_acceleration() {
                    assert!((l.d2 - r.d2).abs() < 1e-7, "{law}: acceleration at {x}");
                } else {
                    assert!((l.d2 - r.d2).abs() > 1.0, "{law}: harmonic jumps");
                }
            }
        }
    }

    #[test]
    fn acceleration_extremes_are_v_ca_over_beta_squared() {
        for law in Law::ALL {
            let c = plateau_curve(&law, &law);
            let beta = 120f64.to_radians();
            let ca = law.coefficients().ca_max;
            let (lo, hi) = c.acceleration_extremes();
            let want = H * ca / (beta * beta);
            assert!(
                (hi - want).abs() < 1e-9 && (lo + want).abs() < 1e-9,
                "{law}"
            );
            // A dense scan of the evaluated curve stays within them and comes close.
            let (mut slo, mut shi) = (0.0f64, 0.0f64);
            for k in 0..200_000 {
                let a = c.eval(k as f64 / 200_000.0 * TAU).d2;
                slo = slo.min(a);
                shi = shi.max(a);
            }
            assert!(shi <= hi + 1e-9 && slo >= lo - 1e-9, "{law}");
            assert!(shi >= hi - 1e-3 && slo <= lo + 1e-3, "{law}");
        }
        // Unequal flanks: the short one sets the extremes.
        let c = LiftCurve::from_segments(
            "eccentric",
            6.0,
            &[
                Segment::Rise {
                    law: Law::Cycloidal,
                    duration_deg: 60.0,
                    to_mm: None,
                },
                Segment::Plateau {
                    duration_deg: 150.0,
                },
                Segment::Fall {
                    law: Law::Poly345,
                    duration_deg: 100.0,
                    to_mm: None,
                },
                Segment::Dwell { duration_deg: 50.0 },
            ],
        )
        .expect("valid");
        let b = 60f64.to_radians();
        let (lo, hi) = c.acceleration_extremes();
        assert!((hi - 6.0 * 2.0 * std::f64::consts::PI / (b * b)).abs() < 1e-9);
        assert!((lo + 6.0 * 2.0 * std::f64::consts::PI / (b * b)).abs() < 1e-9);
    }

    #[test]
    fn an_acceleration_law_flank_is_exact_and_joins_c3() {
        use crate::accel::{AccelerationLaw, EndJerk};
        let a = AccelerationLaw::uniform(
            &[2.0, 3.0, 2.0, -1.0, -1.0, -1.0, -1.0, -0.5],
            EndJerk::Zero,
        )
        .expect("valid shape");
        let rise = Law::acceleration(a);
        let fall = rise.reversed();
        let c = plateau_curve(&rise, &fall);
        let beta = 120f64.to_radians();
        // The rise is the law scaled; the fall its mirror image.
        for k in 0..=400 {
            let u = k as f64 / 400.0;
            let s = rise.eval(u);
            let g = c.eval(u * beta);
            assert!(
                (g.v - H * s.v).abs() < 1e-12 && (g.d2 - H * s.d2 / (beta * beta)).abs() < 1e-9
            );
            let m = c.eval(160f64.to_radians() + (1.0 - u) * beta);
            assert!((m.v - H * s.v).abs() < 1e-11, "mirror at {u}");
            assert!(
                (m.d2 - H * s.d2 / (beta * beta)).abs() < 1e-9,
                "mirror at {u}"
            );
        }
        // Lift, velocity, acceleration and jerk continuous at every joint.
        for p in c.pieces() {
            let x = p.start_rad;
            let (l, r) = (c.eval(x - 1e-11), c.eval(x + 1e-11));
            assert!((l.v - r.v).abs() < 1e-9 && (l.d1 - r.d1).abs() < 1e-8);
            assert!(
                (l.d2 - r.d2).abs() < 1e-7 && (l.d3 - r.d3).abs() < 1e-6,
                "at {x}"
            );
        }
        let (lo, hi) = c.acceleration_extremes();
        let k = rise.coefficients();
        assert!((hi - H * k.ca_max / (beta * beta)).abs() < 1e-12);
        assert!((lo - H * k.ca_min / (beta * beta)).abs() < 1e-12);
        assert!(hi > 1.5 * lo.abs(), "asymmetric: {hi} vs {lo}");
        assert_eq!(
            c.pieces()[0].law.as_ref().map(|l| l.name()),
            Some("acceleration")
        );
    }

    #[test]
    fn a_second_event_curve_and_its_pieces() {
        let segs = [
            Segment::Rise {
                law: Law::Poly4567,
                duration_deg: 100.0,
                to_mm: None,
            },
            Segment::Fall {
                law: Law::Poly4567,
                duration_deg: 100.0,
                to_mm: None,
            },
            Segment::Dwell { duration_deg: 30.0 },
            Segment::Rise {
                law: Law::ModifiedSine,
                duration_deg: 50.0,
                to_mm: Some(2.5),
            },
            Segment::Dwell { duration_deg: 10.0 },
            Segment::Fall {
                law: Law::ModifiedSine,
                duration_deg: 50.0,
                to_mm: Some(0.0),
            },
            Segment::Dwell { duration_deg: 20.0 },
        ];
        let c = LiftCurve::from_segments("cam", 10.0, &segs).expect("valid");
        assert_eq!(c.segments(), Some(&segs[..]));
        assert!(c.table().is_none());
        let p = c.pieces();
        assert_eq!(p.len(), 7);
        assert_eq!(p[0].start_rad, 0.0);
        assert_eq!(p[6].end_rad, TAU);
        for w in p.windows(2) {
            assert_eq!(w[0].end_rad, w[1].start_rad);
            assert_eq!(w[0].to_mm, w[1].from_mm);
        }
        assert_eq!(
            (p[3].kind, p[3].from_mm, p[3].to_mm, p[3].law.clone()),
            (PieceKind::Rise, 0.0, 2.5, Some(Law::ModifiedSine))
        );
        assert!((p[3].start_rad - 230f64.to_radians()).abs() < 1e-15);
        assert!((c.eval(p[4].start_rad + 0.01).v - 2.5).abs() < 1e-15);
        assert!((c.eval(100f64.to_radians()).v - 10.0).abs() < 1e-12);
        assert!(c.plateaus().is_empty());
        let q = plateau_curve(&Law::Cycloidal, &Law::Cycloidal).plateaus();
        assert_eq!(q.len(), 1);
        assert!((q[0].start_rad - 120f64.to_radians()).abs() < 1e-15);
        assert!((q[0].end_rad - 160f64.to_radians()).abs() < 1e-15);
    }

    #[test]
    fn the_table_reproduces_a_sampled_segment_curve_within_the_spline_bound() {
        // 4-5-6-7 flanks: the curve is C3 with |h⁗| ≤ V·840/β⁴ (s⁗ peaks at 840 at the ends),
        // so the periodic cubic spline on uniform knots of spacing h is within
        // 5/384·h⁴·max|h⁗| (Hall's bound).
        let c = plateau_curve(&Law::Poly4567, &Law::Poly4567);
        let beta = 120f64.to_radians();
        let h4max = H * 840.0 / beta.powi(4);
        for step_deg in [0.5, 2.0, 10.0] {
            let n = (360.0 / step_deg) as usize;
            let angles: Vec<f64> = (0..n).map(|i| i as f64 * step_deg).collect();
            let lifts: Vec<f64> = angles.iter().map(|a| c.eval(a.to_radians()).v).collect();
            let t = LiftCurve::from_table("cam", &angles, &lifts).expect("valid table");
            let h: f64 = step_deg.to_radians();
            let bound = 5.0 / 384.0 * h.powi(4) * h4max;
            let mut worst = 0.0f64;
            for k in 0..36_000 {
                let th = k as f64 / 36_000.0 * TAU;
                worst = worst.max((t.eval(th).v - c.eval(th).v).abs());
            }
            assert!(
                worst <= bound + 1e-13,
                "step {step_deg}°: {worst:e} > {bound:e}"
            );
            // Extremes and pieces: close to the segment curve's.
            assert!((t.max_lift() - H).abs() <= bound + 1e-13);
            assert!(t.min_lift() <= 1e-13 && t.min_lift() >= -bound - 1e-13);
            let (lo, hi) = t.acceleration_extremes();
            let (elo, ehi) = c.acceleration_extremes();
            if step_deg <= 2.0 {
                assert!((lo - elo).abs() < 0.02 * ehi && (hi - ehi).abs() < 0.02 * ehi);
                let plat = t.plateaus();
                assert_eq!(plat.len(), 1, "step {step_deg}");
                assert!((plat[0].start_rad - 120f64.to_radians()).abs() < 1e-12);
                assert!((plat[0].end_rad - 160f64.to_radians()).abs() < 1e-12);
            }
            let kinds: Vec<PieceKind> = t.pieces().iter().map(|p| p.kind).collect();
            assert_eq!(
                kinds,
                [
                    PieceKind::Rise,
                    PieceKind::Dwell,
                    PieceKind::Fall,
                    PieceKind::Dwell
                ]
            );
            // The table's acceleration extremes are those of its own second derivative.
            let (mut slo, mut shi) = (f64::MAX, f64::MIN);
            for k in 0..100_000 {
                let a = t.eval(k as f64 / 100_000.0 * TAU).d2;
                slo = slo.min(a);
                shi = shi.max(a);
            }
            assert!(shi <= hi + 1e-9 && slo >= lo - 1e-9);
            assert!(shi >= hi - 1e-3 * hi.abs() && slo <= lo + 1e-3 * lo.abs());
        }
    }

    #[test]
    fn table_extremes_are_exact_and_pieces_wrap_at_zero() {
        // A bump not starting at 0, so the wrap interval is split at 0.
        let angles: Vec<f64> = (0..24).map(|i| 5.0 + 15.0 * i as f64).collect();
        let lifts: Vec<f64> = angles
            .iter()
            .map(|a: &f64| {
                let x = (a - 185.0) / 60.0;
                if x.abs() < 1.0 {
                    4.0 * (1.0 - x * x).powi(3)
                } else {
                    0.0
                }
            })
            .collect();
        let t = LiftCurve::from_table("eccentric", &angles, &lifts).expect("valid");
        let (mut lo, mut hi) = (f64::MAX, f64::MIN);
        for k in 0..720_000 {
            let v = t.eval(k as f64 / 720_000.0 * TAU).v;
            lo = lo.min(v);
            hi = hi.max(v);
        }
        assert!(t.max_lift() >= hi && t.max_lift() - hi < 1e-8);
        assert!(t.min_lift() <= lo && lo - t.min_lift() < 1e-8);
        let p = t.pieces();
        assert_eq!(p[0].start_rad, 0.0);
        assert_eq!(p.last().map(|q| q.end_rad), Some(TAU));
        assert_eq!(p[0].kind, PieceKind::Dwell);
        assert_eq!(p.last().map(|q| q.kind), Some(PieceKind::Dwell));
        for w in p.windows(2) {
            assert_eq!(w[0].end_rad, w[1].start_rad);
            assert_ne!(w[0].kind, w[1].kind);
        }
        assert!(t.segments().is_none());
        assert_eq!(t.table().map(|(a, _)| a.len()), Some(24));
    }

    fn rise(d: f64, to: Option<f64>) -> Segment {
        Segment::Rise {
            law: Law::Cycloidal,
            duration_deg: d,
            to_mm: to,
        }
    }

    fn fall(d: f64, to: Option<f64>) -> Segment {
        Segment::Fall {
            law: Law::Poly345,
            duration_deg: d,
            to_mm: to,
        }
    }

    #[test]
    fn segment_errors_name_the_segment_and_the_reason() {
        let dwell = |d: f64| Segment::Dwell { duration_deg: d };
        let cases: Vec<(Vec<Segment>, Option<usize>, &str)> = vec![
            (
                vec![
                    rise(100.0, None),
                    dwell(50.0),
                    fall(100.0, None),
                    dwell(100.0),
                ],
                None,
                "durations add up to 350°, not 360°",
            ),
            (
                vec![
                    rise(100.0, None),
                    rise(60.0, None),
                    fall(100.0, None),
                    dwell(100.0),
                ],
                Some(1),
                "rise to 9 mm from 9 mm is not a rise",
            ),
            (
                vec![
                    rise(100.0, Some(9.5)),
                    dwell(60.0),
                    fall(100.0, None),
                    dwell(100.0),
                ],
                Some(0),
                "above the curve's maximum lift 9 mm",
            ),
            (
                vec![
                    rise(100.0, None),
                    dwell(-60.0),
                    fall(220.0, None),
                    dwell(100.0),
                ],
                Some(1),
                "duration must be positive",
            ),
            (
                vec![
                    rise(100.0, None),
                    dwell(0.0),
                    fall(160.0, None),
                    dwell(100.0),
                ],
                Some(1),
                "duration must be positive",
            ),
            (
                vec![
                    rise(100.0, None),
                    dwell(f64::NAN),
                    fall(160.0, None),
                    dwell(100.0),
                ],
                Some(1),
                "duration must be positive",
            ),
            (
                vec![rise(100.0, None), fall(100.0, Some(3.0)), dwell(160.0)],
                Some(2),
                "ends at 3 mm",
            ),
            (
                vec![
                    rise(100.0, None),
                    fall(100.0, None),
                    fall(60.0, None),
                    dwell(100.0),
                ],
                Some(2),
                "fall to 0 mm from 0 mm is not a fall",
            ),
            (
                vec![rise(100.0, None), fall(100.0, Some(-1.0)), dwell(160.0)],
                Some(1),
                "below zero lift",
            ),
            (
                vec![rise(100.0, None), fall(100.0, Some(12.0)), dwell(160.0)],
                Some(1),
                "fall to 12 mm from 9 mm is not a fall",
            ),
            (
                vec![dwell(100.0), fall(100.0, None), dwell(160.0)],
                Some(1),
                "fall to 0 mm from 0 mm is not a fall",
            ),
            (
                vec![rise(100.0, Some(5.0)), fall(100.0, None), dwell(160.0)],
                None,
                "no segment reaches the maximum lift 9 mm (the highest lift is 5 mm)",
            ),
            (vec![], None, "no segments"),
        ];
        for (segs, seg, text) in cases {
            let (curve, segment, reason) =
                input_error(LiftCurve::from_segments("eccentric", H, &segs));
            assert_eq!(curve, "eccentric");
            assert_eq!(segment, seg, "{reason}");
            assert!(reason.contains(text), "{reason:?} lacks {text:?}");
        }
        let (_, segment, reason) = input_error(LiftCurve::from_segments(
            "cam",
            0.0,
            &[rise(180.0, None), fall(180.0, None)],
        ));
        assert_eq!(segment, None);
        assert!(reason.contains("maximum lift must be positive"), "{reason}");
        // Within 1e-9° is accepted, beyond is not.
        let ok = [
            rise(120.0, None),
            fall(120.0 + 5e-10, None),
            Segment::Dwell {
                duration_deg: 120.0,
            },
        ];
        assert!(LiftCurve::from_segments("cam", H, &ok).is_ok());
        let bad = [
            rise(120.0, None),
            fall(120.0 + 5e-9, None),
            Segment::Dwell {
                duration_deg: 120.0,
            },
        ];
        assert_eq!(
            input_error(LiftCurve::from_segments("cam", H, &bad)).1,
            None
        );
        // The message reads as the spec user expects.
        let e = LiftCurve::from_segments("cam", H, &[rise(100.0, None), rise(260.0, None)])
            .expect_err("not a rise");
        assert_eq!(
            e.to_string(),
            "cam lift curve, segment 2: rise to 9 mm from 9 mm is not a rise"
        );
    }

    #[test]
    fn table_errors_name_the_point() {
        let a: Vec<f64> = (0..12).map(|i| 30.0 * i as f64).collect();
        let h: Vec<f64> = (0..12).map(|i| if i == 6 { 5.0 } else { 0.0 }).collect();
        assert!(LiftCurve::from_table("cam", &a, &h).is_ok());
        let mut a_dup = a.clone();
        a_dup[4] = a_dup[3];
        let mut a_out = a.clone();
        a_out[11] = 360.0;
        let mut a_neg = a.clone();
        a_neg[0] = -1.0;
        let mut h_neg = h.clone();
        h_neg[2] = -0.1;
        let mut h_nan = h.clone();
        h_nan[3] = f64::NAN;
        let cases: Vec<(Vec<f64>, Vec<f64>, &str)> = vec![
            (a[..7].to_vec(), h[..7].to_vec(), "at least 8"),
            (a.clone(), h[..11].to_vec(), "12 angles but 11 lifts"),
            (a_dup, h.clone(), "point 4"),
            (a_out, h.clone(), "point 11: angle 360°"),
            (a_neg, h.clone(), "point 0"),
            (a.clone(), h_neg, "point 2 (angle 60°): lift -0.1 mm"),
            (a.clone(), h_nan, "point 3"),
            (a.clone(), vec![0.0; 12], "never lifts"),
        ];
        for (angles, lifts, text) in cases {
            let (curve, segment, reason) =
                input_error(LiftCurve::from_table("eccentric", &angles, &lifts));
            assert_eq!((curve.as_str(), segment), ("eccentric", None));
            assert!(reason.contains(text), "{reason:?} lacks {text:?}");
        }
    }
}
