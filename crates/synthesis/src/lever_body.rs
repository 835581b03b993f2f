//! The intermediate lever as a part: one closed outline of lines and arcs in the lever frame
//! (docs/lever.md) — the working contour the rocker roller runs on with a straight runout at
//! each end, a fillet at each end of it, bosses of a given wall around the axle bores (the cam
//! and eccentric roller axles, and the gate roller's where the layout has one), joined by
//! common tangents, and a concave waist around a shaft the straight tangent would come too
//! close to — and its area properties.
//!
//! The outline is a belt around circles taken in order counter-clockwise: each circle has a
//! signed radius (positive: the body wraps it, a boss or a fillet; negative: the body keeps out
//! of it, a waist), and consecutive circles are joined by their common tangent on the belt's
//! side. Every joint is tangent-continuous and shared bitwise.

use crate::{Guided, Layout, SynthesisError, WorkingCurve};
use hvvt_geometry::arcfit::{fit_arcs_with_breaks, ArcPath, Segment};
use hvvt_geometry::{GeometryError, MassProperties, Moments, Point, Vec2};

/// The body's dimensions (the spec's `[lever]` body fields), mm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyInput {
    /// Diameter of every axle bore.
    pub bore_diameter: f64,
    /// Wall between an axle bore and the outline: boss radius = bore/2 + wall.
    pub wall: f64,
    /// Radius of the fillet at each end of the working contour.
    pub fillet: f64,
    /// Straight runout beyond each end of the working contour (the roller never reaches it).
    pub runout: f64,
    /// Diameters of the cam shaft and the eccentric shaft (`None`: not kept clear), which the
    /// body keeps out of by `clearance` over its motion.
    pub shafts: [Option<f64>; 2],
    /// The gap the outline keeps from a shaft, mm (the clearance limit).
    pub clearance: f64,
}

impl Default for BodyInput {
    /// The documented defaults (docs/spec.md, `[lever]`): 6 mm bores, 2.5 mm wall, 2 mm
    /// fillets, 4 mm runouts, no shafts, 0.5 mm clearance.
    fn default() -> Self {
        BodyInput {
            bore_diameter: 6.0,
            wall: 2.5,
            fillet: 2.0,
            runout: 4.0,
            shafts: [None, None],
            clearance: 0.5,
        }
    }
}

/// The lever body: its outline, bores and the part of the outline the rocker roller runs on.
#[derive(Clone, Debug, PartialEq)]
pub struct LeverBody {
    /// The closed counter-clockwise outline, lever frame (the head frame in the reference
    /// configuration), mm.
    pub outline: ArcPath,
    /// Axle bores (centre, diameter mm): cam roller, eccentric roller, then the gate roller.
    pub bores: Vec<(Point, f64)>,
    /// Indices into `outline.segments` of the working contour with its two runouts.
    pub working: std::ops::Range<usize>,
    /// The waists: (shaft centre in the lever frame at the reference, radius kept clear, mm).
    pub waists: Vec<(Point, f64)>,
    /// The shafts the body could not be kept clear of with a waist (no room between the
    /// neighbouring boss or fillet): the lever must then sit axially beside that shaft.
    pub conflicts: Vec<ShaftConflict>,
    /// Measured deviation of the working contour's arc fit from the exact contour, mm.
    pub fit_deviation: f64,
}

/// A shaft the body's plane cannot keep clear of.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShaftConflict {
    /// The spec field of the shaft's diameter (`cam.bore_diameter`, `eccentric.bore_diameter`).
    pub field: &'static str,
    /// The point of the shaft's path in the lever frame nearest to the body, mm.
    pub center: Point,
    /// The waist radius it would need, mm.
    pub radius: f64,
    /// Smallest gap between the shaft and the straight outline there, mm (negative: the
    /// outline passes through the shaft's path).
    pub gap: f64,
}

/// What a waist keeps beyond the shaft radius and the clearance limit, mm.
const WAIST_MARGIN: f64 = 0.5;

/// One circle of the belt: centre and signed radius.
#[derive(Clone, Copy, Debug)]
struct Pulley {
    c: Point,
    s: f64,
}

/// The tangent points on `a` and `b` of their common tangent on the belt's side.
fn tangent(a: Pulley, b: Pulley) -> Option<(Point, Point)> {
    let d = b.c - a.c;
    let len = d.length();
    let cos = (b.s - a.s) / len;
    if !(cos.abs() < 1.0) {
        return None;
    }
    let n = Vec2::from_angle(d.angle() + cos.acos());
    Some((a.c - n * a.s, b.c - n * b.s))
}

