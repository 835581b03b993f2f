//! The design spec (TOML): raw deserialised fields, and their resolution into the library's
//! inputs with errors that name the field and, where the text has it, file:line:column.
//!
//! `docs/spec.md` documents every field with its unit.

// Field by field, with units, in docs/spec.md; the raw structs mirror it one to one.
#![allow(missing_docs)]

use hvvt_geometry::{Point, Vec2};
use hvvt_kinematics::{Limits, Outlines};
use hvvt_synthesis::law::{AccelerationLaw, EndJerk, Law, PolyTop, PolynomialLaw};
use hvvt_synthesis::lift::{LiftCurve, Segment};
use hvvt_synthesis::{
    Design, DesignInput, Disk, LayoutInput, Rocker, Sense, SynthesisError, Transfer, TransferTable,
};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// A spec error: the message, and where in the file it points when that is known.
#[derive(Debug)]
pub struct SpecError {
    /// `file:line:column: ` or `file: ` prefix included.
    pub message: String,
}

impl std::fmt::Display for SpecError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for SpecError {}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
/// The whole spec as written.
pub struct Spec {
    #[serde(default)]
    pub design: DesignMeta,
    pub cam: DiskSpec,
    pub eccentric: EccentricSpec,
    pub lever: LeverSpec,
    #[serde(default)]
    pub guide: GuideSpec,
    pub rocker: RockerSpec,
    pub valve: ValveSpec,
    #[serde(default)]
    pub working_curve: WorkingSpec,
    #[serde(default)]
    pub synthesis: SynthesisSpec,
    #[serde(default)]
    pub simulation: SimulationSpec,
    #[serde(default)]
    pub export: ExportSpec,
    #[serde(default)]
    pub limits: LimitsSpec,
    #[serde(default)]
    pub optimise: OptimiseSpec,
    /// `[engine]`: where this camshaft sits in the engine cycle.
    #[serde(default)]
    pub engine: Option<EngineSpec>,
    /// `[loads]` (docs/loads.md), in `spec_loads`.
    #[serde(default)]
    pub loads: Option<crate::spec_loads::LoadsSpec>,
    /// `[dynamics]` (docs/dynamics.md), in `spec_dynamics`.
    #[serde(default)]
    pub dynamics: Option<crate::spec_dynamics::DynamicsSpec>,
    /// `[tolerances]` (docs/tolerances.md), in `spec_tolerance`.
    #[serde(default)]
    pub tolerances: Option<crate::spec_tolerance::TolerancesSpec>,
}

/// The `[limits]` table of the spec. Every field has a default; angles are in degrees,
/// lengths in mm, derivatives per cam radian.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct LimitsSpec {
    /// Largest valve acceleration allowed, mm/rad² (per cam radian). Default +70, the paper's
    /// maximum closing acceleration.
    pub acc_max: f64,
    /// Smallest (most negative) valve acceleration allowed, mm/rad². Default −26, the limit the
    /// paper carries over from UniValve (valve-spring force).
    pub acc_min: f64,
    /// Largest |jerk| allowed, mm/rad³. Default 1000: the motion laws of docs/conventions.md: Motion laws at 9 mm
    /// stay below 500 down to 60° flanks (4-5-6-7: 411; the reference's 93°: 110); a step in
    /// acceleration, velocity or lift shows at the 0.1° step as a spike above it (a closing
    /// that overlaps the other disk's flank by 13° leaves a 2 mm/rad² step: 1177).
    pub jerk_max: f64,
    /// Largest valve lift allowed outside the intended event, mm. Default 0.01.
    pub unwanted_lift: f64,
    /// Extra margin on the undercut check, mm: a convex pitch radius of curvature must be at
    /// least roller radius + margin. Default 0 (the undercut limit itself; docs/conventions.md: Geometry gives
    /// 2–3 × the roller radius as a rule of thumb).
    pub undercut_margin: f64,
    /// EDM wire radius, mm. Default 0.125 (0.25 mm wire).
    pub wire_radius: f64,
    /// EDM spark gap (overcut per side), mm. Default 0.03. A concave contour radius must be at
    /// least wire radius + spark gap.
    pub spark_gap: f64,
    /// Largest pressure angle at the cam roller (normal against the guide tangent), degrees.
    /// Default 30 (the usual limit of a translating roller follower).
    pub pressure_angle_cam: f64,
    /// Largest pressure angle at the eccentric roller (normal against the tangent of its circle
    /// about the cam-roller axle), degrees. Default 30.
    pub pressure_angle_eccentric: f64,
    /// Largest pressure angle at the rocker roller (working-curve normal against the tangent of
    /// the roller's circle about the rocker pivot), degrees. Default 35 (the usual limit of a
    /// pivoting roller follower).
    pub pressure_angle_rocker: f64,
    /// Smallest gap between a disk contour and the lever or rocker body, mm, checked where
    /// the spec gives `lever.outline` / `rocker.outline`. Default 0.5.
    pub clearance: f64,
    /// Largest lift deviation of the parts as made from the nominal lift, mm (`hvvt inspect`;
    /// `--tolerance` overrides it). Default 0.01.
    pub lift_deviation: f64,
    /// Phase range `[from, to]` over which the limits must hold, degrees. Default
    /// `simulation.phase`.
    #[serde(default, deserialize_with = "crate::bounds::xy_opt")]
    pub phase: Option<[f64; 2]>,
    /// Phase step over that range, degrees. Default `simulation.phase_step`.
    pub phase_step: Option<f64>,
    /// `[limits.main_event]`: limits on the main event (event 1, the largest).
    pub main_event: Option<MainEventLimitSpec>,
}

/// `[limits.main_event]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MainEventLimitSpec {
    /// Largest |lift change| of the main event from its lift at the first phase of the range,
    /// over its lifted interval, mm.
    pub unchanged: f64,
}

