"""Tests of core/features/sidewalks.py: the sidewalks layer's clear and surface widths on
constructed sidewalks, narrowed by a block, hidden behind parked cars and a tree crown, with
a bench by the wall; sidewalk_issues at each standard's width threshold."""
import numpy as np
import pytest

from urban_ground.core import classes as C
from urban_ground.core.features import extract_features, load_standard
from urban_ground.core.features.sidewalks import sidewalk_issues
from urban_ground.core.features.standards import STANDARD_IDS
from urban_ground.tests.features.scenes import EPS, face_u, face_v, horizontal, within

WALK_W, NARROW_W, WALK_LEN = 3.0, 0.9, 12.0
NARROW_A, NARROW_B = 5.0, 7.0


def sidewalk_scene(seed, narrowing):
    """A 3 m sidewalk along x (1 % cross slope) between a road with a 0.12 m curb at y = 0
    and a building wall ('other') at y = 3. With *narrowing*, a block ('other') stands on
    it over x in [5, 7] from y = 0.9 to the wall, leaving 0.9 m."""
    rng = np.random.default_rng(seed)
    zw = lambda x, y: 0.12 + 0.01 * y  # noqa: E731
    parts = [
        (horizontal(rng, 0.0, WALK_LEN, -3.0, 0.0, lambda x, y: 0 * x), C.ROAD),
        (face_v(rng, 0.0, 0.0, WALK_LEN, lambda x: 0 * x, lambda x: 0 * x + 0.12), C.CURB),
        (face_v(rng, WALK_W, 0.0, WALK_LEN, lambda x: 0 * x + zw(0, WALK_W), lambda x: 0 * x + 2.5), C.OTHER),
    ]
    if narrowing:
        for x0, x1 in ((0.0, NARROW_A), (NARROW_B, WALK_LEN)):
            parts.append((horizontal(rng, x0, x1, 0.0, WALK_W, zw), C.SIDEWALK))
        parts.append((horizontal(rng, NARROW_A, NARROW_B, 0.0, NARROW_W, zw), C.SIDEWALK))
        # the block: its face toward the passage, its two ends, its top (1 m high)
        parts.append((face_v(rng, NARROW_W, NARROW_A, NARROW_B, lambda x: zw(x, NARROW_W),
                             lambda x: 0 * x + 1.2), C.OTHER))
        for x in (NARROW_A, NARROW_B):
            parts.append((face_u(rng, x, NARROW_W, WALK_W, lambda y: zw(x, y), lambda y: 0 * y + 1.2), C.OTHER))
        parts.append((horizontal(rng, NARROW_A, NARROW_B, NARROW_W, WALK_W, lambda x, y: 0 * x + 1.2), C.OTHER))
    else:
        parts.append((horizontal(rng, 0.0, WALK_LEN, 0.0, WALK_W, zw), C.SIDEWALK))
    pts = np.concatenate([p for p, _ in parts])
    cls = np.concatenate([np.full(len(p), c, dtype=np.uint8) for p, c in parts])
    return pts, cls


def test_sidewalk_narrowing_not_compliant():
    xyz, cls = sidewalk_scene(seed=11, narrowing=True)
    walks = extract_features(xyz, cls, "iso21542")["sidewalks"]
    assert len(walks) == 1, [(w["area_m2"], w["min_width_m"]) for w in walks]
    w = walks[0]
    # measures 0.80 m, right at the tolerance: see test_sidewalk_bounding_wall_takes_no_width
    assert within(w["min_width_m"], NARROW_W, 0.10), w["min_width_m"]
    nx, _ = w["narrowest_xy"]
    assert NARROW_A - 0.3 <= nx <= NARROW_B + 0.3, w["narrowest_xy"]
    assert w["compliant"] == 0 and "clear width" in w["issues"], w["issues"]


def test_sidewalk_full_width_compliant():
    xyz, cls = sidewalk_scene(seed=12, narrowing=False)
    walks = extract_features(xyz, cls, "iso21542")["sidewalks"]
    assert len(walks) == 1, [(w["area_m2"], w["min_width_m"]) for w in walks]
    w = walks[0]
    # measures 2.90 m, right at the tolerance: see test_sidewalk_bounding_wall_takes_no_width
    assert within(w["min_width_m"], WALK_W, 0.10), w["min_width_m"]
    assert w["compliant"] == 1, w["issues"]
    assert w["wheelchair"] == "yes"


