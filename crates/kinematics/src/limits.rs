//! The limits of a design and their evaluation over its phase (or control-angle) range:
//! accelerations, jerk, zero-lift integrity, undercut and concave radii, pressure angles and
//! the clearance between disks and bodies, each as a [`LimitRow`] with value, bound, margin,
//! unit and where.
//!
//! | limit | value | holds when |
//! |---|---|---|
//! | `acc_max` | largest valve acceleration over all phases | value ≤ limit |
//! | `acc_min` | smallest (most negative) acceleration | value ≥ limit |
//! | `jerk_max` | largest \|jerk\| (continuity: a lift, velocity or acceleration step shows as a jerk spike) | value ≤ limit |
//! | `unwanted_lift` | largest lift outside the intended event (zero-lift integrity) | value ≤ limit |
//! | `<part>.undercut` | smallest convex pitch radius of curvature | value ≥ roller radius + margin |
//! | `<part>.concave` | smallest concave contour radius of curvature | value ≥ wire radius + spark gap |
//! | `pressure_angle.<contact>` | largest pressure angle at the cam, eccentric, rocker roller | value ≤ limit |
//! | `main_event.unchanged` | largest \|lift − lift at the first phase\| over the main event's lifted interval (only when set) | value ≤ limit |
//! | `clearance.<disk>_<body>` | smallest gap between a disk contour and a body outline | value ≥ limit |
//! | `stress.<contact>` | largest Hertz p_max at the cam, eccentric, rocker roller and pad over phases and speeds | value ≤ limit |
//! | `min_force.<contact>` | smallest contact force over phases and speeds (separation) | value ≥ margin |
//! | `limit_speed` | the design's limit speed (smallest over contacts and phases) | value ≥ required speed |
//! | `coil_bind` | installed length − maximum lift − coil-bind length of the valve spring | value ≥ 0 |
//!
//! The load rows (docs/loads.md) are added by [`Evaluation::add_loads`] when the spec has loads.
//!
//! Margin is the distance to the limit, positive when the limit holds.

use crate::analysis::{self, ContourCurvature, Sweep};
use crate::family::{simulate_family, Swept};
use crate::loads::{Contact, Extreme, LoadsFamily, LoadsInput, LoadsSummary};
use crate::{KinematicsError, Mechanism, Run, RunOptions};
use hvvt_geometry::Point;
use hvvt_synthesis::Design;

/// The limits a design is checked against. Every field has a default ([`Limits::default`]);
/// angles are in degrees, lengths in mm, derivatives per cam radian.
#[derive(Clone, Debug, PartialEq)]
pub struct Limits {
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
    /// Largest pressure angle at the cam roller (normal against the direction P1 can move with
    /// the eccentric held: the guide tangent for G = P1, [`pressure_references`] for the
    /// others), degrees. Default 30 (the usual limit of a translating roller follower).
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
    /// The main event must stay unchanged over the phase range: the largest |lift − lift at the
    /// first phase| over the main event's lifted interval at the first phase
    /// ([`crate::windows::main_event_deviation`]) at most this, mm. Default `None`: not checked.
    pub main_event_unchanged: Option<f64>,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            acc_max: 70.0,
            acc_min: -26.0,
            jerk_max: 1000.0,
            unwanted_lift: 0.01,
            undercut_margin: 0.0,
            wire_radius: 0.125,
            spark_gap: 0.03,
            pressure_angle_cam: 30.0,
            pressure_angle_eccentric: 30.0,
            pressure_angle_rocker: 35.0,
            clearance: 0.5,
            main_event_unchanged: None,
        }
    }
}

/// Whether a limit is an upper or a lower bound.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bound {
    /// The value must not exceed the limit.
    Max,
    /// The value must not fall below the limit.
    Min,
}

