"""Tiled audit against the single-scene audit: same staircases and curb stretches?

    .venv/bin/python -P bench/tiles.py [--kind street --seed 1 --length-m 100 --tiles 4 --overlap-m 2]
                                       [--json bench/tiles.json] [--workdir DIR]

Generates a sample scene, audits it whole, cuts it into overlapping tiles
(``core.tiles.cut_tiles``), audits the folder of tiles (classified per tile, merged, layers
extracted from the merged cloud), and compares: points in and out, class agreement per
point, staircases (matched by centroid within 1 m; step count, riser, width), curb
stretches (count and length by kerb type, total length), sidewalks, ramps and barriers.
"""
import argparse
import json
import os
import sys
import tempfile
import time

import numpy as np

from urban_ground.core.audit import AuditOptions, run_audit
from urban_ground.core.io import read_cloud
from urban_ground.core.synthetic import generate_scene, write_scene
from urban_ground.core.tiles import cut_tiles


def _stairs(layers):
    return [{"xy": np.array(r["geometry"].centroid.coords[0]), "steps": r["step_count"],
             "riser": r["riser_height_m"], "width": r["width_m"]} for r in layers["stairs"]]


def _match_stairs(a, b, tol_m=1.0):
    pairs, used = [], set()
    for i, sa in enumerate(a):
        d = [np.linalg.norm(sa["xy"] - sb["xy"]) if j not in used else np.inf for j, sb in enumerate(b)]
        if d and min(d) < tol_m:
            j = int(np.argmin(d))
            used.add(j)
            pairs.append((i, j, float(min(d))))
    return pairs


def _curb_summary(layers):
    out = {"count": len(layers["curbs"]), "length_m": round(sum(r["length_m"] for r in layers["curbs"]), 2)}
    for kerb in ("raised", "lowered", "flush"):
        out[f"{kerb}_m"] = round(sum(r["length_m"] for r in layers["curbs"] if r["kerb"] == kerb), 2)
    return out


def _kerb_agreement(a, b, tol_m=0.3):
    """Share of the curb length of *a* lying within *tol_m* of a curb of *b* (any kerb type,
    and of the same kerb type), by length."""
    import shapely

    total = sum(r["geometry"].length for r in a["curbs"]) or 1.0
    near = same = 0.0
    for kerb in ("raised", "lowered", "flush"):
        mine = [r["geometry"] for r in a["curbs"] if r["kerb"] == kerb]
        theirs = [r["geometry"] for r in b["curbs"] if r["kerb"] == kerb]
        if mine and theirs:
            zone = shapely.union_all(theirs).buffer(tol_m)
            same += sum(g.intersection(zone).length for g in mine)
    zone_all = shapely.union_all([r["geometry"] for r in b["curbs"]]).buffer(tol_m) if b["curbs"] else None
    if zone_all is not None:
        near = sum(r["geometry"].intersection(zone_all).length for r in a["curbs"])
    return round(100 * near / total, 2), round(100 * same / total, 2)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--kind", default="street")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--length-m", type=float, default=100.0)
    ap.add_argument("--tiles", type=int, default=4)
    ap.add_argument("--overlap-m", type=float, default=2.0)
    ap.add_argument("--json")
    ap.add_argument("--workdir")
    args = ap.parse_args()
    work = args.workdir or tempfile.mkdtemp(prefix="ug_tiles_")
    scene = generate_scene(args.kind, seed=args.seed, length_m=args.length_m)
    paths = write_scene(scene, os.path.join(work, "scene"))
    tiles = cut_tiles(paths["scene"], os.path.join(work, "tiles"), args.tiles, args.overlap_m)
    t0 = time.perf_counter()
    whole = run_audit([paths["scene"]], os.path.join(work, "whole"),
                      AuditOptions(trajectory=paths["trajectory"], overwrite=True))
    t_whole = time.perf_counter() - t0
    t0 = time.perf_counter()
    tiled = run_audit(tiles, os.path.join(work, "tiled"), AuditOptions(trajectory=paths["trajectory"], overwrite=True))
    t_tiled = time.perf_counter() - t0
    a = read_cloud(whole.paths["classified"])
    b = read_cloud(tiled.paths["classified"])
    n_tile_points = sum(read_cloud(t).n_points for t in tiles)
    # same points, same order? (the merge keeps the first tile's order, so compare by key)
    key_a = np.round(a.absolute_xyz() * 1000).astype(np.int64)
    key_b = np.round(b.absolute_xyz() * 1000).astype(np.int64)
    oa = np.lexsort(key_a.T[::-1])
    ob = np.lexsort(key_b.T[::-1])
    same_points = a.n_points == b.n_points and bool(np.array_equal(key_a[oa], key_b[ob]))
    cls_a = np.asarray(a.las.classification)[oa]
    cls_b = np.asarray(b.las.classification)[ob]
    agree = float(np.mean(cls_a == cls_b)) if same_points else None
    sa, sb = _stairs(whole.layers), _stairs(tiled.layers)
    pairs = _match_stairs(sa, sb)
    report = {
        "scene": {"kind": args.kind, "seed": args.seed, "length_m": args.length_m, "points": a.n_points},
        "tiles": args.tiles, "overlap_m": args.overlap_m, "tile_points": n_tile_points,
        "merged_points": b.n_points, "same_points": same_points,
        "class_agreement_pct": None if agree is None else round(100 * agree, 3),
        "seconds": {"whole": round(t_whole, 1), "tiled": round(t_tiled, 1)},
        "stairs": {"whole": len(sa), "tiled": len(sb), "matched": len(pairs),
                   "same_step_count": sum(1 for i, j, _ in pairs if sa[i]["steps"] == sb[j]["steps"]),
                   "max_centroid_shift_m": round(max((d for *_, d in pairs), default=0.0), 3)},
        "curbs": {"whole": _curb_summary(whole.layers), "tiled": _curb_summary(tiled.layers),
                  "whole_length_covered_by_tiled_pct": _kerb_agreement(whole.layers, tiled.layers)[0],
                  "tiled_length_covered_by_whole_pct": _kerb_agreement(tiled.layers, whole.layers)[0],
                  "same_kerb_type_pct": _kerb_agreement(whole.layers, tiled.layers)[1]},
        "counts": {name: {"whole": len(whole.layers[name]), "tiled": len(tiled.layers[name])}
                   for name in ("sidewalks", "ramps", "roads", "barriers", "steps")},
        "sidewalk_area_m2": {"whole": whole.summary["sidewalk_area_m2"], "tiled": tiled.summary["sidewalk_area_m2"]},
    }
    # where do the classes differ: within 5 m of a tile border, or elsewhere?
    if same_points:
        xy = a.absolute_xyz()[oa, :2]
        axis = int(np.argmax(xy.max(axis=0) - xy.min(axis=0)))
        edges = np.linspace(xy[:, axis].min(), xy[:, axis].max(), args.tiles + 1)[1:-1]
        near = np.min(np.abs(xy[:, axis][:, None] - edges[None, :]), axis=1) < 5.0 if len(edges) else \
            np.zeros(len(xy), bool)
        diff = cls_a != cls_b
        report["differences"] = {"total": int(diff.sum()), "within_5m_of_a_border": int((diff & near).sum())}
    print(json.dumps(report, indent=1))
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(report, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
