"""Real scans from ../shared/data (skipped when that folder is absent, as in a user's clone)."""
import glob
import json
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


LABELLED = os.path.join(os.path.dirname(SHARED), "real_labelled")
#: one hand-labelled scan (Zurich, 191 k points) with reference code 0 ("not scored") in it
LABELLED_SCAN = os.path.join(LABELLED, "eth_clausiusstrasse", "eth_scan-00")


@pytest.mark.realdata
@pytest.mark.skipif(not os.path.exists(os.path.join(LABELLED_SCAN, "reference.laz")),
                    reason="../shared/data/real_labelled is not present")
def test_labelled_scan_scored_end_to_end_leaves_out_code_0(tmp_path, cli):
    """classify then evaluate, as a user would: the points of reference code 0 are in no count
    (what the scores are is bench/realdata.py's business, not this test's)."""
    out = tmp_path / "pred.laz"
    res = cli("classify", os.path.join(LABELLED_SCAN, "scene.laz"), "--output", out)
    assert res.returncode == 0, res.stderr
    res = cli("evaluate", out, "--reference", os.path.join(LABELLED_SCAN, "reference.laz"), "--json")
    assert res.returncode == 0, res.stderr
    scored = json.loads(res.stdout)
    ref = np.asarray(laspy.read(os.path.join(LABELLED_SCAN, "reference.laz")).classification)
    n_zero = int(np.sum(ref == 0))
    assert n_zero > 0
    assert scored["unscored_points"] == n_zero and scored["points"] == len(ref) - n_zero
    assert int(np.sum(scored["confusion"])) == scored["points"]
    res = cli("evaluate", out, "--reference", os.path.join(LABELLED_SCAN, "reference.laz"), "--json", "--score-all")
    assert json.loads(res.stdout)["points"] == len(ref)
