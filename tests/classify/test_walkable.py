"""Tests of core/classify/walkable.py: walkable levels grown from the sidewalk (walkable_levels) and
treads on a walkable level (treads_on_walkable_levels)."""
import numpy as np
import pytest

from urban_ground.core import classes as C
from urban_ground.core.classify.walkable import treads_on_walkable_levels, walkable_levels


def test_walkable_levels_join_far_pavement_and_nothing_else(grid, wall):
    rng = np.random.default_rng(13)
    near = grid(0, 6, 0, 4, 0.04, z=lambda x, y: 0.01 * x)
    # far pavement of the same surface: scan lines 0.25 m apart, unclassified
    far = np.concatenate([grid(6, 14, y, y + 0.01, 0.05, z=lambda x, y: 0.01 * x) for y in np.arange(0, 4, 0.25)])
    roof = grid(8, 12, 5, 6.8, 0.05, z=lambda x, y: 1.45 + 0 * x)  # a car roof beside it
    facade = wall(0, 14, 4.2, 0.0, 3.0, 0.05)
    xyz = np.concatenate([near, far, roof, facade])
    xyz[:, :2] += rng.uniform(-0.005, 0.005, (len(xyz), 2))
    sidewalk = np.zeros(len(xyz), bool)
    sidewalk[: len(near)] = True
    grow = walkable_levels(xyz, np.ones(len(xyz), bool), sidewalk)
    a, b, c = len(near), len(near) + len(far), len(near) + len(far) + len(roof)
    assert grow[a:b].mean() > 0.95
    assert not grow[b:c].any() and not grow[:a].any()
    assert grow[c:].mean() < 0.05  # at most the facade's foot row
    with pytest.raises(ValueError):
        walkable_levels(xyz, sidewalk, sidewalk, reach=0)


def test_walkable_levels_on_coarse_cells_join_lines_metres_apart(grid):
    """A far plaza is single scan lines 1.5 m apart: 0.1 m cells do not bridge them, 1 m
    cells do; lines of a terrace 0.14 m higher, and a 4 % slope that leaves the plaza's
    height, do not join."""
    near = grid(0, 6, 0, 10, 0.04)
    # scan lines across the plaza (along y), 1.5 m apart, the first 1.5 m from the pavement
    lines = lambda x0, x1, z: np.concatenate([grid(x, x + 0.01, 0, 10, 0.05, z=z)  # noqa: E731
                                              for x in np.arange(x0, x1, 1.5)])
    far = lines(7.5, 30, lambda x, y: 0 * x)
    terrace = lines(31.5, 45, lambda x, y: 0.14 + 0 * x)
    bank = lines(-20, -1.5, lambda x, y: 0.04 * (x + 1.5))  # its first line at the plaza's height
    xyz = np.concatenate([near, far, terrace, bank])
    sidewalk = np.zeros(len(xyz), bool)
    sidewalk[: len(near)] = True
    a, b, c = len(near), len(near) + len(far), len(near) + len(far) + len(terrace)
    fine = walkable_levels(xyz, np.ones(len(xyz), bool), sidewalk, cell_m=0.1)
    coarse = walkable_levels(xyz, np.ones(len(xyz), bool), sidewalk, cell_m=1.0)
    assert fine[a:b].mean() < 0.2
    assert coarse[a:b].mean() > 0.95
    assert not coarse[b:c].any()
    assert coarse[c:].mean() < 0.2


def test_treads_on_a_sidewalk_level_join_it_real_treads_stay(stair_cloud):
    """A strip of pavement joined to a stair's first tread (one region in the
    segmentation) is tread on the pavement's level; the treads between risers are not."""
    rng = np.random.default_rng(4)
    xyz, true = stair_cloud(rng, risers=(0.15, 0.16, 0.15))
    cls = true.copy()
    strip = (true == C.SIDEWALK) & (xyz[:, 0] < 2.0) & (xyz[:, 1] > 2.4)  # along a facade
    cls[strip] = C.TREAD
    flat = treads_on_walkable_levels(xyz, cls, C.TREAD, C.SIDEWALK, (C.ROAD, C.CURB))
    assert flat[strip].mean() > 0.95, flat[strip].mean()
    assert not flat[true == C.TREAD].any()
    assert not flat[true == C.RISER].any()
