//! The `[tolerances]` section of the spec (docs/spec.md, "`[tolerances]`"; the model in
//! docs/tolerances.md): one ± tolerance per named dimension, the nominal lash, the lift spread
//! to allocate for, the Monte Carlo population and its seed; raw fields, located errors, and the
//! conversion into the library's [`Tolerances`].

// Field by field, with units, in docs/spec.md; the raw struct mirrors it one to one.
#![allow(missing_docs)]

use crate::spec::{Loaded, SpecError};
use hvvt_tolerance::{Dim, Tolerances};
use serde::Deserialize;

/// Default spread to allocate for, ± percent of the smallest maximum lift.
pub const DEFAULT_SPREAD_PERCENT: f64 = 5.0;
/// Default Monte Carlo population per phase.
pub const DEFAULT_SAMPLES: usize = 400;
/// Default seed.
pub const DEFAULT_SEED: u64 = 1;
/// Largest population per phase.
pub const MAX_SAMPLES: usize = 20_000;
/// Largest samples × phases of one run (each sample a revolution of contact solves: about
/// 4.5 ms each on one core of the development machine, measured over `hvvt tolerance` runs).
pub const MAX_SAMPLE_RUNS: usize = 200_000;
/// Largest tolerance of a length, mm, and of the assembly angle, degrees.
pub const MAX_LENGTH_TOL: f64 = 1.0;
pub const MAX_ANGLE_TOL: f64 = 5.0;

/// `[tolerances]`: every field optional (defaults in docs/spec.md).
#[derive(Debug, Deserialize, Clone, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TolerancesSpec {
    pub cam_center_x: Option<f64>,
    pub cam_center_y: Option<f64>,
    pub eccentric_center_x: Option<f64>,
    pub eccentric_center_y: Option<f64>,
    pub pivot_x: Option<f64>,
    pub pivot_y: Option<f64>,
    pub guide_center_x: Option<f64>,
    pub guide_center_y: Option<f64>,
    pub guide_radius: Option<f64>,
    pub cam_roller: Option<f64>,
    pub eccentric_roller: Option<f64>,
    pub rocker_roller: Option<f64>,
    pub cam_profile: Option<f64>,
    pub eccentric_profile: Option<f64>,
    pub lever_profile: Option<f64>,
    pub assembly_angle: Option<f64>,
    pub lash: Option<f64>,
    /// mm.
    pub nominal_lash: Option<f64>,
    /// ± percent of the smallest maximum lift.
    pub spread: Option<f64>,
    pub samples: Option<i64>,
    pub seed: Option<i64>,
}

impl TolerancesSpec {
    fn get(&self, d: Dim) -> Option<f64> {
        match d {
            Dim::CamX => self.cam_center_x,
            Dim::CamY => self.cam_center_y,
            Dim::EccentricX => self.eccentric_center_x,
            Dim::EccentricY => self.eccentric_center_y,
            Dim::PivotX => self.pivot_x,
            Dim::PivotY => self.pivot_y,
            Dim::GuideX => self.guide_center_x,
            Dim::GuideY => self.guide_center_y,
            Dim::GuideRadius => self.guide_radius,
            Dim::CamRoller => self.cam_roller,
            Dim::EccentricRoller => self.eccentric_roller,
            Dim::RockerRoller => self.rocker_roller,
            Dim::CamProfile => self.cam_profile,
            Dim::EccentricProfile => self.eccentric_profile,
            Dim::LeverProfile => self.lever_profile,
            Dim::Assembly => self.assembly_angle,
            Dim::Lash => self.lash,
        }
    }
}

/// The resolved `[tolerances]`.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedTolerances {
    /// One ± tolerance per dimension.
    pub tolerances: Tolerances,
    /// Whether each came from the spec (`false`: the documented default).
    pub given: [bool; hvvt_tolerance::DIMS],
    /// Nominal lash, mm.
    pub nominal_lash: f64,
    /// The spread to allocate for, ± percent.
    pub spread_percent: f64,
    /// Monte Carlo population per phase.
    pub samples: usize,
    /// Seed.
    pub seed: u64,
}

impl Loaded {
    /// The `[tolerances]` section resolved (its defaults where absent).
    ///
    /// # Errors
    ///
    /// The first field out of range, located as `file:line:column: tolerances.…: why`.
    pub fn tolerances(&self) -> Result<ResolvedTolerances, SpecError> {
        let empty = TolerancesSpec::default();
        let s = self.spec.tolerances.as_ref().unwrap_or(&empty);
        let mut t = Tolerances::default();
        let mut given = [false; hvvt_tolerance::DIMS];
        for d in Dim::ALL {
            let Some(v) = s.get(d) else { continue };
            let hi = if d == Dim::Assembly {
                MAX_ANGLE_TOL
            } else {
                MAX_LENGTH_TOL
            };
            if !(v.is_finite() && (0.0..=hi).contains(&v)) {
                return Err(self.error(
                    &format!("tolerances.{}", d.key()),
                    format!(
                        "{v:?} {}: a ± tolerance must be a finite number in [0, {hi}] {}",
                        d.unit(),
                        d.unit()
                    ),
                ));
            }
            t.0[d.index()] = v;
            given[d.index()] = true;
        }
        let nominal_lash = s.nominal_lash.unwrap_or(0.0);
        if !(nominal_lash.is_finite() && (0.0..=MAX_LENGTH_TOL).contains(&nominal_lash)) {
            return Err(self.error(
                "tolerances.nominal_lash",
                format!("{nominal_lash:?} mm: must be a finite gap in [0, {MAX_LENGTH_TOL}] mm"),
            ));
        }
        let spread_percent = s.spread.unwrap_or(DEFAULT_SPREAD_PERCENT);
        if !(spread_percent.is_finite() && spread_percent > 0.0 && spread_percent < 100.0) {
            return Err(self.error(
                "tolerances.spread",
                format!("{spread_percent:?} %: must be a ± percent of the lift in (0, 100)"),
            ));
        }
        let samples = match s.samples {
            None => DEFAULT_SAMPLES,
            Some(n) if (0..=MAX_SAMPLES as i64).contains(&n) && n != 1 => n as usize,
            Some(n) => {
                return Err(self.error(
                    "tolerances.samples",
                    format!("{n}: must be 0 (no Monte Carlo) or lie in 2..={MAX_SAMPLES}"),
                ))
            }
        };
        let seed = match s.seed {
            None => DEFAULT_SEED,
            Some(n) if n >= 0 => n as u64,
            Some(n) => {
                return Err(self.error(
                    "tolerances.seed",
                    format!("{n}: must be a non-negative integer"),
                ))
            }
        };
        Ok(ResolvedTolerances {
            tolerances: t,
            given,
            nominal_lash,
            spread_percent,
            samples,
            seed,
        })
    }
}
