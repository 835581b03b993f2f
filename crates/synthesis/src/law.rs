//! Motion laws (normalised rise).
//!
//! A law is a normalised rise `s(u)` from `s(0) = 0` to `s(1) = 1` over `u ∈ [0, 1]`, given with
//! its exact analytic derivatives `s′`, `s″`, `s‴` (per unit of `u`). A segment of an input lift
//! curve with lift step `Δ` over the angle `β` is `h = h₀ + Δ · s((θ − θ₀)/β)`, so its velocity,
//! acceleration and jerk are `Δ s′/β`, `Δ s″/β²` and `Δ s‴/β³`.
//!
//! The dimensionless coefficients of [`LawCoefficients`] are the closed forms of
//! docs/conventions.md (Motion laws) (there printed to 4–5 digits):
//!
//! | law | Cv | Ca (±) | Cj = max abs(s‴) |
//! |---|---|---|---|
//! | cycloidal | 2 | 2π | 4π² (jumps at the ends) |
//! | 3-4-5 | 15/8 | 10/√3 | 60 (jumps at the ends) |
//! | 4-5-6-7 | 35/16 | 84√5/25 | 52.5 (zero at the ends) |
//! | modified sine | 4π/(π+4) | 4π²/(π+4) | 16π³/(π+4) |
//! | modified trapezoid | 2 | 8π/(π+2) | 32π²/(π+2) |
//! | harmonic | π/2 | π²/2 (jumps at the ends) | π³/2 |
//! | 6-7-8-9-10-11 | 693/256 | 24640/2187 | 3465/32 (zero at the ends) |
//!
//! Every law here is point-symmetric about `(1/2, 1/2)`: `s(1 − u) = 1 − s(u)`. So a fall
//! `h₀ + Δ s(u)` with `Δ < 0` is the time-reversed rise, and `ca_min = −ca_max`. All laws but the
//! harmonic one start and end with zero acceleration, so they join a dwell with continuous
//! acceleration (C2); cycloidal, 3-4-5 and the modified laws have a jerk jump there, 4-5-6-7 does
//! not (C3), and 6-7-8-9-10-11 joins it with its first five derivatives zero (C5).
//!
//! # Why 6-7-8-9-10-11: flanks for the seating ramp
//!
//! The cam synthesis inverts the transfer law, `h1 = H1·T⁻¹(v/V_max)` (docs/conventions.md: Synthesis), and the
//! eccentric synthesis does the same along its own motion. The seating ramp
//! ([`crate::Transfer::SeatingRamp`]) has `T(0) = T′(0) = T″(0) = 0`, `T‴(0) ≠ 0`: `T ≈ a·u³`
//! near zero, and `T⁻¹(w) = (w/a)^(1/3)·(1 + c₁(w/a)^(1/3) + …)`. A flank that leaves zero lift
//! as `v ≈ A·θ^p` then gives a disk lift `h ∝ θ^(p/3)·(1 + O(θ))`. The pitch curve's curvature
//! is bounded exactly when `h″` is, i.e. `p/3 ≥ 2`: `p = 4` (4-5-6-7, the acceleration laws)
//! gives `θ^(4/3)` with `h″ ∝ θ^(−2/3)`, unbounded; `p = 5` still `θ^(−1/3)`; `p = 6` gives
//! `h = c₂θ² + c₃θ³ + …` (the powers of `θ^(1/3)` cancel because `v` is a series in θ), a
//! regular disk whose lift starts like the 4-5-6-7 cam under the cubic ramp (`θ^(4/2)`). So the
//! flank must have `s′ = s″ = s‴ = s⁗ = s⁽⁵⁾ = 0` at `u = 0` and, for a fall into a dwell, at
//! `u = 1`: ten conditions with `s(0) = 0`, `s(1) = 1`, twelve in all, so the lowest-degree
//! polynomial is of degree 11, `s′ = 2772·u⁵(1 − u)⁵` (the C5 "smoothstep"; `2772 = 11!/(5!·5!)`
//! makes `s(1) = 1`). Its coefficients, with `w = u(1 − u)`:
//!
//! - `s″ = 13860·w⁴·(1 − 2u)`, extreme at `u = 1/2 ∓ 1/6`: `ca = 13860·(2/9)⁴/3 = 24640/2187`;
//! - `s‴ = 13860·w³·(18(u − 1/2)² − 1/2)`, largest `|s‴|` at `u = 1/2`: `13860/128 = 3465/32`
//!   (the other extremes, at `(u − 1/2)² = 1/12`, are `13860/216 = 64.17`);
//! - `cv = s′(1/2) = 2772/1024 = 693/256`.
//!
//! The price is a larger `ca` than 4-5-6-7 (11.27 against 7.51): the same acceleration limit
//! needs flanks √(11.27/7.51) = 1.22 times longer.
//!
//! Besides these closed-form laws, [`Law::Acceleration`] holds an acceleration-based law
//! ([`AccelerationLaw`], module [`crate::accel`]): `s″` a spline through control values,
//! integrated twice and closed exactly. It is shared behind an [`Arc`], so a `Law` is cheap to
//! clone (but no longer `Copy`). It need not be point-symmetric: [`Law::reversed`] gives the
//! mirror-image law for a fall.

