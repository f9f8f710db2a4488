"""Tests of core/classify/stair_faces.py: the tops of riser columns given back to the riser
(riser_tops)."""
import numpy as np
import pytest

from urban_ground.core import classes as C
from urban_ground.core.classify.stair_faces import riser_tops


def _scanned_flight(rng, risers=(0.15, 0.17, 0.16), going_m=0.30, lines_m=0.075, width_m=1.5):
    """A flight as scan lines leave it: per line (fixed y), points every 5 cm on the treads,
    from 0-5 cm behind the nosing, and a column every 4 cm up each riser face, up to 2-8 mm
    below the nosing. Returns xyz, true class, and the classes a level test gives (a point
    within 3 cm of a tread's level is tread)."""
    pts, true = [], []
    for y in np.arange(0.0, width_m, lines_m):
        z0 = 0.0
        for k, h in enumerate(risers):
            x0 = 1.0 + k * going_m
            zf = np.r_[np.arange(z0 + 0.02, z0 + h - 0.01, 0.04), z0 + h - rng.uniform(0.002, 0.008)]
            pts.append(np.column_stack([x0 + rng.normal(0, 0.004, zf.size), np.full(zf.size, y), zf]))
            true.append(np.full(zf.size, C.RISER))
            z0 += h
            xt = np.arange(x0 + rng.uniform(0.0, 0.05), x0 + going_m - 0.02, 0.05)
            pts.append(np.column_stack([xt, np.full(xt.size, y), z0 + rng.normal(0, 0.002, xt.size)]))
            true.append(np.full(xt.size, C.TREAD))
    xyz, true = np.concatenate(pts), np.concatenate(true)
    levels = np.r_[0.0, np.cumsum(risers)]
    near_level = np.min(np.abs(xyz[:, 2][:, None] - levels[None, :]), axis=1) < 0.03
    return xyz, true, np.where(near_level, C.TREAD, C.RISER)


def test_riser_tops_go_back_to_the_riser():
    rng = np.random.default_rng(11)
    xyz, true, cls = _scanned_flight(rng)
    # the level test gives the tread every column's top (and the foot of some: those stay)
    took = (cls == C.TREAD) & (true == C.RISER) & ~np.isin(np.round(xyz[:, 2] - 0.02, 3), [0.0, 0.15, 0.32])
    assert took.sum() > 40
    top = riser_tops(xyz, cls, C.TREAD, C.RISER)
    assert top[took].mean() > 0.9, top[took].mean()
    # a tread point within the column's radius behind the nosing has the column below it
    # too; only the level test tells it, to the range noise: a few go (a coin toss each)
    tread = true == C.TREAD
    nosing = tread & ((xyz[:, 0] - 1.0) % 0.30 < 0.015)
    assert nosing.sum() > 10 and top[nosing].mean() < 0.75
    assert top[tread].mean() < 0.05, top[tread].mean()
    fixed = np.where(top, C.RISER, cls)
    assert (fixed == true).mean() > (cls == true).mean() + 0.05


def test_riser_tops_leave_a_flat_floor_and_bad_input():
    rng = np.random.default_rng(2)
    xyz = np.column_stack([rng.uniform(0, 3, 2000), rng.uniform(0, 3, 2000), rng.normal(0, 0.003, 2000)])
    cls = np.full(2000, C.TREAD)
    assert not riser_tops(xyz, cls, C.TREAD, C.RISER).any()  # no riser at all
    cls[:50] = C.RISER  # riser noise on the floor: nothing stands below a tread point
    assert not riser_tops(xyz, cls, C.TREAD, C.RISER).any()
    with pytest.raises(ValueError):
        riser_tops(xyz[:, :2], cls, C.TREAD, C.RISER)
    with pytest.raises(ValueError):
        riser_tops(xyz, cls, C.TREAD, C.RISER, min_drop_m=0.3, max_drop_m=0.2)
