//! A measured valve lift against the simulated one: the angle offset and lift scale that fit
//! the measurement best (least squares), the lift loss at the maximum, the timing shift at
//! each threshold, and the RMS and largest difference after alignment.
//!
//! Model: `m(x) ≈ s·f(x − δ)`, with `f` the simulated lift as a periodic C2 cubic spline over
//! the 720° cycle (crank degrees on the cam's zero, as [`crate::lift_table`]), `x` the measured
//! crank angle, `δ` the offset (positive: the measurement is late) and `s` the lift scale.
//! For a fixed `δ` the best `s` is closed form; `δ` is first bracketed by a scan of the whole
//! cycle at 1 degCA (cross-correlation with the scale eliminated), then refined by
//! Gauss–Newton on `(δ, s)` with the spline's exact derivative.

use crate::{KinematicsError, Run};
use hvvt_geometry::{CubicSpline, Ends};

/// Fewest measured points accepted.
pub const MIN_POINTS: usize = 8;

/// A measured lift curve: crank angles (degrees, increasing) and lifts (mm).
#[derive(Clone, Debug, PartialEq)]
pub struct MeasuredLift {
    /// Crank angles, degrees, strictly increasing, spanning less than 720°.
    pub crank_deg: Vec<f64>,
    /// Lift at each, mm.
    pub lift: Vec<f64>,
}

/// Opening and closing of the main event at one threshold: simulated, measured (in the
/// measurement's own angles) and their shifts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimingShift {
    /// The threshold, mm.
    pub threshold: f64,
    /// Simulated opening and closing, degCA; `None` when not crossed.
    pub simulated: Option<(f64, f64)>,
    /// Measured opening and closing, degCA; `None` when the measurement does not cross the
    /// threshold on both flanks.
    pub measured: Option<(f64, f64)>,
}

impl TimingShift {
    /// Measured minus simulated opening and closing, degCA (positive: the measured valve
    /// opens or closes later), as measured (the offset included).
    pub fn shift(&self) -> Option<(f64, f64)> {
        let (s, m) = (self.simulated?, self.measured?);
        // The measurement's angles may sit a whole cycle off the simulation's [0, 720).
        let wrap = |d: f64| (d + 360.0).rem_euclid(720.0) - 360.0;
        Some((wrap(m.0 - s.0), wrap(m.1 - s.1)))
    }
}

/// The comparison of a measured lift with a run.
#[derive(Clone, Debug, PartialEq)]
pub struct MeasuredComparison {
    /// Angle offset δ, degCA: the measurement is the simulation moved later by δ.
    pub offset_deg: f64,
    /// Lift scale s of the fit.
    pub scale: f64,
    /// Simulated maximum lift, mm (largest sample of the run).
    pub simulated_max: f64,
    /// Lift loss at the maximum from the fit, mm: `(1 − s)·simulated_max`.
    pub lift_loss: f64,
    /// Largest measured sample, mm (the raw peak; its difference to `simulated_max` includes
    /// the sampling of the measurement).
    pub measured_max: f64,
    /// Timing at each threshold asked for.
    pub timings: Vec<TimingShift>,
    /// RMS of measured − simulated after alignment (`m(x) − f(x − δ)`, the scale not
    /// applied: the lift loss is part of the difference), mm.
    pub rms: f64,
    /// Largest |measured − simulated| after alignment, mm, and the simulation's crank angle
    /// where it is.
    pub max_difference: (f64, f64),
    /// The aligned curves: simulation crank angle `x − δ`, measured lift, simulated lift.
    pub aligned: Vec<(f64, f64, f64)>,
    /// Gauss–Newton iterations of the refinement.
    pub iterations: usize,
}

