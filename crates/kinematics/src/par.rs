//! The sweeps' parallel map: every member of a sweep (a phase, a control angle, a speed) on
//! its own task, spread over the machine's cores by `rayon`'s work stealing.
//!
//! Each member is computed from its own inputs only (a run starts from the reference hint), so
//! a member's result is the same whichever thread computes it and whatever else runs; results
//! come back in the input's order. `RAYON_NUM_THREADS=1` runs the sweep on one core.

use rayon::prelude::*;

/// `f` over `items` in parallel, results in `items`' order; the error is the first in that
/// order (not whichever thread failed first), so a failing sweep reports the same member every
/// time.
///
/// # Errors
///
/// The first `Err` of `f` in `items`' order.
pub fn try_map<T, R, E, F>(items: &[T], f: F) -> Result<Vec<R>, E>
where
    T: Sync,
    R: Send,
    E: Send,
    F: Fn(&T) -> Result<R, E> + Sync,
{
    let all: Vec<Result<R, E>> = items.par_iter().map(&f).collect();
    all.into_iter().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_and_first_error_are_the_inputs() {
        let xs: Vec<u32> = (0..1000).collect();
        let ok: Result<Vec<u32>, u32> = try_map(&xs, |&x| Ok(x * 3));
        assert_eq!(ok, Ok(xs.iter().map(|x| x * 3).collect()));
        // Every multiple of 7 above 300 fails; the error is always the first of them.
        for _ in 0..20 {
            let r: Result<Vec<u32>, u32> =
                try_map(&xs, |&x| if x > 300 && x % 7 == 0 { Err(x) } else { Ok(x) });
            assert_eq!(r, Err(301));
        }
    }

    /// A family, its limit sweeps and its loads on one thread and on four give the same bits
    /// in the same order.
    #[test]
    fn sweeps_on_many_threads_equal_the_serial_ones() {
        use crate::{analysis, loads, simulate_family, Mechanism, RunOptions};
        let design = crate::loads::tests::reference_design();
        let mech = Mechanism::from_design(design);
        let phases: Vec<f64> = (0..12).map(|k| 60.0 + 7.5 * f64::from(k)).collect();
        let opts = RunOptions {
            step: 1f64.to_radians(),
            ..RunOptions::default()
        };
        let input = crate::loads::tests::reference_loads();
        let on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("pool");
            pool.install(|| {
                let runs = simulate_family(design, &mech, &phases, &opts).expect("runs");
                let sweeps = try_map(&phases, |&p| {
                    analysis::sweep(&mech, p.to_radians(), opts.step)
                })
                .expect("sweeps");
                let fam = loads::LoadsFamily::compute(
                    &mech,
                    &input,
                    &phases,
                    opts.step,
                    &[1000.0, 3000.0],
                )
                .expect("loads");
                (runs, format!("{sweeps:?}"), format!("{:?}", fam.summaries))
            })
        };
        let (serial, parallel) = (on(1), on(4));
        assert_eq!(serial.0.len(), phases.len());
        for (a, b) in serial.0.iter().zip(&parallel.0) {
            assert_eq!(a.summary.phase_deg, b.summary.phase_deg);
            let bits = |r: &crate::Run| -> Vec<u64> {
                r.lift
                    .iter()
                    .chain(&r.acceleration)
                    .map(|v| v.to_bits())
                    .collect()
            };
            assert_eq!(bits(a), bits(b));
        }
        assert_eq!(serial.1, parallel.1);
        assert_eq!(serial.2, parallel.2);
    }
}
