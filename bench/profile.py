"""A pyinstrument profile of one classification, stage by stage.

    .venv/bin/python -P bench/profile.py [--length-m 110] [--output bench/profiles/after.txt]
    .venv/bin/python -P bench/profile.py --scene /tmp/urban_ground_perf/street_5M --output ...

Generates (or reuses, in --workdir) the 110 m street of bench/classify_time.py (1.5 M
points), or takes the scene folder given by --scene (scene.laz and trajectory.csv, such as
bench/perf.py's cached 5 M street), classifies it once under pyinstrument and writes the
call tree (frames above --threshold of the run, default 1 %). The tree shows the main
thread only: time spent in worker threads (the cKDTree queries, the chunked kernels of
core/parallel.py) appears as the caller waiting.

To profile an older commit, put its package first on the path:
``git worktree add /tmp/ug_old <commit>; mkdir /tmp/ug_old_path; ln -s /tmp/ug_old
/tmp/ug_old_path/urban_ground; PYTHONPATH=/tmp/ug_old_path .venv/bin/python -P bench/profile.py ...``
"""
import argparse
import os
import tempfile
import time


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--length-m", type=float, default=110.0)
    ap.add_argument("--output", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "profiles",
                                                     "after.txt"))
    ap.add_argument("--workdir", default=os.path.join(tempfile.gettempdir(), "urban_ground_profile"))
    ap.add_argument("--scene", help="a scene folder (scene.laz, trajectory.csv) to profile instead")
    ap.add_argument("--threshold", type=float, default=0.01, help="smallest share of the run a frame shown has")
    args = ap.parse_args()
    from pyinstrument import Profiler
    from pyinstrument.renderers import ConsoleRenderer

    import urban_ground
    from urban_ground.core.classify import classify_points
    from urban_ground.core.io import read_cloud, read_trajectory_csv
    from urban_ground.core.synthetic import generate_scene, write_scene

    folder = args.scene or os.path.join(args.workdir, f"street_{args.length_m:g}m")
    if not args.scene and not os.path.isfile(os.path.join(folder, "scene.laz")):
        write_scene(generate_scene("street", seed=1, length_m=args.length_m), folder)
    cloud = read_cloud(os.path.join(folder, "scene.laz"))
    traj = read_trajectory_csv(os.path.join(folder, "trajectory.csv")).local(cloud.origin)
    profiler = Profiler(interval=0.01)
    t0 = time.perf_counter()
    profiler.start()
    res = classify_points(cloud.xyz, traj)
    profiler.stop()
    wall = time.perf_counter() - t0
    text = profiler.output(ConsoleRenderer(show_all=True, unicode=False, color=False,
                                           processor_options={"filter_threshold": args.threshold}))
    os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
    with open(args.output, "w") as fh:
        fh.write(f"# package: {os.path.dirname(urban_ground.__file__)}\n")
        fh.write(f"# {cloud.n_points} points, {wall:.1f} s; stages: "
                 + ", ".join(f"{k} {v:.1f} s" for k, v in res.seconds.items()) + "\n")
        fh.write(text)
    print(f"{cloud.n_points} points in {wall:.1f} s; profile written to {args.output}")


if __name__ == "__main__":
    main()
