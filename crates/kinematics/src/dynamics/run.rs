//! Integration at constant cam speed to the periodic response, the accuracy check by step
//! halving between two periodic responses, and the figures of the periodic revolution.
//!
//! The periodic response is a fixed point of the revolution map `P` (the state at the
//! revolution's start angle, integrated over one revolution): found by shooting — Anderson
//! acceleration of `s ← P(s)`, a multisecant quasi-Newton method on `P(s) − s = 0` whose
//! Jacobian comes from the differences of the revolutions already run — in a few revolutions
//! where the plain iteration needs one per e-fold of the spring's surge decay.

use super::input::DynamicsInput;
use super::model::{Excitation, Model, KILO};
use super::stepper::Stepper;
use crate::loads::{omega_of_rpm, Extreme};
use crate::KinematicsError;
use nalgebra::{DMatrix, DVector};
use std::collections::VecDeque;
use std::f64::consts::TAU;

/// Stability rule of the fixed-step RK4: the first time step keeps `ω_max·Δt ≤ 1` (ω_max from
/// [`Model::frequency_bound`]; RK4 is stable to 2.78); the accuracy comes from the halving.
const STEP_RULE: f64 = 2.0;

/// Most RK4 steps one run may take (all revolutions and the halving checks): a bound on work
/// for very low speeds or very stiff models. The reference at 2500 rpm takes about 12 000; at
/// 4e7 a hostile spec (a fuzz mutant of the UniValve profile) ran 33 s in the test build before
/// it was refused, past the fuzz test's 60 s under a loaded machine; 1e7 is a quarter of that.
pub const MAX_STEPS: f64 = 1e7;

/// A cam-angle interval, degrees (start may exceed end when it wraps through 0°/360°).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// Start, cam degrees in [0, 360).
    pub start_deg: f64,
    /// End, cam degrees in [0, 360).
    pub end_deg: f64,
}

/// Figures of one periodic revolution.
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicsSummary {
    /// Largest kinematic lift, mm.
    pub max_kinematic_lift: f64,
    /// Largest dynamic lift, mm, and where (cam degrees).
    pub max_lift: Extreme,
    /// Kinematic minus dynamic maximum, mm (positive: the valve falls short).
    pub lift_loss: f64,
    /// Dynamic minus kinematic opening angle at the duration threshold, cam degrees (positive:
    /// later); `None` when either lift stays below the threshold.
    pub opening_shift_deg: Option<f64>,
    /// Dynamic minus kinematic closing angle at the threshold, cam degrees (positive: later).
    pub closing_shift_deg: Option<f64>,
    /// Where the train loses contact with the valve (pad force 0) while the kinematic lift is
    /// above the bounce threshold (below it the valve counts as shut: the seat's own
    /// compliance moves it by as much).
    pub separations: Vec<Interval>,
    /// The longest separation while the kinematic lift is above the duration threshold (the
    /// valve jumping off the train during the event, as against bouncing at the seat), cam
    /// degrees; 0 when the train holds it.
    pub event_separation_deg: f64,
    /// Valve speed when it first meets the seat after its maximum, m/s (magnitude), and where.
    pub seating_velocity: Option<Extreme>,
    /// Times the valve leaves the seat by more than the bounce threshold after seating.
    pub bounces: usize,
    /// Largest height above the seat after seating, mm.
    pub bounce_height: f64,
    /// Largest deviation of a spring node from the spring's uniform compression, mm.
    pub surge_amplitude: f64,
    /// Smallest contact force at the cam, eccentric and rocker roller with the dynamic pad
    /// force (rigid kinetostatics), N; `None` without kinetostatic data.
    pub min_contact: Option<[Extreme; 3]>,
}