@pytest.mark.parametrize("narrowing", [False, True])
def test_sidewalk_bounding_wall_takes_no_width(narrowing):
    xyz, cls = sidewalk_scene(seed=13, narrowing=narrowing)
    w = extract_features(xyz, cls, "iso21542")["sidewalks"][0]
    # the clear width may lose at most the cell the wall face stands in
    assert within(w["min_width_m"], NARROW_W if narrowing else WALK_W, 0.05), w["min_width_m"]


def _the_one_sidewalk(parts):
    """The sidewalk record of a scene of (points, class) parts; there must be one."""
    xyz = np.concatenate([p for p, _ in parts])
    cls = np.concatenate([np.full(len(p), c, dtype=np.uint8) for p, c in parts])
    walks = extract_features(xyz, cls, "iso21542")["sidewalks"]
    assert len(walks) == 1, [(w["area_m2"], w["surface_min_width_m"]) for w in walks]
    return walks[0]


def test_sidewalk_hidden_behind_a_parked_car_and_under_a_crown():
    """The scanner on the road sees neither the sidewalk behind a car parked at the curb
    nor the ground under a low tree crown: both are bridged, and the sidewalk keeps its
    3 m, where the old closing of the sidewalk alone left a notch 1.8 m deep."""
    rng = np.random.default_rng(14)
    zw = lambda x, y: 0.12 + 0.01 * y  # noqa: E731
    car_x, car_y, shadow_y = (4.0, 8.5), (-1.9, -0.15), 1.8
    crown_x, crown_y = (9.0, 11.0), (0.6, 2.6)
    road = horizontal(rng, 0.0, WALK_LEN, -3.0, 0.0, lambda x, y: 0 * x)
    under_car = (road[:, 0] > car_x[0]) & (road[:, 0] < car_x[1]) & (road[:, 1] > car_y[0])
    walk = horizontal(rng, 0.0, WALK_LEN, 0.0, WALK_W, zw)
    hidden = (((walk[:, 0] > car_x[0] + 0.5) & (walk[:, 0] < car_x[1] - 0.5) & (walk[:, 1] < shadow_y))
              | ((walk[:, 0] > crown_x[0]) & (walk[:, 0] < crown_x[1]) & (walk[:, 1] > crown_y[0])
                 & (walk[:, 1] < crown_y[1])))
    parts = [
        (road[~under_car], C.ROAD),
        (face_v(rng, 0.0, 0.0, WALK_LEN, lambda x: 0 * x, lambda x: 0 * x + 0.12), C.CURB),
        (face_v(rng, WALK_W, 0.0, WALK_LEN, lambda x: 0 * x + zw(0, WALK_W), lambda x: 0 * x + 2.5), C.OTHER),
        (walk[~hidden], C.SIDEWALK),
        # the car: its side toward the scanner, its ends and its roof, 0.3-1.5 m up
        (face_v(rng, car_y[0], *car_x, lambda x: 0 * x + 0.3, lambda x: 0 * x + 1.5), C.OTHER),
        (horizontal(rng, *car_x, *car_y, lambda x, y: 0 * x + 1.5), C.OTHER),
        # the crown: a wavy slab 2.4-2.8 m above the walk (above the 2.2 m headroom)
        (horizontal(rng, *crown_x, *crown_y, lambda x, y: 2.75 + 0.2 * np.sin(3 * x) * np.cos(2 * y)), C.OTHER),
    ]
    for x in car_x:
        parts.append((face_u(rng, x, car_y[0], car_y[1], lambda y: 0 * y + 0.3, lambda y: 0 * y + 1.5), C.OTHER))
    w = _the_one_sidewalk(parts)
    assert within(w["surface_min_width_m"], WALK_W, 0.10), w["surface_min_width_m"]
    assert within(w["min_width_m"], WALK_W, 0.10), w["min_width_m"]
    assert w["unobserved_pct"] > 5.0, w["unobserved_pct"]


