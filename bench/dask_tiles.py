"""The tiled audit on Dask against the serial tiled audit: wall time, identical outputs?

    .venv/bin/python -P bench/dask_tiles.py [--length-m 220] [--tiles 8] [--workers 2]
                                            [--json bench/dask_tiles.json] [--workdir DIR]

Generates a street, cuts it into --tiles overlapping tiles (core.tiles.cut_tiles), then
audits the folder twice: serially in this process (the classifier using both cores
through threads) and on a ``dask.distributed`` local cluster of --workers single-threaded
worker processes (``scheduler="local"``). Compares the classified clouds point by point
(class and region) and the accessibility layers feature by feature (every attribute and
geometry), and prints the wall times.
"""
import argparse
import json
import os
import tempfile
import time

import numpy as np


def _layers_equal(a, b):
    diffs = []
    for name in sorted(set(a) | set(b)):
        ra, rb = a.get(name, []), b.get(name, [])
        if len(ra) != len(rb):
            diffs.append(f"{name}: {len(ra)} vs {len(rb)} features")
            continue
        for i, (fa, fb) in enumerate(zip(ra, rb)):
            for key in sorted(set(fa) | set(fb)):
                va, vb = fa.get(key), fb.get(key)
                same = va.equals(vb) if hasattr(va, "equals") else (
                    va == vb or (isinstance(va, float) and isinstance(vb, float) and np.isnan(va) and np.isnan(vb)))
                if not same:
                    diffs.append(f"{name}[{i}].{key}: {va!r} vs {vb!r}")
    return diffs


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--length-m", type=float, default=220.0)
    ap.add_argument("--tiles", type=int, default=8)
    ap.add_argument("--overlap-m", type=float, default=2.0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--json", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "dask_tiles.json"))
    ap.add_argument("--workdir", default=None)
    args = ap.parse_args()
    import laspy

    from urban_ground.core.audit import run_audit
    from urban_ground.core.synthetic import generate_scene, write_scene
    from urban_ground.core.tiles import cut_tiles

    work = args.workdir or tempfile.mkdtemp(prefix="ug_dask_")
    paths = write_scene(generate_scene("street", seed=1, length_m=args.length_m), os.path.join(work, "scene"))
    tiles = cut_tiles(paths["scene"], os.path.join(work, "tiles"), n_tiles=args.tiles, overlap_m=args.overlap_m)
    runs = {}
    for label, scheduler in (("serial", None), ("dask", "local")):
        t0 = time.perf_counter()
        res = run_audit(tiles, os.path.join(work, label), trajectory=paths["trajectory"], scheduler=scheduler,
                        overwrite=True)
        runs[label] = {"seconds": time.perf_counter() - t0, "result": res}
        print(f"{label}: {runs[label]['seconds']:.1f} s", flush=True)
    a = laspy.read(runs["serial"]["result"].paths["classified"])
    b = laspy.read(runs["dask"]["result"].paths["classified"])
    same_class = bool(np.array_equal(np.asarray(a.classification), np.asarray(b.classification)))
    same_region = bool(np.array_equal(np.asarray(a.region), np.asarray(b.region)))
    diffs = _layers_equal(runs["serial"]["result"].layers, runs["dask"]["result"].layers)
    counts = {k: len(v) for k, v in runs["serial"]["result"].layers.items()}
    out = {"points": int(len(a.points)), "tiles": len(tiles), "workers": args.workers,
           "serial_s": runs["serial"]["seconds"], "dask_s": runs["dask"]["seconds"],
           "same_class_per_point": same_class, "same_region_per_point": same_region,
           "feature_differences": diffs[:50], "features": counts}
    print(f"{out['points']} points in {len(tiles)} tiles: serial {out['serial_s']:.1f} s, Dask local cluster of "
          f"{args.workers} workers {out['dask_s']:.1f} s")
    print(f"same class per point: {same_class}; same region: {same_region}; features {counts}; "
          f"{len(diffs)} feature differences")
    for d in diffs[:10]:
        print("  ", d)
    with open(args.json, "w") as fh:
        json.dump(out, fh, indent=1)
    print(f"written to {args.json}")


if __name__ == "__main__":
    main()