fn body_err(field: &'static str, reason: String) -> SynthesisError {
    SynthesisError::layout(field, reason)
}

fn arc(p: Pulley, start: Point, end: Point) -> Segment {
    Segment::Arc {
        center: p.c,
        radius: p.s.abs(),
        start,
        end,
        ccw: p.s > 0.0,
    }
}

/// Removes the bosses the belt's tangents pass outside of: a boss whose arc would wrap more
/// than a half turn back between its two tangent points lies inside the belt (the outline
/// keeps it; `validate` checks its wall).
fn drop_enclosed(belt: &mut Vec<Pulley>) {
    loop {
        let reflex = (1..belt.len().saturating_sub(1)).find(|&k| {
            let (p, q) = (belt[k - 1], belt[k]);
            let r = belt[k + 1];
            if q.s <= 0.0 {
                return false;
            }
            match (tangent(p, q), tangent(q, r)) {
                (Some((_, t_in)), Some((t_out, _))) => {
                    arc(q, t_in, t_out).sweep() > std::f64::consts::PI + 1e-9
                        && t_in.distance(t_out) > 1e-12
                }
                _ => false,
            }
        });
        match reflex {
            Some(k) => {
                belt.remove(k);
            }
            None => return,
        }
    }
}

/// The path of a head-frame point `x` in the lever frame over the lever's motion: M⁻¹(x) over
/// a grid of cam and eccentric lifts (control angles for a static eccentric); positions the
/// lever cannot reach are left out.
fn path_in_lever(l: &Layout, x: Point) -> Vec<Point> {
    let n = 8;
    let mut out = vec![x];
    for i in 0..=n {
        let h1 = l.cam.max_lift * i as f64 / n as f64;
        for j in 0..=n {
            let t = j as f64 / n as f64;
            let pose = match l.static_eccentric {
                Some(se) => l.pose_static(h1, se.control.0 + t * (se.control.1 - se.control.0)),
                None => l.pose_at(h1, t * l.eccentric.max_lift),
            };
            out.extend(pose.ok().map(|m| m.inverse().apply(x)));
        }
    }
    out
}

/// The smallest distance from the points `pts` to the tangent between belt circles `i` and
/// `i + 1` (infinite when they have none).
fn line_gap(belt: &[Pulley], i: usize, pts: &[Point]) -> (f64, Point) {
    let Some((p, q)) = tangent(belt[i], belt[i + 1]) else {
        return (f64::INFINITY, Point::ORIGIN);
    };
    let line = Segment::Line { start: p, end: q };
    pts.iter()
        .map(|&x| (line.distance_to(x), x))
        .fold((f64::INFINITY, Point::ORIGIN), |a, b| {
            if b.0 < a.0 {
                b
            } else {
                a
            }
        })
}

impl LeverBody {
    /// Builds the body of the lever of `layout` with working curve `wc` from `input`, the
    /// working contour arc-fitted within
    /// `tolerance` mm.
    ///
    /// A waist is put around a shaft when the straight tangent between two neighbours of the
    /// belt would pass closer than shaft radius + `clearance` + 0.5 mm to the shaft's path in
    /// the lever frame (sampled on a 9 × 9 grid of the two lifts): a concave arc about the
    /// path's nearest point, grown until its two tangents keep that distance from the path.
    /// That is a construction rule, not the check: the clearance rows of the kinematics check
    /// measure the gap over every solved position.
    ///
    /// # Tolerance
    ///
    /// The working contour's arcs lie within `tolerance` of the exact contour
    /// ([`LeverBody::fit_deviation`] is the measured figure); the runouts, fillets, bosses,
    /// tangents and waists are exact.
    ///
    /// # Errors
    ///
    /// [`SynthesisError::Layout`] naming the `lever.*` field: a non-positive or non-finite
    /// dimension; bosses that overlap so the belt has no tangent; an outline that crosses
    /// itself; a wall thinner than asked. A shaft with no room for a waist is not an error:
    /// it is listed in [`LeverBody::conflicts`]. [`SynthesisError::Geometry`]
    /// for a failed fit.
    pub fn build(
        l: &Layout,
        wc: &WorkingCurve,
        input: &BodyInput,
        tolerance: f64,
    ) -> Result<LeverBody, SynthesisError> {
        for (field, v) in [
            ("lever.axle_bore_diameter", input.bore_diameter),
            ("lever.wall", input.wall),
            ("lever.fillet", input.fillet),
            ("lever.runout", input.runout),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(body_err(field, format!("{v} mm: must be positive")));
            }
        }
        let geo = |what: &str| {
            let what = what.to_string();
            move |source: GeometryError| SynthesisError::Geometry {
                context: what,
                source,
            }
        };
        let span = wc
            .zero_lift_span(l)
            .map_err(geo("lever body: zero-lift span"))?;
        let contour = wc.contour(span, 1.0);
        let mut w = fit_arcs_with_breaks(&contour, -1.0, 1.0, &[0.0], false, tolerance)
            .map_err(geo("lever body: working contour arc fit"))?;
        // The body lies toward the guide point: on the left of the drawing direction.
        let first = w.segments[0];
        if first.start_tangent().perp().dot(wc.center - first.start()) < 0.0 {
            w = w.reversed();
        }
        let fit_deviation = w.max_deviation;
        let (a, b) = (w.start().unwrap_or_default(), w.end().unwrap_or_default());
        let da = w.segments[0].start_tangent();
        let db = w.segments[w.segments.len() - 1].end_tangent();
        let a0 = a - da * input.runout;
        let b1 = b + db * input.runout;
        let fa = Pulley {
            c: a0 + da.perp() * input.fillet,
            s: input.fillet,
        };
        let fb = Pulley {
            c: b1 + db.perp() * input.fillet,
            s: input.fillet,
        };

