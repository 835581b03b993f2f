//! A simulated revolution at one phase, and its summary figures.

use crate::events::{find_events, Event};
use crate::{Hint, KinematicsError, Mechanism};
use std::f64::consts::TAU;

/// Options of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunOptions {
    /// Cam-angle step, radians; must divide the revolution (within 1e-9 of a whole number of
    /// steps).
    pub step: f64,
    /// Lift threshold for the duration, mm (the paper uses 0.3 mm).
    pub threshold: f64,
    /// The intended event, for zero-lift integrity: the cam angle where the cam's opening flank
    /// starts and the eccentric angle where the eccentric's closing flank ends. At phase φ the
    /// event runs from the first to the second minus φ; lift outside it is unwanted. With a
    /// static eccentric both are cam angles and the window does not move with the control
    /// angle.
    pub event: Option<(f64, f64)>,
}

impl Default for RunOptions {
    fn default() -> RunOptions {
        RunOptions {
            step: 0.1f64.to_radians(),
            threshold: 0.3,
            event: None,
        }
    }
}

/// Summary of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    /// Phase (or control angle), degrees.
    pub phase_deg: f64,
    /// Maximum valve lift, mm.
    pub max_lift: f64,
    /// Cam angle of the maximum, degrees.
    pub max_lift_at_deg: f64,
    /// Opening duration above the threshold, crank degrees (crossings interpolated linearly).
    pub duration_degca: f64,
    /// Largest acceleration, mm/rad².
    pub acc_max: f64,
    /// Smallest (most negative) acceleration, mm/rad².
    pub acc_min: f64,
    /// Largest lift outside the intended event, mm (0 when the valve stays shut there; `None`
    /// without an event window).
    pub unwanted_lift: Option<f64>,
    /// Cam angle of the largest unwanted lift, degrees.
    pub unwanted_at_deg: Option<f64>,
}

/// Valve lift and its derivatives over one revolution at one phase.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// Phase, radians.
    pub phase: f64,
    /// Cam angles, radians, from 0 in steps of the run's step.
    pub cam_angle: Vec<f64>,
    /// Valve lift, mm.
    pub lift: Vec<f64>,
    /// dv/dθ, mm/rad.
    pub velocity: Vec<f64>,
    /// d²v/dθ², mm/rad².
    pub acceleration: Vec<f64>,
    /// d³v/dθ³, mm/rad³.
    pub jerk: Vec<f64>,
    /// Figures of the run (as one event: maximum over the revolution, time above the
    /// threshold summed; kept for the single-event tables).
    pub summary: Summary,
    /// The events of the run ([`crate::events::find_events`]): each interval above the
    /// threshold with its own maximum, opening, closing, duration and extremes.
    pub events: Vec<Event>,
}

