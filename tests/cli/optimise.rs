//! The acceleration-based law in the spec (`law = "acceleration"`, `acceleration`, `knots`,
//! `end_jerk`) and `hvvt optimise`: the round trip of an acceleration-law cam, the closed form
//! of a 4-5-6-7 optimum, the pasted segments of an optimised acceleration law, bad input.

use crate::{hvvt, profile, root};
use hvvt::spec::Loaded;
use hvvt_kinematics::Mechanism;
use hvvt_synthesis::law::{AccelerationLaw, EndJerk};
use std::path::{Path, PathBuf};

/// The reference as it was with 93° 4-5-6-7 flanks (tests/fixtures/od-4567.toml): these tests
/// edit its segments, so they do not follow the current reference.
fn od4567() -> PathBuf {
    root().join("tests/fixtures/od-4567.toml")
}

/// The fixture's text.
fn reference_text() -> String {
    std::fs::read_to_string(od4567()).unwrap()
}

/// `src` with the `segments = [...]` block of `[table]` replaced by `block`.
fn with_segments(src: &str, table: &str, block: &str) -> String {
    let t = src
        .find(&format!("[{table}]"))
        .unwrap_or_else(|| panic!("no [{table}]"));
    let start = t + src[t..].find("segments = [").expect("segments");
    let end = start + src[start..].find("\n]\n").expect("end of segments") + 3;
    format!("{}{}{}", &src[..start], block, &src[end..])
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// The cam's rise: a valve acceleration shape with a short strong positive lobe and a long
/// gentle negative one, on uniform knots, zero end jerk.
const RISE_SHAPE: [f64; 9] = [1.0, 2.0, 1.0, 0.0, -0.5, -1.0, -1.0, -1.0, -0.5];
/// The cam's fall: the same kind of shape in time order (negative at the top first), on given
/// knots, free end jerk.
const FALL_SHAPE: [f64; 6] = [-0.4, -1.0, -1.0, -0.5, 1.5, 2.0];
const FALL_KNOTS: [f64; 6] = [0.1, 0.25, 0.4, 0.55, 0.75, 0.9];

fn list(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:?}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The reference with an acceleration-law cam (93° flanks, as the reference's 4-5-6-7).
fn acceleration_cam_spec(dir: &Path) -> PathBuf {
    let block = format!(
        "segments = [\n  {{ kind = \"rise\", law = \"acceleration\", duration = 93.0, acceleration = [{}] }},\n  {{ kind = \"plateau\", duration = 120.0 }},\n  {{ kind = \"fall\", law = \"acceleration\", duration = 93.0, acceleration = [{}], knots = [{}], end_jerk = \"free\" }},\n  {{ kind = \"dwell\", duration = 54.0 }},\n]\n",
        list(&RISE_SHAPE),
        list(&FALL_SHAPE),
        list(&FALL_KNOTS)
    );
    write(
        dir,
        "acceleration.toml",
        &with_segments(&reference_text(), "cam.lift", &block),
    )
}

/// Off-grid cam angles (degrees → radians) between the synthesis knots.
fn off_grid(from_deg: f64, to_deg: f64) -> impl Iterator<Item = f64> {
    let n = ((to_deg - from_deg) / 0.1).round() as usize;
    (0..n).map(move |k| (from_deg + (k as f64 + 0.37) * 0.1).to_radians())
}

#[test]
fn an_acceleration_law_cam_synthesises_and_its_round_trip_is_the_law() {
    let d = tempfile::tempdir().unwrap();
    let spec = acceleration_cam_spec(d.path());
    let loaded = Loaded::read(&spec).expect("the spec parses");
    let design = loaded.synthesize().expect("it synthesises");
    let mech = Mechanism::from_design(&design);
    // The laws as the library builds them from the same shapes, independently of the spec.
    let rise = AccelerationLaw::from_valve_shape(None, &RISE_SHAPE, EndJerk::Zero, false).unwrap();
    let fall =
        AccelerationLaw::from_valve_shape(Some(&FALL_KNOTS), &FALL_SHAPE, EndJerk::Free, true)
            .unwrap();
    let beta = 93f64.to_radians();
    let vmax = 9.0;
    let law_lift = |theta: f64| {
        let deg = theta.to_degrees();
        if deg <= 93.0 {
            vmax * rise.eval(theta / beta).v
        } else if deg >= 213.0 {
            vmax - vmax * fall.eval((theta - 213f64.to_radians()) / beta).v
        } else {
            vmax
        }
    };
    // The input curve is the law (to rounding).
    for theta in off_grid(0.0, 306.0) {
        let a = design.cam_lift.eval(theta).v;
        assert!((a - law_lift(theta)).abs() < 1e-12, "input at {theta}");
    }
    // The valve acceleration keeps the given shape's signs at the knots (time order).
    for (k, c) in rise.knots().iter().zip(RISE_SHAPE) {
        let a = design.cam_lift.eval(k * beta).d2;
        assert!(c == 0.0 || a.signum() == c.signum(), "rise at {k}: {a}");
    }
    for (k, c) in FALL_KNOTS.iter().zip(FALL_SHAPE) {
        let a = design.cam_lift.eval(213f64.to_radians() + k * beta).d2;
        assert_eq!(a.signum(), c.signum(), "fall at {k}: {a}");
    }
    // Round trip of the rise at phase 100° (the eccentric's plateau covers cam angles
    // −7°..113°) and of the fall at phase −100° (plateau at cam angles 193°..313°).
    let mut worst = 0.0f64;
    for (phase_deg, from, to) in [(100.0, 0.0, 93.0), (-100.0, 213.0, 306.0)] {
        let phase = f64::to_radians(phase_deg);
        let mut hint = mech.reference_hint();
        for theta in off_grid(from, to) {
            let s = mech.solve(theta, phase, &mut hint).unwrap();
            worst = worst.max((s.contact.lift - law_lift(theta)).abs());
        }
    }
    eprintln!("acceleration-law cam round trip (rise and fall): worst deviation {worst:.3e} mm");
    assert!(worst < 1e-4, "worst {worst:e} mm");
}

fn optimise_json(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["optimise"];
    all.extend_from_slice(args);
    all.push("--json");
    let o = hvvt(&all);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).expect("optimise --json is JSON")
}

#[test]
fn a_4567_optimum_is_the_closed_form_flank_with_acc_min_active() {
    let spec = od4567();
    let v = optimise_json(&[spec.to_str().unwrap(), "--law", "4-5-6-7"]);
    let truth = (9.0 * 7.5132f64 / 26.0).sqrt().to_degrees();
    let exact = (9.0 * 84.0 * 5f64.sqrt() / 25.0 / 26.0).sqrt().to_degrees();
    let rise = v["rise_deg"].as_f64().unwrap();
    eprintln!("4-5-6-7 optimum: flank {rise:.9}° (sqrt(9·7.5132/26) rad = {truth:.9}°)");
    assert!((rise - truth).abs() < 1e-6 * truth, "{rise} vs {truth}");
    assert!((rise - exact).abs() < 1e-12 * exact, "{rise} vs {exact}");
    assert_eq!(v["fall_deg"].as_f64().unwrap(), rise);
    assert_eq!(
        v["event_deg"].as_f64().unwrap(),
        306.0,
        "the cam's own event"
    );
    let plateau = v["plateau_deg"].as_f64().unwrap();
    assert!((plateau - (306.0 - 2.0 * rise)).abs() < 1e-9);
    assert_eq!(v["active"], "acc_min");
    let bounds = v["bounds"].as_array().unwrap();
    let names: Vec<&str> = bounds.iter().map(|b| b["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["acc_max", "acc_min", "jerk_max"]);
    let active: Vec<&str> = bounds
        .iter()
        .filter(|b| b["active"] == true)
        .map(|b| b["name"].as_str().unwrap())
        .collect();
    assert_eq!(active, ["acc_min"]);
    assert!((bounds[1]["value"].as_f64().unwrap() + 26.0).abs() < 1e-9);
    // The pasted lines: the flank rounded up to 1e-6°, the reference's base dwell kept.
    let toml = v["segments_toml"].as_str().unwrap();
    let flank = format!("{:.6}", (rise * 1e6).ceil() / 1e6);
    assert!(
        toml.contains(&format!(
            "{{ kind = \"rise\", law = \"4-5-6-7\", duration = {flank} }}"
        )),
        "{toml}"
    );
    assert!(
        toml.contains("{ kind = \"dwell\", duration = 54.000000 }"),
        "{toml}"
    );
    // The table form says the same.
    let o = hvvt(&["optimise", spec.to_str().unwrap(), "--law", "4-5-6-7"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0));
    assert!(
        text.contains(&format!("rise     {:>12.6}°", rise)),
        "{text}"
    );
    assert!(
        text.lines()
            .any(|l| l.starts_with("* acc_min") && l.ends_with("active")),
        "{text}"
    );
    assert!(text.contains("# paste into [cam.lift]"), "{text}");
}

#[test]
fn the_best_closed_form_law_is_the_modified_trapezoid() {
    let spec = od4567();
    let v = optimise_json(&[spec.to_str().unwrap(), "--law", "best"]);
    assert_eq!(v["law"], "modified-trapezoid");
    let ca = 8.0 * std::f64::consts::PI / (std::f64::consts::PI + 2.0);
    let truth = (9.0 * ca / 26.0).sqrt().to_degrees();
    assert!((v["rise_deg"].as_f64().unwrap() - truth).abs() < 1e-9 * truth);
}

#[test]
fn pasted_acceleration_segments_give_a_design_within_the_acceleration_limits() {
    let spec = od4567();
    let v = optimise_json(&[spec.to_str().unwrap(), "--law", "acceleration"]);
    let rise = v["rise_deg"].as_f64().unwrap();
    let poly = (9.0 * 84.0 * 5f64.sqrt() / 25.0 / 26.0).sqrt().to_degrees();
    let bang_bang = (2.0f64 * 9.0 * (1.0 / 70.0 + 1.0 / 26.0))
        .sqrt()
        .to_degrees();
    eprintln!(
        "acceleration-law optimum: flank {rise:.6}°, plateau {:.6}°, active {} ({} iterations); \
         4-5-6-7 {poly:.6}°, bang-bang {bang_bang:.6}°",
        v["plateau_deg"], v["active"], v["iterations"]
    );
    assert_eq!(v["law"], "acceleration");
    assert!(rise < poly - 20.0 && rise > bang_bang, "{rise}");
    let active = v["active"].as_str().unwrap();
    assert!(active == "acc_min" || active == "acc_max", "{active}");
    let toml = v["segments_toml"].as_str().unwrap();
    assert!(toml.contains("law = \"acceleration\""), "{toml}");
    assert!(toml.contains("end_jerk = \"zero\""), "{toml}");

    // Paste them into [cam.lift] of the reference: the spec parses and synthesises.
    let d = tempfile::tempdir().unwrap();
    let pasted = write(
        d.path(),
        "pasted.toml",
        &with_segments(&reference_text(), "cam.lift", toml),
    );
    let loaded = Loaded::read(&pasted).expect("the pasted segments parse");
    let design = loaded.synthesize().expect("the pasted spec synthesises");
    // The input curve is the optimum: flanks and extremes within the limits, exactly.
    let (lo, hi) = design.cam_lift.acceleration_extremes();
    eprintln!("pasted cam input curve: acceleration {lo:.9} .. {hi:.9} mm/rad²");
    assert!(
        lo >= -26.0 * (1.0 + 1e-9) && hi <= 70.0 * (1.0 + 1e-9),
        "{lo} {hi}"
    );
    assert!(
        lo < -26.0 * (1.0 - 1e-6) && hi > 70.0 * (1.0 - 1e-6),
        "both acc bounds bind"
    );
    let segs = design.cam_lift.segments().unwrap();
    assert!((segs[0].duration_deg() - rise).abs() < 1e-6);

    // `hvvt check` over the spec's phase range (85°..120°): the valve acceleration stays
    // within acc_max and acc_min. The optimum sits on both limits, so the simulated values
    // (5-point differences of the solved lift at 0.1°) are compared with the limits to 1e-3
    // mm/rad², finer than the 2e-3 to which they follow the input law (pipeline tests). Other
    // rows are not asserted: the shorter flanks change the overlap with the eccentric's
    // unchanged 93° flanks (at phase 120° its rise now meets the cam's fall).
    let out = hvvt(&["check", pasted.to_str().unwrap(), "--json"]);
    assert!(matches!(out.status.code(), Some(0 | 1)), "check ran");
    let c: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(c["phases_deg"].as_array().unwrap().len(), 8);
    let row = |name: &str| {
        c["limits"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["name"] == name)
            .cloned()
            .unwrap()
    };
    for name in ["acc_max", "acc_min"] {
        let r = row(name);
        let (value, margin) = (r["value"].as_f64().unwrap(), r["margin"].as_f64().unwrap());
        eprintln!(
            "check {name}: {value:.6} mm/rad², margin {margin:.3e}, pass {} ({})",
            r["pass"], r["where"]
        );
        assert!(margin > -1e-3, "{name}: {r}");
    }
}

fn fails_naming(args: &[&str], needles: &[&str]) {
    let o = hvvt(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "stderr: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for n in needles {
        assert!(err.contains(n), "expected {n:?} in: {err}");
    }
}

#[test]
fn bad_acceleration_segments_name_the_field() {
    let d = tempfile::tempdir().unwrap();
    let src = reference_text();
    let rise = "{ kind = \"rise\", law = \"4-5-6-7\", duration = 93.0 }";
    let cases = [
        (
            "{ kind = \"rise\", law = \"4-5-6-7\", duration = 93.0, acceleration = [1.0, -1.0] }",
            "cam.lift.segments[0].acceleration",
            "need law = \"acceleration\", not law = \"4-5-6-7\"",
        ),
        (
            "{ kind = \"rise\", law = \"acceleration\", duration = 93.0, acceleration = [1.0, -1.0], end_jerk = \"sideways\" }",
            "cam.lift.segments[0].end_jerk",
            "sideways",
        ),
        (
            "{ kind = \"rise\", law = \"acceleration\", duration = 93.0 }",
            "cam.lift.segments[0].acceleration",
            "missing",
        ),
        (
            "{ kind = \"rise\", law = \"4-5-6-7\", duration = 93.0, knots = [0.5] }",
            "cam.lift.segments[0].knots",
            "applies only",
        ),
        (
            "{ kind = \"rise\", law = \"acceleration\", duration = 93.0, acceleration = [-1.0, 1.0] }",
            "cam.lift.segments[0].acceleration",
            "positive area must come before",
        ),
        (
            "{ kind = \"rise\", law = \"acceleration\", duration = 93.0, acceleration = [1.0, -1.0], knots = [0.6, 0.3] }",
            "cam.lift.segments[0].knots",
            "increase strictly",
        ),
    ];
    for (seg, field, why) in cases {
        let p = write(d.path(), "bad.toml", &src.replacen(rise, seg, 1));
        let out = d.path().join("out");
        // The line and column of the field (or of its segment when the field is missing).
        fails_naming(
            &["synth", p.to_str().unwrap(), "-o", out.to_str().unwrap()],
            &["bad.toml:49:", field, why],
        );
        assert!(!out.exists(), "nothing written for {seg}");
    }
}

#[test]
fn bad_polynomial_segments_name_the_field() {
    let d = tempfile::tempdir().unwrap();
    let src = reference_text();
    let rise = "{ kind = \"rise\", law = \"4-5-6-7\", duration = 93.0 }";
    let cases = [
        (
            "{ kind = \"rise\", law = \"4-5-6-7\", duration = 93.0, coefficients = [1.0] }",
            "cam.lift.segments[0].coefficients",
            "applies only with law = \"polynomial\"",
        ),
        (
            "{ kind = \"rise\", law = \"polynomial\", duration = 93.0, top = \"sideways\" }",
            "cam.lift.segments[0].top",
            "sideways",
        ),
        (
            "{ kind = \"rise\", law = \"polynomial\", duration = 93.0, knots = [0.5] }",
            "cam.lift.segments[0].knots",
            "applies only with law = \"acceleration\"",
        ),
        (
            // A large late coefficient makes the solved ones pull the velocity negative.
            "{ kind = \"rise\", law = \"polynomial\", duration = 93.0, coefficients = [0.0, 0.0, 0.0, 1e6] }",
            "cam.lift.segments[0].coefficients",
            "reverses",
        ),
        (
            "{ kind = \"rise\", law = \"polynomial\", duration = 93.0, coefficients = [1e13] }",
            "cam.lift.segments[0].coefficients",
            "at most 1e12",
        ),
    ];
    for (seg, field, why) in cases {
        let p = write(d.path(), "bad.toml", &src.replacen(rise, seg, 1));
        let out = d.path().join("out");
        fails_naming(
            &["synth", p.to_str().unwrap(), "-o", out.to_str().unwrap()],
            &["bad.toml:49:", field, why],
        );
        assert!(!out.exists(), "nothing written for {seg}");
    }
    // Without coefficients and with a dwell top the law is 6-7-8-9-10-11: the same lift.
    let a = write(
        d.path(),
        "poly.toml",
        &src.replace("law = \"4-5-6-7\"", "law = \"polynomial\", top = \"dwell\""),
    );
    let b = write(
        d.path(),
        "closed.toml",
        &src.replace("law = \"4-5-6-7\"", "law = \"6-7-8-9-10-11\""),
    );
    let lift = |p: &std::path::Path| {
        let o = hvvt(&["check", "--json", p.to_str().unwrap()]);
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        v["events"][0]["events"][0]["acc_min_mm_per_rad2"]
            .as_f64()
            .unwrap()
    };
    let (pa, pb) = (lift(&a), lift(&b));
    assert!((pa - pb).abs() < 1e-6 * pb.abs(), "{pa} vs {pb}");
}

#[test]
fn bad_optimise_input_names_the_flag_or_field() {
    let spec = od4567();
    let s = spec.to_str().unwrap();
    // An event no flank fits: the optimiser's reason, needed against budget degrees.
    for law in ["4-5-6-7", "acceleration", "best"] {
        fails_naming(
            &["optimise", s, "--event", "10", "--law", law],
            &["--event 10", "infeasible", "need", "the budget is 10.0000°"],
        );
    }
    fails_naming(
        &["optimise", s, "--event", "400"],
        &["--event 400", "(0°, 360°]"],
    );
    fails_naming(
        &["optimise", s, "--law", "sideways"],
        &["--law sideways", "4-5-6-7"],
    );
    fails_naming(
        &["optimise", s, "--curve", "crank"],
        &["--curve crank", "eccentric"],
    );
    // The [optimise] table's fields, located.
    let d = tempfile::tempdir().unwrap();
    let src = reference_text();
    for (table, field, why) in [
        ("law = \"sideways\"", "optimise.law", "unknown law"),
        (
            "continuity = \"snap\"",
            "optimise.continuity",
            "unknown continuity",
        ),
        (
            "positive_intervals = 1",
            "optimise.positive_intervals",
            "2 to 64",
        ),
        ("event = 100.0", "optimise.event", "infeasible"),
        (
            "min_pitch_radius = 30.0",
            "optimise.min_pitch_radius",
            "base pitch circle",
        ),
    ] {
        let p = write(
            d.path(),
            "opt.toml",
            &format!("{src}\n[optimise]\n{table}\n"),
        );
        fails_naming(
            &["optimise", p.to_str().unwrap()],
            &["opt.toml:", field, why],
        );
    }
    // A limit out of range names the [limits] field.
    let p = write(
        d.path(),
        "lim.toml",
        &src.replace("[export]", "[limits]\nacc_min = 5.0\n\n[export]"),
    );
    fails_naming(
        &["optimise", p.to_str().unwrap()],
        &["lim.toml:", "limits.acc_min", "negative"],
    );
    // A curve that is not one event needs --event.
    let second = profile("second-event.toml");
    fails_naming(
        &["optimise", second.to_str().unwrap()],
        &["optimise.event", "2 rises"],
    );
    let o = hvvt(&[
        "optimise",
        second.to_str().unwrap(),
        "--event",
        "300",
        "--law",
        "4-5-6-7",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// The 4-5-6-7 law's `Ca` (= `|Ca⁻|`, symmetric law): 84√5/25.
const CA_4567: f64 = 84.0 * 2.236_067_977_499_79 / 25.0;

#[test]
fn a_picked_event_is_fitted_with_its_own_lift_and_the_rest_of_the_curve_is_kept() {
    // profiles/second-event.toml's cam: the 9 mm main event, then a 1.5 mm second event of 25°
    // flanks (50° in all). Event 2 under exhaust-side limits, 4-5-6-7: acc_min binds.
    let d = tempfile::tempdir().unwrap();
    let src = std::fs::read_to_string(profile("second-event.toml")).unwrap();
    let spec = write(
        d.path(),
        "second.toml",
        &format!(
            "{src}\n[limits]\nacc_max = 200.0\nacc_min = -80.0\njerk_max = 100000.0\n\n\
             [optimise]\nevent_index = 2\nlaw = \"4-5-6-7\"\n"
        ),
    );
    let v = optimise_json(&[spec.to_str().unwrap()]);
    let truth = (1.5 * CA_4567 / 80.0).sqrt().to_degrees();
    let rise = v["rise_deg"].as_f64().unwrap();
    assert!((rise - truth).abs() < 1e-9 * truth, "{rise} vs {truth}");
    assert_eq!(v["lift_mm"].as_f64().unwrap(), 1.5);
    assert_eq!(v["event_deg"].as_f64().unwrap(), 50.0);
    assert_eq!(v["lead_deg"].as_f64().unwrap(), 170.0);
    assert_eq!(v["event_index"].as_u64(), Some(2));
    assert_eq!(v["active"], "acc_min");
    let toml = v["segments_toml"].as_str().unwrap();
    // The main event and the dwells around the second event as the spec gives them.
    for kept in [
        "{ kind = \"rise\", law = \"4-5-6-7\", duration = 65.0 }",
        "{ kind = \"fall\", law = \"4-5-6-7\", duration = 65.0 }",
        "{ kind = \"dwell\", duration = 40.0 }",
        "{ kind = \"dwell\", duration = 140.0 }",
    ] {
        assert!(toml.contains(kept), "{kept} in {toml}");
    }
    let flank = format!("{:.6}", (rise * 1e6).ceil() / 1e6);
    assert!(
        toml.contains(&format!(
            "{{ kind = \"rise\", law = \"4-5-6-7\", duration = {flank}, to = 1.5 }}"
        )),
        "{toml}"
    );
    // Pasted back: the main event is unchanged, the second event peaks at 1.5 mm on the new
    // flanks.
    let pasted = write(
        d.path(),
        "pasted.toml",
        &with_segments(&std::fs::read_to_string(&spec).unwrap(), "cam.lift", toml),
    );
    let before = Loaded::read(&spec).unwrap().synthesize().unwrap();
    let after = Loaded::read(&pasted).unwrap().synthesize().unwrap();
    for i in 0..=1700 {
        let t = (i as f64 * 0.1).to_radians();
        assert_eq!(after.cam_lift.eval(t).v, before.cam_lift.eval(t).v, "{t}");
    }
    let f = (rise * 1e6).ceil() / 1e6;
    let top = after.cam_lift.eval((170.0 + f + 1e-3).to_radians()).v;
    assert!((top - 1.5).abs() < 1e-12, "{top}");
    let end = after.cam_lift.eval((220.0f64 + 1e-3).to_radians()).v;
    assert!(end.abs() < 1e-12, "{end}");
}

#[test]
fn a_fall_under_its_own_limits_is_shaped_separately_and_the_plateau_takes_the_rest() {
    // A gentle-topped fall: half the deceleration of the rise's limit.
    let d = tempfile::tempdir().unwrap();
    let spec = write(
        d.path(),
        "asym.toml",
        &format!("{}\n[optimise]\nfall_acc_min = -13.0\n", reference_text()),
    );
    let v = optimise_json(&[spec.to_str().unwrap(), "--law", "4-5-6-7"]);
    let rise_truth = (9.0 * CA_4567 / 26.0).sqrt().to_degrees();
    let fall_truth = (9.0 * CA_4567 / 13.0).sqrt().to_degrees();
    let (rise, fall) = (
        v["rise_deg"].as_f64().unwrap(),
        v["fall_deg"].as_f64().unwrap(),
    );
    assert!((rise - rise_truth).abs() < 1e-9 * rise_truth, "{rise}");
    assert!((fall - fall_truth).abs() < 1e-9 * fall_truth, "{fall}");
    let plateau = v["plateau_deg"].as_f64().unwrap();
    assert!((plateau - (306.0 - rise - fall)).abs() < 1e-9, "{plateau}");
    assert_eq!(v["active"], "acc_min");
    assert_eq!(v["fall_active"], "acc_min");
    let fb = v["fall_bounds"].as_array().unwrap();
    let fall_min = fb.iter().find(|b| b["name"] == "acc_min").unwrap();
    assert!((fall_min["value"].as_f64().unwrap() + 13.0).abs() < 1e-9);
    assert_eq!(fall_min["limit"].as_f64().unwrap(), -13.0);
    // The pasted curve: rise and fall of their own durations, 360° in all, and the fall's
    // deceleration within its own limit on the synthesised curve.
    let toml = v["segments_toml"].as_str().unwrap();
    let fall_micro = format!("{:.6}", (fall * 1e6).ceil() / 1e6);
    assert!(
        toml.contains(&format!(
            "{{ kind = \"fall\", law = \"4-5-6-7\", duration = {fall_micro} }}"
        )),
        "{toml}"
    );
    let pasted = write(
        d.path(),
        "pasted.toml",
        &with_segments(&reference_text(), "cam.lift", toml),
    );
    let design = Loaded::read(&pasted).unwrap().synthesize().unwrap();
    let lead = v["lead_deg"].as_f64().unwrap();
    let fall_start = lead + (rise * 1e6).ceil() / 1e6 + (306.0 - rise - fall);
    let mut fall_min_acc = f64::INFINITY;
    for i in 0..=1000 {
        let t = (fall_start - 1.0 + (fall + 2.0) * i as f64 / 1000.0).to_radians();
        fall_min_acc = fall_min_acc.min(design.cam_lift.eval(t).d2);
    }
    assert!(fall_min_acc >= -13.0 - 1e-6, "{fall_min_acc}");
    assert!(
        fall_min_acc < -12.9,
        "the fall uses its limit: {fall_min_acc}"
    );
    // The text form shows both tables.
    let o = hvvt(&["optimise", spec.to_str().unwrap(), "--law", "4-5-6-7"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("shaped under the fall's own limits"),
        "{text}"
    );
    assert!(text.contains("fall bound"), "{text}");
}

#[test]
fn bad_event_index_and_fall_limits_name_the_field() {
    let d = tempfile::tempdir().unwrap();
    let second = std::fs::read_to_string(profile("second-event.toml")).unwrap();
    for (table, field, why) in [
        ("event_index = 3", "optimise.event_index", "no event 3"),
        ("event_index = 0", "optimise.event_index", "count from 1"),
        (
            "event_index = 1\nevent = 100.0",
            "optimise.event",
            "event_index",
        ),
        ("fall_acc_min = 5.0", "optimise.fall_acc_min", "negative"),
        ("fall_acc_max = -1.0", "optimise.fall_acc_max", "positive"),
    ] {
        let p = write(
            d.path(),
            "bad.toml",
            &format!("{second}\n[optimise]\n{table}\n"),
        );
        fails_naming(
            &["optimise", p.to_str().unwrap()],
            &["bad.toml:", field, why],
        );
    }
}

/// `s` (a `segments = [...]` block) with the durations of its rise and fall × `k` and the
/// plateau between them taking the difference.
fn flanks_scaled(block: &str, k: f64) -> String {
    let mut gained = 0.0;
    let mut lines: Vec<String> = Vec::new();
    for line in block.lines() {
        let kind = ["rise", "fall"]
            .into_iter()
            .find(|k| line.contains(&format!("kind = \"{k}\"")));
        let Some(_) = kind else {
            lines.push(line.to_string());
            continue;
        };
        let at = line.find("duration = ").unwrap() + "duration = ".len();
        let end = at + line[at..].find(',').unwrap();
        let d: f64 = line[at..end].parse().unwrap();
        gained += d * (k - 1.0);
        lines.push(format!("{}{:.6}{}", &line[..at], d * k, &line[end..]));
    }
    let i = lines
        .iter()
        .position(|l| l.contains("kind = \"plateau\""))
        .expect("a plateau");
    let l = &lines[i];
    let at = l.find("duration = ").unwrap() + "duration = ".len();
    let end = at + l[at..].find(' ').unwrap();
    let d: f64 = l[at..end].parse().unwrap();
    lines[i] = format!("{}{:.6}{}", &l[..at], d - gained, &l[end..]);
    lines.join("\n") + "\n"
}

/// The motion rows of `hvvt check --json` on `spec`: (acc_max, acc_min, jerk_max) as
/// (value, pass).
fn motion_rows(spec: &Path) -> [(f64, bool); 3] {
    let o = hvvt(&["check", spec.to_str().unwrap(), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&o.stderr)));
    let row = |name: &str| {
        let r = v["limits"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["name"] == name)
            .unwrap();
        (r["value"].as_f64().unwrap(), r["pass"].as_bool().unwrap())
    };
    [row("acc_max"), row("acc_min"), row("jerk_max")]
}

#[test]
fn an_eccentric_optimum_is_judged_with_the_cam_and_slowed_until_the_superposition_holds() {
    // Lift reduction: the eccentric's fall superimposes on the cam's closing, so the curve-alone
    // optimum (within acc_min -26 by itself) breaks -26 with the cam; the stretched flanks meet
    // it, as `hvvt check` on the pasted spec confirms, and 0.2 % faster flanks break it again.
    let d = tempfile::tempdir().unwrap();
    let spec = profile("lift-reduction.toml");
    let v = optimise_json(&[spec.to_str().unwrap(), "--curve", "eccentric"]);
    let w = &v["with_cam"];
    assert_eq!(w["alone"]["meets_limits"], false, "{w}");
    assert!(
        w["alone"]["acc_min"]["value"].as_f64().unwrap() < -30.0,
        "{w}"
    );
    assert_eq!(w["meets_limits"], true, "{w}");
    let k = w["factor"].as_f64().unwrap();
    assert!(k > 1.05, "{k}");
    let judged_min = w["judged"]["acc_min"]["value"].as_f64().unwrap();
    assert!(
        (-26.0..-25.9).contains(&judged_min),
        "{judged_min}: the bound binds"
    );

    let src = std::fs::read_to_string(&spec).unwrap();
    let block = v["segments_toml"].as_str().unwrap();
    let pasted = write(
        d.path(),
        "pasted.toml",
        &with_segments(&src, "eccentric.lift", block),
    );
    for (name, (value, pass)) in ["acc_max", "acc_min", "jerk_max"]
        .iter()
        .zip(motion_rows(&pasted))
    {
        assert!(pass, "{name} {value} with the stretched eccentric");
    }
    let faster = write(
        d.path(),
        "faster.toml",
        &with_segments(&src, "eccentric.lift", &flanks_scaled(block, 0.998)),
    );
    let [_, (acc_min, pass), _] = motion_rows(&faster);
    assert!(!pass, "0.2 % faster flanks still meet acc_min: {acc_min}");
}

#[test]
fn an_eccentric_optimum_no_stretch_can_save_fails_with_exit_1_and_says_where() {
    // 4-5-6-7 on lift reduction: slower flanks reach into the cam's opening before acc_min
    // holds, so no factor meets the limits.
    let spec = profile("lift-reduction.toml");
    let o = hvvt(&[
        "optimise",
        spec.to_str().unwrap(),
        "--curve",
        "eccentric",
        "--law",
        "4-5-6-7",
    ]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("with the cam"), "{text}");
    assert!(text.contains("acc_min"), "{text}");
    assert!(text.contains("at phase"), "{text}");
    assert!(text.contains("no flank factor"), "{text}");
    assert!(text.contains("# paste into [eccentric.lift]"), "{text}");
}
