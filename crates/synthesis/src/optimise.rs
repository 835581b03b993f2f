//! Input-curve optimisation: the longest lift plateau a disk's event budget allows under the
//! acceleration, jerk and pitch-curvature limits (the paper's input curves "optimised in
//! advance").
//!
//! # Problem
//!
//! One disk's event is a rise over `β_r`, a plateau `P` and a fall over `β_f`, with
//! `β_r + P + β_f = B` (the [`Budget`], degrees of the disk's own angle) and lift `H`. The plateau
//! is longest when each flank is as short as the [`Limits`] allow; the flanks do not interact, so
//! each is minimised on its own. The fall is the rise's mirror image (its law is
//! [`Law::reversed`]): its valve acceleration is the rise's in reverse order, so it needs the same
//! duration. Both flanks come out equal and `P = B − 2β`.
//!
//! For a rise of lift `H` over `β` rad with a law of coefficients `Ca⁺`, `Ca⁻`, `Cj`
//! ([`crate::law::LawCoefficients`]) the valve acceleration lies in `[H·Ca⁻/β², H·Ca⁺/β²]` and
//! `|jerk| ≤ H·Cj/β³`, so each bound alone needs
//!
//! ```text
//! β ≥ √(H·Ca⁺/a_max),   β ≥ √(H·|Ca⁻|/|a_min|),   β ≥ ∛(H·Cj/j_max)
//! ```
//!
//! (closed forms: with the symmetric 4-5-6-7 law and `a_min = −26` the second gives 92.40°), and
//! the pitch-curvature bound needs `β ≥ β_ρ` (below). The shortest flank is the largest of these;
//! the bound that sets it is the *active* bound, exactly (to rounding, or to the bisection
//! tolerance for the curvature). Any shorter flank violates it, so the plateau cannot grow.
//!
//! # Jerk continuity
//!
//! [`Continuity::Acceleration`] admits laws with zero end acceleration (the lift joins its dwells
//! C2; the jerk is finite but may step there), [`Continuity::Jerk`] only laws with zero end jerk
//! too (C3: 4-5-6-7, acceleration laws with [`EndJerk::Zero`]). The harmonic law is never
//! admitted.
//!
//! # Pitch curvature (a documented first bound)
//!
//! The bound uses the *radial roller follower* model of docs/conventions.md: Geometry: pitch radius
//! `r(θ) = R_p0 + h(θ)` at polar angle θ, curvature `κ = (r² + 2r′² − r r″)/(r² + r′²)^{3/2}`, and
//! requires `κ ≤ 1/ρ_min` everywhere (every convex pitch radius of curvature at least `ρ_min`;
//! concave stretches are not limited here). The HVVT's cam roller travels along its guide, not
//! radially, so the synthesised pitch curve differs; `hvvt check` measures the real one. On the
//! flank `r = R_p0 + H s(u)`, `r′ = H s′/β`, `r″ = H s″/β²`; the mirrored fall has the same
//! curvature. `κ` at `u = 0` is `1/R_p0` for every β, so `ρ_min < R_p0` is needed. The smallest
//! β with `max κ ≤ 1/ρ_min` is found by bisection; that `max κ` falls with β is checked at
//! 1.0001…2 × the result (an error otherwise).
//!
//! # The acceleration law
//!
//! [`optimise_acceleration`] shapes an [`AccelerationLaw`] ([`AccelerationFamily`]): a positive
//! lobe on `[0, τ]` with `m⁺` equal knot intervals and a negative lobe on `[τ, 1]` with `m⁻`,
//! control value 0 at `τ`; the lobes' magnitudes are `exp(x_i)` with the middle knot of each
//! lobe fixed at 1 (the closure fixes each lobe's level, see [`crate::accel`]), and
//! `τ = 1/(1 + e^{−x₀})`. The objective is the shortest flank of the shape (the closed forms and
//! the curvature bisection above), minimised by Nelder–Mead (adaptive coefficients of Gao & Han
//! 2012) with restarts from the best point until a restart gains less than the tolerance. The
//! method needs no gradients (the objective is a maximum of bounds, not smooth where two meet)
//! and the dimension is small (1 + (m⁺ − 2) + (m⁻ − 2)), so no crate is needed. It finds a local
//! optimum of the shape; for the shape it returns, the flank duration is exact and its active
//! bound is exact. Without a jerk limit a finer knot grid goes closer to the bang-bang bound
//! `β² ≥ 2H(1/a_max + 1/|a_min|)` (infinite jerk), which no law can beat.
//!
//! # Tolerance
//!
//! [`SolveOptions::tolerance`] is relative, on the flank duration: the curvature bisection stops
//! when its bracket is within it, Nelder–Mead when the spread of its simplex's values is within
//! it and a restart gains less. The curvature maximum along the flank is taken on 512 samples and
//! refined by golden section about the largest local maxima to 1e-12 in `u`; inside the
//! Nelder–Mead objective the samples alone are used (within about 1e-6 relative), the result is
//! always re-solved with the refined maximum. A solver that does
//! not meet its tolerance within [`SolveOptions::max_iterations`] returns
//! [`OptimiseError::NotConverged`] with its best value and spread, never a silent best guess.
//!
//! # Progress
//!
//! The solvers take an optional `&mut dyn FnMut(Progress)`: called at most every
//! [`SolveOptions::progress_interval`] while iterating and once at the end (`done`). A caller
//! shows the calls that come after the first second.

use crate::accel::{AccelerationLaw, EndJerk};
use crate::law::Law;
use crate::lift::Segment;
use crate::SynthesisError;
use hvvt_geometry::roots::golden_max;
use hvvt_geometry::Jet;
use std::cell::Cell;
use std::fmt;
use std::time::{Duration, Instant};

/// Samples along a flank for the curvature maximum.
const CURVATURE_SAMPLES: usize = 512;

/// Golden-section tolerance in `u` of the curvature refinement.
const CURVATURE_U_TOL: f64 = 1e-12;

/// Local sample maxima within this fraction of the largest are refined too.
const CURVATURE_CANDIDATE_FRACTION: f64 = 1e-3;

/// Multiples of the curvature result at which the curvature must still hold.
const MONOTONE_PROBES: [f64; 7] = [1.0001, 1.001, 1.01, 1.1, 1.3, 1.6, 2.0];

/// Iterations of one Nelder–Mead run, per simplex vertex, before it restarts.
const RUN_ITERATIONS_PER_VERTEX: usize = 100;

/// Initial simplex edges of the successive Nelder–Mead runs (the last one repeats).
const RESTART_STEPS: [f64; 4] = [0.5, 0.2, 0.1, 0.05];

/// Consecutive restarts that must each gain less than the tolerance to stop.
const QUIET_RESTARTS: usize = 2;

/// The pitch-curvature bound in the radial roller follower model (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PitchCurvature {
    /// Pitch radius at zero lift, `R_p0` = base-circle radius + roller radius, mm.
    pub base_radius: f64,
    /// Smallest convex pitch radius of curvature allowed, mm (at least the roller radius: no
    /// undercut; docs/conventions.md: Geometry's rule of thumb is 2–3 roller radii).
    pub min_radius: f64,
}

/// Which continuity a law must have where it joins a dwell.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Continuity {
    /// Zero end acceleration: C2 joints, finite jerk (the default).
    #[default]
    Acceleration,
    /// Zero end acceleration and jerk: C3 joints.
    Jerk,
}

