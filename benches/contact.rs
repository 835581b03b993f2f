//! Speed of the forward contact solve and of a whole phase sweep, on the reference design.
//!
//! `cargo bench --features bench --bench contact`. Figures go in the closing notes, never in tests.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use hvvt::spec::Loaded;
use hvvt_kinematics::{Mechanism, Run, RunOptions};
use std::hint::black_box;
use std::path::Path;

fn reference() -> (hvvt_synthesis::Design, Mechanism) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("profiles/opening-duration.toml");
    let loaded = Loaded::read(&path).expect("reference spec");
    let design = loaded.synthesize().expect("reference synthesises");
    let mech = Mechanism::from_design(&design);
    (design, mech)
}

fn contact(c: &mut Criterion) {
    let (design, mech) = reference();
    // One revolution at 0.1° with continuation, as the simulation does it: 3600 solves.
    let mut g = c.benchmark_group("contact_solve");
    g.throughput(Throughput::Elements(3600));
    g.bench_function("revolution_0.1deg_phase100", |b| {
        let phase = 100f64.to_radians();
        b.iter(|| {
            let mut hint = mech.reference_hint();
            let mut acc = 0.0;
            for k in 0..3600 {
                let theta = k as f64 * std::f64::consts::TAU / 3600.0;
                acc += mech
                    .solve(black_box(theta), phase, &mut hint)
                    .expect("solve")
                    .contact
                    .lift;
            }
            acc
        })
    });
    g.finish();
    // 81 phases at 1° × 0.1° cam (`hvvt simulate --phase 60:140:1`; wider than the usable range
    // 85°..120°, kept at 81 runs so the figure compares with earlier measurements).
    let mut g = c.benchmark_group("phase_sweep");
    g.sample_size(10);
    let opts = RunOptions {
        event: design.event_window(),
        ..RunOptions::default()
    };
    g.bench_function("simulate_60_140_1deg", |b| {
        b.iter_batched(
            || (),
            |_| {
                (60..=140)
                    .map(|p| {
                        Run::simulate(&mech, f64::from(p).to_radians(), &opts)
                            .expect("run")
                            .summary
                            .max_lift
                    })
                    .sum::<f64>()
            },
            BatchSize::SmallInput,
        )
    });
    g.bench_function("synthesize_reference", |b| {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("profiles/opening-duration.toml");
        let loaded = Loaded::read(&path).expect("reference spec");
        b.iter(|| {
            loaded
                .synthesize()
                .expect("synth")
                .layout
                .eccentric
                .max_lift
        })
    });
    g.finish();
}

criterion_group!(benches, contact);
criterion_main!(benches);
