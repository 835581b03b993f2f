//! Kinematic analyses of a synthesised mechanism (docs/conventions.md: Simulation, Geometry): radius of curvature along
//! the cam, eccentric and working curve, pressure angles at the three roller contacts, and
//! phase sweeps that collect them over a revolution.
//!
//! Conventions:
//!
//! - *Signed radius of curvature, convex positive*: a contour is convex where its centre of
//!   curvature lies inside the part's material (a disk's outer contour bulging outward, the
//!   lever's working curve bulging toward the rocker roller). The roller rolls on the material's
//!   outside, so the pitch curve (the roller-centre path) has radius ρ_pitch and the contour
//!   ρ_contour = ρ_pitch − r (docs/conventions.md: Geometry). Undercut: 0 < ρ_pitch < r. A concave contour has
//!   |ρ_contour| = |ρ_pitch| + r; the EDM wire must fit into it.
//! - *Pressure angle*: the angle, in [0°, 90°], between the contact normal (the pitch-curve
//!   normal at the roller centre) and the direction the roller centre can move (docs/conventions.md:
//!   Geometry).
//!   With G = P1: cam roller P1 against the tangent of the guide circle at P1, eccentric
//!   roller P2 against the tangent of P2's circle about P1 on the lever (G = P2 and a gate
//!   roller: `limits::pressure_references`, docs/layouts.md). Rocker roller P3: the tangent of
//!   P3's circle about the rocker pivot A, against the working-curve normal (radial from G on
//!   the zero-lift arc).
//!
//! Clearance between the disks and the lever and rocker bodies: [`clearance`].
//!
//! No I/O here.

mod clearance;
pub use clearance::{clearance, Body, Clearance, Disk};
mod body_gap;
pub use body_gap::{body_gap, Obstacle};

use crate::events::SEATED_LIFT;
use crate::{Eccentric, Hint, KinematicsError, Mechanism, Run, State};
use hvvt_geometry::{GeometryError, ParamCurve, Point, PolarCurve, Vec2};
use hvvt_synthesis::{DiskProfile, Guided, Layout, WorkingCurve};
use std::f64::consts::TAU;

/// The curvature at one station of a contour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurvatureSample {
    /// Where along the part: the disk angle θ in radians (cam, eccentric); for the working
    /// curve the lift-area parameter u ∈ [0, 1], or on the zero-lift arc the angle about G from
    /// the transition point in radians, counted negative away from the lift area.
    pub param: f64,
    /// Arc length along the contour from the first station, mm.
    pub arc_length: f64,
    /// The contour point, in the part frame (disk frame about the shaft centre; lever frame).
    pub contour: Point,
    /// Unit normal of the contour pointing out of the material (toward the roller side).
    pub normal: Vec2,
    /// Signed curvature of the pitch curve, convex positive, 1/mm.
    pub pitch_curvature: f64,
    /// Signed radius of curvature of the pitch curve, convex positive, mm (±∞ where straight).
    pub pitch_radius: f64,
    /// Signed radius of curvature of the contour, ρ_pitch − r, convex positive, mm.
    pub contour_radius: f64,
}

impl CurvatureSample {
    /// Signed curvature of the contour, convex positive, 1/mm (0 where straight).
    pub fn contour_curvature(&self) -> f64 {
        if self.contour_radius.is_finite() && self.contour_radius != 0.0 {
            1.0 / self.contour_radius
        } else {
            0.0
        }
    }
}

/// The curvature along one contour.
#[derive(Clone, Debug, PartialEq)]
pub struct ContourCurvature {
    /// Part name: `"cam"`, `"eccentric"` or `"working curve"`.
    pub part: &'static str,
    /// Radius of the roller that runs on the contour, mm.
    pub roller_radius: f64,
    /// The stations in order along the contour.
    pub samples: Vec<CurvatureSample>,
}

