//! The working curve's transfer law `v = V_max · T(h1 / H1)` (DESIGN §3.1).

/// The transfer law from normalised cam lift `u = h1/H1` to normalised valve lift.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Transfer {
    /// `T(u) = u`: the cam's lift reaches the valve scaled and undistorted ("pure
    /// multiplication"). Leaves a corner between zero-lift arc and lift area.
    Linear,
    /// A quadratic ramp on `[0, u_r]` blended C1 into a line: `T′(0) = 0`, no corner.
    /// `T(u) = u²/(2 u_r k)` below `u_r`, `(u − u_r/2)/k` above, `k = 1 − u_r/2`.
    Ramp {
        /// The ramp's share of the cam lift, in (0, 1).
        u_r: f64,
    },
}

impl Transfer {
    /// `T(u)`, extended beyond `[0, 1]` by continuing the end pieces.
    #[inline]
    pub fn value(self, u: f64) -> f64 {
        match self {
            Transfer::Linear => u,
            Transfer::Ramp { u_r } => {
                let k = 1.0 - 0.5 * u_r;
                if u < 0.0 {
                    0.0
                } else if u < u_r {
                    u * u / (2.0 * u_r * k)
                } else {
                    (u - 0.5 * u_r) / k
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
                let k = 1.0 - 0.5 * u_r;
                if u < 0.0 {
                    0.0
                } else if u < u_r {
                    u / (u_r * k)
                } else {
                    1.0 / k
                }
            }
        }
    }

    /// `T⁻¹(t)` for `t ≥ 0` (negative `t` maps to 0 for the ramp, linearly for the line).
    #[inline]
    pub fn inverse(self, t: f64) -> f64 {
        match self {
            Transfer::Linear => t,
            Transfer::Ramp { u_r } => {
                let k = 1.0 - 0.5 * u_r;
                let t_r = 0.5 * u_r / k;
                if t <= 0.0 {
                    0.0
                } else if t < t_r {
                    (2.0 * u_r * k * t).sqrt()
                } else {
                    t * k + 0.5 * u_r
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_is_c1_and_inverts() {
        let t = Transfer::Ramp { u_r: 0.2 };
        assert_eq!(t.value(0.0), 0.0);
        assert!((t.value(1.0) - 1.0).abs() < 1e-15);
        assert_eq!(t.slope(0.0), 0.0);
        let e = 1e-9;
        assert!((t.value(0.2 - e) - t.value(0.2 + e)).abs() < 1e-8);
        assert!((t.slope(0.2 - e) - t.slope(0.2 + e)).abs() < 1e-8);
        for k in 0..=100 {
            let u = k as f64 / 100.0;
            assert!((t.inverse(t.value(u)) - u).abs() < 1e-12, "u = {u}");
            assert!((Transfer::Linear.inverse(Transfer::Linear.value(u)) - u).abs() < 1e-15);
        }
    }
}