pub use crate::accel::{AccelerationLaw, EndJerk};
pub use crate::polylaw::{PolyTop, PolynomialLaw};
use crate::ramp::RampedLaw;
use crate::SynthesisError;
use hvvt_geometry::Jet;
use std::f64::consts::PI;
use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

/// A normalised motion law (rise from 0 to 1 over a unit interval).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Law {
    /// Cycloidal: `s = u − sin(2πu)/(2π)`.
    Cycloidal,
    /// 3-4-5 polynomial: `s = 10u³ − 15u⁴ + 6u⁵`.
    Poly345,
    /// 4-5-6-7 polynomial: `s = 35u⁴ − 84u⁵ + 70u⁶ − 20u⁷`.
    Poly4567,
    /// 6-7-8-9-10-11 polynomial (C5 smoothstep):
    /// `s = u⁶(462 − 1980u + 3465u² − 3080u³ + 1386u⁴ − 252u⁵)`, `s′ = 2772·u⁵(1 − u)⁵`.
    /// Leaves and joins a dwell as `u⁶`: the flank law for [`crate::Transfer::SeatingRamp`]
    /// (see the module docs).
    Poly67891011,
    /// Modified sine: acceleration a quarter sine wave of period 1/2 over `[0, 1/8]`, a half
    /// cosine wave of period 3/2 over `[1/8, 7/8]` (zero at 1/2), a quarter sine wave back to
    /// zero over `[7/8, 1]`. Amplitude `4π²/(π+4)`.
    ModifiedSine,
    /// Modified trapezoid: acceleration a trapezoid whose ramps are quarter sine waves of
    /// period 1/2 (`[0, 1/8]` up, `[1/8, 3/8]` constant, `[3/8, 5/8]` a half cosine down through
    /// zero, `[5/8, 7/8]` constant, `[7/8, 1]` back to zero). Amplitude `8π/(π+2)`.
    ModifiedTrapezoid,
    /// Simple harmonic: `s = (1 − cos πu)/2` (acceleration jumps at both ends).
    Harmonic,
    /// Acceleration-based: `s″` a cubic spline through control values, closed exactly (see
    /// [`crate::accel`]). Zero acceleration at both ends; zero jerk there too with
    /// [`EndJerk::Zero`].
    Acceleration(Arc<AccelerationLaw>),
    /// Polynomial: `s″ = u⁴·Q(u)` with shape coefficients, closed exactly (see
    /// [`crate::polylaw`]); leaves its dwell as `u⁶` like 6-7-8-9-10-11.
    Polynomial(Arc<PolynomialLaw>),
    /// A flank with an opening or closing ramp at its dwell end, the rest shaped by a base law
    /// (see [`crate::ramp`]).
    Ramped(Arc<RampedLaw>),
}

/// The dimensionless extremes of a law's derivatives, closed-form (see the module docs).
///
/// For a segment with lift step `V` (mm) over the angle `β` (rad): maximum velocity `V·cv/β`,
/// accelerations from `V·ca_min/β²` to `V·ca_max/β²`, maximum absolute jerk `V·cj_max/β³`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LawCoefficients {
    /// Maximum of `s′`.
    pub cv: f64,
    /// Maximum of `s″` (positive).
    pub ca_max: f64,
    /// Minimum of `s″` (negative).
    pub ca_min: f64,
    /// Maximum of `|s‴|` over `[0, 1]` (one-sided values at the ends included).
    pub cj_max: f64,
}

/// Angular wavenumber of the quarter-wave ramps of the modified laws (period 1/2).
const K_RAMP: f64 = 4.0 * PI;
/// Angular wavenumber of the middle piece of the modified sine (period 3/2).
const K_SINE_MID: f64 = 4.0 * PI / 3.0;

/// Acceleration amplitude of the modified sine, `4π²/(π + 4)`.
fn modified_sine_amplitude() -> f64 {
    4.0 * PI * PI / (PI + 4.0)
}

/// Acceleration amplitude of the modified trapezoid, `8π/(π + 2)`.
fn modified_trapezoid_amplitude() -> f64 {
    8.0 * PI / (PI + 2.0)
}

impl Law {
    /// Every closed-form law, in the order of the enum ([`Law::Acceleration`] needs control
    /// values, so it is not listed).
    pub const ALL: [Law; 7] = [
        Law::Cycloidal,
        Law::Poly345,
        Law::Poly4567,
        Law::Poly67891011,
        Law::ModifiedSine,
        Law::ModifiedTrapezoid,
        Law::Harmonic,
    ];