impl Run {
    /// Simulates one revolution of the cam at `phase` (radians).
    ///
    /// Derivatives come from central differences on the run's periodic grid: velocity and
    /// acceleration with 5-point stencils (error O(h⁴)), jerk with the 4-point stencil (O(h²)).
    /// At 0.1° the truncation error is below 1e-6 of the peak for the motion laws of DESIGN
    /// §7; rounding adds about 1e-12 mm / h³ to the jerk.
    ///
    /// # Errors
    ///
    /// A step that does not divide the revolution or a threshold ≤ 0
    /// ([`KinematicsError::Option`]); a failed contact solve ([`KinematicsError::Solve`]).
    pub fn simulate(
        mech: &Mechanism,
        phase: f64,
        opts: &RunOptions,
    ) -> Result<Run, KinematicsError> {
        let n_f = TAU / opts.step;
        let n = n_f.round() as usize;
        if !(opts.step > 0.0) || (n_f - n as f64).abs() > 1e-9 * n_f || n < 36 {
            return Err(KinematicsError::Option {
                field: "step",
                reason: format!(
                    "{}° must divide 360° into at least 36 steps",
                    opts.step.to_degrees()
                ),
            });
        }
        if !(opts.threshold > 0.0) {
            return Err(KinematicsError::Option {
                field: "threshold",
                reason: "must be a positive lift in mm".into(),
            });
        }
        let h = TAU / n as f64;
        let mut hint: Hint = mech.reference_hint();
        let mut cam_angle = Vec::with_capacity(n);
        let mut lift = Vec::with_capacity(n);
        for i in 0..n {
            let theta = i as f64 * h;
            let s = mech.solve(theta, phase, &mut hint)?;
            cam_angle.push(theta);
            lift.push(s.contact.lift);
        }
        let at = |i: isize| lift[i.rem_euclid(n as isize) as usize];
        let mut velocity = Vec::with_capacity(n);
        let mut acceleration = Vec::with_capacity(n);
        let mut jerk = Vec::with_capacity(n);
        for i in 0..n as isize {
            let (m2, m1, z, p1, p2) = (at(i - 2), at(i - 1), at(i), at(i + 1), at(i + 2));
            velocity.push((m2 - 8.0 * m1 + 8.0 * p1 - p2) / (12.0 * h));
            acceleration.push((-m2 + 16.0 * m1 - 30.0 * z + 16.0 * p1 - p2) / (12.0 * h * h));
            jerk.push((-m2 + 2.0 * m1 - 2.0 * p1 + p2) / (2.0 * h * h * h));
        }
        // A rotating eccentric's closing flank moves with the phase; a static eccentric's
        // event window is fixed in cam angle.
        let shift = if mech.is_static() { 0.0 } else { phase };
        let mut summary = summarize(shift, h, &lift, &acceleration, opts);
        summary.phase_deg = phase.to_degrees();
        let events = find_events(&lift, &acceleration, &jerk, opts.threshold);
        Ok(Run {
            phase,
            cam_angle,
            lift,
            velocity,
            acceleration,
            jerk,
            summary,
            events,
        })
    }

    /// Crank angle of sample `i`, degrees (2 × cam angle).
    pub fn crank_angle_deg(&self, i: usize) -> f64 {
        2.0 * self.cam_angle[i].to_degrees()
    }
}

fn summarize(phase: f64, h: f64, lift: &[f64], acc: &[f64], opts: &RunOptions) -> Summary {
    let n = lift.len();
    let (mut max_lift, mut max_i) = (f64::NEG_INFINITY, 0);
    for (i, &v) in lift.iter().enumerate() {
        if v > max_lift {
            max_lift = v;
            max_i = i;
        }
    }
    let t = opts.threshold;
    let mut above = 0.0;
    for i in 0..n {
        let (a, b) = (lift[i], lift[(i + 1) % n]);
        above += match (a > t, b > t) {
            (true, true) => 1.0,
            (false, false) => 0.0,
            (true, false) => (a - t) / (a - b),
            (false, true) => (b - t) / (b - a),
        };
    }
    let acc_max = acc.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let acc_min = acc.iter().copied().fold(f64::INFINITY, f64::min);
    let (unwanted_lift, unwanted_at_deg) = match opts.event {
        None => (None, None),
        Some((open, close_e)) => {
            let start = open.rem_euclid(TAU);
            let len = (close_e - phase - open).rem_euclid(TAU);
            let mut worst = (0.0f64, None);
            for (i, &v) in lift.iter().enumerate() {
                let theta = i as f64 * h;
                let inside = (theta - start).rem_euclid(TAU) <= len + 1e-12;
                if !inside && v > worst.0 {
                    worst = (v, Some(theta.to_degrees()));
                }
            }
            (Some(worst.0), worst.1)
        }
    };
    Summary {
        phase_deg: phase.to_degrees(),
        max_lift,
        max_lift_at_deg: (max_i as f64 * h).to_degrees(),
        duration_degca: 2.0 * (above * h).to_degrees(),
        acc_max,
        acc_min,
        unwanted_lift,
        unwanted_at_deg,
    }
}
