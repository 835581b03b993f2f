//! Closing the loop with the engine model and the shop (issue 12): lift tables out (every
//! format read back against the simulated lift), a measured lift in (a known shift and scale
//! recovered), and the parts as made in (the exported discs and lever re-read, a known radial
//! or normal bump, a known rigid motion of the lever's points, bad lever files).

use crate::{hvvt, profile, reference};
use hvvt_geometry::{Point, Rigid, Rot, Vec2};
use hvvt_kinematics::asmade::{as_made, lift_deviation, register_lever};
use hvvt_kinematics::measured::{compare_measured, MeasuredLift};
use hvvt_kinematics::{Run, RunOptions};
use hvvt_synthesis::lever_rebuild::{pitch_from_working, WorkingDatum};
use std::path::Path;

/// The reference run at `phase` degrees at the default 0.1° step.
fn run_at(phase: f64) -> Run {
    Run::simulate(&reference().1, phase.to_radians(), &RunOptions::default()).unwrap()
}

fn ok(args: &[&str]) -> String {
    let out = hvvt(args);
    assert!(
        out.status.success(),
        "hvvt {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn lift_table(dir: &Path, format: &str, phase: &str) {
    let spec = profile("opening-duration.toml");
    ok(&[
        "lift-table",
        spec.to_str().unwrap(),
        "--phase",
        phase,
        "--format",
        format,
        "-o",
        dir.to_str().unwrap(),
    ]);
}

/// Numbers of a whitespace- or comma-separated line.
fn nums(line: &str) -> Vec<f64> {
    line.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().unwrap())
        .collect()
}

/// Every format read back with a parser written here equals the simulated lift at every
/// sample within its printed precision (CSV: exactly; OpenWAM and GT: 6 decimals of mm,
/// 4 of a degree), at crank angle 2 × cam angle.
#[test]
fn every_lift_table_format_reads_back_as_the_simulated_lift() {
    let run = run_at(100.0);
    let n = run.lift.len();
    let dir = tempfile::tempdir().unwrap();

    lift_table(&dir.path().join("csv"), "csv", "100");
    let text = std::fs::read_to_string(dir.path().join("csv/lift_phase_100.0.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("crank_angle_deg,lift_mm"));
    let rows: Vec<Vec<f64>> = lines.map(nums).collect();
    assert_eq!(rows.len(), n);
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r[0], 2.0 * run.cam_angle[i].to_degrees(), "row {i}");
        assert_eq!(r[1], run.lift[i], "row {i}");
    }

    lift_table(&dir.path().join("gt"), "gt", "100");
    let text = std::fs::read_to_string(dir.path().join("gt/lift_phase_100.0.dat")).unwrap();
    let rows: Vec<Vec<f64>> = text.lines().map(nums).collect();
    assert_eq!(rows.len(), n);
    for (i, r) in rows.iter().enumerate() {
        assert!((r[0] - 2.0 * run.cam_angle[i].to_degrees()).abs() <= 0.5e-4);
        assert!((r[1] - run.lift[i]).abs() <= 0.5e-6 + 1e-12, "row {i}");
    }

    lift_table(&dir.path().join("ow"), "openwam", "100");
    let text = std::fs::read_to_string(dir.path().join("ow/lift_phase_100.0.txt")).unwrap();
    let mut lines = text.lines();
    let head = nums(lines.next().unwrap());
    let (count, step, open) = (head[0] as usize, head[1], head[2]);
    assert_eq!(step, 0.2);
    let lifts: Vec<f64> = lines.map(|l| l.trim().parse().unwrap()).collect();
    assert_eq!(lifts.len(), count);
    // The block starts and ends on zero lift and holds every lifted sample.
    assert_eq!((lifts[0], lifts[count - 1]), (0.0, 0.0));
    let first = (open / 0.2).round() as usize;
    let mut inside = vec![false; n];
    for (k, v) in lifts.iter().enumerate() {
        let i = (first + k) % n;
        inside[i] = true;
        assert!((v - run.lift[i]).abs() <= 0.5e-6 + 1e-12, "point {k}");
        if k > 0 && k + 1 < count {
            assert!(run.lift[i] > 0.0, "a zero inside the block at point {k}");
        }
    }
    // Outside the block the valve is shut (the main event is the only lift above 1 nm).
    let outside = (0..n)
        .filter(|&i| !inside[i])
        .map(|i| run.lift[i])
        .fold(0.0, f64::max);
    assert!(
        outside < 1e-6,
        "lift {outside} mm outside the OpenWAM block"
    );

    let run85 = run_at(85.0);
    lift_table(&dir.path().join("fam"), "family", "85:100:15");
    let text = std::fs::read_to_string(dir.path().join("fam/lift_family_phase.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("crank_angle_deg,lift_phase_85.0_mm,lift_phase_100.0_mm")
    );
    for (i, l) in lines.enumerate() {
        let r = nums(l);
        assert_eq!((r[1], r[2]), (run85.lift[i], run.lift[i]), "row {i}");
    }

    // The side file: the maximum and the duration at 0.3 mm as the run's summary has them
    // (the summary sums the time above the threshold; the table takes the crossings).
    let side: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("csv/lift_tables.json")).unwrap(),
    )
    .unwrap();
    let t = &side["tables"][0];
    assert_eq!(t["max_lift_mm"].as_f64().unwrap(), run.summary.max_lift);
    let thresholds: Vec<f64> = t["timings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["threshold_mm"].as_f64().unwrap())
        .collect();
    assert_eq!(thresholds, [0.3, 1.0, 0.15]);
    let d03 = t["timings"][0]["duration_degca"].as_f64().unwrap();
    assert!((d03 - run.summary.duration_degca).abs() < 1e-9, "{d03}");
    let open = t["timings"][0]["opening_deg"].as_f64().unwrap();
    let close = t["timings"][0]["closing_deg"].as_f64().unwrap();
    assert!((close - open - d03).abs() < 1e-9);
    assert!(side["origin"].as_str().unwrap().starts_with("cam zero"));
}

