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
