//! The `[loads]` section of the spec (docs/loads.md): masses, springs, contact widths, materials,
//! friction, gravity, the operating speed range and the load limits; raw fields, their
//! validation with located errors, and their conversion into the library's [`LoadsInput`] and
//! [`LoadLimits`].
//!
//! `docs/spec.md` documents every field with its unit. The field paths are those the library's
//! own validation names (`loads.valve.valve_mass`, `loads.lever_springs[1].rate`, …), so its
//! errors are located in the text as they come.

// Field by field, with units, in docs/spec.md; the raw structs mirror it one to one.
#![allow(missing_docs)]

use crate::spec::{Loaded, SpecError};
use hvvt_geometry::{Point, Vec2};
use hvvt_kinematics::loads::{
    Body, ContactWidths, Friction, LeverSpring, LoadsInput, Material, Materials, SpringCurve,
    Stresses, ValveTrain,
};
use hvvt_kinematics::{KinematicsError, LoadLimits};
use serde::Deserialize;

/// Default Hertz stress limit of every contact, MPa (hardened steel on hardened steel).
pub const DEFAULT_STRESS: f64 = 1500.0;
/// Default separation margin: the smallest contact force, N.
pub const DEFAULT_MIN_FORCE: f64 = 50.0;
/// Default step over the speed range, cam rpm.
pub const DEFAULT_SPEED_STEP: f64 = 250.0;

/// `[loads]`.
#[derive(Debug, Deserialize, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LoadsSpec {
    pub valve: ValveLoadsSpec,
    pub rocker: BodySpec,
    /// Omitted: the lever's mass properties from its body (`crate::spec_lever`).
    pub lever: Option<BodySpec>,
    /// Springs on the lever, inline tables (`[{ lever_point, head_point, preload, rate }, …]`).
    #[serde(default)]
    pub lever_springs: Vec<LeverSpringSpec>,
    pub widths: WidthsSpec,
    #[serde(default)]
    pub materials: MaterialsSpec,
    pub friction: Option<FrictionSpec>,
    /// Gravity in the head frame, m/s², e.g. `[0, -9.81]`.
    #[serde(default, deserialize_with = "crate::bounds::xy_opt")]
    pub gravity: Option<[f64; 2]>,
    /// Operating speed range `[from, to]`, cam rpm (engine rpm = 2 × cam rpm).
    #[serde(deserialize_with = "crate::bounds::xy")]
    pub speed: [f64; 2],
    /// Step over the speed range, cam rpm.
    pub speed_step: Option<f64>,
    #[serde(default)]
    pub limits: LoadLimitsSpec,
}

#[derive(Debug, Deserialize, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ValveLoadsSpec {
    pub valve_mass: f64,
    #[serde(default)]
    pub retainer_mass: f64,
    #[serde(default)]
    pub keys_mass: f64,
    #[serde(default)]
    pub spring_mass: f64,
    pub spring: ValveSpringSpec,
    pub installed_length: Option<f64>,
    pub coil_bind_length: Option<f64>,
}

/// `preload` + `rate`, or `table = [[lift_mm, force_N], …]`.
#[derive(Debug, Deserialize, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ValveSpringSpec {
    pub preload: Option<f64>,
    pub rate: Option<f64>,
    #[serde(default, deserialize_with = "crate::bounds::xy_list_opt")]
    pub table: Option<Vec<[f64; 2]>>,
}

#[derive(Debug, Deserialize, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    pub mass: f64,
    #[serde(deserialize_with = "crate::bounds::xy")]
    pub centroid: [f64; 2],
    pub inertia: f64,
}

/// A linear spring (`lever_point`, `head_point`, `preload`, `rate`) or, with
/// `kind = "torsion"`, a torsion spring (`preload` N·m, `rate` N·m/rad).
#[derive(Debug, Deserialize, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LeverSpringSpec {
    pub kind: Option<String>,
    #[serde(default, deserialize_with = "crate::bounds::xy_opt")]
    pub lever_point: Option<[f64; 2]>,
    #[serde(default, deserialize_with = "crate::bounds::xy_opt")]
    pub head_point: Option<[f64; 2]>,
    pub preload: f64,
    pub rate: f64,
}

#[derive(Debug, Deserialize, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WidthsSpec {
    pub cam_roller: f64,
    pub eccentric_roller: f64,
    pub rocker_roller: f64,
    pub pad: f64,
}

#[derive(Debug, Deserialize, Clone, Copy, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Young's modulus, MPa.
    pub youngs_modulus: f64,
    pub poisson: f64,
}

