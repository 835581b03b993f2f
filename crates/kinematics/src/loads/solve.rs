//! The force solve of docs/loads.md (valve → rocker → lever), the ω² split, drive torques, Hertz
//! stress, limit speeds, and runs over a revolution.

use super::input::{LeverSpring, LoadsInput};
use super::motion::Motion;
use crate::{Hint, KinematicsError, Mechanism};
use hvvt_geometry::{Point, Vec2};
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::{PI, TAU};

/// mm/s² → m/s², and kg·mm²/s² → N·mm.
const MILLI: f64 = 1e-3;

/// Forces and drive torques of one position (or of one load case of it).
///
/// Contact forces are normal forces, compressive-positive (a negative value means the contact
/// would have to pull: it separates). The guide is a two-sided slot: `guide` is positive when
/// the guide pushes G toward its centre O_g.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Forces {
    /// Rocker pad on the valve tip, along the valve's opening direction, N.
    pub pad: f64,
    /// Valve spring force, N.
    pub valve_spring: f64,
    /// N1: cam on the cam roller, along the cam's contact normal through P1, N.
    pub cam: f64,
    /// N2: eccentric on the eccentric roller, along its contact normal through P2, N.
    pub eccentric: f64,
    /// N3: working curve on the rocker roller, along the working-curve normal through P3, N.
    pub rocker: f64,
    /// N_G: guide on G (P1, P2 or the gate roller), along the guide radius, positive toward O_g, N.
    pub guide: f64,
    /// Camshaft drive torque T_c = −s_c·((P1 − C) × F1), N·m: positive when the shaft must be
    /// driven in its sense of rotation (F1 the force of the roller on the disk).
    pub cam_torque: f64,
    /// Eccentric-shaft drive torque T_e = −s_e·((P2 − E) × F2), N·m, about the shaft centre E;
    /// for a static eccentric the torque that holds it at its control angle.
    pub eccentric_torque: f64,
}

impl Forces {
    /// `self + s·other`, field by field.
    #[inline]
    pub fn add_scaled(self, s: f64, o: Forces) -> Forces {
        Forces {
            pad: self.pad + s * o.pad,
            valve_spring: self.valve_spring + s * o.valve_spring,
            cam: self.cam + s * o.cam,
            eccentric: self.eccentric + s * o.eccentric,
            rocker: self.rocker + s * o.rocker,
            guide: self.guide + s * o.guide,
            cam_torque: self.cam_torque + s * o.cam_torque,
            eccentric_torque: self.eccentric_torque + s * o.eccentric_torque,
        }
    }
}

/// Hertz factors `E*/(π·L·R*)` of the four line contacts, MPa²/N: `p_max = √(N · factor)`.
/// Infinite where the contour is concave and tighter than the roller (1/R* ≤ 0: the roller
/// cannot fit).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HertzFactors {
    /// Cam contour on the cam roller.
    pub cam: f64,
    /// Eccentric contour on the eccentric roller.
    pub eccentric: f64,
    /// Working curve on the rocker roller.
    pub rocker: f64,
    /// Pad on the flat valve tip (1/R* = 1/r_pad).
    pub pad: f64,
}

/// Hertz contact pressure p_max at the four line contacts, MPa (0 where the contact force is
/// not positive).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stresses {
    /// Cam contour on the cam roller.
    pub cam: f64,
    /// Eccentric contour on the eccentric roller.
    pub eccentric: f64,
    /// Working curve on the rocker roller.
    pub rocker: f64,
    /// Pad on the valve tip.
    pub pad: f64,
}

/// A one-sided contact whose force must stay above the margin.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Contact {
    /// Rocker pad on the valve tip.
    Pad,
    /// Cam on the cam roller (N1).
    Cam,
    /// Eccentric on the eccentric roller (N2).
    Eccentric,
    /// Working curve on the rocker roller (N3).
    Rocker,
}

impl Contact {
    /// Every one-sided contact.
    pub const ALL: [Contact; 4] = [
        Contact::Pad,
        Contact::Cam,
        Contact::Eccentric,
        Contact::Rocker,
    ];

