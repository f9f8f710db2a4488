"""Tests of core/classify/geometric.py: the width test that tells treads from sidewalks
(narrow_regions); tilt_deg is checked in test_normals.py with the normals it reads."""
import numpy as np

from urban_ground.core.classify import geometric


def test_width_test_tells_treads_from_sidewalks(grid):
    strip = grid(0, 3, 0, 0.35, 0.03)
    square = grid(10, 13, 0, 3, 0.03)
    xyz = np.concatenate([strip, square])
    labels = np.concatenate([np.zeros(len(strip)), np.ones(len(square))]).astype(np.int32)
    narrow = geometric.narrow_regions(xyz, labels, [0, 1], passage_width_m=1.2, pixel_m=0.1)
    assert narrow == {0: True, 1: False}
