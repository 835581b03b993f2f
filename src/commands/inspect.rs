//! `hvvt inspect`: the cam and eccentric discs and the lever's working curve as made (DXF or
//! CMM points), registered to their nominal contours, rebuilt to pitch curves and simulated
//! against the nominal design.

use crate::bounds;
use crate::error::{AppError, EXIT_LIMIT};
use crate::settings::SimSettings;
use crate::spec::Loaded;
use hvvt_export::dxf_read::{outline, working_paths, MAX_DXF_BYTES};
use hvvt_export::shop::{inspect_table, lever_registration_line, read_points, registration_line};
use hvvt_geometry::{Point, PolarCurve};
use hvvt_kinematics::asmade::{as_made, lift_deviation, nominal_contour, register, register_lever};
use hvvt_kinematics::{Eccentric, Mechanism};
use hvvt_synthesis::lever_rebuild::{
    pitch_from_working, working_points, WorkingAsMade, WorkingDatum,
};
use hvvt_synthesis::rebuild::pitch_from_contour;
use hvvt_synthesis::Design;
use std::path::Path;
use std::process::ExitCode;

/// Spacing of the points taken along a DXF contour, mm.
const DXF_SPACING: f64 = 0.005;
/// Most points taken from one part: the CMM file's own bound, one number for both forms.
use hvvt_export::shop::MAX_POINTS;
/// Samples of the nominal contour and of the rebuilt pitch curve per revolution (0.01°).
const SAMPLES: usize = 36_000;
/// Registration tolerance, mm.
const REGISTER_TOLERANCE: f64 = 1e-9;
/// How far from the nominal working curve a point of a lever file may lie and still be taken
/// as on it, mm: far above any lever worth inspecting's error, far below the distance to the
/// lever's other edges and bores.
const LEVER_CAPTURE: f64 = 0.5;
/// Spacing of the rebuilt lever pitch curve's samples along the nominal contour, mm.
const LEVER_PITCH_SPACING: f64 = 0.005;
/// How far inside the as-made zero-lift arc's pitch the closed rocker-roller centre may sit
/// and still count as touching it, mm: the rounding of the registration and of the guide
/// solve (1e-12 mm), far below a CMM's resolution.
const LEVER_SNAP: f64 = 1e-9;

/// The flags of `hvvt inspect`.
pub struct Flags<'a> {
    /// `--cam`.
    pub cam: Option<&'a Path>,
    /// `--eccentric`.
    pub eccentric: Option<&'a Path>,
    /// `--lever`.
    pub lever: Option<&'a Path>,
    /// `--tolerance`, mm (default `limits.lift_deviation`).
    pub tolerance: Option<f64>,
    /// `--phase`.
    pub phase: Option<&'a str>,
}

/// A part file's text and whether it is a DXF.
fn part_text(flag: &str, path: &Path) -> Result<(String, bool), AppError> {
    let shown = path.display();
    let bytes = bounds::read_bounded(path, MAX_DXF_BYTES as u64)
        .map_err(|e| AppError(format!("{flag} {shown}: cannot read: {e}")))?;
    let text = String::from_utf8(bytes)
        .map_err(|e| AppError(format!("{flag} {shown}: not UTF-8 text: {e}")))?;
    let is_dxf = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("dxf"));
    Ok((text, is_dxf))
}

/// Points of a disc file: a DXF's outline sampled, or a CSV of points.
fn part_points(flag: &str, path: &Path) -> Result<Vec<Point>, AppError> {
    let shown = path.display();
    let (text, is_dxf) = part_text(flag, path)?;
    let pts = if is_dxf {
        outline(&text).and_then(|c| c.points(DXF_SPACING, MAX_POINTS))
    } else {
        read_points(&text)
    };
    let pts = pts.map_err(|e| AppError(format!("{flag} {shown}: {}", plain(e))))?;
    if pts.len() > MAX_POINTS {
        return Err(AppError(format!(
            "{flag} {shown}: {} points: at most {MAX_POINTS}",
            pts.len()
        )));
    }
    Ok(pts)
}

/// One part: read, registered to `pitch`'s contour, rebuilt; prints the registration.
fn rebuild(
    part: &str,
    flag: &str,
    path: &Path,
    pitch: &PolarCurve,
    roller: f64,
) -> Result<PolarCurve, AppError> {
    let shown = path.display();
    let pts = part_points(flag, path)?;
    let nominal = nominal_contour(pitch, roller, SAMPLES)?;
    let reg = register(&pts, &nominal, REGISTER_TOLERANCE)
        .map_err(|e| AppError(format!("{flag} {shown}: {e}")))?;
    outln!("{}", registration_line(part, pts.len(), &reg));
    let moved: Vec<Point> = pts.iter().map(|p| reg.motion.apply(*p)).collect();
    pitch_from_contour(&moved, roller, SAMPLES)
        .map_err(|e| AppError(format!("{flag} {shown}: {part} pitch curve: {e}")))
}

