//! What the kinetostatics needs beyond the geometry: masses, springs, contact widths,
//! materials, friction, gravity (docs/loads.md).
//!
//! Units: N, N/mm, kg, kg·mm², N·m (torques), MPa (moduli and stresses), mm. Points are head-frame
//! coordinates in the reference configuration (both rollers on their base circles, valve
//! closed); a lever or rocker point moves with its body.

use crate::KinematicsError;
use hvvt_geometry::{Point, Vec2};

/// The valve spring's force against valve lift.
#[derive(Clone, Debug, PartialEq)]
pub enum SpringCurve {
    /// `F_s = preload + rate · v`.
    Linear {
        /// Force with the valve closed (installed load), N.
        preload: f64,
        /// Rate, N/mm.
        rate: f64,
    },
    /// A measured or catalogue table, interpolated linearly; beyond the last point the last
    /// piece is continued.
    Table {
        /// Valve lift, mm: strictly increasing, starting at 0 (valve closed).
        lift: Vec<f64>,
        /// Spring force at each lift, N (≥ 0).
        force: Vec<f64>,
    },
}

impl SpringCurve {
    /// Index of the table piece holding `v` (the first or last piece outside the table).
    #[inline]
    fn piece(lift: &[f64], v: f64) -> usize {
        lift.partition_point(|&x| x <= v)
            .saturating_sub(1)
            .min(lift.len() - 2)
    }

    /// Spring force at valve lift `v` (mm), N.
    #[inline]
    pub fn force(&self, v: f64) -> f64 {
        match self {
            SpringCurve::Linear { preload, rate } => preload + rate * v,
            SpringCurve::Table { lift, force } => {
                let i = SpringCurve::piece(lift, v);
                let t = (v - lift[i]) / (lift[i + 1] - lift[i]);
                force[i] + t * (force[i + 1] - force[i])
            }
        }
    }

    /// Work stored in the spring between the closed valve and lift `v`: `∫₀^v F_s dv`, N·mm.
    pub fn energy(&self, v: f64) -> f64 {
        match self {
            SpringCurve::Linear { preload, rate } => preload * v + 0.5 * rate * v * v,
            SpringCurve::Table { lift, force } => {
                let k = SpringCurve::piece(lift, v);
                let mut e = 0.0;
                for i in 0..k {
                    e += 0.5 * (force[i] + force[i + 1]) * (lift[i + 1] - lift[i]);
                }
                // The trapezoid of the (possibly extrapolated) last piece up to v.
                0.5 * (force[k] + self.force(v)) * (v - lift[k]) + e
            }
        }
    }

    /// Force with the valve closed, N.
    pub fn preload(&self) -> f64 {
        self.force(0.0)
    }
}

/// The valve and what moves with it.
#[derive(Clone, Debug, PartialEq)]
pub struct ValveTrain {
    /// Valve mass, kg.
    pub valve_mass: f64,
    /// Spring retainer mass, kg.
    pub retainer_mass: f64,
    /// Valve keys (collets) mass, kg.
    pub keys_mass: f64,
    /// Valve spring mass, kg; one third of it moves with the valve.
    pub spring_mass: f64,
    /// The spring characteristic.
    pub spring: SpringCurve,
    /// Installed spring length with the valve closed, mm (for the coil-bind check).
    pub installed_length: Option<f64>,
    /// Solid (coil-bind) length, mm.
    pub coil_bind_length: Option<f64>,
}

impl ValveTrain {
    /// The mass moving with the valve: valve + retainer + keys + ⅓ spring, kg.
    pub fn effective_mass(&self) -> f64 {
        self.valve_mass + self.retainer_mass + self.keys_mass + self.spring_mass / 3.0
    }
}

/// Mass properties of a rigid body (rocker or lever).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Body {
    /// Mass, kg (0 for a massless body).
    pub mass: f64,
    /// Centroid, head frame in the reference configuration, mm.
    pub centroid: Point,
    /// Moment of inertia about the centroid (axis normal to the plane), kg·mm². The rocker's
    /// inertia about its pivot follows by the parallel-axis theorem.
    pub inertia: f64,
}

