//! An SVG quick look of a [`Drawing`]: one group per layer in the layer's colour, geometry in
//! millimetres with y flipped to point up, strokes scaled to the drawing's size.

use crate::dxf::{Drawing, Entity};
use hvvt_geometry::arcfit::Segment;
use hvvt_geometry::Point;
use std::fmt::Write as _;

/// The RGB colour shown for an AutoCAD colour index (the first nine; others grey).
pub fn aci_rgb(aci: u8) -> &'static str {
    match aci {
        1 => "#e00000",
        2 => "#c8a000",
        3 => "#00a000",
        4 => "#00a0a0",
        5 => "#0000e0",
        6 => "#c000c0",
        8 => "#808080",
        9 => "#c0c0c0",
        _ => "#000000",
    }
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn seg_d(d: &mut String, s: &Segment, move_to: bool) {
    let p = s.start();
    if move_to {
        let _ = write!(d, "M {} {} ", p.x, p.y);
    }
    match *s {
        Segment::Line { end, .. } => {
            let _ = write!(d, "L {} {} ", end.x, end.y);
        }
        Segment::Arc { radius, end, .. } => {
            let sweep = s.sweep();
            let large = u8::from(sweep.abs() > std::f64::consts::PI);
            // In the unflipped model frame a positive sweep is counter-clockwise, SVG's
            // "positive angle" direction; the group's y flip then shows it correctly.
            let pos = u8::from(sweep > 0.0);
            let _ = write!(
                d,
                "A {radius} {radius} 0 {large} {pos} {} {} ",
                end.x, end.y
            );
        }
    }
}

/// The drawing as an SVG document (width and height in mm, y up as in the drawing).
pub fn to_svg(drawing: &Drawing) -> String {
    let (lo, hi) = drawing
        .bounds()
        .unwrap_or((Point::ORIGIN, Point::new(1.0, 1.0)));
    let size = (hi.x - lo.x).max(hi.y - lo.y).max(1e-3);
    let margin = 0.05 * size;
    let (x0, y0) = (lo.x - margin, lo.y - margin);
    let (w, h) = (hi.x - lo.x + 2.0 * margin, hi.y - lo.y + 2.0 * margin);
    let stroke = size / 600.0;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}mm\" height=\"{h}mm\" \
         viewBox=\"{x0} {} {w} {h}\">",
        -(y0 + h)
    );
    let mut names: Vec<(String, u8)> = drawing
        .layers
        .iter()
        .map(|l| (l.name.clone(), l.color))
        .collect();
    if drawing.entities.iter().any(|e| e.layer() == "0") {
        names.push(("0".to_string(), 7));
    }
    for (name, color) in names {
        let rgb = aci_rgb(color);
        let _ = writeln!(
            out,
            "<g id=\"{}\" stroke=\"{rgb}\" fill=\"none\" stroke-width=\"{stroke}\">",
            esc(&name)
        );
        let mut texts = String::new();
        let _ = writeln!(out, "<g transform=\"scale(1,-1)\">");
        for e in drawing.on_layer(&name) {
            match e {
                Entity::Segment { segment, .. } => {
                    let mut d = String::new();
                    seg_d(&mut d, segment, true);
                    let _ = writeln!(out, "<path d=\"{}\"/>", d.trim_end());
                }
                Entity::Path { path, .. } => {
                    let mut d = String::new();
                    for (i, s) in path.segments.iter().enumerate() {
                        seg_d(&mut d, s, i == 0);
                    }
                    if path.closed {
                        d.push('Z');
                    }
                    let _ = writeln!(out, "<path d=\"{}\"/>", d.trim_end());
                }
                Entity::Circle { center, radius, .. } => {
                    let _ = writeln!(
                        out,
                        "<circle cx=\"{}\" cy=\"{}\" r=\"{radius}\"/>",
                        center.x, center.y
                    );
                }
                Entity::Text {
                    at, height, text, ..
                } => {
                    // Text outside the flipped group so that it reads the right way up.
                    let _ = writeln!(
                        texts,
                        "<text x=\"{}\" y=\"{}\" font-size=\"{height}\" font-family=\"sans-serif\" \
                         fill=\"{rgb}\" stroke=\"none\">{}</text>",
                        at.x,
                        -at.y,
                        esc(text)
                    );
                }
            }
        }
        let _ = writeln!(out, "</g>");
        out.push_str(&texts);
        let _ = writeln!(out, "</g>");
    }
    out.push_str("</svg>\n");
    out
}
