//! The acceleration-based motion law: the normalised acceleration `s″(u)` is a cubic spline
//! through control values, integrated twice in closed form, scaled so that the rise closes.
//!
//! # Definition
//!
//! Knots `0 = u₀ < u₁ < … < u_N = 1`; the user gives shape values `c₁ … c_{N−1}` at the interior
//! knots, and `s″(0) = s″(1) = 0` (so the law joins a dwell with continuous acceleration). The
//! acceleration is the C2 cubic spline through `(u_k, a_k)` with one of two end conditions
//! ([`EndJerk`]):
//!
//! - [`EndJerk::Zero`] (the default): `s‴(0) = s‴(1) = 0`, a clamped spline. The lift joins a
//!   dwell with continuous jerk too (C3, like 4-5-6-7).
//! - [`EndJerk::Free`]: not-a-knot ends; the spline reproduces any cubic exactly (so the shape
//!   of the 3-4-5 law gives the 3-4-5 law), the jerk steps at the ends (finite).
//!
//! Inside the law `s″` is C2, so the jerk `s‴` is continuous (C1) everywhere.
//!
//! # Closure ("areas balanced so the lift closes")
//!
//! Integrating from rest, `s′(1) = ∫₀¹ s″ du` and `s(1) = ∫₀¹ (1 − u) s″(u) du`. A rise needs
//! `s′(1) = 0` and `s(1) = 1`: two linear conditions. They are met by scaling the positive and
//! the negative control values separately, `a_k = p·c_k` where `c_k > 0` and `a_k = q·c_k` where
//! `c_k < 0`. The spline is linear in its data, so with `S⁺`, `S⁻` the splines through the
//! positive and negative parts of `c` (`A±` = their areas, `M±` = their first moments
//! `∫(1−u)S±`):
//!
//! ```text
//! p·A⁺ + q·A⁻ = 0,   p·M⁺ + q·M⁻ = 1   ⇒   p = −A⁻/D,  q = A⁺/D,  D = A⁺M⁻ − A⁻M⁺.
//! ```
//!
//! `p, q > 0` (the shape is kept) exactly when the positive area's centroid lies before the
//! negative area's, which is what a rise looks like. Only the ratios within each sign group
//! matter: the user draws the shape, the law fixes the two levels. The result `s = p·s⁺ + q·s⁻`
//! is evaluated exactly (piecewise quintic), so the closure holds to rounding (about 1e-16).
//!
//! A rise whose velocity would turn negative somewhere (the lift would reverse, e.g. from two
//! positive lobes) is refused.
//!
//! # Coefficients
//!
//! `cv`, `ca_max`, `ca_min`, `cj_max` are exact per spline piece: the acceleration's extremes at
//! the piece ends or the real roots of the (quadratic) jerk, the jerk's at the ends or its
//! vertex, the velocity's at the ends or the roots of the (cubic) acceleration.
//!
//! # Tolerance
//!
//! The roots of a piece's cubic acceleration (for `cv` and the monotonicity check) are found by
//! bisection on monotone sub-intervals down to adjacent floating-point numbers; everything else
//! is closed form. The spline's linear system is solved by Gaussian elimination with partial
//! pivoting (dense; a law has tens of knots, not thousands).

use crate::law::LawCoefficients;
use crate::SynthesisError;
use hvvt_geometry::Jet;
use std::hash::{Hash, Hasher};

/// Fewest interior control values.
const MIN_CONTROLS: usize = 2;

/// Smallest allowed distance between neighbouring knots (in units of the normalised duration).
const MIN_KNOT_GAP: f64 = 1e-6;

/// Tolerance of the monotonicity check: the normalised velocity may dip to −this (rounding).
const MONOTONE_TOL: f64 = 1e-12;

/// The end condition of the acceleration spline (besides `s″ = 0` at both ends).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum EndJerk {
    /// Zero jerk at both ends (clamped spline): the lift joins a dwell C3.
    #[default]
    Zero,
    /// Not-a-knot ends: reproduces cubic accelerations exactly; the jerk steps at the ends.
    Free,
}

/// One spline piece on `[u0, u0 + h]`: `s″(u0 + t) = a0 + a1 t + a2 t² + a3 t³`, with lift `x`
/// and velocity `v` at `u0`.
#[derive(Clone, Copy, Debug, Default)]
struct Piece {
    u0: f64,
    h: f64,
    x: f64,
    v: f64,
    a: [f64; 4],
}

impl Piece {
    fn jet(&self, t: f64) -> Jet {
        let [a0, a1, a2, a3] = self.a;
        let acc = a0 + t * (a1 + t * (a2 + t * a3));
        let jerk = a1 + t * (2.0 * a2 + t * 3.0 * a3);
        let vel = self.v + t * (a0 + t * (a1 / 2.0 + t * (a2 / 3.0 + t * a3 / 4.0)));
        let lift = self.x
            + t * (self.v + t * (a0 / 2.0 + t * (a1 / 6.0 + t * (a2 / 12.0 + t * a3 / 20.0))));
        Jet::new(lift, vel, acc, jerk)
    }

