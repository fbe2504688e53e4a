#!/usr/bin/python3
"""Fidelity of the remesh on the smoothness benchmark's analytic phantoms (bench/smoothness.py).

  /usr/bin/python3 bench/remesh-fidelity.py [--quick] [EDGE_LENGTHS...]     (default: 2)
      (an edge length ending in "a", e.g. 2a: mmmesh --edge-length 2 --adaptive)
      meshes each phantom with mmmesh (flow only, then --edge-length L) and measures, against the
      exact analytic interfaces, with smoothness.py's own measures: area-weighted triangle normal
      error (mean, p90), vertex distance to the true surface (RMS, max, voxels), triangle count
      (the complex: each interface triangle once), smallest angle, share below 30 degrees, and
      the voxel centres within 2 voxels of a label change on the wrong side (exact winding
      numbers). --quick: the "lo" phantoms only. Prints a markdown table and writes it to
      bench/remesh-fidelity.md.

Issue 15's target: mean normal error <= 4 degrees at L = 2; CGAL Mesh_3 at a similar triangle
count measured 5.5-9.6 degrees (quoted in the issue, not re-measured here).
Environment: SMOOTH_DIR (work folder, default /tmp/mm-remesh-fidelity), MMMESH.
"""
import os
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
os.environ.setdefault("SMOOTH_DIR", "/tmp/mm-remesh-fidelity")
import smoothness as sm  # noqa: E402  (the phantoms and the measures, not a copy of them)


def measure(ph, X, labels, vtm, cured):
    P, T, pair, sign, lc, blocks = sm.read_ours(vtm)
    m = sm.surface_metrics(ph, P, T, sm.allowed_by_pair(ph, pair))
    _, _, _, minang = sm.tri_geometry(P, T)
    m["below30"] = float((minang < 30).mean())
    m["wrong"] = sm.wrong_side(ph, X, labels, blocks, cured)
    return m


def main(argv):
    quick = "--quick" in argv
    lengths = [a for a in argv if not a.startswith("--")] or ["2"]
    os.makedirs(sm.WORK, exist_ok=True)
    rows = []
    summary = {}
    for ph in sm.make_phantoms(["lo"] if quick else ["lo", "hi"]):
        X, labels = ph.grid()
        vti = os.path.join(sm.WORK, "%s-%s.vti" % (ph.name, ph.res))
        sm.write_vti(vti, ph.dims, labels)
        cured_vti = os.path.join(sm.WORK, "%s-%s-cured.vti" % (ph.name, ph.res))
        runs = [("flow", ["--write-labels", cured_vti])] + [
            ("L=" + L, ["--edge-length", L.rstrip("a")] + (["--adaptive"] if L.endswith("a") else []))
            for L in lengths]
        cured = None
        for name, args in runs:
            vtm = os.path.join(sm.WORK, "%s-%s-%s.vtm" % (ph.name, ph.res, name.replace("=", "")))
            t0 = time.time()
            subprocess.run([sm.MMMESH, "--threads", "2", "--quiet"] + args + [vti, vtm], check=True)
            secs = time.time() - t0
            if cured is None:
                cr = sm.vtkXMLImageDataReader()
                cr.SetFileName(cured_vti)
                cr.Update()
                cured = sm.vtk_to_numpy(cr.GetOutput().GetPointData().GetArray(0)).astype(np.int32)
            m = measure(ph, X, labels, vtm, cured)
            summary.setdefault(name, []).append(m)
            rows.append("| %s | %s | %s | %d | %.2f | %.2f | %.3f | %.3f | %.1f | %.2f %% | %d / %d (%d) | %.1f |" % (
                ph.name, ph.res, name, m["triangles"], m["nmean"], m["np90"], m["rms"], m["dmax"],
                m["minang"], 100 * m["below30"], m["wrong"][0], m["wrong"][1], m["wrong"][2], secs))
            print(rows[-1], flush=True)
    commit = subprocess.run(["git", "-C", sm.ROOT, "rev-parse", "--short", "HEAD"],
                            capture_output=True, text=True).stdout.strip()
    lines = ["# Remesh fidelity on the analytic phantoms", "",
             "commit %s; command: `/usr/bin/python3 bench/remesh-fidelity.py %s`" % (commit, " ".join(argv)), "",
             "Measures of bench/smoothness.py against the exact interfaces. flow: mmmesh without "
             "remeshing (the remesh's input); L=x: mmmesh --edge-length x. Triangles: the complex "
             "(each interface triangle once). Wrong side: voxel centres within 2 voxels of a label "
             "change outside their own material's mesh or inside another's / centres tested (in "
             "brackets: of those, voxels the cures relabelled, so on the side of the cured labels "
             "the meshes follow).", "",
             "| phantom | res | mesh | triangles | normal err mean (deg) | p90 (deg) | RMS dist | "
             "max dist | min angle (deg) | below 30 | wrong side | s |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"] + rows + ["", "Summary:", ""]
    for name, ms in summary.items():
        lines.append("- %s: mean normal error %.2f deg (worst phantom %.2f), max RMS %.3f voxels, "
                     "wrong-side centres %d of %d (%d relabelled by the cures)" % (
                         name, np.mean([m["nmean"] for m in ms]), max(m["nmean"] for m in ms),
                         max(m["rms"] for m in ms), sum(m["wrong"][0] for m in ms),
                         sum(m["wrong"][1] for m in ms), sum(m["wrong"][2] for m in ms)))
    text = "\n".join(lines) + "\n"
    print()
    print(text)
    with open(os.path.join(sm.ROOT, "bench", "remesh-fidelity.md"), "w") as f:
        f.write(text)


if __name__ == "__main__":
    main(sys.argv[1:])
