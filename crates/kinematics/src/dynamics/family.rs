//! The dynamics over phases and speeds, in parallel over phases.

use super::run::{simulate, DynamicsRun};
use super::Dynamics;
use crate::KinematicsError;

/// Periodic revolutions at every phase and speed.
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicsFamily {
    /// Phases (or control angles), degrees.
    pub phases_deg: Vec<f64>,
    /// Cam speeds, rpm.
    pub speeds_rpm: Vec<f64>,
    /// Runs, phase-major: `runs[p][s]`.
    pub runs: Vec<Vec<DynamicsRun>>,
}

impl DynamicsFamily {
    /// Every phase (degrees) at every speed (cam rpm), on up to `threads` threads (phases are
    /// independent: each builds its excitation once and runs its speeds on it).
    ///
    /// # Errors
    ///
    /// The first failed run, in phase then speed order.
    pub fn compute(
        dynamics: &Dynamics,
        phases_deg: &[f64],
        speeds_rpm: &[f64],
        threshold: f64,
        threads: usize,
    ) -> Result<DynamicsFamily, KinematicsError> {
        let one = |p: f64| -> Result<Vec<DynamicsRun>, KinematicsError> {
            let exc = dynamics.excitation(p.to_radians())?;
            speeds_rpm
                .iter()
                .map(|&rpm| simulate(dynamics.model(), &exc, rpm, dynamics.input(), threshold))
                .collect()
        };
        let threads = threads.clamp(1, phases_deg.len().max(1));
        let mut results: Vec<Option<Result<Vec<DynamicsRun>, KinematicsError>>> =
            vec![None; phases_deg.len()];
        std::thread::scope(|s| {
            let chunks = results.chunks_mut(phases_deg.len().div_ceil(threads).max(1));
            let mut offset = 0;
            for chunk in chunks {
                let start = offset;
                offset += chunk.len();
                let one = &one;
                s.spawn(move || {
                    for (k, slot) in chunk.iter_mut().enumerate() {
                        *slot = Some(one(phases_deg[start + k]));
                    }
                });
            }
        });
        let runs = results
            .into_iter()
            .map(|r| r.unwrap_or_else(|| Ok(Vec::new())))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(DynamicsFamily {
            phases_deg: phases_deg.to_vec(),
            speeds_rpm: speeds_rpm.to_vec(),
            runs,
        })
    }
}

/// The worst of `f` over the family, with "phase …, … rpm" (and the cam angle when `f` gives
/// one) as where.
fn worst(
    fam: &DynamicsFamily,
    swept: &str,
    f: impl Fn(&DynamicsRun) -> Option<(f64, Option<f64>)>,
) -> (Option<f64>, String) {
    let mut best: Option<(f64, String)> = None;
    for (p, runs) in fam.phases_deg.iter().zip(&fam.runs) {
        for r in runs {
            if let Some((v, at)) = f(r) {
                if best.as_ref().is_none_or(|b| v > b.0) {
                    let cam = at.map_or(String::new(), |a| format!("cam angle {a:.1}°, "));
                    best = Some((v, format!("{cam}{swept} {p:.1}°, {:.0} cam rpm", r.rpm)));
                }
            }
        }
    }
    match best {
        Some((v, at)) => (Some(v), at),
        None => (None, String::new()),
    }
}

/// The dynamics rows of `hvvt check` over a family.
pub fn limit_rows(
    fam: &DynamicsFamily,
    limits: &crate::limits::DynamicsLimits,
    swept: &str,
) -> Vec<crate::limits::LimitRow> {
    use crate::limits::{Bound, LimitRow};
    let row =
        |name: &str, description: &str, (value, at): (Option<f64>, String), limit: f64, unit| {
            LimitRow {
                name: name.into(),
                description: description.into(),
                value,
                limit,
                bound: Bound::Max,
                unit,
                at,
            }
        };
    vec![
        row(
            "dynamics.seating_velocity",
            "largest valve seating velocity (lumped-mass dynamics)",
            worst(fam, swept, |r| {
                r.summary
                    .seating_velocity
                    .map(|e| (e.value, Some(e.at_deg)))
            }),
            limits.seating_velocity,
            "m/s",
        ),
        row(
            "dynamics.bounce_height",
            "largest valve bounce off the seat after closing",
            worst(fam, swept, |r| Some((r.summary.bounce_height, None))),
            limits.bounce_height,
            "mm",
        ),
        row(
            "dynamics.lift_loss",
            "largest loss of maximum lift against the kinematic lift",
            worst(fam, swept, |r| {
                Some((r.summary.lift_loss, Some(r.summary.max_lift.at_deg)))
            }),
            limits.lift_loss,
            "mm",
        ),
        row(
            "dynamics.separation",
            "longest loss of train contact above the duration threshold (a jump)",
            worst(fam, swept, |r| Some((r.summary.event_separation_deg, None))),
            limits.separation,
            "°",
        ),
    ]
}