/// One periodic revolution at one speed.
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicsRun {
    /// Cam speed, rpm.
    pub rpm: f64,
    /// Cam speed, rad/s.
    pub omega: f64,
    /// Cam angles of the output grid, radians, from the start angle (mid base circle) over one
    /// revolution (they may exceed 2π).
    pub cam_angle: Vec<f64>,
    /// Kinematic lift, mm.
    pub kinematic_lift: Vec<f64>,
    /// Dynamic lift (valve position from its rest on the seat), mm.
    pub lift: Vec<f64>,
    /// Valve velocity, m/s.
    pub velocity: Vec<f64>,
    /// Train (pad) force, N.
    pub train_force: Vec<f64>,
    /// Seat force, N.
    pub seat_force: Vec<f64>,
    /// Spring force on the valve, N.
    pub spring_force: Vec<f64>,
    /// Largest node deviation from uniform compression, mm.
    pub surge: Vec<f64>,
    /// Cam, eccentric and rocker-roller forces with the dynamic pad force, N.
    pub contact_forces: Option<Vec<[f64; 3]>>,
    /// RK4 steps per output step.
    pub substeps: usize,
    /// Revolutions integrated in all (the shooting at every step size, each step's
    /// revolutions at its own cost).
    pub revolutions: usize,
    /// Largest change of the state over the reported revolution (mm; velocities per cam
    /// radian): how far its start is from the fixed point of the revolution map.
    pub periodic_residual: f64,
    /// Whether the residual fell below the tolerance.
    pub periodic: bool,
    /// Stated error of the lift, mm: the largest lift difference between the periodic
    /// responses at the step and half the step, plus both responses' periodic residuals (the
    /// figures come from the finer run).
    pub error_estimate: f64,
    /// Figures.
    pub summary: DynamicsSummary,
}

/// What one recorded revolution keeps.
#[derive(Default)]
struct Record {
    x: Vec<f64>,
    v: Vec<f64>,
    train: Vec<f64>,
    seat: Vec<f64>,
    spring: Vec<f64>,
    surge: Vec<f64>,
    /// (θ, velocity mm/s) where the valve meets the seat: the located closing of the seat
    /// contact with the valve moving down.
    seat_down: Vec<(f64, f64)>,
    /// θ where the valve rises through the bounce threshold.
    lift_up: Vec<f64>,
}

impl Record {
    fn clear(&mut self) {
        for v in [
            &mut self.x,
            &mut self.v,
            &mut self.train,
            &mut self.seat,
            &mut self.spring,
            &mut self.surge,
        ] {
            v.clear();
        }
        self.seat_down.clear();
        self.lift_up.clear();
    }
}

/// An RK4 step size: `substeps` steps over `stride` grid steps.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Level {
    stride: usize,
    substeps: usize,
}

/// Most grid steps one RK4 step spans in the shooting's first, coarsest level.
const MAX_STRIDE: usize = 8;

impl Level {
    /// Half the step: half the stride down to one grid step, then twice the substeps.
    fn finer(self) -> Level {
        if self.stride > 1 {
            Level {
                stride: self.stride / 2,
                substeps: self.substeps,
            }
        } else {
            Level {
                stride: 1,
                substeps: 2 * self.substeps,
            }
        }
    }

    /// The first level for `n` grid points when the stability rule allows `allowed` grid
    /// steps per RK4 step: the largest power-of-two stride that fits and divides `n`, or the
    /// substeps a grid step needs.
    fn first(n: usize, allowed: f64) -> Level {
        if allowed < 1.0 {
            return Level {
                stride: 1,
                substeps: (1.0 / allowed).ceil() as usize,
            };
        }
        let mut stride = 1;
        while 2 * stride <= MAX_STRIDE && (2 * stride) as f64 <= allowed && n % (2 * stride) == 0 {
            stride *= 2;
        }
        Level {
            stride,
            substeps: 1,
        }
    }

    /// RK4 steps per revolution of `n` grid points.
    fn steps(self, n: usize) -> usize {
        n / self.stride * self.substeps
    }
}

