//! One-dimensional root finders that start from a hint, stop at a stated tolerance and report
//! why they failed instead of returning a best guess; and the golden-section search for the
//! maximum of a unimodal function that refines sampled maxima (fit deviations, curvature peaks).

use crate::GeometryError;

/// A converged root.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Root {
    /// The root.
    pub x: f64,
    /// `f(x)` at the root.
    pub residual: f64,
    /// Iterations spent.
    pub iterations: usize,
}

/// Newton's method from `hint` on `f`, which returns `(f(x), f'(x))`.
///
/// # Tolerance
///
/// Converged when the Newton step is at most `x_tol` (in the units of `x`) *and* `|f(x)|` is at
/// most `f_tol` (in the units of `f`). Steps are limited to `max_step` so that a flat
/// derivative cannot throw the iterate onto another branch.
///
/// # Errors
///
/// [`GeometryError::NoConvergence`] with the hint, last iterate and residual when `max_iter`
/// iterations do not converge or an iterate stops being finite.
pub fn newton<F>(
    mut f: F,
    hint: f64,
    x_tol: f64,
    f_tol: f64,
    max_step: f64,
    max_iter: usize,
) -> Result<Root, GeometryError>
where
    F: FnMut(f64) -> (f64, f64),
{
    let mut x = hint;
    let mut fx = f64::NAN;
    for it in 1..=max_iter {
        let (v, d) = f(x);
        fx = v;
        if !v.is_finite() || !d.is_finite() {
            break;
        }
        let mut step = if d != 0.0 { v / d } else { max_step };
        if step.abs() > max_step {
            step = max_step.copysign(step);
        }
        x -= step;
        if step.abs() <= x_tol && v.abs() <= f_tol {
            return Ok(Root {
                x,
                residual: v,
                iterations: it,
            });
        }
    }
    Err(GeometryError::NoConvergence {
        hint,
        last: x,
        residual: fx,
        iterations: max_iter,
    })
}

/// A root of `f` on `[a, b]`, where `f(a)` and `f(b)` differ in sign: Newton steps where they
/// stay inside the shrinking bracket, bisection otherwise. `f` returns `(f(x), f'(x))`.
///
/// # Tolerance
///
/// Converged when the bracket is narrower than `x_tol` or `|f(x)| <= f_tol`. An end where
/// `|f| <= f_tol` is itself a root by that test and is returned as it is: a root that sits on
/// the end of its bracket (e.g. a lift reached exactly at the top of its range) must not fail
/// because rounding left `f` a few ulps on the wrong side.
///
/// # Errors
///
/// [`GeometryError::NotBracketed`] when the ends have the same sign (and neither is within
/// `f_tol` of zero),
/// [`GeometryError::NoConvergence`] after `max_iter` iterations.
pub fn bracketed<F>(
    mut f: F,
    a: f64,
    b: f64,
    x_tol: f64,
    f_tol: f64,
    max_iter: usize,
) -> Result<Root, GeometryError>
where
    F: FnMut(f64) -> (f64, f64),
{
    let (mut lo, mut hi) = (a.min(b), a.max(b));
    let (mut flo, _) = f(lo);
    let (fhi, _) = f(hi);
    if flo.abs() <= f_tol {
        return Ok(Root {
            x: lo,
            residual: flo,
            iterations: 0,
        });
    }
    if fhi.abs() <= f_tol {
        return Ok(Root {
            x: hi,
            residual: fhi,
            iterations: 0,
        });
    }
    if flo.signum() == fhi.signum() || !flo.is_finite() || !fhi.is_finite() {
        return Err(GeometryError::NotBracketed {
            a: lo,
            b: hi,
            fa: flo,
            fb: fhi,
        });
    }
    let mut x = 0.5 * (lo + hi);
    let mut fx = f64::NAN;
    // Width two iterations ago: Newton steps that do not halve the bracket over two
    // iterations (one-sided convergence) give way to a bisection.
    let mut widths = [hi - lo, hi - lo];
    for it in 1..=max_iter {
        let (v, d) = f(x);
        fx = v;
        if v.abs() <= f_tol || hi - lo <= x_tol {
            return Ok(Root {
                x,
                residual: v,
                iterations: it,
            });
        }
        if v.signum() == flo.signum() {
            lo = x;
            flo = v;
        } else {
            hi = x;
        }
        let width = hi - lo;
        let stalled = width > 0.5 * widths[0];
        widths = [widths[1], width];
        let newton = x - v / d;
        x = if !stalled && d != 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
    }
    Err(GeometryError::NoConvergence {
        hint: 0.5 * (a + b),
        last: x,
        residual: fx,
        iterations: max_iter,
    })
}

