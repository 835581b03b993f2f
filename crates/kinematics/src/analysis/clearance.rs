//! Clearance between a rotating disk and a moving part body (the lever or the rocker), over
//! the solved positions of a sweep, with parry2d's distance query (the f64 build, `parry2d-f64`).
//!
//! Shapes: the disk contour is the closed polygon through the points the caller gives (the
//! synthesis samples, in the disk frame about the shaft centre); a body outline is a closed
//! polygon in the head frame of the reference configuration (which is the lever frame, and the
//! rocker's frame). parry2d's polylines are hollow, so a body wholly inside the disk (or the
//! disk inside the body) is found by a point-in-polygon test and reported as an overlap.
//!
//! Sign convention: [`Clearance::distance`] is the smallest distance between the two outlines,
//! ≥ 0, in mm; it is 0 with `overlap = true` where the body and the disk overlap.

use super::Sweep;
use crate::{Eccentric, Mechanism, State};
use hvvt_geometry::{Point, Rigid};
use parry2d_f64::math::{Isometry, Point as PPoint, Vector};
use parry2d_f64::query;
use parry2d_f64::shape::Polyline;

/// Which moving body an outline belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Body {
    /// The intermediate lever: outline in the lever frame, moved by the lever pose.
    Lever,
    /// The rocker (roller finger follower): outline turned about the rocker pivot.
    Rocker,
}

/// Which disk.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Disk {
    /// The camshaft's disk, turned by `sense · θ`.
    Cam,
    /// The eccentric shaft's disk, turned by `sense · (θ + φ)` (a rotating eccentric only).
    Eccentric,
}

/// The closest approach of a disk and a body over the sweeps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clearance {
    /// Smallest outline-to-outline distance, mm (0 where they overlap).
    pub distance: f64,
    /// Whether the body and the disk overlap somewhere.
    pub overlap: bool,
    /// Cam angle of the closest approach, radians.
    pub cam_angle: f64,
    /// Phase of the closest approach, radians.
    pub phase: f64,
}

/// A closed polygon as a parry2d polyline, and its vertices for the containment test.
struct Outline {
    line: Polyline,
    points: Vec<Point>,
}

impl Outline {
    fn new(points: &[Point]) -> Outline {
        let n = points.len() as u32;
        let vertices = points.iter().map(|p| PPoint::new(p.x, p.y)).collect();
        let indices = (0..n).map(|i| [i, (i + 1) % n]).collect();
        Outline {
            line: Polyline::new(vertices, Some(indices)),
            points: points.to_vec(),
        }
    }
}

/// Whether `p` lies inside the closed polygon `poly` (crossing number).
fn inside(poly: &[Point], p: Point) -> bool {
    let mut odd = false;
    let mut j = poly.len() - 1;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[j]);
        if (a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x {
            odd = !odd;
        }
        j = i;
    }
    odd
}

fn iso(m: Rigid) -> Isometry<f64> {
    Isometry::new(Vector::new(m.trans.x, m.trans.y), m.rot.angle())
}

/// The pose of the disk (disk frame → head frame) at cam angle `theta` and phase `phase`, or
/// `None` for a static eccentric (not a rotating disk).
fn disk_pose(mech: &Mechanism, disk: Disk, theta: f64, phase: f64) -> Option<Rigid> {
    let l = &mech.layout;
    match disk {
        Disk::Cam => Some(Rigid::carrying(
            Point::new(0.0, 0.0),
            l.cam.center,
            hvvt_geometry::Rot::new(l.cam.sense.sign() * theta),
        )),
        Disk::Eccentric => match mech.eccentric {
            Eccentric::Rotating(_) => Some(Rigid::carrying(
                Point::new(0.0, 0.0),
                l.eccentric.center,
                hvvt_geometry::Rot::new(l.eccentric.sense.sign() * (theta + phase)),
            )),
            Eccentric::Static { .. } => None,
        },
    }
}

fn body_pose(mech: &Mechanism, body: Body, state: &State) -> Rigid {
    match body {
        Body::Lever => state.pose,
        Body::Rocker => Rigid::rotation_about(mech.layout.rocker.pivot, state.contact.rot.angle()),
    }
}