/// One revolution from grid point `start` at step `level`, from `state` (left at the
/// revolution's end), recorded into `rec` at every `level.stride`-th grid point.
fn revolution(
    st: &mut Stepper,
    start: usize,
    level: Level,
    state: &mut [f64],
    bounce: f64,
    rec: &mut Record,
) {
    rec.clear();
    let (model, exc, omega) = (st.model, st.exc, st.omega);
    let n = exc.samples();
    let h = exc.spacing();
    let substeps = level.substeps;
    let span = h * level.stride as f64;
    let dt = span / substeps as f64 / omega;
    let d = model.dofs();
    let nodes = model.spring_masses;
    let mut c = st.contacts(state, start as f64 * h);
    for i in (0..n).step_by(level.stride) {
        let theta_i = (start + i) as f64 * h;
        let mut e = st.excitation(theta_i);
        let f = model.forces(state, e.0, e.1);
        let lift = state[0] - model.seat_offset;
        let surge = (1..=nodes)
            .map(|j| (state[j] - lift * j as f64 / (nodes + 1) as f64).abs())
            .fold(0.0, f64::max);
        rec.x.push(state[0]);
        rec.v.push(state[d]);
        rec.train.push(f.train);
        rec.seat.push(f.seat);
        rec.spring.push(f.spring);
        rec.surge.push(surge);
        for s in 0..substeps {
            let theta = theta_i + s as f64 * span / substeps as f64;
            let x0 = state[0];
            let seat_down = &mut rec.seat_down;
            e = st.advance(theta, dt, state, &mut c, e, |ev| {
                if ev.contact == 1 && ev.closed && ev.v < 0.0 {
                    seat_down.push((ev.theta, ev.v));
                }
            });
            let x1 = state[0];
            if x0 <= bounce && x1 > bounce {
                let t = (bounce - x0) / (x1 - x0);
                rec.lift_up.push(theta + t * span / substeps as f64);
            }
        }
    }
}

/// Secant memory of the revolution map: differences of successive maps `ΔG` and residuals
/// `ΔF` (velocities per cam radian), at most [`MEMORY`] of them.
#[derive(Default)]
struct Memory {
    dg: VecDeque<Vec<f64>>,
    df: VecDeque<Vec<f64>>,
    last: Option<(Vec<f64>, Vec<f64>)>,
}

/// Secant pairs Anderson acceleration keeps.
const MEMORY: usize = 8;

impl Memory {
    /// Adds the map value `g` and residual `f` of the latest revolution.
    fn push(&mut self, g: &[f64], f: &[f64]) {
        if let Some((g0, f0)) = &self.last {
            if self.dg.len() == MEMORY {
                self.dg.pop_front();
                self.df.pop_front();
            }
            self.dg
                .push_back(g.iter().zip(g0).map(|(a, b)| a - b).collect());
            self.df
                .push_back(f.iter().zip(f0).map(|(a, b)| a - b).collect());
        }
        self.last = Some((g.to_vec(), f.to_vec()));
    }

    /// The next start: `g − ΔG·γ` with `γ` the least-squares fit `ΔF·γ ≈ f` (the plain `g`
    /// without secant pairs or where the fit is singular).
    fn next(&self, g: &[f64], f: &[f64]) -> Vec<f64> {
        let m = self.df.len();
        if m == 0 {
            return g.to_vec();
        }
        let rows = f.len();
        let a = DMatrix::from_fn(rows, m, |i, j| self.df[j][i]);
        let svd = a.svd(true, true);
        let smax = svd.singular_values.max();
        let Ok(gamma) = svd.solve(&DVector::from_column_slice(f), 1e-12 * smax) else {
            return g.to_vec();
        };
        let mut x = g.to_vec();
        for (j, dg) in self.dg.iter().enumerate() {
            for (xi, di) in x.iter_mut().zip(dg) {
                *xi -= gamma[j] * di;
            }
        }
        if x.iter().all(|v| v.is_finite()) {
            x
        } else {
            g.to_vec()
        }
    }

