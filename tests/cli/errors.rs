//! Bad input: one clear message naming the field (file:line:column) or the cam angle, exit
//! code 2, no panic, no output.

use crate::{hvvt, profile, variant};

fn fails_cleanly(args: &[&str], out_dir: &std::path::Path, needles: &[&str]) {
    let o = hvvt(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "stderr: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for n in needles {
        assert!(err.contains(n), "expected {n:?} in: {err}");
    }
    assert!(
        !out_dir.exists() || std::fs::read_dir(out_dir).unwrap().next().is_none(),
        "partial output in {}",
        out_dir.display()
    );
}

#[test]
fn a_negative_radius_names_the_field_and_its_line() {
    let d = tempfile::tempdir().unwrap();
    let spec = variant(
        d.path(),
        "base_radius = 16.0             # contour",
        "base_radius = -16.0            # contour",
    );
    let out = d.path().join("out");
    fails_cleanly(
        &["synth", spec.to_str().unwrap(), "-o", out.to_str().unwrap()],
        &out,
        &["variant.toml:", "cam.base_radius", "positive"],
    );
}

#[test]
fn a_missing_field_and_a_wrong_type_give_line_and_column() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    let spec = variant(d.path(), "max_lift = 9.0 ", "max_lift = \"nine\" ");
    fails_cleanly(
        &["synth", spec.to_str().unwrap(), "-o", out.to_str().unwrap()],
        &out,
        &["variant.toml:", "invalid type"],
    );
    let spec = variant(
        d.path(),
        "roller_radius = 8.0\nbore_diameter = 17.0           # modular",
        "bore_diameter = 17.0           # modular",
    );
    fails_cleanly(
        &["synth", spec.to_str().unwrap(), "-o", out.to_str().unwrap()],
        &out,
        &["roller_radius"],
    );
}

#[test]
fn a_roller_off_its_base_circle_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    let spec = variant(
        d.path(),
        "cam_roller = [22.0, 53.0]",
        "cam_roller = [22.0, 54.0]",
    );
    fails_cleanly(
        &["synth", spec.to_str().unwrap(), "-o", out.to_str().unwrap()],
        &out,
        &["lever.cam_roller", "base circle"],
    );
}

#[test]
fn a_wrong_eccentric_lift_reports_the_margin() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    let spec = variant(
        d.path(),
        "roller_radius = 8.0\nbore_diameter = 17.0\n\n[eccentric.lift]",
        "roller_radius = 8.0\nbore_diameter = 17.0\nmax_lift = 4.0\n\n[eccentric.lift]",
    );
    fails_cleanly(
        &["synth", spec.to_str().unwrap(), "-o", out.to_str().unwrap()],
        &out,
        &["eccentric.max_lift", "margin"],
    );
}

#[test]
fn a_lever_that_jams_is_refused() {
    // A cam lift that pushes the roller off the guide: the circles no longer meet.
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    let spec = variant(d.path(), "max_lift = 8.0   ", "max_lift = 80.0  ");
    fails_cleanly(
        &["synth", spec.to_str().unwrap(), "-o", out.to_str().unwrap()],
        &out,
        &["cam.max_lift", "jams"],
    );
}

#[test]
fn segment_errors_name_the_segment() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    let spec = variant(
        d.path(),
        "{ kind = \"plateau\", duration = 140.0 }",
        "{ kind = \"plateau\", duration = 130.0 }",
    );
    fails_cleanly(
        &["synth", spec.to_str().unwrap(), "-o", out.to_str().unwrap()],
        &out,
        &["cam", "360"],
    );
    let spec = variant(
        d.path(),
        "{ kind = \"plateau\", duration = 140.0 }",
        "{ kind = \"rise\", law = \"4-5-6\", duration = 140.0 }",
    );
    fails_cleanly(
        &["synth", spec.to_str().unwrap(), "-o", out.to_str().unwrap()],
        &out,
        &["variant.toml:", "segment 2", "4-5-6-7"],
    );
}

