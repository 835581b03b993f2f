//! The events of a run: the intervals of one revolution where the valve lift exceeds the
//! threshold, separated by closed intervals, each with its own figures.
//!
//! Conventions: cam angles in degrees of this shaft in its own sense, in `[0°, 360°)`; an event
//! may wrap through 0° (its closing angle is then smaller than its opening angle); durations in
//! crank degrees (2 × cam degrees). No duration spans a closed interval.

/// Lift below which a sample counts as seated when an event's flanks are traced down from the
/// threshold to zero lift, mm (the forward solve puts the roller on the zero-lift arc exactly,
/// lift 0; 1e-9 mm absorbs rounding in the lift of a roller just past the transition).
pub const SEATED_LIFT: f64 = 1e-9;

/// One valve event: a maximal interval of the revolution with lift above the threshold.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Event {
    /// Cam angle where the lift rises through the threshold, degrees in `[0, 360)`, linear
    /// interpolation between the two samples that bracket it (as the duration of
    /// [`crate::Summary`]). For an event that never closes ([`Event::closes`] false): 0.
    pub opening_deg: f64,
    /// Cam angle where the lift falls through the threshold, degrees in `[0, 360)`; smaller
    /// than `opening_deg` when the event wraps through 0°. For an event that never closes: 360.
    pub closing_deg: f64,
    /// Duration above the threshold, crank degrees: `2·((closing − opening) mod 360°)`.
    pub duration_degca: f64,
    /// Largest lift of the event, mm (the largest sample).
    pub max_lift: f64,
    /// Cam angle of that sample, degrees.
    pub max_lift_at_deg: f64,
    /// Largest acceleration over the event's whole lifted interval — from the sample where the
    /// lift leaves zero (≤ [`SEATED_LIFT`]) before the opening to the one where it is back at
    /// zero after the closing (or to the neighbouring event's above-threshold samples, when the
    /// lift does not return to zero between them) — mm/rad². The flanks below the threshold
    /// belong to the event: that is where the valve seats.
    pub acc_max: f64,
    /// Smallest (most negative) acceleration over the same interval, mm/rad².
    pub acc_min: f64,
    /// Largest |jerk| over the same interval, mm/rad³.
    pub jerk_max: f64,
    /// Cam angles (degrees) of the first and last samples of that lifted interval.
    pub lifted_deg: (f64, f64),
    /// The acceleration step at lift-off, mm/rad²: the lifted branch's acceleration
    /// extrapolated to the seat before the event ([`seat_acceleration`]). The valve leaves the
    /// zero-lift arc there, so its acceleration steps from 0 to this value. `None` when the
    /// lifted interval does not start on the zero-lift arc (a neighbouring event without a
    /// seat between) or has fewer than 3 samples.
    pub seat_acc_open: Option<f64>,
    /// The acceleration step at seating, mm/rad²: the lifted branch's acceleration
    /// extrapolated to the seat after the event (the closing acceleration the valve lands
    /// with); `None` as for [`Event::seat_acc_open`].
    pub seat_acc_close: Option<f64>,
    /// False when the lift never falls to the threshold over the revolution (one event, no
    /// opening or closing).
    pub closes: bool,
}

impl Event {
    /// Whether cam angle `deg` (any value; taken mod 360°) lies within the event's
    /// above-threshold interval.
    pub fn contains_deg(&self, deg: f64) -> bool {
        if !self.closes {
            return true;
        }
        let len = (self.closing_deg - self.opening_deg).rem_euclid(360.0);
        (deg - self.opening_deg).rem_euclid(360.0) <= len
    }

    /// Cam angle of the middle of the event, degrees in `[0, 360)`.
    pub fn middle_deg(&self) -> f64 {
        let len = (self.closing_deg - self.opening_deg).rem_euclid(360.0);
        (self.opening_deg + 0.5 * len).rem_euclid(360.0)
    }
}

