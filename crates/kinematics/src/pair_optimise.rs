//! The superposition-aware pair optimiser: both input curves of a two-disk design shaped together
//! so that the *simulated* valve motion (synthesis + forward solve) meets the limits at every
//! phase of the range, and the closing acceleration of the reduced lifts is as high as allowed
//! (the paper's lift-reduction strategy, Figure 13). docs/optimise.md gives the formulation.
//!
//! # Shapes
//!
//! The partial event of lift reduction opens on the cam's rise and closes on the eccentric's
//! fall, so those two flanks are the design variables. Each is an acceleration law
//! ([`FlankFamily`]): a positive lobe on `(0, t₁)`, zero acceleration on `[t₁, t₂]` (a cruise at
//! constant velocity, so that the other disk's acceleration is not added to or taken from the
//! flank's there) and a negative lobe on `(t₂, 1)`, with the lobe levels fixed by the closure
//! ([`hvvt_synthesis::accel`]); each lobe has [`LOBE_CONTROLS`] controls whose ratios are free
//! ([`Parametrisation::Free`]; [`Flank::tapered`] builds the first search's flat-and-tapered
//! lobes). A [`Flank`] is `(β, t₁, t₂, lobe controls)`: duration in degrees of the disk's own
//! angle, the two fractions and each lobe's magnitudes. The cam's fall mirrors its rise and the
//! eccentric's rise mirrors its fall ([`hvvt_synthesis::law::Law::reversed`]); each curve keeps
//! its plateau ([`PairProblem::plateaus_deg`]) and a base dwell fills the revolution.
//!
//! # Objective and constraints
//!
//! At each phase of the range the design is simulated ([`Run::simulate`], [`analysis::sweep`]).
//! The objective is the smallest closing acceleration ([`analysis::closing_acceleration`]) of
//! the members whose maximum lift is at least [`Objective::lift_floor`]; it is maximised subject
//! to every row of [`limits::Limits`] that a design without body outlines has (acceleration
//! extremes, zero-lift integrity, undercut and concave radii, pressure angles) and to the opening
//! duration at [`Objective::duration_lift`] being at most [`Objective::duration_max`]. The
//! search maximises a smooth minimum of those members ([`Objective::softness`]); the result is
//! the best feasible candidate ([`PairOptimum::best`]).
//!
//! Both derivative rows are taken on [`Run::simulate`]'s branch derivatives: where the valve
//! lands on (or leaves) the zero-lift arc while both disks move, its acceleration steps from the
//! closing (opening) acceleration to 0. That step is the strategy's (the paper's Figure 13
//! quantity is its height); no stencil differences across it, so the jerk row is the jerk of
//! the motion on either side and the step shows as the lifted branch's acceleration at the seat
//! ([`crate::Event::seat_acc_close`], [`crate::Event::seat_acc_open`]). Those extrapolated seat
//! values join the `acc_max` / `acc_min` rows: the step lies between samples, and a finer grid
//! would put a sample nearer to it.
//!
//! # Method
//!
//! The variables ([`Parametrisation`]: 14 free, or the 8 of the tapered family) are searched by
//! Nelder–Mead (adaptive coefficients, Gao & Han 2012) on the exact-penalty function
//! `−objective + W · Σ violationᵢ / scaleᵢ`, restarted from the best point until a restart gains
//! less than the tolerance. A candidate that cannot be synthesised or solved is refused with a
//! large finite value, so the simplex walks away from it. The method needs no gradients: the
//! objective is a minimum over phases and the constraints are maxima over phases and cam angles,
//! neither is smooth. It finds a local optimum; the result is evaluated again and its
//! constraints are reported exactly as found ([`PairEvaluation::constraints`]).
//!
//! # Tolerance
//!
//! [`PairOptions::tolerance`] is absolute, in mm/rad² on the penalised objective: a Nelder–Mead
//! run stops when its simplex's values are within it, the search when a restart gains less.
//! Every figure of an evaluation is measured on the run's grid (cam step and phases of the
//! [`PairProblem`]); docs/optimise.md and the tests bound what a finer grid adds. A search that
//! reaches [`PairOptions::max_evaluations`] stops with `converged == false` and says so.
//!
//! # Speed
//!
//! The phases of one evaluation are simulated in parallel on the machine's cores
//! ([`crate::par::try_map`], work stealing: each phase is one independent continuation run,
//! so the results do not depend on which thread runs it).

use crate::analysis::{self, ContourCurvature, Sweep};
use crate::family::{duration_at_lift, Family, Swept};
use crate::limits::{self, Bound, LimitRow};
use crate::{KinematicsError, Mechanism, Run, RunOptions};
use hvvt_synthesis::accel::{AccelerationLaw, EndJerk};
use hvvt_synthesis::law::Law;
use hvvt_synthesis::lift::{LiftCurve, PieceKind, Segment};
use hvvt_synthesis::{synthesize_cam, Design, SynthesisError};
use std::time::{Duration, Instant};

/// The duration a family that never reaches the partial lift is counted with, degCA: a whole
/// cycle.
pub const UNREACHED_DURATION: f64 = 720.0;

/// Weight of a relative constraint violation against the objective (mm/rad² per unit).
const PENALTY_WEIGHT: f64 = 1000.0;

/// Value of a candidate that cannot be synthesised or simulated.
const REFUSED: f64 = 1e9;

/// Initial simplex edges of the successive Nelder–Mead runs, as fractions of each variable's
/// scale (the last one repeats).
const RESTART_STEPS: [f64; 3] = [0.1, 0.04, 0.02];