/// Each part optional; `default` applies to every part not given (itself default steel).
#[derive(Debug, Deserialize, Clone, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MaterialsSpec {
    pub default: Option<MaterialSpec>,
    pub cam: Option<MaterialSpec>,
    pub cam_roller: Option<MaterialSpec>,
    pub eccentric: Option<MaterialSpec>,
    pub eccentric_roller: Option<MaterialSpec>,
    pub lever: Option<MaterialSpec>,
    pub rocker_roller: Option<MaterialSpec>,
    pub pad: Option<MaterialSpec>,
    pub valve_tip: Option<MaterialSpec>,
}

#[derive(Debug, Deserialize, Clone, Default, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct FrictionSpec {
    pub cam_roller: f64,
    pub eccentric_roller: f64,
    pub rocker_roller: f64,
    pub cam_bearing: f64,
    pub eccentric_bearing: f64,
}

/// `[loads.limits]`: Hertz stress per contact (MPa), the smallest contact force (N) and the
/// speed the design must reach (cam rpm; default the top of `loads.speed`).
#[derive(Debug, Deserialize, Clone, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct LoadLimitsSpec {
    pub stress_cam: f64,
    pub stress_eccentric: f64,
    pub stress_rocker: f64,
    pub stress_pad: f64,
    pub min_force: f64,
    pub speed: Option<f64>,
}

impl Default for LoadLimitsSpec {
    fn default() -> Self {
        LoadLimitsSpec {
            stress_cam: DEFAULT_STRESS,
            stress_eccentric: DEFAULT_STRESS,
            stress_rocker: DEFAULT_STRESS,
            stress_pad: DEFAULT_STRESS,
            min_force: DEFAULT_MIN_FORCE,
            speed: None,
        }
    }
}

/// The resolved `[loads]`: the library's input and the limits `hvvt check` holds it to.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedLoads {
    /// Where the lever's mass, centroid and inertia come from: `[loads.lever]` or the body.
    pub lever_source: String,
    /// What the kinetostatics needs.
    pub input: LoadsInput,
    /// Stress limits, required speed and the operating speeds.
    pub limits: LoadLimits,
}

impl ResolvedLoads {
    /// The top of the operating speed range, cam rpm.
    pub fn top_speed(&self) -> f64 {
        self.limits.speeds_rpm.last().copied().unwrap_or(0.0)
    }
}

/// Fastest cam speed any speed field or `--rpm` takes, rpm (60 000 engine rpm): beyond it a
/// valve train is no longer a valve train, and the ω² forces of a speed like 1e160 rpm overflow
/// to inf and NaN (`loads --rpm 1e160` printed them with exit 0).
pub const MAX_CAM_RPM: f64 = 30_000.0;

/// The speeds `from..=to` in steps of `step`, the last one `to` exactly, every one within
/// [0, [`MAX_CAM_RPM`]].
pub fn speed_range(from: f64, to: f64, step: f64) -> Result<Vec<f64>, String> {
    if !(from.is_finite() && to.is_finite() && from >= 0.0 && to >= from) {
        return Err(format!(
            "[{from}, {to}] must be a finite range [from, to] of cam rpm with 0 ≤ from ≤ to"
        ));
    }
    if to > MAX_CAM_RPM {
        return Err(format!(
            "{to:?} rpm: cam speeds are at most {MAX_CAM_RPM} rpm ({} engine rpm)",
            2.0 * MAX_CAM_RPM
        ));
    }
    if !(step.is_finite() && step > 0.0) {
        return Err(format!("step {step} rpm must be positive"));
    }
    // Counted in floating point: a step of 1e-308 rpm makes the count infinite, which a cast
    // to usize would saturate (and `+ 1` then overflow).
    let span = ((to - from) / step + 1e-9).floor();
    if !(span <= 1000.0) {
        return Err(format!(
            "step {step} rpm over [{from}, {to}] gives more than 1001 speeds (at most 1001)"
        ));
    }
    let n = span as usize;
    let mut v: Vec<f64> = (0..=n).map(|k| from + k as f64 * step).collect();
    if v.last().is_some_and(|&l| to - l > 1e-9 * to.max(1.0)) {
        v.push(to);
    }
    Ok(v)
}

fn point(p: [f64; 2]) -> Point {
    Point::new(p[0], p[1])
}

