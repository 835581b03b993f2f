//! An eccentric input curve judged by the valve motion it produces *with the cam* (issue 16):
//! the single-curve optimiser ([`hvvt_synthesis::optimise`]) shapes a curve under the valve
//! limits applied to the curve alone, which is what the valve does only while the cam stands
//! at full lift. Where the eccentric's flanks move the valve while the cam moves too (lift
//! reduction, a cut second event), the two disks' accelerations superimpose, and a curve that
//! meets `acc_min` alone can break it at some phase.
//!
//! # Judgement
//!
//! [`judge`] simulates the design at every phase ([`Run::simulate`]) and reports the valve's
//! largest and smallest acceleration and largest |jerk| with where they occur
//! ([`Superposed`]). The seat accelerations of each event ([`crate::Event::seat_acc_open`],
//! `seat_acc_close`: the lifted branch extrapolated to the seat) count as accelerations, as in
//! the pair optimiser.
//!
//! # Stretch
//!
//! [`stretch_eccentric`] takes the curve-alone optimum and slows its two flanks by one factor
//! `k ≥ 1` (rise and fall durations × k, the plateau between them shorter by the same degrees,
//! so the event keeps its length and every other segment is untouched). A flank's acceleration
//! falls as `1/k²` and its jerk as `1/k³`, so the curve alone still meets its limits; the
//! smallest `k` whose simulated valve motion meets `acc_max`, `acc_min` and `jerk_max` at
//! every phase is searched for. `k = 1` is returned at once when the optimum already passes
//! with the cam. Slower flanks also move the flank ends into the cam's events (a longer rise
//! still rising when the cam opens), so feasibility need not grow with `k`: eight factors
//! evenly over `(1, k_max]` (`k_max` gives the whole plateau to the flanks) are tried first, and
//! the bisection runs between the last infeasible and the first feasible one. When none is
//! feasible the result says so ([`Stretch::meets`]) with the least violating factor.
//!
//! # Tolerance
//!
//! `tolerance_deg` bounds the flank time given away: the bisection stops when the bracket
//! `[k_lo, k_hi]` spans at most `tolerance_deg` of rise + fall, and returns `k_hi` (feasible).
//! Every figure is measured on the run's grid (cam step and phases given).

use crate::{KinematicsError, Mechanism, Run, RunOptions};
use hvvt_synthesis::lift::{LiftCurve, Segment};
use hvvt_synthesis::{synthesize_eccentric, Design};

/// Most bisection steps of [`stretch_eccentric`] (each one simulates every phase). 40 halve a
/// bracket of any plateau below 1e-9°.
const MAX_BISECTIONS: usize = 40;

/// Plateau left at the slowest flanks, degrees.
const MIN_PLATEAU_DEG: f64 = 1e-6;

/// Factors tried evenly over `(1, k_max]` before the bisection.
const SCAN_POINTS: usize = 8;

/// The limits the superposed valve motion must meet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionLimits {
    /// Largest valve acceleration, mm/rad².
    pub acc_max: f64,
    /// Smallest (most negative) valve acceleration, mm/rad².
    pub acc_min: f64,
    /// Largest |jerk|, mm/rad³.
    pub jerk_max: f64,
}

/// One extreme of the simulated valve motion and where it occurs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extreme {
    /// The value (mm/rad² or mm/rad³).
    pub value: f64,
    /// Phase, degrees.
    pub phase_deg: f64,
    /// Cam angle, degrees.
    pub cam_angle_deg: f64,
}

/// The superposed valve motion of a design over the phases.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Superposed {
    /// Largest acceleration (seat accelerations included).
    pub acc_max: Extreme,
    /// Smallest acceleration (seat accelerations included).
    pub acc_min: Extreme,
    /// Largest |jerk|.
    pub jerk_max: Extreme,
}

impl Superposed {
    /// The limits `self` breaks, as `(name, value, limit)`.
    pub fn violations(&self, limits: &MotionLimits) -> Vec<(&'static str, Extreme, f64)> {
        let mut v = Vec::new();
        if self.acc_max.value > limits.acc_max {
            v.push(("acc_max", self.acc_max, limits.acc_max));
        }
        if self.acc_min.value < limits.acc_min {
            v.push(("acc_min", self.acc_min, limits.acc_min));
        }
        if self.jerk_max.value > limits.jerk_max {
            v.push(("jerk_max", self.jerk_max, limits.jerk_max));
        }
        v
    }

