//! Points, vectors and rigid motions in the plane (millimetres, y up, angles in radians,
//! counter-clockwise positive).

use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A point in the plane.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Point {
    /// x coordinate.
    pub x: f64,
    /// y coordinate.
    pub y: f64,
}

/// A displacement in the plane.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vec2 {
    /// x component.
    pub x: f64,
    /// y component.
    pub y: f64,
}

impl Point {
    /// The origin.
    pub const ORIGIN: Point = Point { x: 0.0, y: 0.0 };

    /// A point from its coordinates.
    #[inline]
    pub const fn new(x: f64, y: f64) -> Point {
        Point { x, y }
    }

    /// The vector from the origin to this point.
    #[inline]
    pub fn to_vec2(self) -> Vec2 {
        Vec2::new(self.x, self.y)
    }

    /// Euclidean distance to another point.
    #[inline]
    pub fn distance(self, other: Point) -> f64 {
        (self - other).length()
    }

    /// Linear interpolation: `self` at `t = 0`, `other` at `t = 1`.
    #[inline]
    pub fn lerp(self, other: Point, t: f64) -> Point {
        self + (other - self) * t
    }

    /// Whether both coordinates are finite.
    #[inline]
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
}

impl Vec2 {
    /// The zero vector.
    pub const ZERO: Vec2 = Vec2 { x: 0.0, y: 0.0 };

    /// A vector from its components.
    #[inline]
    pub const fn new(x: f64, y: f64) -> Vec2 {
        Vec2 { x, y }
    }

    /// The unit vector at `angle` radians from the x axis.
    #[inline]
    pub fn from_angle(angle: f64) -> Vec2 {
        let (s, c) = angle.sin_cos();
        Vec2::new(c, s)
    }

    /// Dot product.
    #[inline]
    pub fn dot(self, o: Vec2) -> f64 {
        self.x * o.x + self.y * o.y
    }

    /// z component of the cross product: positive when `o` lies counter-clockwise of `self`.
    #[inline]
    pub fn cross(self, o: Vec2) -> f64 {
        self.x * o.y - self.y * o.x
    }

    /// Squared length.
    #[inline]
    pub fn length_squared(self) -> f64 {
        self.dot(self)
    }

    /// Length.
    #[inline]
    pub fn length(self) -> f64 {
        self.x.hypot(self.y)
    }

    /// Angle from the x axis in (−π, π].
    #[inline]
    pub fn angle(self) -> f64 {
        self.y.atan2(self.x)
    }

    /// This vector turned a quarter turn counter-clockwise.
    #[inline]
    pub fn perp(self) -> Vec2 {
        Vec2::new(-self.y, self.x)
    }

    /// The unit vector in this direction (NaN for the zero vector).
    #[inline]
    pub fn normalize(self) -> Vec2 {
        self * (1.0 / self.length())
    }

    /// The point at this displacement from the origin.
    #[inline]
    pub fn to_point(self) -> Point {
        Point::new(self.x, self.y)
    }

    /// This vector rotated by `angle` radians counter-clockwise.
    #[inline]
    pub fn rotate(self, angle: f64) -> Vec2 {
        Rot::new(angle).apply(self)
    }
}

impl Add<Vec2> for Point {
    type Output = Point;
    #[inline]
    fn add(self, v: Vec2) -> Point {
        Point::new(self.x + v.x, self.y + v.y)
    }
}
impl AddAssign<Vec2> for Point {
    #[inline]
    fn add_assign(&mut self, v: Vec2) {
        *self = *self + v;
    }
}
impl Sub<Vec2> for Point {
    type Output = Point;
    #[inline]
    fn sub(self, v: Vec2) -> Point {
        Point::new(self.x - v.x, self.y - v.y)
    }
}
impl SubAssign<Vec2> for Point {
    #[inline]
    fn sub_assign(&mut self, v: Vec2) {
        *self = *self - v;
    }
}
impl Sub for Point {
    type Output = Vec2;
    #[inline]
    fn sub(self, o: Point) -> Vec2 {
        Vec2::new(self.x - o.x, self.y - o.y)
    }
}
impl Add for Vec2 {
    type Output = Vec2;
    #[inline]
    fn add(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x + o.x, self.y + o.y)
    }
}
impl AddAssign for Vec2 {
    #[inline]
    fn add_assign(&mut self, o: Vec2) {
        *self = *self + o;
    }
}
impl Sub for Vec2 {
    type Output = Vec2;
    #[inline]
    fn sub(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x - o.x, self.y - o.y)
    }
}
impl SubAssign for Vec2 {
    #[inline]
    fn sub_assign(&mut self, o: Vec2) {
        *self = *self - o;
    }
}
impl Mul<f64> for Vec2 {
    type Output = Vec2;
    #[inline]
    fn mul(self, s: f64) -> Vec2 {
        Vec2::new(self.x * s, self.y * s)
    }
}
impl Mul<Vec2> for f64 {
    type Output = Vec2;
    #[inline]
    fn mul(self, v: Vec2) -> Vec2 {
        v * self
    }
}
impl Neg for Vec2 {
    type Output = Vec2;
    #[inline]
    fn neg(self) -> Vec2 {
        Vec2::new(-self.x, -self.y)
    }
}