impl Loaded {
    /// The `[loads]` section resolved, or `None` when the spec has none.
    ///
    /// # Errors
    ///
    /// The first field out of range, located as `file:line:column: loads.…: why`.
    pub fn loads(&self) -> Result<Option<ResolvedLoads>, SpecError> {
        let Some(l) = &self.spec.loads else {
            return Ok(None);
        };
        let input = LoadsInput {
            valve: self.valve_train(&l.valve)?,
            rocker: body(&l.rocker),
            lever: match &l.lever {
                Some(b) => body(b),
                None => {
                    self.lever_mass([l.widths.cam_roller, l.widths.eccentric_roller])?
                        .body
                }
            },
            lever_springs: self.lever_springs(&l.lever_springs)?,
            widths: ContactWidths {
                cam_roller: l.widths.cam_roller,
                eccentric_roller: l.widths.eccentric_roller,
                rocker_roller: l.widths.rocker_roller,
                pad: l.widths.pad,
            },
            materials: self.materials(&l.materials)?,
            friction: l.friction.as_ref().map(|f| Friction {
                cam_roller: f.cam_roller,
                eccentric_roller: f.eccentric_roller,
                rocker_roller: f.rocker_roller,
                cam_bearing: f.cam_bearing,
                eccentric_bearing: f.eccentric_bearing,
            }),
            gravity: l.gravity.map(|g| Vec2::new(g[0], g[1])),
            margin: l.limits.min_force,
        };
        input.validate().map_err(|e| self.loads_error(e))?;
        let step = l.speed_step.unwrap_or(DEFAULT_SPEED_STEP);
        if l.speed_step.is_some() && !(step.is_finite() && step > 0.0) {
            return Err(self.error("loads.speed_step", format!("{step} rpm must be positive")));
        }
        let speeds =
            speed_range(l.speed[0], l.speed[1], step).map_err(|e| self.error("loads.speed", e))?;
        let lim = &l.limits;
        for (f, v) in [
            ("loads.limits.stress_cam", lim.stress_cam),
            ("loads.limits.stress_eccentric", lim.stress_eccentric),
            ("loads.limits.stress_rocker", lim.stress_rocker),
            ("loads.limits.stress_pad", lim.stress_pad),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(self.error(f, format!("must be a positive stress in MPa, got {v}")));
            }
        }
        let required = lim.speed.unwrap_or(l.speed[1]);
        if !(required.is_finite() && required > 0.0 && required <= MAX_CAM_RPM) {
            return Err(self.error(
                "loads.limits.speed",
                format!(
                    "must be a positive cam speed of at most {MAX_CAM_RPM} rpm, got {required}"
                ),
            ));
        }
        let lever_source = match l.lever {
            Some(_) => "[loads.lever]".to_string(),
            None => format!(
                "the lever body (lever.thickness {} mm, lever.density {} kg/m³, rollers as solid discs)",
                self.spec.lever.thickness, self.spec.lever.density
            ),
        };
        Ok(Some(ResolvedLoads {
            lever_source,
            input,
            limits: LoadLimits {
                stress: Stresses {
                    cam: lim.stress_cam,
                    eccentric: lim.stress_eccentric,
                    rocker: lim.stress_rocker,
                    pad: lim.stress_pad,
                },
                required_rpm: required,
                speeds_rpm: speeds,
            },
        }))
    }

    /// A library loads error, located: its field paths are the spec's (the margin is
    /// `loads.limits.min_force` here; table forces point at their `[lift, force]` pair).
    pub fn loads_error(&self, e: KinematicsError) -> SpecError {
        match e {
            KinematicsError::Loads { field, reason } => {
                let field = match field.as_str() {
                    "loads.margin" => "loads.limits.min_force".to_string(),
                    f => f.trim_end_matches(".force").to_string(),
                };
                self.error(&field, reason)
            }
            other => SpecError {
                message: format!("{}: {other}", self.path.display()),
            },
        }
    }

    fn valve_train(&self, v: &ValveLoadsSpec) -> Result<ValveTrain, SpecError> {
        let s = &v.spring;
        let spring = match (s.preload, s.rate, &s.table) {
            (Some(preload), Some(rate), None) => SpringCurve::Linear { preload, rate },
            (None, None, Some(t)) => {
                if let Some(k) = t.iter().position(|p| !(p[0].is_finite() && p[1].is_finite())) {
                    return Err(self.error(
                        &format!("loads.valve.spring.table[{k}]"),
                        "must be finite [lift mm, force N]",
                    ));
                }
                SpringCurve::Table {
                    lift: t.iter().map(|p| p[0]).collect(),
                    force: t.iter().map(|p| p[1]).collect(),
                }
            }
            (_, _, Some(_)) => {
                return Err(self.error(
                    "loads.valve.spring.table",
                    "give either preload and rate or table, not both",
                ))
            }
            (None, _, None) => {
                return Err(self.error(
                    "loads.valve.spring",
                    "missing: preload (N, valve closed) and rate (N/mm), or table = [[lift_mm, force_N], ...]",
                ))
            }
            (Some(_), None, None) => {
                return Err(self.error(
                    "loads.valve.spring.preload",
                    "needs rate (N/mm) beside it",
                ))
            }
        };
        Ok(ValveTrain {
            valve_mass: v.valve_mass,
            retainer_mass: v.retainer_mass,
            keys_mass: v.keys_mass,
            spring_mass: v.spring_mass,
            spring,
            installed_length: v.installed_length,
            coil_bind_length: v.coil_bind_length,
        })
    }

    fn lever_springs(&self, springs: &[LeverSpringSpec]) -> Result<Vec<LeverSpring>, SpecError> {
        let mut out = Vec::with_capacity(springs.len());
        for (i, s) in springs.iter().enumerate() {
            let f = |x: &str| format!("loads.lever_springs[{i}].{x}");
            let kind = s.kind.as_deref().unwrap_or("linear");
            out.push(match kind {
                "linear" => {
                    let need = |p: Option<[f64; 2]>, x: &str| {
                        p.map(point).ok_or_else(|| {
                            self.error(
                                &format!("loads.lever_springs[{i}]"),
                                format!("missing {x}: a linear spring needs lever_point and head_point, [x, y] mm"),
                            )
                        })
                    };
                    LeverSpring::Linear {
                        lever_point: need(s.lever_point, "lever_point")?,
                        head_point: need(s.head_point, "head_point")?,
                        preload: s.preload,
                        rate: s.rate,
                    }
                }
                "torsion" => {
                    for (x, given) in [
                        ("lever_point", s.lever_point.is_some()),
                        ("head_point", s.head_point.is_some()),
                    ] {
                        if given {
                            return Err(self.error(
                                &f(x),
                                "does not apply to a torsion spring (a couple on the lever: preload N·m, rate N·m/rad)",
                            ));
                        }
                    }
                    LeverSpring::Torsion {
                        preload: s.preload,
                        rate: s.rate,
                    }
                }
                other => {
                    return Err(self.error(
                        &f("kind"),
                        format!("unknown spring kind \"{other}\" (use \"linear\" or \"torsion\")"),
                    ))
                }
            });
        }
        Ok(out)
    }

    fn materials(&self, m: &MaterialsSpec) -> Result<Materials, SpecError> {
        let base = m.default.map_or(Material::STEEL, |d| Material {
            youngs_modulus: d.youngs_modulus,
            poisson: d.poisson,
        });
        if m.default.is_some() {
            // Name the default's own field when it is at fault, not a part's.
            if !(base.youngs_modulus.is_finite() && base.youngs_modulus > 0.0) {
                return Err(self.error(
                    "loads.materials.default.youngs_modulus",
                    format!("must be finite and > 0 MPa, got {}", base.youngs_modulus),
                ));
            }
            if !(base.poisson >= 0.0 && base.poisson < 0.5) {
                return Err(self.error(
                    "loads.materials.default.poisson",
                    format!("must lie in [0, 0.5), got {}", base.poisson),
                ));
            }
        }
        let get = |x: Option<MaterialSpec>| {
            x.map_or(base, |s| Material {
                youngs_modulus: s.youngs_modulus,
                poisson: s.poisson,
            })
        };
        Ok(Materials {
            cam: get(m.cam),
            cam_roller: get(m.cam_roller),
            eccentric: get(m.eccentric),
            eccentric_roller: get(m.eccentric_roller),
            lever: get(m.lever),
            rocker_roller: get(m.rocker_roller),
            pad: get(m.pad),
            valve_tip: get(m.valve_tip),
        })
    }
}