/// A spring acting on the intermediate lever (the paper's HVVT lever has two).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LeverSpring {
    /// A linear spring between a lever point and a head point. Its force pushes the two
    /// points apart by `preload + rate · (ℓ₀ − ℓ)`, with ℓ the current and ℓ₀ the reference
    /// length: a compression spring has a positive preload, a tension spring a negative one.
    Linear {
        /// Attachment on the lever, head frame in the reference configuration, mm.
        lever_point: Point,
        /// Attachment on the head, mm.
        head_point: Point,
        /// Force in the reference configuration, N (positive: pushes the points apart).
        preload: f64,
        /// Rate, N/mm (≥ 0).
        rate: f64,
    },
    /// A torsion spring acting on the lever's rotation angle φ_L (0 in the reference
    /// configuration): a pure couple `preload − rate · φ_L` on the lever, counter-clockwise
    /// positive. Where its coil sits only matters for the head's reaction, not here.
    Torsion {
        /// Moment on the lever in the reference configuration, N·m (counter-clockwise +).
        preload: f64,
        /// Rate, N·m/rad (≥ 0).
        rate: f64,
    },
}

/// Axial contact widths L of the line contacts, mm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactWidths {
    /// Cam contour on the cam roller.
    pub cam_roller: f64,
    /// Eccentric contour on the eccentric roller.
    pub eccentric_roller: f64,
    /// Working curve on the rocker roller.
    pub rocker_roller: f64,
    /// Rocker pad on the valve tip.
    pub pad: f64,
}

/// An elastic material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Young's modulus, MPa.
    pub youngs_modulus: f64,
    /// Poisson's ratio.
    pub poisson: f64,
}

impl Material {
    /// Steel: 210 GPa, ν = 0.3.
    pub const STEEL: Material = Material {
        youngs_modulus: 210_000.0,
        poisson: 0.3,
    };

    /// The contact modulus E* of two bodies, MPa: `1/E* = (1 − ν₁²)/E₁ + (1 − ν₂²)/E₂`
    /// (steel on steel: 115.4 GPa).
    pub fn contact_modulus(self, other: Material) -> f64 {
        1.0 / ((1.0 - self.poisson * self.poisson) / self.youngs_modulus
            + (1.0 - other.poisson * other.poisson) / other.youngs_modulus)
    }
}

/// The material of every part that carries a contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Materials {
    /// Cam disk.
    pub cam: Material,
    /// Cam roller.
    pub cam_roller: Material,
    /// Eccentric disk.
    pub eccentric: Material,
    /// Eccentric roller.
    pub eccentric_roller: Material,
    /// Intermediate lever (its working curve).
    pub lever: Material,
    /// Rocker roller.
    pub rocker_roller: Material,
    /// Rocker pad.
    pub pad: Material,
    /// Valve tip.
    pub valve_tip: Material,
}

impl Default for Materials {
    fn default() -> Materials {
        let s = Material::STEEL;
        Materials {
            cam: s,
            cam_roller: s,
            eccentric: s,
            eccentric_roller: s,
            lever: s,
            rocker_roller: s,
            pad: s,
            valve_tip: s,
        }
    }
}

/// Optional friction. It is added to the drive torque after the frictionless force solve
/// (first order: friction does not change the normal forces).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Friction {
    /// Rolling resistance of the cam roller on the cam, N·mm per N of normal force (the
    /// lever arm of rolling resistance, mm).
    pub cam_roller: f64,
    /// Rolling resistance of the eccentric roller, N·mm per N.
    pub eccentric_roller: f64,
    /// Rolling resistance of the rocker roller on the working curve, N·mm per N.
    pub rocker_roller: f64,
    /// Bearing friction torque of the camshaft, N·m.
    pub cam_bearing: f64,
    /// Bearing friction torque of a rotating eccentric shaft, N·m (a static eccentric does
    /// not turn: unused).
    pub eccentric_bearing: f64,
}

/// Everything the kinetostatic solve needs beyond the mechanism.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadsInput {
    /// Valve, retainer, keys and spring.
    pub valve: ValveTrain,
    /// Rocker (roller finger follower) mass properties; the roller belongs to it.
    pub rocker: Body,
    /// Intermediate lever mass properties, rollers included.
    pub lever: Body,
    /// Springs on the lever.
    pub lever_springs: Vec<LeverSpring>,
    /// Contact widths.
    pub widths: ContactWidths,
    /// Materials.
    pub materials: Materials,
    /// Rolling and bearing friction; `None` for none.
    pub friction: Option<Friction>,
    /// Gravity, head frame, m/s² (e.g. `(0, −9.81)`); `None` to leave it out.
    pub gravity: Option<Vec2>,
    /// Smallest contact force a contact must keep, N (the separation margin, e.g. 50 N).
    pub margin: f64,
}

