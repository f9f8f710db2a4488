"""Chunked work over both cores (threads: numpy releases the GIL in its kernels).

The pipeline's per-point kernels (covariances, eigenvectors, gathers) work on chunks of a
few ten thousand points, small enough to stay in cache and to bound temporary memory,
and run on a thread pool. ``URBAN_GROUND_THREADS`` caps the threads (a Dask worker
running one tile per core sets it to 1 so that the machine is not oversubscribed).
"""
import os
from concurrent.futures import ThreadPoolExecutor

__all__ = ["n_threads", "map_chunks"]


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
