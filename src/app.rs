//! The dispatcher: parses the arguments and hands each command its inputs.

use crate::args::{Args, Command};
use crate::commands::{
    check, compare, compare_measured, demo, dynamics, engine, export, inspect, lift_table, loads,
    optimise, pair, report, simulate, synth, tolerance, windows,
};
use crate::error::AppError;
use clap::Parser;
use std::process::ExitCode;

pub use crate::error::EXIT_ERROR;

/// Parses the arguments and runs the command.
///
/// # Errors
///
/// The command's error (exit code 2 from `main`).
pub fn run() -> Result<ExitCode, AppError> {
    let args = Args::parse();
    match args.command {
        Command::Synth { spec, output } => synth::run(&spec, &output),
        Command::Simulate {
            spec,
            phase,
            output,
            step,
            threshold,
            json,
        } => simulate::run(
            &spec,
            &output,
            &simulate::Flags {
                phase: phase.as_deref(),
                step,
                threshold,
                json,
            },
        ),
        Command::Export {
            spec,
            dxf,
            format,
            tolerance,
            polylines,
            point_spacing,
        } => export::run(
            &spec,
            &dxf,
            &export::Flags {
                format: format.as_deref(),
                tolerance,
                polylines,
                point_spacing,
            },
        ),
        Command::Loads {
            spec,
            rpm,
            phase,
            output,
            json,
        } => loads::run(
            &spec,
            &output,
            &loads::Flags {
                rpm: rpm.as_deref(),
                phase: phase.as_deref(),
                json,
            },
        ),
        Command::Dynamics {
            spec,
            rpm,
            phase,
            output,
            json,
        } => dynamics::run(
            &spec,
            &output,
            &dynamics::Flags {
                rpm: rpm.as_deref(),
                phase: phase.as_deref(),
                json,
            },
        ),
        Command::Engine {
            spec,
            phase,
            output,
            json,
        } => engine::run(&spec, phase.as_deref(), &output, json),
        Command::Check { spec, json } => check::run(&spec, json),
        Command::Report {
            spec,
            phase,
            output,
            png,
        } => report::run(&spec, phase.as_deref(), &output, png.as_deref()),
        Command::Compare {
            a,
            b,
            output,
            json,
            at_lift,
        } => compare::run(&a, &b, &output, json, at_lift),
        Command::Optimise {
            spec,
            json,
            pair: true,
            evaluations,
            ..
        } => pair::run(&spec, evaluations, json),
        Command::Optimise {
            spec,
            curve,
            event,
            law,
            json,
            ..
        } => optimise::run(
            &spec,
            &optimise::Flags {
                curve,
                event,
                law,
                json,
            },
        ),
        Command::Windows {
            spec,
            phase,
            tolerance,
            reference,
            json,
        } => windows::run(
            &spec,
            &windows::Flags {
                phase: phase.as_deref(),
                tolerance,
                reference,
                json,
            },
        ),
        Command::Tolerance {
            spec,
            phase,
            samples,
            seed,
            spread,
            output,
            dxf,
            json,
        } => tolerance::run(
            &spec,
            &output,
            &tolerance::Flags {
                phase: phase.as_deref(),
                samples,
                seed,
                spread,
                dxf: dxf.as_deref(),
                json,
            },
        ),
        Command::LiftTable {
            spec,
            phase,
            format,
            step,
            output,
        } => lift_table::run(&spec, phase.as_deref(), &format, step, &output),
        Command::CompareMeasured {
            spec,
            measured,
            phase,
            rpm,
            angle_column,
            lift_column,
            angle_unit,
            lift_unit,
            output,
        } => compare_measured::run(
            &spec,
            &compare_measured::Flags {
                measured: &measured,
                phase: &phase,
                rpm,
                angle_column,
                lift_column,
                angle_unit: angle_unit.as_deref(),
                lift_unit: lift_unit.as_deref(),
                output: &output,
            },
        ),
        Command::Inspect {
            spec,
            cam,
            eccentric,
            lever,
            tolerance,
            phase,
        } => inspect::run(
            &spec,
            &inspect::Flags {
                cam: cam.as_deref(),
                eccentric: eccentric.as_deref(),
                lever: lever.as_deref(),
                tolerance,
                phase: phase.as_deref(),
            },
        ),
        Command::Demo { output } => demo::run(&output),
    }
}
