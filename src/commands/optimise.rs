//! `hvvt optimise`: the longest plateau one input curve's event allows under the spec's
//! `[limits]` (`acc_max`, `acc_min`, `jerk_max`) and the optional `[optimise]` table, with the
//! optimum printed as ready-to-paste `[cam.lift]` / `[eccentric.lift]` segments.
//!
//! The optimiser is `hvvt_synthesis::optimise`: a closed-form law (`--law 4-5-6-7`), the best
//! closed-form law (`--law best`) or an acceleration-spline law whose shape is optimised
//! (`--law acceleration`, the default). The fall is the mirrored rise.
//!
//! Settings: each flag overrides the `[optimise]` field of the same name; the event (rise +
//! plateau + fall, degrees of the disk's own angle) defaults to the chosen curve's current one,
//! and the base dwell before its rise is kept.

use super::kin_error;
use crate::error::AppError;
use crate::settings::SimSettings;
use crate::spec::{LiftSpec, Loaded, SegmentSpec};
use hvvt_export::table::to_json;
use hvvt_kinematics::superposed::{
    judge, stretch_eccentric, with_eccentric, MotionLimits, Stretch, Superposed,
};
use hvvt_kinematics::Mechanism;
use hvvt_synthesis::law::{EndJerk, Law};
use hvvt_synthesis::optimise::{
    compose, optimise_acceleration, optimise_best_standard, optimise_law, AccelerationFamily,
    BoundCheck, Budget, Continuity, Limits, OptimiseError, Optimum, PitchCurvature, Progress,
    SolveOptions,
};
use serde_json::json;
use std::io::Write;
use std::process::ExitCode;
use std::time::{Duration, Instant};

/// Least time between two progress lines on stderr.
const PROGRESS_INTERVAL: Duration = Duration::from_millis(250);

/// Progress is shown only for a solve that runs longer than this.
const PROGRESS_AFTER: Duration = Duration::from_secs(1);

/// Iteration cap of a solve: ten times the library's default, so that the default family
/// reaches the default tolerance under the spec's jerk limit (about 30 000 iterations) and finer
/// families have room.
const MAX_ITERATIONS: usize = 200_000;

/// Micro-degrees per degree: the pasted durations are exact decimals of 1e-6°.
const MICRO: f64 = 1e6;

/// The command-line flags of `hvvt optimise` (each overrides the `[optimise]` field).
#[derive(Clone, Debug, Default)]
pub struct Flags {
    /// `--curve cam|eccentric`.
    pub curve: Option<String>,
    /// `--event DEG`.
    pub event: Option<f64>,
    /// `--law acceleration|best|<law name>`.
    pub law: Option<String>,
    /// `--json`.
    pub json: bool,
}

/// Which input curve to optimise.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Curve {
    /// The cam's input curve, `[cam.lift]`.
    Cam,
    /// The eccentric's input curve, `[eccentric.lift]`.
    Eccentric,
}

impl Curve {
    /// `cam` or `eccentric`.
    pub fn name(self) -> &'static str {
        match self {
            Curve::Cam => "cam",
            Curve::Eccentric => "eccentric",
        }
    }
}

/// The law to optimise with.
#[derive(Clone, Debug, PartialEq)]
pub enum LawChoice {
    /// An acceleration-spline law of a family, its shape optimised.
    Acceleration(AccelerationFamily),
    /// The best closed-form law meeting the continuity.
    Best,
    /// One closed-form law.
    Named(Law),
}

/// Where a setting came from, for messages: a flag or a spec field (or its default).
#[derive(Clone, Debug)]
struct Origin {
    /// `--event 10` when the flag gave it, else `None`.
    flag: Option<String>,
    /// The spec field, e.g. `optimise.event`.
    field: &'static str,
    /// A note on a default, e.g. `(default: cam.lift rise + plateau + fall)`.
    note: String,
}

impl Origin {
    fn new<T: std::fmt::Display>(flag: &str, cli: Option<T>, field: &'static str) -> Origin {
        Origin {
            flag: cli.map(|v| format!("{flag} {v}")),
            field,
            note: String::new(),
        }
    }

    fn error(&self, loaded: &Loaded, reason: impl std::fmt::Display) -> AppError {
        match &self.flag {
            Some(f) => AppError(format!("{f}: {reason}")),
            None if self.note.is_empty() => AppError::from(loaded.error(self.field, reason)),
            None => AppError::from(
                loaded.error(self.field, format!("{} {reason}", self.note.trim_end())),
            ),
        }
    }
}

/// The resolved settings of one optimisation.
#[derive(Clone, Debug)]
pub struct Settings {
    /// The curve.
    pub curve: Curve,
    /// The law.
    pub law: LawChoice,
    /// Lift and event.
    pub budget: Budget,
    /// Base dwell before the rise, degrees (kept from the curve; 0 for a table).
    pub lead_deg: f64,
    /// The limits (the rise's, and the fall's unless `fall_limits`).
    pub limits: Limits,
    /// The fall's own limits (`optimise.fall_acc_max`, `fall_acc_min`, `fall_jerk_max`): the
    /// rise and the fall are then shaped separately ([`compose`]).
    pub fall_limits: Option<Limits>,
    /// The event fitted when `optimise.event_index` picks one of several: the spec's segments
    /// before and after it are kept as they are.
    pub picked: Option<PickedEvent>,
    /// Solver options.
    pub options: SolveOptions,
    event: Origin,
    law_origin: Origin,
    pitch_origin: Origin,
    tolerance_origin: Origin,
    family_origin: Origin,
    continuity_origin: Origin,
}

/// One event of a multi-event curve (`optimise.event_index`).
#[derive(Clone, Debug, PartialEq)]
pub struct PickedEvent {
    /// The event's number, from 1.
    pub index: usize,
    /// The spec's segments before the event, as TOML inline tables.
    pub before: Vec<String>,
    /// The spec's segments after the event, as TOML inline tables.
    pub after: Vec<String>,
    /// The event's lift, mm (its rise's `to`, else `valve.max_lift`).
    pub lift_mm: f64,
    /// Whether the rise writes its `to` (the lift is not `valve.max_lift`).
    pub writes_to: bool,
}