    /// Forgets the secant pairs (they described the map where it no longer is).
    fn reset(&mut self) {
        self.dg.clear();
        self.df.clear();
        self.last = None;
    }
}

/// The periodic revolution of one step size.
struct Periodic {
    /// Its start state.
    start: Vec<f64>,
    /// Largest change of the state over the revolution (mm; velocities per cam radian).
    residual: f64,
    /// Revolutions run.
    revolutions: usize,
}

/// `g − x` with velocities per cam radian.
fn weighted(g: &[f64], x: &[f64], d: usize, omega: f64) -> Vec<f64> {
    g.iter()
        .zip(x)
        .enumerate()
        .map(|(i, (a, b))| if i < d { a - b } else { (a - b) / omega })
        .collect()
}

/// Shooting for the periodic revolution from `init`: Anderson-accelerated `s ← P(s)` until
/// `P(s) − s` falls below `target` (or `max_revs` revolutions), the last revolution (from the
/// returned start) in `rec`. `mem` may hold secant pairs of a nearby map (the same model at
/// another step): they are kept, their map values are not.
#[allow(clippy::too_many_arguments)]
fn periodic(
    st: &mut Stepper,
    start: usize,
    level: Level,
    init: &[f64],
    target: f64,
    max_revs: usize,
    bounce: f64,
    mem: &mut Memory,
    rec: &mut Record,
) -> Result<Periodic, ()> {
    let d = st.model.dofs();
    let omega = st.omega;
    mem.last = None;
    let mut x = init.to_vec();
    let mut g = x.clone();
    let mut prev = f64::INFINITY;
    for rev in 1..=max_revs.max(1) {
        g.copy_from_slice(&x);
        revolution(st, start, level, &mut g, bounce, rec);
        if !g.iter().all(|v| v.is_finite()) {
            return Err(());
        }
        let f = weighted(&g, &x, d, omega);
        let r = f.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if r <= target || rev >= max_revs {
            return Ok(Periodic {
                start: x,
                residual: r,
                revolutions: rev,
            });
        }
        if r > prev {
            // The extrapolation overshot (a contact changed between the revolutions the
            // secants came from): start the memory again from here.
            mem.reset();
        }
        prev = r;
        mem.push(&g, &f);
        x = mem.next(&g, &f);
    }
    unreachable!("the loop returns at max_revs ≥ 1")
}

/// The start of every revolution: the grid point in the middle of the longest stretch of
/// zero kinematic lift (the valve shut and settled), or 0 when the lift never closes.
fn start_index(exc: &Excitation) -> usize {
    let n = exc.samples();
    let closed = |i: usize| exc.lift_at(i) <= 1e-12;
    let Some(first_open) = (0..n).find(|&i| !closed(i)) else {
        return 0;
    };
    let (mut best, mut best_len, mut len) = (0, 0, 0);
    for k in 1..=n {
        let i = (first_open + k) % n;
        if closed(i) {
            len += 1;
            if len > best_len {
                best_len = len;
                best = (i + n - (len - 1) / 2) % n;
            }
        } else {
            len = 0;
        }
    }
    if best_len == 0 {
        0
    } else {
        best
    }
}

/// The shooting's aim, as a fraction of the tolerance: the start state's own error then adds
/// at most this fraction (over one minus the map's contraction) to the halving difference.
const FIXED_POINT_AIM: f64 = 0.1;

