//! The bounds on every input that sets how much work or memory a run takes, and the
//! validation of the whole spec against its documented ranges before any work starts.
//!
//! docs/spec.md ("Bounds") lists every bound with its reason. Each check names the field (with
//! file:line:column) or the flag, and the bound.

use crate::spec::{Loaded, SegmentSpec, SpecError};
use serde::{Deserialize, Deserializer};

/// Largest spec file, bytes (1 MiB: the reference is 10 kB; a spec this large is not a spec).
pub const MAX_SPEC_BYTES: u64 = 1 << 20;
/// Largest lift table file, bytes (8 MiB).
pub const MAX_TABLE_BYTES: u64 = 8 << 20;
/// Most rows of a lift table (one every 0.0036°: far finer than any grid the tool uses).
pub const MAX_TABLE_ROWS: usize = 100_000;
/// Most points of a body outline (`lever.outline`, `rocker.outline`): the clearance check costs
/// outline edges × disk positions.
pub const MAX_OUTLINE_POINTS: usize = 1_000;
/// Most segments of a lift curve.
pub const MAX_SEGMENTS: usize = 360;
/// Most control values (and knots) of an acceleration law.
pub const MAX_CONTROLS: usize = 1_000;
/// Most shape coefficients of a polynomial law (the library's own limit).
pub const MAX_POLY_SHAPE: usize = hvvt_synthesis::polylaw::MAX_SHAPE;
/// Largest |shape coefficient| of a polynomial law: the 6-7-8-9-10-11 law's own reach 2.4e5;
/// beyond 1e12 the monomial sums lose every digit of the closed rise.
pub const MAX_POLY_COEFF: f64 = 1e12;
/// Smallest angle step (synthesis, simulation), degrees: 36 000 positions a revolution.
pub const MIN_STEP_DEG: f64 = 0.01;
/// Largest synthesis step, degrees.
pub const MAX_SYNTHESIS_STEP_DEG: f64 = 5.0;
/// Largest simulation step, degrees.
pub const MAX_SIMULATION_STEP_DEG: f64 = 10.0;
/// Most phases (or control angles) of one sweep.
pub const MAX_PHASES: usize = 1_000;
/// Most mechanism positions of one sweep: phases × 360°/step (the reference: 16 × 3600).
pub const MAX_POSITIONS: f64 = 2.0e6;
/// Arc-fit tolerance range, mm: below 10 nm the fit needs more arcs than the EDM controller's
/// resolution can use; above 0.1 mm the drawing is no longer the part.
pub const TOLERANCE_MM: (f64, f64) = (1e-5, 0.1);
/// `--point-spacing` range, mm: below 1 µm a contour is hundreds of thousands of points.
pub const POINT_SPACING_MM: (f64, f64) = (1e-3, 10.0);
/// Largest length or coordinate, mm (10 m).
pub const MAX_MM: f64 = 1e4;
/// Smallest valve lift V_max, mm: below it the lift is within a valve's lash and a lift
/// gauge's resolution, and the kinematics' own tolerances (a seated valve is within 1e-9 mm)
/// are no longer small against it (at 1e-9 mm the contact stresses came out infinite).
pub const MIN_VALVE_LIFT_MM: f64 = 0.1;
/// Smallest eccentricity of a static eccentric, mm.
pub const MIN_ECCENTRICITY_MM: f64 = 1e-6;
/// Smallest roller or pad radius, mm: each is a line contact whose Hertz stress goes as
/// 1/√r, so a vanishing radius is an infinite stress, not a design (the contact widths'
/// bound, 0.01 mm, for the same reason).
pub const MIN_CONTACT_RADIUS_MM: f64 = 0.01;
/// The transfer ramp's share of the cam lift, `[lo, hi]`: a ramp over less than 0.1 % of the
/// lift is a corner (its curvature ∝ 1/u_r overflows long before u_r reaches 0).
pub const RAMP_SHARE: (f64, f64) = (1e-3, 0.999);