/// The limits a flank must meet. Accelerations and jerk are the valve's (the input lift of a
/// disk in the round trip), per cam radian.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Largest valve acceleration, mm/rad² (positive; the paper: +70).
    pub acc_max: f64,
    /// Smallest valve acceleration, mm/rad² (negative; the paper: −26).
    pub acc_min: f64,
    /// Largest |jerk|, mm/rad³, if limited.
    pub jerk_max: Option<f64>,
    /// The pitch-curvature bound, if any.
    pub pitch: Option<PitchCurvature>,
    /// The continuity at the joints.
    pub continuity: Continuity,
}

impl Default for Limits {
    /// The paper's +70 / −26 mm/rad², no jerk or curvature bound, C2 joints.
    fn default() -> Limits {
        Limits {
            acc_max: 70.0,
            acc_min: -26.0,
            jerk_max: None,
            pitch: None,
            continuity: Continuity::Acceleration,
        }
    }
}

/// The event to fit: rise + plateau + fall of one disk.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Budget {
    /// Lift of the event, mm.
    pub lift_mm: f64,
    /// Rise + plateau + fall, degrees of the disk's own angle (at most 360).
    pub event_deg: f64,
}

/// Tolerance, iteration cap and progress interval of a solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveOptions {
    /// Relative tolerance on the flank duration (module docs, `# Tolerance`). Default 1e-10.
    pub tolerance: f64,
    /// Most iterations (bisection steps or Nelder–Mead iterations over all restarts). Default
    /// 20 000.
    pub max_iterations: usize,
    /// Least time between two progress calls. Default 200 ms.
    pub progress_interval: Duration,
}

impl Default for SolveOptions {
    fn default() -> SolveOptions {
        SolveOptions {
            tolerance: 1e-10,
            max_iterations: 20_000,
            progress_interval: Duration::from_millis(200),
        }
    }
}

/// Where a solve stands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// Iterations so far.
    pub iteration: usize,
    /// Objective evaluations so far.
    pub evaluations: usize,
    /// The shortest flank found so far, degrees.
    pub best_flank_deg: f64,
    /// The plateau it leaves, degrees.
    pub best_plateau_deg: f64,
    /// Time since the solve started.
    pub elapsed: Duration,
    /// Whether this is the last call.
    pub done: bool,
}

/// A limit of [`Limits`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Bound {
    /// [`Limits::acc_max`].
    AccMax,
    /// [`Limits::acc_min`].
    AccMin,
    /// [`Limits::jerk_max`].
    JerkMax,
    /// [`Limits::pitch`].
    PitchRadius,
}

impl Bound {
    /// The bound's key, as `hvvt check` names limits: `acc_max`, `acc_min`, `jerk_max`,
    /// `pitch_radius`.
    pub fn name(self) -> &'static str {
        match self {
            Bound::AccMax => "acc_max",
            Bound::AccMin => "acc_min",
            Bound::JerkMax => "jerk_max",
            Bound::PitchRadius => "pitch_radius",
        }
    }

    /// The unit of its value and limit.
    pub fn unit(self) -> &'static str {
        match self {
            Bound::AccMax | Bound::AccMin => "mm/rad²",
            Bound::JerkMax => "mm/rad³",
            Bound::PitchRadius => "mm",
        }
    }
}

impl fmt::Display for Bound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One bound at the optimum.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundCheck {
    /// Which bound.
    pub bound: Bound,
    /// Its value on the optimal flank (extreme acceleration, jerk, or smallest convex pitch
    /// radius of curvature).
    pub value: f64,
    /// The limit.
    pub limit: f64,
    /// Distance to the limit in [`Bound::unit`], positive when the limit holds.
    pub margin: f64,
    /// `margin / |limit|`.
    pub relative_margin: f64,
    /// The shortest flank this bound alone allows, degrees.
    pub required_deg: f64,
}

/// The result of an optimisation.
#[derive(Clone, Debug, PartialEq)]
pub struct Optimum {
    /// Lift of the event, mm.
    pub lift_mm: f64,
    /// Rise duration, degrees.
    pub rise_deg: f64,
    /// Plateau duration, degrees.
    pub plateau_deg: f64,
    /// Fall duration, degrees (equal to the rise, unless [`compose`]d from two solves).
    pub fall_deg: f64,
    /// The rise's law.
    pub rise_law: Law,
    /// The fall's law: the rise's reversed (or the fall solve's, [`compose`]).
    pub fall_law: Law,
    /// Every bound at the optimum (the rise's, when the fall has its own).
    pub bounds: Vec<BoundCheck>,
    /// The active bound: the one that sets the flank duration (smallest margin).
    pub active: BoundCheck,
    /// The fall's own bounds and active bound when it was shaped under its own limits
    /// ([`compose`]); `None` when the fall is the mirrored rise.
    pub fall_bounds: Option<(Vec<BoundCheck>, BoundCheck)>,
    /// Solver iterations (0 for a closed form).
    pub iterations: usize,
    /// Objective evaluations.
    pub evaluations: usize,
}

impl Optimum {
    /// The event as lift-curve segments: rise to the maximum lift, plateau, fall to 0. Add the
    /// base dwell (`360° − event`) to make a whole curve.
    pub fn segments(&self) -> [Segment; 3] {
        [
            Segment::Rise {
                law: self.rise_law.clone(),
                duration_deg: self.rise_deg,
                to_mm: None,
            },
            Segment::Plateau {
                duration_deg: self.plateau_deg,
            },
            Segment::Fall {
                law: self.fall_law.clone(),
                duration_deg: self.fall_deg,
                to_mm: None,
            },
        ]
    }
}

/// The shape family of [`optimise_acceleration`] (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AccelerationFamily {
    /// Knot intervals of the positive lobe (at least 2).
    pub positive_intervals: usize,
    /// Knot intervals of the negative lobe (at least 2).
    pub negative_intervals: usize,
    /// End condition of the spline.
    pub ends: EndJerk,
}

impl Default for AccelerationFamily {
    /// 4 + 8 intervals, zero end jerk.
    fn default() -> AccelerationFamily {
        AccelerationFamily {
            positive_intervals: 4,
            negative_intervals: 8,
            ends: EndJerk::Zero,
        }
    }
}

impl AccelerationFamily {
    /// Number of free parameters.
    pub fn dimension(&self) -> usize {
        1 + (self.positive_intervals - 2) + (self.negative_intervals - 2)
    }

    /// The law of parameter vector `x` (module docs).
    ///
    /// # Errors
    ///
    /// As [`AccelerationLaw::new`] (e.g. a shape whose rise would reverse).
    pub fn law(&self, x: &[f64]) -> Result<AccelerationLaw, SynthesisError> {
        let tau = (1.0 / (1.0 + (-x[0]).exp())).clamp(0.02, 0.98);
        let (mp, mn) = (self.positive_intervals, self.negative_intervals);
        let (fp, fnn) = ((mp - 1) / 2, (mn - 1) / 2);
        let mut it = x[1..].iter();
        let mut knots = Vec::with_capacity(mp + mn - 1);
        let mut values = Vec::with_capacity(mp + mn - 1);
        for i in 0..mp - 1 {
            knots.push(tau * (i + 1) as f64 / mp as f64);
            values.push(if i == fp {
                1.0
            } else {
                it.next().map_or(1.0, |y| y.exp())
            });
        }
        knots.push(tau);
        values.push(0.0);
        for j in 0..mn - 1 {
            knots.push(tau + (1.0 - tau) * (j + 1) as f64 / mn as f64);
            values.push(if j == fnn {
                -1.0
            } else {
                -it.next().map_or(1.0, |z| z.exp())
            });
        }
        AccelerationLaw::new(&knots, &values, self.ends)
    }
}

