#!/usr/bin/env python3
"""Open an hvvt HTML report in headless Chromium and check that it renders.

Usage:
    check_report.py REPORT.html [--series NAME]... [--screenshot OUT.png] [--min-plots N]

Python 3 standard library only. Runs Debian's /usr/bin/chromium (override with --chromium or
$CHROMIUM) twice, each time with a fresh, temporary profile and networking features off:

1. ``--dump-dom`` with ``--enable-logging=stderr --v=0``: the DOM after the page's scripts ran
   and the browser console log.
2. ``--screenshot``: a full-page PNG, its height taken from the ``data-height`` the report's
   script writes on ``<body>``.

The report is the one written by ``hvvt_export::report::Report::to_html`` with plots from
``hvvt_export::plot::render_svg``; the checks rely on their markup:

* ``<body data-ready="1">``: the report's final inline script ran;
* no ``data-script-errors`` on ``<html>`` (the report's ``error`` listener counts errors there), and
  no ``Uncaught`` error, Content-Security-Policy violation or ``net::ERR_`` in the console log;
* at least ``--min-plots`` ``<svg class="hvvt-plot">`` elements, each with as many
  ``<g class="series">`` groups as its ``data-series-count`` says;
* every ``--series NAME`` is the ``data-name`` of some series group, and every series group is
  drawn: it holds a ``<polyline>`` with at least two points, a ``<path>`` with a non-empty ``d`` or
  a ``<circle>`` (``--allow-empty-series`` relaxes this for names not passed with ``--series``);
* the screenshot is a PNG of the expected width that is not blank.

Exit status: 0 when every check passes, 1 with one line per failed check on stderr, 2 on usage
errors (missing file, missing browser).
"""

import argparse
import os
import re
import signal
import struct
import subprocess
import sys
import tempfile
import zlib
from html.parser import HTMLParser
from pathlib import Path

DEFAULT_CHROMIUM = "/usr/bin/chromium"
CHROMIUM_FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--hide-scrollbars",
]
# Console lines that mean the page is broken.
CONSOLE_FAILURES = re.compile(
    r"Uncaught|Content Security Policy|net::ERR_|Refused to (load|execute|apply|connect)"
)
MAX_SCREENSHOT_HEIGHT = 16384


