//! Per-event results, event limits, engine timing and phase windows (issue 17), each against an
//! independent computation: the run CSV walked here, a brute-force phase sweep, the inverse
//! of the crank-angle map.

use crate::{hvvt, profile};
use hvvt::spec::Loaded;
use hvvt_kinematics::{phase_windows, Mechanism, Run, RunOptions, WindowOptions};
use std::path::{Path, PathBuf};

/// `profiles/second-event.toml` with `extra` appended, in `dir`.
fn second_event_with(dir: &Path, extra: &str) -> PathBuf {
    let src = std::fs::read_to_string(profile("second-event.toml")).unwrap();
    let p = dir.join("second-event.toml");
    std::fs::write(&p, format!("{src}\n{extra}\n")).unwrap();
    p
}

/// The columns of a run CSV.
fn read_csv(p: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(p).unwrap();
    let mut lines = text.lines();
    let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut cols = vec![Vec::new(); head.len()];
    for l in lines {
        for (c, v) in cols.iter_mut().zip(l.split(',')) {
            c.push(v.parse::<f64>().unwrap());
        }
    }
    (head, cols)
}

fn col<'a>(head: &[String], cols: &'a [Vec<f64>], name: &str) -> &'a [f64] {
    let i = head.iter().position(|h| h == name).unwrap();
    &cols[i]
}

/// An independent event finder: the runs of samples above `t` (none wraps through 0° in the
/// profile checked), threshold crossings interpolated linearly, extremes from the first to
/// the last nonzero sample around the run.
struct Found {
    open: f64,
    close: f64,
    max: f64,
    acc_max: f64,
    acc_min: f64,
}

fn walk(cam: &[f64], lift: &[f64], acc: &[f64], t: f64) -> Vec<Found> {
    let n = lift.len();
    let mut out = Vec::new();
    let mut i = 0;
    assert!(
        lift[0] <= t && lift[n - 1] <= t,
        "an event wraps through 0°"
    );
    while i < n {
        if lift[i] > t {
            let first = i;
            while lift[i + 1] > t {
                i += 1;
            }
            let last = i;
            let x =
                |a: usize| cam[a] + (t - lift[a]) / (lift[a + 1] - lift[a]) * (cam[a + 1] - cam[a]);
            let (mut lo, mut hi) = (first, last);
            while lo > 0 && lift[lo - 1] > 1e-9 {
                lo -= 1;
            }
            while hi + 1 < n && lift[hi + 1] > 1e-9 {
                hi += 1;
            }
            out.push(Found {
                open: x(first - 1),
                close: x(last),
                max: lift[first..=last].iter().copied().fold(0.0, f64::max),
                acc_max: acc[lo..=hi].iter().copied().fold(f64::MIN, f64::max),
                acc_min: acc[lo..=hi].iter().copied().fold(f64::MAX, f64::min),
            });
        }
        i += 1;
    }
    out
}

