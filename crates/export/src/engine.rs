//! The gas-exchange sweep of `hvvt engine` (docs/engine.md) as text, CSV, JSON and SVG
//! charts: one row per operating point, the traces of each periodic cycle, and the charts p–V,
//! mass flows, residual gas against phase, pumping work against residual gas and trapped
//! fresh charge against phase.

use crate::plot::{label_number, render_svg, Chart, LimitLine, Series};
use crate::table::Table;
use crate::ExportError;
use hvvt_engine::{OperatingPoint, Window};
use serde_json::{json, Value};

/// The residual gas fraction where the paper's Figure 15 window starts.
pub const RESIDUAL_WINDOW_FROM: f64 = 0.12;

/// `engine_phase_65.0.csv` (the label is the phase, degrees).
pub fn trace_file_name(label: f64) -> String {
    format!("engine_phase_{label:.1}.csv")
}

/// The periodic cycle's traces: crank angle (from gas-exchange TDC), volume, pressure,
/// temperature, burned fraction, intake and exhaust mass flow.
pub fn trace_table(p: &OperatingPoint) -> Table {
    let t = &p.cycle.trace;
    let mut out = Table::new(&[
        "crank_angle_deg",
        "volume_cm3",
        "pressure_bar",
        "temperature_k",
        "burned_fraction",
        "intake_flow_g_s",
        "exhaust_flow_g_s",
    ]);
    for i in 0..t.crank_deg.len() {
        out.push(vec![
            t.crank_deg[i],
            t.volume[i] * 1e6,
            t.pressure[i] / 1e5,
            t.temperature[i],
            t.burned_fraction[i],
            t.intake_flow[i] * 1e3,
            t.exhaust_flow[i] * 1e3,
        ]);
    }
    out
}

/// The sweep as a text table, one row per point, and the residual window under it.
pub fn summary_text(points: &[OperatingPoint], window: Option<&Window>) -> String {
    let mut s = format!(
        "{:>8} {:>9} {:>10} {:>10} {:>8} {:>9} {:>9} {:>8} {:>8} {:>7}\n",
        "phase°",
        "p_in bar",
        "trapped mg",
        "fresh mg",
        "xr %",
        "vol.eff",
        "IMEPn bar",
        "PMEP bar",
        "BMEP bar",
        "cycles"
    );
    for p in points {
        let c = &p.cycle;
        s.push_str(&format!(
            "{:>8.2} {:>9.4} {:>10.3} {:>10.3} {:>8.3} {:>9.4} {:>9.4} {:>8.4} {:>8.4} {:>7}\n",
            p.label,
            p.intake_pressure / 1e5,
            c.trapped_mass * 1e6,
            c.trapped_fresh * 1e6,
            100.0 * c.residual_fraction,
            c.volumetric_efficiency,
            c.imep_net / 1e5,
            c.pmep / 1e5,
            c.bmep / 1e5,
            c.cycles
        ));
    }
    if let Some(w) = window {
        s.push_str(&match w.from_label {
            Some(f) => format!(
                "residual gas from {:.0} % at phase {:.2}° to {:.2} % at {:.2}°: {:.2}° of phase\n",
                100.0 * RESIDUAL_WINDOW_FROM,
                f,
                100.0 * w.max_value,
                w.max_label,
                (w.max_label - f).abs()
            ),
            None => format!(
                "residual gas does not cross {:.0} % within the phases run (largest {:.2} % at phase {:.2}°)\n",
                100.0 * RESIDUAL_WINDOW_FROM,
                100.0 * w.max_value,
                w.max_label
            ),
        });
    }
    s
}

/// The sweep as JSON: per point the figures (SI units named in the keys) and conservation
/// errors, and the residual window.
pub fn summary_json(points: &[OperatingPoint], window: Option<&Window>) -> Value {
    let pts: Vec<Value> = points
        .iter()
        .map(|p| {
            let c = &p.cycle;
            json!({
                "phase_deg": p.label,
                "intake_pressure_bar": p.intake_pressure / 1e5,
                "trapped_mass_mg": c.trapped_mass * 1e6,
                "trapped_fresh_mg": c.trapped_fresh * 1e6,
                "residual_fraction": c.residual_fraction,
                "volumetric_efficiency": c.volumetric_efficiency,
                "delivery_ratio": c.delivery_ratio,
                "imep_gross_bar": c.imep_gross / 1e5,
                "imep_net_bar": c.imep_net / 1e5,
                "pmep_bar": c.pmep / 1e5,
                "fmep_bar": c.fmep / 1e5,
                "bmep_bar": c.bmep / 1e5,
                "peak_pressure_bar": c.peak_pressure.0 / 1e5,
                "peak_pressure_deg": c.peak_pressure.1,
                "intake_in_mg": c.flows.intake_in * 1e6,
                "intake_backflow_mg": c.flows.intake_back * 1e6,
                "exhaust_out_mg": c.flows.exhaust_out * 1e6,
                "exhaust_backflow_mg": c.flows.exhaust_back * 1e6,
                "fresh_lost_mg": c.flows.fresh_lost * 1e6,
                "heat_released_j": c.heat_released,
                "wall_heat_j": c.wall_heat,
                "mass_error": c.mass_error,
                "energy_error": c.energy_error,
                "cycles": c.cycles,
                "load_evaluations": p.evaluations,
            })
        })
        .collect();
    let win = window.map(|w| {
        json!({
            "from_fraction": RESIDUAL_WINDOW_FROM,
            "from_phase_deg": w.from_label,
            "max_fraction": w.max_value,
            "max_phase_deg": w.max_label,
            "width_deg": w.width(),
        })
    });
    json!({ "points": pts, "residual_window": win })
}