/// One checked limit.
#[derive(Clone, Debug, PartialEq)]
pub struct LimitRow {
    /// Key, e.g. `acc_min` or `cam.undercut`.
    pub name: String,
    /// What it is, in words.
    pub description: String,
    /// The worst value found (`None`: nothing to check, e.g. a contour without concave parts).
    pub value: Option<f64>,
    /// The limit.
    pub limit: f64,
    /// Upper or lower bound.
    pub bound: Bound,
    /// Unit of value and limit.
    pub unit: &'static str,
    /// Where the worst value occurs.
    pub at: String,
}

impl LimitRow {
    /// Distance to the limit, positive when it holds.
    pub fn margin(&self) -> Option<f64> {
        self.value.map(|v| match self.bound {
            Bound::Max => self.limit - v,
            Bound::Min => v - self.limit,
        })
    }

    /// Whether the limit holds (a missing value holds; a non-finite one does not).
    pub fn pass(&self) -> bool {
        self.margin().is_none_or(|m| m >= 0.0)
    }
}

/// Body outlines for the clearance check: closed polygons (the last point joins the first),
/// head frame in the reference configuration, mm. A missing outline is not checked.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Outlines {
    /// The intermediate lever's body.
    pub lever: Option<Vec<Point>>,
    /// The rocker's body.
    pub rocker: Option<Vec<Point>>,
}

/// Everything the check (and the report) computes for a design over its phase range.
pub struct Evaluation {
    /// The synthesised design.
    pub design: Design,
    /// Its mechanism.
    pub mech: Mechanism,
    /// The phases (or control angles) evaluated, degrees, as given.
    pub phases_deg: Vec<f64>,
    /// The cam-angle step (radians) and threshold used.
    pub options: RunOptions,
    /// One run per phase.
    pub runs: Vec<Run>,
    /// One sweep (states and pressure angles) per phase.
    pub sweeps: Vec<Sweep>,
    /// Curvature of cam, eccentric and working curve.
    pub curvature: [ContourCurvature; 3],
    /// The checked limits.
    pub rows: Vec<LimitRow>,
    /// The loads over the phases and the speed range, when the spec has loads
    /// ([`Evaluation::add_loads`]).
    pub loads: Option<LoadsFamily>,
    /// The periodic dynamics over the phases and the speed range, when the spec asks for them
    /// ([`Evaluation::add_dynamics`]).
    pub dynamics: Option<crate::dynamics::DynamicsFamily>,
    /// The drawn lever body, when its rows were added ([`Evaluation::add_body`]).
    pub body: Option<hvvt_synthesis::lever_body::LeverBody>,
}

/// The load limits of `hvvt check` (docs/loads.md); the smallest contact force is the loads
/// input's margin.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadLimits {
    /// Largest Hertz p_max per contact (cam, eccentric, rocker roller, pad), MPa.
    pub stress: crate::loads::Stresses,
    /// The speed the design must reach, cam rpm.
    pub required_rpm: f64,
    /// The operating speeds over which stress and force are checked, cam rpm.
    pub speeds_rpm: Vec<f64>,
}

impl Evaluation {
    /// Synthesised `design` simulated at every angle of `phases_deg` (phases, or control
    /// angles of a static eccentric; degrees) with `options`, and checked against `limits`
    /// (clearance rows for every outline given).
    ///
    /// # Errors
    ///
    /// A bad run option or a failed contact solve ([`KinematicsError`]).
    pub fn evaluate(
        design: Design,
        phases_deg: Vec<f64>,
        options: RunOptions,
        limits: &Limits,
        outlines: &Outlines,
    ) -> Result<Evaluation, KinematicsError> {
        let mech = Mechanism::from_design(&design);
        let runs = simulate_family(&design, &mech, &phases_deg, &options)?;
        let sweeps = crate::par::try_map(&phases_deg, |&p| {
            analysis::sweep(&mech, p.to_radians(), options.step)
        })?;
        let wc = analysis::working_curvature(&design.working, &design.layout, 200, 1000).map_err(
            |source| KinematicsError::Geometry {
                what: "working curve zero-lift arc",
                source,
            },
        )?;
        let curvature = [
            analysis::disk_curvature(&design.cam),
            analysis::disk_curvature(&design.eccentric),
            wc,
        ];
        let swept = Swept::of(&mech).noun();
        let mut rows = limit_rows(limits, &runs, &sweeps, &curvature, swept);
        label_pressure_rows(&mut rows, design.layout.guided);
        if let Some(tol) = limits.main_event_unchanged {
            rows.push(main_event_row(&runs, tol, swept));
        }
        rows.extend(clearance_rows(
            &design,
            &mech,
            &sweeps,
            outlines,
            limits.clearance,
            swept,
        ));
        Ok(Evaluation {
            design,
            mech,
            phases_deg,
            options,
            runs,
            sweeps,
            curvature,
            rows,
            loads: None,
            dynamics: None,
            body: None,
        })
    }

