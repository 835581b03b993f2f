//! The dynamics over phases and speeds, every run in parallel (rayon's work stealing), the
//! results in phase-then-speed order.

use super::run::DynamicsRun;
use super::stiffness::StiffnessParts;
use super::{Dynamics, PhaseDynamics};
use crate::KinematicsError;
use rayon::prelude::*;

/// Periodic revolutions at every phase and speed.
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicsFamily {
    /// Phases (or control angles), degrees.
    pub phases_deg: Vec<f64>,
    /// Cam speeds, rpm.
    pub speeds_rpm: Vec<f64>,
    /// Train stiffness at the valve at each phase, N/mm (given, or derived at that phase).
    pub train_stiffness: Vec<f64>,
    /// How it was derived at each phase (`None` when given).
    pub stiffness_parts: Vec<Option<StiffnessParts>>,
    /// Runs, phase-major: `runs[p][s]`.
    pub runs: Vec<Vec<DynamicsRun>>,
}

impl DynamicsFamily {
    /// Every phase (degrees) at every speed (cam rpm) on up to `threads` threads: first each
    /// phase's model, then every (phase, speed) run, each on whichever thread is free. Each
    /// run depends only on its phase and speed, so the family is the same on any number of
    /// threads.
    ///
    /// # Errors
    ///
    /// The first failed run, in phase then speed order; a thread pool that cannot start.
    pub fn compute(
        dynamics: &Dynamics,
        phases_deg: &[f64],
        speeds_rpm: &[f64],
        threshold: f64,
        threads: usize,
    ) -> Result<DynamicsFamily, KinematicsError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads.max(1))
            .build()
            .map_err(|e| KinematicsError::Dynamics {
                field: "threads".into(),
                reason: format!("cannot start the thread pool: {e}"),
            })?;
        pool.install(|| {
            let models = phases_deg
                .par_iter()
                .map(|p| dynamics.at(p.to_radians()))
                .collect::<Result<Vec<PhaseDynamics>, _>>()?;
            let pairs: Vec<(usize, f64)> = (0..models.len())
                .flat_map(|p| speeds_rpm.iter().map(move |&s| (p, s)))
                .collect();
            let flat = pairs
                .par_iter()
                .map(|&(p, rpm)| models[p].run(rpm, dynamics.input(), threshold))
                .collect::<Result<Vec<DynamicsRun>, _>>()?;
            let mut it = flat.into_iter();
            let runs = (0..models.len())
                .map(|_| it.by_ref().take(speeds_rpm.len()).collect())
                .collect();
            Ok(DynamicsFamily {
                phases_deg: phases_deg.to_vec(),
                speeds_rpm: speeds_rpm.to_vec(),
                train_stiffness: models.iter().map(|m| m.model.train_stiffness).collect(),
                stiffness_parts: models.iter().map(|m| m.stiffness).collect(),
                runs,
            })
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
