//! Area properties of a plane region bounded by closed line/arc paths: area, centroid and
//! second moments, in closed form per segment (Green's theorem), and the mass properties of a
//! plate of that shape.
//!
//! Each segment contributes the integrals of its "fan" to the origin: a line the triangle
//! (origin, start, end); an arc the circular sector about its centre plus the two triangles
//! that join the sector to the origin. Summed over a closed path the fans cover the enclosed
//! region once (signed: counter-clockwise positive), so the result is exact up to rounding — no
//! sampling, no tolerance.

use crate::arcfit::{ArcPath, Segment};
use crate::{GeometryError, Point};

/// The area integrals of a plane region: `∫dA`, `∫x dA`, `∫y dA`, `∫x² dA`, `∫y² dA`,
/// `∫xy dA`, about the frame's origin (mm², mm³, mm⁴). Signed: a counter-clockwise boundary
/// gives a positive area.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Moments {
    /// Area, mm².
    pub area: f64,
    /// First moment `∫x dA`, mm³.
    pub sx: f64,
    /// First moment `∫y dA`, mm³.
    pub sy: f64,
    /// `∫x² dA`, mm⁴.
    pub xx: f64,
    /// `∫y² dA`, mm⁴.
    pub yy: f64,
    /// `∫xy dA`, mm⁴.
    pub xy: f64,
}

impl std::ops::Add for Moments {
    type Output = Moments;
    fn add(self, o: Moments) -> Moments {
        Moments {
            area: self.area + o.area,
            sx: self.sx + o.sx,
            sy: self.sy + o.sy,
            xx: self.xx + o.xx,
            yy: self.yy + o.yy,
            xy: self.xy + o.xy,
        }
    }
}

impl std::ops::Sub for Moments {
    type Output = Moments;
    fn sub(self, o: Moments) -> Moments {
        self + o.scaled(-1.0)
    }
}

impl Moments {
    fn scaled(self, k: f64) -> Moments {
        Moments {
            area: k * self.area,
            sx: k * self.sx,
            sy: k * self.sy,
            xx: k * self.xx,
            yy: k * self.yy,
            xy: k * self.xy,
        }
    }

    /// The signed integrals of the region a closed path encloses (counter-clockwise positive).
    ///
    /// # Errors
    ///
    /// [`GeometryError::InvalidArgument`] for an open or empty path, or a non-finite point.
    pub fn of(path: &ArcPath) -> Result<Moments, GeometryError> {
        if !path.closed || path.segments.is_empty() {
            return Err(GeometryError::InvalidArgument(
                "area properties need a closed, non-empty path",
            ));
        }
        let m = path
            .segments
            .iter()
            .map(segment)
            .fold(Moments::default(), |a, b| a + b);
        if [m.area, m.sx, m.sy, m.xx, m.yy, m.xy]
            .iter()
            .all(|v| v.is_finite())
        {
            Ok(m)
        } else {
            Err(GeometryError::InvalidArgument(
                "area properties of a path with non-finite points",
            ))
        }
    }

    /// The region inside `outer` and outside every one of `holes`, whatever the paths'
    /// orientation (each taken by its absolute area). The holes must lie inside `outer` and
    /// not overlap each other; that is the caller's.
    ///
    /// # Errors
    ///
    /// As [`Moments::of`], and [`GeometryError::InvalidArgument`] when the holes take all of
    /// the area or more.
    pub fn with_holes(outer: &ArcPath, holes: &[ArcPath]) -> Result<Moments, GeometryError> {
        let abs = |m: Moments| if m.area < 0.0 { m.scaled(-1.0) } else { m };
        let mut m = abs(Moments::of(outer)?);
        for h in holes {
            m = m - abs(Moments::of(h)?);
        }
        if m.area > 0.0 {
            Ok(m)
        } else {
            Err(GeometryError::InvalidArgument(
                "the holes take all of the outline's area",
            ))
        }
    }

    /// The centroid (`None` for a zero area).
    pub fn centroid(&self) -> Option<Point> {
        (self.area != 0.0).then(|| Point::new(self.sx / self.area, self.sy / self.area))
    }

    /// The polar second moment about the centroid, `∫|p − c|² dA`, mm⁴ (`None` for a zero
    /// area).
    pub fn polar_about_centroid(&self) -> Option<f64> {
        let c = self.centroid()?.to_vec2();
        Some(self.xx + self.yy - self.area * c.length_squared())
    }
}