    /// The normalised rise and its first three derivatives at `u`.
    ///
    /// Outside `[0, 1]` the law is clamped: `s = 0` below, `s = 1` above, all derivatives 0.
    /// At `u = 0` and `u = 1` the one-sided values from inside the rise are returned (e.g. the
    /// harmonic law's `s″(0) = π²/2`). A NaN `u` gives NaN.
    pub fn eval(&self, u: f64) -> Jet {
        if u < 0.0 {
            return Jet::new(0.0, 0.0, 0.0, 0.0);
        }
        if u > 1.0 {
            return Jet::new(1.0, 0.0, 0.0, 0.0);
        }
        match self {
            Law::Cycloidal => {
                let w = 2.0 * PI;
                let (sn, cs) = (w * u).sin_cos();
                Jet::new(u - sn / w, 1.0 - cs, w * sn, w * w * cs)
            }
            Law::Poly345 => {
                let m = 1.0 - u;
                Jet::new(
                    u * u * u * (10.0 + u * (-15.0 + 6.0 * u)),
                    30.0 * u * u * m * m,
                    60.0 * u * m * (1.0 - 2.0 * u),
                    60.0 * (1.0 + u * (-6.0 + 6.0 * u)),
                )
            }
            Law::Poly4567 => {
                let m = 1.0 - u;
                let w = u * m;
                Jet::new(
                    u * u * u * u * (35.0 + u * (-84.0 + u * (70.0 - 20.0 * u))),
                    140.0 * w * w * w,
                    420.0 * w * w * (1.0 - 2.0 * u),
                    840.0 * w * (1.0 + u * (-5.0 + 5.0 * u)),
                )
            }
            Law::Poly67891011 => mirrored(u, poly_6_to_11_first_half),
            Law::Harmonic => {
                let (sn, cs) = (PI * u).sin_cos();
                Jet::new(
                    0.5 * (1.0 - cs),
                    0.5 * PI * sn,
                    0.5 * PI * PI * cs,
                    -0.5 * PI * PI * PI * sn,
                )
            }
            Law::ModifiedSine => mirrored(u, modified_sine_first_half),
            Law::ModifiedTrapezoid => mirrored(u, modified_trapezoid_first_half),
            Law::Acceleration(a) => a.eval(u),
            Law::Polynomial(p) => p.eval(u),
            Law::Ramped(r) => r.eval(u),
        }
    }

    /// An acceleration-based law (shared behind an [`Arc`]).
    pub fn acceleration(law: AccelerationLaw) -> Law {
        Law::Acceleration(Arc::new(law))
    }

    /// A polynomial law (shared behind an [`Arc`]).
    pub fn polynomial(law: PolynomialLaw) -> Law {
        Law::Polynomial(Arc::new(law))
    }

    /// The ramped law inside, if this flank has a ramp.
    pub fn as_ramped(&self) -> Option<&RampedLaw> {
        match self {
            Law::Ramped(r) => Some(r),
            _ => None,
        }
    }

    /// The acceleration-based law inside, if this is one.
    pub fn as_acceleration(&self) -> Option<&AccelerationLaw> {
        match self {
            Law::Acceleration(a) => Some(a),
            _ => None,
        }
    }

    /// The time-reversed law `1 − s(1 − u)` (acceleration `−s″(1 − u)`): the law of a fall
    /// that mirrors a rise. The closed-form laws are point-symmetric, so they are their own
    /// reverse.
    pub fn reversed(&self) -> Law {
        match self {
            Law::Acceleration(a) => Law::acceleration(a.reversed()),
            Law::Polynomial(p) => Law::polynomial(p.reversed()),
            Law::Ramped(r) => Law::Ramped(Arc::new(r.reversed())),
            other => other.clone(),
        }
    }

