//! Opening and closing ramps on the input curves (issue 26, item 1): the valve opens and seats
//! at the ramp's velocity through the whole chain — spec, synthesis of both disks, the forward
//! solve of the mechanism — where the disk carrying the ramp opens or closes the valve.

use crate::profile;
use hvvt::spec::Loaded;
use hvvt_kinematics::{Mechanism, Run, RunOptions};

/// The reference spec with an opening ramp on the cam's rise and a closing ramp on the
/// eccentric's fall (0.2 mm at 0.5 mm/rad).
fn ramped_reference() -> Loaded {
    let path = profile("opening-duration.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut out = String::new();
    let mut section = "";
    for line in text.lines() {
        if line.starts_with('[') {
            section = if line.starts_with("[cam.lift]") {
                "cam"
            } else if line.starts_with("[eccentric.lift]") {
                "eccentric"
            } else {
                ""
            };
        }
        let ramped = match section {
            "cam" if line.contains("kind = \"rise\"") => Some(line.replacen(
                "kind = \"rise\",",
                "kind = \"rise\", ramp = { height = 0.2, velocity = 0.5 },",
                1,
            )),
            "eccentric" if line.contains("kind = \"fall\"") => Some(line.replacen(
                "kind = \"fall\",",
                "kind = \"fall\", ramp = { height = 0.2, velocity = 0.5 },",
                1,
            )),
            _ => None,
        };
        out += ramped.as_deref().unwrap_or(line);
        out.push('\n');
    }
    assert_eq!(out.matches("ramp = {").count(), 2, "both ramps written");
    Loaded::parse(&path, out).unwrap()
}

/// At a phase inside the usable range the cam opens and the eccentric closes the valve: the
/// first lifted sample leaves at +0.5 mm/rad and the last one seats at −0.5 mm/rad, the ramp's
/// velocity, where the dwell-to-dwell reference leaves and seats at zero velocity.
#[test]
fn the_valve_opens_and_seats_at_the_ramp_velocity() {
    let loaded = ramped_reference();
    let design = loaded.synthesize().unwrap();
    let mech = Mechanism::from_design(&design);
    let opts = RunOptions {
        step: 0.05f64.to_radians(),
        ..RunOptions::default()
    };
    for phase in [80.0f64, 110.0, 140.0] {
        let run = Run::simulate(&mech, phase.to_radians(), &opts).unwrap();
        // Samples on the ramps' constant-velocity stretch (lift between 0.05 and 0.15 mm).
        let on_ramp = |rising: bool| -> Vec<f64> {
            run.lift
                .iter()
                .zip(&run.velocity)
                .filter(|(l, v)| (0.05..0.15).contains(*l) && ((**v > 0.0) == rising))
                .map(|(_, v)| *v)
                .collect()
        };
        let (up, down) = (on_ramp(true), on_ramp(false));
        assert!(
            up.len() >= 5 && down.len() >= 5,
            "phase {phase}: {} {}",
            up.len(),
            down.len()
        );
        for v in &up {
            assert!(
                (v - 0.5).abs() < 1e-6,
                "phase {phase}: opening at {v} mm/rad"
            );
        }
        for v in &down {
            assert!(
                (v + 0.5).abs() < 1e-6,
                "phase {phase}: seating at {v} mm/rad"
            );
        }
        // Full lift and the closed-form ramp height: the event is the reference's.
        assert!((run.summary.max_lift - 9.0).abs() < 1e-6);
    }
}

/// A ramp the flank cannot carry is refused at its field, saying what fits.
#[test]
fn a_ramp_too_fast_for_its_flank_is_refused_at_its_field() {
    let path = profile("opening-duration.toml");
    let text = std::fs::read_to_string(&path).unwrap().replacen(
        "{ kind = \"rise\",",
        "{ kind = \"rise\", ramp = { height = 0.5, velocity = 40.0 },",
        1,
    );
    // Every command validates the whole spec on reading it: the refusal comes with the parse.
    let Err(e) = Loaded::parse(&path, text) else {
        panic!("a ramp of 40 mm/rad on a 67° flank of 9 mm was accepted");
    };
    let e = e.message;
    assert!(e.contains("cam.lift.segments[0].ramp"), "{e}");
    assert!(e.contains("carries the flank past its lift"), "{e}");
    assert!(e.contains("mm/rad fits"), "{e}");
}

/// The optimiser shapes dwell-to-dwell flanks: an event with a ramp is refused rather than
/// pasted back without it.
#[test]
fn optimise_refuses_an_event_with_a_ramp() {
    let d = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(profile("opening-duration.toml"))
        .unwrap()
        .replacen(
            "{ kind = \"rise\",",
            "{ kind = \"rise\", ramp = { height = 0.2, velocity = 0.5 },",
            1,
        );
    let spec = d.path().join("ramped.toml");
    std::fs::write(&spec, text).unwrap();
    let o = crate::hvvt(&["optimise", spec.to_str().unwrap(), "--law", "4-5-6-7"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("segment 1 has a ramp"), "{err}");
}

/// The pair search writes both curves anew: a spec with a ramp is refused at the ramp's field.
#[test]
fn the_pair_search_refuses_a_ramped_curve() {
    let d = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(profile("lift-reduction.toml")).unwrap();
    let at = text.find("[eccentric.lift]").unwrap();
    let fall = at + text[at..].find("{ kind = \"fall\",").unwrap();
    let text = format!(
        "{}{{ kind = \"fall\", ramp = {{ height = 0.2, velocity = 0.5 }},{}",
        &text[..fall],
        &text[fall + "{ kind = \"fall\",".len()..]
    );
    let spec = d.path().join("ramped.toml");
    std::fs::write(&spec, text).unwrap();
    let o = crate::hvvt(&[
        "optimise",
        spec.to_str().unwrap(),
        "--pair",
        "--evaluations",
        "1",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("eccentric.lift.segments[2].ramp"), "{err}");
}
