//! Opening and closing ramps: a flank that leaves (or reaches) its dwell on a short section of
//! constant velocity, as production cams open and close the valve, instead of dwell to dwell.
//!
//! A ramped rise, normalised to lift 1 over duration 1, is two parts:
//!
//! - **The ramp**, `u ∈ [0, δ]`: the velocity builds up from 0 to `σ` over the first share `b`
//!   of the ramp as the 3-4-5 polynomial `p(x) = 10x³ − 15x⁴ + 6x⁵` (`x = u/(δ·b)`), then holds
//!   `σ`. It reaches the lift share `ε = σ·δ·(1 − b/2)` (`∫₀¹ p = 1/2`). Leaving the dwell the
//!   lift and its first three derivatives are continuous (`p(0) = p′(0) = p″(0) = 0`).
//! - **The flank**, `u ∈ [δ, 1]`, `w = (u − δ)/(1 − δ)`: the base law `B` (any law with zero end
//!   acceleration) carries the rest of the lift, and a blend `g(w) = w − P(w)`,
//!   `P(x) = ∫₀ˣ p = 2.5x⁴ − 3x⁵ + x⁶`, carries the ramp's velocity into it and lets it fade:
//!   `s = ε + σ_w·g(w) + (1 − ε − σ_w/2)·B(w)`, `σ_w = σ·(1 − δ)`. With `g′ = 1 − p`,
//!   `g(0) = 0`, `g′(0) = 1`, `g″(0) = g‴(0) = 0`, `g(1) = 1/2` and `g′(1) = g″(1) = g‴(1) = 0`,
//!   the joint to the ramp is C3 (C2 in the base law's jerk when it has a jerk at its ends), and
//!   the top is reached with the base law's own end conditions.
//!
//! Both terms of the flank's slope are non-negative (`p ≤ 1`, `B′ ≥ 0`), so the flank rises
//! monotonically exactly when `1 − ε − σ_w/2 > 0`: the ramp's velocity must not carry the flank
//! past its lift. A closing ramp is the same law reversed, `s(u) = 1 − r(1 − u)`.

use crate::law::{Law, LawCoefficients};
use crate::SynthesisError;
use hvvt_geometry::{roots, Jet};
use std::hash::{Hash, Hasher};

/// Samples over `[0, 1]` from which each extreme of a ramped law is refined.
const EXTREME_SAMPLES: usize = 4096;
/// Width, in `u`, to which the golden-section search narrows an extreme.
const EXTREME_TOL: f64 = 1e-13;

/// A ramp in physical terms: what a spec gives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ramp {
    /// Lift at the end of the opening ramp (or the start of the closing one), mm above the
    /// dwell.
    pub height_mm: f64,
    /// The ramp's constant velocity, mm per cam radian (0.01 mm/° = 0.573 mm/rad).
    pub velocity_mm_per_rad: f64,
    /// Duration of the velocity build-up at the dwell end, degrees (`None`: half the duration
    /// of the constant-velocity part, `height/velocity`).
    pub buildup_deg: Option<f64>,
}

impl Ramp {
    /// The build-up, rad.
    fn buildup_rad(&self) -> f64 {
        self.buildup_deg.map_or(
            0.5 * self.height_mm / self.velocity_mm_per_rad,
            f64::to_radians,
        )
    }

    /// The ramp's whole duration, rad: `height/velocity + buildup/2` (the build-up loses half
    /// its length against constant velocity).
    pub fn duration_rad(&self) -> f64 {
        self.height_mm / self.velocity_mm_per_rad + 0.5 * self.buildup_rad()
    }
}

/// A flank law with a ramp at its dwell end (see the module docs), normalised.
#[derive(Clone, Debug)]
pub struct RampedLaw {
    base: Law,
    /// The ramp's share of the duration, `δ`.
    delta: f64,
    /// The ramp's share of the lift, `ε`.
    eps: f64,
    /// The build-up's share of the ramp's duration, `b`.
    buildup: f64,
    /// The normalised ramp velocity `σ = ε/(δ(1 − b/2))`.
    sigma: f64,
    /// The ramp at `u = 1` (a closing ramp, the law reversed) instead of at `u = 0`.
    at_end: bool,
    coefficients: LawCoefficients,
}

