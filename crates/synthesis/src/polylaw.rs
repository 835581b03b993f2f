//! A polynomial rise that leaves its dwell as `u⁶`: the flank law for the seating ramp with a
//! shape of the designer's choosing (e.g. asymmetric accelerations, a gentle negative lobe).
//!
//! The acceleration is `s″(u) = u⁴·Q(u)`, `Q(u) = Σₖ cₖ uᵏ`, so `s′ = Σ cₖ u^(5+k)/(5+k)` and
//! `s = Σ cₖ u^(6+k)/((5+k)(6+k))`: `s = O(u⁶)`, which the seating ramp's inverse
//! `T⁻¹ ∝ w^(1/3)` turns into a regular disk lift `θ²` (see [`crate::law`]). The spec gives the
//! shape coefficients; the lowest `r` coefficients are solved so that the rise closes:
//!
//! | `top` | conditions at `u = 1` | `r` | joins |
//! |---|---|---|---|
//! | [`PolyTop::Free`] | `s′ = 0`, `s = 1` | 2 | the mirrored fall of the same law and duration (acceleration continuous at the top) |
//! | [`PolyTop::Zero`] | also `s″ = 0` | 3 | a plateau, C2 |
//! | [`PolyTop::Dwell`] | also `s‴ = s⁗ = s⁽⁵⁾ = 0` | 6 | a dwell as `(1 − u)⁶`; no shape coefficients give 6-7-8-9-10-11 |
//!
//! With the shape coefficients `c_r … c_n` given, the `r` closure conditions are linear in
//! `c₀ … c_(r−1)`, an `r × r` system solved by Gaussian elimination with partial pivoting.
//!
//! # Exact extremes
//!
//! [`LawCoefficients`] and the velocity check come from the real roots of the derivative
//! polynomials in `(0, 1)`: [`roots_in`] brackets them between the roots of the next derivative
//! (on which the polynomial is monotone) and bisects each bracket down to adjacent floating-point
//! numbers, so the extremes are those of the polynomial to rounding, with no sampling grid.

use crate::accel::err;
use crate::law::LawCoefficients;
use crate::SynthesisError;
use hvvt_geometry::Jet;
use std::hash::{Hash, Hasher};

/// The end condition of a [`PolynomialLaw`] at the top (`u = 1`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PolyTop {
    /// Only `s′(1) = 0`: the acceleration at the top is the law's own.
    Free,
    /// `s″(1) = 0` too: joins a plateau with continuous acceleration.
    Zero,
    /// `s″ … s⁽⁵⁾ = 0` at 1: joins a dwell as `(1 − u)⁶`, like the start.
    Dwell,
}

impl PolyTop {
    /// The number of coefficients the closure solves for.
    fn conditions(self) -> usize {
        match self {
            PolyTop::Free => 2,
            PolyTop::Zero => 3,
            PolyTop::Dwell => 6,
        }
    }

    /// The spec's name of the end condition.
    pub fn name(self) -> &'static str {
        match self {
            PolyTop::Free => "free",
            PolyTop::Zero => "zero",
            PolyTop::Dwell => "dwell",
        }
    }
}

/// Most shape coefficients of a polynomial law (the closure systems stay well conditioned in
/// the monomial basis well beyond this; the spec bound is the same number).
pub const MAX_SHAPE: usize = 12;

/// A rise `s(u)` with `s″ = u⁴·Q(u)`, closed exactly (module docs), or its mirror
/// `1 − s(1 − u)` (a fall into a dwell).
#[derive(Clone, Debug)]
pub struct PolynomialLaw {
    /// The shape coefficients as given (`c_r …`).
    shape: Vec<f64>,
    top: PolyTop,
    /// Whether this is the mirrored law `1 − s(1 − u)`.
    mirrored: bool,
    /// All coefficients `c₀ … c_n` of `Q`.
    q: Vec<f64>,
    coefficients: LawCoefficients,
    min_velocity: f64,
}

/// Horner evaluation of `Σ p[k]·u^k`.
fn horner(p: &[f64], u: f64) -> f64 {
    p.iter().rev().fold(0.0, |acc, c| acc * u + c)
}

/// The derivative's coefficients.
fn derivative(p: &[f64]) -> Vec<f64> {
    p.iter()
        .enumerate()
        .skip(1)
        .map(|(k, c)| k as f64 * c)
        .collect()
}

