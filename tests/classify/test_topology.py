"""Tests of core/classify/topology.py: the topological verification of the preliminary classes
(verify, the landing rule) and drop_unconnected."""
import numpy as np

from urban_ground.core.classify import topology


def test_topology_library():
    prelim = np.array(["road", "sidewalk", "riser_or_curb", "tread", "riser_or_curb", "tread", "riser_or_curb",
                       "tread", "riser_or_curb", "sidewalk", "riser_or_curb"], dtype=object)
    pairs = np.array([[0, 2], [1, 2],            # 2: curb between road and sidewalk
                      [1, 4], [4, 3], [3, 6], [6, 5], [5, 10], [10, 9],  # sidewalk, 3 risers, 2 treads, a porch 9
                      [7, 8], [7, 0]])            # 7, 8: a lonely tread and riser
    final, report = topology.verify(prelim, pairs)
    assert final[2] == "curb"
    assert list(final[[3, 4, 5, 6]]) == ["tread", "riser", "tread", "riser"]
    assert final[7] == "other" and final[8] == "other"
    # the landing rule: a small level reached only by risers is a tread (porch, landing)
    assert final[9] == "sidewalk"  # not small enough without an area
    final, _ = topology.verify(prelim, pairs, area_m2=np.full(len(prelim), 3.0))
    assert final[9] == "tread"


def test_unconnected_ground_is_dropped():
    classes = np.array(["road", "sidewalk", "sidewalk", "tread"], dtype=object)
    pairs = np.array([[0, 1], [2, 3]])
    out = topology.drop_unconnected(classes, pairs)
    assert list(out) == ["road", "sidewalk", "other", "other"]
