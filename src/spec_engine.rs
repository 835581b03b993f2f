//! The gas-exchange part of `[engine]` (docs/engine.md, docs/spec.md "`[engine]`"): the
//! cylinder, the operating point and its load target, the valves of each side with the other
//! side's lift table, combustion and the solver settings; raw fields, located errors, and the
//! conversion into the engine crate's [`Engine`] and [`Solver`].

// Field by field, with units, in docs/spec.md; the raw structs mirror it one to one.
#![allow(missing_docs)]

use crate::spec::{Loaded, SpecError};
use hvvt_engine::cycle::MAX_CYCLES;
use hvvt_engine::{
    Combustion, Cylinder, Engine, Friction, Gases, LiftCurve, Load, Plenum, Solver, Valves, Wiebe,
    DEFAULT_CD,
};
use serde::Deserialize;

/// `[engine.cylinder]`.
#[derive(Debug, Deserialize, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CylinderSpec {
    /// mm.
    pub bore: f64,
    /// mm.
    pub stroke: f64,
    /// mm.
    pub con_rod: f64,
    pub compression_ratio: f64,
    /// K; default 450.
    pub wall_temperature: Option<f64>,
    /// No wall heat transfer.
    #[serde(default)]
    pub adiabatic: bool,
    /// FMEP `c0 + c1·n/1000 + c2·(n/1000)²`, bar; default [0.97, 0.15, 0.05].
    #[serde(default, deserialize_with = "crate::bounds::xyz_opt")]
    pub friction: Option<[f64; 3]>,
}

/// `[engine.point]`: the operating point.
#[derive(Debug, Deserialize, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PointSpec {
    /// Crankshaft rpm.
    pub speed: f64,
    /// bar; default 1.0 (without a load target the intake pressure of every phase).
    pub intake_pressure: Option<f64>,
    /// K; default 300.
    pub intake_temperature: Option<f64>,
    /// bar; default 1.03.
    pub exhaust_pressure: Option<f64>,
    /// K; default 800.
    pub exhaust_temperature: Option<f64>,
    /// Target BMEP, bar (met by the intake pressure).
    pub bmep: Option<f64>,
    /// Target net IMEP, bar.
    pub imep: Option<f64>,
    /// Intake pressures the load solve may use, bar; default [0.1, 2.5].
    #[serde(default, deserialize_with = "crate::bounds::xy_opt")]
    pub pressure_range: Option<[f64; 2]>,
    /// bar; default 0.001.
    pub load_tolerance: Option<f64>,
}

/// `[engine.intake]` and `[engine.exhaust]`.
#[derive(Debug, Deserialize, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SideSpec {
    /// Inner seat diameter, mm.
    pub diameter: f64,
    /// Valves on this side; default 1.
    pub count: Option<i64>,
    /// cm³; default 50.
    pub port_volume: Option<f64>,
    /// Rows `[L/D, Cd]`.
    #[serde(default, deserialize_with = "crate::bounds::xy_list_opt")]
    pub discharge: Option<Vec<[f64; 2]>>,
    /// The other side's lift table: a CSV of `crank_angle_deg,lift_mm` from gas-exchange
    /// TDC, relative to the spec's directory.
    pub lift: Option<String>,
    /// Or the other side's own design spec (with its `[engine]` timing), relative to this
    /// spec's directory, simulated at `lift_phase`.
    pub lift_spec: Option<String>,
    /// Degrees; the phase (or control angle) of `lift_spec`.
    pub lift_phase: Option<f64>,
}

/// `[engine.combustion]`.
#[derive(Debug, Deserialize, Clone, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CombustionSpec {
    #[serde(default)]
    pub motored: bool,
    /// degCA from firing TDC (negative before it); default −15.
    pub start: Option<f64>,
    /// degCA; default 50.
    pub duration: Option<f64>,
    pub wiebe_a: Option<f64>,
    pub wiebe_m: Option<f64>,
    /// MJ/kg; default 44.3.
    pub lhv: Option<f64>,
    /// default 15.1.
    pub afr: Option<f64>,
    /// default 0.95.
    pub efficiency: Option<f64>,
}

