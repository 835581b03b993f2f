//! Cam and eccentric synthesis (docs/conventions.md: Synthesis): pitch curves from the input lift curves, and
//! the contours offset inward by the roller radius.

use crate::{Guided, Layout, Sense, SynthesisError, WorkingCurve};
use hvvt_geometry::{roots, ParamCurve, Point, PolarCurve, Rot};

/// Which disk.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Which {
    /// The camshaft (opening cam).
    Cam,
    /// The eccentric shaft (closing cam).
    Eccentric,
}

impl Which {
    /// "cam" or "eccentric".
    pub fn name(self) -> &'static str {
        match self {
            Which::Cam => "cam",
            Which::Eccentric => "eccentric",
        }
    }
}

/// One synthesised pitch point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PitchSample {
    /// Disk angle θ (own sense, own zero), radians.
    pub angle: f64,
    /// Roller lift above the base pitch circle, mm.
    pub lift: f64,
    /// Polar angle of the pitch point in the disk frame, radians.
    pub psi: f64,
    /// Pitch radius, mm.
    pub rho: f64,
}

/// A synthesised disk: its pitch curve in the disk frame (the head frame turned back by the
/// disk angle about the shaft centre; x, y relative to the shaft centre), and what the contour
/// check found.
#[derive(Clone, Debug)]
pub struct DiskProfile {
    /// Which disk.
    pub which: Which,
    /// The pitch curve ρ(ψ).
    pub pitch: PolarCurve,
    /// Roller radius, mm.
    pub roller_radius: f64,
    /// Sense of rotation.
    pub sense: Sense,
    /// The synthesised samples, in disk-angle order.
    pub samples: Vec<PitchSample>,
    /// Smallest convex radius of curvature of the pitch curve, mm, and the disk angle there.
    pub min_convex_pitch_radius: (f64, f64),
    /// Disk-angle ranges (radians) where the pitch curve's convex radius of curvature falls below
    /// the roller radius: the roller would undercut the contour.
    pub undercut: Vec<(f64, f64)>,
}

impl DiskProfile {
    /// Contour point (pitch offset inward by the roller radius) at pitch polar angle `psi`.
    pub fn contour_point(&self, psi: f64) -> Point {
        // ψ grows counter-clockwise, so the left normal of ρ(ψ) points inward.
        self.pitch.offset_point(psi, self.roller_radius)
    }

    /// Signed radius of curvature of the contour at `psi`, mm (convex positive):
    /// ρ_pitch − r (docs/conventions.md: Geometry).
    pub fn contour_radius_of_curvature(&self, psi: f64) -> f64 {
        1.0 / self.pitch.curvature_at(psi) - self.roller_radius
    }
}

fn build(
    which: Which,
    sense: Sense,
    roller_radius: f64,
    samples: Vec<PitchSample>,
) -> Result<DiskProfile, SynthesisError> {
    let name = which.name();
    // Unwrap the polar angles along the disk angle; they must run one way round (star-shaped).
    let mut psi: Vec<f64> = Vec::with_capacity(samples.len());
    for s in &samples {
        let mut a = s.psi;
        if let Some(&prev) = psi.last() {
            a = prev + hvvt_geometry::wrap_angle(a - prev);
        }
        psi.push(a);
    }
    let dir = (psi[psi.len() - 1] - psi[0]).signum();
    for (k, w) in psi.windows(2).enumerate() {
        if (w[1] - w[0]) * dir <= 0.0 {
            return Err(SynthesisError::layout(
                name,
                format!(
                    "the pitch curve is not star-shaped about the shaft centre near {name} angle {:.2}°",
                    samples[k + 1].angle.to_degrees()
                ),
            ));
        }
    }
    let mut idx: Vec<usize> = (0..samples.len()).collect();
    if dir < 0.0 {
        idx.reverse();
    }
    let angles: Vec<f64> = idx.iter().map(|&i| psi[i]).collect();
    let radii: Vec<f64> = idx.iter().map(|&i| samples[i].rho).collect();
    let pitch = PolarCurve::new(&angles, &radii)
        .map_err(|e| SynthesisError::geometry(format!("{name} pitch curve"), e))?;
    // Curvature check on the samples and midway between them.
    let mut min_r = (f64::INFINITY, 0.0);
    let mut undercut: Vec<(f64, f64)> = Vec::new();
    let mut open: Option<f64> = None;
    for (k, s) in samples.iter().enumerate() {
        let a = psi[k];
        let kappa = pitch.curvature_at(a);
        let r = if kappa > 0.0 {
            1.0 / kappa
        } else {
            f64::INFINITY
        };
        if r < min_r.0 {
            min_r = (r, s.angle);
        }
        let under = kappa > 0.0 && r < roller_radius;
        match (under, open) {
            (true, None) => open = Some(s.angle),
            (false, Some(start)) => {
                undercut.push((start, s.angle));
                open = None;
            }
            _ => {}
        }
    }
    if let Some(start) = open {
        undercut.push((start, samples[samples.len() - 1].angle));
    }
    Ok(DiskProfile {
        which,
        pitch,
        roller_radius,
        sense,
        samples,
        min_convex_pitch_radius: min_r,
        undercut,
    })
}

