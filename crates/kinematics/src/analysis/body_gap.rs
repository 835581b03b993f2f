//! Clearance of the lever's drawn body (an outline of lines and arcs in the lever frame,
//! `hvvt_synthesis::lever_body`) from a circle that moves in the head frame — the rocker roller
//! or a shaft — over the solved positions of a sweep. Exact: the circle's centre is taken into
//! the lever frame at every position and measured against each line and arc.

use super::{Clearance, Sweep};
use crate::{Mechanism, State};
use hvvt_geometry::arcfit::Segment;
use hvvt_geometry::Point;

/// A circle the body must keep clear of.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Obstacle {
    /// The rocker roller (centre turned with the rocker about its pivot).
    RockerRoller,
    /// A fixed circle of the head frame (a shaft): centre, radius mm.
    Fixed(Point, f64),
}

fn circle(mech: &Mechanism, o: Obstacle, s: &State) -> (Point, f64) {
    let r = &mech.layout.rocker;
    match o {
        Obstacle::RockerRoller => (
            hvvt_geometry::Rigid::rotation_about(r.pivot, s.contact.rot.angle())
                .apply(r.roller_center),
            r.roller_radius,
        ),
        Obstacle::Fixed(c, rad) => (c, rad),
    }
}

/// Whether `x` lies inside the closed polygon `p` (crossing number).
fn inside(p: &[Point], x: Point) -> bool {
    let mut odd = false;
    let mut j = p.len().wrapping_sub(1);
    for i in 0..p.len() {
        let (a, b) = (p[i], p[j]);
        if (a.y > x.y) != (b.y > x.y) && x.x < (b.x - a.x) * (x.y - a.y) / (b.y - a.y) + a.x {
            odd = !odd;
        }
        j = i;
    }
    odd
}

/// The smallest gap between `obstacle` and the body edges `edges` (lever frame) over every
/// solved position of `sweeps`; `region` is the body outline sampled as a polygon (lever
/// frame), for the containment test (an obstacle centre inside the body is an overlap). `None`
/// without positions or edges.
///
/// # Tolerance
///
/// Exact against the given lines and arcs at every solved position (no coarse pass). The
/// containment test uses `region`'s polygon, whose chord error is the caller's sampling.
pub fn body_gap(
    mech: &Mechanism,
    obstacle: Obstacle,
    edges: &[Segment],
    region: &[Point],
    sweeps: &[Sweep],
) -> Option<Clearance> {
    if edges.is_empty() {
        return None;
    }
    let mut best: Option<Clearance> = None;
    for sweep in sweeps {
        for (k, s) in sweep.states.iter().enumerate() {
            let (c, r) = circle(mech, obstacle, s);
            let x = s.pose.inverse().apply(c);
            let d = edges
                .iter()
                .map(|e| e.distance_to(x))
                .fold(f64::INFINITY, f64::min)
                - r;
            let overlap = d <= 0.0 || (region.len() > 2 && inside(region, x));
            let dist = if overlap { 0.0 } else { d };
            if best.is_none_or(|b| dist < b.distance) {
                best = Some(Clearance {
                    distance: dist,
                    overlap,
                    cam_angle: sweep.cam_angle[k],
                    phase: sweep.phase,
                });
            }
        }
    }
    best
}
