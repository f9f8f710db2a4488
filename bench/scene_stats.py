"""Describe generated sample scenes: points, class shares, ground density by range.

    .venv/bin/python -P bench/scene_stats.py [--kinds street plaza lowcurb slope] [--seed 1]

Density is ground points (road + sidewalk) per square metre, by horizontal distance from
the trajectory, from the ground area each distance band covers (a 0.5 m raster of the
ground points' footprint).
"""
import argparse
import time

import numpy as np
from scipy.spatial import cKDTree

from urban_ground.core import classes as C
from urban_ground.core.synthetic import generate_scene

BANDS_M = [(0, 3), (3, 6), (6, 10), (10, 15), (15, 25)]


def ground_density(scene, cell_m=0.5):
    ground = np.isin(scene.truth, (C.ROAD, C.SIDEWALK))
    xy = scene.xyz[ground, :2]
    dist = cKDTree(scene.trajectory_xyz[:, :2]).query(xy)[0]
    cells = np.floor(xy / cell_m).astype(np.int64)
    out = []
    for lo, hi in BANDS_M:
        m = (dist >= lo) & (dist < hi)
        if not m.any():
            out.append((lo, hi, 0, 0.0))
            continue
        area = len(np.unique(cells[m], axis=0)) * cell_m ** 2
        out.append((lo, hi, int(m.sum()), m.sum() / area))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--kinds", nargs="+", default=["street", "plaza", "lowcurb", "slope"])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--length-m", type=float, default=100.0)
    args = ap.parse_args()
    for kind in args.kinds:
        t0 = time.perf_counter()
        scene = generate_scene(kind, seed=args.seed, length_m=args.length_m)
        dt = time.perf_counter() - t0
        print(f"\n## {kind} (seed {args.seed}, {args.length_m:g} m): {scene.n_points} points, generated in {dt:.1f} s")
        for name, n in sorted(scene.class_counts().items(), key=lambda kv: -kv[1]):
            print(f"  {name:9s} {n:9d} {100.0 * n / scene.n_points:7.2f} %")
        print("  ground density by distance from the trajectory:")
        for lo, hi, n, dens in ground_density(scene):
            print(f"    {lo:2d}-{hi:2d} m: {dens:8.0f} pts/m2  ({n} points)")
        stairs = scene.objects["stairs"]
        print(f"  stairs: {[(s['kind'], s['step_count']) for s in stairs]}; ramps: "
              f"{[(r['kind'], round(r['running_slope_pct'], 1)) for r in scene.objects['ramps']]}; curbs (m): "
              f"{[round(c['height_m'], 3) for c in scene.objects['curbs']]}; sidewalk min widths (m): "
              f"{[round(s['min_width_m'], 2) for s in scene.objects['sidewalks']]}")


if __name__ == "__main__":
    main()