    /// Adds the loads at every phase of the evaluation and every speed of `limits`, and their
    /// rows (stress, smallest force, limit speed, coil bind).
    ///
    /// # Errors
    ///
    /// An invalid loads input or speed, a failed solve.
    pub fn add_loads(
        &mut self,
        input: &LoadsInput,
        limits: &LoadLimits,
    ) -> Result<(), KinematicsError> {
        let fam = LoadsFamily::compute(
            &self.mech,
            input,
            &self.phases_deg,
            self.options.step,
            &limits.speeds_rpm,
        )?;
        self.rows.extend(load_rows(
            &fam,
            input.margin,
            limits,
            Swept::of(&self.mech).noun(),
        ));
        self.loads = Some(fam);
        Ok(())
    }

    /// What the evaluation sweeps.
    pub fn swept(&self) -> Swept {
        Swept::of(&self.mech)
    }

    /// Whether every limit holds.
    pub fn pass(&self) -> bool {
        self.rows.iter().all(LimitRow::pass)
    }

    /// The rows whose limit is exceeded.
    pub fn failed(&self) -> Vec<&LimitRow> {
        self.rows.iter().filter(|r| !r.pass()).collect()
    }
}
/// The `main_event.unchanged` row: the largest deviation of the main event from its lift at
/// the first phase, over every phase.
fn main_event_row(runs: &[Run], tol: f64, swept: &str) -> LimitRow {
    let worst = runs.first().and_then(|r0| {
        runs.iter()
            .filter_map(|r| {
                crate::windows::main_event_deviation(r0, r)
                    .map(|(d, at)| (d, at, r.summary.phase_deg))
            })
            .max_by(|a, b| a.0.total_cmp(&b.0))
    });
    LimitRow {
        name: "main_event.unchanged".into(),
        description: format!(
            "largest |lift change| of the main event (event 1) from its lift at the first {swept}, over its lifted interval"
        ),
        // No event at the first phase: nothing to stay unchanged, which fails the limit.
        value: Some(worst.map_or(f64::INFINITY, |w| w.0)),
        limit: tol,
        bound: Bound::Max,
        unit: "mm",
        at: match (worst, runs.first()) {
            (Some((_, at, p)), _) => position(at, swept, p),
            (None, Some(_)) => format!("no event at the first {swept}"),
            (None, None) => "-".into(),
        },
    }
}

fn deg(x: f64) -> String {
    format!("{:.1}°", x)
}

/// "cam angle 41.5°, phase 130.0°" (or "control angle" for `swept`), from degrees.
fn position(theta_deg: f64, swept: &str, phase_deg: f64) -> String {
    format!("cam angle {}, {swept} {}", deg(theta_deg), deg(phase_deg))
}

/// Where along a contour a station lies.
fn station(c: &ContourCurvature, i: usize) -> String {
    let s = &c.samples[i];
    if c.part == "working curve" {
        if s.param < 0.0 {
            format!(
                "working curve, zero-lift arc {} from the transition",
                deg(s.param.to_degrees())
            )
        } else {
            format!("working curve at u = {:.3}", s.param)
        }
    } else {
        format!(
            "{} at {} angle {}",
            c.part,
            c.part,
            deg(s.param.to_degrees())
        )
    }
}

