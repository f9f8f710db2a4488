"""Speed and memory of the classifier by scene size, against the cost of one neighbour search.

    .venv/bin/python -P bench/perf.py [--sizes 0.5,1.6,5,16] [--runs 3] [--json bench/perf.json]
                                      [--workdir DIR] [--strips-above 10] [--strip-m 120]

For each size (millions of points) a generated street scene of that size is written
once (cached in --workdir); then each run is a fresh process (so its peak RSS is its own)
that reads the scene and:

* classifies it with its trajectory (``classify_points``, the whole pipeline in memory;
  above ``--strips-above`` M points, ``stream.classify_large`` in strips of ``--strip-m``
  (default 120 m), the way a file larger than memory is processed) and times every stage;
* extracts the accessibility layers from the result (``features.extract_cloud``; in-memory
  sizes only);
* runs one k = 50 neighbour search over the same points (cKDTree built and queried on
  both cores, in knn's chunks of queries and with the pipeline's memory settings, as the
  query the pipeline starts with): the *floor* no pipeline on these points can beat by much.

Printed and written to JSON (median of --runs per size): seconds per stage, classify and
extract totals, floor, total / floor, points per second, microseconds per point and how
that grows with size (relative to the 1.6 M scene), peak RSS. Timings are measurements of
this machine, not assertions.
"""
import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile

#: points per metre of the default generated street (measured: 1 522 941 points in 110 m)
_POINTS_PER_M = 13_845.0

CHILD = r"""
import json, resource, sys, time
import numpy as np
from urban_ground.core.io import read_cloud, read_trajectory_csv
scene, traj_path, mode, out, strip_m = sys.argv[1:6]
cloud = read_cloud(scene)
traj = read_trajectory_csv(traj_path)
rec = {"points": int(cloud.n_points), "mode": mode}
t0 = time.perf_counter()
if mode == "memory":
    from urban_ground.core.classify import classify_cloud
    res = classify_cloud(cloud, traj)
    rec["stages"] = {k: round(v, 3) for k, v in res.seconds.items()}
    cls, region = res.classification, res.region
else:
    from urban_ground.core.stream import classify_large
    del cloud
    r = classify_large(scene, out, trajectory=traj, tile_m=float(strip_m), overlap_m=5.0)
    rec["stages"] = {k: round(v, 3) for k, v in r.seconds.items()}
    rec["strips"] = r.strips
    rec["strip_m"] = float(strip_m)
    cloud = read_cloud(out)
    cls = np.asarray(cloud.las.classification)
rec["classify_s"] = time.perf_counter() - t0
rec["rss_classify_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
from urban_ground.core.features import extract_cloud, load_standard
rec["extract_s"] = None
if mode == "memory":  # (the layers of a strip-classified city are extracted per district)
    from urban_ground.core.io import write_classified
    write_classified(out, cloud, cls, region)
    cloud = read_cloud(out)
    t0 = time.perf_counter()
    extract_cloud(cloud, load_standard("iso21542"))
    rec["extract_s"] = time.perf_counter() - t0
import inspect
from scipy.spatial import cKDTree
from urban_ground.core.classify.normals import knn
from urban_ground.core.parallel import pipeline_memory
xyz = cloud.xyz
# the floor under the pipeline's own conditions (core.parallel.pipeline_memory: small
# pages, freed memory reused) and knn's chunk of queries
# (without them the floor would be slower than the pipeline's own identical first search,
# which would flatter the ratio)
chunk = inspect.signature(knn).parameters["chunk"].default
with pipeline_memory():
    t0 = time.perf_counter()
    tree = cKDTree(xyz, balanced_tree=False, compact_nodes=False)
    for s in range(0, len(xyz), chunk):
        tree.query(xyz[s:s + chunk], k=51, workers=-1)
    rec["floor_s"] = time.perf_counter() - t0
rec["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(json.dumps(rec))
"""