/// A chart's SVG, named for the error.
fn svg(name: &str, chart: &Chart) -> Result<String, ExportError> {
    render_svg(chart, 720, 480).map_err(|source| ExportError::Plot {
        name: name.into(),
        source,
    })
}

fn phase_name(label: f64) -> String {
    format!("φ = {}°", label_number(label))
}

/// At most `n` points spread over the sweep (the first and last among them), for the charts
/// that draw one curve per point.
fn spread(points: &[OperatingPoint], n: usize) -> Vec<&OperatingPoint> {
    if points.len() <= n {
        return points.iter().collect();
    }
    (0..n)
        .map(|i| &points[i * (points.len() - 1) / (n - 1)])
        .collect()
}

/// The charts: `(file name, SVG)` for p–V, mass flows, residual gas against phase, pumping
/// work against residual gas, trapped fresh charge against phase.
///
/// # Errors
///
/// A chart that cannot be rendered.
pub fn charts(
    points: &[OperatingPoint],
    window: Option<&Window>,
) -> Result<Vec<(String, String)>, ExportError> {
    let mut out = Vec::new();
    let shown = spread(points, 5);
    let mut pv = Chart::new(
        "p–V of the periodic cycle",
        "volume, cm³",
        "pressure, bar (log)",
    );
    let mut flows = Chart::new(
        "valve mass flows",
        "crank angle from gas-exchange TDC, deg",
        "mass flow, g/s (intake + in, exhaust + out)",
    );
    for p in &shown {
        let t = &p.cycle.trace;
        pv.series.push(Series::line(
            phase_name(p.label),
            t.volume
                .iter()
                .zip(&t.pressure)
                .map(|(v, pr)| (v * 1e6, (pr / 1e5).log10()))
                .collect(),
        ));
        let wrap = |a: f64| (a + 360.0).rem_euclid(720.0) - 360.0;
        let mut pts_i: Vec<(f64, f64)> = t
            .crank_deg
            .iter()
            .zip(&t.intake_flow)
            .map(|(a, m)| (wrap(*a), m * 1e3))
            .collect();
        let mut pts_e: Vec<(f64, f64)> = t
            .crank_deg
            .iter()
            .zip(&t.exhaust_flow)
            .map(|(a, m)| (wrap(*a), m * 1e3))
            .collect();
        pts_i.sort_by(|a, b| a.0.total_cmp(&b.0));
        pts_e.sort_by(|a, b| a.0.total_cmp(&b.0));
        flows.series.push(Series::line(
            format!("intake {}", phase_name(p.label)),
            pts_i,
        ));
        flows.series.push(Series::line(
            format!("exhaust {}", phase_name(p.label)),
            pts_e,
        ));
    }
    pv.y_label = "log₁₀ pressure / bar".into();
    flows.x_range = Some((-360.0, 360.0));
    out.push(("engine_pv.svg".to_string(), svg("engine p–V", &pv)?));
    out.push((
        "engine_flows.svg".to_string(),
        svg("engine mass flows", &flows)?,
    ));
    let mut res = Chart::new(
        "residual gas against phase",
        "phase, deg",
        "residual gas mass fraction, %",
    );
    res.series.push(Series::line(
        "residual gas",
        points
            .iter()
            .map(|p| (p.label, 100.0 * p.cycle.residual_fraction))
            .collect(),
    ));
    res.limits
        .push(LimitLine::horizontal("12 %", 100.0 * RESIDUAL_WINDOW_FROM));
    if let Some(f) = window.and_then(|w| w.from_label) {
        res.limits.push(LimitLine::vertical("window start", f));
    }
    out.push((
        "engine_residual.svg".to_string(),
        svg("engine residual gas", &res)?,
    ));
    let mut pump = Chart::new(
        "pumping work against residual gas",
        "residual gas mass fraction, %",
        "PMEP, bar",
    );
    pump.series.push(Series::markers(
        "PMEP",
        points
            .iter()
            .map(|p| (100.0 * p.cycle.residual_fraction, p.cycle.pmep / 1e5))
            .collect(),
    ));
    out.push((
        "engine_pumping.svg".to_string(),
        svg("engine pumping work", &pump)?,
    ));
    let mut fresh = Chart::new(
        "trapped fresh charge against phase",
        "phase, deg",
        "trapped fresh charge, mg",
    );
    fresh.series.push(Series::line(
        "fresh charge",
        points
            .iter()
            .map(|p| (p.label, p.cycle.trapped_fresh * 1e6))
            .collect(),
    ));
    out.push((
        "engine_fresh.svg".to_string(),
        svg("engine fresh charge", &fresh)?,
    ));
    Ok(out)
}

/// The report section of a sweep: what the model is, the table, the residual window and the
/// charts (Figure 15 of the paper in kind for an exhaust design with a second event).
///
/// # Errors
///
/// A chart that cannot be rendered.
pub fn report_section(
    points: &[OperatingPoint],
    window: Option<&Window>,
    engine_note: &str,
) -> Result<crate::report::Section, ExportError> {
    use crate::report::{Block, Section};
    let mut blocks = vec![
        Block::Paragraph(format!(
            "Gas exchange of one cylinder driven by the designed lift at each phase (0-D model, \
             docs/engine.md): {engine_note}"
        )),
        Block::Pre(summary_text(points, window)),
    ];
    for (_, svg) in charts(points, window)? {
        blocks.push(Block::Svg(svg));
    }
    Ok(Section {
        heading: "Engine loop: residual gas, charge and pumping work over the phase".into(),
        blocks,
    })
}