/// Consecutive restarts that must each gain less than the tolerance to stop.
const QUIET_RESTARTS: usize = 1;

/// Interior control values of each lobe of a flank (the lobe has one more knot interval).
pub const LOBE_CONTROLS: usize = 3;

/// The law family of a flank: a positive lobe, a cruise at zero acceleration, a negative lobe
/// (module docs), each lobe with [`LOBE_CONTROLS`] control values at equally spaced knots.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FlankFamily {
    /// Knot intervals of the cruise (at least 1).
    pub cruise_intervals: usize,
    /// End condition of the acceleration spline.
    pub ends: EndJerk,
}

impl Default for FlankFamily {
    /// 3 intervals in the cruise, zero end jerk.
    fn default() -> FlankFamily {
        FlankFamily {
            cruise_intervals: 3,
            ends: EndJerk::Zero,
        }
    }
}

impl FlankFamily {
    /// The law of `flank`: the positive lobe on `(0, t1)`, zero on `[t1, t2]`, the negative lobe
    /// on `(t2, 1)`; each lobe's controls are its magnitudes at [`LOBE_CONTROLS`] equally spaced
    /// interior knots, 0 at `t1`, `t2` and the cruise's knots. The closure sets each lobe's level,
    /// so only the ratios within a lobe matter.
    ///
    /// # Errors
    ///
    /// `0 < t1 < t2 < 1` and positive finite magnitudes are needed; otherwise, and when the
    /// shape does not close ([`AccelerationLaw::new`]), [`SynthesisError::InputCurve`].
    pub fn law(&self, flank: &Flank) -> Result<AccelerationLaw, SynthesisError> {
        let (t1, t2) = (flank.t1, flank.t2);
        let c = self.cruise_intervals.max(1);
        let m = LOBE_CONTROLS + 1;
        let positive_magnitudes = flank
            .positive
            .iter()
            .chain(&flank.negative)
            .all(|&a| a > 0.0 && a.is_finite());
        if !(t1 > 0.0 && t2 > t1 && t2 < 1.0 && positive_magnitudes) {
            return Err(SynthesisError::InputCurve {
                curve: "pair flank".into(),
                segment: None,
                reason: format!(
                    "needs 0 < t1 < t2 < 1 and positive lobe magnitudes, not t1 = {t1}, t2 = {t2}, \
                     lobes {:?} / {:?}",
                    flank.positive, flank.negative
                ),
            });
        }
        let mut knots = Vec::with_capacity(2 * m + c);
        let mut controls = Vec::with_capacity(2 * m + c);
        for k in 1..m {
            knots.push(t1 * k as f64 / m as f64);
            controls.push(flank.positive[k - 1]);
        }
        for k in 0..=c {
            knots.push(t1 + (t2 - t1) * k as f64 / c as f64);
            controls.push(0.0);
        }
        for k in 1..m {
            knots.push(t2 + (1.0 - t2) * k as f64 / m as f64);
            controls.push(-flank.negative[k - 1]);
        }
        AccelerationLaw::new(&knots, &controls, self.ends)
    }

    /// The flank of duration `duration_deg` whose law is `law`, when the law is of this family
    /// (the knots and zero controls [`FlankFamily::law`] places, to 1e-9); `None` otherwise.
    pub fn flank_of(&self, duration_deg: f64, law: &AccelerationLaw) -> Option<Flank> {
        let c = self.cruise_intervals.max(1);
        let n = LOBE_CONTROLS;
        let (knots, controls) = (law.knots(), law.controls());
        if knots.len() != 2 * n + c + 1 || law.ends() != self.ends {
            return None;
        }
        let (t1, t2) = (knots[n], knots[n + c]);
        let mut positive = [0.0; LOBE_CONTROLS];
        let mut negative = [0.0; LOBE_CONTROLS];
        positive.copy_from_slice(&controls[..n]);
        for (d, &a) in negative.iter_mut().zip(&controls[n + c + 1..]) {
            *d = -a;
        }
        let flank = Flank {
            duration_deg,
            t1,
            t2,
            positive,
            negative,
        };
        let rebuilt = self.law(&flank).ok()?;
        let same = rebuilt
            .knots()
            .iter()
            .zip(knots.iter())
            .chain(rebuilt.controls().iter().zip(controls.iter()))
            .all(|(a, b)| (a - b).abs() <= 1e-9);
        same.then_some(flank)
    }
}

/// One flank of the pair: duration (degrees of the disk's own angle), the lobe fractions and
/// the lobes' shapes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Flank {
    /// Duration, degrees.
    pub duration_deg: f64,
    /// End of the positive lobe, fraction of the duration.
    pub t1: f64,
    /// Start of the negative lobe, fraction of the duration.
    pub t2: f64,
    /// Magnitudes of the positive lobe's controls, in the law's order (from `u = 0` to `t1`).
    pub positive: [f64; LOBE_CONTROLS],
    /// Magnitudes of the negative lobe's controls, in the law's order (from `t2` to `u = 1`).
    pub negative: [f64; LOBE_CONTROLS],
}