class ReportDom(HTMLParser):
    """Collects what the checks need from the dumped DOM."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.html_attrs = {}
        self.body_attrs = {}
        self.plots = []  # dicts: title, declared, groups
        self.groups = []  # dicts: name, plot index, drawn
        self._stack = []  # open elements: (tag, group dict or None)
        self._plot = None
        self._group = None
        self._in_title = False

    VOID = {"meta", "link", "br", "img", "hr", "input", "source", "wbr", "area", "base", "col"}

    def handle_starttag(self, tag, attrs):
        a = {k: (v if v is not None else "") for k, v in attrs}
        classes = a.get("class", "").split()
        if tag == "html":
            self.html_attrs = a
        elif tag == "body":
            self.body_attrs = a
        elif tag == "svg" and "hvvt-plot" in classes:
            self._plot = {"title": "", "declared": a.get("data-series-count"), "groups": 0}
            self.plots.append(self._plot)
        elif tag == "title" and self._plot is not None and self._stack[-1:] == [("svg", None)]:
            self._in_title = True
        elif tag == "g" and "series" in classes and self._plot is not None:
            self._group = {
                "name": a.get("data-name", ""),
                "plot": len(self.plots) - 1,
                "drawn": False,
            }
            self.groups.append(self._group)
            self._plot["groups"] += 1
        elif self._group is not None:
            if tag == "polyline" and len(a.get("points", "").split()) >= 2:
                self._group["drawn"] = True
            elif tag == "path" and a.get("d", "").strip():
                self._group["drawn"] = True
            elif tag == "circle":
                self._group["drawn"] = True
        if tag not in self.VOID:
            self._stack.append((tag, self._group if tag == "g" else None))

    def handle_startendtag(self, tag, attrs):
        self.handle_starttag(tag, attrs)
        if tag not in self.VOID:
            self.handle_endtag(tag)

    def handle_endtag(self, tag):
        if tag == "title":
            self._in_title = False
        # Pop to the matching element (the DOM dump is well formed; be lenient anyway).
        while self._stack:
            open_tag, group = self._stack.pop()
            if group is not None and group is self._group:
                self._group = None
            if open_tag == "svg":
                self._plot = None
            if open_tag == tag:
                break

    def handle_data(self, data):
        if self._in_title and self._plot is not None:
            self._plot["title"] += data.strip()


def run_chromium(chromium, extra, url, timeout):
    """Runs Chromium with a fresh profile; returns (returncode, stdout, stderr)."""
    with tempfile.TemporaryDirectory(prefix="hvvt-chromium-") as profile:
        cmd = [chromium, *CHROMIUM_FLAGS, f"--user-data-dir={profile}", *extra, url]
        proc = subprocess.Popen(
            cmd,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            start_new_session=True,
        )
        try:
            out, err = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            # Only the browser we started: its own process group.
            os.killpg(proc.pid, signal.SIGKILL)
            proc.communicate()
            raise
        return proc.returncode, out.decode("utf-8", "replace"), err.decode("utf-8", "replace")


def png_info(path):
    """Returns (width, height, distinct byte values in the image data) or raises ValueError."""
    data = Path(path).read_bytes()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG file")
    pos, width, height, idat = 8, 0, 0, b""
    while pos + 8 <= len(data):
        (length,) = struct.unpack(">I", data[pos : pos + 4])
        kind = data[pos + 4 : pos + 8]
        body = data[pos + 8 : pos + 8 + length]
        if kind == b"IHDR":
            width, height = struct.unpack(">II", body[:8])
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat) if idat else b""
    return width, height, len(set(raw))


def console_failures(log):
    return [
        line.strip()
        for line in log.splitlines()
        if ":CONSOLE" in line and CONSOLE_FAILURES.search(line)
    ]


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("html", help="the report to check")
    p.add_argument(
        "--series",
        action="append",
        default=[],
        metavar="NAME",
        help="a series that must be drawn (data-name of a g.series); repeatable",
    )
    p.add_argument("--screenshot", help="where to write the PNG (default: REPORT.png)")
    p.add_argument("--min-plots", type=int, default=1, help="minimum number of plots (1)")
    p.add_argument("--width", type=int, default=1280, help="window width in px (1280)")
    p.add_argument(
        "--allow-empty-series",
        action="store_true",
        help="tolerate undrawn series groups whose name was not passed with --series",
    )
    p.add_argument("--chromium", default=os.environ.get("CHROMIUM", DEFAULT_CHROMIUM))
    p.add_argument("--timeout", type=float, default=120.0, help="seconds per browser run")
    p.add_argument("-v", "--verbose", action="store_true", help="print what was found")
    args = p.parse_args(argv)

    html = Path(args.html)
    if not html.is_file():
        print(f"check_report: no such file: {html}", file=sys.stderr)
        return 2
    if not (os.path.isfile(args.chromium) and os.access(args.chromium, os.X_OK)):
        print(f"check_report: no Chromium at {args.chromium}", file=sys.stderr)
        return 2
    url = html.resolve().as_uri()
    screenshot = Path(args.screenshot) if args.screenshot else html.with_suffix(".png")
    failures = []

    # 1. DOM after scripts, with the console log.
    try:
        rc, dom, log = run_chromium(
            args.chromium,
            ["--enable-logging=stderr", "--v=0", f"--window-size={args.width},900", "--dump-dom"],
            url,
            args.timeout,
        )
    except subprocess.TimeoutExpired:
        print(f"FAIL: chromium --dump-dom did not finish within {args.timeout} s", file=sys.stderr)
        return 1
    if rc != 0:
        failures.append(f"chromium --dump-dom exited with status {rc}")
    if not dom.strip():
        failures.append("chromium --dump-dom printed nothing")

    parser = ReportDom()
    parser.feed(dom)
    parser.close()

    if parser.body_attrs.get("data-ready") != "1":
        failures.append('page not ready: <body> lacks data-ready="1" (its script did not run)')
    if "data-script-errors" in parser.html_attrs:
        failures.append(
            f"{parser.html_attrs['data-script-errors']} script error(s), last: "
            f"{parser.html_attrs.get('data-last-error', '?')}"
        )
    for line in console_failures(log):
        failures.append(f"console: {line}")

    if len(parser.plots) < args.min_plots:
        failures.append(
            f"expected at least {args.min_plots} plot(s) (svg.hvvt-plot), found {len(parser.plots)}"
        )
    for i, plot in enumerate(parser.plots):
        label = f"plot {i + 1} ({plot['title'] or 'untitled'})"
        if plot["declared"] is not None and str(plot["groups"]) != plot["declared"]:
            failures.append(
                f"{label}: {plot['groups']} series group(s), data-series-count says "
                f"{plot['declared']}"
            )

    expected = set(args.series)
    names = {g["name"] for g in parser.groups}
    reported = set()
    for name in args.series:
        if name not in names:
            failures.append(f"series {name!r} not found; series present: {sorted(names)}")
            reported.add(name)
        elif not any(g["drawn"] for g in parser.groups if g["name"] == name):
            failures.append(f"series {name!r} is in the page but nothing of it is drawn")
            reported.add(name)
    for g in parser.groups:
        if g["drawn"] or g["name"] in reported:
            continue
        if args.allow_empty_series and g["name"] not in expected:
            continue
        plot = parser.plots[g["plot"]]
        failures.append(
            f"series {g['name']!r} in plot {g['plot'] + 1} ({plot['title']}) is not drawn"
        )

    # 2. Full-page screenshot.
    try:
        height = int(parser.body_attrs.get("data-height", "0"))
    except ValueError:
        height = 0
    height = min(max(height, 600), MAX_SCREENSHOT_HEIGHT)
    screenshot.parent.mkdir(parents=True, exist_ok=True)
    if screenshot.exists():
        screenshot.unlink()
    try:
        rc, _, _ = run_chromium(
            args.chromium,
            [f"--window-size={args.width},{height}", f"--screenshot={screenshot.resolve()}"],
            url,
            args.timeout,
        )
        if rc != 0:
            failures.append(f"chromium --screenshot exited with status {rc}")
        if not screenshot.is_file():
            failures.append(f"no screenshot written to {screenshot}")
        else:
            w, h, distinct = png_info(screenshot)
            if w != args.width:
                failures.append(f"screenshot is {w} px wide, expected {args.width}")
            if distinct < 8:
                failures.append(f"screenshot {screenshot} looks blank")
    except subprocess.TimeoutExpired:
        failures.append(f"chromium --screenshot did not finish within {args.timeout} s")
    except (ValueError, zlib.error, struct.error) as e:
        failures.append(f"screenshot {screenshot} is not a valid PNG: {e}")

    if args.verbose or failures:
        out = sys.stderr if failures else sys.stdout
        print(f"{html}: {len(parser.plots)} plot(s), {len(parser.groups)} series group(s)", file=out)
        for i, plot in enumerate(parser.plots):
            members = [g["name"] for g in parser.groups if g["plot"] == i]
            print(f"  plot {i + 1}: {plot['title']!r}: {members}", file=out)
        print(f"  screenshot: {screenshot}", file=out)
    if failures:
        for f in failures:
            print(f"FAIL: {f}", file=sys.stderr)
        return 1
    print(f"OK: {html} renders in Chromium without script errors")
    return 0


if __name__ == "__main__":
    sys.exit(main())
