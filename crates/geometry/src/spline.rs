//! Cubic interpolating splines with exact derivatives, periodic or with natural ends.
//!
//! Written here rather than taken from a crate because the product needs periodic splines on
//! non-uniform knots with third derivatives and O(1) evaluation in the contact solve's inner
//! loop; the crates that exist offer one or two of these.

use crate::GeometryError;

/// A value and its first three derivatives with respect to the parameter.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Jet {
    /// The value.
    pub v: f64,
    /// First derivative.
    pub d1: f64,
    /// Second derivative.
    pub d2: f64,
    /// Third derivative.
    pub d3: f64,
}

impl Jet {
    /// A jet from its parts.
    #[inline]
    pub const fn new(v: f64, d1: f64, d2: f64, d3: f64) -> Jet {
        Jet { v, d1, d2, d3 }
    }

    /// The jet scaled by a constant.
    #[inline]
    pub fn scale(self, s: f64) -> Jet {
        Jet::new(self.v * s, self.d1 * s, self.d2 * s, self.d3 * s)
    }
}

/// End conditions of a [`CubicSpline`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Ends {
    /// Zero second derivative at both ends; evaluation outside the knots continues the end
    /// pieces' cubics.
    Natural,
    /// `y(x + period) = y(x)`, C2 across the seam. The knots must span less than one period.
    Periodic(f64),
}

/// A C2 cubic spline through `(x_i, y_i)`.
///
/// # Accuracy
///
/// For data sampled from a smooth function `f` with knot spacing at most `h`, the interpolant
/// is within `5/384 · h⁴ · max|f⁗|` of `f` (the classical bound, away from natural ends; at a
/// natural end the error is O(h²) unless `f″` vanishes there, so pad the data).
#[derive(Clone, Debug)]
pub struct CubicSpline {
    /// Knot abscissas: `n + 1` of them for `n` pieces (for a periodic spline the last is the first
    /// plus the period).
    xs: Vec<f64>,
    /// Per piece: `[a, b, c, d]` with `y = a + b t + c t² + d t³`, `t = x − xs[i]`.
    coef: Vec<[f64; 4]>,
    period: Option<f64>,
    /// Cell table for O(1) piece lookup: `cell[k]` is the last piece starting at or before the
    /// cell's left edge.
    cell: Vec<u32>,
    cell_scale: f64,
}

impl CubicSpline {
    /// The interpolating spline.
    ///
    /// # Errors
    ///
    /// Fewer than 3 points (4 for periodic), knots not strictly increasing, non-finite data, or
    /// periodic knots spanning a period or more.
    pub fn new(xs: &[f64], ys: &[f64], ends: Ends) -> Result<CubicSpline, GeometryError> {
        if xs.len() != ys.len() {
            return Err(GeometryError::InvalidArgument(
                "spline: xs and ys differ in length",
            ));
        }
        let need = if matches!(ends, Ends::Periodic(_)) {
            4
        } else {
            3
        };
        if xs.len() < need {
            return Err(GeometryError::TooFewPoints {
                got: xs.len(),
                need,
            });
        }
        if xs.iter().chain(ys).any(|v| !v.is_finite()) {
            return Err(GeometryError::InvalidArgument("spline: non-finite data"));
        }
        for i in 1..xs.len() {
            if xs[i] <= xs[i - 1] {
                return Err(GeometryError::KnotsNotIncreasing { index: i });
            }
        }
        let (knots, vals, m) = match ends {
            Ends::Natural => {
                let m = natural_moments(xs, ys);
                (xs.to_vec(), ys.to_vec(), m)
            }
            Ends::Periodic(p) => {
                if !(p > 0.0) || xs[xs.len() - 1] - xs[0] >= p {
                    return Err(GeometryError::InvalidArgument(
                        "periodic spline: knots must span less than one period",
                    ));
                }
                let mut m = periodic_moments(xs, ys, p);
                let mut k = xs.to_vec();
                k.push(xs[0] + p);
                let mut v = ys.to_vec();
                v.push(ys[0]);
                m.push(m[0]);
                (k, v, m)
            }
        };
        let n = knots.len() - 1;
        let mut coef = Vec::with_capacity(n);
        for i in 0..n {
            let h = knots[i + 1] - knots[i];
            let a = vals[i];
            let b = (vals[i + 1] - vals[i]) / h - h * (2.0 * m[i] + m[i + 1]) / 6.0;
            let c = m[i] / 2.0;
            let d = (m[i + 1] - m[i]) / (6.0 * h);
            coef.push([a, b, c, d]);
        }
        let span = knots[n] - knots[0];
        let cells = 2 * n;
        let cell_scale = cells as f64 / span;
        let mut cell = Vec::with_capacity(cells);
        let mut piece = 0usize;
        for k in 0..cells {
            let left = knots[0] + k as f64 / cell_scale;
            while piece + 1 < n && knots[piece + 1] <= left {
                piece += 1;
            }
            cell.push(piece as u32);
        }
        Ok(CubicSpline {
            xs: knots,
            coef,
            period: match ends {
                Ends::Periodic(p) => Some(p),
                Ends::Natural => None,
            },
            cell,
            cell_scale,
        })
    }

