//! Families of runs: a design simulated over its phase range (HVVT) or over the control-angle
//! range of a static eccentric (UniValve), and two families compared at equal partial lift (the
//! paper's Figure 13).

use crate::{analysis, KinematicsError, Mechanism, Run, RunOptions};
use hvvt_synthesis::Design;

/// What a design's family sweeps: the phase between the shafts (two rotating disks) or the
/// control angle of a static eccentric.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Swept {
    /// The phase φ (θ_e = θ + φ).
    Phase,
    /// The control angle of a static eccentric (0 = full lift).
    Control,
}

impl Swept {
    /// What a mechanism sweeps.
    pub fn of(mech: &Mechanism) -> Swept {
        if mech.is_static() {
            Swept::Control
        } else {
            Swept::Phase
        }
    }

    /// `"phase"` or `"control"` (JSON keys, file names).
    pub fn name(self) -> &'static str {
        match self {
            Swept::Phase => "phase",
            Swept::Control => "control",
        }
    }

    /// `"phase"` or `"control angle"` (prose).
    pub fn noun(self) -> &'static str {
        match self {
            Swept::Phase => "phase",
            Swept::Control => "control angle",
        }
    }
}

/// Simulates `mech` at every angle of `angles_deg` (phases, or control angles of a static
/// eccentric; degrees), with the design's event window for the zero-lift integrity check.
/// Each run's `summary.phase_deg` is the angle exactly as given (summaries and file names keep
/// what the user typed, not its round trip through radians).
///
/// The angles run in parallel ([`crate::par::try_map`]); the runs come back in the order given.
///
/// # Errors
///
/// The first failed run in the order given ([`Run::simulate`]).
pub fn simulate_family(
    design: &Design,
    mech: &Mechanism,
    angles_deg: &[f64],
    options: &RunOptions,
) -> Result<Vec<Run>, KinematicsError> {
    let options = RunOptions {
        event: design.event_window(),
        ..*options
    };
    crate::par::try_map(angles_deg, |&p| {
        let mut run = Run::simulate(mech, p.to_radians(), &options)?;
        run.summary.phase_deg = p;
        Ok(run)
    })
}

/// One member of a design's family.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FamilyPoint {
    /// Phase or control angle, degrees.
    pub angle_deg: f64,
    /// Maximum valve lift, mm.
    pub max_lift: f64,
    /// Opening duration at the threshold, degCA.
    pub duration_degca: f64,
    /// Closing acceleration ([`analysis::closing_acceleration`]), mm/rad² (`None` when the
    /// valve stays shut).
    pub closing_acc: Option<f64>,
}

/// A design's family: its members in sweep order.
#[derive(Clone, Debug, PartialEq)]
pub struct Family {
    /// Where the design came from (a spec path, or any name), for labels.
    pub source: String,
    /// The design id.
    pub id: String,
    /// What the family sweeps.
    pub swept: Swept,
    /// Duration threshold, mm.
    pub threshold: f64,
    /// The members in sweep order.
    pub points: Vec<FamilyPoint>,
    /// Each member's events ([`crate::events::from_main`] order: the main event first), one
    /// list per point.
    pub events: Vec<Vec<crate::Event>>,
}

impl Family {
    /// The family of simulated runs (one per phase or control angle).
    pub fn from_runs(
        source: impl Into<String>,
        id: impl Into<String>,
        swept: Swept,
        threshold: f64,
        runs: &[Run],
    ) -> Family {
        let points = runs
            .iter()
            .map(|r| FamilyPoint {
                angle_deg: r.summary.phase_deg,
                max_lift: r.summary.max_lift,
                duration_degca: r.summary.duration_degca,
                closing_acc: analysis::closing_acceleration(r).map(|(a, _)| a),
            })
            .collect();
        Family {
            source: source.into(),
            id: id.into(),
            swept,
            threshold,
            points,
            events: runs.iter().map(|r| crate::from_main(&r.events)).collect(),
        }
    }

    /// The label of the design in tables, plots and JSON: id and system.
    pub fn label(&self) -> String {
        let system = match self.swept {
            Swept::Phase => "HVVT, phase",
            Swept::Control => "UniValve, control angle",
        };
        format!("{} ({system})", self.id)
    }

    /// The smallest and largest maximum lift of the family, mm.
    pub fn lift_range(&self) -> (f64, f64) {
        self.points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.max_lift), hi.max(p.max_lift))
            })
    }
}

/// The opening duration at maximum lift `lift`, degCA, interpolated linearly between the two
/// neighbouring family members whose maximum lifts bracket it (the first such pair in sweep
/// order). `None` when the family does not reach `lift` or only touches it with equal lifts.
pub fn duration_at_lift(points: &[FamilyPoint], lift: f64) -> Option<f64> {
    if let Some(p) = points.iter().find(|p| p.max_lift == lift) {
        return Some(p.duration_degca);
    }
    points.windows(2).find_map(|w| {
        let (a, b) = (w[0], w[1]);
        let (da, db) = (a.max_lift - lift, b.max_lift - lift);
        if da.signum() != db.signum() && a.max_lift != b.max_lift {
            let t = da / (da - db);
            Some(a.duration_degca + t * (b.duration_degca - a.duration_degca))
        } else {
            None
        }
    })
}

/// Two families compared at one partial lift.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// The two families, A then B.
    pub families: [Family; 2],
    /// The partial lift compared, mm.
    pub at_lift: f64,
    /// The durations at that lift, degCA ([`duration_at_lift`]).
    pub durations: [Option<f64>; 2],
}

impl Comparison {
    /// Compares families `a` and `b` at partial lift `at_lift` (mm).
    pub fn new(a: Family, b: Family, at_lift: f64) -> Comparison {
        let durations = [
            duration_at_lift(&a.points, at_lift),
            duration_at_lift(&b.points, at_lift),
        ];
        Comparison {
            families: [a, b],
            at_lift,
            durations,
        }
    }

    /// Duration of B over duration of A at the partial lift.
    pub fn ratio(&self) -> Option<f64> {
        match self.durations {
            [Some(a), Some(b)] if a > 0.0 => Some(b / a),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(angle_deg: f64, max_lift: f64, duration_degca: f64) -> FamilyPoint {
        FamilyPoint {
            angle_deg,
            max_lift,
            duration_degca,
            closing_acc: None,
        }
    }

    #[test]
    fn duration_at_lift_interpolates_between_the_bracketing_members() {
        let pts = [p(0.0, 4.0, 200.0), p(10.0, 2.0, 100.0), p(20.0, 0.0, 0.0)];
        assert_eq!(duration_at_lift(&pts, 3.0), Some(150.0));
        assert_eq!(duration_at_lift(&pts, 2.0), Some(100.0));
        assert_eq!(duration_at_lift(&pts, 5.0), None);
        // Equal lifts on both sides do not bracket.
        assert_eq!(
            duration_at_lift(&[p(0.0, 9.0, 1.0), p(1.0, 9.0, 2.0)], 8.0),
            None
        );
    }

    #[test]
    fn comparison_ratio_is_b_over_a() {
        let fam = |d: f64| Family {
            source: String::new(),
            id: String::new(),
            swept: Swept::Phase,
            threshold: 0.3,
            points: vec![p(0.0, 0.0, 0.0), p(1.0, 4.0, d)],
            events: vec![Vec::new(), Vec::new()],
        };
        let c = Comparison::new(fam(100.0), fam(150.0), 2.0);
        assert_eq!(c.durations, [Some(50.0), Some(75.0)]);
        assert_eq!(c.ratio(), Some(1.5));
    }
}
