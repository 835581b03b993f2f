//! Engine timing: where this camshaft sits in the four-stroke cycle.
//!
//! Conventions: the crank turns twice per cam revolution in the sense the cam angle counts
//! (crank angle = 2 × cam angle, docs/conventions.md). Crank angles here are **relative to the
//! gas-exchange TDC** (the TDC between the exhaust and the intake stroke), in degCA, positive
//! after TDC (ATDC), wrapped to `[−360, 360)`:
//!
//! | crank angle | stroke |
//! |---|---|
//! | `[−360, −180)` | power (expansion) |
//! | `[−180, 0)` | exhaust |
//! | `[0, 180)` | intake |
//! | `[180, 360)` | compression |
//!
//! So firing TDC is ±360 degCA and an exhaust main event typically opens near −180 (BDC) and
//! closes just after 0; a second exhaust event in the intake stroke lies in `[0, 180)`.

use crate::events::Event;

/// Which valve this camshaft drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// An intake valve: its own stroke is the intake stroke.
    Intake,
    /// An exhaust valve: its own stroke is the exhaust stroke.
    Exhaust,
}

/// A stroke of the four-stroke cycle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stroke {
    /// `[−360, −180)` degCA from gas-exchange TDC.
    Power,
    /// `[−180, 0)`.
    Exhaust,
    /// `[0, 180)`.
    Intake,
    /// `[180, 360)`.
    Compression,
}

/// The engine timing of this camshaft.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EngineTiming {
    /// Cam angle of this shaft (degrees, in its own sense from its own zero) at gas-exchange
    /// TDC.
    pub tdc_cam_deg: f64,
    /// The valve's opening/closing convention: the lift (mm) at which
    /// [`EngineTiming::timing_crank_deg`] quotes the opening and closing (e.g. 1 mm, or the
    /// 0.1 mm a timing diagram uses); `None`: at the run's threshold, as the event itself.
    pub timing_lift: Option<f64>,
    /// The valve this shaft drives.
    pub side: Side,
}

impl EngineTiming {
    /// Crank angle relative to gas-exchange TDC of cam angle `cam_deg` (degrees), degCA in
    /// `[−360, 360)`, positive after TDC: `2·(θ − θ_TDC)` wrapped.
    pub fn crank_deg(&self, cam_deg: f64) -> f64 {
        (2.0 * (cam_deg - self.tdc_cam_deg) + 360.0).rem_euclid(720.0) - 360.0
    }

    /// Cam angle (degrees in `[0, 360)`) of a crank angle relative to gas-exchange TDC (degCA).
    pub fn cam_deg(&self, crank_deg: f64) -> f64 {
        (self.tdc_cam_deg + 0.5 * crank_deg).rem_euclid(360.0)
    }

    /// The stroke a cam angle falls in.
    pub fn stroke(&self, cam_deg: f64) -> Stroke {
        match self.crank_deg(cam_deg) {
            c if c < -180.0 => Stroke::Power,
            c if c < 0.0 => Stroke::Exhaust,
            c if c < 180.0 => Stroke::Intake,
            _ => Stroke::Compression,
        }
    }

    /// Opening and closing of an event (at its threshold) as crank angles relative to
    /// gas-exchange TDC, degCA; the closing is the opening plus the duration, so it may exceed
    /// 360 for an event that wraps past firing TDC.
    pub fn event_crank_deg(&self, e: &Event) -> (f64, f64) {
        let open = self.crank_deg(e.opening_deg);
        (open, open + e.duration_degca)
    }

    /// Opening and closing of an event as crank angles from gas-exchange TDC (degCA) at the
    /// timing lift ([`EngineTiming::timing_lift`]; without it at the threshold, as
    /// [`EngineTiming::event_crank_deg`]); `lift` is the run's lift on its grid. `None` when the
    /// event does not reach the timing lift or does not fall back through it within its
    /// lifted interval ([`crate::events::event_crossings`]).
    pub fn timing_crank_deg(&self, lift: &[f64], e: &Event) -> Option<(f64, f64)> {
        match self.timing_lift {
            None => Some(self.event_crank_deg(e)),
            Some(at) => {
                let (open, close) = crate::events::event_crossings(lift, e, at)?;
                let o = self.crank_deg(open);
                Some((o, o + 2.0 * (close - open).rem_euclid(360.0)))
            }
        }
    }

