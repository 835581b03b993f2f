#!/usr/bin/env python3
"""Opens every DXF hvvt wrote with FreeCAD's own DXF importer and checks what a CAD user gets.

    python3 tests/cad/check_freecad.py DIR [DIR ...] [--csv-dir DIR] [--tol MM] [--samples N]

DIR holds the drawings of one run (`hvvt demo -o DIR`, or `hvvt export … --dxf DIR`):
cam_disc.dxf, eccentric_disc.dxf, lever.dxf. The contour CSVs (cam_contour.csv,
eccentric_contour.csv, working_curve.csv; columns x, y in mm) are read from --csv-dir, or from
DIR itself when --csv-dir is not given.

For every file, imported by FreeCAD's built-in C++ importer (Import.readDXF, the one the GUI's
"DXF (*.dxf)" uses when the legacy Python importer is off), with one compound per layer:
- a disc (`*_disc.dxf`): the CONTOUR layer's edges form exactly one closed wire, whose face area
  matches the shoelace area of the contour CSV's polygon within fit tolerance x perimeter, and
  every Nth CSV point lies within the fit tolerance (+1e-6 mm) of the wire; the BORE layer forms
  one closed wire inside the contour; the bounding box of the contour matches the CSV's (a file
  read in the wrong unit fails here);
- the lever (`lever.dxf`): the WORKING layer's edges form one open wire that starts and ends at the
  CSV's first and last point and passes within the tolerance of every Nth CSV point; the CONTOUR
  layer is one closed wire, each BORE a closed wire, and the face of the contour minus the bores
  has the area, centroid and polar moment the SECTION note states;
- the notes import (TEXT as annotations) and state the fit tolerance, which is the tolerance used
  unless --tol is given;
- the importer prints no complaint (FreeCAD 0.20 says "CDxfRead::DoRead() Failed to read layer"
  for R12 layer records that start with the name).

Run with plain python3: the script starts itself under `freecadcmd` (Debian/Ubuntu package
`freecad`; override with $FREECADCMD), collects the result as JSON and exits 0 only when every
file was opened and every check held. Anything that cannot run — no freecadcmd, no file, no
layer, an import error, no result — is a failure (exit 2), never a skip.
"""

import json
import math
import os
import subprocess
import sys
import tempfile
import time

DISCS = ("cam", "eccentric")


def shoelace(points):
    a = 0.0
    n = len(points)
    for i in range(n):
        x0, y0 = points[i]
        x1, y1 = points[(i + 1) % n]
        a += x0 * y1 - x1 * y0
    return 0.5 * a


def read_csv(path):
    import csv

    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or "x" not in rows[0] or "y" not in rows[0]:
        raise RuntimeError(f"{path}: no x, y columns")
    return [(float(r["x"]), float(r["y"])) for r in rows]


# --------------------------------------------------------------------------------------------
# Inside FreeCAD.
# --------------------------------------------------------------------------------------------