def _scene(workdir, size_m_points):
    from urban_ground.core.synthetic import generate_scene, write_scene

    length = max(20.0, size_m_points * 1e6 / _POINTS_PER_M)
    folder = os.path.join(workdir, f"street_{size_m_points:g}M")
    paths = {"scene": os.path.join(folder, "scene.laz"), "trajectory": os.path.join(folder, "trajectory.csv")}
    if not os.path.isfile(paths["scene"]):
        print(f"generating a {length:.0f} m street (~{size_m_points:g} M points) ...", flush=True)
        write_scene(generate_scene("street", seed=1, length_m=length), folder)
    return paths


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="0.5,1.6,5,16", help="scene sizes, millions of points")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--strips-above", type=float, default=10.0,
                    help="above this many million points classify in strips (default 10: the 16 M scene "
                         "would need ~20 GB in one piece, most of this machine)")
    ap.add_argument("--strip-m", type=float, default=120.0,
                    help="strip width of the sizes classified in strips, m (default 120, the product's default "
                         "on this machine, stream.default_strip_m; each strip also reads 5 m of context on both "
                         "sides)")
    ap.add_argument("--runs-strips", type=int, default=1, help="runs of the sizes classified in strips (default 1)")
    ap.add_argument("--json", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "perf.json"))
    ap.add_argument("--workdir", default=os.path.join(tempfile.gettempdir(), "urban_ground_perf"))
    args = ap.parse_args()
    os.makedirs(args.workdir, exist_ok=True)
    sizes = [float(s) for s in args.sizes.split(",")]
    rows = []
    for size in sizes:
        paths = _scene(args.workdir, size)
        mode = "strips" if size > args.strips_above else "memory"
        runs = []
        for i in range(args.runs if mode == "memory" else args.runs_strips):
            out = os.path.join(args.workdir, f"classified_{size:g}M.laz")
            res = subprocess.run([sys.executable, "-P", "-c", CHILD, paths["scene"], paths["trajectory"], mode, out,
                                  str(args.strip_m)],
                                 capture_output=True, text=True)
            if res.returncode:
                sys.exit(f"run failed for {size} M points:\n{res.stderr[-3000:]}")
            runs.append(json.loads(res.stdout.strip().splitlines()[-1]))
            r = runs[-1]
            print(f"{size:g} M run {i + 1} ({mode}): classify {r['classify_s']:.1f} s, extract {r['extract_s']} s, "
                  f"floor {r['floor_s']:.1f} s, peak RSS {r['peak_rss_mb']:.0f} MB", flush=True)
        runs.sort(key=lambda r: r["classify_s"])
        med = runs[len(runs) // 2]
        n = med["points"]
        med.update(size_m_points=size, runs=len(runs), all_classify_s=[round(r["classify_s"], 2) for r in runs],
                   ratio_to_floor=med["classify_s"] / med["floor_s"],
                   points_per_s=n / med["classify_s"], us_per_point=1e6 * med["classify_s"] / n,
                   us_per_point_with_extract=(1e6 * (med["classify_s"] + med["extract_s"]) / n
                                              if med["extract_s"] is not None else None))
        rows.append(med)
    ref = next((r for r in rows if abs(r["size_m_points"] - 1.6) < 1e-9), rows[0])
    for r in rows:
        r["cost_growth_vs_ref"] = r["us_per_point"] / ref["us_per_point"]
    # the paper's four datasets (Sec. 4.1 and 4.2; Matlab on an i7 at 3.4 GHz): 1.6 M points
    # in 497 s, 1.5 M in 519 s, 0.85 M in 268 s, 1.4 M in 716 s. Its fastest per-point rate
    # is dataset 1's, 311 us/point (the 268 s of dataset 3 are for 0.85 M points only)
    paper_datasets = ((1.6e6, 497.0), (1.5e6, 519.0), (0.85e6, 268.0), (1.4e6, 716.0))
    paper_fastest_us = min(1e6 * seconds / points for points, seconds in paper_datasets)
    print()
    print(f"{'size':>6} {'points':>10} {'mode':>7} {'classify s':>10} {'extract s':>9} {'floor s':>8} "
          f"{'/floor':>6} {'pts/s':>9} {'us/pt':>6} {'growth':>6} {'RSS MB':>7} {'x paper':>7}")
    for r in rows:
        print(f"{r['size_m_points']:>5g}M {r['points']:>10d} {r['mode']:>7} {r['classify_s']:>10.1f} "
              f"{r['extract_s'] if r['extract_s'] is not None else float('nan'):>9.1f} {r['floor_s']:>8.1f} "
              f"{r['ratio_to_floor']:>6.2f} {r['points_per_s']:>9.0f} "
              f"{r['us_per_point']:>6.1f} {r['cost_growth_vs_ref']:>6.2f} {r['peak_rss_mb']:>7.0f} "
              f"{paper_fastest_us / r['us_per_point']:>7.1f}")
    print()
    for r in rows:
        print(f"{r['size_m_points']:g} M stages: " + ", ".join(f"{k} {v:.1f}" for k, v in r["stages"].items()))
    with open(args.json, "w") as fh:
        json.dump({"machine": {"cpus": os.cpu_count(), "python": platform.python_version()},
                   "paper_fastest_us_per_point": paper_fastest_us, "rows": rows}, fh, indent=1)
    print(f"\nwritten to {args.json}")


if __name__ == "__main__":
    main()
