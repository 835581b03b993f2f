//! Resolved settings: the raw command-line options over the spec's tables, as the libraries
//! take them.

use crate::bounds;
use crate::error::AppError;
use crate::spec::Loaded;
use hvvt_export::design_files::DrawingSettings;
use hvvt_export::dxf::{DxfOptions, DxfVersion};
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
    Ok((0..n).map(|k| a + k as f64 * step).collect())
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
    Ok(DrawingSettings {
        design_id: loaded.design_id(),
        dxf: DxfOptions { version, polylines },
        tolerance,
        point_spacing,
        cam_bore: loaded.spec.cam.bore_diameter,
        eccentric_bore: loaded.spec.eccentric.bore_diameter,
        lever_bore: loaded.spec.lever.axle_bore_diameter,
    })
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
        assert!(parse_phases("sixty").is_err());
    }
}
