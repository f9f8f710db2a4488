"""A 50 M-point file in bounded memory, and its strip borders against an untiled run.

    .venv/bin/python -P bench/bigfile.py [--parts 4 --part-length-m 900] [--cut-m 360]
                                         [--json bench/bigfile.json] [--workdir DIR]

1. Generates --parts streets of --part-length-m each (seeds 1, 2, ...), laid end to end
   along one axis, and writes them as one LAZ (~12.5 M points per 900 m part) with one
   trajectory, chunk by chunk.
2. Classifies it with ``stream.classify_large`` (60 m strips, 5 m overlap) in a child
   process and records wall time and the child's peak RSS.
3. Cuts a --cut-m window (~5 M points) out of the middle of the file, classifies the cut
   in one piece (``classify_file``, no strips), and compares the class of every point of
   the cut with the strip run: overall, within 5 m of a strip border, and away from the
   borders. The cut's own ends (10 m, where it lacks the context the big run had) are
   left out of the comparison.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

CHILD = r"""
import json, resource, sys, time
t0 = time.perf_counter()
mode = sys.argv[1]
if mode == "strips":
    from urban_ground.core.stream import classify_large
    r = classify_large(sys.argv[2], sys.argv[3], trajectory=sys.argv[4], tile_m=60.0, overlap_m=5.0)
    info = {"strips": r.strips, "regions_joined": r.regions_joined, "passes": r.seconds}
else:
    from urban_ground.core.classify import classify_file
    classify_file(sys.argv[2], sys.argv[3], trajectory=sys.argv[4])
    info = {}