/// A spec segment as the TOML inline table it was written as (the fields it gave).
fn spec_segment_toml(seg: &SegmentSpec) -> String {
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| toml_f64(*x))
            .collect::<Vec<_>>()
            .join(", ")
    };
    match seg {
        SegmentSpec::Rise {
            law,
            duration,
            to,
            acceleration,
            knots,
            end_jerk,
            coefficients,
            top,
            ramp,
        }
        | SegmentSpec::Fall {
            law,
            duration,
            to,
            acceleration,
            knots,
            end_jerk,
            coefficients,
            top,
            ramp,
        } => {
            let kind = if matches!(seg, SegmentSpec::Rise { .. }) {
                "rise"
            } else {
                "fall"
            };
            let mut s = format!(
                "{{ kind = \"{kind}\", law = \"{law}\", duration = {}",
                toml_f64(*duration)
            );
            if let Some(t) = to {
                s += &format!(", to = {}", toml_f64(*t));
            }
            if let Some(a) = acceleration {
                s += &format!(", acceleration = [{}]", list(a));
            }
            if let Some(k) = knots {
                s += &format!(", knots = [{}]", list(k));
            }
            if let Some(e) = end_jerk {
                s += &format!(", end_jerk = \"{e}\"");
            }
            if let Some(c) = coefficients {
                s += &format!(", coefficients = [{}]", list(c));
            }
            if let Some(t) = top {
                s += &format!(", top = \"{t}\"");
            }
            if let Some(r) = ramp {
                s += &format!(
                    ", ramp = {{ height = {}, velocity = {}",
                    toml_f64(r.height),
                    toml_f64(r.velocity)
                );
                if let Some(b) = r.buildup {
                    s += &format!(", buildup = {}", toml_f64(b));
                }
                s += " }";
            }
            s + " }"
        }
        SegmentSpec::Plateau { duration } => {
            format!(
                "{{ kind = \"plateau\", duration = {} }}",
                toml_f64(*duration)
            )
        }
        SegmentSpec::Dwell { duration } => {
            format!("{{ kind = \"dwell\", duration = {} }}", toml_f64(*duration))
        }
    }
}

fn segment_duration(s: &SegmentSpec) -> f64 {
    match s {
        SegmentSpec::Rise { duration, .. }
        | SegmentSpec::Fall { duration, .. }
        | SegmentSpec::Plateau { duration }
        | SegmentSpec::Dwell { duration } => *duration,
    }
}

/// Event `index` (from 1) of a segment list: the `index`-th rise from zero lift, the plateaus
/// after it and the fall back to zero. Returns (segments before, the event's durations, the
/// segments after, lift, whether the rise gives `to`); an error says why the list has no such
/// event.
fn pick_event(segs: &[SegmentSpec], index: usize, vmax: f64) -> Result<PickedEvent, String> {
    // The lift each segment starts from: rises go to `to` (default V_max), falls to `to`
    // (default 0), plateaus and dwells hold it.
    let mut level = 0.0;
    let mut rises = 0;
    for (i, seg) in segs.iter().enumerate() {
        let start = level;
        match seg {
            SegmentSpec::Rise { to, .. } => level = to.unwrap_or(vmax),
            SegmentSpec::Fall { to, .. } => level = to.unwrap_or(0.0),
            _ => {}
        }
        let SegmentSpec::Rise { to, .. } = seg else {
            continue;
        };
        rises += 1;
        if rises != index {
            continue;
        }
        if start.abs() > 1e-9 {
            return Err(format!(
                "rise {index} (segment {}) starts at {start} mm, not from zero lift",
                i + 1
            ));
        }
        let lift = to.unwrap_or(vmax);
        let mut j = i + 1;
        while matches!(segs.get(j), Some(SegmentSpec::Plateau { .. })) {
            j += 1;
        }
        match segs.get(j) {
            Some(SegmentSpec::Fall { to, .. }) if to.is_none_or(|t| t.abs() <= 1e-9) => {}
            _ => {
                return Err(format!(
                    "rise {index} (segment {}) is not followed by plateaus and a fall to zero \
                     lift",
                    i + 1
                ))
            }
        }
        refuse_ramps(&segs[i..=j], i)?;
        return Ok(PickedEvent {
            index,
            before: segs[..i].iter().map(spec_segment_toml).collect(),
            after: segs[j + 1..].iter().map(spec_segment_toml).collect(),
            lift_mm: lift,
            writes_to: (lift - vmax).abs() > 1e-12,
        });
    }
    Err(format!("the curve has {rises} rises, no event {index}"))
}

/// `--curve` over `optimise.curve` (default cam); a static eccentric has no curve to optimise.
fn resolve_curve(loaded: &Loaded, flags: &Flags) -> Result<Curve, AppError> {
    let o = &loaded.spec.optimise;

    let curve_origin = Origin::new("--curve", flags.curve.as_deref(), "optimise.curve");
    let curve_name = flags
        .curve
        .as_deref()
        .or(o.curve.as_deref())
        .unwrap_or("cam");
    let curve = match curve_name.trim().to_ascii_lowercase().as_str() {
        "cam" => Curve::Cam,
        "eccentric" => Curve::Eccentric,
        other => {
            return Err(curve_origin.error(
                loaded,
                format!("unknown curve \"{other}\" (use \"cam\" or \"eccentric\")"),
            ))
        }
    };
    if curve == Curve::Eccentric && loaded.is_static() {
        return Err(curve_origin.error(
            loaded,
            "a static eccentric (kind = \"static\") has no input curve to optimise",
        ));
    }
    Ok(curve)
}

/// The chosen curve's lift segments, base radius and roller radius.
fn curve_fields(spec: &crate::spec::Spec, curve: Curve) -> (Option<&LiftSpec>, Option<f64>, f64) {
    match curve {
        Curve::Cam => (
            Some(&spec.cam.lift),
            Some(spec.cam.base_radius),
            spec.cam.roller_radius,
        ),
        Curve::Eccentric => (
            spec.eccentric.lift.as_ref(),
            spec.eccentric.base_radius,
            spec.eccentric.roller_radius,
        ),
    }
}