/// The largest value found by [`golden_max`] and where.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extremum {
    /// Where the largest value was seen.
    pub x: f64,
    /// The largest value seen.
    pub value: f64,
}

/// Golden-section search for the maximum of `f` on `[lo, hi]`, where `f` is unimodal (as about
/// a sampled local maximum). Returns the best point of every evaluation, the ends of the final
/// bracket included.
///
/// # Tolerance
///
/// Stops when the bracket is at most `x_tol` wide (units of `x`) or after `max_iter`
/// reductions by the golden ratio, whichever comes first; for a unimodal `f` the maximiser
/// then lies within the final bracket.
pub fn golden_max<F: Fn(f64) -> f64>(
    f: F,
    mut lo: f64,
    mut hi: f64,
    x_tol: f64,
    max_iter: usize,
) -> Extremum {
    const R: f64 = 0.618_033_988_749_894_8;
    let mut x1 = hi - R * (hi - lo);
    let mut x2 = lo + R * (hi - lo);
    let (mut f1, mut f2) = (f(x1), f(x2));
    let mut best = Extremum {
        x: f64::NAN,
        value: f64::NEG_INFINITY,
    };
    let mut see = |x: f64, v: f64| {
        if v > best.value {
            best = Extremum { x, value: v };
        }
    };
    see(x1, f1);
    see(x2, f2);
    for _ in 0..max_iter {
        if hi - lo <= x_tol {
            break;
        }
        if f1 < f2 {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + R * (hi - lo);
            f2 = f(x2);
            see(x2, f2);
        } else {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - R * (hi - lo);
            f1 = f(x1);
            see(x1, f1);
        }
    }
    see(lo, f(lo));
    see(hi, f(hi));
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn newton_finds_sqrt2() {
        let r = newton(|x| (x * x - 2.0, 2.0 * x), 1.0, 1e-14, 1e-14, 1.0, 50).unwrap();
        assert!((r.x - 2f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn newton_reports_failure() {
        // x² + 1 has no real root.
        let e = newton(|x| (x * x + 1.0, 2.0 * x), 0.5, 1e-12, 1e-12, 1.0, 20).unwrap_err();
        assert!(matches!(
            e,
            GeometryError::NoConvergence { iterations: 20, .. }
        ));
    }

    #[test]
    fn bracketed_accepts_a_root_on_the_end_within_f_tol() {
        // f(2) = -1e-15: rounding put the end root on the wrong side of zero.
        let r = bracketed(|x| (x - 2.0 - 1e-15, 1.0), 0.0, 2.0, 1e-15, 1e-11, 50).unwrap();
        assert_eq!((r.x, r.iterations), (2.0, 0));
        assert!(r.residual.abs() <= 1e-11);
        // Outside f_tol the same bracket is refused.
        assert!(bracketed(|x| (x - 2.5, 1.0), 0.0, 2.0, 1e-15, 1e-11, 50).is_err());
    }

    #[test]
    fn bracketed_survives_bad_derivative() {
        // cube root: derivative vanishes at the root.
        let r = bracketed(|x| (x * x * x, 3.0 * x * x), -1.0, 2.0, 1e-15, 0.0, 200).unwrap();
        assert!(r.x.abs() < 1e-15, "{r:?}");
        let e = bracketed(|x| (x * x + 1.0, 2.0 * x), -1.0, 1.0, 1e-12, 1e-12, 50).unwrap_err();
        assert!(matches!(e, GeometryError::NotBracketed { .. }));
    }

    #[test]
    fn golden_max_finds_the_closed_form_maximum() {
        // sin on [0, π]: maximum 1 at π/2; x − x² on [0, 1]: 1/4 at 1/2.
        let m = golden_max(f64::sin, 0.0, std::f64::consts::PI, 1e-12, 200);
        assert!((m.x - std::f64::consts::FRAC_PI_2).abs() < 1e-6 && (m.value - 1.0).abs() < 1e-15);
        let m = golden_max(|x| x - x * x, 0.0, 1.0, 1e-12, 200);
        assert!((m.x - 0.5).abs() < 1e-6 && (m.value - 0.25).abs() < 1e-15);
        // A maximum on the end of the interval is found there.
        let m = golden_max(|x| x, 0.0, 1.0, 1e-12, 200);
        assert_eq!(m.x, 1.0);
        // The iteration cap bounds the work: 10 reductions leave a bracket of 0.618^10.
        let m = golden_max(|x| -(x - 0.3).powi(2), 0.0, 1.0, 0.0, 10);
        assert!((m.x - 0.3).abs() < 0.618f64.powi(10));
    }
}