/// Deserialises a point or range `[a, b]`: exactly two numbers (a longer array is an error,
/// not truncated).
pub fn xy<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    let v = Vec::<f64>::deserialize(d)?;
    exact2(&v).map_err(serde::de::Error::custom)
}

/// As [`xy`], optional.
pub fn xy_opt<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[f64; 2]>, D::Error> {
    xy(d).map(Some)
}

/// A list of points `[[x, y], ...]`, each exactly two numbers.
pub fn xy_list_opt<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Vec<[f64; 2]>>, D::Error> {
    let v = Vec::<Vec<f64>>::deserialize(d)?;
    v.iter()
        .enumerate()
        .map(|(i, p)| exact2(p).map_err(|e| format!("point {i}: {e}")))
        .collect::<Result<Vec<_>, _>>()
        .map(Some)
        .map_err(serde::de::Error::custom)
}

/// Three numbers `[a, b, c]`, exactly (a fourth is an error, not dropped), optional.
pub fn xyz_opt<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[f64; 3]>, D::Error> {
    let v = Vec::<f64>::deserialize(d)?;
    match v.as_slice() {
        [a, b, c] => Ok(Some([*a, *b, *c])),
        _ => Err(serde::de::Error::custom(format!(
            "expected exactly 3 numbers, got {}",
            v.len()
        ))),
    }
}

fn exact2(v: &[f64]) -> Result<[f64; 2], String> {
    match v {
        [a, b] => Ok([*a, *b]),
        _ => Err(format!(
            "expected exactly 2 numbers [x, y] (or [from, to]), got {}",
            v.len()
        )),
    }
}

pub use hvvt_export::quote::short;

/// The files this process has read through [`read_bounded`] (the spec, its tables, a DXF, a
/// measured lift): `error::commit` refuses an output set that would replace one of them. Kept
/// here, where every input enters, so that no command can forget to declare one.
static INPUTS: std::sync::Mutex<Vec<std::path::PathBuf>> = std::sync::Mutex::new(Vec::new());

/// The files read so far (see [`read_bounded`]).
pub fn inputs_read() -> Vec<std::path::PathBuf> {
    INPUTS.lock().map(|v| v.clone()).unwrap_or_default()
}

/// Reads at most `max` bytes of `path`; more is an error naming the bound. A FIFO or a socket
/// is refused before it is opened: opening a FIFO waits for a writer that may never come (a
/// hang, not an error); a device such as /dev/zero is read up to the bound like a file. The
/// path is remembered as an input of this run ([`inputs_read`]).
pub fn read_bounded(path: &std::path::Path, max: u64) -> Result<Vec<u8>, String> {
    use std::io::Read;
    if let Ok(mut v) = INPUTS.lock() {
        v.push(path.to_path_buf());
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let t = std::fs::metadata(path)
            .map_err(|e| e.to_string())?
            .file_type();
        if t.is_fifo() || t.is_socket() {
            return Err("a FIFO or socket, not a file: give the file itself".into());
        }
    }
    let f = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut buf = Vec::new();
    f.take(max + 1)
        .read_to_end(&mut buf)
        .map_err(|e| e.to_string())?;
    if buf.len() as u64 > max {
        return Err(format!("larger than the bound of {max} bytes"));
    }
    Ok(buf)
}

/// Whether `step` lies in `[MIN_STEP_DEG, max]` and divides 360°.
pub fn step_ok(step: f64, max: f64) -> bool {
    step.is_finite()
        && (MIN_STEP_DEG..=max).contains(&step)
        && ((360.0 / step) - (360.0 / step).round()).abs() <= 1e-9
}