/// Integrates `model` driven by `exc` at `rpm` cam rpm to its periodic response, then checks
/// the accuracy by halving the step; `threshold` (mm) is the duration threshold of the timing
/// figures.
///
/// # Tolerance
///
/// The reported revolution is the finer of two periodic responses, each the fixed point of
/// its own step (`s` and `2s` RK4 steps per output step, the contact changes located, so both
/// integrators are fourth order): the step is halved until their valve lifts differ by at most
/// `input.tolerance` (mm) at every output point. That difference holds the start state's
/// error as well as the error along the revolution; at fourth order it is 15 times the finer
/// response's error. The shooting stops at a residual of 1 % of the tolerance; the stated
/// error (`error_estimate`) is the difference plus both residuals. The response counts as
/// periodic when the finer revolution map moves its start state by at most the tolerance
/// (velocities per cam radian), within `input.max_revolutions` revolutions a step.
///
/// # Errors
///
/// A speed that is not positive and finite; a tolerance not reached within [`MAX_STEPS`].
pub fn simulate(
    model: &Model,
    exc: &Excitation,
    rpm: f64,
    input: &DynamicsInput,
    threshold: f64,
) -> Result<DynamicsRun, KinematicsError> {
    if !(rpm.is_finite() && rpm > 0.0) {
        return Err(KinematicsError::Option {
            field: "rpm",
            reason: format!("the dynamics needs a positive cam speed, got {rpm}"),
        });
    }
    let omega = omega_of_rpm(rpm);
    let n = exc.samples();
    let h = exc.spacing();
    // In floating point: a hostile mass or stiffness may ask for more steps than usize holds.
    let raw = h * model.frequency_bound(input) / (omega * STEP_RULE);
    let wanted = raw.ceil().max(1.0);
    if !(wanted * n as f64 * (input.max_revolutions + 3) as f64 <= MAX_STEPS) {
        return Err(KinematicsError::Dynamics {
            field: model.stiffest_field(input).into(),
            reason: format!(
                "at {rpm} cam rpm the stiffest mode ({:.0} Hz) needs {wanted:e} RK4 steps per {}° \
                 step: more than {MAX_STEPS:e} steps over {} revolutions (a higher speed, fewer \
                 revolutions or a softer seat/train)",
                model.frequency_bound(input) / TAU,
                h.to_degrees(),
                input.max_revolutions
            ),
        });
    }
    let mut level = Level::first(n, 1.0 / raw);
    let start = start_index(exc);
    let bounce = input.bounce_threshold;
    let target = input.tolerance * FIXED_POINT_AIM;
    let max_revs = input.max_revolutions;
    let mut st = Stepper::new(model, exc, omega);
    let mut mem = Memory::default();
    let mut coarse = Record::default();
    let diverged = |_| diverged_error(model, input, rpm);
    let mut c = periodic(
        &mut st,
        start,
        level,
        &model.rest_state(),
        target,
        max_revs,
        bounce,
        &mut mem,
        &mut coarse,
    )
    .map_err(diverged)?;
    let mut revolutions = c.revolutions;
    let mut used = c.revolutions * level.steps(n);
    loop {
        let finer = level.finer();
        if (used + max_revs * finer.steps(n)) as f64 > MAX_STEPS {
            return Err(KinematicsError::Dynamics {
                field: "dynamics.tolerance".into(),
                reason: format!(
                    "{} mm not reached at {rpm} cam rpm within {MAX_STEPS:e} RK4 steps (at {} \
                     steps per {}°)",
                    input.tolerance,
                    level.substeps,
                    h.to_degrees()
                ),
            });
        }
        let mut fine = Record::default();
        let f = periodic(
            &mut st, start, finer, &c.start, target, max_revs, bounce, &mut mem, &mut fine,
        )
        .map_err(diverged)?;
        revolutions += f.revolutions;
        used += f.revolutions * finer.steps(n);
        // Compared where both recorded: every point of the coarser level.
        let ratio = fine.x.len() / coarse.x.len().max(1);
        let diff = coarse
            .x
            .iter()
            .enumerate()
            .map(|(j, a)| (a - fine.x[j * ratio]).abs())
            .fold(0.0, f64::max);
        let estimate = diff + c.residual + f.residual;
        level = finer;
        if level.stride == 1 && estimate <= input.tolerance {
            return Ok(finish(
                model,
                exc,
                rpm,
                omega,
                start,
                input,
                threshold,
                &fine,
                &f,
                level.substeps,
                revolutions,
                estimate,
            ));
        }
        coarse = fine;
        c = f;
    }
}