    /// The parameter range covered by knots: `[first, last]` (for a periodic spline, one period).
    pub fn domain(&self) -> (f64, f64) {
        (self.xs[0], self.xs[self.xs.len() - 1])
    }

    /// The knots (for a periodic spline, including the first knot plus one period at the end).
    pub fn knots(&self) -> &[f64] {
        &self.xs
    }

    /// The period, for a periodic spline.
    pub fn period(&self) -> Option<f64> {
        self.period
    }

    /// Value and first derivative of this spline and of `other` at `x`, locating the piece once.
    /// `other` must have been built on the same knots (as both coordinates of a
    /// [`crate::SplineCurve`] are).
    #[inline]
    pub(crate) fn value_d1_with(&self, other: &CubicSpline, x: f64) -> ((f64, f64), (f64, f64)) {
        let (i, t) = self.locate(x);
        let eval = |c: &[f64; 4]| {
            let [a, b, cc, d] = *c;
            (
                a + t * (b + t * (cc + t * d)),
                b + t * (2.0 * cc + 3.0 * t * d),
            )
        };
        (eval(&self.coef[i]), eval(&other.coef[i]))
    }

    #[inline]
    fn locate(&self, x: f64) -> (usize, f64) {
        let x0 = self.xs[0];
        let x = match self.period {
            Some(p) => {
                let r = wrap_period(x - x0, p);
                x0 + if r >= p { 0.0 } else { r }
            }
            None => x,
        };
        let n = self.coef.len();
        // The cell index, truncated (`floor` for what is ≥ 1; below 1 the first piece) without
        // a call to libm's `floor`.
        let v = (x - x0) * self.cell_scale;
        let mut i = if !(v >= 1.0) {
            0
        } else if v as usize >= self.cell.len() {
            n - 1
        } else {
            self.cell[v as usize] as usize
        };
        while i + 1 < n && self.xs[i + 1] <= x {
            i += 1;
        }
        (i, x - self.xs[i])
    }

    /// The value at `x`.
    #[inline]
    pub fn value(&self, x: f64) -> f64 {
        let (i, t) = self.locate(x);
        let [a, b, c, d] = self.coef[i];
        a + t * (b + t * (c + t * d))
    }

    /// Value and first derivative at `x`.
    #[inline]
    pub fn value_d1(&self, x: f64) -> (f64, f64) {
        let (i, t) = self.locate(x);
        let [a, b, c, d] = self.coef[i];
        (
            a + t * (b + t * (c + t * d)),
            b + t * (2.0 * c + 3.0 * t * d),
        )
    }

    /// Value and the first three derivatives at `x`.
    #[inline]
    pub fn jet(&self, x: f64) -> Jet {
        let (i, t) = self.locate(x);
        let [a, b, c, d] = self.coef[i];
        Jet::new(
            a + t * (b + t * (c + t * d)),
            b + t * (2.0 * c + 3.0 * t * d),
            2.0 * c + 6.0 * t * d,
            6.0 * d,
        )
    }
}

/// `d.rem_euclid(p)` (p > 0), the same bits, without `fmod` for the offsets a solve asks
/// for (within a period either side of the first; `fmod` was a tenth of a forward solve):
/// in `[0, p)` it is `d` itself; in `(-p, 0)` `fmod` returns `d` and `rem_euclid` adds `p`;
/// in `[p, 2p)` `fmod` is `d - p`, which is exact there (Sterbenz). Anything else (`-p`
/// itself, whose remainder is `-0`) goes to `rem_euclid`.
#[inline]
fn wrap_period(d: f64, p: f64) -> f64 {
    if d >= 0.0 && d < p {
        d
    } else if d < 0.0 && d > -p {
        d + p
    } else if d >= p && d < 2.0 * p {
        d - p
    } else {
        d.rem_euclid(p)
    }
}

