//! The working curve's transfer law `v = V_max · T(h1 / H1)` (docs/conventions.md: Synthesis).
//!
//! `u = h1/H1` is the normalised cam lift along the synthesis motion (eccentric at maximum) and
//! also the lift-area parameter of the working curve; `T(u)` the normalised valve lift there.
//! Every law has `T(0) = 0`, `T(1) = 1` and is strictly increasing on `(0, 1]`, so the cam
//! synthesis can invert it (`h1 = H1 · T⁻¹(v/V_max)`) and the valve lift along the synthesis
//! motion is the input curve whatever the law.
//!
//! # Which law, and why
//!
//! Where the eccentric *cuts* an event (the second event of docs/conventions.md: Strategies) the rocker roller
//! crosses back onto the zero-lift arc while the cam is not at full lift; the contact parameter
//! then reaches 0 at a finite rate `u̇ = du/dθ`, and near seating the valve lift is
//! `v ≈ V_max · T(u(θ))`. So the valve's acceleration at seating is `V_max · T″(0) · u̇²` and
//! its jerk `V_max · (T‴(0) u̇³ + 3 T″(0) u̇ ü)`:
//!
//! - [`Transfer::SeatingRamp`] (spec `transfer = "seating-ramp"`) has `T′(0) = T″(0) = 0`: the valve seats with zero
//!   acceleration and a finite jerk `V_max · T‴(0) · u̇³`, the largest jerk of the law.
//! - [`Transfer::Ramp`] (the ramp before issue 17) has `T″(0) = 2m/u_r ≠ 0`: the valve
//!   seats with an acceleration step `V_max · T″(0) · u̇²`, a jerk spike at any step size.
//!
//! The price of `T″(0) = 0`: along the synthesis motion `h1 = H1·T⁻¹(v/V_max)`, and an input law
//! that leaves zero lift as `v ∝ θ^p` gives a cam lift `h1 ∝ θ^(p/k)` for `T ∝ u^k`. The laws of
//! docs/conventions.md: Motion laws start with `p = 3` (cycloidal, 3-4-5, modified sine and trapezoid) or `p = 4`
//! (4-5-6-7, acceleration laws with zero end jerk), so with [`Transfer::SeatingRamp`] (`k = 3`) the
//! cam lift starts as `θ^(4/3)`: tangent-continuous, but the pitch curve's curvature is
//! unbounded at the flank start (the disk's spline smooths it over one synthesis step). The
//! `p = 6` law [`crate::law::Law::Poly67891011`] starts it as `θ²`, a regular disk. That is
//! why `T‴(0) ≠ 0` here: `T‴(0) = 0` (`k = 4`) would start the cam lift linearly, a corner and
//! a step in the lever's velocity. A design that never cuts at partial cam lift (opening
//! duration, lift reduction) seats with the cam at full lift, where the law does not matter,
//! and can keep [`Transfer::Ramp`], which keeps `h1 ∝ θ²` for `p = 4` laws.

use crate::SynthesisError;
use std::sync::Arc;