    /// The contact's name in messages and tables: `pad`, `cam`, `eccentric`, `rocker`.
    pub fn name(self) -> &'static str {
        match self {
            Contact::Pad => "pad",
            Contact::Cam => "cam",
            Contact::Eccentric => "eccentric",
            Contact::Rocker => "rocker",
        }
    }

    /// This contact's force in `f`, N.
    #[inline]
    pub fn of(self, f: &Forces) -> f64 {
        match self {
            Contact::Pad => f.pad,
            Contact::Cam => f.cam,
            Contact::Eccentric => f.eccentric,
            Contact::Rocker => f.rocker,
        }
    }
}

/// A value and the cam angle where it occurs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extreme {
    /// The value (unit as the field says).
    pub value: f64,
    /// Cam angle, degrees (NaN when there is none, e.g. an infinite limit speed).
    pub at_deg: f64,
}

/// Limit speeds from the ω² split: the cam speed at which a contact force falls to the margin,
/// `min over θ of √((N₀ − margin)/−N₂)` where `N₂ < 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LimitSpeeds {
    /// Pad on the valve tip, cam rpm (infinite when inertia never unloads it).
    pub pad: Extreme,
    /// Cam roller, cam rpm.
    pub cam: Extreme,
    /// Eccentric roller, cam rpm.
    pub eccentric: Extreme,
    /// Rocker roller, cam rpm.
    pub rocker: Extreme,
    /// The smallest of the four, and which contact it is.
    pub overall: (Contact, Extreme),
}

impl LimitSpeeds {
    /// The limit of one contact.
    pub fn of(&self, c: Contact) -> Extreme {
        match c {
            Contact::Pad => self.pad,
            Contact::Cam => self.cam,
            Contact::Eccentric => self.eccentric,
            Contact::Rocker => self.rocker,
        }
    }
}

/// Largest, smallest and mean of a torque over a revolution, N·m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorqueStats {
    /// Largest value and where.
    pub max: Extreme,
    /// Smallest value and where.
    pub min: Extreme,
    /// Mean over the revolution (the grid is uniform), N·m.
    pub mean: f64,
}

/// One position split into the speed-independent part and the part per ω²:
/// `F(ω) = static_part + ω²·inertial` with ω the cam speed in rad/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SplitForces {
    /// Springs, gravity, preload (ω = 0), N and N·m.
    pub static_part: Forces,
    /// Inertia per (rad/s)², N·s² and N·m·s².
    pub inertial: Forces,
}

impl SplitForces {
    /// The forces at cam speed `omega`, rad/s.
    #[inline]
    pub fn at(&self, omega: f64) -> Forces {
        self.static_part.add_scaled(omega * omega, self.inertial)
    }
}

/// The kinetostatic model of a mechanism with its loads input (docs/loads.md).
#[derive(Clone, Debug)]
pub struct Kinetostatics<'a> {
    mech: &'a Mechanism,
    input: &'a LoadsInput,
    valve_mass: f64,
    rocker_inertia_pivot: f64,
    lever_spring_lengths: Vec<f64>,
    e_star: [f64; 4],
}

/// The cam speed in rad/s of `rpm` cam revolutions per minute (engine rpm = 2 × cam rpm).
#[inline]
pub fn omega_of_rpm(rpm: f64) -> f64 {
    rpm * TAU / 60.0
}

/// The cam rpm of a cam speed in rad/s.
#[inline]
pub fn rpm_of_omega(omega: f64) -> f64 {
    omega * 60.0 / TAU
}

/// Where the guide reaction acts (G, head frame) and its unit direction, along the guide
/// radius toward O_g.
fn guide_reaction(l: &hvvt_synthesis::Layout, m: &Motion) -> (Point, Vec2) {
    let g = match l.guided {
        // Exactly P1 (not the pose's image of it), so G = P1 figures stay bit-identical.
        hvvt_synthesis::Guided::CamRoller => m.state.p1,
        hvvt_synthesis::Guided::EccentricRoller => m.state.p2,
        hvvt_synthesis::Guided::Separate => m.state.pose.apply(l.guide_point),
    };
    (g, (l.guide.center - g) * (1.0 / l.guide.radius))
}