/// `[engine.solver]`.
#[derive(Debug, Deserialize, Clone, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    pub rtol: Option<f64>,
    pub cycle_tolerance: Option<f64>,
    pub max_cycles: Option<i64>,
    /// degCA.
    pub max_step: Option<f64>,
}

/// The resolved gas-exchange model: the engine (the designed side's lift still empty), the
/// solver, the load target and which side the design drives.
#[derive(Clone, Debug, PartialEq)]
pub struct EngineSetup {
    /// The engine with the other side's lift; the designed side's is set per phase.
    pub engine: Engine,
    /// Integration settings.
    pub solver: Solver,
    /// The load target with the intake pressures it may use (Pa) and its tolerance (Pa).
    pub load: Option<(Load, [f64; 2], f64)>,
    /// Whether the design drives the intake valves (else the exhaust ones).
    pub drives_intake: bool,
}

impl EngineSetup {
    /// The engine with the designed side's lift `lift`.
    pub fn with_lift(&self, lift: LiftCurve) -> Engine {
        let mut e = self.engine.clone();
        if self.drives_intake {
            e.intake.lift = lift;
        } else {
            e.exhaust.lift = lift;
        }
        e
    }
}

/// Defaults, docs/spec.md.
const DEFAULT_WALL_K: f64 = 450.0;
const DEFAULT_FRICTION: [f64; 3] = [0.97, 0.15, 0.05];
const DEFAULT_PORT_CM3: f64 = 50.0;
const DEFAULT_RANGE_BAR: [f64; 2] = [0.1, 2.5];

impl Loaded {
    fn in_range(
        &self,
        field: &str,
        v: f64,
        lo: f64,
        hi: f64,
        unit: &str,
    ) -> Result<f64, SpecError> {
        if v.is_finite() && v >= lo && v <= hi {
            Ok(v)
        } else {
            Err(self.error(
                field,
                format!("{v:?} {unit}: must lie in [{lo}, {hi}] {unit}"),
            ))
        }
    }