fn grid(step: f64) -> Result<Vec<f64>, SynthesisError> {
    if !(step > 0.0 && step <= 5f64.to_radians()) {
        return Err(SynthesisError::layout(
            "synthesis.step",
            "must lie in (0°, 5°]",
        ));
    }
    let n = (std::f64::consts::TAU / step).round() as usize;
    Ok((0..n)
        .map(|k| k as f64 * std::f64::consts::TAU / n as f64)
        .collect())
}

/// Cam synthesis: for each cam angle, the cam lift that gives the desired virtual lift with the
/// eccentric at maximum, P1 there, turned back into the cam frame.
///
/// `virtual_lift(θ)` is the valve lift wanted with the eccentric held at maximum, mm;
/// `step` the cam-angle spacing of the pitch points, radians.
///
/// # Errors
///
/// A virtual lift outside [0, V_max], a jam, or a pitch curve that is not star-shaped.
pub fn synthesize_cam(
    layout: &Layout,
    virtual_lift: impl Fn(f64) -> f64,
    step: f64,
) -> Result<DiskProfile, SynthesisError> {
    let c = layout.cam.center;
    let s = layout.cam.sense.sign();
    let mut samples = Vec::new();
    for theta in grid(step)? {
        let v = virtual_lift(theta);
        check_lift(Which::Cam, theta, v, layout.valve_max_lift)?;
        let h1 = layout.cam.max_lift * layout.transfer.inverse(v / layout.valve_max_lift);
        // G = P1 runs along the guide; otherwise P1 follows the pose of the synthesis motion.
        let p1 = if layout.guided == Guided::CamRoller {
            layout.p1_at(h1)
        } else {
            layout.synthesis_pose(h1).map(|pose| pose.apply(layout.p1))
        }
        .map_err(|e| {
            SynthesisError::geometry(
                format!("cam synthesis at cam angle {:.2}°", theta.to_degrees()),
                e,
            )
        })?;
        let q = Rot::new(-s * theta).apply(p1 - c);
        samples.push(PitchSample {
            angle: theta,
            lift: h1,
            psi: q.angle(),
            rho: q.length(),
        });
    }
    build(
        Which::Cam,
        layout.cam.sense,
        layout.cam.roller_radius,
        samples,
    )
}

fn check_lift(which: Which, theta: f64, v: f64, vmax: f64) -> Result<(), SynthesisError> {
    if !(v.is_finite() && v >= -1e-12 && v <= vmax + 1e-9) {
        return Err(SynthesisError::InputCurve {
            curve: which.name().to_string(),
            segment: None,
            reason: format!(
                "lift {v:.6} mm at {:.2}° lies outside [0, valve.max_lift = {vmax} mm]",
                theta.to_degrees()
            ),
        });
    }
    Ok(())
}

