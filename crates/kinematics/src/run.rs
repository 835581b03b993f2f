//! A simulated revolution at one phase, and its summary figures.

use crate::events::{find_events, Event, SEATED_LIFT};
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
    /// Derivatives come from finite differences on the run's periodic grid, taken on each
    /// branch of the lift separately ([`branch_derivatives`]): on the zero-lift arc (lift ≤
    /// [`SEATED_LIFT`]) every derivative is 0; on the lift area central differences (velocity
    /// and acceleration with 5-point stencils, error O(h⁴), jerk with the 4-point stencil,
    /// O(h²)), and next to a seat, where a central stencil would reach across it, one-sided
    /// stencils of the same order over lifted samples only. At 0.1° the truncation error is
    /// below 1e-6 of the peak for the motion laws of docs/conventions.md: Motion laws; rounding adds about
    /// 1e-12 mm / h³ to the jerk.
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
        let (velocity, acceleration, jerk) = branch_derivatives(&lift, h);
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

/// Points of the one-sided stencil for derivative order 1, 2, 3: the central stencils' orders
/// (4, 4, 2) need 5, 6 and 5 points off centre.
const SKEWED_POINTS: [usize; 3] = [5, 6, 5];

/// How many consecutive lifted samples a sample has before and after it, up to 5 (what the
/// widest stencil can use).
fn lifted_reach(seated: &[bool], i: usize) -> (usize, usize) {
    let n = seated.len();
    let count = |step: &dyn Fn(usize) -> usize| {
        let mut k = 0;
        while k < 5 && !seated[step(k + 1)] {
            k += 1;
        }
        k
    };
    (count(&|k| (i + n * 5 - k) % n), count(&|k| (i + k) % n))
}

/// The one-sided stencil for derivative `order` (1..=3) at a lifted sample with `back` and
/// `fwd` lifted neighbours: the offsets' first value (in steps, relative to the sample) and the
/// weights (multiply by lift, divide by hᵒʳᵈᵉʳ). The window holds [`SKEWED_POINTS`] samples,
/// as centred as the branch allows; a branch shorter than that uses all its samples (a lower
/// order), and one with `order` samples or fewer has no such derivative (`None`: taken as 0, the
/// derivative of the highest polynomial its samples fix).
pub(crate) fn skewed_stencil(back: usize, fwd: usize, order: usize) -> Option<(isize, Vec<f64>)> {
    let avail = back + fwd + 1;
    let k = SKEWED_POINTS[order - 1].min(avail);
    if k <= order {
        return None;
    }
    let start = (-((k as isize - 1) / 2))
        .max(-(back as isize))
        .min(fwd as isize - (k as isize - 1));
    let offsets: Vec<f64> = (0..k as isize).map(|j| (start + j) as f64).collect();
    Some((start, fd_weights(0.0, &offsets, order)))
}

/// Finite-difference weights for derivative `order` at `z` from samples at `x` (unit spacing
/// not required), by Fornberg's recursion (Math. Comp. 51, 1988): exact for every polynomial
/// of degree below `x.len()`.
pub(crate) fn fd_weights(z: f64, x: &[f64], order: usize) -> Vec<f64> {
    let n = x.len();
    let mut c = vec![vec![0.0; order + 1]; n];
    c[0][0] = 1.0;
    let (mut c1, mut c4) = (1.0, x[0] - z);
    for i in 1..n {
        let mn = i.min(order);
        let mut c2 = 1.0;
        let c5 = c4;
        c4 = x[i] - z;
        for j in 0..i {
            let c3 = x[i] - x[j];
            c2 *= c3;
            if j == i - 1 {
                for k in (1..=mn).rev() {
                    c[i][k] = c1 * (k as f64 * c[i - 1][k - 1] - c5 * c[i - 1][k]) / c2;
                }
                c[i][0] = -c1 * c5 * c[i - 1][0] / c2;
            }
            for k in (1..=mn).rev() {
                c[j][k] = (c4 * c[j][k] - k as f64 * c[j][k - 1]) / c3;
            }
            c[j][0] = c4 * c[j][0] / c3;
        }
        c1 = c2;
    }
    c.into_iter().map(|row| row[order]).collect()
}