/// Second-derivative moments of the natural spline (tridiagonal, Thomas algorithm).
fn natural_moments(xs: &[f64], ys: &[f64]) -> Vec<f64> {
    let n = xs.len();
    let mut m = vec![0.0; n];
    if n < 3 {
        return m;
    }
    let k = n - 2;
    let mut diag = vec![0.0; k];
    let mut rhs = vec![0.0; k];
    let mut sup = vec![0.0; k];
    let mut sub = vec![0.0; k];
    for j in 0..k {
        let i = j + 1;
        let h0 = xs[i] - xs[i - 1];
        let h1 = xs[i + 1] - xs[i];
        sub[j] = h0;
        diag[j] = 2.0 * (h0 + h1);
        sup[j] = h1;
        rhs[j] = 6.0 * ((ys[i + 1] - ys[i]) / h1 - (ys[i] - ys[i - 1]) / h0);
    }
    let sol = thomas(&sub, &diag, &sup, &rhs);
    m[1..(k + 1)].copy_from_slice(&sol);
    m
}

/// Second-derivative moments of the periodic spline (cyclic tridiagonal via Sherman–Morrison).
fn periodic_moments(xs: &[f64], ys: &[f64], period: f64) -> Vec<f64> {
    let n = xs.len();
    let h = |i: usize| -> f64 {
        if i + 1 < n {
            xs[i + 1] - xs[i]
        } else {
            xs[0] + period - xs[n - 1]
        }
    };
    let y = |i: usize| ys[i % n];
    let mut sub = vec![0.0; n];
    let mut diag = vec![0.0; n];
    let mut sup = vec![0.0; n];
    let mut rhs = vec![0.0; n];
    for i in 0..n {
        let hp = h((i + n - 1) % n);
        let hi = h(i);
        sub[i] = hp;
        diag[i] = 2.0 * (hp + hi);
        sup[i] = hi;
        rhs[i] = 6.0 * ((y(i + 1) - y(i)) / hi - (y(i) - y(i + n - 1)) / hp);
    }
    // Corners: sub[0] couples M0 to M_{n-1}; sup[n-1] couples M_{n-1} to M0.
    let alpha = sup[n - 1];
    let beta = sub[0];
    let gamma = -diag[0];
    let mut d2 = diag.clone();
    d2[0] -= gamma;
    d2[n - 1] -= alpha * beta / gamma;
    let x = thomas(&sub, &d2, &sup, &rhs);
    let mut u = vec![0.0; n];
    u[0] = gamma;
    u[n - 1] = alpha;
    let z = thomas(&sub, &d2, &sup, &u);
    let fact = (x[0] + beta * x[n - 1] / gamma) / (1.0 + z[0] + beta * z[n - 1] / gamma);
    x.iter().zip(&z).map(|(xi, zi)| xi - fact * zi).collect()
}