/// Why an optimisation failed.
#[derive(Clone, Debug, PartialEq)]
pub enum OptimiseError {
    /// An input is out of range; `field` names it (`limits.acc_min`, `budget.event_deg`, …).
    Input {
        /// The field.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// No flank within the budget meets the limits.
    Infeasible {
        /// Why.
        reason: String,
        /// The rise + fall the limits need, degrees, where known.
        needed_deg: Option<f64>,
        /// The budget, degrees.
        budget_deg: f64,
    },
    /// A solver did not reach its tolerance within its iterations.
    NotConverged {
        /// Which solve.
        what: String,
        /// Iterations spent.
        iterations: usize,
        /// Objective evaluations spent.
        evaluations: usize,
        /// The best flank found, degrees.
        best_flank_deg: f64,
        /// The relative spread (or bracket) reached.
        spread: f64,
        /// The tolerance asked for.
        tolerance: f64,
    },
}

impl fmt::Display for OptimiseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OptimiseError::Input { field, reason } => write!(f, "{field}: {reason}"),
            OptimiseError::Infeasible {
                reason,
                needed_deg: Some(n),
                budget_deg,
            } => write!(
                f,
                "infeasible: {reason} (rise + fall need {n:.4}°, the budget is {budget_deg:.4}°)"
            ),
            OptimiseError::Infeasible {
                reason, budget_deg, ..
            } => write!(f, "infeasible: {reason} (budget {budget_deg:.4}°)"),
            OptimiseError::NotConverged {
                what,
                iterations,
                evaluations,
                best_flank_deg,
                spread,
                tolerance,
            } => write!(
                f,
                "{what} did not converge in {iterations} iterations ({evaluations} evaluations): \
                 best flank {best_flank_deg:.6}°, relative spread {spread:.3e} > tolerance \
                 {tolerance:.3e}"
            ),
        }
    }
}

impl std::error::Error for OptimiseError {}

impl From<OptimiseError> for SynthesisError {
    /// An [`SynthesisError::InputCurve`] of the curve `optimise` with the message as reason.
    fn from(e: OptimiseError) -> SynthesisError {
        SynthesisError::InputCurve {
            curve: "optimise".to_string(),
            segment: None,
            reason: e.to_string(),
        }
    }
}

fn input(field: &'static str, reason: String) -> OptimiseError {
    OptimiseError::Input { field, reason }
}

fn validate(budget: &Budget, limits: &Limits, opts: &SolveOptions) -> Result<(), OptimiseError> {
    if !(budget.lift_mm.is_finite() && budget.lift_mm > 0.0) {
        return Err(input(
            "budget.lift_mm",
            format!("must be positive, not {}", budget.lift_mm),
        ));
    }
    if !(budget.event_deg.is_finite() && budget.event_deg > 0.0 && budget.event_deg <= 360.0) {
        return Err(input(
            "budget.event_deg",
            format!("must be within (0°, 360°], not {}°", budget.event_deg),
        ));
    }
    if !(limits.acc_max.is_finite() && limits.acc_max > 0.0) {
        return Err(input(
            "limits.acc_max",
            format!("must be positive, not {}", limits.acc_max),
        ));
    }
    if !(limits.acc_min.is_finite() && limits.acc_min < 0.0) {
        return Err(input(
            "limits.acc_min",
            format!("must be negative, not {}", limits.acc_min),
        ));
    }
    if let Some(j) = limits.jerk_max {
        if !(j.is_finite() && j > 0.0) {
            return Err(input(
                "limits.jerk_max",
                format!("must be positive, not {j}"),
            ));
        }
    }
    if let Some(p) = limits.pitch {
        if !(p.base_radius.is_finite() && p.base_radius > 0.0) {
            return Err(input(
                "limits.pitch.base_radius",
                format!("must be positive, not {}", p.base_radius),
            ));
        }
        if !(p.min_radius.is_finite() && p.min_radius > 0.0) {
            return Err(input(
                "limits.pitch.min_radius",
                format!("must be positive, not {}", p.min_radius),
            ));
        }
        if p.min_radius >= p.base_radius {
            return Err(OptimiseError::Infeasible {
                reason: format!(
                    "the base pitch circle (radius {} mm) is itself below the minimum pitch \
                     radius of curvature {} mm",
                    p.base_radius, p.min_radius
                ),
                needed_deg: None,
                budget_deg: budget.event_deg,
            });
        }
    }
    if !(opts.tolerance.is_finite() && opts.tolerance > 0.0 && opts.tolerance < 0.1) {
        return Err(input(
            "options.tolerance",
            format!("must be within (0, 0.1), not {}", opts.tolerance),
        ));
    }
    Ok(())
}

/// Whether `law` meets the continuity.
fn admits(continuity: Continuity, law: &Law) -> bool {
    match continuity {
        Continuity::Acceleration => law.zero_end_acceleration(),
        Continuity::Jerk => law.zero_end_jerk(),
    }
}

/// A flank's curvature in the radial model, with the law sampled once.
struct Curvature<'a> {
    law: &'a Law,
    lift: f64,
    radius: f64,
    samples: Vec<(f64, Jet)>,
}

