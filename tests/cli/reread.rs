//! The exported discs, re-read from their DXF files and simulated (issue 3): the reference is
//! exported with the binary, the CONTOUR arcs of `cam_disc.dxf` and `eccentric_disc.dxf` are
//! read back with the export crate's DXF reader (`hvvt_export::dxf_read`), each disc's pitch curve is rebuilt from
//! the arcs alone (offset outward by the roller radius, exact for an arc, then sampled as a
//! polar curve about the shaft) and put into the reference mechanism in place of the
//! synthesised one.
//!
//! What the lift shows: a normal error `e` of a pitch curve moves the valve by `g·e`, where
//! `g` is the lift ratio times the obliquity of the guide (or axle circle) against the pitch
//! curve: measured, `g` is up to 1.42 for the cam (V_max/H1 = 9/8) and 2.40 for the eccentric
//! (V_max/H2 = 9/4.59). The fitter leaves the base circles and plateaus as two arcs each, off
//! the shaft centre by up to 5 µm, so one disk's plateau error adds to the other's flank error.
//! At the default 0.5 µm tolerance the worst lift deviation is 1.51 µm (eccentric alone
//! 1.17 µm): the 1 µm does not hold there, and the first test asserts the deviation
//! against that budget instead. The reference therefore sets `export.tolerance = 0.0002`,
//! below the 0.26 µm the gains require, and the second test asserts 1 µm on the discs exported
//! as the spec says.
//!
//! Frame: `app::export_outputs` fits the contour in the disk frame itself (origin on the shaft
//! axis, the synthesis frame's axes) and `part::cam_disc` writes it untouched (no rotation, no
//! mirror; a clockwise contour would only be reversed), with the keyway datum at +y and the
//! lift-zero mark at the polar angle of the first pitch sample. The test reads the centre mark,
//! the datum line and the zero mark back and checks exactly that before it trusts the frame.

use crate::{hvvt, profile, reference};
use hvvt_export::dxf_read::{self, DxfEntity};
use hvvt_geometry::{wrap_angle, Point, PolarCurve, Vec2};
use hvvt_kinematics::{Eccentric, Mechanism, Run, RunOptions};
use hvvt_synthesis::DiskProfile;
use std::f64::consts::{FRAC_PI_2, TAU};
use std::path::Path;

/// The bound of the issue: lift of the re-read mechanism against the synthesised one, mm.
const LIFT_BOUND: f64 = 0.001;

/// Polar samples of the rebuilt pitch curve per revolution (0.01°). The arcs' curvature jumps at
/// the joints; a C2 spline through samples `h` apart smooths a jump `J` of `ρ″` with an error
/// of order `J·h²` (h = 1.7e-4 rad): measured below against the arcs themselves, under 1e-8 mm.
const PITCH_SAMPLES: usize = 36_000;

/// Margin on the pitch comparison, mm: the normal distance is taken as `|Δρ|·cos μ`, exact to
/// `O(Δρ² tan μ / ρ)` ≈ 1e-14 mm, plus the rebuilt spline's own interpolation error, asserted
/// below 1e-7 mm.
const PITCH_MARGIN: f64 = 1e-7;

/// The export tolerance at which the 1 µm lift bound is asserted, mm.
const TIGHT: f64 = 0.0002;

/// The entities, as the export crate's DXF reader gives them (the reader `hvvt inspect` uses).
type Ent = DxfEntity;

/// A group's number, failing the test when missing.
trait Num {
    fn f(&self, code: i32) -> f64;
}

impl Num for DxfEntity {
    fn f(&self, code: i32) -> f64 {
        self.number(code).unwrap_or_else(|e| panic!("{e}"))
    }
}

/// The entities of a DXF file (R12 or R2000 ASCII: pairs of lines, group code then value).
fn entities(text: &str) -> Vec<Ent> {
    dxf_read::entities(text).expect("an ASCII DXF")
}