/// The event (rise + plateau + fall, degrees) and the base dwell before it: `--event` over
/// `optimise.event`, else the curve's own.
fn resolve_event(
    loaded: &Loaded,
    flags: &Flags,
    curve: Curve,
) -> Result<(Origin, f64, f64, Option<PickedEvent>), AppError> {
    let spec = &loaded.spec;
    let o = &spec.optimise;
    let (lift_spec, _, _) = curve_fields(spec, curve);
    let vmax = spec.valve.max_lift;
    // Event: flag, [optimise], or the curve's own.
    let mut event = Origin::new("--event", flags.event, "optimise.event");
    if let Some(index) = o.event_index {
        let picked = match lift_spec.and_then(|l| l.segments.as_deref()) {
            Some(segs) => pick_event(segs, index, vmax).map(|p| (p, segs)),
            None => Err("the curve is a table, not segments".to_string()),
        };
        let (picked, segs) = picked.map_err(|why| {
            AppError::from(loaded.error(
                "optimise.event_index",
                format!("{}.lift: {why}", curve.name()),
            ))
        })?;
        if flags.event.is_some() || o.event.is_some() {
            return Err(event.error(
                loaded,
                "cannot be given with optimise.event_index: the picked event keeps its own \
                 duration between the segments around it",
            ));
        }
        let n = picked.before.len();
        let lead: f64 = segs[..n].iter().map(segment_duration).sum();
        let after: f64 = segs[segs.len() - picked.after.len()..]
            .iter()
            .map(segment_duration)
            .sum();
        let event_deg: f64 = segs[n..segs.len() - picked.after.len()]
            .iter()
            .map(segment_duration)
            .sum();
        event.field = "optimise.event_index";
        event.note = format!(
            "(event {index} of {}.lift: {event_deg}° after {lead}°, {after}° after it)",
            curve.name()
        );
        return Ok((event, lead, event_deg, Some(picked)));
    }
    let own = match lift_spec.and_then(|l| l.segments.as_deref()) {
        Some(segs) => event_of(segs, vmax),
        None => Err("the curve is a table, not segments".to_string()),
    };
    let (lead_deg, event_deg) = match flags.event.or(o.event) {
        Some(e) => (own.as_ref().map_or(0.0, |x| x.0), e),
        None => match &own {
            Ok((lead, e)) => {
                event.note = format!(
                    "(default: {}.lift rise + plateau + fall = {e}°)",
                    curve.name()
                );
                (*lead, *e)
            }
            Err(why) => {
                return Err(event.error(
                    loaded,
                    format!(
                        "missing, and {}.lift gives none: {why}; give --event or \
                         optimise.event (rise + plateau + fall, degrees)",
                        curve.name()
                    ),
                ))
            }
        },
    };
    if !(event_deg.is_finite() && event_deg > 0.0 && event_deg <= 360.0) {
        return Err(event.error(loaded, format!("{event_deg}° must lie within (0°, 360°]")));
    }
    if lead_deg + event_deg > 360.0 + 1e-9 {
        return Err(event.error(
            loaded,
            format!("{event_deg}° after the {lead_deg}° base dwell before the rise runs past 360°"),
        ));
    }
    Ok((event, lead_deg, event_deg, None))
}

/// `optimise.continuity` and the acceleration family's knot intervals.
fn resolve_family(
    loaded: &Loaded,
) -> Result<(Continuity, Origin, AccelerationFamily, Origin), AppError> {
    let o = &loaded.spec.optimise;
    let continuity_origin = Origin::new::<&str>("", None, "optimise.continuity");
    let continuity = match o.continuity.as_deref().map(str::trim) {
        None => Continuity::Acceleration,
        Some(c) if c.eq_ignore_ascii_case("acceleration") => Continuity::Acceleration,
        Some(c) if c.eq_ignore_ascii_case("jerk") => Continuity::Jerk,
        Some(other) => {
            return Err(continuity_origin.error(
                loaded,
                format!(
                    "unknown continuity \"{other}\" (use \"acceleration\": zero end \
                     acceleration, C2 joints; or \"jerk\": zero end jerk too, C3)"
                ),
            ))
        }
    };
    let family_origin = Origin::new::<&str>("", None, "optimise.positive_intervals");
    let mut family = AccelerationFamily::default();
    for (field, given, slot) in [
        (
            "optimise.positive_intervals",
            o.positive_intervals,
            &mut family.positive_intervals,
        ),
        (
            "optimise.negative_intervals",
            o.negative_intervals,
            &mut family.negative_intervals,
        ),
    ] {
        if let Some(n) = given {
            if !(2..=64).contains(&n) {
                return Err(AppError::from(loaded.error(
                    field,
                    format!("{n} knot intervals: each lobe needs 2 to 64"),
                )));
            }
            *slot = n;
        }
    }
    family.ends = EndJerk::Zero;
    Ok((continuity, continuity_origin, family, family_origin))
}

/// `--law` over `optimise.law` (default acceleration).
fn resolve_law(
    loaded: &Loaded,
    flags: &Flags,
    family: AccelerationFamily,
) -> Result<(LawChoice, Origin), AppError> {
    let o = &loaded.spec.optimise;
    let law_origin = Origin::new("--law", flags.law.as_deref(), "optimise.law");
    let law_name = flags
        .law
        .as_deref()
        .or(o.law.as_deref())
        .unwrap_or("acceleration");
    let key = law_name.trim();
    let law = if key.eq_ignore_ascii_case("acceleration") {
        LawChoice::Acceleration(family)
    } else if key.eq_ignore_ascii_case("best") {
        LawChoice::Best
    } else {
        match Law::parse("optimise", None, key) {
            Ok(l) => LawChoice::Named(l),
            Err(_) => {
                return Err(law_origin.error(
                    loaded,
                    format!(
                        "unknown law \"{key}\" (use acceleration, best, {})",
                        Law::ALL.map(|l| l.name()).join(", ")
                    ),
                ))
            }
        }
    };
    Ok((law, law_origin))
}

/// `optimise.min_pitch_radius`: the pitch-curvature bound of a radial roller follower.
fn resolve_pitch(
    loaded: &Loaded,
    curve: Curve,
) -> Result<(Option<PitchCurvature>, Origin), AppError> {
    let o = &loaded.spec.optimise;
    let (_, base_radius, roller_radius) = curve_fields(&loaded.spec, curve);
    let pitch_origin = Origin::new::<&str>("", None, "optimise.min_pitch_radius");
    let pitch = match o.min_pitch_radius {
        None => None,
        Some(r) => {
            let Some(base) = base_radius else {
                return Err(
                    pitch_origin.error(loaded, format!("needs {}.base_radius", curve.name()))
                );
            };
            if !(r.is_finite() && r > 0.0) {
                return Err(
                    pitch_origin.error(loaded, format!("must be a positive length in mm, not {r}"))
                );
            }
            Some(PitchCurvature {
                base_radius: base + roller_radius,
                min_radius: r,
            })
        }
    };
    Ok((pitch, pitch_origin))
}

