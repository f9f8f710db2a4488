"""Tests of core/classify/fragments.py: walkable fragments behind a curb join the sidewalk."""
import numpy as np

from urban_ground.core.classify.fragments import walk_fragments
from urban_ground.core.classify.params import ClassifierParams


def test_walk_fragments_behind_a_curb_join_the_sidewalk():
    """Between parked cars the sidewalk behind a curb is seen in pieces narrower than the
    passage width: treads to the geometric step, rejected by topology. A piece touching a
    curb, a curb's height above the road, is sidewalk; one at road level is not."""

    rng = np.random.default_rng(3)

    def patch(x0, x1, y0, y1, z):
        x, y = rng.uniform(x0, x1, 400), rng.uniform(y0, y1, 400)
        return np.column_stack([x, y, np.full(400, z)])

    parts = [patch(0, 10, -3, 3, 0.0),                       # 0 road
             np.column_stack([rng.uniform(0, 10, 200), np.full(200, 3.0), rng.uniform(0, 0.12, 200)]),  # 1 curb
             patch(2, 3, 3.05, 3.8, 0.12),                   # 2 sidewalk behind the curb
             patch(5, 6, 2.2, 2.95, 0.0),                    # 3 road between cars, beside the curb
             patch(7, 8, 3.05, 3.8, 0.12)]                   # 4 a raised piece not touching the curb
    xyz = np.concatenate(parts)
    labels = np.repeat(np.arange(5), [len(q) for q in parts])
    prelim = np.array(["road", "curb", "tread", "tread", "tread"], dtype=object)
    final = np.array(["road", "curb", "other", "other", "other"], dtype=object)
    pairs = np.array([[0, 1], [1, 2], [1, 3], [0, 3]])
    centroid = np.array([xyz[labels == r].mean(axis=0) for r in range(5)])
    area_m2 = np.array([60.0, 1.0, 0.75, 0.75, 0.75])
    frame = (xyz[:, 0], xyz[:, 1], np.tile([1.0, 0.0], (len(xyz), 1)))
    out, n = walk_fragments(xyz, labels, prelim, final, pairs, centroid, area_m2, frame, ClassifierParams())
    assert list(out) == ["road", "curb", "sidewalk", "other", "other"] and n == 1
    off, n_off = walk_fragments(xyz, labels, prelim, final, pairs, centroid, area_m2, frame,
                                 ClassifierParams(walk_fragment_behind_curb=False))
    assert list(off) == list(final) and n_off == 0