/// Solves a tridiagonal system; `sub[0]` and `sup[n-1]` are ignored.
fn thomas(sub: &[f64], diag: &[f64], sup: &[f64], rhs: &[f64]) -> Vec<f64> {
    let n = diag.len();
    let mut c = vec![0.0; n];
    let mut d = vec![0.0; n];
    c[0] = sup[0] / diag[0];
    d[0] = rhs[0] / diag[0];
    for i in 1..n {
        let den = diag[i] - sub[i] * c[i - 1];
        c[i] = if i + 1 < n { sup[i] / den } else { 0.0 };
        d[i] = (rhs[i] - sub[i] * d[i - 1]) / den;
    }
    let mut x = vec![0.0; n];
    x[n - 1] = d[n - 1];
    for i in (0..n - 1).rev() {
        x[i] = d[i] - c[i] * x[i + 1];
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    #[test]
    fn periodic_spline_meets_the_h4_bound_on_a_trig_function() {
        // f = 3 + sin(ψ) + 0.2 cos(3ψ): max|f⁗| = 1 + 0.2·81 = 17.2.
        let f = |x: f64| 3.0 + x.sin() + 0.2 * (3.0 * x).cos();
        let n = 360;
        // Non-uniform knots: jitter each by up to a quarter spacing.
        let xs: Vec<f64> = (0..n)
            .map(|i| (i as f64 + 0.25 * ((i * 7919) % 13) as f64 / 13.0) * TAU / n as f64)
            .collect();
        let ys: Vec<f64> = xs.iter().map(|&x| f(x)).collect();
        let s = CubicSpline::new(&xs, &ys, Ends::Periodic(TAU)).unwrap();
        let h = xs
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(0.0, f64::max)
            .max(xs[0] + TAU - xs[n - 1]);
        let bound = 5.0 / 384.0 * h.powi(4) * 17.2;
        let mut worst = 0.0f64;
        for k in 0..20_000 {
            let x = -1.0 + k as f64 * 0.000_7;
            worst = worst.max((s.value(x) - f(x)).abs());
        }
        assert!(worst <= bound, "worst {worst:e} > bound {bound:e}");
        // Derivatives: C2 and close to the exact ones.
        let j = s.jet(1.234);
        assert!((j.d1 - (1.234f64.cos() - 0.6 * (3.0 * 1.234f64).sin())).abs() < 1e-4);
        assert!((j.d2 - (-(1.234f64).sin() - 1.8 * (3.0 * 1.234f64).cos())).abs() < 1e-2);
    }

    #[test]
    fn periodic_spline_is_c2_across_the_seam() {
        let n = 50;
        let xs: Vec<f64> = (0..n).map(|i| i as f64 * TAU / n as f64 + 0.1).collect();
        let ys: Vec<f64> = xs.iter().map(|&x| (2.0 * x).cos()).collect();
        let s = CubicSpline::new(&xs, &ys, Ends::Periodic(TAU)).unwrap();
        let seam = xs[0] + TAU;
        let a = s.jet(seam - 1e-12);
        let b = s.jet(seam + 1e-12);
        assert!(
            (a.v - b.v).abs() < 1e-9 && (a.d1 - b.d1).abs() < 1e-8 && (a.d2 - b.d2).abs() < 1e-7
        );
        for (x, y) in xs.iter().zip(&ys) {
            assert!((s.value(*x) - y).abs() < 1e-14);
            assert!((s.value(*x + 3.0 * TAU) - y).abs() < 1e-12);
        }
    }

    #[test]
    fn natural_spline_reproduces_a_line_exactly() {
        let xs = [0.0, 0.5, 1.7, 2.0, 3.1];
        let ys: Vec<f64> = xs.iter().map(|x| 2.0 * x - 1.0).collect();
        let s = CubicSpline::new(&xs, &ys, Ends::Natural).unwrap();
        for k in 0..100 {
            let x = k as f64 * 0.031;
            let j = s.jet(x);
            assert!((j.v - (2.0 * x - 1.0)).abs() < 1e-13);
            assert!((j.d1 - 2.0).abs() < 1e-12 && j.d2.abs() < 1e-12);
        }
    }

    #[test]
    fn bad_knots_are_rejected() {
        assert!(matches!(
            CubicSpline::new(&[0.0, 1.0, 1.0, 2.0], &[0.0; 4], Ends::Natural),
            Err(GeometryError::KnotsNotIncreasing { index: 2 })
        ));
        assert!(CubicSpline::new(&[0.0, 1.0, 2.0, 7.0], &[0.0; 4], Ends::Periodic(TAU)).is_err());
    }

    #[test]
    fn wrap_period_is_rem_euclid_bit_for_bit() {
        let p = std::f64::consts::TAU;
        let mut x: u64 = 0x1234_5678_9ABC_DEF1;
        let mut cases = vec![0.0, -0.0, p, -p, 2.0 * p, -2.0 * p, 1e-300, -1e-300];
        for _ in 0..100_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            cases.push((x as f64 / u64::MAX as f64 - 0.5) * 6.0 * p);
        }
        for k in -3..=3 {
            let e = f64::from(k) * p;
            let (lo, hi) = (e - e.abs() * f64::EPSILON, e + e.abs() * f64::EPSILON);
            cases.extend([lo, e, hi]);
        }
        for d in cases {
            assert_eq!(
                wrap_period(d, p).to_bits(),
                d.rem_euclid(p).to_bits(),
                "{d:e}"
            );
        }
    }
}