/// The real roots of `Σ p[k]·u^k` in the open interval `(lo, hi)`, ascending. Between two
/// consecutive roots of the derivative the polynomial is monotone, so each sign change there is
/// one root, bisected until the bracket holds no float between its ends. A root of even
/// multiplicity (no sign change) is a root of the derivative too and so is returned by the
/// recursion's caller as a critical point, which is all the extremes need.
pub fn roots_in(p: &[f64], lo: f64, hi: f64) -> Vec<f64> {
    let mut p = p.to_vec();
    while p.len() > 1 && p[p.len() - 1] == 0.0 {
        p.pop();
    }
    if p.len() <= 1 {
        return Vec::new();
    }
    let mut cuts = vec![lo];
    cuts.extend(roots_in(&derivative(&p), lo, hi));
    cuts.push(hi);
    let mut out = Vec::new();
    for w in cuts.windows(2) {
        let (mut a, mut b) = (w[0], w[1]);
        let (fa, fb) = (horner(&p, a), horner(&p, b));
        if fa == 0.0 && a > lo && out.last() != Some(&a) {
            out.push(a);
            continue;
        }
        if fa.signum() == fb.signum() || fb == 0.0 {
            continue;
        }
        let rising = fb > fa;
        loop {
            let m = 0.5 * (a + b);
            if m <= a || m >= b {
                break;
            }
            if (horner(&p, m) < 0.0) == rising {
                a = m;
            } else {
                b = m;
            }
        }
        out.push(0.5 * (a + b));
    }
    out
}

/// Largest and smallest of `Σ p[k]·u^k` over `[0, 1]`: at the ends or at a root of the
/// derivative.
fn range_on_unit(p: &[f64]) -> (f64, f64) {
    let mut pts = vec![0.0, 1.0];
    pts.extend(roots_in(&derivative(p), 0.0, 1.0));
    pts.iter()
        .fold((f64::NEG_INFINITY, f64::INFINITY), |(hi, lo), &u| {
            let v = horner(p, u);
            (hi.max(v), lo.min(v))
        })
}

/// Solves `a·x = b` (row-major `n × n`) by Gaussian elimination with partial pivoting; `None`
/// when a pivot vanishes against the matrix's scale.
fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    let scale = a.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    for col in 0..n {
        let piv = (col..n).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[piv][col].abs() <= 1e-13 * scale {
            return None;
        }
        a.swap(col, piv);
        b.swap(col, piv);
        let (top, rest) = a.split_at_mut(col + 1);
        let pivot_row = &top[col];
        for (i, r) in rest.iter_mut().enumerate() {
            let f = r[col] / pivot_row[col];
            for (x, p) in r[col..].iter_mut().zip(&pivot_row[col..]) {
                *x -= f * p;
            }
            b[col + 1 + i] -= f * b[col];
        }
    }
    let mut x = vec![0.0; n];
    for row in (0..n).rev() {
        let s: f64 = (row + 1..n).map(|k| a[row][k] * x[k]).sum();
        x[row] = (b[row] - s) / a[row][row];
    }
    Some(x)
}

/// The closure condition rows for coefficient `k` of `Q` (module docs), with their right-hand
/// sides: `s′(1) = 0`, `s(1) = 1`, then `Q⁽ʲ⁾(1) = 0`.
fn condition(row: usize, k: usize) -> f64 {
    let kf = k as f64;
    match row {
        0 => 1.0 / (5.0 + kf),
        1 => 1.0 / ((5.0 + kf) * (6.0 + kf)),
        j => {
            // Q^(j−2)(1): k!/(k − j + 2)!, zero for k < j − 2.
            let d = j - 2;
            if k < d {
                0.0
            } else {
                (0..d).map(|i| (k - i) as f64).product()
            }
        }
    }
}