/// The number of members of a sweep `from..=to` in steps of `step`, or why it is refused.
pub fn sweep_count(range: [f64; 2], step: f64) -> Result<usize, String> {
    let [a, b] = range;
    if !(a.is_finite() && b.is_finite() && a.abs() <= 3600.0 && b.abs() <= 3600.0) {
        return Err(format!(
            "[{a:?}, {b:?}]: the ends must be finite angles within ±3600°"
        ));
    }
    if b < a {
        return Err(format!(
            "[{a:?}, {b:?}] runs backwards (from must be <= to)"
        ));
    }
    if !(step.is_finite() && step > 0.0) {
        return Err(format!("step {step:?}°: must be a positive angle"));
    }
    let n = ((b - a) / step + 1e-9).floor() + 1.0;
    if n > MAX_PHASES as f64 {
        return Err(format!(
            "{n} members at a step of {step:?}° over [{a:?}, {b:?}]: at most {MAX_PHASES}"
        ));
    }
    Ok(n as usize)
}

type Check = Result<(), SpecError>;

impl Loaded {
    /// A length in `(0, MAX_MM]` mm.
    fn length(&self, field: &str, v: f64) -> Check {
        if v.is_finite() && v > 0.0 && v <= MAX_MM {
            Ok(())
        } else {
            Err(self.error(
                field,
                format!("{v:?} mm: must be a positive length of at most {MAX_MM} mm"),
            ))
        }
    }

    /// A roller or pad radius in `[MIN_CONTACT_RADIUS_MM, MAX_MM]` mm.
    fn contact_radius(&self, field: &str, v: f64) -> Check {
        if v.is_finite() && (MIN_CONTACT_RADIUS_MM..=MAX_MM).contains(&v) {
            Ok(())
        } else {
            Err(self.error(
                field,
                format!(
                    "{v:?} mm: a roller or pad radius must lie in [{MIN_CONTACT_RADIUS_MM}, {MAX_MM}] mm (its contact stress goes as 1/√r)"
                ),
            ))
        }
    }

    /// A point with finite coordinates within ±`MAX_MM` mm.
    fn point(&self, field: &str, p: [f64; 2]) -> Check {
        if p.iter().all(|c| c.is_finite() && c.abs() <= MAX_MM) {
            Ok(())
        } else {
            Err(self.error(
                field,
                format!(
                    "[{:?}, {:?}]: coordinates must be finite, within ±{MAX_MM} mm",
                    p[0], p[1]
                ),
            ))
        }
    }

    /// A finite number in `[lo, hi]` (or `(lo, hi)` where `open`).
    fn within(&self, field: &str, v: f64, lo: f64, hi: f64, open: bool, unit: &str) -> Check {
        let ok = v.is_finite()
            && if open {
                v > lo && v < hi
            } else {
                v >= lo && v <= hi
            };
        if ok {
            Ok(())
        } else {
            let (l, r) = if open { ("(", ")") } else { ("[", "]") };
            Err(self.error(
                field,
                format!("{v:?}{unit}: must be a finite number in {l}{lo}, {hi}{r}{unit}"),
            ))
        }
    }

    /// Validates the whole spec against its documented ranges and bounds, before any work:
    /// every number finite and in range (limits included), points exactly `[x, y]`, the
    /// documented rules of each law, the bounds on work and memory. Then resolves the design
    /// input (lift curves, tables, laws), so that every command — `optimise` included — refuses
    /// a spec any other command would refuse.
    ///
    /// # Errors
    ///
    /// The first field out of range, located.
    pub fn validate(&self) -> Check {
        self.validate_parts()?;
        self.validate_settings()?;
        self.validate_limits()?;
        self.validate_dynamics()?;
        self.loads()?;
        self.tolerances()?;
        self.design_input().map(|_| ())
    }