impl<'a> Kinetostatics<'a> {
    /// Validates `input` and prepares the solve.
    ///
    /// # Errors
    ///
    /// [`KinematicsError::Loads`] from [`LoadsInput::validate`].
    pub fn new(
        mech: &'a Mechanism,
        input: &'a LoadsInput,
    ) -> Result<Kinetostatics<'a>, KinematicsError> {
        input.validate()?;
        let l = &mech.layout;
        let r = &input.rocker;
        let m = &input.materials;
        Ok(Kinetostatics {
            mech,
            input,
            valve_mass: input.valve.effective_mass(),
            rocker_inertia_pivot: r.inertia
                + r.mass * (r.centroid - l.rocker.pivot).length_squared(),
            lever_spring_lengths: input
                .lever_springs
                .iter()
                .map(|s| match *s {
                    LeverSpring::Linear {
                        lever_point,
                        head_point,
                        ..
                    } => lever_point.distance(head_point),
                    LeverSpring::Torsion { .. } => 0.0,
                })
                .collect(),
            e_star: [
                m.cam.contact_modulus(m.cam_roller),
                m.eccentric.contact_modulus(m.eccentric_roller),
                m.lever.contact_modulus(m.rocker_roller),
                m.pad.contact_modulus(m.valve_tip),
            ],
        })
    }

    /// The mechanism.
    pub fn mechanism(&self) -> &Mechanism {
        self.mech
    }

    /// The loads input.
    pub fn input(&self) -> &LoadsInput {
        self.input
    }

    /// The rocker's moment of inertia about its pivot A, kg·mm² (parallel-axis theorem).
    pub fn rocker_inertia_about_pivot(&self) -> f64 {
        self.rocker_inertia_pivot
    }

    /// Load cases at one position, sharing the geometry and one factorisation: case `c` scales
    /// the static loads (springs, gravity, preload) by `factors[c].0` and inertia by
    /// `factors[c].1` (ω² in (rad/s)², or 1 for the part per ω²). Lever spring forces (N, or
    /// N·m for a torsion spring) at full static scale go to `springs` when given.
    fn cases<const N: usize>(
        &self,
        m: &Motion,
        factors: [(f64, f64); N],
        springs: Option<&mut [f64]>,
    ) -> [Forces; N] {
        let l = &self.mech.layout;
        let inp = self.input;
        let g = inp.gravity.unwrap_or(Vec2::ZERO);
        let u = l.valve_direction;
        // Geometry and the loads at unit scale; each case combines them linearly.
        let spring_force = inp.valve.spring.force(m.lift);
        let valve_weight_u = self.valve_mass * g.dot(u);
        let valve_inertia = self.valve_mass * m.lift_d2 * MILLI;
        let a = l.rocker.pivot;
        let q = m.state.contact.rot.apply(l.rocker.pad_center - a);
        let (rc, _, _) = m.rocker_point(l, inp.rocker.centroid);
        let rocker_arm = (m.p3 - a).cross(m.n3);
        let rocker_gravity = (rc - a).cross(g * inp.rocker.mass);
        let rocker_inertia = self.rocker_inertia_pivot * m.rocker_angle_d2 * MILLI;
        let p1 = m.state.p1;
        let p2 = m.state.p2;
        let lever = &inp.lever;
        let (cg, _, acg) = m.lever_point(lever.centroid);
        // Static loads on the lever other than N3: springs and weight (force, moment about P1).
        let mut f_static = g * lever.mass;
        let mut m_static = (cg - p1).cross(g * lever.mass);
        let mut springs = springs;
        for (k, s) in inp.lever_springs.iter().enumerate() {
            let value = match *s {
                LeverSpring::Linear {
                    lever_point,
                    head_point,
                    preload,
                    rate,
                } => {
                    let (x, _, _) = m.lever_point(lever_point);
                    let d = x - head_point;
                    let len = d.length();
                    let f = preload + rate * (self.lever_spring_lengths[k] - len);
                    let fv = d * (f / len);
                    f_static += fv;
                    m_static += (x - p1).cross(fv);
                    f
                }
                LeverSpring::Torsion { preload, rate } => {
                    let t = preload - rate * m.lever_angle;
                    m_static += t / MILLI;
                    t
                }
            };
            if let Some(out) = springs.as_deref_mut() {
                out[k] = value;
            }
        }
        let f_inertia = acg * (lever.mass * MILLI);
        let m_inertia = lever.inertia * m.lever_angle_d2 * MILLI + (cg - p1).cross(f_inertia);
        let (g_at, gdir) = guide_reaction(l, m);
        let m3 = (m.p3 - p1).cross(m.n3);
        // Unknowns N1 (at P1), N_G (at G) and N2 (at P2): force balance in x, y and moments
        // about P1 (N_G's moment arm vanishes for G = P1).
        let mat = Matrix3::new(
            m.n1.x,
            gdir.x,
            m.n2.x,
            m.n1.y,
            gdir.y,
            m.n2.y,
            0.0,
            (g_at - p1).cross(gdir),
            (p2 - p1).cross(m.n2),
        );
        let inv = mat.try_inverse().unwrap_or(Matrix3::from_element(f64::NAN));
        let s_c = l.cam.sense.sign();
        let s_e = l.eccentric.sense.sign();
        let arm1 = s_c * (p1 - l.cam.center).cross(m.n1) * MILLI;
        let arm2 = s_e * (p2 - l.eccentric.center).cross(m.n2) * MILLI;
        factors.map(|(ks, ki)| {
            // 1. Valve along u: m_v·a = F_pad − F_s + m_v·(g·u).
            let valve_spring = ks * spring_force;
            let pad = valve_spring - ks * valve_weight_u + ki * valve_inertia;
            // 2. Rocker about A: (Q−A)×(−F_pad u) + (P3−A)×(N3 n3) + (c−A)×m g = I_A α̈.
            let rocker =
                (ki * rocker_inertia + q.cross(u) * pad - ks * rocker_gravity) / rocker_arm;
            // 3. Lever: the rocker roller pushes it with −N3 n3 through P3.
            let f_ext = f_static * ks - m.n3 * rocker;
            let m_ext = ks * m_static - m3 * rocker;
            let rhs = Vector3::new(
                ki * f_inertia.x - f_ext.x,
                ki * f_inertia.y - f_ext.y,
                ki * m_inertia - m_ext,
            );
            let x = inv * rhs;
            Forces {
                pad,
                valve_spring,
                cam: x[0],
                eccentric: x[2],
                rocker,
                guide: x[1],
                cam_torque: arm1 * x[0],
                eccentric_torque: arm2 * x[2],
            }
        })
    }

    /// The forces at one position per newton of pad force alone (no spring, gravity or
    /// inertia): the valve → rocker → lever solve of [`Kinetostatics::split`] with the pad
    /// force as its only load. Every contact force is linear in the pad force, so an elastic
    /// model that finds a pad force `F` other than the rigid one has its contact forces at
    /// `split.at(ω) + (F − split.at(ω).pad)·pad_response` (the dynamics model does this).
    pub fn pad_response(&self, m: &Motion) -> Forces {
        let l = &self.mech.layout;
        let u = l.valve_direction;
        let a = l.rocker.pivot;
        let q = m.state.contact.rot.apply(l.rocker.pad_center - a);
        let rocker_arm = (m.p3 - a).cross(m.n3);
        let p1 = m.state.p1;
        let p2 = m.state.p2;
        let (g_at, gdir) = guide_reaction(l, m);
        let m3 = (m.p3 - p1).cross(m.n3);
        let mat = Matrix3::new(
            m.n1.x,
            gdir.x,
            m.n2.x,
            m.n1.y,
            gdir.y,
            m.n2.y,
            0.0,
            (g_at - p1).cross(gdir),
            (p2 - p1).cross(m.n2),
        );
        let inv = mat.try_inverse().unwrap_or(Matrix3::from_element(f64::NAN));
        let rocker = q.cross(u) / rocker_arm;
        let f_ext = -(m.n3 * rocker);
        let rhs = Vector3::new(-f_ext.x, -f_ext.y, m3 * rocker);
        let x = inv * rhs;
        let s_c = l.cam.sense.sign();
        let s_e = l.eccentric.sense.sign();
        Forces {
            pad: 1.0,
            valve_spring: 0.0,
            cam: x[0],
            eccentric: x[2],
            rocker,
            guide: x[1],
            cam_torque: s_c * (p1 - l.cam.center).cross(m.n1) * MILLI * x[0],
            eccentric_torque: s_e * (p2 - l.eccentric.center).cross(m.n2) * MILLI * x[2],
        }
    }

    /// The forces at one position, split into the static part and the part per ω²; the lever
    /// spring forces (static: N, or N·m for a torsion spring) go to `springs` (one per spring)
    /// when given.
    pub fn split(&self, m: &Motion, springs: Option<&mut [f64]>) -> SplitForces {
        let [static_part, inertial] = self.cases(m, [(1.0, 0.0), (0.0, 1.0)], springs);
        SplitForces {
            static_part,
            inertial,
        }
    }

    /// The forces at one position and cam speed `omega` (rad/s), solved directly with the
    /// accelerations at that speed (not through the split).
    pub fn forces_at(&self, m: &Motion, omega: f64) -> Forces {
        let [f] = self.cases(m, [(1.0, omega * omega)], None);
        f
    }

    /// Hertz factors at one position: `1/R* = 1/r_roller + κ_contour`.
    pub fn hertz(&self, m: &Motion) -> HertzFactors {
        let l = &self.mech.layout;
        let w = &self.input.widths;
        let f = |e: f64, width: f64, inv_r: f64| {
            if inv_r > 0.0 {
                e * inv_r / (PI * width)
            } else {
                f64::INFINITY
            }
        };
        HertzFactors {
            cam: f(
                self.e_star[0],
                w.cam_roller,
                1.0 / l.cam.roller_radius + m.cam_curvature,
            ),
            eccentric: f(
                self.e_star[1],
                w.eccentric_roller,
                1.0 / l.eccentric.roller_radius + m.eccentric_curvature,
            ),
            rocker: f(
                self.e_star[2],
                w.rocker_roller,
                1.0 / l.rocker.roller_radius + m.working_curvature,
            ),
            pad: f(self.e_star[3], w.pad, 1.0 / l.rocker.pad_radius),
        }
    }

    /// Rolling ratios |v_rel′|/r of the cam, eccentric and rocker rollers, per cam radian: the
    /// roller's angular speed relative to the body it rolls on, per unit cam speed.
    pub fn rolling(&self, m: &Motion) -> [f64; 3] {
        let l = &self.mech.layout;
        let s_c = l.cam.sense.sign();
        let p1 = m.state.p1;
        let cam = m.p1_d1 - (p1 - l.cam.center).perp() * s_c;
        let ecc = m.p2_d1 - (m.state.p2 - m.eccentric_center).perp() * m.eccentric_rate;
        let (_, v3, _) = m.rocker_point(l, l.rocker.roller_center);
        let rocker = v3 - (m.p1_d1 + (m.p3 - p1).perp() * m.lever_angle_d1);
        [
            cam.length() / l.cam.roller_radius,
            ecc.length() / l.eccentric.roller_radius,
            rocker.length() / l.rocker.roller_radius,
        ]
    }

    /// One revolution at `phase` (radians; the control angle for a static eccentric) in cam
    /// steps of `step` radians: the split forces, Hertz factors and rolling ratios at every
    /// position, and the limit speeds. Speed-independent: evaluate any speed with
    /// [`LoadsRun::at_speed`].
    ///
    /// # Errors
    ///
    /// A step that does not divide the revolution into at least 36 steps
    /// ([`KinematicsError::Option`]); a failed contact solve.
    pub fn run(&self, phase: f64, step: f64) -> Result<LoadsRun, KinematicsError> {
        let n_f = TAU / step;
        let n = n_f.round() as usize;
        if !(step > 0.0) || (n_f - n as f64).abs() > 1e-9 * n_f || n < 36 {
            return Err(KinematicsError::Option {
                field: "step",
                reason: format!(
                    "{}° must divide 360° into at least 36 steps",
                    step.to_degrees()
                ),
            });
        }
        let h = TAU / n as f64;
        let ns = self.input.lever_springs.len();
        let mut hint: Hint = self.mech.reference_hint();
        let mut run = LoadsRun {
            phase,
            eccentric_rotates: !self.mech.is_static(),
            cam_angle: Vec::with_capacity(n),
            lift: Vec::with_capacity(n),
            split: Vec::with_capacity(n),
            lever_springs: vec![0.0; n * ns],
            lever_spring_count: ns,
            hertz: Vec::with_capacity(n),
            rolling: Vec::with_capacity(n),
            limit: LimitSpeeds {
                pad: NO_LIMIT,
                cam: NO_LIMIT,
                eccentric: NO_LIMIT,
                rocker: NO_LIMIT,
                overall: (Contact::Pad, NO_LIMIT),
            },
            coil_bind_margin: None,
            friction: self.input.friction,
            margin: self.input.margin,
        };
        for i in 0..n {
            let theta = i as f64 * h;
            let state = self.mech.solve(theta, phase, &mut hint)?;
            let m = self.mech.motion(theta, phase, &state);
            let split = self.split(&m, Some(&mut run.lever_springs[i * ns..(i + 1) * ns]));
            run.cam_angle.push(theta);
            run.lift.push(m.lift);
            run.split.push(split);
            run.hertz.push(self.hertz(&m));
            run.rolling.push(self.rolling(&m));
        }
        run.limit = limit_speeds(&run.split, &run.cam_angle, self.input.margin);
        let v = &self.input.valve;
        if let (Some(inst), Some(bind)) = (v.installed_length, v.coil_bind_length) {
            let max_lift = run.lift.iter().copied().fold(0.0, f64::max);
            run.coil_bind_margin = Some(inst - max_lift - bind);
        }
        Ok(run)
    }
}

