"""The layers of a 50 M-point classified file in strips, in bounded memory, and the layers
of a 5 M-point cut of it in strips against one piece.

    .venv/bin/python -P bench/extract_large.py [--workdir /tmp/urban_ground_bigfile]
                                               [--strip-m 120] [--json bench/extract_large.json]

Reads bench/bigfile.py's outputs from --workdir: ``big_classified.laz`` (the 51.8 M-point
street classified in strips) and ``cut_classified.laz`` (its 5.1 M-point cut classified in
one piece). Run bench/bigfile.py first.

1. Extracts every layer of big_classified.laz with ``features.strips.extract_large``
   (--strip-m strips, 10 m of context) in a child process: wall time, the child's peak
   RSS, features per layer.
2. Extracts cut_classified.laz in one piece (``extract_cloud_file`` without strips) and
   in strips, each in a child process, and compares them: features per layer, curb length
   by kerb type, sidewalk and road area, the narrowest sidewalk widths, barriers by reason.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

CHILD = r"""
import collections, json, resource, sys, time
t0 = time.perf_counter()
path, mode, strip_m = sys.argv[1], sys.argv[2], float(sys.argv[3])
if mode == "strips":
    from urban_ground.core.features.strips import extract_large
    result = extract_large(path, tile_m=strip_m)
    layers, n_strips = result.layers, result.strips
else:
    from urban_ground.core.features import extract_cloud_file
    layers = extract_cloud_file(path).layers
    n_strips = 0
seconds = time.perf_counter() - t0
kerb = collections.defaultdict(float)
for r in layers["curbs"]:
    kerb[r["kerb"]] += r["length_m"]
print(json.dumps({
    "seconds": seconds, "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
    "strips": n_strips, "features": {k: len(v) for k, v in layers.items()},
    "curb_m_by_kerb": {k: round(v, 1) for k, v in sorted(kerb.items())},
    "sidewalk_m2": round(sum(r["area_m2"] for r in layers["sidewalks"]), 1),
    "road_m2": round(sum(r["area_m2"] for r in layers["roads"]), 1),
    "narrowest_sidewalk_widths_m": sorted(r["min_width_m"] for r in layers["sidewalks"])[:10],
    "barriers_by_reason": dict(sorted(collections.Counter(r["reason"] for r in layers["barriers"]).items())),
}))
"""


def _child(path, mode, strip_m):
    res = subprocess.run([sys.executable, "-P", "-c", CHILD, str(path), mode, str(strip_m)],
                         capture_output=True, text=True)
    if res.returncode:
        sys.exit(res.stderr[-3000:])
    return json.loads(res.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workdir", default=os.path.join(tempfile.gettempdir(), "urban_ground_bigfile"))
    ap.add_argument("--strip-m", type=float, default=120.0)
    ap.add_argument("--json", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "extract_large.json"))
    args = ap.parse_args()
    big = os.path.join(args.workdir, "big_classified.laz")
    cut = os.path.join(args.workdir, "cut_classified.laz")
    for path in (big, cut):
        if not os.path.isfile(path):
            sys.exit(f"{path} is missing: run bench/bigfile.py --workdir {args.workdir} first")
    import laspy

    out = {"strip_m": args.strip_m}
    for name, path in (("big", big), ("cut", cut)):
        with laspy.open(path) as reader:
            out[f"{name}_points"] = reader.header.point_count
    print(f"{out['big_points']} points in strips of {args.strip_m:g} m ...", flush=True)
    out["big_strips"] = _child(big, "strips", args.strip_m)
    r = out["big_strips"]
    print(f"  {r['strips']} strips, {r['seconds']:.0f} s, peak RSS {r['peak_rss_mb']:.0f} MB, {r['features']}")
    for mode in ("one_piece", "strips"):
        print(f"cut of {out['cut_points']} points, {mode} ...", flush=True)
        out[f"cut_{mode}"] = r = _child(cut, mode, args.strip_m)
        print(f"  {r['seconds']:.0f} s, peak RSS {r['peak_rss_mb']:.0f} MB, {r['features']}")
        print(f"  curbs {r['curb_m_by_kerb']}, sidewalks {r['sidewalk_m2']} m2, roads {r['road_m2']} m2")
        print(f"  narrowest sidewalks {r['narrowest_sidewalk_widths_m']}, barriers {r['barriers_by_reason']}")
    with open(args.json, "w") as fh:
        json.dump(out, fh, indent=1)
    print(f"written to {args.json}")


if __name__ == "__main__":
    main()