/// `[engine]`: the gas-exchange TDC as a cam angle of this shaft and the valve it drives.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct EngineSpec {
    /// Cam angle of this shaft at gas-exchange TDC, degrees, in its own sense from its zero.
    pub tdc_cam_angle: f64,
    /// `"intake"` or `"exhaust"`.
    pub side: String,
    /// The lift at which the opening and closing crank angles are quoted, mm (default
    /// `simulation.threshold`).
    pub timing_lift: Option<f64>,
    /// `[engine.cylinder]`: the gas-exchange model's cylinder (docs/engine.md), in
    /// `spec_engine`.
    pub cylinder: Option<crate::spec_engine::CylinderSpec>,
    /// `[engine.point]`: speed, plenum states, load target.
    pub point: Option<crate::spec_engine::PointSpec>,
    /// `[engine.intake]`: the intake valves.
    pub intake: Option<crate::spec_engine::SideSpec>,
    /// `[engine.exhaust]`: the exhaust valves.
    pub exhaust: Option<crate::spec_engine::SideSpec>,
    /// `[engine.combustion]`.
    pub combustion: Option<crate::spec_engine::CombustionSpec>,
    /// `[engine.solver]`.
    pub solver: Option<crate::spec_engine::SolverSpec>,
}

impl Default for LimitsSpec {
    fn default() -> Self {
        let l = Limits::default();
        LimitsSpec {
            acc_max: l.acc_max,
            acc_min: l.acc_min,
            jerk_max: l.jerk_max,
            unwanted_lift: l.unwanted_lift,
            undercut_margin: l.undercut_margin,
            wire_radius: l.wire_radius,
            spark_gap: l.spark_gap,
            pressure_angle_cam: l.pressure_angle_cam,
            pressure_angle_eccentric: l.pressure_angle_eccentric,
            pressure_angle_rocker: l.pressure_angle_rocker,
            clearance: l.clearance,
            lift_deviation: 0.01,
            phase: None,
            phase_step: None,
            main_event: None,
        }
    }
}

impl LimitsSpec {
    /// The limits as the library takes them (the phase range is a simulation setting).
    pub fn to_limits(&self) -> Limits {
        Limits {
            acc_max: self.acc_max,
            acc_min: self.acc_min,
            jerk_max: self.jerk_max,
            unwanted_lift: self.unwanted_lift,
            undercut_margin: self.undercut_margin,
            wire_radius: self.wire_radius,
            spark_gap: self.spark_gap,
            pressure_angle_cam: self.pressure_angle_cam,
            pressure_angle_eccentric: self.pressure_angle_eccentric,
            pressure_angle_rocker: self.pressure_angle_rocker,
            clearance: self.clearance,
            main_event_unchanged: self.main_event.as_ref().map(|m| m.unchanged),
        }
    }
}

/// `[optimise]`: the settings of `hvvt optimise` (every field optional; the command-line flags
/// override them). docs/spec.md.
#[derive(Debug, Deserialize, Default, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OptimiseSpec {
    /// `"cam"` (default) or `"eccentric"`.
    pub curve: Option<String>,
    /// Rise + plateau + fall, degrees of the disk's angle.
    pub event: Option<f64>,
    /// `"acceleration"` (default), `"best"` or a closed-form law name.
    pub law: Option<String>,
    /// Knot intervals of the positive lobe of the acceleration law (default 4).
    pub positive_intervals: Option<usize>,
    /// Knot intervals of the negative lobe of the acceleration law (default 8).
    pub negative_intervals: Option<usize>,
    /// `"acceleration"` (C2 joints, default) or `"jerk"` (C3 joints).
    pub continuity: Option<String>,
    /// Smallest convex pitch radius of curvature, mm, in the radial roller follower model.
    pub min_pitch_radius: Option<f64>,
    /// Relative tolerance on the flank duration (default 1e-10).
    pub tolerance: Option<f64>,
    /// Which event of a multi-event curve to fit (1 = the first rise and its fall); only its
    /// segments are replaced, its lift is its own. Default: the curve's only event.
    pub event_index: Option<usize>,
    /// The fall's own largest valve acceleration, mm/rad² (default `limits.acc_max`).
    pub fall_acc_max: Option<f64>,
    /// The fall's own smallest valve acceleration, mm/rad² (default `limits.acc_min`).
    pub fall_acc_min: Option<f64>,
    /// The fall's own largest |jerk|, mm/rad³ (default `limits.jerk_max`).
    pub fall_jerk_max: Option<f64>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct DesignMeta {
    #[serde(default)]
    pub id: String,
    #[serde(default)]
    pub name: String,
    #[serde(default)]
    pub description: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DiskSpec {
    #[serde(deserialize_with = "crate::bounds::xy")]
    pub center: [f64; 2],
    pub sense: SenseSpec,
    pub base_radius: f64,
    pub max_lift: Option<f64>,
    pub roller_radius: f64,
    pub bore_diameter: Option<f64>,
    /// Hub keyway: "din6885" (default, from the bore), "none", or "explicit" with
    /// `keyway_width` and `keyway_depth` (hub depth t2), mm.
    pub keyway: Option<String>,
    pub keyway_width: Option<f64>,
    pub keyway_depth: Option<f64>,
    pub lift: LiftSpec,
}

/// `[eccentric]`: a rotating disk (HVVT, the default) or a static eccentric circle
/// (`kind = "static"`, UniValve). Which fields apply depends on the kind; docs/spec.md.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EccentricSpec {
    #[serde(default)]
    pub kind: EccentricKind,
    #[serde(deserialize_with = "crate::bounds::xy")]
    pub center: [f64; 2],
    pub sense: SenseSpec,
    pub roller_radius: f64,
    pub bore_diameter: Option<f64>,
    pub keyway: Option<String>,
    pub keyway_width: Option<f64>,
    pub keyway_depth: Option<f64>,
    // Rotating.
    pub base_radius: Option<f64>,
    pub max_lift: Option<f64>,
    pub lift: Option<LiftSpec>,
    // Static.
    /// Eccentric circle radius, mm.
    pub radius: Option<f64>,
    /// Circle centre relative to the shaft centre at control angle 0, mm.
    #[serde(default, deserialize_with = "crate::bounds::xy_opt")]
    pub offset: Option<[f64; 2]>,
    /// Control-angle range `[from, to]`, degrees.
    #[serde(default, deserialize_with = "crate::bounds::xy_opt")]
    pub control: Option<[f64; 2]>,
    /// Control-angle step over the range, degrees.
    pub control_step: Option<f64>,
}

#[derive(Debug, Deserialize, Clone, Copy, Default, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum EccentricKind {
    #[default]
    Rotating,
    Static,
}

impl EccentricSpec {
    /// Whether this is a static eccentric (UniValve).
    pub fn is_static(&self) -> bool {
        self.kind == EccentricKind::Static
    }
}

