//! Phase windows of a design, found from the design itself: where the main event stays
//! unchanged, where each other event runs from its full lift to zero, where unwanted lift
//! appears (docs/conventions.md: Strategies: the second-event strategy).
//!
//! Phases in degrees (θ_e = θ + φ), cam angles in degrees of the cam in its own sense.

use crate::events::{Event, SEATED_LIFT};
use crate::{KinematicsError, Mechanism, Run, RunOptions};

/// What [`phase_windows`] searches.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindowOptions {
    /// Phase range searched, degrees `(from, to)`, `from < to`.
    pub range_deg: (f64, f64),
    /// Coarse sweep step, degrees (> 0). It must resolve the windows: a predicate that flips
    /// and flips back between two coarse phases is not seen.
    pub coarse_step_deg: f64,
    /// Bisection tolerance on every window edge, degrees (> 0).
    pub tolerance_deg: f64,
    /// Reference phase, degrees, within the range: the main event is the largest event there,
    /// and "unchanged" is measured against its lift there.
    pub reference_deg: f64,
    /// The main event counts as unchanged while the largest |lift − reference lift| over its
    /// lifted cam-angle interval at the reference phase stays within this, mm.
    pub main_tolerance_mm: f64,
    /// Another event is at zero when its largest lift is at most this, mm; at full lift when it
    /// is within this of its largest lift over the range.
    pub lift_tolerance_mm: f64,
    /// Unwanted lift above this counts, mm (needs `run.event`).
    pub unwanted_limit_mm: f64,
    /// The runs' options (step, threshold, intended event).
    pub run: RunOptions,
}

/// The main event's window.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MainWindow {
    /// The main event at the reference phase.
    pub reference: Event,
    /// Phase interval containing the reference over which the main event stays within
    /// `main_tolerance_mm`, degrees; each end within `tolerance_deg` inside the true edge (or at
    /// the range's end).
    pub from_deg: f64,
    /// Upper end, degrees.
    pub to_deg: f64,
    /// Largest deviation found at the phases evaluated inside the window, mm.
    pub max_deviation_mm: f64,
}

/// Another event's window: from full lift to zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventWindow {
    /// Its lifted cam-angle interval at the phase where it is largest, degrees (may wrap).
    pub region_deg: (f64, f64),
    /// Its largest lift over the range, mm.
    pub full_lift_mm: f64,
    /// The phase nearest the zero end that still gives full lift, degrees (within
    /// `tolerance_deg`).
    pub full_deg: f64,
    /// The phase nearest the full end that gives zero lift, degrees (within `tolerance_deg`).
    pub zero_deg: f64,
    /// `|zero_deg − full_deg|`, degrees.
    pub width_deg: f64,
}

/// Everything [`phase_windows`] finds.
#[derive(Clone, Debug, PartialEq)]
pub struct PhaseWindows {
    /// The main event's window.
    pub main: MainWindow,
    /// One window per other event (events lying outside the main event's lifted interval),
    /// ordered by cam angle.
    pub others: Vec<EventWindow>,
    /// Phase intervals with unwanted lift above the limit, degrees, edges within
    /// `tolerance_deg`; empty when none (or without `run.event`).
    pub unwanted_deg: Vec<(f64, f64)>,
    /// The coarse sweep: phase, main deviation (mm), largest lift of each other event (mm),
    /// unwanted lift (mm; 0 without an event window).
    pub sweep: Vec<(f64, f64, Vec<f64>, f64)>,
}

fn in_interval(deg: f64, (a, b): (f64, f64)) -> bool {
    (deg - a).rem_euclid(360.0) <= (b - a).rem_euclid(360.0)
}

/// How far `run`'s lift departs from `reference`'s over the main event of `reference` (its
/// largest event, over its whole lifted cam-angle interval, flanks down to zero lift
/// included): the largest |Δlift| there, mm, and the cam angle of it, degrees. `None` when the
/// reference has no event or the runs' grids differ.
///
/// This is the measure of "the main event stays unchanged" both [`phase_windows`] and the
/// `main_event.unchanged` limit ([`crate::Limits::main_event_unchanged`]) use.
pub fn main_event_deviation(reference: &Run, run: &Run) -> Option<(f64, f64)> {
    let main = crate::from_main(&reference.events).into_iter().next()?;
    let n = reference.lift.len();
    if run.lift.len() != n {
        return None;
    }
    let h = 360.0 / n as f64;
    (0..n)
        .filter(|&i| in_interval(i as f64 * h, main.lifted_deg))
        .map(|i| ((run.lift[i] - reference.lift[i]).abs(), i as f64 * h))
        .fold(None, |best: Option<(f64, f64)>, x| match best {
            Some(b) if b.0 >= x.0 => Some(b),
            _ => Some(x),
        })
}