    /// The law's name as a spec writes it: `cycloidal`, `3-4-5`, `4-5-6-7`, `6-7-8-9-10-11`,
    /// `modified-sine`,
    /// `modified-trapezoid`, `harmonic`, `acceleration`, `polynomial`.
    pub fn name(&self) -> &'static str {
        match self {
            Law::Cycloidal => "cycloidal",
            Law::Poly345 => "3-4-5",
            Law::Poly4567 => "4-5-6-7",
            Law::Poly67891011 => "6-7-8-9-10-11",
            Law::ModifiedSine => "modified-sine",
            Law::ModifiedTrapezoid => "modified-trapezoid",
            Law::Harmonic => "harmonic",
            Law::Acceleration(_) => "acceleration",
            Law::Polynomial(_) => "polynomial",
            Law::Ramped(r) => r.base().name(),
        }
    }

    /// The law's velocity, acceleration and jerk coefficients: closed forms, or the exact
    /// piecewise extremes of an acceleration-based law.
    pub fn coefficients(&self) -> LawCoefficients {
        let sym = |cv: f64, ca: f64, cj: f64| LawCoefficients {
            cv,
            ca_max: ca,
            ca_min: -ca,
            cj_max: cj,
        };
        match self {
            Law::Cycloidal => sym(2.0, 2.0 * PI, 4.0 * PI * PI),
            Law::Poly345 => sym(15.0 / 8.0, 10.0 / 3.0f64.sqrt(), 60.0),
            Law::Poly4567 => sym(35.0 / 16.0, 84.0 * 5.0f64.sqrt() / 25.0, 52.5),
            Law::Poly67891011 => sym(693.0 / 256.0, 24640.0 / 2187.0, 3465.0 / 32.0),
            Law::ModifiedSine => {
                let a = modified_sine_amplitude();
                sym(a / PI, a, K_RAMP * a)
            }
            Law::ModifiedTrapezoid => {
                let a = modified_trapezoid_amplitude();
                sym(2.0, a, K_RAMP * a)
            }
            Law::Harmonic => sym(PI / 2.0, PI * PI / 2.0, PI * PI * PI / 2.0),
            Law::Acceleration(a) => a.coefficients(),
            Law::Polynomial(p) => p.coefficients(),
            Law::Ramped(r) => r.coefficients(),
        }
    }

    /// Whether the law starts and ends with zero acceleration, i.e. joins a dwell (or a law that
    /// also has this property) with continuous acceleration. False only for [`Law::Harmonic`].
    pub fn zero_end_acceleration(&self) -> bool {
        !matches!(self, Law::Harmonic)
    }

    /// Whether the law also starts and ends with zero jerk, so that it joins a dwell with
    /// continuous jerk (C3): [`Law::Poly4567`], [`Law::Poly67891011`] and acceleration laws
    /// with [`EndJerk::Zero`].
    pub fn zero_end_jerk(&self) -> bool {
        match self {
            Law::Poly4567 | Law::Poly67891011 => true,
            Law::Acceleration(a) => a.ends() == EndJerk::Zero,
            Law::Polynomial(p) => p.zero_end_jerk(),
            Law::Ramped(r) => r.zero_end_jerk(),
            _ => false,
        }
    }

    /// Parses a law name for a given curve and segment, so that an unknown name is reported
    /// where it occurs.
    ///
    /// Accepts the names of [`Law::name`] of the closed-form laws, ignoring ASCII case and
    /// surrounding white space, and `polynomial`, which gives the shape-free polynomial law
    /// with a free top ([`PolynomialLaw::new`] with no coefficients; a spec's `coefficients`
    /// and `top` are read by the binary).
    ///
    /// # Errors
    ///
    /// [`SynthesisError::InputCurve`] for an unknown name (the reason lists the valid names)
    /// and for `acceleration`, which needs control values ([`AccelerationLaw::new`]).
    pub fn parse(curve: &str, segment: Option<usize>, name: &str) -> Result<Law, SynthesisError> {
        let key = name.trim();
        let fail = |reason: String| SynthesisError::InputCurve {
            curve: curve.to_string(),
            segment,
            reason,
        };
        if key.eq_ignore_ascii_case("acceleration") {
            return Err(fail(
                "the acceleration law needs its control values (acceleration = [...])".to_string(),
            ));
        }
        if key.eq_ignore_ascii_case("polynomial") {
            // No shape coefficients: the lowest-degree free-top rise (Q of degree 1).
            return PolynomialLaw::new(&[], PolyTop::Free)
                .map(Law::polynomial)
                .map_err(|e| e.located(curve, segment));
        }
        Law::ALL
            .iter()
            .find(|l| l.name().eq_ignore_ascii_case(key))
            .cloned()
            .ok_or_else(|| {
                fail(format!(
                    "unknown motion law \"{name}\"; valid laws are {}, acceleration, polynomial",
                    Law::ALL.map(|l| l.name()).join(", ")
                ))
            })
    }
}

impl fmt::Display for Law {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl From<AccelerationLaw> for Law {
    fn from(law: AccelerationLaw) -> Law {
        Law::acceleration(law)
    }
}

impl FromStr for Law {
    type Err = SynthesisError;