    /// Whether every limit holds.
    pub fn meets(&self, limits: &MotionLimits) -> bool {
        self.violations(limits).is_empty()
    }
}

/// Simulates `mech` at each phase (degrees) and measures its superposed valve motion (module
/// docs).
///
/// # Errors
///
/// No phase, a bad run option or a failed contact solve.
pub fn judge(
    mech: &Mechanism,
    phases_deg: &[f64],
    opts: &RunOptions,
) -> Result<Superposed, KinematicsError> {
    if phases_deg.is_empty() {
        return Err(KinematicsError::Option {
            field: "phase",
            reason: "no phase to judge the curve at".into(),
        });
    }
    let none = Extreme {
        value: f64::NAN,
        phase_deg: f64::NAN,
        cam_angle_deg: f64::NAN,
    };
    let mut s = Superposed {
        acc_max: Extreme {
            value: f64::NEG_INFINITY,
            ..none
        },
        acc_min: Extreme {
            value: f64::INFINITY,
            ..none
        },
        jerk_max: Extreme {
            value: f64::NEG_INFINITY,
            ..none
        },
    };
    // The runs in parallel, folded in phase order (the same extremes as one after another).
    let runs = crate::par::try_map(phases_deg, |&p| Run::simulate(mech, p.to_radians(), opts))?;
    for (&p, run) in phases_deg.iter().zip(&runs) {
        let at = |i: usize, value: f64| Extreme {
            value,
            phase_deg: p,
            cam_angle_deg: run.cam_angle[i].to_degrees(),
        };
        for (i, (&a, &j)) in run.acceleration.iter().zip(&run.jerk).enumerate() {
            if a > s.acc_max.value {
                s.acc_max = at(i, a);
            }
            if a < s.acc_min.value {
                s.acc_min = at(i, a);
            }
            if j.abs() > s.jerk_max.value {
                s.jerk_max = at(i, j.abs());
            }
        }
        for e in &run.events {
            for (seat, angle) in [
                (e.seat_acc_open, e.lifted_deg.0),
                (e.seat_acc_close, e.lifted_deg.1),
            ] {
                let Some(a) = seat else { continue };
                let x = Extreme {
                    value: a,
                    phase_deg: p,
                    cam_angle_deg: angle,
                };
                if a > s.acc_max.value {
                    s.acc_max = x;
                }
                if a < s.acc_min.value {
                    s.acc_min = x;
                }
            }
        }
    }
    Ok(s)
}

/// `curve` with the segments at `rise` and `fall` lasting `k` times as long, and the plateau
/// right after the rise shorter by the degrees they gain.
///
/// # Errors
///
/// `rise`/`fall` not a rise and a fall with a plateau (or dwell) between them, or a plateau too
/// short for `k` ([`KinematicsError::Option`] naming `k`).
pub fn stretch_flanks(
    curve: &LiftCurve,
    rise: usize,
    fall: usize,
    k: f64,
) -> Result<LiftCurve, KinematicsError> {
    let bad = |reason: String| KinematicsError::Option { field: "k", reason };
    let segs = curve
        .segments()
        .ok_or_else(|| bad("the curve is a table, not segments".into()))?;
    let plateau = rise + 1;
    let shape_ok = fall > plateau
        && fall < segs.len()
        && matches!(segs[rise], Segment::Rise { .. })
        && matches!(segs[fall], Segment::Fall { .. })
        && matches!(
            segs[plateau],
            Segment::Plateau { .. } | Segment::Dwell { .. }
        );
    if !shape_ok {
        return Err(bad(format!(
            "segments {} and {} are not a rise and a fall with a plateau after the rise",
            rise + 1,
            fall + 1
        )));
    }
    let gain = (k - 1.0) * (segs[rise].duration_deg() + segs[fall].duration_deg());
    let left = segs[plateau].duration_deg() - gain;
    if !(k >= 1.0) || left < 0.0 {
        return Err(bad(format!(
            "{k} does not fit: the plateau has {}°",
            segs[plateau].duration_deg()
        )));
    }
    let scaled = |s: &Segment| match s.clone() {
        Segment::Rise {
            law,
            duration_deg,
            to_mm,
        } => Segment::Rise {
            law,
            duration_deg: duration_deg * k,
            to_mm,
        },
        Segment::Fall {
            law,
            duration_deg,
            to_mm,
        } => Segment::Fall {
            law,
            duration_deg: duration_deg * k,
            to_mm,
        },
        other => other,
    };
    let mut out: Vec<Segment> = segs.to_vec();
    out[rise] = scaled(&segs[rise]);
    out[fall] = scaled(&segs[fall]);
    out[plateau] = match segs[plateau] {
        Segment::Dwell { .. } => Segment::Dwell { duration_deg: left },
        _ => Segment::Plateau { duration_deg: left },
    };
    LiftCurve::from_segments(curve.name(), curve.max_lift(), &out).map_err(|source| {
        KinematicsError::Synthesis {
            what: "stretched eccentric curve",
            source,
        }
    })
}