/// The integrals of the triangle (origin, a, b), signed by its orientation.
fn triangle(a: Point, b: Point) -> Moments {
    let c = a.x * b.y - b.x * a.y;
    Moments {
        area: 0.5 * c,
        sx: c * (a.x + b.x) / 6.0,
        sy: c * (a.y + b.y) / 6.0,
        xx: c * (a.x * a.x + a.x * b.x + b.x * b.x) / 12.0,
        yy: c * (a.y * a.y + a.y * b.y + b.y * b.y) / 12.0,
        xy: c * (2.0 * a.x * a.y + a.x * b.y + b.x * a.y + 2.0 * b.x * b.y) / 24.0,
    }
}

/// The integrals of the sector about `center` of radius `r` from polar angle `a` through the
/// signed sweep `th`, signed by the sweep.
fn sector(center: Point, r: f64, a: f64, th: f64) -> Moments {
    let b = a + th;
    let (sa, ca) = a.sin_cos();
    let (sb, cb) = b.sin_cos();
    let r2 = r * r;
    let area = 0.5 * r2 * th;
    // About the centre (u = x − cx, v = y − cy).
    let su = r2 * r / 3.0 * (sb - sa);
    let sv = r2 * r / 3.0 * (ca - cb);
    let half = 0.5 * ((2.0 * b).sin() - (2.0 * a).sin());
    let uu = r2 * r2 / 8.0 * (th + half);
    let vv = r2 * r2 / 8.0 * (th - half);
    let uv = r2 * r2 / 8.0 * (sb * sb - sa * sa);
    let (cx, cy) = (center.x, center.y);
    Moments {
        area,
        sx: su + cx * area,
        sy: sv + cy * area,
        xx: uu + 2.0 * cx * su + cx * cx * area,
        yy: vv + 2.0 * cy * sv + cy * cy * area,
        xy: uv + cx * sv + cy * su + cx * cy * area,
    }
}

/// One segment's fan to the origin.
fn segment(s: &Segment) -> Moments {
    match *s {
        Segment::Line { start, end } => triangle(start, end),
        Segment::Arc {
            center,
            radius,
            start,
            end,
            ..
        } => {
            let a = (start - center).angle();
            // The fan of the arc (origin → start, arc, end → origin) is the sector (centre →
            // start, arc, end → centre) plus the triangles (origin, start, centre) and
            // (origin, centre, end): their spokes to the centre cancel.
            sector(center, radius, a, s.sweep()) + triangle(start, center) + triangle(center, end)
        }
    }
}

/// The mass properties of a plate: a region of uniform thickness and density.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassProperties {
    /// Area of the region, mm².
    pub area: f64,
    /// Mass, kg.
    pub mass: f64,
    /// Centroid, mm (the frame of the outline).
    pub centroid: Point,
    /// Mass moment of inertia about the axis through the centroid normal to the plane, kg·mm².
    pub inertia: f64,
}