        let boss = 0.5 * input.bore_diameter + input.wall;
        let mut bores = vec![(l.p1, input.bore_diameter), (l.p2, input.bore_diameter)];
        if l.guided == Guided::Separate {
            bores.push((l.guide_point, input.bore_diameter));
        }
        // Bosses in counter-clockwise order about the body's middle, starting after the
        // runout's end.
        let mid = {
            let pts: Vec<Point> = bores.iter().map(|b| b.0).chain([a, b]).collect();
            let n = pts.len() as f64;
            Point::new(
                pts.iter().map(|p| p.x).sum::<f64>() / n,
                pts.iter().map(|p| p.y).sum::<f64>() / n,
            )
        };
        let from = (fb.c - mid).angle();
        let ang = |p: Point| (p - mid).angle() - from;
        let ang = |p: Point| ang(p).rem_euclid(std::f64::consts::TAU);
        let mut bosses: Vec<Pulley> = bores.iter().map(|b| Pulley { c: b.0, s: boss }).collect();
        bosses.sort_by(|x, y| ang(x.c).total_cmp(&ang(y.c)));
        let mut belt = vec![fb];
        belt.extend(bosses);
        belt.push(fa);
        drop_enclosed(&mut belt);

        // Waists around the shafts.
        let mut waists = Vec::new();
        let mut conflicts = Vec::new();
        for (d, center, field) in [
            (input.shafts[0], l.cam.center, "cam.bore_diameter"),
            (
                input.shafts[1],
                l.eccentric.center,
                "eccentric.bore_diameter",
            ),
        ] {
            let Some(d) = d else { continue };
            let r0 = 0.5 * d + input.clearance + WAIST_MARGIN;
            let path = path_in_lever(l, center);
            let Some((i, (gap, near))) = (0..belt.len() - 1)
                .map(|i| (i, line_gap(&belt, i, &path)))
                .min_by(|a, b| a.1 .0.total_cmp(&b.1 .0))
            else {
                continue;
            };
            if gap >= r0 {
                continue;
            }
            // A waist about the nearest point of the shaft's path, grown until the two new
            // tangents keep r0 from every point of the path.
            let mut r = r0;
            belt.insert(i + 1, Pulley { c: near, s: -r });
            for _ in 0..20 {
                let short = [i, i + 1]
                    .iter()
                    .map(|&k| r0 - line_gap(&belt, k, &path).0)
                    .fold(0.0, f64::max);
                if short <= 1e-9 {
                    break;
                }
                r += short;
                belt[i + 1].s = -r;
            }
            if tangent(belt[i], belt[i + 1]).is_none()
                || tangent(belt[i + 1], belt[i + 2]).is_none()
            {
                // No room for a waist between its neighbours: the body cannot pass this shaft
                // in its plane. Recorded (and written on the drawing), not hidden.
                belt.remove(i + 1);
                conflicts.push(ShaftConflict {
                    field,
                    center: near,
                    radius: r,
                    gap: gap - 0.5 * d,
                });
                continue;
            }
            waists.push((near, r));
            drop_enclosed(&mut belt);
        }

