//! The lever's mass properties from its body (docs/lever.md): the outline of `[lever]` as a
//! plate of `lever.thickness` and `lever.density`, with the cam and eccentric rollers as solid
//! discs of their radius and contact width (`[loads.widths]`) at their axles. `[loads.lever]`,
//! when the spec gives it, overrides all of this.

use crate::spec::{Loaded, SpecError};
use hvvt_geometry::MassProperties;
use hvvt_kinematics::loads::Body;
use hvvt_synthesis::lever_body::LeverBody;
use hvvt_synthesis::Design;

/// The lever's mass properties from its shape.
#[derive(Clone, Debug, PartialEq)]
pub struct LeverMass {
    /// The plate alone (outline minus bores × thickness × density).
    pub plate: MassProperties,
    /// Mass of each roller (cam, eccentric), kg.
    pub rollers: [f64; 2],
    /// Plate and rollers together, as the loads take it.
    pub body: Body,
}

impl Loaded {
    /// The lever's body of this spec for `design`, built as `export` draws it (the same
    /// fields and arc-fit tolerance).
    ///
    /// # Errors
    ///
    /// A body that cannot be built, located at the `[lever]` field it names.
    pub fn lever_body_of(&self, design: &Design) -> Result<LeverBody, SpecError> {
        LeverBody::build(
            &design.layout,
            &design.working,
            &self.lever_body(),
            self.spec.export.tolerance,
        )
        .map_err(|e| match e {
            hvvt_synthesis::SynthesisError::Layout { field, reason } => self.error(&field, reason),
            e => self.error("lever", e.to_string()),
        })
    }

    /// The lever's mass, centroid and inertia from its body, the rollers' contact widths
    /// `widths` (cam, eccentric; mm). Each roller counts as a solid disc of its radius and
    /// width at its axle: its mass moves with the lever, its own spin (free on the axle) is
    /// not part of the lever's inertia.
    ///
    /// # Errors
    ///
    /// As [`Loaded::lever_body_of`], a synthesis that fails.
    pub fn lever_mass(&self, widths: [f64; 2]) -> Result<LeverMass, SpecError> {
        let design = self.synthesize()?;
        let body = self.lever_body_of(&design)?;
        let l = &self.spec.lever;
        let plate = body
            .mass(l.thickness, l.density)
            .map_err(|e| self.error("lever.thickness", e.to_string()))?;
        let lay = &design.layout;
        let per_mm3 = l.density * 1e-9;
        let rollers = [
            (lay.cam.roller_radius, widths[0], lay.p1),
            (lay.eccentric.roller_radius, widths[1], lay.p2),
        ];
        let masses = rollers.map(|(r, w, _)| per_mm3 * std::f64::consts::PI * r * r * w);
        let m = plate.mass + masses[0] + masses[1];
        let cx = (plate.mass * plate.centroid.x
            + masses[0] * rollers[0].2.x
            + masses[1] * rollers[1].2.x)
            / m;
        let cy = (plate.mass * plate.centroid.y
            + masses[0] * rollers[0].2.y
            + masses[1] * rollers[1].2.y)
            / m;
        let c = hvvt_geometry::Point::new(cx, cy);
        // Parallel axis: each part's own inertia (none for a freely spinning roller) plus
        // its mass times the squared distance of its centre from the common centroid.
        let inertia = plate.inertia
            + plate.mass * plate.centroid.distance(c).powi(2)
            + masses[0] * rollers[0].2.distance(c).powi(2)
            + masses[1] * rollers[1].2.distance(c).powi(2);
        Ok(LeverMass {
            plate,
            rollers: masses,
            body: Body {
                mass: m,
                centroid: c,
                inertia,
            },
        })
    }
}