impl Flank {
    /// The flank of the first search's family: the shorter (strong) lobe flat, the longer
    /// (gentle) one tapered linearly from 1 next to the cruise to `taper` at its far end.
    pub fn tapered(duration_deg: f64, t1: f64, t2: f64, taper: f64) -> Flank {
        let n = LOBE_CONTROLS;
        let ramp = |j: usize| 1.0 + (taper - 1.0) * j as f64 / (n - 1).max(1) as f64;
        let (mut positive, mut negative) = ([1.0; LOBE_CONTROLS], [1.0; LOBE_CONTROLS]);
        if 1.0 - t2 > t1 {
            for (k, a) in negative.iter_mut().enumerate() {
                *a = ramp(k);
            }
        } else {
            for (k, a) in positive.iter_mut().enumerate() {
                *a = ramp(n - 1 - k);
            }
        }
        Flank {
            duration_deg,
            t1,
            t2,
            positive,
            negative,
        }
    }

    /// The gentle lobe's far-end magnitude over the one next to the cruise (1: flat; the
    /// [`Flank::tapered`] taper).
    pub fn taper(&self) -> f64 {
        if 1.0 - self.t2 > self.t1 {
            self.negative[LOBE_CONTROLS - 1] / self.negative[0]
        } else {
            self.positive[0] / self.positive[LOBE_CONTROLS - 1]
        }
    }
}

/// Which of a flank's numbers the search moves.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Parametrisation {
    /// Duration, `t1`, `t2` and the gentle lobe's taper ([`Flank::tapered`]): 4 a flank.
    Tapered,
    /// Duration, `t1`, `t2` and every lobe magnitude but the one next to the cruise (fixed at
    /// 1: the closure sets each lobe's level): 3 + 2 (`LOBE_CONTROLS` − 1) a flank.
    #[default]
    Free,
}

impl Parametrisation {
    fn encode(self, f: &Flank) -> Vec<f64> {
        let mut x = vec![f.duration_deg, f.t1, f.t2];
        match self {
            Parametrisation::Tapered => x.push(f.taper()),
            Parametrisation::Free => {
                let near_p = f.positive[LOBE_CONTROLS - 1];
                let near_n = f.negative[0];
                x.extend(f.positive[..LOBE_CONTROLS - 1].iter().map(|a| a / near_p));
                x.extend(f.negative[1..].iter().map(|a| a / near_n));
            }
        }
        x
    }

    fn decode(self, x: &[f64]) -> Flank {
        match self {
            Parametrisation::Tapered => Flank::tapered(x[0], x[1], x[2], x[3]),
            Parametrisation::Free => {
                let n = LOBE_CONTROLS - 1;
                let mut positive = [1.0; LOBE_CONTROLS];
                let mut negative = [1.0; LOBE_CONTROLS];
                positive[..n].copy_from_slice(&x[3..3 + n]);
                negative[1..].copy_from_slice(&x[3 + n..3 + 2 * n]);
                Flank {
                    duration_deg: x[0],
                    t1: x[1],
                    t2: x[2],
                    positive,
                    negative,
                }
            }
        }
    }

    /// Numbers a flank.
    fn len(self) -> usize {
        match self {
            Parametrisation::Tapered => 4,
            Parametrisation::Free => 3 + 2 * (LOBE_CONTROLS - 1),
        }
    }

    /// Each number's scale for the simplex: degrees for the duration, the fractions and
    /// magnitudes themselves.
    fn scales(self) -> Vec<f64> {
        let mut v = vec![20.0, 0.5, 0.5];
        v.resize(self.len(), 1.0);
        v
    }
}

/// The two shaped flanks: the cam's rise (its fall is the mirror) and the eccentric's fall (its
/// rise is the mirror).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairShape {
    /// The cam's rise.
    pub cam_rise: Flank,
    /// The eccentric's fall.
    pub eccentric_fall: Flank,
}

impl PairShape {
    fn to_vec(self, p: Parametrisation) -> Vec<f64> {
        let mut x = p.encode(&self.cam_rise);
        x.extend(p.encode(&self.eccentric_fall));
        x
    }

    fn from_slice(x: &[f64], p: Parametrisation) -> PairShape {
        PairShape {
            cam_rise: p.decode(&x[..p.len()]),
            eccentric_fall: p.decode(&x[p.len()..]),
        }
    }
}

/// What the pair maximises and the duration constraint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Objective {
    /// Members with at least this maximum lift count in the objective, mm (the paper: 3).
    pub lift_floor: f64,
    /// The partial lift whose opening duration is constrained, mm (the paper: 2).
    pub duration_lift: f64,
    /// The largest opening duration allowed there, degCA (the paper's HVVT: 104).
    pub duration_max: f64,
    /// Softness of the smooth minimum the search maximises, mm/rad² (0: the plain minimum).
    /// The search's value is `−s·ln(mean exp(−cᵢ/s))` over the closing accelerations `cᵢ` of the
    /// members at or above the floor: between the minimum and the mean, within `s·ln N` of the
    /// minimum, so that every member near the minimum pulls, not only the lowest sample. The
    /// reported objective is always the plain minimum.
    pub softness: f64,
}

impl Default for Objective {
    /// Floor 3 mm, at most 105 degCA at 2 mm, the plain minimum.
    fn default() -> Objective {
        Objective {
            lift_floor: 3.0,
            duration_lift: 2.0,
            duration_max: 105.0,
            softness: 0.0,
        }
    }
}