impl MassProperties {
    /// A plate of `thickness_mm` and `density_kg_m3` over the region `m` (positive area):
    /// mass = ρ·t·A, inertia = ρ·t·J_c (the polar second moment about the centroid; the
    /// thickness adds nothing to the moment about the plane's normal).
    ///
    /// # Errors
    ///
    /// [`GeometryError::InvalidArgument`] for a non-positive area, thickness or density.
    pub fn plate(
        m: &Moments,
        thickness_mm: f64,
        density_kg_m3: f64,
    ) -> Result<MassProperties, GeometryError> {
        let pos = |x: f64| x.is_finite() && x > 0.0;
        if !(pos(m.area) && pos(thickness_mm) && pos(density_kg_m3)) {
            return Err(GeometryError::InvalidArgument(
                "a plate needs a positive area, thickness and density",
            ));
        }
        // kg/m³ → kg/mm³.
        let per_area = density_kg_m3 * 1e-9 * thickness_mm;
        let (Some(c), Some(j)) = (m.centroid(), m.polar_about_centroid()) else {
            unreachable!("positive area")
        };
        Ok(MassProperties {
            area: m.area,
            mass: per_area * m.area,
            centroid: c,
            inertia: per_area * j,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vec2;
    use std::f64::consts::PI;

    fn line(a: Point, b: Point) -> Segment {
        Segment::Line { start: a, end: b }
    }

    fn closed(segments: Vec<Segment>) -> ArcPath {
        ArcPath {
            segments,
            closed: true,
            max_deviation: 0.0,
        }
    }

    fn rect(x0: f64, y0: f64, w: f64, h: f64) -> ArcPath {
        let p = [
            Point::new(x0, y0),
            Point::new(x0 + w, y0),
            Point::new(x0 + w, y0 + h),
            Point::new(x0, y0 + h),
        ];
        closed((0..4).map(|i| line(p[i], p[(i + 1) % 4])).collect())
    }

    /// A circle as two half arcs, counter-clockwise when `ccw`.
    fn circle(c: Point, r: f64, ccw: bool) -> ArcPath {
        let a = Point::new(c.x + r, c.y);
        let b = Point::new(c.x - r, c.y);
        let arc = |start, end| Segment::Arc {
            center: c,
            radius: r,
            start,
            end,
            ccw,
        };
        closed(vec![arc(a, b), arc(b, a)])
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
    }

    #[test]
    fn rectangle_off_the_origin() {
        // b·h, centroid at the middle, J_c = b·h·(b² + h²)/12.
        let (w, h) = (7.0, 3.0);
        let m = Moments::of(&rect(2.0, -5.0, w, h)).unwrap();
        assert!(close(m.area, w * h));
        let c = m.centroid().unwrap();
        assert!(close(c.x, 5.5) && close(c.y, -3.5), "{c:?}");
        let j = m.polar_about_centroid().unwrap();
        assert!(close(j, w * h * (w * w + h * h) / 12.0), "{j}");
        // Product of inertia about the centroid is zero for a rectangle.
        assert!((m.xy - m.area * c.x * c.y).abs() < 1e-9);
        // Clockwise: every integral changes sign.
        let r = Moments::of(&rect(2.0, -5.0, w, h).reversed()).unwrap();
        assert!(close(r.area, -m.area) && close(r.yy, -m.yy));
    }

    #[test]
    fn disc_and_annulus() {
        let c = Point::new(-3.0, 11.0);
        for ccw in [true, false] {
            let m = Moments::of(&circle(c, 4.0, ccw)).unwrap();
            let s = if ccw { 1.0 } else { -1.0 };
            assert!(close(m.area, s * PI * 16.0), "{}", m.area);
            let g = m.centroid().unwrap();
            assert!(close(g.x, c.x) && close(g.y, c.y), "{g:?}");
            assert!(close(
                m.polar_about_centroid().unwrap(),
                s * PI * 256.0 / 2.0
            ));
        }
        // Annulus: π(R² − r²), J = π(R⁴ − r⁴)/2; the hole's orientation does not matter.
        for ccw in [true, false] {
            let m = Moments::with_holes(&circle(c, 4.0, true), &[circle(c, 1.5, ccw)]).unwrap();
            assert!(close(m.area, PI * (16.0 - 2.25)));
            let j = m.polar_about_centroid().unwrap();
            assert!(close(j, PI * (256.0 - 1.5f64.powi(4)) / 2.0), "{j}");
        }
        // An off-centre hole moves the centroid away from it: (A·0 − a·d)/(A − a).
        let outer = circle(Point::ORIGIN, 4.0, true);
        let m = Moments::with_holes(&outer, &[circle(Point::new(2.0, 0.0), 1.0, false)]).unwrap();
        let g = m.centroid().unwrap();
        assert!(close(g.x, -2.0 * PI / (16.0 * PI - PI)), "{g:?}");
        // Parallel axis: J_c = J_outer + A_o·x_g² − (J_hole + a·(2 − x_g)²).
        let j = PI * 128.0 + 16.0 * PI * g.x * g.x - (PI / 2.0 + PI * (2.0 - g.x).powi(2));
        assert!(close(m.polar_about_centroid().unwrap(), j));
        assert!(Moments::with_holes(&outer, &[circle(Point::ORIGIN, 4.0, true)]).is_err());
    }

    /// A stadium-like lever: two arcs of different radius joined by lines, with a
    /// counter-clockwise arc of less than a half turn and one of more.
    fn lever_shape() -> ArcPath {
        let (c1, r1) = (Point::new(0.0, 0.0), 5.0f64);
        let (c2, r2) = (Point::new(0.0, 20.0), 3.0);
        // External tangents of the two circles: the normal n makes n·(c2 − c1) = r1 − r2.
        let d = 20.0;
        let s: f64 = (r1 - r2) / d;
        let n_r = Vec2::new((1.0 - s * s).sqrt(), s);
        let n_l = Vec2::new(-(1.0 - s * s).sqrt(), s);
        let p = |c: Point, r: f64, n: Vec2| c + n * r;
        let (a1, a2) = (p(c1, r1, n_r), p(c2, r2, n_r));
        let (b2, b1) = (p(c2, r2, n_l), p(c1, r1, n_l));
        let arc = |center, radius, start, end| Segment::Arc {
            center,
            radius,
            start,
            end,
            ccw: true,
        };
        closed(vec![
            line(a1, a2),
            arc(c2, r2, a2, b2),
            line(b2, b1),
            arc(c1, r1, b1, a1),
        ])
    }

    /// The same path as a polygon through `n` points per arc.
    fn polygon(path: &ArcPath, n: usize) -> ArcPath {
        let mut pts = Vec::new();
        for s in &path.segments {
            match s {
                Segment::Line { start, .. } => pts.push(*start),
                Segment::Arc { .. } => pts.extend((0..n).map(|k| s.point_at(k as f64 / n as f64))),
            }
        }
        let m = pts.len();
        closed((0..m).map(|i| line(pts[i], pts[(i + 1) % m])).collect())
    }

    #[test]
    fn arcs_agree_with_a_fine_polygon() {
        // The inscribed polygon's error falls as 1/n²: at n = 4000 per arc below 1e-5 relative,
        // and four times smaller when n doubles.
        let exact = Moments::of(&lever_shape()).unwrap();
        let rel = |n: usize| {
            let m = Moments::of(&polygon(&lever_shape(), n)).unwrap();
            let g = (m.centroid().unwrap() - exact.centroid().unwrap()).length();
            (
                (m.area - exact.area).abs() / exact.area,
                g,
                (m.polar_about_centroid().unwrap() - exact.polar_about_centroid().unwrap()).abs()
                    / exact.polar_about_centroid().unwrap(),
            )
        };
        let (a1, g1, j1) = rel(2000);
        let (a2, g2, j2) = rel(4000);
        assert!(a2 < 1e-6 && g2 < 1e-5 && j2 < 1e-6, "{a2} {g2} {j2}");
        for (e1, e2) in [(a1, a2), (j1, j2)] {
            let ratio = e1 / e2;
            assert!((3.5..4.5).contains(&ratio), "convergence ratio {ratio}");
        }
        assert!(g1 > g2);
        // Symmetric about x = 0: centroid on the axis.
        assert!(exact.centroid().unwrap().x.abs() < 1e-12);
    }

    #[test]
    fn circular_segment_closed_form() {
        // The segment cut off by a chord at angle ±α: A = r²(2α − sin 2α)/2, centroid at
        // 4 r sin³α / (3 (2α − sin 2α)) from the centre.
        let (r, al) = (6.0, 0.7f64);
        let (s, e) = (
            Point::new(r * al.cos(), -r * al.sin()),
            Point::new(r * al.cos(), r * al.sin()),
        );
        let path = closed(vec![
            Segment::Arc {
                center: Point::ORIGIN,
                radius: r,
                start: s,
                end: e,
                ccw: true,
            },
            line(e, s),
        ]);
        let m = Moments::of(&path).unwrap();
        let t = 2.0 * al - (2.0 * al).sin();
        assert!(close(m.area, r * r * t / 2.0));
        let g = m.centroid().unwrap();
        assert!(close(g.x, 4.0 * r * al.sin().powi(3) / (3.0 * t)) && g.y.abs() < 1e-12);
        // The arc's fan agrees with the signed-area routine of the path.
        assert!(close(m.area, path.signed_area()));
    }

    #[test]
    fn plate_mass_and_inertia() {
        // A steel disc 40 mm across, 10 mm thick: m = ρ·π r² t, I = m r²/2.
        let m = Moments::of(&circle(Point::new(1.0, 2.0), 20.0, true)).unwrap();
        let p = MassProperties::plate(&m, 10.0, 7850.0).unwrap();
        let mass = 7850.0 * 1e-9 * PI * 400.0 * 10.0;
        assert!(close(p.mass, mass), "{}", p.mass);
        assert!(close(p.inertia, mass * 400.0 / 2.0));
        assert!(MassProperties::plate(&m, 0.0, 7850.0).is_err());
        assert!(MassProperties::plate(&m, 10.0, f64::NAN).is_err());
        let open = ArcPath {
            closed: false,
            ..circle(Point::ORIGIN, 1.0, true)
        };
        assert!(Moments::of(&open).is_err());
    }
}