/// Compares `measured` with `run` at `thresholds` (mm).
///
/// # Tolerance
///
/// The refinement stops when its step in δ is below `tolerance_deg` (degCA) and the step in
/// s below `tolerance_deg / 720`; the iteration converges quadratically on a measurement the
/// model fits exactly, so δ and s are then within that tolerance of the truth (the test
/// recovers a known shift and scale to 1e-6 degCA and 1e-6 mm).
///
/// # Errors
///
/// Fewer than [`MIN_POINTS`], non-finite or non-increasing angles, a span of 720° or more,
/// a measurement with no lift, a tolerance that is not positive, or no convergence in 50
/// iterations ([`KinematicsError::Option`]).
pub fn compare_measured(
    run: &Run,
    measured: &MeasuredLift,
    thresholds: &[f64],
    tolerance_deg: f64,
) -> Result<MeasuredComparison, KinematicsError> {
    let bad = |reason: String| KinematicsError::Option {
        field: "measured",
        reason,
    };
    let (x, m) = (&measured.crank_deg, &measured.lift);
    if x.len() != m.len() || x.len() < MIN_POINTS {
        return Err(bad(format!(
            "{} points: at least {MIN_POINTS} are needed",
            x.len().min(m.len())
        )));
    }
    if x.iter().chain(m).any(|v| !v.is_finite()) {
        return Err(bad("a value is not a finite number".into()));
    }
    if let Some(i) = (1..x.len()).find(|&i| !(x[i] > x[i - 1])) {
        return Err(bad(format!(
            "angles do not increase at point {} ({} after {})",
            i + 1,
            x[i],
            x[i - 1]
        )));
    }
    if x[x.len() - 1] - x[0] >= 720.0 {
        return Err(bad(
            "the angles span a whole cycle (720 degCA) or more".into()
        ));
    }
    if !(tolerance_deg > 0.0) {
        return Err(bad("the alignment tolerance must be positive".into()));
    }
    let crank: Vec<f64> = run.cam_angle.iter().map(|c| 2.0 * c.to_degrees()).collect();
    let f = CubicSpline::new(&crank, &run.lift, Ends::Periodic(720.0)).map_err(|e| {
        KinematicsError::Geometry {
            what: "simulated lift spline",
            source: e,
        }
    })?;
    let mm: f64 = m.iter().map(|v| v * v).sum();
    if !(mm > 0.0) {
        return Err(bad("the measured lift is zero everywhere".into()));
    }
    // For a given δ: best scale and residual sum of squares.
    let fit = |d: f64| {
        let (mut mf, mut ff) = (0.0, 0.0);
        for (xi, mi) in x.iter().zip(m) {
            let fi = f.value(xi - d);
            mf += mi * fi;
            ff += fi * fi;
        }
        let s = if ff > 0.0 { mf / ff } else { 0.0 };
        (s, mm - s * mf)
    };
    let mut best = (0.0, f64::INFINITY);
    for k in 0..720 {
        let d = k as f64 - 360.0;
        let (_, sse) = fit(d);
        if sse < best.1 {
            best = (d, sse);
        }
    }
    let mut d = best.0;
    let mut s = fit(d).0;
    let mut iterations = 0;
    loop {
        iterations += 1;
        if iterations > 50 {
            return Err(bad(format!(
                "the alignment did not converge within 50 iterations (δ = {d} degCA)"
            )));
        }
        // r = m − s·f(x − δ); ∂r/∂δ = s·f′, ∂r/∂s = −f.
        let (mut a11, mut a12, mut a22, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for (xi, mi) in x.iter().zip(m) {
            let (fv, fd) = f.value_d1(xi - d);
            let r = mi - s * fv;
            let (j1, j2) = (s * fd, -fv);
            a11 += j1 * j1;
            a12 += j1 * j2;
            a22 += j2 * j2;
            b1 -= j1 * r;
            b2 -= j2 * r;
        }
        let det = a11 * a22 - a12 * a12;
        if !(det.abs() > 0.0) {
            return Err(bad(
                "the measurement does not determine an offset (flat lift)".into(),
            ));
        }
        let dd = (b1 * a22 - a12 * b2) / det;
        let ds = (a11 * b2 - a12 * b1) / det;
        // Damped: the scan put δ within 1 degCA of the best; a step past that is cut back.
        let dd = dd.clamp(-1.0, 1.0);
        d += dd;
        s += ds;
        if dd.abs() < tolerance_deg && ds.abs() < tolerance_deg / 720.0 {
            break;
        }
    }
    let simulated_max = run.lift.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let measured_max = m.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut aligned = Vec::with_capacity(x.len());
    let (mut sq, mut worst) = (0.0, (0.0f64, 0.0));
    for (xi, mi) in x.iter().zip(m) {
        let a = xi - d;
        let fi = f.value(a);
        let diff = mi - fi;
        sq += diff * diff;
        if diff.abs() > worst.0 {
            worst = (diff.abs(), a);
        }
        aligned.push((a, *mi, fi));
    }
    let timings = thresholds
        .iter()
        .map(|&t| TimingShift {
            threshold: t,
            simulated: crossings(&crank, &run.lift, t, true),
            measured: crossings(x, m, t, false),
        })
        .collect();
    Ok(MeasuredComparison {
        offset_deg: d,
        scale: s,
        simulated_max,
        lift_loss: (1.0 - s) * simulated_max,
        measured_max,
        timings,
        rms: (sq / x.len() as f64).sqrt(),
        max_difference: worst,
        aligned,
        iterations,
    })
}

/// Opening and closing of the event around the largest sample at threshold `t`: the rising
/// and falling crossings nearest to it, linear between the bracketing samples. On a periodic
/// curve (the run, 720° per cycle) the search wraps and the closing is unwrapped past the
/// opening.
fn crossings(x: &[f64], v: &[f64], t: f64, periodic: bool) -> Option<(f64, f64)> {
    let n = v.len();
    let peak = (0..n).max_by(|&a, &b| v[a].total_cmp(&v[b]))?;
    if !(v[peak] > t) {
        return None;
    }
    let idx = |i: isize| -> Option<usize> {
        if periodic {
            Some(i.rem_euclid(n as isize) as usize)
        } else if i >= 0 && (i as usize) < n {
            Some(i as usize)
        } else {
            None
        }
    };
    let ang = |i: isize| -> f64 {
        // Unwrapped angle of sample i on the periodic cycle.
        let k = i.div_euclid(n as isize) as f64;
        x[i.rem_euclid(n as isize) as usize] + 720.0 * k
    };
    let mut i = peak as isize;
    let open = loop {
        let (a, b) = (idx(i - 1)?, idx(i)?);
        if v[a] <= t {
            let (xa, xb) = (ang(i - 1), ang(i));
            break xa + (t - v[a]) / (v[b] - v[a]) * (xb - xa);
        }
        i -= 1;
        if (peak as isize - i) as usize > n {
            return None;
        }
    };
    let mut j = peak as isize;
    let close = loop {
        let (a, b) = (idx(j)?, idx(j + 1)?);
        if v[b] <= t {
            let (xa, xb) = (ang(j), ang(j + 1));
            break xa + (v[a] - t) / (v[a] - v[b]) * (xb - xa);
        }
        j += 1;
        if (j - peak as isize) as usize > n {
            return None;
        }
    };
    // On the cycle, report the opening in [0, 720).
    if periodic {
        let o = open.rem_euclid(720.0);
        Some((o, close + (o - open)))
    } else {
        Some((open, close))
    }
}
