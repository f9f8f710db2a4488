"""What numpy's transparent huge page request costs the classifier (core.parallel.small_pages).

    .venv/bin/python -P bench/pages.py [--length-m 115] [--runs 2] [--json bench/pages.json]

Classifies one generated street in fresh processes, alternating two modes:
``small pages`` (the product: numpy's request off while the pipeline runs) and
``huge pages`` (``NUMPY_MADVISE_HUGEPAGE=1``, which small_pages leaves alone: numpy's
own default). Prints the median wall, user and system seconds, peak RSS and the
stages of each mode. Where the kernel's THP defrag is not ``madvise`` the two may not
differ; the script prints the host's settings beside the figures.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

CHILD = r"""
import json, resource, sys, time
from urban_ground.core.classify import classify_points
from urban_ground.core.io import read_cloud, read_trajectory_csv
cloud = read_cloud(sys.argv[1])
traj = read_trajectory_csv(sys.argv[2]).local(cloud.origin)
t0 = time.perf_counter()
res = classify_points(cloud.xyz, traj)
wall = time.perf_counter() - t0
ru = resource.getrusage(resource.RUSAGE_SELF)
print(json.dumps({"seconds": wall, "user_s": ru.ru_utime, "system_s": ru.ru_stime,
                  "peak_rss_mb": ru.ru_maxrss / 1024, "points": len(cloud.xyz), "stages": res.seconds}))
"""

MODES = {"small pages": {}, "huge pages": {"NUMPY_MADVISE_HUGEPAGE": "1"}}


def _thp():
    out = {}
    for name in ("enabled", "defrag"):
        try:
            with open(f"/sys/kernel/mm/transparent_hugepage/{name}") as f:
                out[name] = f.read().strip()
        except OSError:
            out[name] = "unknown"
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--length-m", type=float, default=115.0, help="street length (115 m: about 1.5 M points)")
    ap.add_argument("--runs", type=int, default=2, help="runs per mode, alternated")
    ap.add_argument("--json", help="write the figures here")
    args = ap.parse_args()
    from urban_ground.core.synthetic import generate_scene, write_scene

    work = tempfile.mkdtemp(prefix="ug_pages_")
    paths = write_scene(generate_scene("street", seed=3, length_m=args.length_m), work)
    env = {k: v for k, v in os.environ.items() if k != "NUMPY_MADVISE_HUGEPAGE"}
    runs = {mode: [] for mode in MODES}
    for i in range(args.runs):
        for mode, extra in MODES.items():
            res = subprocess.run([sys.executable, "-P", "-c", CHILD, paths["scene"], paths["trajectory"]],
                                 capture_output=True, text=True, check=True, env={**env, **extra})
            runs[mode].append(json.loads(res.stdout.strip().splitlines()[-1]))
            r = runs[mode][-1]
            print(f"run {i + 1} {mode}: {r['seconds']:.1f} s (user {r['user_s']:.1f}, system {r['system_s']:.1f}), "
                  f"peak RSS {r['peak_rss_mb']:.0f} MB", flush=True)
    thp = _thp()
    print(f"\ntransparent huge pages: enabled {thp['enabled']}, defrag {thp['defrag']}; "
          f"{runs['small pages'][0]['points']} points")
    summary = {}
    for mode, rs in runs.items():
        rs.sort(key=lambda r: r["seconds"])
        med = rs[len(rs) // 2]
        summary[mode] = med
        stages = ", ".join(f"{k} {v:.1f}" for k, v in med["stages"].items())
        print(f"{mode:12s} median {med['seconds']:.1f} s, system {med['system_s']:.1f} s, "
              f"peak RSS {med['peak_rss_mb']:.0f} MB\n  {stages}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"thp": thp, "runs": runs, "median": summary}, f, indent=1)


if __name__ == "__main__":
    main()