const NO_LIMIT: Extreme = Extreme {
    value: f64::INFINITY,
    at_deg: f64::NAN,
};

/// The cam speed (rad/s) at which `static + ω²·inertial` falls to `margin`, at one position:
/// 0 when it is below the margin already at rest, infinite when inertia never takes it there.
#[inline]
pub fn limit_omega(static_force: f64, inertial: f64, margin: f64) -> f64 {
    let reserve = static_force - margin;
    if reserve <= 0.0 {
        0.0
    } else if inertial < 0.0 {
        (reserve / -inertial).sqrt()
    } else {
        f64::INFINITY
    }
}

fn limit_speeds(split: &[SplitForces], angles: &[f64], margin: f64) -> LimitSpeeds {
    let mut best = [NO_LIMIT; 4];
    for (s, &th) in split.iter().zip(angles) {
        for (k, c) in Contact::ALL.iter().enumerate() {
            let w = limit_omega(c.of(&s.static_part), c.of(&s.inertial), margin);
            let rpm = rpm_of_omega(w);
            if rpm < best[k].value {
                best[k] = Extreme {
                    value: rpm,
                    at_deg: th.to_degrees(),
                };
            }
        }
    }
    let mut overall = (Contact::Pad, best[0]);
    for (k, c) in Contact::ALL.iter().enumerate() {
        if best[k].value < overall.1.value {
            overall = (*c, best[k]);
        }
    }
    LimitSpeeds {
        pad: best[0],
        cam: best[1],
        eccentric: best[2],
        rocker: best[3],
        overall,
    }
}