/// Finds the phase windows of a mechanism.
///
/// # Tolerance
///
/// Every window edge is located by bisection to `tolerance_deg` between the two coarse phases
/// where its predicate flips; the lifts come from runs at `run.step` (each contact within
/// 1e-12 mm, [`Mechanism::solve`]).
///
/// # Errors
///
/// Bad options ([`KinematicsError::Option`]), a failed run.
pub fn phase_windows(mech: &Mechanism, o: &WindowOptions) -> Result<PhaseWindows, KinematicsError> {
    let bad = |field: &'static str, reason: &str| KinematicsError::Option {
        field,
        reason: reason.to_string(),
    };
    let (a, b) = o.range_deg;
    if !(a < b && a.is_finite() && b.is_finite()) {
        return Err(bad("range_deg", "must be finite with from < to"));
    }
    if !(o.coarse_step_deg > 0.0 && o.tolerance_deg > 0.0) {
        return Err(bad(
            "tolerance_deg",
            "coarse step and tolerance must be positive",
        ));
    }
    if !(a..=b).contains(&o.reference_deg) {
        return Err(bad("reference_deg", "must lie within the range"));
    }
    let run = |deg: f64| Run::simulate(mech, deg.to_radians(), &o.run);
    let reference = run(o.reference_deg)?;
    let main = *reference
        .events
        .iter()
        .max_by(|x, y| x.max_lift.total_cmp(&y.max_lift))
        .ok_or_else(|| {
            bad(
                "reference_deg",
                "the valve does not open at the reference phase",
            )
        })?;
    let n = reference.lift.len();
    let h = 360.0 / n as f64;
    let in_main = |i: usize| in_interval(i as f64 * h, main.lifted_deg);
    let deviation = |r: &Run| {
        (0..n)
            .filter(|&i| in_main(i))
            .map(|i| (r.lift[i] - reference.lift[i]).abs())
            .fold(0.0, f64::max)
    };
    // Coarse sweep.
    let m = ((b - a) / o.coarse_step_deg).ceil().max(1.0) as usize;
    let phases: Vec<f64> = (0..=m)
        .map(|k| (a + k as f64 * o.coarse_step_deg).min(b))
        .collect();
    let runs = crate::par::try_map(&phases, |&p| run(p))?;
    // Other events: the lifted intervals outside the main event at the phase where the lift
    // outside it is largest.
    let outside = |r: &Run| -> Vec<Event> {
        r.events
            .iter()
            .filter(|e| !in_interval(e.max_lift_at_deg, main.lifted_deg))
            .copied()
            .collect()
    };
    let richest = runs
        .iter()
        .max_by(|x, y| {
            let s = |r: &Run| outside(r).iter().map(|e| e.max_lift).sum::<f64>();
            s(x).total_cmp(&s(y))
        })
        .map(outside)
        .unwrap_or_default();
    let regions: Vec<(f64, f64)> = richest.iter().map(|e| e.lifted_deg).collect();
    let lift_in = |r: &Run, reg: (f64, f64)| {
        (0..n)
            .filter(|&i| in_interval(i as f64 * h, reg))
            .map(|i| r.lift[i])
            .fold(0.0, f64::max)
    };
    let unwanted = |r: &Run| r.summary.unwanted_lift.unwrap_or(0.0);
    let sweep: Vec<(f64, f64, Vec<f64>, f64)> = phases
        .iter()
        .zip(&runs)
        .map(|(&p, r)| {
            let others = regions.iter().map(|&reg| lift_in(r, reg)).collect();
            (p, deviation(r), others, unwanted(r))
        })
        .collect();
    // Bisection of a predicate between a phase where it holds and one where it does not.
    let bisect =
        |mut yes: f64, mut no: f64, pred: &dyn Fn(&Run) -> bool| -> Result<f64, KinematicsError> {
            while (yes - no).abs() > o.tolerance_deg {
                let mid = 0.5 * (yes + no);
                if pred(&run(mid)?) {
                    yes = mid;
                } else {
                    no = mid;
                }
            }
            Ok(yes)
        };
    // Main window: outward from the reference's coarse neighbours.
    let unchanged = |r: &Run| deviation(r) <= o.main_tolerance_mm;
    let k_ref = phases
        .iter()
        .position(|&p| p >= o.reference_deg)
        .unwrap_or(m);
    let (mut lo, mut hi) = (k_ref, k_ref);
    while lo > 0 && sweep[lo - 1].1 <= o.main_tolerance_mm {
        lo -= 1;
    }
    while hi < m && sweep[hi + 1].1 <= o.main_tolerance_mm {
        hi += 1;
    }
    let from_deg = if lo > 0 {
        bisect(phases[lo], phases[lo - 1], &unchanged)?
    } else {
        a
    };
    let to_deg = if hi < m {
        bisect(phases[hi], phases[hi + 1], &unchanged)?
    } else {
        b
    };
    let max_deviation_mm = sweep[lo..=hi].iter().map(|s| s.1).fold(0.0, f64::max);
    // Other events: the adjacent pair (last full, first zero) along the sweep.
    let mut others = Vec::new();
    for (k, (&reg, ev)) in regions.iter().zip(&richest).enumerate() {
        let lifts: Vec<f64> = sweep.iter().map(|s| s.2[k]).collect();
        let full = lifts.iter().copied().fold(0.0, f64::max);
        let is_full = |v: f64| v >= full - o.lift_tolerance_mm;
        let is_zero = |v: f64| v <= o.lift_tolerance_mm.max(SEATED_LIFT);
        // Scan for a full phase followed, after only partial phases, by a zero phase (or the
        // reverse order); take the first such transition.
        let mut found = None;
        let mut last_full: Option<usize> = None;
        let mut last_zero: Option<usize> = None;
        for (i, &v) in lifts.iter().enumerate() {
            if is_full(v) {
                if let Some(z) = last_zero {
                    found = Some((i, z));
                    break;
                }
                last_full = Some(i);
            } else if is_zero(v) {
                if let Some(f) = last_full {
                    found = Some((f, i));
                    break;
                }
                last_zero = Some(i);
            }
        }
        let Some((f, z)) = found else { continue };
        let step = if z > f { 1 } else { -1isize };
        let f_next = (f as isize + step) as usize;
        let z_prev = (z as isize - step) as usize;
        let full_deg = bisect(phases[f], phases[f_next], &|r: &Run| {
            is_full(lift_in(r, reg))
        })?;
        let zero_deg = bisect(phases[z], phases[z_prev], &|r: &Run| {
            is_zero(lift_in(r, reg))
        })?;
        others.push(EventWindow {
            region_deg: reg,
            full_lift_mm: full.max(ev.max_lift),
            full_deg,
            zero_deg,
            width_deg: (zero_deg - full_deg).abs(),
        });
    }
    // Unwanted lift: every maximal run of coarse phases above the limit, edges bisected.
    let mut unwanted_deg = Vec::new();
    if o.run.event.is_some() {
        let clean = |r: &Run| unwanted(r) <= o.unwanted_limit_mm;
        let mut i = 0;
        while i <= m {
            if sweep[i].3 > o.unwanted_limit_mm {
                let s = i;
                while i < m && sweep[i + 1].3 > o.unwanted_limit_mm {
                    i += 1;
                }
                // Edges: the first and last phases with unwanted lift, within the tolerance.
                let lo_deg = if s > 0 {
                    bisect(phases[s], phases[s - 1], &|r: &Run| !clean(r))?
                } else {
                    a
                };
                let hi_deg = if i < m {
                    bisect(phases[i], phases[i + 1], &|r: &Run| !clean(r))?
                } else {
                    b
                };
                unwanted_deg.push((lo_deg, hi_deg));
            }
            i += 1;
        }
    }
    Ok(PhaseWindows {
        main: MainWindow {
            reference: main,
            from_deg,
            to_deg,
            max_deviation_mm,
        },
        others,
        unwanted_deg,
        sweep,
    })
}
