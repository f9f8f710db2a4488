"""Tests of core/io/memory.py: the memory a read and a classification need, and the memory
available (URBAN_GROUND_MEMORY_MB)."""
import pytest

from urban_ground.core import InputError
from urban_ground.core.io.memory import available_memory_mb, memory_needed_mb, memory_to_read_mb


def test_memory_estimates(monkeypatch):
    monkeypatch.setenv("URBAN_GROUND_MEMORY_MB", "512")
    assert available_memory_mb() == 512.0
    monkeypatch.setenv("URBAN_GROUND_MEMORY_MB", "lots")
    with pytest.raises(InputError, match="URBAN_GROUND_MEMORY_MB"):
        available_memory_mb()
    assert memory_to_read_mb(2 ** 20, 10) == 34.0  # the records and float64 x, y, z
    assert memory_needed_mb(0) == 200.0 and memory_needed_mb(2 ** 20) > memory_to_read_mb(2 ** 20, 34)