/// One revolution's loads at one phase, independent of speed (the ω² split).
#[derive(Clone, Debug, PartialEq)]
pub struct LoadsRun {
    /// Phase (or control angle), radians.
    pub phase: f64,
    /// Whether the eccentric rotates (its torque is a drive torque) or is static (a holding
    /// torque, left out of the total).
    pub eccentric_rotates: bool,
    /// Cam angles, radians, from 0 in equal steps.
    pub cam_angle: Vec<f64>,
    /// Valve lift, mm.
    pub lift: Vec<f64>,
    /// Forces per position, split as `static + ω²·inertial`.
    pub split: Vec<SplitForces>,
    /// Lever spring forces (N; N·m for a torsion spring), position-major: position `i`,
    /// spring `k` at `i·lever_spring_count + k`. Independent of speed.
    pub lever_springs: Vec<f64>,
    /// Number of lever springs.
    pub lever_spring_count: usize,
    /// Hertz factors per position.
    pub hertz: Vec<HertzFactors>,
    /// Rolling ratios (cam, eccentric, rocker roller) per position, see
    /// [`Kinetostatics::rolling`].
    pub rolling: Vec<[f64; 3]>,
    /// Limit speeds of the one-sided contacts (cam rpm) with the input's margin.
    pub limit: LimitSpeeds,
    /// Installed length − maximum lift − coil-bind length, mm, when both lengths are given
    /// (negative: the spring goes solid).
    pub coil_bind_margin: Option<f64>,
    friction: Option<super::input::Friction>,
    margin: f64,
}