/// The optimiser shapes dwell-to-dwell flanks: pasting its segments over ramped ones would drop
/// the ramps without a word, so an event with one is refused (`first`: the index of `segs[0]`).
fn refuse_ramps(segs: &[SegmentSpec], first: usize) -> Result<(), String> {
    let ramped = |s: &SegmentSpec| {
        matches!(
            s,
            SegmentSpec::Rise { ramp: Some(_), .. } | SegmentSpec::Fall { ramp: Some(_), .. }
        )
    };
    match segs.iter().position(ramped) {
        Some(k) => Err(format!(
            "segment {} has a ramp: the optimiser shapes dwell-to-dwell flanks; optimise the \
             event without its ramps, then add them back (docs/spec.md, \"Ramps\")",
            first + k + 1
        )),
        None => Ok(()),
    }
}

/// The event of a segment list: (base dwell before the rise, rise + plateau + fall), when the
/// curve is one event (dwells, one rise to the maximum, plateaus, one fall to 0, dwells).
fn event_of(segs: &[SegmentSpec], vmax: f64) -> Result<(f64, f64), String> {
    refuse_ramps(segs, 0)?;
    let rises = segs
        .iter()
        .filter(|s| matches!(s, SegmentSpec::Rise { .. }))
        .count();
    let falls = segs
        .iter()
        .filter(|s| matches!(s, SegmentSpec::Fall { .. }))
        .count();
    if rises != 1 || falls != 1 {
        return Err(format!(
            "the curve has {rises} rises and {falls} falls, not one event (rise, plateau, fall)"
        ));
    }
    let dur = |s: &SegmentSpec| match s {
        SegmentSpec::Rise { duration, .. }
        | SegmentSpec::Fall { duration, .. }
        | SegmentSpec::Plateau { duration }
        | SegmentSpec::Dwell { duration } => *duration,
    };
    let first = segs
        .iter()
        .position(|s| matches!(s, SegmentSpec::Rise { .. }))
        .unwrap_or(0);
    let last = segs
        .iter()
        .position(|s| matches!(s, SegmentSpec::Fall { .. }))
        .unwrap_or(0);
    if last < first {
        return Err("the curve falls before it rises".to_string());
    }
    if let SegmentSpec::Rise { to: Some(t), .. } = &segs[first] {
        if (t - vmax).abs() > 1e-9 {
            return Err(format!(
                "its rise goes to {t} mm, not to the valve's maximum lift {vmax} mm"
            ));
        }
    }
    if let SegmentSpec::Fall { to: Some(t), .. } = &segs[last] {
        if t.abs() > 1e-9 {
            return Err(format!("its fall goes to {t} mm, not to 0"));
        }
    }
    let lead: f64 = segs[..first].iter().map(dur).sum();
    let event: f64 = segs[first..=last].iter().map(dur).sum();
    Ok((lead, event))
}

impl Settings {
    /// Resolves the flags over the spec's `[optimise]` and `[limits]` tables.
    ///
    /// # Errors
    ///
    /// A message naming the flag or the spec field (file:line:column).
    pub fn resolve(loaded: &Loaded, flags: &Flags) -> Result<Settings, AppError> {
        let spec = &loaded.spec;
        let curve = resolve_curve(loaded, flags)?;
        let (event, lead_deg, event_deg, picked) = resolve_event(loaded, flags, curve)?;
        let (continuity, continuity_origin, family, family_origin) = resolve_family(loaded)?;
        let (law, law_origin) = resolve_law(loaded, flags, family)?;
        let (pitch, pitch_origin) = resolve_pitch(loaded, curve)?;
        let lim = &spec.limits;
        let limits = Limits {
            acc_max: lim.acc_max,
            acc_min: lim.acc_min,
            jerk_max: Some(lim.jerk_max),
            pitch,
            continuity,
        };
        let o = &spec.optimise;
        let fall_limits =
            (o.fall_acc_max.is_some() || o.fall_acc_min.is_some() || o.fall_jerk_max.is_some())
                .then(|| Limits {
                    acc_max: o.fall_acc_max.unwrap_or(lim.acc_max),
                    acc_min: o.fall_acc_min.unwrap_or(lim.acc_min),
                    jerk_max: Some(o.fall_jerk_max.unwrap_or(lim.jerk_max)),
                    ..limits
                });
        let tolerance_origin = Origin::new::<&str>("", None, "optimise.tolerance");
        let mut options = SolveOptions {
            progress_interval: PROGRESS_INTERVAL,
            max_iterations: MAX_ITERATIONS,
            ..SolveOptions::default()
        };
        if let Some(t) = spec.optimise.tolerance {
            options.tolerance = t;
        }
        Ok(Settings {
            curve,
            law,
            budget: Budget {
                lift_mm: picked.as_ref().map_or(spec.valve.max_lift, |p| p.lift_mm),
                event_deg,
            },
            lead_deg,
            limits,
            fall_limits,
            picked,
            options,
            event,
            law_origin,
            pitch_origin,
            tolerance_origin,
            family_origin,
            continuity_origin,
        })
    }