/// Velocity, acceleration and jerk of a periodic lift sampled at step `h` (radians), each
/// branch on its own: a sample with lift ≤ [`SEATED_LIFT`] is on the zero-lift arc, where the
/// lift is identically 0 and so is every derivative; a lifted sample whose central stencil
/// (two samples each side) stays on lifted samples gets the central differences, and one next
/// to a seat gets one-sided differences over lifted samples only. The
/// seat (where the roller crosses from the arc onto the lift area) is a kink of the lift
/// between two smooth branches, so no stencil differences across it.
///
/// # Tolerance
///
/// A derivative of order m from a stencil of order p (velocity and acceleration 4, jerk 2) on
/// a lift whose branch is smooth over the stencil's samples is in error by at most
/// `hᵖ · max|v⁽ᵐ⁺ᵖ⁾| / (m+p)! · Σⱼ |wⱼ|·|xⱼ|ᵐ⁺ᵖ` (weights wⱼ at offsets xⱼ in steps, the
/// maximum over the stencil's span; the Taylor remainder of a stencil exact to degree
/// m+p−1), central or one-sided alike ([`stencil_error_factor`]; the tests check it against a
/// closed form). A branch of fewer samples than the one-sided stencil uses all of them: k
/// samples give p = k − m; with m samples or fewer the derivative is 0.
pub fn branch_derivatives(lift: &[f64], h: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = lift.len();
    let seated: Vec<bool> = lift.iter().map(|&v| v <= SEATED_LIFT).collect();
    let at = |i: isize| lift[i.rem_euclid(n as isize) as usize];
    let mut velocity = Vec::with_capacity(n);
    let mut acceleration = Vec::with_capacity(n);
    let mut jerk = Vec::with_capacity(n);
    for i in 0..n {
        if seated[i] {
            velocity.push(0.0);
            acceleration.push(0.0);
            jerk.push(0.0);
            continue;
        }
        let (back, fwd) = lifted_reach(&seated, i);
        let ii = i as isize;
        if back >= 2 && fwd >= 2 {
            let (m2, m1, z, p1, p2) = (at(ii - 2), at(ii - 1), at(ii), at(ii + 1), at(ii + 2));
            velocity.push((m2 - 8.0 * m1 + 8.0 * p1 - p2) / (12.0 * h));
            acceleration.push((-m2 + 16.0 * m1 - 30.0 * z + 16.0 * p1 - p2) / (12.0 * h * h));
            jerk.push((-m2 + 2.0 * m1 - 2.0 * p1 + p2) / (2.0 * h * h * h));
            continue;
        }
        let derivative = |order: usize| match skewed_stencil(back, fwd, order) {
            None => 0.0,
            Some((start, w)) => {
                let sum: f64 = w
                    .iter()
                    .enumerate()
                    .map(|(j, wj)| wj * at(ii + start + j as isize))
                    .sum();
                sum / h.powi(order as i32)
            }
        };
        velocity.push(derivative(1));
        acceleration.push(derivative(2));
        jerk.push(derivative(3));
    }
    (velocity, acceleration, jerk)
}

