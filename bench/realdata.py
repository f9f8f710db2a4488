"""Classify the real scans in ../shared/data (no trajectory) and draw top views by class.

    .venv/bin/python -P bench/realdata.py [--out build/realdata]

For each scan: class shares, seconds, a PNG top view coloured by class; for the Amsterdam
tiles also road precision/recall against the map-derived road labels of the
road_ground_labelled_<tile>.laz files (label 1 road, 9 other ground; all points there are
ground, so 'road' is compared with label 1 and everything else with label 9).
"""
import argparse
import glob
import os
import time

import numpy as np

from urban_ground.core import classes as C
from urban_ground.core.classify import classify_points
from urban_ground.core.io import read_cloud

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(os.path.dirname(ROOT), "shared", "data", "real")
COLOURS = {C.OTHER: (0.75, 0.75, 0.75), C.ROAD: (0.25, 0.25, 0.25), C.SIDEWALK: (0.2, 0.5, 1.0),
           C.CURB: (1.0, 0.0, 0.0), C.TREAD: (0.0, 0.75, 0.0), C.RISER: (1.0, 0.6, 0.0), C.RAMP: (0.8, 0.0, 0.8)}


def top_view(xyz, cls, path, title):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    lut = np.zeros((256, 3))
    for code, rgb in COLOURS.items():
        lut[code] = rgb
    fig, ax = plt.subplots(figsize=(12, 10), dpi=110)
    order = np.argsort(np.isin(cls, (C.CURB, C.TREAD, C.RISER, C.RAMP)), kind="stable")  # small classes on top
    ax.scatter(xyz[order, 0], xyz[order, 1], s=0.3, c=lut[cls[order]], linewidths=0)
    ax.set_aspect("equal")
    ax.set_title(title)
    ax.legend(handles=[Patch(color=rgb, label=C.CLASS_NAMES[c]) for c, rgb in COLOURS.items()], loc="upper right",
              fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "realdata"))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    files = sorted(glob.glob(os.path.join(SHARED, "lille", "*.laz"))) + sorted(
        f for f in glob.glob(os.path.join(SHARED, "amsterdam", "*.laz")) if "labelled" not in f)
    if not files:
        print(f"no real scans under {SHARED}")
        return
    for path in files:
        name = os.path.splitext(os.path.basename(path))[0]
        cloud = read_cloud(path)
        t0 = time.perf_counter()
        res = classify_points(cloud.xyz, None)
        dt = time.perf_counter() - t0
        counts = np.bincount(res.classification, minlength=256)
        shares = ", ".join(f"{C.CLASS_NAMES[c]} {100 * counts[c] / cloud.n_points:.1f} %" for c in COLOURS)
        print(f"\n## {name}: {cloud.n_points} points, {dt:.1f} s\n  {shares}")
        for m in res.messages:
            print(f"  note: {m}")
        png = os.path.join(args.out, f"{name}.png")
        top_view(cloud.xyz, res.classification, png, f"{name}: Urban Ground classes (no trajectory)")
        print(f"  top view: {png}")
        ref = os.path.join(os.path.dirname(path), f"road_ground_labelled_{name}.laz")
        if os.path.exists(ref):
            lab = np.asarray(read_cloud(ref).las["label"])
            if len(lab) == cloud.n_points:
                pred_road = res.classification == C.ROAD
                ref_road = lab == 1
                tp = np.sum(pred_road & ref_road)
                p = 100 * tp / max(pred_road.sum(), 1)
                r = 100 * tp / max(ref_road.sum(), 1)
                print(f"  road vs map labels: precision {p:.1f} %, recall {r:.1f} %, F1 {2 * p * r / max(p + r, 1e-9):.1f} "
                      f"(labels: {ref_road.mean() * 100:.1f} % road)")


if __name__ == "__main__":
    main()
