//! The lumped-mass model (docs/dynamics.md): the excitation, the masses and springs, the
//! equations of motion and their energy.

use super::input::DynamicsInput;
use crate::loads::{Forces, Kinetostatics, SplitForces, SpringCurve, ValveTrain};
use crate::KinematicsError;
use nalgebra::{DMatrix, SymmetricEigen};
use std::f64::consts::TAU;

/// N/kg = m/s² → mm/s².
pub(crate) const KILO: f64 = 1e3;

/// The kinetostatic data at one grid point that turns a pad force into contact forces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ContactData {
    pub split: SplitForces,
    pub response: Forces,
}

/// The kinematic valve lift over one revolution on a uniform periodic grid, with its exact
/// first and second derivatives at every point; between the points a quintic Hermite
/// interpolant through value, slope and curvature (C², so the excitation's velocity and
/// acceleration are continuous wherever the lift is).
///
/// # Tolerance
///
/// At the grid points the excitation is the mechanism's lift and derivatives (exact to the
/// contact solve, 1e-12 mm). Between them the interpolant's error is bounded by
/// `Δ⁶/46080 · max|v⁽⁶⁾|` where the lift is smooth (Δ the spacing in radians; tested against a
/// closed-form lift); in an interval holding a jerk step it is of order `Δ³·|jump of v‴|`: at
/// 0.1° and the reference's 110 mm/rad³ jerk about 1e-6 mm, below the model's tolerance.
#[derive(Clone, Debug, PartialEq)]
pub struct Excitation {
    spacing: f64,
    lift: Vec<f64>,
    d1: Vec<f64>,
    d2: Vec<f64>,
    pub(crate) contacts: Option<Vec<ContactData>>,
}

impl Excitation {
    /// `samples` points over the revolution of a lift given in closed form: `f(θ)` returns the
    /// lift (mm) and its first and second θ-derivatives (mm/rad, mm/rad²).
    pub fn from_fn(samples: usize, f: impl Fn(f64) -> (f64, f64, f64)) -> Excitation {
        let spacing = TAU / samples as f64;
        let (mut lift, mut d1, mut d2) = (
            Vec::with_capacity(samples),
            Vec::with_capacity(samples),
            Vec::with_capacity(samples),
        );
        for i in 0..samples {
            let (x, a, b) = f(i as f64 * spacing);
            lift.push(x);
            d1.push(a);
            d2.push(b);
        }
        Excitation {
            spacing,
            lift,
            d1,
            d2,
            contacts: None,
        }
    }

    /// The kinematic valve lift of a mechanism at `phase` (radians) in cam steps of `step`
    /// radians, with the exact derivatives of [`crate::Mechanism::motion`] and, at every point,
    /// the rigid kinetostatics that turn the model's pad force into contact forces.
    ///
    /// # Errors
    ///
    /// A step that does not divide the revolution into at least 36 steps; a failed solve.
    pub fn kinematic(
        ks: &Kinetostatics,
        phase: f64,
        step: f64,
    ) -> Result<Excitation, KinematicsError> {
        let n_f = TAU / step;
        let n = n_f.round() as usize;
        if !(step > 0.0) || (n_f - n as f64).abs() > 1e-9 * n_f || n < 36 {
            return Err(KinematicsError::Dynamics {
                field: "dynamics.step".into(),
                reason: format!(
                    "{}° must divide 360° into at least 36 steps",
                    step.to_degrees()
                ),
            });
        }
        let mech = ks.mechanism();
        let spacing = TAU / n as f64;
        let mut hint = mech.reference_hint();
        let mut e = Excitation {
            spacing,
            lift: Vec::with_capacity(n),
            d1: Vec::with_capacity(n),
            d2: Vec::with_capacity(n),
            contacts: Some(Vec::with_capacity(n)),
        };
        for i in 0..n {
            let theta = i as f64 * spacing;
            let state = mech.solve(theta, phase, &mut hint)?;
            let m = mech.motion(theta, phase, &state);
            e.lift.push(m.lift);
            e.d1.push(m.lift_d1);
            e.d2.push(m.lift_d2);
            if let Some(c) = e.contacts.as_mut() {
                c.push(ContactData {
                    split: ks.split(&m, None),
                    response: ks.pad_response(&m),
                });
            }
        }
        Ok(e)
    }

