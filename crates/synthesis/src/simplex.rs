//! Nelder–Mead minimisation, the one copy both optimisers use ([`crate::optimise`] for one input
//! curve, `hvvt_kinematics::pair_optimise` for the cam and eccentric flanks together).
//!
//! Written here rather than taken from a crate: both searches stop on their own test of the
//! simplex (a relative spread and an iteration cap for one; an absolute spread, or every vertex
//! but the best refused once an evaluation budget is spent, for the other), which `stop` below
//! expresses in one closure, and the method is about a hundred lines. The two searches had a
//! copy each until they shared this one, unchanged step for step (their pinned results hold).
//!
//! The coefficients are Gao & Han's adaptive ones (2012), `α = 1`, `β = 1 + 2/n`,
//! `γ = 0.75 − 1/(2n)`, `δ = 1 − 1/max(n, 2)`, which keep the method from stalling in more than
//! a few dimensions (the pair search has 14).

/// What a run ends with.
#[derive(Clone, Debug, PartialEq)]
pub struct Minimum {
    /// The best vertex.
    pub x: Vec<f64>,
    /// The objective there.
    pub f: f64,
    /// Completed iterations (each one reflection and what follows it).
    pub iterations: usize,
    /// The simplex's values at the stop, best first.
    pub values: Vec<f64>,
}

/// Minimises `f` from `x0` with an axis-aligned initial simplex (vertex `i + 1` is `x0` moved by
/// `edges[i]` along axis `i`) until `stop(iterations, values)` says so.
///
/// `stop` sees the completed iterations and the simplex's values sorted best first, before
/// every iteration (so it also sees the initial simplex, at 0); it decides convergence and
/// budgets, and may report progress. The method never stops on its own: a `stop` that never
/// returns `true` runs forever, so every caller bounds the iterations or the evaluations.
///
/// # Panics
///
/// If `edges` and `x0` differ in length or are empty.
pub fn minimise(
    f: &mut dyn FnMut(&[f64]) -> f64,
    x0: &[f64],
    edges: &[f64],
    stop: &mut dyn FnMut(usize, &[f64]) -> bool,
) -> Minimum {
    let n = x0.len();
    assert!(n > 0 && edges.len() == n, "one edge per variable");
    let nf = n as f64;
    let (alpha, beta, gamma, delta) = (
        1.0,
        1.0 + 2.0 / nf,
        0.75 - 1.0 / (2.0 * nf),
        1.0 - 1.0 / nf.max(2.0),
    );
    let mut simplex: Vec<(Vec<f64>, f64)> = Vec::with_capacity(n + 1);
    simplex.push((x0.to_vec(), f(x0)));
    for (i, e) in edges.iter().enumerate() {
        let mut x = x0.to_vec();
        x[i] += e;
        let fx = f(&x);
        simplex.push((x, fx));
    }
    let point = |c: &[f64], d: &[f64], t: f64| -> Vec<f64> {
        c.iter().zip(d).map(|(ci, di)| ci + t * (di - ci)).collect()
    };
    let mut iterations = 0usize;
    loop {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        let values: Vec<f64> = simplex.iter().map(|v| v.1).collect();
        if stop(iterations, &values) {
            let (x, fx) = simplex.swap_remove(0);
            return Minimum {
                x,
                f: fx,
                iterations,
                values,
            };
        }
        iterations += 1;
        // Centroid of all but the worst.
        let mut c = vec![0.0; n];
        for (x, _) in &simplex[..n] {
            for (ci, xi) in c.iter_mut().zip(x) {
                *ci += xi / nf;
            }
        }
        let worst = simplex[n].0.clone();
        let fw = simplex[n].1;
        let xr = point(&c, &worst, -alpha);
        let fr = f(&xr);
        if fr < simplex[0].1 {
            let xe = point(&c, &worst, -alpha * beta);
            let fe = f(&xe);
            simplex[n] = if fe < fr { (xe, fe) } else { (xr, fr) };
            continue;
        }
        if fr < simplex[n - 1].1 {
            simplex[n] = (xr, fr);
            continue;
        }
        // Contraction: outside if the reflection beats the worst, else inside.
        let (xc, fc) = if fr < fw {
            let xc = point(&c, &xr, gamma);
            let fc = f(&xc);
            (xc, fc)
        } else {
            let xc = point(&c, &worst, gamma);
            let fc = f(&xc);
            (xc, fc)
        };
        if fc < fr.min(fw) {
            simplex[n] = (xc, fc);
            continue;
        }
        // Shrink toward the best.
        let best = simplex[0].0.clone();
        for v in simplex.iter_mut().skip(1) {
            let x = point(&best, &v.0, delta);
            let fx = f(&x);
            *v = (x, fx);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_minimum_of_a_quadratic_to_its_tolerance() {
        // Closed form: the minimum is 0 at (1, −2) (positive definite: 4·10 − 0.25 > 0).
        let mut calls = 0;
        let mut f = |x: &[f64]| {
            calls += 1;
            (x[0] - 1.0).powi(2) + 10.0 * (x[1] + 2.0).powi(2) + 0.5 * (x[0] - 1.0) * (x[1] + 2.0)
        };
        let r = minimise(&mut f, &[0.0, 0.0], &[0.5, 0.5], &mut |_, v| {
            v[v.len() - 1] - v[0] <= 1e-12
        });
        assert!(r.f < 1e-10, "{}", r.f);
        assert!(
            (r.x[0] - 1.0).abs() < 1e-4 && (r.x[1] + 2.0).abs() < 1e-4,
            "{:?}",
            r.x
        );
        assert_eq!(r.values[0], r.f);
        assert!(r.values.windows(2).all(|w| w[0] <= w[1]));
        assert!(calls < 2000);
    }

    #[test]
    fn finds_rosenbrocks_minimum_in_four_dimensions() {
        // Closed form: Σ 100 (x_{i+1} − x_i²)² + (1 − x_i)², minimum 0 at (1, 1, 1, 1); the
        // adaptive coefficients are what let the method get there in 4-D.
        let mut f = |x: &[f64]| {
            x.windows(2)
                .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
                .sum::<f64>()
        };
        let r = minimise(&mut f, &[-1.2, 1.0, -1.2, 1.0], &[0.5; 4], &mut |it, v| {
            v[4] - v[0] <= 1e-16 || it >= 20_000
        });
        assert!(r.iterations < 20_000, "did not converge: {}", r.iterations);
        assert!(r.f < 1e-10, "{}", r.f);
        for xi in &r.x {
            assert!((xi - 1.0).abs() < 1e-4, "{:?}", r.x);
        }
    }

    #[test]
    fn stop_sees_every_iteration_and_its_count_is_the_one_returned() {
        let mut seen = Vec::new();
        let mut f = |x: &[f64]| x[0] * x[0];
        let r = minimise(&mut f, &[3.0], &[1.0], &mut |it, v| {
            seen.push(it);
            assert_eq!(v.len(), 2);
            it == 7
        });
        assert_eq!(seen, (0..=7).collect::<Vec<_>>());
        assert_eq!(r.iterations, 7);
    }
}
