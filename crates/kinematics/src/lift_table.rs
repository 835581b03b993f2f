//! Valve lift against crank angle for engine simulation: one run's lift at the run's own
//! samples (no interpolation), on a stated crank-angle origin, with the opening and closing
//! of the main event at the standard thresholds and the maximum lift.
//!
//! Crank angle: twice the cam angle, increasing with rotation. Its origin is the cam's zero
//! (the zero of the cam's lift-curve input, where its opening flank starts; crank angles in
//! `[0, 720)`) unless an [`EngineTiming`] is given: then it is the gas-exchange TDC (crank
//! angles in `[−360, 360)`, positive after TDC; [`crate::timing`]).

use crate::events::{find_events, Event};
use crate::timing::EngineTiming;
use crate::{KinematicsError, Run};

/// The paper's lift thresholds for opening and closing, mm: 0.3 (the duration threshold),
/// 1 and 0.15.
pub const STANDARD_THRESHOLDS: [f64; 3] = [0.3, 1.0, 0.15];

/// Where crank angle 0 is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CrankOrigin {
    /// The cam's zero (its lift-curve input's zero), angles in `[0, 720)` degCA.
    CamZero,
    /// The gas-exchange TDC of an [`EngineTiming`], angles in `[−360, 360)` degCA.
    GasExchangeTdc,
}

/// Opening and closing of the main event at one threshold, crank degrees on the table's
/// origin (linear interpolation between the samples that bracket each crossing, as
/// [`find_events`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThresholdTiming {
    /// The threshold, mm.
    pub threshold: f64,
    /// Crank angle where the lift rises through it; `None` when the lift never reaches it
    /// or never falls below it.
    pub opening_deg: Option<f64>,
    /// Crank angle where it falls through it: the opening plus the duration (so it may pass
    /// the end of the cycle's range for an event that wraps).
    pub closing_deg: Option<f64>,
    /// Duration above the threshold, degCA (0 when never reached).
    pub duration_degca: f64,
}

/// One run as a lift table.
#[derive(Clone, Debug, PartialEq)]
pub struct LiftTable {
    /// Phase (or control angle), degrees.
    pub phase_deg: f64,
    /// The crank-angle origin.
    pub origin: CrankOrigin,
    /// Crank angles, degrees, increasing, one per run sample (the crank step is twice the
    /// run's cam step).
    pub crank_deg: Vec<f64>,
    /// Valve lift at each, mm.
    pub lift: Vec<f64>,
    /// Largest lift, mm.
    pub max_lift: f64,
    /// Crank angle of the largest lift sample.
    pub max_lift_at_deg: f64,
    /// Timing at each of the thresholds asked for, in their order.
    pub timings: Vec<ThresholdTiming>,
}

impl LiftTable {
    /// The table of `run`, with timings at `thresholds` (mm), on the TDC origin of `timing`
    /// when given, else on the cam's zero.
    ///
    /// # Errors
    ///
    /// A threshold that is not a positive finite lift ([`KinematicsError::Option`]).
    pub fn from_run(
        run: &Run,
        thresholds: &[f64],
        timing: Option<&EngineTiming>,
    ) -> Result<LiftTable, KinematicsError> {
        let crank = |cam_deg: f64| match timing {
            Some(t) => t.crank_deg(cam_deg),
            None => (2.0 * cam_deg).rem_euclid(720.0),
        };
        let mut rows: Vec<(f64, f64)> = run
            .cam_angle
            .iter()
            .zip(&run.lift)
            .map(|(&c, &v)| (crank(c.to_degrees()), v))
            .collect();
        rows.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (mut max_lift, mut max_at) = (f64::NEG_INFINITY, 0.0);
        for &(a, v) in &rows {
            if v > max_lift {
                max_lift = v;
                max_at = a;
            }
        }
        let mut timings = Vec::with_capacity(thresholds.len());
        for &t in thresholds {
            if !(t.is_finite() && t > 0.0) {
                return Err(KinematicsError::Option {
                    field: "threshold",
                    reason: format!("{t} must be a positive lift in mm"),
                });
            }
            let events = find_events(&run.lift, &run.acceleration, &run.jerk, t);
            let main: Option<&Event> = events
                .iter()
                .filter(|e| e.closes)
                .max_by(|a, b| a.max_lift.total_cmp(&b.max_lift));
            timings.push(match main {
                Some(e) => {
                    let open = match timing {
                        Some(tm) => tm.event_crank_deg(e).0,
                        None => crank(e.opening_deg),
                    };
                    ThresholdTiming {
                        threshold: t,
                        opening_deg: Some(open),
                        closing_deg: Some(open + e.duration_degca),
                        duration_degca: e.duration_degca,
                    }
                }
                None => ThresholdTiming {
                    threshold: t,
                    opening_deg: None,
                    closing_deg: None,
                    duration_degca: if events.is_empty() { 0.0 } else { 720.0 },
                },
            });
        }
        Ok(LiftTable {
            phase_deg: run.phase.to_degrees(),
            origin: if timing.is_some() {
                CrankOrigin::GasExchangeTdc
            } else {
                CrankOrigin::CamZero
            },
            crank_deg: rows.iter().map(|r| r.0).collect(),
            lift: rows.iter().map(|r| r.1).collect(),
            max_lift,
            max_lift_at_deg: max_at,
            timings,
        })
    }

    /// The crank-angle step, degrees.
    pub fn step_deg(&self) -> f64 {
        720.0 / self.crank_deg.len() as f64
    }
}