fn bad(field: impl Into<String>, reason: impl Into<String>) -> KinematicsError {
    KinematicsError::Loads {
        field: field.into(),
        reason: reason.into(),
    }
}

/// The largest magnitude any loads input may have in its own unit (kg, kg·mm², N, N/mm, N·m,
/// mm, MPa, m/s²): far beyond any valve train, and small enough that every product the solve
/// forms (mass × ω² × lift, force × lever arm) stays finite.
pub const MAX_MAGNITUDE: f64 = 1e6;

fn positive(field: &str, v: f64, unit: &str) -> Result<(), KinematicsError> {
    if v.is_finite() && v > 0.0 && v <= MAX_MAGNITUDE {
        Ok(())
    } else {
        Err(bad(
            field,
            format!("must be finite, > 0 and at most {MAX_MAGNITUDE:e} {unit}, got {v}"),
        ))
    }
}

fn non_negative(field: &str, v: f64, unit: &str) -> Result<(), KinematicsError> {
    if v.is_finite() && (0.0..=MAX_MAGNITUDE).contains(&v) {
        Ok(())
    } else {
        Err(bad(
            field,
            format!("must be finite, ≥ 0 and at most {MAX_MAGNITUDE:e} {unit}, got {v}"),
        ))
    }
}

/// The narrowest contact width accepted, mm: below it the Hertz pressure of any real force is
/// beyond every material (and a width of 1e-308 would divide it to infinity).
pub const MIN_WIDTH: f64 = 0.01;

fn width(field: &str, v: f64) -> Result<(), KinematicsError> {
    if v.is_finite() && (MIN_WIDTH..=MAX_MAGNITUDE).contains(&v) {
        Ok(())
    } else {
        Err(bad(
            field,
            format!("must be a contact width of {MIN_WIDTH} mm to {MAX_MAGNITUDE:e} mm, got {v}"),
        ))
    }
}

fn bounded(v: f64) -> bool {
    v.is_finite() && v.abs() <= MAX_MAGNITUDE
}

fn finite_point(field: &str, p: Point) -> Result<(), KinematicsError> {
    if bounded(p.x) && bounded(p.y) {
        Ok(())
    } else {
        Err(bad(
            field,
            format!("must be finite coordinates within ±{MAX_MAGNITUDE:e} mm"),
        ))
    }
}