    fn acc(&self, t: f64) -> f64 {
        let [a0, a1, a2, a3] = self.a;
        a0 + t * (a1 + t * (a2 + t * a3))
    }

    /// `self · p + other · q`, piece for piece (same knots).
    fn combine(&self, p: f64, other: &Piece, q: f64) -> Piece {
        let mut a = [0.0; 4];
        for (k, ak) in a.iter_mut().enumerate() {
            *ak = p * self.a[k] + q * other.a[k];
        }
        Piece {
            u0: self.u0,
            h: self.h,
            x: p * self.x + q * other.x,
            v: p * self.v + q * other.v,
            a,
        }
    }

    /// The real roots of the jerk (a quadratic) strictly inside `(0, h)`, sorted.
    fn jerk_roots(&self) -> Vec<f64> {
        let [_, a1, a2, a3] = self.a;
        quadratic_roots(3.0 * a3, 2.0 * a2, a1)
            .into_iter()
            .filter(|&t| t > 0.0 && t < self.h)
            .collect()
    }

    /// The roots of the acceleration (a cubic) inside `(0, h)`: bisection on each monotone
    /// sub-interval whose ends differ in sign.
    fn acc_roots(&self) -> Vec<f64> {
        let mut cuts = vec![0.0];
        cuts.extend(self.jerk_roots());
        cuts.push(self.h);
        let mut roots = Vec::new();
        for w in cuts.windows(2) {
            let (mut lo, mut hi) = (w[0], w[1]);
            let (flo, fhi) = (self.acc(lo), self.acc(hi));
            if flo == 0.0 || fhi == 0.0 || flo.signum() == fhi.signum() {
                continue;
            }
            loop {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if self.acc(mid).signum() == flo.signum() {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            roots.push(0.5 * (lo + hi));
        }
        roots
    }
}

/// Real roots of `a t² + b t + c` (numerically stable; a linear or constant equation when
/// `a = 0`).
fn quadratic_roots(a: f64, b: f64, c: f64) -> Vec<f64> {
    if a == 0.0 {
        return if b == 0.0 { vec![] } else { vec![-c / b] };
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return vec![];
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    if q == 0.0 {
        return vec![0.0];
    }
    let mut r = vec![q / a, c / q];
    r.sort_by(f64::total_cmp);
    r
}

/// An acceleration-based rise: `s″` a cubic spline through control values, closed exactly.
/// See the module docs.
#[derive(Clone, Debug)]
pub struct AccelerationLaw {
    /// All knots, `0` and `1` included.
    knots: Vec<f64>,
    /// The interior shape values as given.
    controls: Vec<f64>,
    ends: EndJerk,
    /// Scale of the positive and of the negative control values.
    scale: (f64, f64),
    pieces: Vec<Piece>,
    coefficients: LawCoefficients,
    min_velocity: f64,
}

/// An [`SynthesisError::InputCurve`] of the curve `input` (callers relocate it with
/// [`SynthesisError::located`]).
pub(crate) fn err(reason: String) -> SynthesisError {
    SynthesisError::InputCurve {
        curve: "input".to_string(),
        segment: None,
        reason,
    }
}

impl AccelerationLaw {
    /// A law from shape values at uniformly spaced interior knots `k/(n+1)`, `k = 1 … n`.
    ///
    /// # Errors
    ///
    /// As [`AccelerationLaw::new`].
    pub fn uniform(controls: &[f64], ends: EndJerk) -> Result<AccelerationLaw, SynthesisError> {
        let n = controls.len();
        let knots: Vec<f64> = (1..=n).map(|k| k as f64 / (n + 1) as f64).collect();
        AccelerationLaw::new(&knots, controls, ends)
    }

    /// A law from the valve's acceleration shape in time order, as a spec writes it: a rise
    /// positive then negative, a fall negative (at the top) then positive. A fall evaluates
    /// `h = h₀ + Δ s(u)` with `Δ < 0`, so its law's `s″` is the negated shape; `fall` says which.
    /// `knots` `None` means uniform ones.
    ///
    /// # Errors
    ///
    /// As [`AccelerationLaw::new`].
    pub fn from_valve_shape(
        knots: Option<&[f64]>,
        shape: &[f64],
        ends: EndJerk,
        fall: bool,
    ) -> Result<AccelerationLaw, SynthesisError> {
        let controls: Vec<f64> = if fall {
            shape.iter().map(|c| -c).collect()
        } else {
            shape.to_vec()
        };
        match knots {
            Some(k) => AccelerationLaw::new(k, &controls, ends),
            None => AccelerationLaw::uniform(&controls, ends),
        }
    }

    /// A law from shape values `controls` at the interior knots `knots` (strictly increasing
    /// within `(0, 1)`, at least 1e-6 apart); `s″(0) = s″(1) = 0` are implied.
    ///
    /// # Errors
    ///
    /// [`SynthesisError::InputCurve`] (curve `input`, no segment; see
    /// [`SynthesisError::located`]) when: fewer than 2 controls; lengths differ; a value is not
    /// finite; knots not strictly increasing inside `(0, 1)`; the controls have no positive or no
    /// negative value; the positive area does not come before the negative one (no positive
    /// scales close the rise); the closed rise would reverse (its velocity turns negative).
    pub fn new(
        knots: &[f64],
        controls: &[f64],
        ends: EndJerk,
    ) -> Result<AccelerationLaw, SynthesisError> {
        if controls.len() < MIN_CONTROLS {
            return Err(err(format!(
                "an acceleration law needs at least {MIN_CONTROLS} control values, not {}",
                controls.len()
            )));
        }
        if knots.len() != controls.len() {
            return Err(err(format!(
                "{} knots for {} acceleration control values",
                knots.len(),
                controls.len()
            )));
        }
        if let Some(i) = controls.iter().position(|c| !c.is_finite()) {
            return Err(err(format!(
                "acceleration control value {i} is {}, not a finite number",
                controls[i]
            )));
        }
        let mut all = Vec::with_capacity(knots.len() + 2);
        all.push(0.0);
        all.extend_from_slice(knots);
        all.push(1.0);
        for (i, w) in all.windows(2).enumerate() {
            if !(w[1] - w[0] >= MIN_KNOT_GAP) {
                return Err(err(format!(
                    "acceleration knots must increase strictly within (0, 1), at least \
                     {MIN_KNOT_GAP} apart: {} then {} (knot {i})",
                    w[0], w[1]
                )));
            }
        }
        if !controls.iter().any(|&c| c > 0.0) || !controls.iter().any(|&c| c < 0.0) {
            return Err(err(
                "acceleration control values need both signs: a positive part that starts the \
                 rise and a negative part that stops it"
                    .to_string(),
            ));
        }
        let mut ypos = vec![0.0; all.len()];
        let mut yneg = vec![0.0; all.len()];
        for (k, &c) in controls.iter().enumerate() {
            if c > 0.0 {
                ypos[k + 1] = c;
            } else {
                yneg[k + 1] = c;
            }
        }
        let slopes = spline_slopes(&all, &[&ypos, &yneg], ends)?;
        let ppos = integrate(&all, &ypos, &slopes[0]);
        let pneg = integrate(&all, &yneg, &slopes[1]);
        let (apos, mpos) = end_state(&ppos);
        let (aneg, mneg) = end_state(&pneg);
        let det = apos * mneg - aneg * mpos;
        let (p, q) = (-aneg / det, apos / det);
        if !(p.is_finite() && q.is_finite() && p > 0.0 && q > 0.0) {
            return Err(err(format!(
                "the acceleration shape cannot close the rise with positive scales (areas \
                 {apos:.6} and {aneg:.6}, moments {mpos:.6} and {mneg:.6}): the positive area \
                 must come before the negative one"
            )));
        }
        let pieces: Vec<Piece> = ppos
            .iter()
            .zip(&pneg)
            .map(|(a, b)| a.combine(p, b, q))
            .collect();
        let (coefficients, min_velocity) = extremes(&pieces);
        if min_velocity < -MONOTONE_TOL {
            return Err(err(format!(
                "the acceleration shape makes the rise reverse: the normalised velocity falls \
                 to {min_velocity:.3e} (it must stay ≥ 0; keep one positive part before one \
                 negative part)"
            )));
        }
        Ok(AccelerationLaw {
            knots: all,
            controls: controls.to_vec(),
            ends,
            scale: (p, q),
            pieces,
            coefficients,
            min_velocity,
        })
    }

    /// The normalised rise and its first three derivatives at `u ∈ [0, 1]` (clamped outside:
    /// `s = 0` below, `1` above, derivatives 0).
    pub fn eval(&self, u: f64) -> Jet {
        if u < 0.0 {
            return Jet::new(0.0, 0.0, 0.0, 0.0);
        }
        if u > 1.0 {
            return Jet::new(1.0, 0.0, 0.0, 0.0);
        }
        if u.is_nan() {
            return Jet::new(f64::NAN, f64::NAN, f64::NAN, f64::NAN);
        }
        let n = self.pieces.len();
        let i = self.knots[1..n].partition_point(|&k| k <= u).min(n - 1);
        let p = &self.pieces[i];
        p.jet(u - p.u0)
    }

    /// The interior knots (as given, or the uniform ones).
    pub fn knots(&self) -> &[f64] {
        &self.knots[1..self.knots.len() - 1]
    }

    /// The shape values as given.
    pub fn controls(&self) -> &[f64] {
        &self.controls
    }

    /// The end condition.
    pub fn ends(&self) -> EndJerk {
        self.ends
    }

    /// The closure scales `(p, q)` of the positive and the negative control values.
    pub fn scales(&self) -> (f64, f64) {
        self.scale
    }

    /// The normalised accelerations `s″` at the interior knots (the scaled control values).
    pub fn accelerations(&self) -> Vec<f64> {
        let (p, q) = self.scale;
        self.controls
            .iter()
            .map(|&c| if c > 0.0 { p * c } else { q * c })
            .collect()
    }

    /// The exact extremes `cv`, `ca_max`, `ca_min`, `cj_max` (see the module docs).
    pub fn coefficients(&self) -> LawCoefficients {
        self.coefficients
    }

    /// The smallest normalised velocity over `[0, 1]` (0 up to rounding: the ends are at rest).
    pub fn min_velocity(&self) -> f64 {
        self.min_velocity
    }

    /// The time-reversed law `1 − s(1 − u)`: its acceleration is `−s″(1 − u)`. A fall that is
    /// the mirror image of a rise uses the rise's law reversed (the valve's acceleration over the
    /// fall is then the rise's, in reverse order).
    pub fn reversed(&self) -> AccelerationLaw {
        let knots: Vec<f64> = self.knots().iter().rev().map(|k| 1.0 - k).collect();
        let controls: Vec<f64> = self.controls.iter().rev().map(|c| -c).collect();
        // The mirrored data of a valid law is valid (the spline problem is mirror symmetric).
        match AccelerationLaw::new(&knots, &controls, self.ends) {
            Ok(l) => l,
            Err(_) => self.mirror_pieces(),
        }
    }

    /// Fallback of [`AccelerationLaw::reversed`] should rounding refuse the mirrored data: the
    /// pieces mirrored directly.
    fn mirror_pieces(&self) -> AccelerationLaw {
        let n = self.pieces.len();
        let mut pieces = Vec::with_capacity(n);
        for k in (0..n).rev() {
            let p = &self.pieces[k];
            let u0 = 1.0 - (p.u0 + p.h);
            // s_r″(u0 + t) = −s″(p.u0 + h − t); expand in t.
            let end = p.jet(p.h);
            let [_, _, a2, a3] = p.a;
            let a = [-end.d2, end.d3, -(a2 + 3.0 * a3 * p.h), a3];
            pieces.push(Piece {
                u0,
                h: p.h,
                x: 1.0 - end.v,
                v: end.d1,
                a,
            });
        }
        let knots: Vec<f64> = self.knots.iter().rev().map(|k| 1.0 - k).collect();
        let (coefficients, min_velocity) = extremes(&pieces);
        AccelerationLaw {
            knots,
            controls: self.controls.iter().rev().map(|c| -c).collect(),
            ends: self.ends,
            scale: (self.scale.1, self.scale.0),
            pieces,
            coefficients,
            min_velocity,
        }
    }
}

impl PartialEq for AccelerationLaw {
    /// Two laws are equal when built from the same knots, controls and end condition (the
    /// rest is derived from those).
    fn eq(&self, other: &AccelerationLaw) -> bool {
        self.knots == other.knots && self.controls == other.controls && self.ends == other.ends
    }
}

/// The knots and controls are finite (checked on construction), so `==` is an equivalence.
impl Eq for AccelerationLaw {}

impl Hash for AccelerationLaw {
    fn hash<H: Hasher>(&self, state: &mut H) {
        // `+ 0.0` turns −0.0 into 0.0, which `==` treats as equal.
        for x in self.knots.iter().chain(&self.controls) {
            (x + 0.0).to_bits().hash(state);
        }
        self.ends.hash(state);
    }
}

/// The knot slopes `m_k = S′(u_k)` of the cubic splines through each data vector `ys` (values
/// at all knots, ends included) with the end condition `ends`.
fn spline_slopes(u: &[f64], ys: &[&[f64]], ends: EndJerk) -> Result<Vec<Vec<f64>>, SynthesisError> {
    let n = u.len() - 1;
    let h: Vec<f64> = u.windows(2).map(|w| w[1] - w[0]).collect();
    let size = n + 1;
    let mut m = vec![vec![0.0; size]; size];
    let mut rhs = vec![vec![0.0; size]; ys.len()];
    // Interior: C2 at knot k.
    for k in 1..n {
        let (hl, hr) = (h[k - 1], h[k]);
        m[k][k - 1] = 1.0 / hl;
        m[k][k] = 2.0 * (1.0 / hl + 1.0 / hr);
        m[k][k + 1] = 1.0 / hr;
        for (r, y) in rhs.iter_mut().zip(ys) {
            r[k] = 3.0 * ((y[k] - y[k - 1]) / (hl * hl) + (y[k + 1] - y[k]) / (hr * hr));
        }
    }
    match ends {
        EndJerk::Zero => {
            m[0][0] = 1.0;
            m[n][n] = 1.0;
        }
        EndJerk::Free => {
            if n < 3 {
                return Err(err(
                    "not-a-knot ends need at least 2 interior knots".to_string()
                ));
            }
            // Third derivative continuous at knot 1 (row 0) and at knot n − 1 (row n).
            for (row, j) in [(0usize, 0usize), (n, n - 2)] {
                let (h0, h1) = (h[j], h[j + 1]);
                let (i0, i1) = (1.0 / (h0 * h0), 1.0 / (h1 * h1));
                m[row][j] = i0;
                m[row][j + 1] = i0 - i1;
                m[row][j + 2] = -i1;
                for (r, y) in rhs.iter_mut().zip(ys) {
                    r[row] = 2.0 * (y[j + 1] - y[j]) / (h0 * h0 * h0)
                        + 2.0 * (y[j + 1] - y[j + 2]) / (h1 * h1 * h1);
                }
            }
        }
    }
    solve_dense(m, rhs).ok_or_else(|| err("the acceleration spline is singular".to_string()))
}

/// Solves `M x = b` for each right-hand side by Gaussian elimination with partial pivoting.
/// `None` when a pivot vanishes.
fn solve_dense(mut m: Vec<Vec<f64>>, mut bs: Vec<Vec<f64>>) -> Option<Vec<Vec<f64>>> {
    let n = m.len();
    for col in 0..n {
        let piv = (col..n).max_by(|&a, &b| m[a][col].abs().total_cmp(&m[b][col].abs()))?;
        if m[piv][col] == 0.0 || !m[piv][col].is_finite() {
            return None;
        }
        m.swap(col, piv);
        for b in bs.iter_mut() {
            b.swap(col, piv);
        }
        for row in col + 1..n {
            let f = m[row][col] / m[col][col];
            if f == 0.0 {
                continue;
            }
            let (top, rest) = m.split_at_mut(row);
            for (a, b) in rest[0][col..].iter_mut().zip(&top[col][col..]) {
                *a -= f * b;
            }
            for b in bs.iter_mut() {
                b[row] -= f * b[col];
            }
        }
    }
    for b in bs.iter_mut() {
        for row in (0..n).rev() {
            let mut s = b[row];
            for k in row + 1..n {
                s -= m[row][k] * b[k];
            }
            b[row] = s / m[row][row];
        }
    }
    Some(bs)
}

/// The spline pieces (Hermite data → monomials in `t`), integrated twice from rest at 0.
fn integrate(u: &[f64], y: &[f64], m: &[f64]) -> Vec<Piece> {
    let mut out = Vec::with_capacity(u.len() - 1);
    let (mut x, mut v) = (0.0, 0.0);
    for k in 0..u.len() - 1 {
        let h = u[k + 1] - u[k];
        let d = (y[k + 1] - y[k]) / h;
        let a = [
            y[k],
            m[k],
            (3.0 * d - 2.0 * m[k] - m[k + 1]) / h,
            (m[k] + m[k + 1] - 2.0 * d) / (h * h),
        ];
        let p = Piece {
            u0: u[k],
            h,
            x,
            v,
            a,
        };
        let e = p.jet(h);
        x = e.v;
        v = e.d1;
        out.push(p);
    }
    out
}

/// Velocity and lift at `u = 1`: the area and first moment `∫(1 − u) s″` of the acceleration.
fn end_state(pieces: &[Piece]) -> (f64, f64) {
    match pieces.last() {
        Some(p) => {
            let e = p.jet(p.h);
            (e.d1, e.v)
        }
        None => (0.0, 0.0),
    }
}

/// Exact extremes of the law and its smallest velocity.
fn extremes(pieces: &[Piece]) -> (LawCoefficients, f64) {
    let (mut cv, mut vmin) = (f64::NEG_INFINITY, f64::INFINITY);
    let (mut amax, mut amin) = (f64::NEG_INFINITY, f64::INFINITY);
    let mut jmax = 0.0f64;
    for p in pieces {
        let mut ts = vec![0.0, p.h];
        ts.extend(p.jerk_roots());
        for &t in &ts {
            let a = p.acc(t);
            amax = amax.max(a);
            amin = amin.min(a);
        }
        let [_, _, a2, a3] = p.a;
        let mut tj = vec![0.0, p.h];
        if a3 != 0.0 {
            let t = -a2 / (3.0 * a3);
            if t > 0.0 && t < p.h {
                tj.push(t);
            }
        }
        for t in tj {
            jmax = jmax.max(p.jet(t).d3.abs());
        }
        let mut tv = vec![0.0, p.h];
        tv.extend(p.acc_roots());
        for t in tv {
            let v = p.jet(t).d1;
            cv = cv.max(v);
            vmin = vmin.min(v);
        }
    }
    (
        LawCoefficients {
            cv,
            ca_max: amax,
            ca_min: amin,
            cj_max: jmax,
        },
        vmin,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::law::Law;

    /// Gauss–Legendre nodes and weights on [−1, 1], 5 points (exact to degree 9).
    const GL5: [(f64, f64); 5] = [
        (0.0, 0.568_888_888_888_888_9),
        (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
        (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
        (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
        (0.906_179_845_938_664, 0.236_926_885_056_189_1),
    ];

    /// `s(u) = ∫₀ᵘ (u − t) a(t) dt` and `s′(u) = ∫₀ᵘ a(t) dt` by Gauss–Legendre on each knot
    /// interval (exact for a piecewise cubic `a` with those knots): an integration independent
    /// of the law's.
    fn integrate_independently(a: &dyn Fn(f64) -> f64, knots: &[f64], u: f64) -> (f64, f64) {
        let (mut s, mut v) = (0.0, 0.0);
        for w in knots.windows(2) {
            let (lo, hi) = (w[0], w[1].min(u));
            if hi <= lo {
                break;
            }
            let (c, r) = (0.5 * (lo + hi), 0.5 * (hi - lo));
            for (x, wt) in GL5 {
                let t = c + r * x;
                v += wt * r * a(t);
                s += wt * r * (u - t) * a(t);
            }
        }
        (s, v)
    }

    /// Uniform cubic B-spline of knot spacing `h` centred at `c` (C2, support `c ± 2h`).
    fn bspline(c: f64, h: f64, u: f64) -> f64 {
        let x = ((u - c) / h).abs();
        if x < 1.0 {
            2.0 / 3.0 - x * x + 0.5 * x * x * x
        } else if x < 2.0 {
            (2.0 - x).powi(3) / 6.0
        } else {
            0.0
        }
    }

    /// A deterministic pseudo-random sequence in [0, 1).
    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A positive-then-negative shape with random magnitudes on random knots.
    fn random_law(seed: &mut u64, ends: EndJerk) -> AccelerationLaw {
        loop {
            let n = 3 + (lcg(seed) * 10.0) as usize;
            let mut knots: Vec<f64> = (0..n).map(|_| 0.02 + 0.96 * lcg(seed)).collect();
            knots.sort_by(f64::total_cmp);
            let split = 1 + (lcg(seed) * (n - 1) as f64) as usize;
            let controls: Vec<f64> = (0..n)
                .map(|i| {
                    let m = 0.2 + lcg(seed);
                    if i < split {
                        m
                    } else {
                        -m
                    }
                })
                .collect();
            if let Ok(l) = AccelerationLaw::new(&knots, &controls, ends) {
                return l;
            }
        }
    }

    #[test]
    fn free_ends_reproduce_the_345_law_exactly() {
        let a345 = |u: f64| 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u);
        for n in [2usize, 3, 7] {
            let knots: Vec<f64> = (1..=n).map(|k| k as f64 / (n + 1) as f64).collect();
            let c: Vec<f64> = knots.iter().map(|&u| a345(u)).collect();
            // n = 2 would put a 3-4-5 control of 0 nowhere; the values have both signs.
            let law = AccelerationLaw::new(&knots, &c, EndJerk::Free).expect("valid");
            let (p, q) = law.scales();
            assert!(
                (p - 1.0).abs() < 1e-12 && (q - 1.0).abs() < 1e-12,
                "{p} {q}"
            );
            for i in 0..=1000 {
                let u = i as f64 / 1000.0;
                let (a, b) = (law.eval(u), Law::Poly345.eval(u));
                assert!((a.v - b.v).abs() < 1e-13, "n {n} s at {u}");
                assert!((a.d1 - b.d1).abs() < 1e-12, "n {n} s′ at {u}");
                assert!((a.d2 - b.d2).abs() < 1e-11, "n {n} s″ at {u}");
                assert!((a.d3 - b.d3).abs() < 1e-9, "n {n} s‴ at {u}");
            }
            let (c1, c2) = (law.coefficients(), Law::Poly345.coefficients());
            assert!((c1.cv - c2.cv).abs() < 1e-12);
            assert!((c1.ca_max - c2.ca_max).abs() < 1e-11);
            assert!((c1.ca_min - c2.ca_min).abs() < 1e-11);
            assert!((c1.cj_max - c2.cj_max).abs() < 1e-9);
        }
    }

    #[test]
    fn zero_ends_reproduce_a_pair_of_cubic_b_splines_exactly() {
        // s″ = P·(B(1/4) − B(3/4)) with spacing 1/8 is a C2 cubic spline on the knots k/8 with
        // zero value and slope at both ends: the clamped spline through its knot values is it.
        // Closure: areas equal (p = q), first moment P·h·(3/4 − 1/4) = 1 ⇒ P = 16.
        let h = 0.125;
        let exact = |u: f64| 16.0 * (bspline(0.25, h, u) - bspline(0.75, h, u));
        let controls = [1.0, 4.0, 1.0, 0.0, -1.0, -4.0, -1.0];
        let law = AccelerationLaw::uniform(&controls, EndJerk::Zero).expect("valid");
        let (p, q) = law.scales();
        assert!((p - 16.0 / 6.0).abs() < 1e-12 && (q - 16.0 / 6.0).abs() < 1e-12);
        let knots: Vec<f64> = (0..=8).map(|k| k as f64 * h).collect();
        for i in 0..=800 {
            let u = i as f64 / 800.0;
            let j = law.eval(u);
            assert!((j.d2 - exact(u)).abs() < 1e-12, "s″ at {u}");
            let (s, v) = integrate_independently(&exact, &knots, u);
            assert!((j.v - s).abs() < 1e-13, "s at {u}: {} vs {s}", j.v);
            assert!((j.d1 - v).abs() < 1e-13, "s′ at {u}");
        }
        // Jerk: zero at the ends, continuous; cv = s′(1/2) = P·h = 2 (one B-spline area).
        assert!(law.eval(0.0).d3.abs() < 1e-12 && law.eval(1.0).d3.abs() < 1e-12);
        let c = law.coefficients();
        assert!((c.cv - 2.0).abs() < 1e-12, "{}", c.cv);
        assert!((c.ca_max - 16.0 * 2.0 / 3.0).abs() < 1e-12);
        assert!((c.ca_min + 16.0 * 2.0 / 3.0).abs() < 1e-12);
        // s‴ = 16 B′, and max |dB/dx| = 2/3 (at x = 2/3) ⇒ cj = 16·(2/3)/h.
        assert!(
            (c.cj_max - 16.0 * 2.0 / 3.0 / h).abs() < 1e-9,
            "{}",
            c.cj_max
        );
    }

    #[test]
    fn every_law_closes_to_1e_12_and_joins_a_dwell() {
        let mut seed = 7u64;
        for ends in [EndJerk::Zero, EndJerk::Free] {
            for _ in 0..200 {
                let law = random_law(&mut seed, ends);
                let (s0, s1) = (law.eval(0.0), law.eval(1.0));
                assert!(s0.v == 0.0 && s0.d1 == 0.0 && s0.d2.abs() < 1e-13);
                assert!((s1.v - 1.0).abs() < 1e-12, "{:?}: s(1) = {}", law, s1.v);
                assert!(s1.d1.abs() < 1e-12, "s′(1) = {}", s1.d1);
                assert!(s1.d2.abs() < 1e-10, "s″(1) = {}", s1.d2);
                if ends == EndJerk::Zero {
                    assert!(s0.d3.abs() < 1e-9 && s1.d3.abs() < 1e-9);
                }
                assert!(law.min_velocity() >= -MONOTONE_TOL);
                // The scaled controls are the knot accelerations.
                for (k, a) in law.knots().iter().zip(law.accelerations()) {
                    assert!((law.eval(*k).d2 - a).abs() < 1e-9 * a.abs().max(1.0));
                }
            }
        }
    }

    #[test]
    fn coefficients_bound_a_dense_scan_and_are_attained() {
        let mut seed = 11u64;
        for ends in [EndJerk::Zero, EndJerk::Free] {
            for _ in 0..40 {
                let law = random_law(&mut seed, ends);
                let c = law.coefficients();
                let n = 100_000;
                let (mut v, mut hi, mut lo, mut j) = (f64::MIN, f64::MIN, f64::MAX, 0.0f64);
                for i in 0..=n {
                    let e = law.eval(i as f64 / n as f64);
                    v = v.max(e.d1);
                    hi = hi.max(e.d2);
                    lo = lo.min(e.d2);
                    j = j.max(e.d3.abs());
                }
                let tol = |x: f64| 1e-12 * x.abs().max(1.0);
                assert!(v <= c.cv + tol(v) && v >= c.cv - 1e-7 * c.cv, "cv");
                assert!(hi <= c.ca_max + tol(hi) && hi >= c.ca_max - 1e-6 * c.ca_max);
                assert!(lo >= c.ca_min - tol(lo) && lo <= c.ca_min - 1e-6 * c.ca_min);
                assert!(j <= c.cj_max + tol(j) && j >= c.cj_max * (1.0 - 1e-4), "cj");
            }
        }
    }

    #[test]
    fn derivatives_are_consistent_and_jerk_is_continuous_at_the_knots() {
        let mut seed = 3u64;
        for ends in [EndJerk::Zero, EndJerk::Free] {
            for _ in 0..20 {
                let law = random_law(&mut seed, ends);
                for i in 1..200 {
                    let u = i as f64 / 200.0;
                    let e = law.eval(u);
                    let hh = 1e-5;
                    let (l, r) = (law.eval(u - hh), law.eval(u + hh));
                    let scale = law.coefficients().cj_max.max(1.0);
                    assert!(((r.v - l.v) / (2.0 * hh) - e.d1).abs() < 1e-8 * scale);
                    assert!(((r.d1 - l.d1) / (2.0 * hh) - e.d2).abs() < 1e-7 * scale);
                    assert!(((r.d2 - l.d2) / (2.0 * hh) - e.d3).abs() < 1e-4 * scale);
                }
                for &k in law.knots() {
                    let (l, r) = (law.eval(k - 1e-12), law.eval(k + 1e-12));
                    let scale = law.coefficients().cj_max.max(1.0);
                    assert!((l.d2 - r.d2).abs() < 1e-9 * scale, "s″ at knot {k}");
                    assert!((l.d3 - r.d3).abs() < 1e-6 * scale, "s‴ at knot {k}");
                }
            }
        }
    }

    #[test]
    fn reversed_is_the_mirror_image() {
        let mut seed = 5u64;
        for ends in [EndJerk::Zero, EndJerk::Free] {
            for _ in 0..20 {
                let law = random_law(&mut seed, ends);
                let rev = law.reversed();
                for i in 0..=200 {
                    let u = i as f64 / 200.0;
                    let (a, b) = (rev.eval(u), law.eval(1.0 - u));
                    assert!((a.v - (1.0 - b.v)).abs() < 1e-12);
                    assert!((a.d1 - b.d1).abs() < 1e-11);
                    assert!((a.d2 + b.d2).abs() < 1e-9 * law.coefficients().ca_max);
                }
                let (c, r) = (law.coefficients(), rev.coefficients());
                assert!((c.ca_max + r.ca_min).abs() < 1e-9 * c.ca_max);
                assert!((c.ca_min + r.ca_max).abs() < 1e-9 * c.ca_max);
                assert!((c.cv - r.cv).abs() < 1e-12);
                let direct = law.mirror_pieces();
                for i in 0..=200 {
                    let u = i as f64 / 200.0;
                    let (a, b) = (direct.eval(u), rev.eval(u));
                    assert!((a.v - b.v).abs() < 1e-12 && (a.d2 - b.d2).abs() < 1e-8);
                }
            }
        }
    }

    #[test]
    fn a_valve_shape_gives_the_valve_acceleration_in_time_order() {
        let shape = [-1.0, -1.0, -1.0, -1.0, -0.5, 2.0, 3.0, 2.0];
        let fall = AccelerationLaw::from_valve_shape(None, &shape, EndJerk::Zero, true)
            .expect("a fall shape");
        // Valve acceleration of a fall of lift 1 over a unit angle: −s″.
        for (k, c) in fall.knots().iter().zip(shape) {
            let a = -fall.eval(*k).d2;
            assert_eq!(a.signum(), c.signum(), "at {k}");
        }
        let rise = AccelerationLaw::from_valve_shape(
            Some(fall.knots()),
            &[2.0, 3.0, 2.0, -0.5, -1.0, -1.0, -1.0, -1.0],
            EndJerk::Zero,
            false,
        )
        .expect("a rise shape");
        assert!(rise.coefficients().ca_max > rise.coefficients().ca_min.abs());
        let e = AccelerationLaw::from_valve_shape(None, &shape, EndJerk::Zero, false)
            .expect_err("negative first is no rise");
        assert!(
            e.to_string().contains("positive area must come before"),
            "{e}"
        );
        let e = e.located("eccentric", Some(2));
        assert!(
            e.to_string()
                .starts_with("eccentric lift curve, segment 3:"),
            "{e}"
        );
    }

    #[test]
    fn bad_shapes_are_refused_with_the_reason() {
        let cases: Vec<(Vec<f64>, Vec<f64>, &str)> = vec![
            (vec![0.5], vec![1.0], "at least 2"),
            (vec![0.3, 0.6], vec![1.0, 1.0], "both signs"),
            (
                vec![0.3, 0.6],
                vec![-1.0, 1.0],
                "positive area must come before",
            ),
            (vec![0.3, 0.6], vec![1.0, f64::NAN], "not a finite"),
            (vec![0.6, 0.3], vec![1.0, -1.0], "increase strictly"),
            (vec![0.0, 0.3], vec![1.0, -1.0], "increase strictly"),
            (vec![0.3, 1.0], vec![1.0, -1.0], "increase strictly"),
            (vec![0.3], vec![1.0, -1.0], "1 knots for 2"),
            (
                vec![0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9],
                vec![3.0, 3.0, -4.0, -4.0, 1.0, 1.0, 1.0, -1.0, -1.0],
                "reverse",
            ),
        ];
        for (k, c, text) in cases {
            match AccelerationLaw::new(&k, &c, EndJerk::Zero) {
                Err(SynthesisError::InputCurve { reason, .. }) => {
                    assert!(reason.contains(text), "{reason:?} lacks {text:?}")
                }
                other => panic!("{k:?} {c:?}: {other:?}"),
            }
        }
    }
}