    /// `[optimise]`'s names, which only `optimise` used to read: every command refuses a
    /// `law = "bogus"` the optimiser would refuse.
    fn validate_optimise_names(&self) -> Check {
        let o = &self.spec.optimise;
        let one_of = |field: &str, v: &Option<String>, names: &[&str]| match v {
            // Worded as `optimise` words them.
            Some(v) if !names.iter().any(|n| v.trim().eq_ignore_ascii_case(n)) => {
                let word = field.trim_start_matches("optimise.");
                let names: Vec<String> = names.iter().map(|n| format!("\"{n}\"")).collect();
                Err(self.error(
                    field,
                    format!(
                        "unknown {word} \"{}\" (use {})",
                        short(v),
                        names.join(" or ")
                    ),
                ))
            }
            _ => Ok(()),
        };
        one_of("optimise.curve", &o.curve, &["cam", "eccentric"])?;
        one_of(
            "optimise.continuity",
            &o.continuity,
            &["acceleration", "jerk"],
        )?;
        if let Some(law) = &o.law {
            let key = law.trim();
            let named = key.eq_ignore_ascii_case("acceleration")
                || key.eq_ignore_ascii_case("best")
                || hvvt_synthesis::law::Law::parse("optimise", None, key).is_ok();
            if !named {
                let names = hvvt_synthesis::law::Law::ALL.map(|l| l.name()).join(", ");
                return Err(self.error(
                    "optimise.law",
                    format!(
                        "unknown law \"{}\" (use acceleration, best, {names})",
                        short(key)
                    ),
                ));
            }
        }
        Ok(())
    }

    // One statement per field in the order docs/spec.md lists them.
    fn validate_parts(&self) -> Check {
        let s = &self.spec;
        self.point("cam.center", s.cam.center)?;
        self.length("cam.base_radius", s.cam.base_radius)?;
        if let Some(h) = s.cam.max_lift {
            self.length("cam.max_lift", h)?;
        }
        self.contact_radius("cam.roller_radius", s.cam.roller_radius)?;
        if let Some(b) = s.cam.bore_diameter {
            self.length("cam.bore_diameter", b)?;
        }
        self.segments("cam", s.cam.lift.segments.as_deref())?;
        let e = &s.eccentric;
        self.point("eccentric.center", e.center)?;
        self.contact_radius("eccentric.roller_radius", e.roller_radius)?;
        for (f, v) in [
            ("eccentric.bore_diameter", e.bore_diameter),
            ("eccentric.base_radius", e.base_radius),
            ("eccentric.max_lift", e.max_lift),
            ("eccentric.radius", e.radius),
        ] {
            if let Some(v) = v {
                self.length(f, v)?;
            }
        }
        if let Some(l) = &e.lift {
            self.segments("eccentric", l.segments.as_deref())?;
        }
        if let Some(o) = e.offset {
            self.point("eccentric.offset", o)?;
            if o[0].hypot(o[1]) < MIN_ECCENTRICITY_MM {
                return Err(self.error(
                    "eccentric.offset",
                    format!(
                        "[{}, {}]: a static eccentric needs an eccentricity of at least \
                         {MIN_ECCENTRICITY_MM} mm (with none, the control angle changes nothing)",
                        o[0], o[1]
                    ),
                ));
            }
        }
        if let Some(c) = e.control {
            if c[1] - c[0] > 360.0 {
                return Err(self.error(
                    "eccentric.control",
                    format!("[{}, {}] spans more than a whole turn", c[0], c[1]),
                ));
            }
            let step = e.control_step.unwrap_or(crate::spec::DEFAULT_CONTROL_STEP);
            let field = if e.control_step.is_some() && !(step.is_finite() && step > 0.0) {
                "eccentric.control_step"
            } else {
                "eccentric.control"
            };
            sweep_count(c, step).map_err(|r| self.error(field, r))?;
        } else if let Some(st) = e.control_step {
            self.within("eccentric.control_step", st, 0.0, 360.0, true, "°")?;
        }
        let l = &s.lever;
        self.point("lever.cam_roller", l.cam_roller)?;
        self.point("lever.eccentric_roller", l.eccentric_roller)?;
        if let Some(g) = l.guide_point {
            self.point("lever.guide_point", g)?;
        }
        self.length("lever.axle_bore_diameter", l.axle_bore_diameter)?;
        for (field, v) in [
            ("lever.wall", l.wall),
            ("lever.fillet", l.fillet),
            ("lever.runout", l.runout),
            ("lever.thickness", l.thickness),
        ] {
            self.length(field, v)?;
        }
        if !(l.density.is_finite() && (100.0..=30_000.0).contains(&l.density)) {
            return Err(self.error(
                "lever.density",
                format!(
                    "{:?} kg/m³: must be a density from 100 to 30000 kg/m³",
                    l.density
                ),
            ));
        }
        if let Some(c) = s.guide.center {
            self.point("guide.center", c)?;
        }
        if let Some(r) = s.guide.radius {
            self.length("guide.radius", r)?;
        }
        let r = &s.rocker;
        self.point("rocker.pivot", r.pivot)?;
        self.point("rocker.roller_center", r.roller_center)?;
        self.contact_radius("rocker.roller_radius", r.roller_radius)?;
        self.point("rocker.pad_center", r.pad_center)?;
        self.contact_radius("rocker.pad_radius", r.pad_radius)?;
        for (f, o) in [
            ("lever.outline", &l.outline),
            ("rocker.outline", &r.outline),
        ] {
            if let Some(pts) = o {
                if pts.len() > MAX_OUTLINE_POINTS {
                    return Err(self.error(
                        f,
                        format!(
                            "{} points: at most {MAX_OUTLINE_POINTS} (the clearance check costs \
                             points × disk positions)",
                            pts.len()
                        ),
                    ));
                }
                for (k, p) in pts.iter().enumerate() {
                    self.point(&format!("{f}[{k}]"), *p)?;
                }
            }
        }
        let d = s.valve.direction;
        self.point("valve.direction", d)?;
        if !(d[0].hypot(d[1]) > 1e-9) {
            return Err(self.error(
                "valve.direction",
                format!(
                    "[{}, {}]: the opening direction must not be zero",
                    d[0], d[1]
                ),
            ));
        }
        self.within(
            "valve.max_lift",
            s.valve.max_lift,
            MIN_VALVE_LIFT_MM,
            MAX_MM,
            false,
            " mm",
        )?;
        if let Some(u) = s.working_curve.ramp {
            self.within(
                "working_curve.ramp",
                u,
                RAMP_SHARE.0,
                RAMP_SHARE.1,
                false,
                "",
            )?;
        }
        Ok(())
    }

