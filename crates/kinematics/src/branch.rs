//! The branch a position is assembled in, and the solve that keeps to it.
//!
//! Each roller axle is the meet of two curves, and two curves meet in two (or more) points.
//! The synthesis takes, for every meet, the point on the side of the line of centres that the
//! reference configuration has (docs/layouts.md); a gate-roller lever keeps the sign of its
//! 3 × 3 constraint Jacobian (its assembly mode). The forward solve starts each Newton
//! iteration from the previous position, which finds that branch as long as the hint is
//! close, but a poor hint (the first position of a run at a phase far from the reference, a
//! jump in the input) can converge on the other meet: a lever assembled the other way round,
//! whose valve lift is wrong with nothing to show for it. [`Mechanism::solve`] therefore checks
//! every position against the reference branch, and when a meet is on the other side, or a
//! Newton solve does not converge, solves again here the slow way — every meet of the curves
//! bracketed around the pitch curve and the one on the reference side taken (G = P1, G = P2),
//! or the gate-roller pose continued from the reference configuration in small steps — and
//! refuses only when that fails too.

use crate::{Eccentric, Hint, KinematicsError, Mechanism};
use hvvt_geometry::{roots, GeometryError, Point, PolarCurve, Rigid, Vec2};
use hvvt_synthesis::Guided;

/// Samples of the bracketing scan around a pitch curve (0.5° apart): far closer than two meets
/// of a roller-sized circle with a pitch curve can lie.
const SCAN: usize = 720;

/// Largest step, rad, of the gate-roller continuation from the reference configuration.
const GATE_STEP: f64 = 0.25 * std::f64::consts::PI / 180.0;

/// Why a position off the reference branch is refused.
const OFF_BRANCH: &str = "no meet on the side of the line of centres the reference \
configuration has: the lever would have to fold through a dead point (the two meets merge) to \
get there";

impl Mechanism {
    /// The centre of the circle (or the shaft centre of the pitch curve) P2 rides on at
    /// `phase`, and in the reference configuration.
    fn eccentric_centers(&self, phase: f64) -> (Point, Point) {
        let l = &self.layout;
        match &self.eccentric {
            Eccentric::Static { offset, .. } => (
                l.eccentric.center + offset.rotate(l.eccentric.sense.sign() * phase),
                l.eccentric.center + *offset,
            ),
            Eccentric::Rotating(_) => (l.eccentric.center, l.eccentric.center),
        }
    }

