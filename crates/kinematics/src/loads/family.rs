//! Loads over a family: one [`LoadsRun`] per phase (or control angle) and the summaries at
//! every speed of a range, with the design's limit speed — what `hvvt loads`, `hvvt check` and
//! the report read.

use super::input::LoadsInput;
use super::solve::{Contact, Extreme, Kinetostatics, LoadsRun, LoadsSummary};
use crate::{KinematicsError, Mechanism};

/// The loads of a design at every phase and speed asked for.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadsFamily {
    /// Phases (control angles of a static eccentric), degrees, as given.
    pub phases_deg: Vec<f64>,
    /// Cam speeds, rpm (engine speed 2×), as given.
    pub speeds_rpm: Vec<f64>,
    /// One speed-independent run per phase.
    pub runs: Vec<LoadsRun>,
    /// The summary of every run at every speed: `summaries[phase][speed]`.
    pub summaries: Vec<Vec<LoadsSummary>>,
    /// Whether the eccentric rotates (its torque is a drive torque) or is static (holding).
    pub eccentric_rotates: bool,
}

/// The design's limit speed: the smallest over phases and contacts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DesignLimit {
    /// Index of the phase in [`LoadsFamily::phases_deg`].
    pub phase_index: usize,
    /// The contact that sets it.
    pub contact: Contact,
    /// The speed (cam rpm) and the cam angle where the contact force reaches the margin.
    pub speed: Extreme,
}

impl LoadsFamily {
    /// Runs the kinetostatics at every phase of `phases_deg` (degrees) in cam steps of `step`
    /// (radians) and summarises each run at every speed of `speeds_rpm` (cam rpm).
    ///
    /// # Errors
    ///
    /// An invalid loads input ([`KinematicsError::Loads`]), a bad step, a failed solve, or a
    /// speed that is not finite and ≥ 0 ([`KinematicsError::Option`]).
    pub fn compute(
        mech: &Mechanism,
        input: &LoadsInput,
        phases_deg: &[f64],
        step: f64,
        speeds_rpm: &[f64],
    ) -> Result<LoadsFamily, KinematicsError> {
        if let Some(&bad) = speeds_rpm.iter().find(|s| !(s.is_finite() && **s >= 0.0)) {
            return Err(KinematicsError::Option {
                field: "rpm",
                reason: format!("{bad} rpm must be a finite cam speed ≥ 0"),
            });
        }
        let ks = Kinetostatics::new(mech, input)?;
        let runs = crate::par::try_map(phases_deg, |p| ks.run(p.to_radians(), step))?;
        let summaries = runs
            .iter()
            .map(|r| speeds_rpm.iter().map(|&n| r.at_speed(n).summary).collect())
            .collect();
        Ok(LoadsFamily {
            phases_deg: phases_deg.to_vec(),
            speeds_rpm: speeds_rpm.to_vec(),
            runs,
            summaries,
            eccentric_rotates: !mech.is_static(),
        })
    }

    /// The smallest limit speed over the phases (`None` without phases).
    pub fn limit(&self) -> Option<DesignLimit> {
        let mut best: Option<DesignLimit> = None;
        for (i, r) in self.runs.iter().enumerate() {
            let (contact, speed) = r.limit.overall;
            if best.is_none_or(|b| speed.value < b.speed.value) {
                best = Some(DesignLimit {
                    phase_index: i,
                    contact,
                    speed,
                });
            }
        }
        best
    }
}

/// The drive torque of one family member at one speed (the bench's Figure 20b quantities).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorquePoint {
    /// Phase (control angle), degrees.
    pub angle_deg: f64,
    /// Maximum valve lift of the member, mm.
    pub max_lift: f64,
    /// Cam speed, rpm.
    pub rpm: f64,
    /// Mean of |total drive torque| over the revolution, N·m: the drive effort the shafts see
    /// (without friction the signed mean is zero, docs/loads.md).
    pub mean_abs: f64,
    /// Mean total drive torque over the revolution, N·m: the friction torque (0 without
    /// friction).
    pub mean: f64,
    /// Largest total drive torque, N·m.
    pub peak: f64,
}

impl LoadsFamily {
    /// The drive torque of every member at `rpm` (cam rpm).
    pub fn torques(&self, rpm: f64) -> Vec<TorquePoint> {
        self.runs
            .iter()
            .zip(&self.phases_deg)
            .map(|(r, &p)| {
                let s = r.at_speed(rpm);
                let n = s.total_torque.len().max(1) as f64;
                TorquePoint {
                    angle_deg: p,
                    max_lift: r.lift.iter().copied().fold(0.0, f64::max),
                    rpm,
                    mean_abs: s.total_torque.iter().map(|t| t.abs()).sum::<f64>() / n,
                    mean: s.summary.total_torque.mean,
                    peak: s.summary.total_torque.max.value,
                }
            })
            .collect()
    }
}

/// The drive torques of two designs at the same speed, and their ratio B/A at full lift.
#[derive(Clone, Debug, PartialEq)]
pub struct TorqueComparison {
    /// Cam speed, rpm.
    pub rpm: f64,
    /// Every member of A and of B.
    pub points: [Vec<TorquePoint>; 2],
}

impl TorqueComparison {
    /// The member of each design with the largest maximum lift (the first such), the
    /// comparable full-lift setting; `None` for an empty family.
    pub fn full_lift(&self) -> [Option<TorquePoint>; 2] {
        self.points.clone().map(|pts| {
            pts.into_iter()
                .fold(None, |best: Option<TorquePoint>, p| match best {
                    Some(b) if b.max_lift >= p.max_lift - 1e-9 => Some(b),
                    _ => Some(p),
                })
        })
    }

    /// B/A of the mean |total drive torque| at full lift.
    pub fn ratio_mean_abs(&self) -> Option<f64> {
        match self.full_lift() {
            [Some(a), Some(b)] if a.mean_abs > 0.0 => Some(b.mean_abs / a.mean_abs),
            _ => None,
        }
    }

    /// B/A of the mean total drive torque (the friction torque) at full lift; `None` when A
    /// has none.
    pub fn ratio_mean(&self) -> Option<f64> {
        match self.full_lift() {
            [Some(a), Some(b)] if a.mean.abs() > 1e-12 => Some(b.mean / a.mean),
            _ => None,
        }
    }
}
