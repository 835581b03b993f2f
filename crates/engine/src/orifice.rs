//! Compressible isentropic flow through an orifice (a valve's effective area) from a
//! stagnation state upstream to a static pressure downstream, choked or subsonic (Heywood
//! 1988, Appendix C):
//!
//! `ṁ = A·p₀/√(R·T₀) · Ψ(p/p₀)`, with
//! `Ψ = √(2γ/(γ−1)·(π^(2/γ) − π^((γ+1)/γ)))` above the critical ratio
//! `π* = (2/(γ+1))^(γ/(γ−1))` and `Ψ* = √γ·(2/(γ+1))^((γ+1)/(2(γ−1)))` at or below it.

/// The flow function Ψ of pressure ratio `ratio` = downstream / upstream (≤ 1) and γ.
pub fn psi(ratio: f64, gamma: f64) -> f64 {
    let crit = (2.0 / (gamma + 1.0)).powf(gamma / (gamma - 1.0));
    if ratio <= crit {
        gamma.sqrt() * (2.0 / (gamma + 1.0)).powf((gamma + 1.0) / (2.0 * (gamma - 1.0)))
    } else if ratio >= 1.0 {
        0.0
    } else {
        let v = 2.0 * gamma / (gamma - 1.0)
            * (ratio.powf(2.0 / gamma) - ratio.powf((gamma + 1.0) / gamma));
        v.max(0.0).sqrt()
    }
}

/// Mass flow (kg/s) through effective area `area` (m²) from stagnation `p0` (Pa), `t0` (K) of
/// a gas with constant `r` and ratio `gamma` into static pressure `p` (Pa); zero when `p ≥ p0`.
pub fn mass_flow(area: f64, p0: f64, t0: f64, r: f64, gamma: f64, p: f64) -> f64 {
    if area <= 0.0 || p >= p0 {
        return 0.0;
    }
    area * p0 / (r * t0).sqrt() * psi(p / p0, gamma)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The nozzle's textbook values: γ = 1.4 chokes below 0.528282 with Ψ* = 0.684731;
    /// subsonic flow against the energy equation (exit velocity from the enthalpy drop and the
    /// isentropic density), which is a second derivation of the same flow.
    #[test]
    fn flow_in_both_regimes() {
        let g = 1.4;
        let crit = (2.0 / 2.4f64).powf(3.5);
        assert!((crit - 0.528_282).abs() < 1e-6);
        assert!((psi(0.3, g) - 0.684_731).abs() < 1e-6);
        assert!((psi(crit, g) - psi(crit * 1.000_001, g)).abs() < 1e-6);
        let (p0, t0, r, a) = (2.0e5, 400.0, 287.0, 1e-4);
        for ratio in [0.6f64, 0.8, 0.95, 0.999] {
            let p = ratio * p0;
            let t = t0 * ratio.powf((g - 1.0) / g);
            let cp = g * r / (g - 1.0);
            let vel = (2.0 * cp * (t0 - t)).sqrt();
            let rho = p / (r * t);
            let want = a * rho * vel;
            let got = mass_flow(a, p0, t0, r, g, p);
            assert!((got / want - 1.0).abs() < 1e-12, "{ratio}");
        }
        // Choked: the sonic throat, ρ*·a*·A.
        let ts = t0 * 2.0 / (g + 1.0);
        let rhos = p0 / (r * t0) * (2.0 / (g + 1.0)).powf(1.0 / (g - 1.0));
        let want = a * rhos * (g * r * ts).sqrt();
        assert!((mass_flow(a, p0, t0, r, g, 0.2 * p0) / want - 1.0).abs() < 1e-12);
        assert_eq!(mass_flow(a, p0, t0, r, g, p0), 0.0);
    }
}