#[test]
fn bad_options_exit_2() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    let spec = profile("opening-duration.toml");
    let s = spec.to_str().unwrap();
    fails_cleanly(
        &["simulate", s, "--phase", "abc", "-o", out.to_str().unwrap()],
        &out,
        &["--phase"],
    );
    fails_cleanly(
        &["simulate", s, "--step", "0.7", "-o", out.to_str().unwrap()],
        &out,
        &["step"],
    );
    fails_cleanly(
        &["simulate", "/nonexistent.toml", "-o", out.to_str().unwrap()],
        &out,
        &["cannot read"],
    );
    fails_cleanly(&["frobnicate"], &out, &["unrecognized"]);
}

/// Hostile specs and flags of issue 14 (found by hand and by `tests/cli/fuzz.rs`): each exits 2
/// with a message naming the place and the cause, and writes nothing.
#[test]
fn hostile_input_is_refused_with_place_and_cause() {
    let outline: String = (0..2000)
        .map(|k| format!("[{}.0, 1.0]", k % 7))
        .collect::<Vec<_>>()
        .join(", ");
    let outline = format!("outline = [{outline}]");
    // (profile, replacements, command after the spec, needles in stderr, forbidden in stderr)
    type Case<'a> = (
        &'a str,
        Vec<(&'a str, &'a str)>,
        Vec<&'a str>,
        Vec<&'a str>,
        Vec<&'a str>,
    );
    let cases: Vec<Case> = vec![
        // Seed 21, case 771: a 1e-9 mm valve lift gave an infinite stress; at least 0.1 mm now.
        (
            "opening-duration.toml",
            vec![(
                "max_lift = 9.0                 # V_max",
                "max_lift = 0.05 # V_max",
            )],
            vec!["check"],
            vec!["m.toml:@:", "valve.max_lift", "[0.1, 10000] mm"],
            vec![],
        ),
        // Seed 21, cases 466 and 931: a duration threshold above the valve's lift, so no event
        // ever opened; named where the spec sets it, else at valve.max_lift.
        (
            "opening-duration.toml",
            vec![("threshold = 0.3", "threshold = 9.5")],
            vec!["simulate"],
            vec![
                "m.toml:@:",
                "simulation.threshold",
                "below the valve's maximum lift 9 mm",
            ],
            vec![],
        ),
        (
            "opening-duration.toml",
            vec![
                (
                    "max_lift = 9.0                 # V_max",
                    "max_lift = 0.2 # V_max",
                ),
                ("threshold = 0.3", ""),
            ],
            vec!["check"],
            vec![
                "m.toml:@:",
                "valve.max_lift",
                "threshold 0.3 mm must lie below",
            ],
            vec![],
        ),
        (
            "opening-duration.toml",
            vec![],
            vec!["simulate", "--phase", "100", "--threshold", "9"],
            vec!["--threshold 9.0:", "below the valve's maximum lift 9 mm"],
            vec![],
        ),
        // Found by the fuzz test (seed 14, case 114): a 1e308 kg valve overflowed every force
        // to inf; every loads magnitude is now bounded (1e6 in its unit).
        // Seed 14, case 142: a 1e-308 mm rocker-roller contact divided the Hertz pressure to inf.
        (
            "opening-duration.toml",
            vec![("rocker_roller = 8.0", "rocker_roller = 1e-308")],
            vec!["check"],
            vec!["m.toml:@:", "loads.widths.rocker_roller", "contact width"],
            vec![],
        ),
        (
            "univalve.toml",
            vec![("valve_mass = 0.045", "valve_mass = 1e308")],
            vec!["check"],
            vec!["m.toml:@:", "loads.valve.valve_mass", "at most"],
            vec![],
        ),
        (
            "opening-duration.toml",
            vec![("center = [-2.0, 53.0]", "center = [-2.0, 53.0, 1.0]")],
            vec!["synth"],
            vec!["m.toml:@:", "exactly 2 numbers"],
            vec![],
        ),
        (
            "opening-duration.toml",
            vec![("phase = [65.0, 140.0]", "phase = [65.0, 140.0, 3.0]")],
            vec!["synth"],
            vec!["m.toml:", "exactly 2 numbers"],
            vec![],
        ),
        (
            "opening-duration.toml",
            vec![(
                "step = 0.1                     # disk",
                "step = 1e-9                    # disk",
            )],
            vec!["synth"],
            vec!["m.toml:@:", "synthesis.step", "0.01"],
            vec![],
        ),
        (
            "opening-duration.toml",
            vec![(
                "step = 0.1                     # cam",
                "step = 1e-308                  # cam",
            )],
            vec!["check"],
            vec!["simulation.step", "0.01"],
            vec![],
        ),
        (
            "opening-duration.toml",
            vec![("tolerance = 0.0002", "tolerance = 100.0")],
            vec!["synth"],
            vec!["export.tolerance", "0.1"],
            vec![],
        ),
        (
            "opening-duration.toml",
            vec![("tolerance = 0.0002", "tolerance = 1e308")],
            vec!["export"],
            vec!["export.tolerance"],
            vec![],
        ),
        (
            "opening-duration.toml",
            vec![("max_lift = 9.0 ", "max_lift = nan ")],
            vec!["synth"],
            vec!["m.toml:@:", "valve.max_lift"],
            vec!["cam.lift"],
        ),
        (
            "opening-duration.toml",
            vec![("[valve]", "[limits]\nacc_max = nan\n\n[valve]")],
            vec!["check"],
            vec!["limits.acc_max", "finite"],
            vec![],
        ),
        (
            "opening-duration.toml",
            vec![("[valve]", "[limits]\nacc_min = 5.0\n\n[valve]")],
            vec!["check"],
            vec!["limits.acc_min", "negative"],
            vec![],
        ),
        (
            "opening-duration.toml",
            vec![("[valve]", "[limits]\njerk_max = inf\n\n[valve]")],
            vec!["check"],
            vec!["limits.jerk_max"],
            vec![],
        ),
        (
            "opening-duration.toml",
            vec![("[valve]", "[limits]\nphase = [nan, 100.0]\n\n[valve]")],
            vec!["check"],
            vec!["m.toml:", "limits.phase"],
            vec!["--phase"],
        ),
        (
            "opening-duration.toml",
            vec![(
                "0.0, -0.9105624298312631, -0.9995400728113574",
                "0.0, -0.9105624298312631, 0.9995400728113574",
            )],
            vec!["synth"],
            vec!["cam.lift.segments[0].acceleration", "sign"],
            vec![],
        ),
        (
            "opening-duration.toml",
            vec![(
                "eccentric_roller = [22.0, 33.0]",
                "eccentric_roller = [22.0, 33.0]\naxle_bore_diameter = nan",
            )],
            vec!["export"],
            vec!["m.toml:", "lever.axle_bore_diameter"],
            vec![],
        ),
        (
            "opening-duration.toml",
            vec![(
                "outline = [[21.0, 36.0], [25.0, 36.0], [25.0, 49.0], [21.0, 49.0]]",
                &outline,
            )],
            vec!["check"],
            vec!["lever.outline", "1000"],
            vec![],
        ),
        (
            "opening-duration.toml",
            vec![(
                "roller_radius = 8.0\nbore_diameter = 17.0           # modular",
                "roller_radius = nan\nbore_diameter = 17.0           # modular",
            )],
            vec!["optimise"],
            vec!["m.toml:", "cam.roller_radius"],
            vec![],
        ),
        (
            "opening-duration.toml",
            vec![
                ("duration = 67.034013", "duration = 20.0"),
                ("duration = 85.931974", "duration = 132.965987"),
            ],
            vec!["synth"],
            vec!["cam.roller_radius", "undercut", "cam angle"],
            vec!["arc fit"],
        ),
        (
            "opening-duration.toml",
            vec![],
            vec!["simulate", "--step", "-0.1"],
            vec!["--step -0.1"],
            vec!["unexpected argument"],
        ),
        (
            "opening-duration.toml",
            vec![],
            vec!["simulate", "--phase", "100:100.3:0.05"],
            vec!["--phase", "lift_phase_100.0.csv"],
            vec![],
        ),
        (
            "opening-duration.toml",
            vec![],
            vec!["simulate", "--phase", "0:1e308:1e-300"],
            vec!["--phase", "3600"],
            vec![],
        ),
        (
            "opening-duration.toml",
            vec![],
            vec!["simulate", "--threshold", "-inf"],
            vec!["--threshold"],
            vec![],
        ),
        (
            "opening-duration.toml",
            vec![],
            vec!["export", "--point-spacing", "1e-9"],
            vec!["--point-spacing", "0.001"],
            vec![],
        ),
        (
            "opening-duration.toml",
            vec![],
            vec!["export", "--tolerance", "1e308"],
            vec!["--tolerance"],
            vec![],
        ),
        (
            "univalve.toml",
            vec![("offset = [-1.7, 2.95]", "offset = [0.0, 0.0]")],
            vec!["synth"],
            vec!["eccentric.offset", "eccentricity"],
            vec![],
        ),
    ];
    for (name, reps, cmd, needles, forbidden) in cases {
        let d = tempfile::tempdir().unwrap();
        let mut src = std::fs::read_to_string(profile(name)).unwrap();
        // `m.toml:@:` in a needle stands for the line of the first replacement, so the cases
        // do not break when a profile grows.
        let first_line = reps.first().map_or(0, |(from, _)| {
            src[..src.find(from).unwrap_or(0)].matches('\n').count() + 1
        });
        for (from, to) in &reps {
            assert!(src.contains(from), "{name} has no {from:?}");
            src = src.replacen(from, to, 1);
        }
        let located = format!("m.toml:{first_line}:");
        let needles: Vec<&str> = needles
            .iter()
            .map(|n| {
                if *n == "m.toml:@:" {
                    located.as_str()
                } else {
                    n
                }
            })
            .collect();
        let spec = d.path().join("m.toml");
        std::fs::write(&spec, src).unwrap();
        let out = d.path().join("out");
        let mut args: Vec<&str> = vec![cmd[0], spec.to_str().unwrap()];
        args.extend(&cmd[1..]);
        match cmd[0] {
            "check" | "optimise" => {}
            "export" => args.extend(["--dxf", out.to_str().unwrap()]),
            _ => args.extend(["-o", out.to_str().unwrap()]),
        }
        fails_cleanly(&args, &out, &needles);
        if forbidden.is_empty() {
            continue;
        }
        let err = String::from_utf8_lossy(&hvvt(&args).stderr).into_owned();
        for f in forbidden {
            assert!(!err.contains(f), "{f:?} in: {err}");
        }
    }
}