    /// Number of grid points.
    pub fn samples(&self) -> usize {
        self.lift.len()
    }

    /// Grid spacing, radians.
    pub fn spacing(&self) -> f64 {
        self.spacing
    }

    /// Lift, mm, at grid point `i` (modulo the revolution).
    pub fn lift_at(&self, i: usize) -> f64 {
        self.lift[i % self.lift.len()]
    }

    /// Lift (mm), dv/dθ (mm/rad) and d²v/dθ² (mm/rad²) at any cam angle (radians, periodic).
    #[inline]
    pub fn at(&self, theta: f64) -> (f64, f64, f64) {
        let n = self.lift.len();
        let u = theta / self.spacing;
        let fl = u.floor();
        let t = u - fl;
        let i = (fl as i64).rem_euclid(n as i64) as usize;
        let j = if i + 1 == n { 0 } else { i + 1 };
        let h = self.spacing;
        let (p0, v0, a0) = (self.lift[i], self.d1[i] * h, self.d2[i] * h * h);
        let (p1, v1, a1) = (self.lift[j], self.d1[j] * h, self.d2[j] * h * h);
        let dp = p1 - p0;
        let c2 = 0.5 * a0;
        let c3 = 10.0 * dp - 6.0 * v0 - 4.0 * v1 - 1.5 * a0 + 0.5 * a1;
        let c4 = -15.0 * dp + 8.0 * v0 + 7.0 * v1 + 1.5 * a0 - a1;
        let c5 = 6.0 * dp - 3.0 * v0 - 3.0 * v1 - 0.5 * a0 + 0.5 * a1;
        let x = p0 + t * (v0 + t * (c2 + t * (c3 + t * (c4 + t * c5))));
        let dx = v0 + t * (2.0 * c2 + t * (3.0 * c3 + t * (4.0 * c4 + t * 5.0 * c5)));
        let ddx = 2.0 * c2 + t * (6.0 * c3 + t * (12.0 * c4 + t * 20.0 * c5));
        (x, dx / h, ddx / (h * h))
    }
}

/// The resolved lumped-mass model (docs/dynamics.md, "Model").
///
/// Coordinates along the valve axis u, mm: the valve `x` from the geometric seat (x < 0: the
/// seat is compressed) and the spring nodes `z_i` from their installed positions; velocities
/// in mm/s. The valve rests at `x = seat_offset` (the seat carrying the preload), where the
/// dynamic lift `x − seat_offset` is 0 and the train is just unloaded (zero lash).
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// Valve + retainer + keys + the spring's end share, kg.
    pub valve_mass: f64,
    /// Spring-chain masses (0: a massless spring).
    pub spring_masses: usize,
    /// Each chain mass, kg.
    pub node_mass: f64,
    /// The spring characteristic (force against lift of the whole spring).
    pub spring: SpringCurve,
    /// Stiffness of one of the n + 1 chain segments, N/mm (n + 1 times the spring rate).
    pub segment_rate: f64,
    /// Damping of one segment, N·s/mm.
    pub segment_damping: f64,
    /// Train stiffness at the valve, N/mm.
    pub train_stiffness: f64,
    /// Train damping, N·s/mm.
    pub train_damping: f64,
    /// Seat stiffness, N/mm.
    pub seat_stiffness: f64,
    /// Seat damping, N·s/mm.
    pub seat_damping: f64,
    /// Gravity along u, m/s².
    pub gravity_u: f64,
    /// The valve's rest position on the seat, mm (≤ 0).
    pub seat_offset: f64,
}

/// `2ζ√(k·m)` in N·s/mm for k in N/mm and m in kg.
fn damping(zeta: f64, k: f64, m: f64) -> f64 {
    2.0 * zeta * (k * KILO * m).sqrt() / KILO
}

/// The largest slope of a spring curve, N/mm.
fn spring_rate(s: &SpringCurve) -> f64 {
    match s {
        SpringCurve::Linear { rate, .. } => *rate,
        SpringCurve::Table { lift, force } => lift
            .windows(2)
            .zip(force.windows(2))
            .map(|(l, f)| ((f[1] - f[0]) / (l[1] - l[0])).abs())
            .fold(0.0, f64::max),
    }
}