def test_sidewalk_behind_a_row_of_cars_on_the_curb_and_a_bench_by_the_wall():
    """A row of cars parked half on the curb hides the curb and 1.8 m of the 3 m sidewalk
    behind each; the curb shows only in the 1 m gaps between them. A bench stands 0.5 m
    from the facade with the ground behind it unseen, and a tree pit's grate holds a few
    stray sidewalk points 6 cm up. The surface is still 3 m wide (the walk runs to its curb
    line, the bench is small and stands on it, the grate is no other level); the old code
    measured about 1.2 m behind the cars."""
    rng = np.random.default_rng(15)
    length = 30.0
    zw = lambda x, y: 0.12 + 0.01 * y  # noqa: E731
    cars = [(1.5 + k * 5.4, 1.5 + k * 5.4 + 4.4) for k in range(5)]
    car_y, shadow_y = (-1.5, 0.4), 1.8
    road = horizontal(rng, 0.0, length, -3.0, 0.0, lambda x, y: 0 * x)
    walk = horizontal(rng, 0.0, length, 0.0, WALK_W, zw)
    curb = face_v(rng, 0.0, 0.0, length, lambda x: 0 * x, lambda x: 0 * x + 0.12)
    under = lambda p, y0, y1: np.any([(p[:, 0] > a) & (p[:, 0] < b) & (p[:, 1] > y0) & (p[:, 1] < y1)  # noqa: E731
                                      for a, b in cars], axis=0)
    bench_x, bench_y = (12.0, 13.6), (WALK_W - 0.55, WALK_W - 0.45)
    behind_bench = (walk[:, 0] > bench_x[0]) & (walk[:, 0] < bench_x[1]) & (walk[:, 1] > bench_y[0] - 0.05)
    parts = [
        (road[~under(road, car_y[0], 0.1)], C.ROAD),
        (curb[~under(curb, -1.0, 1.0)], C.CURB),
        (face_v(rng, WALK_W, 0.0, length, lambda x: 0 * x + zw(0, WALK_W), lambda x: 0 * x + 2.5), C.OTHER),
        (walk[~under(walk, -1.0, shadow_y) & ~behind_bench], C.SIDEWALK),
        # the bench's seat and back, 0.45-0.9 m up
        (face_v(rng, bench_y[0], *bench_x, lambda x: 0 * x + zw(0, bench_y[0]) + 0.45,
                lambda x: 0 * x + zw(0, bench_y[0]) + 0.9), C.OTHER),
        # stray points of a grate 6 cm above the walk
        (np.column_stack([rng.uniform(20.0, 20.2, 6), rng.uniform(2.0, 2.2, 6), np.full(6, zw(0, 2.1) + 0.06)]),
         C.SIDEWALK),
    ]
    for a, b in cars:  # each car's side toward the scanner and its roof, 0.3-1.5 m up
        parts.append((face_v(rng, car_y[0], a, b, lambda x: 0 * x + 0.3, lambda x: 0 * x + 1.5), C.OTHER))
        parts.append((horizontal(rng, a, b, *car_y, lambda x, y: 0 * x + 1.5), C.OTHER))
    w = _the_one_sidewalk(parts)
    assert within(w["surface_min_width_m"], WALK_W, 0.10), w["surface_min_width_m"]
    # its outline too: the cells along both edges count whole (0.2 m of width at most)
    assert within(w["area_m2"], WALK_W * length, 0.2 * length), w["area_m2"]
    assert w["unobserved_pct"] > 15.0, w["unobserved_pct"]
    # the bench narrows the clear width: its seat stands 0.45 m from the wall
    assert within(w["min_width_m"], bench_y[0], 0.10), w["min_width_m"]


def _walk_rec(std, width):
    return {"min_width_m": width, "running_slope_pct": 1.0, "cross_slope_pct": 0.5}


@pytest.mark.parametrize("std_id", STANDARD_IDS)
def test_sidewalk_width_threshold(std_id):
    std = load_standard(std_id)
    w = std.value("walk_clear_width_min_m")
    assert sidewalk_issues(_walk_rec(std, w + EPS), std) == []
    fail = sidewalk_issues(_walk_rec(std, w - EPS), std)
    assert len(fail) == 1 and "clear width" in fail[0], fail
