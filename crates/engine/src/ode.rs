//! The Dormand–Prince 5(4) integrator with error control (Dormand & Prince 1980; Hairer,
//! Nørsett & Wanner, *Solving ODEs I*, §II.4–5): the fifth-order solution is kept, the
//! embedded fourth-order one estimates the local error, and the step follows the usual
//! controller `h·min(5, max(0.2, 0.9·err^(−1/5)))`.
//!
//! Written here rather than taken from `ode_solvers`: its current release builds on nalgebra
//! 0.34 while the workspace is on 0.33 (a second nalgebra in every cold build), and the cycle
//! needs a fallible right-hand side (a state may leave the property fits) and a callback per
//! accepted step for the traces, which its `System` trait does not give.

use crate::EngineError;

const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// Fifth-order weights minus the embedded fourth-order ones.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Step-size control: relative tolerance, per-component scales and a bound on the work.
#[derive(Clone, Debug, PartialEq)]
pub struct Control {
    /// Relative tolerance of the local error per step.
    pub rtol: f64,
    /// Each component's scale: its error is measured against `rtol·max(|y|, scale)`.
    pub scale: Vec<f64>,
    /// Largest step, in the units of x.
    pub max_step: f64,
    /// Most steps (accepted and rejected) one call may take.
    pub max_steps: usize,
}

/// Integrates `y' = f(x, y)` from `x0` to `x1` in place, calling `each(x, y)` after every
/// accepted step; returns the number of steps taken.
///
/// # Tolerance
///
/// Each accepted step's local error estimate is at most `rtol·max(|yᵢ|, scaleᵢ)` in every
/// component; the global error is not bounded by it but follows it (the cycle's convergence
/// tests measure how).
///
/// # Errors
///
/// What `f` returns, or [`EngineError::Integration`] when the step underflows or the work
/// bound is reached.
pub fn integrate<F, G>(
    f: &mut F,
    x0: f64,
    x1: f64,
    y: &mut [f64],
    ctl: &Control,
    each: &mut G,
) -> Result<usize, EngineError>
where
    F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), EngineError>,
    G: FnMut(f64, &[f64]),
{
    let n = y.len();
    let mut k = vec![vec![0.0; n]; 7];
    let mut tmp = vec![0.0; n];
    let mut x = x0;
    let mut h = ctl.max_step.min((x1 - x0).abs()).max(1e-12);
    f(x, y, &mut k[0])?;
    let mut steps = 0;
    while x < x1 {
        if steps >= ctl.max_steps {
            return Err(EngineError::Integration {
                crank_deg: x,
                reason: format!(
                    "more than {} steps for the tolerance {:.1e}",
                    ctl.max_steps, ctl.rtol
                ),
            });
        }
        steps += 1;
        // A step that would leave less than a rounding error to the end takes the end.
        let last = x + h >= x1 - 1e-9 * (1.0 + x1.abs());
        if last {
            h = x1 - x;
        }
        for s in 1..7 {
            for i in 0..n {
                let mut acc = y[i];
                for (j, kj) in k.iter().enumerate().take(s) {
                    acc += h * A[s][j] * kj[i];
                }
                tmp[i] = acc;
            }
            f(x + C[s] * h, &tmp, &mut k[s])?;
        }
        // tmp holds the fifth-order solution (stage 7 is evaluated there: FSAL).
        let mut err: f64 = 0.0;
        for i in 0..n {
            let mut e = 0.0;
            for (s, ks) in k.iter().enumerate() {
                e += E[s] * ks[i];
            }
            let sc = ctl.rtol * y[i].abs().max(tmp[i].abs()).max(ctl.scale[i]);
            err = err.max((h * e).abs() / sc);
        }
        if !err.is_finite() {
            err = 1e10;
        }
        if err <= 1.0 {
            x = if last { x1 } else { x + h };
            y.copy_from_slice(&tmp);
            k.swap(0, 6);
            each(x, y);
        }
        if x >= x1 {
            break;
        }
        let fac = if err == 0.0 {
            5.0
        } else {
            (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
        };
        h = (h * fac).min(ctl.max_step);
        if h < 1e-12 * (1.0 + x.abs()) {
            return Err(EngineError::Integration {
                crank_deg: x,
                reason: format!("step size underflow at the tolerance {:.1e}", ctl.rtol),
            });
        }
    }
    Ok(steps)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y' = −y·cos x has y = exp(−sin x): the global error follows the tolerance (order 5).
    #[test]
    fn closed_form_and_order() {
        let mut errs = Vec::new();
        for rtol in [1e-5, 1e-8] {
            let ctl = Control {
                rtol,
                scale: vec![1.0],
                max_step: 1.0,
                max_steps: 100_000,
            };
            let mut y = [1.0];
            let mut f = |x: f64, y: &[f64], d: &mut [f64]| {
                d[0] = -y[0] * x.cos();
                Ok(())
            };
            integrate(&mut f, 0.0, 10.0, &mut y, &ctl, &mut |_, _| {}).expect("runs");
            errs.push((y[0] - (-(10.0f64).sin()).exp()).abs());
        }
        assert!(errs[0] < 1e-4, "{errs:?}");
        assert!(errs[1] < 1e-7, "{errs:?}");
        assert!(errs[1] < errs[0] / 100.0);
    }

    /// An interval whose end a step reaches only to within rounding: the integration ends
    /// there instead of reporting a step-size underflow (seen on a cycle cut at 503°).
    #[test]
    fn ends_on_an_end_reached_within_rounding() {
        let ctl = Control {
            rtol: 1e-7,
            scale: vec![1.0],
            max_step: 2.0,
            max_steps: 100_000,
        };
        let mut f = |_: f64, _: &[f64], d: &mut [f64]| {
            d[0] = 1.0;
            Ok(())
        };
        // Steps of 2° land exactly on 503, a rounding error short of the end.
        for (a, b) in [(345.0, 503.0 + 1e-11), (0.0, 0.3), (395.0, 503.0 + 1e-13)] {
            let mut y = [0.0];
            integrate(&mut f, a, b, &mut y, &ctl, &mut |_, _| {}).expect("ends");
            assert!((y[0] - (b - a)).abs() < 1e-9);
        }
    }
}