/// The measurement of the test: the simulated samples moved later by δ and scaled by
/// s. The spline the fit uses passes through the samples, so the model holds exactly and the
/// fit must return δ and s (the lift loss (1 − s)·V_max) to 1e-6 degCA and 1e-6 mm.
#[test]
fn a_known_shift_and_scale_are_recovered() {
    let run = run_at(100.0);
    let vmax = run.summary.max_lift;
    for (delta, scale) in [(3.217, 0.97), (-11.5, 1.0), (0.0, 0.9)] {
        // The event and 20 degCA either side, as a rig records it: contiguous sample
        // indices k (negative before the cycle's start), crank angle 2·k·0.1° + δ.
        let n = run.lift.len() as isize;
        let at = |k: isize| run.lift[k.rem_euclid(n) as usize];
        let peak = (0..n).max_by(|&a, &b| at(a).total_cmp(&at(b))).unwrap();
        let (mut lo, mut hi) = (peak, peak);
        while at(lo) > 0.0 {
            lo -= 1;
        }
        while at(hi) > 0.0 {
            hi += 1;
        }
        let ks: Vec<isize> = (lo - 100..=hi + 100).collect();
        let m = MeasuredLift {
            crank_deg: ks.iter().map(|&k| 0.2 * k as f64 + delta).collect(),
            lift: ks.iter().map(|&k| scale * at(k)).collect(),
        };
        let c = compare_measured(&run, &m, &[0.3, 1.0, 0.15], 1e-9).unwrap();
        assert!(
            (c.offset_deg - delta).abs() <= 1e-6,
            "δ {} vs {delta}",
            c.offset_deg
        );
        assert!(((1.0 - c.scale) * vmax - (1.0 - scale) * vmax).abs() <= 1e-6);
        assert!((c.lift_loss - (1.0 - scale) * vmax).abs() <= 1e-6);
        if scale == 1.0 {
            // Same samples, moved: every crossing moves by δ exactly.
            for t in &c.timings {
                let (o, cl) = t.shift().unwrap();
                assert!(
                    (o - delta).abs() < 1e-9 && (cl - delta).abs() < 1e-9,
                    "{t:?}"
                );
            }
            assert!(c.rms < 1e-9, "{}", c.rms);
        }
    }
}

