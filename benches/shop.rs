//! Speed of the shop loop on the reference cam: registering the points of its exported drawing
//! (26 650 points 5 µm apart) to the nominal contour, rebuilding the pitch curve from them, and
//! aligning a measured lift (the event's lifted samples, about 1 740 at 0.2 degCA) with a run;
//! and on the reference lever: registering its drawing's working curve (points 5 µm apart)
//! about the guide point, rebuilding the rocker-roller pitch curve, and one revolution of the
//! mechanism with the lever as made against the nominal one.
//!
//! `cargo bench --features bench --bench shop`. Figures go in the closing notes, never in tests.

use criterion::{criterion_group, criterion_main, Criterion};
use hvvt::spec::Loaded;
use hvvt_export::design_files::{drawings, DrawingSettings};
use hvvt_export::dxf::{DxfOptions, DxfVersion};
use hvvt_export::dxf_read::{outline, working_path};
use hvvt_export::part::Keyway;
use hvvt_kinematics::asmade::{as_made, lift_deviation, nominal_contour, register, register_lever};
use hvvt_kinematics::measured::{compare_measured, MeasuredLift};
use hvvt_kinematics::{Mechanism, Run, RunOptions};
use hvvt_synthesis::lever_rebuild::{pitch_from_working, working_points, WorkingDatum};
use hvvt_synthesis::rebuild::pitch_from_contour;
use std::hint::black_box;
use std::path::Path;

fn bench(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("profiles/opening-duration.toml");
    let loaded = Loaded::read(&path).expect("reference spec");
    let design = loaded.synthesize().expect("reference synthesises");
    let settings = DrawingSettings {
        design_id: loaded.design_id(),
        dxf: DxfOptions {
            version: DxfVersion::R12,
            polylines: false,
        },
        tolerance: 0.0005,
        point_spacing: None,
        cam_bore: Some(17.0),
        eccentric_bore: Some(17.0),
        cam_keyway: Keyway::Din6885,
        eccentric_keyway: Keyway::Din6885,
        lever_bore: loaded.spec.lever.axle_bore_diameter,
        part_notes: Vec::new(),
        lever_body: Some(loaded.lever_body()),
    };
    let parts = drawings(&design, &settings).expect("drawings");
    let dxf = parts
        .files
        .iter()
        .find(|(n, _)| n == "cam_disc.dxf")
        .map(|(_, d)| String::from_utf8(d.clone()).expect("text"))
        .expect("cam_disc.dxf");
    let points = outline(&dxf)
        .expect("outline")
        .points(0.005, 200_000)
        .expect("points");
    let r = design.cam.roller_radius;
    let nominal = nominal_contour(&design.cam.pitch, r, 36_000).expect("nominal");
    c.bench_function("read the cam drawing's outline as points", |b| {
        b.iter(|| {
            outline(black_box(&dxf))
                .expect("the reference")
                .points(0.005, 200_000)
                .expect("the reference")
        })
    });
    c.bench_function("register 26 650 points to the nominal cam contour", |b| {
        b.iter(|| register(black_box(&points), &nominal, 1e-9).expect("the reference"))
    });
    c.bench_function("rebuild the cam pitch curve at 0.01°", |b| {
        b.iter(|| pitch_from_contour(black_box(&points), r, 36_000).expect("the reference"))
    });
    let lever_dxf = parts
        .files
        .iter()
        .find(|(n, _)| n == "lever.dxf")
        .map(|(_, d)| String::from_utf8(d.clone()).expect("text"))
        .expect("lever.dxf");
    let lever_points = working_path(&lever_dxf)
        .expect("working path")
        .points(0.005, 200_000)
        .expect("points");
    let span = design
        .working
        .zero_lift_span(&design.layout)
        .expect("the reference");
    let datum = WorkingDatum::new(&design.working, span);
    let (on, _) = working_points(&lever_points, &datum, 0.5);
    c.bench_function("register the lever drawing's working curve about G", |b| {
        b.iter(|| register_lever(black_box(&on), &datum, 1e-9).expect("the reference"))
    });
    c.bench_function(
        "rebuild the lever's rocker-roller pitch curve at 5 µm",
        |b| {
            b.iter(|| {
                pitch_from_working(black_box(&on), &datum, 0.005, 1e-9).expect("the reference")
            })
        },
    );
    let mech = Mechanism::from_design(&design);
    let lever = pitch_from_working(&on, &datum, 0.005, 1e-9).expect("the reference");
    let made = as_made(&mech, None, None, Some(&lever)).expect("the reference");
    c.bench_function(
        "one phase with the lever as made against the nominal",
        |b| {
            b.iter(|| {
                lift_deviation(&mech, black_box(&made), &[100.0], &RunOptions::default())
                    .expect("the reference")
            })
        },
    );
    let run =
        Run::simulate(&mech, 100f64.to_radians(), &RunOptions::default()).expect("the reference");
    let idx: Vec<usize> = (0..run.lift.len()).filter(|&i| run.lift[i] > 0.0).collect();
    let m = MeasuredLift {
        crank_deg: idx
            .iter()
            .map(|&i| 2.0 * run.cam_angle[i].to_degrees() + 3.2)
            .collect(),
        lift: idx.iter().map(|&i| 0.98 * run.lift[i]).collect(),
    };
    c.bench_function("align a measured lift with a run", |b| {
        b.iter(|| {
            compare_measured(&run, black_box(&m), &[0.3, 1.0, 0.15], 1e-9).expect("the reference")
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