/// The loads of one revolution at one phase and one speed.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadsSweep {
    /// Phase (or control angle), radians.
    pub phase: f64,
    /// Cam speed, rpm (engine speed 2×).
    pub rpm: f64,
    /// Cam speed, rad/s.
    pub omega: f64,
    /// Forces and frictionless torques per position (cam angles as in the [`LoadsRun`]).
    pub forces: Vec<Forces>,
    /// Friction torque per position (rolling resistance of the three rollers plus the bearing
    /// torques), N·m; zero without friction.
    pub friction_torque: Vec<f64>,
    /// Total drive torque per position: T_c + T_e (T_c alone with a static eccentric) +
    /// friction, N·m.
    pub total_torque: Vec<f64>,
    /// Hertz p_max per position, MPa.
    pub stress: Vec<Stresses>,
    /// Figures of the run.
    pub summary: LoadsSummary,
}

/// Smallest contact forces over a revolution, N, and where.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceExtremes {
    /// Pad on the valve tip.
    pub pad: Extreme,
    /// N1.
    pub cam: Extreme,
    /// N2.
    pub eccentric: Extreme,
    /// N3.
    pub rocker: Extreme,
    /// N_G (two-sided: reported, not a separation).
    pub guide: Extreme,
}

/// Largest Hertz pressures over a revolution, MPa, and where.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StressExtremes {
    /// Cam contour on the cam roller.
    pub cam: Extreme,
    /// Eccentric contour on the eccentric roller.
    pub eccentric: Extreme,
    /// Working curve on the rocker roller.
    pub rocker: Extreme,
    /// Pad on the valve tip.
    pub pad: Extreme,
}

