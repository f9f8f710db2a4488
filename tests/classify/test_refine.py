"""Tests of core/classify/refine.py: the coplanar refinement (a riser cut out of a wall's region) and
the regions under the trajectory."""
import numpy as np
from scipy.spatial.distance import cdist

from urban_ground.core.classify import refine
from urban_ground.core.classify.normals import knn


def test_coplanar_refinement_cuts_a_riser_out_of_a_wall(wall):
    left = wall(0, 2, 0.0, 0, 3, 0.04)
    right = wall(3, 5, 0.0, 0, 3, 0.04)
    riser = wall(2, 3, 0.0, 0, 0.16, 0.02)          # bottom riser in the wall's plane
    xyz = np.concatenate([left, right, riser])
    labels = np.zeros(len(xyz), dtype=np.int32)    # merged into one vertical region
    nb = knn(xyz, 20)
    normals_r = np.array([[0.0, 1.0, 0.0]])
    out = refine.coplanar_refinement(xyz, labels, normals_r, np.array([True]), nb.index, nb.distance,
                                     0.25, 0.1, 50, 0.1)
    r_riser = out[-len(riser):]
    main = np.bincount(r_riser[r_riser >= 0]).argmax()
    assert main != out[0] and np.mean(r_riser == main) > 0.8  # the 0.1 m columns on the wall edges stay
    assert np.mean(out[: len(left)] == out[0]) > 0.98


def test_regions_under_trajectory_are_those_of_a_brute_force_search():
    """refine.regions_under_trajectory against every (sample, point) distance, on a
    trajectory that drives out and back (more samples in reach than the first query asks
    for), with a car hood beside it and a bridge deck above it that are not road."""
    rng = np.random.default_rng(7)
    n = 40_000
    xy = rng.uniform([0, -6], [40, 6], (n, 2))
    labels = (np.floor(xy[:, 0] / 2).astype(np.int32) * 3 + np.digitize(xy[:, 1], [-2.0, 2.0])).astype(np.int32)
    z = rng.normal(0, 0.005, n)
    hood = (np.abs(xy[:, 1] - 1.6) < 0.4) & (xy[:, 0] > 10) & (xy[:, 0] < 14)
    z[hood] = 0.9
    labels[hood] = 100
    deck = (xy[:, 0] > 30) & (np.abs(xy[:, 1]) < 1.0)
    z[deck] = 2.5  # above the scanner: never under it
    labels[deck] = 101
    labels[rng.random(n) < 0.02] = -1
    xyz = np.column_stack([xy, z])
    out = np.column_stack([np.linspace(0, 40, 30), np.full(30, 0.3), np.full(30, 2.0)])
    back = np.column_stack([np.linspace(40, 0, 30), np.full(30, -0.3), np.full(30, 2.0)])
    trajectory = np.vstack([out, back])
    candidate = np.ones(int(labels.max()) + 1, dtype=bool)
    radius_m, step_m, depth_m, band_m = 1.5, 0.5, 1.2, 0.5
    got = refine.regions_under_trajectory(xyz, labels, candidate, trajectory, radius_m, step_m, depth_m, band_m)

    station = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(trajectory[:, :2], axis=0), axis=1))])
    at = np.unique(np.concatenate([np.arange(0.0, station[-1], step_m), [station[-1]]]))
    samples = np.column_stack([np.interp(at, station, trajectory[:, i]) for i in range(3)])
    pts = np.flatnonzero(labels >= 0)
    near = cdist(samples[:, :2], xyz[pts, :2]) <= radius_m
    lowest = np.where(near, xyz[pts, 2][None, :], np.inf).min(axis=1)
    kept = near & (xyz[pts, 2][None, :] < lowest[:, None] + band_m) & (xyz[pts, 2][None, :] < samples[:, 2:3] - depth_m)
    expected = np.unique(labels[pts[kept.any(axis=0)]])
    assert 100 not in expected and 101 not in expected and len(expected) > 10
    np.testing.assert_array_equal(got, expected)