/// The 3-4-5 polynomial and its derivatives: the ramp's velocity build-up.
fn p345(x: f64) -> [f64; 3] {
    let m = 1.0 - x;
    [
        x * x * x * (10.0 + x * (-15.0 + 6.0 * x)),
        30.0 * x * x * m * m,
        60.0 * x * m * (1.0 - 2.0 * x),
    ]
}

/// `P(x) = ∫₀ˣ p`.
fn p345_integral(x: f64) -> f64 {
    x * x * x * x * (2.5 + x * (-3.0 + x))
}

impl RampedLaw {
    /// A flank of lift `lift_mm` over `duration_deg` with `ramp` at its dwell end (the start
    /// for a rise, `at_end = false`; the end for a fall), the rest shaped by `base`.
    ///
    /// # Errors
    ///
    /// [`SynthesisError::InputCurve`] (naming `curve` and `segment`) when a number is not
    /// positive and finite, the ramp is not shorter and lower than the flank, the base law
    /// has acceleration at its ends (harmonic), or the ramp's velocity carries the flank past
    /// its lift (with the largest velocity that fits).
    pub fn new(
        curve: &str,
        segment: Option<usize>,
        base: Law,
        ramp: Ramp,
        lift_mm: f64,
        duration_deg: f64,
        at_end: bool,
    ) -> Result<RampedLaw, SynthesisError> {
        let fail = |reason: String| SynthesisError::InputCurve {
            curve: curve.to_string(),
            segment,
            reason,
        };
        for (what, v) in [
            ("ramp.height", ramp.height_mm),
            ("ramp.velocity", ramp.velocity_mm_per_rad),
            ("ramp.buildup", ramp.buildup_deg.unwrap_or(1.0)),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(fail(format!("{what} must be positive and finite, got {v}")));
            }
        }
        if !base.zero_end_acceleration() {
            return Err(fail(format!(
                "a ramp needs a flank law with zero acceleration at its ends, not {}",
                base.name()
            )));
        }
        let beta = duration_deg.to_radians();
        let (t, tb) = (ramp.duration_rad(), ramp.buildup_rad());
        if !(t < beta) || !(ramp.height_mm < lift_mm) {
            return Err(fail(format!(
                "the ramp ({:.4} mm over {:.3}°) must be lower than the flank's lift {lift_mm} mm \
                 and shorter than its {duration_deg}°",
                ramp.height_mm,
                t.to_degrees()
            )));
        }
        let (delta, eps, buildup) = (t / beta, ramp.height_mm / lift_mm, tb / t);
        let sigma = eps / (delta * (1.0 - 0.5 * buildup));
        let rest = 1.0 - eps - 0.5 * sigma * (1.0 - delta);
        if !(rest > 0.0) {
            // rest = 0 at σ·(1 − δ)/2 = 1 − ε: the velocity, in mm/rad, at which it fits.
            let fits = 2.0 * (1.0 - eps) / (1.0 - delta) * lift_mm / beta;
            return Err(fail(format!(
                "ramp.velocity {} mm/rad carries the flank past its lift: at most about {fits:.4} \
                 mm/rad fits this flank (or lengthen it)",
                ramp.velocity_mm_per_rad
            )));
        }
        let mut law = RampedLaw {
            base,
            delta,
            eps,
            buildup,
            sigma,
            at_end,
            coefficients: LawCoefficients {
                cv: 0.0,
                ca_max: 0.0,
                ca_min: 0.0,
                cj_max: 0.0,
            },
        };
        law.coefficients = law.extremes();
        Ok(law)
    }

    /// The normalised lift and its derivatives of the ramp-at-start form, `u ∈ [0, 1]`.
    fn opening(&self, u: f64) -> Jet {
        let (d, b, s) = (self.delta, self.buildup, self.sigma);
        if u <= d {
            let t = u / d;
            if t < b {
                let x = t / b;
                let [pv, p1, p2] = p345(x);
                let tb = d * b;
                return Jet::new(
                    s * tb * p345_integral(x),
                    s * pv,
                    s * p1 / tb,
                    s * p2 / (tb * tb),
                );
            }
            return Jet::new(s * d * (t - 0.5 * b), s, 0.0, 0.0);
        }
        let k = 1.0 / (1.0 - d);
        let w = (u - d) * k;
        let sw = s * (1.0 - d);
        let a = 1.0 - self.eps - 0.5 * sw;
        let [pv, p1, p2] = p345(w);
        let bj = self.base.eval(w);
        Jet::new(
            self.eps + sw * (w - p345_integral(w)) + a * bj.v,
            (sw * (1.0 - pv) + a * bj.d1) * k,
            (-sw * p1 + a * bj.d2) * k * k,
            (-sw * p2 + a * bj.d3) * k * k * k,
        )
    }

    /// The normalised lift and its first three derivatives at `u` (clamped outside `[0, 1]`
    /// as every [`Law`]).
    pub fn eval(&self, u: f64) -> Jet {
        if self.at_end {
            let j = self.opening(1.0 - u);
            Jet::new(1.0 - j.v, j.d1, -j.d2, j.d3)
        } else {
            self.opening(u)
        }
    }

    /// The law with the ramp at the other end (a rise's law for the mirrored fall).
    pub fn reversed(&self) -> RampedLaw {
        RampedLaw {
            base: self.base.reversed(),
            at_end: !self.at_end,
            ..self.clone()
        }
    }

    /// The ramp's normalised velocity `σ` (physical: `σ · lift / duration`, mm/rad).
    pub fn ramp_velocity(&self) -> f64 {
        self.sigma
    }

    /// The ramp's share of the flank's duration and of its lift.
    pub fn ramp_shares(&self) -> (f64, f64) {
        (self.delta, self.eps)
    }

    /// The flank's base law.
    pub fn base(&self) -> &Law {
        &self.base
    }

    /// Whether the ramp is at `u = 1` (a closing ramp).
    pub fn at_end(&self) -> bool {
        self.at_end
    }

    /// The dimensionless extremes of the law's derivatives.
    pub fn coefficients(&self) -> LawCoefficients {
        self.coefficients
    }

    /// Whether the jerk is continuous into the plateau end: the base law's own end jerk
    /// (the ramp end always leaves its dwell with zero jerk).
    pub fn zero_end_jerk(&self) -> bool {
        self.base.zero_end_jerk()
    }

    /// # Tolerance
    ///
    /// Each extreme is the best of [`EXTREME_SAMPLES`] uniform samples refined by golden
    /// section within one sample spacing on either side to [`EXTREME_TOL`] in `u` (the ramp's
    /// own extremes are at closed-form points: the build-up's peak acceleration at its middle,
    /// the constant velocity), so it is the true extreme to rounding whenever the derivative is
    /// unimodal within a sample spacing of it — true of the polynomial and spline base laws,
    /// whose derivatives have a handful of extremes over `[0, 1]`.
    fn extremes(&self) -> LawCoefficients {
        let refine = |f: &dyn Fn(f64) -> f64| {
            let h = 1.0 / EXTREME_SAMPLES as f64;
            let k = (0..=EXTREME_SAMPLES)
                .max_by(|&i, &j| f(i as f64 * h).total_cmp(&f(j as f64 * h)))
                .unwrap_or(0);
            let (lo, hi) = ((k as f64 - 1.0) * h, (k as f64 + 1.0) * h);
            let e = roots::golden_max(f, lo.max(0.0), hi.min(1.0), EXTREME_TOL, 200);
            e.value.max(f(k as f64 * h))
        };
        // Each derivative is smooth on either side of the ramp/flank joint and the build-up's
        // end, so the one-sided values there count as samples too (they are in the grid's
        // reach only to a sample spacing).
        let cv = refine(&|u| self.eval(u).d1);
        let ca_max = refine(&|u| self.eval(u).d2);
        let ca_min = -refine(&|u| -self.eval(u).d2);
        let cj_max = refine(&|u| self.eval(u).d3.abs());
        LawCoefficients {
            cv,
            ca_max,
            ca_min,
            cj_max,
        }
    }
}