    /// Whether the whole above-threshold interval of `e` lies within `stroke`.
    pub fn event_within(&self, e: &Event, stroke: Stroke) -> bool {
        let (lo, hi) = match stroke {
            Stroke::Power => (-360.0, -180.0),
            Stroke::Exhaust => (-180.0, 0.0),
            Stroke::Intake => (0.0, 180.0),
            Stroke::Compression => (180.0, 360.0),
        };
        let (open, close) = self.event_crank_deg(e);
        e.closes && open >= lo && close <= hi
    }

    /// Whether the event lies within the intake stroke (e.g. a second exhaust event that
    /// re-opens the exhaust valve while the piston draws in: internal exhaust gas
    /// recirculation).
    pub fn in_intake_stroke(&self, e: &Event) -> bool {
        self.event_within(e, Stroke::Intake)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn event(open: f64, close: f64) -> Event {
        Event {
            opening_deg: open,
            closing_deg: close,
            duration_degca: 2.0 * (close - open).rem_euclid(360.0),
            max_lift: 1.0,
            max_lift_at_deg: open,
            acc_max: 0.0,
            acc_min: 0.0,
            jerk_max: 0.0,
            lifted_deg: (open, close),
            seat_acc_open: None,
            seat_acc_close: None,
            closes: true,
        }
    }

    #[test]
    fn crank_and_cam_angles_round_trip() {
        for tdc in [-725.0, -90.0, 0.0, 37.3, 130.0, 359.9, 3600.0] {
            let t = EngineTiming {
                tdc_cam_deg: tdc,
                timing_lift: None,
                side: Side::Intake,
            };
            for k in 0..3600 {
                let cam = k as f64 * 0.1;
                let c = t.crank_deg(cam);
                assert!((-360.0..360.0).contains(&c), "{tdc} {cam} {c}");
                let back = t.cam_deg(c);
                let d = (back - cam).rem_euclid(360.0);
                assert!(d.min(360.0 - d) < 1e-9, "{tdc}: {cam} → {c} → {back}");
                // And the other way: every crank angle of the cycle maps back to itself.
                let crank = -360.0 + k as f64 * 0.2;
                assert!((t.crank_deg(t.cam_deg(crank)) - crank).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn crank_angles_and_strokes() {
        let t = EngineTiming {
            tdc_cam_deg: 120.0,
            timing_lift: None,
            side: Side::Exhaust,
        };
        assert_eq!(t.crank_deg(120.0), 0.0);
        assert_eq!(t.crank_deg(150.0), 60.0);
        assert_eq!(t.crank_deg(90.0), -60.0);
        assert_eq!(t.crank_deg(300.0), -360.0); // firing TDC, wrapped to −360
        assert_eq!(t.crank_deg(299.0), 358.0);
        assert_eq!(t.cam_deg(-60.0), 90.0);
        assert_eq!(t.stroke(100.0), Stroke::Exhaust);
        assert_eq!(t.stroke(130.0), Stroke::Intake);
        assert_eq!(t.stroke(220.0), Stroke::Compression);
        assert_eq!(t.stroke(20.0), Stroke::Power);
        // An event from cam 140° to 200° is 40..160 degCA ATDC: the intake stroke.
        let second = event(140.0, 200.0);
        assert_eq!(t.event_crank_deg(&second), (40.0, 160.0));
        assert!(t.in_intake_stroke(&second));
        // The main exhaust event from cam 30° to 125°: −180..+10, across TDC: not within one.
        let main = event(30.0, 125.0);
        assert!(!t.in_intake_stroke(&main) && !t.event_within(&main, Stroke::Exhaust));
        assert_eq!(t.side, Side::Exhaust);
    }
}
