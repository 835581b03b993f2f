//! Circles and their intersections.

use crate::{GeometryError, Point, Vec2};

/// A circle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle {
    /// Centre.
    pub center: Point,
    /// Radius, mm (non-negative).
    pub radius: f64,
}

/// The two meeting points of two circles, named by side.
///
/// Seen from the first circle's centre towards the second's, `left` lies counter-clockwise
/// (to the left of the line of centres) and `right` clockwise. Tangent circles give
/// `left == right`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CircleMeet {
    /// The meeting point left of the line from the first centre to the second.
    pub left: Point,
    /// The meeting point right of that line.
    pub right: Point,
}

impl CircleMeet {
    /// The meeting point on the given side: `left` when `side > 0`, `right` otherwise.
    #[inline]
    pub fn on_side(&self, side: f64) -> Point {
        if side > 0.0 {
            self.left
        } else {
            self.right
        }
    }
}

impl Circle {
    /// A circle from centre and radius.
    #[inline]
    pub const fn new(center: Point, radius: f64) -> Circle {
        Circle { center, radius }
    }

    /// The point at `angle` radians from the x axis.
    #[inline]
    pub fn point_at(&self, angle: f64) -> Point {
        self.center + Vec2::from_angle(angle) * self.radius
    }

    /// The meeting points with another circle.
    ///
    /// Exact closed form; errors with the distance and both radii when the circles do not
    /// meet (or are concentric).
    pub fn intersect(&self, other: &Circle) -> Result<CircleMeet, GeometryError> {
        let d = other.center - self.center;
        let dist2 = d.length_squared();
        let dist = dist2.sqrt();
        let (r1, r2) = (self.radius, other.radius);
        let err = GeometryError::CirclesDoNotMeet {
            distance: dist,
            r1,
            r2,
        };
        if dist == 0.0 || !dist.is_finite() {
            return Err(err);
        }
        // a: distance from the first centre to the chord's foot along the line of centres.
        let a = (dist2 + r1 * r1 - r2 * r2) / (2.0 * dist);
        let h2 = r1 * r1 - a * a;
        if h2 < 0.0 {
            // Within rounding of tangency counts as touching.
            if h2 > -1e-12 * r1 * r1.max(1.0) {
                let foot = self.center + d * (a / dist);
                return Ok(CircleMeet {
                    left: foot,
                    right: foot,
                });
            }
            return Err(err);
        }
        let h = h2.sqrt();
        let ex = d * (1.0 / dist);
        let foot = self.center + ex * a;
        let up = ex.perp() * h;
        Ok(CircleMeet {
            left: foot + up,
            right: foot - up,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn meeting_points_lie_on_both_circles() {
        let a = Circle::new(Point::new(1.0, 2.0), 5.0);
        let b = Circle::new(Point::new(7.0, -1.0), 4.0);
        let m = a.intersect(&b).unwrap();
        for p in [m.left, m.right] {
            assert!((p.distance(a.center) - 5.0).abs() < 1e-13);
            assert!((p.distance(b.center) - 4.0).abs() < 1e-13);
        }
        assert!((b.center - a.center).cross(m.left - a.center) > 0.0);
        assert!((b.center - a.center).cross(m.right - a.center) < 0.0);
    }

    #[test]
    fn disjoint_circles_report_their_sizes() {
        let a = Circle::new(Point::ORIGIN, 1.0);
        let b = Circle::new(Point::new(3.0, 0.0), 1.0);
        match a.intersect(&b) {
            Err(GeometryError::CirclesDoNotMeet { distance, r1, r2 }) => {
                assert_eq!((distance, r1, r2), (3.0, 1.0, 1.0));
            }
            other => panic!("expected CirclesDoNotMeet, got {other:?}"),
        }
    }

    #[test]
    fn tangent_circles_meet_once() {
        let a = Circle::new(Point::ORIGIN, 1.0);
        let b = Circle::new(Point::new(2.0, 0.0), 1.0);
        let m = a.intersect(&b).unwrap();
        assert!(m.left.distance(Point::new(1.0, 0.0)) < 1e-7);
    }
}