#[test]
fn simulate_events_match_the_run_csv_and_never_span_a_closed_gap() {
    let d = tempfile::tempdir().unwrap();
    let o = hvvt(&[
        "simulate",
        profile("second-event.toml").to_str().unwrap(),
        "--phase",
        "60:90:15",
        "-o",
        d.path().to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let phases = v["phases"].as_array().unwrap();
    let mut seen_two = false;
    for p in phases {
        let phase = p["phase_deg"].as_f64().unwrap();
        let (head, cols) = read_csv(&d.path().join(format!("lift_phase_{phase:.1}.csv")));
        let cam = col(&head, &cols, "cam_angle_deg");
        let lift = col(&head, &cols, "lift_mm");
        let acc = col(&head, &cols, "acceleration_mm_per_rad2");
        let mut found = walk(cam, lift, acc, 0.3);
        let events = p["events"].as_array().unwrap();
        assert_eq!(events.len(), found.len(), "phase {phase}: {events:?}");
        // Event 1 is the largest; the rest follow in cam-angle order (none wraps here).
        found.sort_by(|a, b| b.max.total_cmp(&a.max).then(a.open.total_cmp(&b.open)));
        let f = |e: &serde_json::Value, k: &str| e[k].as_f64().unwrap();
        let mut total = 0.0;
        for (e, w) in events.iter().zip(&found) {
            assert!((f(e, "opening_cam_deg") - w.open).abs() < 1e-9, "{e}");
            assert!((f(e, "closing_cam_deg") - w.close).abs() < 1e-9, "{e}");
            assert!((f(e, "duration_degca") - 2.0 * (w.close - w.open)).abs() < 1e-9);
            assert!((f(e, "max_lift_mm") - w.max).abs() < 1e-9);
            // The CSV holds the accelerations to the digits it prints.
            assert!(
                (f(e, "acc_max_mm_per_rad2") - w.acc_max).abs() < 1e-6 * w.acc_max.abs().max(1.0)
            );
            assert!(
                (f(e, "acc_min_mm_per_rad2") - w.acc_min).abs() < 1e-6 * w.acc_min.abs().max(1.0)
            );
            // No duration spans a closed interval: every sample between opening and closing is
            // above the threshold.
            for (c, l) in cam.iter().zip(lift) {
                if *c > w.open && *c < w.close {
                    assert!(
                        *l > 0.3,
                        "phase {phase}: lift {l} at cam {c} inside event {e}"
                    );
                }
            }
            total += f(e, "duration_degca");
        }
        // The single-event summary sums the time above the threshold: the events add up to it.
        assert!((total - p["duration_degca"].as_f64().unwrap()).abs() < 1e-6);
        assert!(events[0]["main"].as_bool().unwrap());
        assert!((f(&events[0], "max_lift_mm") - 9.0).abs() < 1e-6);
        seen_two |= events.len() == 2;
    }
    assert!(seen_two, "the second event shows at phase 60°");
}

#[test]
fn main_event_limit_is_checked_and_located() {
    let d = tempfile::tempdir().unwrap();
    // 1 µm holds over 50°..130° (the profile's claim); 1e-13 mm does not.
    for (tol, pass) in [(0.001, true), (1e-13, false)] {
        let spec = second_event_with(
            d.path(),
            &format!("[limits.main_event]\nunchanged = {tol:e}"),
        );
        let o = hvvt(&["check", spec.to_str().unwrap(), "--json"]);
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let row = v["limits"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["name"] == "main_event.unchanged")
            .unwrap()
            .clone();
        assert_eq!(row["pass"].as_bool().unwrap(), pass, "{row}");
        let value = row["value"].as_f64().unwrap();
        assert!(value < 1e-9 && value > 0.0, "{row}");
        // Independently: the largest difference between the first and the last phase's run
        // CSVs over the main event's lifted interval at the first phase is at most the row's.
        let o2 = hvvt(&[
            "simulate",
            spec.to_str().unwrap(),
            "--phase",
            "50:130:80",
            "-o",
            d.path().join("runs").to_str().unwrap(),
            "--json",
        ]);
        assert!(o2.status.success());
        let s: serde_json::Value = serde_json::from_slice(&o2.stdout).unwrap();
        let lifted = &s["phases"][0]["events"][0]["lifted_cam_deg"];
        let (lo, hi) = (lifted[0].as_f64().unwrap(), lifted[1].as_f64().unwrap());
        let (h, a) = read_csv(&d.path().join("runs/lift_phase_50.0.csv"));
        let (_, b) = read_csv(&d.path().join("runs/lift_phase_130.0.csv"));
        let cam = col(&h, &a, "cam_angle_deg");
        let dev = (0..cam.len())
            .filter(|&i| cam[i] >= lo - 1e-9 && cam[i] <= hi + 1e-9)
            .map(|i| (col(&h, &a, "lift_mm")[i] - col(&h, &b, "lift_mm")[i]).abs())
            .fold(0.0, f64::max);
        assert!(dev <= value * (1.0 + 1e-6) + 1e-15, "{dev} > {value}");
        // The profile trades other limits (its top says which), so check exits 1 either way.
        assert_eq!(o.status.code(), Some(1));
    }
    // Bad bounds and sides are located.
    for (extra, field) in [
        (
            "[limits.main_event]\nunchanged = -1.0",
            "limits.main_event.unchanged",
        ),
        (
            "[engine]\ntdc_cam_angle = 120.0\nside = \"sideways\"",
            "engine.side",
        ),
        (
            "[engine]\ntdc_cam_angle = nan\nside = \"exhaust\"",
            "engine.tdc_cam_angle",
        ),
    ] {
        let spec = second_event_with(d.path(), extra);
        let o = hvvt(&["check", spec.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(&format!("{field}:")), "{err}");
        assert!(err.contains("second-event.toml:1"), "located: {err}");
    }
}

#[test]
fn engine_crank_angles_round_trip_and_place_the_second_event_in_the_intake_stroke() {
    let d = tempfile::tempdir().unwrap();
    // Gas-exchange TDC at cam 120°: the main exhaust event (cam 13°..117°) ends just before
    // it, the second event (cam ≈ 179°..192°) lies in the intake stroke.
    let spec = second_event_with(
        d.path(),
        "[engine]\ntdc_cam_angle = 120.0\nside = \"exhaust\"",
    );
    let out = d.path().join("runs");
    let o = hvvt(&[
        "simulate",
        spec.to_str().unwrap(),
        "--phase",
        "80",
        "-o",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let (head, cols) = read_csv(&out.join("lift_phase_80.0.csv"));
    let cam = col(&head, &cols, "cam_angle_deg");
    let atdc = col(&head, &cols, "crank_atdc_deg");
    let timing = hvvt_kinematics::EngineTiming {
        tdc_cam_deg: 120.0,
        timing_lift: None,
        side: hvvt_kinematics::Side::Exhaust,
    };
    for (c, a) in cam.iter().zip(atdc) {
        assert!((-360.0..360.0).contains(a));
        // Back to the cam angle: the inverse map.
        let back = timing.cam_deg(*a);
        let diff = (back - c).rem_euclid(360.0);
        assert!(diff.min(360.0 - diff) < 1e-9, "{c} → {a} → {back}");
    }
    let events = v["phases"][0]["events"].as_array().unwrap();
    assert_eq!(events.len(), 2);
    for e in events {
        let open_cam = e["opening_cam_deg"].as_f64().unwrap();
        let open = e["opening_crank_atdc_deg"].as_f64().unwrap();
        let close = e["closing_crank_atdc_deg"].as_f64().unwrap();
        assert!((2.0 * (open_cam - 120.0) - open).abs() < 1e-9, "{e}");
        assert!((close - open - e["duration_degca"].as_f64().unwrap()).abs() < 1e-9);
    }
    assert_eq!(events[0]["strokes"], "power→exhaust");
    assert_eq!(events[1]["strokes"], "intake");
    assert!(events[1]["in_intake_stroke"].as_bool().unwrap());
    // Without [engine] the CSV keeps its columns.
    let o = hvvt(&[
        "simulate",
        profile("second-event.toml").to_str().unwrap(),
        "--phase",
        "80",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let (head, _) = read_csv(&out.join("lift_phase_80.0.csv"));
    assert!(!head.iter().any(|h| h == "crank_atdc_deg"));
}

/// The largest lift in `reg` (cam degrees, no wrap) of a run.
fn lift_in(r: &Run, reg: (f64, f64)) -> f64 {
    r.cam_angle
        .iter()
        .zip(&r.lift)
        .filter(|(c, _)| (reg.0..=reg.1).contains(&c.to_degrees()))
        .map(|(_, l)| *l)
        .fold(0.0, f64::max)
}

#[test]
fn windows_agree_with_a_brute_force_sweep() {
    let loaded = Loaded::read(&profile("second-event.toml")).unwrap();
    let design = loaded.synthesize().unwrap();
    let mech = Mechanism::from_design(&design);
    let run = RunOptions {
        step: 0.5f64.to_radians(),
        threshold: 0.3,
        event: design.event_window(),
    };
    let o = WindowOptions {
        range_deg: (50.0, 130.0),
        coarse_step_deg: 5.0,
        tolerance_deg: 0.01,
        reference_deg: 50.0,
        main_tolerance_mm: 0.001,
        lift_tolerance_mm: 0.001,
        unwanted_limit_mm: 0.01,
        run,
    };
    let w = phase_windows(&mech, &o).unwrap();
    assert_eq!((w.main.from_deg, w.main.to_deg), (50.0, 130.0));
    assert!(w.unwanted_deg.is_empty());
    assert_eq!(w.others.len(), 1, "{:?}", w.others);
    let e = w.others[0];
    let at = |p: f64| Run::simulate(&mech, p.to_radians(), &run).unwrap();
    // Brute force at 0.005° around each edge: the edge the bisection reports lies within the
    // tolerance of the first phase where the predicate flips.
    let full = |p: f64| lift_in(&at(p), e.region_deg) >= e.full_lift_mm - 0.001;
    let zero = |p: f64| lift_in(&at(p), e.region_deg) <= 0.001;
    let flip = |from: f64, pred: &dyn Fn(f64) -> bool| {
        let mut p = from;
        while pred(p + 0.005) {
            p += 0.005;
        }
        p
    };
    assert!(full(e.full_deg) && !full(e.full_deg + 0.011));
    let brute_full = flip(e.full_deg - 0.5, &full);
    assert!(
        (brute_full - e.full_deg).abs() <= 0.01 + 0.005,
        "{brute_full} vs {}",
        e.full_deg
    );
    assert!(zero(e.zero_deg) && !zero(e.zero_deg - 0.011));
    let mut p = e.zero_deg + 0.5;
    while zero(p - 0.005) {
        p -= 0.005;
    }
    assert!(
        (p - e.zero_deg).abs() <= 0.01 + 0.005,
        "{p} vs {}",
        e.zero_deg
    );
    // And the coarse sweep agrees: full below, zero above.
    for (phase, _, lifts, _) in &w.sweep {
        if *phase <= e.full_deg {
            assert!(lifts[0] >= e.full_lift_mm - 0.001, "{phase}: {lifts:?}");
        }
        if *phase >= e.zero_deg {
            assert!(lifts[0] <= 0.001, "{phase}: {lifts:?}");
        }
    }
}

/// A reference phase at which the valve stays shut (lift reduction beyond its range) is the
/// flag's or the field's error, named: `--reference` when given, else `--phase` or
/// `simulation.phase`, whose first phase is the default reference.
#[test]
fn windows_names_what_chose_a_reference_where_the_valve_stays_shut() {
    let spec = profile("lift-reduction.toml");
    let s = spec.to_str().unwrap();
    let cases: [(&[&str], &str); 3] = [
        (
            &["--phase", "100:250:10", "--reference", "160"],
            "--reference 160:",
        ),
        (
            &["--phase", "160:250:10"],
            "--phase 160:250:10: its first phase 160°",
        ),
        (&[], ""),
    ];
    for (flags, want) in cases {
        let mut args = vec!["windows", s];
        args.extend_from_slice(flags);
        let o = hvvt(&args);
        if want.is_empty() {
            // The profile's own range opens at its first phase: no error.
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
            continue;
        }
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(want) && err.contains("does not open"), "{err}");
        assert!(o.stdout.is_empty());
    }
    // The spec's own range with a shut first phase: located at simulation.phase.
    let d = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(&spec)
        .unwrap()
        .replace("phase = [75.0, 140.0]", "phase = [160.0, 250.0]");
    assert!(text.contains("phase = [160.0, 250.0]"));
    let shut = d.path().join("shut.toml");
    std::fs::write(&shut, text).unwrap();
    let o = hvvt(&["windows", shut.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("shut.toml:") && err.contains(": simulation.phase: its first phase 160°"),
        "{err}"
    );
}

#[test]
fn windows_command_prints_the_ranges_and_refuses_bad_flags() {
    let spec = profile("second-event.toml");
    let o = hvvt(&["windows", spec.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["main"]["from_deg"], 50.0);
    assert_eq!(v["main"]["to_deg"], 130.0);
    let other = &v["others"][0];
    let (full, zero) = (
        other["full_deg"].as_f64().unwrap(),
        other["zero_deg"].as_f64().unwrap(),
    );
    assert!(
        full > 65.0 && full < 70.0 && zero > 90.0 && zero < 95.0,
        "{other}"
    );
    for (args, want) in [
        (vec!["--tolerance", "0"], "--tolerance"),
        (vec!["--tolerance", "nan"], "--tolerance"),
        (vec!["--phase", "60"], "--phase 60"),
        (vec!["--reference", "140"], "--reference 140"),
        (vec!["--reference", "nan"], "--reference NaN"),
    ] {
        let mut a = vec!["windows", spec.to_str().unwrap()];
        a.extend(args);
        let o = hvvt(&a);
        assert_eq!(o.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&o.stderr).contains(want));
    }
    // A reference inside the range: the main window is found around it.
    let o = hvvt(&[
        "windows",
        spec.to_str().unwrap(),
        "--reference",
        "90",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["reference_phase_deg"], 90.0);
    assert_eq!(
        (v["main"]["from_deg"].as_f64(), v["main"]["to_deg"].as_f64()),
        (Some(50.0), Some(130.0))
    );
    let o = hvvt(&["windows", profile("univalve.toml").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("eccentric.control"));
}

#[test]
fn report_draws_crank_angles_from_tdc_only_with_an_engine() {
    let d = tempfile::tempdir().unwrap();
    let with = second_event_with(
        d.path(),
        "[engine]\ntdc_cam_angle = 120.0\nside = \"exhaust\"",
    );
    let html_with = d.path().join("with.html");
    let html_without = d.path().join("without.html");
    for (spec, html) in [
        (with, &html_with),
        (profile("second-event.toml"), &html_without),
    ] {
        let o = hvvt(&[
            "report",
            spec.to_str().unwrap(),
            "--phase",
            "80",
            "-o",
            html.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let a = std::fs::read_to_string(&html_with).unwrap();
    let b = std::fs::read_to_string(&html_without).unwrap();
    assert!(a.contains("crank angle from gas-exchange TDC [degCA]") && a.contains("opens ATDC"));
    assert!(!b.contains("gas-exchange TDC") && !b.contains("opens ATDC"));
    // Both list the events: the second event's row at phase 80.
    assert!(a.contains("events above 0.3 mm") && b.contains("events above 0.3 mm"));
}

#[test]
fn engine_timing_lift_quotes_opening_and_closing_at_that_lift() {
    let d = tempfile::tempdir().unwrap();
    let spec = second_event_with(
        d.path(),
        "[engine]\ntdc_cam_angle = 120.0\nside = \"exhaust\"\ntiming_lift = 1.0",
    );
    let out = d.path().join("runs");
    let o = hvvt(&[
        "simulate",
        spec.to_str().unwrap(),
        "--phase",
        "80",
        "-o",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let (head, cols) = read_csv(&out.join("lift_phase_80.0.csv"));
    let cam = col(&head, &cols, "cam_angle_deg");
    let lift = col(&head, &cols, "lift_mm");
    let acc = col(&head, &cols, "acceleration_mm_per_rad2");
    // The independent walk at 1 mm: both events exceed it (9 mm and 1.096 mm).
    let mut at1 = walk(cam, lift, acc, 1.0);
    at1.sort_by(|a, b| b.max.total_cmp(&a.max));
    let events = v["phases"][0]["events"].as_array().unwrap();
    assert_eq!(events.len(), 2);
    for (e, w) in events.iter().zip(&at1) {
        assert_eq!(e["timing_lift_mm"], 1.0);
        let open = e["opening_crank_atdc_deg"].as_f64().unwrap();
        let close = e["closing_crank_atdc_deg"].as_f64().unwrap();
        assert!((open - 2.0 * (w.open - 120.0)).abs() < 1e-9, "{e}");
        assert!((close - 2.0 * (w.close - 120.0)).abs() < 1e-9, "{e}");
        // At 1 mm the event is shorter than at the 0.3 mm threshold.
        assert!(close - open < e["duration_degca"].as_f64().unwrap());
    }
    // A timing lift above an event's maximum: no crank angles for it, said as null / "-".
    let spec = second_event_with(
        d.path(),
        "[engine]\ntdc_cam_angle = 120.0\nside = \"exhaust\"\ntiming_lift = 2.0",
    );
    let o = hvvt(&["check", spec.to_str().unwrap(), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let second = &v["events"][0]["events"][1];
    assert!(second["opening_crank_atdc_deg"].is_null(), "{second}");
    let bad = second_event_with(
        d.path(),
        "[engine]\ntdc_cam_angle = 120.0\nside = \"exhaust\"\ntiming_lift = -1.0",
    );
    let o = hvvt(&["check", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("engine.timing_lift:"));
}

/// Issue 17 item 5: `profiles/exhaust-second-event.toml` adjusts its 2 mm second event from
/// full to zero with the main event unchanged within 1 µm (what its top states, from
/// `hvvt windows`) — over 60° of phase, not 46°: passing every limit costs the window (its top
/// gives the measured trade) — and its polynomial flanks under the seating ramp give disks
/// the EDM arc fit can draw.
#[test]
fn the_exhaust_profile_cuts_its_second_event_and_exports() {
    let spec = profile("exhaust-second-event.toml");
    let o = hvvt(&["windows", spec.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let main = &v["main"];
    assert_eq!(main["from_deg"], 34.0);
    assert_eq!(main["to_deg"], 96.0);
    assert!(main["max_deviation_mm"].as_f64().unwrap() < 1e-3, "{main}");
    assert!((main["max_lift_mm"].as_f64().unwrap() - 8.0).abs() < 1e-9);
    let other = &v["others"][0];
    let num = |k: &str| other[k].as_f64().unwrap();
    assert!((num("full_lift_mm") - 2.0).abs() < 1e-3, "{other}");
    assert!((num("full_deg") - 34.98).abs() < 0.02, "{other}");
    assert!((num("zero_deg") - 95.12).abs() < 0.02, "{other}");
    assert!((num("width_deg") - 60.15).abs() < 0.03, "{other}");
    let d = tempfile::tempdir().unwrap();
    let o = hvvt(&[
        "export",
        spec.to_str().unwrap(),
        "--dxf",
        d.path().to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}