    /// Parses [`Law::name`]s (ASCII case ignored). The error is an
    /// [`SynthesisError::InputCurve`] of curve `input` with no segment; use [`Law::parse`] to
    /// name the curve and segment.
    fn from_str(s: &str) -> Result<Law, SynthesisError> {
        Law::parse("input", None, s)
    }
}

/// Evaluates a point-symmetric law from its first half: `s(u) = 1 − s(1 − u)` for `u > 1/2`
/// (so `s′` and `s‴` are even about 1/2 and `s″` is odd).
fn mirrored(u: f64, half: fn(f64) -> Jet) -> Jet {
    if u <= 0.5 {
        half(u)
    } else {
        let j = half(1.0 - u);
        Jet::new(1.0 - j.v, j.d1, -j.d2, j.d3)
    }
}

/// The 6-7-8-9-10-11 law on `[0, 1/2]` (the expanded lift loses digits near `u = 1`, where
/// `1 − s` is tiny: the mirror keeps the fall's last micrometres exact).
fn poly_6_to_11_first_half(u: f64) -> Jet {
    let w = u * (1.0 - u);
    let (w2, t) = (w * w, u - 0.5);
    let u3 = u * u * u;
    Jet::new(
        u3 * u3 * (462.0 + u * (-1980.0 + u * (3465.0 + u * (-3080.0 + u * (1386.0 - 252.0 * u))))),
        2772.0 * w2 * w2 * w,
        13860.0 * w2 * w2 * (1.0 - 2.0 * u),
        13860.0 * w2 * w * (18.0 * t * t - 0.5),
    )
}

/// The quarter-sine ramp `s″ = a sin(4πu)` on `[0, 1/8]`, integrated from rest at 0.
fn ramp(a: f64, u: f64) -> Jet {
    let k = K_RAMP;
    let (sn, cs) = (k * u).sin_cos();
    Jet::new(
        a * (u / k - sn / (k * k)),
        a * (1.0 - cs) / k,
        a * sn,
        a * k * cs,
    )
}

/// Modified sine on `[0, 1/2]`.
fn modified_sine_first_half(u: f64) -> Jet {
    let a = modified_sine_amplitude();
    if u <= 0.125 {
        return ramp(a, u);
    }
    // End of the ramp: s′ = a/k, s = a (1/(8k) − 1/k²).
    let k = K_RAMP;
    let v1 = a / k;
    let s1 = a * (0.125 / k - 1.0 / (k * k));
    let m = K_SINE_MID;
    let w = u - 0.125;
    let (sn, cs) = (m * w).sin_cos();
    Jet::new(
        s1 + v1 * w + a * (1.0 - cs) / (m * m),
        v1 + a * sn / m,
        a * cs,
        -a * m * sn,
    )
}

/// Modified trapezoid on `[0, 1/2]`.
fn modified_trapezoid_first_half(u: f64) -> Jet {
    let a = modified_trapezoid_amplitude();
    if u <= 0.125 {
        return ramp(a, u);
    }
    let k = K_RAMP;
    let v1 = a / k;
    let s1 = a * (0.125 / k - 1.0 / (k * k));
    if u <= 0.375 {
        let w = u - 0.125;
        return Jet::new(s1 + v1 * w + 0.5 * a * w * w, v1 + a * w, a, 0.0);
    }
    // End of the constant piece (length 1/4).
    let v2 = v1 + 0.25 * a;
    let s2 = s1 + 0.25 * v1 + a / 32.0;
    let w = u - 0.375;
    let (sn, cs) = (k * w).sin_cos();
    Jet::new(
        s2 + v2 * w + a * (1.0 - cs) / (k * k),
        v2 + a * sn / k,
        a * cs,
        -a * k * sn,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Where each law's extremes lie: (u of max s′, u of max s″, u of min s″, u of max |s‴|).
    fn known_locations(law: &Law) -> (f64, f64, f64, f64) {
        match law {
            Law::Cycloidal => (0.5, 0.25, 0.75, 0.0),
            Law::Poly345 => {
                let d = 3.0f64.sqrt() / 6.0;
                (0.5, 0.5 - d, 0.5 + d, 0.0)
            }
            Law::Poly4567 => {
                let d = 0.5 / 5.0f64.sqrt();
                (0.5, 0.5 - d, 0.5 + d, 0.5)
            }
            Law::Poly67891011 => (0.5, 1.0 / 3.0, 2.0 / 3.0, 0.5),
            Law::ModifiedSine => (0.5, 0.125, 0.875, 0.0),
            Law::ModifiedTrapezoid => (0.5, 0.25, 0.75, 0.0),
            Law::Harmonic => (0.5, 0.0, 1.0, 0.5),
            Law::Acceleration(_) | Law::Polynomial(_) | Law::Ramped(_) => {
                unreachable!("not in Law::ALL")
            }
        }
    }

    /// docs/conventions.md's table as printed: (Cv, Ca, Cj), each with half a unit of its last printed digit.
    fn design_table(law: &Law) -> Option<[(f64, f64); 3]> {
        match law {
            Law::Cycloidal => Some([(2.0, 0.0), (2.0 * PI, 0.0), (4.0 * PI * PI, 0.0)]),
            Law::Poly345 => Some([(1.875, 5e-4), (5.7735, 5e-5), (60.0, 0.0)]),
            Law::Poly4567 => Some([(2.1875, 5e-5), (7.5132, 5e-5), (52.5, 5e-2)]),
            Law::ModifiedSine => Some([(1.7596, 5e-5), (5.5280, 5e-5), (69.466, 5e-4)]),
            Law::ModifiedTrapezoid => Some([(2.0, 0.0), (4.8881, 5e-5), (61.426, 5e-4)]),
            Law::Harmonic
            | Law::Poly67891011
            | Law::Acceleration(_)
            | Law::Polynomial(_)
            | Law::Ramped(_) => None,
        }
    }

    #[test]
    fn closed_forms_match_the_design_table() {
        for law in Law::ALL {
            let Some(table) = design_table(&law) else {
                continue;
            };
            let c = law.coefficients();
            for ((val, tol), got) in table.iter().zip([c.cv, c.ca_max, c.cj_max]) {
                assert!(
                    (got - val).abs() <= tol + 1e-12,
                    "{law}: closed form {got} vs table {val}"
                );
            }
            assert_eq!(c.ca_min, -c.ca_max, "{law}");
        }
    }

    #[test]
    fn extremes_at_their_known_locations_equal_the_closed_forms() {
        for law in Law::ALL {
            let c = law.coefficients();
            let (uv, ua, ub, uj) = known_locations(&law);
            assert!((law.eval(uv).d1 - c.cv).abs() < 1e-9, "{law} cv");
            assert!((law.eval(ua).d2 - c.ca_max).abs() < 1e-9, "{law} ca_max");
            assert!((law.eval(ub).d2 - c.ca_min).abs() < 1e-9, "{law} ca_min");
            assert!((law.eval(uj).d3.abs() - c.cj_max).abs() < 1e-9, "{law} cj");
        }
    }

    #[test]
    fn a_dense_scan_never_exceeds_the_closed_forms() {
        let n = 200_000;
        for law in Law::ALL {
            let c = law.coefficients();
            let (mut v, mut a_hi, mut a_lo, mut j) = (f64::MIN, f64::MIN, f64::MAX, 0.0f64);
            for i in 0..=n {
                let e = law.eval(i as f64 / n as f64);
                v = v.max(e.d1);
                a_hi = a_hi.max(e.d2);
                a_lo = a_lo.min(e.d2);
                j = j.max(e.d3.abs());
                assert!(e.d1 >= -1e-15, "{law}: s′ < 0 at {i}");
            }
            let eps = 1e-12;
            assert!(v <= c.cv + eps && v >= c.cv - 1e-6, "{law} cv {v}");
            assert!(a_hi <= c.ca_max + eps && a_hi >= c.ca_max - 1e-6, "{law}");
            assert!(a_lo >= c.ca_min - eps && a_lo <= c.ca_min + 1e-6, "{law}");
            assert!(
                j <= c.cj_max + 1e-11 && j >= c.cj_max - 1e-3,
                "{law} cj {j}"
            );
        }
    }

    #[test]
    fn ends_and_clamping() {
        for law in Law::ALL {
            let (s0, s1) = (law.eval(0.0), law.eval(1.0));
            assert!(s0.v.abs() < 1e-15 && (s1.v - 1.0).abs() < 1e-15, "{law}");
            assert!(s0.d1.abs() < 1e-14 && s1.d1.abs() < 1e-14, "{law}");
            if law.zero_end_acceleration() {
                assert!(s0.d2.abs() < 1e-12 && s1.d2.abs() < 1e-12, "{law}");
            } else {
                assert!(s0.d2.abs() > 1.0 && s1.d2.abs() > 1.0, "{law}");
            }
            assert!((law.eval(0.5).v - 0.5).abs() < 1e-15, "{law} symmetric");
            assert_eq!(law.eval(-0.1), Jet::new(0.0, 0.0, 0.0, 0.0));
            assert_eq!(law.eval(1.1), Jet::new(1.0, 0.0, 0.0, 0.0));
        }
        // Jerk at the ends: zero only for 4-5-6-7.
        assert!(Law::Poly4567.eval(0.0).d3.abs() < 1e-12);
        assert!((Law::Poly345.eval(1.0).d3 - 60.0).abs() < 1e-12);
    }

    #[test]
    fn piecewise_laws_are_c2_at_their_joints() {
        for law in [Law::ModifiedSine, Law::ModifiedTrapezoid] {
            for b in [0.125, 0.375, 0.5, 0.625, 0.875] {
                let (l, r) = (law.eval(b - 1e-13), law.eval(b + 1e-13));
                assert!((l.v - r.v).abs() < 1e-12, "{law} s at {b}");
                assert!((l.d1 - r.d1).abs() < 1e-11, "{law} s′ at {b}");
                assert!((l.d2 - r.d2).abs() < 1e-10, "{law} s″ at {b}");
            }
        }
    }

    #[test]
    fn derivatives_match_central_differences_of_s() {
        let joints = [0.0, 0.125, 0.375, 0.5, 0.625, 0.875, 1.0];
        for law in Law::ALL {
            let s = |u: f64| law.eval(u).v;
            for i in 0..199 {
                let u = (i as f64 + 0.5) / 199.0;
                if joints.iter().any(|b| (u - b).abs() < 2e-3) {
                    continue;
                }
                let e = law.eval(u);
                let h = 1e-5;
                let d1 = (s(u + h) - s(u - h)) / (2.0 * h);
                assert!(
                    (d1 - e.d1).abs() < 1e-8,
                    "{law} s′ at {u}: {d1} vs {}",
                    e.d1
                );
                let h = 1e-4;
                let d2 = (s(u + h) - 2.0 * s(u) + s(u - h)) / (h * h);
                assert!(
                    (d2 - e.d2).abs() < 1e-5,
                    "{law} s″ at {u}: {d2} vs {}",
                    e.d2
                );
                let h = 2e-4;
                let d3 = (s(u + 2.0 * h) - 2.0 * s(u + h) + 2.0 * s(u - h) - s(u - 2.0 * h))
                    / (2.0 * h * h * h);
                // The expanded 6-7-8-9-10-11 lift (coefficients up to 3465) rounds to ~1e-12,
                // ~1e-2 after dividing by 2h³; its s‴ is checked against s″ in its own test.
                let tol = if law == Law::Poly67891011 { 2e-2 } else { 5e-3 };
                assert!((d3 - e.d3).abs() < tol, "{law} s‴ at {u}: {d3} vs {}", e.d3);
            }
        }
    }

    #[test]
    fn the_c5_law_leaves_and_joins_its_dwells_as_u_to_the_sixth() {
        let law = Law::Poly67891011;
        // s ≈ 462·u⁶ at both ends (the leading coefficient of the polynomial): the order the
        // seating ramp needs (module docs). 4-5-6-7 is only u⁴ (35·u⁴).
        for u in [1e-2, 2e-2] {
            let lo = law.eval(u).v / u.powi(6);
            let hi = (1.0 - law.eval(1.0 - u).v) / u.powi(6);
            for r in [lo, hi] {
                assert!((r - 462.0).abs() < 462.0 * 11.0 * u, "u {u}: {r}");
            }
            let q = Law::Poly4567.eval(u).v / u.powi(4);
            assert!((q - 35.0).abs() < 35.0 * 3.0 * u, "4-5-6-7 at {u}: {q}");
        }
        // The expanded lift against the integral of s′ = 2772·u⁵(1 − u)⁵ (Simpson, 2000 pieces).
        let n = 2000;
        let h = 1.0 / n as f64;
        let mut acc = 0.0;
        for i in 0..n {
            let f = |x: f64| 2772.0 * (x * (1.0 - x)).powi(5);
            let a = i as f64 * h;
            acc += h / 6.0 * (f(a) + 4.0 * f(a + h / 2.0) + f(a + h));
            let s = law.eval(a + h).v;
            assert!((s - acc).abs() < 1e-12, "s({}) = {s} vs {acc}", a + h);
        }
        // s‴ against central differences of s″, s″ of s′ (truncation h²·s⁽⁵⁾/6 with
        // max |s⁽⁵⁾| = 10395: 2e-6 at h = 1e-5).
        for i in 1..400 {
            let (u, h) = (i as f64 / 400.0, 1e-5);
            let (e, l, r) = (law.eval(u), law.eval(u - h), law.eval(u + h));
            assert!(((r.d2 - l.d2) / (2.0 * h) - e.d3).abs() < 1e-5, "s‴ at {u}");
            assert!(((r.d1 - l.d1) / (2.0 * h) - e.d2).abs() < 1e-5, "s″ at {u}");
        }
        let c = law.coefficients();
        assert_eq!(
            (c.cv, c.ca_max, c.cj_max),
            (2.70703125, 24640.0 / 2187.0, 108.28125)
        );
        assert!(law.zero_end_jerk() && law.zero_end_acceleration());
        assert_eq!("6-7-8-9-10-11".parse::<Law>(), Ok(law));
    }

    /// Largest |curvature| of a disk's pitch curve within `window_deg` of the disk angles
    /// `ends_deg`, sampled at the pitch points and midway between them.
    fn curvature_near(disk: &crate::DiskProfile, ends_deg: &[f64], window_deg: f64) -> f64 {
        let near = |a: f64| {
            let d = a.to_degrees();
            ends_deg.iter().any(|e| {
                let x = (d - e).rem_euclid(360.0);
                x.min(360.0 - x) <= window_deg
            })
        };
        let s = &disk.samples;
        let mut worst = 0.0f64;
        for (k, p) in s.iter().enumerate() {
            if !near(p.angle) {
                continue;
            }
            let next = s[(k + 1) % s.len()].psi;
            let mid = p.psi + hvvt_geometry::wrap_angle(next - p.psi) / 2.0;
            for psi in [p.psi, mid] {
                worst = worst.max(disk.pitch.curvature_at(psi).abs());
            }
        }
        worst
    }

    /// The reference layout under the seating ramp, and the lift curve rise 60° / `top`° at
    /// full lift / fall 60° / dwell, both flanks of `law`.
    fn seating_ramp_case(law: &Law, top: f64) -> (crate::Layout, crate::lift::LiftCurve) {
        use crate::lift::{LiftCurve, Segment};
        let mut input = crate::layout::tests::reference_input();
        input.transfer = crate::Transfer::SeatingRamp { u_r: 0.5 };
        let (layout, _) = crate::Layout::resolve(&input).expect("layout");
        let mut segs = vec![Segment::Rise {
            law: law.clone(),
            duration_deg: 60.0,
            to_mm: None,
        }];
        if top > 0.0 {
            segs.push(Segment::Plateau { duration_deg: top });
        }
        segs.push(Segment::Fall {
            law: law.clone(),
            duration_deg: 60.0,
            to_mm: None,
        });
        segs.push(Segment::Dwell {
            duration_deg: 240.0 - top,
        });
        let curve = LiftCurve::from_segments("disk", 9.0, &segs).expect("curve");
        (layout, curve)
    }

    /// Largest |pitch curvature| of the cam (a 9 mm event of two 60° flanks) within
    /// `window_deg` of its flank ends, at synthesis step `step_deg`.
    fn flank_end_curvature(law: &Law, step_deg: f64, window_deg: f64) -> f64 {
        let (layout, curve) = seating_ramp_case(law, 0.0);
        let cam = crate::synthesize_cam(&layout, |t| curve.eval(t).v, step_deg.to_radians())
            .expect("cam");
        curvature_near(&cam, &[0.0, 120.0], window_deg)
    }

    #[test]
    fn under_the_seating_ramp_the_eccentric_of_c5_flanks_is_regular_at_zero_lift() {
        // The eccentric is solved on the valve lift, which is flat in h2 near zero lift under
        // the seating ramp (T ≈ a·u³): its pitch curve must still converge there (a solver
        // stopping on a 1e-11 mm lift residual left h2 noisy and the curvature grew as the
        // step shrank: 0.116, 0.321, 1.04 /mm at 0.2°, 0.1°, 0.05°, an undercut of the 8 mm
        // roller from 0.1° on). Solved to a bracket on h2 it gives 0.048, 0.043, 0.066 /mm: the
        // remaining spread at 0.05° is the contact solve's own rounding (the lift is still
        // flat in h2 there), far from an undercut.
        let (layout, curve) = seating_ramp_case(&Law::Poly67891011, 120.0);
        let wc = crate::WorkingCurve::synthesize(&layout, 1000).expect("working curve");
        let k: Vec<f64> = [0.2, 0.1, 0.05]
            .iter()
            .map(|st: &f64| {
                let e =
                    crate::synthesize_eccentric(&layout, &wc, |t| curve.eval(t).v, st.to_radians())
                        .expect("eccentric");
                curvature_near(&e, &[0.0, 240.0], 2.0)
            })
            .collect();
        eprintln!("eccentric zero-lift |κ|, 1/mm, at 0.2°/0.1°/0.05°: {k:?}");
        assert!((k[1] / k[0] - 1.0).abs() < 0.2, "{k:?}");
        assert!(k.iter().all(|x| *x < 1.0 / 8.0), "pitch radii {k:?} (1/mm)");
    }

    #[test]
    fn under_the_seating_ramp_the_c5_law_gives_bounded_pitch_curvature_where_4567_does_not() {
        // θ^(4/3) (4-5-6-7): the spline through the samples resolves h″ ∝ θ^(−2/3) down to one
        // step, so halving the step raises the largest curvature by about 2^(2/3) = 1.59.
        // θ² (6-7-8-9-10-11): the curvature is bounded, and a finer step changes it little.
        let window = 2.0;
        let (c1, c2) = (
            flank_end_curvature(&Law::Poly4567, 0.2, window),
            flank_end_curvature(&Law::Poly4567, 0.1, window),
        );
        let (d1, d2) = (
            flank_end_curvature(&Law::Poly67891011, 0.2, window),
            flank_end_curvature(&Law::Poly67891011, 0.1, window),
        );
        eprintln!("flank-end |κ|, 1/mm: 4-5-6-7 {c1:.5} → {c2:.5}, 6-…-11 {d1:.5} → {d2:.5}");
        assert!(c2 / c1 > 1.4, "4-5-6-7: {c1} → {c2}");
        assert!((d2 / d1 - 1.0).abs() < 0.02, "6-…-11: {d1} → {d2}");
        // Bounded: no tighter than the base pitch circle's 1/24 mm⁻¹ by more than a few times
        // (4-5-6-7 is far beyond: below the 8 mm roller's 1/8).
        assert!(d2 < 1.0 / 8.0, "6-…-11 pitch radius {} mm", 1.0 / d2);
        assert!(c2 > 1.0 / 8.0, "4-5-6-7 pitch radius {} mm", 1.0 / c2);
    }

    #[test]
    fn names_round_trip_and_unknown_names_list_the_valid_ones() {
        for law in Law::ALL {
            assert_eq!(law.name().parse::<Law>(), Ok(law.clone()));
            assert_eq!(law.to_string(), law.name());
        }
        assert_eq!(" Modified-Sine ".parse::<Law>(), Ok(Law::ModifiedSine));
        match Law::parse("cam", Some(2), "cycloid") {
            Err(SynthesisError::InputCurve {
                curve,
                segment,
                reason,
            }) => {
                assert_eq!((curve.as_str(), segment), ("cam", Some(2)));
                for law in Law::ALL {
                    assert!(reason.contains(law.name()), "{reason}");
                }
            }
            other => panic!("{other:?}"),
        }
    }
}