/// One piece of the contour as read, oriented along the chain (counter-clockwise about the
/// shaft): an arc about `center` from angle `from` sweeping `sweep` (negative: clockwise,
/// concave), or a line.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Piece {
    Arc {
        center: Point,
        radius: f64,
        from: f64,
        sweep: f64,
    },
    Line {
        start: Point,
        end: Point,
    },
}

impl Piece {
    fn start(&self) -> Point {
        match *self {
            Piece::Arc {
                center,
                radius,
                from,
                ..
            } => center + Vec2::from_angle(from) * radius,
            Piece::Line { start, .. } => start,
        }
    }

    fn end(&self) -> Point {
        match *self {
            Piece::Arc {
                center,
                radius,
                from,
                sweep,
            } => center + Vec2::from_angle(from + sweep) * radius,
            Piece::Line { end, .. } => end,
        }
    }

    fn start_tangent(&self) -> Vec2 {
        match *self {
            Piece::Arc { from, sweep, .. } => Vec2::from_angle(from).perp() * sweep.signum(),
            Piece::Line { start, end } => (end - start).normalize(),
        }
    }

    fn end_tangent(&self) -> Vec2 {
        match *self {
            Piece::Arc { from, sweep, .. } => {
                Vec2::from_angle(from + sweep).perp() * sweep.signum()
            }
            Piece::Line { start, end } => (end - start).normalize(),
        }
    }

    /// The piece offset by `d` to its right (outward for a counter-clockwise chain): an arc
    /// about the same centre with radius `R + d` (convex) or `R − d` (concave), exactly.
    fn offset_right(&self, d: f64) -> Piece {
        match *self {
            Piece::Arc {
                center,
                radius,
                from,
                sweep,
            } => {
                let r = radius + d * sweep.signum();
                assert!(
                    r > 0.0,
                    "concave arc of radius {radius} mm under the roller"
                );
                Piece::Arc {
                    center,
                    radius: r,
                    from,
                    sweep,
                }
            }
            Piece::Line { start, end } => {
                let n = -(end - start).normalize().perp();
                Piece::Line {
                    start: start + n * d,
                    end: end + n * d,
                }
            }
        }
    }

    /// Where the ray from the origin at polar angle `psi` meets the piece, as a distance.
    fn ray(&self, psi: f64) -> f64 {
        let u = Vec2::from_angle(psi);
        match *self {
            Piece::Arc {
                center,
                radius,
                sweep,
                ..
            } => {
                // |ρu − c|² = R²: the far root on a convex arc (the disk lies inside the
                // circle), the near root on a concave one.
                let c = center.to_vec2();
                let b = u.dot(c);
                let disc = b * b - c.length_squared() + radius * radius;
                assert!(disc >= 0.0, "the ray at {psi} misses the arc");
                b + sweep.signum() * disc.sqrt()
            }
            Piece::Line { start, end } => {
                let n = (end - start).perp();
                n.dot(start.to_vec2()) / n.dot(u)
            }
        }
    }
}

