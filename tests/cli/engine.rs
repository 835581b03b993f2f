//! `hvvt engine` (docs/engine.md): the files of a run, the figures in its JSON against the
//! load target and the conservation bounds, and its refusals located in the spec.

use super::{hvvt, profile, root};
use std::path::{Path, PathBuf};

/// The exhaust profile with `from` replaced by `to`, in `dir` beside a copy of its intake
/// lift table.
fn exhaust_variant(dir: &Path, from: &str, to: &str) -> PathBuf {
    let src = std::fs::read_to_string(profile("exhaust-second-event.toml")).unwrap();
    assert!(src.contains(from), "profile has no {from:?}");
    std::fs::create_dir_all(dir.join("engine")).unwrap();
    std::fs::copy(
        root().join("profiles/engine/intake-fixed.csv"),
        dir.join("engine/intake-fixed.csv"),
    )
    .unwrap();
    let p = dir.join("variant.toml");
    std::fs::write(&p, src.replacen(from, to, 1)).unwrap();
    p
}

fn refused(spec: &Path, out: &Path, phase: &str, wants: &[&str]) {
    let o = hvvt(&[
        "engine",
        spec.to_str().unwrap(),
        "--phase",
        phase,
        "-o",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    for w in wants {
        assert!(err.contains(w), "{w:?} not in {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
    assert!(!out.exists(), "nothing written on an error");
}

#[test]
fn refusals_are_located() {
    let t = tempfile::tempdir().unwrap();
    let out = t.path().join("out");
    let spec = exhaust_variant(t.path(), "bore = 86.0 ", "bore = -86.0 ");
    refused(
        &spec,
        &out,
        "60",
        &[
            "variant.toml:",
            "engine.cylinder.bore",
            "must lie in [10, 1000] mm",
        ],
    );
    let spec = exhaust_variant(
        t.path(),
        "count = 2\n\n[engine.combustion]",
        "count = 2\nlift = \"x.csv\"\n\n[engine.combustion]",
    );
    refused(
        &spec,
        &out,
        "60",
        &[
            "engine.exhaust.lift",
            "this design drives the exhaust valves",
        ],
    );
    let spec = exhaust_variant(t.path(), "engine/intake-fixed.csv", "engine/none.csv");
    refused(
        &spec,
        &out,
        "60",
        &["engine.intake.lift", "none.csv", "cannot read"],
    );
    let spec = exhaust_variant(t.path(), "bmep = 2.0 ", "bmep = 60.0 ");
    refused(
        &spec,
        &out,
        "60",
        &[
            "phase 60.00°",
            "BMEP 60 bar out of reach",
            "intake pressures 0.100..2.500 bar",
        ],
    );
    let spec = exhaust_variant(t.path(), "start = -15.0", "start = -170.0");
    refused(
        &spec,
        &out,
        "60",
        &["is open at crank", "where the charge must be trapped"],
    );
    // A bad row of the other side's table: its file and line.
    let spec = exhaust_variant(t.path(), "bore = 86.0 ", "bore = 86.0 ");
    let csv = t.path().join("engine/intake-fixed.csv");
    let text = std::fs::read_to_string(&csv)
        .unwrap()
        .replacen("-4.5,0.000459", "-4.5,abc", 1);
    std::fs::write(&csv, text).unwrap();
    refused(
        &spec,
        &out,
        "60",
        &[
            "intake-fixed.csv:7:",
            "engine.intake.lift",
            "not two finite numbers",
        ],
    );
    refused(
        &profile("opening-duration.toml"),
        &out,
        "60",
        &["needs an [engine] section"],
    );
}

/// One phase: every file of the set, and the JSON's figures: the load target met within its
/// tolerance, mass and energy conserved within the model's stated bounds.
#[test]
fn one_phase_writes_the_set() {
    let t = tempfile::tempdir().unwrap();
    let out = t.path().join("out");
    let o = hvvt(&[
        "engine",
        profile("exhaust-second-event.toml").to_str().unwrap(),
        "--phase",
        "60",
        "-o",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "engine_phase_60.0.csv",
        "engine.json",
        "engine_pv.svg",
        "engine_flows.svg",
        "engine_residual.svg",
        "engine_pumping.svg",
        "engine_fresh.svg",
        "engine_report.html",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let p = &doc["points"][0];
    assert!((p["bmep_bar"].as_f64().unwrap() - 2.0).abs() <= 0.001);
    let xr = p["residual_fraction"].as_f64().unwrap();
    assert!(xr > 0.12 && xr < 0.6, "{xr}");
    assert!(p["mass_error"].as_f64().unwrap() < 1e-9);
    assert!(p["energy_error"].as_f64().unwrap() < 1e-5);
    // PMEP = IMEP gross − IMEP net, BMEP = IMEP net − FMEP.
    let g = |k: &str| p[k].as_f64().unwrap();
    assert!((g("pmep_bar") - (g("imep_gross_bar") - g("imep_net_bar"))).abs() < 1e-12);
    assert!((g("bmep_bar") - (g("imep_net_bar") - g("fmep_bar"))).abs() < 1e-12);
    let csv = std::fs::read_to_string(out.join("engine_phase_60.0.csv")).unwrap();
    assert!(csv.starts_with("crank_angle_deg,volume_cm3,pressure_bar,"));
}

/// The other side as another spec (`lift_spec` at `lift_phase`) gives what the same side's
/// `hvvt lift-table --format csv` at that phase gives as a table: the same JSON.
#[test]
fn other_side_as_a_spec_equals_its_lift_table() {
    let t = tempfile::tempdir().unwrap();
    let engine_dir = root().join("profiles/engine");
    let src = std::fs::read_to_string(engine_dir.join("opening-duration-engine.toml")).unwrap();
    let table_dir = t.path().join("tables");
    let o = hvvt(&[
        "lift-table",
        profile("exhaust-second-event.toml").to_str().unwrap(),
        "--phase",
        "90",
        "--format",
        "csv",
        "-o",
        table_dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let by_table = t.path().join("by_table.toml");
    let table = table_dir.join("lift_phase_90.0.csv");
    std::fs::write(
        &by_table,
        src.replacen(
            "lift = \"exhaust-fixed.csv\"",
            &format!("lift = {:?}", table.to_str().unwrap()),
            1,
        ),
    )
    .unwrap();
    let by_spec = t.path().join("by_spec.toml");
    let other = profile("exhaust-second-event.toml");
    std::fs::write(
        &by_spec,
        src.replacen(
            "lift = \"exhaust-fixed.csv\"",
            &format!(
                "lift_spec = {:?}\nlift_phase = 90.0",
                other.to_str().unwrap()
            ),
            1,
        ),
    )
    .unwrap();
    let run = |spec: &Path, out: &str| {
        let o = hvvt(&[
            "engine",
            spec.to_str().unwrap(),
            "--phase",
            "130",
            "-o",
            t.path().join(out).to_str().unwrap(),
            "--json",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        o.stdout
    };
    assert_eq!(run(&by_table, "a"), run(&by_spec, "b"));
}

/// `hvvt report` carries the engine loop's section (Figure 15 in kind) when the spec describes
/// the engine, over the report's own phases, and none when it does not.
#[test]
fn the_report_has_the_engine_section_when_the_spec_describes_the_engine() {
    let d = tempfile::tempdir().unwrap();
    let run = |profile_name: &str| {
        let out = d.path().join(format!("{profile_name}.html"));
        let o = crate::hvvt(&[
            "report",
            crate::profile(profile_name).to_str().unwrap(),
            "--phase",
            "60:90:30",
            "-o",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(out).unwrap()
    };
    let with = run("exhaust-second-event.toml");
    assert!(
        with.contains("Gas exchange of one cylinder"),
        "no engine section"
    );
    let without = run("opening-duration.toml");
    assert!(!without.contains("Gas exchange of one cylinder"));
}
