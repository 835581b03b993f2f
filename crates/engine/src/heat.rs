//! Heat release and wall heat transfer.
//!
//! Heat release: the Wiebe function `x_b = 1 − exp(−a·((θ − θ₀)/Δθ)^(m+1))`, normalised here
//! by its value at the end, `1 − e^(−a)`, so that the fuel burns completely within Δθ (Wiebe
//! 1970; Heywood 1988, §9.2.1).
//!
//! Wall heat: Woschni's correlation (Woschni, SAE 670931, 1967; Heywood 1988, §12.4.3)
//! `h = 3.26·B^−0.2·p^0.8·T^−0.55·w^0.8` W/(m²·K) with B in m, p in kPa, T in K, and the gas
//! velocity `w = C₁·S̄_p + C₂·(V_d·T_r/(p_r·V_r))·(p − p_mot)` m/s: C₁ = 6.18 while a valve is
//! open, 2.28 while closed; C₂ = 3.24e-3 m/(s·K) from the start of combustion to the first
//! valve opening, else 0; the reference state (r) is the trapped charge at the start of
//! combustion, the motored pressure `p_mot = p_r·(V_r/V)^γ_r`.

/// A Wiebe heat release.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wiebe {
    /// Start of combustion, crank degrees from gas-exchange TDC (firing TDC is 360°).
    pub start_deg: f64,
    /// Combustion duration, crank degrees.
    pub duration_deg: f64,
    /// Efficiency parameter `a` (5 for 99.3 % burned at the end of the unnormalised curve).
    pub a: f64,
    /// Form factor `m`.
    pub m: f64,
}

impl Wiebe {
    /// Burned fraction and its rate (per crank degree) at `deg`, in `[start, start + duration]`.
    pub fn fraction(&self, deg: f64) -> (f64, f64) {
        let u = ((deg - self.start_deg) / self.duration_deg).clamp(0.0, 1.0);
        let norm = 1.0 - (-self.a).exp();
        let e = (-self.a * u.powf(self.m + 1.0)).exp();
        let rate = if u > 0.0 && u < 1.0 {
            self.a * (self.m + 1.0) * u.powf(self.m) * e / self.duration_deg / norm
        } else {
            0.0
        };
        ((1.0 - e) / norm, rate)
    }
}

/// Woschni's heat transfer coefficient, W/(m²·K): bore `b` (m), pressure `p` (Pa), gas
/// temperature `t` (K), characteristic gas velocity `w` (m/s).
pub fn woschni_h(b: f64, p: f64, t: f64, w: f64) -> f64 {
    3.26 * b.powf(-0.2) * (p / 1000.0).powf(0.8) * t.powf(-0.55) * w.max(0.0).powf(0.8)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wiebe_burns_all_and_its_rate_integrates() {
        let w = Wiebe {
            start_deg: 340.0,
            duration_deg: 50.0,
            a: 5.0,
            m: 2.0,
        };
        assert_eq!(w.fraction(330.0).0, 0.0);
        assert!((w.fraction(390.0).0 - 1.0).abs() < 1e-15);
        // Midpoint rule of the rate against the fraction itself.
        let n = 20_000;
        let h = 50.0 / n as f64;
        let sum: f64 = (0..n)
            .map(|i| w.fraction(340.0 + (i as f64 + 0.5) * h).1 * h)
            .sum();
        assert!((sum - 1.0).abs() < 1e-7, "{sum}");
    }

    /// Woschni's coefficient at B = 0.1 m, 5 MPa, 2000 K, 10 m/s, worked by hand:
    /// 3.26 · 1.5849 · 912.07 · 0.015240 · 6.3096 = 453.76 W/(m²·K).
    #[test]
    fn woschni_point() {
        assert!((woschni_h(0.1, 5.0e6, 2000.0, 10.0) - 453.761).abs() < 1e-2);
        assert_eq!(woschni_h(0.1, 5.0e6, 2000.0, -1.0), 0.0);
    }
}
