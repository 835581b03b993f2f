#!/bin/sh
# Writes the sample report of hvvt-export's `report::tests::sample_report` and checks it in
# headless Chromium. Usage: tests/browser/sample.sh [OUT_DIR]   (default: target/browser)
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
out=${1:-"$root/target/browser"}
mkdir -p "$out"
HVVT_SAMPLE_REPORT="$out/sample-report.html" \
    cargo test --quiet -p hvvt-export --lib report::tests::sample_report
exec python3 "$root/tests/browser/check_report.py" "$out/sample-report.html" \
    --min-plots 3 --series "φ = 60°" --series "φ = 140°" --series "phase family" \
    --screenshot "$out/sample-report.png" --verbose