/// The worst of `f` over every (phase, sample), with "cam angle, phase" as where.
fn worst_over<T>(
    items: &[T],
    swept: &str,
    phase_of: impl Fn(&T) -> f64,
    values: impl Fn(&T) -> Vec<(f64, f64)>,
    better: impl Fn(f64, f64) -> bool,
) -> Option<(f64, String)> {
    let mut best: Option<(f64, String)> = None;
    for it in items {
        for (theta, v) in values(it) {
            if best.as_ref().is_none_or(|b| better(v, b.0)) {
                best = Some((
                    v,
                    position(theta.to_degrees(), swept, phase_of(it).to_degrees()),
                ));
            }
        }
    }
    best
}

/// What the cam and eccentric rollers' pressure angles are measured against, by layout
/// (docs/layouts.md, "Pressure angles"): the direction the roller centre can move with the other
/// disk held.
pub fn pressure_references(guided: hvvt_synthesis::Guided) -> [&'static str; 2] {
    use hvvt_synthesis::Guided;
    match guided {
        Guided::CamRoller => ["the guide", "its circle about P1"],
        Guided::EccentricRoller => ["its circle about P2", "the guide"],
        Guided::Separate => [
            "its circle about the lever's instantaneous centre",
            "its circle about the lever's instantaneous centre",
        ],
    }
}

/// The cam and eccentric pressure-angle rows' descriptions for the layout `guided` (the rows
/// are written for G = P1).
pub(crate) fn label_pressure_rows(rows: &mut [LimitRow], guided: hvvt_synthesis::Guided) {
    let [cam, ecc] = pressure_references(guided);
    for r in rows.iter_mut() {
        let (roller, against) = match r.name.as_str() {
            "pressure_angle.cam" => ("cam", cam),
            "pressure_angle.eccentric" => ("eccentric", ecc),
            _ => continue,
        };
        r.description =
            format!("largest pressure angle at the {roller} roller (against {against})");
    }
}

