//! A whole synthesised design: layout, working curve, cam and eccentric.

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
    /// Valve lift wanted with the cam at maximum, over the eccentric angle.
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
    /// Resolves the layout and synthesises working curve, cam and eccentric (DESIGN §3).
    ///
    /// # Errors
    ///
    /// Any [`SynthesisError`] of the steps, naming the field or the disk angle.
    pub fn synthesize(input: &DesignInput) -> Result<Design, SynthesisError> {
        let (layout, derivations) = Layout::resolve(&input.layout)?;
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
        let eccentric = synthesize_eccentric(
            &layout,
            &working,
            |t| input.eccentric_lift.eval(t).v,
            input.step,
        )?;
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
    pub fn event_window(&self) -> Option<(f64, f64)> {
        let open = self
            .cam_lift
            .pieces()
            .into_iter()
            .find(|p| p.kind == PieceKind::Rise && p.from_mm <= 1e-12)?
            .start_rad;
        let close = self
            .eccentric_lift
            .pieces()
            .into_iter()
            .rev()
            .find(|p| p.kind == PieceKind::Fall && p.to_mm <= 1e-12)?
            .end_rad;
        Some((open, close))
    }
}