    /// The optimiser's error, naming the flag or field it is about.
    fn error(&self, loaded: &Loaded, e: &OptimiseError) -> AppError {
        match e {
            OptimiseError::Input { field, reason } => match *field {
                "limits.acc_max"
                | "limits.acc_min"
                | "limits.jerk_max"
                | "optimise.fall_acc_max"
                | "optimise.fall_acc_min"
                | "optimise.fall_jerk_max" => AppError::from(loaded.error(field, reason)),
                "budget.event_deg" => self.event.error(loaded, reason),
                "budget.lift_mm" => AppError::from(loaded.error("valve.max_lift", reason)),
                "options.tolerance" => self.tolerance_origin.error(loaded, reason),
                "law" => self.law_origin.error(loaded, reason),
                "family.ends" => self.continuity_origin.error(loaded, reason),
                f if f.starts_with("limits.pitch") => self.pitch_origin.error(loaded, reason),
                f if f.starts_with("family") => self.family_origin.error(loaded, reason),
                f => AppError(format!("{}: optimise: {f}: {reason}", loaded.locate(f))),
            },
            OptimiseError::Infeasible { reason, .. } if reason.contains("pitch") => {
                self.pitch_origin.error(loaded, e)
            }
            OptimiseError::Infeasible { .. } => self.event.error(loaded, e),
            OptimiseError::NotConverged { .. } => self.tolerance_origin.error(
                loaded,
                format!("{e} (loosen optimise.tolerance or use fewer knot intervals)"),
            ),
        }
    }

    /// A description of the law choice, e.g. `acceleration (4 + 8 knot intervals, zero end
    /// jerk)`.
    pub fn law_description(&self) -> String {
        match &self.law {
            LawChoice::Acceleration(f) => format!(
                "acceleration spline ({} + {} knot intervals, zero end jerk)",
                f.positive_intervals, f.negative_intervals
            ),
            LawChoice::Best => "best closed-form law".to_string(),
            LawChoice::Named(l) => l.name().to_string(),
        }
    }
}

/// The quick lower bound no law beats: bang-bang acceleration at both limits (infinite jerk),
/// `β² ≥ 2H(1/a_max + 1/|a_min|)`, per flank in degrees; `None` when the limits are not valid
/// (the optimiser then says why).
fn bang_bang_deg(budget: &Budget, limits: &Limits) -> Option<f64> {
    let (a, b) = (limits.acc_max, limits.acc_min);
    if !(a.is_finite() && a > 0.0 && b.is_finite() && b < 0.0 && budget.lift_mm > 0.0) {
        return None;
    }
    Some(
        (2.0 * budget.lift_mm * (1.0 / a + 1.0 / b.abs()))
            .sqrt()
            .to_degrees(),
    )
}

/// Runs the optimisation, with progress lines on stderr for a solve longer than a second.
///
/// # Errors
///
/// The optimiser's error, naming the flag or field.
pub fn optimise(loaded: &Loaded, s: &Settings) -> Result<(Optimum, Duration), AppError> {
    // An acceleration law is shaped by many evaluations before the budget is looked at; refuse
    // a budget that not even bang-bang flanks fit at once.
    let fall_bb = bang_bang_deg(&s.budget, s.fall_limits.as_ref().unwrap_or(&s.limits));
    if let (LawChoice::Acceleration(_), Some(bb), Some(fall_bb)) =
        (&s.law, bang_bang_deg(&s.budget, &s.limits), fall_bb)
    {
        if bb + fall_bb >= s.budget.event_deg {
            let e = OptimiseError::Infeasible {
                reason: format!(
                    "no law fits: even bang-bang acceleration at acc_max and acc_min needs \
                     {bb:.4}° per flank"
                ),
                needed_deg: Some(bb + fall_bb),
                budget_deg: s.budget.event_deg,
            };
            return Err(s.error(loaded, &e));
        }
    }
    let start = Instant::now();
    let mut stderr = std::io::stderr();
    let mut cb = |p: Progress| {
        let t = start.elapsed();
        if t < PROGRESS_AFTER {
            return;
        }
        let _ = writeln!(
            stderr,
            "optimise: {:>5.1} s  iteration {:>6}  evaluations {:>6}  best flank {:.6}°  plateau {:.6}°{}",
            t.as_secs_f64(),
            p.iteration,
            p.evaluations,
            p.best_flank_deg,
            p.best_plateau_deg,
            if p.done { "  (done)" } else { "" }
        );
    };
    let mut solve = |budget: &Budget, limits: &Limits| match &s.law {
        LawChoice::Acceleration(f) => {
            optimise_acceleration(f, budget, limits, &s.options, Some(&mut cb))
        }
        LawChoice::Best => optimise_best_standard(budget, limits, &s.options, Some(&mut cb)),
        LawChoice::Named(l) => optimise_law(l, budget, limits, &s.options, Some(&mut cb)),
    };
    let r = match &s.fall_limits {
        None => solve(&s.budget, &s.limits),
        Some(fall_limits) => {
            // Each flank alone, in a whole revolution: the two are added in `compose`.
            let whole = Budget {
                event_deg: 360.0,
                ..s.budget
            };
            let rise = solve(&whole, &s.limits).map_err(|e| s.error(loaded, &e))?;
            let fall = solve(&whole, fall_limits).map_err(|e| s.error(loaded, &fall_error(e)))?;
            compose(&rise, &fall, &s.budget)
        }
    };
    let elapsed = start.elapsed();
    r.map(|o| (o, elapsed)).map_err(|e| s.error(loaded, &e))
}

/// An error of the fall's solve, naming the fall's own limit fields.
fn fall_error(e: OptimiseError) -> OptimiseError {
    match e {
        OptimiseError::Input { field, reason } => OptimiseError::Input {
            field: match field {
                "limits.acc_max" => "optimise.fall_acc_max",
                "limits.acc_min" => "optimise.fall_acc_min",
                "limits.jerk_max" => "optimise.fall_jerk_max",
                f => f,
            },
            reason: format!("the fall: {reason}"),
        },
        e => e,
    }
}

/// A float as TOML: shortest round-trip decimal, always with a decimal point.
fn toml_f64(x: f64) -> String {
    let s = format!("{}", x + 0.0);
    if s.contains(['.', 'e', 'E', 'i', 'N']) {
        s
    } else {
        format!("{s}.0")
    }
}

/// Micro-degrees as an exact decimal of degrees.
fn micro_deg(u: i64) -> String {
    let sign = if u < 0 { "-" } else { "" };
    let a = u.unsigned_abs();
    format!("{sign}{}.{:06}", a / 1_000_000, a % 1_000_000)
}

