//! An assembly with deviating dimensions: the parts cut to the nominal contours, the
//! deviations moving bores and offsetting contours, the valve lift from the forward solve of
//! that assembly, and the figures of one phase (maximum lift, opening, closing and duration at
//! the thresholds).

use crate::dims::{Deviation, Dim};
use crate::ToleranceError;
use hvvt_geometry::{
    roots, Circle, Ends, ParamCurve, Point, PolarCurve, Rigid, Rot, SplineCurve, Vec2,
};
use hvvt_kinematics::{Eccentric, Hint, KinematicsError, Mechanism};
use std::f64::consts::TAU;

/// The lift thresholds of the timing figures, mm.
pub const THRESHOLDS: [f64; 2] = [0.3, 1.0];

/// The figures of one phase, in the order of [`Output::ALL`].
pub const OUTPUTS: usize = 7;

/// A figure of one phase that the tolerances move.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Output {
    /// Maximum valve lift, mm.
    MaxLift,
    /// Opening at 0.3 mm, degCA (2 × cam angle).
    Open03,
    /// Closing at 0.3 mm, degCA.
    Close03,
    /// Duration at 0.3 mm, degCA.
    Duration03,
    /// Opening at 1 mm, degCA.
    Open1,
    /// Closing at 1 mm, degCA.
    Close1,
    /// Duration at 1 mm, degCA.
    Duration1,
}

impl Output {
    /// Every figure, in table order.
    pub const ALL: [Output; OUTPUTS] = [
        Output::MaxLift,
        Output::Open03,
        Output::Close03,
        Output::Duration03,
        Output::Open1,
        Output::Close1,
        Output::Duration1,
    ];

    /// Short name for tables and JSON keys.
    pub fn key(self) -> &'static str {
        match self {
            Output::MaxLift => "max_lift",
            Output::Open03 => "open_0.3",
            Output::Close03 => "close_0.3",
            Output::Duration03 => "duration_0.3",
            Output::Open1 => "open_1",
            Output::Close1 => "close_1",
            Output::Duration1 => "duration_1",
        }
    }

    /// Unit.
    pub fn unit(self) -> &'static str {
        match self {
            Output::MaxLift => "mm",
            _ => "degCA",
        }
    }
}

/// The figures of one phase; a timing figure is `None` when the lift never reaches (or never
/// leaves) its threshold.
pub type Figures = [Option<f64>; OUTPUTS];

/// How the figures are found.
///
/// # Tolerance
///
/// The revolution is solved on a grid of `grid_deg`; every opening and closing is then the
/// bracketed root of `lift − threshold` to `angle_tol_deg` (cam degrees), the maximum lift a
/// golden-section search to `angle_tol_deg` about the largest grid value, the lash datum a
/// golden-section search about the smallest. With the contact solves exact to 1e-12 mm the
/// figures are then exact to about `v′·angle_tol` (timing: 2·`angle_tol_deg` degCA).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FigureOptions {
    /// Grid step, cam degrees; it must divide 360° into at least 72 steps and at most 36 000.
    pub grid_deg: f64,
    /// Cam-angle tolerance of the refined figures, degrees.
    pub angle_tol_deg: f64,
}

impl Default for FigureOptions {
    fn default() -> FigureOptions {
        FigureOptions {
            grid_deg: 0.5,
            angle_tol_deg: 1e-9,
        }
    }
}

impl FigureOptions {
    fn steps(&self) -> Result<usize, ToleranceError> {
        let n = 360.0 / self.grid_deg;
        let k = n.round();
        if !(self.grid_deg > 0.0) || (n - k).abs() > 1e-9 * n || !(72.0..=36_000.0).contains(&k) {
            return Err(ToleranceError::Option {
                field: "grid",
                reason: format!("{}° must divide 360° into 72..=36000 steps", self.grid_deg),
            });
        }
        if !(self.angle_tol_deg > 0.0 && self.angle_tol_deg < self.grid_deg) {
            return Err(ToleranceError::Option {
                field: "angle tolerance",
                reason: format!("{} must lie in (0, grid step)", self.angle_tol_deg),
            });
        }
        Ok(k as usize)
    }
}

/// The nominal design and what every assembly built from it shares.
#[derive(Clone, Debug)]
pub struct Nominal {
    /// The nominal mechanism (as synthesised).
    pub mechanism: Mechanism,
    /// Nominal lash at the valve, mm (0: the lash adjuster takes the gap up).
    pub lash: f64,
}