impl ContourCurvature {
    /// The smallest convex pitch radius of curvature and its station index (`None` when the
    /// contour has no convex station).
    pub fn min_convex_pitch_radius(&self) -> Option<(f64, usize)> {
        self.samples
            .iter()
            .enumerate()
            .filter(|(_, s)| s.pitch_curvature > 0.0)
            .map(|(i, s)| (s.pitch_radius, i))
            .min_by(|a, b| a.0.total_cmp(&b.0))
    }

    /// The smallest concave contour radius of curvature |ρ_contour| and its station index
    /// (`None` when the contour is nowhere concave).
    pub fn min_concave_contour_radius(&self) -> Option<(f64, usize)> {
        self.samples
            .iter()
            .enumerate()
            .filter(|(_, s)| s.pitch_curvature < 0.0)
            .map(|(i, s)| (s.contour_radius.abs(), i))
            .min_by(|a, b| a.0.total_cmp(&b.0))
    }
}

fn radius_of(k: f64) -> f64 {
    if k == 0.0 {
        f64::INFINITY
    } else {
        1.0 / k
    }
}

fn accumulate(samples: &mut [CurvatureSample]) {
    let mut s = 0.0;
    for i in 0..samples.len() {
        if i > 0 {
            s += samples[i].contour.distance(samples[i - 1].contour);
        }
        samples[i].arc_length = s;
    }
}

/// Curvature along a cam or eccentric contour, one station per synthesised pitch point (in
/// disk-angle order).
///
/// # Tolerance
///
/// The curvature comes from the periodic C2 spline ρ(ψ) through the pitch points and the polar
/// formula of docs/conventions.md: Geometry; its error is O(h²) in the knot spacing (about 1e-6 relative at 0.05°
/// for smooth curves, see the tests).
pub fn disk_curvature(profile: &DiskProfile) -> ContourCurvature {
    let r = profile.roller_radius;
    let mut samples: Vec<CurvatureSample> = profile
        .samples
        .iter()
        .map(|s| {
            let k = profile.pitch.curvature_at(s.psi);
            let rho = radius_of(k);
            CurvatureSample {
                param: s.angle,
                arc_length: 0.0,
                contour: profile.contour_point(s.psi),
                // ψ runs counter-clockwise: the left normal points inward.
                normal: -profile.pitch.left_normal(s.psi),
                pitch_curvature: k,
                pitch_radius: rho,
                contour_radius: rho - r,
            }
        })
        .collect();
    accumulate(&mut samples);
    ContourCurvature {
        part: profile.which.name(),
        roller_radius: r,
        samples,
    }
}

/// Curvature along the working curve: the zero-lift arc (`arc_stations` stations over the span
/// the cycle uses, [`WorkingCurve::zero_lift_span`]) followed by the lift area (`lift_stations`
/// intervals of u over [0, 1]).
///
/// # Errors
///
/// A jam at one of the extreme positions that fix the arc's span.
pub fn working_curvature(
    wc: &WorkingCurve,
    layout: &Layout,
    arc_stations: usize,
    lift_stations: usize,
) -> Result<ContourCurvature, GeometryError> {
    let r = wc.roller_radius;
    let span = wc.zero_lift_span(layout)?;
    let mut samples = Vec::with_capacity(arc_stations + lift_stations + 1);
    let k_arc = 1.0 / wc.arc_pitch_radius;
    for k in 0..arc_stations {
        let off = -span * (1.0 - k as f64 / arc_stations as f64);
        let e = Vec2::from_angle(wc.transition_angle + wc.direction * off);
        samples.push(CurvatureSample {
            param: off,
            arc_length: 0.0,
            contour: wc.center + e * wc.arc_contour_radius(),
            normal: e,
            pitch_curvature: k_arc,
            pitch_radius: wc.arc_pitch_radius,
            contour_radius: wc.arc_pitch_radius - r,
        });
    }
    let n = lift_stations.max(1);
    for k in 0..=n {
        let u = k as f64 / n as f64;
        let k_p = wc.toward_center * wc.pitch.curvature(u);
        let rho = radius_of(k_p);
        samples.push(CurvatureSample {
            param: u,
            arc_length: 0.0,
            contour: wc.contour_point(u),
            normal: wc.pitch.left_normal(u) * (-wc.toward_center),
            pitch_curvature: k_p,
            pitch_radius: rho,
            contour_radius: rho - r,
        });
    }
    accumulate(&mut samples);
    Ok(ContourCurvature {
        part: "working curve",
        roller_radius: r,
        samples,
    })
}

