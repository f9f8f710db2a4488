"""How much memory a run needs and how much this machine has left.

Beneath the readers (:mod:`.las` refuses a cloud too big to read) and the scale layer
(:mod:`urban_ground.core.stream` chooses strips when a scan would not fit in one piece),
so that both use one estimate and neither imports the other for it.
"""
import os

from ..errors import InputError

__all__ = ["BYTES_PER_POINT", "MEMORY_SHARE", "memory_needed_mb", "memory_to_read_mb", "available_memory_mb"]

#: peak memory of the in-memory classifier per point of a street scan (bench/perf.py
#: measures it), with a margin
BYTES_PER_POINT = 1400
#: share of the available memory a run may plan to use
MEMORY_SHARE = 0.8


def memory_needed_mb(n_points):
    """Estimated peak memory (MB) of classifying *n_points* in one piece."""
    return 200.0 + n_points * BYTES_PER_POINT / 2 ** 20


def memory_to_read_mb(n_points, record_size):
    """Memory (MB) that reading *n_points* records of *record_size* bytes takes: the records
    and their float64 x, y, z."""
    return n_points * (record_size + 24) / 2 ** 20


def available_memory_mb():
    """Memory this process can still use (MB): ``URBAN_GROUND_MEMORY_MB`` if set, else the
    kernel's MemAvailable (None where unknown)."""
    env = os.environ.get("URBAN_GROUND_MEMORY_MB", "").strip()
    if env:
        try:
            return float(env)
        except ValueError:
            raise InputError(f"URBAN_GROUND_MEMORY_MB must be a number of megabytes, not {env!r}") from None
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        return None
    return None