pub(crate) fn limit_rows(
    lim: &Limits,
    runs: &[Run],
    sweeps: &[Sweep],
    curvature: &[ContourCurvature; 3],
    swept: &str,
) -> Vec<LimitRow> {
    let mut rows = Vec::new();
    let zip = |r: &Run, f: &dyn Fn(usize) -> f64| -> Vec<(f64, f64)> {
        (0..r.lift.len()).map(|i| (r.cam_angle[i], f(i))).collect()
    };
    let mut push = |name: &str,
                    description: &str,
                    found: Option<(f64, String)>,
                    limit: f64,
                    bound: Bound,
                    unit: &'static str| {
        let (value, at) = match found {
            Some((v, at)) => (Some(v), at),
            None => (None, "-".into()),
        };
        rows.push(LimitRow {
            name: name.into(),
            description: description.into(),
            value,
            limit,
            bound,
            unit,
            at,
        });
    };
    let gt = |a: f64, b: f64| a > b || a.is_nan();
    let lt = |a: f64, b: f64| a < b || a.is_nan();
    push(
        "acc_max",
        "largest valve acceleration",
        worst_over(
            runs,
            swept,
            |r| r.phase,
            |r| zip(r, &|i| r.acceleration[i]),
            gt,
        ),
        lim.acc_max,
        Bound::Max,
        "mm/rad²",
    );
    push(
        "acc_min",
        "smallest (most negative) valve acceleration",
        worst_over(
            runs,
            swept,
            |r| r.phase,
            |r| zip(r, &|i| r.acceleration[i]),
            lt,
        ),
        lim.acc_min,
        Bound::Min,
        "mm/rad²",
    );
    push(
        "jerk_max",
        "largest |jerk| (continuity of lift, velocity, acceleration)",
        worst_over(
            runs,
            swept,
            |r| r.phase,
            |r| zip(r, &|i| r.jerk[i].abs()),
            gt,
        ),
        lim.jerk_max,
        Bound::Max,
        "mm/rad³",
    );
    let unwanted = runs
        .iter()
        .filter_map(|r| {
            let s = &r.summary;
            s.unwanted_lift.map(|u| {
                let at = match s.unwanted_at_deg {
                    Some(a) => position(a, swept, s.phase_deg),
                    None => format!("nowhere ({swept} {})", deg(s.phase_deg)),
                };
                (u, at)
            })
        })
        .fold(None::<(f64, String)>, |acc, x| match acc {
            Some(a) if !gt(x.0, a.0) => Some(a),
            _ => Some(x),
        });
    push(
        "unwanted_lift",
        "largest lift outside the intended event (zero-lift integrity)",
        unwanted,
        lim.unwanted_lift,
        Bound::Max,
        "mm",
    );
    let keys = ["cam", "eccentric", "working_curve"];
    for (c, key) in curvature.iter().zip(keys) {
        push(
            &format!("{key}.undercut"),
            &format!(
                "smallest convex pitch radius of curvature of the {} (no undercut: ≥ roller radius {} mm + margin)",
                c.part, c.roller_radius
            ),
            c.min_convex_pitch_radius().map(|(v, i)| (v, station(c, i))),
            c.roller_radius + lim.undercut_margin,
            Bound::Min,
            "mm",
        );
        push(
            &format!("{key}.concave"),
            &format!(
                "smallest concave contour radius of the {} (EDM: ≥ wire radius + spark gap)",
                c.part
            ),
            c.min_concave_contour_radius()
                .map(|(v, i)| (v, station(c, i))),
            lim.wire_radius + lim.spark_gap,
            Bound::Min,
            "mm",
        );
    }
    let pa = |f: fn(&analysis::PressureAngles) -> f64| {
        move |s: &Sweep| -> Vec<(f64, f64)> {
            s.cam_angle
                .iter()
                .zip(&s.pressure)
                .map(|(&t, p)| (t, f(p).to_degrees()))
                .collect()
        }
    };
    push(
        "pressure_angle.cam",
        "largest pressure angle at the cam roller (against the guide)",
        worst_over(sweeps, swept, |s| s.phase, pa(|p| p.cam), gt),
        lim.pressure_angle_cam,
        Bound::Max,
        "deg",
    );
    push(
        "pressure_angle.eccentric",
        "largest pressure angle at the eccentric roller (against its circle about P1)",
        worst_over(sweeps, swept, |s| s.phase, pa(|p| p.eccentric), gt),
        lim.pressure_angle_eccentric,
        Bound::Max,
        "deg",
    );
    push(
        "pressure_angle.rocker",
        "largest pressure angle at the rocker roller (against its circle about the pivot)",
        worst_over(sweeps, swept, |s| s.phase, pa(|p| p.rocker), gt),
        lim.pressure_angle_rocker,
        Bound::Max,
        "deg",
    );
    rows
}

