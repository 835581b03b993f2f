//! A valve as a flow passage: its lift against crank angle (a periodic table), its diameter
//! and count, and the effective flow area `A = C_d(L/D) · π·D·L` per valve, the discharge
//! coefficient referred to the curtain area and given as a table against lift over diameter
//! (the convention of Heywood 1988, §6.3).

use crate::error::check;
use crate::EngineError;

/// Default discharge coefficient against L/D (curtain-area based): a generic curve of the
/// shape flow-bench data of sharp-seat poppet valves show, about 0.7 at small lift, falling as
/// the port throat takes over; not a measurement. Replace it with the head's own flow data.
pub const DEFAULT_CD: [(f64, f64); 7] = [
    (0.0, 0.70),
    (0.05, 0.70),
    (0.10, 0.68),
    (0.15, 0.64),
    (0.20, 0.59),
    (0.25, 0.54),
    (0.35, 0.44),
];

/// Lifts at or below this (m, 0.1 µm) count as closed: a table's rounding (a sine that ends at
/// 1e-34 m) must not open a valve where the charge is trapped.
pub const CLOSED_LIFT: f64 = 1e-7;

/// Valve lift against crank angle, periodic over 720°.
#[derive(Clone, Debug, PartialEq)]
pub struct LiftCurve {
    /// Crank angles, degrees from gas-exchange TDC, strictly increasing, spanning less than
    /// 720°.
    pub crank_deg: Vec<f64>,
    /// Lift at each, m (negative values count as closed).
    pub lift: Vec<f64>,
}

impl LiftCurve {
    /// A table of crank angles (deg) and lifts (m).
    ///
    /// # Errors
    ///
    /// [`EngineError::Input`] (`field`) when the table has fewer than two rows, angles that do
    /// not increase, span 720° or more, or values that are not finite.
    pub fn new(field: &str, crank_deg: Vec<f64>, lift: Vec<f64>) -> Result<LiftCurve, EngineError> {
        let bad = |reason: String| EngineError::Input {
            field: field.to_string(),
            reason,
        };
        if crank_deg.len() < 2 || crank_deg.len() != lift.len() {
            return Err(bad("needs at least two rows of crank angle and lift".into()));
        }
        for (i, w) in crank_deg.windows(2).enumerate() {
            if !(w[1] > w[0]) {
                return Err(bad(format!("row {}: crank angles must increase", i + 2)));
            }
        }
        if crank_deg.iter().chain(&lift).any(|v| !v.is_finite()) {
            return Err(bad("holds a value that is not a number".into()));
        }
        if crank_deg[crank_deg.len() - 1] - crank_deg[0] >= 720.0 {
            return Err(bad("spans 720° or more: give one cycle".into()));
        }
        Ok(LiftCurve { crank_deg, lift })
    }

    /// Lift (m) at crank angle `deg`, linear between the rows, across the 720° wrap.
    pub fn at(&self, deg: f64) -> f64 {
        let a0 = self.crank_deg[0];
        let x = a0 + (deg - a0).rem_euclid(720.0);
        let n = self.crank_deg.len();
        let i = self.crank_deg.partition_point(|&a| a <= x);
        let (xa, ya, xb, yb) = if i == 0 || i == n {
            // Between the last row and the first one a cycle later.
            let (xl, yl) = (self.crank_deg[n - 1], self.lift[n - 1]);
            let x0 = if i == 0 { x + 720.0 } else { x };
            let t = (x0 - xl) / (a0 + 720.0 - xl);
            return (yl + t * (self.lift[0] - yl)).max(0.0);
        } else {
            (
                self.crank_deg[i - 1],
                self.lift[i - 1],
                self.crank_deg[i],
                self.lift[i],
            )
        };
        (ya + (x - xa) / (xb - xa) * (yb - ya)).max(0.0)
    }

    /// Largest lift, m.
    pub fn max_lift(&self) -> f64 {
        self.lift.iter().cloned().fold(0.0, f64::max)
    }
}

/// The valves of one side.
#[derive(Clone, Debug, PartialEq)]
pub struct Valves {
    /// Inner seat diameter, m (the reference of L/D and of the curtain area).
    pub diameter: f64,
    /// Valves on this side.
    pub count: usize,
    /// Lift against crank angle (each valve the same).
    pub lift: LiftCurve,
    /// Discharge coefficient against L/D, rows `(L/D, C_d)` with increasing L/D; constant
    /// beyond the ends.
    pub cd: Vec<(f64, f64)>,
}