/// The pair problem: a synthesised design whose two input curves are replaced, and how it is
/// judged.
#[derive(Clone, Debug)]
pub struct PairProblem {
    /// The design as given: layout, working curve and the curves' maximum lift are kept.
    pub base: Design,
    /// Plateaus of the cam's and the eccentric's curve, degrees.
    pub plateaus_deg: [f64; 2],
    /// The flanks' law family.
    pub family: FlankFamily,
    /// Which numbers of the flanks the search moves.
    pub parametrisation: Parametrisation,
    /// Disk-angle step of the pitch-curve synthesis, radians.
    pub synthesis_step: f64,
    /// The phases evaluated, degrees.
    pub phases_deg: Vec<f64>,
    /// Cam step and duration threshold of the runs (the event window is the candidate's).
    pub options: RunOptions,
    /// The limits (the acceleration rows with the seat steps, module docs; clearance is not
    /// checked).
    pub limits: limits::Limits,
    /// The objective.
    pub objective: Objective,
}

/// One constraint of an evaluation: a limit row, or the duration at the partial lift.
pub type Constraint = LimitRow;

/// A candidate evaluated over the phase range.
#[derive(Clone, Debug)]
pub struct PairEvaluation {
    /// The shape.
    pub shape: PairShape,
    /// The synthesised design.
    pub design: Design,
    /// The family over the phases (max lift, duration, closing acceleration).
    pub family: Family,
    /// The cam angle of each member's closing acceleration, degrees.
    pub closing_at_deg: Vec<Option<f64>>,
    /// The objective: the smallest closing acceleration at or above the lift floor, mm/rad²,
    /// with the phase where it occurs (`None` when no member reaches the floor).
    pub objective: Option<(f64, f64)>,
    /// The smooth minimum the search maximises ([`Objective::softness`]; the objective's value
    /// when the softness is 0).
    pub soft_objective: Option<f64>,
    /// The opening duration at the partial lift, degCA.
    pub duration: Option<f64>,
    /// Every constraint, the duration last (`duration_at_lift`).
    pub constraints: Vec<Constraint>,
}

impl PairEvaluation {
    /// Whether every constraint holds and the objective exists.
    pub fn feasible(&self) -> bool {
        self.objective.is_some() && self.constraints.iter().all(LimitRow::pass)
    }

    /// The constraints closest to binding: those within `fraction` of their limit (relative
    /// margin), and every failed one.
    pub fn active(&self, fraction: f64) -> Vec<&Constraint> {
        self.constraints
            .iter()
            .filter(|r| {
                r.margin()
                    .is_some_and(|m| m < fraction * r.limit.abs().max(1e-9))
            })
            .collect()
    }

    /// `−objective + W·Σ relative violations` (module docs).
    fn penalised(&self) -> f64 {
        let violation: f64 = self
            .constraints
            .iter()
            .filter_map(|r| r.margin().map(|m| (m, r.limit.abs().max(1.0))))
            .map(|(m, s)| if m.is_nan() { 1.0 } else { (-m).max(0.0) / s })
            .sum();
        match self.soft_objective {
            Some(o) => -o + PENALTY_WEIGHT * violation,
            None => REFUSED / 10.0 + PENALTY_WEIGHT * violation,
        }
    }
}

/// Tolerance, budget and progress interval of the search.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairOptions {
    /// Absolute tolerance on the penalised objective, mm/rad² (module docs). Default 0.05.
    pub tolerance: f64,
    /// Most candidate evaluations. Default 600.
    pub max_evaluations: usize,
    /// Least time between two progress calls. Default 1 s.
    pub progress_interval: Duration,
}

impl Default for PairOptions {
    fn default() -> PairOptions {
        PairOptions {
            tolerance: 0.05,
            max_evaluations: 600,
            progress_interval: Duration::from_secs(1),
        }
    }
}

/// Where the search stands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairProgress {
    /// Candidate evaluations so far.
    pub evaluations: usize,
    /// The best penalised value so far (−objective when feasible), mm/rad².
    pub best: f64,
    /// The best feasible objective so far, mm/rad².
    pub best_feasible: Option<f64>,
    /// Time since the search started.
    pub elapsed: Duration,
    /// Whether this is the last call.
    pub done: bool,
}

/// The result of the search.
#[derive(Clone, Debug)]
pub struct PairOptimum {
    /// The start, evaluated.
    pub start: PairEvaluation,
    /// The best candidate found, evaluated: the feasible one with the largest objective, or,
    /// when none is feasible, the one with the smallest penalised value.
    pub best: PairEvaluation,
    /// Candidate evaluations.
    pub evaluations: usize,
    /// Whether the search met its tolerance within its budget.
    pub converged: bool,
    /// Time of the whole search.
    pub elapsed: Duration,
}

impl PairProblem {
    /// The problem of `base` over `phases_deg`: plateaus from its curves (the first plateau of
    /// each, 0 without one), the default family and objective, the pitch curves synthesised at
    /// `synthesis_step` (radians).
    pub fn new(
        base: Design,
        synthesis_step: f64,
        phases_deg: Vec<f64>,
        options: RunOptions,
        limits: limits::Limits,
    ) -> PairProblem {
        let plateau = |c: &LiftCurve| {
            c.plateaus()
                .first()
                .map_or(0.0, |p| p.duration_rad().to_degrees())
        };
        let plateaus_deg = [plateau(&base.cam_lift), plateau(&base.eccentric_lift)];
        PairProblem {
            base,
            plateaus_deg,
            family: FlankFamily::default(),
            parametrisation: Parametrisation::default(),
            synthesis_step,
            phases_deg,
            options,
            limits,
            objective: Objective::default(),
        }
    }

