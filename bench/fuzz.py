"""Fuzz the readers for a time budget (issue 7): LAS/LAZ header and points, trajectory CSV,
standard profiles, classifier config files. tests/test_fuzz.py runs the same targets with a
small fixed budget in every test run; this explores with fresh random examples.

    .venv/bin/python -P bench/fuzz.py [--seconds 60] [--targets las,trajectory,standard,config]

Prints, per target, the examples tried, how many the reader read or refused, and every
failure (an exception other than InputError, or a broken promise); exit code 1 on any.
Memory is capped for the readers (URBAN_GROUND_MEMORY_MB=2000 inside the LAS target).
"""
import argparse
import collections
import json
import os
import pickle
import subprocess
import sys
import tempfile
import time
import traceback
import warnings

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests"))

import fuzz_targets as F  # noqa: E402
from hypothesis import HealthCheck, given, settings  # noqa: E402

_LAST = os.environ.get("URBAN_GROUND_FUZZ_LAST")

TARGETS = {
    "las": (F.las_mutation(), lambda case: F.fuzz_las(*case)),
    "trajectory": (F.trajectory_text(), F.fuzz_trajectory),
    "standard": (F.standard_document(), F.fuzz_standard),
    "config": (F.config_document(), lambda case: F.fuzz_config(*case)),
}


def hunt(name, seconds):
    strategy, target = TARGETS[name]
    outcomes, failures = collections.Counter(), []
    deadline = time.monotonic() + seconds

    @settings(max_examples=200, deadline=None, database=None, suppress_health_check=list(HealthCheck))
    @given(strategy)
    def run(case):
        if _LAST:  # kept on disk: a native abort takes this process, the parent reports the input
            with open(_LAST, "wb") as fh:
                pickle.dump(case, fh)
        try:
            outcomes[target(case)] += 1
        except Exception as exc:  # noqa: BLE001 - every other exception is a finding
            outcomes["FAILED"] += 1
            failures.append(f"{type(exc).__name__}: {exc} | input: {repr(case)[:300]}\n"
                            + "".join(traceback.format_exc().splitlines(True)[-4:]))

    while time.monotonic() < deadline:
        run()
    return outcomes, failures


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=60.0, help="budget per target (default 60)")
    ap.add_argument("--targets", default=",".join(TARGETS))
    ap.add_argument("--child", help=argparse.SUPPRESS)
    ap.add_argument("--keep", default=tempfile.gettempdir(), help="folder for inputs that aborted the process")
    args = ap.parse_args(argv)
    warnings.filterwarnings("ignore")
    import logging

    logging.disable(logging.WARNING)  # laspy logs every unparsable VLR it meets
    if args.child:  # one target in this process; a native abort ends only this child
        outcomes, failures = hunt(args.child, args.seconds)
        print(json.dumps({"outcomes": outcomes, "failures": failures[:5]}))
        return 0
    bad = 0
    for name in args.targets.split(","):
        t0 = time.monotonic()
        outcomes, failures, aborts = collections.Counter(), [], 0
        while time.monotonic() - t0 < args.seconds:
            left = max(5.0, args.seconds - (time.monotonic() - t0))
            last = os.path.join(args.keep, f"{name}_abort_{aborts + 1}.pickle")
            proc = subprocess.run([sys.executable, "-P", __file__, "--child", name, "--seconds", str(left)],
                                  capture_output=True, text=True, env=dict(os.environ, URBAN_GROUND_FUZZ_LAST=last))
            if proc.returncode != 0:  # killed by a native abort (lazrs: "memory allocation ... failed")
                aborts += 1
                lines = [ln for ln in proc.stderr.splitlines() if "memory allocation" in ln or "panicked" in ln]
                failures.append(f"worker process died (code {proc.returncode}): {lines[0] if lines else '?'}; "
                                f"input kept in {last}")
                continue
            res = json.loads(proc.stdout.strip().splitlines()[-1])
            outcomes.update(res["outcomes"])
            failures += res["failures"]
        total = sum(outcomes.values())
        print(f"{name:10s} {total:6d} examples in {time.monotonic() - t0:5.1f} s: "
              + ", ".join(f"{k} {v}" for k, v in sorted(outcomes.items())) + f", native aborts {aborts}", flush=True)
        for f in failures[:5]:
            print("   ", f)
        bad += len(failures)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