/// One row per (disk, body outline) pair given: the smallest gap over the sweeps.
fn clearance_rows(
    design: &Design,
    mech: &Mechanism,
    sweeps: &[Sweep],
    outlines: &Outlines,
    limit: f64,
    swept: &str,
) -> Vec<LimitRow> {
    use analysis::{Body, Disk};
    let contour = |p: &hvvt_synthesis::DiskProfile| -> Vec<Point> {
        // Every 5th synthesis sample (0.5° at the default step): chord error below 4e-4 mm.
        p.samples
            .iter()
            .step_by(5)
            .map(|s| p.contour_point(s.psi))
            .collect()
    };
    let disks = [
        ("cam", Disk::Cam, contour(&design.cam)),
        ("eccentric", Disk::Eccentric, contour(&design.eccentric)),
    ];
    let bodies = [
        ("lever", Body::Lever, &outlines.lever),
        ("rocker", Body::Rocker, &outlines.rocker),
    ];
    let mut rows = Vec::new();
    for (dname, disk, pts) in &disks {
        for (bname, body, outline) in &bodies {
            let Some(outline) = outline else { continue };
            let Some(c) = analysis::clearance(mech, *disk, pts, *body, outline, sweeps) else {
                continue;
            };
            rows.push(LimitRow {
                name: format!("clearance.{dname}_{bname}"),
                description: format!(
                    "smallest gap between the {dname} contour and the {bname} body (0: they overlap)"
                ),
                value: Some(c.distance),
                limit,
                bound: Bound::Min,
                unit: "mm",
                at: format!(
                    "{}{}",
                    position(c.cam_angle.to_degrees(), swept, c.phase.to_degrees()),
                    if c.overlap { " (overlap)" } else { "" }
                ),
            });
        }
    }
    rows
}

/// "cam angle 41.5°, phase 130.0°, 3000 rpm".
fn at_speed(theta_deg: f64, swept: &str, phase_deg: f64, rpm: f64) -> String {
    format!("{}, {rpm} rpm", position(theta_deg, swept, phase_deg))
}

/// The worst of `pick` over every (phase, speed) summary of `fam`, with where.
fn worst_summary(
    fam: &LoadsFamily,
    swept: &str,
    pick: impl Fn(&LoadsSummary) -> Extreme,
    larger: bool,
) -> Option<(f64, String)> {
    let mut best: Option<(f64, String)> = None;
    for (p, row) in fam.phases_deg.iter().zip(&fam.summaries) {
        for (rpm, s) in fam.speeds_rpm.iter().zip(row) {
            let e = pick(s);
            let better = best.as_ref().is_none_or(|b| {
                if larger {
                    e.value > b.0 || e.value.is_nan()
                } else {
                    e.value < b.0 || e.value.is_nan()
                }
            });
            if better {
                best = Some((e.value, at_speed(e.at_deg, swept, *p, *rpm)));
            }
        }
    }
    best
}