/// One re-read contour, oriented counter-clockwise about the shaft in file order.
fn contour(ents: &[Ent]) -> Vec<Piece> {
    let mut pieces = Vec::new();
    for e in ents.iter().filter(|e| e.layer() == "CONTOUR") {
        // The extrusion direction, if written, must be +z: a −z arc would be mirrored.
        if e.get(230).is_some() {
            assert_eq!(e.f(230), 1.0, "{}: extrusion is not +z", e.kind);
        }
        let piece = match e.kind.as_str() {
            "ARC" => {
                let center = Point::new(e.f(10), e.f(20));
                let radius = e.f(40);
                let (a0, a1) = (e.f(50).to_radians(), e.f(51).to_radians());
                let s = (a1 - a0).rem_euclid(TAU);
                let p = center + Vec2::from_angle(a0) * radius;
                let q = center + Vec2::from_angle(a1) * radius;
                // A star-shaped counter-clockwise contour runs forward in polar angle about the
                // shaft on every piece: that decides whether the chain runs 50 → 51 (convex) or
                // 51 → 50 (concave, written with its ends swapped).
                if wrap_angle(q.to_vec2().angle() - p.to_vec2().angle()) > 0.0 {
                    Piece::Arc {
                        center,
                        radius,
                        from: a0,
                        sweep: s,
                    }
                } else {
                    Piece::Arc {
                        center,
                        radius,
                        from: a1,
                        sweep: -s,
                    }
                }
            }
            "LINE" => {
                let a = Point::new(e.f(10), e.f(20));
                let b = Point::new(e.f(11), e.f(21));
                if a.to_vec2().cross(b.to_vec2()) > 0.0 {
                    Piece::Line { start: a, end: b }
                } else {
                    Piece::Line { start: b, end: a }
                }
            }
            other => panic!("CONTOUR holds a {other}"),
        };
        pieces.push(piece);
    }
    assert!(!pieces.is_empty(), "no CONTOUR entities");
    pieces
}

/// Largest gap (mm) and tangent angle (rad) between neighbours of a closed chain.
fn joints(chain: &[Piece]) -> (f64, f64) {
    let n = chain.len();
    let mut gap = 0.0f64;
    let mut angle = 0.0f64;
    for i in 0..n {
        let (a, b) = (chain[i], chain[(i + 1) % n]);
        gap = gap.max(a.end().distance(b.start()));
        let (t, u) = (a.end_tangent(), b.start_tangent());
        angle = angle.max(t.cross(u).atan2(t.dot(u)).abs());
    }
    (gap, angle)
}

/// A chain that runs forward in polar angle, with the unwrapped polar angle of each piece's
/// start, for finding the piece under a ray.
struct Polar {
    pieces: Vec<Piece>,
    starts: Vec<f64>,
}

impl Polar {
    fn new(pieces: Vec<Piece>) -> Polar {
        let mut starts = Vec::with_capacity(pieces.len());
        let mut total = 0.0;
        for (i, p) in pieces.iter().enumerate() {
            let a = p.start().to_vec2().angle();
            let b = p.end().to_vec2().angle();
            let step = wrap_angle(b - a);
            assert!(step > 0.0, "piece {i} runs backward about the shaft");
            starts.push(if i == 0 { a } else { starts[0] + total });
            total += step;
        }
        assert!(
            (total - TAU).abs() < 1e-9,
            "the contour turns {total} rad about the shaft, not once"
        );
        Polar { pieces, starts }
    }

    /// Radius of the chain at polar angle `psi`.
    fn radius(&self, psi: f64) -> f64 {
        let t = self.starts[0] + (psi - self.starts[0]).rem_euclid(TAU);
        let k = self.starts.partition_point(|&s| s <= t).max(1) - 1;
        self.pieces[k].ray(psi)
    }
}

/// The frame of a disc drawing, read from its REFERENCE layer: the centre mark's crossing, the
/// keyway datum's direction and the lift-zero mark's direction.
fn frame(ents: &[Ent]) -> (Point, f64, f64) {
    let lines: Vec<(Point, Point)> = ents
        .iter()
        .filter(|e| e.layer() == "REFERENCE" && e.kind == "LINE")
        .map(|e| (Point::new(e.f(10), e.f(20)), Point::new(e.f(11), e.f(21))))
        .collect();
    assert_eq!(lines.len(), 4, "centre mark (2), datum, zero mark");
    let mid = |(a, b): (Point, Point)| Point::new(0.5 * (a.x + b.x), 0.5 * (a.y + b.y));
    let centre = mid(lines[0]);
    assert_eq!(centre, mid(lines[1]), "the centre mark's lines cross");
    assert_eq!(lines[2].0, centre, "the datum line starts at the centre");
    let datum = (lines[2].1 - centre).angle();
    let zero = (lines[3].0 - centre).angle();
    (centre, datum, zero)
}