fn body(b: &BodySpec) -> Body {
    Body {
        mass: b.mass,
        centroid: point(b.centroid),
        inertia: b.inertia,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speed_ranges_end_at_the_top() {
        assert_eq!(
            speed_range(500.0, 1500.0, 500.0).unwrap(),
            vec![500.0, 1000.0, 1500.0]
        );
        assert_eq!(
            speed_range(0.0, 700.0, 500.0).unwrap(),
            vec![0.0, 500.0, 700.0]
        );
        assert!(speed_range(900.0, 500.0, 100.0).is_err());
        assert!(speed_range(0.0, 500.0, 0.0).is_err());
        assert!(speed_range(1e160, 1e160, 1.0).is_err());
        assert!(speed_range(0.0, MAX_CAM_RPM, 1000.0).is_ok());
        assert!(speed_range(0.0, MAX_CAM_RPM * 1.0001, 1000.0).is_err());
        // Seed 33, case 541: a vanishing step, an infinite count (it overflowed in debug).
        let e = speed_range(500.0, 2500.0, 1e-308).unwrap_err();
        assert!(e.contains("more than 1001 speeds"), "{e}");
        assert_eq!(speed_range(0.0, 1000.0, 1.0).unwrap().len(), 1001);
        assert!(speed_range(0.0, 1001.0, 1.0).is_err());
    }
}