/// The factor `Σⱼ |wⱼ|·|xⱼ|^q / q!` of [`branch_derivatives`]'s error bound and the power `q`
/// (= m + p) for the stencil used at a lifted sample with `back` and `fwd` lifted neighbours
/// (at most 5 counted), for derivative `order` m (1..=3): the error is at most
/// `factor · h^(q−m) · max|v⁽q⁾|`. `None` where that derivative is taken as 0.
pub fn stencil_error_factor(back: usize, fwd: usize, order: usize) -> Option<(f64, usize)> {
    let (start, w, q) = if back >= 2 && fwd >= 2 {
        let x = [-2.0, -1.0, 0.0, 1.0, 2.0];
        // The symmetric acceleration stencil is exact to degree 5, one more than its points.
        (-2, fd_weights(0.0, &x, order), [5, 6, 5][order - 1])
    } else {
        let (start, w) = skewed_stencil(back, fwd, order)?;
        let q = w.len();
        (start, w, q)
    };
    let fact: f64 = (1..=q).map(|k| k as f64).product();
    let sum: f64 = w
        .iter()
        .enumerate()
        .map(|(j, wj)| wj.abs() * ((start + j as isize) as f64).abs().powi(q as i32))
        .sum();
    Some((sum / fact, q))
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::events::seat_acceleration;

    /// A closed-form event: lift A·(1 − cos ω(θ − θ₁)) over one period L = 2π/ω from θ₁, 0
    /// elsewhere; it seats at both ends with acceleration A·ω² (a step from 0) and jerk ∓A·ω³.
    struct Cosine {
        a: f64,
        omega: f64,
        start: f64,
    }

    impl Cosine {
        fn lift(&self, theta: f64) -> f64 {
            let x = (theta - self.start).rem_euclid(TAU);
            if x > 0.0 && x < TAU / self.omega {
                self.a * (1.0 - (self.omega * x).cos())
            } else {
                0.0
            }
        }
        /// Derivative `m` (1..=3) on the lifted branch.
        fn derivative(&self, theta: f64, m: usize) -> f64 {
            let p = self.omega * (theta - self.start);
            let w = self.omega.powi(m as i32) * self.a;
            match m {
                1 => w * p.sin(),
                2 => w * p.cos(),
                _ => -w * p.sin(),
            }
        }
        fn sampled(&self, n: usize) -> Vec<f64> {
            (0..n)
                .map(|i| self.lift(i as f64 * TAU / n as f64))
                .collect()
        }
    }

    /// Largest error of each derivative over the lifted samples, and whether every sample is
    /// within its stencil's truncation bound (plus rounding).
    fn errors(c: &Cosine, n: usize) -> ([f64; 3], bool) {
        let h = TAU / n as f64;
        let lift = c.sampled(n);
        let (v, a, j) = branch_derivatives(&lift, h);
        let seated: Vec<bool> = lift.iter().map(|&x| x <= SEATED_LIFT).collect();
        let mut worst = [0.0f64; 3];
        let mut within = true;
        for i in 0..n {
            if seated[i] {
                assert_eq!((v[i], a[i], j[i]), (0.0, 0.0, 0.0), "arc sample {i}");
                continue;
            }
            let (back, fwd) = lifted_reach(&seated, i);
            for (m, got) in [(1, v[i]), (2, a[i]), (3, j[i])] {
                let err = (got - c.derivative(i as f64 * h, m)).abs();
                worst[m - 1] = worst[m - 1].max(err);
                let (factor, q) = stencil_error_factor(back, fwd, m).unwrap();
                let bound = factor * h.powi((q - m) as i32) * c.a * c.omega.powi(q as i32)
                    + 1e-13 * c.a * 64.0 / h.powi(m as i32);
                within &= err <= bound;
            }
        }
        (worst, within)
    }

    #[test]
    fn one_sided_derivatives_meet_their_bound_and_converge_at_the_stencils_order() {
        // 3 mm over 60° (ω = 6 /rad): seat acceleration 108 mm/rad², jerk ±648 mm/rad³. The
        // seats fall at several offsets between samples.
        for offset in [0.0, 0.13, 0.5, 0.77, 0.999] {
            let mut previous: Option<[f64; 3]> = None;
            for n in [720, 1440, 2880] {
                let h = TAU / n as f64;
                let c = Cosine {
                    a: 3.0,
                    omega: 6.0,
                    start: (100.0 + offset) * h,
                };
                let (worst, within) = errors(&c, n);
                assert!(within, "offset {offset}, n {n}: {worst:?}");
                if let Some(p) = previous {
                    // Halving the step: velocity and acceleration O(h⁴) (16×), jerk O(h²) (4×);
                    // a margin for the constants of the skewed stencils changing with the offset.
                    assert!(p[0] / worst[0] > 10.0, "v {offset} {n}: {p:?} {worst:?}");
                    assert!(p[1] / worst[1] > 10.0, "a {offset} {n}: {p:?} {worst:?}");
                    assert!(p[2] / worst[2] > 3.0, "j {offset} {n}: {p:?} {worst:?}");
                }
                previous = Some(worst);
            }
        }
    }

    #[test]
    fn the_seat_overshoot_and_the_jerk_spike_are_gone() {
        // The old central stencil overshot an acceleration step by up to 2/45 of its height
        // and its jerk grew as 1/h at the step. Now no sample exceeds the branch's one-sided
        // extreme (A·ω² at the seat, A·ω³ for the jerk) beyond the truncation bound, at any
        // step or seat offset, and the seat's step is the extrapolated branch value.
        let (peak_acc, peak_jerk) = (3.0 * 36.0, 3.0 * 216.0);
        for n in [720, 3600, 7200] {
            let h = TAU / n as f64;
            for k in 0..20 {
                let offset = k as f64 / 20.0;
                let c = Cosine {
                    a: 3.0,
                    omega: 6.0,
                    start: (50.0 + offset) * h,
                };
                let lift = c.sampled(n);
                let (_, a, j) = branch_derivatives(&lift, h);
                // The 6-point one-sided stencil's bound at the seat, ω⁶ term: a few 1e-4 at 0.5°.
                let acc_bound = 0.02 * h.powi(4) * 3.0 * 6f64.powi(6);
                let jerk_bound = 0.5 * h.powi(2) * 3.0 * 6f64.powi(5) + 1e-9 / h.powi(3);
                let a_max = a.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let j_max = j.iter().map(|x| x.abs()).fold(0.0, f64::max);
                assert!(a_max <= peak_acc + acc_bound, "{n} {offset}: {a_max}");
                assert!(j_max <= peak_jerk + jerk_bound, "{n} {offset}: {j_max}");
                // The sample next to the seat carries the branch's value, not a step average.
                assert!(
                    a_max > peak_acc - peak_jerk * h * 1.01,
                    "{n} {offset}: {a_max}"
                );
                let events = find_events(&lift, &a, &j, 0.3);
                assert_eq!(events.len(), 1);
                for seat in [events[0].seat_acc_open, events[0].seat_acc_close] {
                    let s = seat.unwrap();
                    assert!((s - peak_acc).abs() < 1e-3 * peak_acc, "{n} {offset}: {s}");
                }
            }
        }
        // The old test's step: a closing at unit acceleration seats at 0 (f″ from 1 to 0): on
        // every offset the samples' acceleration is exactly 1 (a parabola), never above.
        for k in 0..100 {
            let e = k as f64 / 100.0;
            let n = 360;
            let h = TAU / n as f64;
            let seat = (200.0 + e) * h;
            let lift: Vec<f64> = (0..n)
                .map(|i| {
                    let x = i as f64 * h;
                    if x > seat - 1.0 && x < seat {
                        0.5 * (x - seat).powi(2)
                    } else {
                        0.0
                    }
                })
                .collect();
            let (_, a, _) = branch_derivatives(&lift, h);
            let near: Vec<f64> = (195..=201).map(|i| a[i]).collect();
            for (i, &x) in near.iter().enumerate() {
                assert!(x == 0.0 || (x - 1.0).abs() < 1e-6, "{e} {i}: {x}");
            }
            let before: Vec<f64> = (0..6).map(|k| lift[200 - k]).collect();
            assert!((seat_acceleration(&before, h) - 1.0).abs() < 1e-6, "{e}");
        }
    }

    #[test]
    fn the_seat_step_converges_to_the_closed_form() {
        let mut previous = None;
        for n in [360, 720, 1440] {
            let h = TAU / n as f64;
            let c = Cosine {
                a: 2.0,
                omega: 5.0,
                start: (30.0 + 0.37) * h,
            };
            let lift = c.sampled(n);
            let (_, a, j) = branch_derivatives(&lift, h);
            let e = find_events(&lift, &a, &j, 0.3)[0];
            let truth = 2.0 * 25.0;
            let err = (e.seat_acc_open.unwrap() - truth)
                .abs()
                .max((e.seat_acc_close.unwrap() - truth).abs());
            assert!(err < 1e-2, "{n}: {err}");
            if let Some(p) = previous {
                assert!(p / err > 6.0, "{n}: {p} → {err}");
            }
            previous = Some(err);
        }
    }

    #[test]
    fn short_branches_use_the_samples_they_have() {
        // A lifted branch of k samples between arc samples: the derivatives are those of the
        // polynomial through its k samples (exact for a polynomial of degree below k), 0 for an
        // order the k samples cannot fix.
        let n = 360;
        let h = TAU / n as f64;
        let p = |x: f64| 1.0 + 0.5 * x + 0.25 * x * x + 0.125 * x * x * x; // x in steps
        for k in 1..=6usize {
            let mut lift = vec![0.0; n];
            for s in 0..k {
                lift[100 + s] = p(s as f64);
            }
            let (v, a, j) = branch_derivatives(&lift, h);
            for s in 0..k {
                let x = s as f64;
                let truth = [
                    (0.5 + 0.5 * x + 0.375 * x * x) / h,
                    (0.5 + 0.75 * x) / (h * h),
                    0.75 / (h * h * h),
                ];
                for (m, got) in [v[100 + s], a[100 + s], j[100 + s]].into_iter().enumerate() {
                    let m = m + 1;
                    if k <= m {
                        assert_eq!(got, 0.0, "k {k} s {s} m {m}");
                    } else if k > 3 {
                        // Degree 3 < k: exact.
                        let rel = (got - truth[m - 1]).abs() / truth[m - 1].abs();
                        assert!(rel < 1e-9, "k {k} s {s} m {m}: {got} vs {}", truth[m - 1]);
                    } else {
                        assert!(got.is_finite() && got != 0.0, "k {k} s {s} m {m}");
                    }
                }
            }
        }
        // Lifted all round: the central stencils everywhere; nothing lifted: zeros.
        let ring: Vec<f64> = (0..n).map(|i| 2.0 + (i as f64 * h).sin()).collect();
        let (v, _, _) = branch_derivatives(&ring, h);
        assert!((v[0] - 1.0).abs() < 1e-8);
        let (v, a, j) = branch_derivatives(&vec![0.0; n], h);
        assert!(v.iter().chain(&a).chain(&j).all(|&x| x == 0.0));
    }
}