    /// A start for the search: the base design's own flanks when both are of the family (the
    /// cam's first rise, the eccentric's last fall: a design this optimiser made), else its
    /// durations (60° without one) with a short strong lobe and a long gentle one on each, a
    /// cruise between.
    pub fn start(&self) -> PairShape {
        let piece = |c: &LiftCurve, kind: PieceKind| -> Option<(f64, Option<Flank>)> {
            let ps = c.pieces();
            let mut it = ps.iter().filter(|p| p.kind == kind);
            let p = if kind == PieceKind::Rise {
                it.next()
            } else {
                it.next_back()
            }?;
            let beta = p.duration_rad().to_degrees();
            let segments = c.segments()?;
            let law = segments.iter().find_map(|s| match (s, kind) {
                (
                    Segment::Rise {
                        law, duration_deg, ..
                    },
                    PieceKind::Rise,
                )
                | (
                    Segment::Fall {
                        law, duration_deg, ..
                    },
                    PieceKind::Fall,
                ) if (duration_deg - beta).abs() < 1e-9 => Some(law),
                _ => None,
            });
            // The cam's rise and the eccentric's fall carry the family's law itself
            // ([`PairProblem::curves`]).
            let flank = law
                .and_then(Law::as_acceleration)
                .and_then(|a| self.family.flank_of(beta, a));
            Some((beta, flank))
        };
        let cam = piece(&self.base.cam_lift, PieceKind::Rise);
        let ecc = piece(&self.base.eccentric_lift, PieceKind::Fall);
        if let (Some((_, Some(c))), Some((_, Some(e)))) = (cam, ecc) {
            return PairShape {
                cam_rise: c,
                eccentric_fall: e,
            };
        }
        PairShape {
            cam_rise: Flank::tapered(cam.map_or(60.0, |c| c.0), 0.2, 0.25, 1.0),
            eccentric_fall: Flank::tapered(ecc.map_or(60.0, |e| e.0), 0.75, 0.8, 1.0),
        }
    }

    /// The two input curves of `shape`: cam `[rise, plateau, fall (mirror), dwell]`, eccentric
    /// `[rise (mirror), plateau, fall, dwell]`.
    ///
    /// # Errors
    ///
    /// A flank that does not close or durations that leave no base dwell
    /// ([`SynthesisError::InputCurve`]).
    pub fn curves(&self, shape: &PairShape) -> Result<(LiftCurve, LiftCurve), SynthesisError> {
        let h = self.base.layout.valve_max_lift;
        let curve = |name: &str,
                     flank: &Flank,
                     plateau: f64,
                     fall_shaped: bool|
         -> Result<LiftCurve, SynthesisError> {
            let law = Law::acceleration(self.family.law(flank)?);
            let (rise, fall) = if fall_shaped {
                (law.reversed(), law)
            } else {
                (law.clone(), law.reversed())
            };
            let beta = flank.duration_deg;
            let dwell = 360.0 - 2.0 * beta - plateau;
            if !(beta > 0.0 && dwell > 0.0) {
                return Err(SynthesisError::InputCurve {
                    curve: name.into(),
                    segment: None,
                    reason: format!(
                        "flanks of {beta}° and a plateau of {plateau}° leave no base dwell"
                    ),
                });
            }
            LiftCurve::from_segments(
                name,
                h,
                &[
                    Segment::Rise {
                        law: rise,
                        duration_deg: beta,
                        to_mm: None,
                    },
                    Segment::Plateau {
                        duration_deg: plateau,
                    },
                    Segment::Fall {
                        law: fall,
                        duration_deg: beta,
                        to_mm: None,
                    },
                    Segment::Dwell {
                        duration_deg: dwell,
                    },
                ],
            )
        };
        Ok((
            curve("cam", &shape.cam_rise, self.plateaus_deg[0], false)?,
            curve(
                "eccentric",
                &shape.eccentric_fall,
                self.plateaus_deg[1],
                true,
            )?,
        ))
    }

    /// The design of `shape`: the base design with both disks synthesised anew.
    ///
    /// # Errors
    ///
    /// As [`PairProblem::curves`], or a failed disk synthesis, as [`KinematicsError::Synthesis`].
    pub fn design(&self, shape: &PairShape) -> Result<Design, KinematicsError> {
        let wrap = |source| KinematicsError::Synthesis {
            what: "pair candidate",
            source,
        };
        let (cam_lift, eccentric_lift) = self.curves(shape).map_err(wrap)?;
        let b = &self.base;
        let cam =
            synthesize_cam(&b.layout, |t| cam_lift.eval(t).v, self.synthesis_step).map_err(wrap)?;
        let with_cam = Design {
            cam,
            cam_lift,
            ..b.clone()
        };
        crate::superposed::with_eccentric(&with_cam, eccentric_lift, self.synthesis_step)
    }

    /// Evaluates `shape` over the phases (module docs).
    ///
    /// # Errors
    ///
    /// A candidate that cannot be synthesised, a bad run option or a failed solve.
    pub fn evaluate(&self, shape: &PairShape) -> Result<PairEvaluation, KinematicsError> {
        let design = self.design(shape)?;
        let working = self.working_curvature()?;
        self.evaluate_design(*shape, design, working)
    }

    fn working_curvature(&self) -> Result<ContourCurvature, KinematicsError> {
        analysis::working_curvature(&self.base.working, &self.base.layout, 200, 1000).map_err(
            |source| KinematicsError::Geometry {
                what: "working curve zero-lift arc",
                source,
            },
        )
    }

