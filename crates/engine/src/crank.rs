//! Slider-crank cylinder geometry: volume, its rate and the wall area against crank angle.
//!
//! Crank angle θ in degrees from gas-exchange TDC (the cycle's convention: positive after
//! TDC, firing TDC at 360°). Piston pin distance from the crank axis
//! `s = a·cos θ + √(l² − a²·sin² θ)`, `a` = stroke / 2, `l` the con-rod length; volume
//! `V = V_c + A_p·(l + a − s)`, clearance `V_c = V_d / (ε − 1)` (Heywood, *Internal
//! Combustion Engine Fundamentals*, 1988, §2.2).

use crate::error::check;
use crate::EngineError;

/// Bore, stroke, con-rod and compression ratio.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cylinder {
    /// Bore, m.
    pub bore: f64,
    /// Stroke, m.
    pub stroke: f64,
    /// Con-rod length (centre to centre), m.
    pub con_rod: f64,
    /// Compression ratio `(V_d + V_c) / V_c`.
    pub compression_ratio: f64,
}

impl Cylinder {
    /// Checks the geometry.
    ///
    /// # Errors
    ///
    /// [`EngineError::Input`] naming the field out of range.
    pub fn validate(&self) -> Result<(), EngineError> {
        check("engine.bore", self.bore, 0.01, 1.0, "m")?;
        check("engine.stroke", self.stroke, 0.01, 1.0, "m")?;
        check(
            "engine.compression_ratio",
            self.compression_ratio,
            1.5,
            40.0,
            "",
        )?;
        if !(self.con_rod.is_finite() && self.con_rod > 0.6 * self.stroke && self.con_rod <= 5.0) {
            return Err(EngineError::Input {
                field: "engine.con_rod".into(),
                reason: format!(
                    "{:?} m: must exceed 1.2 × the crank radius ({:.4} m) and be at most 5 m",
                    self.con_rod,
                    0.6 * self.stroke
                ),
            });
        }
        Ok(())
    }

    /// Piston area, m².
    pub fn piston_area(&self) -> f64 {
        std::f64::consts::PI * self.bore * self.bore / 4.0
    }
    /// Displacement, m³.
    pub fn displacement(&self) -> f64 {
        self.piston_area() * self.stroke
    }
    /// Clearance volume, m³.
    pub fn clearance(&self) -> f64 {
        self.displacement() / (self.compression_ratio - 1.0)
    }
    /// Mean piston speed at `rpm`, m/s.
    pub fn mean_piston_speed(&self, rpm: f64) -> f64 {
        2.0 * self.stroke * rpm / 60.0
    }

    /// Volume (m³) and its rate dV/dθ (m³/deg) at crank angle `deg`.
    pub fn volume(&self, deg: f64) -> (f64, f64) {
        let a = self.stroke / 2.0;
        let (s, c) = deg.to_radians().sin_cos();
        let root = (self.con_rod * self.con_rod - a * a * s * s).sqrt();
        let pin = a * c + root;
        let v = self.clearance() + self.piston_area() * (self.con_rod + a - pin);
        // ds/dθ = −a·sin θ − a²·sin θ·cos θ / root; dV/dθ = −A_p·ds/dθ.
        let dpin = -a * s - a * a * s * c / root;
        (v, -self.piston_area() * dpin * std::f64::consts::PI / 180.0)
    }

    /// Wall area exposed to the gas at volume `v`: flat head and piston crown plus the liner
    /// above the piston, `π B²/2 + 4 V / B`, m².
    pub fn wall_area(&self, v: f64) -> f64 {
        2.0 * self.piston_area() + 4.0 * v / self.bore
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cyl() -> Cylinder {
        Cylinder {
            bore: 0.086,
            stroke: 0.086,
            con_rod: 0.143,
            compression_ratio: 10.5,
        }
    }

    #[test]
    fn volume_at_dead_centres_and_its_rate() {
        let c = cyl();
        let (v0, _) = c.volume(0.0);
        let (v180, _) = c.volume(180.0);
        assert!((v0 - c.clearance()).abs() < 1e-15);
        assert!((v180 - v0 - c.displacement()).abs() < 1e-15);
        assert!(((v180 / v0) - c.compression_ratio).abs() < 1e-12);
        for deg in [10.0, 77.0, 200.0, 300.0] {
            let h = 1e-4;
            let fd = (c.volume(deg + h).0 - c.volume(deg - h).0) / (2.0 * h);
            assert!((fd - c.volume(deg).1).abs() < 1e-9 * c.displacement());
        }
        assert!(c.validate().is_ok());
        let bad = Cylinder { con_rod: 0.03, ..c };
        assert!(bad.validate().is_err());
    }
}
