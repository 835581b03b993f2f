//! Resolved settings: the raw command-line options over the spec's tables, as the libraries
//! take them.

use crate::error::AppError;
use crate::spec::Loaded;
use hvvt_export::design_files::DrawingSettings;
use hvvt_export::dxf::{DxfOptions, DxfVersion};
use hvvt_kinematics::RunOptions;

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
        let sim = &loaded.spec.simulation;
        let step = step.unwrap_or(sim.step);
        let threshold = threshold.unwrap_or(sim.threshold);
        if !(step > 0.0 && step <= 10.0) || ((360.0 / step) - (360.0 / step).round()).abs() > 1e-9 {
            return Err(AppError(format!(
                "--step / simulation.step: {step}° must divide 360° and lie in (0°, 10°]"
            )));
        }
        if !(threshold > 0.0) || !threshold.is_finite() {
            return Err(AppError(format!(
                "--threshold / simulation.threshold: {threshold} mm must be a positive lift"
            )));
        }
        let control = loaded.control_range();
        let phases_deg = match phase {
            Some(p) => parse_phases(p).map_err(|e| {
                AppError(if loaded.is_static() {
                    format!("--control {p}: {e}")
                } else {
                    format!("--phase {p}: {e}")
                })
            })?,
            None if loaded.is_static() => match control {
                Some(([a, b], st)) => range(a, b, st)
                    .map_err(|e| AppError::from(loaded.error("eccentric.control", e)))?,
                None => {
                    return Err(AppError::from(loaded.error(
                        "eccentric.control",
                        "missing: the control-angle range [from, to], degrees",
                    )))
                }
            },
            None => match sim.phase {
                Some([a, b]) => range(a, b, sim.phase_step)
                    .map_err(|e| AppError::from(loaded.error("simulation.phase", e)))?,
                None => {
                    return Err(AppError::from(loaded.error(
                        "simulation.phase",
                        "no usable phase range in the spec; give --phase",
                    )))
                }
            },
        };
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
    if !a.is_finite() || !b.is_finite() || !(step > 0.0) {
        return Err("phase range needs finite ends and a positive step".into());
    }
    if b < a {
        return Err(format!("range {a}:{b} runs backwards"));
    }
    let n = ((b - a) / step + 1e-9).floor() as usize;
    if n > 10_000 {
        return Err(format!("{} phases are too many", n + 1));
    }
    Ok((0..=n).map(|k| a + k as f64 * step).collect())
}

/// `60`, `60:140` (step 1°) or `60:140:10`.
fn parse_phases(s: &str) -> Result<Vec<f64>, String> {
    let nums: Result<Vec<f64>, _> = s.split(':').map(|x| x.trim().parse::<f64>()).collect();
    let nums =
        nums.map_err(|_| "expected degrees as PHASE, FROM:TO or FROM:TO:STEP".to_string())?;
    match nums.as_slice() {
        [p] if p.is_finite() => Ok(vec![*p]),
        [a, b] => range(*a, *b, 1.0),
        [a, b, st] => range(*a, *b, *st),
        _ => Err("expected degrees as PHASE, FROM:TO or FROM:TO:STEP".into()),
    }
}

/// The phase argument for [`SimSettings::resolve`]: the limits' range, else the simulation's.
pub fn limits_phase_arg(loaded: &Loaded) -> Option<String> {
    let l = &loaded.spec.limits;
    let sim = &loaded.spec.simulation;
    let [a, b] = l.phase.or(sim.phase)?;
    Some(format!(
        "{a}:{b}:{}",
        l.phase_step.unwrap_or(sim.phase_step)
    ))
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
        if !(d.is_finite() && d > 0.0) {
            return Err(AppError(format!(
                "--point-spacing: {d} mm must be a positive length"
            )));
        }
    }
    let tolerance = tolerance.unwrap_or(spec.tolerance);
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(AppError(format!(
            "--tolerance / export.tolerance: {tolerance} mm must be a positive length"
        )));
    }
    let version = match format.unwrap_or(&spec.format).to_ascii_lowercase().as_str() {
        "r12" => DxfVersion::R12,
        "r2000" => DxfVersion::R2000,
        other => {
            return Err(AppError(format!(
                "--format / export.format: unknown DXF version \"{other}\" (use r12 or r2000)"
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