/// Lift below which the nominal valve counts as closed, mm (its zero-lift arc gives 0 to
/// rounding).
const CLOSED_MM: f64 = 1e-9;

/// A phase of a study and where the lash is set at it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Phase {
    /// Phase (or control angle), degrees.
    pub phase_deg: f64,
    /// The lash datum: the cam angle (degrees) in the middle of the nominal valve's longest
    /// closed interval, where the lash is set (feeler gauge or shim); every assembly's lift is
    /// measured from its kinematic lift there.
    pub datum_deg: f64,
}

impl Nominal {
    /// The phase `phase_deg` with its lash datum (cam angle 0 where the valve never opens).
    ///
    /// # Errors
    ///
    /// Bad options, a failed solve, a valve that never closes at that phase.
    pub fn phase(&self, phase_deg: f64, opts: &FigureOptions) -> Result<Phase, ToleranceError> {
        if !phase_deg.is_finite() {
            return Err(ToleranceError::Option {
                field: "phase",
                reason: format!("{phase_deg}: must be a finite angle in degrees"),
            });
        }
        let n = opts.steps()?;
        let a = Assembly::new(self, &Deviation::NOMINAL)?;
        let (vk, _) = a.grid(phase_deg.to_radians(), n)?;
        let closed = |i: usize| vk[i % n].abs() < CLOSED_MM;
        // The longest cyclic run of closed grid points.
        let Some(start) = (0..n).find(|&i| !closed(i)) else {
            // Closed all round (a static eccentric at zero lift): every position is the middle
            // of the closed interval; set the lash at cam angle 0.
            return Ok(Phase {
                phase_deg,
                datum_deg: 0.0,
            });
        };
        let (mut best, mut run) = ((0usize, 0usize), 0usize);
        for k in 1..=n {
            let i = start + k;
            if closed(i) {
                run += 1;
                if run > best.1 {
                    best = (i + 1 - run, run);
                }
            } else {
                run = 0;
            }
        }
        if best.1 == 0 {
            return Err(ToleranceError::Option {
                field: "phase",
                reason: format!(
                    "{phase_deg}°: the valve never closes (lift above {CLOSED_MM} mm all round): \
                     there is no position to set the lash at"
                ),
            });
        }
        let mid = (best.0 + best.1 / 2) % n;
        Ok(Phase {
            phase_deg,
            datum_deg: mid as f64 * 360.0 / n as f64,
        })
    }
}

/// A pitch curve about the shaft moved outward by `d` (a thicker roller or a contour with
/// more material), rebuilt at its own knot angles: at each knot angle ψ the offset point whose
/// polar angle is ψ (a fixed-point iteration on the base curve's parameter, contracting by
/// about `d·κ` per step, to 1e-15 rad). At `d = 0` it is the same spline.
fn polar_offset(pitch: &PolarCurve, d: f64) -> Result<PolarCurve, ToleranceError> {
    // The periodic spline lists its first knot again, one turn on, at the end.
    let all = pitch.knot_angles();
    let knots = &all[..all.len().saturating_sub(1)];
    let mut rad = Vec::with_capacity(knots.len());
    for &psi in knots {
        let mut s = psi;
        let mut p = pitch.offset_point(s, -d).to_vec2();
        for _ in 0..60 {
            // The left normal of a counter-clockwise polar curve points inward.
            let miss =
                (p.angle() - psi + std::f64::consts::PI).rem_euclid(TAU) - std::f64::consts::PI;
            if miss.abs() < 1e-15 {
                break;
            }
            s -= miss;
            p = pitch.offset_point(s, -d).to_vec2();
        }
        rad.push(p.length());
    }
    PolarCurve::new(knots, &rad).map_err(|e| ToleranceError::Geometry {
        what: "offset pitch curve",
        source: e,
    })
}

/// The working curve's pitch moved away from the lever by `d` (a thicker rocker roller or a
/// working contour with more material), the lift area rebuilt through its moved knots.
fn working_offset(
    w: &hvvt_synthesis::WorkingCurve,
    d: f64,
) -> Result<hvvt_synthesis::WorkingCurve, ToleranceError> {
    let ts = w.pitch.knots().to_vec();
    let pts: Vec<Point> = ts
        .iter()
        .map(|&t| {
            let p = w.pitch.eval(t);
            // From the contour to the roller centre: away from the lever.
            let n = (p - w.contour_point(t)) * (1.0 / w.roller_radius);
            p + n * d
        })
        .collect();
    let pitch =
        SplineCurve::new(&ts, &pts, Ends::Natural).map_err(|e| ToleranceError::Geometry {
            what: "offset working curve",
            source: e,
        })?;
    let mut out = w.clone();
    out.transition = pitch.eval(0.0);
    out.transition_angle = (out.transition - w.center).angle();
    out.pitch = pitch;
    // The zero-lift arc's contour is R_g − r3 about G: its pitch moves outward.
    out.arc_pitch_radius = w.arc_pitch_radius + d;
    Ok(out)
}