/// `base` with its eccentric synthesised anew for `curve` (layout, working curve and cam kept).
///
/// # Errors
///
/// A failed eccentric synthesis ([`KinematicsError::Synthesis`]).
pub fn with_eccentric(
    base: &Design,
    curve: LiftCurve,
    synthesis_step: f64,
) -> Result<Design, KinematicsError> {
    let eccentric = synthesize_eccentric(
        &base.layout,
        &base.working,
        |t| curve.eval(t).v,
        synthesis_step,
    )
    .map_err(|source| KinematicsError::Synthesis {
        what: "eccentric candidate",
        source,
    })?;
    Ok(Design {
        eccentric,
        eccentric_lift: curve,
        ..base.clone()
    })
}

/// The result of [`stretch_eccentric`].
#[derive(Clone, Debug)]
pub struct Stretch {
    /// The flank factor found (1 when the curve-alone optimum passes with the cam).
    pub factor: f64,
    /// The stretched curve.
    pub curve: LiftCurve,
    /// The superposed motion of the curve as given (`k = 1`).
    pub alone: Superposed,
    /// The superposed motion of the stretched curve, measured again.
    pub judged: Superposed,
    /// Whether `judged` meets the limits. When no factor does, `factor`, `curve` and `judged`
    /// are those of the scanned factor with the least relative excess.
    pub meets: bool,
    /// Designs simulated over the phases.
    pub evaluations: usize,
}

/// The smallest flank factor whose superposed valve motion meets `limits` (module docs).
///
/// # Errors
///
/// A curve without a rise–plateau–fall ([`stretch_flanks`]), a tolerance ≤ 0, a failed
/// synthesis or solve. No factor meeting the limits is not an error: [`Stretch::meets`].
#[allow(clippy::too_many_arguments)] // one argument per quantity the docs name
pub fn stretch_eccentric(
    base: &Design,
    curve: &LiftCurve,
    rise: usize,
    fall: usize,
    synthesis_step: f64,
    phases_deg: &[f64],
    opts: &RunOptions,
    limits: &MotionLimits,
    tolerance_deg: f64,
) -> Result<Stretch, KinematicsError> {
    if !(tolerance_deg > 0.0) {
        return Err(KinematicsError::Option {
            field: "tolerance",
            reason: format!("{tolerance_deg}° must be positive"),
        });
    }
    let mut evaluations = 0;
    let mut eval = |k: f64| -> Result<(LiftCurve, Superposed), KinematicsError> {
        let c = stretch_flanks(curve, rise, fall, k)?;
        let d = with_eccentric(base, c.clone(), synthesis_step)?;
        evaluations += 1;
        Ok((c, judge(&Mechanism::from_design(&d), phases_deg, opts)?))
    };
    let (c1, alone) = eval(1.0)?;
    if alone.meets(limits) {
        return Ok(Stretch {
            factor: 1.0,
            curve: c1,
            alone,
            judged: alone,
            meets: true,
            evaluations,
        });
    }
    let segs = curve.segments().unwrap_or(&[]);
    let flanks = segs[rise].duration_deg() + segs[fall].duration_deg();
    // The slowest flanks leave the plateau 1e-6° (the pasted resolution): a plateau of zero
    // length is no segment.
    let k_max = 1.0 + (segs[rise + 1].duration_deg() - MIN_PLATEAU_DEG).max(0.0) / flanks;
    // Slower flanks lower the disk's own accelerations but move its flank ends into the other
    // disk's events, so feasibility need not grow with k: scan first, then bisect between the
    // last infeasible and the first feasible factor.
    let mut lo = 1.0;
    let mut found = None;
    let mut least = (f64::INFINITY, 1.0, c1.clone(), alone);
    for i in 1..=SCAN_POINTS {
        let k = 1.0 + (k_max - 1.0) * i as f64 / SCAN_POINTS as f64;
        let (c, sp) = eval(k)?;
        if sp.meets(limits) {
            found = Some((k, c, sp));
            break;
        }
        let excess = relative_excess(&sp, limits);
        if excess < least.0 {
            least = (excess, k, c, sp);
        }
        lo = k;
    }
    let Some((mut hi, c_hi, s_hi)) = found else {
        return Ok(Stretch {
            factor: least.1,
            curve: least.2,
            alone,
            judged: least.3,
            meets: false,
            evaluations,
        });
    };
    let mut best = (c_hi, s_hi);
    for _ in 0..MAX_BISECTIONS {
        if (hi - lo) * flanks <= tolerance_deg {
            break;
        }
        let mid = 0.5 * (lo + hi);
        let (c, sp) = eval(mid)?;
        if sp.meets(limits) {
            hi = mid;
            best = (c, sp);
        } else {
            lo = mid;
        }
    }
    Ok(Stretch {
        factor: hi,
        curve: best.0,
        alone,
        judged: best.1,
        meets: true,
        evaluations,
    })
}