        // Tangent points and the chain: working contour with runouts, then the belt.
        let mut ends = Vec::new();
        for i in 0..belt.len() - 1 {
            let t = tangent(belt[i], belt[i + 1]).ok_or_else(|| {
                body_err(
                    "lever.wall",
                    format!(
                        "the bosses (radius {boss:.3} mm) and the working contour's fillets overlap: \
                         no common tangent between ({:.3}, {:.3}) and ({:.3}, {:.3}); reduce \
                         lever.wall or lever.fillet",
                        belt[i].c.x, belt[i].c.y, belt[i + 1].c.x, belt[i + 1].c.y
                    ),
                )
            })?;
            ends.push(t);
        }
        let mut segs = vec![Segment::Line { start: a0, end: a }];
        segs.extend(w.segments.iter().copied());
        segs.push(Segment::Line { start: b, end: b1 });
        let working = 0..segs.len();
        let mut at = b1;
        for (i, &(p, q)) in ends.iter().enumerate() {
            if at.distance(p) > 1e-12 {
                segs.push(arc(belt[i], at, p));
            }
            segs.push(Segment::Line { start: p, end: q });
            at = q;
        }
        if at.distance(a0) > 1e-12 {
            segs.push(arc(fa, at, a0));
        }
        let outline = ArcPath {
            segments: segs,
            closed: true,
            max_deviation: fit_deviation,
        };
        let body = LeverBody {
            outline,
            bores,
            working,
            waists,
            conflicts,
            fit_deviation,
        };
        body.validate(boss)?;
        Ok(body)
    }

    /// A closed outline that turns once counter-clockwise, does not cross itself and keeps
    /// the boss wall around every bore.
    fn validate(&self, boss: f64) -> Result<(), SynthesisError> {
        let turn: f64 = self
            .outline
            .segments
            .iter()
            .map(Segment::sweep)
            .sum::<f64>()
            + (0..self.outline.segments.len())
                .map(|i| {
                    let n = self.outline.segments.len();
                    let (u, v) = (
                        self.outline.segments[i].end_tangent(),
                        self.outline.segments[(i + 1) % n].start_tangent(),
                    );
                    u.cross(v).atan2(u.dot(v))
                })
                .sum::<f64>();
        // At most ~2000 points whatever the part's size: the crossing test is quadratic.
        let pts = self
            .outline
            .sample((self.outline.length() / 2000.0).max(0.25));
        if (turn - std::f64::consts::TAU).abs() > 1e-6 || crosses(&pts) {
            return Err(body_err(
                "lever.wall",
                format!(
                    "the lever outline crosses itself (it turns {:.1}°): the bosses, fillets and \
                     working contour do not make one simple outline; change lever.wall, \
                     lever.fillet or lever.runout",
                    turn.to_degrees()
                ),
            ));
        }
        for &(c, _) in &self.bores {
            if !inside(&pts, c) {
                return Err(body_err(
                    "lever.wall",
                    format!(
                        "the bore at ({:.3}, {:.3}) lies outside the outline the working contour and \
                         the other bosses make",
                        c.x, c.y
                    ),
                ));
            }
            let d = self.outline.distance_to(c);
            if d < boss - 1e-9 {
                return Err(body_err(
                    "lever.wall",
                    format!(
                        "the outline passes {d:.3} mm from the bore at ({:.3}, {:.3}), closer than \
                         the boss radius {boss:.3} mm (the working contour or a waist cuts the \
                         boss); reduce lever.wall or lever.axle_bore_diameter",
                        c.x, c.y
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The segments of the outline the rocker roller must keep clear of: all but the working
    /// contour and its runouts.
    pub fn flanks(&self) -> &[Segment] {
        &self.outline.segments[self.working.end..]
    }

    /// The bores as closed paths (two half circles each).
    pub fn bore_paths(&self) -> Vec<ArcPath> {
        self.bores
            .iter()
            .map(|&(c, d)| {
                let r = 0.5 * d;
                let (p, q) = (Point::new(c.x + r, c.y), Point::new(c.x - r, c.y));
                let half = |start, end| Segment::Arc {
                    center: c,
                    radius: r,
                    start,
                    end,
                    ccw: true,
                };
                ArcPath {
                    segments: vec![half(p, q), half(q, p)],
                    closed: true,
                    max_deviation: 0.0,
                }
            })
            .collect()
    }

    /// Area integrals of the outline minus the bores.
    ///
    /// # Errors
    ///
    /// Only for a degenerate outline (never for one [`LeverBody::build`] made).
    pub fn moments(&self) -> Result<Moments, GeometryError> {
        Moments::with_holes(&self.outline, &self.bore_paths())
    }

    /// Mass, centroid and inertia about the centroid of the body as a plate of `thickness_mm`
    /// and `density_kg_m3` (rollers and axles not included).
    ///
    /// # Errors
    ///
    /// A non-positive thickness or density.
    pub fn mass(
        &self,
        thickness_mm: f64,
        density_kg_m3: f64,
    ) -> Result<MassProperties, GeometryError> {
        MassProperties::plate(&self.moments()?, thickness_mm, density_kg_m3)
    }
}

/// Whether `x` lies inside the closed polygon `p` (crossing number).
fn inside(p: &[Point], x: Point) -> bool {
    let mut odd = false;
    let mut j = p.len() - 1;
    for i in 0..p.len() {
        let (a, b) = (p[i], p[j]);
        if (a.y > x.y) != (b.y > x.y) && x.x < (b.x - a.x) * (x.y - a.y) / (b.y - a.y) + a.x {
            odd = !odd;
        }
        j = i;
    }
    odd
}

/// Whether the closed polygon `p` crosses itself (a proper crossing of two non-adjacent edges).
fn crosses(p: &[Point]) -> bool {
    let n = p.len();
    let orient = |a: Point, b: Point, c: Point| (b - a).cross(c - a);
    for i in 0..n {
        let (a, b) = (p[i], p[(i + 1) % n]);
        for j in i + 2..n {
            if (j + 1) % n == i {
                continue;
            }
            let (c, d) = (p[j], p[(j + 1) % n]);
            let (o1, o2) = (orient(a, b, c), orient(a, b, d));
            let (o3, o4) = (orient(c, d, a), orient(c, d, b));
            if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
                return true;
            }
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::tests::reference_input;

    fn reference() -> (Layout, WorkingCurve) {
        let (l, _) = Layout::resolve(&reference_input()).unwrap();
        let wc = WorkingCurve::synthesize(&l, 1000).unwrap();
        (l, wc)
    }

    fn input() -> BodyInput {
        BodyInput {
            bore_diameter: 6.0,
            wall: 2.5,
            fillet: 2.0,
            runout: 4.0,
            shafts: [Some(17.0), Some(17.0)],
            clearance: 0.5,
        }
    }

    #[test]
    fn outline_is_closed_tangent_continuous_and_keeps_the_walls() {
        let (l, wc) = reference();
        let b = LeverBody::build(&l, &wc, &input(), 2e-4).unwrap();
        assert_eq!(b.outline.max_joint_gap(), 0.0);
        assert!(
            b.outline.max_joint_angle() < 1e-9,
            "{}",
            b.outline.max_joint_angle()
        );
        assert!(b.outline.signed_area() > 0.0);
        for &(c, _) in &b.bores {
            let gap = b.outline.distance_to(c);
            assert!(gap >= 5.5 - 1e-9, "{gap}");
        }
        // The shafts stay out of the body at the reference by at least their radius + 0.5.
        for s in [l.cam.center, l.eccentric.center] {
            assert!(
                b.outline.distance_to(s) >= 8.5 + 0.5,
                "{}",
                b.outline.distance_to(s)
            );
        }
        // Area properties against a second method: the outline sampled every 0.01 mm as a
        // polygon (shoelace and the polygon moments), bores as 2000-gons.
        let m = b.moments().unwrap();
        let poly = |pts: &[Point]| {
            let n = pts.len();
            let segs = (0..n)
                .map(|i| Segment::Line {
                    start: pts[i],
                    end: pts[(i + 1) % n],
                })
                .collect();
            ArcPath {
                segments: segs,
                closed: true,
                max_deviation: 0.0,
            }
        };
        let holes: Vec<ArcPath> = b
            .bore_paths()
            .iter()
            .map(|h| poly(&h.sample(0.01)))
            .collect();
        let q = Moments::with_holes(&poly(&b.outline.sample(0.01)), &holes).unwrap();
        assert!(
            (q.area - m.area).abs() < 1e-5 * m.area,
            "{} {}",
            q.area,
            m.area
        );
        let (gm, gq) = (m.centroid().unwrap(), q.centroid().unwrap());
        assert!(gm.distance(gq) < 1e-4, "{gm:?} {gq:?}");
        let (jm, jq) = (
            m.polar_about_centroid().unwrap(),
            q.polar_about_centroid().unwrap(),
        );
        assert!((jm - jq).abs() < 1e-5 * jm, "{jm} {jq}");
        // The runouts are straight and as long as asked.
        let w = &b.outline.segments[b.working.clone()];
        assert!((w[0].length() - 4.0).abs() < 1e-12);
        assert!((w[w.len() - 1].length() - 4.0).abs() < 1e-12);
    }
}
