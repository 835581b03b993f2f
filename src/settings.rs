//! Resolved settings: the raw command-line options over the spec's tables, as the libraries
//! take them.

use crate::bounds;
use crate::error::AppError;
use crate::spec::Loaded;
use hvvt_export::design_files::DrawingSettings;
use hvvt_export::dxf::{DxfOptions, DxfVersion};
use hvvt_export::part::Keyway;
use hvvt_export::summary::run_file_name;
use hvvt_kinematics::{RunOptions, Swept};

/// Resolved simulation settings.
pub struct SimSettings {
    /// Phases, degrees, as the user wrote them (summaries and file names keep them exact).
    pub phases_deg: Vec<f64>,
    /// Run options.
    pub options: RunOptions,
}

impl SimSettings {
    /// Resolves CLI options over the spec's `[simulation]` table.
    pub fn resolve(
        loaded: &Loaded,
        phase: Option<&str>,
        step: Option<f64>,
        threshold: Option<f64>,
    ) -> Result<SimSettings, AppError> {
        Self::resolve_with(loaded, phase, step, threshold, None)
    }

    /// As [`SimSettings::resolve`], over the limits' phase range (`limits.phase`, else
    /// `simulation.phase`) when no `--phase` is given; errors name the field that set it.
    pub fn resolve_for_limits(
        loaded: &Loaded,
        phase: Option<&str>,
    ) -> Result<SimSettings, AppError> {
        let l = &loaded.spec.limits;
        let sim = &loaded.spec.simulation;
        let spec_range = match (l.phase, l.phase_step) {
            (Some(r), st) => Some(("limits.phase", r, st.unwrap_or(sim.phase_step))),
            (None, Some(st)) => sim.phase.map(|r| ("limits.phase_step", r, st)),
            (None, None) => None,
        };
        Self::resolve_with(loaded, phase, None, None, spec_range)
    }

