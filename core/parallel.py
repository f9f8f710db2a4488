"""Chunked work over both cores (threads: numpy releases the GIL in its kernels).

The pipeline's per-point kernels (covariances, eigenvectors, gathers) work on chunks of a
few ten thousand points, small enough to stay in cache and to bound temporary memory,
and run on a thread pool. ``URBAN_GROUND_THREADS`` caps the threads (a Dask worker
running one tile per core sets it to 1 so that the machine is not oversubscribed).

:func:`small_pages` keeps numpy from asking for transparent huge pages while the
pipeline runs (see there: on this project's machines that request cost more than a
neighbour search).
"""
import contextlib
import os
import threading
from concurrent.futures import ThreadPoolExecutor

__all__ = ["n_threads", "map_chunks", "small_pages"]


def n_threads():
    """Threads to use: ``URBAN_GROUND_THREADS``, else the cores this process may run on."""
    env = os.environ.get("URBAN_GROUND_THREADS", "").strip()
    if env:
        try:
            return max(1, int(env))
        except ValueError:
            raise ValueError(f"URBAN_GROUND_THREADS must be a whole number, not {env!r}") from None
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def map_chunks(func, n, chunk, threads=None):
    """``[func(slice(s, s + chunk)) for s in range(0, n, chunk)]``, on a thread pool.

    Results come back in order. With one thread (or one chunk) no pool is made.
    """
    starts = range(0, n, chunk)
    threads = n_threads() if threads is None else threads
    if threads <= 1 or len(starts) <= 1:
        return [func(slice(s, min(s + chunk, n))) for s in starts]
    with ThreadPoolExecutor(max_workers=threads) as pool:
        return list(pool.map(lambda s: func(slice(s, min(s + chunk, n))), starts))


_pages_lock = threading.Lock()
_pages_users = 0
_pages_before = None


def _madvise_switch():
    """numpy's (private, but stable since 1.20) switch of its huge page request, or None."""
    for module in ("numpy.core.multiarray", "numpy._core.multiarray"):
        try:
            mod = __import__(module, fromlist=["_set_madvise_hugepage"])
        except ImportError:
            continue
        switch = getattr(mod, "_set_madvise_hugepage", None)
        if switch is not None:
            return switch
    return None


@contextlib.contextmanager
def small_pages():
    """Run the block with numpy's transparent huge page request off (ordinary 4 kB pages).

    numpy asks the kernel for huge pages (``madvise(MADV_HUGEPAGE)``) on every array of
    4 MB or more. The pipeline makes thousands of such temporaries (chunks of 100 000
    points x 50 neighbours), and where the kernel's THP ``defrag`` setting is ``madvise``
    (Debian's default) each one's first touch may compact memory and zero 2 MB pages.
    Measured by ``bench/pages.py`` on a 1.56 M-point street (2-core VM): 66.0 s with the
    request, 45.3 s without, system time 28.1 -> 9.5 s. The switch is process-wide, so it
    is only off while some pipeline call is running (nesting and threads counted), and a
    user's own ``NUMPY_MADVISE_HUGEPAGE`` is left alone. Also a decorator
    (``@small_pages()``, contextlib's), for the pipeline's entry points.
    """
    global _pages_users, _pages_before
    switch = None if "NUMPY_MADVISE_HUGEPAGE" in os.environ else _madvise_switch()
    if switch is None:
        yield
        return
    with _pages_lock:
        if _pages_users == 0:
            _pages_before = switch(False)
        _pages_users += 1
    try:
        yield
    finally:
        with _pages_lock:
            _pages_users -= 1
            if _pages_users == 0:
                switch(_pages_before)
