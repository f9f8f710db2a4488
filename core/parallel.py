"""Chunked work over both cores (threads: numpy releases the GIL in its kernels).

The pipeline's per-point kernels (covariances, eigenvectors, gathers) work on chunks of a
few ten thousand points, small enough to stay in cache and to bound temporary memory,
and run on a thread pool. ``URBAN_GROUND_THREADS`` caps the threads (a Dask worker
running one tile per core sets it to 1 so that the machine is not oversubscribed).

:func:`small_pages` keeps numpy from asking for transparent huge pages while the
pipeline runs (see there: on this project's machines that request cost more than a
neighbour search), and :func:`reused_heap` keeps glibc from unmapping large freed arrays
(each next one was faulted in again); :func:`pipeline_memory` is both.
"""
import contextlib
import ctypes
import os
import sys
import threading
from concurrent.futures import ThreadPoolExecutor

__all__ = ["n_threads", "map_chunks", "madvise_switch", "small_pages", "reused_heap", "pipeline_memory", "HAS_GLIBC"]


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


class _HeldSetting:
    """A process-wide setting changed while any pipeline call runs: counted across nested
    calls and threads, and put back when the last of them ends."""

    def __init__(self, apply, restore):
        self._apply, self._restore = apply, restore  # apply() -> token; restore(token)
        self._lock = threading.Lock()
        self._users = 0
        self._token = None

    @contextlib.contextmanager
    def held(self):
        with self._lock:
            if self._users == 0:
                self._token = self._apply()
            self._users += 1
        try:
            yield
        finally:
            with self._lock:
                self._users -= 1
                if self._users == 0:
                    self._restore(self._token)


def madvise_switch():
    """numpy's (private, but stable since 1.20) switch of its huge page request, or None.

    Called with a bool, it turns the request on or off and returns the previous state.
    """
    for module in ("numpy.core.multiarray", "numpy._core.multiarray"):
        try:
            mod = __import__(module, fromlist=["_set_madvise_hugepage"])
        except ImportError:
            continue
        switch = getattr(mod, "_set_madvise_hugepage", None)
        if switch is not None:
            return switch
    return None


_madvise = madvise_switch()
_pages = None if _madvise is None else _HeldSetting(lambda: _madvise(False), _madvise)


@contextlib.contextmanager
def small_pages():
    """Run the block with numpy's transparent huge page request off (ordinary 4 kB pages).

    numpy asks the kernel for huge pages (``madvise(MADV_HUGEPAGE)``) on every array of
    4 MB or more. The pipeline makes thousands of such temporaries (chunks of 100 000
    points x 50 neighbours), and where the kernel's THP ``defrag`` setting is ``madvise``
    (Debian's default) each one's first touch may compact memory and zero 2 MB pages.
    On a street scan that request made the run about a third slower, nearly all of it in
    system time (``bench/pages.py`` measures it). The switch is process-wide, so it is
    only off while some pipeline call is running (nesting and threads counted), and a
    user's own ``NUMPY_MADVISE_HUGEPAGE`` is left alone. Also a decorator
    (``@small_pages()``, contextlib's).
    """
    if _pages is None or "NUMPY_MADVISE_HUGEPAGE" in os.environ:
        yield
        return
    with _pages.held():
        yield


# glibc's mallopt parameters (malloc.h) and its defaults (mallopt(3))
_M_TRIM_THRESHOLD, _M_MMAP_MAX = -1, -4
_DEFAULT_TRIM_THRESHOLD, _DEFAULT_MMAP_MAX = 128 * 1024, 65536
#: the user's own malloc settings, which reused_heap leaves alone
_MALLOC_ENV = ("MALLOC_MMAP_MAX_", "MALLOC_TRIM_THRESHOLD_", "MALLOC_MMAP_THRESHOLD_", "MALLOC_TOP_PAD_")


def _glibc():
    """glibc (with mallopt and malloc_trim) through ctypes, or None (another C library)."""
    if not sys.platform.startswith("linux"):
        return None
    try:
        libc = ctypes.CDLL("libc.so.6")
        return libc if hasattr(libc, "mallopt") and hasattr(libc, "malloc_trim") else None
    except OSError:
        return None


def _heap_on():
    _libc.mallopt(_M_MMAP_MAX, 0)
    _libc.mallopt(_M_TRIM_THRESHOLD, 1 << 30)


def _heap_off(_token):
    _libc.mallopt(_M_MMAP_MAX, _DEFAULT_MMAP_MAX)
    _libc.mallopt(_M_TRIM_THRESHOLD, _DEFAULT_TRIM_THRESHOLD)
    _libc.malloc_trim(0)  # what the run freed goes back to the system


_libc = _glibc()
#: whether the process runs on glibc (reused_heap only changes glibc's malloc)
HAS_GLIBC = _libc is not None
_heap = None if _libc is None else _HeldSetting(_heap_on, _heap_off)


@contextlib.contextmanager
def reused_heap():
    """Run the block with glibc's malloc keeping freed memory for the next array.

    glibc serves every allocation above its mmap threshold (at most 32 MB) with a fresh
    mapping and unmaps it when freed, so the next array of that size is zeroed and
    faulted in again, 4 kB at a time. From about 4 M points the pipeline's (N,) float64
    temporaries pass 32 MB, and faulting each new one in takes a large share of the run's
    system time. Here large arrays come from the heap instead and freed memory stays in it
    (``mallopt(M_MMAP_MAX, 0)``, a 1 GB trim threshold): far fewer page faults and less
    system time, for a little more peak memory (``bench/perf.py`` measures the runs).
    When the last pipeline call ends, glibc's default limits are set again and the free
    memory is returned (``malloc_trim``); glibc then keeps those limits fixed instead of
    adapting them. Left alone where the user set ``MALLOC_MMAP_MAX_``,
    ``MALLOC_TRIM_THRESHOLD_``, ``MALLOC_MMAP_THRESHOLD_``, ``MALLOC_TOP_PAD_`` or a
    ``glibc.malloc`` tunable, and on other C libraries.
    """
    if (_heap is None or any(v in os.environ for v in _MALLOC_ENV)
            or "glibc.malloc" in os.environ.get("GLIBC_TUNABLES", "")):
        yield
        return
    with _heap.held():
        yield


@contextlib.contextmanager
def pipeline_memory():
    """:func:`small_pages` and :func:`reused_heap` together: the decorator of the
    pipeline's entry points (``@pipeline_memory()``)."""
    with small_pages(), reused_heap():
        yield
