//! Speed of the valve-train dynamics (docs/dynamics.md) on the reference design with the
//! default [dynamics] parameters: one revolution of the model at 0.1° (3600 RK4 steps), one
//! periodic run with its accuracy check, and the 16 phases × 10 speeds map on two threads.
//!
//! `cargo bench --features bench --bench dynamics`. Figures go in the closing notes, never in tests.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use hvvt::spec::Loaded;
use hvvt_kinematics::dynamics::{
    integrate_revolution, simulate, Dynamics, DynamicsFamily, DynamicsInput,
};
use hvvt_kinematics::loads::Kinetostatics;
use hvvt_kinematics::Mechanism;
use std::hint::black_box;
use std::path::Path;

fn bench(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("profiles/opening-duration.toml");
    let loaded = Loaded::read(&path).expect("reference spec");
    let loads = loaded.loads().expect("loads").expect("[loads]");
    let mech = Mechanism::from_design(&loaded.synthesize().expect("synthesis"));
    let ks = Kinetostatics::new(&mech, &loads.input).expect("valid loads");
    let input = DynamicsInput::default();
    let dynamics = Dynamics::new(ks, input).expect("model");
    let at = dynamics.at(100f64.to_radians()).expect("phase model");
    let (exc, model) = (&at.excitation, &at.model);
    let mut g = c.benchmark_group("dynamics_run");
    g.throughput(Throughput::Elements(3600));
    g.bench_function("one_revolution_0.1deg_2500rpm", |b| {
        b.iter(|| {
            let mut s = model.rest_state();
            integrate_revolution(model, exc, black_box(2500.0), 1, &mut s);
            s[0]
        })
    });
    g.sample_size(20);
    g.bench_function("periodic_run_2500rpm", |b| {
        b.iter(|| {
            simulate(model, exc, black_box(2500.0), &input, 0.3)
                .expect("run")
                .summary
                .lift_loss
        })
    });
    g.finish();
    let phases: Vec<f64> = (0..16).map(|k| 65.0 + 5.0 * f64::from(k)).collect();
    let speeds: Vec<f64> = (1..=10).map(|k| 250.0 * f64::from(k)).collect();
    let mut g = c.benchmark_group("dynamics_map");
    g.sample_size(10);
    for threads in [1, 2] {
        g.bench_function(format!("16_phases_x_10_speeds_{threads}_threads"), |b| {
            b.iter(|| {
                DynamicsFamily::compute(&dynamics, &phases, &speeds, 0.3, threads)
                    .expect("map")
                    .runs
                    .len()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
