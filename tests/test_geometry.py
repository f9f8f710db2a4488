"""Tests of core/geometry.py: floor_points, group_sorted and group_median, row_median, grid_levels,
near_points."""
import numpy as np
import pytest

from urban_ground.core.geometry import floor_points, grid_levels, group_median, group_sorted, near_points, row_median


def test_floor_points_tell_a_floor_from_a_face(grid, wall):
    rng = np.random.default_rng(7)
    floor = grid(0, 3, 0, 3, 0.03, noise=0.003)
    face = wall(0, 3, 1.5, 0.0, 0.6, 0.02)  # a wall standing on the floor
    xyz = np.concatenate([floor, face])
    xyz[:, :2] += rng.uniform(-0.005, 0.005, (len(xyz), 2))
    on = floor_points(xyz)
    away = np.abs(floor[:, 1] - 1.5) > 0.1
    assert on[: len(floor)][away].mean() > 0.99
    assert on[len(floor):][face[:, 2] > 0.05].mean() < 0.01
    with pytest.raises(ValueError):
        floor_points(np.zeros((4, 2)))


def test_floor_points_match_the_span_of_the_nine_cells_by_hand():
    """The sparse-cell floor test against a dense brute force on a small cloud: each point's
    z span over the points of its cell and the eight around it."""
    rng = np.random.default_rng(3)
    xyz = np.column_stack([rng.uniform(0, 0.4, 600), rng.uniform(0, 0.3, 600), rng.normal(0, 0.002, 600)])
    xyz[rng.random(600) < 0.01, 2] += 0.1  # spikes: their neighbourhoods are no floor
    cell = 0.025
    ij = np.floor((xyz[:, :2] - xyz[:, :2].min(axis=0)) / cell).astype(int)
    near = (np.abs(ij[:, None, 0] - ij[None, :, 0]) <= 1) & (np.abs(ij[:, None, 1] - ij[None, :, 1]) <= 1)
    z = np.broadcast_to(xyz[:, 2], near.shape)
    span = np.where(near, z, -np.inf).max(axis=1) - np.where(near, z, np.inf).min(axis=1)
    expected = span <= 0.02
    assert 0.05 < expected.mean() < 0.95  # both answers occur
    np.testing.assert_array_equal(floor_points(xyz, cell_m=cell, max_spread_m=0.02), expected)
    assert floor_points(xyz[:1]).tolist() == [True]


def test_group_sorted_is_a_sort_by_key_then_value():
    rng = np.random.default_rng(5)
    keys = rng.integers(-3, 40, 5000)
    values = rng.integers(0, 20, 5000) / 4.0  # many equal values within a key
    values[::97] = np.nan
    order = np.lexsort((values, keys))
    uniq, start, count, sorted_values = group_sorted(keys, values)
    np.testing.assert_array_equal(uniq, np.unique(keys))
    np.testing.assert_array_equal(count, [np.sum(keys == k) for k in uniq])
    np.testing.assert_array_equal(start, np.concatenate([[0], np.cumsum(count)[:-1]]))
    np.testing.assert_array_equal(sorted_values, values[order])
    finite = np.isfinite(values)
    u, med = group_median(keys[finite], values[finite], upper=False)
    np.testing.assert_allclose(med, [np.median(values[finite][keys[finite] == k]) for k in u])
    assert [len(a) for a in group_sorted(np.zeros(0, int), np.zeros(0))] == [0, 0, 0, 0]


def test_row_median_is_the_median_of_each_rows_masked_entries():
    rng = np.random.default_rng(8)
    values = np.round(rng.normal(size=(400, 9)), 2)  # ties within rows
    mask = rng.random((400, 9)) < 0.6
    mask[:5] = False  # rows with nothing: NaN
    got = row_median(values, mask)
    assert np.isnan(got[:5]).all()
    want = [np.median(v[m]) for v, m in zip(values[5:], mask[5:])]
    np.testing.assert_array_equal(got[5:], want)
    # what is masked out never counts, not even a NaN or an infinity there
    values[~mask] = np.where(rng.random((~mask).sum()) < 0.5, np.nan, np.inf)
    np.testing.assert_array_equal(row_median(values, mask)[5:], want)


def test_grid_levels_reach_bridges_gaps_but_not_steps():
    z = np.full((10, 12), np.nan)
    z[:, 0:4] = 0.0
    z[:, 6:9] = 0.01  # two empty columns between: sparse scan lines
    z[:, 10:12] = 0.12  # one empty column and a riser's step
    assert grid_levels(z, 0.03)[1] == 3
    labels, n = grid_levels(z, 0.03, reach=3)
    assert n == 2 and labels[0, 0] == labels[0, 7] != labels[0, 11]


def test_near_points():
    xy = np.column_stack([np.arange(0, 10, 0.1), np.zeros(100)])
    near = near_points(xy, xy[:, 0] < 1.0, 2.0)
    assert near[xy[:, 0] < 2.9].all() and not near[xy[:, 0] > 3.4].any()
    assert not near_points(xy, np.zeros(100, bool), 2.0).any()
    with pytest.raises(ValueError):
        near_points(xy, near, -1.0)
