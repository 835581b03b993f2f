//! RK4 in time with the one-sided contacts' changes located: each step runs with the contacts
//! held (a smooth right-hand side), and a step whose end finds a contact on the other side of
//! its switching function is cut at the root of that function and continued with the contact
//! changed. Between contact changes the model is smooth, so RK4 keeps its fourth order; at a
//! change the step ends on it, so the force jump of a damper engaging with the valve moving
//! falls on a step boundary, not inside a step.

use super::model::{Contacts, Excitation, Model};

/// Most contact changes located within one step; beyond it (a contact grazing to and fro
/// within a step) the step ends with the contacts its end state asks for.
const MAX_EVENTS: usize = 8;

/// A contact change whose switching function at the step's end is below this (N) is taken at
/// the end of the step, not located: the valve resting on the base circle moves the train
/// contact to and fro by 10⁻¹² mm, and the force mismatch of not locating that is below
/// 10⁻⁶ N over one step.
const EVENT_FORCE: f64 = 1e-6;

/// Relative width (of the step) to which a contact change is located.
const EVENT_WIDTH: f64 = 1e-10;

/// Most root iterations per contact change (the Illinois method converges superlinearly; the
/// bound only caps work on a pathological switching function).
const EVENT_ITERATIONS: usize = 60;

/// A located contact change.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Event {
    /// Cam angle, radians.
    pub theta: f64,
    /// Which contact changed: 0 the train, 1 the seat.
    pub contact: usize,
    /// Whether it closed (began to push).
    pub closed: bool,
    /// Valve position at the change, mm.
    pub x: f64,
    /// Valve velocity at the change, mm/s.
    pub v: f64,
}

/// The RK4 stepper of one model, excitation and speed.
pub struct Stepper<'a> {
    pub model: &'a Model,
    pub exc: &'a Excitation,
    pub omega: f64,
    k: [Vec<f64>; 4],
    tmp: Vec<f64>,
    end: Vec<f64>,
    probe: Vec<f64>,
}