/// The text of the NOTES layer, one line per entity.
fn notes(ents: &[Ent]) -> Vec<String> {
    ents.iter()
        .filter(|e| e.layer() == "NOTES" && e.kind == "TEXT")
        .map(|e| e.get(1).unwrap_or("").to_string())
        .collect()
}

/// A number following `key` in one of the notes.
fn note_number(lines: &[String], key: &str) -> f64 {
    let line = lines
        .iter()
        .find(|l| l.contains(key))
        .unwrap_or_else(|| panic!("no note with {key:?}: {lines:?}"));
    let rest = &line[line.find(key).unwrap() + key.len()..];
    let num: String = rest
        .trim_start()
        .chars()
        .take_while(|c| c.is_ascii_digit() || *c == '.' || *c == '-')
        .collect();
    num.parse()
        .unwrap_or_else(|_| panic!("{key:?} in {line:?} has no number"))
}

/// Re-reads one disc drawing and rebuilds its pitch curve, checking it on the way against the
/// synthesised disk: chain closed and tangent-continuous, the frame the disk frame, and the
/// rebuilt pitch within the fit tolerance of the synthesised one.
fn reread(name: &str, text: &str, disk: &DiskProfile, tol: f64) -> (PolarCurve, Vec<Piece>) {
    let ents = entities(text);
    let lines = notes(&ents);

    // The frame: origin on the shaft, keyway datum at +y (the app's convention), the lift zero
    // at the first pitch sample's polar angle. A drawing turned by δ about the shaft would be
    // undone by turning the arcs back by δ; it is 0 here and checked to be so.
    let (centre, datum, zero) = frame(&ents);
    assert_eq!(
        centre,
        Point::ORIGIN,
        "{name}: the centre mark is off the origin"
    );
    let turn = wrap_angle(datum - FRAC_PI_2);
    assert!(
        turn.abs() < 1e-15,
        "{name}: the datum is turned by {turn} rad"
    );
    let zero_err = wrap_angle(zero - disk.samples[0].psi);
    assert!(
        zero_err.abs() < 1e-12,
        "{name}: zero mark off by {zero_err} rad"
    );
    let zero_note = note_number(&lines, "LIFT ZERO:");
    let zero_from_note = wrap_angle((zero_note.to_radians() + FRAC_PI_2) - disk.samples[0].psi);
    assert!(
        zero_from_note.abs() <= 0.6e-4f64.to_radians(),
        "{name}: the LIFT ZERO note ({zero_note}°) is off by {zero_from_note} rad"
    );
    let sense = if matches!(disk.sense, hvvt_synthesis::Sense::Ccw) {
        "ROTATION: counter-clockwise"
    } else {
        "ROTATION: clockwise"
    };
    assert!(
        lines.iter().any(|l| l.starts_with(sense)),
        "{name}: no {sense:?} note in {lines:?}"
    );
    let roller = note_number(&lines, "ROLLER RADIUS");
    assert_eq!(roller, disk.roller_radius, "{name}: roller radius note");
    let note_tol = note_number(&lines, "FIT TOLERANCE:");
    assert_eq!(note_tol, tol, "{name}: tolerance note");

    // The contour, closed and tangent-continuous as far as the file's numbers carry: each
    // joint is recomputed from centre, radius and angle in degrees on both sides.
    let chain = contour(&ents);
    let arcs = chain
        .iter()
        .filter(|p| matches!(p, Piece::Arc { .. }))
        .count();
    let (gap, angle) = joints(&chain);
    eprintln!(
        "{name}: {} pieces ({arcs} arcs), largest joint gap {gap:.2e} mm, largest joint angle {angle:.2e} rad",
        chain.len()
    );
    assert!(gap <= 1e-9, "{name}: chain not closed (gap {gap:.3e} mm)");
    assert!(
        angle <= 1e-9,
        "{name}: chain not tangent-continuous ({angle:.3e} rad)"
    );

    // The pitch: the chain offset outward by the roller radius, exactly, then sampled.
    let pitch_chain = Polar::new(chain.iter().map(|p| p.offset_right(roller)).collect());
    let angles: Vec<f64> = (0..PITCH_SAMPLES)
        .map(|k| k as f64 * TAU / PITCH_SAMPLES as f64)
        .collect();
    let radii: Vec<f64> = angles.iter().map(|&a| pitch_chain.radius(a)).collect();
    let pitch = PolarCurve::new(&angles, &radii).expect("rebuilt pitch curve");

    // Against the arcs themselves, midway between the samples: the spline's own error.
    let mut spline_err = 0.0f64;
    // Against the synthesised pitch: normal distance |Δρ|·cos μ, tan μ = ρ′/ρ.
    let mut exact_dev = (0.0f64, 0.0);
    let mut spline_dev = (0.0f64, 0.0);
    let mut radial = 0.0f64;
    for k in 0..2 * PITCH_SAMPLES {
        let psi = k as f64 * TAU / (2 * PITCH_SAMPLES) as f64;
        let exact = pitch_chain.radius(psi);
        let built = pitch.radius(psi).v;
        if k % 2 == 1 {
            spline_err = spline_err.max((built - exact).abs());
        }
        let j = disk.pitch.radius(psi);
        let cos_mu = j.v / j.v.hypot(j.d1);
        radial = radial.max((exact - j.v).abs());
        let d = (exact - j.v).abs() * cos_mu;
        if d > exact_dev.0 {
            exact_dev = (d, psi);
        }
        let d = (built - j.v).abs() * cos_mu;
        if d > spline_dev.0 {
            spline_dev = (d, psi);
        }
    }
    eprintln!(
        "{name}: rebuilt pitch vs synthesised: normal {:.4e} mm at psi {:.2}° (arcs), {:.4e} mm (spline of {PITCH_SAMPLES}), radial {radial:.4e} mm; spline vs arcs {spline_err:.2e} mm",
        exact_dev.0,
        exact_dev.1.to_degrees(),
        spline_dev.0,
    );
    assert!(
        spline_err <= 1e-7,
        "{name}: the spline through the re-read pitch is {spline_err:.3e} mm off the arcs"
    );
    assert!(
        exact_dev.0 <= tol + PITCH_MARGIN && spline_dev.0 <= tol + PITCH_MARGIN,
        "{name}: rebuilt pitch {:.4e} / {:.4e} mm off the synthesised one (tolerance {tol})",
        exact_dev.0,
        spline_dev.0
    );
    (pitch, chain)
}

