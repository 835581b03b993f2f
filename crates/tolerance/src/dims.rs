//! The design's named dimensions, their tolerances and one assembly's deviations from them.

/// A named dimension of the assembled valve train that a tolerance moves (docs/tolerances.md).
///
/// Positions are head-frame coordinates (mm) of a bore the head or the frame carries; radii
/// and profiles are normal offsets (mm, positive = more material on the part, the contour moves
/// toward its roller); the assembly angle is degrees of eccentric shaft against the camshaft
/// (the phase, or a static eccentric's control angle); the lash is mm at the valve.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Dim {
    /// Camshaft centre, x.
    CamX,
    /// Camshaft centre, y.
    CamY,
    /// Eccentric shaft centre, x.
    EccentricX,
    /// Eccentric shaft centre, y.
    EccentricY,
    /// Rocker pivot (lash-adjuster bore), x.
    PivotX,
    /// Rocker pivot (lash-adjuster bore), y.
    PivotY,
    /// Guide centre, x.
    GuideX,
    /// Guide centre, y.
    GuideY,
    /// Guide radius (the guide's running surface about its centre).
    GuideRadius,
    /// Cam roller radius.
    CamRoller,
    /// Eccentric roller radius.
    EccentricRoller,
    /// Rocker roller radius.
    RockerRoller,
    /// Cam contour profile (a normal offset of the as-cut contour).
    CamProfile,
    /// Eccentric contour profile.
    EccentricProfile,
    /// Lever working-curve profile.
    LeverProfile,
    /// Assembly angle between the shafts, degrees.
    Assembly,
    /// Valve lash at the valve, mm.
    Lash,
}

/// How many dimensions there are.
pub const DIMS: usize = 17;

impl Dim {
    /// Every dimension, in the order of [`Deviation`] and of every table.
    pub const ALL: [Dim; DIMS] = [
        Dim::CamX,
        Dim::CamY,
        Dim::EccentricX,
        Dim::EccentricY,
        Dim::PivotX,
        Dim::PivotY,
        Dim::GuideX,
        Dim::GuideY,
        Dim::GuideRadius,
        Dim::CamRoller,
        Dim::EccentricRoller,
        Dim::RockerRoller,
        Dim::CamProfile,
        Dim::EccentricProfile,
        Dim::LeverProfile,
        Dim::Assembly,
        Dim::Lash,
    ];

    /// Index into [`Dim::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// The spec key of its tolerance in `[tolerances]`.
    pub fn key(self) -> &'static str {
        match self {
            Dim::CamX => "cam_center_x",
            Dim::CamY => "cam_center_y",
            Dim::EccentricX => "eccentric_center_x",
            Dim::EccentricY => "eccentric_center_y",
            Dim::PivotX => "pivot_x",
            Dim::PivotY => "pivot_y",
            Dim::GuideX => "guide_center_x",
            Dim::GuideY => "guide_center_y",
            Dim::GuideRadius => "guide_radius",
            Dim::CamRoller => "cam_roller",
            Dim::EccentricRoller => "eccentric_roller",
            Dim::RockerRoller => "rocker_roller",
            Dim::CamProfile => "cam_profile",
            Dim::EccentricProfile => "eccentric_profile",
            Dim::LeverProfile => "lever_profile",
            Dim::Assembly => "assembly_angle",
            Dim::Lash => "lash",
        }
    }

    /// Unit of the dimension and its tolerance.
    pub fn unit(self) -> &'static str {
        match self {
            Dim::Assembly => "deg",
            _ => "mm",
        }
    }

    /// The documented default tolerance (±, a 3σ band): positions of bores in a machined head
    /// ±0.01 mm (the lash-adjuster bore ±0.02), ground rollers ±0.002 mm, wire-EDM contours
    /// ±0.005 mm, the guide radius ±0.005 mm, the shafts' assembly angle ±0.1° (a keyway and
    /// the chain or gear), the lash ±0.01 mm.
    pub fn default_tolerance(self) -> f64 {
        match self {
            Dim::PivotX | Dim::PivotY => 0.02,
            Dim::CamX
            | Dim::CamY
            | Dim::EccentricX
            | Dim::EccentricY
            | Dim::GuideX
            | Dim::GuideY => 0.01,
            Dim::GuideRadius => 0.005,
            Dim::CamRoller | Dim::EccentricRoller | Dim::RockerRoller => 0.002,
            Dim::CamProfile | Dim::EccentricProfile | Dim::LeverProfile => 0.005,
            Dim::Assembly => 0.1,
            Dim::Lash => 0.01,
        }
    }

    /// The step of the central-difference sensitivity: 1e-3 mm (1e-3° for the angle). The
    /// figures are solved to about 1e-10 (mm or degCA), so the rounding part of the difference
    /// is below 1e-7 per unit while the truncation part, `h²·f‴/6`, stays below 1e-6 per unit
    /// for any third derivative under 6 per unit³ — and at 1e-3 the step is 5..20 times smaller
    /// than every default tolerance, so the slope is the local one.
    pub fn step(self) -> f64 {
        1e-3
    }
}

/// One tolerance (±, a 3σ band) per dimension, in the order of [`Dim::ALL`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances(pub [f64; DIMS]);

impl Default for Tolerances {
    fn default() -> Tolerances {
        Tolerances(Dim::ALL.map(Dim::default_tolerance))
    }
}

impl Tolerances {
    /// The tolerance of `d`.
    pub fn get(&self, d: Dim) -> f64 {
        self.0[d.index()]
    }

    /// Every tolerance times `k`.
    pub fn scaled(&self, k: f64) -> Tolerances {
        Tolerances(self.0.map(|t| t * k))
    }
}

/// One assembly's deviations from the nominal dimensions, in the order of [`Dim::ALL`]
/// (units of [`Dim::unit`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Deviation(pub [f64; DIMS]);

impl Deviation {
    /// No deviation: the nominal assembly.
    pub const NOMINAL: Deviation = Deviation([0.0; DIMS]);

    /// `d` alone deviating by `value`.
    pub fn one(d: Dim, value: f64) -> Deviation {
        let mut v = [0.0; DIMS];
        v[d.index()] = value;
        Deviation(v)
    }

    /// The deviation of `d`.
    pub fn get(&self, d: Dim) -> f64 {
        self.0[d.index()]
    }
}
