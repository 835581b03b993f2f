//! Integration at constant cam speed until periodic, the accuracy check by step halving, and
//! the figures of the periodic revolution.

use super::input::DynamicsInput;
use super::model::{Excitation, Model, KILO};
use crate::loads::{omega_of_rpm, Extreme};
use crate::KinematicsError;
use std::f64::consts::TAU;

/// Stability rule of the fixed-step RK4: the first time step keeps `ω_max·Δt ≤ 1` (ω_max from
/// [`Model::frequency_bound`]; RK4 is stable to 2.78); the accuracy comes from the halving.
const STEP_RULE: f64 = 1.0;

/// Most RK4 steps one run may take (all revolutions and the halving checks): a bound on work
/// for very low speeds or very stiff models.
pub const MAX_STEPS: f64 = 4e7;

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
    /// Revolutions integrated before the accuracy check.
    pub revolutions: usize,
    /// Largest change of the state over the last revolution of the periodic search (mm;
    /// velocities per cam radian).
    pub periodic_residual: f64,
    /// Whether the residual fell below the tolerance.
    pub periodic: bool,
    /// Largest lift difference between the step and half the step over the last revolution,
    /// mm (the figures come from the finer run).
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
    /// (θ, velocity mm/s) where the valve meets the seat (x falls through 0).
    seat_down: Vec<(f64, f64)>,
    /// θ where the valve rises through the bounce threshold.
    lift_up: Vec<f64>,
}

struct Integrator<'a> {
    model: &'a Model,
    exc: &'a Excitation,
    omega: f64,
    k: [Vec<f64>; 4],
    tmp: Vec<f64>,
}

impl Integrator<'_> {
    /// The excitation lift (mm) and speed (mm/s) at `theta`.
    #[inline]
    fn excitation(&self, theta: f64) -> (f64, f64) {
        let (x, d1, _) = self.exc.at(theta);
        (x, d1 * self.omega)
    }

    /// One RK4 step of `dt` seconds from cam angle `theta`, where the excitation is `e0`;
    /// returns the excitation at the step's end (the next step's start: the two middle stages
    /// share theirs, so each step interpolates twice).
    #[inline]
    fn step(&mut self, theta: f64, dt: f64, state: &mut [f64], e0: (f64, f64)) -> (f64, f64) {
        let dth = dt * self.omega;
        let em = self.excitation(theta + 0.5 * dth);
        let e1 = self.excitation(theta + dth);
        let m = self.model;
        m.derivative(state, e0.0, e0.1, &mut self.k[0]);
        for (t, (s, k)) in self.tmp.iter_mut().zip(state.iter().zip(&self.k[0])) {
            *t = s + 0.5 * dt * k;
        }
        m.derivative(&self.tmp, em.0, em.1, &mut self.k[1]);
        for (t, (s, k)) in self.tmp.iter_mut().zip(state.iter().zip(&self.k[1])) {
            *t = s + 0.5 * dt * k;
        }
        m.derivative(&self.tmp, em.0, em.1, &mut self.k[2]);
        for (t, (s, k)) in self.tmp.iter_mut().zip(state.iter().zip(&self.k[2])) {
            *t = s + dt * k;
        }
        m.derivative(&self.tmp, e1.0, e1.1, &mut self.k[3]);
        let [k0, k1, k2, k3] = &self.k;
        for (i, s) in state.iter_mut().enumerate() {
            *s += dt / 6.0 * (k0[i] + 2.0 * k1[i] + 2.0 * k2[i] + k3[i]);
        }
        e1
    }

    /// One revolution from grid point `start` with `substeps` RK4 steps per grid step.
    fn revolution(
        &mut self,
        start: usize,
        substeps: usize,
        state: &mut [f64],
        bounce: f64,
        mut rec: Option<&mut Record>,
    ) {
        let n = self.exc.samples();
        let h = self.exc.spacing();
        let dt = h / substeps as f64 / self.omega;
        let d = self.model.dofs();
        let nodes = self.model.spring_masses;
        for i in 0..n {
            let theta_i = (start + i) as f64 * h;
            if let Some(r) = rec.as_deref_mut() {
                let (xk, d1, _) = self.exc.at(theta_i);
                let f = self.model.forces(state, xk, d1 * self.omega);
                let lift = state[0] - self.model.seat_offset;
                let surge = (1..=nodes)
                    .map(|j| (state[j] - lift * j as f64 / (nodes + 1) as f64).abs())
                    .fold(0.0, f64::max);
                r.x.push(state[0]);
                r.v.push(state[d]);
                r.train.push(f.train);
                r.seat.push(f.seat);
                r.spring.push(f.spring);
                r.surge.push(surge);
            }
            let mut e = self.excitation(theta_i);
            for s in 0..substeps {
                let theta = theta_i + s as f64 * h / substeps as f64;
                let (x0, v0) = (state[0], state[d]);
                e = self.step(theta, dt, state, e);
                if let Some(r) = rec.as_deref_mut() {
                    let x1 = state[0];
                    let dth = h / substeps as f64;
                    if x0 >= 0.0 && x1 < 0.0 {
                        let t = x0 / (x0 - x1);
                        r.seat_down
                            .push((theta + t * dth, v0 + t * (state[d] - v0)));
                    }
                    if x0 <= bounce && x1 > bounce {
                        let t = (bounce - x0) / (x1 - x0);
                        r.lift_up.push(theta + t * dth);
                    }
                }
            }
        }
    }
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

fn residual(a: &[f64], b: &[f64], d: usize, omega: f64) -> f64 {
    a.iter()
        .zip(b)
        .enumerate()
        .map(|(i, (x, y))| {
            let r = (x - y).abs();
            if i < d {
                r
            } else {
                r / omega
            }
        })
        .fold(0.0, f64::max)
}

