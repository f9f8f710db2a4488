"""Fingerprints of what the classifier and the layers produce, for structural changes.

    .venv/bin/python -P bench/fingerprint.py --json /tmp/before.json [--quick]
    .venv/bin/python -P bench/fingerprint.py --json /tmp/after.json --compare /tmp/before.json

A structural commit (code moved, renamed or split, nothing decided differently) must leave
every fingerprint equal. For each scene of ``bench/accuracy.py`` (its ``SCENES``, or
``QUICK``) the classes and regions of every point (topology on) are hashed, with the
classifier's log messages; for the demo street (street, seed 1, 100 m) every layer is
hashed feature by feature (geometry WKB and every field, in order). ``--compare`` prints
each difference and exits 1 if there is any.
"""
import argparse
import hashlib
import json
import os
import sys
import tempfile

import numpy as np
import shapely

from urban_ground.core.classify import ClassifierParams, classify_points
from urban_ground.core.features import extract_features
from urban_ground.core.io import read_cloud, read_trajectory_csv
from urban_ground.core.synthetic import generate_scene, write_scene

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from accuracy import QUICK, SCENES  # noqa: E402  (a sibling script, not a module of the package)

DEMO = ("street", 1, 100.0)


def _digest(*arrays):
    h = hashlib.sha256()
    for a in arrays:
        h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()[:16]


def _layer_digest(records):
    h = hashlib.sha256()
    for rec in records:
        for key in sorted(rec):
            value = rec[key]
            if key == "geometry":
                value = shapely.to_wkb(value, hex=True) if value is not None else None
            h.update(f"{key}={value!r};".encode())
        h.update(b"\n")
    return h.hexdigest()[:16]


def _scene(work, kind, seed, length):
    folder = os.path.join(work, f"{kind}_{seed}_{int(length)}")
    if not os.path.exists(os.path.join(folder, "scene.laz")):
        write_scene(generate_scene(kind, seed=seed, length_m=length), folder)
    cloud = read_cloud(os.path.join(folder, "scene.laz"))
    traj = read_trajectory_csv(os.path.join(folder, "trajectory.csv")).local(cloud.origin)
    return cloud, traj


def fingerprints(scenes, work):
    out = {"classes": {}, "layers": {}}
    for kind, seed, length in scenes:
        cloud, traj = _scene(work, kind, seed, length)
        res = classify_points(cloud.xyz, traj, ClassifierParams())
        name = f"{kind}_{seed}_{int(length)}"
        out["classes"][name] = {"classification": _digest(res.classification), "region": _digest(res.region),
                                "messages": res.messages}
        print(f"{name}: {out['classes'][name]['classification']} {out['classes'][name]['region']}", flush=True)
        if (kind, seed, length) == DEMO:
            layers = extract_features(cloud.xyz, res.classification)
            out["layers"] = {layer: {"features": len(recs), "digest": _layer_digest(recs)}
                             for layer, recs in sorted(layers.items())}
            print(f"demo layers: {out['layers']}", flush=True)
    return out


def compare(before, after):
    diffs = []
    for part in ("classes", "layers"):
        for name in sorted(set(before[part]) | set(after[part])):
            if before[part].get(name) != after[part].get(name):
                diffs.append(f"{part} {name}: {before[part].get(name)} -> {after[part].get(name)}")
    return diffs


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="the four short scenes of accuracy.py --quick")
    ap.add_argument("--json", required=True, help="write the fingerprints here")
    ap.add_argument("--compare", help="fingerprints of an earlier run to compare with")
    ap.add_argument("--workdir", default=os.path.join(tempfile.gettempdir(), "ug_fingerprint_scenes"),
                    help="where generated scenes are kept between runs")
    args = ap.parse_args()
    scenes = list(QUICK if args.quick else SCENES)
    if DEMO not in scenes:
        scenes.append(DEMO)
    result = fingerprints(scenes, args.workdir)
    with open(args.json, "w") as f:
        json.dump(result, f, indent=1)
    if args.compare:
        with open(args.compare) as f:
            diffs = compare(json.load(f), result)
        print("\n".join(diffs) if diffs else f"identical: {len(result['classes'])} scenes' classes and regions, "
                                              f"{len(result['layers'])} demo layers")
        return 1 if diffs else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
