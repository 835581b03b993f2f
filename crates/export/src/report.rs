//! The HTML report: one self-contained HTML5 file with headings, text, inline SVG plots and
//! tables.
//!
//! The page loads nothing: the style sheet is inline, plots are inline `<svg>` elements, and a
//! `Content-Security-Policy` meta tag forbids every external resource, so a report that tried to
//! load one would show the violation in the browser console (which `tests/browser/check_report.py`
//! treats as a failure).
//!
//! Two tiny inline scripts, both wrapped in `try`, make the page testable in a headless browser:
//!
//! * in `<head>`, an `error` listener counts script errors into
//!   `<html data-script-errors="N" data-last-error="…">` (absent when there were none);
//! * at the end of `<body>`, `document.body.dataset.ready = "1"` and `data-height` (the page's
//!   scroll height in CSS pixels, used to size a full-page screenshot).
//!
//! A DOM dump that lacks `data-ready="1"` on `<body>` means the scripts did not run to the end.

use std::fmt::Write as _;

use crate::plot::escape_xml;

/// A report: a title and its sections, rendered with [`Report::to_html`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Report {
    /// Page title and top-level heading.
    pub title: String,
    /// Sections in order; each gets an entry in the table of contents.
    pub sections: Vec<Section>,
}

/// One section of a [`Report`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Section {
    /// Section heading (`<h2>`).
    pub heading: String,
    /// Content in order.
    pub blocks: Vec<Block>,
}

/// A piece of section content.
#[derive(Debug, Clone, PartialEq)]
pub enum Block {
    /// A paragraph of plain text (escaped).
    Paragraph(String),
    /// An inline SVG document, e.g. from [`crate::plot::render_svg`]. It is inserted verbatim
    /// (only an XML prolog or doctype is dropped), so it must come from a trusted renderer.
    Svg(String),
    /// A table of plain-text cells (escaped).
    Table {
        /// Column headings.
        header: Vec<String>,
        /// Rows of cells; a row may be shorter than the header.
        rows: Vec<Vec<String>>,
        /// Optional CSS class per row, parallel to `rows` (missing entries mean none). The style
        /// sheet highlights `"fail"` (red), `"warn"` (amber) and `"pass"` (green).
        row_class: Vec<Option<String>>,
    },
    /// Preformatted plain text (escaped), e.g. a spec excerpt or the `hvvt check` table.
    Pre(String),
}