    /// The sides of the two meets of a position, each paired with its reference value and the
    /// stage it belongs to (the side of the line of centres, as the synthesis takes it).
    fn sides(&self, phase: f64, p1: Point, p2: Point) -> [(f64, f64, &'static str); 2] {
        let l = &self.layout;
        let (c, og) = (l.cam.center, l.guide.center);
        let (e, e0) = self.eccentric_centers(phase);
        match l.guided {
            Guided::EccentricRoller => [
                (
                    (og - e).cross(p2 - e),
                    (og - e0).cross(l.p2 - e0),
                    "eccentric roller on the guide",
                ),
                (
                    (c - p2).cross(p1 - p2),
                    (c - l.p2).cross(l.p1 - l.p2),
                    "cam roller",
                ),
            ],
            _ => [
                (
                    (og - c).cross(p1 - c),
                    (og - c).cross(l.p1 - c),
                    "cam roller on the guide",
                ),
                (
                    (e - p1).cross(p2 - p1),
                    (e0 - l.p1).cross(l.p2 - l.p1),
                    "eccentric roller",
                ),
            ],
        }
    }

    /// The outward normal of the curve P2 rides on at `p2`: the pitch curve's gradient for a
    /// rotating eccentric (turned by `turn_e`), the radius of the static circle otherwise.
    fn eccentric_normal(&self, phase: f64, turn_e: f64, p2: Point) -> Vec2 {
        match &self.eccentric {
            Eccentric::Rotating(pitch) => {
                pitch_normal(pitch, self.layout.eccentric.center, turn_e, p2)
            }
            Eccentric::Static { .. } => (p2 - self.eccentric_centers(phase).0).normalize(),
        }
    }

    /// The sign of the gate-roller lever's constraint Jacobian at the pose carrying the
    /// reference P1, P2 to `p1`, `p2` (rows: the guide, the cam, the eccentric; columns: x, y,
    /// the turn), and in the reference configuration (radial normals on the base circles).
    fn gate_assembly(&self, theta: f64, phase: f64, p1: Point, p2: Point) -> (f64, f64) {
        let l = &self.layout;
        let pose = l.lever_pose(p1, p2);
        let turn_c = l.cam.sense.sign() * theta;
        let turn_e = l.eccentric.sense.sign() * (theta + phase);
        let g = pose.apply(l.guide_point);
        let normals = [
            (g - l.guide.center).normalize(),
            pitch_normal(&self.cam, l.cam.center, turn_c, p1),
            self.eccentric_normal(phase, turn_e, p2),
        ];
        let here = det3(&pose, [l.guide_point, l.p1, l.p2], normals);
        let e0 = self.eccentric_centers(0.0).1;
        let reference = det3(
            &Rigid::IDENTITY,
            [l.guide_point, l.p1, l.p2],
            [
                (l.guide_point - l.guide.center).normalize(),
                (l.p1 - l.cam.center).normalize(),
                (l.p2 - e0).normalize(),
            ],
        );
        (here, reference)
    }

    /// The stage of the first meet of a position that lies off the reference branch, `None`
    /// when the position is on it. A side within rounding of the line of centres (a dead
    /// point) counts as on the branch: the solve there is as good as either.
    #[inline]
    pub(crate) fn off_branch(
        &self,
        theta: f64,
        phase: f64,
        p1: Point,
        p2: Point,
    ) -> Option<&'static str> {
        if self.layout.guided == Guided::Separate {
            let (here, reference) = self.gate_assembly(theta, phase, p1, p2);
            return (here * reference < 0.0).then_some("lever pose on the gate");
        }
        self.sides(phase, p1, p2)
            .into_iter()
            .find(|(s, s0, _)| s * s0 < 0.0)
            .map(|(_, _, stage)| stage)
    }

