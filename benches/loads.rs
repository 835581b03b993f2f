//! Speed of the kinetostatic solve (docs/loads.md) on the reference design: the loads of one
//! position on top of the kinematic solve, a whole revolution, and a loads sweep of 16 phases ×
//! 10 speeds at 0.1° (one kinematic and one force solve per position; the speeds come from the
//! ω² split).
//!
//! `cargo bench --features bench --bench loads`. Figures go in the closing notes, never in tests.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use hvvt::spec::Loaded;
use hvvt_geometry::{Point, Vec2};
use hvvt_kinematics::loads::{
    Body, ContactWidths, Kinetostatics, LeverSpring, LoadsInput, LoadsRun, Materials, SpringCurve,
    ValveTrain,
};
use hvvt_kinematics::{Mechanism, State};
use std::hint::black_box;
use std::path::Path;

fn reference() -> Mechanism {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("profiles/opening-duration.toml");
    let loaded = Loaded::read(&path).expect("reference spec");
    let design = loaded.synthesize().expect("reference synthesises");
    Mechanism::from_design(&design)
}

/// The loads the kinematics crate's tests use for the reference (two lever springs).
fn loads() -> LoadsInput {
    let p2 = Point::new(22.0, 33.0);
    let toward_e = (Point::new(45.182219831, 26.788342918) - p2).normalize();
    LoadsInput {
        valve: ValveTrain {
            valve_mass: 0.045,
            retainer_mass: 0.008,
            keys_mass: 0.002,
            spring_mass: 0.045,
            spring: SpringCurve::Linear {
                preload: 250.0,
                rate: 30.0,
            },
            installed_length: Some(38.0),
            coil_bind_length: Some(26.0),
        },
        rocker: Body {
            mass: 0.05,
            centroid: Point::new(22.0, 6.0),
            inertia: 10.0,
        },
        lever: Body {
            mass: 0.12,
            centroid: Point::new(22.0, 36.0),
            inertia: 25.0,
        },
        lever_springs: vec![
            LeverSpring::Linear {
                lever_point: Point::new(22.0, 53.0),
                head_point: Point::new(52.0, 53.0),
                preload: 150.0,
                rate: 10.0,
            },
            LeverSpring::Linear {
                lever_point: p2,
                head_point: p2 + toward_e * 40.0,
                preload: -200.0,
                rate: 8.0,
            },
        ],
        widths: ContactWidths {
            cam_roller: 8.0,
            eccentric_roller: 8.0,
            rocker_roller: 8.0,
            pad: 6.0,
        },
        materials: Materials::default(),
        friction: None,
        gravity: Some(Vec2::new(0.0, -9.81)),
        margin: 50.0,
    }
}

const PHASES: std::ops::RangeInclusive<i32> = 0..=15;
const SPEEDS: [f64; 10] = [
    500.0, 1000.0, 1500.0, 2000.0, 2500.0, 3000.0, 3500.0, 4000.0, 4500.0, 5000.0,
];

/// 16 phases (65°..140° in 5° steps) of `runs` at 10 speeds: the smallest limit speed.
fn sweep(ks: &Kinetostatics, phases: impl Iterator<Item = i32>) -> f64 {
    let mut worst = f64::INFINITY;
    for k in phases {
        let phase = f64::from(65 + 5 * k).to_radians();
        let run: LoadsRun = ks.run(phase, 0.1f64.to_radians()).expect("run");
        for rpm in SPEEDS {
            let s = run.at_speed(rpm);
            worst = worst.min(s.summary.min_force.cam.value);
        }
        worst = worst.min(run.limit.overall.1.value);
    }
    worst
}

fn bench(c: &mut Criterion) {
    let mech = reference();
    let input = loads();
    let ks = Kinetostatics::new(&mech, &input).expect("valid loads");
    let phase = 100f64.to_radians();
    let n = 3600;
    let mut hint = mech.reference_hint();
    let states: Vec<(f64, State)> = (0..n)
        .map(|i| {
            let theta = i as f64 * std::f64::consts::TAU / n as f64;
            (theta, mech.solve(theta, phase, &mut hint).expect("solve"))
        })
        .collect();
    let mut g = c.benchmark_group("loads_position");
    g.throughput(Throughput::Elements(n as u64));
    // On top of the kinematic solve: derivatives, both load cases, Hertz factors, rolling.
    g.bench_function("motion_split_hertz_3600", |b| {
        let mut springs = [0.0; 2];
        b.iter(|| {
            let mut acc = 0.0;
            for (theta, s) in &states {
                let m = mech.motion(*theta, phase, black_box(s));
                let f = ks.split(&m, Some(&mut springs));
                acc += f.inertial.cam + ks.hertz(&m).cam + ks.rolling(&m)[0] + springs[0];
            }
            acc
        })
    });
    // Kinematic solve and loads of a whole revolution, as `run` does it.
    g.bench_function("run_0.1deg_phase100", |b| {
        b.iter(|| {
            ks.run(black_box(phase), 0.1f64.to_radians())
                .expect("run")
                .limit
                .overall
                .1
                .value
        })
    });
    g.finish();
    let mut g = c.benchmark_group("loads_sweep");
    g.sample_size(10);
    g.throughput(Throughput::Elements(16 * n as u64));
    g.bench_function("16_phases_x_10_speeds_1_thread", |b| {
        b.iter(|| sweep(&ks, PHASES))
    });
    g.bench_function("16_phases_x_10_speeds_2_threads", |b| {
        b.iter(|| {
            std::thread::scope(|s| {
                let a = s.spawn(|| sweep(&ks, PHASES.filter(|k| k % 2 == 0)));
                let b = sweep(&ks, PHASES.filter(|k| k % 2 == 1));
                a.join().expect("thread").min(b)
            })
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
