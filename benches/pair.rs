//! Speed of one candidate evaluation of the pair optimiser (`hvvt optimise --pair`) on
//! profiles/lift-reduction.toml: both pitch curves synthesised, 66 phases (75°..140° at 1°, the
//! search's grid) simulated (run and pressure-angle sweep) at the search's cam step (0.1°, the
//! spec's, since the search judges the seat steps at the grid it reports on) and at the coarser
//! 0.25° the search used before, every constraint taken.
//!
//! `cargo bench --features bench --bench pair`. Figures go in the closing notes, never in tests.

use criterion::{criterion_group, criterion_main, Criterion};
use hvvt::spec::Loaded;
use hvvt_kinematics::pair_optimise::PairProblem;
use hvvt_kinematics::RunOptions;
use std::hint::black_box;
use std::path::Path;

fn problem(step_deg: f64) -> PairProblem {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("profiles/lift-reduction.toml");
    let loaded = Loaded::read(&path).expect("lift-reduction spec");
    let design = loaded.synthesize().expect("lift-reduction synthesises");
    let phases: Vec<f64> = (0..=65).map(|k| 75.0 + k as f64).collect();
    PairProblem::new(
        design,
        loaded.spec.synthesis.step.to_radians(),
        phases,
        RunOptions {
            step: step_deg.to_radians(),
            threshold: 0.3,
            event: None,
        },
        loaded.limits(),
    )
}

fn bench(c: &mut Criterion) {
    for step in [0.25, 0.1] {
        let p = problem(step);
        let shape = p.start();
        let mut g = c.benchmark_group("pair");
        g.sample_size(10);
        g.bench_function(format!("evaluate 66 phases at {step} deg"), |b| {
            b.iter(|| black_box(p.evaluate(black_box(&shape)).expect("evaluates")))
        });
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
