//! PNG pictures of the program's SVG figures, rendered in-process with `resvg` (usvg parses,
//! tiny-skia rasterises, fontdb finds the system fonts for the text).
//!
//! Fonts: the figures ask for `sans-serif`; it is mapped to the first installed of DejaVu Sans,
//! Liberation Sans, Noto Sans, Arial and FreeSans (Debian's `fonts-dejavu-core` is enough), else
//! to any installed face. With no font at all the text would silently vanish from the
//! pictures, so that is refused, naming the package to install.

use crate::ExportError;
use resvg::{tiny_skia, usvg};
use std::sync::{Arc, OnceLock};

/// The families tried, in order, for the figures' `sans-serif`.
const SANS: [&str; 5] = [
    "DejaVu Sans",
    "Liberation Sans",
    "Noto Sans",
    "Arial",
    "FreeSans",
];

/// The system fonts, loaded once per process (a few ms; shared by every figure).
fn fonts() -> &'static Arc<usvg::fontdb::Database> {
    static DB: OnceLock<Arc<usvg::fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_system_fonts();
        let has = |name: &str| {
            db.faces()
                .any(|f| f.families.iter().any(|(fam, _)| fam == name))
        };
        let sans = SANS
            .iter()
            .find(|n| has(n))
            .map(|n| n.to_string())
            .or_else(|| {
                db.faces()
                    .next()
                    .and_then(|f| f.families.first().map(|(n, _)| n.clone()))
            });
        if let Some(s) = sans {
            db.set_sans_serif_family(s);
        }
        Arc::new(db)
    })
}

/// The PNG of `svg` at `width` × `height` px (the SVG scaled to fit; pixels it does not paint
/// stay transparent — the report's figures paint their own white background). `name` names
/// the figure in errors.
///
/// # Errors
///
/// [`ExportError::InvalidDrawing`]: the SVG does not parse, the size is zero or too large
/// (over 16384 px a side), no font is installed, or the PNG cannot be encoded.
pub fn svg_to_png(name: &str, svg: &str, width: u32, height: u32) -> Result<Vec<u8>, ExportError> {
    let bad = |why: String| ExportError::InvalidDrawing(format!("figure {name}: {why}"));
    if width == 0 || height == 0 || width > 16384 || height > 16384 {
        return Err(bad(format!(
            "{width} x {height} px is not a picture size (1 to 16384 px a side)"
        )));
    }
    let db = fonts();
    if db.is_empty() {
        return Err(bad(
            "no font is installed for the figures' text (install Debian's fonts-dejavu-core)"
                .into(),
        ));
    }
    let opts = usvg::Options {
        fontdb: Arc::clone(db),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &opts).map_err(|e| bad(format!("SVG: {e}")))?;
    let mut pixmap = tiny_skia::Pixmap::new(width, height)
        .ok_or_else(|| bad(format!("{width} x {height} px: no memory for the picture")))?;
    let size = tree.size();
    let scale = (width as f32 / size.width()).min(height as f32 / size.height());
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap.encode_png().map_err(|e| bad(format!("PNG: {e}")))
}

/// Every figure's PNG as `(name.png, bytes)`, in the figures' order, rendered in parallel; the
/// error is the first in that order.
///
/// # Errors
///
/// As [`svg_to_png`].
pub fn figures_to_png(
    figures: &[crate::design_report::Figure],
) -> Result<Vec<(String, Vec<u8>)>, ExportError> {
    use rayon::prelude::*;
    let all: Vec<_> = figures
        .par_iter()
        .map(|f| {
            Ok((
                format!("{}.png", f.name),
                svg_to_png(&f.name, &f.svg, f.width, f.height)?,
            ))
        })
        .collect();
    all.into_iter().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reads back the size and one pixel of a PNG (tiny-skia decodes what it encoded).
    fn decode(png: &[u8]) -> tiny_skia::Pixmap {
        tiny_skia::Pixmap::decode_png(png).expect("a PNG")
    }

    #[test]
    fn shapes_land_where_the_svg_puts_them() {
        // A red left half, a blue right half, at twice the SVG's size.
        let svg = r##"<svg xmlns="http://www.w3.org/2000/svg" width="40" height="20">
            <rect x="0" y="0" width="20" height="20" fill="#ff0000"/>
            <rect x="20" y="0" width="20" height="20" fill="#0000ff"/></svg>"##;
        let p = decode(&svg_to_png("t", svg, 80, 40).expect("png"));
        assert_eq!((p.width(), p.height()), (80, 40));
        let px = |x: u32, y: u32| {
            let c = p.pixel(x, y).expect("pixel");
            (c.red(), c.green(), c.blue(), c.alpha())
        };
        assert_eq!(px(10, 20), (255, 0, 0, 255));
        assert_eq!(px(70, 20), (0, 0, 255, 255));
    }

    #[test]
    fn text_is_drawn_with_an_installed_font() {
        let blank = r##"<svg xmlns="http://www.w3.org/2000/svg" width="200" height="60">
            <rect width="200" height="60" fill="white"/></svg>"##;
        let text = r##"<svg xmlns="http://www.w3.org/2000/svg" width="200" height="60"
            font-family="sans-serif"><rect width="200" height="60" fill="white"/>
            <text x="10" y="40" font-size="30" fill="black">lift mm</text></svg>"##;
        let dark = |svg: &str| {
            let p = decode(&svg_to_png("t", svg, 200, 60).expect("png"));
            p.pixels().iter().filter(|c| c.red() < 128).count()
        };
        assert_eq!(dark(blank), 0);
        // The glyphs cover a good part of their box (a missing font would leave none).
        assert!(dark(text) > 300, "{} dark pixels", dark(text));
    }

    #[test]
    fn bad_input_is_refused_with_the_figure_named() {
        let e = svg_to_png("lift", "<svg", 10, 10).expect_err("bad SVG");
        assert!(e.to_string().contains("figure lift: SVG"), "{e}");
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="4" height="4"/>"#;
        let e = svg_to_png("lift", svg, 0, 10).expect_err("zero size");
        assert!(e.to_string().contains("0 x 10 px"), "{e}");
    }
}