    /// The slow solve of a position whose fast solve failed or came out on the other branch:
    /// `first` is what the fast solve gave. Updates `hint` on success.
    ///
    /// # Errors
    ///
    /// The fast solve's error when the slow one fails too; a position on the other branch with
    /// no meet on the reference side, named by its stage.
    pub(crate) fn rollers_on_branch(
        &self,
        theta: f64,
        phase: f64,
        hint: &mut Hint,
        first: Result<(Point, Point), KinematicsError>,
        err: &impl Fn(&'static str, GeometryError) -> KinematicsError,
    ) -> Result<(Point, Point), KinematicsError> {
        let slow = match self.layout.guided {
            Guided::Separate => self.gate_from_reference(theta, phase),
            _ => self.meets_on_branch(theta, phase, hint),
        };
        match (slow, first) {
            (Some((p1, p2)), _) => {
                let l = &self.layout;
                hint.cam = (p1 - l.cam.center).angle();
                hint.eccentric = (p2 - l.eccentric.center).angle();
                Ok((p1, p2))
            }
            (None, Err(e)) => Err(e),
            (None, Ok((p1, p2))) => {
                let stage = self.off_branch(theta, phase, p1, p2).unwrap_or("rollers");
                Err(err(stage, GeometryError::InvalidArgument(OFF_BRANCH)))
            }
        }
    }

    /// G = P1 or G = P2: both meets bracketed on the reference side, the one nearest the hint.
    fn meets_on_branch(&self, theta: f64, phase: f64, hint: &Hint) -> Option<(Point, Point)> {
        let l = &self.layout;
        let turn_c = l.cam.sense.sign() * theta;
        let turn_e = l.eccentric.sense.sign() * (theta + phase);
        let (c, og, ec) = (l.cam.center, l.guide.center, l.eccentric.center);
        let (e, e0) = self.eccentric_centers(phase);
        let d12 = l.axle_distance();
        // P2 on the eccentric at distance `r` from `about`, on the side `s0` of `line`.
        let on_ecc = |about: Point, r: f64, s0: f64, hint: f64| -> Option<Point> {
            match &self.eccentric {
                Eccentric::Rotating(pitch) => {
                    meet_on_side(pitch, ec, turn_e, about, r, hint, |p| {
                        let s = if l.guided == Guided::EccentricRoller {
                            (og - ec).cross(p - ec)
                        } else {
                            (ec - about).cross(p - about)
                        };
                        s * s0 >= 0.0
                    })
                }
                Eccentric::Static { pitch_radius, .. } => {
                    let m = hvvt_geometry::Circle::new(e, *pitch_radius)
                        .intersect(&hvvt_geometry::Circle::new(about, r))
                        .ok()?;
                    let s = |p: Point| {
                        if l.guided == Guided::EccentricRoller {
                            (og - e).cross(p - e)
                        } else {
                            (e - about).cross(p - about)
                        }
                    };
                    [m.left, m.right].into_iter().find(|&p| s(p) * s0 >= 0.0)
                }
            }
        };
        if l.guided == Guided::EccentricRoller {
            let s2 = (og - e0).cross(l.p2 - e0);
            let p2 = on_ecc(og, l.guide.radius, s2, hint.eccentric)?;
            let s1 = (c - l.p2).cross(l.p1 - l.p2);
            let p1 = meet_on_side(&self.cam, c, turn_c, p2, d12, hint.cam, |p| {
                (c - p2).cross(p - p2) * s1 >= 0.0
            })?;
            Some((p1, p2))
        } else {
            let s1 = (og - c).cross(l.p1 - c);
            let p1 = meet_on_side(&self.cam, c, turn_c, og, l.guide.radius, hint.cam, |p| {
                (og - c).cross(p - c) * s1 >= 0.0
            })?;
            let s2 = (e0 - l.p1).cross(l.p2 - l.p1);
            let p2 = on_ecc(p1, d12, s2, hint.eccentric)?;
            Some((p1, p2))
        }
    }

    /// The gate-roller position continued from the reference configuration: the phase (or
    /// control angle) from 0 with the cam at 0, then the cam angle, in steps of at most
    /// [`GATE_STEP`], each Newton solve started from the last and kept on the reference
    /// assembly.
    fn gate_from_reference(&self, theta: f64, phase: f64) -> Option<(Point, Point)> {
        let mut hint = self.reference_hint();
        let path = |n: usize, k: usize, to: f64| to * k as f64 / n as f64;
        let n_phase = ((phase.abs() / GATE_STEP).ceil() as usize).max(1);
        let n_cam = ((theta.abs() / GATE_STEP).ceil() as usize).max(1);
        let err = |_: &'static str, e: GeometryError| KinematicsError::Geometry {
            what: "gate continuation",
            source: e,
        };
        let mut last = None;
        let steps = (0..=n_phase)
            .map(|k| (0.0, path(n_phase, k, phase)))
            .chain((1..=n_cam).map(|k| (path(n_cam, k, theta), phase)));
        for (t, f) in steps {
            let (p1, p2) = self.rollers_gate(t, f, &mut hint, &err).ok()?;
            if self.off_branch(t, f, p1, p2).is_some() {
                return None;
            }
            last = Some((p1, p2));
        }
        last
    }
}

/// The outward normal at `p` of the pitch curve `pitch` turned by `turn` about `center`: the
/// gradient of |q| − ρ(ψ), q = p − centre.
fn pitch_normal(pitch: &PolarCurve, center: Point, turn: f64, p: Point) -> Vec2 {
    let q = p - center;
    let len2 = q.length_squared();
    let (_, dr) = pitch.radius_d1(q.angle() - turn);
    q * (1.0 / len2.sqrt()) - q.perp() * (dr / len2)
}