/// Exports the reference with `args` into `dir` and returns the two disc drawings' text.
fn export(dir: &Path, args: &[&str]) -> (String, String) {
    let spec = profile("opening-duration.toml");
    let mut all = vec![
        "export",
        spec.to_str().unwrap(),
        "--dxf",
        dir.to_str().unwrap(),
    ];
    all.extend_from_slice(args);
    let out = hvvt(&all);
    assert!(
        out.status.success(),
        "export failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
    (read("cam_disc.dxf"), read("eccentric_disc.dxf"))
}

/// |Δlift| at every cam angle of two runs.
fn deviation(a: &Run, b: &Run) -> Vec<f64> {
    a.lift
        .iter()
        .zip(&b.lift)
        .map(|(x, y)| (x - y).abs())
        .collect()
}

/// The largest entry and the cam angle of it, degrees (runs at the default 0.1° step).
fn worst(d: &[f64]) -> (f64, f64) {
    d.iter().enumerate().fold(
        (0.0, 0.0),
        |m, (i, &x)| if x > m.0 { (x, i as f64 * 0.1) } else { m },
    )
}

/// The pitch curve moved outward along its normal by `d` (to first order in `d`: the radius at
/// each polar angle grows by `d / cos μ`).
fn shifted(p: &PolarCurve, d: f64) -> PolarCurve {
    let angles: Vec<f64> = (0..PITCH_SAMPLES)
        .map(|k| k as f64 * TAU / PITCH_SAMPLES as f64)
        .collect();
    let radii: Vec<f64> = angles
        .iter()
        .map(|&a| {
            let j = p.radius(a);
            j.v + d * j.v.hypot(j.d1) / j.v
        })
        .collect();
    PolarCurve::new(&angles, &radii).unwrap()
}

/// The reference mechanism with the cam and/or the eccentric pitch curve replaced.
fn with(mech: &Mechanism, cam: Option<&PolarCurve>, ecc: Option<&PolarCurve>) -> Mechanism {
    let Eccentric::Rotating(_) = &mech.eccentric else {
        panic!("the reference has a rotating eccentric");
    };
    let mut m = mech.clone();
    if let Some(c) = cam {
        m.cam = c.clone();
    }
    if let Some(e) = ecc {
        m.eccentric = Eccentric::Rotating(e.clone());
    }
    m
}

/// Second-order slack of the lift budget, mm. The budget is linear in the pitch error `e`; the
/// transfer ramp is quadratic at zero lift, `v ≈ V_max·m·u²/u_r` with `u = h/H`, so next to the
/// zero-lift corner `Δv` has a term `½ v″ e²` the budget lacks: `v″ = 2·V_max·m/(u_r·H²)` is
/// 2.9 /mm for the cam (H1 = 8 mm) and 8.8 /mm for the eccentric (H2 = 4.59 mm), and with
/// `e ≤ 0.5 µm / cos 30°` the two give 2.0e-6 mm together. The 2 % on the budget itself covers
/// the `O(e·κ)` terms away from zero lift (the roller's contact point moving along the curve).
const BUDGET_SLACK: f64 = 2.5e-6;

/// Phases of the reference's usable range simulated, degrees.
const PHASES: [f64; 3] = [85.0, 100.0, 120.0];

/// At the default tolerance (0.5 µm) the re-read discs (R12 and R2000) rebuild the pitch
/// curves within the tolerance, and the lift moves by no more than the fit error allows
/// through the mechanism: at each cam angle, the sum over both disks of the lift change from
/// moving that disk's pitch curve outward by the tolerance (the first-order worst case of a
/// normal error bounded by the tolerance). The figure against 1 µm is printed.
#[test]
fn reread_discs_stay_within_the_fit_budget_at_the_default_tolerance() {
    let (design, mech) = reference();
    let tol = 0.0005;
    let dir = tempfile::tempdir().unwrap();
    let (cam12, ecc12) = export(&dir.path().join("r12"), &["--tolerance", "0.0005"]);
    let (cam20, ecc20) = export(
        &dir.path().join("r2000"),
        &["--format", "r2000", "--tolerance", "0.0005"],
    );
    assert!(cam12.contains("AC1009") && cam20.contains("AC1015"));
    let (cam, cam_chain) = reread("cam (R12)", &cam12, &design.cam, tol);
    let (ecc, ecc_chain) = reread("eccentric (R12)", &ecc12, &design.eccentric, tol);
    // R2000 carries handles and subclass markers around the same numbers: the same chain.
    let (_, cam_chain20) = reread("cam (R2000)", &cam20, &design.cam, tol);
    let (_, ecc_chain20) = reread("eccentric (R2000)", &ecc20, &design.eccentric, tol);
    assert_eq!(cam_chain, cam_chain20, "cam: R12 and R2000 differ");
    assert_eq!(ecc_chain, ecc_chain20, "eccentric: R12 and R2000 differ");

    let Eccentric::Rotating(ecc_pitch) = &mech.eccentric else {
        panic!("the reference has a rotating eccentric");
    };
    let cam_only = with(mech, Some(&cam), None);
    let ecc_only = with(mech, None, Some(&ecc));
    let both = with(mech, Some(&cam), Some(&ecc));
    let cam_out = with(mech, Some(&shifted(&mech.cam, tol)), None);
    let ecc_out = with(mech, None, Some(&shifted(ecc_pitch, tol)));
    let opts = RunOptions::default();
    let (mut measured, mut budget) = (0.0f64, 0.0f64);
    let (mut gain_cam, mut gain_ecc) = (0.0f64, 0.0f64);
    for phase in PHASES {
        let p = phase.to_radians();
        let run = |m: &Mechanism| Run::simulate(m, p, &opts).unwrap();
        let base = run(mech);
        let dc = deviation(&base, &run(&cam_only));
        let de = deviation(&base, &run(&ecc_only));
        let db = deviation(&base, &run(&both));
        let bc = deviation(&base, &run(&cam_out));
        let be = deviation(&base, &run(&ecc_out));
        let (wc, ac) = worst(&dc);
        let (we, ae) = worst(&de);
        let (wb, ab) = worst(&db);
        let sum: Vec<f64> = bc.iter().zip(&be).map(|(x, y)| x + y).collect();
        let (ws, as_) = worst(&sum);
        gain_cam = gain_cam.max(worst(&bc).0 / tol);
        gain_ecc = gain_ecc.max(worst(&be).0 / tol);
        eprintln!(
            "phase {phase}°: |Δlift| re-read cam {wc:.4e} mm at {ac:.1}°, eccentric {we:.4e} mm at {ae:.1}°, both {wb:.4e} mm at {ab:.1}°; budget {ws:.4e} mm at {as_:.1}°"
        );
        for (i, (&d, &b)) in db.iter().zip(&sum).enumerate() {
            assert!(
                d <= 1.02 * b + BUDGET_SLACK,
                "phase {phase}°, cam angle {:.1}°: |Δlift| {d:.4e} mm over the budget {b:.4e} mm",
                i as f64 * 0.1
            );
        }
        measured = measured.max(wb);
        budget = budget.max(ws);
    }
    eprintln!(
        "re-read at {tol} mm: worst |Δlift| {measured:.4e} mm, budget {budget:.4e} mm; lift per mm of pitch error: cam {gain_cam:.3}, eccentric {gain_ecc:.3}; 1 µm needs a tolerance below {:.3e} mm",
        LIFT_BOUND / (gain_cam + gain_ecc)
    );
}

/// The bound: exported at `TIGHT` (chosen from the gains measured above), re-read and
/// simulated, the discs give the same valve lift within 1 µm at every cam angle.
#[test]
fn reread_discs_give_the_same_lift_within_1_um() {
    let (design, mech) = reference();
    let dir = tempfile::tempdir().unwrap();
    // The reference's own export.tolerance is TIGHT: exported as the spec says.
    let (cam_text, ecc_text) = export(dir.path(), &[]);
    let (cam, _) = reread("cam (tight)", &cam_text, &design.cam, TIGHT);
    let (ecc, _) = reread("eccentric (tight)", &ecc_text, &design.eccentric, TIGHT);
    let both = with(mech, Some(&cam), Some(&ecc));
    let opts = RunOptions::default();
    let mut overall = 0.0f64;
    for phase in PHASES {
        let p = phase.to_radians();
        let base = Run::simulate(mech, p, &opts).unwrap();
        let (w, at) = worst(&deviation(&base, &Run::simulate(&both, p, &opts).unwrap()));
        eprintln!("phase {phase}°: |Δlift| {w:.4e} mm at {at:.1}° (tolerance {TIGHT} mm)");
        overall = overall.max(w);
    }
    eprintln!(
        "re-read at {TIGHT} mm: worst lift deviation {overall:.4e} mm (bound {LIFT_BOUND} mm)"
    );
    assert!(
        overall <= LIFT_BOUND,
        "the re-read discs move the valve {overall:.4e} mm off the synthesised lift"
    );
}