/// The events of one revolution sampled at `n` equal steps (`lift[i]` at cam angle
/// `i·360°/n`), ordered by opening angle from 0°; an event that wraps through 0° comes last.
///
/// `acc` and `jerk` are the run's derivatives on the same grid.
pub fn find_events(lift: &[f64], acc: &[f64], jerk: &[f64], threshold: f64) -> Vec<Event> {
    let n = lift.len();
    if n == 0 {
        return Vec::new();
    }
    let h_deg = 360.0 / n as f64;
    let above = |i: usize| lift[i % n] > threshold;
    let Some(closed) = (0..n).find(|&i| !above(i)) else {
        // Open all round: one event with no crossings.
        let (i_max, max_lift) = argmax(lift.iter().copied());
        let ext = extremes(acc, jerk, 0, n);
        return vec![Event {
            opening_deg: 0.0,
            closing_deg: 360.0,
            duration_degca: 720.0,
            max_lift,
            max_lift_at_deg: i_max as f64 * h_deg,
            acc_max: ext.0,
            acc_min: ext.1,
            jerk_max: ext.2,
            lifted_deg: (0.0, 360.0 - h_deg),
            seat_acc_open: None,
            seat_acc_close: None,
            closes: false,
        }];
    };
    // Walk one revolution from a closed sample: every run of samples above the threshold is an
    // event, bracketed by closed samples on both sides. Indices are unwrapped and start one
    // revolution up, so that the flank walk below may step back across 0 without underflow.
    let start = closed + n;
    let mut runs: Vec<(usize, usize)> = Vec::new(); // (first, last) above, unwrapped
    let mut k = start + 1;
    while k <= start + n {
        if above(k) {
            let first = k;
            while above(k + 1) {
                k += 1;
            }
            runs.push((first, k));
        }
        k += 1;
    }
    let cross = |a: usize, b: usize| {
        // Linear crossing of the threshold between samples a and b = a + 1.
        let (va, vb) = (lift[a % n], lift[b % n]);
        (a as f64 + (threshold - va) / (vb - va)) * h_deg
    };
    let mut events: Vec<Event> = Vec::with_capacity(runs.len());
    let r = runs.len();
    for (j, &(first, last)) in runs.iter().enumerate() {
        let opening = cross(first - 1, first);
        let closing = cross(last, last + 1);
        // The lifted interval: down each flank until seated, but not into a neighbour's
        // above-threshold samples (the previous run of the first event is the last run, one
        // revolution earlier; the next run of the last event is the first, one later).
        let lower = if j > 0 {
            runs[j - 1].1 + 1
        } else {
            runs[r - 1].1 + 1 - n
        };
        let upper = if j + 1 < r {
            runs[j + 1].0 - 1
        } else {
            runs[0].0 + n - 1
        };
        let mut lo = first;
        while lo > lower && lift[(lo - 1) % n] > SEATED_LIFT {
            lo -= 1;
        }
        let mut hi = last;
        while hi < upper && lift[(hi + 1) % n] > SEATED_LIFT {
            hi += 1;
        }
        let (i_max, max_lift) = argmax((first..=last).map(|i| lift[i % n]));
        let ext = extremes_periodic(acc, jerk, lo, hi);
        let h = std::f64::consts::TAU / n as f64;
        let points = (hi - lo + 1).min(6);
        let seat_acc_open = (lift[(lo - 1) % n] <= SEATED_LIFT && points >= 3).then(|| {
            let v: Vec<f64> = (0..points).map(|k| lift[(lo + k) % n]).collect();
            seat_acceleration(&v, h)
        });
        let seat_acc_close = (lift[(hi + 1) % n] <= SEATED_LIFT && points >= 3).then(|| {
            let v: Vec<f64> = (0..points).map(|k| lift[(hi - k) % n]).collect();
            seat_acceleration(&v, h)
        });
        events.push(Event {
            opening_deg: opening.rem_euclid(360.0),
            closing_deg: closing.rem_euclid(360.0),
            duration_degca: 2.0 * (closing - opening),
            max_lift,
            max_lift_at_deg: (((first + i_max) % n) as f64) * h_deg,
            acc_max: ext.0,
            acc_min: ext.1,
            jerk_max: ext.2,
            lifted_deg: ((lo % n) as f64 * h_deg, (hi % n) as f64 * h_deg),
            seat_acc_open,
            seat_acc_close,
            closes: true,
        });
    }
    events.sort_by(|a, b| {
        let key = |e: &Event| (e.closing_deg < e.opening_deg, e.opening_deg);
        key(a)
            .partial_cmp(&key(b))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    events
}

/// The events in the order every table and JSON lists them: the main event (the largest
/// maximum lift; the first of equal ones) first, then the others in cam-angle order from the
/// main event's opening. Numbered from 1 by their position here: event 1 is the main event.
pub fn from_main(events: &[Event]) -> Vec<Event> {
    let Some(main) = events
        .iter()
        .enumerate()
        .max_by(|(i, a), (j, b)| a.max_lift.total_cmp(&b.max_lift).then(j.cmp(i)))
        .map(|(i, _)| i)
    else {
        return Vec::new();
    };
    let origin = events[main].opening_deg;
    let mut rest: Vec<Event> = events
        .iter()
        .enumerate()
        .filter(|&(i, _)| i != main)
        .map(|(_, e)| *e)
        .collect();
    rest.sort_by(|a, b| {
        (a.opening_deg - origin)
            .rem_euclid(360.0)
            .total_cmp(&(b.opening_deg - origin).rem_euclid(360.0))
    });
    let mut out = vec![events[main]];
    out.extend(rest);
    out
}

/// Cam angles (degrees in `[0, 360)`) where event `e` of a run sampled as `lift` (`lift[i]`
/// at `i·360°/n`) rises through `at` mm and falls back through it: searched outward from the
/// event's maximum, within its lifted interval and one sample beyond, crossings interpolated
/// linearly between the two samples that bracket them (as the threshold crossings). `None`
/// for an event that never closes, never exceeds `at`, or stays above it to the ends of its
/// lifted interval (`at` below the lift between two events that do not seat).
///
/// # Tolerance
///
/// Linear interpolation on the run's grid: the error in angle is at most
/// `h²·|v″|/(8·|v′|)` at the crossing (h the cam step), as for the threshold crossings.
pub fn event_crossings(lift: &[f64], e: &Event, at: f64) -> Option<(f64, f64)> {
    let n = lift.len();
    if n == 0 || !e.closes || e.max_lift <= at {
        return None;
    }
    let h = 360.0 / n as f64;
    let idx = |deg: f64| ((deg / h).round() as usize) % n;
    // Unwrapped indices one revolution up, so that the walk may step back across 0.
    let lo = idx(e.lifted_deg.0) + n;
    let hi = lo + (idx(e.lifted_deg.1) + n - (lo - n)) % n;
    let top = lo + (idx(e.max_lift_at_deg) + n - (lo - n)) % n;
    let v = |i: usize| lift[i % n];
    if v(top) <= at {
        return None;
    }
    let mut a = top;
    while a > lo && v(a - 1) > at {
        a -= 1;
    }
    let mut b = top;
    while b < hi && v(b + 1) > at {
        b += 1;
    }
    if v(a - 1) > at || v(b + 1) > at {
        return None;
    }
    let cross = |i: usize| (i as f64 + (at - v(i)) / (v(i + 1) - v(i))) * h;
    Some((cross(a - 1).rem_euclid(360.0), cross(b).rem_euclid(360.0)))
}

/// The acceleration of a lifted branch at its seat, mm/rad², from the branch's samples
/// `v[k]` at `k` steps of `h` radians from the seat side (`v[0]` the lifted sample next to the
/// zero-lift arc; up to 6 used): the interpolating polynomial through them, its second
/// derivative at the seat. The seat is where the roller meets the arc tangentially, so where
/// the polynomial's slope vanishes between the arc sample (−1 step) and `v[0]`; where the slope
/// has no sign change there (an acceleration that is itself 0 at the seat, a seating ramp),
/// where the polynomial is nearest to zero lift on that interval (65 points).
///
/// # Tolerance
///
/// The polynomial through k samples of a smooth branch matches its second derivative within
/// O(h^(k−2)) over the span including one step of extrapolation; the seat's location error
/// adds |v‴|·δ for a location error δ (≤ h/128 when the slope has no sign change). The tests
/// check both against a closed form.
pub fn seat_acceleration(v: &[f64], h: f64) -> f64 {
    let k = v.len().min(6);
    let x: Vec<f64> = (0..k).map(|j| j as f64).collect();
    let eval = |z: f64, order: usize| {
        crate::run::fd_weights(z, &x, order)
            .iter()
            .zip(v)
            .map(|(w, vj)| w * vj)
            .sum::<f64>()
    };
    let (mut a, mut b) = (-1.0, 0.0);
    let (fa, fb) = (eval(a, 1), eval(b, 1));
    let seat = if fa.signum() != fb.signum() && fa != 0.0 && fb != 0.0 {
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            let fm = eval(m, 1);
            if fm == 0.0 {
                (a, b) = (m, m);
                break;
            }
            if fm.signum() == fa.signum() {
                a = m;
            } else {
                b = m;
            }
        }
        0.5 * (a + b)
    } else {
        (0..=64)
            .map(|j| -1.0 + j as f64 / 64.0)
            .min_by(|p, q| eval(*p, 0).abs().total_cmp(&eval(*q, 0).abs()))
            .unwrap_or(0.0)
    };
    eval(seat, 2) / (h * h)
}

/// Index and value of the largest element.
fn argmax(values: impl Iterator<Item = f64>) -> (usize, f64) {
    values
        .enumerate()
        .fold((0, f64::NEG_INFINITY), |best, (i, v)| {
            if v > best.1 {
                (i, v)
            } else {
                best
            }
        })
}

/// (max acc, min acc, max |jerk|) over `[from, to)`.
fn extremes(acc: &[f64], jerk: &[f64], from: usize, to: usize) -> (f64, f64, f64) {
    extremes_periodic(acc, jerk, from, to - 1)
}

/// (max acc, min acc, max |jerk|) over the unwrapped index range `lo..=hi` (periodic).
fn extremes_periodic(acc: &[f64], jerk: &[f64], lo: usize, hi: usize) -> (f64, f64, f64) {
    let n = acc.len();
    let mut e = (f64::NEG_INFINITY, f64::INFINITY, 0.0f64);
    for i in lo..=hi {
        let (a, j) = (acc[i % n], jerk[i % n]);
        e = (e.0.max(a), e.1.min(a), e.2.max(j.abs()));
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bump of lift `h` between cam angles `a` and `b` (degrees, may wrap), `sin²` shaped.
    fn bump(deg: f64, a: f64, b: f64, h: f64) -> f64 {
        let len = (b - a).rem_euclid(360.0);
        let x = (deg - a).rem_euclid(360.0);
        if x < len {
            h * (std::f64::consts::PI * x / len).sin().powi(2)
        } else {
            0.0
        }
    }

    fn sampled(f: impl Fn(f64) -> f64, n: usize) -> Vec<f64> {
        (0..n).map(|i| f(i as f64 * 360.0 / n as f64)).collect()
    }

    #[test]
    fn two_events_one_wrapping_are_separated_by_their_closed_gaps() {
        let n = 3600;
        // Main event 300°..100° (wraps through 0°), 8 mm; second event 180°..240°, 2 mm.
        let lift = sampled(
            |d| bump(d, 300.0, 100.0, 8.0) + bump(d, 180.0, 240.0, 2.0),
            n,
        );
        let zeros = vec![0.0; n];
        let ev = find_events(&lift, &zeros, &zeros, 0.3);
        assert_eq!(ev.len(), 2, "{ev:?}");
        let (second, main) = (ev[0], ev[1]);
        // Threshold crossings of h sin²(π x/len): x = len/π · asin(√(t/h)).
        let x = |len: f64, h: f64| len / std::f64::consts::PI * (0.3f64 / h).sqrt().asin();
        let (xm, xs) = (x(160.0, 8.0), x(60.0, 2.0));
        assert!((main.opening_deg - (300.0 + xm)).abs() < 2e-3, "{main:?}");
        assert!((main.closing_deg - (100.0 - xm)).abs() < 2e-3, "{main:?}");
        assert!((main.duration_degca - 2.0 * (160.0 - 2.0 * xm)).abs() < 4e-3);
        assert!((main.max_lift - 8.0).abs() < 1e-12 && (main.max_lift_at_deg - 20.0).abs() < 1e-9);
        assert!(
            (second.opening_deg - (180.0 + xs)).abs() < 2e-3,
            "{second:?}"
        );
        assert!((second.duration_degca - 2.0 * (60.0 - 2.0 * xs)).abs() < 4e-3);
        assert!((second.max_lift - 2.0).abs() < 1e-12);
        // The lifted intervals reach down to zero lift and stop there.
        assert!(
            (main.lifted_deg.0 - 300.1).abs() < 1e-9 && (main.lifted_deg.1 - 99.9).abs() < 1e-9
        );
        assert!((second.lifted_deg.0 - 180.1).abs() < 1e-9);
        // Together the durations are far less than the span from the main opening to the
        // second closing a single-event summary reports.
        assert!(main.duration_degca + second.duration_degca < 2.0 * 220.0);
        assert!(main.contains_deg(10.0) && !main.contains_deg(150.0) && second.contains_deg(210.0));
    }

    #[test]
    fn acceleration_extremes_stay_within_each_event() {
        let n = 720;
        let lift = sampled(
            |d| bump(d, 10.0, 100.0, 8.0) + bump(d, 200.0, 250.0, 2.0),
            n,
        );
        // A marker acceleration: +5 inside the second event's lifted samples, −7 in the main
        // event's, 99 in the closed gap (must not show up in either).
        let acc: Vec<f64> = lift
            .iter()
            .enumerate()
            .map(|(i, &v)| {
                let d = i as f64 * 0.5;
                if v <= 0.0 {
                    99.0
                } else if d > 150.0 {
                    5.0
                } else {
                    -7.0
                }
            })
            .collect();
        let ev = find_events(&lift, &acc, &vec![0.0; n], 0.3);
        assert_eq!(ev.len(), 2);
        assert_eq!((ev[0].acc_max, ev[0].acc_min), (-7.0, -7.0));
        assert_eq!((ev[1].acc_max, ev[1].acc_min), (5.0, 5.0));
    }

    #[test]
    fn the_main_event_comes_first_then_cam_angle_order_from_its_opening() {
        let n = 3600;
        // Main 8 mm at 300°..100° (wraps), small events at 120°..150° and 180°..240°.
        let lift = sampled(
            |d| {
                bump(d, 300.0, 100.0, 8.0) + bump(d, 180.0, 240.0, 2.0) + bump(d, 120.0, 150.0, 1.0)
            },
            n,
        );
        let zeros = vec![0.0; n];
        let ev = from_main(&find_events(&lift, &zeros, &zeros, 0.3));
        let maxima: Vec<f64> = ev
            .iter()
            .map(|e| (e.max_lift * 1e6).round() / 1e6)
            .collect();
        assert_eq!(maxima, vec![8.0, 1.0, 2.0], "{ev:?}");
        assert!(from_main(&[]).is_empty());
    }

    #[test]
    fn crossings_at_another_lift_match_the_closed_form() {
        let n = 3600;
        // Main 8 mm at 300°..100° (wraps through 0°): crossings of h·sin²(π x/len) at 1 mm and
        // at 0.1 mm, below the threshold.
        let lift = sampled(|d| bump(d, 300.0, 100.0, 8.0), n);
        let zeros = vec![0.0; n];
        let ev = find_events(&lift, &zeros, &zeros, 0.3);
        let x = |at: f64| 160.0 / std::f64::consts::PI * (at / 8.0f64).sqrt().asin();
        for at in [1.0, 0.1, 7.9] {
            let (o, c) = event_crossings(&lift, &ev[0], at).unwrap();
            // Linear interpolation on a 0.1° grid: well within 1e-3° here (|v″|/|v′| small).
            assert!(
                (o - (300.0 + x(at)).rem_euclid(360.0)).abs() < 2e-3,
                "{at}: {o}"
            );
            assert!(
                (c - (100.0 - x(at)).rem_euclid(360.0)).abs() < 2e-3,
                "{at}: {c}"
            );
        }
        assert!(event_crossings(&lift, &ev[0], 8.5).is_none());
        // At the threshold the crossings are the event's own.
        let (o, c) = event_crossings(&lift, &ev[0], 0.3).unwrap();
        assert!((o - ev[0].opening_deg).abs() < 1e-9 && (c - ev[0].closing_deg).abs() < 1e-9);
    }

    #[test]
    fn never_closing_and_never_opening() {
        let n = 360;
        let ev = find_events(&vec![1.0; n], &vec![0.0; n], &vec![0.0; n], 0.3);
        assert_eq!(ev.len(), 1);
        assert!(!ev[0].closes && ev[0].duration_degca == 720.0);
        assert!(find_events(&vec![0.1; n], &vec![0.0; n], &vec![0.0; n], 0.3).is_empty());
    }
}