/// The determinant of the gate-roller Jacobian: rows (n.x, n.y, n · (R·p₀)⊥) for the lever
/// points `points` under `pose` and their constraint normals.
fn det3(pose: &Rigid, points: [Point; 3], normals: [Vec2; 3]) -> f64 {
    let rows: Vec<[f64; 3]> = points
        .iter()
        .zip(normals)
        .map(|(p0, n)| [n.x, n.y, n.dot(pose.rot.apply(p0.to_vec2()).perp())])
        .collect();
    let [a, b, c] = [rows[0], rows[1], rows[2]];
    a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
        + a[2] * (b[0] * c[1] - b[1] * c[0])
}

/// Every meet of the pitch curve `pitch` (turned by `turn` about `center`) with the circle of
/// radius `radius` about `about`, bracketed over the whole curve at [`SCAN`] samples and
/// refined to 1e-12 mm; of those that `keep` accepts, the one whose head-frame polar angle
/// about `center` lies nearest `hint`.
fn meet_on_side(
    pitch: &PolarCurve,
    center: Point,
    turn: f64,
    about: Point,
    radius: f64,
    hint: f64,
    keep: impl Fn(Point) -> bool,
) -> Option<Point> {
    let at = |psi: f64| center + Vec2::from_angle(psi + turn) * pitch.radius_d1(psi).0;
    let f = crate::pitch_meet(pitch, center, turn, about, radius);
    let tau = std::f64::consts::TAU;
    let mut best: Option<(f64, Point)> = None;
    let (mut a, mut fa) = (0.0, f(0.0).0);
    for k in 1..=SCAN {
        let b = tau * k as f64 / SCAN as f64;
        let fb = f(b).0;
        if fa.signum() != fb.signum() {
            if let Ok(r) = roots::bracketed(f, a, b, 1e-15, 2.0 * radius * 1e-12, 100) {
                let p = at(r.x);
                let gap = hvvt_geometry::wrap_angle(r.x + turn - hint).abs();
                if keep(p) && best.is_none_or(|(g, _)| gap < g) {
                    best = Some((gap, p));
                }
            }
        }
        (a, fa) = (b, fb);
    }
    best.map(|(_, p)| p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::loads::tests::univalve_design;

    /// The gate-roller lever (VALVETRONIC-type, G = (22, 43)) at control angle 60°: from a poor
    /// hint the plain Newton solve of the pose fails or lands off the reference assembly; the
    /// solve retries by continuation from the reference and gives the position a run reaches
    /// by small steps.
    #[test]
    fn a_gate_pose_from_a_poor_hint_is_retried_not_refused() {
        let m = Mechanism::from_design(&univalve_design(Some(Point::new(22.0, 43.0))));
        let (theta, gamma) = (95f64.to_radians(), 60f64.to_radians());
        let truth = m.gate_from_reference(theta, gamma).expect("continued");
        let err = |_: &'static str, e: GeometryError| KinematicsError::Geometry {
            what: "test",
            source: e,
        };
        let mut fails = 0;
        for turn in [2.0, 2.5, 3.0, -2.5] {
            let poor = Hint {
                cam: (truth.0 - m.layout.cam.center).angle() + turn,
                ..m.reference_hint()
            };
            let mut h = poor;
            let fast = m.rollers_gate(theta, gamma, &mut h, &err);
            let off = match fast {
                Ok((p1, p2)) => {
                    p1.distance(truth.0) > 1e-6 || m.off_branch(theta, gamma, p1, p2).is_some()
                }
                Err(_) => true,
            };
            fails += usize::from(off);
            let mut h = poor;
            let s = m.solve(theta, gamma, &mut h).expect("retried");
            assert!(s.p1.distance(truth.0) < 1e-9 && s.p2.distance(truth.1) < 1e-9);
        }
        assert!(
            fails > 0,
            "no poor hint made the plain solve fail: the test shows nothing"
        );
        // From the previous position (a run's hint) the plain solve converges at once.
        let mut h = Hint {
            cam: (truth.0 - m.layout.cam.center).angle(),
            eccentric: (truth.1 - m.layout.eccentric.center).angle(),
            u: 0.0,
        };
        let (p1, _) = m
            .rollers_gate(theta, gamma, &mut h, &err)
            .expect("from the last pose");
        assert!(p1.distance(truth.0) < 1e-9);
    }
}
