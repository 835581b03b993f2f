//! Per phase: the sensitivities of every figure to every dimension, the worst-case and RSS
//! stacks, a seeded Monte Carlo over a population of assemblies, and the inverse — the
//! tolerances, scaled together, that hold a requested lift spread.

use crate::assembly::{Assembly, FigureOptions, Figures, Nominal, Phase, OUTPUTS, THRESHOLDS};
use crate::dims::{Deviation, Dim, Tolerances, DIMS};
use crate::ToleranceError;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use rayon::prelude::*;

/// Sensitivity of every figure (rows: [`crate::Output::ALL`]) to every dimension (columns:
/// [`Dim::ALL`]), per unit of the dimension; `None` where a figure is not defined.
pub type Sensitivity = [[Option<f64>; DIMS]; OUTPUTS];

/// The figures at `phase` of the nominal parts assembled with `dev`.
///
/// # Errors
///
/// As [`Assembly::new`] and [`Assembly::figures`].
pub fn figures(
    nominal: &Nominal,
    dev: &Deviation,
    phase: &Phase,
    opts: &FigureOptions,
) -> Result<Figures, ToleranceError> {
    Assembly::new(nominal, dev)?.figures(phase, opts)
}

/// The linear sensitivities at `phase_deg`: central differences of full re-solves at ±`step`
/// of each dimension ([`Dim::step`]), dimensions in parallel.
///
/// # Tolerance
///
/// The truncation error is `step²·f‴/6`, the rounding error about the figures' tolerance
/// ([`FigureOptions`]) over `step`; `tests` prove the slope against Richardson extrapolation of
/// re-solves at steps of the size of the tolerances.
///
/// # Errors
///
/// As [`figures`].
pub fn sensitivity(
    nominal: &Nominal,
    phase: &Phase,
    opts: &FigureOptions,
) -> Result<Sensitivity, ToleranceError> {
    let cols: Vec<[Option<f64>; OUTPUTS]> = Dim::ALL
        .par_iter()
        .map(|&d| slope(nominal, d, d.step(), phase, opts))
        .collect::<Result<_, _>>()?;
    let mut s: Sensitivity = [[None; DIMS]; OUTPUTS];
    for (j, col) in cols.iter().enumerate() {
        for (o, v) in col.iter().enumerate() {
            s[o][j] = *v;
        }
    }
    Ok(s)
}

/// `(f(+h) − f(−h)) / 2h` of every figure for dimension `d`.
///
/// # Errors
///
/// As [`figures`].
pub fn slope(
    nominal: &Nominal,
    d: Dim,
    h: f64,
    phase: &Phase,
    opts: &FigureOptions,
) -> Result<[Option<f64>; OUTPUTS], ToleranceError> {
    let up = figures(nominal, &Deviation::one(d, h), phase, opts)?;
    let down = figures(nominal, &Deviation::one(d, -h), phase, opts)?;
    let mut out = [None; OUTPUTS];
    for (o, v) in out.iter_mut().enumerate() {
        if let (Some(a), Some(b)) = (up[o], down[o]) {
            *v = Some((a - b) / (2.0 * h));
        }
    }
    Ok(out)
}

/// The stacks of one figure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stack {
    /// Worst case, ±: `Σ |s_i|·t_i`.
    pub worst_case: f64,
    /// Statistical (root sum of squares), ±: `√Σ (s_i·t_i)²`, the 3σ band when each
    /// tolerance is a 3σ band of a centred normal process.
    pub rss: f64,
}

/// The stacks of every figure for tolerances `t`; `None` where a sensitivity is undefined.
pub fn stacks(s: &Sensitivity, t: &Tolerances) -> [Option<Stack>; OUTPUTS] {
    let mut out = [None; OUTPUTS];
    for (o, row) in s.iter().enumerate() {
        let terms: Option<Vec<f64>> = row
            .iter()
            .zip(&t.0)
            .map(|(v, ti)| v.map(|v| v * ti))
            .collect();
        if let Some(terms) = terms {
            out[o] = Some(Stack {
                worst_case: terms.iter().map(|x| x.abs()).sum(),
                rss: terms.iter().map(|x| x * x).sum::<f64>().sqrt(),
            });
        }
    }
    out
}

/// The spread of one figure over a sampled population.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spread {
    /// Mean, in the figure's unit.
    pub mean: f64,
    /// Sample standard deviation.
    pub sigma: f64,
    /// Smallest and largest value sampled.
    pub range: (f64, f64),
    /// Standard error of `sigma` for a normal population: `σ/√(2(n − 1))`.
    pub sigma_error: f64,
}

/// A seeded Monte Carlo population.
#[derive(Clone, Debug, PartialEq)]
pub struct Population {
    /// Samples asked for.
    pub samples: usize,
    /// The seed.
    pub seed: u64,
    /// Samples whose assembly could not be solved (it jams), with the first reason.
    pub failed: (usize, Option<String>),
    /// Spread of every figure over the samples where it is defined (`None`: fewer than 2).
    pub spread: [Option<Spread>; OUTPUTS],
    /// Samples where each figure is defined.
    pub defined: [usize; OUTPUTS],
}