info.update(seconds=time.perf_counter() - t0, peak_rss_mb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
print(json.dumps(info))
"""


def _child(*args):
    res = subprocess.run([sys.executable, "-P", "-c", CHILD, *map(str, args)], capture_output=True, text=True)
    if res.returncode:
        sys.exit(res.stderr[-3000:])
    return json.loads(res.stdout.strip().splitlines()[-1])


def _write_big(work, parts, part_length_m):
    """Write the parts as one file; return (path, trajectory path, axis origin)."""
    import laspy

    from urban_ground.core.io import Trajectory, read_trajectory_csv, write_trajectory_csv
    from urban_ground.core.synthetic import DEFAULT_ORIGIN, generate_scene, write_scene

    big = os.path.join(work, "big.laz")
    traj_path = os.path.join(work, "big_trajectory.csv")
    if os.path.isfile(big) and os.path.isfile(traj_path):
        return big, traj_path
    writer = None
    traj_xyz, traj_t = [], []
    t_offset = 0.0
    try:
        for i in range(parts):
            origin = (DEFAULT_ORIGIN[0] + i * part_length_m, DEFAULT_ORIGIN[1], DEFAULT_ORIGIN[2])
            folder = os.path.join(work, f"part_{i + 1}")
            print(f"generating part {i + 1}/{parts} ({part_length_m:.0f} m) ...", flush=True)
            paths = write_scene(generate_scene("street", seed=i + 1, length_m=part_length_m, origin=origin,
                                               azimuth_deg=90.0), folder)
            las = laspy.read(paths["scene"])
            if writer is None:
                header = laspy.LasHeader(point_format=las.header.point_format, version=las.header.version)
                header.offsets, header.scales = las.header.offsets, las.header.scales
                for vlr in las.header.vlrs:
                    header.vlrs.append(vlr)
                writer = laspy.open(big, mode="w", header=header, do_compress=True)
            rec = laspy.ScaleAwarePointRecord.zeros(len(las.points), header=writer.header)
            for name in las.point_format.dimension_names:
                rec[name] = las[name]
            # each part has its own offsets: the raw X, Y, Z copied above are re-scaled here
            for name in ("x", "y", "z"):
                rec[name] = np.asarray(las[name])
            writer.write_points(rec)
            traj = read_trajectory_csv(paths["trajectory"])
            traj_xyz.append(traj.xyz)
            t = traj.time if traj.time is not None else np.arange(len(traj.xyz), dtype=float)
            traj_t.append(t - t.min() + t_offset)
            t_offset = traj_t[-1].max() + 1.0
            del las, rec
            for name in os.listdir(folder):
                os.remove(os.path.join(folder, name))
            os.rmdir(folder)
    finally:
        if writer is not None:
            writer.close()
    write_trajectory_csv(traj_path, Trajectory(xyz=np.concatenate(traj_xyz), time=np.concatenate(traj_t)))
    return big, traj_path


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=4)
    ap.add_argument("--part-length-m", type=float, default=900.0)
    ap.add_argument("--cut-m", type=float, default=360.0)
    ap.add_argument("--json", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "bigfile.json"))
    ap.add_argument("--workdir", default=os.path.join(tempfile.gettempdir(), "urban_ground_bigfile"))
    args = ap.parse_args()
    import laspy

    from urban_ground.core.stream import strip_edges

    os.makedirs(args.workdir, exist_ok=True)
    big, traj = _write_big(args.workdir, args.parts, args.part_length_m)
    with laspy.open(big) as reader:
        header = reader.header
        n = header.point_count
    print(f"{big}: {n} points", flush=True)
    out = os.path.join(args.workdir, "big_classified.laz")
    strips = _child("strips", big, out, traj)
    print(f"strips: {strips['seconds']:.0f} s ({1e6 * strips['seconds'] / n:.1f} us/point), "
          f"peak RSS {strips['peak_rss_mb']:.0f} MB, {strips['strips']} strips", flush=True)

    # the cut: a window in the middle of the file, written in file order
    edges = strip_edges(header, 60.0)
    axis, origin = edges.axis, edges.origin
    lo_all, hi_all = header.mins[axis], header.maxs[axis]
    mid = 0.5 * (lo_all + hi_all)
    lo, hi = mid - args.cut_m / 2, mid + args.cut_m / 2
    cut = os.path.join(args.workdir, "cut.laz")
    idx, cls_strips, u_cut = [], [], []
    with laspy.open(big) as reader, laspy.open(out) as classified, \
            laspy.open(cut, mode="w", header=reader.header, do_compress=True) as writer:
        start = 0
        for points, cpoints in zip(reader.chunk_iterator(1_000_000), classified.chunk_iterator(1_000_000)):
            u = np.asarray(points.x if axis == 0 else points.y)
            sel = np.flatnonzero((u >= lo) & (u <= hi))
            writer.write_points(points[sel])
            idx.append(start + sel)
            cls_strips.append(np.asarray(cpoints.classification)[sel])
            u_cut.append(u[sel])
            start += len(points)
    idx, cls_strips, u_cut = np.concatenate(idx), np.concatenate(cls_strips), np.concatenate(u_cut)
    print(f"cut: {len(idx)} points between {lo:.0f} and {hi:.0f}", flush=True)
    cut_out = os.path.join(args.workdir, "cut_classified.laz")
    whole = _child("whole", cut, cut_out, traj)
    cls_whole = np.asarray(laspy.read(cut_out).classification)
    inner = (u_cut > lo + 10) & (u_cut < hi - 10)
    borders = origin + 60.0 * np.arange(int((hi - origin) / 60.0) + 2)
    d_border = np.min(np.abs(u_cut[:, None] - borders[None, :]), axis=1)
    near = inner & (d_border < 5.0)
    far = inner & ~near
    agree = cls_whole == cls_strips
    res = {"points": int(n), "strips": strips, "cut_points": int(len(idx)), "cut_whole_run": whole,
           "agreement_inner": float(agree[inner].mean()), "agreement_near_borders": float(agree[near].mean()),
           "agreement_away_from_borders": float(agree[far].mean()), "points_near_borders": int(near.sum())}
    from urban_ground.core import classes as C

    for code, name in C.CLASS_NAMES.items():
        m = inner & ((cls_whole == code) | (cls_strips == code))
        if m.any():
            res[f"agreement_{name}"] = float(agree[m].mean())
    print(json.dumps(res, indent=1))
    with open(args.json, "w") as fh:
        json.dump(res, fh, indent=1)


if __name__ == "__main__":
    main()