    /// The segments of a lift curve: their count, durations, targets, and the acceleration
    /// law's documented rules (control values at most [`MAX_CONTROLS`], one sign change in the
    /// documented order).
    fn segments(&self, name: &str, segs: Option<&[SegmentSpec]>) -> Check {
        let Some(segs) = segs else { return Ok(()) };
        if segs.len() > MAX_SEGMENTS {
            return Err(self.error(
                &format!("{name}.lift.segments"),
                format!("{} segments: at most {MAX_SEGMENTS}", segs.len()),
            ));
        }
        for (i, sg) in segs.iter().enumerate() {
            let f = |x: &str| format!("{name}.lift.segments[{i}].{x}");
            let (duration, to, acc, knots, coefficients, fall) = match sg {
                SegmentSpec::Rise {
                    duration,
                    to,
                    acceleration,
                    knots,
                    coefficients,
                    ..
                } => (*duration, *to, acceleration, knots, coefficients, false),
                SegmentSpec::Fall {
                    duration,
                    to,
                    acceleration,
                    knots,
                    coefficients,
                    ..
                } => (*duration, *to, acceleration, knots, coefficients, true),
                SegmentSpec::Plateau { duration } | SegmentSpec::Dwell { duration } => {
                    (*duration, None, &None, &None, &None, false)
                }
            };
            if !(duration.is_finite() && duration > 0.0 && duration <= 360.0) {
                return Err(self.error(
                    &f("duration"),
                    format!("{duration:?}°: must be a finite angle in (0°, 360°]"),
                ));
            }
            if let Some(t) = to {
                self.within(&f("to"), t, 0.0, MAX_MM, false, " mm")?;
            }
            if let SegmentSpec::Rise { ramp: Some(r), .. }
            | SegmentSpec::Fall { ramp: Some(r), .. } = sg
            {
                self.length(&f("ramp.height"), r.height)?;
                self.within(
                    &f("ramp.velocity"),
                    r.velocity,
                    0.0,
                    MAX_MM,
                    true,
                    " mm/rad",
                )?;
                if let Some(b) = r.buildup {
                    self.within(&f("ramp.buildup"), b, 0.0, 360.0, true, "°")?;
                }
            }
            for (key, v) in [("acceleration", acc), ("knots", knots)] {
                if let Some(v) = v {
                    if v.len() > MAX_CONTROLS {
                        return Err(self.error(
                            &f(key),
                            format!("{} values: at most {MAX_CONTROLS}", v.len()),
                        ));
                    }
                    if let Some(k) = v.iter().position(|x| !x.is_finite()) {
                        return Err(
                            self.error(&f(key), format!("value {k} is {}: must be finite", v[k]))
                        );
                    }
                }
            }
            if let Some(a) = acc {
                self.one_sign_change(&f("acceleration"), a, fall)?;
            }
            if let Some(c) = coefficients {
                if c.len() > MAX_POLY_SHAPE {
                    return Err(self.error(
                        &f("coefficients"),
                        format!("{} values: at most {MAX_POLY_SHAPE}", c.len()),
                    ));
                }
                if let Some(k) = c
                    .iter()
                    .position(|x| !(x.is_finite() && x.abs() <= MAX_POLY_COEFF))
                {
                    return Err(self.error(
                        &f("coefficients"),
                        format!("value {k} is {}: must be finite, at most {MAX_POLY_COEFF:e} in magnitude", c[k]),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The documented rule of the acceleration law: a rise is positive first, then negative; a
    /// fall negative first, then positive — one part of each sign (zeros between them allowed);
    /// more than one sign change is refused here, the wrong order by the law itself.
    fn one_sign_change(&self, field: &str, a: &[f64], fall: bool) -> Check {
        let signs: Vec<bool> = a.iter().filter(|x| **x != 0.0).map(|x| *x > 0.0).collect();
        let changes = signs.windows(2).filter(|w| w[0] != w[1]).count();
        let what = if fall {
            "a fall is negative first (at the top), then positive"
        } else {
            "a rise is positive first, then negative"
        };
        // One change in the wrong order is the law's own error (its areas cannot close).
        if changes > 1 {
            return Err(self.error(
                field,
                format!(
                    "the control values change sign {changes} times: {what}, one part of each sign"
                ),
            ));
        }
        Ok(())
    }

    fn validate_settings(&self) -> Check {
        let s = &self.spec;
        if !step_ok(s.synthesis.step, MAX_SYNTHESIS_STEP_DEG) {
            return Err(self.error(
                "synthesis.step",
                format!(
                    "{:?}°: must divide 360° and lie in [{MIN_STEP_DEG}°, {MAX_SYNTHESIS_STEP_DEG}°]",
                    s.synthesis.step
                ),
            ));
        }
        let sim = &s.simulation;
        if !step_ok(sim.step, MAX_SIMULATION_STEP_DEG) {
            return Err(self.error(
                "simulation.step",
                format!(
                    "{:?}°: must divide 360° and lie in [{MIN_STEP_DEG}°, {MAX_SIMULATION_STEP_DEG}°]",
                    sim.step
                ),
            ));
        }
        self.within(
            "simulation.threshold",
            sim.threshold,
            0.0,
            MAX_MM,
            true,
            " mm",
        )?;
        // At or above the valve's lift no event ever opens: every duration, event and phase
        // window would be empty. Said where the spec sets it (the default is 0.3 mm).
        if sim.threshold >= s.valve.max_lift {
            let field = if self.names("simulation.threshold") {
                "simulation.threshold"
            } else {
                "valve.max_lift"
            };
            return Err(self.error(
                field,
                format!(
                    "the duration threshold {} mm must lie below the valve's maximum lift {} mm \
                     (valve.max_lift): at or above it the valve never opens",
                    sim.threshold, s.valve.max_lift
                ),
            ));
        }
        if !(sim.phase_step.is_finite() && sim.phase_step > 0.0) {
            return Err(self.error(
                "simulation.phase_step",
                format!("{}°: must be a positive angle", sim.phase_step),
            ));
        }
        if let Some(p) = sim.phase {
            sweep_count(p, sim.phase_step).map_err(|r| self.error("simulation.phase", r))?;
        }
        let x = &s.export;
        let (lo, hi) = TOLERANCE_MM;
        self.within("export.tolerance", x.tolerance, lo, hi, false, " mm")?;
        if !matches!(x.format.to_ascii_lowercase().as_str(), "r12" | "r2000") {
            return Err(self.error(
                "export.format",
                format!("unknown DXF version \"{}\" (use r12 or r2000)", x.format),
            ));
        }
        self.validate_optimise_names()?;
        let o = &s.optimise;
        if let Some(ev) = o.event {
            self.within("optimise.event", ev, 0.0, 360.0, false, "°")?;
            if ev == 0.0 {
                return Err(self.error("optimise.event", "0°: must be a positive angle"));
            }
        }
        for (f, n) in [
            ("optimise.positive_intervals", o.positive_intervals),
            ("optimise.negative_intervals", o.negative_intervals),
        ] {
            if let Some(n) = n {
                if !(2..=64).contains(&n) {
                    return Err(
                        self.error(f, format!("{n} knot intervals: each lobe needs 2 to 64"))
                    );
                }
            }
        }
        if let Some(r) = o.min_pitch_radius {
            self.length("optimise.min_pitch_radius", r)?;
        }
        if let Some(t) = o.tolerance {
            self.within("optimise.tolerance", t, 1e-15, 0.1, false, "")?;
        }
        if let Some(i) = o.event_index {
            if !(1..=64).contains(&i) {
                return Err(self.error(
                    "optimise.event_index",
                    format!("{i}: events count from 1 (at most 64)"),
                ));
            }
        }
        for (f, v, sign) in [
            ("optimise.fall_acc_max", o.fall_acc_max, 1.0),
            ("optimise.fall_acc_min", o.fall_acc_min, -1.0),
            ("optimise.fall_jerk_max", o.fall_jerk_max, 1.0),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v * sign > 0.0) {
                    let what = if sign > 0.0 { "positive" } else { "negative" };
                    return Err(self.error(f, format!("{v:?}: must be a finite {what} bound")));
                }
            }
        }
        Ok(())
    }

    /// `[limits]`: every bound finite and of its sign (a NaN, infinite or wrong-sign bound
    /// would pass or fail everything).
    fn validate_limits(&self) -> Check {
        let l = &self.spec.limits;
        let pos = |f: &str, v: f64, unit: &str| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(self.error(f, format!("{v:?}{unit}: must be a finite positive bound")))
            }
        };
        let nonneg = |f: &str, v: f64, unit: &str| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(self.error(f, format!("{v:?}{unit}: must be a finite bound ≥ 0")))
            }
        };
        pos("limits.acc_max", l.acc_max, " mm/rad²")?;
        if !(l.acc_min.is_finite() && l.acc_min < 0.0) {
            return Err(self.error(
                "limits.acc_min",
                format!(
                    "{:?} mm/rad²: must be a finite negative bound (the most negative acceleration)",
                    l.acc_min
                ),
            ));
        }
        pos("limits.jerk_max", l.jerk_max, " mm/rad³")?;
        nonneg("limits.unwanted_lift", l.unwanted_lift, " mm")?;
        nonneg("limits.undercut_margin", l.undercut_margin, " mm")?;
        pos("limits.wire_radius", l.wire_radius, " mm")?;
        nonneg("limits.spark_gap", l.spark_gap, " mm")?;
        pos("limits.lift_deviation", l.lift_deviation, " mm")?;
        for (f, v) in [
            ("limits.pressure_angle_cam", l.pressure_angle_cam),
            (
                "limits.pressure_angle_eccentric",
                l.pressure_angle_eccentric,
            ),
            ("limits.pressure_angle_rocker", l.pressure_angle_rocker),
        ] {
            self.within(f, v, 0.0, 90.0, true, "°")?;
        }
        nonneg("limits.clearance", l.clearance, " mm")?;
        if let Some(st) = l.phase_step {
            pos("limits.phase_step", st, "°")?;
        }
        if let Some(p) = l.phase {
            let st = l.phase_step.unwrap_or(self.spec.simulation.phase_step);
            sweep_count(p, st).map_err(|r| self.error("limits.phase", r))?;
        }
        if let Some(m) = &l.main_event {
            nonneg("limits.main_event.unchanged", m.unchanged, " mm")?;
        }
        self.validate_engine()
    }