/// The transfer law from normalised cam lift `u = h1/H1` to normalised valve lift.
#[derive(Clone, Debug, PartialEq)]
pub enum Transfer {
    /// `T(u) = u`: the cam's lift reaches the valve scaled and undistorted ("pure
    /// multiplication"). Leaves a corner between zero-lift arc and lift area.
    Linear,
    /// The acceleration-continuous ramp (spec `transfer = "seating-ramp"`): on `[0, u_r]` the slope
    /// rises as `T′(u) = m · q(u/u_r)` with `q(x) = 6x² − 8x³ + 3x⁴` (`q(0) = q′(0) = 0`,
    /// `q(1) = 1`, `q′(1) = q″(1) = 0`, `q > 0` on `(0, 1]`), so
    /// `T(u) = m·u_r·(2x³ − 2x⁴ + 0.6x⁵)`, `x = u/u_r`; above `u_r` the line
    /// `T(u) = m·(u − 0.4·u_r)`, `m = 1/(1 − 0.4·u_r)` so that `T(1) = 1`.
    ///
    /// At 0: `T = T′ = T″ = 0`, `T‴(0) = 12m/u_r²` (the largest `|T‴|` of the law). At the
    /// joint `u_r`: value and first three derivatives continuous (C3; `T⁗` steps from
    /// `24m/u_r³` to 0). `T″ = m·12x(1 − x)²/u_r ≥ 0` peaks at `x = 1/3` with `16m/(9u_r)`.
    ///
    /// Not the default: the cam synthesis inverts the law, so a flank leaving zero lift as θ⁴
    /// (4-5-6-7, the acceleration laws) starts the disk lift as θ^(4/3), with unbounded pitch
    /// curvature at every flank end (on the reference: a 3.15 mm convex cam pitch radius, an
    /// undercut). It needs flanks that leave zero lift as θ⁶ or flatter:
    /// [`crate::law::Law::Poly67891011`] (derivation in [`crate::law`]).
    SeatingRamp {
        /// The ramp's share of the cam lift, in (0, 1).
        u_r: f64,
    },
    /// The cubic ramp, the default ramp (spec `transfer = "ramp"`): a cubic on `[0, u_r]` joined
    /// C2 to a line, `T′(0) = 0`,
    /// `T″(0) = 2m/u_r` (an acceleration step wherever the eccentric seats the valve at
    /// partial cam lift), `T″(u_r) = 0`. With `m = 1/(1 − u_r/3)`:
    /// `T(u) = m (u²/u_r − u³/(3 u_r²))` below `u_r`, `m (u − u_r/3)` above.
    Ramp {
        /// The ramp's share of the cam lift, in (0, 1).
        u_r: f64,
    },
    /// A user-given `T(u)` through points, interpolated by a monotone piecewise cubic Hermite
    /// (PCHIP, Fritsch–Carlson): C1, monotone between the points, exact at them.
    Table(Arc<TransferTable>),
}

/// A tabulated transfer law: strictly increasing points `(u_i, T_i)` from `(0, 0)` to `(1, 1)`
/// with PCHIP slopes.
#[derive(Clone, Debug, PartialEq)]
pub struct TransferTable {
    u: Vec<f64>,
    t: Vec<f64>,
    /// Hermite slopes dT/du at the points.
    d: Vec<f64>,
}

/// Fewest points a transfer table may have.
const MIN_TABLE_POINTS: usize = 3;

impl TransferTable {
    /// The table through `points` `(u, T(u))`.
    ///
    /// The slopes are Fritsch–Carlson's: the harmonic mean of the neighbouring secant slopes
    /// weighted by the interval lengths at interior points (0 where the data turns, which a
    /// strictly increasing table never does), the one-sided three-point formula limited to
    /// three times the secant at the ends. The interpolant is C1 and strictly increasing.
    ///
    /// # Errors
    ///
    /// [`SynthesisError::Layout`] on `working_curve.table`: fewer than 3 points, a value that is
    /// not finite, `u` or `T` not strictly increasing, a first point other than `(0, 0)` or a
    /// last point other than `(1, 1)`.
    pub fn new(points: &[(f64, f64)]) -> Result<TransferTable, SynthesisError> {
        let bad = |reason: String| SynthesisError::layout("working_curve.table", reason);
        if points.len() < MIN_TABLE_POINTS {
            return Err(bad(format!(
                "needs at least {MIN_TABLE_POINTS} points [u, T], got {}",
                points.len()
            )));
        }
        for (i, &(u, t)) in points.iter().enumerate() {
            if !(u.is_finite() && t.is_finite()) {
                return Err(bad(format!("point {i} is not finite")));
            }
        }
        let (first, last) = (points[0], points[points.len() - 1]);
        if first != (0.0, 0.0) {
            return Err(bad(format!(
                "must start at [0, 0] (T(0) = 0: zero lift at the transition), starts at [{}, {}]",
                first.0, first.1
            )));
        }
        if last != (1.0, 1.0) {
            return Err(bad(format!(
                "must end at [1, 1] (T(1) = 1: full cam lift gives the valve's maximum lift), ends at [{}, {}]",
                last.0, last.1
            )));
        }
        for (i, w) in points.windows(2).enumerate() {
            if !(w[1].0 > w[0].0 && w[1].1 > w[0].1) {
                return Err(bad(format!(
                    "points {i} and {} are not strictly increasing in both u and T (the law must be invertible)",
                    i + 1
                )));
            }
        }
        let u: Vec<f64> = points.iter().map(|p| p.0).collect();
        let t: Vec<f64> = points.iter().map(|p| p.1).collect();
        let n = u.len();
        let h: Vec<f64> = (0..n - 1).map(|i| u[i + 1] - u[i]).collect();
        let s: Vec<f64> = (0..n - 1).map(|i| (t[i + 1] - t[i]) / h[i]).collect();
        let mut d = vec![0.0; n];
        for i in 1..n - 1 {
            let (w1, w2) = (2.0 * h[i] + h[i - 1], h[i] + 2.0 * h[i - 1]);
            d[i] = (w1 + w2) / (w1 / s[i - 1] + w2 / s[i]);
        }
        let end = |h0: f64, h1: f64, s0: f64, s1: f64| {
            let e = ((2.0 * h0 + h1) * s0 - h0 * s1) / (h0 + h1);
            if e <= 0.0 {
                0.0
            } else {
                e.min(3.0 * s0)
            }
        };
        d[0] = end(h[0], h[1], s[0], s[1]);
        d[n - 1] = end(h[n - 2], h[n - 3], s[n - 2], s[n - 3]);
        Ok(TransferTable { u, t, d })
    }