/// The run from the finer periodic revolution `rec` (from `p.start`).
#[allow(clippy::too_many_arguments)]
fn finish(
    model: &Model,
    exc: &Excitation,
    rpm: f64,
    omega: f64,
    start: usize,
    input: &DynamicsInput,
    threshold: f64,
    rec: &Record,
    p: &Periodic,
    substeps: usize,
    revolutions: usize,
    estimate: f64,
) -> DynamicsRun {
    let n = exc.samples();
    let h = exc.spacing();
    let cam_angle: Vec<f64> = (0..n).map(|i| (start + i) as f64 * h).collect();
    let kinematic_lift: Vec<f64> = (0..n).map(|i| exc.lift_at(start + i)).collect();
    let lift: Vec<f64> = rec.x.iter().map(|x| x - model.seat_offset).collect();
    let contact_forces = exc.contacts.as_ref().map(|c| {
        (0..n)
            .map(|i| {
                let cd = &c[(start + i) % n];
                let rigid = cd.split.at(omega);
                let dp = rec.train[i] - rigid.pad;
                [
                    rigid.cam + dp * cd.response.cam,
                    rigid.eccentric + dp * cd.response.eccentric,
                    rigid.rocker + dp * cd.response.rocker,
                ]
            })
            .collect::<Vec<_>>()
    });
    let mut run = DynamicsRun {
        rpm,
        omega,
        cam_angle,
        kinematic_lift,
        lift,
        velocity: rec.v.iter().map(|v| v / KILO).collect(),
        train_force: rec.train.clone(),
        seat_force: rec.seat.clone(),
        spring_force: rec.spring.clone(),
        surge: rec.surge.clone(),
        contact_forces,
        substeps,
        revolutions,
        periodic_residual: p.residual,
        periodic: p.residual <= input.tolerance,
        error_estimate: estimate,
        summary: DynamicsSummary {
            max_kinematic_lift: 0.0,
            max_lift: Extreme {
                value: 0.0,
                at_deg: f64::NAN,
            },
            lift_loss: 0.0,
            opening_shift_deg: None,
            closing_shift_deg: None,
            separations: Vec::new(),
            event_separation_deg: 0.0,
            seating_velocity: None,
            bounces: 0,
            bounce_height: 0.0,
            surge_amplitude: 0.0,
            min_contact: None,
        },
    };
    run.summary = summarise(&run, rec, threshold, input.bounce_threshold);
    run
}

/// One revolution of `model` driven by `exc` at `rpm` from grid point 0 with `substeps` RK4
/// steps per grid step (the contact changes located), starting from `state` (which it leaves
/// at the end): the state at every grid point before its step. The building block of
/// [`simulate`], for closed-form checks and the benchmark.
pub fn integrate_revolution(
    model: &Model,
    exc: &Excitation,
    rpm: f64,
    substeps: usize,
    state: &mut [f64],
) -> Vec<Vec<f64>> {
    let omega = omega_of_rpm(rpm);
    let mut st = Stepper::new(model, exc, omega);
    let h = exc.spacing();
    let substeps = substeps.max(1);
    let dt = h / substeps as f64 / omega;
    let mut c = st.contacts(state, 0.0);
    let mut out = Vec::with_capacity(exc.samples());
    for i in 0..exc.samples() {
        out.push(state.to_vec());
        let mut e = st.excitation(i as f64 * h);
        for s in 0..substeps {
            let theta = (i as f64 + s as f64 / substeps as f64) * h;
            e = st.advance(theta, dt, state, &mut c, e, |_| {});
        }
    }
    out
}

fn diverged_error(model: &Model, input: &DynamicsInput, rpm: f64) -> KinematicsError {
    KinematicsError::Dynamics {
        field: model.stiffest_field(input).into(),
        reason: format!("the integration diverged at {rpm} cam rpm (a stiffness or damping beyond the step rule)"),
    }
}

fn deg360(theta: f64) -> f64 {
    theta.to_degrees().rem_euclid(360.0)
}