impl LoadsInput {
    /// Checks every field: masses, inertias, rates, friction and margin finite and ≥ 0 (the
    /// valve mass and widths > 0), a spring table strictly increasing from lift 0 with
    /// non-negative forces, lever springs of non-zero length, moduli > 0 and ν in [0, 0.5),
    /// installed length above the coil-bind length.
    ///
    /// # Errors
    ///
    /// [`KinematicsError::Loads`] naming the first field at fault as a dotted path
    /// (`loads.valve.valve_mass`, `loads.lever_springs[1].rate`, …) and why.
    pub fn validate(&self) -> Result<(), KinematicsError> {
        let v = &self.valve;
        positive("loads.valve.valve_mass", v.valve_mass, "kg")?;
        non_negative("loads.valve.retainer_mass", v.retainer_mass, "kg")?;
        non_negative("loads.valve.keys_mass", v.keys_mass, "kg")?;
        non_negative("loads.valve.spring_mass", v.spring_mass, "kg")?;
        match &v.spring {
            SpringCurve::Linear { preload, rate } => {
                non_negative("loads.valve.spring.preload", *preload, "N")?;
                non_negative("loads.valve.spring.rate", *rate, "N/mm")?;
            }
            SpringCurve::Table { lift, force } => {
                if lift.len() < 2 || lift.len() != force.len() {
                    return Err(bad(
                        "loads.valve.spring.table",
                        format!(
                            "needs at least 2 points with as many forces as lifts (got {} lifts, {} forces)",
                            lift.len(),
                            force.len()
                        ),
                    ));
                }
                if lift[0] != 0.0 {
                    return Err(bad(
                        "loads.valve.spring.table",
                        format!(
                            "must start at lift 0 (valve closed), starts at {} mm",
                            lift[0]
                        ),
                    ));
                }
                for (i, w) in lift.windows(2).enumerate() {
                    if !(w[1] > w[0]) || !bounded(w[1]) {
                        return Err(bad(
                            format!("loads.valve.spring.table[{}]", i + 1),
                            format!(
                                "lifts must be finite and strictly increasing: {} then {} mm",
                                w[0], w[1]
                            ),
                        ));
                    }
                }
                for (i, &f) in force.iter().enumerate() {
                    non_negative(&format!("loads.valve.spring.table[{i}].force"), f, "N")?;
                }
            }
        }
        if let Some(l) = v.installed_length {
            positive("loads.valve.installed_length", l, "mm")?;
        }
        if let Some(l) = v.coil_bind_length {
            positive("loads.valve.coil_bind_length", l, "mm")?;
            if let Some(i) = v.installed_length {
                if !(l < i) {
                    return Err(bad(
                        "loads.valve.coil_bind_length",
                        format!("{l} mm must be shorter than the installed length {i} mm"),
                    ));
                }
            }
        }
        for (name, b) in [("rocker", &self.rocker), ("lever", &self.lever)] {
            non_negative(&format!("loads.{name}.mass"), b.mass, "kg")?;
            finite_point(&format!("loads.{name}.centroid"), b.centroid)?;
            non_negative(&format!("loads.{name}.inertia"), b.inertia, "kg·mm²")?;
        }
        for (i, s) in self.lever_springs.iter().enumerate() {
            let f = |x: &str| format!("loads.lever_springs[{i}].{x}");
            match *s {
                LeverSpring::Linear {
                    lever_point,
                    head_point,
                    preload,
                    rate,
                } => {
                    finite_point(&f("lever_point"), lever_point)?;
                    finite_point(&f("head_point"), head_point)?;
                    if !(lever_point.distance(head_point) > 1e-9) {
                        return Err(bad(
                            f("head_point"),
                            "coincides with the lever point: the spring has no direction",
                        ));
                    }
                    if !bounded(preload) {
                        return Err(bad(
                            f("preload"),
                            format!("must be a finite force within ±{MAX_MAGNITUDE:e} N"),
                        ));
                    }
                    non_negative(&f("rate"), rate, "N/mm")?;
                }
                LeverSpring::Torsion { preload, rate } => {
                    if !bounded(preload) {
                        return Err(bad(
                            f("preload"),
                            format!("must be a finite torque within ±{MAX_MAGNITUDE:e} N·m"),
                        ));
                    }
                    non_negative(&f("rate"), rate, "N·m/rad")?;
                }
            }
        }
        let w = &self.widths;
        width("loads.widths.cam_roller", w.cam_roller)?;
        width("loads.widths.eccentric_roller", w.eccentric_roller)?;
        width("loads.widths.rocker_roller", w.rocker_roller)?;
        width("loads.widths.pad", w.pad)?;
        let m = &self.materials;
        for (name, mat) in [
            ("cam", m.cam),
            ("cam_roller", m.cam_roller),
            ("eccentric", m.eccentric),
            ("eccentric_roller", m.eccentric_roller),
            ("lever", m.lever),
            ("rocker_roller", m.rocker_roller),
            ("pad", m.pad),
            ("valve_tip", m.valve_tip),
        ] {
            positive(
                &format!("loads.materials.{name}.youngs_modulus"),
                mat.youngs_modulus,
                "MPa",
            )?;
            if !(mat.poisson >= 0.0 && mat.poisson < 0.5) {
                return Err(bad(
                    format!("loads.materials.{name}.poisson"),
                    format!("must lie in [0, 0.5), got {}", mat.poisson),
                ));
            }
        }
        if let Some(fr) = &self.friction {
            non_negative("loads.friction.cam_roller", fr.cam_roller, "N·mm/N")?;
            non_negative(
                "loads.friction.eccentric_roller",
                fr.eccentric_roller,
                "N·mm/N",
            )?;
            non_negative("loads.friction.rocker_roller", fr.rocker_roller, "N·mm/N")?;
            non_negative("loads.friction.cam_bearing", fr.cam_bearing, "N·m")?;
            non_negative(
                "loads.friction.eccentric_bearing",
                fr.eccentric_bearing,
                "N·m",
            )?;
        }
        if let Some(g) = self.gravity {
            if !(bounded(g.x) && bounded(g.y)) {
                return Err(bad("loads.gravity", "must be a finite vector in m/s²"));
            }
        }
        non_negative("loads.margin", self.margin, "N")?;
        Ok(())
    }
}