impl PartialEq for RampedLaw {
    fn eq(&self, o: &Self) -> bool {
        self.base == o.base
            && self.at_end == o.at_end
            && [self.delta, self.eps, self.buildup]
                .iter()
                .zip([o.delta, o.eps, o.buildup])
                .all(|(a, b)| a.to_bits() == b.to_bits())
    }
}

impl Eq for RampedLaw {}

impl Hash for RampedLaw {
    fn hash<H: Hasher>(&self, h: &mut H) {
        self.base.hash(h);
        self.at_end.hash(h);
        for x in [self.delta, self.eps, self.buildup] {
            x.to_bits().hash(h);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramped(at_end: bool) -> RampedLaw {
        // 9 mm over 80°, a ramp of 0.25 mm at 0.6 mm/rad (build-up by default).
        let ramp = Ramp {
            height_mm: 0.25,
            velocity_mm_per_rad: 0.6,
            buildup_deg: None,
        };
        RampedLaw::new("cam", Some(0), Law::Poly4567, ramp, 9.0, 80.0, at_end).unwrap()
    }

    /// The ramp in physical terms: it ends at its height with its velocity, and holds that
    /// velocity (lift per cam radian: normalised slope · lift / duration).
    #[test]
    fn the_ramp_reaches_its_height_at_its_velocity() {
        let law = ramped(false);
        let (beta, lift) = (80f64.to_radians(), 9.0);
        let ramp_rad = 0.25 / 0.6 * 1.25;
        let (delta, eps) = law.ramp_shares();
        assert!((delta - ramp_rad / beta).abs() < 1e-15);
        assert!((eps - 0.25 / 9.0).abs() < 1e-15);
        let end = law.eval(delta);
        assert!((end.v * lift - 0.25).abs() < 1e-12, "{}", end.v * lift);
        // Constant velocity after the build-up (by default 0.4 of the ramp: half of
        // height/velocity, of a ramp 1.25 × height/velocity long).
        for t in [0.41, 0.7, 0.99] {
            let j = law.eval(t * delta);
            assert!(
                (j.d1 * lift / beta - 0.6).abs() < 1e-12,
                "{}",
                j.d1 * lift / beta
            );
            assert_eq!(j.d2, 0.0);
        }
    }

    /// C3 at the dwell, at the end of the build-up and at the ramp/flank joint (one-sided
    /// values agree), the top reached with zero velocity and acceleration: checked by the
    /// jets on both sides of each joint.
    #[test]
    fn every_joint_is_continuous_to_the_jerk() {
        let law = ramped(false);
        let (delta, _) = law.ramp_shares();
        let near = |a: Jet, b: Jet, tol: f64| {
            (a.v - b.v).abs() < tol
                && (a.d1 - b.d1).abs() < tol * 1e2
                && (a.d2 - b.d2).abs() < tol * 1e4
                && (a.d3 - b.d3).abs() < tol * 1e7
        };
        let h = 1e-9;
        let zero = Jet::new(0.0, 0.0, 0.0, 0.0);
        assert!(near(law.eval(h), zero, 1e-9), "{:?}", law.eval(h));
        let b_end = delta * 0.4;
        assert!(near(law.eval(b_end - h), law.eval(b_end + h), 1e-9));
        assert!(near(law.eval(delta - h), law.eval(delta + h), 1e-9));
        let top = law.eval(1.0);
        assert!((top.v - 1.0).abs() < 1e-15 && top.d1.abs() < 1e-12 && top.d2.abs() < 1e-9);
    }

    /// The derivatives are the derivatives of the lift: central differences of the jet's
    /// lower orders reproduce its higher ones.
    #[test]
    fn the_derivatives_are_those_of_the_lift() {
        for law in [ramped(false), ramped(true)] {
            let h = 1e-6;
            for k in 1..200 {
                let u = k as f64 / 200.0;
                let (a, b, c) = (law.eval(u - h), law.eval(u), law.eval(u + h));
                let d1 = (c.v - a.v) / (2.0 * h);
                let d2 = (c.d1 - a.d1) / (2.0 * h);
                let d3 = (c.d2 - a.d2) / (2.0 * h);
                let scale = 1.0 + b.d3.abs();
                assert!((d1 - b.d1).abs() < 1e-8, "u {u}: {d1} vs {}", b.d1);
                assert!((d2 - b.d2).abs() < 1e-6 * (1.0 + b.d2.abs()), "u {u}");
                assert!((d3 - b.d3).abs() < 1e-4 * scale, "u {u}: {d3} vs {}", b.d3);
            }
        }
    }

    /// A closing ramp is the opening one mirrored; its extremes are the same with the signs
    /// of the odd derivatives as a fall takes them.
    #[test]
    fn the_closing_ramp_mirrors_the_opening_one() {
        let (open, close) = (ramped(false), ramped(true));
        assert_eq!(open.reversed(), close);
        for k in 0..=50 {
            let u = k as f64 / 50.0;
            let (a, b) = (open.eval(u), close.eval(1.0 - u));
            assert!((a.v - (1.0 - b.v)).abs() < 1e-15);
            assert!((a.d1 - b.d1).abs() < 1e-12 && (a.d2 + b.d2).abs() < 1e-9);
        }
        let (c1, c2) = (open.coefficients(), close.coefficients());
        assert!((c1.cv - c2.cv).abs() < 1e-12);
        assert!((c1.ca_max + c2.ca_min).abs() < 1e-9 && (c1.ca_min + c2.ca_max).abs() < 1e-9);
    }

    /// The extremes against a dense independent scan (1e6 points): never smaller than the
    /// scan's, and within its resolution.
    #[test]
    fn extremes_bound_a_dense_scan() {
        let law = ramped(false);
        let c = law.coefficients();
        let n = 1_000_000;
        let (mut v, mut amax, mut amin, mut j) = (0f64, 0f64, 0f64, 0f64);
        for k in 0..=n {
            let e = law.eval(k as f64 / n as f64);
            v = v.max(e.d1);
            amax = amax.max(e.d2);
            amin = amin.min(e.d2);
            j = j.max(e.d3.abs());
        }
        assert!(c.cv >= v - 1e-12 && c.cv - v < 1e-9, "{} {v}", c.cv);
        assert!(
            c.ca_max >= amax - 1e-12 && c.ca_max - amax < 1e-6,
            "{} {amax}",
            c.ca_max
        );
        assert!(
            c.ca_min <= amin + 1e-12 && amin - c.ca_min < 1e-6,
            "{} {amin}",
            c.ca_min
        );
        assert!(
            c.cj_max >= j - 1e-9 && c.cj_max - j < 1e-3 * j,
            "{} {j}",
            c.cj_max
        );
    }

    #[test]
    fn ramps_that_do_not_fit_are_refused_with_what_fits() {
        let ramp = |h: f64, v: f64| Ramp {
            height_mm: h,
            velocity_mm_per_rad: v,
            buildup_deg: None,
        };
        let try_ =
            |r: Ramp, base: Law| RampedLaw::new("eccentric", Some(2), base, r, 9.0, 60.0, true);
        let msg = |r: Result<RampedLaw, SynthesisError>| r.unwrap_err().to_string();
        assert!(msg(try_(ramp(0.25, 0.0), Law::Poly345)).contains("ramp.velocity"));
        assert!(msg(try_(ramp(9.5, 10.0), Law::Poly345)).contains("lower than the flank"));
        assert!(msg(try_(ramp(0.2, 0.6), Law::Harmonic)).contains("zero acceleration"));
        let e = msg(try_(ramp(0.5, 30.0), Law::Poly345));
        assert!(e.contains("carries the flank past its lift"), "{e}");
        assert!(e.contains("segment") || e.contains("eccentric"), "{e}");
    }
}
