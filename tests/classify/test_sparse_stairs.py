"""Tests of core/classify/sparse_stairs.py: far stairs from a fitted step profile
(detect_sparse_stairs) on sparse constructed flights."""
import numpy as np
import pytest

from urban_ground.core import classes as C
from urban_ground.core.classify.sparse_stairs import detect_sparse_stairs


def _sparse_stair(rng, n_risers=7, riser_m=0.142, going_m=0.34, width_m=9.0, riser_pts_per_m=15):
    """A wide stair seen from 20 m: a few oblique scan lines on the ground and treads, one or
    two points per 0.1 m of riser at random heights; plaza below, terrace above (sidewalk).
    Ascends along +x from x = 0. Returns xyz, true class."""
    pts, cls = [], []
    for k in range(n_risers):  # risers: vertical faces at x = k d, from k h to (k + 1) h
        m = int(riser_pts_per_m * width_m)
        pts.append(np.column_stack([np.full(m, k * going_m) + rng.normal(0, 0.005, m), rng.uniform(0, width_m, m),
                                    k * riser_m + rng.uniform(0.005, riser_m - 0.005, m)]))
        cls.append(np.full(m, C.RISER))
    # oblique scan lines over plaza, treads and terrace: z follows the step profile
    for y0 in np.arange(-4.0, width_m + 4.0, 1.3):
        x = np.arange(-4.0, n_risers * going_m + 4.0, 0.05)
        y = y0 + 0.6 * x
        keep = (y > -1) & (y < width_m + 1)
        x, y = x[keep], y[keep]
        step = np.clip(np.ceil(x / going_m - 1e-9), 0, n_risers)
        on_stair = (y >= 0) & (y <= width_m)
        z = np.where(on_stair, step * riser_m, np.where(x > (n_risers - 1) * going_m, n_risers * riser_m, 0.0))
        z = np.where(x <= 0, 0.0, z)
        c = np.where((step >= 1) & (step < n_risers) & on_stair, C.TREAD, C.SIDEWALK)
        pts.append(np.column_stack([x, y, z + rng.normal(0, 0.004, len(x))]))
        cls.append(c)
    return np.concatenate(pts), np.concatenate(cls)


def test_sparse_stairs_fit_a_far_staircase():
    rng = np.random.default_rng(11)
    xyz, true = _sparse_stair(rng)
    found = detect_sparse_stairs(xyz, np.ones(len(xyz), bool))
    assert found.n_stairs == 1 and found.risers_per_stair == [7]
    fit = found.profiles[0]
    assert abs(fit.riser_m - 0.142) <= 0.01 and abs(fit.going_m - 0.34) <= 0.02
    assert fit.ascent_xy[0] > 0.95  # up the stair, along +x
    for code, got in ((C.RISER, found.riser), (C.TREAD, found.tread)):
        f1 = 2 * np.sum(got & (true == code)) / (got.sum() + (true == code).sum())
        assert f1 > 0.8, (code, f1)


def test_sparse_stairs_direction_from_the_risers():
    """The cells' mean gradient points half a degree off the ascent of this 9 m wide
    flight, which puts the ends of its risers outside the riser tolerance; the risers'
    own positions (u = u0 + k d + tilt v) turn it back. Points outside the candidate's
    cells but inside the flight's footprint are labelled by the profile too."""
    for seed in (11, 3):
        xyz, true = _sparse_stair(np.random.default_rng(seed))
        riser = true == C.RISER
        found = detect_sparse_stairs(xyz, np.ones(len(xyz), bool))
        before = detect_sparse_stairs(xyz, np.ones(len(xyz), bool), refine_direction=False,
                                      extend_to_footprint=False)
        assert found.n_stairs == 1 and found.risers_per_stair == [7]
        assert abs(found.profiles[0].ascent_xy[1]) < 0.005, found.profiles[0].ascent_xy
        assert found.riser[riser].mean() > 0.98, (seed, found.riser[riser].mean())
        assert (found.riser & riser).sum() / found.riser.sum() > 0.9
        assert before.riser[riser].mean() < 0.95  # 0.89 found, or no stair at all


def test_sparse_stairs_tread_lines_at_a_riser_are_tread():
    """Scan lines cross the treads every 5 cm: some fall inside a riser's 4 cm band, at the
    nosing or the foot. Those more than face_edge_m off the riser's plane are tread; with
    the whole band as riser (face_edge_m=None) they were riser."""
    xyz, true = _sparse_stair(np.random.default_rng(11))
    tread, riser = true == C.TREAD, true == C.RISER
    u = xyz[:, 0] - 0.34 * np.round(xyz[:, 0] / 0.34)  # offset from the nearest riser's plane
    edge_lines = tread & (np.abs(u) > 0.02) & (np.abs(u) < 0.04)
    assert edge_lines.sum() > 20
    whole_band = detect_sparse_stairs(xyz, np.ones(len(xyz), bool), face_edge_m=None)
    found = detect_sparse_stairs(xyz, np.ones(len(xyz), bool))
    assert whole_band.riser[edge_lines].mean() > 0.8
    assert found.tread[edge_lines].mean() > 0.9 and not found.riser[edge_lines].any()
    assert found.riser[riser].mean() >= whole_band.riser[riser].mean() - 0.01  # the faces stay risers
    with pytest.raises(ValueError, match="face_edge_m"):
        detect_sparse_stairs(xyz, np.ones(len(xyz), bool), face_edge_m=-0.01)