/// The pressure angle between a contact normal and the direction the roller centre can move,
/// radians in [0, π/2] (either vector may have any length and sense).
pub fn pressure_angle(normal: Vec2, motion: Vec2) -> f64 {
    let c = normal.normalize().dot(motion.normalize()).abs();
    c.min(1.0).acos()
}

/// Pressure angle of a roller whose centre `roller` lies on a rotating disk's pitch curve
/// `pitch` (disk frame about `center`), the disk turned by `turn` radians counter-clockwise,
/// when the roller centre can move along `motion` (head frame).
pub fn disk_pressure_angle(
    pitch: &PolarCurve,
    center: Point,
    turn: f64,
    roller: Point,
    motion: Vec2,
) -> f64 {
    let psi = (roller - center).angle() - turn;
    let normal = pitch.deriv(psi).perp().rotate(turn);
    pressure_angle(normal, motion)
}

/// The pressure angles of one solved position, radians in [0, π/2].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PressureAngles {
    /// At the cam roller (P1), against the direction P1 can move with the eccentric held: the
    /// guide tangent for G = P1, the circle about P2 for G = P2, the circle about the lever's
    /// instantaneous centre for a gate roller.
    pub cam: f64,
    /// At the eccentric roller (P2), against the direction P2 can move with the cam held: the
    /// tangent of its circle about P1 for G = P1, the guide tangent for G = P2, the circle about
    /// the instantaneous centre for a gate roller.
    pub eccentric: f64,
    /// At the rocker roller (P3), against the tangent of its circle about the rocker pivot.
    pub rocker: f64,
}

/// Head-frame contact normal at a roller centre `roller` on a rotating disk's pitch curve.
fn disk_normal(pitch: &PolarCurve, center: Point, turn: f64, roller: Point) -> Vec2 {
    let psi = (roller - center).angle() - turn;
    pitch.deriv(psi).perp().rotate(turn)
}

/// Direction a lever point `x` can move when the lever keeps G on the guide (normal
/// `guide_normal` at `g`) and one roller `r` on its curve (normal `n` there): perpendicular to
/// the ray from the instantaneous centre, the meet of the two normal lines; a translation
/// across the normals when they are parallel.
fn motion_about_center(g: Point, guide_normal: Vec2, r: Point, n: Vec2, x: Point) -> Vec2 {
    let den = guide_normal.cross(n);
    if den.abs() <= 1e-12 * guide_normal.length() * n.length() {
        return guide_normal.perp();
    }
    let t = (r - g).cross(n) / den;
    let ic = g + guide_normal * t;
    (x - ic).perp()
}

