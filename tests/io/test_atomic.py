"""Tests of core/io/atomic.py (check_output_path, atomic_output) through their caller
write_classified (core/io/las.py): an output that is the input, or in a folder that does not
exist, is refused; a write that fails leaves no file behind."""
import os

import numpy as np
import pytest

from urban_ground.core import OutputError
from urban_ground.core.io import read_cloud, write_classified


def test_output_equal_to_input_is_refused(tmp_path, las_file):
    las_file(tmp_path / "a.las", point_format=1, n=10)
    cloud = read_cloud(tmp_path / "a.las")
    before = (tmp_path / "a.las").read_bytes()
    with pytest.raises(OutputError, match="is the input file"):
        write_classified(tmp_path / "a.las", cloud, np.ones(10, np.uint8), np.zeros(10, np.int32))
    assert (tmp_path / "a.las").read_bytes() == before
    with pytest.raises(OutputError, match="does not exist"):
        write_classified(tmp_path / "missing" / "b.las", cloud, np.ones(10, np.uint8), np.zeros(10, np.int32))


def test_failed_write_leaves_no_file(tmp_path, las_file):
    las_file(tmp_path / "a.las", point_format=1, n=10)
    cloud = read_cloud(tmp_path / "a.las")
    with pytest.raises(ValueError):
        write_classified(tmp_path / "b.las", cloud, np.ones(9, np.uint8), np.zeros(10, np.int32))
    assert sorted(os.listdir(tmp_path)) == ["a.las"]
