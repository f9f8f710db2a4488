"""Tests of core/classify/ramps.py: ramps relative to the street's grade (detect_ramps)."""
import numpy as np

from urban_ground.core import classes as C
from urban_ground.core.classify.normals import knn, pca_normals
from urban_ground.core.classify.ramps import detect_ramps


def test_ramps_rise_relative_to_the_street(grid):
    """On a street of 6 % grade: a ramp that climbs 0.4 m over 7 m and descends again (its
    descent rises 0.02 m in absolute height) is a ramp both ways; a 1.5 m strip of
    pavement with a 7 % cross slope that follows the grade for 18 m (it rises 1 m, all of
    it the street's) is none."""
    grade = 0.06
    ramp_zone = lambda x, y: (y > 5.2) & (x > 20) & (x < 34)  # noqa: E731
    strip = lambda x, y: (y > 5.5) & (x < 18)  # noqa: E731
    ramp_rise = lambda x: np.clip(x - 20, 0, 7) / 7 * 0.4 - np.clip(x - 27, 0, 7) / 7 * 0.4  # noqa: E731

    def z(x, y):
        base = grade * x + np.where(y > 3.0, 0.12 + 0.02 * (y - 3.0), 0.0)
        base = base + np.where(strip(x, y), 0.07 * (y - 5.5), 0.0)
        return base + np.where(ramp_zone(x, y), ramp_rise(x), 0.0)

    xyz = grid(0, 60, -3.0, 7.0, 0.06, z=z)
    cls = np.where(xyz[:, 1] > 3.0, C.SIDEWALK, C.ROAD).astype(np.uint8)
    nb = knn(xyz, 20)
    normals, _ = pca_normals(xyz, nb.index)
    s = xyz[:, 0].copy()
    tangent = np.tile([1.0, 0.0], (len(xyz), 1))
    on = detect_ramps(xyz, cls, normals, s, tangent, nb.index, nb.distance, C.ROAD, C.SIDEWALK)
    x, y = xyz[:, 0], xyz[:, 1]
    for part in (ramp_zone(x, y) & (x < 27), ramp_zone(x, y) & (x > 27)):  # up, and down
        assert on[part].mean() > 0.7
    assert on[strip(x, y)].mean() < 0.01
    assert on[~ramp_zone(x, y) & (cls == C.SIDEWALK)].mean() < 0.01


def test_ramps_ignore_the_foot_of_a_wall(grid):
    """A terrace 0.32 m above the sidewalk, its wall along the pavement, and a ramp of
    6.4 % down from it. The normals at the wall's foot lean away from the wall (a wide
    neighbourhood, a sparse wall: as at 10 m from the scanner), a 4-10 % "slope" along 20 m
    of pavement that joins the ramp's run (a third of the foot was ramp with the mean
    normal); the gradient of the walkable points alone is flat there."""
    terrace_z, foot_y = 0.12 + 0.06 + 0.32, 6.0
    terrace = lambda x, y: (y >= foot_y) & (x >= 10) & (x < 30)  # noqa: E731
    ramp_zone = lambda x, y: (y >= foot_y) & (y < 8.0) & (x >= 30) & (x < 35)  # noqa: E731

    def z(x, y):
        pave = np.where(y > 3.0, 0.12 + 0.02 * (y - 3.0), 0.0)
        ramp = terrace_z - (x - 30) / 5 * (terrace_z - pave)
        return np.where(terrace(x, y), terrace_z, np.where(ramp_zone(x, y), ramp, pave))

    ground = grid(0, 45, -3.0, 9.0, 0.05, z=z)
    keep = ~((ground[:, 1] >= 8.0) & (ground[:, 0] >= 30) & (ground[:, 0] < 35))  # the ramp's side is open
    ground = ground[keep | (ground[:, 1] < foot_y)]
    x0 = np.arange(10, 30, 0.1)
    zz = np.arange(0.18, terrace_z, 0.1)
    wx, wz = np.meshgrid(x0, zz, indexing="ij")
    wall_pts = np.column_stack([wx.ravel(), np.full(wx.size, foot_y - 0.005), wz.ravel()])
    xyz = np.concatenate([ground, wall_pts])
    cls = np.where(xyz[:, 1] > 3.0, C.SIDEWALK, C.ROAD).astype(np.uint8)
    cls[len(ground):] = C.OTHER
    nb = knn(xyz, 100)
    normals, _ = pca_normals(xyz, nb.index)
    on = detect_ramps(xyz, cls, normals, xyz[:, 0].copy(), np.tile([1.0, 0.0], (len(xyz), 1)), nb.index,
                      nb.distance, C.ROAD, C.SIDEWALK)
    x, y = xyz[:, 0], xyz[:, 1]
    walk = cls == C.SIDEWALK
    foot = walk & (y < foot_y) & (y > foot_y - 0.3) & (x > 11) & (x < 29)
    assert on[walk & ramp_zone(x, y) & (x > 30.3) & (x < 34.7)].mean() > 0.7
    assert on[foot].mean() < 0.05
    assert on[walk & ~ramp_zone(x, y)].mean() < 0.01


def test_ramps_are_not_longer_than_a_ramp_flight(grid):
    """A pavement rising 6 % for 25 m beside a flat street is a walk on a grade: a ramp
    flight runs at most 9-10 m between landings (ramp_max_run_m = 15)."""
    def z(x, y):
        return np.where(y > 0.0, 0.12 + 0.06 * np.clip(x - 10, 0, 25), 0.0)

    # a verge of 1 m between the street and the walk (a run touching the road is a curb ramp)
    xyz = np.concatenate([grid(0, 45, -3.0, 0.0, 0.06, z=z), grid(0, 45, 1.0, 4.0, 0.06, z=z)])
    cls = np.where(xyz[:, 1] > 0.0, C.SIDEWALK, C.ROAD).astype(np.uint8)
    nb = knn(xyz, 20)
    normals, _ = pca_normals(xyz, nb.index)
    args = (xyz, cls, normals, xyz[:, 0].copy(), np.tile([1.0, 0.0], (len(xyz), 1)), nb.index, nb.distance,
            C.ROAD, C.SIDEWALK)
    sloping = (xyz[:, 1] > 1.5) & (xyz[:, 0] > 11) & (xyz[:, 0] < 34)
    assert not detect_ramps(*args).any()
    assert detect_ramps(*args, max_run_m=40.0)[sloping].mean() > 0.7