/// An assembly: the nominal parts with the deviations applied.
#[derive(Clone, Debug)]
pub struct Assembly {
    /// The mechanism as assembled.
    pub mechanism: Mechanism,
    /// Assembly-angle error, radians (added to the phase).
    pub phase_shift: f64,
    /// Lash at the valve, mm.
    pub lash: f64,
}

impl Assembly {
    /// The nominal parts assembled with deviations `dev`.
    ///
    /// # Errors
    ///
    /// A deviation that is not finite, or an offset curve that cannot be built (a contour
    /// offset past a cusp).
    pub fn new(nominal: &Nominal, dev: &Deviation) -> Result<Assembly, ToleranceError> {
        if let Some(d) = Dim::ALL.iter().find(|d| !dev.get(**d).is_finite()) {
            return Err(ToleranceError::Option {
                field: d.key(),
                reason: "the deviation must be a finite number".into(),
            });
        }
        let mut m = nominal.mechanism.clone();
        let v = |d: Dim| dev.get(d);
        let l = &mut m.layout;
        l.cam.center += Vec2::new(v(Dim::CamX), v(Dim::CamY));
        l.eccentric.center += Vec2::new(v(Dim::EccentricX), v(Dim::EccentricY));
        let pivot = Vec2::new(v(Dim::PivotX), v(Dim::PivotY));
        l.rocker.pivot += pivot;
        l.rocker.roller_center += pivot;
        l.rocker.pad_center += pivot;
        l.guide.center += Vec2::new(v(Dim::GuideX), v(Dim::GuideY));
        l.guide.radius += v(Dim::GuideRadius);
        let cam = v(Dim::CamRoller) + v(Dim::CamProfile);
        if cam != 0.0 {
            m.cam = polar_offset(&m.cam, cam)?;
        }
        let ecc = v(Dim::EccentricRoller) + v(Dim::EccentricProfile);
        if ecc != 0.0 {
            m.eccentric = match &m.eccentric {
                Eccentric::Rotating(p) => Eccentric::Rotating(polar_offset(p, ecc)?),
                Eccentric::Static {
                    offset,
                    pitch_radius,
                } => Eccentric::Static {
                    offset: *offset,
                    pitch_radius: pitch_radius + ecc,
                },
            };
        }
        let lever = v(Dim::RockerRoller) + v(Dim::LeverProfile);
        if lever != 0.0 {
            m.working = working_offset(&m.working, lever)?;
        }
        Ok(Assembly {
            mechanism: m,
            phase_shift: v(Dim::Assembly).to_radians(),
            lash: nominal.lash + v(Dim::Lash),
        })
    }

    /// The rocker roller on the zero-lift arc's pitch circle about the lever's G: the valve
    /// lift there (the nominal solve takes the arc as exactly closed, which a deviating
    /// assembly is not).
    fn arc_lift(&self, pose: &Rigid) -> Result<f64, ToleranceError> {
        let l = &self.mechanism.layout;
        let w = &self.mechanism.working;
        let g = pose.apply(w.center);
        let arm = l.rocker.roller_center - l.rocker.pivot;
        let meet = Circle::new(l.rocker.pivot, arm.length())
            .intersect(&Circle::new(g, w.arc_pitch_radius))
            .map_err(|e| ToleranceError::Geometry {
                what: "rocker roller on the zero-lift arc",
                source: e,
            })?;
        let p30 = l.rocker.roller_center;
        let p3 = if meet.left.distance(p30) < meet.right.distance(p30) {
            meet.left
        } else {
            meet.right
        };
        let rot = Rot::between_unit(arm.normalize(), (p3 - l.rocker.pivot).normalize());
        Ok(l.valve_lift(rot))
    }