/// Figures of a [`LoadsSweep`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadsSummary {
    /// Smallest force per contact and where.
    pub min_force: ForceExtremes,
    /// Largest guide force and where (N_G is two-sided).
    pub max_guide: Extreme,
    /// Largest Hertz pressure per contact and where.
    pub max_stress: StressExtremes,
    /// Camshaft torque.
    pub cam_torque: TorqueStats,
    /// Eccentric-shaft torque (holding torque for a static eccentric).
    pub eccentric_torque: TorqueStats,
    /// Total drive torque (with friction when given).
    pub total_torque: TorqueStats,
    /// The first one-sided contact whose smallest force falls below the margin at this speed,
    /// and where; `None` when every contact holds.
    pub separation: Option<(Contact, Extreme)>,
    /// Limit speeds (speed-independent, copied from the run).
    pub limit: LimitSpeeds,
    /// Coil-bind margin, mm, when the lengths are given.
    pub coil_bind_margin: Option<f64>,
}

fn extreme_by(values: impl Iterator<Item = f64>, angles: &[f64], larger: bool) -> Extreme {
    let mut best = Extreme {
        value: if larger {
            f64::NEG_INFINITY
        } else {
            f64::INFINITY
        },
        at_deg: f64::NAN,
    };
    for (v, &th) in values.zip(angles) {
        if (larger && v > best.value) || (!larger && v < best.value) {
            best = Extreme {
                value: v,
                at_deg: th.to_degrees(),
            };
        }
    }
    best
}