/// Largest population a run may ask for.
pub const MAX_SAMPLES: usize = 100_000;

/// Sample `i`'s deviations: every dimension normal about nominal with σ = t/3, drawn from the
/// ChaCha8 stream `i` of `seed` (the same on every platform and for every thread count: a
/// sample depends on its own index only).
pub fn sample(t: &Tolerances, seed: u64, i: usize) -> Deviation {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(i as u64);
    let mut d = Deviation::NOMINAL;
    for (v, ti) in d.0.iter_mut().zip(&t.0) {
        let z: f64 = rng.sample(StandardNormal);
        *v = z * ti / 3.0;
    }
    d
}

/// The figures of `samples` assemblies at `phase_deg`, every core working (rayon).
///
/// # Errors
///
/// A sample count of 0 or above [`MAX_SAMPLES`], bad options. A sample that jams is counted in
/// [`Population::failed`], not an error.
pub fn monte_carlo(
    nominal: &Nominal,
    t: &Tolerances,
    phase: &Phase,
    samples: usize,
    seed: u64,
    opts: &FigureOptions,
) -> Result<Population, ToleranceError> {
    if !(2..=MAX_SAMPLES).contains(&samples) {
        return Err(ToleranceError::Option {
            field: "samples",
            reason: format!("{samples}: must lie in 2..={MAX_SAMPLES}"),
        });
    }
    // An option error is the same for every sample: raise it once, before the work.
    figures(nominal, &Deviation::NOMINAL, phase, opts)?;
    let runs: Vec<Result<Figures, ToleranceError>> = (0..samples)
        .into_par_iter()
        .map(|i| figures(nominal, &sample(t, seed, i), phase, opts))
        .collect();
    let mut failed = (0, None);
    let mut cols: Vec<Vec<f64>> = (0..OUTPUTS).map(|_| Vec::with_capacity(samples)).collect();
    for r in runs {
        match r {
            Ok(f) => {
                for (c, v) in cols.iter_mut().zip(f) {
                    if let Some(v) = v {
                        c.push(v);
                    }
                }
            }
            Err(e) => {
                failed.0 += 1;
                failed.1.get_or_insert(e.to_string());
            }
        }
    }
    let mut spread = [None; OUTPUTS];
    let mut defined = [0; OUTPUTS];
    for (o, c) in cols.iter().enumerate() {
        defined[o] = c.len();
        spread[o] = spread_of(c);
    }
    Ok(Population {
        samples,
        seed,
        failed,
        spread,
        defined,
    })
}

fn spread_of(c: &[f64]) -> Option<Spread> {
    let n = c.len();
    if n < 2 {
        return None;
    }
    let mean = c.iter().sum::<f64>() / n as f64;
    let var = c.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1) as f64;
    let sigma = var.sqrt();
    let lo = c.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = c.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Some(Spread {
        mean,
        sigma,
        range: (lo, hi),
        sigma_error: sigma / (2.0 * (n - 1) as f64).sqrt(),
    })
}

/// Everything at one phase.
#[derive(Clone, Debug, PartialEq)]
pub struct PhaseStudy {
    /// The phase and its lash datum.
    pub phase: Phase,
    /// The nominal figures.
    pub nominal: Figures,
    /// Sensitivities (per mm or per degree).
    pub sensitivity: Sensitivity,
    /// Worst-case and RSS stacks of the tolerances studied.
    pub stacks: [Option<Stack>; OUTPUTS],
    /// The Monte Carlo population, when one was asked for.
    pub population: Option<Population>,
}

/// What a study runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StudyOptions {
    /// How each assembly's figures are found.
    pub figures: FigureOptions,
    /// Monte Carlo samples per phase (0: none).
    pub samples: usize,
    /// Seed of the Monte Carlo streams.
    pub seed: u64,
}

/// The study of one phase.
///
/// # Errors
///
/// As [`sensitivity`] and [`monte_carlo`].
pub fn study_phase(
    nominal: &Nominal,
    t: &Tolerances,
    phase_deg: f64,
    opts: &StudyOptions,
) -> Result<PhaseStudy, ToleranceError> {
    let phase = nominal.phase(phase_deg, &opts.figures)?;
    let nom = figures(nominal, &Deviation::NOMINAL, &phase, &opts.figures)?;
    let sensitivity = sensitivity(nominal, &phase, &opts.figures)?;
    let population = match opts.samples {
        0 => None,
        n => Some(monte_carlo(
            nominal,
            t,
            &phase,
            n,
            opts.seed,
            &opts.figures,
        )?),
    };
    Ok(PhaseStudy {
        phase,
        nominal: nom,
        stacks: stacks(&sensitivity, t),
        sensitivity,
        population,
    })
}