    /// Kinematic lift at cam angle `theta` (radians) and nominal phase `phase`, from `hint`:
    /// the roller pushed by whichever of the zero-lift arc and the lift area reaches further.
    fn lift_at(&self, theta: f64, phase: f64, hint: &mut Hint) -> Result<f64, ToleranceError> {
        let m = &self.mechanism;
        let (_, _, pose) = m.lever_position(theta, phase + self.phase_shift, hint)?;
        let arc = self.arc_lift(&pose)?;
        match m.working.rocker_contact(&m.layout, &pose, hint.u) {
            Ok(c) => match c.u {
                Some(u) => {
                    hint.u = u;
                    Ok(c.lift.max(arc))
                }
                None => Ok(arc),
            },
            // No crossing of the lift area: the roller is on the arc.
            Err(_) => Ok(arc),
        }
    }

    /// The kinematic lift over the grid of `opts` at nominal phase `phase` (radians), with the
    /// hint after each grid point.
    fn grid(&self, phase: f64, n: usize) -> Result<(Vec<f64>, Vec<Hint>), ToleranceError> {
        let h = TAU / n as f64;
        let mut hint = self.mechanism.reference_hint();
        let mut hints = Vec::with_capacity(n);
        let mut vk = Vec::with_capacity(n);
        for i in 0..n {
            vk.push(self.lift_at(i as f64 * h, phase, &mut hint)?);
            hints.push(hint);
        }
        Ok((vk, hints))
    }

    /// The figures at `phase`: the lift is the kinematic lift less its value at the phase's
    /// lash datum (where the lash is set) less the lash, never below zero.
    ///
    /// # Tolerance
    ///
    /// As [`FigureOptions`].
    ///
    /// # Errors
    ///
    /// Bad options, or a solve that fails (the assembly jams) at some cam angle.
    pub fn figures(&self, phase: &Phase, opts: &FigureOptions) -> Result<Figures, ToleranceError> {
        let n = opts.steps()?;
        let h = TAU / n as f64;
        let tol = opts.angle_tol_deg.to_radians();
        let datum_theta = phase.datum_deg.to_radians();
        let phase = phase.phase_deg.to_radians();
        let (vk, hints) = self.grid(phase, n)?;
        // A solve between grid points, from the hint of the grid point at or below.
        let at = |theta: f64| -> f64 {
            let i = ((theta / h).floor() as isize).rem_euclid(n as isize) as usize;
            let mut hh = hints[i];
            self.lift_at(theta, phase, &mut hh).unwrap_or(f64::NAN)
        };
        let argext = |sign: f64| {
            (0..n)
                .max_by(|&a, &b| (sign * vk[a]).total_cmp(&(sign * vk[b])))
                .unwrap_or(0)
        };
        let datum = at(datum_theta) + self.lash;
        let imax = argext(1.0);
        let peak = roots::golden_max(
            at,
            (imax as f64 - 1.0) * h,
            (imax as f64 + 1.0) * h,
            tol,
            200,
        );
        let max_lift = (peak.value.max(vk[imax]) - datum).max(0.0);
        let theta_max = imax as f64 * h;
        let mut out: Figures = [None; OUTPUTS];
        out[0] = Some(max_lift);
        for (k, &thr) in THRESHOLDS.iter().enumerate() {
            let level = datum + thr;
            if max_lift <= thr {
                continue;
            }
            let f = |t: f64| (at(t) - level, 0.0);
            // Walk from the maximum back and forward (cyclically) to the first grid point below.
            let below = |dir: isize| {
                (1..=n as isize).find(|&j| {
                    let i = (imax as isize + dir * j).rem_euclid(n as isize) as usize;
                    vk[i] < level
                })
            };
            let (Some(jb), Some(jf)) = (below(-1), below(1)) else {
                continue;
            };
            let root = |a: f64, b: f64| -> Result<f64, ToleranceError> {
                roots::bracketed(f, a, b, tol, 0.0, 200)
                    .map(|r| r.x)
                    .map_err(|e| ToleranceError::Geometry {
                        what: "lift threshold crossing",
                        source: e,
                    })
            };
            let open = root(theta_max - jb as f64 * h, theta_max - (jb - 1) as f64 * h)?;
            let close = root(theta_max + (jf - 1) as f64 * h, theta_max + jf as f64 * h)?;
            let deg = |t: f64| 2.0 * t.to_degrees();
            out[1 + 3 * k] = Some(deg(open));
            out[2 + 3 * k] = Some(deg(close));
            out[3 + 3 * k] = Some(deg(close - open));
        }
        Ok(out)
    }
}

/// A kinematics error is carried as it is.
impl From<KinematicsError> for ToleranceError {
    fn from(e: KinematicsError) -> ToleranceError {
        ToleranceError::Kinematics(e)
    }
}