    fn evaluate_design(
        &self,
        shape: PairShape,
        design: Design,
        working: ContourCurvature,
    ) -> Result<PairEvaluation, KinematicsError> {
        let mech = Mechanism::from_design(&design);
        let options = RunOptions {
            event: design.event_window(),
            ..self.options
        };
        let (runs, sweeps) = simulate_parallel(&mech, &self.phases_deg, &options)?;
        let curvature = [
            analysis::disk_curvature(&design.cam),
            analysis::disk_curvature(&design.eccentric),
            working,
        ];
        let swept = Swept::of(&mech);
        let mut rows = limits::limit_rows(&self.limits, &runs, &sweeps, &curvature, swept.noun());
        limits::label_pressure_rows(&mut rows, design.layout.guided);
        fold_seat_steps(&mut rows, &runs);
        let family = Family::from_runs(
            "pair candidate",
            "pair candidate",
            swept,
            options.threshold,
            &runs,
        );
        let closing_at_deg = runs
            .iter()
            .map(|r| analysis::closing_acceleration(r).map(|(_, t)| t.to_degrees()))
            .collect();
        let ob = &self.objective;
        let members: Vec<(f64, f64)> = family
            .points
            .iter()
            .filter(|p| p.max_lift >= ob.lift_floor)
            .filter_map(|p| p.closing_acc.map(|a| (a, p.angle_deg)))
            .collect();
        let objective = members.iter().copied().min_by(|a, b| a.0.total_cmp(&b.0));
        let soft_objective = objective.map(|(lo, _)| soft_min(&members, lo, ob.softness));
        let duration = duration_at_lift(&family.points, ob.duration_lift);
        rows.push(LimitRow {
            name: "duration_at_lift".into(),
            description: format!(
                "opening duration at {} mm partial lift (interpolated between phases)",
                ob.duration_lift
            ),
            // A family that does not reach the partial lift fails the row: it counts as a whole
            // cycle (finite, so that it prints and penalises like any other violation).
            value: Some(duration.unwrap_or(UNREACHED_DURATION)),
            limit: ob.duration_max,
            bound: Bound::Max,
            unit: "degCA",
            at: match duration {
                Some(_) => format!("{} mm partial lift", ob.duration_lift),
                None => format!(
                    "the family does not reach {} mm (counted as {UNREACHED_DURATION} degCA)",
                    ob.duration_lift
                ),
            },
        });
        Ok(PairEvaluation {
            shape,
            design,
            family,
            closing_at_deg,
            objective,
            soft_objective,
            duration,
            constraints: rows,
        })
    }

    /// Searches the pair from `start` (module docs), calling `progress` at most every
    /// [`PairOptions::progress_interval`] and once at the end.
    ///
    /// # Errors
    ///
    /// The start cannot be evaluated (the search needs a start it can simulate), or the
    /// working curve's curvature cannot be measured.
    pub fn optimise(
        &self,
        start: PairShape,
        options: &PairOptions,
        progress: &mut dyn FnMut(PairProgress),
    ) -> Result<PairOptimum, KinematicsError> {
        let t0 = Instant::now();
        let working = self.working_curvature()?;
        let first = self.evaluate_design(start, self.design(&start)?, working.clone())?;
        let mut best = (first.penalised(), first.clone());
        let mut evaluations = 1usize;
        let mut last_report = Instant::now();
        let mut best_feasible = first
            .feasible()
            .then(|| first.objective.map(|o| o.0))
            .flatten();
        // The best feasible candidate is the result when there is one: the penalised value
        // can prefer a point a hair outside a limit.
        let mut best_feasible_ev = first.feasible().then(|| first.clone());
        let mut f = |x: &[f64]| -> f64 {
            if evaluations >= options.max_evaluations {
                return REFUSED;
            }
            evaluations += 1;
            let shape = PairShape::from_slice(x, self.parametrisation);
            let value = match self
                .design(&shape)
                .and_then(|d| self.evaluate_design(shape, d, working.clone()))
            {
                Ok(e) => {
                    let v = e.penalised();
                    if e.feasible() {
                        let o = e.objective.map_or(f64::NEG_INFINITY, |o| o.0);
                        if best_feasible.is_none_or(|b| o > b) {
                            best_feasible = Some(o);
                            best_feasible_ev = Some(e.clone());
                        }
                    }
                    if v < best.0 {
                        best = (v, e);
                    }
                    v
                }
                Err(_) => REFUSED,
            };
            if last_report.elapsed() >= options.progress_interval {
                last_report = Instant::now();
                progress(PairProgress {
                    evaluations,
                    best: best.0,
                    best_feasible,
                    elapsed: t0.elapsed(),
                    done: false,
                });
            }
            value
        };
        let mut scales = self.parametrisation.scales();
        scales.extend(self.parametrisation.scales());
        let mut x = start.to_vec(self.parametrisation);
        let mut fx = f64::INFINITY;
        let mut quiet = 0usize;
        let mut converged = false;
        for k in 0.. {
            let step = RESTART_STEPS[k.min(RESTART_STEPS.len() - 1)];
            let edges: Vec<f64> = scales.iter().map(|s| s * step).collect();
            let (rx, rf, run_converged) = nelder_mead(&mut f, &x, &edges, options.tolerance);
            let gain = fx - rf;
            if rf < fx {
                x = rx;
                fx = rf;
            }
            if !run_converged {
                break;
            }
            if gain.is_finite() && gain < options.tolerance {
                quiet += 1;
                if quiet >= QUIET_RESTARTS {
                    converged = true;
                    break;
                }
            } else {
                quiet = 0;
            }
        }
        let evaluations_done = evaluations;
        progress(PairProgress {
            evaluations: evaluations_done,
            best: best.0,
            best_feasible,
            elapsed: t0.elapsed(),
            done: true,
        });
        Ok(PairOptimum {
            start: first,
            best: best_feasible_ev.unwrap_or(best.1),
            evaluations: evaluations_done,
            converged,
            elapsed: t0.elapsed(),
        })
    }
}

