//! The working curve's transfer law `v = V_max · T(h1 / H1)` (DESIGN §3.1).

/// The transfer law from normalised cam lift `u = h1/H1` to normalised valve lift.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Transfer {
    /// `T(u) = u`: the cam's lift reaches the valve scaled and undistorted ("pure
    /// multiplication"). Leaves a corner between zero-lift arc and lift area.
    Linear,
    /// A cubic ramp on `[0, u_r]` joined C2 to a line: `T′(0) = 0` (no corner at the
    /// transition) and `T″(u_r) = 0` (no curvature kink in the cam where the ramp ends).
    /// With `m = 1/(1 − u_r/3)`: `T(u) = m (u²/u_r − u³/(3 u_r²))` below `u_r`,
    /// `m (u − u_r/3)` above.
    Ramp {
        /// The ramp's share of the cam lift, in (0, 1).
        u_r: f64,
    },
}

impl Transfer {
    /// `T(u)`, extended beyond `[0, 1]` by continuing the end pieces (for the ramp, the cubic
    /// below 0: the synthesis pads the working curve there, and a smooth continuation keeps
    /// the working-curve spline exact at the transition).
    #[inline]
    pub fn value(self, u: f64) -> f64 {
        match self {
            Transfer::Linear => u,
            Transfer::Ramp { u_r } => {
                let m = 1.0 / (1.0 - u_r / 3.0);
                if u < u_r {
                    m * (u * u / u_r - u * u * u / (3.0 * u_r * u_r))
                } else {
                    m * (u - u_r / 3.0)
                }
            }
        }
    }

    /// `T′(u)`.
    #[inline]
    pub fn slope(self, u: f64) -> f64 {
        match self {
            Transfer::Linear => 1.0,
            Transfer::Ramp { u_r } => {
                let m = 1.0 / (1.0 - u_r / 3.0);
                if u < u_r {
                    m * u * (2.0 * u_r - u) / (u_r * u_r)
                } else {
                    m
                }
            }
        }
    }

    /// `T⁻¹(t)` for `t ≥ 0` (negative `t` maps to 0 for the ramp, linearly for the line).
    ///
    /// # Tolerance
    ///
    /// Exact on the line; on the cubic ramp, Newton–bisection to 1e-15 in u.
    pub fn inverse(self, t: f64) -> f64 {
        match self {
            Transfer::Linear => t,
            Transfer::Ramp { u_r } => {
                let m = 1.0 / (1.0 - u_r / 3.0);
                let t_r = m * 2.0 * u_r / 3.0;
                if t <= 0.0 {
                    0.0
                } else if t >= t_r {
                    t / m + u_r / 3.0
                } else {
                    // T is strictly increasing on (0, u_r): the bracket always holds.
                    hvvt_geometry::roots::bracketed(
                        |u| (self.value(u) - t, self.slope(u)),
                        0.0,
                        u_r,
                        1e-15,
                        0.0,
                        200,
                    )
                    .map(|r| r.x)
                    .unwrap_or(f64::NAN)
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_is_c2_and_inverts() {
        let t = Transfer::Ramp { u_r: 0.2 };
        assert_eq!(t.value(0.0), 0.0);
        assert!((t.value(1.0) - 1.0).abs() < 1e-15);
        assert_eq!(t.slope(0.0), 0.0);
        let e = 1e-7;
        let curv = |u: f64| (t.slope(u + e) - t.slope(u - e)) / (2.0 * e);
        assert!((t.value(0.2 - 1e-12) - t.value(0.2 + 1e-12)).abs() < 1e-11);
        assert!((t.slope(0.2 - 1e-12) - t.slope(0.2 + 1e-12)).abs() < 1e-10);
        // T″ is linear on the ramp and zero on the line: 2e-7 from the joint it is ~1e-5, against
        // the 10.7 a C1 joint would jump by.
        assert!(curv(0.2 - 2e-7).abs() < 1e-4 && curv(0.2 + 2e-7).abs() < 1e-4);
        for k in 0..=100 {
            let u = k as f64 / 100.0;
            assert!((t.inverse(t.value(u)) - u).abs() < 1e-12, "u = {u}");
            assert!((Transfer::Linear.inverse(Transfer::Linear.value(u)) - u).abs() < 1e-15);
        }
    }
}