    fn resolve_with(
        loaded: &Loaded,
        phase: Option<&str>,
        step: Option<f64>,
        threshold: Option<f64>,
        spec_range: Option<(&'static str, [f64; 2], f64)>,
    ) -> Result<SimSettings, AppError> {
        let sim = &loaded.spec.simulation;
        // The spec's own values were validated when it was read; a flag is judged here.
        if let Some(st) = step {
            if !bounds::step_ok(st, bounds::MAX_SIMULATION_STEP_DEG) {
                return Err(AppError(format!(
                    "--step {st}: must divide 360° and lie in [{}°, {}°]",
                    bounds::MIN_STEP_DEG,
                    bounds::MAX_SIMULATION_STEP_DEG
                )));
            }
        }
        if let Some(t) = threshold {
            if !(t.is_finite() && t > 0.0 && t <= bounds::MAX_MM) {
                return Err(AppError(format!(
                    "--threshold {t:?}: must be a positive lift of at most {} mm",
                    bounds::MAX_MM
                )));
            }
            let v = loaded.spec.valve.max_lift;
            if t >= v {
                return Err(AppError(format!(
                    "--threshold {t:?}: must lie below the valve's maximum lift {v} mm \
                     (valve.max_lift): at or above it the valve never opens"
                )));
            }
        }
        let step = step.unwrap_or(sim.step);
        let threshold = threshold.unwrap_or(sim.threshold);
        let control = loaded.control_range();
        let (phases_deg, origin) = match (phase, spec_range) {
            (Some(p), _) => (
                parse_phases(p).map_err(|e| {
                    AppError(if loaded.is_static() {
                        format!("--control {p}: {e}")
                    } else {
                        format!("--phase {p}: {e}")
                    })
                })?,
                None,
            ),
            (None, Some((f, [a, b], st))) => (
                range(a, b, st).map_err(|e| AppError::from(loaded.error(f, e)))?,
                Some(f),
            ),
            (None, None) if loaded.is_static() => match control {
                Some(([a, b], st)) => (
                    range(a, b, st)
                        .map_err(|e| AppError::from(loaded.error("eccentric.control", e)))?,
                    Some("eccentric.control"),
                ),
                None => {
                    return Err(AppError::from(loaded.error(
                        "eccentric.control",
                        "missing: the control-angle range [from, to], degrees",
                    )))
                }
            },
            (None, None) => match sim.phase {
                Some([a, b]) => (
                    range(a, b, sim.phase_step)
                        .map_err(|e| AppError::from(loaded.error("simulation.phase", e)))?,
                    Some("simulation.phase"),
                ),
                None => {
                    return Err(AppError::from(loaded.error(
                        "simulation.phase",
                        "no usable phase range in the spec; give --phase",
                    )))
                }
            },
        };
        // Each member writes its own file (`lift_phase_<φ>.csv`, 0.1° in the name): two
        // members that would share a name are refused, not silently overwritten.
        let swept = if loaded.is_static() {
            Swept::Control
        } else {
            Swept::Phase
        };
        let mut names = std::collections::HashMap::new();
        for &p in &phases_deg {
            if let Some(q) = names.insert(run_file_name(swept, p), p) {
                let what = format!(
                    "{q}° and {p}° would both be written to {}: members must be at least 0.1° apart",
                    run_file_name(swept, p)
                );
                return Err(match (phase, origin) {
                    (Some(a), _) => AppError(format!("--phase {a}: {what}")),
                    (None, Some(f)) => AppError::from(loaded.error(f, what)),
                    (None, None) => AppError(what),
                });
            }
        }
        let positions = phases_deg.len() as f64 * (360.0 / step).round();
        if positions > bounds::MAX_POSITIONS {
            let what = format!(
                "{} members × {} positions = {positions} mechanism positions: at most {} (a coarser step or fewer members)",
                phases_deg.len(),
                (360.0 / step).round(),
                bounds::MAX_POSITIONS
            );
            return Err(match (phase, origin) {
                (Some(p), _) => AppError(format!("--phase {p}: {what}")),
                (None, Some(f)) => AppError::from(loaded.error(f, what)),
                (None, None) => AppError(what),
            });
        }
        Ok(SimSettings {
            phases_deg,
            options: RunOptions {
                step: step.to_radians(),
                threshold,
                event: None,
            },
        })
    }
}

fn range(a: f64, b: f64, step: f64) -> Result<Vec<f64>, String> {
    let n = bounds::sweep_count([a, b], step)?;
    let mut v: Vec<f64> = (0..n).map(|k| a + k as f64 * step).collect();
    // An end off the step grid is still evaluated: the last step is shortened.
    if v.last()
        .is_some_and(|&last| b - last > 1e-9 * step.max(1.0))
    {
        v.push(b);
    }
    Ok(v)
}

/// `60`, `60:140` (step 1°) or `60:140:10`.
fn parse_phases(s: &str) -> Result<Vec<f64>, String> {
    let nums: Result<Vec<f64>, _> = s.split(':').map(|x| x.trim().parse::<f64>()).collect();
    let nums =
        nums.map_err(|_| "expected degrees as PHASE, FROM:TO or FROM:TO:STEP".to_string())?;
    match nums.as_slice() {
        [p] => range(*p, *p, 1.0),
        [a, b] => range(*a, *b, 1.0),
        [a, b, st] => range(*a, *b, *st),
        _ => Err("expected degrees as PHASE, FROM:TO or FROM:TO:STEP".into()),
    }
}

/// The drawing settings: CLI options over the spec's `[export]` table, and the bores of
/// `cam`, `eccentric` and `lever`.
///
/// # Errors
///
/// A bad spacing, tolerance or format, or `--polylines` without R2000.
pub fn drawing_settings(
    loaded: &Loaded,
    format: Option<&str>,
    tolerance: Option<f64>,
    polylines: bool,
    point_spacing: Option<f64>,
) -> Result<DrawingSettings, AppError> {
    let spec = &loaded.spec.export;
    if let Some(d) = point_spacing {
        let (lo, hi) = bounds::POINT_SPACING_MM;
        if !(d.is_finite() && (lo..=hi).contains(&d)) {
            return Err(AppError(format!(
                "--point-spacing {d:?}: must be a chord length in [{lo}, {hi}] mm"
            )));
        }
    }
    if let Some(t) = tolerance {
        let (lo, hi) = bounds::TOLERANCE_MM;
        if !(t.is_finite() && (lo..=hi).contains(&t)) {
            return Err(AppError(format!(
                "--tolerance {t:?}: must be an arc-fit tolerance in [{lo}, {hi}] mm"
            )));
        }
    }
    let tolerance = tolerance.unwrap_or(spec.tolerance);
    let version = match format.unwrap_or(&spec.format).to_ascii_lowercase().as_str() {
        "r12" => DxfVersion::R12,
        "r2000" => DxfVersion::R2000,
        other => {
            return Err(AppError(format!(
                "--format {other}: unknown DXF version (use r12 or r2000)"
            )))
        }
    };
    if polylines && version != DxfVersion::R2000 {
        return Err(AppError(
            "--polylines needs --format r2000 (R12 has no bulge polylines the shops read reliably)"
                .into(),
        ));
    }
    let cam = &loaded.spec.cam;
    let ecc = &loaded.spec.eccentric;
    Ok(DrawingSettings {
        cam_keyway: keyway(
            loaded,
            "cam",
            cam.keyway.as_deref(),
            cam.keyway_width,
            cam.keyway_depth,
        )?,
        eccentric_keyway: keyway(
            loaded,
            "eccentric",
            ecc.keyway.as_deref(),
            ecc.keyway_width,
            ecc.keyway_depth,
        )?,
        design_id: loaded.design_id(),
        dxf: DxfOptions { version, polylines },
        tolerance,
        point_spacing,
        cam_bore: loaded.spec.cam.bore_diameter,
        eccentric_bore: loaded.spec.eccentric.bore_diameter,
        lever_bore: loaded.spec.lever.axle_bore_diameter,
        part_notes: Vec::new(),
        lever_body: Some(loaded.lever_body()),
    })
}

/// A disc's hub keyway from `<disc>.keyway`, `keyway_width` and `keyway_depth`: the DIN 6885-1
/// table by default, `"none"` for a plain bore, explicit dimensions when both are given.
fn keyway(
    loaded: &Loaded,
    disc: &str,
    kind: Option<&str>,
    width: Option<f64>,
    depth: Option<f64>,
) -> Result<Keyway, AppError> {
    let field = |f: &str| format!("{disc}.{f}");
    let positive = |f: &str, v: f64| -> Result<f64, AppError> {
        if v.is_finite() && v > 0.0 && v <= 100.0 {
            Ok(v)
        } else {
            Err(AppError::from(loaded.error(
                &field(f),
                format!("{v} mm must be a positive length up to 100 mm"),
            )))
        }
    };
    match (kind.map(str::trim), width, depth) {
        (None | Some("din6885"), None, None) => Ok(Keyway::Din6885),
        (Some("none"), None, None) => Ok(Keyway::None),
        (None | Some("explicit"), Some(w), Some(d)) => Ok(Keyway::Explicit {
            width_mm: positive("keyway_width", w)?,
            depth_mm: positive("keyway_depth", d)?,
        }),
        (None | Some("explicit"), Some(_), None) => Err(AppError::from(loaded.error(
            &field("keyway_width"),
            "given without keyway_depth (the hub depth t2, mm)",
        ))),
        (None | Some("explicit"), None, Some(_)) => Err(AppError::from(
            loaded.error(&field("keyway_depth"), "given without keyway_width (mm)"),
        )),
        (Some("explicit"), None, None) => Err(AppError::from(loaded.error(
            &field("keyway"),
            "\"explicit\" needs keyway_width and keyway_depth, mm",
        ))),
        (Some(k @ ("din6885" | "none")), _, _) => Err(AppError::from(loaded.error(
            &field("keyway"),
            format!("\"{k}\" takes no keyway_width or keyway_depth (give them alone)"),
        ))),
        (Some(other), _, _) => Err(AppError::from(loaded.error(
            &field("keyway"),
            format!("unknown keyway \"{other}\" (use \"din6885\", \"none\" or \"explicit\")"),
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phases_parse() {
        assert_eq!(parse_phases("60").unwrap(), vec![60.0]);
        assert_eq!(parse_phases("60:140:40").unwrap(), vec![60.0, 100.0, 140.0]);
        assert_eq!(parse_phases("-10:-8").unwrap(), vec![-10.0, -9.0, -8.0]);
        assert!(parse_phases("60:50").is_err());
        // The end is evaluated even off the step grid.
        assert_eq!(parse_phases("43:53:5").unwrap(), vec![43.0, 48.0, 53.0]);
        assert_eq!(
            parse_phases("43:54.5:5").unwrap(),
            vec![43.0, 48.0, 53.0, 54.5]
        );
        assert!(parse_phases("sixty").is_err());
    }
}