impl PolynomialLaw {
    /// The rise with shape coefficients `shape` (`c_r, c_(r+1), …` of `Q`, `r` from `top`;
    /// possibly empty) closed for `top`.
    ///
    /// # Errors
    ///
    /// [`SynthesisError::InputCurve`] (curve `input`; see [`SynthesisError::located`]) when a
    /// coefficient is not finite, more than [`MAX_SHAPE`] are given, the closure system is
    /// singular, or the closed rise reverses (its velocity turns negative inside the segment).
    pub fn new(shape: &[f64], top: PolyTop) -> Result<PolynomialLaw, SynthesisError> {
        if shape.len() > MAX_SHAPE {
            return Err(err(format!(
                "{} shape coefficients: at most {MAX_SHAPE}",
                shape.len()
            )));
        }
        if let Some(k) = shape.iter().position(|c| !c.is_finite()) {
            return Err(err(format!(
                "shape coefficient {k} is {}: must be finite",
                shape[k]
            )));
        }
        let r = top.conditions();
        let n = r + shape.len();
        let mut a = vec![vec![0.0; r]; r];
        let mut b = vec![0.0; r];
        b[1] = 1.0;
        for (row, (ar, br)) in a.iter_mut().zip(b.iter_mut()).enumerate() {
            for (k, v) in ar.iter_mut().enumerate() {
                *v = condition(row, k);
            }
            for (j, c) in shape.iter().enumerate() {
                *br -= condition(row, r + j) * c;
            }
        }
        let head = solve(a, b).ok_or_else(|| err("the closure system is singular".to_string()))?;
        let mut q = head;
        q.extend_from_slice(shape);
        debug_assert_eq!(q.len(), n);
        let law = PolynomialLaw::from_q(shape.to_vec(), top, false, q);
        // Horner's rounding in s′ is about ε·Σ|cₖ|: below that a "reversal" is noise (a shape
        // whose velocity touches zero inside), above it the rise genuinely turns back.
        let rounding = 8.0 * f64::EPSILON * law.q.iter().map(|c| c.abs()).sum::<f64>();
        if law.min_velocity < -rounding.max(1e-12 * law.coefficients.cv) {
            return Err(err(format!(
                "the closed rise reverses: its velocity reaches {:.6} (shape coefficients {:?}, \
                 top \"{}\")",
                law.min_velocity,
                shape,
                top.name()
            )));
        }
        Ok(law)
    }

    fn from_q(shape: Vec<f64>, top: PolyTop, mirrored: bool, q: Vec<f64>) -> PolynomialLaw {
        // s″ = u⁴ Q: coefficients of s″, s′, s‴ and s⁗ as plain polynomials in u.
        let mut acc = vec![0.0; 4];
        acc.extend_from_slice(&q);
        let jerk = derivative(&acc);
        let vel: Vec<f64> = std::iter::once(0.0)
            .chain(acc.iter().enumerate().map(|(k, c)| c / (k as f64 + 1.0)))
            .collect();
        let (ca_max, ca_min) = range_on_unit(&acc);
        let (j_hi, j_lo) = range_on_unit(&jerk);
        let (cv, min_velocity) = range_on_unit(&vel);
        let (ca_max, ca_min) = if mirrored {
            (-ca_min, -ca_max)
        } else {
            (ca_max, ca_min)
        };
        PolynomialLaw {
            shape,
            top,
            mirrored,
            q,
            coefficients: LawCoefficients {
                cv,
                ca_max,
                ca_min,
                cj_max: j_hi.abs().max(j_lo.abs()),
            },
            min_velocity,
        }
    }

    /// The rise's own `s, s′, s″, s‴` at `u` in `[0, 1]`.
    fn rise(&self, u: f64) -> Jet {
        let (mut s, mut v, mut a, mut j) = (0.0, 0.0, 0.0, 0.0);
        for (k, c) in self.q.iter().enumerate().rev() {
            let kf = k as f64;
            s = s * u + c / ((5.0 + kf) * (6.0 + kf));
            v = v * u + c / (5.0 + kf);
            a = a * u + c;
            j = j * u + c * (4.0 + kf);
        }
        let (u2, u3) = (u * u, u * u * u);
        Jet::new(s * u3 * u3, v * u3 * u2, a * u2 * u2, j * u3)
    }

    /// `s, s′, s″, s‴` at `u` in `[0, 1]` (callers clamp, as [`crate::law::Law::eval`] does).
    pub fn eval(&self, u: f64) -> Jet {
        if self.mirrored {
            let r = self.rise(1.0 - u);
            Jet::new(1.0 - r.v, r.d1, -r.d2, r.d3)
        } else {
            self.rise(u)
        }
    }

    /// The time-reversed law `1 − s(1 − u)`: a fall into a dwell, its dwell end `u⁶` too.
    pub fn reversed(&self) -> PolynomialLaw {
        PolynomialLaw::from_q(self.shape.clone(), self.top, !self.mirrored, self.q.clone())
    }