/// The tolerances that hold a requested spread of the maximum lift.
#[derive(Clone, Debug, PartialEq)]
pub struct Allocation {
    /// The phase it holds at (the smallest maximum lift of the range), degrees.
    pub phase_deg: f64,
    /// Nominal maximum lift there, mm.
    pub lift: f64,
    /// The spread asked for, ± as a fraction of that lift (e.g. 0.05).
    pub fraction: f64,
    /// The factor every tolerance was multiplied by.
    pub scale: f64,
    /// The allocated tolerances.
    pub tolerances: Tolerances,
    /// The allocated tolerances sampled: the population that checks them.
    pub check: Option<Population>,
}

impl Allocation {
    /// The spread asked for, ± mm.
    pub fn target(&self) -> f64 {
        self.fraction * self.lift
    }
}

/// The inverse: every tolerance of `t` scaled by one factor so that the RSS stack of the
/// maximum lift at the study's phase is ± `fraction` of that lift (each dimension keeps its
/// share of the difficulty), then — with `samples` > 0 — sampled to check it.
///
/// # Errors
///
/// A fraction outside (0, 1), a lift that the tolerances do not move (nothing to scale), and
/// as [`monte_carlo`].
pub fn allocate(
    nominal: &Nominal,
    study: &PhaseStudy,
    t: &Tolerances,
    fraction: f64,
    opts: &StudyOptions,
) -> Result<Allocation, ToleranceError> {
    if !(fraction > 0.0 && fraction < 1.0) {
        return Err(ToleranceError::Option {
            field: "spread",
            reason: format!("{fraction}: must be a fraction of the lift in (0, 1)"),
        });
    }
    let lift = study.nominal[0].unwrap_or(0.0);
    let rss = study.stacks[0].map(|s| s.rss).unwrap_or(0.0);
    if !(lift > 0.0 && rss > 0.0) {
        return Err(ToleranceError::Option {
            field: "spread",
            reason: format!(
                "at phase {}° the lift is {lift} mm and its RSS stack {rss} mm: there is no \
                 spread to allocate",
                study.phase.phase_deg
            ),
        });
    }
    let scale = fraction * lift / rss;
    let tolerances = t.scaled(scale);
    let check = match opts.samples {
        0 => None,
        n => Some(monte_carlo(
            nominal,
            &tolerances,
            &study.phase,
            n,
            opts.seed,
            &opts.figures,
        )?),
    };
    Ok(Allocation {
        phase_deg: study.phase.phase_deg,
        lift,
        fraction,
        scale,
        tolerances,
        check,
    })
}

/// A whole study: every phase, the smallest lift of the range called out, the allocation there.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// The tolerances studied.
    pub tolerances: Tolerances,
    /// Nominal lash, mm.
    pub lash: f64,
    /// What was run.
    pub options: StudyOptions,
    /// One study per phase, in the order asked.
    pub phases: Vec<PhaseStudy>,
    /// Index into `phases` of the smallest nominal maximum lift above 0.3 mm (the idle end of
    /// the range).
    pub smallest: usize,
    /// The tolerances that hold the requested spread there.
    pub allocation: Allocation,
}

/// Studies every phase of `phases_deg` (phases one after another, each one's dimensions and
/// samples on every core), then allocates the tolerances for ± `fraction` of the maximum lift
/// at the phase of the smallest one above the first threshold (0.3 mm).
///
/// # Errors
///
/// No phase, and as [`study_phase`] and [`allocate`].
pub fn study(
    nominal: &Nominal,
    t: &Tolerances,
    phases_deg: &[f64],
    fraction: f64,
    opts: &StudyOptions,
) -> Result<Report, ToleranceError> {
    if phases_deg.is_empty() {
        return Err(ToleranceError::Option {
            field: "phase",
            reason: "no phase to study".into(),
        });
    }
    let phases: Vec<PhaseStudy> = phases_deg
        .iter()
        .map(|&p| study_phase(nominal, t, p, opts))
        .collect::<Result<_, _>>()?;
    // The smallest lift among the phases that open the valve past the first threshold (a
    // closed valve has no spread to hold).
    let lift = |p: &PhaseStudy| match p.nominal[0] {
        Some(v) if v > THRESHOLDS[0] => v,
        _ => f64::INFINITY,
    };
    let smallest = (0..phases.len())
        .min_by(|&a, &b| lift(&phases[a]).total_cmp(&lift(&phases[b])))
        .unwrap_or(0);
    if !lift(&phases[smallest]).is_finite() {
        return Err(ToleranceError::Option {
            field: "phase",
            reason: format!(
                "no phase of the {} studied lifts the valve above {} mm: there is no lift \
                 spread to allocate",
                phases.len(),
                THRESHOLDS[0]
            ),
        });
    }
    let allocation = allocate(nominal, &phases[smallest], t, fraction, opts)?;
    Ok(Report {
        tolerances: *t,
        lash: nominal.lash,
        options: *opts,
        phases,
        smallest,
        allocation,
    })
}