    /// The points `(u, T)`.
    pub fn points(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.u.iter().copied().zip(self.t.iter().copied())
    }

    /// Piece `i` containing `u` (clamped to the first and last piece).
    fn piece(&self, u: f64) -> usize {
        let n = self.u.len();
        match self.u.binary_search_by(|x| x.total_cmp(&u)) {
            Ok(i) => i.min(n - 2),
            Err(i) => i.saturating_sub(1).min(n - 2),
        }
    }

    /// `(T, T′)` at `u`; beyond `[0, 1]` the end tangent lines.
    fn eval(&self, u: f64) -> (f64, f64) {
        let n = self.u.len();
        if u < 0.0 {
            return (self.d[0] * u, self.d[0]);
        }
        if u > 1.0 {
            return (1.0 + self.d[n - 1] * (u - 1.0), self.d[n - 1]);
        }
        let i = self.piece(u);
        let h = self.u[i + 1] - self.u[i];
        let x = (u - self.u[i]) / h;
        let (t0, t1, d0, d1) = (self.t[i], self.t[i + 1], self.d[i] * h, self.d[i + 1] * h);
        let (x2, x3) = (x * x, x * x * x);
        let v = (2.0 * x3 - 3.0 * x2 + 1.0) * t0
            + (x3 - 2.0 * x2 + x) * d0
            + (-2.0 * x3 + 3.0 * x2) * t1
            + (x3 - x2) * d1;
        let dv = (6.0 * x2 - 6.0 * x) * t0
            + (3.0 * x2 - 4.0 * x + 1.0) * d0
            + (-6.0 * x2 + 6.0 * x) * t1
            + (3.0 * x2 - 2.0 * x) * d1;
        (v, dv / h)
    }
}

/// Share of the line's offset in the acceleration-continuous ramp: `∫₀¹ q = 0.6`, so the line
/// is `m (u − (1 − 0.6) u_r)`.
const RAMP_OFFSET: f64 = 0.4;

impl Transfer {
    /// The ramp's `m` (the line's slope) for [`Transfer::SeatingRamp`].
    fn ramp_m(u_r: f64) -> f64 {
        1.0 / (1.0 - RAMP_OFFSET * u_r)
    }