    /// `[engine]`: a finite TDC cam angle within ±3600° and a known side.
    fn validate_engine(&self) -> Check {
        let Some(e) = &self.spec.engine else {
            return Ok(());
        };
        self.within(
            "engine.tdc_cam_angle",
            e.tdc_cam_angle,
            -3600.0,
            3600.0,
            false,
            "°",
        )?;
        if let Some(l) = e.timing_lift {
            self.length("engine.timing_lift", l)?;
        }
        if !(e.side.eq_ignore_ascii_case("intake") || e.side.eq_ignore_ascii_case("exhaust")) {
            return Err(self.error(
                "engine.side",
                format!(
                    "unknown side \"{}\" (use \"intake\" or \"exhaust\")",
                    e.side
                ),
            ));
        }
        self.validate_engine_model()
    }
}

#[cfg(test)]
mod tests {
    /// Every fixed-size array a spec field deserialises is read exactly: serde's own array
    /// impl stops after N elements and toml drops the rest silently (`loads.speed = [500,
    /// 1000, 2500]` ran at 1000 rpm). A field of type `[f64; 2]` (bare, in an `Option` or a
    /// `Vec`) in any `src/spec*.rs` must name one of the exact readers above it.
    #[test]
    fn every_fixed_size_spec_array_is_read_exactly() {
        let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
        let mut fields = 0;
        for entry in std::fs::read_dir(&src).unwrap() {
            let path = entry.unwrap().path();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            if !(name.starts_with("spec") && name.ends_with(".rs")) {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            let lines: Vec<&str> = text.lines().collect();
            // Only the fields of structs that derive Deserialize: resolved structs are not read.
            let (mut derive, mut inside) = (false, false);
            for (i, raw) in lines.iter().enumerate() {
                let l = raw.trim();
                if raw.starts_with("#[derive(") {
                    derive = raw.contains("Deserialize");
                } else if raw.starts_with("pub struct") || raw.starts_with("struct") {
                    inside = derive && !raw.trim_end().ends_with(';');
                    derive = false;
                } else if raw.starts_with('}') {
                    inside = false;
                } else if !raw.starts_with("#[") && !raw.starts_with("///") {
                    derive = false;
                }
                let is_field =
                    l.starts_with("pub ") && !l.starts_with("pub fn") && l.ends_with(',');
                if !(inside && is_field && l.contains("[f64; ")) {
                    continue;
                }
                fields += 1;
                let attrs = lines[..i]
                    .iter()
                    .rev()
                    .map(|a| a.trim())
                    .take_while(|a| a.starts_with("#[") || a.starts_with("///"));
                let exact = attrs.into_iter().any(|a| a.contains("crate::bounds::xy"));
                assert!(
                    exact,
                    "{name}:{}: `{l}` needs #[serde(deserialize_with = \"crate::bounds::xy…\")]",
                    i + 1
                );
            }
        }
        assert!(
            fields >= 20,
            "only {fields} array fields found: the test lost its subject"
        );
    }
}
