//! Ideal-gas properties of the two gases the model tracks: the fresh charge (air; the fuel's
//! share of the mass and of the properties is left out) and the burned gas (the products of a
//! stoichiometric iso-octane flame: 8 CO₂ + 9 H₂O + 47 N₂ per C₈H₁₈).
//!
//! Each species' heat capacity is a NASA 7-coefficient polynomial (two ranges joined at
//! 1000 K), from the GRI-Mech 3.0 thermodynamic data (Smith et al., 1999; the form of McBride,
//! Zehe and Gordon, NASA/TP-2002-211556). A mixture of fixed composition is the mole-weighted
//! sum of its species' polynomials. Enthalpies are sensible, zero at 298.15 K; internal
//! energy is `u = h − R·T`.

use crate::EngineError;

/// Universal gas constant, J/(mol·K).
pub const R_UNIVERSAL: f64 = 8.314_462_618;
/// Reference temperature of the sensible enthalpy, K.
pub const T_REF: f64 = 298.15;
/// Range of the property fits, K.
pub const T_RANGE: [f64; 2] = [200.0, 3500.0];
const T_MID: f64 = 1000.0;

/// A species: molar mass (kg/mol) and its NASA polynomials `[low (200–1000 K), high]`.
struct Species {
    molar_mass: f64,
    low: [f64; 7],
    high: [f64; 7],
}

const N2: Species = Species {
    molar_mass: 0.028_013_4,
    low: [
        3.298677,
        1.4082404e-3,
        -3.963222e-6,
        5.641515e-9,
        -2.444854e-12,
        -1020.8999,
        3.950372,
    ],
    high: [
        2.92664,
        1.4879768e-3,
        -5.68476e-7,
        1.0097038e-10,
        -6.753351e-15,
        -922.7977,
        5.980528,
    ],
};
const O2: Species = Species {
    molar_mass: 0.031_998_8,
    low: [
        3.78245636,
        -2.99673416e-3,
        9.84730201e-6,
        -9.68129509e-9,
        3.24372837e-12,
        -1063.94356,
        3.65767573,
    ],
    high: [
        3.28253784,
        1.48308754e-3,
        -7.57966669e-7,
        2.09470555e-10,
        -2.16717794e-14,
        -1088.45772,
        5.45323129,
    ],
};
const CO2: Species = Species {
    molar_mass: 0.044_009_5,
    low: [
        2.35677352,
        8.98459677e-3,
        -7.12356269e-6,
        2.45919022e-9,
        -1.43699548e-13,
        -48371.9697,
        9.90105222,
    ],
    high: [
        3.85746029,
        4.41437026e-3,
        -2.21481404e-6,
        5.23490188e-10,
        -4.72084164e-14,
        -48759.166,
        2.27163806,
    ],
};
const H2O: Species = Species {
    molar_mass: 0.018_015_3,
    low: [
        4.19864056,
        -2.0364341e-3,
        6.52040211e-6,
        -5.48797062e-9,
        1.77197817e-12,
        -30293.7267,
        -0.849032208,
    ],
    high: [
        3.03399249,
        2.17691804e-3,
        -1.64072518e-7,
        -9.7041987e-11,
        1.68200992e-14,
        -30004.2971,
        4.9667701,
    ],
};

/// An ideal gas of fixed composition with temperature-dependent heat capacity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gas {
    /// Specific gas constant, J/(kg·K).
    pub r: f64,
    low: [f64; 5],
    high: [f64; 5],
    /// `H/R` at 298.15 K (low range) and the offset that makes the high range meet the low
    /// one at 1000 K: the sensible enthalpy is continuous.
    h_ref: f64,
    h_join: f64,
}

impl Gas {
    fn mix(parts: &[(f64, &Species)]) -> Gas {
        let total: f64 = parts.iter().map(|p| p.0).sum();
        let (mut low, mut high, mut molar) = ([0.0; 5], [0.0; 5], 0.0);
        for (n, s) in parts {
            let x = n / total;
            molar += x * s.molar_mass;
            for i in 0..5 {
                low[i] += x * s.low[i];
                high[i] += x * s.high[i];
            }
        }
        let mut g = Gas {
            r: R_UNIVERSAL / molar,
            low,
            high,
            h_ref: 0.0,
            h_join: 0.0,
        };
        g.h_ref = poly_h(&g.low, T_REF);
        g.h_join = poly_h(&g.low, T_MID) - poly_h(&g.high, T_MID);
        g
    }

    /// Air: 21 % O₂, 79 % N₂ by volume.
    pub fn air() -> Gas {
        Gas::mix(&[(0.21, &O2), (0.79, &N2)])
    }

    /// Stoichiometric iso-octane products: 8 CO₂ + 9 H₂O + 47 N₂.
    pub fn burned() -> Gas {
        Gas::mix(&[(8.0, &CO2), (9.0, &H2O), (47.0, &N2)])
    }

    /// Heat capacity at constant pressure, J/(kg·K).
    pub fn cp(&self, t: f64) -> f64 {
        let a = if t < T_MID { &self.low } else { &self.high };
        self.r * (a[0] + t * (a[1] + t * (a[2] + t * (a[3] + t * a[4]))))
    }

    /// Heat capacity at constant volume, J/(kg·K).
    pub fn cv(&self, t: f64) -> f64 {
        self.cp(t) - self.r
    }

    /// Sensible enthalpy, J/kg, zero at 298.15 K.
    pub fn h(&self, t: f64) -> f64 {
        let hr = if t < T_MID {
            poly_h(&self.low, t)
        } else {
            poly_h(&self.high, t) + self.h_join
        };
        self.r * (hr - self.h_ref)
    }