/// The closest approach of `disk` (its contour given as points in the disk frame, closed) and
/// `body` (its outline in the reference configuration, closed) over every solved position of
/// `sweeps`. `None` when there is nothing to check: no sweep, fewer than three points on
/// either outline, or a static eccentric.
///
/// # Tolerance
///
/// Exact for the two polygons (parry2d's distance between segments). Against the real
/// contour the polygon's chord error enters once, ρ·Δψ²/8 for a contour of radius ρ sampled
/// every Δψ (the check samples every 0.5°: below 4 · 10⁻⁴ mm for ρ ≤ 40 mm). Positions: a
/// coarse pass every 1° of cam finds the closest approach of each sweep, which is then refined
/// at every sweep position within ±2° of it. A second, separate near-miss more than 2° away
/// whose gap is within the contour's travel over 1° (about 0.4 mm at 24 mm radius) of the
/// coarse minimum can be missed; keep the limit that much above the smallest gap you accept.
pub fn clearance(
    mech: &Mechanism,
    disk: Disk,
    disk_contour: &[Point],
    body: Body,
    outline: &[Point],
    sweeps: &[Sweep],
) -> Option<Clearance> {
    if disk_contour.len() < 3 || outline.len() < 3 {
        return None;
    }
    let d = Outline::new(disk_contour);
    let b = Outline::new(outline);
    let at = |sweep: &Sweep, k: usize| -> Option<Clearance> {
        let (theta, state) = (sweep.cam_angle[k], &sweep.states[k]);
        let dp = disk_pose(mech, disk, theta, sweep.phase)?;
        let bp = body_pose(mech, body, state);
        // Containment: a body vertex in the disk, or a disk vertex in the body (each in the
        // other's frame).
        let in_disk = dp.inverse().apply(bp.apply(b.points[0]));
        let in_body = bp.inverse().apply(dp.apply(d.points[0]));
        let contained = inside(&d.points, in_disk) || inside(&b.points, in_body);
        let dist = if contained {
            0.0
        } else {
            query::distance(&iso(dp), &d.line, &iso(bp), &b.line).unwrap_or(f64::NAN)
        };
        Some(Clearance {
            distance: dist,
            overlap: contained || dist <= 0.0,
            cam_angle: theta,
            phase: sweep.phase,
        })
    };
    let better = |c: &Clearance, x: &Option<Clearance>| {
        x.is_none_or(|x| c.distance < x.distance || c.distance.is_nan())
    };
    let mut best: Option<Clearance> = None;
    for sweep in sweeps {
        let n = sweep.states.len();
        if n == 0 {
            continue;
        }
        // Coarse pass every `stride` positions (1° of cam), then every position within two
        // strides of this sweep's coarse minimum.
        let step = sweep
            .cam_angle
            .get(1)
            .map_or(1.0, |a| a - sweep.cam_angle[0]);
        let stride = ((COARSE_STEP / step).round() as usize).clamp(1, n);
        let (mut k0, mut local) = (0, None);
        for k in (0..n).step_by(stride) {
            let c = at(sweep, k)?;
            if better(&c, &local) {
                (k0, local) = (k, Some(c));
            }
        }
        for j in 1..=2 * stride {
            for k in [(k0 + j) % n, (k0 + n - j % n) % n] {
                let c = at(sweep, k)?;
                if better(&c, &local) {
                    local = Some(c);
                }
            }
        }
        if let Some(c) = local {
            if better(&c, &best) {
                best = Some(c);
            }
        }
    }
    best
}

/// Cam-angle step of the coarse pass, radians (1°).
const COARSE_STEP: f64 = std::f64::consts::PI / 180.0;

#[cfg(test)]
mod tests {
    use super::*;

    fn square(cx: f64, cy: f64, h: f64) -> Vec<Point> {
        vec![
            Point::new(cx - h, cy - h),
            Point::new(cx + h, cy - h),
            Point::new(cx + h, cy + h),
            Point::new(cx - h, cy + h),
        ]
    }

    #[test]
    fn crossing_number_inside_and_outside() {
        let s = square(0.0, 0.0, 1.0);
        assert!(inside(&s, Point::new(0.2, -0.3)));
        assert!(!inside(&s, Point::new(1.2, 0.0)));
        assert!(!inside(&s, Point::new(0.0, -1.5)));
    }

    #[test]
    fn parry_distance_between_squares_is_the_gap() {
        // Two unit squares 3 apart (centres), turned 90° (which maps each onto itself): gap 1.
        let a = Outline::new(&square(0.0, 0.0, 1.0));
        let b = Outline::new(&square(0.0, 0.0, 1.0));
        let ia = Isometry::new(Vector::new(0.0, 0.0), 0.0);
        let ib = Isometry::new(Vector::new(3.0, 0.0), std::f64::consts::FRAC_PI_2);
        let d = query::distance(&ia, &a.line, &ib, &b.line).unwrap();
        assert!((d - 1.0).abs() < 1e-12, "{d}");
    }
}