impl Valves {
    /// Checks the diameter, count and Cd table.
    ///
    /// # Errors
    ///
    /// [`EngineError::Input`] under `prefix` (e.g. `engine.intake`).
    pub fn validate(&self, prefix: &str) -> Result<(), EngineError> {
        check(
            &format!("{prefix}.diameter"),
            self.diameter,
            0.002,
            0.5,
            "m",
        )?;
        if !(1..=4).contains(&self.count) {
            return Err(EngineError::Input {
                field: format!("{prefix}.count"),
                reason: format!("{}: must lie in 1..=4", self.count),
            });
        }
        if self.cd.is_empty() {
            return Err(EngineError::Input {
                field: format!("{prefix}.discharge"),
                reason: "needs at least one row (L/D, Cd)".into(),
            });
        }
        for (i, &(ld, c)) in self.cd.iter().enumerate() {
            let ok_order = i == 0 || ld > self.cd[i - 1].0;
            if !(ld.is_finite() && ld >= 0.0 && c.is_finite() && c > 0.0 && c <= 1.0 && ok_order) {
                return Err(EngineError::Input {
                    field: format!("{prefix}.discharge"),
                    reason: format!(
                        "row {}: ({ld:?}, {c:?}): L/D must be ≥ 0 and increase, Cd in (0, 1]",
                        i + 1
                    ),
                });
            }
        }
        Ok(())
    }

    /// Discharge coefficient at lift over diameter `ld`.
    pub fn cd_at(&self, ld: f64) -> f64 {
        let t = &self.cd;
        if ld <= t[0].0 {
            return t[0].1;
        }
        for w in t.windows(2) {
            if ld <= w[1].0 {
                return w[0].1 + (ld - w[0].0) / (w[1].0 - w[0].0) * (w[1].1 - w[0].1);
            }
        }
        t[t.len() - 1].1
    }

    /// Effective flow area of all valves of this side at crank angle `deg`, m².
    pub fn area(&self, deg: f64) -> f64 {
        let l = self.lift.at(deg);
        if l <= CLOSED_LIFT {
            return 0.0;
        }
        self.count as f64 * self.cd_at(l / self.diameter) * std::f64::consts::PI * self.diameter * l
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lift_interpolates_and_wraps() {
        let c = LiftCurve::new("t", vec![-100.0, 0.0, 100.0], vec![0.0, 0.008, 0.0]).expect("ok");
        assert!((c.at(-50.0) - 0.004).abs() < 1e-15);
        assert!((c.at(-50.0 + 720.0) - 0.004).abs() < 1e-15);
        assert_eq!(c.at(300.0), 0.0);
        let w = LiftCurve::new("t", vec![-10.0, 600.0], vec![0.001, 0.003]).expect("ok");
        // Between 600 and 710 (= −10 + 720): halfway at 655.
        assert!((w.at(655.0) - 0.002).abs() < 1e-15);
        assert!((w.at(-65.0) - 0.002).abs() < 1e-15);
        assert!(LiftCurve::new("t", vec![0.0, 0.0], vec![0.0, 0.0]).is_err());
        assert!(LiftCurve::new("t", vec![0.0, 720.0], vec![0.0, 0.0]).is_err());
    }

    #[test]
    fn area_is_cd_times_curtain() {
        let v = Valves {
            diameter: 0.03,
            count: 2,
            lift: LiftCurve::new("t", vec![0.0, 10.0], vec![0.003, 0.003]).expect("ok"),
            cd: DEFAULT_CD.to_vec(),
        };
        assert!(v.validate("engine.intake").is_ok());
        // L/D = 0.1: Cd 0.68.
        let want = 2.0 * 0.68 * std::f64::consts::PI * 0.03 * 0.003;
        assert!((v.area(5.0) - want).abs() < 1e-15);
        assert!((v.cd_at(0.125) - 0.66).abs() < 1e-12);
        assert_eq!(v.cd_at(1.0), 0.44);
        // A rounding-level lift is closed.
        let tiny = Valves {
            lift: LiftCurve::new("t", vec![0.0, 10.0], vec![1e-34, 0.9 * CLOSED_LIFT]).expect("ok"),
            ..v
        };
        assert_eq!(tiny.area(5.0), 0.0);
    }
}
