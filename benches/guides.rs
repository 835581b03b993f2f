//! Speed of the forward contact solve for each guide choice (issue 13): G = P1 (the reference
//! HVVT and UniValve), G = P2 (the HVVT and the UpValve-type profiles) and the separate gate
//! roller (the VALVETRONIC-type profile, 3 × 3 Newton system).
//!
//! `cargo bench --features bench --bench guides`. Figures go in the closing notes, never in tests.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use hvvt::spec::Loaded;
use hvvt_kinematics::Mechanism;
use std::hint::black_box;
use std::path::Path;

fn mechanism(name: &str) -> Mechanism {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("profiles")
        .join(name);
    let loaded = Loaded::read(&path).expect("profile");
    Mechanism::from_design(&loaded.synthesize().expect("profile synthesises"))
}

fn guides(c: &mut Criterion) {
    // One revolution at 0.1° with continuation, as a run does it: 3600 positions.
    let mut g = c.benchmark_group("forward_solve_by_guide");
    g.throughput(Throughput::Elements(3600));
    for (label, name, phase_deg) in [
        ("g_on_p1_hvvt", "opening-duration.toml", 100.0),
        ("g_on_p1_static", "univalve.toml", 40.0),
        ("g_on_p2_hvvt", "hvvt-upvalve.toml", 100.0),
        ("g_on_p2_static", "upvalve.toml", 40.0),
        ("gate_roller_static", "valvetronic-type.toml", 40.0),
    ] {
        let mech = mechanism(name);
        let phase = f64::to_radians(phase_deg);
        g.bench_function(label, |b| {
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
    }
    g.finish();
}

criterion_group!(benches, guides);
criterion_main!(benches);