    /// Internal energy `h − R·T`, J/kg.
    pub fn u(&self, t: f64) -> f64 {
        self.h(t) - self.r * t
    }
}

/// `H/R` of a polynomial at `t` (no formation constant: the enthalpy is sensible).
fn poly_h(a: &[f64; 5], t: f64) -> f64 {
    t * (a[0] + t * (a[1] / 2.0 + t * (a[2] / 3.0 + t * (a[3] / 4.0 + t * a[4] / 5.0))))
}

/// The two gases and their mixture by burned mass fraction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gases {
    /// The fresh charge.
    pub fresh: Gas,
    /// The burned gas.
    pub burned: Gas,
}

impl Default for Gases {
    fn default() -> Self {
        Gases {
            fresh: Gas::air(),
            burned: Gas::burned(),
        }
    }
}

impl Gases {
    /// Gas constant of a mixture with burned mass fraction `x`, J/(kg·K).
    pub fn r(&self, x: f64) -> f64 {
        (1.0 - x) * self.fresh.r + x * self.burned.r
    }
    /// cp of the mixture, J/(kg·K).
    pub fn cp(&self, x: f64, t: f64) -> f64 {
        (1.0 - x) * self.fresh.cp(t) + x * self.burned.cp(t)
    }
    /// cv of the mixture, J/(kg·K).
    pub fn cv(&self, x: f64, t: f64) -> f64 {
        self.cp(x, t) - self.r(x)
    }
    /// Ratio of heat capacities.
    pub fn gamma(&self, x: f64, t: f64) -> f64 {
        let cp = self.cp(x, t);
        cp / (cp - self.r(x))
    }
    /// Sensible enthalpy of the mixture, J/kg.
    pub fn h(&self, x: f64, t: f64) -> f64 {
        (1.0 - x) * self.fresh.h(t) + x * self.burned.h(t)
    }

    /// The temperature at which the mixture has enthalpy `h` (J/kg), by Newton from `hint`.
    ///
    /// # Tolerance
    ///
    /// Converged when the Newton step is below 1e-9 K.
    ///
    /// # Errors
    ///
    /// [`EngineError::Integration`] when the temperature leaves the range of the fits.
    pub fn t_of_h(&self, x: f64, h: f64, hint: f64) -> Result<f64, EngineError> {
        let mut t = hint.clamp(T_RANGE[0], T_RANGE[1]);
        for _ in 0..50 {
            let step = (self.h(x, t) - h) / self.cp(x, t);
            t -= step;
            if !(T_RANGE[0]..=T_RANGE[1]).contains(&t) {
                break;
            }
            if step.abs() < 1e-9 {
                return Ok(t);
            }
        }
        Err(EngineError::Integration {
            crank_deg: f64::NAN,
            reason: format!(
                "a port's enthalpy {h:.6e} J/kg has no temperature within {}..{} K",
                T_RANGE[0], T_RANGE[1]
            ),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// cp at 298.15 K against the JANAF tables (J/(mol·K)): N₂ 29.124, O₂ 29.376, CO₂ 37.135,
    /// H₂O(g) 33.588. The GRI fit of N₂ is the farthest off, 0.18 % low (29.071).
    #[test]
    fn species_cp_matches_janaf_at_298() {
        for (s, janaf) in [(&N2, 29.124), (&O2, 29.376), (&CO2, 37.135), (&H2O, 33.588)] {
            let g = Gas::mix(&[(1.0, s)]);
            let molar_cp = g.cp(T_REF) * s.molar_mass;
            assert!((molar_cp - janaf).abs() < 0.06, "{molar_cp} vs {janaf}");
        }
    }

    /// The two ranges meet at 1000 K (cp within 0.1 %); h is continuous by construction and
    /// its derivative is cp (central difference).
    #[test]
    fn ranges_join_and_h_integrates_cp() {
        for g in [Gas::air(), Gas::burned()] {
            let lo = g.r
                * (g.low[0]
                    + 1000.0
                        * (g.low[1]
                            + 1000.0 * (g.low[2] + 1000.0 * (g.low[3] + 1000.0 * g.low[4]))));
            assert!((lo / g.cp(1000.0) - 1.0).abs() < 1e-3);
            for t in [300.0, 700.0, 999.0, 1001.0, 2500.0] {
                let d = (g.h(t + 0.01) - g.h(t - 0.01)) / 0.02;
                assert!((d / g.cp(t) - 1.0).abs() < 1e-6, "{t}");
            }
            assert!(g.h(T_REF).abs() < 1e-9);
        }
    }

    /// Air of 21 % O₂ and 79 % N₂: R = 8.314462618 / 0.02885029 = 288.19 J/(kg·K) (textbook
    /// air, with its argon, is 287.0); γ = 1.400 at 300 K, 1.336 at 1000 K (air tables).
    #[test]
    fn air_constants() {
        let g = Gases::default();
        assert!((g.fresh.r - 288.193).abs() < 0.01, "{}", g.fresh.r);
        assert!((g.gamma(0.0, 300.0) - 1.400).abs() < 2e-3);
        assert!((g.gamma(0.0, 1000.0) - 1.336).abs() < 3e-3);
        assert!(g.burned.r > g.fresh.r);
    }

    #[test]
    fn temperature_from_enthalpy_round_trips() {
        let g = Gases::default();
        for (x, t) in [(0.0, 250.0), (0.3, 900.0), (1.0, 1800.0)] {
            let back = g.t_of_h(x, g.h(x, t), 500.0).expect("converges");
            assert!((back - t).abs() < 1e-6);
        }
        assert!(g.t_of_h(0.0, 1e9, 500.0).is_err());
    }
}
