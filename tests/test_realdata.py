"""Real scans from ../shared/data (skipped when that folder is absent, as in a user's clone)."""
import glob
import os

import laspy
import numpy as np
import pytest

from urban_ground.core.io import read_cloud, write_classified

SHARED = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                      "shared", "data", "real")
FILES = sorted(glob.glob(os.path.join(SHARED, "*", "*.laz")))


@pytest.mark.realdata
@pytest.mark.skipif(not FILES, reason="../shared/data is not present")
@pytest.mark.parametrize("path", FILES, ids=[os.path.basename(f) for f in FILES])
def test_real_scan_round_trip(tmp_path, path):
    cloud = read_cloud(path)
    src = cloud.las
    n = cloud.n_points
    out_path = tmp_path / "out.laz"
    write_classified(out_path, cloud, np.full(n, 1, np.uint8), np.arange(n, dtype=np.int32))
    out = laspy.read(out_path)
    assert len(out.points) == n
    for name in src.point_format.dimension_names:
        if name in ("classification", "scan_angle_rank"):
            continue
        np.testing.assert_array_equal(np.asarray(out[name]), np.asarray(src[name]), err_msg=name)
    np.testing.assert_allclose(np.asarray(out.x), np.asarray(src.x), atol=1e-9)
