//! Raw command-line arguments (clap), kept apart from the resolved settings in `app`.

use clap::{Parser, Subcommand};
use std::path::PathBuf;

#[derive(Debug, Parser)]
#[command(
    name = "hvvt",
    version,
    about = "Lay out, synthesise, simulate and export an HVVT valve train (two synchronously rotating cam disks)"
)]
pub struct Args {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Synthesise working curve, cam and eccentric; write contours (CSV), input curves and
    /// layout.json.
    Synth {
        /// The design spec (TOML).
        spec: PathBuf,
        /// Output directory.
        #[arg(short, long, default_value = "out")]
        output: PathBuf,
    },
    /// Simulate the synthesised design at one or more phases; write one CSV per phase and print
    /// a summary table.
    Simulate {
        /// The design spec (TOML).
        spec: PathBuf,
        /// Phase in degrees: `60`, or a range `60:140` or `60:140:10` (from:to:step, inclusive).
        /// For a static eccentric (UniValve) the control angle (`--control` is the same
        /// option). Default: the spec's usable range (or `eccentric.control`).
        #[arg(long, visible_alias = "control", allow_hyphen_values = true)]
        phase: Option<String>,
        /// Output directory for the per-phase CSV files.
        #[arg(short, long, default_value = "out")]
        output: PathBuf,
        /// Cam-angle step in degrees (default: the spec's, 0.1).
        #[arg(long, allow_hyphen_values = true)]
        step: Option<f64>,
        /// Lift threshold of the duration in mm (default: the spec's, 0.3).
        #[arg(long, allow_hyphen_values = true)]
        threshold: Option<f64>,
        /// Print the summary as JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Write the EDM drawings: cam disc, eccentric disc and lever as DXF (and SVG), contours
    /// fitted with tangent-continuous arcs.
    Export {
        /// The design spec (TOML).
        spec: PathBuf,
        /// Output directory of the DXF files.
        #[arg(long)]
        dxf: PathBuf,
        /// DXF version: r12 (LINE/ARC/CIRCLE, the default) or r2000; both state millimetres
        /// ($INSUNITS = 4, $MEASUREMENT = 1).
        #[arg(long)]
        format: Option<String>,
        /// Arc-fit tolerance in mm (default: the spec's, 0.0005).
        #[arg(long, allow_hyphen_values = true)]
        tolerance: Option<f64>,
        /// R2000 only: write each path as one LWPOLYLINE with bulges.
        #[arg(long, long_help = hvvt_export::dxf::POLYLINES_HELP)]
        polylines: bool,
        /// Also write each contour as points exactly on it at this chord spacing, mm
        /// (`cam_points.csv`, `eccentric_points.csv`, `working_curve_points.csv`).
        #[arg(long, allow_hyphen_values = true)]
        point_spacing: Option<f64>,
    },
    /// Loads (docs/loads.md, the spec's [loads]): contact forces, Hertz stress, drive torques and
    /// the limit speed at each phase and cam speed; a summary per phase and speed, one CSV per
    /// run (cam angle; every force, stress and torque).
    Loads {
        /// The design spec (TOML).
        spec: PathBuf,
        /// Cam speed in rpm (engine rpm = 2 × cam rpm): `3000`, or a range `1000:3000` (step
        /// 250) or `1000:3000:500`. Default: the top of `loads.speed`.
        #[arg(long, allow_hyphen_values = true)]
        rpm: Option<String>,
        /// Phase in degrees (as for `simulate`; `--control` for a static eccentric). Default:
        /// the spec's usable range (or `eccentric.control`).
        #[arg(long, visible_alias = "control", allow_hyphen_values = true)]
        phase: Option<String>,
        /// Output directory of the per-run CSV files.
        #[arg(short, long, default_value = "out")]
        output: PathBuf,
        /// Print the summary as JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Valve-train dynamics (docs/dynamics.md, the spec's [dynamics], defaults without it):
    /// the lumped-mass model driven by the kinematic lift at each phase and cam speed — lift
    /// loss, timing shift, separation, seating velocity, bounce, spring surge; a summary per
    /// phase and speed, one CSV per run.
    Dynamics {
        /// The design spec (TOML, with [loads]).
        spec: PathBuf,
        /// Cam speed in rpm: `2500`, or a range `500:2500` (step 250) or `500:2500:500`.
        /// Default: `dynamics.speed`, else `loads.speed`.
        #[arg(long, allow_hyphen_values = true)]
        rpm: Option<String>,
        /// Phase in degrees (as for `simulate`; `--control` for a static eccentric). Default:
        /// the spec's usable range (or `eccentric.control`).
        #[arg(long, visible_alias = "control", allow_hyphen_values = true)]
        phase: Option<String>,
        /// Output directory of the per-run CSV files.
        #[arg(short, long, default_value = "out")]
        output: PathBuf,
        /// Print the summary as JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Gas exchange of one cylinder driven by the designed lift ([engine] with its cylinder,
    /// point, valves; docs/engine.md): per phase the trapped mass, residual gas, volumetric
    /// efficiency, IMEP, PMEP and BMEP (the load target met by the intake pressure); writes a
    /// CSV of each periodic cycle, engine.json and SVG charts.
    Engine {
        /// The design spec (TOML, with [engine]).
        spec: PathBuf,
        /// Phase in degrees (as for `simulate`). Default: the spec's usable range.
        #[arg(long, allow_hyphen_values = true)]
        phase: Option<String>,
        /// Output directory.
        #[arg(short, long, default_value = "out")]
        output: PathBuf,
        /// Print the summary as JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Check every limit of the spec (curvature, accelerations, pressure angles, unwanted lift,
    /// continuity) over the phase range; exit 0 when all hold, 1 otherwise.
    Check {
        /// The design spec (TOML).
        spec: PathBuf,
        /// Print the table as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Write a self-contained HTML report: layout drawing, contours with curvature combs, lift
    /// families, Figure-13 plots, check table.
    Report {
        /// The design spec (TOML).
        spec: PathBuf,
        /// Phases in degrees (as for `simulate`); default: the spec's usable range.
        #[arg(long, allow_hyphen_values = true)]
        phase: Option<String>,
        /// The HTML file to write.
        #[arg(short, long, default_value = "out/report.html")]
        output: PathBuf,
        /// Also write the plots as PNG into this directory.
        #[arg(long)]
        png: Option<PathBuf>,
    },
    /// Compare the families of two designs (phase sweep for HVVT, control-angle sweep for a
    /// static eccentric): maximum lift against opening duration and closing acceleration
    /// against maximum lift (the paper's Figure 13), the duration at equal partial lift and
    /// its ratio; writes compare.csv and two SVG plots.
    Compare {
        /// The first design spec (TOML), e.g. the HVVT design.
        a: PathBuf,
        /// The second design spec (TOML), e.g. the UniValve design.
        b: PathBuf,
        /// Output directory of the plots and the table.
        #[arg(short, long, default_value = "out")]
        output: PathBuf,
        /// Print the comparison as JSON instead of tables.
        #[arg(long)]
        json: bool,
        /// Partial lift in mm at which the durations are interpolated and compared.
        #[arg(long, default_value_t = 2.0, allow_hyphen_values = true)]
        at_lift: f64,
    },
    /// Optimise one input curve: the longest plateau its event allows under the spec's limits
    /// (acc_max, acc_min, jerk_max; [optimise] table); prints rise, plateau, fall, every bound
    /// with the active one, and the segments to paste into [cam.lift] or [eccentric.lift].
    Optimise {
        /// The design spec (TOML).
        spec: PathBuf,
        /// The input curve: cam or eccentric (default: optimise.curve, else cam).
        #[arg(long)]
        curve: Option<String>,
        /// Rise + plateau + fall in degrees of the disk's angle (default: optimise.event, else
        /// the curve's current event).
        #[arg(long, allow_hyphen_values = true)]
        event: Option<f64>,
        /// The law: acceleration (an optimised acceleration spline), best (the best
        /// closed-form law) or a law name such as 4-5-6-7 (default: optimise.law, else
        /// acceleration).
        #[arg(long)]
        law: Option<String>,
        /// Print the result as JSON.
        #[arg(long)]
        json: bool,
        /// Shape both input curves together (cam rise and eccentric fall) over the phase range
        /// for lift reduction: the smallest closing acceleration at 3 mm and above maximised,
        /// every limit of the simulated valve motion and ≤ 105 degCA at 2 mm kept
        /// (docs/optimise.md). Ignores --curve, --event and --law.
        #[arg(long)]
        pair: bool,
        /// With --pair: most candidate evaluations (default 1000, at most 5000).
        #[arg(long, allow_hyphen_values = true)]
        evaluations: Option<usize>,
    },
    /// Find the phase windows of the design: where the main event stays unchanged, where
    /// each other event runs from full lift to zero, where unwanted lift appears; prints the
    /// `simulation.phase` ranges to take from them.
    Windows {
        /// The design spec (TOML).
        spec: PathBuf,
        /// The phase range searched and its coarse step, `FROM:TO[:STEP]` degrees (default:
        /// `simulation.phase` at `simulation.phase_step`). The first phase is the reference.
        #[arg(long, allow_hyphen_values = true)]
        phase: Option<String>,
        /// Lift tolerance in mm: the main event unchanged, another event full or zero within
        /// it (default 0.001).
        #[arg(long, allow_hyphen_values = true)]
        tolerance: Option<f64>,
        /// Reference phase in degrees, within the range: the main event is the largest event
        /// there and "unchanged" is measured against it (default: the first phase).
        #[arg(long, allow_hyphen_values = true)]
        reference: Option<f64>,
        /// Print the windows as JSON.
        #[arg(long)]
        json: bool,
    },
    /// The tolerance study (docs/tolerances.md): per phase the sensitivities of maximum lift,
    /// opening, closing and duration at 0.3 and 1 mm to every named dimension, worst-case and
    /// RSS stacks, a seeded Monte Carlo population of assemblies; the smallest lift of the range
    /// called out, and the tolerances that hold the requested lift spread there.
    Tolerance {
        /// The design spec (TOML; tolerances from `[tolerances]` or the documented defaults).
        spec: PathBuf,
        /// Phases in degrees (as for `simulate`; `--control` for a static eccentric). Default:
        /// the spec's usable range.
        #[arg(long, visible_alias = "control", allow_hyphen_values = true)]
        phase: Option<String>,
        /// Monte Carlo assemblies per phase (0: none). Default `tolerances.samples`, else 400.
        #[arg(long, allow_hyphen_values = true)]
        samples: Option<usize>,
        /// Seed of the Monte Carlo streams. Default `tolerances.seed`, else 1.
        #[arg(long, allow_hyphen_values = true)]
        seed: Option<u64>,
        /// The lift spread to allocate for, ± percent of the smallest maximum lift. Default
        /// `tolerances.spread`, else 5.
        #[arg(long, allow_hyphen_values = true)]
        spread: Option<f64>,
        /// Output directory of the tables, JSON and plot.
        #[arg(short, long, default_value = "out/tolerance")]
        output: PathBuf,
        /// Also write the drawings (as `export --dxf`) into this directory, with the allocated
        /// profile tolerances in each part's notes.
        #[arg(long)]
        dxf: Option<PathBuf>,
        /// Print the study as JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Valve lift against crank angle for engine simulation, one table per phase (or one
    /// family file): csv, openwam (lift at equal angle steps from the opening), gt (two
    /// columns, angle and lift, for GT-POWER or Ricardo WAVE) or family (one column per
    /// phase); lift_tables.json beside them states the crank-angle origin, the opening and
    /// closing at 0.3, 1 and 0.15 mm and the maximum lift (docs/lift-tables.md).
    LiftTable {
        /// The design spec (TOML).
        spec: PathBuf,
        /// Phase in degrees (as for `simulate`; `--control` for a static eccentric). Default:
        /// the spec's usable range (or `eccentric.control`).
        #[arg(long, visible_alias = "control", allow_hyphen_values = true)]
        phase: Option<String>,
        /// csv, openwam, gt or family.
        #[arg(long, default_value = "csv")]
        format: String,
        /// Crank-angle step in degrees (default: twice the spec's cam step, 0.2).
        #[arg(long, allow_hyphen_values = true)]
        step: Option<f64>,
        /// Output directory.
        #[arg(short, long, default_value = "out")]
        output: PathBuf,
    },
    /// Compare a measured valve lift (CSV) with the simulated one at one phase: angle offset
    /// and lift scale by least squares, lift loss at maximum, timing shift at 0.3, 1 and
    /// 0.15 mm, RMS and largest difference; writes measured_vs_simulated.svg.
    CompareMeasured {
        /// The design spec (TOML).
        spec: PathBuf,
        /// The measured lift: CSV with a header row (crank_angle_deg or cam_angle_deg or
        /// time_s/time_ms; lift_mm or lift_um).
        #[arg(long)]
        measured: PathBuf,
        /// The phase (or control angle) of the measurement, degrees.
        #[arg(long, visible_alias = "control", allow_hyphen_values = true)]
        phase: String,
        /// Cam speed in rpm, for a time column (engine rpm = 2 × cam rpm).
        #[arg(long, allow_hyphen_values = true)]
        rpm: Option<f64>,
        /// Header of the angle (or time) column.
        #[arg(long)]
        angle_column: Option<String>,
        /// Header of the lift column.
        #[arg(long)]
        lift_column: Option<String>,
        /// Unit of the angle column: cam-deg, crank-deg, s or ms (default: from its header).
        #[arg(long)]
        angle_unit: Option<String>,
        /// Unit of the lift column: mm or um (default: from its header).
        #[arg(long)]
        lift_unit: Option<String>,
        /// Output directory of the plot.
        #[arg(short, long, default_value = "out")]
        output: PathBuf,
    },
    /// Inspect the parts as made: read the cam and/or eccentric disc and/or the lever's working
    /// curve as DXF (LINE, ARC, CIRCLE, LWPOLYLINE) or CMM points (x, y CSV in the part frame),
    /// register each to its nominal contour, rebuild the pitch curves and simulate; exit 1 when
    /// the lift deviates from nominal by more than the tolerance.
    Inspect {
        /// The design spec (TOML).
        spec: PathBuf,
        /// The cam disc as made (.dxf, or .csv points).
        #[arg(long)]
        cam: Option<PathBuf>,
        /// The eccentric disc as made (.dxf, or .csv points).
        #[arg(long)]
        eccentric: Option<PathBuf>,
        /// The lever's working curve as made (.dxf: the WORKING layer, else the longest chain;
        /// or .csv points in the lever frame).
        #[arg(long)]
        lever: Option<PathBuf>,
        /// Largest lift deviation allowed, mm (default: the spec's limits.lift_deviation, 0.01).
        #[arg(long, allow_hyphen_values = true)]
        tolerance: Option<f64>,
        /// Phases in degrees (as for `simulate`); default: the spec's usable range.
        #[arg(long, visible_alias = "control", allow_hyphen_values = true)]
        phase: Option<String>,
    },
    /// Run the whole pipeline on the embedded reference design and write every output.
    Demo {
        /// Output directory.
        #[arg(short, long, default_value = "hvvt-demo")]
        output: PathBuf,
    },
}

#[cfg(test)]
mod tests {
    use super::Args;
    use clap::CommandFactory;
    use std::any::TypeId;

    /// Every numeric flag takes a value that starts with '-', so that `--evaluations -1` is
    /// refused by the flag's own range check (naming it), not by clap as an unknown argument
    /// with a tip that fails.
    #[test]
    fn every_numeric_flag_takes_a_negative_value_to_refuse_it_by_name() {
        let numeric = [
            TypeId::of::<f64>(),
            TypeId::of::<usize>(),
            TypeId::of::<u64>(),
            TypeId::of::<u32>(),
            TypeId::of::<i64>(),
        ];
        let cmd = Args::command();
        let mut seen = 0;
        for sub in cmd.get_subcommands() {
            for arg in sub.get_arguments() {
                let t = arg.get_value_parser().type_id();
                if numeric.iter().any(|n| t == *n) {
                    seen += 1;
                    assert!(
                        arg.is_allow_hyphen_values_set(),
                        "hvvt {} --{}: add allow_hyphen_values = true",
                        sub.get_name(),
                        arg.get_id()
                    );
                }
            }
        }
        assert!(
            seen >= 10,
            "only {seen} numeric flags found: the test lost its subject"
        );
    }
}