/// `−s·ln(mean exp(−(cᵢ − lo)/s)) + lo` over the values `cᵢ` of `members` (`lo` their minimum,
/// subtracted so that no exponential overflows); `lo` itself when `s` is 0.
fn soft_min(members: &[(f64, f64)], lo: f64, s: f64) -> f64 {
    if s <= 0.0 || members.is_empty() {
        return lo;
    }
    let mean = members
        .iter()
        .map(|(c, _)| (-(c - lo) / s).exp())
        .sum::<f64>()
        / members.len() as f64;
    lo - s * mean.ln()
}

/// Runs and sweeps at every phase, the phases split over the machine's cores (module docs).
fn simulate_parallel(
    mech: &Mechanism,
    phases_deg: &[f64],
    options: &RunOptions,
) -> Result<(Vec<Run>, Vec<Sweep>), KinematicsError> {
    let one = |p: f64| -> Result<(Run, Sweep), KinematicsError> {
        let mut run = Run::simulate(mech, p.to_radians(), options)?;
        run.summary.phase_deg = p;
        let sweep = analysis::sweep(mech, p.to_radians(), options.step)?;
        Ok((run, sweep))
    };
    Ok(crate::par::try_map(phases_deg, |&p| one(p))?
        .into_iter()
        .unzip())
}

/// Adds the acceleration steps at the seats (each event's lifted branch extrapolated to its
/// seats) to the `acc_max` and `acc_min` rows, where they go beyond the samples, with "cam
/// angle, phase" of the lifted sample next to the seat.
pub fn fold_seat_steps(rows: &mut [LimitRow], runs: &[Run]) {
    for r in runs {
        for e in &r.events {
            let sides = [
                (e.seat_acc_open, e.lifted_deg.0),
                (e.seat_acc_close, e.lifted_deg.1),
            ];
            for (acc, deg) in sides {
                let Some(a) = acc else { continue };
                for row in rows.iter_mut() {
                    let beyond = match (row.name.as_str(), row.value) {
                        ("acc_max", Some(v)) => a > v,
                        ("acc_min", Some(v)) => a < v,
                        _ => false,
                    };
                    if beyond {
                        row.value = Some(a);
                        row.at = format!(
                            "seat next to cam angle {deg:.1}°, phase {:.1}°",
                            r.summary.phase_deg
                        );
                    }
                }
            }
        }
    }
}