def in_freecad(job):
    import FreeCAD
    import Import
    import Part

    # One compound per layer, and TEXT imported as annotations (FreeCAD's importer options;
    # set here so that the check does not depend on a user's preferences).
    prefs = FreeCAD.ParamGet("User parameter:BaseApp/Preferences/Mod/Draft")
    prefs.SetBool("groupLayers", True)
    prefs.SetBool("dxftext", True)

    results = []
    for dxf, kind, csv_path in job["files"]:
        r = {"file": dxf, "kind": kind, "checks": [], "ok": False}
        results.append(r)

        def check(name, ok, **values):
            r["checks"].append(dict(name=name, ok=bool(ok), **values))
            return ok

        try:
            t0 = time.time()
            doc = FreeCAD.newDocument("hvvtcheck")
            Import.readDXF(dxf, doc.Name, False)
            doc.recompute()
            r["import_s"] = round(time.time() - t0, 3)
            layers = {}
            notes = []
            for o in doc.Objects:
                if o.TypeId == "App::Annotation":
                    notes.extend(o.LabelText)
                elif hasattr(o, "Shape") and not o.Shape.isNull():
                    layers[o.Label] = o.Shape
            r["layers"] = sorted(layers)
            tol = job["tol"]
            if tol is None:
                hits = [n for n in notes if n.startswith("FIT TOLERANCE:")]
                check("notes state the fit tolerance", hits, notes=len(notes))
                if not hits:
                    continue
                tol = float(hits[0].split(":")[1].split()[0])
            r["tol_mm"] = tol
            points = read_csv(csv_path)
            step = max(1, len(points) // job["samples"])
            sample = points[::step]

            def max_distance(shape, pts):
                return max(shape.distToShape(Part.Vertex(FreeCAD.Vector(x, y, 0)))[0] for x, y in pts)

            if kind == "disc":
                if not check("CONTOUR layer imported", "CONTOUR" in layers, layers=sorted(layers)):
                    continue
                edges = layers["CONTOUR"].Edges
                wires = [Part.Wire(w) for w in Part.sortEdges(edges)]
                check("CONTOUR is one closed wire", len(wires) == 1 and wires[0].isClosed(),
                      edges=len(edges), wires=len(wires))
                if len(wires) != 1 or not wires[0].isClosed():
                    continue
                wire = wires[0]
                area = abs(Part.Face(wire).Area)
                ref = abs(shoelace(points))
                bound = tol * wire.Length
                check("contour area matches the CSV polygon within tol x perimeter",
                      abs(area - ref) <= bound, area_mm2=area, csv_area_mm2=ref,
                      diff_mm2=area - ref, bound_mm2=bound, perimeter_mm=wire.Length)
                d = max_distance(wire, sample)
                check("CSV points lie on the contour within tol", d <= tol + 1e-6,
                      max_distance_mm=d, points=len(sample))
                bb = wire.BoundBox
                xs = [p[0] for p in points]
                ys = [p[1] for p in points]
                dbb = max(abs(bb.XMin - min(xs)), abs(bb.XMax - max(xs)), abs(bb.YMin - min(ys)),
                          abs(bb.YMax - max(ys)))
                check("contour bounding box matches the CSV's (units)", dbb <= tol + 1e-6,
                      max_difference_mm=dbb)
                if check("BORE layer imported", "BORE" in layers, layers=sorted(layers)):
                    bw = [Part.Wire(w) for w in Part.sortEdges(layers["BORE"].Edges)]
                    ok = len(bw) == 1 and bw[0].isClosed()
                    check("BORE is one closed wire", ok, wires=len(bw))
                    if ok:
                        bore = Part.Face(bw[0])
                        check("bore lies inside the contour",
                              Part.Face(wire).common(bore).Area >= bore.Area * (1 - 1e-9),
                              bore_area_mm2=bore.Area)
            else:
                if not check("WORKING layer imported", "WORKING" in layers, layers=sorted(layers)):
                    continue
                edges = layers["WORKING"].Edges
                wires = [Part.Wire(w) for w in Part.sortEdges(edges)]
                ok = len(wires) == 1 and not wires[0].isClosed()
                check("WORKING is one open wire", ok, edges=len(edges), wires=len(wires))
                if not ok:
                    continue
                wire = wires[0]
                ends = [wire.Vertexes[0].Point, wire.Vertexes[-1].Point]
                want = [FreeCAD.Vector(*points[0], 0), FreeCAD.Vector(*points[-1], 0)]
                gap = min(max(ends[0].distanceToPoint(want[0]), ends[1].distanceToPoint(want[1])),
                          max(ends[0].distanceToPoint(want[1]), ends[1].distanceToPoint(want[0])))
                check("working path ends at the CSV's first and last point", gap <= tol + 1e-6,
                      end_gap_mm=gap)
                d = max_distance(wire, sample)
                check("CSV points lie on the working path within tol", d <= tol + 1e-6,
                      max_distance_mm=d, points=len(sample), length_mm=wire.Length)
                # The whole body (issue 28): CONTOUR one closed wire, the bores inside it, and the
                # face minus the bores has the area, centroid and polar moment the notes state
                # (hvvt's closed-form Green's-theorem figures against FreeCAD's face properties).
                if not check("CONTOUR layer imported", "CONTOUR" in layers, layers=sorted(layers)):
                    continue
                cw = [Part.Wire(w) for w in Part.sortEdges(layers["CONTOUR"].Edges)]
                ok = len(cw) == 1 and cw[0].isClosed()
                check("CONTOUR is one closed wire", ok, wires=len(cw))
                if not ok or not check("BORE layer imported", "BORE" in layers):
                    continue
                bw = [Part.Wire(w) for w in Part.sortEdges(layers["BORE"].Edges)]
                check("each bore is a closed wire", all(w.isClosed() for w in bw), wires=len(bw))
                shape = Part.Face(cw[0])
                for w in bw:
                    shape = shape.cut(Part.Face(w))
                if not check("contour minus bores is one face", len(shape.Faces) == 1,
                             faces=len(shape.Faces)):
                    continue
                face = shape.Faces[0]
                hits = [n for n in notes if n.startswith("SECTION (CONTOUR MINUS BORES):")]
                if not check("notes state the section", hits):
                    continue
                nums = [float(t) for t in hits[0].replace("(", " ").replace(")", " ").replace(",", " ").split()
                        if t.replace(".", "", 1).replace("-", "", 1).isdigit()]
                area, cx, cy, polar = nums[0], nums[1], nums[2], nums[3]
                fa = abs(face.Area)
                g = face.CenterOfMass
                j = face.MatrixOfInertia.A33
                check("body area matches the notes", abs(fa - area) <= 1e-3 + 1e-6 * area,
                      freecad_mm2=fa, notes_mm2=area)
                check("body centroid matches the notes", math.hypot(g.x - cx, g.y - cy) <= 1e-3,
                      freecad=[g.x, g.y], notes=[cx, cy])
                check("body polar moment matches the notes", abs(j - polar) <= 0.01 + 1e-6 * polar,
                      freecad_mm4=j, notes_mm4=polar)
            r["ok"] = all(c["ok"] for c in r["checks"])
        except Exception as e:  # reported as a failed file, never swallowed
            r["error"] = f"{type(e).__name__}: {e}"
        finally:
            try:
                FreeCAD.closeDocument("hvvtcheck")
            except Exception:
                pass
    with open(job["result"], "w") as f:
        json.dump({"freecad": list(FreeCAD.Version()[:3]), "files": results}, f, indent=1)


# --------------------------------------------------------------------------------------------
# Outside: collect the files, run freecadcmd, judge.
# --------------------------------------------------------------------------------------------


def fail(msg):
    print(f"check_freecad: FAIL: {msg}", file=sys.stderr)
    sys.exit(2)


def main(argv):
    dirs, csv_dir, tol, samples = [], None, None, 400
    it = iter(argv)
    for a in it:
        if a == "--csv-dir":
            csv_dir = next(it, None)
        elif a == "--tol":
            tol = float(next(it, "nan"))
        elif a == "--samples":
            samples = int(next(it, "0"))
        elif a.startswith("-"):
            fail(f"unknown option {a} (see the docstring)")
        else:
            dirs.append(a)
    if not dirs:
        fail("no directory given: check_freecad.py DIR [DIR ...] [--csv-dir DIR] [--tol MM]")
    files = []
    for d in dirs:
        src = csv_dir or d
        for disc in DISCS:
            files.append((os.path.abspath(os.path.join(d, f"{disc}_disc.dxf")), "disc",
                          os.path.abspath(os.path.join(src, f"{disc}_contour.csv"))))
        files.append((os.path.abspath(os.path.join(d, "lever.dxf")), "lever",
                      os.path.abspath(os.path.join(src, "working_curve.csv"))))
    for dxf, _, csv_path in files:
        for p in (dxf, csv_path):
            if not os.path.isfile(p):
                fail(f"{p} does not exist")
    exe = os.environ.get("FREECADCMD", "freecadcmd")
    with tempfile.TemporaryDirectory() as tmp:
        job = {"files": files, "tol": tol, "samples": samples,
               "result": os.path.join(tmp, "result.json")}
        job_path = os.path.join(tmp, "job.json")
        with open(job_path, "w") as f:
            json.dump(job, f)
        env = dict(os.environ, HVVT_CAD_JOB=job_path, QT_QPA_PLATFORM="offscreen")
        t0 = time.time()
        try:
            proc = subprocess.run([exe, os.path.abspath(__file__)], env=env, capture_output=True,
                                  text=True, errors="replace", timeout=600)
        except FileNotFoundError:
            fail(f"{exe} not found (apt-get install -y freecad, or set FREECADCMD)")
        except subprocess.TimeoutExpired:
            fail(f"{exe} did not finish within 600 s")
        elapsed = time.time() - t0
        if not os.path.isfile(job["result"]):
            tail = (proc.stdout + proc.stderr)[-2000:]
            fail(f"{exe} exited {proc.returncode} without a result:\n{tail}")
        with open(job["result"]) as f:
            result = json.load(f)
    # The importer reports what it could not read on stdout ("CDxfRead::DoRead() Failed to read
    # layer", unsupported entities); any such line fails the run, the geometry checks
    # notwithstanding.
    complaints = sorted({line.strip() for line in (proc.stdout + proc.stderr).splitlines()
                         if "CDxfRead" in line or "Failed to read" in line})
    bad = 0
    for line in complaints:
        print(f"FAIL importer: {line}")
    if complaints:
        bad += 1
    for r in result["files"]:
        status = "ok" if r["ok"] else "FAIL"
        print(f"{status:4} {r['file']} (layers {', '.join(r.get('layers', []))}; "
              f"tol {r.get('tol_mm')} mm; import {r.get('import_s')} s)")
        for c in r["checks"]:
            values = ", ".join(f"{k} {v:.6g}" if isinstance(v, float) else f"{k} {v}"
                               for k, v in c.items() if k not in ("name", "ok"))
            print(f"     {'ok  ' if c['ok'] else 'FAIL'} {c['name']}" + (f": {values}" if values else ""))
        if "error" in r:
            print(f"     FAIL {r['error']}")
        if not r["ok"]:
            bad += 1
    fc = ".".join(result["freecad"])
    print(f"check_freecad: FreeCAD {fc}, {len(result['files'])} files, "
          f"{bad} failed (importer complaints: {len(complaints)}), {elapsed:.1f} s")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    job = os.environ.get("HVVT_CAD_JOB")
    if job:
        with open(job) as f:
            in_freecad(json.load(f))
    else:
        main(sys.argv[1:])
elif os.environ.get("HVVT_CAD_JOB"):
    # freecadcmd runs a script file by importing it under another name.
    with open(os.environ["HVVT_CAD_JOB"]) as f:
        in_freecad(json.load(f))