/// A rotation, stored as its cosine and sine so that applying it costs no trigonometry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rot {
    /// cos of the angle.
    pub cos: f64,
    /// sin of the angle.
    pub sin: f64,
}

impl Rot {
    /// The identity rotation.
    pub const IDENTITY: Rot = Rot { cos: 1.0, sin: 0.0 };

    /// Rotation by `angle` radians counter-clockwise.
    #[inline]
    pub fn new(angle: f64) -> Rot {
        let (sin, cos) = angle.sin_cos();
        Rot { cos, sin }
    }

    /// The rotation that turns unit vector `from` onto unit vector `to`.
    #[inline]
    pub fn between_unit(from: Vec2, to: Vec2) -> Rot {
        Rot {
            cos: from.dot(to),
            sin: from.cross(to),
        }
    }

    /// The rotation angle in (−π, π].
    #[inline]
    pub fn angle(self) -> f64 {
        self.sin.atan2(self.cos)
    }

    /// Applies the rotation to a vector.
    #[inline]
    pub fn apply(self, v: Vec2) -> Vec2 {
        Vec2::new(
            self.cos * v.x - self.sin * v.y,
            self.sin * v.x + self.cos * v.y,
        )
    }

    /// The inverse rotation.
    #[inline]
    pub fn inverse(self) -> Rot {
        Rot {
            cos: self.cos,
            sin: -self.sin,
        }
    }

    /// `self` after `other`: `(self * other).apply(v) == self.apply(other.apply(v))`.
    #[inline]
    pub fn then_after(self, other: Rot) -> Rot {
        Rot {
            cos: self.cos * other.cos - self.sin * other.sin,
            sin: self.sin * other.cos + self.cos * other.sin,
        }
    }
}

/// A rigid motion of the plane: `p ↦ rot·(p − pivot) + pivot + shift`, written as
/// `p ↦ rot·p + trans`.
///
/// Used for the pose of a moving body: it maps body-frame coordinates (which are head-frame
/// coordinates in the reference configuration) to the head frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rigid {
    /// The rotation part.
    pub rot: Rot,
    /// The translation applied after the rotation.
    pub trans: Vec2,
}

impl Rigid {
    /// The identity motion.
    pub const IDENTITY: Rigid = Rigid {
        rot: Rot::IDENTITY,
        trans: Vec2::ZERO,
    };

    /// The motion that carries `from` to `to` and turns the body by `rot`.
    #[inline]
    pub fn carrying(from: Point, to: Point, rot: Rot) -> Rigid {
        let trans = to.to_vec2() - rot.apply(from.to_vec2());
        Rigid { rot, trans }
    }

    /// Rotation by `angle` about `center`.
    #[inline]
    pub fn rotation_about(center: Point, angle: f64) -> Rigid {
        Rigid::carrying(center, center, Rot::new(angle))
    }

    /// Maps a point.
    #[inline]
    pub fn apply(self, p: Point) -> Point {
        (self.rot.apply(p.to_vec2()) + self.trans).to_point()
    }

    /// Maps a vector (rotation only).
    #[inline]
    pub fn apply_vec(self, v: Vec2) -> Vec2 {
        self.rot.apply(v)
    }

    /// The inverse motion.
    #[inline]
    pub fn inverse(self) -> Rigid {
        let rot = self.rot.inverse();
        Rigid {
            rot,
            trans: -rot.apply(self.trans),
        }
    }
}

/// Wraps an angle into (−π, π].
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let mut r = a % two_pi;
    if r <= -std::f64::consts::PI {
        r += two_pi;
    } else if r > std::f64::consts::PI {
        r -= two_pi;
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rigid_round_trip() {
        let m = Rigid::carrying(Point::new(1.0, 2.0), Point::new(-3.0, 5.0), Rot::new(0.7));
        let p = Point::new(4.0, -1.5);
        let q = m.inverse().apply(m.apply(p));
        assert!(p.distance(q) < 1e-14);
        assert!(
            m.apply(Point::new(1.0, 2.0))
                .distance(Point::new(-3.0, 5.0))
                < 1e-14
        );
    }

    #[test]
    fn rotation_is_counter_clockwise() {
        let v = Vec2::new(1.0, 0.0).rotate(std::f64::consts::FRAC_PI_2);
        assert!((v - Vec2::new(0.0, 1.0)).length() < 1e-15);
        assert!(Vec2::new(1.0, 0.0).cross(v) > 0.0);
    }

    #[test]
    fn wrap() {
        assert!((wrap_angle(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
        assert!((wrap_angle(-0.5) + 0.5).abs() < 1e-15);
        assert!((wrap_angle(7.0) - (7.0 - std::f64::consts::TAU)).abs() < 1e-12);
    }
}
