"""core/metrics.py: per-class scores, reference code 0 left out, pooling."""
import numpy as np
import pytest

from urban_ground.core import classes as C
from urban_ground.core.errors import InputError
from urban_ground.core.metrics import UNSCORED, evaluate, pool


def test_counts_of_a_small_prediction():
    ref = np.array([C.ROAD, C.ROAD, C.SIDEWALK, C.CURB, C.OTHER, 2], np.uint8)  # 2 (ground) counts as other
    pred = np.array([C.ROAD, C.SIDEWALK, C.SIDEWALK, C.OTHER, C.ROAD, C.OTHER], np.uint8)
    s = evaluate(pred, ref).by_name()
    assert (s["road"].tp, s["road"].fp, s["road"].fn) == (1, 1, 1)
    assert (s["sidewalk"].tp, s["sidewalk"].fp, s["sidewalk"].fn) == (1, 1, 0)
    assert (s["curb"].tp, s["curb"].fp, s["curb"].fn) == (0, 0, 1)
    assert s["road"].f1 == pytest.approx(50.0) and s["curb"].f1 == 0.0 and np.isnan(s["tread"].f1)


def test_reference_code_0_is_in_no_count():
    ref = np.array([C.ROAD, C.ROAD, 0, 0, 0, C.SIDEWALK], np.uint8)
    pred = np.array([C.ROAD, C.ROAD, C.ROAD, C.SIDEWALK, C.OTHER, C.SIDEWALK], np.uint8)
    ev = evaluate(pred, ref)
    assert UNSCORED == (0,)
    assert (ev.n_points, ev.n_unscored) == (3, 3)
    assert int(ev.confusion.sum()) == 3
    s = ev.by_name()
    assert (s["road"].tp, s["road"].fp, s["road"].fn) == (2, 0, 0)
    assert (s["sidewalk"].tp, s["sidewalk"].fp, s["sidewalk"].fn) == (1, 0, 0)
    # the same points without the 0s give the same scores
    keep = ref != 0
    assert np.array_equal(evaluate(pred[keep], ref[keep]).confusion, ev.confusion)
    # scoring every point counts the 0s as 'other': the road and sidewalk calls on them become false alarms
    s_all = evaluate(pred, ref, unscored=()).by_name()
    assert (s_all["road"].fp, s_all["sidewalk"].fp) == (1, 1)
    assert evaluate(pred, ref, unscored=()).n_points == 6


def test_a_prediction_of_0_is_not_left_out():
    ref = np.array([C.ROAD, C.ROAD], np.uint8)
    pred = np.array([C.ROAD, 0], np.uint8)
    ev = evaluate(pred, ref)
    assert ev.n_points == 2 and ev.by_name()["road"].fn == 1


def test_pool_sums_the_counts():
    a = evaluate(np.array([C.ROAD, C.ROAD]), np.array([C.ROAD, 0]))
    b = evaluate(np.array([C.SIDEWALK, C.ROAD]), np.array([C.ROAD, C.ROAD]))
    p = pool([a, b])
    assert (p.n_points, p.n_unscored) == (3, 1)
    assert (p.by_name()["road"].tp, p.by_name()["road"].fn) == (2, 1)
    assert p.by_name()["sidewalk"].fp == 1


def test_different_lengths_are_refused():
    with pytest.raises(InputError, match="different numbers of points"):
        evaluate(np.zeros(3), np.zeros(4))