    /// `(T, T′, T″, T‴)` at `u`, extended beyond `[0, 1]` by continuing the end pieces (for the
    /// ramps, the polynomial below 0: the synthesis pads the working curve there, and a smooth
    /// continuation keeps the working-curve spline exact at the transition; for a table, its
    /// end tangent lines). A table reports `T″` and `T‴` as NaN: its interpolant is only C1.
    pub fn derivatives(&self, u: f64) -> [f64; 4] {
        match self {
            Transfer::Linear => [u, 1.0, 0.0, 0.0],
            Transfer::SeatingRamp { u_r } => {
                let (u_r, m) = (*u_r, Transfer::ramp_m(*u_r));
                if u < u_r {
                    let x = u / u_r;
                    let (x2, x3) = (x * x, x * x * x);
                    [
                        m * u_r * x3 * (2.0 - 2.0 * x + 0.6 * x2),
                        m * x2 * (6.0 - 8.0 * x + 3.0 * x2),
                        m * 12.0 * x * (1.0 - x) * (1.0 - x) / u_r,
                        m * 12.0 * (1.0 - x) * (1.0 - 3.0 * x) / (u_r * u_r),
                    ]
                } else {
                    [m * (u - RAMP_OFFSET * u_r), m, 0.0, 0.0]
                }
            }
            Transfer::Ramp { u_r } => {
                let u_r = *u_r;
                let m = 1.0 / (1.0 - u_r / 3.0);
                if u < u_r {
                    [
                        m * (u * u / u_r - u * u * u / (3.0 * u_r * u_r)),
                        m * u * (2.0 * u_r - u) / (u_r * u_r),
                        m * 2.0 * (u_r - u) / (u_r * u_r),
                        -m * 2.0 / (u_r * u_r),
                    ]
                } else {
                    [m * (u - u_r / 3.0), m, 0.0, 0.0]
                }
            }
            Transfer::Table(tab) => {
                let (v, d) = tab.eval(u);
                [v, d, f64::NAN, f64::NAN]
            }
        }
    }

    /// `T(u)` (see [`Transfer::derivatives`] for the extension beyond `[0, 1]`).
    #[inline]
    pub fn value(&self, u: f64) -> f64 {
        match self {
            Transfer::Linear => u,
            Transfer::Table(tab) => tab.eval(u).0,
            _ => self.derivatives(u)[0],
        }
    }

    /// `T′(u)`.
    #[inline]
    pub fn slope(&self, u: f64) -> f64 {
        match self {
            Transfer::Linear => 1.0,
            Transfer::Table(tab) => tab.eval(u).1,
            _ => self.derivatives(u)[1],
        }
    }

    /// The largest `|T‴|` over `[0, 1]` (per u³), the bound of the valve's jerk at seating
    /// through `V_max · |T‴| · |u̇|³` where `T′ = T″ = 0`; `None` for a table (its cubic pieces
    /// have a piecewise-constant `T‴` the law does not bound).
    pub fn max_third_derivative(&self) -> Option<f64> {
        match self {
            Transfer::Linear => Some(0.0),
            Transfer::SeatingRamp { u_r } => Some(12.0 * Transfer::ramp_m(*u_r) / (u_r * u_r)),
            Transfer::Ramp { u_r } => Some(2.0 / ((1.0 - u_r / 3.0) * u_r * u_r)),
            Transfer::Table(_) => None,
        }
    }

    /// The ramp share `u_r` of a ramp law.
    pub fn ramp_share(&self) -> Option<f64> {
        match self {
            Transfer::SeatingRamp { u_r } | Transfer::Ramp { u_r } => Some(*u_r),
            _ => None,
        }
    }