/// The inline style sheet.
const STYLE: &str = "\
:root { color-scheme: light; }
body { font-family: system-ui, -apple-system, 'Segoe UI', Roboto, sans-serif; margin: 0 auto;
  padding: 1.5rem 2rem 3rem; max-width: 1100px; color: #1b1b1b; background: #fff; line-height: 1.45; }
h1 { font-size: 1.7rem; border-bottom: 2px solid #1f77b4; padding-bottom: .3rem; }
h2 { font-size: 1.3rem; margin-top: 2.2rem; border-bottom: 1px solid #ddd; padding-bottom: .2rem; }
nav ol { margin: .3rem 0 0 1.2rem; padding: 0; }
nav a { color: #1f5f99; text-decoration: none; }
nav a:hover { text-decoration: underline; }
figure.plot { margin: 1rem 0; }
figure.plot svg { max-width: 100%; height: auto; display: block; border: 1px solid #e4e4e4; }
table { border-collapse: collapse; margin: 1rem 0; font-size: .92rem; }
th, td { border: 1px solid #ccc; padding: .25rem .6rem; text-align: left; vertical-align: top; }
th { background: #f1f4f8; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
tr.fail td { background: #fde2e2; color: #8a1010; font-weight: 600; }
tr.warn td { background: #fff3cd; }
tr.pass td { background: #e8f5e9; }
pre { background: #f6f8fa; border: 1px solid #e1e4e8; padding: .7rem; overflow-x: auto;
  font-size: .88rem; }
footer { margin-top: 3rem; font-size: .8rem; color: #777; }
@media print { nav { display: none; } h2 { break-after: avoid; } figure.plot { break-inside: avoid; } }
";

/// Records script errors on `<html>`; must run before any other script.
const ERROR_SCRIPT: &str = "\
(function () {
  try {
    var n = 0;
    window.addEventListener('error', function (e) {
      try {
        n += 1;
        var d = document.documentElement;
        d.setAttribute('data-script-errors', String(n));
        d.setAttribute('data-last-error', String(e && e.message ? e.message : e));
      } catch (_) {}
    });
  } catch (_) {}
})();
";

/// Marks the page as fully loaded and records its height.
const READY_SCRIPT: &str = "\
(function () {
  try {
    var b = document.body;
    b.setAttribute('data-height', String(Math.ceil(document.documentElement.scrollHeight)));
    b.setAttribute('data-ready', '1');
  } catch (_) {}
})();
";

/// Content security policy: nothing may be loaded from anywhere; inline style and script only.
const CSP: &str = "default-src 'none'; style-src 'unsafe-inline'; script-src 'unsafe-inline'; \
img-src data:; font-src data:; base-uri 'none'; form-action 'none'";

impl Report {
    /// A report with a title and no sections.
    pub fn new(title: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            sections: Vec::new(),
        }
    }

    /// Renders the report as one self-contained HTML5 document (UTF-8).
    ///
    /// Section `i` (counting from 1) gets the id `section-i` and an entry in the table of
    /// contents; every plot is wrapped in `<figure class="plot">`.
    pub fn to_html(&self) -> String {
        let title = escape_xml(&self.title);
        let mut h = String::new();
        h.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
        let _ = writeln!(
            h,
            "<meta http-equiv=\"Content-Security-Policy\" content=\"{CSP}\">"
        );
        h.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
        h.push_str("<meta name=\"generator\" content=\"hvvt\">\n");
        let _ = writeln!(h, "<title>{title}</title>");
        let _ = writeln!(h, "<script>\n{ERROR_SCRIPT}</script>");
        let _ = writeln!(h, "<style>\n{STYLE}</style>\n</head>\n<body>");
        let _ = writeln!(h, "<h1>{title}</h1>");

        if !self.sections.is_empty() {
            h.push_str("<nav aria-label=\"Contents\"><strong>Contents</strong>\n<ol>\n");
            for (i, s) in self.sections.iter().enumerate() {
                let _ = writeln!(
                    h,
                    "<li><a href=\"#section-{}\">{}</a></li>",
                    i + 1,
                    escape_xml(&s.heading)
                );
            }
            h.push_str("</ol>\n</nav>\n");
        }

        for (i, s) in self.sections.iter().enumerate() {
            let _ = writeln!(
                h,
                "<section id=\"section-{}\">\n<h2>{}</h2>",
                i + 1,
                escape_xml(&s.heading)
            );
            for block in &s.blocks {
                write_block(&mut h, block);
            }
            h.push_str("</section>\n");
        }

        let _ = writeln!(
            h,
            "<footer>Generated by hvvt {}.</footer>",
            env!("CARGO_PKG_VERSION")
        );
        let _ = writeln!(h, "<script>\n{READY_SCRIPT}</script>\n</body>\n</html>");
        h
    }
}

fn write_block(h: &mut String, block: &Block) {
    match block {
        Block::Paragraph(text) => {
            let _ = writeln!(h, "<p>{}</p>", escape_xml(text));
        }
        Block::Pre(text) => {
            let _ = writeln!(h, "<pre>{}</pre>", escape_xml(text));
        }
        Block::Svg(svg) => {
            let _ = writeln!(
                h,
                "<figure class=\"plot\">\n{}\n</figure>",
                strip_prolog(svg)
            );
        }
        Block::Table {
            header,
            rows,
            row_class,
        } => {
            h.push_str("<table>\n");
            if !header.is_empty() {
                h.push_str("<thead><tr>");
                for cell in header {
                    let _ = write!(h, "<th>{}</th>", escape_xml(cell));
                }
                h.push_str("</tr></thead>\n");
            }
            h.push_str("<tbody>\n");
            for (i, row) in rows.iter().enumerate() {
                match row_class.get(i).and_then(Option::as_deref) {
                    Some(class) => {
                        let _ = write!(h, "<tr class=\"{}\">", escape_xml(class));
                    }
                    None => h.push_str("<tr>"),
                }
                for cell in row {
                    if looks_numeric(cell) {
                        let _ = write!(h, "<td class=\"num\">{}</td>", escape_xml(cell));
                    } else {
                        let _ = write!(h, "<td>{}</td>", escape_xml(cell));
                    }
                }
                h.push_str("</tr>\n");
            }
            h.push_str("</tbody>\n</table>\n");
        }
    }
}

/// Drops a leading XML declaration, doctype or comments before the root element.
fn strip_prolog(svg: &str) -> &str {
    let mut s = svg.trim_start();
    loop {
        let end = if s.starts_with("<?") {
            s.find("?>").map(|e| e + 2)
        } else if s.starts_with("<!--") {
            s.find("-->").map(|e| e + 3)
        } else if s.starts_with("<!") {
            s.find('>').map(|e| e + 1)
        } else {
            None
        };
        match end {
            Some(e) => s = s[e..].trim_start(),
            None => return s.trim_end(),
        }
    }
}

/// Whether a cell is a number, possibly signed and followed by a unit or percent sign
/// (`"-26.0"`, `"+3.1 mm"`, `"12 %"`); such cells are right-aligned.
fn looks_numeric(cell: &str) -> bool {
    let first = cell.split_whitespace().next().unwrap_or("");
    let number = first.trim_end_matches('%');
    !number.is_empty() && number.parse::<f64>().is_ok_and(f64::is_finite)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::{render_svg, Chart, LimitLine, Series};

    #[test]
    fn escapes_text_everywhere() {
        let report = Report {
            title: "<b>Report</b> & \"quotes\"".into(),
            sections: vec![Section {
                heading: "a < b".into(),
                blocks: vec![
                    Block::Paragraph("x > y & <script>alert(1)</script>".into()),
                    Block::Pre("if a < b && c > d {}".into()),
                    Block::Table {
                        header: vec!["<h>".into()],
                        rows: vec![vec!["'v'".into()]],
                        row_class: vec![Some("fail\" onclick=\"x".into())],
                    },
                ],
            }],
        };
        let html = report.to_html();
        assert!(html.contains("<title>&lt;b&gt;Report&lt;/b&gt; &amp; &quot;quotes&quot;</title>"));
        assert!(html.contains("<h2>a &lt; b</h2>"));
        assert!(html.contains("<p>x &gt; y &amp; &lt;script&gt;alert(1)&lt;/script&gt;</p>"));
        assert!(html.contains("<pre>if a &lt; b &amp;&amp; c &gt; d {}</pre>"));
        assert!(html.contains("<th>&lt;h&gt;</th>"));
        assert!(html.contains("<td>&#39;v&#39;</td>"));
        assert!(html.contains("<tr class=\"fail&quot; onclick=&quot;x\">"));
        assert!(!html.contains("alert(1)</script>"));
        // Only the two inline scripts of the template.
        assert_eq!(html.matches("<script>").count(), 2);
    }

    #[test]
    fn structure_is_complete_and_self_contained() {
        let svg = format!(
            "<?xml version=\"1.0\"?>\n{}",
            render_svg(&chart(), 600, 400).expect("svg")
        );
        let report = Report {
            title: "T".into(),
            sections: vec![
                Section {
                    heading: "Plots".into(),
                    blocks: vec![Block::Svg(svg)],
                },
                Section {
                    heading: "Check".into(),
                    blocks: vec![Block::Table {
                        header: vec!["limit".into(), "value".into()],
                        rows: vec![
                            vec!["a".into(), "1.0".into()],
                            vec!["b".into(), "-26 mm/rad²".into()],
                        ],
                        row_class: vec![None],
                    }],
                },
            ],
        };
        let html = report.to_html();
        assert!(html.starts_with("<!DOCTYPE html>\n<html lang=\"en\">"));
        assert!(html.trim_end().ends_with("</html>"));
        assert!(html.contains("<meta charset=\"utf-8\">"));
        assert!(html.contains("Content-Security-Policy"));
        assert!(html.contains("<a href=\"#section-1\">Plots</a>"));
        assert!(html.contains("<section id=\"section-2\">"));
        assert!(html.contains("<figure class=\"plot\">\n<svg class=\"hvvt-plot\""));
        assert!(!html.contains("<?xml"));
        assert!(html.contains("<tr><td>a</td><td class=\"num\">1.0</td></tr>"));
        assert!(html.contains("<td class=\"num\">-26 mm/rad²</td>"));
        assert!(html.contains("data-ready"));
        // No external resources.
        for needle in ["http://", "https://", "src=", "<link", "@import", "url("] {
            let outside_svg_ns = html.replace("xmlns=\"http://www.w3.org/2000/svg\"", "");
            assert!(!outside_svg_ns.contains(needle), "found {needle}");
        }
        check_balanced_html(&html);
    }

    #[test]
    fn numeric_cells() {
        assert!(looks_numeric("70"));
        assert!(looks_numeric("+3.5 mm"));
        assert!(looks_numeric("12 %"));
        assert!(!looks_numeric("cam"));
        assert!(!looks_numeric(""));
        assert!(!looks_numeric("NaN"));
        assert!(!looks_numeric("inf"));
    }

    #[test]
    fn prolog_is_stripped() {
        assert_eq!(
            strip_prolog("<?xml version=\"1.0\"?>\n<!DOCTYPE svg>\n<!-- c -->\n<svg/>\n"),
            "<svg/>"
        );
        assert_eq!(strip_prolog("<svg></svg>"), "<svg></svg>");
    }

    /// Checks that HTML tags are balanced (void elements excepted, script and style skipped).
    fn check_balanced_html(doc: &str) {
        const VOID: [&str; 6] = ["meta", "link", "br", "img", "hr", "input"];
        let mut stack: Vec<String> = Vec::new();
        let mut rest = doc;
        while let Some(lt) = rest.find('<') {
            let after = &rest[lt + 1..];
            let gt = after.find('>').expect("unterminated tag");
            let tag = &after[..gt];
            rest = &after[gt + 1..];
            if tag.starts_with('!') || tag.starts_with('?') {
                continue;
            }
            if let Some(name) = tag.strip_prefix('/') {
                let open = stack.pop().expect("closing tag without opening tag");
                assert_eq!(open, name.trim(), "mismatched closing tag");
                continue;
            }
            let name: String = tag
                .chars()
                .take_while(|c| !c.is_whitespace() && *c != '/')
                .collect();
            if VOID.contains(&name.as_str()) || tag.ends_with('/') {
                continue;
            }
            if name == "script" || name == "style" {
                let close = format!("</{name}>");
                let end = rest.find(&close).expect("raw text element closed");
                rest = &rest[end + close.len()..];
                continue;
            }
            stack.push(name);
        }
        assert!(stack.is_empty(), "unclosed tags: {stack:?}");
    }

    /// Writes a sample report to the path in `HVVT_SAMPLE_REPORT` (for the browser check in
    /// `tests/browser/check_report.py`); does nothing when the variable is unset.
    #[test]
    fn sample_report() {
        let report = sample();
        let html = report.to_html();
        check_balanced_html(&html);
        if let Some(path) = std::env::var_os("HVVT_SAMPLE_REPORT") {
            let path = std::path::PathBuf::from(path);
            if let Some(dir) = path.parent() {
                std::fs::create_dir_all(dir).expect("create report directory");
            }
            std::fs::write(&path, html).expect("write sample report");
        }
    }

    /// Synthetic data shaped like the paper's figures (no kinematics involved).
    fn sample() -> Report {
        use std::f64::consts::PI;
        let phases: Vec<u32> = (60..=140).step_by(10).collect();
        let mut lift = Chart::new(
            "Valve lift over the phase range",
            "cam angle [deg]",
            "valve lift [mm]",
        );
        let mut acc = Chart::new(
            "Valve acceleration over the phase range",
            "cam angle [deg]",
            "acceleration [mm/rad²]",
        );
        let mut max_lift = Vec::new();
        for (k, &phase) in phases.iter().enumerate() {
            let k = k as f64;
            let duration = 110.0 + 14.0 * k;
            let h = 1.5 + 1.0 * k;
            let start = 220.0 - f64::from(phase) - 0.5 * duration;
            let law = |x: f64, d: usize| -> f64 {
                let u = (x - start) / duration;
                if !(0.0..=1.0).contains(&u) {
                    return 0.0;
                }
                let w = 2.0 * PI / (duration.to_radians());
                match d {
                    0 => 0.5 * h * (1.0 - (2.0 * PI * u).cos()),
                    _ => 0.5 * h * w * w * (2.0 * PI * u).cos(),
                }
            };
            let name = format!("φ = {phase}°");
            lift.series.push(Series::line(
                name.clone(),
                (0..=720)
                    .map(|i| f64::from(i) * 0.5)
                    .map(|x| (x, law(x, 0)))
                    .collect(),
            ));
            acc.series.push(Series::line(
                name,
                (0..=720)
                    .map(|i| f64::from(i) * 0.5)
                    .map(|x| (x, law(x, 2)))
                    .collect(),
            ));
            max_lift.push((duration - 20.0, h));
        }
        lift.limits
            .push(LimitLine::horizontal("max lift 10 mm", 10.0));
        acc.limits
            .push(LimitLine::horizontal("a_max = +70 mm/rad²", 70.0));
        acc.limits
            .push(LimitLine::horizontal("a_min = −26 mm/rad²", -26.0));
        let mut fig13 = Chart::new(
            "Maximum lift against duration at 0.3 mm",
            "duration at 0.3 mm [deg]",
            "maximum lift [mm]",
        );
        fig13.series.push(Series::markers("phase family", max_lift));
        fig13
            .limits
            .push(LimitLine::vertical("min duration 100°", 100.0));

        let svg = |c: &Chart| Block::Svg(render_svg(c, 900, 480).expect("render sample plot"));
        Report {
            title: "hvvt report — sample <synthetic data>".into(),
            sections: vec![
                Section {
                    heading: "Valve lift".into(),
                    blocks: vec![
                        Block::Paragraph("Synthetic cosine lift laws, one per phase.".into()),
                        svg(&lift),
                    ],
                },
                Section {
                    heading: "Acceleration".into(),
                    blocks: vec![svg(&acc)],
                },
                Section {
                    heading: "Lift against duration".into(),
                    blocks: vec![svg(&fig13)],
                },
                Section {
                    heading: "Check".into(),
                    blocks: vec![
                        Block::Table {
                            header: vec![
                                "limit".into(),
                                "value".into(),
                                "limit value".into(),
                                "margin".into(),
                                "where".into(),
                            ],
                            rows: vec![
                                vec![
                                    "acceleration max".into(),
                                    "88.1 mm/rad²".into(),
                                    "70 mm/rad²".into(),
                                    "-18.1 mm/rad²".into(),
                                    "cam 160°, φ = 60°".into(),
                                ],
                                vec![
                                    "pressure angle cam".into(),
                                    "24.0°".into(),
                                    "30°".into(),
                                    "6.0°".into(),
                                    "cam 95°, φ = 140°".into(),
                                ],
                            ],
                            row_class: vec![Some("fail".into()), Some("pass".into())],
                        },
                        Block::Pre("hvvt check profiles/opening-duration.toml\nexit 1".into()),
                    ],
                },
            ],
        }
    }

    fn chart() -> Chart {
        let mut c = Chart::new("Acceleration", "cam angle [deg]", "acceleration [mm/rad²]");
        c.series.push(Series::line(
            "φ = 60°",
            (0..=100)
                .map(|i| (f64::from(i), f64::from(i % 20) - 5.0))
                .collect(),
        ));
        c.limits
            .push(LimitLine::horizontal("a_max = +70 mm/rad²", 70.0));
        c
    }
}