/// Valve lift with the cam at lift `h1` and the eccentric at lift `h2` (exact closed-form
/// lever pose, rocker contact on the working curve).
///
/// # Errors
///
/// A jam or a contact that does not converge.
pub fn lift_at(
    layout: &Layout,
    wc: &WorkingCurve,
    h1: f64,
    h2: f64,
    hint: f64,
) -> Result<(f64, f64), hvvt_geometry::GeometryError> {
    let pose = layout.pose_at(h1, h2)?;
    let c = wc.rocker_contact(layout, &pose, hint)?;
    Ok((c.lift, c.u.unwrap_or(0.0)))
}

/// Eccentric synthesis: for each eccentric angle, the eccentric lift h2 that gives the desired
/// virtual lift with the cam at maximum (solved on the full contact), P2 there, turned back
/// into the eccentric frame.
///
/// # Tolerance
///
/// The solved h2 is bracketed to 1e-13·H2 (a few ulps): a tolerance on the lift would not bound
/// h2 near zero lift, where the seating ramp's `T ≈ a·u³` makes the lift flat in h2 (a
/// 1e-11 mm lift tolerance left h2 noisy by ~1e-4 mm there, seen as a spurious undercut at the
/// eccentric's zero-lift ends that grew as the synthesis step shrank).
///
/// # Errors
///
/// As [`synthesize_cam`], and a solve that does not converge (with the angle and residual).
pub fn synthesize_eccentric(
    layout: &Layout,
    wc: &WorkingCurve,
    virtual_lift: impl Fn(f64) -> f64,
    step: f64,
) -> Result<DiskProfile, SynthesisError> {
    let e = layout.eccentric.center;
    let s = layout.eccentric.sense.sign();
    let h1 = layout.cam.max_lift;
    let h2max = layout.eccentric.max_lift;
    let vmax = layout.valve_max_lift;
    let p1 = if layout.guided == Guided::CamRoller {
        layout.p1_at(h1)
    } else {
        layout.pose_at(h1, 0.0).map(|pose| pose.apply(layout.p1))
    }
    .map_err(|err| SynthesisError::geometry("eccentric synthesis, cam at maximum", err))?;
    let mut samples = Vec::new();
    let mut hint_u = 0.0;
    for theta in grid(step)? {
        let v = virtual_lift(theta);
        check_lift(Which::Eccentric, theta, v, vmax)?;
        let ctx = || {
            format!(
                "eccentric synthesis at eccentric angle {:.2}°",
                theta.to_degrees()
            )
        };
        let h2 = if v <= 0.0 {
            0.0
        } else if v >= vmax {
            h2max
        } else {
            let mut g = |h2: f64| -> (f64, f64) {
                let (l, u) = lift_at(layout, wc, h1, h2, hint_u).unwrap_or((f64::NAN, hint_u));
                let dh = 1e-6 * h2max;
                let (lp, _) = lift_at(layout, wc, h1, h2 + dh, u).unwrap_or((f64::NAN, u));
                let (lm, _) = lift_at(layout, wc, h1, h2 - dh, u).unwrap_or((f64::NAN, u));
                hint_u = u;
                (l - v, (lp - lm) / (2.0 * dh))
            };
            roots::bracketed(&mut g, 0.0, h2max, 1e-13 * h2max, 0.0, 200)
                .map_err(|err| SynthesisError::geometry(ctx(), err))?
                .x
        };
        let p2 = if layout.guided == Guided::CamRoller {
            layout.p2_at(p1, h2)
        } else {
            layout.pose_at(h1, h2).map(|pose| pose.apply(layout.p2))
        }
        .map_err(|err| SynthesisError::geometry(ctx(), err))?;
        let q = Rot::new(-s * theta).apply(p2 - e);
        samples.push(PitchSample {
            angle: theta,
            lift: h2,
            psi: q.angle(),
            rho: q.length(),
        });
    }
    build(
        Which::Eccentric,
        layout.eccentric.sense,
        layout.eccentric.roller_radius,
        samples,
    )
}