/// The first upward (`up`) or last downward crossing of `level`, radians (linear between
/// grid points).
fn crossing(theta: &[f64], y: &[f64], level: f64, up: bool) -> Option<f64> {
    let at = |i: usize| {
        let t = (level - y[i]) / (y[i + 1] - y[i]);
        theta[i] + t * (theta[i + 1] - theta[i])
    };
    if up {
        (0..y.len() - 1)
            .find(|&i| y[i] < level && y[i + 1] >= level)
            .map(at)
    } else {
        (0..y.len() - 1)
            .rev()
            .find(|&i| y[i] >= level && y[i + 1] < level)
            .map(at)
    }
}

fn summarise(run: &DynamicsRun, rec: &Record, threshold: f64, bounce: f64) -> DynamicsSummary {
    let th = &run.cam_angle;
    let n = th.len();
    let max_kin = run.kinematic_lift.iter().copied().fold(f64::MIN, f64::max);
    let (imax, max_dyn) = run
        .lift
        .iter()
        .copied()
        .enumerate()
        .fold((0, f64::MIN), |b, (i, v)| if v > b.1 { (i, v) } else { b });
    let shift = |up: bool| {
        let k = crossing(th, &run.kinematic_lift, threshold, up)?;
        let d = crossing(th, &run.lift, threshold, up)?;
        Some((d - k).to_degrees())
    };
    let h_deg = th.get(1).map_or(0.0, |a| a - th[0]).to_degrees();
    let mut event_separation_deg = 0.0f64;
    let mut run_len = 0usize;
    for i in 0..n {
        if run.kinematic_lift[i] > threshold && run.train_force[i] <= 0.0 {
            run_len += 1;
            event_separation_deg = event_separation_deg.max(run_len as f64 * h_deg);
        } else {
            run_len = 0;
        }
    }
    let mut separations = Vec::new();
    let mut open: Option<usize> = None;
    for i in 0..=n {
        let sep = i < n && run.kinematic_lift[i] > bounce && run.train_force[i] <= 0.0;
        match (sep, open) {
            (true, None) => open = Some(i),
            (false, Some(s)) => {
                separations.push(Interval {
                    start_deg: deg360(th[s]),
                    end_deg: deg360(th[i - 1]),
                });
                open = None;
            }
            _ => {}
        }
    }
    let theta_max = th[imax];
    let seating = rec.seat_down.iter().find(|(t, _)| *t > theta_max).copied();
    let (bounces, bounce_height) = match seating {
        Some((ts, _)) => {
            let count = rec.lift_up.iter().filter(|&&t| t > ts).count();
            let first = th.partition_point(|&t| t <= ts);
            let h = rec.x[first.min(n)..].iter().copied().fold(0.0, f64::max);
            (count, h)
        }
        None => (0, 0.0),
    };
    let min_contact = run.contact_forces.as_ref().map(|c| {
        let min = |k: usize| {
            c.iter().zip(th).fold(
                Extreme {
                    value: f64::INFINITY,
                    at_deg: f64::NAN,
                },
                |b, (f, &t)| {
                    if f[k] < b.value {
                        Extreme {
                            value: f[k],
                            at_deg: deg360(t),
                        }
                    } else {
                        b
                    }
                },
            )
        };
        [min(0), min(1), min(2)]
    });
    DynamicsSummary {
        max_kinematic_lift: max_kin,
        max_lift: Extreme {
            value: max_dyn,
            at_deg: deg360(theta_max),
        },
        lift_loss: max_kin - max_dyn,
        opening_shift_deg: shift(true),
        closing_shift_deg: shift(false),
        separations,
        event_separation_deg,
        seating_velocity: seating.map(|(t, v)| Extreme {
            value: v.abs() / KILO,
            at_deg: deg360(t),
        }),
        bounces,
        bounce_height,
        surge_amplitude: run.surge.iter().copied().fold(0.0, f64::max),
        min_contact,
    }
}
