"""Wall time and peak memory of classifying one generated scene (median of N runs).

    .venv/bin/python -P bench/classify_time.py [--length-m 110] [--runs 3]

Each run is a fresh process (so peak RSS is that run's), classifying scene.laz with its
trajectory through the CLI path (read, classify, write LAZ). Prints per-stage seconds.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

CHILD = r"""
import json, resource, sys, time
from urban_ground.core.classify import classify_file
t0 = time.perf_counter()
res = classify_file(sys.argv[1], sys.argv[2], trajectory=sys.argv[3])
print(json.dumps({"seconds": time.perf_counter() - t0, "stages": res.seconds,
                  "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                  "points": int(len(res.classification))}))
"""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--length-m", type=float, default=110.0, help="street length (110 m: about 1.5 M points)")
    ap.add_argument("--runs", type=int, default=3)
    args = ap.parse_args()
    from urban_ground.core.synthetic import generate_scene, write_scene

    work = tempfile.mkdtemp(prefix="ug_time_")
    paths = write_scene(generate_scene("street", seed=1, length_m=args.length_m), work)
    runs = []
    for i in range(args.runs):
        out = os.path.join(work, f"classified_{i}.laz")
        res = subprocess.run([sys.executable, "-P", "-c", CHILD, paths["scene"], out, paths["trajectory"]],
                             capture_output=True, text=True, check=True)
        runs.append(json.loads(res.stdout.strip().splitlines()[-1]))
        print(f"run {i + 1}: {runs[-1]['points']} points, {runs[-1]['seconds']:.1f} s, "
              f"peak RSS {runs[-1]['peak_rss_mb']:.0f} MB")
    runs.sort(key=lambda r: r["seconds"])
    med = runs[len(runs) // 2]
    print(f"median: {med['seconds']:.1f} s, peak RSS {med['peak_rss_mb']:.0f} MB for {med['points']} points")
    for stage, sec in med["stages"].items():
        print(f"  {stage:14s} {sec:6.1f} s")


if __name__ == "__main__":
    main()