/// The pressure angles of a state solved by [`Mechanism::solve`] at cam angle `theta` and phase
/// `phase` (radians).
pub fn pressure_angles(mech: &Mechanism, theta: f64, phase: f64, state: &State) -> PressureAngles {
    let l = &mech.layout;
    let n1 = disk_normal(
        &mech.cam,
        l.cam.center,
        l.cam.sense.sign() * theta,
        state.p1,
    );
    let n2 = match &mech.eccentric {
        Eccentric::Rotating(pitch) => disk_normal(
            pitch,
            l.eccentric.center,
            l.eccentric.sense.sign() * (theta + phase),
            state.p2,
        ),
        Eccentric::Static { offset, .. } => {
            let c = l.eccentric.center + offset.rotate(l.eccentric.sense.sign() * phase);
            state.p2 - c
        }
    };
    let (m1, m2) = match l.guided {
        Guided::CamRoller => (
            (state.p1 - l.guide.center).perp(),
            (state.p2 - state.p1).perp(),
        ),
        Guided::EccentricRoller => (
            (state.p1 - state.p2).perp(),
            (state.p2 - l.guide.center).perp(),
        ),
        Guided::Separate => {
            let g = state.pose.apply(l.guide_point);
            let gn = g - l.guide.center;
            (
                motion_about_center(g, gn, state.p2, n2, state.p1),
                motion_about_center(g, gn, state.p1, n1, state.p2),
            )
        }
    };
    let cam = pressure_angle(n1, m1);
    let eccentric = pressure_angle(n2, m2);
    let p3 = l.rocker_roller_at(state.contact.rot);
    let normal = match state.contact.u {
        Some(u) => state.pose.apply_vec(mech.working.pitch.deriv(u).perp()),
        None => p3 - state.pose.apply(mech.working.center),
    };
    let rocker = pressure_angle(normal, (p3 - l.rocker.pivot).perp());
    PressureAngles {
        cam,
        eccentric,
        rocker,
    }
}

/// The solved positions and pressure angles over one revolution at one phase.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// Phase, radians.
    pub phase: f64,
    /// Cam angles, radians, from 0 in equal steps.
    pub cam_angle: Vec<f64>,
    /// The solved positions.
    pub states: Vec<State>,
    /// The pressure angles.
    pub pressure: Vec<PressureAngles>,
}

/// Solves a revolution at `phase` with cam-angle step `step` (radians, dividing the revolution
/// into at least 36 steps), with continuation as [`Run::simulate`], and computes the pressure
/// angles at each position.
///
/// # Errors
///
/// A bad step ([`KinematicsError::Option`]) or a failed solve.
pub fn sweep(mech: &Mechanism, phase: f64, step: f64) -> Result<Sweep, KinematicsError> {
    let n_f = TAU / step;
    let n = n_f.round() as usize;
    if !(step > 0.0) || (n_f - n as f64).abs() > 1e-9 * n_f || n < 36 {
        return Err(KinematicsError::Option {
            field: "step",
            reason: format!(
                "{}° must divide 360° into at least 36 steps",
                step.to_degrees()
            ),
        });
    }
    let h = TAU / n as f64;
    let mut hint: Hint = mech.reference_hint();
    let mut out = Sweep {
        phase,
        cam_angle: Vec::with_capacity(n),
        states: Vec::with_capacity(n),
        pressure: Vec::with_capacity(n),
    };
    for i in 0..n {
        let theta = i as f64 * h;
        let s = mech.solve(theta, phase, &mut hint)?;
        out.pressure.push(pressure_angles(mech, theta, phase, &s));
        out.cam_angle.push(theta);
        out.states.push(s);
    }
    Ok(out)
}