/// Default control-angle step of a static eccentric, degrees.
pub const DEFAULT_CONTROL_STEP: f64 = 10.0;

#[derive(Debug, Deserialize, Clone, Copy)]
#[serde(rename_all = "lowercase")]
pub enum SenseSpec {
    Ccw,
    Cw,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LiftSpec {
    pub segments: Option<Vec<SegmentSpec>>,
    /// CSV with columns `angle_deg`, `lift_mm`, relative to the spec file.
    pub table: Option<PathBuf>,
}

#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum SegmentSpec {
    Rise {
        law: String,
        duration: f64,
        to: Option<f64>,
        /// With `law = "acceleration"`: the valve acceleration's control values in time order
        /// (only the shape matters; each sign group is rescaled so that the lift closes).
        acceleration: Option<Vec<f64>>,
        /// With `law = "acceleration"`: the interior knots in (0, 1); default uniform.
        knots: Option<Vec<f64>>,
        /// With `law = "acceleration"`: `"zero"` (default) or `"free"`.
        end_jerk: Option<String>,
        /// With `law = "polynomial"`: the shape coefficients of `Q` in `s″ = u⁴·Q(u)`.
        coefficients: Option<Vec<f64>>,
        /// With `law = "polynomial"`: `"free"` (default), `"zero"` or `"dwell"`.
        top: Option<String>,
        /// An opening ramp at the rise's start (docs/spec.md, "Ramps").
        ramp: Option<RampSpec>,
    },
    Fall {
        law: String,
        duration: f64,
        to: Option<f64>,
        acceleration: Option<Vec<f64>>,
        knots: Option<Vec<f64>>,
        end_jerk: Option<String>,
        coefficients: Option<Vec<f64>>,
        top: Option<String>,
        /// A closing ramp at the fall's end.
        ramp: Option<RampSpec>,
    },
    Plateau {
        duration: f64,
    },
    Dwell {
        duration: f64,
    },
}

/// `ramp = { height, velocity, buildup }` of a rise or fall: the constant-velocity section at
/// its dwell end.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RampSpec {
    /// Lift at the ramp's flank end above the dwell, mm.
    pub height: f64,
    /// The ramp's constant velocity, mm per cam radian.
    pub velocity: f64,
    /// The velocity build-up at the dwell end, degrees (default half of height/velocity).
    pub buildup: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LeverSpec {
    #[serde(deserialize_with = "crate::bounds::xy")]
    pub cam_roller: [f64; 2],
    #[serde(deserialize_with = "crate::bounds::xy")]
    pub eccentric_roller: [f64; 2],
    #[serde(default, deserialize_with = "crate::bounds::xy_opt")]
    pub guide_point: Option<[f64; 2]>,
    /// Bore diameter of both roller axles in the lever drawing, mm.
    #[serde(default = "default_axle_bore")]
    pub axle_bore_diameter: f64,
    /// Outline of the lever body: a closed polygon, head frame in the reference configuration.
    #[serde(default, deserialize_with = "crate::bounds::xy_list_opt")]
    pub outline: Option<Vec<[f64; 2]>>,
    /// The body (docs/lever.md): wall around each axle bore, mm (default 2.5).
    #[serde(default = "default_wall")]
    pub wall: f64,
    /// Fillet radius at each end of the working contour, mm (default 2).
    #[serde(default = "default_fillet")]
    pub fillet: f64,
    /// Straight runout beyond each end of the working contour, mm (default 4).
    #[serde(default = "default_runout")]
    pub runout: f64,
    /// Plate thickness for the mass properties, mm (default 10).
    #[serde(default = "default_thickness")]
    pub thickness: f64,
    /// Density for the mass properties, kg/m³ (default 7850, steel).
    #[serde(default = "default_density")]
    pub density: f64,
}

