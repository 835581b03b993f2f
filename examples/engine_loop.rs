//! The engine loop from Rust: the gas exchange of one cylinder driven by the designed lift.
//! First an engine built in code (the engine crate knows nothing about cams: lift comes in
//! against crank angle), then the design of a spec at two phases with the load target of its
//! `[engine]` section (docs/engine.md).
//!
//!     cargo run --example engine_loop [SPEC]   (default: profiles/exhaust-second-event.toml)

use hvvt::spec::Loaded;
use hvvt_engine::{
    run_all, Combustion, Cylinder, Engine, Friction, Gases, LiftCurve, Plenum, Solver, Valves,
    Wiebe, DEFAULT_CD,
};
use hvvt_kinematics::lift_table::LiftTable;
use hvvt_kinematics::{Mechanism, Run, RunOptions};
use std::path::PathBuf;

/// A sine-squared event from `open` to `close` (degCA from gas-exchange TDC), `max` m.
fn event(open: f64, close: f64, max: f64) -> Result<LiftCurve, hvvt_engine::EngineError> {
    let deg: Vec<f64> = (0..=220)
        .map(|i| open + (close - open) * i as f64 / 220.0)
        .collect();
    let lift = deg
        .iter()
        .map(|d| {
            max * (std::f64::consts::PI * (d - open) / (close - open))
                .sin()
                .powi(2)
        })
        .collect();
    LiftCurve::new("example", deg, lift)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // 1. An engine in code: 0.5 L, four valves, throttled to 0.5 bar at 2000 rpm.
    let engine = Engine {
        cylinder: Cylinder {
            bore: 0.086,
            stroke: 0.086,
            con_rod: 0.1435,
            compression_ratio: 10.5,
        },
        rpm: 2000.0,
        intake: Valves {
            diameter: 0.030,
            count: 2,
            lift: event(-5.0, 215.0, 0.009)?,
            cd: DEFAULT_CD.to_vec(),
        },
        exhaust: Valves {
            diameter: 0.026,
            count: 2,
            lift: event(-200.0, 10.0, 0.008)?,
            cd: DEFAULT_CD.to_vec(),
        },
        intake_plenum: Plenum {
            pressure: 0.5e5,
            temperature: 300.0,
        },
        exhaust_plenum: Plenum {
            pressure: 1.03e5,
            temperature: 800.0,
        },
        port_volume: [5e-5, 5e-5],
        combustion: Some(Combustion {
            wiebe: Wiebe {
                start_deg: 345.0,
                duration_deg: 50.0,
                a: 5.0,
                m: 2.0,
            },
            lhv: 44.3e6,
            afr: 15.1,
            efficiency: 0.95,
        }),
        wall_temperature: Some(450.0),
        friction: Friction {
            coefficients: [0.97, 0.15, 0.05],
        },
        gases: Gases::default(),
    };
    let r = engine.run(&Solver::default())?;
    println!(
        "in code: residual {:.2} %, volumetric efficiency {:.3}, IMEP net {:.3} bar, PMEP {:.3} bar, \
         BMEP {:.3} bar after {} cycles (energy balance {:.1e})",
        100.0 * r.residual_fraction,
        r.volumetric_efficiency,
        r.imep_net / 1e5,
        r.pmep / 1e5,
        r.bmep / 1e5,
        r.cycles,
        r.energy_error
    );

    // 2. A spec's design: its lift at two phases, on its [engine] timing, at its load target.
    let spec = std::env::args().nth(1).map_or_else(
        || PathBuf::from("profiles/exhaust-second-event.toml"),
        PathBuf::from,
    );
    let loaded = Loaded::read(&spec)?;
    let setup = loaded.engine_setup()?;
    let timing = loaded.engine().ok_or("the spec has no [engine]")?;
    let design = loaded.synthesize()?;
    let mech = Mechanism::from_design(&design);
    let options = RunOptions {
        event: design.event_window(),
        ..RunOptions::default()
    };
    let mut points = Vec::new();
    for phase in [40.0f64, 90.0] {
        let run = Run::simulate(&mech, phase.to_radians(), &options)?;
        let table = LiftTable::from_run(&run, &[], Some(&timing))?;
        let lift = table.lift.iter().map(|l| l * 1e-3).collect();
        points.push((
            phase,
            setup.with_lift(LiftCurve::new("design", table.crank_deg, lift)?),
        ));
    }
    let results = run_all(&points, &setup.solver, setup.load, 2).map_err(|(_, e)| e)?;
    for p in &results {
        println!(
            "phase {:>5.1}°: intake {:.4} bar, residual {:.2} %, trapped fresh {:.1} mg, PMEP {:.3} bar, BMEP {:.3} bar",
            p.label,
            p.intake_pressure / 1e5,
            100.0 * p.cycle.residual_fraction,
            p.cycle.trapped_fresh * 1e6,
            p.cycle.pmep / 1e5,
            p.cycle.bmep / 1e5
        );
    }
    Ok(())
}
