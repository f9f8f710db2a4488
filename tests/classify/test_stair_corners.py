"""Tests of core/classify/stair_corners.py: nosing and foot points given to the nearer surface
(refine_stair_corners)."""
import numpy as np
import pytest

from urban_ground.core import classes as C
from urban_ground.core.classify.stair_corners import refine_stair_corners


def _corner_flight(rng, risers=(0.15, 0.17, 0.16), going_m=0.30, lines_m=0.075, width_m=1.5, face_sigma_m=0.004):
    """A flight with scan lines across it, its corners sampled closely: per line, face
    points scattered 4 mm about the face's plane from 2 mm above its foot to 1 mm below
    its nosing, tread (and pavement) points 1 mm about their level up to 1 mm from the
    faces, coordinates on the LAS millimetre. Returns xyz and the true class."""
    pts, true = [], []
    floor = np.arange(0.0, 1.0, 0.02)
    for y in np.arange(0.0, width_m, lines_m):
        pts.append(np.column_stack([floor, np.full(floor.size, y), rng.normal(0, 0.001, floor.size)]))
        true.append(np.full(floor.size, C.SIDEWALK))
        z0 = 0.0
        for k, h in enumerate(risers):
            x0 = 1.0 + k * going_m
            zf = np.r_[z0 + rng.uniform(0.002, 0.012, 3), np.arange(z0 + 0.02, z0 + h - 0.02, 0.03),
                       z0 + h - rng.uniform(0.001, 0.012, 3)]
            pts.append(np.column_stack([x0 + rng.normal(0, face_sigma_m, zf.size), np.full(zf.size, y), zf]))
            true.append(np.full(zf.size, C.RISER))
            z0 += h
            xt = np.r_[x0 + rng.uniform(0.001, 0.03, 3), np.arange(x0 + 0.04, x0 + going_m - 0.04, 0.03),
                       x0 + going_m - rng.uniform(0.001, 0.03, 3)]
            pts.append(np.column_stack([xt, np.full(xt.size, y), z0 + rng.normal(0, 0.001, xt.size)]))
            true.append(np.full(xt.size, C.TREAD))
    xyz = np.round(np.concatenate(pts), 3)
    return xyz, np.concatenate(true)


def test_stair_corners_go_to_the_nearer_surface():
    """A point at a nosing or a face's foot goes to the face or the level it is nearer to,
    each distance in that surface's scatter; points away from the corners keep their class.
    A height rule alone (within 1.5 cm of a level: tread) gets most corners wrong."""
    rng = np.random.default_rng(21)
    xyz, true = _corner_flight(rng)
    levels = np.r_[0.0, np.cumsum((0.15, 0.17, 0.16))]
    near_level = np.min(np.abs(xyz[:, 2][:, None] - levels[None, :]), axis=1) < 0.015
    cls = np.where(true == C.SIDEWALK, C.SIDEWALK, np.where(near_level, C.TREAD, C.RISER)).astype(np.uint8)
    cls[(true == C.SIDEWALK) & (xyz[:, 0] > 0.965)] = C.RISER  # the pavement at the first foot
    new = refine_stair_corners(xyz, cls, C.TREAD, C.RISER, floor_codes=(C.SIDEWALK,))
    corner = np.min(np.abs(xyz[:, 2][:, None] - levels[None, :]), axis=1) < 0.015
    corner &= np.min(np.abs(xyz[:, 0][:, None] - (1.0 + 0.3 * np.arange(3))[None, :]), axis=1) < 0.04
    before, after = (cls != true)[corner].sum(), (new != true)[corner].sum()
    assert before > 100 and after < 0.4 * before, (before, after)
    far = ~corner & np.isin(true, (C.TREAD, C.RISER))
    assert (new[far] == cls[far]).all()
    assert (new[true == C.SIDEWALK] != C.TREAD).all()  # the pavement's points go back to it
    assert (new[(true == C.SIDEWALK) & (xyz[:, 0] > 0.965)] == C.SIDEWALK).mean() > 0.8


def test_stair_corners_leave_corners_of_two_faces_and_bad_input():
    rng = np.random.default_rng(3)
    # two faces meeting at a right angle (x = 0 and y = 0) with a level at their foot: the
    # riser points around a corner point do not line up, so nothing is decided there
    a = np.column_stack([rng.normal(0, 0.004, 200), rng.uniform(0, 0.25, 200), rng.uniform(0.0, 0.15, 200)])
    b = np.column_stack([rng.uniform(0, 0.25, 200), rng.normal(0, 0.004, 200), rng.uniform(0.0, 0.15, 200)])
    floor = np.column_stack([rng.uniform(-0.25, 0, 200), rng.uniform(-0.25, 0, 200), rng.normal(0, 0.001, 200)])
    xyz = np.vstack([a, b, floor])
    cls = np.repeat([C.RISER, C.RISER, C.TREAD], 200).astype(np.uint8)
    new = refine_stair_corners(xyz, cls, C.TREAD, C.RISER)
    at_corner = np.linalg.norm(xyz[:, :2], axis=1) < 0.03
    assert (new[at_corner] == cls[at_corner]).all()
    assert (refine_stair_corners(xyz, np.full(600, C.TREAD, np.uint8), C.TREAD, C.RISER) == C.TREAD).all()
    with pytest.raises(ValueError):
        refine_stair_corners(xyz[:, :2], cls, C.TREAD, C.RISER)
    with pytest.raises(ValueError):
        refine_stair_corners(xyz, cls, C.TREAD, C.RISER, radius_m=0)


def test_stair_corners_pool_the_scatter_per_stair():
    """With the stairs given (their regions), a stair's corners depend on its own points
    only: a far, noisier flight elsewhere in the cloud (or in another tile) changes nothing."""
    def height_rule(xyz, true):
        levels = np.r_[0.0, np.cumsum((0.15, 0.17, 0.16))]
        near = np.min(np.abs(xyz[:, 2][:, None] - levels[None, :]), axis=1) < 0.015
        return np.where(true == C.SIDEWALK, C.SIDEWALK, np.where(near, C.TREAD, C.RISER)).astype(np.uint8)

    a_xyz, a_true = _corner_flight(np.random.default_rng(21))
    b_xyz, b_true = _corner_flight(np.random.default_rng(22), face_sigma_m=0.015)
    b_xyz = b_xyz + [20.0, 0.0, 0.0]
    xyz, true = np.vstack([a_xyz, b_xyz]), np.r_[a_true, b_true]
    cls = height_rule(xyz, true)
    groups = np.repeat([0, 1], [len(a_xyz), len(b_xyz)])
    alone = refine_stair_corners(a_xyz, cls[:len(a_xyz)], C.TREAD, C.RISER, floor_codes=(C.SIDEWALK,),
                                 groups=groups[:len(a_xyz)])
    both = refine_stair_corners(xyz, cls, C.TREAD, C.RISER, floor_codes=(C.SIDEWALK,), groups=groups)
    np.testing.assert_array_equal(both[:len(a_xyz)], alone)
    # pooled over the whole cloud instead, the noisy flight's scatter moves the first's answer
    whole = refine_stair_corners(xyz, cls, C.TREAD, C.RISER, floor_codes=(C.SIDEWALK,))
    assert (whole[:len(a_xyz)] != alone).sum() > 5, (whole[:len(a_xyz)] != alone).sum()