/// One pasted segment.
#[derive(Clone, Debug, PartialEq)]
pub struct PasteSegment {
    /// `dwell`, `rise`, `plateau`, `fall`.
    pub kind: &'static str,
    /// Duration in micro-degrees (exact decimal).
    pub duration_micro_deg: i64,
    /// The law, for a rise or fall.
    pub law: Option<Law>,
    /// The lift a rise goes to, when it is not `valve.max_lift` (a picked event's).
    pub to: Option<f64>,
    /// The valve acceleration's control values in time order, for an acceleration law.
    pub acceleration: Option<Vec<f64>>,
    /// Its interior knots.
    pub knots: Option<Vec<f64>>,
    /// Its end condition.
    pub end_jerk: Option<&'static str>,
}

impl PasteSegment {
    fn flank(kind: &'static str, law: &Law, micro: i64, fall: bool) -> PasteSegment {
        let (acceleration, knots, end_jerk) = match law.as_acceleration() {
            Some(a) => {
                // A fall's law is s″ = −(valve shape): the spec writes the valve's.
                let shape: Vec<f64> = a
                    .controls()
                    .iter()
                    .map(|&c| if fall { -c } else { c })
                    .collect();
                let ends = match a.ends() {
                    EndJerk::Zero => "zero",
                    EndJerk::Free => "free",
                };
                (Some(shape), Some(a.knots().to_vec()), Some(ends))
            }
            None => (None, None, None),
        };
        PasteSegment {
            kind,
            duration_micro_deg: micro,
            law: Some(law.clone()),
            to: None,
            acceleration,
            knots,
            end_jerk,
        }
    }

    fn plain(kind: &'static str, micro: i64) -> PasteSegment {
        PasteSegment {
            kind,
            duration_micro_deg: micro,
            law: None,
            to: None,
            acceleration: None,
            knots: None,
            end_jerk: None,
        }
    }

    /// The duration, degrees.
    pub fn duration_deg(&self) -> f64 {
        self.duration_micro_deg as f64 / MICRO
    }

    /// The segment as one TOML inline table.
    pub fn toml(&self) -> String {
        let mut s = format!("{{ kind = \"{}\"", self.kind);
        if let Some(l) = &self.law {
            s += &format!(", law = \"{}\"", l.name());
        }
        s += &format!(", duration = {}", micro_deg(self.duration_micro_deg));
        if let Some(t) = self.to {
            s += &format!(", to = {}", toml_f64(t));
        }
        let list = |v: &[f64]| {
            v.iter()
                .map(|x| toml_f64(*x))
                .collect::<Vec<_>>()
                .join(", ")
        };
        if let Some(a) = &self.acceleration {
            s += &format!(", acceleration = [{}]", list(a));
        }
        if let Some(k) = &self.knots {
            s += &format!(", knots = [{}]", list(k));
        }
        if let Some(e) = self.end_jerk {
            s += &format!(", end_jerk = \"{e}\"");
        }
        s + " }"
    }

    fn json(&self) -> serde_json::Value {
        let mut v = json!({
            "kind": self.kind,
            "law": self.law.as_ref().map(|l| l.name()),
            "duration_deg": self.duration_deg(),
            "acceleration": self.acceleration,
            "knots": self.knots,
            "end_jerk": self.end_jerk,
        });
        if let Some(t) = self.to {
            v["to"] = json!(t);
        }
        v
    }
}

/// The whole curve to paste: the base dwell before the rise (if any), rise, plateau, fall
/// (the mirrored rise), the base dwell after. Flanks are rounded *up* to 1e-6° (so every limit
/// still holds), the plateau takes the rest of the event, the durations add to exactly 360°.
///
/// # Errors
///
/// When the rounded flanks leave no plateau (a budget within 1e-6° of infeasible).
pub fn paste_segments(o: &Optimum, s: &Settings) -> Result<Vec<PasteSegment>, String> {
    let rise = (o.rise_deg * MICRO).ceil() as i64;
    let fall = (o.fall_deg * MICRO).ceil() as i64;
    let event = (s.budget.event_deg * MICRO).round() as i64;
    let lead = (s.lead_deg * MICRO).round() as i64;
    let plateau = event - rise - fall;
    let dwell = 360_000_000 - lead - event;
    if plateau < 0 || dwell < 0 {
        return Err(format!(
            "the flanks rounded up to 1e-6° ({}° + {}°) leave no plateau in {}°",
            micro_deg(rise),
            micro_deg(fall),
            micro_deg(event)
        ));
    }
    let mut out = Vec::with_capacity(5);
    if lead > 0 && s.picked.is_none() {
        out.push(PasteSegment::plain("dwell", lead));
    }
    let mut r = PasteSegment::flank("rise", &o.rise_law, rise, false);
    if let Some(p) = s.picked.as_ref().filter(|p| p.writes_to) {
        r.to = Some(p.lift_mm);
    }
    out.push(r);
    if plateau > 0 {
        out.push(PasteSegment::plain("plateau", plateau));
    }
    out.push(PasteSegment::flank("fall", &o.fall_law, fall, true));
    if dwell > 0 && s.picked.is_none() {
        out.push(PasteSegment::plain("dwell", dwell));
    }
    Ok(out)
}

/// `segments = [ ... ]` as it goes into `[cam.lift]`.
pub fn segments_toml(segs: &[PasteSegment]) -> String {
    segments_toml_around(segs, None)
}

/// `segments = [ ... ]` with `segs` between a picked event's spec segments before and after.
fn segments_toml_around(segs: &[PasteSegment], picked: Option<&PickedEvent>) -> String {
    let mut s = "segments = [\n".to_string();
    let none = Vec::new();
    let (before, after) = picked.map_or((&none, &none), |p| (&p.before, &p.after));
    for g in before {
        s += &format!("  {g},\n");
    }
    for g in segs {
        s += &format!("  {},\n", g.toml());
    }
    for g in after {
        s += &format!("  {g},\n");
    }
    s + "]\n"
}

/// `hvvt optimise`.
///
/// # Errors
///
/// Bad settings (naming the flag or field), an infeasible budget, a solver that did not
/// converge.
pub fn run(spec: &std::path::Path, flags: &Flags) -> Result<ExitCode, AppError> {
    let loaded = &Loaded::read(spec)?;
    let s = Settings::resolve(loaded, flags)?;
    let (o, elapsed) = optimise(loaded, &s)?;
    let segs = paste_segments(&o, &s).map_err(|e| s.event.error(loaded, e))?;
    let with_cam = with_cam(loaded, &s, &o, &segs)?;
    let segs = match &with_cam {
        Some(w) => w.segments.clone(),
        None => segs,
    };
    if flags.json {
        outln!(
            "{}",
            json_output(&o, &s, &segs, with_cam.as_ref(), elapsed)?
        );
    } else {
        out!("{}", text_output(&o, &s, &segs, with_cam.as_ref(), elapsed));
    }
    // A curve that breaks the valve limits with the cam fails like `check` does.
    Ok(match with_cam {
        Some(w) if !w.stretch.meets => ExitCode::from(1),
        _ => ExitCode::SUCCESS,
    })
}