def test_sparse_stairs_porch_is_tread_terrace_is_not():
    """The level above the top riser is a porch (tread) when it ends 1.3 m behind it, at a
    door; when it goes on for 4 m it is a terrace, public ground."""
    xyz, true = _sparse_stair(np.random.default_rng(11), n_risers=5, width_m=3.0)
    top = (true == C.SIDEWALK) & (xyz[:, 2] > 0.5)
    found = detect_sparse_stairs(xyz, np.ones(len(xyz), bool))
    assert found.n_stairs == 1 and not found.tread[top].any()
    keep = ~(top & (xyz[:, 0] > 4 * 0.34 + 1.3))
    xyz, true = xyz[keep], true[keep]
    porch = (true == C.SIDEWALK) & (xyz[:, 2] > 0.5) & (xyz[:, 1] > 0.1) & (xyz[:, 1] < 2.9)
    found = detect_sparse_stairs(xyz, np.ones(len(xyz), bool))
    assert found.n_stairs == 1 and found.tread[porch].mean() > 0.8, found.tread[porch].mean()
    assert not detect_sparse_stairs(xyz, np.ones(len(xyz), bool), porch_max_depth_m=None).tread[porch].any()


def test_sparse_stairs_narrow_flight_going_from_the_profile():
    """A narrow flight of four steps, 1.4 m wide, as in a facade recess 9 m from the
    vehicle: the resultant length is broad over few risers, so the going is the period
    whose profile holds most points (the longest period bunching within 90 % of the best
    overshot: 0.33 m for 0.30 m on the benchmark's recessed flight)."""
    rng = np.random.default_rng(5)
    xyz, true = _sparse_stair(rng, n_risers=4, riser_m=0.16, going_m=0.30, width_m=1.4, riser_pts_per_m=25)
    found = detect_sparse_stairs(xyz, np.ones(len(xyz), bool))
    assert found.n_stairs == 1 and found.risers_per_stair == [4]
    fit = found.profiles[0]
    assert abs(fit.going_m - 0.30) <= 0.01 and abs(fit.riser_m - 0.16) <= 0.01
    f1 = 2 * np.sum(found.riser & (true == C.RISER)) / (found.riser.sum() + (true == C.RISER).sum())
    assert f1 > 0.8


def test_sparse_stairs_floor_line_on_a_riser_plane_is_no_riser():
    """A scan line across the plaza one going in front of the bottom riser, on a cross
    slope (its height spans more than the tread tolerance), lies on the plane of a riser
    below the stair's: it is floor, not an eighth riser."""
    rng = np.random.default_rng(11)
    xyz, true = _sparse_stair(rng)
    y = np.arange(0.0, 9.0, 0.02)
    line = np.column_stack([np.full(len(y), -0.34), y, -0.05 + 0.012 * y])  # 1.2 % across the stair
    found = detect_sparse_stairs(np.concatenate([xyz, line]), np.ones(len(xyz) + len(line), bool))
    assert found.n_stairs == 1 and found.risers_per_stair == [7]
    assert not found.riser[len(xyz):].any()


def test_sparse_stairs_stand_back_from_the_road(grid):
    """A candidate within 1 m of road or curb points is no sparse stair (a curb with the
    road's edge and the pavement can fit a step profile); 2 m away it is."""
    rng = np.random.default_rng(11)
    xyz, _ = _sparse_stair(rng)
    for gap, found_stairs in ((0.5, 0), (2.0, 1)):
        road = grid(-6.0, -4.0 - gap, 0, 9, 0.1, z=lambda x, y: 0.0 * x - 0.12)
        road[:, 0] += 4.0  # its edge ends *gap* in front of the bottom riser at x = 0
        pts = np.concatenate([xyz, road])
        avoid = np.r_[np.zeros(len(xyz), bool), np.ones(len(road), bool)]
        found = detect_sparse_stairs(pts, ~avoid, avoid=avoid)
        assert found.n_stairs == found_stairs, gap


@pytest.mark.parametrize("bank", ["smooth", "rough"])
def test_sparse_stairs_ignore_banks(bank):
    """A 42 % bank as steep as the stair, sampled as sparsely: smooth, or rough as a
    planted garden bank (bushes), lies on no step profile."""
    rng = np.random.default_rng(12)
    xyz, true = _sparse_stair(rng)
    # the scan lines, and as many points as the risers had spread over the bank
    m = int((true == C.RISER).sum())
    xyz = np.concatenate([xyz[true != C.RISER], np.column_stack([rng.uniform(0, 2.4, m), rng.uniform(0, 9, m),
                                                                 np.zeros(m)])])
    x = xyz[:, 0]
    xyz[:, 2] = np.clip(x, 0, 7 * 0.34) * 0.142 / 0.34 + rng.normal(0, 0.004, len(x))
    if bank == "rough":
        xyz[:, 2] += rng.uniform(0, 0.12, len(x)) * ((x > 0) & (x < 2.4))
    found = detect_sparse_stairs(xyz, np.ones(len(xyz), bool))
    assert found.n_stairs == 0 and not found.riser.any()


def test_sparse_stairs_bad_input():
    with pytest.raises(ValueError):
        detect_sparse_stairs(np.zeros((10, 2)), np.ones(10, bool))
    with pytest.raises(ValueError):
        detect_sparse_stairs(np.zeros((10, 3)), np.ones(10, bool), going_min_m=0.5, going_max_m=0.3)
    assert detect_sparse_stairs(np.zeros((5, 3)), np.ones(5, bool)).n_stairs == 0
