"""Tests of core/classify/stair_pass.py: stairs continued up a flight whose top treads are
unseen, and the stair points no stair claims."""
import numpy as np

from urban_ground.core import classes as C
from urban_ground.core.classify.params import ClassifierParams
from urban_ground.core.classify.stair_pass import find_stairs, unclaimed_stair_points


def test_stairs_continue_up_a_flight_whose_top_treads_are_unseen():
    """A far flight seen from below: the faces of its top three risers, none of their
    treads. The height map stops at the last tread it saw; the step profile fitted over
    the height-map stair and the points around it carries its risers on (stair_continuation)."""

    rng = np.random.default_rng(5)
    pts, codes = [], []

    def floor(x0, x1, y0, y1, z, code, step=0.04):
        x, y = np.meshgrid(np.arange(x0, x1, step), np.arange(y0, y1, step))
        x, y = x.ravel() + rng.uniform(-0.01, 0.01, x.size), y.ravel() + rng.uniform(-0.01, 0.01, x.size)
        pts.append(np.column_stack([x, y, np.full(x.size, z)])), codes.append(np.full(x.size, code))

    floor(-2.0, 2.0, -1.5, 3.0, 0.0, C.SIDEWALK)
    z, x = 0.0, 2.0
    for k in range(6):
        Z, Y = np.meshgrid(np.arange(z + 0.01, z + 0.15, 0.03), np.arange(0.0, 1.6, 0.03))
        pts.append(np.column_stack([np.full(Z.size, x), Y.ravel(), Z.ravel()])), codes.append(np.full(Z.size, C.RISER))
        z += 0.15
        if k < 3:  # the treads of the top three steps are not seen
            floor(x, x + 0.3, 0.0, 1.6, z, C.TREAD)
        x += 0.3
    floor(x, x + 1.0, 0.0, 1.6, z, C.TREAD)  # the porch
    xyz = np.concatenate(pts)
    xyz[:, 2] += rng.normal(0, 0.003, len(xyz))
    true = np.concatenate(codes)
    cls = np.where(true == C.SIDEWALK, C.SIDEWALK, C.OTHER).astype(np.uint8)
    labels = np.zeros(len(xyz), np.int64)
    top_faces = (true == C.RISER) & (xyz[:, 2] > 0.47)
    out = {}
    for on in (False, True):
        c, lab, msg = find_stairs(xyz, cls, labels, ClassifierParams(stair_continuation=on))
        out[on] = c
        assert ("beyond their treads" in msg) == on
    assert (out[False][top_faces] == C.RISER).mean() < 0.5
    assert (out[True][top_faces] == C.RISER).mean() > 0.95
    assert np.array_equal(out[True][~top_faces] == C.RISER, out[False][~top_faces] == C.RISER)
    assert ((out[True] == C.TREAD) == (out[False] == C.TREAD)).all()


def test_unclaimed_stair_points_are_fragments_and_flat_remnants_of_riser_regions():
    """Tread or riser points in no region, and a segmentation riser region's remnant that
    lies flat (the floor the region growing joined at the face's corner), are on no stair;
    a stair's own region and a segmentation riser that is still a face keep theirs."""

    rng = np.random.default_rng(5)
    n = 60
    # region 0: a vertical face (x = 0, 0.15 m high) still riser; region 1: floor points
    # (z ~ 0) left of a riser region; region 2 (>= n_regions: a stair found) a flat riser
    # run, which the rule must leave alone; 20 fragment points (label -1) riser and tread
    face = np.column_stack([rng.normal(0, 0.003, n), rng.uniform(0, 1.2, n), rng.uniform(0.0, 0.15, n)])
    floor = np.column_stack([rng.uniform(0.02, 0.07, n), rng.uniform(0, 1.2, n), rng.normal(0, 0.003, n)])
    stair = np.column_stack([rng.uniform(1, 2, n), rng.uniform(0, 1.2, n), rng.normal(0.3, 0.003, n)])
    frag = np.column_stack([rng.uniform(3, 4, 20), rng.uniform(0, 1, 20), rng.uniform(0, 0.5, 20)])
    xyz = np.vstack([face, floor, stair, frag])
    labels = np.repeat([0, 1, 2, -1], [n, n, n, 20]).astype(np.int32)
    cls = np.full(len(xyz), C.RISER, np.uint8)
    cls[-10:] = C.TREAD
    out = unclaimed_stair_points(xyz, cls, labels, 2, 60.0)
    assert not out[labels == 0].any() and not out[labels == 2].any()
    assert out[labels == 1].all() and out[labels == -1].all()
    # a region of other points (its class not riser) is no concern of the stairs
    cls[labels == 1] = C.OTHER
    assert not unclaimed_stair_points(xyz, cls, labels, 2, 60.0)[labels == 1].any()
    # under min_points the remnant's plane is undefined: left as it is
    cls[labels == 1] = C.OTHER
    cls[np.flatnonzero(labels == 1)[:2]] = C.RISER
    assert not unclaimed_stair_points(xyz, cls, labels, 2, 60.0)[labels == 1].any()