    /// Checks the numbers of `[engine.*]` (the lift table is read by [`Loaded::engine_setup`]).
    ///
    /// # Errors
    ///
    /// The first field out of range, located.
    pub fn validate_engine_model(&self) -> Result<(), SpecError> {
        let Some(e) = &self.spec.engine else {
            return Ok(());
        };
        if let Some(c) = &e.cylinder {
            self.in_range("engine.cylinder.bore", c.bore, 10.0, 1000.0, "mm")?;
            self.in_range("engine.cylinder.stroke", c.stroke, 10.0, 1000.0, "mm")?;
            self.in_range(
                "engine.cylinder.con_rod",
                c.con_rod,
                0.6 * c.stroke,
                5000.0,
                "mm",
            )?;
            self.in_range(
                "engine.cylinder.compression_ratio",
                c.compression_ratio,
                1.5,
                40.0,
                "",
            )?;
            if let Some(t) = c.wall_temperature {
                self.in_range("engine.cylinder.wall_temperature", t, 250.0, 1200.0, "K")?;
            }
            for v in c.friction.unwrap_or(DEFAULT_FRICTION) {
                self.in_range("engine.cylinder.friction", v, -10.0, 10.0, "bar")?;
            }
        }
        if let Some(p) = &e.point {
            self.in_range("engine.point.speed", p.speed, 100.0, 20_000.0, "rpm")?;
            for (f, v, lo, hi, u) in [
                (
                    "engine.point.intake_pressure",
                    p.intake_pressure,
                    0.05,
                    100.0,
                    "bar",
                ),
                (
                    "engine.point.exhaust_pressure",
                    p.exhaust_pressure,
                    0.05,
                    100.0,
                    "bar",
                ),
                (
                    "engine.point.intake_temperature",
                    p.intake_temperature,
                    250.0,
                    1500.0,
                    "K",
                ),
                (
                    "engine.point.exhaust_temperature",
                    p.exhaust_temperature,
                    250.0,
                    1500.0,
                    "K",
                ),
                ("engine.point.bmep", p.bmep, -50.0, 100.0, "bar"),
                ("engine.point.imep", p.imep, -50.0, 100.0, "bar"),
                (
                    "engine.point.load_tolerance",
                    p.load_tolerance,
                    1e-6,
                    1.0,
                    "bar",
                ),
            ] {
                if let Some(v) = v {
                    self.in_range(f, v, lo, hi, u)?;
                }
            }
            if p.bmep.is_some() && p.imep.is_some() {
                return Err(self.error("engine.point.imep", "give one load target: bmep or imep"));
            }
            if let Some(r) = p.pressure_range {
                for v in r {
                    self.in_range("engine.point.pressure_range", v, 0.05, 100.0, "bar")?;
                }
                if !(r[1] > r[0]) {
                    return Err(self.error(
                        "engine.point.pressure_range",
                        "needs [low, high] with low < high",
                    ));
                }
            }
        }
        for (name, s) in [("intake", &e.intake), ("exhaust", &e.exhaust)] {
            let Some(s) = s else { continue };
            self.in_range(
                &format!("engine.{name}.diameter"),
                s.diameter,
                2.0,
                500.0,
                "mm",
            )?;
            if let Some(n) = s.count {
                if !(1..=4).contains(&n) {
                    return Err(self.error(
                        &format!("engine.{name}.count"),
                        format!("{n}: must lie in 1..=4"),
                    ));
                }
            }
            if let Some(v) = s.lift_phase {
                self.in_range(
                    &format!("engine.{name}.lift_phase"),
                    v,
                    -3600.0,
                    3600.0,
                    "°",
                )?;
            }
            if let Some(v) = s.port_volume {
                self.in_range(
                    &format!("engine.{name}.port_volume"),
                    v,
                    0.01,
                    100_000.0,
                    "cm³",
                )?;
            }
            if let Some(rows) = &s.discharge {
                let f = format!("engine.{name}.discharge");
                if rows.is_empty() || rows.len() > 1000 {
                    return Err(self.error(&f, "needs 1 to 1000 rows [L/D, Cd]"));
                }
                for (i, r) in rows.iter().enumerate() {
                    let order = i == 0 || r[0] > rows[i - 1][0];
                    if !(r[0].is_finite()
                        && r[0] >= 0.0
                        && r[1].is_finite()
                        && r[1] > 0.0
                        && r[1] <= 1.0
                        && order)
                    {
                        return Err(self.error(
                            &f,
                            format!(
                                "row {}: {r:?}: L/D must be ≥ 0 and increase, Cd in (0, 1]",
                                i + 1
                            ),
                        ));
                    }
                }
            }
        }
        if let Some(c) = &e.combustion {
            for (f, v, lo, hi, u) in [
                ("engine.combustion.start", c.start, -180.0, 180.0, "degCA"),
                (
                    "engine.combustion.duration",
                    c.duration,
                    5.0,
                    180.0,
                    "degCA",
                ),
                ("engine.combustion.wiebe_a", c.wiebe_a, 0.5, 20.0, ""),
                ("engine.combustion.wiebe_m", c.wiebe_m, 0.0, 10.0, ""),
                ("engine.combustion.lhv", c.lhv, 1.0, 150.0, "MJ/kg"),
                ("engine.combustion.afr", c.afr, 1.0, 100.0, ""),
                ("engine.combustion.efficiency", c.efficiency, 0.0, 1.0, ""),
            ] {
                if let Some(v) = v {
                    self.in_range(f, v, lo, hi, u)?;
                }
            }
        }
        if let Some(s) = &e.solver {
            if let Some(v) = s.rtol {
                self.in_range("engine.solver.rtol", v, 1e-10, 1e-3, "")?;
            }
            if let Some(v) = s.cycle_tolerance {
                self.in_range("engine.solver.cycle_tolerance", v, 1e-9, 1e-2, "")?;
            }
            if let Some(v) = s.max_step {
                self.in_range("engine.solver.max_step", v, 0.05, 10.0, "degCA")?;
            }
            if let Some(n) = s.max_cycles {
                if !(2..=MAX_CYCLES as i64).contains(&n) {
                    return Err(self.error(
                        "engine.solver.max_cycles",
                        format!("{n}: must lie in 2..={MAX_CYCLES}"),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The gas-exchange model of `[engine]` for `hvvt engine`.
    ///
    /// # Errors
    ///
    /// A missing section or field the model needs, the designed side's lift given as a table,
    /// the other side's table missing or unreadable (located by its file and line).
    pub fn engine_setup(&self) -> Result<EngineSetup, SpecError> {
        let Some(e) = &self.spec.engine else {
            return Err(SpecError {
                message: format!(
                    "{}: engine: missing: hvvt engine needs an [engine] section (tdc_cam_angle, \
                     side, [engine.cylinder], [engine.point], [engine.intake], [engine.exhaust]; \
                     docs/engine.md)",
                    self.path.display()
                ),
            });
        };
        let missing = |what: &str| {
            self.error(
                "engine",
                format!(
                    "missing [engine.{what}]: hvvt engine needs it (docs/spec.md, \"[engine]\")"
                ),
            )
        };
        let c = e.cylinder.as_ref().ok_or_else(|| missing("cylinder"))?;
        let p = e.point.as_ref().ok_or_else(|| missing("point"))?;
        let intake = e.intake.as_ref().ok_or_else(|| missing("intake"))?;
        let exhaust = e.exhaust.as_ref().ok_or_else(|| missing("exhaust"))?;
        let drives_intake = e.side.eq_ignore_ascii_case("intake");
        let (mine, other, mine_name, other_name) = if drives_intake {
            (intake, exhaust, "intake", "exhaust")
        } else {
            (exhaust, intake, "exhaust", "intake")
        };
        if mine.lift.is_some() || mine.lift_spec.is_some() {
            return Err(self.error(
                &format!("engine.{mine_name}.lift"),
                format!(
                    "this design drives the {mine_name} valves (engine.side): their lift comes \
                     from the design; give a table for the {other_name} side only"
                ),
            ));
        }
        let other_lift = match (&other.lift, &other.lift_spec) {
            (Some(_), Some(_)) => {
                return Err(self.error(
                    &format!("engine.{other_name}.lift_spec"),
                    "give the lift as a table (lift) or as a spec (lift_spec), not both",
                ))
            }
            (Some(table), None) => self.lift_table(&format!("engine.{other_name}.lift"), table)?,
            (None, Some(spec)) => {
                let field = format!("engine.{other_name}.lift_spec");
                let phase = other.lift_phase.ok_or_else(|| {
                    self.error(
                        &field,
                        "needs lift_phase: the phase (deg) to simulate it at",
                    )
                })?;
                self.lift_of_spec(&field, spec, phase, !drives_intake)?
            }
            (None, None) => {
                return Err(self.error(
                    &format!("engine.{other_name}"),
                    format!(
                        "missing lift: the {other_name} valves' lift table (CSV of \
                         crank_angle_deg,lift_mm from gas-exchange TDC) or lift_spec with \
                         lift_phase (the {other_name} side's own design)"
                    ),
                ))
            }
        };
        let placeholder = LiftCurve::new("placeholder", vec![0.0, 1.0], vec![0.0, 0.0])
            .map_err(|e| self.error("engine", e))?;
        let valves = |s: &SideSpec, lift: LiftCurve| Valves {
            diameter: s.diameter * 1e-3,
            count: s.count.unwrap_or(1) as usize,
            lift,
            cd: s.discharge.as_ref().map_or(DEFAULT_CD.to_vec(), |r| {
                r.iter().map(|r| (r[0], r[1])).collect()
            }),
        };
        let (mine_v, other_v) = (valves(mine, placeholder), valves(other, other_lift));
        let (intake_v, exhaust_v) = if drives_intake {
            (mine_v, other_v)
        } else {
            (other_v, mine_v)
        };
        let comb = e.combustion.clone().unwrap_or_default();
        let combustion = (!comb.motored).then(|| Combustion {
            wiebe: Wiebe {
                start_deg: 360.0 + comb.start.unwrap_or(-15.0),
                duration_deg: comb.duration.unwrap_or(50.0),
                a: comb.wiebe_a.unwrap_or(5.0),
                m: comb.wiebe_m.unwrap_or(2.0),
            },
            lhv: comb.lhv.unwrap_or(44.3) * 1e6,
            afr: comb.afr.unwrap_or(15.1),
            efficiency: comb.efficiency.unwrap_or(0.95),
        });
        let engine = Engine {
            cylinder: Cylinder {
                bore: c.bore * 1e-3,
                stroke: c.stroke * 1e-3,
                con_rod: c.con_rod * 1e-3,
                compression_ratio: c.compression_ratio,
            },
            rpm: p.speed,
            intake: intake_v,
            exhaust: exhaust_v,
            intake_plenum: Plenum {
                pressure: p.intake_pressure.unwrap_or(1.0) * 1e5,
                temperature: p.intake_temperature.unwrap_or(300.0),
            },
            exhaust_plenum: Plenum {
                pressure: p.exhaust_pressure.unwrap_or(1.03) * 1e5,
                temperature: p.exhaust_temperature.unwrap_or(800.0),
            },
            port_volume: [
                intake.port_volume.unwrap_or(DEFAULT_PORT_CM3) * 1e-6,
                exhaust.port_volume.unwrap_or(DEFAULT_PORT_CM3) * 1e-6,
            ],
            combustion,
            wall_temperature: (!c.adiabatic)
                .then_some(c.wall_temperature.unwrap_or(DEFAULT_WALL_K)),
            friction: Friction {
                coefficients: c.friction.unwrap_or(DEFAULT_FRICTION),
            },
            gases: Gases::default(),
        };
        let s = e.solver.clone().unwrap_or_default();
        let def = Solver::default();
        let solver = Solver {
            rtol: s.rtol.unwrap_or(def.rtol),
            cycle_tolerance: s.cycle_tolerance.unwrap_or(def.cycle_tolerance),
            max_cycles: s.max_cycles.map_or(def.max_cycles, |n| n as usize),
            max_step_deg: s.max_step.unwrap_or(def.max_step_deg),
        };
        let range = p.pressure_range.unwrap_or(DEFAULT_RANGE_BAR);
        let range = [range[0] * 1e5, range[1] * 1e5];
        let tol = p.load_tolerance.unwrap_or(0.001) * 1e5;
        let load = match (p.bmep, p.imep) {
            (Some(b), _) => Some((Load::Bmep(b * 1e5), range, tol)),
            (None, Some(i)) => Some((Load::Imep(i * 1e5), range, tol)),
            _ => None,
        };
        Ok(EngineSetup {
            engine,
            solver,
            load,
            drives_intake,
        })
    }

    /// The lift of another design spec at `phase` (deg) against crank angle from its own
    /// gas-exchange TDC: its `[engine]` must drive the side asked for (`intake`).
    fn lift_of_spec(
        &self,
        field: &str,
        name: &str,
        phase: f64,
        intake: bool,
    ) -> Result<LiftCurve, SpecError> {
        let path = self
            .path
            .parent()
            .unwrap_or(std::path::Path::new("."))
            .join(name);
        let other = Loaded::read(&path).map_err(|e| self.error(field, e.message))?;
        let want = if intake { "intake" } else { "exhaust" };
        let timing = match other.engine() {
            Some(t)
                if other
                    .spec
                    .engine
                    .as_ref()
                    .is_some_and(|e| e.side.eq_ignore_ascii_case(want)) =>
            {
                t
            }
            _ => {
                return Err(self.error(
                    field,
                    format!(
                        "{}: needs an [engine] section with side = \"{want}\" (its TDC)",
                        path.display()
                    ),
                ))
            }
        };
        let phase_str = format!("{phase}");
        let settings = crate::settings::SimSettings::resolve(&other, Some(&phase_str), None, None)
            .map_err(|e| self.error(field, e))?;
        let design = other
            .synthesize()
            .map_err(|e| self.error(field, e.message))?;
        let mech = hvvt_kinematics::Mechanism::from_design(&design);
        let runs = hvvt_kinematics::simulate_family(
            &design,
            &mech,
            &settings.phases_deg,
            &settings.options,
        )
        .map_err(|e| self.error(field, e))?;
        let run = runs
            .first()
            .ok_or_else(|| self.error(field, "no phase to simulate"))?;
        let table = hvvt_kinematics::lift_table::LiftTable::from_run(run, &[], Some(&timing))
            .map_err(|e| self.error(field, e))?;
        LiftCurve::new(
            field,
            table.crank_deg,
            table.lift.iter().map(|l| l * 1e-3).collect(),
        )
        .map_err(|e| self.error(field, e))
    }

    /// Reads a lift table (`crank_angle_deg,lift_mm`; a header line and `#` comments are
    /// skipped) relative to the spec's directory.
    fn lift_table(&self, field: &str, name: &str) -> Result<LiftCurve, SpecError> {
        let path = self
            .path
            .parent()
            .unwrap_or(std::path::Path::new("."))
            .join(name);
        let bytes = crate::bounds::read_bounded(&path, crate::bounds::MAX_TABLE_BYTES)
            .map_err(|e| self.error(field, format!("{}: cannot read: {e}", path.display())))?;
        let text = String::from_utf8(bytes)
            .map_err(|_| self.error(field, format!("{}: not UTF-8 text", path.display())))?;
        let (mut crank, mut lift) = (Vec::new(), Vec::new());
        for (i, line) in text.lines().enumerate() {
            let at = |why: String| SpecError {
                message: format!("{}:{}: {field}: {why}", path.display(), i + 1),
            };
            let t = line.trim();
            if t.is_empty() || t.starts_with('#') {
                continue;
            }
            let cols: Vec<&str> = t.split(',').map(str::trim).collect();
            let nums: Vec<Option<f64>> = cols.iter().map(|c| c.parse::<f64>().ok()).collect();
            if crank.is_empty() && lift.is_empty() && nums.first().is_some_and(|n| n.is_none()) {
                continue; // the header
            }
            if cols.len() < 2 {
                return Err(at("expected two columns: crank_angle_deg,lift_mm".into()));
            }
            match (nums[0], nums[1]) {
                (Some(a), Some(l)) if a.is_finite() && l.is_finite() => {
                    if !(-720.0..=720.0).contains(&a) || !(-1.0..=100.0).contains(&l) {
                        return Err(at(format!(
                            "{a}, {l}: crank angle must lie in ±720°, lift in [−1, 100] mm"
                        )));
                    }
                    if crank.len() >= crate::bounds::MAX_TABLE_ROWS {
                        return Err(at(format!(
                            "more than {} rows",
                            crate::bounds::MAX_TABLE_ROWS
                        )));
                    }
                    crank.push(a);
                    lift.push(l * 1e-3);
                }
                _ => return Err(at(format!("\"{t}\": not two finite numbers"))),
            }
        }
        LiftCurve::new(field, crank, lift).map_err(|e| SpecError {
            message: format!("{}: {e}", path.display()),
        })
    }
}