/// The lever: read, the points on the working curve kept, registered to the nominal working
/// contour about the guide point, rebuilt to the rocker-roller pitch curve; prints the
/// registration.
fn rebuild_lever(path: &Path, design: &Design) -> Result<WorkingAsMade, AppError> {
    let shown = path.display();
    let span = design
        .working
        .zero_lift_span(&design.layout)
        .map_err(|e| AppError(format!("--lever: the nominal zero-lift arc: {e}")))?;
    let datum = WorkingDatum::new(&design.working, span);
    let (text, is_dxf) = part_text("--lever", path)?;
    let located = |e| AppError(format!("--lever {shown}: {}", plain(e)));
    // A DXF's chains, each as points: the one with most points on the working curve is it.
    let candidates = if is_dxf {
        working_paths(&text)
            .map_err(located)?
            .iter()
            .map(|c| c.points(DXF_SPACING, MAX_POINTS))
            .collect::<Result<Vec<_>, _>>()
            .map_err(located)?
    } else {
        vec![read_points(&text).map_err(located)?]
    };
    let (pts, (on, left_out)) = candidates
        .into_iter()
        .map(|pts| {
            let split = working_points(&pts, &datum, LEVER_CAPTURE);
            (pts, split)
        })
        .max_by_key(|(_, (on, _))| on.len())
        .ok_or_else(|| AppError(format!("--lever {shown}: no contour in the file")))?;
    if pts.len() > MAX_POINTS {
        return Err(AppError(format!(
            "--lever {shown}: {} points: at most {MAX_POINTS}",
            pts.len()
        )));
    }
    if on.len() < 16 {
        return Err(AppError(format!(
            "--lever {shown}: {} of {} points lie within {LEVER_CAPTURE} mm of the nominal working curve: not a lever of this design in its lever frame (origin and axes of the head frame, valve closed)",
            on.len(),
            pts.len()
        )));
    }
    let reg = register_lever(&on, &datum, REGISTER_TOLERANCE)
        .map_err(|e| AppError(format!("--lever {shown}: {e}")))?;
    outln!("{}", lever_registration_line(on.len(), left_out, &reg));
    let moved: Vec<Point> = on.iter().map(|p| reg.motion.apply(*p)).collect();
    pitch_from_working(&moved, &datum, LEVER_PITCH_SPACING, LEVER_SNAP)
        .map_err(|e| AppError(format!("--lever {shown}: working pitch curve: {e}")))
}

/// Runs `hvvt inspect SPEC [--cam FILE] [--eccentric FILE] [--lever FILE] [--tolerance MM]`;
/// exit 1 when the worst lift deviation exceeds the tolerance.
///
/// # Errors
///
/// No part given, a bad tolerance, an unreadable or unusable part file (named), a failed
/// synthesis or solve.
pub fn run(spec: &Path, f: &Flags) -> Result<ExitCode, AppError> {
    if f.cam.is_none() && f.eccentric.is_none() && f.lever.is_none() {
        return Err(AppError(
            "give the parts to inspect: --cam FILE, --eccentric FILE and/or --lever FILE".into(),
        ));
    }
    if let Some(t) = f.tolerance {
        if !(t.is_finite() && t > 0.0 && t <= bounds::MAX_MM) {
            return Err(AppError(format!(
                "--tolerance {t}: must be a positive lift deviation in mm"
            )));
        }
    }
    let loaded = Loaded::read(spec)?;
    // The spec's bound was validated when it was read.
    let tolerance = f.tolerance.unwrap_or(loaded.spec.limits.lift_deviation);
    let settings = SimSettings::resolve(&loaded, f.phase, None, None)?;
    let design = loaded.synthesize()?;
    // An undercut part has no nominal contour to register to (its offset curve crosses
    // itself): the same located error as synth and export.
    super::refuse_undercut(&loaded, &design)?;
    let mech = Mechanism::from_design(&design);
    let cam = match f.cam {
        Some(p) => Some(rebuild(
            "cam",
            "--cam",
            p,
            &design.cam.pitch,
            design.cam.roller_radius,
        )?),
        None => None,
    };
    let ecc = match (f.eccentric, &mech.eccentric) {
        (Some(_), Eccentric::Static { .. }) => {
            return Err(AppError(
                "--eccentric: the design's eccentric is static (a circle), not a disk".into(),
            ))
        }
        (Some(p), Eccentric::Rotating(pitch)) => Some(rebuild(
            "eccentric",
            "--eccentric",
            p,
            pitch,
            design.eccentric.roller_radius,
        )?),
        (None, _) => None,
    };
    let lever = match f.lever {
        Some(p) => Some(rebuild_lever(p, &design)?),
        None => None,
    };
    let made = as_made(&mech, cam.as_ref(), ecc.as_ref(), lever.as_ref())?;
    let rows = lift_deviation(&mech, &made, &settings.phases_deg, &settings.options)?;
    out!("{}", inspect_table(&rows, tolerance));
    let worst = rows.iter().map(|r| r.worst).fold(0.0, f64::max);
    Ok(if worst <= tolerance {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(EXIT_LIMIT)
    })
}

/// An export reader's message without the error kind's prefix (it already says what is wrong
/// and where).
fn plain(e: hvvt_export::ExportError) -> String {
    match e {
        hvvt_export::ExportError::InvalidArgument(m) => m,
        e => e.to_string(),
    }
}