/// The command reads the file (a time column in ms at a cam speed, lift in µm), prints the
/// offset, writes the plot; bad files give errors located by line, exit code 2.
#[test]
fn compare_measured_reads_units_and_locates_bad_rows() {
    let run = run_at(100.0);
    let dir = tempfile::tempdir().unwrap();
    let rpm = 1500.0;
    let per_ms = 720.0 * rpm / 60.0 / 1000.0; // crank degrees per ms
    let delta = 4.75;
    let mut csv = String::from("time_ms,lift_um\n");
    for i in 0..run.lift.len() {
        let x = 2.0 * run.cam_angle[i].to_degrees() + delta;
        csv += &format!("{},{}\n", x / per_ms, 1000.0 * run.lift[i]);
    }
    let file = dir.path().join("m.csv");
    std::fs::write(&file, &csv).unwrap();
    let spec = profile("opening-duration.toml");
    let s = spec.to_str().unwrap();
    let out_dir = dir.path().join("out");
    let text = ok(&[
        "compare-measured",
        s,
        "--measured",
        file.to_str().unwrap(),
        "--phase",
        "100",
        "--rpm",
        "1500",
        "-o",
        out_dir.to_str().unwrap(),
    ]);
    let off: f64 = text
        .split("offset ")
        .nth(1)
        .unwrap()
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!((off - delta).abs() <= 2e-6, "{text}");
    assert!(out_dir.join("measured_vs_simulated.svg").exists());

    let cases: [(&str, &str); 5] = [
        (
            "crank_angle_deg,lift_mm\n0,0\n1,0.1\n2,NaN\n",
            "m.csv: line 4",
        ),
        ("crank_angle_deg,lift_mm\n0,0\n2,0.1\n1,0.2\n", "line 4"),
        ("crank_angle,lift_mm\n0,0\n", "units missing"),
        ("crank_angle_deg,lift\n0,0\n", "units missing"),
        ("crank_angle_deg,lift_mm\n0,0\n1,0.1\n", "at least 8"),
    ];
    for (body, want) in cases {
        std::fs::write(&file, body).unwrap();
        let out = hvvt(&[
            "compare-measured",
            s,
            "--measured",
            file.to_str().unwrap(),
            "--phase",
            "100",
            "-o",
            out_dir.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{body}: {err}");
        assert!(err.contains(want), "{body}: {err}");
    }
}

/// The worst lift deviation `inspect` prints, mm.
fn worst(text: &str) -> f64 {
    text.split("worst lift deviation ")
        .nth(1)
        .unwrap_or_else(|| panic!("no worst line in {text}"))
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

/// The discs exported as the reference spec says (fit tolerance 0.2 µm, chosen in the
/// re-read test for the measured gains) read back by `inspect` give the nominal lift within
/// 1 µm, the fit-tolerance budget, at both ends of the usable range; the registration of
/// hvvt's own drawing moves it by less than the fit tolerance (the fit's own error is all it
/// can find).
#[test]
fn the_exported_discs_inspect_as_nominal() {
    let dir = tempfile::tempdir().unwrap();
    let spec = profile("opening-duration.toml");
    let s = spec.to_str().unwrap();
    ok(&["export", s, "--dxf", dir.path().to_str().unwrap()]);
    let cam = dir.path().join("cam_disc.dxf");
    let ecc = dir.path().join("eccentric_disc.dxf");
    let text = ok(&[
        "inspect",
        s,
        "--cam",
        cam.to_str().unwrap(),
        "--eccentric",
        ecc.to_str().unwrap(),
        "--phase",
        "85:120:35",
    ]);
    eprintln!("{text}");
    let w = worst(&text);
    assert!(w <= 1e-3, "re-read discs deviate {w:e} mm");
    for line in text.lines().filter(|l| l.contains("registered")) {
        let tr: Vec<f64> = line
            .split("translation (")
            .nth(1)
            .unwrap()
            .split(')')
            .next()
            .unwrap()
            .split(',')
            .map(|v| v.trim().parse().unwrap())
            .collect();
        assert!(tr[0].hypot(tr[1]) <= 0.0002, "{line}");
    }
}

/// A cam contour with a radial bump of amplitude a (a cos² window 40° wide on the plateau):
/// the lift deviates by no more than the cam's measured gain (1.47 mm of lift per mm of
/// pitch error, tests/cli/reread.rs) × a, and by a visible part of it (the registration takes
/// up the part of a bump on the round plateau that looks like a translation: measured, a
/// fifth remains); above the tolerance the command exits 1.
#[test]
fn a_radial_bump_moves_the_lift_by_at_most_the_gain_times_its_amplitude() {
    let (design, _) = reference();
    let a = 0.01;
    let gain = 1.47;
    let disk = &design.cam;
    // The plateau's middle: the pitch sample of the largest pitch radius.
    let top = disk
        .samples
        .iter()
        .max_by(|x, y| x.rho.total_cmp(&y.rho))
        .unwrap()
        .psi;
    let half = 20f64.to_radians();
    let mut csv = String::from("x_mm,y_mm\n");
    let n = 20_000;
    for k in 0..n {
        let psi = k as f64 * std::f64::consts::TAU / n as f64;
        let p = disk.contour_point(psi);
        let ang = p.to_vec2().angle();
        let d = hvvt_geometry::wrap_angle(ang - top);
        let bump = if d.abs() < half {
            a * (std::f64::consts::FRAC_PI_2 * d / half).cos().powi(2)
        } else {
            0.0
        };
        let u = p.to_vec2().normalize();
        let q = p + u * bump;
        csv += &format!("{},{}\n", q.x, q.y);
    }
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("cam_points.csv");
    std::fs::write(&file, csv).unwrap();
    let spec = profile("opening-duration.toml");
    let s = spec.to_str().unwrap();
    let out = hvvt(&[
        "inspect",
        s,
        "--cam",
        file.to_str().unwrap(),
        "--phase",
        "85:120:35",
        "--tolerance",
        "0.001",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    eprintln!("{text}{}", String::from_utf8_lossy(&out.stderr));
    let w = worst(&text);
    assert!(
        w <= gain * a,
        "bump of {a} mm moves the lift {w} mm, over {gain} × a"
    );
    assert!(w >= 0.1 * a, "bump of {a} mm moves the lift only {w} mm");
    assert_eq!(
        out.status.code(),
        Some(1),
        "above the 1 µm tolerance: exit 1"
    );

    std::fs::write(&file, "x_mm,y_mm\n1,2\n1,abc\n").unwrap();
    let out = hvvt(&["inspect", s, "--cam", file.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(err.contains("cam_points.csv: line 3"), "{err}");
}

/// With `[engine]` the lift table counts crank degrees from the gas-exchange TDC: every row of
/// `simulate`'s CSV (its own `crank_atdc_deg` column, computed by the run table) appears in the
/// lift table at that crank angle with the same lift.
#[test]
fn a_spec_with_engine_timing_gets_tables_from_tdc() {
    let d = tempfile::tempdir().unwrap();
    let spec = profile("exhaust-second-event.toml");
    let (lt, sim) = (d.path().join("lt"), d.path().join("sim"));
    ok(&[
        "lift-table",
        spec.to_str().unwrap(),
        "--phase",
        "60",
        "--format",
        "csv",
        "-o",
        lt.to_str().unwrap(),
    ]);
    ok(&[
        "simulate",
        spec.to_str().unwrap(),
        "--phase",
        "60",
        "-o",
        sim.to_str().unwrap(),
    ]);
    let side = std::fs::read_to_string(lt.join("lift_tables.json")).unwrap();
    assert!(side.contains("\"origin\": \"gas-exchange TDC"), "{side}");
    let key = |a: f64| (a * 1000.0).round() as i64;
    let table: std::collections::HashMap<i64, f64> =
        std::fs::read_to_string(lt.join("lift_phase_60.0.csv"))
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| {
                let v = nums(l);
                (key(v[0]), v[1])
            })
            .collect();
    let text = std::fs::read_to_string(sim.join("lift_phase_60.0.csv")).unwrap();
    let mut header = text.lines().next().unwrap().split(',');
    let atdc = header.position(|h| h == "crank_atdc_deg").unwrap();
    let mut rows = 0;
    for l in text.lines().skip(1) {
        let v = nums(l);
        assert!((-360.0..360.0).contains(&v[atdc]), "{l}");
        assert_eq!(table.get(&key(v[atdc])), Some(&v[2]), "row {l}");
        rows += 1;
    }
    assert_eq!(rows, table.len());
}

/// The nominal working contour of the reference lever (lever frame) at `n` points on the
/// zero-lift arc and `n + 1` on the lift area up to u = 1 (as drawn), each moved along the
/// roller-side normal by `bump(t)`.
fn lever_points(n: usize, bump: impl Fn(f64) -> f64) -> (WorkingDatum, Vec<Point>) {
    let (design, _) = reference();
    let span = design.working.zero_lift_span(&design.layout).unwrap();
    let datum = WorkingDatum::new(&design.working, span);
    let arc = (0..n).map(|k| -1.0 + k as f64 / n as f64);
    let lift = (0..=n).map(|k| k as f64 / n as f64);
    let pts = arc
        .chain(lift)
        .map(|t| datum.point(t) + datum.normal(t) * bump(t))
        .collect();
    (datum, pts)
}

fn write_points(path: &Path, pts: &[Point]) {
    let mut csv = String::from("x_mm,y_mm\n");
    for p in pts {
        csv += &format!("{},{}\n", p.x, p.y);
    }
    std::fs::write(path, csv).unwrap();
}

/// The lever's gain: lift moved per mm of normal error of its working curve, the whole curve
/// moved toward the roller by `e` (no registration: the rebuild alone), the largest over the
/// usable range's ends. Measured here, 2.0 (the rocker's ratio of valve lift to roller travel
/// along the working curve's normal); asserted only to be a gain at all, it feeds the budgets
/// below.
fn lever_gain() -> f64 {
    let (_, mech) = reference();
    let e = 1e-4;
    let (datum, pts) = lever_points(4000, |_| e);
    let made = pitch_from_working(&pts, &datum, 0.005, 1e-9).unwrap();
    let m = as_made(mech, None, None, Some(&made)).unwrap();
    let rows = lift_deviation(mech, &m, &[85.0, 120.0], &RunOptions::default()).unwrap();
    rows.iter().map(|r| r.worst).fold(0.0, f64::max) / e
}

/// The exported lever (fit tolerance 0.2 µm as the reference says) re-read by `inspect`: the
/// lift stays within the lever's gain × the largest normal distance the registration leaves
/// (the fit's own error, which it cannot take away), and that distance within the fit
/// tolerance and the registration's own moves of the order of the fit tolerance; cam, eccentric
/// and lever together within the sum of the budgets (1 µm for the discs, tests/cli/reread.rs);
/// the same lever as another CAM tool's drawing (R2000 LWPOLYLINE with bulges, every entity on
/// one layer) within the same budget.
/// The nominal points themselves (CSV) inspect as nominal to 1e-8 mm.
#[test]
fn the_exported_lever_inspects_within_its_fit_budget() {
    let gain = lever_gain();
    eprintln!("lever gain {gain:.4} mm of lift per mm of normal error");
    assert!(gain > 0.5 && gain < 5.0, "gain {gain}");
    let dir = tempfile::tempdir().unwrap();
    let spec = profile("opening-duration.toml");
    let s = spec.to_str().unwrap();
    let d = dir.path().to_str().unwrap();
    ok(&["export", s, "--dxf", d]);
    let lever = dir.path().join("lever.dxf");
    let text = ok(&[
        "inspect",
        s,
        "--lever",
        lever.to_str().unwrap(),
        "--phase",
        "85:120:35",
    ]);
    eprintln!("{text}");
    let line = text.lines().find(|l| l.starts_with("lever:")).unwrap();
    let largest: f64 = line
        .split("largest ")
        .nth(1)
        .unwrap()
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let fit = 0.0002;
    assert!(largest <= 1.25 * fit, "{line}");
    let w = worst(&text);
    assert!(
        w <= gain * largest + 1e-8,
        "re-read lever deviates {w:e} mm, budget {gain} × {largest}"
    );
    let all = ok(&[
        "inspect",
        s,
        "--cam",
        dir.path().join("cam_disc.dxf").to_str().unwrap(),
        "--eccentric",
        dir.path().join("eccentric_disc.dxf").to_str().unwrap(),
        "--lever",
        lever.to_str().unwrap(),
        "--phase",
        "85:120:35",
    ]);
    eprintln!("{all}");
    assert!(worst(&all) <= 1e-3 + gain * largest, "{all}");

    // As another CAM tool would send it: one LWPOLYLINE with bulges (R2000), the working
    // curve, the bores and the guide cross all on one layer, no WORKING layer to go by.
    let r2000 = dir.path().join("r2000");
    ok(&[
        "export",
        s,
        "--dxf",
        r2000.to_str().unwrap(),
        "--format",
        "r2000",
        "--polylines",
    ]);
    let text = std::fs::read_to_string(r2000.join("lever.dxf")).unwrap();
    assert!(text.contains("LWPOLYLINE"));
    let foreign: String = text
        .lines()
        .map(|l| {
            if l == "WORKING" || l == "AXLES" {
                "CUT"
            } else {
                l
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    assert!(!foreign.contains("WORKING"));
    let foreign_file = dir.path().join("foreign_lever.dxf");
    std::fs::write(&foreign_file, foreign + "\n").unwrap();
    let other = ok(&[
        "inspect",
        s,
        "--lever",
        foreign_file.to_str().unwrap(),
        "--phase",
        "85:120:35",
    ]);
    eprintln!("{other}");
    assert!(
        other.contains("(0 off the working curve left out)"),
        "{other}"
    );
    assert!(worst(&other) <= gain * largest + 1e-8, "{other}");

    let (_, pts) = lever_points(3000, |_| 0.0);
    let csv = dir.path().join("lever_points.csv");
    write_points(&csv, &pts);
    let text = ok(&[
        "inspect",
        s,
        "--lever",
        csv.to_str().unwrap(),
        "--phase",
        "85:120:35",
    ]);
    assert!(worst(&text) <= 1e-8, "{text}");
}

/// A cos² bump of amplitude a along the normal on the lift area (CMM points): the lift moves
/// by at most the lever's gain × a and by a visible part of it, and exits 1 above a 1 µm
/// tolerance; the same bump on the zero-lift arc under the roller's closed position shows as
/// lift where the nominal has none.
#[test]
fn a_normal_bump_on_the_lever_moves_the_lift_within_the_gain() {
    let gain = lever_gain();
    let a = 0.01;
    let spec = profile("opening-duration.toml");
    let s = spec.to_str().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("lever_points.csv");
    let cos2 = |t: f64, mid: f64, half: f64| {
        let x = (t - mid) / half;
        if x.abs() < 1.0 {
            a * (std::f64::consts::FRAC_PI_2 * x).cos().powi(2)
        } else {
            0.0
        }
    };
    for (where_, mid, half) in [("lift area", 0.5, 0.2), ("zero-lift arc", -0.6, 0.3)] {
        let (_, pts) = lever_points(3000, |t| cos2(t, mid, half));
        write_points(&file, &pts);
        let out = hvvt(&[
            "inspect",
            s,
            "--lever",
            file.to_str().unwrap(),
            "--phase",
            "85:120:35",
            "--tolerance",
            "0.001",
        ]);
        let text = String::from_utf8_lossy(&out.stdout);
        eprintln!("{where_}: {text}{}", String::from_utf8_lossy(&out.stderr));
        let w = worst(&text);
        assert!(
            w <= gain * a,
            "{where_}: bump of {a} mm moves the lift {w} mm, over {gain} × a"
        );
        assert!(
            w >= 0.1 * a,
            "{where_}: bump of {a} mm moves the lift only {w} mm"
        );
        assert_eq!(out.status.code(), Some(1), "{where_}: above 1 µm: exit 1");
    }
}

/// The nominal lever points moved by a known rigid motion (0.05° about a point off the lever,
/// then (0.02, −0.03) mm): the registration finds the inverse motion to 1e-6 (mm, and rad
/// times the lever's size), and the lift is the nominal one again.
#[test]
fn a_known_rigid_motion_of_the_lever_points_is_recovered() {
    let (datum, pts) = lever_points(3000, |_| 0.0);
    let truth = Rigid {
        rot: Rot::new(0.05f64.to_radians()),
        trans: Vec2::new(0.02, -0.03),
    };
    let moved: Vec<Point> = pts.iter().map(|p| truth.apply(*p)).collect();
    let reg = register_lever(&moved, &datum, 1e-10).unwrap();
    for p in &pts {
        let back = reg.motion.apply(truth.apply(*p));
        assert!(back.distance(*p) < 1e-6, "{p:?} back at {back:?}");
    }
    assert!(
        (reg.motion.rot.angle() + 0.05f64.to_radians()).abs() < 1e-8,
        "{reg:?}"
    );
    assert!(reg.rms < 1e-9, "{reg:?}");

    let spec = profile("opening-duration.toml");
    let s = spec.to_str().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("moved.csv");
    write_points(&file, &moved);
    let text = ok(&[
        "inspect",
        s,
        "--lever",
        file.to_str().unwrap(),
        "--phase",
        "100",
    ]);
    eprintln!("{text}");
    assert!(
        text.contains("rotation about the guide point -0.050000°"),
        "{text}"
    );
    assert!(worst(&text) <= 1e-6, "{text}");
}

/// Bad lever files: a row that is not a number (its line), a DXF number that is not one (its
/// line), a drawing of another part (its points are not on the working curve), a file that
/// is not there; exit 2, nothing written.
#[test]
fn bad_lever_files_give_located_errors() {
    let spec = profile("opening-duration.toml");
    let s = spec.to_str().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    ok(&["export", s, "--dxf", d.to_str().unwrap()]);
    let csv = d.join("lever_bad.csv");
    std::fs::write(&csv, "x_mm,y_mm\n1,2\n3,nan\n").unwrap();
    let dxf = d.join("lever_bad.dxf");
    let good = std::fs::read_to_string(d.join("lever.dxf")).unwrap();
    // The first working-curve ARC's first x coordinate made unreadable (the body's outline on
    // CONTOUR comes first in the file; inspect reads the WORKING layer).
    let k = good.find("\nARC\n  8\nWORKING\n").unwrap();
    let j = k + good[k..].find("\n 10\n").unwrap() + 5;
    let end = j + good[j..].find('\n').unwrap();
    // The reader names the line the entity starts on (its `0` group code's) and the group.
    let line = good[..k + 1].lines().count();
    std::fs::write(&dxf, format!("{}x1.5{}", &good[..j], &good[end..])).unwrap();
    let cases = [
        (csv.clone(), "lever_bad.csv: line 3".to_string()),
        (
            dxf.clone(),
            format!("lever_bad.dxf: line {line}: ARC group 10"),
        ),
        (
            d.join("cam_disc.dxf"),
            "lie within 0.5 mm of the nominal working curve".into(),
        ),
        (d.join("missing.csv"), "missing.csv: cannot read".into()),
    ];
    let before: Vec<_> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    for (file, want) in cases {
        let out = hvvt(&["inspect", s, "--lever", file.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{}: {err}", file.display());
        assert!(
            err.contains(&want),
            "{}: {err} (want {want})",
            file.display()
        );
        assert!(out.stdout.is_empty() || !String::from_utf8_lossy(&out.stdout).contains("worst"));
    }
    let after: Vec<_> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(before.len(), after.len(), "inspect wrote files");
}
