"""The tiled audit on Dask against the serial tiled audit: wall time, identical outputs?

    .venv/bin/python -P bench/dask_tiles.py [--length-m 220] [--tiles 8] [--json bench/dask_tiles.json]
                                            [--workdir DIR] [--reuse]

Generates a street, cuts it into --tiles overlapping tiles (core.tiles.cut_tiles), then
audits the folder twice: serially in this process (the classifier using both cores
through threads) and on a ``dask.distributed`` local cluster of single-threaded
worker processes, one per core (``scheduler="local"``). Compares the classified clouds point by point
(class and region) and the accessibility layers feature by feature (every attribute and
geometry), and prints the wall times.
"""
import argparse
import json
import os
import tempfile
import time

import numpy as np


def _same(va, vb):
    if hasattr(va, "equals"):  # shapely geometries
        return va.equals(vb)
    if isinstance(va, float) and isinstance(vb, float) and np.isnan(va) and np.isnan(vb):
        return True
    return bool(np.array_equal(np.asarray(va, dtype=object), np.asarray(vb, dtype=object)))


def _layers_equal(a, b):
    """Differences between two sets of layers (name -> records), every field and geometry."""
    diffs = []
    for name in sorted(set(a) | set(b)):
        ra, rb = a.get(name, []), b.get(name, [])
        if len(ra) != len(rb):
            diffs.append(f"{name}: {len(ra)} vs {len(rb)} features")
            continue
        for i, (fa, fb) in enumerate(zip(ra, rb)):
            for key in sorted(set(fa) | set(fb)):
                if not _same(fa.get(key), fb.get(key)):
                    diffs.append(f"{name}[{i}].{key}: {fa.get(key)!r} vs {fb.get(key)!r}")
    return diffs


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--length-m", type=float, default=220.0)
    ap.add_argument("--tiles", type=int, default=8)
    ap.add_argument("--overlap-m", type=float, default=2.0)
    ap.add_argument("--json", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "dask_tiles.json"))
    ap.add_argument("--workdir", default=None)
    ap.add_argument("--reuse", action="store_true", help="compare the outputs of an earlier run in --workdir")
    args = ap.parse_args()
    import laspy

    from urban_ground.core.audit import AuditOptions, run_audit
    from urban_ground.core.io.vector import read_gpkg
    from urban_ground.core.synthetic import generate_scene, write_scene
    from urban_ground.core.tiles import cut_tiles

    work = args.workdir or tempfile.mkdtemp(prefix="ug_dask_")
    times_path = os.path.join(work, "times.json")
    if args.reuse and os.path.isfile(times_path):
        times = json.load(open(times_path))
        tiles = sorted(os.path.join(work, "tiles", n) for n in os.listdir(os.path.join(work, "tiles")))
    else:
        paths = write_scene(generate_scene("street", seed=1, length_m=args.length_m), os.path.join(work, "scene"))
        tiles = cut_tiles(paths["scene"], os.path.join(work, "tiles"), n_tiles=args.tiles, overlap_m=args.overlap_m)
        times = {}
        for label, scheduler in (("serial", None), ("dask", "local")):
            t0 = time.perf_counter()
            run_audit(tiles, os.path.join(work, label),
                      AuditOptions(trajectory=paths["trajectory"], scheduler=scheduler, overwrite=True))
            times[label] = time.perf_counter() - t0
            print(f"{label}: {times[label]:.1f} s", flush=True)
        with open(times_path, "w") as fh:
            json.dump(times, fh)
    a = laspy.read(os.path.join(work, "serial", "classified.laz"))
    b = laspy.read(os.path.join(work, "dask", "classified.laz"))
    same_class = bool(np.array_equal(np.asarray(a.classification), np.asarray(b.classification)))
    same_region = bool(np.array_equal(np.asarray(a.region), np.asarray(b.region)))
    layers = {label: read_gpkg(os.path.join(work, label, "accessibility.gpkg"))[0] for label in ("serial", "dask")}
    diffs = _layers_equal(layers["serial"], layers["dask"])
    runs = {label: {"seconds": times[label]} for label in times}
    counts = {k: len(v) for k, v in layers["serial"].items()}
    from urban_ground.core.parallel import n_threads

    workers = n_threads()  # the local cluster's size: one worker per core
    out = {"points": int(len(a.points)), "tiles": len(tiles), "workers": workers,
           "serial_s": runs["serial"]["seconds"], "dask_s": runs["dask"]["seconds"],
           "note": "serial: one process, the classifier's kernels on both cores (threads); Dask: a local "
                   "cluster of single-threaded worker processes, one tile each at a time",
           "same_class_per_point": same_class, "same_region_per_point": same_region,
           "feature_differences": diffs[:50], "features": counts}
    print(f"{out['points']} points in {len(tiles)} tiles: serial {out['serial_s']:.1f} s, Dask local cluster of "
          f"{workers} workers {out['dask_s']:.1f} s")
    print(f"same class per point: {same_class}; same region: {same_region}; features {counts}; "
          f"{len(diffs)} feature differences")
    for d in diffs[:10]:
        print("  ", d)
    with open(args.json, "w") as fh:
        json.dump(out, fh, indent=1)
    print(f"written to {args.json}")


if __name__ == "__main__":
    main()
