//! `hvvt report`: the HTML file is written, self-contained, with the plots; and it renders in
//! headless Chromium (tests/browser/check_report.py) when /usr/bin/chromium exists.

use crate::{hvvt, profile, root};
use std::path::Path;

#[test]
fn report_is_written_and_renders() {
    let dir = tempfile::tempdir().unwrap();
    let html = dir.path().join("report.html");
    let out = hvvt(&[
        "report",
        profile("opening-duration.toml").to_str().unwrap(),
        "--phase",
        "65:140:75",
        "-o",
        html.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&html).unwrap();
    assert!(text.starts_with("<!DOCTYPE html>"));
    for needle in [
        "class=\"hvvt-layout\"",
        "class=\"hvvt-comb\"",
        "data-name=\"φ = 65°\"",
        "data-name=\"φ = 140°\"",
        "Figure 13",
        "pressure_angle.rocker",
        "Zero-lift integrity",
    ] {
        assert!(text.contains(needle), "report lacks {needle}");
    }
    assert!(!text.contains("src=\"http"), "the report must load nothing");
    assert!(text.matches("class=\"hvvt-plot\"").count() >= 10);
    if !Path::new("/usr/bin/chromium").exists() {
        // A check that cannot run fails in CI; elsewhere it says so on the terminal (the raw
        // stderr, which the test harness does not capture).
        assert!(
            std::env::var_os("HVVT_REQUIRE_BROWSER").is_none() && std::env::var_os("CI").is_none(),
            "CI (or HVVT_REQUIRE_BROWSER) is set but /usr/bin/chromium is missing"
        );
        use std::io::Write as _;
        let _ = writeln!(
            std::io::stderr(),
            "note: browser check of the report skipped: /usr/bin/chromium not found (apt-get install chromium)"
        );
        return;
    }
    let check = std::process::Command::new("python3")
        .arg(root().join("tests/browser/check_report.py"))
        .arg(&html)
        .args([
            "--min-plots",
            "10",
            "--series",
            "φ = 65°",
            "--series",
            "φ = 140°",
        ])
        .output()
        .expect("python3 runs");
    assert!(
        check.status.success(),
        "{}{}",
        String::from_utf8_lossy(&check.stdout),
        String::from_utf8_lossy(&check.stderr)
    );
}