/// A static eccentric (the UniValve comparison system, docs/conventions.md: Strategies): a circle whose centre sits
/// `offset` from the eccentric shaft centre, turned to a control angle instead of rotating with
/// the cam. The eccentric roller P2 rides on the circle's pitch circle (radius `radius` plus the
/// roller radius).
///
/// Convention: the control angle γ is measured in the eccentric's sense of rotation from the
/// *full-lift setting* γ = 0, which is the reference configuration (cam roller on its base
/// circle, P2 on the circle with the offset as given). The working curve is synthesised at γ = 0,
/// so there the valve lift equals the cam's input curve; turning the eccentric away from γ = 0
/// turns the lever back about the guide point into its zero-lift arc, and lift and duration
/// fall together.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StaticEccentric {
    /// Centre of the eccentric circle relative to the shaft centre at control angle 0, head
    /// frame, mm; its length is the eccentricity.
    pub offset: hvvt_geometry::Vec2,
    /// Radius of the eccentric circle (the contour the roller runs on), mm.
    pub radius: f64,
    /// Control-angle range `(from, to)`, radians.
    pub control: (f64, f64),
}

impl StaticEccentric {
    /// The eccentricity |offset|, mm.
    pub fn eccentricity(&self) -> f64 {
        self.offset.length()
    }

    /// Offset of the circle centre from the shaft centre at control angle `gamma` (radians),
    /// turned in the eccentric's sense `sense`.
    pub fn offset_at(&self, sense: Sense, gamma: f64) -> hvvt_geometry::Vec2 {
        self.offset.rotate(sense.sign() * gamma)
    }
}

/// The contour of a static eccentric as a disk profile: its pitch circle (eccentric circle plus
/// roller) at control angle 0 as a polar curve about the shaft centre, in the eccentric frame
/// (the head frame at control angle 0).
///
/// The samples run in the eccentric's sense from the high point (the offset direction, sample
/// angle 0) in steps of `step`; a sample's `lift` is the roller lift above the circle's lowest
/// point about the shaft centre (0 … 2·eccentricity).
///
/// # Errors
///
/// An eccentricity not below the pitch-circle radius (the circle does not enclose the shaft
/// centre), or a bad step.
pub fn static_eccentric_profile(
    layout: &Layout,
    stat: &StaticEccentric,
    step: f64,
) -> Result<DiskProfile, SynthesisError> {
    let e = stat.eccentricity();
    let rho = stat.radius + layout.eccentric.roller_radius;
    if !(e < stat.radius) {
        return Err(SynthesisError::layout(
            "eccentric.offset",
            format!(
                "the eccentricity {e:.6} mm must be smaller than the eccentric circle radius {:.6} mm (the circle must enclose the shaft)",
                stat.radius
            ),
        ));
    }
    let psi0 = if e > 0.0 { stat.offset.angle() } else { 0.0 };
    let s = layout.eccentric.sense.sign();
    let low = rho - e;
    let mut samples = Vec::new();
    for a in grid(step)? {
        let psi = hvvt_geometry::wrap_angle(psi0 + s * a);
        let dir = hvvt_geometry::Vec2::from_angle(psi);
        let along = stat.offset.dot(dir);
        let across = stat.offset.cross(dir);
        let r = along + (rho * rho - across * across).sqrt();
        samples.push(PitchSample {
            angle: a,
            lift: r - low,
            psi,
            rho: r,
        });
    }
    build(
        Which::Eccentric,
        layout.eccentric.sense,
        layout.eccentric.roller_radius,
        samples,
    )
}

/// A static eccentric as given: the radius is derived from the reference configuration when
/// omitted (|P2 − (E + offset)| − r2) and checked (1e-6 mm) when given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StaticEccentricInput {
    /// Circle centre relative to the shaft centre at control angle 0, head frame, mm.
    pub offset: hvvt_geometry::Vec2,
    /// Eccentric circle radius, mm.
    pub radius: Option<f64>,
    /// Control-angle range `(from, to)`, radians.
    pub control: (f64, f64),
}