#[test]
fn layout_errors_say_what_to_change() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    // The eccentric mirrored across the lever line P1 → P2 (x = 22): its lift turns the lever
    // against the cam's, so no eccentric lift closes the zero-lift corners.
    let spec = variant(
        d.path(),
        "center = [45.182219831, 26.788342918]",
        "center = [-1.182219831, 26.788342918]",
    );
    fails_cleanly(
        &["synth", spec.to_str().unwrap(), "-o", out.to_str().unwrap()],
        &out,
        &[
            "variant.toml:64:10: eccentric.center",
            "turns the lever against the cam's",
            "put E on the other side of P2, e.g. mirrored across the lever line at (45.182, 26.788)",
        ],
    );
    // A cam lift the lever cannot follow: where it jams and which parts part company, not two
    // circles that do not meet.
    let spec = variant(d.path(), "max_lift = 8.0 ", "max_lift = 30.0 ");
    let o = hvvt(&["synth", spec.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    fails_cleanly(
        &["synth", spec.to_str().unwrap(), "-o", out.to_str().unwrap()],
        &out,
        &[
            "variant.toml:51:12: cam.max_lift",
            "the lever jams along the synthesis motion",
            "at cam lift 16.680 mm of 30.000 mm",
            "the lever folds over the eccentric",
        ],
    );
    assert!(!err.contains("do not meet"), "{err}");
}