/// Bracket of the flank stretch, degrees of rise + fall ([`stretch_eccentric`]'s tolerance).
const WITH_CAM_TOLERANCE_DEG: f64 = 0.01;

/// The eccentric's optimum judged by the valve motion it produces with the cam.
pub struct WithCam {
    /// The stretch that meets the limits with the cam.
    pub stretch: Stretch,
    /// The phases it was judged at, degrees.
    pub phases_deg: Vec<f64>,
    /// The limits it was judged against (the spec's `[limits]`).
    pub limits: MotionLimits,
    /// The segments to paste: the optimum's flanks × the factor, rounded up to 1e-6°.
    pub segments: Vec<PasteSegment>,
}

/// For the eccentric's curve: the optimum simulated with the cam over the spec's phase range,
/// its flanks slowed until the superposed valve motion meets `[limits]`
/// (`hvvt_kinematics::superposed`). The cam's curve is judged alone, as before: `None`.
fn with_cam(
    loaded: &Loaded,
    s: &Settings,
    o: &Optimum,
    segs: &[PasteSegment],
) -> Result<Option<WithCam>, AppError> {
    if s.curve != Curve::Eccentric {
        return Ok(None);
    }
    let kin = |e| kin_error(loaded, e);
    let sim = SimSettings::resolve(loaded, None, None, None)?;
    let base = loaded.synthesize()?;
    let text = segments_toml_around(segs, s.picked.as_ref());
    let lift: LiftSpec = toml::from_str(&text).map_err(|e| {
        AppError(format!(
            "optimise: the pasted segments do not read back: {e}"
        ))
    })?;
    let vmax = loaded.spec.valve.max_lift;
    let curve = loaded
        .lift_curve("eccentric", &lift, vmax)
        .map_err(AppError::from)?;
    let lead = usize::from(s.lead_deg * MICRO >= 0.5 && s.picked.is_none());
    let rise = s.picked.as_ref().map_or(0, |p| p.before.len()) + lead;
    let has_plateau = segs.iter().any(|g| g.kind == "plateau");
    let fall = rise + if has_plateau { 2 } else { 1 };
    let lim = loaded.limits();
    let limits = MotionLimits {
        acc_max: lim.acc_max,
        acc_min: lim.acc_min,
        jerk_max: lim.jerk_max,
    };
    let synthesis_step = loaded.spec.synthesis.step.to_radians();
    let stretch = if has_plateau {
        stretch_eccentric(
            &base,
            &curve,
            rise,
            fall,
            synthesis_step,
            &sim.phases_deg,
            &sim.options,
            &limits,
            WITH_CAM_TOLERANCE_DEG,
        )
        .map_err(kin)?
    } else {
        // No plateau to give to the flanks: the optimum is judged, not stretched.
        let d = with_eccentric(&base, curve.clone(), synthesis_step).map_err(kin)?;
        let judged =
            judge(&Mechanism::from_design(&d), &sim.phases_deg, &sim.options).map_err(kin)?;
        Stretch {
            factor: 1.0,
            curve,
            alone: judged,
            judged,
            meets: judged.meets(&limits),
            evaluations: 1,
        }
    };
    let segments = if stretch.meets && stretch.factor > 1.0 {
        let stretched = Optimum {
            rise_deg: o.rise_deg * stretch.factor,
            fall_deg: o.fall_deg * stretch.factor,
            plateau_deg: s.budget.event_deg - (o.rise_deg + o.fall_deg) * stretch.factor,
            ..o.clone()
        };
        paste_segments(&stretched, s).map_err(|e| s.event.error(loaded, e))?
    } else {
        segs.to_vec()
    };
    Ok(Some(WithCam {
        stretch,
        phases_deg: sim.phases_deg,
        limits,
        segments,
    }))
}

/// The with-the-cam lines of the text output.
fn with_cam_text(w: &WithCam) -> String {
    let st = &w.stretch;
    let (first, last) = (w.phases_deg[0], w.phases_deg[w.phases_deg.len() - 1]);
    let line = |label: &str, x: &Superposed| {
        let v = x.violations(&w.limits);
        let verdict = if v.is_empty() {
            "meets [limits]".to_string()
        } else {
            v.iter()
                .map(|(name, e, limit)| {
                    format!(
                        "{name} {:.3} against {limit} at phase {:.2}°, cam angle {:.2}°",
                        e.value, e.phase_deg, e.cam_angle_deg
                    )
                })
                .collect::<Vec<_>>()
                .join("; ")
        };
        format!(
            "  {label:<16} acc {:+.3} / {:+.3} mm/rad², |jerk| {:.1} mm/rad³: {verdict}\n",
            x.acc_max.value, x.acc_min.value, x.jerk_max.value
        )
    };
    let mut out = format!(
        "with the cam (the valve simulated at {} phases {first}°..{last}°):\n",
        w.phases_deg.len()
    );
    out += &line("curve alone", &st.alone);
    if st.factor > 1.0 {
        out += &line(&format!("flanks × {:.6}", st.factor), &st.judged);
    }
    out += &if st.meets {
        format!(
            "  ({} designs simulated; the pasted segments meet [limits] with the cam)\n\n",
            st.evaluations
        )
    } else {
        format!(
            "  ({} designs simulated; no flank factor up to the whole plateau meets [limits] with \
             the cam, the least violating is shown; the pasted segments are the curve-alone \
             optimum; exit 1)\n\n",
            st.evaluations
        )
    };
    out
}