/// The train, seat and spring forces of one state, N.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StateForces {
    /// The train's push on the valve (the pad force), ≥ 0.
    pub train: f64,
    /// The seat's push on the valve, ≥ 0.
    pub seat: f64,
    /// The spring's push on the valve (its top segment, with damping).
    pub spring: f64,
}

/// Which one-sided contacts push on the valve.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Contacts {
    /// The train (pad) contact.
    pub train: bool,
    /// The seat.
    pub seat: bool,
}

impl Model {
    /// The model of a valve train: masses and spring from `valve`, gravity `gravity_u` (m/s²
    /// along the valve's opening direction), train stiffness `train_stiffness` (N/mm, given or
    /// from [`super::derive_train_stiffness`]) and the rest from `input`.
    ///
    /// # Errors
    ///
    /// An invalid `input`; a spring chain asked for a spring without mass; a train stiffness
    /// out of range.
    pub fn new(
        valve: &ValveTrain,
        gravity_u: f64,
        input: &DynamicsInput,
        train_stiffness: f64,
    ) -> Result<Model, KinematicsError> {
        input.validate()?;
        if !(train_stiffness.is_finite() && train_stiffness >= super::input::MIN_STIFFNESS) {
            return Err(KinematicsError::Dynamics {
                field: "dynamics.train_stiffness".into(),
                reason: format!("must be finite and ≥ 1 N/mm, got {train_stiffness}"),
            });
        }
        let n = input.spring_masses;
        let ms = valve.spring_mass;
        if n > 0 && !(ms > 0.0) {
            return Err(KinematicsError::Dynamics {
                field: "dynamics.spring_masses".into(),
                reason: format!(
                    "a chain of {n} masses needs loads.valve.spring_mass > 0 (use 0 for a massless spring)"
                ),
            });
        }
        let base = valve.valve_mass + valve.retainer_mass + valve.keys_mass;
        // Lumped chain: n + 1 equal segments, each node carries one segment's mass, the two
        // ends half a segment each (the head's half is lost to the fixed end).
        let (valve_mass, node_mass) = if n == 0 {
            (base + ms / 3.0, 0.0)
        } else {
            let seg = ms / (n + 1) as f64;
            (base + 0.5 * seg, seg)
        };
        let rate = spring_rate(&valve.spring);
        let segment_rate = rate * (n + 1) as f64;
        let segment_damping = if n == 0 {
            damping(input.spring_damping, rate, valve_mass)
        } else {
            damping(input.spring_damping, segment_rate, node_mass)
        };
        let weight = valve_mass * gravity_u;
        let seat_offset = -(valve.spring.preload() - weight).max(0.0) / input.seat_stiffness;
        Ok(Model {
            valve_mass,
            spring_masses: n,
            node_mass,
            spring: valve.spring.clone(),
            segment_rate,
            segment_damping,
            train_stiffness,
            train_damping: damping(input.train_damping, train_stiffness, valve_mass),
            seat_stiffness: input.seat_stiffness,
            seat_damping: damping(input.seat_damping, input.seat_stiffness, valve_mass),
            gravity_u,
            seat_offset,
        })
    }

    /// The same model with train stiffness `k` (N/mm) and the train damping at the same
    /// ratio.
    ///
    /// # Errors
    ///
    /// A stiffness out of range.
    pub fn with_train_stiffness(&self, k: f64) -> Result<Model, KinematicsError> {
        if !(k.is_finite() && k >= super::input::MIN_STIFFNESS) {
            return Err(KinematicsError::Dynamics {
                field: "dynamics.train_stiffness".into(),
                reason: format!("must be finite and ≥ 1 N/mm, got {k}"),
            });
        }
        let zeta = self.train_damping / damping(1.0, self.train_stiffness, self.valve_mass);
        Ok(Model {
            train_stiffness: k,
            train_damping: damping(zeta, k, self.valve_mass),
            ..self.clone()
        })
    }

    /// Length of the state vector: positions then velocities of the valve and the n nodes.
    pub fn dofs(&self) -> usize {
        self.spring_masses + 1
    }

    /// The valve at rest on its seat, the spring at its installed length.
    pub fn rest_state(&self) -> Vec<f64> {
        let mut s = vec![0.0; 2 * self.dofs()];
        s[0] = self.seat_offset;
        s
    }

