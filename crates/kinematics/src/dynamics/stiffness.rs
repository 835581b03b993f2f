//! The train stiffness derived from its parts (docs/dynamics.md, "Train stiffness").

use crate::loads::Kinetostatics;
use crate::KinematicsError;
use std::f64::consts::{PI, TAU};

/// How a derived train stiffness is made up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StiffnessParts {
    /// Cam angle of the position it is derived at (the largest kinematic lift), degrees.
    pub at_deg: f64,
    /// Line-contact stiffness of the cam, eccentric, rocker roller and pad, N/mm along each
    /// contact normal, at the rigid static force there.
    pub contacts: [f64; 4],
    /// Contact force per newton of pad force at the four contacts (rigid kinetostatics).
    pub ratios: [f64; 4],
    /// Rocker stiffness at the pad, N/mm (as given).
    pub rocker: f64,
    /// Lever stiffness at the rocker roller, N/mm (as given), reduced with the rocker ratio.
    pub lever: f64,
    /// The series stiffness at the valve: `1/k = Σ rᵢ²/kᵢ + 1/k_rocker + r₃²/k_lever`, N/mm.
    pub reduced: f64,
}

/// Secant stiffness `F/δ` of a line contact of width `width` (mm) carrying `force` (N)
/// between cylinders of radii `r1`, `r2` (mm) with contact modulus `e_star` (MPa), N/mm:
/// Roark's approach of two parallel cylinders,
/// `δ = F/(π·L·E*)·(2/3 + ln(2R₁/a) + ln(2R₂/a))` with the Hertz half-width
/// `a = √(4·F·R*/(π·L·E*))` (Roark's Formulas for Stress and Strain, two cylinders in
/// line contact, written with E* for both materials).
pub fn line_contact_stiffness(force: f64, width: f64, r1: f64, r2: f64, e_star: f64) -> f64 {
    let f = force.max(1.0);
    let r_star = 1.0 / (1.0 / r1 + 1.0 / r2);
    let a = (4.0 * f * r_star / (PI * width * e_star)).sqrt();
    let delta = f / (PI * width * e_star) * (2.0 / 3.0 + (2.0 * r1 / a).ln() + (2.0 * r2 / a).ln());
    f / delta
}

/// The contour radius a roller of radius `r` meets, mm: `1/|κ|`, capped at 10 r where the
/// contour is flat or nearly so (the approach of a flat depends on the body's depth, which
/// the model does not know; 10 r makes the flat's share of the approach about that of a
/// body 10 r deep).
fn partner_radius(curvature: f64, r: f64) -> f64 {
    (1.0 / curvature.abs()).min(10.0 * r)
}

/// The train stiffness at the valve at `phase` (radians), derived at the largest kinematic
/// lift: each contact's secant stiffness at its rigid static force, and the given rocker and
/// lever stiffness, in series, each reduced by the square of its force ratio to the pad force
/// (the strain energy of the train under a pad force F is `F²/2 · Σ rᵢ²/kᵢ`).
///
/// # Errors
///
/// A failed solve; a position where the train carries no force per pad force (a degenerate
/// layout).
pub fn derive_train_stiffness(
    ks: &Kinetostatics,
    phase: f64,
    step: f64,
    rocker: f64,
    lever: f64,
) -> Result<StiffnessParts, KinematicsError> {
    let mech = ks.mechanism();
    let l = &mech.layout;
    let n = (TAU / step).round().max(36.0) as usize;
    let mut hint = mech.reference_hint();
    let mut best = None;
    for i in 0..n {
        let theta = i as f64 * TAU / n as f64;
        let s = mech.solve(theta, phase, &mut hint)?;
        if best
            .as_ref()
            .is_none_or(|(_, b): &(f64, crate::State)| s.contact.lift > b.contact.lift)
        {
            best = Some((theta, s));
        }
    }
    let Some((theta, state)) = best else {
        return Err(KinematicsError::Dynamics {
            field: "dynamics.step".into(),
            reason: "no position to derive the train stiffness at".into(),
        });
    };
    let m = mech.motion(theta, phase, &state);
    let stat = ks.split(&m, None).static_part;
    let resp = ks.pad_response(&m);
    let inp = ks.input();
    let mat = &inp.materials;
    let w = &inp.widths;
    let contacts = [
        line_contact_stiffness(
            stat.cam.abs(),
            w.cam_roller,
            l.cam.roller_radius,
            partner_radius(m.cam_curvature, l.cam.roller_radius),
            mat.cam.contact_modulus(mat.cam_roller),
        ),
        line_contact_stiffness(
            stat.eccentric.abs(),
            w.eccentric_roller,
            l.eccentric.roller_radius,
            partner_radius(m.eccentric_curvature, l.eccentric.roller_radius),
            mat.eccentric.contact_modulus(mat.eccentric_roller),
        ),
        line_contact_stiffness(
            stat.rocker.abs(),
            w.rocker_roller,
            l.rocker.roller_radius,
            partner_radius(m.working_curvature, l.rocker.roller_radius),
            mat.lever.contact_modulus(mat.rocker_roller),
        ),
        line_contact_stiffness(
            stat.pad.abs(),
            w.pad,
            l.rocker.pad_radius,
            10.0 * l.rocker.pad_radius,
            mat.pad.contact_modulus(mat.valve_tip),
        ),
    ];
    let ratios = [resp.cam, resp.eccentric, resp.rocker, resp.pad];
    let mut compliance: f64 = contacts.iter().zip(&ratios).map(|(k, r)| r * r / k).sum();
    compliance += 1.0 / rocker + ratios[2] * ratios[2] / lever;
    if !(compliance.is_finite() && compliance > 0.0) {
        return Err(KinematicsError::Dynamics {
            field: "dynamics.rocker_stiffness".into(),
            reason: format!(
                "the train stiffness cannot be derived at cam angle {:.1}° (force ratios {ratios:?})",
                theta.to_degrees()
            ),
        });
    }
    Ok(StiffnessParts {
        at_deg: theta.to_degrees(),
        contacts,
        ratios,
        rocker,
        lever,
        reduced: 1.0 / compliance,
    })
}