/// The result as JSON (`--json`).
fn json_output(
    o: &Optimum,
    s: &Settings,
    segs: &[PasteSegment],
    with_cam: Option<&WithCam>,
    elapsed: Duration,
) -> Result<String, AppError> {
    let toml = segments_toml_around(segs, s.picked.as_ref());
    let curve = s.curve.name();
    let bounds_json = |bounds: &[BoundCheck], active: &BoundCheck| -> Vec<serde_json::Value> {
        bounds
            .iter()
            .map(|b| {
                json!({
                    "name": b.bound.name(),
                    "value": b.value,
                    "limit": b.limit,
                    "unit": b.bound.unit(),
                    "margin": b.margin,
                    "relative_margin": b.relative_margin,
                    "required_flank_deg": b.required_deg,
                    "active": b.bound == active.bound,
                })
            })
            .collect()
    };
    let bounds = bounds_json(&o.bounds, &o.active);
    let mut v = json!({
        "curve": curve,
        "law": o.rise_law.name(),
        "law_description": s.law_description(),
        "continuity": match s.limits.continuity {
            Continuity::Acceleration => "acceleration",
            Continuity::Jerk => "jerk",
        },
        "lift_mm": o.lift_mm,
        "event_deg": s.budget.event_deg,
        "lead_deg": s.lead_deg,
        "rise_deg": o.rise_deg,
        "plateau_deg": o.plateau_deg,
        "fall_deg": o.fall_deg,
        "active": o.active.bound.name(),
        "bounds": bounds,
        "iterations": o.iterations,
        "evaluations": o.evaluations,
        "elapsed_s": elapsed.as_secs_f64(),
        "segments": segs.iter().map(PasteSegment::json).collect::<Vec<_>>(),
        "segments_toml": toml,
    });
    if let Some((fb, fa)) = &o.fall_bounds {
        v["fall_active"] = json!(fa.bound.name());
        v["fall_bounds"] = json!(bounds_json(fb, fa));
    }
    if let Some(p) = &s.picked {
        v["event_index"] = json!(p.index);
    }
    if let Some(w) = with_cam {
        let motion = |x: &Superposed| {
            let e = |x: &hvvt_kinematics::superposed::Extreme| json!({ "value": x.value, "phase_deg": x.phase_deg, "cam_angle_deg": x.cam_angle_deg });
            json!({
                "acc_max": e(&x.acc_max),
                "acc_min": e(&x.acc_min),
                "jerk_max": e(&x.jerk_max),
                "meets_limits": x.meets(&w.limits),
            })
        };
        v["with_cam"] = json!({
            "phases_deg": w.phases_deg,
            "alone": motion(&w.stretch.alone),
            "factor": w.stretch.factor,
            "judged": motion(&w.stretch.judged),
            "meets_limits": w.stretch.meets,
            "evaluations": w.stretch.evaluations,
        });
    }
    to_json(&v).map_err(|e| AppError(format!("optimise JSON: {e}")))
}

/// The result as the printed table, with the segments to paste.
fn text_output(
    o: &Optimum,
    s: &Settings,
    segs: &[PasteSegment],
    with_cam: Option<&WithCam>,
    elapsed: Duration,
) -> String {
    let toml = segments_toml_around(segs, s.picked.as_ref());
    let curve = s.curve.name();
    let which = s
        .picked
        .as_ref()
        .map_or(String::new(), |p| format!(", event {}", p.index));
    let mut out = format!(
        "{curve} input curve{which}: {} over a {}° event (rise + plateau + fall), lift {} mm\n",
        s.law_description(),
        // Shortest decimal that round-trips at 1e-6°: 274.068026, not 274.06802600000003.
        (s.budget.event_deg * 1e6).round() / 1e6,
        (o.lift_mm * 1e6).round() / 1e6
    );
    out += &format!("  law      {}\n", o.rise_law.name());
    out += &format!("  rise     {:>12.6}°\n", o.rise_deg);
    out += &format!("  plateau  {:>12.6}°\n", o.plateau_deg);
    let fall_note = if o.fall_bounds.is_some() {
        "(shaped under the fall's own limits)"
    } else {
        "(the mirrored rise)"
    };
    out += &format!("  fall     {:>12.6}°  {fall_note}\n\n", o.fall_deg);
    out += &bounds_table(&o.bounds, &o.active, "");
    if let Some((fb, fa)) = &o.fall_bounds {
        out += &bounds_table(fb, fa, "fall ");
    }
    out += &format!(
        "  (flank°: the shortest flank that bound alone allows; * the active bound)\n  solver: \
         {} iterations, {} evaluations, {:.0} ms\n\n",
        o.iterations,
        o.evaluations,
        elapsed.as_secs_f64() * 1e3
    );
    let what = match &s.picked {
        Some(p) => format!(
            "event {} replaced, the other segments as the spec gives them",
            p.index
        ),
        None => "flanks rounded up to 1e-6°".to_string(),
    };
    if let Some(w) = with_cam {
        out += &with_cam_text(w);
    }
    out += &format!("# paste into [{curve}.lift] ({what}, durations add to 360°):\n{toml}");
    out
}

/// The bounds of one flank as table rows (`prefix` names the flank, e.g. "fall ").
fn bounds_table(bounds: &[BoundCheck], active_bound: &BoundCheck, prefix: &str) -> String {
    let mut out = format!(
        "  {:<14} {:>14} {:>12} {:>14} {:>11}  unit\n",
        format!("{prefix}bound"),
        "value",
        "limit",
        "margin",
        "flank°"
    );
    for b in bounds {
        let active = b.bound == active_bound.bound;
        // A margin that rounds to zero at six decimals prints as 0, not −0.
        let margin = if b.margin.abs() < 5e-7 { 0.0 } else { b.margin };
        let row = format!(
            "{} {:<14} {:>14.6} {:>12.4} {:>14.6} {:>11.6}  {:<8}{}",
            if active { "*" } else { " " },
            b.bound.name(),
            b.value,
            b.limit,
            margin,
            b.required_deg,
            b.bound.unit(),
            if active { " active" } else { "" }
        );
        out += row.trim_end();
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_and_micro_degrees_print_as_toml() {
        assert_eq!(toml_f64(1.0), "1.0");
        assert_eq!(toml_f64(-0.0), "0.0");
        assert_eq!(toml_f64(0.1), "0.1");
        assert_eq!(toml_f64(-2.5), "-2.5");
        assert_eq!(micro_deg(92_399_401), "92.399401");
        assert_eq!(micro_deg(54_000_000), "54.000000");
        assert_eq!(micro_deg(5), "0.000005");
    }
}