    /// The spec name of the law.
    pub fn name(&self) -> &'static str {
        match self {
            Transfer::Linear => "linear",
            Transfer::SeatingRamp { .. } => "seating-ramp",
            Transfer::Ramp { .. } => "ramp",
            Transfer::Table(_) => "table",
        }
    }

    /// `T⁻¹(t)` for `t ≥ 0` (negative `t` maps to 0 for the ramps and the table, linearly for
    /// the line); above 1 the line (or the table's end tangent) continues.
    ///
    /// # Tolerance
    ///
    /// Exact on the lines; on the ramps and the table's pieces, bracketed Newton–bisection to
    /// 1e-15 in u (the round trip `T⁻¹(T(u))` holds to 1e-12 and better, tested).
    pub fn inverse(&self, t: f64) -> f64 {
        let ramp = |u_r: f64, t_r: f64, m: f64, offset: f64| {
            if t <= 0.0 {
                0.0
            } else if t >= t_r {
                t / m + offset
            } else {
                self.solve(t, 0.0, u_r)
            }
        };
        match self {
            Transfer::Linear => t,
            Transfer::SeatingRamp { u_r } => {
                let m = Transfer::ramp_m(*u_r);
                ramp(*u_r, m * (1.0 - RAMP_OFFSET) * u_r, m, RAMP_OFFSET * u_r)
            }
            Transfer::Ramp { u_r } => {
                let m = 1.0 / (1.0 - u_r / 3.0);
                ramp(*u_r, m * 2.0 * u_r / 3.0, m, u_r / 3.0)
            }
            Transfer::Table(tab) => {
                let n = tab.t.len();
                if t <= 0.0 {
                    0.0
                } else if t >= 1.0 {
                    1.0 + (t - 1.0) / tab.d[n - 1]
                } else {
                    let i = match tab.t.binary_search_by(|x| x.total_cmp(&t)) {
                        Ok(i) => return tab.u[i],
                        Err(i) => i - 1,
                    };
                    self.solve(t, tab.u[i], tab.u[i + 1])
                }
            }
        }
    }

    /// The root of `T(u) = t` in `[a, b]`, where `T` is strictly increasing.
    fn solve(&self, t: f64, a: f64, b: f64) -> f64 {
        // T is strictly increasing on (a, b) and T(a) ≤ t ≤ T(b): the bracket always holds.
        hvvt_geometry::roots::bracketed(
            |u| (self.value(u) - t, self.slope(u)),
            a,
            b,
            1e-15,
            0.0,
            200,
        )
        .map(|r| r.x)
        .unwrap_or(f64::NAN)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Central difference of `f` at `u` with step `e`.
    fn diff(f: impl Fn(f64) -> f64, u: f64, e: f64) -> f64 {
        (f(u + e) - f(u - e)) / (2.0 * e)
    }

    #[test]
    fn ramp_derivatives_are_the_closed_form_ones() {
        for u_r in [0.1, 0.3, 0.7] {
            let t = Transfer::SeatingRamp { u_r };
            let m = 1.0 / (1.0 - 0.4 * u_r);
            // At 0: T = T′ = T″ = 0 exactly, T‴ = 12 m / u_r².
            assert_eq!(&t.derivatives(0.0)[..3], &[0.0, 0.0, 0.0]);
            assert!((t.derivatives(0.0)[3] - 12.0 * m / (u_r * u_r)).abs() < 1e-12);
            assert_eq!(t.max_third_derivative(), Some(12.0 * m / (u_r * u_r)));
            // The ends of the law.
            assert!((t.value(1.0) - 1.0).abs() < 1e-15);
            // Each derivative is the difference quotient of the one before (inside the ramp and
            // on the line), to the truncation error of the quotient.
            for &u in &[0.013 * u_r, 0.3 * u_r, 0.77 * u_r, 1.2 * u_r + 0.01] {
                for k in 0..3 {
                    let q = diff(|x| t.derivatives(x)[k], u, 1e-6 * u_r);
                    let exact = t.derivatives(u)[k + 1];
                    assert!(
                        (q - exact).abs() < 1e-6 * (1.0 + exact.abs()),
                        "u_r {u_r} u {u} derivative {}: {q} against {exact}",
                        k + 1
                    );
                }
            }
            // At the joint: T, T′, T″, T‴ continuous (C3). The one-sided limits from the ramp's
            // polynomial at x = 1 are m·u_r·0.6, m, 0, 0, the line's m·0.6·u_r, m, 0, 0.
            let below = t.derivatives(u_r * (1.0 - 1e-15));
            let above = t.derivatives(u_r);
            for k in 0..4 {
                let scale = [1.0, 1.0, 1.0 / u_r, 1.0 / (u_r * u_r)][k];
                assert!(
                    (below[k] - above[k]).abs() < 1e-12 * scale.max(1.0),
                    "u_r {u_r} derivative {k}: {} | {}",
                    below[k],
                    above[k]
                );
            }
            // T‴ just above 0 is the law's largest |T‴|.
            let j_max = (0..=10_000)
                .map(|i| t.derivatives(i as f64 / 10_000.0)[3].abs())
                .fold(0.0, f64::max);
            assert!((j_max - 12.0 * m / (u_r * u_r)).abs() < 1e-9 * j_max);
        }
    }

    #[test]
    fn cubic_ramp_keeps_its_closed_form() {
        let t = Transfer::Ramp { u_r: 0.2 };
        let m = 1.0 / (1.0 - 0.2 / 3.0);
        assert_eq!(&t.derivatives(0.0)[..2], &[0.0, 0.0]);
        // The acceleration step the new ramp removes: T″(0) = 2m/u_r.
        assert!((t.derivatives(0.0)[2] - 2.0 * m / 0.2).abs() < 1e-12);
        assert!((t.value(1.0) - 1.0).abs() < 1e-15);
        let b = t.derivatives(0.2 * (1.0 - 1e-15));
        let a = t.derivatives(0.2);
        for k in 0..3 {
            assert!((b[k] - a[k]).abs() < 1e-12, "derivative {k}");
        }
    }

    fn laws() -> Vec<Transfer> {
        vec![
            Transfer::Linear,
            Transfer::SeatingRamp { u_r: 0.1 },
            Transfer::SeatingRamp { u_r: 0.5 },
            Transfer::SeatingRamp { u_r: 0.95 },
            Transfer::Ramp { u_r: 0.2 },
            Transfer::Table(Arc::new(
                TransferTable::new(&[
                    (0.0, 0.0),
                    (0.1, 0.01),
                    (0.25, 0.08),
                    (0.5, 0.4),
                    (1.0, 1.0),
                ])
                .unwrap(),
            )),
        ]
    }

    #[test]
    fn every_law_inverts_to_1e_12_and_is_monotone() {
        for t in laws() {
            let mut last = -1.0;
            for k in 0..=20_000 {
                let u = k as f64 / 20_000.0;
                let v = t.value(u);
                assert!(
                    (t.inverse(v) - u).abs() < 1e-12,
                    "{} u = {u}: {}",
                    t.name(),
                    t.inverse(v)
                );
                // Strictly increasing on (0, 1]; T′ ≥ 0.
                assert!(v > last || k == 0, "{} not increasing at u = {u}", t.name());
                assert!(t.slope(u) >= 0.0, "{} slope at u = {u}", t.name());
                last = v;
            }
            assert_eq!(t.value(0.0), 0.0, "{}", t.name());
            assert!((t.value(1.0) - 1.0).abs() < 1e-15, "{}", t.name());
        }
    }

    #[test]
    fn table_is_c1_exact_at_its_points_and_validated() {
        let pts = [
            (0.0, 0.0),
            (0.1, 0.01),
            (0.25, 0.08),
            (0.5, 0.4),
            (1.0, 1.0),
        ];
        let t = Transfer::Table(Arc::new(TransferTable::new(&pts).unwrap()));
        for &(u, v) in &pts {
            assert!((t.value(u) - v).abs() < 1e-15);
        }
        // C1 at the interior points: the slope from both sides agrees, and the value's
        // difference quotient is the slope.
        for &(u, _) in &pts[1..4] {
            let (l, r) = (t.slope(u - 1e-13), t.slope(u + 1e-13));
            assert!((l - r).abs() < 1e-9, "u {u}: {l} | {r}");
            assert!((diff(|x| t.value(x), u, 1e-7) - t.slope(u)).abs() < 1e-6);
        }
        for bad in [
            vec![(0.0, 0.0), (1.0, 1.0)],
            vec![(0.0, 0.1), (0.5, 0.5), (1.0, 1.0)],
            vec![(0.0, 0.0), (0.5, 0.5), (1.0, 0.9)],
            vec![(0.0, 0.0), (0.5, 0.6), (0.4, 0.7), (1.0, 1.0)],
            vec![(0.0, 0.0), (0.5, 0.5), (0.7, 0.5), (1.0, 1.0)],
            vec![(0.0, 0.0), (0.5, f64::NAN), (1.0, 1.0)],
        ] {
            let e = TransferTable::new(&bad).unwrap_err();
            assert!(
                matches!(e, SynthesisError::Layout { ref field, .. } if field == "working_curve.table"),
                "{e:?}"
            );
        }
    }
}