impl<'a> Curvature<'a> {
    fn new(law: &'a Law, lift: f64, radius: f64) -> Curvature<'a> {
        let samples = (0..=CURVATURE_SAMPLES)
            .map(|i| {
                let u = i as f64 / CURVATURE_SAMPLES as f64;
                (u, law.eval(u))
            })
            .collect();
        Curvature {
            law,
            lift,
            radius,
            samples,
        }
    }

    /// Pitch curvature at a law jet for the flank duration `beta`.
    fn kappa(&self, j: &Jet, beta: f64) -> f64 {
        let r = self.radius + self.lift * j.v;
        let r1 = self.lift * j.d1 / beta;
        let r2 = self.lift * j.d2 / (beta * beta);
        let q = r * r + r1 * r1;
        (q + r1 * r1 - r * r2) / (q * q.sqrt())
    }

    /// The largest curvature on the samples alone (a lower estimate, within about 1e-6
    /// relative of [`Curvature::max`]).
    fn max_sampled(&self, beta: f64) -> f64 {
        self.samples
            .iter()
            .map(|(_, j)| self.kappa(j, beta))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The largest curvature along the flank and where (`u`): the samples' local maxima near
    /// the largest, refined by golden section.
    fn max(&self, beta: f64) -> (f64, f64) {
        let k: Vec<f64> = self
            .samples
            .iter()
            .map(|(_, j)| self.kappa(j, beta))
            .collect();
        let top = k.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let n = k.len();
        let (mut best, mut at) = (top, 0.0);
        for i in 0..n {
            let left = if i > 0 { k[i - 1] } else { f64::NEG_INFINITY };
            let right = if i + 1 < n {
                k[i + 1]
            } else {
                f64::NEG_INFINITY
            };
            let local = k[i] >= left && k[i] >= right;
            if !local || k[i] < top - CURVATURE_CANDIDATE_FRACTION * top.abs() {
                continue;
            }
            let lo = self.samples[i.saturating_sub(1)].0;
            let hi = self.samples[(i + 1).min(n - 1)].0;
            let m = golden_max(
                |u| self.kappa(&self.law.eval(u), beta),
                lo,
                hi,
                CURVATURE_U_TOL,
                200,
            );
            let (u, v) = (m.x, m.value);
            let (u, v) = if k[i] > v {
                (self.samples[i].0, k[i])
            } else {
                (u, v)
            };
            if v >= best {
                best = v;
                at = u;
            }
        }
        (best, at)
    }
}

/// The shortest flank duration (rad) of `law` for each bound, in the order of [`Bound`];
/// `None` where a bound is not set. Also the bisection steps spent.
struct Required {
    beta: [Option<f64>; 4],
    steps: usize,
}

impl Required {
    fn max(&self) -> (Bound, f64) {
        let bounds = [
            Bound::AccMax,
            Bound::AccMin,
            Bound::JerkMax,
            Bound::PitchRadius,
        ];
        let mut best = (Bound::AccMax, f64::NEG_INFINITY);
        for (b, v) in bounds.iter().zip(self.beta) {
            if let Some(v) = v {
                if v > best.1 {
                    best = (*b, v);
                }
            }
        }
        best
    }
}

/// Closed forms and the curvature bisection (module docs).
///
/// `accurate = false` takes the curvature maximum on the samples only (the optimiser's
/// objective); the result and its bounds always use the refined maximum.
fn required(
    law: &Law,
    lift: f64,
    limits: &Limits,
    tol: f64,
    budget_deg: f64,
    accurate: bool,
) -> Result<Required, OptimiseError> {
    let c = law.coefficients();
    let acc_max = (lift * c.ca_max / limits.acc_max).sqrt();
    let acc_min = (lift * c.ca_min.abs() / limits.acc_min.abs()).sqrt();
    let jerk = limits.jerk_max.map(|j| (lift * c.cj_max / j).cbrt());
    let mut out = Required {
        beta: [Some(acc_max), Some(acc_min), jerk, None],
        steps: 0,
    };
    if let Some(p) = limits.pitch {
        let curv = Curvature::new(law, lift, p.base_radius);
        let (beta, steps) =
            pitch_bisection(&curv, p.min_radius, out.max().1, tol, budget_deg, accurate)?;
        out.beta[3] = Some(beta);
        out.steps = steps;
    }
    Ok(out)
}

/// The smallest β with `max κ(β) ≤ 1/ρ_min`, by bisection from a start value; then the
/// monotonicity probes.
fn pitch_bisection(
    curv: &Curvature<'_>,
    min_radius: f64,
    start: f64,
    tol: f64,
    budget_deg: f64,
    accurate: bool,
) -> Result<(f64, usize), OptimiseError> {
    let g = |beta: f64| {
        let k = if accurate {
            curv.max(beta).0
        } else {
            curv.max_sampled(beta)
        };
        k - 1.0 / min_radius
    };
    let start = if start.is_finite() && start > 0.0 {
        start
    } else {
        1.0
    };
    let (mut lo, mut hi);
    let mut steps = 0usize;
    if g(start) > 0.0 {
        lo = start;
        hi = start;
        loop {
            hi *= 2.0;
            steps += 1;
            if hi > 4.0 * std::f64::consts::PI {
                return Err(OptimiseError::Infeasible {
                    reason: format!(
                        "no flank up to 720° keeps the pitch radius of curvature at {min_radius} \
                         mm"
                    ),
                    needed_deg: None,
                    budget_deg,
                });
            }
            if g(hi) <= 0.0 {
                break;
            }
            lo = hi;
        }
    } else {
        hi = start;
        lo = start;
        loop {
            lo *= 0.5;
            steps += 1;
            if lo < 1e-9 {
                // Never binding down to a nanoradian.
                return Ok((0.0, steps));
            }
            if g(lo) > 0.0 {
                break;
            }
            hi = lo;
        }
    }
    while hi - lo > tol * hi {
        let mid = 0.5 * (lo + hi);
        if g(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
        steps += 1;
    }
    if !accurate {
        return Ok((hi, steps));
    }
    for f in MONOTONE_PROBES {
        let (k, u) = curv.max(hi * f);
        if k > (1.0 + tol) / min_radius {
            return Err(OptimiseError::Infeasible {
                reason: format!(
                    "the pitch curvature does not fall with the flank duration: at {:.4}° \
                     (×{f} the bisection's {:.4}°) the radius of curvature is {:.6} mm < {} mm \
                     at u = {u:.4}",
                    (hi * f).to_degrees(),
                    hi.to_degrees(),
                    1.0 / k,
                    min_radius
                ),
                needed_deg: None,
                budget_deg,
            });
        }
    }
    Ok((hi, steps))
}

/// Calls a progress callback at most every interval, and once at the end.
struct Reporter<'a, 'b> {
    callback: Option<&'a mut (dyn FnMut(Progress) + 'b)>,
    start: Instant,
    last: Instant,
    interval: Duration,
    event_deg: f64,
}

impl<'a, 'b> Reporter<'a, 'b> {
    fn new(
        callback: Option<&'a mut (dyn FnMut(Progress) + 'b)>,
        interval: Duration,
        event_deg: f64,
    ) -> Reporter<'a, 'b> {
        let now = Instant::now();
        Reporter {
            callback,
            start: now,
            last: now,
            interval,
            event_deg,
        }
    }

    fn report(&mut self, iteration: usize, evaluations: usize, best_rad: f64, done: bool) {
        let now = Instant::now();
        if !done && now.duration_since(self.last) < self.interval {
            return;
        }
        self.last = now;
        if let Some(cb) = self.callback.as_mut() {
            let flank = best_rad.to_degrees();
            cb(Progress {
                iteration,
                evaluations,
                best_flank_deg: flank,
                best_plateau_deg: self.event_deg - 2.0 * flank,
                elapsed: now.duration_since(self.start),
                done,
            });
        }
    }
}

/// The optimum of a given law: flank durations from the closed forms (and the curvature
/// bisection), the bounds at the optimum.
fn finish(
    law: &Law,
    budget: &Budget,
    limits: &Limits,
    opts: &SolveOptions,
    iterations: usize,
    evaluations: usize,
) -> Result<Optimum, OptimiseError> {
    let h = budget.lift_mm;
    let req = required(law, h, limits, opts.tolerance, budget.event_deg, true)?;
    let (_, beta) = req.max();
    let needed = 2.0 * beta.to_degrees();
    if !(needed < budget.event_deg) {
        return Err(OptimiseError::Infeasible {
            reason: format!(
                "the {} flanks leave no plateau (the active limit needs {:.4}° per flank)",
                law.name(),
                beta.to_degrees()
            ),
            needed_deg: Some(needed),
            budget_deg: budget.event_deg,
        });
    }
    let c = law.coefficients();
    let mut bounds = Vec::with_capacity(4);
    let mut push = |bound: Bound, value: f64, limit: f64, margin: f64, req: Option<f64>| {
        bounds.push(BoundCheck {
            bound,
            value,
            limit,
            margin,
            relative_margin: margin / limit.abs(),
            required_deg: req.unwrap_or(0.0).to_degrees(),
        });
    };
    let b2 = beta * beta;
    let amax = h * c.ca_max / b2;
    push(
        Bound::AccMax,
        amax,
        limits.acc_max,
        limits.acc_max - amax,
        req.beta[0],
    );
    let amin = h * c.ca_min / b2;
    push(
        Bound::AccMin,
        amin,
        limits.acc_min,
        amin - limits.acc_min,
        req.beta[1],
    );
    if let Some(jl) = limits.jerk_max {
        let j = h * c.cj_max / (b2 * beta);
        push(Bound::JerkMax, j, jl, jl - j, req.beta[2]);
    }
    if let Some(p) = limits.pitch {
        let (k, _) = Curvature::new(law, h, p.base_radius).max(beta);
        let rho = 1.0 / k;
        push(
            Bound::PitchRadius,
            rho,
            p.min_radius,
            rho - p.min_radius,
            req.beta[3],
        );
    }
    let active = bounds
        .iter()
        .copied()
        .min_by(|a, b| a.relative_margin.total_cmp(&b.relative_margin))
        .ok_or_else(|| input("limits", "no bound".to_string()))?;
    let flank = beta.to_degrees();
    Ok(Optimum {
        lift_mm: h,
        rise_deg: flank,
        plateau_deg: budget.event_deg - 2.0 * flank,
        fall_deg: flank,
        rise_law: law.clone(),
        fall_law: law.reversed(),
        bounds,
        active,
        fall_bounds: None,
        iterations: iterations + req.steps,
        evaluations,
    })
}

/// An event with asymmetric flanks: the rise of `rise` and the fall of `fall`, two solves of
/// the same lift under their own limits (each solve's fall is its rise mirrored, which meets
/// the same limits: the valve acceleration's values are the rise's in reverse order). The
/// flanks do not interact (module docs), so each is the shortest its limits allow and the
/// plateau is the rest of `budget`. Solve each with an event of 360° so that a flank longer
/// than half the budget is not refused before the two are added.
///
/// # Errors
///
/// [`OptimiseError::Input`] when the lifts differ; [`OptimiseError::Infeasible`] when the
/// flanks leave no plateau in `budget`.
pub fn compose(rise: &Optimum, fall: &Optimum, budget: &Budget) -> Result<Optimum, OptimiseError> {
    if (rise.lift_mm - fall.lift_mm).abs() > 1e-12 * rise.lift_mm.abs().max(1.0) {
        return Err(input(
            "budget.lift_mm",
            format!(
                "the rise ({} mm) and the fall ({} mm) are solves of different lifts",
                rise.lift_mm, fall.lift_mm
            ),
        ));
    }
    let plateau = budget.event_deg - rise.rise_deg - fall.fall_deg;
    if !(plateau > 0.0) {
        return Err(OptimiseError::Infeasible {
            reason: format!(
                "the {:.4}° rise and the {:.4}° fall leave no plateau",
                rise.rise_deg, fall.fall_deg
            ),
            needed_deg: Some(rise.rise_deg + fall.fall_deg),
            budget_deg: budget.event_deg,
        });
    }
    Ok(Optimum {
        lift_mm: rise.lift_mm,
        rise_deg: rise.rise_deg,
        plateau_deg: plateau,
        fall_deg: fall.fall_deg,
        rise_law: rise.rise_law.clone(),
        fall_law: fall.fall_law.clone(),
        bounds: rise.bounds.clone(),
        active: rise.active,
        fall_bounds: Some((fall.bounds.clone(), fall.active)),
        iterations: rise.iterations + fall.iterations,
        evaluations: rise.evaluations + fall.evaluations,
    })
}

/// The longest plateau with a given law on both flanks (the fall uses [`Law::reversed`]).
///
/// Closed form for the acceleration and jerk bounds, bisection for the curvature bound (module
/// docs).
///
/// # Tolerance
///
/// Closed forms are exact to rounding; the curvature bisection stops when its bracket is within
/// [`SolveOptions::tolerance`] relative.
///
/// # Errors
///
/// [`OptimiseError::Input`] for limits or budget out of range, or a law that does not meet
/// [`Limits::continuity`]; [`OptimiseError::Infeasible`] when the flanks fill the budget.
pub fn optimise_law(
    law: &Law,
    budget: &Budget,
    limits: &Limits,
    opts: &SolveOptions,
    progress: Option<&mut dyn FnMut(Progress)>,
) -> Result<Optimum, OptimiseError> {
    validate(budget, limits, opts)?;
    if !admits(limits.continuity, law) {
        return Err(input(
            "law",
            format!(
                "the {} law does not join a dwell with {} continuity (zero end {})",
                law.name(),
                match limits.continuity {
                    Continuity::Acceleration => "C2",
                    Continuity::Jerk => "C3",
                },
                match limits.continuity {
                    Continuity::Acceleration => "acceleration",
                    Continuity::Jerk => "acceleration and jerk",
                }
            ),
        ));
    }
    let mut rep = Reporter::new(progress, opts.progress_interval, budget.event_deg);
    let out = finish(law, budget, limits, opts, 0, 1)?;
    rep.report(
        out.iterations,
        out.evaluations,
        out.rise_deg.to_radians(),
        true,
    );
    Ok(out)
}

/// The longest plateau over the closed-form laws of [`Law::ALL`] that meet the continuity.
///
/// # Errors
///
/// As [`optimise_law`]; [`OptimiseError::Infeasible`] when no law fits.
pub fn optimise_best_standard(
    budget: &Budget,
    limits: &Limits,
    opts: &SolveOptions,
    mut progress: Option<&mut dyn FnMut(Progress)>,
) -> Result<Optimum, OptimiseError> {
    validate(budget, limits, opts)?;
    let mut best: Option<Optimum> = None;
    let mut last_err = None;
    for law in Law::ALL.iter().filter(|l| admits(limits.continuity, l)) {
        let cb: Option<&mut dyn FnMut(Progress)> = match progress.as_mut() {
            Some(p) => Some(&mut **p),
            None => None,
        };
        match optimise_law(law, budget, limits, opts, cb) {
            Ok(o) => {
                if best.as_ref().is_none_or(|b| o.plateau_deg > b.plateau_deg) {
                    best = Some(o);
                }
            }
            Err(e) => last_err = Some(e),
        }
    }
    best.ok_or_else(|| {
        last_err.unwrap_or(OptimiseError::Infeasible {
            reason: "no closed-form law meets the continuity".to_string(),
            needed_deg: None,
            budget_deg: budget.event_deg,
        })
    })
}

/// The longest plateau with an acceleration law of `family`, its shape optimised by
/// Nelder–Mead (module docs).
///
/// # Tolerance
///
/// The shape is a local optimum: restarts stop when two in a row gain less than
/// [`SolveOptions::tolerance`] relative on the flank. For the returned shape the flank duration
/// and the active bound are exact (as [`optimise_law`]). The default 4 + 8 family converges in
/// about 10 000 iterations; much finer families may need more than the default cap.
///
/// # Errors
///
/// As [`optimise_law`]; [`OptimiseError::Input`] for a family with fewer than 2 intervals per
/// lobe or zero-end-jerk continuity asked of [`EndJerk::Free`]; [`OptimiseError::NotConverged`]
/// when Nelder–Mead does not reach the tolerance within [`SolveOptions::max_iterations`].
pub fn optimise_acceleration(
    family: &AccelerationFamily,
    budget: &Budget,
    limits: &Limits,
    opts: &SolveOptions,
    progress: Option<&mut dyn FnMut(Progress)>,
) -> Result<Optimum, OptimiseError> {
    validate(budget, limits, opts)?;
    if family.positive_intervals < 2 || family.negative_intervals < 2 {
        return Err(input(
            "family",
            format!(
                "each lobe needs at least 2 knot intervals, not {} and {}",
                family.positive_intervals, family.negative_intervals
            ),
        ));
    }
    if limits.continuity == Continuity::Jerk && family.ends != EndJerk::Zero {
        return Err(input(
            "family.ends",
            "C3 continuity needs zero end jerk (EndJerk::Zero)".to_string(),
        ));
    }
    let mut rep = Reporter::new(progress, opts.progress_interval, budget.event_deg);
    let h = budget.lift_mm;
    let evaluations = Cell::new(0usize);
    let mut objective = |x: &[f64]| -> f64 {
        evaluations.set(evaluations.get() + 1);
        match family.law(x) {
            Ok(l) => {
                let law = Law::acceleration(l);
                match required(&law, h, limits, opts.tolerance, budget.event_deg, false) {
                    Ok(r) => r.max().1,
                    Err(_) => f64::INFINITY,
                }
            }
            Err(_) => f64::INFINITY,
        }
    };
    let d = family.dimension();
    let tau0 = limits.acc_min.abs() / (limits.acc_max + limits.acc_min.abs());
    let mut x = vec![0.0; d];
    x[0] = (tau0 / (1.0 - tau0)).ln();
    let mut fx = objective(&x);
    let mut iterations = 0usize;
    let run_cap = RUN_ITERATIONS_PER_VERTEX * (d + 1);
    let mut quiet = 0usize;
    let mut spread = f64::INFINITY;
    for run in 0.. {
        let remaining = opts.max_iterations.saturating_sub(iterations);
        if remaining == 0 {
            return Err(OptimiseError::NotConverged {
                what: "Nelder–Mead on the acceleration-law shape".to_string(),
                iterations,
                evaluations: evaluations.get(),
                best_flank_deg: fx.to_degrees(),
                spread,
                tolerance: opts.tolerance,
            });
        }
        let step = RESTART_STEPS[run.min(RESTART_STEPS.len() - 1)];
        let cap = remaining.min(run_cap);
        let edges = vec![step; x.len()];
        let mut stop = |it: usize, values: &[f64]| {
            if relative_spread(values) <= opts.tolerance || it >= cap {
                return true;
            }
            rep.report(iterations + it + 1, evaluations.get(), values[0], false);
            false
        };
        let nm = crate::simplex::minimise(&mut objective, &x, &edges, &mut stop);
        iterations += nm.iterations;
        spread = relative_spread(&nm.values);
        let gain = if nm.f < fx { (fx - nm.f) / nm.f } else { 0.0 };
        if nm.f < fx {
            x = nm.x;
            fx = nm.f;
        }
        quiet = if gain <= opts.tolerance { quiet + 1 } else { 0 };
        if quiet >= QUIET_RESTARTS {
            break;
        }
    }
    if !fx.is_finite() {
        return Err(OptimiseError::Infeasible {
            reason: "no shape of the family meets the limits".to_string(),
            needed_deg: None,
            budget_deg: budget.event_deg,
        });
    }
    let law = family
        .law(&x)
        .map(Law::acceleration)
        .map_err(|e| input("family", e.to_string()))?;
    let out = finish(&law, budget, limits, opts, iterations, evaluations.get())?;
    rep.report(
        out.iterations,
        out.evaluations,
        out.rise_deg.to_radians(),
        true,
    );
    Ok(out)
}

/// The spread of a Nelder–Mead simplex's values (best first) relative to the best: the
/// convergence measure of [`SolveOptions::tolerance`]; infinite while a vertex is infeasible.
fn relative_spread(values: &[f64]) -> f64 {
    let (b, w) = (values[0], values[values.len() - 1]);
    if b.is_finite() && w.is_finite() {
        (w - b) / b.abs().max(f64::MIN_POSITIVE)
    } else {
        f64::INFINITY
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lift::LiftCurve;
    use std::f64::consts::TAU;

    const H: f64 = 9.0;

    fn budget(event_deg: f64) -> Budget {
        Budget {
            lift_mm: H,
            event_deg,
        }
    }

    /// The whole lift curve of an optimum (base dwell added).
    fn curve(o: &Optimum, event_deg: f64) -> LiftCurve {
        let mut segs = o.segments().to_vec();
        segs.push(Segment::Dwell {
            duration_deg: 360.0 - event_deg,
        });
        LiftCurve::from_segments("cam", o.lift_mm, &segs).expect("optimum is a valid curve")
    }

    /// Worst values on a dense scan of the curve: (acc min, acc max, |jerk| max, smallest convex
    /// pitch radius of curvature in the radial model about `base`, by central differences of the
    /// lift — independent of the optimiser's curvature code).
    fn scan(c: &LiftCurve, base: f64) -> (f64, f64, f64, f64) {
        let n = 100_000;
        let (mut lo, mut hi, mut j, mut rho) = (0.0f64, 0.0f64, 0.0f64, f64::INFINITY);
        for k in 0..n {
            let t = k as f64 / n as f64 * TAU;
            let e = c.eval(t);
            lo = lo.min(e.d2);
            hi = hi.max(e.d2);
            j = j.max(e.d3.abs());
            let d = 1e-4;
            let (a, b) = (c.eval(t - d).v, c.eval(t + d).v);
            let r = base + e.v;
            let r1 = (b - a) / (2.0 * d);
            let r2 = (b - 2.0 * e.v + a) / (d * d);
            let kappa = (r * r + 2.0 * r1 * r1 - r * r2) / (r * r + r1 * r1).powf(1.5);
            if kappa > 0.0 {
                rho = rho.min(1.0 / kappa);
            }
        }
        (lo, hi, j, rho)
    }

    /// The optimum with both flanks shortened so that the plateau is `extra` degrees longer.
    fn longer_plateau(o: &Optimum, extra: f64) -> Optimum {
        let mut l = o.clone();
        l.rise_deg -= extra / 2.0;
        l.fall_deg -= extra / 2.0;
        l.plateau_deg += extra;
        l
    }

    fn check_limits(c: &LiftCurve, limits: &Limits, slack: f64) -> Vec<Bound> {
        let base = limits.pitch.map_or(30.0, |p| p.base_radius);
        let (lo, hi, j, rho) = scan(c, base);
        let (elo, ehi) = c.acceleration_extremes();
        let mut broken = Vec::new();
        if ehi > limits.acc_max * (1.0 + slack) || hi > limits.acc_max * (1.0 + slack) {
            broken.push(Bound::AccMax);
        }
        if elo < limits.acc_min * (1.0 + slack) || lo < limits.acc_min * (1.0 + slack) {
            broken.push(Bound::AccMin);
        }
        if let Some(jl) = limits.jerk_max {
            if j > jl * (1.0 + slack) {
                broken.push(Bound::JerkMax);
            }
        }
        if let Some(p) = limits.pitch {
            if rho < p.min_radius * (1.0 - slack) {
                broken.push(Bound::PitchRadius);
            }
        }
        broken
    }

    #[test]
    fn poly4567_against_minus_26_is_the_closed_form() {
        let limits = Limits::default();
        let mut calls = Vec::new();
        let mut cb = |p: Progress| calls.push(p);
        let o = optimise_law(
            &Law::Poly4567,
            &budget(240.0),
            &limits,
            &SolveOptions::default(),
            Some(&mut cb),
        )
        .expect("feasible");
        let ca = Law::Poly4567.coefficients().ca_max;
        let truth = (H * ca / 26.0).sqrt().to_degrees();
        eprintln!(
            "4-5-6-7, H 9, +70/−26, budget 240°: flank {:.6}°, plateau {:.6}°, active {} {:.6} \
             (bang-bang bound {:.4}°)",
            o.rise_deg,
            o.plateau_deg,
            o.active.bound,
            o.active.value,
            (2.0 * H * (1.0 / 70.0 + 1.0 / 26.0)).sqrt().to_degrees()
        );
        assert!((o.rise_deg - truth).abs() < 1e-12 * truth);
        assert!((o.rise_deg - 92.4).abs() < 0.05, "{}", o.rise_deg);
        assert!((o.plateau_deg - (240.0 - 2.0 * truth)).abs() < 1e-9);
        assert_eq!(o.active.bound, Bound::AccMin);
        assert!(o.active.relative_margin.abs() < 1e-12);
        assert_eq!(o.fall_deg, o.rise_deg);
        // acc_max has margin: 70 − 26.
        let amax = o
            .bounds
            .iter()
            .find(|b| b.bound == Bound::AccMax)
            .expect("acc_max");
        assert!((amax.value - 26.0).abs() < 1e-9 && (amax.margin - 44.0).abs() < 1e-9);
        assert_eq!(calls.len(), 1);
        assert!(calls[0].done && (calls[0].best_flank_deg - o.rise_deg).abs() < 1e-12);
    }

    #[test]
    fn every_standard_law_matches_its_closed_form_under_either_bound() {
        for (amax, amin) in [(70.0, -26.0), (20.0, -40.0)] {
            let limits = Limits {
                acc_max: amax,
                acc_min: amin,
                ..Limits::default()
            };
            for law in Law::ALL.iter().filter(|l| l.zero_end_acceleration()) {
                let o = optimise_law(law, &budget(300.0), &limits, &SolveOptions::default(), None)
                    .expect("feasible");
                let c = law.coefficients();
                let want = (H * c.ca_max / amax)
                    .sqrt()
                    .max((H * c.ca_min.abs() / amin.abs()).sqrt())
                    .to_degrees();
                assert!((o.rise_deg - want).abs() < 1e-12 * want, "{law}");
                let active = if amax < amin.abs() {
                    Bound::AccMax
                } else {
                    Bound::AccMin
                };
                assert_eq!(o.active.bound, active, "{law}");
                assert!(o.active.relative_margin.abs() < 1e-12);
            }
        }
        // The best standard law under C2 is the modified trapezoid (smallest Ca), under C3 the
        // only admitted one is 4-5-6-7.
        let o = optimise_best_standard(
            &budget(240.0),
            &Limits::default(),
            &SolveOptions::default(),
            None,
        )
        .expect("feasible");
        assert_eq!(o.rise_law, Law::ModifiedTrapezoid);
        let c3 = Limits {
            continuity: Continuity::Jerk,
            ..Limits::default()
        };
        let o = optimise_best_standard(&budget(240.0), &c3, &SolveOptions::default(), None)
            .expect("feasible");
        assert_eq!(o.rise_law, Law::Poly4567);
    }

    #[test]
    fn the_optimum_meets_every_limit_and_a_longer_plateau_breaks_the_active_one() {
        let pitch = Some(PitchCurvature {
            base_radius: 28.0,
            min_radius: 12.0,
        });
        let cases = [
            Limits {
                pitch,
                jerk_max: Some(5000.0),
                ..Limits::default()
            },
            Limits {
                acc_max: 15.0,
                pitch,
                ..Limits::default()
            },
            Limits {
                jerk_max: Some(60.0),
                ..Limits::default()
            },
        ];
        let want = [Bound::AccMin, Bound::AccMax, Bound::JerkMax];
        for (limits, active) in cases.iter().zip(want) {
            let o = optimise_law(
                &Law::Poly4567,
                &budget(280.0),
                limits,
                &SolveOptions::default(),
                None,
            )
            .expect("feasible");
            assert_eq!(o.active.bound, active);
            assert!(o.active.relative_margin.abs() < 1e-6);
            for b in &o.bounds {
                assert!(b.margin >= -1e-9 * b.limit.abs(), "{b:?}");
            }
            assert!(check_limits(&curve(&o, 280.0), limits, 1e-9).is_empty());
            let broken = check_limits(&curve(&longer_plateau(&o, 0.1), 280.0), limits, 1e-9);
            assert!(broken.contains(&active), "{broken:?}");
        }
    }

    #[test]
    fn the_curvature_bound_is_found_by_bisection_and_measured_independently() {
        // 4-5-6-7 at −26 needs 92.4°; a 22 mm minimum radius on a 28 mm base pitch circle
        // needs more (the nose radius of a radial cam is about r²/(r + |h″|), r = 37).
        let limits = Limits {
            pitch: Some(PitchCurvature {
                base_radius: 28.0,
                min_radius: 22.0,
            }),
            ..Limits::default()
        };
        let o = optimise_law(
            &Law::Poly4567,
            &budget(280.0),
            &limits,
            &SolveOptions::default(),
            None,
        )
        .expect("feasible");
        eprintln!(
            "4-5-6-7 with ρ_min 22 mm on R_p0 28 mm: flank {:.6}°, active {} = {:.9} mm after \
             {} bisection steps",
            o.rise_deg, o.active.bound, o.active.value, o.iterations
        );
        assert_eq!(o.active.bound, Bound::PitchRadius);
        assert!(o.rise_deg > 92.5);
        assert!(o.active.relative_margin.abs() < 1e-6, "{:?}", o.active);
        let c = curve(&o, 280.0);
        let (_, _, _, rho) = scan(&c, 28.0);
        assert!((rho - 22.0).abs() < 1e-5 * 22.0, "independent scan: {rho}");
        assert!(check_limits(&c, &limits, 1e-6).is_empty());
        let broken = check_limits(&curve(&longer_plateau(&o, 0.1), 280.0), &limits, 1e-6);
        assert_eq!(broken, vec![Bound::PitchRadius]);
        // The base pitch circle itself below the limit: infeasible, said so.
        let bad = Limits {
            pitch: Some(PitchCurvature {
                base_radius: 20.0,
                min_radius: 24.0,
            }),
            ..Limits::default()
        };
        let e = optimise_law(
            &Law::Poly4567,
            &budget(280.0),
            &bad,
            &SolveOptions::default(),
            None,
        )
        .expect_err("infeasible");
        assert!(matches!(e, OptimiseError::Infeasible { .. }), "{e}");
    }

    #[test]
    fn the_acceleration_law_beats_4567_and_meets_every_limit() {
        let limits = Limits {
            jerk_max: Some(5000.0),
            continuity: Continuity::Jerk,
            ..Limits::default()
        };
        let mut last = None;
        let mut cb = |p: Progress| last = Some(p);
        let start = Instant::now();
        let o = optimise_acceleration(
            &AccelerationFamily::default(),
            &budget(240.0),
            &limits,
            &SolveOptions::default(),
            Some(&mut cb),
        )
        .expect("converges");
        let elapsed = start.elapsed();
        let law = o.rise_law.as_acceleration().expect("an acceleration law");
        let bang_bang = (2.0 * H * (1.0 / 70.0 + 1.0 / 26.0)).sqrt().to_degrees();
        let poly = (H * Law::Poly4567.coefficients().ca_max / 26.0)
            .sqrt()
            .to_degrees();
        eprintln!(
            "acceleration law (4+8 intervals, C3), H 9, +70/−26: flank {:.6}° (4-5-6-7 {poly:.4}°, \
             bang-bang {bang_bang:.4}°), plateau {:.6}°, active {} (margin {:.2e}), {} iterations, \
             {} evaluations, {:.0} ms; knots {:?} accelerations {:?}; bounds {:?}",
            o.rise_deg,
            o.plateau_deg,
            o.active.bound,
            o.active.relative_margin,
            o.iterations,
            o.evaluations,
            elapsed.as_secs_f64() * 1e3,
            law.knots(),
            law.accelerations(),
            o.bounds
        );
        assert!(o.rise_deg < poly - 10.0, "{} vs {poly}", o.rise_deg);
        assert!(o.rise_deg > bang_bang, "{} beats physics", o.rise_deg);
        assert!(o.active.relative_margin.abs() < 1e-6);
        assert!(o.rise_law.zero_end_jerk());
        let c = curve(&o, 240.0);
        assert!(check_limits(&c, &limits, 1e-9).is_empty());
        let broken = check_limits(&curve(&longer_plateau(&o, 0.1), 240.0), &limits, 1e-9);
        assert!(broken.contains(&o.active.bound), "{broken:?}");
        // The fall mirrors the rise: the same extremes, the long gentle part at the top.
        let (lo, hi) = c.acceleration_extremes();
        let a = law.coefficients();
        let b2 = o.rise_deg.to_radians().powi(2);
        assert!((hi - H * a.ca_max / b2).abs() < 1e-9 && (lo - H * a.ca_min / b2).abs() < 1e-9);
        let p = last.expect("progress called");
        assert!(p.done && p.iteration == o.iterations && p.evaluations == o.evaluations);
    }

    #[test]
    fn the_acceleration_law_with_an_active_curvature_bound() {
        // On a small base circle the nose curvature binds before −26 does.
        let limits = Limits {
            pitch: Some(PitchCurvature {
                base_radius: 14.0,
                min_radius: 11.0,
            }),
            ..Limits::default()
        };
        let family = AccelerationFamily {
            positive_intervals: 3,
            negative_intervals: 4,
            ends: EndJerk::Zero,
        };
        let o = optimise_acceleration(
            &family,
            &budget(240.0),
            &limits,
            &SolveOptions {
                tolerance: 1e-9,
                ..SolveOptions::default()
            },
            None,
        )
        .expect("converges");
        eprintln!(
            "acceleration law (3+4) with ρ_min 11 mm on R_p0 14 mm: flank {:.6}°, active {} (margin {:.2e}); bounds {:?}",
            o.rise_deg, o.active.bound, o.active.relative_margin, o.bounds
        );
        assert!(o.active.relative_margin.abs() < 1e-6);
        let c = curve(&o, 240.0);
        assert!(check_limits(&c, &limits, 1e-6).is_empty());
        let broken = check_limits(&curve(&longer_plateau(&o, 0.1), 240.0), &limits, 1e-6);
        assert!(broken.contains(&o.active.bound), "{broken:?}");
    }

    #[test]
    #[ignore = "figures for the notes: cargo test --release -p hvvt-synthesis figures -- --ignored --nocapture"]
    fn figures() {
        for (mp, mn) in [(3, 4), (4, 8)] {
            let family = AccelerationFamily {
                positive_intervals: mp,
                negative_intervals: mn,
                ends: EndJerk::Zero,
            };
            for jerk in [Some(5000.0), Some(800.0)] {
                let limits = Limits {
                    jerk_max: jerk,
                    ..Limits::default()
                };
                let start = Instant::now();
                let r = optimise_acceleration(
                    &family,
                    &budget(240.0),
                    &limits,
                    &SolveOptions {
                        max_iterations: 400_000,
                        ..SolveOptions::default()
                    },
                    None,
                );
                match r {
                    Ok(o) => eprintln!(
                        "{mp}+{mn} jerk {jerk:?}: flank {:.4}°, plateau {:.4}° of 240°, active {}, \
                         jerk {:.0}, {} iterations, {} evaluations, {:.0} ms",
                        o.rise_deg,
                        o.plateau_deg,
                        o.active.bound,
                        H * o.rise_law.coefficients().cj_max / o.rise_deg.to_radians().powi(3),
                        o.iterations,
                        o.evaluations,
                        start.elapsed().as_secs_f64() * 1e3
                    ),
                    Err(e) => eprintln!("{mp}+{mn} jerk {jerk:?}: {e}"),
                }
            }
        }
    }

    #[test]
    fn a_solver_out_of_iterations_says_so() {
        let opts = SolveOptions {
            max_iterations: 5,
            ..SolveOptions::default()
        };
        let e = optimise_acceleration(
            &AccelerationFamily::default(),
            &budget(240.0),
            &Limits::default(),
            &opts,
            None,
        )
        .expect_err("5 iterations are not enough");
        match &e {
            OptimiseError::NotConverged {
                iterations,
                best_flank_deg,
                spread,
                tolerance,
                ..
            } => {
                assert_eq!(*iterations, 5);
                assert!(best_flank_deg.is_finite() && *spread > *tolerance);
            }
            other => panic!("{other:?}"),
        }
        assert!(
            e.to_string().contains("did not converge in 5 iterations"),
            "{e}"
        );
    }

    #[test]
    fn bad_inputs_and_small_budgets_are_reported() {
        let o = SolveOptions::default();
        let law = Law::Poly4567;
        let e = optimise_law(&law, &budget(150.0), &Limits::default(), &o, None)
            .expect_err("92.4° flanks do not fit 150°");
        match e {
            OptimiseError::Infeasible {
                needed_deg: Some(n),
                budget_deg,
                ..
            } => {
                assert!((n - 184.8).abs() < 0.1 && budget_deg == 150.0, "{n}");
            }
            other => panic!("{other:?}"),
        }
        let cases: Vec<(Law, Budget, Limits, &str)> = vec![
            (
                law.clone(),
                budget(240.0),
                Limits {
                    acc_min: 26.0,
                    ..Limits::default()
                },
                "limits.acc_min",
            ),
            (
                law.clone(),
                budget(240.0),
                Limits {
                    acc_max: f64::NAN,
                    ..Limits::default()
                },
                "limits.acc_max",
            ),
            (
                law.clone(),
                budget(400.0),
                Limits::default(),
                "budget.event_deg",
            ),
            (
                law.clone(),
                Budget {
                    lift_mm: 0.0,
                    event_deg: 240.0,
                },
                Limits::default(),
                "budget.lift_mm",
            ),
            (Law::Harmonic, budget(240.0), Limits::default(), "law"),
            (
                Law::Poly345,
                budget(240.0),
                Limits {
                    continuity: Continuity::Jerk,
                    ..Limits::default()
                },
                "law",
            ),
            (
                law.clone(),
                budget(240.0),
                Limits {
                    jerk_max: Some(-1.0),
                    ..Limits::default()
                },
                "limits.jerk_max",
            ),
        ];
        for (law, b, l, field) in cases {
            match optimise_law(&law, &b, &l, &o, None) {
                Err(OptimiseError::Input { field: f, .. }) => assert_eq!(f, field),
                other => panic!("{field}: {other:?}"),
            }
        }
        let e = optimise_acceleration(
            &AccelerationFamily {
                positive_intervals: 1,
                ..AccelerationFamily::default()
            },
            &budget(240.0),
            &Limits::default(),
            &o,
            None,
        )
        .expect_err("one interval");
        assert!(matches!(
            e,
            OptimiseError::Input {
                field: "family",
                ..
            }
        ));
        // Into the crate's error, for `?` in the pipeline.
        let s: SynthesisError = e.into();
        assert!(
            s.to_string().starts_with("optimise lift curve: family:"),
            "{s}"
        );
    }
}
