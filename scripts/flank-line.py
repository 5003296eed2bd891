#!/usr/bin/env python3
"""The straight flank of a deposit, extrapolated: where it meets the axis and the floor.

Usage: scripts/flank-line.py RUN_DIR...   (a run directory, or docs/measured/PRESET)

Reads summary.json and surface.csv and fits an ordinary least-squares line to the samples of
the repose window the run used (`repose_window_m`; the run itself fits a Huber line, so the
slopes differ by a few tenths of a degree). The theory's cone (Eqs. 22a-b, corrected; `talus theory
--aspect A --repose-deg ALPHA`) is a straight flank from the apex to a toe of zero height, so
its h_f and r_f are to be compared with these intercepts as well as with the measured h_f
(mean top near the axis) and toe r_f (where the deposit ends, see docs/run-directory.md).
Also prints the volume under surface.csv over V_i (the volume-equivalent height integrates
to the particles' volume, N dx^3)."""
import csv
import json
import math
import sys


def flank(run):
    s = json.load(open(f"{run}/summary.json"))
    r_i = s["r_i_m"]
    rows = [(float(r["r_m"]), float(r["h_m"])) for r in csv.DictReader(open(f"{run}/surface.csv"))]
    step = rows[1][0] - rows[0][0]
    volume = sum(math.pi * ((r + step / 2) ** 2 - max(0.0, r - step / 2) ** 2) * h for r, h in rows)
    lo, hi = s["repose_window_m"]
    pts = [(r, h) for r, h in rows if lo - 1e-12 <= r <= hi + 1e-12]
    n = len(pts)
    mx = sum(p[0] for p in pts) / n
    my = sum(p[1] for p in pts) / n
    b = sum((p[0] - mx) * (p[1] - my) for p in pts) / sum((p[0] - mx) ** 2 for p in pts)
    a = my - b * mx
    v_i = math.pi * r_i**2 * s["h_i_m"]
    print(
        f"{run}: a = {s['aspect_ratio']}, {n} samples, slope {math.degrees(math.atan(-b)):.2f} deg "
        f"(run: {s['repose_angle_deg']:.2f}); line at the axis {a / r_i:.3f} r_i "
        f"(h_f {s['final_height_ratio']:.3f}), at the floor r = {-a / b / r_i:.3f} r_i "
        f"(toe {s['r_f_m'] / r_i:.3f}); volume under surface.csv {volume / v_i:.3f} V_i"
    )


for run in sys.argv[1:]:
    flank(run)