/// The load rows of a loads family: stress and smallest force per contact over every phase
/// and speed, the design's limit speed, and the coil-bind margin when the spring's lengths are
/// given.
pub fn load_rows(fam: &LoadsFamily, margin: f64, lim: &LoadLimits, swept: &str) -> Vec<LimitRow> {
    let mut rows = Vec::new();
    let range = match (fam.speeds_rpm.first(), fam.speeds_rpm.last()) {
        (Some(a), Some(b)) => format!("{a}..{b} rpm"),
        _ => "no speed".into(),
    };
    type Pick = fn(&LoadsSummary) -> Extreme;
    let stress: [(&str, &str, Pick, f64); 4] = [
        (
            "cam",
            "cam contour on the cam roller",
            |s| s.max_stress.cam,
            lim.stress.cam,
        ),
        (
            "eccentric",
            "eccentric contour on the eccentric roller",
            |s| s.max_stress.eccentric,
            lim.stress.eccentric,
        ),
        (
            "rocker",
            "working curve on the rocker roller",
            |s| s.max_stress.rocker,
            lim.stress.rocker,
        ),
        (
            "pad",
            "rocker pad on the valve tip",
            |s| s.max_stress.pad,
            lim.stress.pad,
        ),
    ];
    for (key, what, pick, limit) in stress {
        let found = worst_summary(fam, swept, pick, true);
        let (value, at) = found.map_or((None, "-".into()), |(v, a)| (Some(v), a));
        rows.push(LimitRow {
            name: format!("stress.{key}"),
            description: format!("largest Hertz contact stress, {what} ({range})"),
            value,
            limit,
            bound: Bound::Max,
            unit: "MPa",
            at,
        });
    }
    for c in Contact::ALL {
        let pick = move |s: &LoadsSummary| match c {
            Contact::Pad => s.min_force.pad,
            Contact::Cam => s.min_force.cam,
            Contact::Eccentric => s.min_force.eccentric,
            Contact::Rocker => s.min_force.rocker,
        };
        let found = worst_summary(fam, swept, pick, false);
        let (value, at) = found.map_or((None, "-".into()), |(v, a)| (Some(v), a));
        rows.push(LimitRow {
            name: format!("min_force.{}", c.name()),
            description: format!(
                "smallest {} contact force ({range}; below the margin the contact separates)",
                c.name()
            ),
            value,
            limit: margin,
            bound: Bound::Min,
            unit: "N",
            at,
        });
    }
    let limit = fam.limit();
    rows.push(LimitRow {
        name: "limit_speed".into(),
        description: format!(
            "limit speed: the cam speed at which a contact force falls to the {margin} N margin (engine speed 2×)"
        ),
        value: limit.map(|l| l.speed.value),
        limit: lim.required_rpm,
        bound: Bound::Min,
        unit: "rpm",
        at: limit.map_or("-".into(), |l| {
            if l.speed.value.is_finite() {
                format!(
                    "{} contact, {}",
                    l.contact.name(),
                    position(l.speed.at_deg, swept, fam.phases_deg[l.phase_index])
                )
            } else {
                "no contact unloads with speed".into()
            }
        }),
    });
    if let Some(m) = fam
        .runs
        .iter()
        .zip(&fam.phases_deg)
        .filter_map(|(r, p)| r.coil_bind_margin.map(|m| (m, *p)))
        .min_by(|a, b| a.0.total_cmp(&b.0))
    {
        rows.push(LimitRow {
            name: "coil_bind".into(),
            description:
                "valve spring: installed length − maximum lift − coil-bind length (solid: < 0)"
                    .into(),
            value: Some(m.0),
            limit: 0.0,
            bound: Bound::Min,
            unit: "mm",
            at: format!("{swept} {}", deg(m.1)),
        });
    }
    rows
}

/// The dynamics limits of `hvvt check` (docs/dynamics.md), checked over every phase of the
/// evaluation and every speed here.
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicsLimits {
    /// Largest seating velocity, m/s.
    pub seating_velocity: f64,
    /// Largest bounce: height above the seat after seating, mm.
    pub bounce_height: f64,
    /// Largest lift loss at the maximum, mm.
    pub lift_loss: f64,
    /// Longest separation of the train from the valve while the kinematic lift is above the
    /// duration threshold, cam degrees.
    pub separation: f64,
    /// The speeds, cam rpm.
    pub speeds_rpm: Vec<f64>,
}

impl Evaluation {
    /// Runs the dynamics at every phase of the evaluation and every speed of `limits` (on up
    /// to `threads` threads) and adds their rows: `dynamics.seating_velocity`,
    /// `dynamics.bounce_height`, `dynamics.lift_loss`, `dynamics.separation`. Returns the runs.
    ///
    /// # Errors
    ///
    /// An invalid loads or dynamics input, a failed solve or run.
    pub fn add_dynamics(
        &mut self,
        loads: &LoadsInput,
        input: &crate::dynamics::DynamicsInput,
        limits: &DynamicsLimits,
        threads: usize,
    ) -> Result<crate::dynamics::DynamicsFamily, KinematicsError> {
        use crate::dynamics::{Dynamics, DynamicsFamily};
        let ks = crate::loads::Kinetostatics::new(&self.mech, loads)?;
        let dynamics = Dynamics::new(ks, *input)?;
        let fam = DynamicsFamily::compute(
            &dynamics,
            &self.phases_deg,
            &limits.speeds_rpm,
            self.options.threshold,
            threads,
        )?;
        let swept = Swept::of(&self.mech).noun();
        self.rows
            .extend(crate::dynamics::limit_rows(&fam, limits, swept));
        self.dynamics = Some(fam.clone());
        Ok(fam)
    }
}