/// Sum of the relative excesses over the limits (0 when all hold).
fn relative_excess(s: &Superposed, limits: &MotionLimits) -> f64 {
    (s.acc_max.value / limits.acc_max - 1.0).max(0.0)
        + (s.acc_min.value / limits.acc_min - 1.0).max(0.0)
        + (s.jerk_max.value / limits.jerk_max - 1.0).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use hvvt_synthesis::law::Law;

    fn curve() -> LiftCurve {
        LiftCurve::from_segments(
            "eccentric",
            9.0,
            &[
                Segment::Dwell { duration_deg: 20.0 },
                Segment::Rise {
                    law: Law::Poly4567,
                    duration_deg: 80.0,
                    to_mm: None,
                },
                Segment::Plateau { duration_deg: 60.0 },
                Segment::Fall {
                    law: Law::Poly4567,
                    duration_deg: 70.0,
                    to_mm: None,
                },
                Segment::Dwell {
                    duration_deg: 130.0,
                },
            ],
        )
        .unwrap()
    }

    #[test]
    fn stretched_flanks_keep_the_event_and_scale_the_flank_accelerations() {
        let c = curve();
        let k = 1.25;
        let s = stretch_flanks(&c, 1, 3, k).unwrap();
        let d: Vec<f64> = s
            .segments()
            .unwrap()
            .iter()
            .map(|g| g.duration_deg())
            .collect();
        assert_eq!(d, vec![20.0, 100.0, 22.5, 87.5, 130.0]);
        // The rise's acceleration at the same fraction of the flank falls as 1/k².
        let at = |c: &LiftCurve, deg: f64| c.eval(deg.to_radians()).d2;
        let (a0, a1) = (at(&c, 20.0 + 0.2 * 80.0), at(&s, 20.0 + 0.2 * 100.0));
        assert!((a1 - a0 / (k * k)).abs() <= 1e-9 * a0.abs(), "{a0} {a1}");
        // The fall ends where it did: the event keeps its length.
        for c in [&c, &s] {
            assert!(c.eval(229.0f64.to_radians()).v > 0.0);
            assert!(c.eval(230.5f64.to_radians()).v.abs() < 1e-12);
        }
    }

    #[test]
    fn a_stretch_the_plateau_cannot_hold_or_a_wrong_segment_is_refused() {
        let c = curve();
        // 60° of plateau over 150° of flanks: k up to 1.4.
        assert!(stretch_flanks(&c, 1, 3, 1.4).is_ok());
        for (rise, fall, k) in [
            (1, 3, 1.41),
            (1, 3, 0.9),
            (0, 3, 1.1),
            (1, 2, 1.1),
            (2, 3, 1.1),
        ] {
            let e = stretch_flanks(&c, rise, fall, k).unwrap_err();
            assert!(
                matches!(e, KinematicsError::Option { field: "k", .. }),
                "{e}"
            );
        }
    }
}
