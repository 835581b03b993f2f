//! The clearance rows of the lever's drawn body (docs/lever.md): the rocker roller against
//! the body beyond the working contour and its runouts, and each shaft that shares the
//! body's plane against the whole body.

use crate::analysis::{body_gap, Obstacle};
use crate::limits::{Bound, Evaluation, LimitRow};
use hvvt_synthesis::lever_body::LeverBody;

impl Evaluation {
    /// Adds `clearance.rocker_roller_lever_body` and, for each shaft of `shafts` (`"cam"` or
    /// `"eccentric"`, diameter mm) the body keeps clear of in its plane (not one of
    /// [`LeverBody::conflicts`]), `clearance.<shaft>_shaft_lever_body`, each against `limit`
    /// mm over every solved position of the evaluation; keeps the body ([`Evaluation::body`])
    /// for the report's layout drawing.
    pub fn add_body(&mut self, body: &LeverBody, shafts: &[(&str, f64)], limit: f64) {
        // The containment polygon, at most ~400 points (the distances are exact per segment;
        // this only decides whether a shaft's centre is inside the body).
        let region = body
            .outline
            .sample((body.outline.length() / 400.0).max(0.5));
        let swept = self.swept().noun();
        let l = &self.mech.layout;
        let mut push = |name: String, what: String, c: Option<crate::analysis::Clearance>| {
            let Some(c) = c else { return };
            self.rows.push(LimitRow {
                name,
                description: what,
                value: Some(c.distance),
                limit,
                bound: Bound::Min,
                unit: "mm",
                at: format!(
                    "cam angle {:.1}°, {swept} {:.1}°{}",
                    c.cam_angle.to_degrees(),
                    c.phase.to_degrees(),
                    if c.overlap { " (overlap)" } else { "" }
                ),
            });
        };
        let roller = body_gap(
            &self.mech,
            Obstacle::RockerRoller,
            body.flanks(),
            &[],
            &self.sweeps,
        );
        push(
            "clearance.rocker_roller_lever_body".into(),
            "smallest gap between the rocker roller and the lever body beyond the working contour and its runouts".into(),
            roller,
        );
        for &(name, d) in shafts {
            let field = format!("{name}.bore_diameter");
            if body.conflicts.iter().any(|c| c.field == field) {
                continue;
            }
            let center = if name == "cam" {
                l.cam.center
            } else {
                l.eccentric.center
            };
            let gap = body_gap(
                &self.mech,
                Obstacle::Fixed(center, 0.5 * d),
                &body.outline.segments,
                &region,
                &self.sweeps,
            );
            push(
                format!("clearance.{name}_shaft_lever_body"),
                format!("smallest gap between the {name} shaft (diameter {d} mm) and the lever body in its plane"),
                gap,
            );
        }
        self.body = Some(body.clone());
    }
}