impl<'a> Stepper<'a> {
    /// A stepper for `model` driven by `exc` at `omega` rad/s.
    pub fn new(model: &'a Model, exc: &'a Excitation, omega: f64) -> Stepper<'a> {
        let n = 2 * model.dofs();
        Stepper {
            model,
            exc,
            omega,
            k: std::array::from_fn(|_| vec![0.0; n]),
            tmp: vec![0.0; n],
            end: vec![0.0; n],
            probe: vec![0.0; n],
        }
    }

    /// The excitation lift (mm) and speed (mm/s) at `theta`.
    #[inline]
    pub fn excitation(&self, theta: f64) -> (f64, f64) {
        let (x, d1, _) = self.exc.at(theta);
        (x, d1 * self.omega)
    }

    /// Which contacts push at `state` at cam angle `theta`.
    pub fn contacts(&self, state: &[f64], theta: f64) -> Contacts {
        let (x, v) = self.excitation(theta);
        self.model.contacts(state, x, v)
    }

    /// One classical RK4 step of `dt` seconds from `theta` with the contacts held.
    #[inline]
    fn rk4(
        model: &Model,
        bufs: (&mut [Vec<f64>; 4], &mut [f64]),
        e: [(f64, f64); 3],
        dt: f64,
        c: Contacts,
        from: &[f64],
        to: &mut [f64],
    ) {
        let (k, tmp) = bufs;
        let [e0, em, e1] = e;
        model.derivative_in(from, e0.0, e0.1, c, &mut k[0]);
        for (t, (s, d)) in tmp.iter_mut().zip(from.iter().zip(&k[0])) {
            *t = s + 0.5 * dt * d;
        }
        model.derivative_in(tmp, em.0, em.1, c, &mut k[1]);
        for (t, (s, d)) in tmp.iter_mut().zip(from.iter().zip(&k[1])) {
            *t = s + 0.5 * dt * d;
        }
        model.derivative_in(tmp, em.0, em.1, c, &mut k[2]);
        for (t, (s, d)) in tmp.iter_mut().zip(from.iter().zip(&k[2])) {
            *t = s + dt * d;
        }
        model.derivative_in(tmp, e1.0, e1.1, c, &mut k[3]);
        let [k0, k1, k2, k3] = &*k;
        for (i, t) in to.iter_mut().enumerate() {
            *t = from[i] + dt / 6.0 * (k0[i] + 2.0 * k1[i] + 2.0 * k2[i] + k3[i]);
        }
    }

    /// RK4 over `dt` from `theta` with `c` held, from `from` into `self.probe` (or
    /// `self.end` with `into_end`); returns the excitation at the end.
    fn trial(
        &mut self,
        theta: f64,
        dt: f64,
        c: Contacts,
        from: &[f64],
        e0: (f64, f64),
        into_end: bool,
    ) -> (f64, f64) {
        let dth = dt * self.omega;
        let em = self.excitation(theta + 0.5 * dth);
        let e1 = self.excitation(theta + dth);
        let to = if into_end {
            &mut self.end
        } else {
            &mut self.probe
        };
        Self::rk4(
            self.model,
            (&mut self.k, &mut self.tmp),
            [e0, em, e1],
            dt,
            c,
            from,
            to,
        );
        e1
    }

    /// Advances `state` with contacts `c` by `dt` seconds from cam angle `theta`, locating
    /// every contact change on the way (each reported to `on_event`); `e0` is the excitation
    /// at `theta`. Returns the excitation at the end.
    pub fn advance(
        &mut self,
        theta: f64,
        dt: f64,
        state: &mut [f64],
        c: &mut Contacts,
        mut e0: (f64, f64),
        mut on_event: impl FnMut(Event),
    ) -> (f64, f64) {
        let mut done = 0.0;
        for events in 0.. {
            let rest = dt - done;
            let th0 = theta + done * self.omega;
            let e1 = self.trial(th0, rest, *c, state, e0, true);
            let h = self.model.switching(&self.end, e1.0, e1.1);
            let want = Contacts {
                train: h[0] > 0.0,
                seat: h[1] > 0.0,
            };
            let changed = [want.train != c.train, want.seat != c.seat];
            let located = changed
                .iter()
                .zip(h)
                .any(|(&ch, hv)| ch && hv.abs() > EVENT_FORCE);
            if !located || events >= MAX_EVENTS {
                for (k, &ch) in changed.iter().enumerate() {
                    if ch {
                        let (x, v) = (self.end[0], self.end[self.model.dofs()]);
                        on_event(Event {
                            theta: th0 + rest * self.omega,
                            contact: k,
                            closed: if k == 0 { want.train } else { want.seat },
                            x,
                            v,
                        });
                    }
                }
                state.copy_from_slice(&self.end);
                *c = want;
                return e1;
            }
            // The earliest root among the contacts that changed.
            let h0 = self.model.switching(state, e0.0, e0.1);
            let mut first: Option<(f64, usize)> = None;
            for k in 0..2 {
                if !changed[k] || h[k].abs() <= EVENT_FORCE {
                    continue;
                }
                let tau = self.locate(th0, rest, *c, state, e0, k, h0[k], h[k]);
                if first.is_none_or(|(t, _)| tau < t) {
                    first = Some((tau, k));
                }
            }
            let Some((tau, k)) = first else {
                unreachable!("a located change has a contact")
            };
            e0 = self.trial(th0, tau * rest, *c, state, e0, true);
            state.copy_from_slice(&self.end);
            if k == 0 {
                c.train = !c.train;
            } else {
                c.seat = !c.seat;
            }
            on_event(Event {
                theta: th0 + tau * rest * self.omega,
                contact: k,
                closed: if k == 0 { c.train } else { c.seat },
                x: state[0],
                v: state[self.model.dofs()],
            });
            done += tau * rest;
        }
        e0
    }

    /// The fraction τ of the step `rest` at which contact `k`'s switching function, held in
    /// `c` from `state`, crosses zero: Illinois (a regula falsi that halves the stale end's
    /// value) on `[0, 1]`, where it goes from `h0` to `h1`. A start on the wrong side
    /// (a contact just changed and grazing back) gives 0.
    #[allow(clippy::too_many_arguments)]
    fn locate(
        &mut self,
        theta: f64,
        rest: f64,
        c: Contacts,
        state: &[f64],
        e0: (f64, f64),
        k: usize,
        h0: f64,
        h1: f64,
    ) -> f64 {
        if (h0 > 0.0) == (h1 > 0.0) {
            return 0.0;
        }
        let (mut a, mut fa, mut b, mut fb) = (0.0, h0, 1.0, h1);
        let mut side = 0i8;
        for _ in 0..EVENT_ITERATIONS {
            if b - a <= EVENT_WIDTH {
                break;
            }
            let mut t = (a * fb - b * fa) / (fb - fa);
            if !(t > a && t < b) {
                t = 0.5 * (a + b);
            }
            let e = self.trial(theta, t * rest, c, state, e0, false);
            let ft = self.model.switching(&self.probe, e.0, e.1)[k];
            if ft.abs() <= EVENT_FORCE * 1e-3 {
                return t;
            }
            if (ft > 0.0) == (fb > 0.0) {
                b = t;
                fb = ft;
                if side == 1 {
                    fa *= 0.5;
                }
                side = 1;
            } else {
                a = t;
                fa = ft;
                if side == -1 {
                    fb *= 0.5;
                }
                side = -1;
            }
        }
        // The end on the far side: the contact has changed by the end of the cut step.
        b
    }
}
