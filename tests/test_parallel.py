"""Tests of core/parallel.py: small_pages (numpy's huge page request) and reused_heap (glibc's heap
for large arrays, in a fresh interpreter)."""
import json
import os
import subprocess
import sys
import threading

import pytest

from urban_ground.core import parallel


def test_small_pages_turns_numpys_huge_page_request_off_only_while_running(monkeypatch):
    """core.parallel.small_pages: numpy's switch is off inside (nested blocks and threads
    counted), back to what it was after, and left alone when the user set the variable."""
    switch = parallel.madvise_switch()
    if switch is None:
        pytest.skip("this numpy has no huge page switch")
    monkeypatch.delenv("NUMPY_MADVISE_HUGEPAGE", raising=False)

    def state():
        before = switch(True)
        switch(before)
        return bool(before)

    original = switch(True)
    try:
        seen = []
        with parallel.small_pages():
            seen.append(state())
            with parallel.small_pages():
                seen.append(state())
            seen.append(state())  # the inner block's end does not turn it back on
            inside = threading.Event()
            leave = threading.Event()

            def other():
                with parallel.small_pages():
                    inside.set()
                    leave.wait(5)

            t = threading.Thread(target=other)
            t.start()
            inside.wait(5)
        seen.append(state())  # another thread's block still runs
        leave.set()
        t.join()
        assert seen == [False, False, False, False]
        assert state() is True
        monkeypatch.setenv("NUMPY_MADVISE_HUGEPAGE", "1")
        with parallel.small_pages():
            assert state() is True
    finally:
        switch(original)


_HEAP_CHILD = r"""
import json, os, sys
import numpy as np
from urban_ground.core import parallel


def in_heap(address):
    with open("/proc/self/maps") as fh:
        for line in fh:
            if line.rstrip().endswith("[heap]"):
                lo, hi = (int(v, 16) for v in line.split()[0].split("-"))
                if lo <= address < hi:
                    return True
    return False


def rss_mb():
    with open("/proc/self/status") as fh:
        return next(int(line.split()[1]) for line in fh if line.startswith("VmRSS")) / 1024


size = 6_000_000  # float64: 48 MB, above glibc's largest mmap threshold (32 MB)
out = {"glibc": parallel.HAS_GLIBC, "before": in_heap(np.empty(size).ctypes.data), "rss_before": rss_mb()}
with parallel.reused_heap():
    with parallel.reused_heap():
        out["nested"] = in_heap(np.empty(size).ctypes.data)
    big = np.ones(40_000_000)  # 320 MB, touched
    out["inside"] = in_heap(big.ctypes.data)
    out["rss_inside"] = rss_mb()
    del big
out["rss_after"] = rss_mb()
print(json.dumps(out))
"""


def _heap_child(**env):
    clean = {k: v for k, v in os.environ.items() if not k.startswith("MALLOC_") and k != "GLIBC_TUNABLES"}
    clean.update(env, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    run = subprocess.run([sys.executable, "-c", _HEAP_CHILD], env=clean, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout.strip().splitlines()[-1])


def test_reused_heap_serves_large_arrays_from_the_heap_only_while_running():
    """core.parallel.reused_heap, in a fresh interpreter: a 48 MB array is a fresh mapping
    before (glibc's default above its mmap threshold) and comes from the heap inside
    (nested blocks counted), and what the block freed goes back to the system after it;
    a user's MALLOC_ setting leaves glibc alone."""
    if not os.path.exists("/proc/self/maps"):
        pytest.skip("no /proc")
    out = _heap_child()
    if not out["glibc"]:
        pytest.skip("not glibc")
    assert not out["before"] and out["nested"] and out["inside"]
    assert out["rss_inside"] > out["rss_before"] + 250
    assert out["rss_after"] < out["rss_before"] + 60, out  # malloc_trim gave the 320 MB back
    mine = _heap_child(MALLOC_MMAP_MAX_="65536")
    assert not mine["before"] and not mine["nested"] and not mine["inside"]
