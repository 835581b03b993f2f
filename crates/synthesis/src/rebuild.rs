//! The pitch curve of a disk as made: from points on its contour (a CMM's, or points along the
//! drawing that went to the shop) back to the roller-centre curve the mechanism runs on.
//!
//! The contour is taken as a polar curve about the shaft, `ρ_c(ψ)`, the periodic C2 cubic
//! spline through the points ordered by polar angle; the pitch point at each of `samples`
//! equally spaced contour angles is the contour point moved outward along the spline's normal
//! by the roller radius, and the pitch curve is the polar spline through those.

use crate::SynthesisError;
use hvvt_geometry::{Point, PolarCurve, Vec2};
use std::f64::consts::TAU;

/// The pitch curve of a disk whose contour passes through `points` (disk frame, about the
/// shaft; any order, star-shaped about the origin), for a roller of `roller_radius` (mm),
/// sampled at `samples` contour angles.
///
/// # Tolerance
///
/// Exact for the points given: the error is the spline's between them. For a contour made of
/// arcs and lines sampled at spacing `h` (mm) the polar spline's radius error is of order
/// `J·h²` at each joint (`J` the jump of `ρ″` there) and `κ³h⁴` elsewhere; the offset adds
/// `r·δn²/2` for a normal error `δn`. The inspect tests measure the whole chain on the exported
/// reference discs at 0.005 mm spacing: the lift from the rebuilt pitch curves stays within
/// the export tolerance's budget.
///
/// # Errors
///
/// Fewer than 16 points, a point at the origin or not finite, two points at the same polar
/// angle, a contour that is not star-shaped (the pitch angles must increase: undercut or a
/// roller larger than a concave radius), `samples` below 360.
pub fn pitch_from_contour(
    points: &[Point],
    roller_radius: f64,
    samples: usize,
) -> Result<PolarCurve, SynthesisError> {
    let bad = |reason: String| SynthesisError::layout("contour", reason);
    if points.len() < 16 {
        return Err(bad(format!(
            "{} points: at least 16 are needed",
            points.len()
        )));
    }
    if samples < 360 {
        return Err(bad(format!("{samples} pitch samples: at least 360")));
    }
    if !(roller_radius > 0.0 && roller_radius.is_finite()) {
        return Err(bad(format!(
            "roller radius {roller_radius} is not positive"
        )));
    }
    let mut polar: Vec<(f64, f64)> = Vec::with_capacity(points.len());
    for (i, p) in points.iter().enumerate() {
        let r = p.to_vec2().length();
        if !(p.is_finite() && r > 0.0) {
            return Err(bad(format!(
                "point {} ({}, {}) is unusable",
                i + 1,
                p.x,
                p.y
            )));
        }
        polar.push((p.to_vec2().angle().rem_euclid(TAU), r));
    }
    polar.sort_by(|a, b| a.0.total_cmp(&b.0));
    if let Some(w) = polar.windows(2).find(|w| !(w[1].0 > w[0].0)) {
        return Err(bad(format!(
            "two points at polar angle {:.6}°: the contour is not star-shaped about the shaft",
            w[0].0.to_degrees()
        )));
    }
    let (ang, rad): (Vec<f64>, Vec<f64>) = polar.into_iter().unzip();
    let contour = PolarCurve::new(&ang, &rad).map_err(|e| SynthesisError::Geometry {
        context: "contour through the points".into(),
        source: e,
    })?;
    let mut pitch_ang = Vec::with_capacity(samples);
    let mut pitch_rad = Vec::with_capacity(samples);
    let mut prev: Option<f64> = None;
    for k in 0..samples {
        let psi = k as f64 * TAU / samples as f64;
        let (r, r1) = contour.radius_d1(psi);
        let u = Vec2::from_angle(psi);
        // Tangent ρ′u + ρu⊥ (counter-clockwise); its right normal points outward.
        let t = u * r1 + u.perp() * r;
        let n = -t.normalize().perp();
        let p = u * r + n * roller_radius;
        let a = p.angle();
        let a = match prev {
            None => a,
            Some(q) => q + (a - q + std::f64::consts::PI).rem_euclid(TAU) - std::f64::consts::PI,
        };
        if let Some(q) = prev {
            if !(a > q) {
                return Err(bad(format!(
                    "the pitch curve turns back at contour angle {:.3}° (undercut: the roller cannot follow the contour there)",
                    psi.to_degrees()
                )));
            }
        }
        prev = Some(a);
        pitch_ang.push(a);
        pitch_rad.push(p.length());
    }
    if !(pitch_ang[samples - 1] - pitch_ang[0] < TAU) {
        return Err(bad("the pitch curve overlaps itself".into()));
    }
    PolarCurve::new(&pitch_ang, &pitch_rad).map_err(|e| SynthesisError::Geometry {
        context: "rebuilt pitch curve".into(),
        source: e,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A circle about an off-centre point is a circle again after the offset: the pitch of a
    /// round disk of radius R about c is the circle of R + r about c, closed form.
    #[test]
    fn an_eccentric_circle_rebuilds_to_the_circle_of_the_roller_centre() {
        let (c, big_r, r) = (Vec2::new(1.5, -0.7), 20.0, 6.0);
        let pts: Vec<Point> = (0..2000)
            .map(|k| (c + Vec2::from_angle(k as f64 * TAU / 2000.0) * big_r).to_point())
            .collect();
        let pitch = pitch_from_contour(&pts, r, 3600).unwrap();
        let mut worst = 0.0f64;
        for k in 0..7200 {
            let p = pitch.point(k as f64 * TAU / 7200.0);
            worst = worst.max(((p.to_vec2() - c).length() - (big_r + r)).abs());
        }
        assert!(
            worst < 1e-9,
            "rebuilt pitch off the closed form by {worst:e} mm"
        );
    }

    #[test]
    fn too_few_or_coincident_points_are_refused() {
        let pts: Vec<Point> = (0..10)
            .map(|k| Vec2::from_angle(k as f64).to_point())
            .collect();
        assert!(pitch_from_contour(&pts, 1.0, 3600).is_err());
        let mut pts: Vec<Point> = (0..100)
            .map(|k| (Vec2::from_angle(k as f64 * TAU / 100.0) * 10.0).to_point())
            .collect();
        pts.push(pts[3]);
        let e = pitch_from_contour(&pts, 1.0, 3600).unwrap_err();
        assert!(e.to_string().contains("star-shaped"), "{e}");
    }
}