    /// The shape coefficients as given.
    pub fn shape(&self) -> &[f64] {
        &self.shape
    }

    /// The end condition at the top.
    pub fn top(&self) -> PolyTop {
        self.top
    }

    /// Whether this is the mirrored (fall) form.
    pub fn is_mirrored(&self) -> bool {
        self.mirrored
    }

    /// All coefficients `c₀ … c_n` of `Q` (`s″ = u⁴·Q(u)` of the rise).
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// Exact extremes (module docs).
    pub fn coefficients(&self) -> LawCoefficients {
        self.coefficients
    }

    /// Whether the law starts and ends with zero jerk: always at the dwell end; at the top only
    /// with [`PolyTop::Dwell`] (or a free top whose jerk happens to vanish, not relied on).
    pub fn zero_end_jerk(&self) -> bool {
        self.top == PolyTop::Dwell
    }
}

impl PartialEq for PolynomialLaw {
    fn eq(&self, o: &Self) -> bool {
        self.mirrored == o.mirrored
            && self.top == o.top
            && self.shape.len() == o.shape.len()
            && self
                .shape
                .iter()
                .zip(&o.shape)
                .all(|(a, b)| a.to_bits() == b.to_bits())
    }
}

impl Eq for PolynomialLaw {}

impl Hash for PolynomialLaw {
    fn hash<H: Hasher>(&self, h: &mut H) {
        self.mirrored.hash(h);
        self.top.hash(h);
        for c in &self.shape {
            c.to_bits().hash(h);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::law::Law;

    /// Central differences of `f` at `u` with step `h`.
    fn diff(f: impl Fn(f64) -> f64, u: f64, h: f64) -> f64 {
        (f(u + h) - f(u - h)) / (2.0 * h)
    }

    #[test]
    fn dwell_top_without_shape_is_the_6_to_11_law() {
        let p = PolynomialLaw::new(&[], PolyTop::Dwell).unwrap();
        let closed = Law::Poly67891011;
        for i in 0..=200 {
            let u = i as f64 / 200.0;
            let (a, b) = (p.eval(u), closed.eval(u));
            assert!((a.v - b.v).abs() < 1e-12, "s at {u}: {} vs {}", a.v, b.v);
            assert!((a.d1 - b.d1).abs() < 1e-10, "s' at {u}");
            assert!((a.d2 - b.d2).abs() < 1e-9, "s'' at {u}");
            assert!((a.d3 - b.d3).abs() < 1e-8, "s''' at {u}");
        }
        // Closed forms of law.rs: 693/256, ±24640/2187, 3465/32, to the rounding of the solved
        // monomial coefficients (~1e-12 relative: they reach 2e5 and cancel to O(1)).
        let c = p.coefficients();
        let close = |got: f64, want: f64| (got - want).abs() < 1e-10 * want.abs();
        assert!(close(c.cv, 693.0 / 256.0), "{c:?}");
        assert!(close(c.ca_max, 24640.0 / 2187.0), "{c:?}");
        assert!(close(c.ca_min, -24640.0 / 2187.0), "{c:?}");
        assert!(close(c.cj_max, 3465.0 / 32.0), "{c:?}");
        // Q = 13860 (1 − u)⁴ (1 − 2u) expanded: the solved coefficients themselves.
        let want = [13860.0, -83160.0, 194040.0, -221760.0, 124740.0, -27720.0];
        assert_eq!(p.q().len(), 6);
        for (got, w) in p.q().iter().zip(want) {
            assert!((got - w).abs() < 1e-6 * w.abs(), "{:?}", p.q());
        }
    }

    #[test]
    fn closure_and_derivatives_hold_for_each_top() {
        for (top, shape) in [
            (PolyTop::Free, vec![40000.0, -30000.0, 8000.0]),
            (PolyTop::Zero, vec![-2000.0]),
            (PolyTop::Dwell, vec![5000.0]),
        ] {
            let p = PolynomialLaw::new(&shape, top).unwrap();
            let e1 = p.eval(1.0);
            assert!((e1.v - 1.0).abs() < 1e-12, "{top:?}: s(1) = {}", e1.v);
            assert!(e1.d1.abs() < 1e-9, "{top:?}: s'(1) = {}", e1.d1);
            if top != PolyTop::Free {
                assert!(e1.d2.abs() < 1e-7, "{top:?}: s''(1) = {}", e1.d2);
            }
            if top == PolyTop::Dwell {
                assert!(e1.d3.abs() < 1e-6, "{top:?}: s'''(1) = {}", e1.d3);
            }
            // s = O(u⁶) at the dwell: s/u⁶ stays bounded as u → 0.
            let lead = p.q()[0] / 30.0;
            let ratio = p.eval(1e-3).v / 1e-18;
            assert!(
                (ratio - lead).abs() < 0.01 * lead.abs(),
                "{ratio} vs {lead}"
            );
            // Exact derivatives against differences of the lower one.
            for u in [0.1, 0.37, 0.62, 0.9] {
                let h = 1e-5;
                assert!((diff(|x| p.eval(x).v, u, h) - p.eval(u).d1).abs() < 1e-6);
                assert!((diff(|x| p.eval(x).d1, u, h) - p.eval(u).d2).abs() < 1e-4);
                assert!((diff(|x| p.eval(x).d2, u, h) - p.eval(u).d3).abs() < 1e-2);
            }
        }
    }

    #[test]
    fn extremes_are_those_of_a_fine_scan() {
        let p = PolynomialLaw::new(&[40000.0, -30000.0, 8000.0], PolyTop::Free).unwrap();
        let c = p.coefficients();
        let (mut vmax, mut amax, mut amin, mut jmax) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for i in 0..=200_000 {
            let e = p.eval(i as f64 / 200_000.0);
            vmax = vmax.max(e.d1);
            amax = amax.max(e.d2);
            amin = amin.min(e.d2);
            jmax = jmax.max(e.d3.abs());
        }
        // The scan can only fall short of the exact extreme, by O(h²) at a smooth maximum.
        for (exact, scan) in [
            (c.cv, vmax),
            (c.ca_max, amax),
            (c.ca_min, amin),
            (c.cj_max, jmax),
        ] {
            assert!(
                (exact.abs() - scan.abs()) >= -1e-9 * exact.abs(),
                "{exact} vs {scan}"
            );
            assert!(
                (exact - scan).abs() < 1e-6 * exact.abs(),
                "{exact} vs {scan}"
            );
        }
    }

    #[test]
    fn mirror_is_the_time_reversed_fall() {
        let p = PolynomialLaw::new(&[40000.0, -30000.0, 8000.0], PolyTop::Free).unwrap();
        let m = p.reversed();
        assert!(m.is_mirrored() && !m.reversed().is_mirrored());
        for u in [0.0, 0.2, 0.5, 0.8, 1.0] {
            let (a, b) = (m.eval(u), p.eval(1.0 - u));
            assert_eq!(a.v, 1.0 - b.v);
            assert_eq!(a.d1, b.d1);
            assert_eq!(a.d2, -b.d2);
            assert_eq!(a.d3, b.d3);
        }
        let (c, cm) = (p.coefficients(), m.coefficients());
        assert_eq!((cm.ca_max, cm.ca_min), (-c.ca_min, -c.ca_max));
        // Its dwell end is at u = 1: 1 − s = O((1 − u)⁶).
        assert!(1.0 - m.eval(1.0 - 1e-3).v < 1e-15);
    }

    #[test]
    fn a_reversing_shape_and_bad_input_are_refused() {
        // A huge late coefficient forces the solved ones to pull the velocity negative.
        let e = PolynomialLaw::new(&[0.0, 0.0, 0.0, 1e6], PolyTop::Free).unwrap_err();
        assert!(e.to_string().contains("reverses"), "{e}");
        let e = PolynomialLaw::new(&[f64::NAN], PolyTop::Free).unwrap_err();
        assert!(e.to_string().contains("finite"), "{e}");
        let e = PolynomialLaw::new(&[1.0; MAX_SHAPE + 1], PolyTop::Free).unwrap_err();
        assert!(e.to_string().contains("at most"), "{e}");
    }

    #[test]
    fn roots_are_found_between_critical_points() {
        // (u − 0.2)(u − 0.5)(u − 0.9) = u³ − 1.6u² + 0.73u − 0.09.
        let r = roots_in(&[-0.09, 0.73, -1.6, 1.0], 0.0, 1.0);
        assert_eq!(r.len(), 3, "{r:?}");
        for (g, w) in r.iter().zip([0.2, 0.5, 0.9]) {
            assert!((g - w).abs() < 1e-14, "{r:?}");
        }
    }
}