    /// The highest natural frequency of the linearised model with every contact closed, rad/s
    /// (a Gershgorin bound on M⁻¹K), scaled by the damping ratio when that exceeds ½.
    pub fn frequency_bound(&self, input: &DynamicsInput) -> f64 {
        let n = self.spring_masses;
        let seg = if n == 0 {
            self.segment_rate
        } else {
            2.0 * self.segment_rate
        };
        let valve = (self.train_stiffness + self.seat_stiffness + seg) / self.valve_mass;
        let node = if n == 0 {
            0.0
        } else {
            4.0 * self.segment_rate / self.node_mass
        };
        let zeta = input
            .train_damping
            .max(input.seat_damping)
            .max(input.spring_damping);
        (valve.max(node) * KILO).sqrt() * (2.0 * zeta).max(1.0)
    }

    /// The field that sets [`Model::frequency_bound`]: the seat or train stiffness against the
    /// valve mass, or the spring mass a chain node carries.
    pub fn stiffest_field(&self, input: &DynamicsInput) -> &'static str {
        let n = self.spring_masses;
        let node = if n == 0 {
            0.0
        } else {
            4.0 * self.segment_rate / self.node_mass
        };
        let valve = (self.train_stiffness + self.seat_stiffness) / self.valve_mass;
        if node > valve {
            "loads.valve.spring_mass"
        } else if self.seat_stiffness >= self.train_stiffness {
            "dynamics.seat_stiffness"
        } else if matches!(input.train, super::TrainStiffness::Given { .. }) {
            "dynamics.train_stiffness"
        } else {
            "dynamics.rocker_stiffness"
        }
    }

    /// The spring chain's own natural frequencies with both ends held (fixed–fixed surge
    /// modes), Hz, ascending: the eigenvalues of the chain's stiffness over its masses
    /// (nalgebra's symmetric eigensolver). Empty for a massless spring.
    pub fn surge_frequencies(&self) -> Vec<f64> {
        let n = self.spring_masses;
        if n == 0 {
            return Vec::new();
        }
        let k = self.segment_rate * KILO / self.node_mass;
        let a = DMatrix::from_fn(n, n, |i, j| {
            if i == j {
                2.0 * k
            } else if i.abs_diff(j) == 1 {
                -k
            } else {
                0.0
            }
        });
        let mut f: Vec<f64> = SymmetricEigen::new(a)
            .eigenvalues
            .iter()
            .map(|&l| l.max(0.0).sqrt() / TAU)
            .collect();
        f.sort_by(f64::total_cmp);
        f
    }

    /// The two one-sided contacts' switching functions at `state`, N: for the train
    /// `k_t·δ + min(0, c_t·δ̇)`, for the seat `−k_s·x + min(0, −c_s·ẋ)`. Each is continuous
    /// across its contact change and positive exactly where that contact pushes (where
    /// [`Model::forces`] gives it a force above zero), so a change of contact is a sign change
    /// the integrator can locate.
    #[inline]
    pub fn switching(&self, state: &[f64], xk: f64, xk_dot: f64) -> [f64; 2] {
        let d = self.dofs();
        let (x, v) = (state[0], state[d]);
        let delta = xk + self.seat_offset - x;
        [
            self.train_stiffness * delta + (self.train_damping * (xk_dot - v)).min(0.0),
            -self.seat_stiffness * x + (-self.seat_damping * v).min(0.0),
        ]
    }

    /// Which contacts push at `state`: the signs of [`Model::switching`].
    #[inline]
    pub fn contacts(&self, state: &[f64], xk: f64, xk_dot: f64) -> Contacts {
        let [t, s] = self.switching(state, xk, xk_dot);
        Contacts {
            train: t > 0.0,
            seat: s > 0.0,
        }
    }

    /// Forces of `state` at excitation lift `xk` (mm) and excitation speed `xk_dot` (mm/s).
    #[inline]
    pub fn forces(&self, state: &[f64], xk: f64, xk_dot: f64) -> StateForces {
        let c = self.contacts(state, xk, xk_dot);
        let mut f = self.forces_in(state, xk, xk_dot, c);
        // At a sign change the frozen forces are ±0; never report a pull.
        f.train = f.train.max(0.0);
        f.seat = f.seat.max(0.0);
        f
    }

    /// Forces with the contacts held in `contacts`: a closed contact's linear spring and
    /// damper force even where it would pull (the smooth continuation the integrator steps on
    /// up to a located contact change), an open one's zero.
    #[inline]
    pub fn forces_in(
        &self,
        state: &[f64],
        xk: f64,
        xk_dot: f64,
        contacts: Contacts,
    ) -> StateForces {
        let d = self.dofs();
        let n = self.spring_masses;
        let (x, v) = (state[0], state[d]);
        let delta = xk + self.seat_offset - x;
        let train = if contacts.train {
            self.train_stiffness * delta + self.train_damping * (xk_dot - v)
        } else {
            0.0
        };
        let seat = if contacts.seat {
            -self.seat_stiffness * x - self.seat_damping * v
        } else {
            0.0
        };
        let lift = x - self.seat_offset;
        let (below, below_v) = if n == 0 {
            (0.0, 0.0)
        } else {
            (state[n], state[d + n])
        };
        let seg = (n + 1) as f64;
        let spring = self.spring.force(seg * (lift - below)) + self.segment_damping * (v - below_v);
        StateForces {
            train,
            seat,
            spring,
        }
    }

    /// The time derivative of `state` into `out` at excitation `xk` (mm), `xk_dot` (mm/s).
    #[inline]
    pub fn derivative(&self, state: &[f64], xk: f64, xk_dot: f64, out: &mut [f64]) {
        let c = self.contacts(state, xk, xk_dot);
        self.derivative_in(state, xk, xk_dot, c, out);
    }

    /// The time derivative with the contacts held in `contacts` ([`Model::forces_in`]): smooth
    /// in the state, which is what keeps RK4 at its order between located contact changes.
    #[inline]
    pub fn derivative_in(
        &self,
        state: &[f64],
        xk: f64,
        xk_dot: f64,
        contacts: Contacts,
        out: &mut [f64],
    ) {
        let d = self.dofs();
        let n = self.spring_masses;
        let g = self.gravity_u * KILO;
        let f = self.forces_in(state, xk, xk_dot, contacts);
        out[..d].copy_from_slice(&state[d..]);
        // The seat pushes the valve out of it (+u), the spring and the train as their names say.
        out[d] = (f.train - f.spring + f.seat) / self.valve_mass * KILO + g;
        if n == 0 {
            return;
        }
        let seg = (n + 1) as f64;
        // Segment j joins node j and j + 1 (node 0 the head, node n + 1 the valve end); the
        // head lies along +u, so a compressed segment pushes node j + 1 along −u and node j
        // along +u.
        let lift = state[0] - self.seat_offset;
        let pos = |j: usize| match j {
            0 => 0.0,
            j if j == n + 1 => lift,
            j => state[j],
        };
        let vel = |j: usize| match j {
            0 => 0.0,
            j if j == n + 1 => state[d],
            j => state[d + j],
        };
        let seg_force = |j: usize| {
            self.spring.force(seg * (pos(j + 1) - pos(j)))
                + self.segment_damping * (vel(j + 1) - vel(j))
        };
        let mut below = seg_force(0);
        let scale = KILO / self.node_mass;
        for i in 1..=n {
            let above = seg_force(i);
            out[d + i] = (above - below) * scale + g;
            below = above;
        }
    }

    /// Total mechanical energy of `state` with the excitation held at `xk` (mm), N·mm:
    /// kinetic, spring chain, train, seat and gravity. Without damping and with the excitation
    /// at rest it is conserved.
    pub fn energy(&self, state: &[f64], xk: f64) -> f64 {
        let d = self.dofs();
        let n = self.spring_masses;
        let x = state[0];
        let mut e = 0.5 * self.valve_mass * state[d] * state[d] / KILO;
        e -= self.valve_mass * self.gravity_u * x;
        let delta = xk + self.seat_offset - x;
        if delta > 0.0 {
            e += 0.5 * self.train_stiffness * delta * delta;
        }
        if x < 0.0 {
            e += 0.5 * self.seat_stiffness * x * x;
        }
        let seg = (n + 1) as f64;
        let lift = x - self.seat_offset;
        let mut prev = 0.0;
        for &p in state[1..=n].iter().chain(std::iter::once(&lift)) {
            e += self.spring.energy(seg * (p - prev)) / seg;
            prev = p;
        }
        for i in 1..=n {
            e += 0.5 * self.node_mass * state[d + i] * state[d + i] / KILO;
            e -= self.node_mass * self.gravity_u * state[i];
        }
        e
    }
}