/// Integrates `model` driven by `exc` at `rpm` cam rpm until the response repeats from one
/// revolution to the next, then checks the accuracy by halving the step; `threshold` (mm) is
/// the duration threshold of the timing figures.
///
/// # Tolerance
///
/// The reported revolution is the finer of two runs from the same periodic state, at `s` and
/// `2s` RK4 steps per output step; the step is halved until their valve lifts differ by at
/// most `input.tolerance` (mm) at every output point. With RK4's fourth order that difference
/// is 15/16 of the coarse run's error and 15 times the fine run's; at the contact changes, where
/// the forces have kinks, the order falls towards 1 and the difference still bounds the fine
/// run's error. The response counts as periodic when no coordinate changes by more than the
/// tolerance over a revolution (velocities per cam radian), at most `input.max_revolutions`.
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
    let d = model.dofs();
    // In floating point: a hostile mass or stiffness may ask for more steps than usize holds.
    let wanted = (h * model.frequency_bound(input) / (omega * STEP_RULE))
        .ceil()
        .max(1.0);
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
    let mut substeps = wanted as usize;
    let start = start_index(exc);
    let bounce = input.bounce_threshold;
    let mut it = Integrator {
        model,
        exc,
        omega,
        k: std::array::from_fn(|_| vec![0.0; 2 * d]),
        tmp: vec![0.0; 2 * d],
    };
    let mut state = model.rest_state();
    let mut rev_start = state.clone();
    let mut revolutions = 0;
    let mut periodic_residual = f64::INFINITY;
    let mut coarse = Record::default();
    while revolutions < input.max_revolutions {
        rev_start.copy_from_slice(&state);
        coarse = Record::default();
        it.revolution(start, substeps, &mut state, bounce, Some(&mut coarse));
        revolutions += 1;
        periodic_residual = residual(&state, &rev_start, d, omega);
        if revolutions >= 2 && periodic_residual <= input.tolerance {
            break;
        }
    }
    let diverged = |s: &[f64]| !s.iter().all(|v| v.is_finite());
    if diverged(&state) {
        return Err(diverged_error(model, input, rpm));
    }
    let mut used = n * substeps * revolutions;
    let (fine, estimate) = loop {
        let mut s = rev_start.clone();
        let mut fine = Record::default();
        it.revolution(start, 2 * substeps, &mut s, bounce, Some(&mut fine));
        used += 2 * n * substeps;
        if diverged(&s) {
            return Err(diverged_error(model, input, rpm));
        }
        let est = coarse
            .x
            .iter()
            .zip(&fine.x)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        if est <= input.tolerance {
            break (fine, est);
        }
        if (used + 4 * n * substeps) as f64 > MAX_STEPS {
            return Err(KinematicsError::Dynamics {
                field: "dynamics.tolerance".into(),
                reason: format!(
                    "{} mm not reached at {rpm} cam rpm within {MAX_STEPS:e} RK4 steps (step \
                     halving still changes the lift by {est:.3e} mm at {} steps per {}°)",
                    input.tolerance,
                    2 * substeps,
                    h.to_degrees()
                ),
            });
        }
        coarse = fine;
        substeps *= 2;
    };
    // The finer run starts from the coarse periodic state; its own change over the revolution
    // also holds the coarse-to-fine difference (the error estimate), so periodicity is judged
    // on the revolutions that found it.
    let final_residual = periodic_residual;
    let cam_angle: Vec<f64> = (0..n).map(|i| (start + i) as f64 * h).collect();
    let kinematic_lift: Vec<f64> = (0..n).map(|i| exc.lift_at(start + i)).collect();
    let lift: Vec<f64> = fine.x.iter().map(|x| x - model.seat_offset).collect();
    let contact_forces = exc.contacts.as_ref().map(|c| {
        (0..n)
            .map(|i| {
                let cd = &c[(start + i) % n];
                let rigid = cd.split.at(omega);
                let dp = fine.train[i] - rigid.pad;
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
        velocity: fine.v.iter().map(|v| v / KILO).collect(),
        train_force: fine.train.clone(),
        seat_force: fine.seat.clone(),
        spring_force: fine.spring.clone(),
        surge: fine.surge.clone(),
        contact_forces,
        substeps: 2 * substeps,
        revolutions,
        periodic_residual: final_residual,
        periodic: final_residual <= input.tolerance,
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
    run.summary = summarise(&run, &fine, threshold, input.bounce_threshold);
    Ok(run)
}

/// One revolution of `model` driven by `exc` at `rpm` from grid point 0 with `substeps` RK4
/// steps per grid step, starting from `state` (which it leaves at the end): the state at every
/// grid point before its step. The building block of [`simulate`], for closed-form checks and
/// the benchmark.
pub fn integrate_revolution(
    model: &Model,
    exc: &Excitation,
    rpm: f64,
    substeps: usize,
    state: &mut [f64],
) -> Vec<Vec<f64>> {
    let omega = omega_of_rpm(rpm);
    let d = model.dofs();
    let mut it = Integrator {
        model,
        exc,
        omega,
        k: std::array::from_fn(|_| vec![0.0; 2 * d]),
        tmp: vec![0.0; 2 * d],
    };
    let h = exc.spacing();
    let substeps = substeps.max(1);
    let dt = h / substeps as f64 / omega;
    let mut out = Vec::with_capacity(exc.samples());
    for i in 0..exc.samples() {
        out.push(state.to_vec());
        let mut e = it.excitation(i as f64 * h);
        for s in 0..substeps {
            e = it.step((i as f64 + s as f64 / substeps as f64) * h, dt, state, e);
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
