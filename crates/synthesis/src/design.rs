//! A whole synthesised design: layout, working curve, cam and eccentric.

use crate::disk::{static_eccentric_profile, StaticEccentric};
use crate::lift::{LiftCurve, PieceKind};
use crate::{
    synthesize_cam, synthesize_eccentric, Derivation, DiskProfile, Layout, LayoutInput,
    SynthesisError, WorkingCurve,
};

/// What the synthesis needs beyond the layout.
#[derive(Clone, Debug)]
pub struct DesignInput {
    /// The layout as given.
    pub layout: LayoutInput,
    /// Valve lift wanted with the eccentric at maximum, over the cam angle.
    pub cam_lift: LiftCurve,
    /// Valve lift wanted with the cam at maximum, over the eccentric angle. For a static
    /// eccentric (`layout.static_eccentric`) this is unused by the synthesis; give the constant
    /// V_max (what the eccentric at its full-lift setting delivers), see
    /// [`LiftCurve::from_table`].
    pub eccentric_lift: LiftCurve,
    /// Disk-angle spacing of the synthesised pitch points, radians.
    pub step: f64,
    /// Spline pieces of the working curve's lift area.
    pub working_intervals: usize,
}

/// A synthesised design.
#[derive(Clone, Debug)]
pub struct Design {
    /// The resolved layout.
    pub layout: Layout,
    /// How derived values came about.
    pub derivations: Vec<Derivation>,
    /// The working curve.
    pub working: WorkingCurve,
    /// The cam.
    pub cam: DiskProfile,
    /// The eccentric.
    pub eccentric: DiskProfile,
    /// The cam's input curve.
    pub cam_lift: LiftCurve,
    /// The eccentric's input curve.
    pub eccentric_lift: LiftCurve,
}

impl Design {
    /// Resolves the layout and synthesises working curve, cam and eccentric (docs/conventions.md: Synthesis).
    ///
    /// # Errors
    ///
    /// Any [`SynthesisError`] of the steps, naming the field or the disk angle.
    pub fn synthesize(input: &DesignInput) -> Result<Design, SynthesisError> {
        let (layout, derivations) = Layout::resolve(&input.layout)?;
        Design::from_layout(layout, derivations, input)
    }

    /// Synthesises working curve, cam and eccentric on an already resolved `layout`
    /// (`input.layout` is not used): for a second path to the same design, e.g. a layout whose
    /// guide on P1 is solved by the gate-roller Newton system instead of its closed form.
    ///
    /// # Errors
    ///
    /// As [`Design::synthesize`], after the layout.
    pub fn from_layout(
        layout: Layout,
        derivations: Vec<Derivation>,
        input: &DesignInput,
    ) -> Result<Design, SynthesisError> {
        for (curve, field) in [
            (&input.cam_lift, "cam"),
            (&input.eccentric_lift, "eccentric"),
        ] {
            if (curve.max_lift() - layout.valve_max_lift).abs() > 1e-9 {
                return Err(SynthesisError::InputCurve {
                    curve: field.into(),
                    segment: None,
                    reason: format!(
                        "reaches {} mm, but the valve's maximum lift is {} mm: each disk must carry the valve to full lift with the other at maximum",
                        curve.max_lift(),
                        layout.valve_max_lift
                    ),
                });
            }
        }
        let working = WorkingCurve::synthesize(&layout, input.working_intervals)?;
        let cam = synthesize_cam(&layout, |t| input.cam_lift.eval(t).v, input.step)?;
        let eccentric = match &layout.static_eccentric {
            Some(se) => {
                check_static_base_circle(&layout, &working, se)?;
                static_eccentric_profile(&layout, se, input.step)?
            }
            None => synthesize_eccentric(
                &layout,
                &working,
                |t| input.eccentric_lift.eval(t).v,
                input.step,
            )?,
        };
        Ok(Design {
            layout,
            derivations,
            working,
            cam,
            eccentric,
            cam_lift: input.cam_lift.clone(),
            eccentric_lift: input.eccentric_lift.clone(),
        })
    }

    /// The intended event for zero-lift integrity: the cam angle where the cam's first rise
    /// from zero starts, and the eccentric angle where its last fall to zero ends (radians).
    /// With a static eccentric the second is the cam angle where the cam's last fall to zero
    /// ends (the window does not move with the control angle).
    pub fn event_window(&self) -> Option<(f64, f64)> {
        let closing = if self.layout.static_eccentric.is_some() {
            &self.cam_lift
        } else {
            &self.eccentric_lift
        };
        let open = self
            .cam_lift
            .pieces()
            .into_iter()
            .find(|p| p.kind == PieceKind::Rise && p.from_mm <= 1e-12)?
            .start_rad;
        let close = closing
            .pieces()
            .into_iter()
            .rev()
            .find(|p| p.kind == PieceKind::Fall && p.to_mm <= 1e-12)?
            .end_rad;
        Some((open, close))
    }
}

/// Zero-lift integrity of a static eccentric on the cam's base circle: at every control angle
/// of the range (sampled at 0.25° and at both ends) the rocker roller must sit on the zero-lift
/// arc with the cam on its base circle, so that the valve lift is exactly 0 there.
///
/// # Errors
///
/// [`SynthesisError::Layout`] on `eccentric.control` naming the first control angle where the
/// valve would lift on the base circle, or a jam.
fn check_static_base_circle(
    layout: &Layout,
    working: &WorkingCurve,
    se: &StaticEccentric,
) -> Result<(), SynthesisError> {
    let (a, b) = se.control;
    let n = (((b - a) / 0.25f64.to_radians()).ceil() as usize).max(1);
    for k in 0..=n {
        let g = a + (b - a) * k as f64 / n as f64;
        let pose = layout.pose_static(0.0, g).map_err(|e| {
            SynthesisError::layout(
                "eccentric.control",
                format!(
                    "the lever cannot reach the eccentric circle at control angle {:.2}° with the cam on its base circle: {e}",
                    g.to_degrees()
                ),
            )
        })?;
        let c = working.rocker_contact(layout, &pose, 0.0).map_err(|e| {
            SynthesisError::geometry("base-circle check of the static eccentric", e)
        })?;
        if c.u.is_some() {
            return Err(SynthesisError::layout(
                "eccentric.control",
                format!(
                    "at control angle {:.2}° the valve lifts {:.6} mm with the cam on its base circle: the eccentric turns the lever past the transition point into the lift area (control angles must turn it the other way: change eccentric.sense or the range; 0° is the full-lift setting)",
                    g.to_degrees(),
                    c.lift
                ),
            ));
        }
    }
    Ok(())
}