fn torque_stats(t: &[f64], angles: &[f64]) -> TorqueStats {
    TorqueStats {
        max: extreme_by(t.iter().copied(), angles, true),
        min: extreme_by(t.iter().copied(), angles, false),
        mean: t.iter().sum::<f64>() / t.len() as f64,
    }
}

#[inline]
fn hertz_p(force: f64, factor: f64) -> f64 {
    if force > 0.0 {
        (force * factor).sqrt()
    } else {
        0.0
    }
}

impl LoadsRun {
    /// The loads at cam speed `rpm` (cam revolutions per minute): forces from the split,
    /// stresses, torques with friction, and the summary.
    pub fn at_speed(&self, rpm: f64) -> LoadsSweep {
        let omega = omega_of_rpm(rpm);
        let w2 = omega * omega;
        let n = self.cam_angle.len();
        let mut forces = Vec::with_capacity(n);
        let mut friction_torque = Vec::with_capacity(n);
        let mut total_torque = Vec::with_capacity(n);
        let mut stress = Vec::with_capacity(n);
        let ecc_factor = if self.eccentric_rotates { 1.0 } else { 0.0 };
        for i in 0..n {
            let f = self.split[i]
                .static_part
                .add_scaled(w2, self.split[i].inertial);
            let fr = match &self.friction {
                None => 0.0,
                Some(c) => {
                    let r = &self.rolling[i];
                    MILLI
                        * (c.cam_roller * f.cam.abs() * r[0]
                            + c.eccentric_roller * f.eccentric.abs() * r[1]
                            + c.rocker_roller * f.rocker.abs() * r[2])
                        + c.cam_bearing
                        + ecc_factor * c.eccentric_bearing
                }
            };
            let h = &self.hertz[i];
            stress.push(Stresses {
                cam: hertz_p(f.cam, h.cam),
                eccentric: hertz_p(f.eccentric, h.eccentric),
                rocker: hertz_p(f.rocker, h.rocker),
                pad: hertz_p(f.pad, h.pad),
            });
            friction_torque.push(fr);
            total_torque.push(f.cam_torque + ecc_factor * f.eccentric_torque + fr);
            forces.push(f);
        }
        let a = &self.cam_angle;
        let min = |c: fn(&Forces) -> f64| extreme_by(forces.iter().map(c), a, false);
        let max_s = |c: fn(&Stresses) -> f64| extreme_by(stress.iter().map(c), a, true);
        let min_force = ForceExtremes {
            pad: min(|f| f.pad),
            cam: min(|f| f.cam),
            eccentric: min(|f| f.eccentric),
            rocker: min(|f| f.rocker),
            guide: min(|f| f.guide),
        };
        let separation = Contact::ALL.iter().find_map(|&c| {
            let e = match c {
                Contact::Pad => min_force.pad,
                Contact::Cam => min_force.cam,
                Contact::Eccentric => min_force.eccentric,
                Contact::Rocker => min_force.rocker,
            };
            (e.value < self.margin).then_some((c, e))
        });
        let cam_t: Vec<f64> = forces.iter().map(|f| f.cam_torque).collect();
        let ecc_t: Vec<f64> = forces.iter().map(|f| f.eccentric_torque).collect();
        let summary = LoadsSummary {
            min_force,
            max_guide: extreme_by(forces.iter().map(|f| f.guide), a, true),
            max_stress: StressExtremes {
                cam: max_s(|s| s.cam),
                eccentric: max_s(|s| s.eccentric),
                rocker: max_s(|s| s.rocker),
                pad: max_s(|s| s.pad),
            },
            cam_torque: torque_stats(&cam_t, a),
            eccentric_torque: torque_stats(&ecc_t, a),
            total_torque: torque_stats(&total_torque, a),
            separation,
            limit: self.limit,
            coil_bind_margin: self.coil_bind_margin,
        };
        LoadsSweep {
            phase: self.phase,
            rpm,
            omega,
            forces,
            friction_torque,
            total_torque,
            stress,
            summary,
        }
    }

    /// Lever spring `k`'s force at position `i` (N; N·m for a torsion spring).
    pub fn lever_spring(&self, i: usize, k: usize) -> f64 {
        self.lever_springs[i * self.lever_spring_count + k]
    }
}