/// A Nelder–Mead run from `x0` (edges `edges`) until the spread of the simplex's values is
/// within `tol` (absolute; converged when the best is not refused) or every vertex but the best
/// is refused (the evaluation budget is spent, or a corner of the feasible set: not converged;
/// the caller reads the budget). Returns the best vertex, its value and whether it converged.
fn nelder_mead(
    f: &mut dyn FnMut(&[f64]) -> f64,
    x0: &[f64],
    edges: &[f64],
    tol: f64,
) -> (Vec<f64>, f64, bool) {
    let mut converged = false;
    let r = hvvt_synthesis::simplex::minimise(f, x0, edges, &mut |_, v| {
        if v[v.len() - 1] - v[0] <= tol {
            converged = v[0] < REFUSED;
            true
        } else {
            v[1..].iter().all(|&fv| fv >= REFUSED) && v[0] < REFUSED
        }
    });
    (r.x, r.f, converged)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flank_family_has_a_lobe_a_cruise_and_a_lobe_and_closes() {
        let fam = FlankFamily::default();
        let law = fam.law(&Flank::tapered(60.0, 0.2, 0.3, 1.0)).unwrap();
        let e1 = law.eval(1.0);
        assert!((e1.v - 1.0).abs() < 1e-12 && e1.d1.abs() < 1e-12);
        let knots = law.knots();
        let acc = law.accelerations();
        for (k, a) in knots.iter().zip(&acc) {
            if *k < 0.2 - 1e-12 {
                assert!(*a > 0.0, "{k}: {a}");
            } else if *k > 0.3 + 1e-12 {
                assert!(*a < 0.0, "{k}: {a}");
            } else {
                assert_eq!(*a, 0.0, "{k}");
            }
        }
        assert_eq!(knots.len(), 2 * LOBE_CONTROLS + fam.cruise_intervals + 1);
        // A shorter positive lobe must be stronger to give the same velocity (closure).
        let short = fam
            .law(&Flank::tapered(60.0, 0.15, 0.3, 1.0))
            .unwrap()
            .coefficients()
            .ca_max;
        assert!(short > law.coefficients().ca_max);
        for bad in [
            Flank::tapered(60.0, 0.5, 0.4, 1.0),
            Flank::tapered(60.0, 0.0, 0.4, 1.0),
            Flank::tapered(60.0, 0.2, 1.0, 1.0),
            Flank::tapered(60.0, 0.2, 0.3, 0.0),
        ] {
            assert!(fam.law(&bad).is_err(), "{bad:?}");
        }
        // The taper runs the gentle (negative, longer) lobe from −1 at the cruise to −taper.
        let tapered = Flank::tapered(60.0, 0.2, 0.3, 0.5);
        let t = fam.law(&tapered).unwrap();
        let c = t.controls();
        assert_eq!(c[c.len() - 3..], [-1.0, -0.75, -0.5]);
        assert_eq!(c[..3], [1.0, 1.0, 1.0]);
        assert_eq!(tapered.taper(), 0.5);
        // A positive gentle lobe tapers towards u = 0.
        let p = Flank::tapered(60.0, 0.7, 0.8, 0.5);
        assert_eq!(p.positive, [0.5, 0.75, 1.0]);
        assert_eq!(p.negative, [1.0; LOBE_CONTROLS]);
        assert_eq!(p.taper(), 0.5);
    }

    #[test]
    fn a_flank_reads_back_from_its_law_and_both_parametrisations_round_trip() {
        let fam = FlankFamily::default();
        let f = Flank {
            duration_deg: 80.0,
            t1: 0.3,
            t2: 0.35,
            positive: [0.4, 1.3, 2.0],
            negative: [1.5, 0.8, 0.2],
        };
        let law = fam.law(&f).unwrap();
        assert_eq!(fam.flank_of(80.0, &law), Some(f));
        // Not of the family: another knot count.
        let other = AccelerationLaw::new(&[0.3, 0.6], &[1.0, -1.0], EndJerk::Zero).unwrap();
        assert_eq!(fam.flank_of(80.0, &other), None);
        // Free: the magnitudes next to the cruise are 1, the others relative to them; the law
        // (which sees only ratios within a lobe) is the same.
        let p = Parametrisation::Free;
        let x = p.encode(&f);
        assert_eq!(x.len(), p.len());
        let g = p.decode(&x);
        assert_eq!((g.positive[2], g.negative[0]), (1.0, 1.0));
        let lg = fam.law(&g).unwrap();
        for i in 0..=100 {
            let u = i as f64 / 100.0;
            assert!((lg.eval(u).v - law.eval(u).v).abs() < 1e-12, "{u}");
        }
        let t = Flank::tapered(70.0, 0.2, 0.25, 0.8);
        let q = Parametrisation::Tapered;
        assert_eq!(q.decode(&q.encode(&t)), t);
        assert_eq!(p.decode(&p.encode(&t)), t);
    }

    #[test]
    fn the_soft_minimum_lies_between_the_minimum_and_within_s_ln_n_of_it() {
        let m = [(60.0, 1.0), (61.0, 2.0), (65.0, 3.0), (66.0, 4.0)];
        assert_eq!(soft_min(&m, 60.0, 0.0), 60.0);
        for s in [0.1, 0.5, 2.0] {
            let v = soft_min(&m, 60.0, s);
            assert!(v >= 60.0 && v <= 60.0 + s * 4f64.ln() + 1e-12, "{s}: {v}");
            assert!(v <= 63.0, "below the mean: {v}");
        }
        // Closed form for two equal members: the value itself.
        assert!((soft_min(&[(62.0, 0.0), (62.0, 1.0)], 62.0, 1.0) - 62.0).abs() < 1e-12);
    }

    #[test]
    fn the_seat_steps_join_the_acceleration_rows_where_they_go_beyond_the_samples() {
        // A closed-form event (lift 2·(1 − cos 5x) over 72°): both seats step to 50 mm/rad²,
        // the samples next to them are a little below it (the branch's acceleration falls off
        // the seat), so the rows take the seat value.
        let n = 720;
        let h = std::f64::consts::TAU / n as f64;
        let start = 100.3 * h;
        let lift: Vec<f64> = (0..n)
            .map(|i| {
                let x = i as f64 * h - start;
                if x > 0.0 && x < std::f64::consts::TAU / 5.0 {
                    2.0 * (1.0 - (5.0 * x).cos())
                } else {
                    0.0
                }
            })
            .collect();
        let (velocity, acceleration, jerk) = crate::run::branch_derivatives(&lift, h);
        let events = crate::events::find_events(&lift, &acceleration, &jerk, 0.3);
        let sampled = acceleration
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(sampled < 50.0 - 1e-3, "{sampled}");
        let run = Run {
            phase: 0.0,
            cam_angle: (0..n).map(|i| i as f64 * h).collect(),
            velocity,
            acceleration,
            jerk,
            summary: crate::run::Summary {
                phase_deg: 110.0,
                max_lift: 4.0,
                max_lift_at_deg: 0.0,
                duration_degca: 0.0,
                acc_max: sampled,
                acc_min: 0.0,
                unwanted_lift: None,
                unwanted_at_deg: None,
            },
            lift,
            events,
        };
        let row = |name: &str, value: f64, bound: Bound| LimitRow {
            name: name.into(),
            description: String::new(),
            value: Some(value),
            limit: 0.0,
            bound,
            unit: "mm/rad²",
            at: "sample".into(),
        };
        let mut rows = vec![
            row("acc_max", sampled, Bound::Max),
            row("acc_min", -100.0, Bound::Min),
        ];
        fold_seat_steps(&mut rows, &[run]);
        let v = rows[0].value.unwrap();
        assert!((v - 50.0).abs() < 1e-3, "{v}");
        assert!(
            rows[0].at.contains("seat next to cam angle"),
            "{}",
            rows[0].at
        );
        assert!(rows[0].at.contains("phase 110.0°"), "{}", rows[0].at);
        // A seat step above the smallest acceleration leaves acc_min alone.
        assert_eq!(
            (rows[1].value, rows[1].at.as_str()),
            (Some(-100.0), "sample")
        );
    }
}