fn default_axle_bore() -> f64 {
    6.0
}
fn default_wall() -> f64 {
    2.5
}
fn default_fillet() -> f64 {
    2.0
}
fn default_runout() -> f64 {
    4.0
}
fn default_thickness() -> f64 {
    10.0
}
fn default_density() -> f64 {
    7850.0
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct GuideSpec {
    #[serde(default, deserialize_with = "crate::bounds::xy_opt")]
    pub center: Option<[f64; 2]>,
    pub radius: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RockerSpec {
    #[serde(deserialize_with = "crate::bounds::xy")]
    pub pivot: [f64; 2],
    #[serde(deserialize_with = "crate::bounds::xy")]
    pub roller_center: [f64; 2],
    pub roller_radius: f64,
    #[serde(deserialize_with = "crate::bounds::xy")]
    pub pad_center: [f64; 2],
    pub pad_radius: f64,
    /// Outline of the rocker body: a closed polygon, head frame in the reference configuration.
    #[serde(default, deserialize_with = "crate::bounds::xy_list_opt")]
    pub outline: Option<Vec<[f64; 2]>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ValveSpec {
    #[serde(deserialize_with = "crate::bounds::xy")]
    pub direction: [f64; 2],
    pub max_lift: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorkingSpec {
    #[serde(default = "default_transfer")]
    pub transfer: String,
    pub ramp: Option<f64>,
    #[serde(default, deserialize_with = "crate::bounds::xy_list_opt")]
    pub table: Option<Vec<[f64; 2]>>,
    #[serde(default = "default_working_intervals")]
    pub intervals: usize,
}

impl Default for WorkingSpec {
    fn default() -> Self {
        WorkingSpec {
            transfer: default_transfer(),
            ramp: None,
            table: None,
            intervals: default_working_intervals(),
        }
    }
}

fn default_transfer() -> String {
    "linear".into()
}
fn default_working_intervals() -> usize {
    1000
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SynthesisSpec {
    /// Disk-angle spacing of the pitch points, degrees.
    #[serde(default = "default_step")]
    pub step: f64,
}

impl Default for SynthesisSpec {
    fn default() -> Self {
        SynthesisSpec {
            step: default_step(),
        }
    }
}

fn default_step() -> f64 {
    0.1
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// Cam-angle step, degrees.
    #[serde(default = "default_step")]
    pub step: f64,
    /// Lift threshold of the duration, mm.
    #[serde(default = "default_threshold")]
    pub threshold: f64,
    /// Usable phase range `[from, to]`, degrees.
    #[serde(default, deserialize_with = "crate::bounds::xy_opt")]
    pub phase: Option<[f64; 2]>,
    /// Phase step over the usable range, degrees.
    #[serde(default = "default_phase_step")]
    pub phase_step: f64,
}

impl Default for SimulationSpec {
    fn default() -> Self {
        SimulationSpec {
            step: default_step(),
            threshold: default_threshold(),
            phase: None,
            phase_step: default_phase_step(),
        }
    }
}

fn default_threshold() -> f64 {
    0.3
}
fn default_phase_step() -> f64 {
    10.0
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExportSpec {
    /// Arc-fit tolerance, mm.
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// "r12" (default) or "r2000".
    #[serde(default = "default_format")]
    pub format: String,
}

fn default_format() -> String {
    "r12".into()
}

impl Default for ExportSpec {
    fn default() -> Self {
        ExportSpec {
            tolerance: default_tolerance(),
            format: default_format(),
        }
    }
}

fn default_tolerance() -> f64 {
    0.0005
}

/// A spec read from text, with the text kept to locate errors.
pub struct Loaded {
    pub spec: Spec,
    pub source: String,
    pub path: PathBuf,
}

/// Line and column (1-based) of a byte offset.
fn line_col(src: &str, offset: usize) -> (usize, usize) {
    let before = &src[..offset.min(src.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// `field`, then each field enclosing it: `a.b[2].c`, `a.b[2]`, `a.b`, `a`.
fn enclosing(field: &str) -> impl Iterator<Item = &str> {
    std::iter::successors(Some(field), |f| {
        f.rfind(['.', '['])
            .map(|k| &f[..k])
            .filter(|p| !p.is_empty())
    })
}

impl Loaded {
    /// Parses spec text; `path` names it in messages and anchors relative table paths.
    pub fn parse(path: &Path, source: String) -> Result<Loaded, SpecError> {
        match toml::from_str::<Spec>(&source) {
            Ok(spec) => {
                let loaded = Loaded {
                    spec,
                    source,
                    path: path.to_path_buf(),
                };
                loaded.check_outlines()?;
                loaded.validate()?;
                Ok(loaded)
            }
            Err(e) => {
                let at = e.span().map(|s| line_col(&source, s.start));
                let msg = e.message().to_string();
                let message = match at {
                    Some((l, c)) => format!("{}:{l}:{c}: {msg}", path.display()),
                    None => format!("{}: {msg}", path.display()),
                };
                Err(SpecError { message })
            }
        }
    }

    /// Validates `lever.outline` and `rocker.outline`: at least 3 points, finite coordinates.
    fn check_outlines(&self) -> Result<(), SpecError> {
        for (field, o) in [
            ("lever.outline", &self.spec.lever.outline),
            ("rocker.outline", &self.spec.rocker.outline),
        ] {
            let Some(pts) = o else { continue };
            if pts.len() < 3 {
                return Err(self.error(
                    field,
                    format!(
                        "a closed polygon needs at least 3 points [x, y], got {}",
                        pts.len()
                    ),
                ));
            }
            if let Some(k) = pts
                .iter()
                .position(|p| !(p[0].is_finite() && p[1].is_finite()))
            {
                return Err(
                    self.error(&format!("{field}[{k}]"), "must be finite coordinates in mm")
                );
            }
        }
        Ok(())
    }

    /// The part outlines for the clearance check: closed polygons (the last point joins the
    /// first), head frame in the reference configuration, mm; validated when the spec was
    /// parsed (at least 3 points, finite).
    pub fn outlines(&self) -> Outlines {
        let conv = |o: &Option<Vec<[f64; 2]>>| {
            o.as_ref()
                .map(|v| v.iter().map(|p| Point::new(p[0], p[1])).collect())
        };
        Outlines {
            lever: conv(&self.spec.lever.outline),
            rocker: conv(&self.spec.rocker.outline),
        }
    }

    /// The lever body's dimensions (`[lever]` bore, wall, fillet, runout; the shafts are the
    /// discs' bores; the clearance is `limits.clearance`), validated by `bounds`.
    pub fn lever_body(&self) -> hvvt_synthesis::lever_body::BodyInput {
        let l = &self.spec.lever;
        hvvt_synthesis::lever_body::BodyInput {
            bore_diameter: l.axle_bore_diameter,
            wall: l.wall,
            fillet: l.fillet,
            runout: l.runout,
            shafts: [
                self.spec.cam.bore_diameter,
                self.spec.eccentric.bore_diameter,
            ],
            clearance: self.limits().clearance,
        }
    }

    /// The engine timing of `[engine]` (validated by `validate`), `None` without it.
    pub fn engine(&self) -> Option<hvvt_kinematics::EngineTiming> {
        let e = self.spec.engine.as_ref()?;
        Some(hvvt_kinematics::EngineTiming {
            tdc_cam_deg: e.tdc_cam_angle,
            timing_lift: e.timing_lift,
            side: if e.side.eq_ignore_ascii_case("intake") {
                hvvt_kinematics::Side::Intake
            } else {
                hvvt_kinematics::Side::Exhaust
            },
        })
    }

    /// The limits of `[limits]`.
    pub fn limits(&self) -> Limits {
        self.spec.limits.to_limits()
    }

    /// Synthesises the design the spec describes and holds it to its round trip (the forward
    /// solve along the synthesis motions gives back the input curves, on the assembled branch:
    /// `hvvt_kinematics::roundtrip`); errors are located in the spec.
    ///
    /// # Errors
    ///
    /// A field out of range, or a synthesis that fails or does not round-trip
    /// ([`Loaded::synthesis_error`]).
    pub fn synthesize(&self) -> Result<Design, SpecError> {
        let input = self.design_input()?;
        let design = Design::synthesize(&input).map_err(|e| self.synthesis_error(&e))?;
        use hvvt_kinematics::roundtrip::{round_trip, TOLERANCE};
        match round_trip(&design, TOLERANCE) {
            Ok(_) => Ok(design),
            Err(hvvt_kinematics::KinematicsError::Synthesis { source, .. }) => {
                Err(self.synthesis_error(&source))
            }
            Err(e) => Err(SpecError {
                message: format!("{}: round trip: {e}", self.path.display()),
            }),
        }
    }

    /// Whether the eccentric is static (UniValve): the simulation sweeps its control angle.
    pub fn is_static(&self) -> bool {
        self.spec.eccentric.is_static()
    }

    /// The control-angle sweep of a static eccentric, degrees: `eccentric.control` in steps of
    /// `eccentric.control_step` (default 10°). `None` for a rotating eccentric.
    pub fn control_range(&self) -> Option<([f64; 2], f64)> {
        let e = &self.spec.eccentric;
        if !e.is_static() {
            return None;
        }
        Some((e.control?, e.control_step.unwrap_or(DEFAULT_CONTROL_STEP)))
    }

    /// Reads and parses a spec file.
    pub fn read(path: &Path) -> Result<Loaded, SpecError> {
        let bytes =
            crate::bounds::read_bounded(path, crate::bounds::MAX_SPEC_BYTES).map_err(|e| {
                SpecError {
                    message: format!("{}: cannot read the spec: {e}", path.display()),
                }
            })?;
        let source = String::from_utf8(bytes).map_err(|e| SpecError {
            message: format!("{}: the spec is not UTF-8 text: {e}", path.display()),
        })?;
        Loaded::parse(path, source)
    }

    /// `file:line:column: ` of a dotted field path (`cam.lift.segments[2].duration`); where
    /// the text does not have the field itself (a default, a key written another way) the
    /// nearest enclosing field or table it has; `file: ` when it has none of them.
    pub fn locate(&self, field: &str) -> String {
        let at = enclosing(field)
            .find_map(|f| locate_span(&self.source, f))
            .map(|o| line_col(&self.source, o));
        match at {
            Some((l, c)) => format!("{}:{l}:{c}", self.path.display()),
            None => self.path.display().to_string(),
        }
    }

    /// Whether the spec's text sets `field` (a default does not).
    pub fn names(&self, field: &str) -> bool {
        locate_span(&self.source, field).is_some()
    }

    /// An error about `field`, located.
    pub fn error(&self, field: &str, reason: impl std::fmt::Display) -> SpecError {
        SpecError {
            message: format!("{}: {field}: {reason}", self.locate(field)),
        }
    }

    /// A synthesis error, located where it names a field or a segment.
    pub fn synthesis_error(&self, e: &SynthesisError) -> SpecError {
        match e {
            SynthesisError::Layout { field, reason } => self.error(field, reason),
            SynthesisError::InputCurve {
                curve,
                segment: Some(i),
                ..
            } => SpecError {
                message: format!(
                    "{}: {e}",
                    self.locate(&format!("{curve}.lift.segments[{i}]"))
                ),
            },
            SynthesisError::InputCurve {
                curve,
                segment: None,
                ..
            } => SpecError {
                message: format!("{}: {e}", self.locate(&format!("{curve}.lift"))),
            },
            SynthesisError::Geometry { .. } => SpecError {
                message: format!("{}: {e}", self.path.display()),
            },
        }
    }

    /// The design id: the spec's, or the file stem.
    pub fn design_id(&self) -> String {
        if self.spec.design.id.is_empty() {
            self.path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default()
        } else {
            self.spec.design.id.clone()
        }
    }

    // About 100 lines on purpose: one statement per spec field in the order docs/spec.md
    // lists them, so a field and its check are found together; split, the list would scatter.
    /// The synthesis input this spec describes.
    pub fn design_input(&self) -> Result<DesignInput, SpecError> {
        let s = &self.spec;
        let pt = |a: [f64; 2]| Point::new(a[0], a[1]);
        let sense = |x: SenseSpec| match x {
            SenseSpec::Ccw => Sense::Ccw,
            SenseSpec::Cw => Sense::Cw,
        };
        let max_lift = s.cam.max_lift.ok_or_else(|| {
            self.error("cam.max_lift", "missing: the cam's maximum lift H1 in mm")
        })?;
        let w = &s.working_curve;
        let name = w.transfer.as_str();
        if w.ramp.is_some() && !matches!(name, "ramp" | "seating-ramp") {
            return Err(self.error(
                "working_curve.ramp",
                format!("given, but working_curve.transfer is \"{name}\"; set transfer = \"ramp\""),
            ));
        }
        if w.table.is_some() && name != "table" {
            return Err(self.error(
                "working_curve.table",
                format!(
                    "given, but working_curve.transfer is \"{name}\"; set transfer = \"table\""
                ),
            ));
        }
        let ramp = || {
            w.ramp.ok_or_else(|| {
                self.error(
                    "working_curve.ramp",
                    "missing: the ramp's share of the cam lift, in [0.001, 0.999]",
                )
            })
        };
        let transfer = match name {
            "linear" => Transfer::Linear,
            "ramp" => Transfer::Ramp { u_r: ramp()? },
            "seating-ramp" => Transfer::SeatingRamp { u_r: ramp()? },
            "table" => {
                let pts = w.table.as_ref().ok_or_else(|| {
                    self.error(
                        "working_curve.table",
                        "missing: the points [u, T(u)] of the transfer law, from [0, 0] to [1, 1]",
                    )
                })?;
                let pts: Vec<(f64, f64)> = pts.iter().map(|p| (p[0], p[1])).collect();
                Transfer::Table(std::sync::Arc::new(
                    TransferTable::new(&pts).map_err(|e| self.synthesis_error(&e))?,
                ))
            }
            other => {
                return Err(self.error(
                    "working_curve.transfer",
                    format!("unknown transfer law \"{other}\" (use \"linear\", \"ramp\", \"seating-ramp\" or \"table\")"),
                ))
            }
        };
        let e = &s.eccentric;
        let (static_eccentric, eccentric_base) = self.eccentric_kind_fields()?;
        let layout = LayoutInput {
            cam: Disk {
                center: pt(s.cam.center),
                sense: sense(s.cam.sense),
                base_radius: s.cam.base_radius,
                max_lift,
                roller_radius: s.cam.roller_radius,
            },
            eccentric: Disk {
                center: pt(e.center),
                sense: sense(e.sense),
                base_radius: eccentric_base,
                max_lift: f64::NAN,
                roller_radius: e.roller_radius,
            },
            eccentric_max_lift: e.max_lift,
            p1: pt(s.lever.cam_roller),
            p2: pt(s.lever.eccentric_roller),
            guide_point: s.lever.guide_point.map(pt),
            guide_center: s.guide.center.map(pt),
            guide_radius: s.guide.radius,
            rocker: Rocker {
                pivot: pt(s.rocker.pivot),
                roller_center: pt(s.rocker.roller_center),
                roller_radius: s.rocker.roller_radius,
                pad_center: pt(s.rocker.pad_center),
                pad_radius: s.rocker.pad_radius,
            },
            valve_direction: Vec2::new(s.valve.direction[0], s.valve.direction[1]),
            valve_max_lift: s.valve.max_lift,
            transfer,
            static_eccentric,
        };
        let step = s.synthesis.step;
        if !(step > 0.0 && step <= 5.0) || ((360.0 / step) - (360.0 / step).round()).abs() > 1e-9 {
            return Err(self.error(
                "synthesis.step",
                format!("{step}° must divide 360° and lie in (0°, 5°]"),
            ));
        }
        if !(50..=100_000).contains(&s.working_curve.intervals) {
            return Err(self.error("working_curve.intervals", "must lie in [50, 100000]"));
        }
        Ok(DesignInput {
            layout,
            cam_lift: self.lift_curve("cam", &s.cam.lift, s.valve.max_lift)?,
            eccentric_lift: match &e.lift {
                Some(l) if !e.is_static() => self.lift_curve("eccentric", l, s.valve.max_lift)?,
                // A static eccentric at its full-lift setting: the valve lift with the cam at
                // maximum is V_max at every eccentric angle.
                _ => {
                    let angles: Vec<f64> = (0..8).map(|k| k as f64 * 45.0).collect();
                    LiftCurve::from_table("eccentric", &angles, &[s.valve.max_lift; 8])
                        .map_err(|err| self.synthesis_error(&err))?
                }
            },
            step: step.to_radians(),
            working_intervals: s.working_curve.intervals,
        })
    }

    // About 100 lines on purpose: the rotating and the static eccentric each validate their
    // own fields side by side, one statement per field.
    /// The kind-specific `[eccentric]` fields: the static eccentric (or `None`) and the base
    /// radius of a rotating one (NaN for a static one). Fields of the other kind are refused.
    fn eccentric_kind_fields(
        &self,
    ) -> Result<(Option<hvvt_synthesis::disk::StaticEccentricInput>, f64), SpecError> {
        let e = &self.spec.eccentric;
        if e.is_static() {
            for (f, given) in [
                ("eccentric.base_radius", e.base_radius.is_some()),
                ("eccentric.max_lift", e.max_lift.is_some()),
                ("eccentric.lift", e.lift.is_some()),
            ] {
                if given {
                    return Err(self.error(
                        f,
                        "does not apply to a static eccentric (kind = \"static\"): give radius, offset and control",
                    ));
                }
            }
            if self.spec.simulation.phase.is_some() {
                return Err(self.error(
                    "simulation.phase",
                    "a static eccentric has no phase: its control-angle range is eccentric.control",
                ));
            }
            let offset = e.offset.ok_or_else(|| {
                self.error(
                    "eccentric.offset",
                    "missing: the circle centre relative to the shaft centre at control angle 0, [x, y] mm",
                )
            })?;
            let control = e.control.ok_or_else(|| {
                self.error(
                    "eccentric.control",
                    "missing: the control-angle range [from, to], degrees (0 = full lift)",
                )
            })?;
            if !(control[0].is_finite() && control[1].is_finite()) || control[1] < control[0] {
                return Err(self.error(
                    "eccentric.control",
                    format!(
                        "[{}, {}] must be a finite range [from, to] with from <= to, degrees",
                        control[0], control[1]
                    ),
                ));
            }
            if let Some(st) = e.control_step {
                if !(st.is_finite() && st > 0.0) {
                    return Err(self.error(
                        "eccentric.control_step",
                        format!("{st}° must be a positive angle"),
                    ));
                }
            }
            if let Some(r) = e.radius {
                if !(r.is_finite() && r > 0.0) {
                    return Err(self.error(
                        "eccentric.radius",
                        format!("must be a positive length in mm, got {r}"),
                    ));
                }
            }
            Ok((
                Some(hvvt_synthesis::disk::StaticEccentricInput {
                    offset: Vec2::new(offset[0], offset[1]),
                    radius: e.radius,
                    control: (control[0].to_radians(), control[1].to_radians()),
                }),
                f64::NAN,
            ))
        } else {
            for (f, given) in [
                ("eccentric.radius", e.radius.is_some()),
                ("eccentric.offset", e.offset.is_some()),
                ("eccentric.control", e.control.is_some()),
                ("eccentric.control_step", e.control_step.is_some()),
            ] {
                if given {
                    return Err(self.error(
                        f,
                        "applies only to a static eccentric: set eccentric.kind = \"static\"",
                    ));
                }
            }
            if e.lift.is_none() {
                return Err(self.error(
                    "eccentric.lift",
                    "missing: segments = [...] or table = \"file.csv\"",
                ));
            }
            let base = e.base_radius.ok_or_else(|| {
                self.error(
                    "eccentric.base_radius",
                    "missing: the base (zero-lift) circle radius of the contour, mm",
                )
            })?;
            Ok((None, base))
        }
    }

    /// `law` with the segment's ramp, if it has one, at its dwell end (`at_end` for a fall).
    #[allow(clippy::too_many_arguments)]
    fn ramped(
        &self,
        name: &str,
        i: usize,
        law: Law,
        ramp: &Option<RampSpec>,
        step_mm: f64,
        duration_deg: f64,
        at_end: bool,
    ) -> Result<Law, SpecError> {
        let Some(r) = ramp else {
            return Ok(law);
        };
        let ramp = hvvt_synthesis::ramp::Ramp {
            height_mm: r.height,
            velocity_mm_per_rad: r.velocity,
            buildup_deg: r.buildup,
        };
        hvvt_synthesis::ramp::RampedLaw::new(
            name,
            Some(i),
            law,
            ramp,
            step_mm,
            duration_deg,
            at_end,
        )
        .map(|r| Law::Ramped(std::sync::Arc::new(r)))
        .map_err(|e| match e {
            SynthesisError::InputCurve { reason, .. } => {
                self.error(&format!("{name}.lift.segments[{i}].ramp"), reason)
            }
            e => self.synthesis_error(&e),
        })
    }

    /// The law of segment `i` of curve `name`: a closed-form law by name, or with
    /// `law = "acceleration"` an [`AccelerationLaw`] from the valve acceleration's shape
    /// (`acceleration`, `knots`, `end_jerk`; those three apply to that law only).
    #[allow(clippy::too_many_arguments)]
    fn segment_law(
        &self,
        name: &str,
        i: usize,
        law: &str,
        acceleration: &Option<Vec<f64>>,
        knots: &Option<Vec<f64>>,
        end_jerk: &Option<String>,
        (coefficients, top): (&Option<Vec<f64>>, &Option<String>),
        fall: bool,
    ) -> Result<Law, SpecError> {
        let field = |f: &str| format!("{name}.lift.segments[{i}].{f}");
        let is_poly = law.trim().eq_ignore_ascii_case("polynomial");
        if is_poly {
            return self.polynomial_law(
                name,
                i,
                coefficients,
                top,
                fall,
                [
                    ("acceleration", acceleration.is_some()),
                    ("knots", knots.is_some()),
                    ("end_jerk", end_jerk.is_some()),
                ],
            );
        }
        for (f, given) in [
            ("coefficients", coefficients.is_some()),
            ("top", top.is_some()),
        ] {
            if given {
                return Err(self.error(
                    &field(f),
                    format!("applies only with law = \"polynomial\", not with law = \"{law}\""),
                ));
            }
        }
        let is_acc = law.trim().eq_ignore_ascii_case("acceleration");
        let Some(shape) = acceleration else {
            if is_acc {
                return Err(self.error(
                    &field("acceleration"),
                    "missing: law = \"acceleration\" needs the valve acceleration's control \
                     values in time order, acceleration = [...] (mm/rad², only the shape \
                     matters)",
                ));
            }
            for (f, given) in [("knots", knots.is_some()), ("end_jerk", end_jerk.is_some())] {
                if given {
                    return Err(self.error(
                        &field(f),
                        format!(
                            "applies only with law = \"acceleration\" (and acceleration = \
                             [...]), not with law = \"{law}\""
                        ),
                    ));
                }
            }
            return Law::parse(name, Some(i), law).map_err(|e| self.synthesis_error(&e));
        };
        if !is_acc {
            return Err(self.error(
                &field("acceleration"),
                format!("control values need law = \"acceleration\", not law = \"{law}\""),
            ));
        }
        let ends = match end_jerk.as_deref().map(str::trim) {
            None => EndJerk::Zero,
            Some(e) if e.eq_ignore_ascii_case("zero") => EndJerk::Zero,
            Some(e) if e.eq_ignore_ascii_case("free") => EndJerk::Free,
            Some(other) => {
                return Err(self.error(
                    &field("end_jerk"),
                    format!("unknown end condition \"{other}\" (use \"zero\" or \"free\")"),
                ))
            }
        };
        AccelerationLaw::from_valve_shape(knots.as_deref(), shape, ends, fall)
            .map(Law::acceleration)
            .map_err(|e| match e {
                SynthesisError::InputCurve { reason, .. } => {
                    // Knot errors name the knots; every other the control values.
                    let f = if knots.is_some() && reason.contains("knot") {
                        "knots"
                    } else {
                        "acceleration"
                    };
                    self.error(&field(f), reason)
                }
                other => self.synthesis_error(&other.located(name, Some(i))),
            })
    }

    /// `law = "polynomial"`: the shape coefficients and the top's end condition; a fall is
    /// the mirror of the rise they give (its dwell end at the segment's end).
    fn polynomial_law(
        &self,
        name: &str,
        i: usize,
        coefficients: &Option<Vec<f64>>,
        top: &Option<String>,
        fall: bool,
        others: [(&str, bool); 3],
    ) -> Result<Law, SpecError> {
        let field = |f: &str| format!("{name}.lift.segments[{i}].{f}");
        for (f, given) in others {
            if given {
                return Err(self.error(
                    &field(f),
                    "applies only with law = \"acceleration\", not with law = \"polynomial\" \
                     (its shape is coefficients = [...])",
                ));
            }
        }
        let top = match top.as_deref().map(str::trim) {
            None => PolyTop::Free,
            Some(t) if t.eq_ignore_ascii_case("free") => PolyTop::Free,
            Some(t) if t.eq_ignore_ascii_case("zero") => PolyTop::Zero,
            Some(t) if t.eq_ignore_ascii_case("dwell") => PolyTop::Dwell,
            Some(other) => {
                return Err(self.error(
                    &field("top"),
                    format!(
                        "unknown end condition \"{other}\" (use \"free\", \"zero\" or \"dwell\")"
                    ),
                ))
            }
        };
        let shape = coefficients.as_deref().unwrap_or(&[]);
        let rise = PolynomialLaw::new(shape, top).map_err(|e| match e {
            SynthesisError::InputCurve { reason, .. } => self.error(&field("coefficients"), reason),
            other => self.synthesis_error(&other.located(name, Some(i))),
        })?;
        Ok(Law::polynomial(if fall { rise.reversed() } else { rise }))
    }

    // About 100 lines on purpose: one branch per segment kind, each validating its own fields
    // where they are read.
    pub(crate) fn lift_curve(
        &self,
        name: &str,
        l: &LiftSpec,
        vmax: f64,
    ) -> Result<LiftCurve, SpecError> {
        match (&l.segments, &l.table) {
            (Some(_), Some(_)) => Err(self.error(
                &format!("{name}.lift"),
                "give either segments or table, not both",
            )),
            (None, None) => Err(self.error(
                &format!("{name}.lift"),
                "missing: segments = [...] or table = \"file.csv\"",
            )),
            (Some(segs), None) => {
                let mut out = Vec::with_capacity(segs.len());
                // The lift each segment starts from: a ramp's shares are of its flank's step.
                let mut level = 0.0;
                for (i, sg) in segs.iter().enumerate() {
                    out.push(match sg {
                        SegmentSpec::Rise {
                            law: n,
                            duration,
                            to,
                            acceleration,
                            knots,
                            end_jerk,
                            coefficients,
                            top,
                            ramp,
                        } => {
                            let law = self.segment_law(
                                name,
                                i,
                                n,
                                acceleration,
                                knots,
                                end_jerk,
                                (coefficients, top),
                                false,
                            )?;
                            let end = to.unwrap_or(vmax);
                            let step = end - level;
                            level = end;
                            Segment::Rise {
                                law: self.ramped(name, i, law, ramp, step, *duration, false)?,
                                duration_deg: *duration,
                                to_mm: *to,
                            }
                        }
                        SegmentSpec::Fall {
                            law: n,
                            duration,
                            to,
                            acceleration,
                            knots,
                            end_jerk,
                            coefficients,
                            top,
                            ramp,
                        } => {
                            let law = self.segment_law(
                                name,
                                i,
                                n,
                                acceleration,
                                knots,
                                end_jerk,
                                (coefficients, top),
                                true,
                            )?;
                            let end = to.unwrap_or(0.0);
                            let step = level - end;
                            level = end;
                            Segment::Fall {
                                law: self.ramped(name, i, law, ramp, step, *duration, true)?,
                                duration_deg: *duration,
                                to_mm: *to,
                            }
                        }
                        SegmentSpec::Plateau { duration } => Segment::Plateau {
                            duration_deg: *duration,
                        },
                        SegmentSpec::Dwell { duration } => Segment::Dwell {
                            duration_deg: *duration,
                        },
                    });
                }
                LiftCurve::from_segments(name, vmax, &out).map_err(|e| self.synthesis_error(&e))
            }
            (None, Some(table)) => {
                let path = self.path.parent().unwrap_or(Path::new(".")).join(table);
                let field = format!("{name}.lift.table");
                let bytes = crate::bounds::read_bounded(&path, crate::bounds::MAX_TABLE_BYTES)
                    .map_err(|e| self.error(&field, format!("{}: {e}", path.display())))?;
                let mut rdr = csv::Reader::from_reader(bytes.as_slice());
                let headers = rdr
                    .headers()
                    .map_err(|e| self.error(&field, format!("{}: {e}", path.display())))?
                    .clone();
                let col = |n: &str| headers.iter().position(|h| h.trim() == n);
                let (Some(ia), Some(il)) = (col("angle_deg"), col("lift_mm")) else {
                    return Err(self.error(
                        &field,
                        format!("{}: needs columns angle_deg and lift_mm", path.display()),
                    ));
                };
                let (mut angles, mut lifts) = (Vec::new(), Vec::new());
                for (k, rec) in rdr.records().enumerate() {
                    if k >= crate::bounds::MAX_TABLE_ROWS {
                        return Err(self.error(
                            &field,
                            format!(
                                "{}: more than {} rows",
                                path.display(),
                                crate::bounds::MAX_TABLE_ROWS
                            ),
                        ));
                    }
                    let rec =
                        rec.map_err(|e| self.error(&field, format!("{}: {e}", path.display())))?;
                    let num = |i: usize| -> Result<f64, SpecError> {
                        rec.get(i)
                            .and_then(|v| v.trim().parse::<f64>().ok())
                            .ok_or_else(|| {
                                self.error(
                                    &field,
                                    format!("{}:{}: not a number", path.display(), k + 2),
                                )
                            })
                    };
                    angles.push(num(ia)?);
                    lifts.push(num(il)?);
                }
                LiftCurve::from_table(name, &angles, &lifts).map_err(|e| self.synthesis_error(&e))
            }
        }
    }
}

/// Byte offset of a dotted field path in TOML text: tables, keys and `[i]` array indices.
fn locate_span(src: &str, field: &str) -> Option<usize> {
    let doc = toml_edit::ImDocument::parse(src).ok()?;
    let mut item: &toml_edit::Item = doc.as_item();
    let mut best: Option<usize> = None;
    for part in field.split('.') {
        let (key, index) = match part.split_once('[') {
            Some((k, rest)) => (k, rest.trim_end_matches(']').parse::<usize>().ok()),
            None => (part, None),
        };
        let table = item.as_table_like()?;
        let (k, next) = table.get_key_value(key)?;
        best = next.span().or_else(|| k.span()).map(|s| s.start).or(best);
        item = next;
        if let Some(i) = index {
            let arr = item.as_array()?;
            let v = arr.get(i)?;
            best = v.span().map(|s| s.start).or(best);
            match v.as_inline_table() {
                Some(_) => {
                    // Descend into an inline table of an array: re-wrap as an item.
                    return locate_in_inline(
                        v,
                        field.split_once(&format!("{part}.")).map(|x| x.1),
                        best,
                    );
                }
                None => return best,
            }
        }
    }
    best
}

fn locate_in_inline(
    v: &toml_edit::Value,
    rest: Option<&str>,
    best: Option<usize>,
) -> Option<usize> {
    let Some(rest) = rest else { return best };
    let t = v.as_inline_table()?;
    let key = rest.split('.').next()?;
    t.get(key).and_then(|x| x.span()).map(|s| s.start).or(best)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SRC: &str = "[cam]\nbase_radius = 16.0\n\n[cam.lift]\nsegments = [\n  { kind = \"rise\", law = \"4-5-6-7\", duration = 60.0 },\n  { kind = \"dwell\", duration = 300.0 },\n]\n";

    #[test]
    fn fields_are_located_by_line_and_column() {
        let o = locate_span(SRC, "cam.base_radius").unwrap();
        assert_eq!(line_col(SRC, o), (2, 15));
        let o = locate_span(SRC, "cam.lift.segments[1]").unwrap();
        assert_eq!(line_col(SRC, o).0, 7);
        let o = locate_span(SRC, "cam.lift.segments[0].duration").unwrap();
        assert_eq!(line_col(SRC, o), (6, 48));
        assert!(locate_span(SRC, "eccentric.center").is_none());
    }

    #[test]
    fn a_field_the_text_lacks_is_located_at_what_encloses_it() {
        let e: Vec<&str> = enclosing("loads.valve.spring.table[3].force").collect();
        assert_eq!(
            e,
            [
                "loads.valve.spring.table[3].force",
                "loads.valve.spring.table[3]",
                "loads.valve.spring.table",
                "loads.valve.spring",
                "loads.valve",
                "loads"
            ]
        );
        // `cam.lift.segments[0].shape` is not written: the segment it would belong to is.
        let at = enclosing("cam.lift.segments[0].shape").find_map(|f| locate_span(SRC, f));
        assert_eq!(at.map(|o| line_col(SRC, o).0), Some(6));
    }
}