/// The closing acceleration of a run: the largest acceleration from the maximum lift on until
/// the valve is closed again (the seating deceleration of the closing flank, the quantity of
/// the paper's Figure 13), mm/rad², with its cam angle in radians. The samples of the lifted
/// branch count and so does the branch's acceleration extrapolated to the seat
/// ([`crate::seat_acceleration`], at the last lifted sample's angle): the step the valve lands
/// with, which no sample needs to fall on. `None` when the valve does not open.
pub fn closing_acceleration(run: &Run) -> Option<(f64, f64)> {
    let n = run.lift.len();
    let (mut i_max, mut v_max) = (0, f64::NEG_INFINITY);
    for (i, &v) in run.lift.iter().enumerate() {
        if v > v_max {
            (i_max, v_max) = (i, v);
        }
    }
    if !(v_max > SEATED_LIFT) {
        return None;
    }
    let mut best: Option<(f64, f64)> = None;
    for k in 0..n {
        let i = (i_max + k) % n;
        if run.lift[i] <= SEATED_LIFT {
            // Seated: the branch's own samples before the seat, nearest first.
            let points: Vec<f64> = (1..=k.min(6)).map(|j| run.lift[(i + n - j) % n]).collect();
            if points.len() >= 3 {
                let a = crate::seat_acceleration(&points, TAU / n as f64);
                if best.is_none_or(|b| a > b.0) {
                    best = Some((a, run.cam_angle[(i + n - 1) % n]));
                }
            }
            break;
        }
        let a = run.acceleration[i];
        if best.is_none_or(|b| a > b.0) {
            best = Some((a, run.cam_angle[i]));
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use hvvt_geometry::{Ends, SplineCurve};
    use hvvt_synthesis::{PitchSample, Sense, Which};
    use std::f64::consts::{FRAC_PI_2, PI};

    /// 4-5-6-7 rise over `beta`, lift `h`: s, s′, s″ in θ.
    fn rise4567(theta: f64, beta: f64, h: f64) -> (f64, f64, f64) {
        let u = theta / beta;
        let s = 35.0 * u.powi(4) - 84.0 * u.powi(5) + 70.0 * u.powi(6) - 20.0 * u.powi(7);
        let d1 = 140.0 * u.powi(3) - 420.0 * u.powi(4) + 420.0 * u.powi(5) - 140.0 * u.powi(6);
        let d2 = 420.0 * u.powi(2) - 1680.0 * u.powi(3) + 2100.0 * u.powi(4) - 840.0 * u.powi(5);
        (h * s, h * d1 / beta, h * d2 / (beta * beta))
    }

    /// Lift of a radial cam: 4-5-6-7 rise over 100°, dwell 40°, fall over 100°, base dwell.
    fn cam_lift(theta: f64) -> (f64, f64, f64) {
        let t = theta.rem_euclid(TAU);
        let (b, h) = (100f64.to_radians(), 8.0);
        let top = 140f64.to_radians();
        if t < b {
            rise4567(t, b, h)
        } else if t < top {
            (h, 0.0, 0.0)
        } else if t < top + b {
            let (s, d1, d2) = rise4567(top + b - t, b, h);
            (s, -d1, d2)
        } else {
            (0.0, 0.0, 0.0)
        }
    }

    /// A radial translating roller follower along +y through the cam centre, cam turning
    /// counter-clockwise by θ: the pitch point in the cam frame has polar angle π/2 − θ and
    /// radius R + s(θ), so ρ(ψ) = R + s(π/2 − ψ).
    fn radial_cam(base_pitch: f64, n: usize) -> PolarCurve {
        let ang: Vec<f64> = (0..n).map(|i| i as f64 * TAU / n as f64).collect();
        let r: Vec<f64> = ang
            .iter()
            .map(|&p| base_pitch + cam_lift(FRAC_PI_2 - p).0)
            .collect();
        PolarCurve::new(&ang, &r).unwrap()
    }

    fn profile_of(pitch: PolarCurve, roller: f64, angles: &[f64]) -> DiskProfile {
        let samples = angles
            .iter()
            .map(|&a| PitchSample {
                angle: a,
                lift: 0.0,
                psi: a,
                rho: pitch.radius(a).v,
            })
            .collect();
        DiskProfile {
            which: Which::Cam,
            pitch,
            roller_radius: roller,
            sense: Sense::Ccw,
            samples,
            min_convex_pitch_radius: (0.0, 0.0),
            undercut: Vec::new(),
        }
    }

    #[test]
    fn circle_curvature_is_exact() {
        let n = 360;
        let ang: Vec<f64> = (0..n).map(|i| i as f64 * TAU / n as f64).collect();
        let pitch = PolarCurve::new(&ang, &vec![30.0; n]).unwrap();
        let c = disk_curvature(&profile_of(pitch, 8.0, &ang));
        for s in &c.samples {
            assert!((s.pitch_radius - 30.0).abs() < 1e-12 * 30.0);
            assert!((s.contour_radius - 22.0).abs() < 1e-12 * 22.0);
            assert!((s.contour.to_vec2().length() - 22.0).abs() < 1e-12);
            assert!((s.normal.dot(s.contour.to_vec2().normalize()) - 1.0).abs() < 1e-12);
        }
        let total = c.samples.last().unwrap().arc_length;
        // The sum of n − 1 chords of the contour circle.
        let exact = (n - 1) as f64 * 2.0 * 22.0 * (PI / n as f64).sin();
        assert!((total - exact).abs() < 1e-9, "{total} vs {exact}");
        assert!(c.min_concave_contour_radius().is_none());
        assert!((c.min_convex_pitch_radius().unwrap().0 - 30.0).abs() < 1e-12);
    }

    #[test]
    fn ellipse_curvature_matches_closed_form() {
        let (a, b) = (24.0, 17.0);
        let n = 7200;
        let ang: Vec<f64> = (0..n).map(|i| i as f64 * TAU / n as f64).collect();
        let r: Vec<f64> = ang
            .iter()
            .map(|&p| a * b / ((b * p.cos()).powi(2) + (a * p.sin()).powi(2)).sqrt())
            .collect();
        let pitch = PolarCurve::new(&ang, &r).unwrap();
        let probe: Vec<f64> = (0..97).map(|k| 0.031 + k as f64 * 0.0647).collect();
        let c = disk_curvature(&profile_of(pitch.clone(), 5.0, &probe));
        for (s, &psi) in c.samples.iter().zip(&probe) {
            let p = pitch.point(psi);
            // x²/a² + y²/b² = 1: ρ = (b²x²/a² + a²y²/b²)^{3/2} / (ab).
            let exact =
                ((b * b * p.x * p.x / (a * a)) + (a * a * p.y * p.y / (b * b))).powf(1.5) / (a * b);
            assert!(
                ((s.pitch_radius - exact) / exact).abs() < 1e-6,
                "ψ {psi}: {} vs {exact}",
                s.pitch_radius
            );
            assert!((s.contour_radius - (exact - 5.0)).abs() < 1e-6 * exact);
        }
    }

    #[test]
    fn radial_roller_cam_curvature_matches_closed_form() {
        let base = 24.0;
        let pitch = radial_cam(base, 14400);
        let probe: Vec<f64> = (0..180).map(|k| 0.017 + k as f64 * TAU / 180.0).collect();
        let c = disk_curvature(&profile_of(pitch, 8.0, &probe));
        for (s, &psi) in c.samples.iter().zip(&probe) {
            // r(ψ) = R + s(π/2 − ψ): r′ = −s′, r″ = s″.
            let (l, d1, d2) = cam_lift(FRAC_PI_2 - psi);
            let r = base + l;
            let (r1, r2) = (-d1, d2);
            let k = (r * r + 2.0 * r1 * r1 - r * r2) / (r * r + r1 * r1).powf(1.5);
            let exact = 1.0 / k;
            assert!(
                ((s.pitch_radius - exact) / exact).abs() < 1e-6,
                "ψ {psi}: {} vs {exact}",
                s.pitch_radius
            );
        }
    }

    #[test]
    fn working_curve_circle_curvature_and_offset() {
        // A lift area that is an arc of radius 30 about (5, −2), the lever material on the
        // centre's side: convex, contour radius 30 − 8.
        let (cx, cy, r) = (5.0, -2.0, 30.0);
        let ts: Vec<f64> = (0..=1400).map(|k| -0.2 + k as f64 * 0.001).collect();
        let pts: Vec<Point> = ts
            .iter()
            .map(|&t| Point::new(cx + r * t.cos(), cy + r * t.sin()))
            .collect();
        let pitch = SplineCurve::new(&ts, &pts, Ends::Natural).unwrap();
        // Counter-clockwise circle: the left normal points to the centre.
        for t in [0.05, 0.3, 0.77, 0.99] {
            let k = pitch.curvature(t);
            assert!((1.0 / k - r).abs() < 1e-6 * r, "{k}");
            let c = pitch.offset_point(t, 8.0);
            assert!((c.distance(Point::new(cx, cy)) - 22.0).abs() < 1e-9);
            assert!((1.0 / pitch.offset_curvature(t, 8.0) - 22.0).abs() < 1e-6 * 22.0);
        }
    }

    #[test]
    fn translating_roller_follower_pressure_angle() {
        // tan α = s′ / (R_b + s) for a radial (zero-offset) translating roller follower.
        let base = 24.0;
        let pitch = radial_cam(base, 7200);
        let mut worst: f64 = 0.0;
        for k in 0..360 {
            let theta = k as f64 * TAU / 360.0 + 0.003;
            let (s, d1, _) = cam_lift(theta);
            let roller = Point::new(0.0, base + s);
            let got =
                disk_pressure_angle(&pitch, Point::ORIGIN, theta, roller, Vec2::new(0.0, 1.0));
            let exact = (d1 / (base + s)).atan().abs();
            assert!((got - exact).abs() < 1e-7, "θ {theta}: {got} vs {exact}");
            worst = worst.max(exact);
        }
        assert!(worst > 10f64.to_radians(), "the test must see real angles");
    }

    #[test]
    fn pivoting_roller_follower_on_eccentric_circle() {
        // A circular (eccentric) cam of pitch radius Rp whose centre sits e from the shaft; a
        // roller follower arm of length L about the pivot A. This is the equivalent four-bar
        // linkage of the textbooks: the pressure angle is 90° − the transmission angle γ at the
        // roller, cos γ = (L² + Rp² − |A O′|²) / (2 L Rp), O′ the circle centre.
        let (rp, e, l) = (25.0, 6.0, 40.0);
        let a = Point::new(45.0, 20.0);
        let n = 7200;
        let ang: Vec<f64> = (0..n).map(|i| i as f64 * TAU / n as f64).collect();
        // Circle of radius rp about (e, 0): r(ψ) = e cosψ + √(rp² − e² sin²ψ).
        let r: Vec<f64> = ang
            .iter()
            .map(|&p| e * p.cos() + (rp * rp - (e * p.sin()).powi(2)).sqrt())
            .collect();
        let pitch = PolarCurve::new(&ang, &r).unwrap();
        for k in 0..72 {
            let theta = k as f64 * TAU / 72.0 + 0.01;
            let o = Point::new(e * theta.cos(), e * theta.sin());
            let meet = hvvt_geometry::Circle::new(a, l)
                .intersect(&hvvt_geometry::Circle::new(o, rp))
                .unwrap();
            let p = meet.left;
            let got = disk_pressure_angle(&pitch, Point::ORIGIN, theta, p, (p - a).perp());
            let d = a.distance(o);
            let gamma = ((l * l + rp * rp - d * d) / (2.0 * l * rp)).acos();
            let exact = (FRAC_PI_2 - gamma).abs();
            assert!((got - exact).abs() < 1e-7, "θ {theta}: {got} vs {exact}");
        }
    }

    #[test]
    fn pressure_angle_is_unsigned_and_bounded() {
        let n = Vec2::new(1.0, 0.0);
        assert!(pressure_angle(n, Vec2::new(1.0, 0.0)).abs() < 1e-15);
        assert!((pressure_angle(n, Vec2::new(-3.0, 0.0))).abs() < 1e-15);
        assert!((pressure_angle(n, Vec2::new(0.0, 2.0)) - FRAC_PI_2).abs() < 1e-15);
        assert!((pressure_angle(n, Vec2::new(1.0, -1.0)) - PI / 4.0).abs() < 1e-15);
    }
}
