"""Classify the real scans in ../shared/data (no trajectory), extract the accessibility
layers and draw top views.

    .venv/bin/python -P bench/realdata.py [--out build/realdata]

For each scan: class shares, seconds, a PNG top view coloured by class, the accessibility
layers (ISO 21542) with the distribution of the curb heights measured, and a PNG of the
layers over the points (layers_<name>.png); for the Amsterdam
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


def layers_view(xyz, cls, layers, path, title):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    lut = np.zeros((256, 3))
    for code, rgb in COLOURS.items():
        lut[code] = 0.35 * np.asarray(rgb) + 0.65  # pale points under the layers
    fig, ax = plt.subplots(figsize=(12, 10), dpi=110)
    ax.scatter(xyz[:, 0], xyz[:, 1], s=0.2, c=lut[cls], linewidths=0)

    def rings(geom):
        for poly in getattr(geom, "geoms", [geom]):
            yield poly.exterior
            yield from poly.interiors

    for rec in layers["sidewalks"]:
        for ring in rings(rec["geometry"]):
            ax.plot(*ring.xy, color=(0.1, 0.4, 0.9), lw=0.8)
        ax.annotate(f"{rec['min_width_m']:.2f} m", rec["narrowest_xy"], fontsize=7, color=(0.1, 0.3, 0.8))
    for rec in layers["stairs"] + layers["ramps"]:
        for ring in rings(rec["geometry"]):
            ax.plot(*ring.xy, color=(0.0, 0.6, 0.0) if "step_count" in rec else (0.7, 0.0, 0.7), lw=1.2)
    kerb_colour = {"raised": (0.9, 0.0, 0.0), "lowered": (1.0, 0.6, 0.0), "flush": (0.0, 0.7, 0.0)}
    for rec in layers["curbs"]:
        ax.plot(*rec["geometry"].xy, color=kerb_colour[rec["kerb"]], lw=2.0)
        mid = rec["geometry"].interpolate(0.5, normalized=True)
        ax.annotate(f"{100 * rec['height_m']:.0f}", (mid.x, mid.y), fontsize=6, color=kerb_colour[rec["kerb"]])
    for rec in layers["barriers"]:
        ax.plot(*rec["xy"], marker="X", color="k", ms=6)
    ax.set_aspect("equal")
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def curb_heights(curbs):
    """Length-weighted percentiles (cm) and per-section heights of the curb layer."""
    if not curbs:
        return "no curbs"
    sec = np.concatenate([np.asarray(c["sections"])[:, 2] for c in curbs])
    h = np.array([c["height_m"] for c in curbs])
    w = np.array([c["length_m"] for c in curbs])
    order = np.argsort(h)
    cw = np.cumsum(w[order]) / w.sum()
    pct = {q: 100 * h[order][np.searchsorted(cw, q / 100)] for q in (10, 50, 90)}
    kinds = {k: round(float(w[[c["kerb"] == k for c in curbs]].sum()), 1) for k in ("raised", "lowered", "flush")}
    hist, edges = np.histogram(100 * sec, bins=[-5, 0, 2, 4, 6, 8, 10, 12, 14, 16, 20, 30])
    return (f"{len(curbs)} stretches, {w.sum():.0f} m ({kinds} m by kerb type); height by length: "
            f"p10 {pct[10]:.1f} cm, median {pct[50]:.1f} cm, p90 {pct[90]:.1f} cm; {len(sec)} sections (cm): "
            + ", ".join(f"[{edges[i]:.0f},{edges[i + 1]:.0f}) {hist[i]}" for i in range(len(hist))))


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
        from urban_ground.core.features import extract_features

        t0 = time.perf_counter()
        layers = extract_features(cloud.xyz, res.classification, "iso21542")
        print(f"  layers ({time.perf_counter() - t0:.1f} s): "
              + ", ".join(f"{k} {len(v)}" for k, v in layers.items()))
        print(f"  curbs: {curb_heights(layers['curbs'])}")
        for w in layers["sidewalks"]:
            print(f"  sidewalk: area {w['area_m2']:.0f} m2, clear width {w['min_width_m']:.2f} m "
                  f"(surface {w['surface_min_width_m']:.2f} m), cross slope {w['cross_slope_pct']} %, "
                  f"unobserved {w['unobserved_pct']} %")
        lpng = os.path.join(args.out, f"layers_{name}.png")
        layers_view(cloud.xyz, res.classification, layers, lpng,
                    f"{name}: accessibility layers (curbs by kerb type, height in cm; sidewalk clear width)")
        print(f"  layers view: {lpng}")
        ref = os.path.join(os.path.dirname(path), f"road_ground_labelled_{name}.laz")
        if os.path.exists(ref):
            lab = np.asarray(read_cloud(ref).las["label"])
            if len(lab) == cloud.n_points:
                pred_road = res.classification == C.ROAD
                ref_road = lab == 1
                tp = np.sum(pred_road & ref_road)
                p = 100 * tp / max(pred_road.sum(), 1)
                r = 100 * tp / max(ref_road.sum(), 1)
                print(f"  road vs map labels: precision {p:.1f} %, recall {r:.1f} %, "
                      f"F1 {2 * p * r / max(p + r, 1e-9):.1f} "
                      f"(labels: {ref_road.mean() * 100:.1f} % road)")


if __name__ == "__main__":
    main()
