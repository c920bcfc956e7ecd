#!/usr/bin/env python3
"""control_table.py: README's table of Greville against fitted control points.

Runs `osdm compare MESH --json --no-bench --control K` for each mesh and kind and prints one
markdown row per mesh: |H| x diagonal at random points (99th percentile and maximum) of
both splines and of Loop, and the spline's RMS distance to Loop and Hausdorff distance to
the control mesh (/ diagonal).

usage: tools/control_table.py OSDM MESH...
"""
import json
import os
import subprocess
import sys


def compare(osdm, mesh, kind):
    out = subprocess.run([osdm, "compare", mesh, "--json", "--no-bench", "--control", kind],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    osdm = sys.argv[1]
    print("| mesh | genus, boundaries | p99 / max \\|H\\| Greville | p99 / max \\|H\\| fitted | p99 / max \\|H\\| Loop"
          " | RMS to Loop Greville / fitted | Hausdorff to the mesh Greville / fitted |")
    print("|---|---|---|---|---|---|---|")
    for mesh in sys.argv[2:]:
        g, f = compare(osdm, mesh, "greville"), compare(osdm, mesh, "fit")
        k = "abs_mean_curvature_%s_sampled_%s"
        print("| %s | %d, %d | %.0f / %.0f | %.0f / %.0f | %.0f / %.0f | %.1e / %.1e | %.1e / %.1e |" % (
            os.path.basename(mesh), g["genus"], g["boundary_loops"],
            g[k % ("p99", "spline")], g[k % ("max", "spline")], f[k % ("p99", "spline")], f[k % ("max", "spline")],
            g[k % ("p99", "loop")], g[k % ("max", "loop")], g["rms_spline_loop"], f["rms_spline_loop"],
            g["hausdorff_spline_control"], f["hausdorff_spline_control"]))


if __name__ == "__main__":
    main()
