//! Many operating points at once (e.g. one per phase of a variable valve train), each
//! computed on its own (no warm start: a point's result never depends on the others), on
//! rayon; and the window of a quantity along the sweep.

use crate::cycle::{CycleResult, Engine, Solver};
use crate::load::{solve_load, Load};
use crate::EngineError;
use rayon::prelude::*;

/// One operating point of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct OperatingPoint {
    /// The sweep's label of the point (e.g. the phase, degrees).
    pub label: f64,
    /// The intake plenum pressure used (found by the load solve when one was asked), Pa.
    pub intake_pressure: f64,
    /// Periodic cycles evaluated for this point (one without a load target).
    pub evaluations: usize,
    /// The periodic cycle.
    pub cycle: CycleResult,
}

/// Runs every `(label, engine)` with `solver`, meeting `load` (target, intake pressure
/// range in Pa, tolerance in Pa) when given; points in parallel on up to `threads` threads.
///
/// # Errors
///
/// The first failing point's error (in label order), with its label.
pub fn run_all(
    points: &[(f64, Engine)],
    solver: &Solver,
    load: Option<(Load, [f64; 2], f64)>,
    threads: usize,
) -> Result<Vec<OperatingPoint>, (f64, EngineError)> {
    let one = |(label, e): &(f64, Engine)| -> Result<OperatingPoint, (f64, EngineError)> {
        let out = match load {
            Some((l, range, tol)) => solve_load(e, solver, l, range, tol).map(|r| OperatingPoint {
                label: *label,
                intake_pressure: r.intake_pressure,
                evaluations: r.evaluations,
                cycle: r.cycle,
            }),
            None => e.run(solver).map(|c| OperatingPoint {
                label: *label,
                intake_pressure: e.intake_plenum.pressure,
                evaluations: 1,
                cycle: c,
            }),
        };
        out.map_err(|err| (*label, err))
    };
    // Work-stealing on a pool of `threads` (the other sweeps' crate, rayon): results in the
    // order of `points`, each point independent of the others.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.clamp(1, points.len().max(1)))
        .build();
    // Every result kept in order, then the first error in label order (rayon's own Result
    // collect would return whichever error a thread met first).
    let all: Vec<Result<OperatingPoint, (f64, EngineError)>> = match pool {
        Ok(pool) => pool.install(|| points.par_iter().map(one).collect()),
        Err(_) => points.iter().map(one).collect(),
    };
    all.into_iter().collect()
}

/// The window of a quantity along a sweep: from the label where it crosses `from` next to
/// its largest value (on either side; linear between points) to the label of that largest
/// value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Window {
    /// Label where the quantity crosses `from` nearest to its largest value (`None` when it
    /// stays above `from` or never reaches it).
    pub from_label: Option<f64>,
    /// Label of the largest value.
    pub max_label: f64,
    /// The largest value.
    pub max_value: f64,
}

impl Window {
    /// Width of the window, in the label's units (`None` without a crossing).
    pub fn width(&self) -> Option<f64> {
        self.from_label.map(|f| (self.max_label - f).abs())
    }
}

/// The [`Window`] of `values` (one per `labels`, labels increasing) from `from`.
pub fn window(labels: &[f64], values: &[f64], from: f64) -> Option<Window> {
    if labels.is_empty() || labels.len() != values.len() {
        return None;
    }
    let (mut imax, mut vmax) = (0, f64::NEG_INFINITY);
    for (i, &v) in values.iter().enumerate() {
        if v > vmax {
            vmax = v;
            imax = i;
        }
    }
    let cross = |i: usize, j: usize| {
        let t = (from - values[i]) / (values[j] - values[i]);
        labels[i] + t * (labels[j] - labels[i])
    };
    // Walk away from the maximum on each side to the first point below `from`.
    let right = (imax + 1..values.len())
        .find(|&j| values[j] < from)
        .map(|j| cross(j - 1, j));
    let left = (0..imax)
        .rev()
        .find(|&j| values[j] < from)
        .map(|j| cross(j + 1, j));
    let from_label = match (left, right) {
        (Some(l), Some(r)) => Some(if labels[imax] - l <= r - labels[imax] {
            l
        } else {
            r
        }),
        (l, r) => l.or(r),
    };
    Some(Window {
        from_label: if vmax >= from { from_label } else { None },
        max_label: labels[imax],
        max_value: vmax,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_interpolates_the_crossing() {
        let w = window(&[0.0, 10.0, 20.0, 30.0], &[0.05, 0.10, 0.30, 0.25], 0.12).expect("some");
        assert!((w.from_label.expect("reached") - 11.0).abs() < 1e-12);
        assert_eq!((w.max_label, w.max_value), (20.0, 0.30));
        assert!((w.width().expect("some") - 9.0).abs() < 1e-12);
        // Falling with the label (the exhaust profile): the crossing after the maximum.
        let w = window(&[34.0, 38.0, 82.0, 86.0], &[0.44, 0.45, 0.14, 0.10], 0.12).expect("some");
        assert!((w.from_label.expect("reached") - 84.0).abs() < 1e-12);
        assert!((w.width().expect("some") - 46.0).abs() < 1e-12);
        assert_eq!(
            window(&[0.0, 1.0], &[0.0, 0.1], 0.12).and_then(|w| w.from_label),
            None
        );
    }

    /// Points on threads give what each gives alone.
    #[test]
    fn sweep_equals_single_runs() {
        let e = crate::tests::research_engine();
        let mut e2 = e.clone();
        e2.intake_plenum.pressure = 0.7e5;
        let s = Solver::default();
        let pts = run_all(&[(1.0, e.clone()), (2.0, e2.clone())], &s, None, 2).expect("runs");
        assert_eq!(pts[0].cycle, e.run(&s).expect("runs"));
        assert_eq!(pts[1].cycle, e2.run(&s).expect("runs"));
        assert_eq!(pts[1].label, 2.0);
    }
}
