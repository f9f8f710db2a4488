"""The layout grammar (core/synthetic/grammar.py): every kind of place generates, with the truth
classes it should have (docs/method.md section 2.3), and a seed gives one scene."""
import numpy as np
import pytest

from urban_ground.core import InputError
from urban_ground.core import classes as C
from urban_ground.core.synthetic import PLACE_KINDS, generate_random_scene, write_scene
from urban_ground.core.synthetic.grammar import build_random_layout, draw_place_kind

#: small scenes of each kind (seeds in bench/accuracy.py's TUNED_SEEDS: looked at here)
SMALL = {"pedestrian_area": 12, "dual_carriageway": 9, "sidewalk_scan": 16, "street": 10}


def _local(scene):
    """Scene coordinates (x along the street, y across) of a scene placed with azimuth 90."""
    return scene.xyz - np.asarray(scene.origin)


@pytest.fixture(scope="module")
def scenes():
    return {kind: generate_random_scene(seed, place=kind, azimuth_deg=90.0) for kind, seed in SMALL.items()}


@pytest.mark.parametrize("kind", list(PLACE_KINDS))
def test_every_kind_of_place_generates_and_is_recorded(scenes, kind):
    scene = scenes[kind]
    assert scene.kind == kind
    assert scene.objects["scene"]["place"] == kind and scene.objects["scene"]["grammar"] == "random"
    assert 50_000 < scene.n_points < 1_600_000
    counts = scene.class_counts()
    assert counts.get("sidewalk", 0) > 1000 and counts.get("other", 0) > 1000
    assert scene.objects["scene"]["place_params"]["place"] == kind


def test_a_pedestrian_area_has_no_road_and_no_curb(scenes):
    scene = scenes["pedestrian_area"]
    counts = scene.class_counts()
    assert "road" not in counts and "curb" not in counts
    assert counts.get("tread", 0) > 0 and counts.get("riser", 0) > 0, "a pedestrian area has stairs"
    assert not scene.objects["roads"] and not scene.objects["curbs"]
    assert scene.objects["scene"]["scan"]["mode"] == "walk"
    # the walk goes across the pavement: the ground under every position is sidewalk
    xyz = _local(scene)
    ground = scene.truth == C.SIDEWALK
    from scipy.spatial import cKDTree

    tree = cKDTree(xyz[ground, :2])
    dist, _ = tree.query(scene.trajectory_xyz[:, :2] - np.asarray(scene.origin)[:2])
    assert np.percentile(dist, 90) < 0.5


def test_a_dual_carriageway_has_road_on_both_sides_of_a_median_that_is_sidewalk(scenes):
    scene = scenes["dual_carriageway"]
    xyz = _local(scene)
    median = next(sw for sw in scene.objects["sidewalks"] if sw.get("what") == "median")
    fp_y = np.asarray(median["footprint"])[:, 1] - scene.origin[1]
    y0, y1 = fp_y.min(), fp_y.max()
    road_y = xyz[scene.truth == C.ROAD, 1]
    assert np.sum(road_y < y0) > 1000 and np.sum(road_y > y1) > 100, "road on both sides of the median"
    inside = (xyz[:, 1] > y0 + 0.1) & (xyz[:, 1] < y1 - 0.1) & (scene.truth != C.OTHER)
    assert inside.sum() > 100 and np.all(scene.truth[inside] == C.SIDEWALK), "the median is sidewalk"
    assert len(scene.objects["roads"]) == 2
    near_curb = (np.abs(xyz[:, 1] - y0) < 0.1) & (scene.truth == C.CURB)
    assert near_curb.sum() > 20, "the median stands on a curb"


def test_a_static_scan_has_one_position_on_the_sidewalk(scenes, tmp_path):
    scene = scenes["sidewalk_scan"]
    assert scene.objects["scene"]["scan"]["mode"] == "static"
    assert scene.trajectory_xyz.shape == (1, 3)
    xyz = _local(scene)
    pos = scene.trajectory_xyz[0] - np.asarray(scene.origin)
    below = np.linalg.norm(xyz[:, :2] - pos[:2], axis=1) < 0.6
    assert below.sum() > 20 and np.mean(scene.truth[below] == C.SIDEWALK) > 0.9
    assert np.all(xyz[below, 2] < pos[2])
    paths = write_scene(scene, tmp_path)
    rows = open(paths["trajectory"]).read().strip().splitlines()
    assert len(rows) == 2, "a header and one position"


def test_a_walk_along_the_sidewalk_stays_on_it():
    scene = generate_random_scene(8, place="sidewalk_scan", azimuth_deg=90.0)
    assert scene.objects["scene"]["scan"]["mode"] == "walk"
    xyz = _local(scene)
    traj = scene.trajectory_xyz - np.asarray(scene.origin)
    from scipy.spatial import cKDTree

    ground = np.isin(scene.truth, (C.ROAD, C.SIDEWALK))
    _, idx = cKDTree(xyz[ground, :2]).query(traj[:, :2])
    assert np.mean(scene.truth[ground][idx] == C.SIDEWALK) > 0.95


def test_the_grammar_draws_cross_sections_densities_and_scanners():
    """Over many seeds (layouts only, no scan): every kind of place, curbs of 3-20 cm, densities
    30-2000 pts/m2, single-sided line scanners, surveys without trajectory, static scans."""
    kinds, modes, single, no_traj, densities, curbs = set(), set(), 0, 0, [], []
    for seed in range(40):
        drawn = build_random_layout(np.random.default_rng(seed))
        assert drawn.layout.kind == draw_place_kind(np.random.default_rng(seed))
        kinds.add(drawn.layout.kind)
        modes.add(drawn.plan.mode)
        single += drawn.plan.mode == "drive" and len(drawn.plan.heads) == 1
        no_traj += not drawn.plan.trajectory_delivered
        densities.append(drawn.plan.nominal_density_pts_m2)
        curbs += [c["height_m"] for c in drawn.layout.objects["curbs"] if isinstance(c["side"], int)]
    assert kinds == set(PLACE_KINDS) and modes == {"drive", "walk", "static"}
    assert single and no_traj
    assert 30.0 <= min(densities) and max(densities) <= 2000.0 and max(densities) / min(densities) > 10
    assert 0.03 <= min(curbs) and max(curbs) <= 0.20 and max(curbs) - min(curbs) > 0.08


def test_same_seed_same_scene_other_seed_other_scene():
    a = generate_random_scene(10)
    b = generate_random_scene(10)
    c = generate_random_scene(2)
    np.testing.assert_array_equal(a.xyz, b.xyz)
    np.testing.assert_array_equal(a.truth, b.truth)
    np.testing.assert_array_equal(a.trajectory_xyz, b.trajectory_xyz)
    assert a.objects == b.objects
    assert a.n_points != c.n_points or not np.array_equal(a.xyz, c.xyz)


def test_unknown_kind_of_place():
    with pytest.raises(InputError, match="Unknown kind of place"):
        generate_random_scene(1, place="moon")


def test_a_level_change_crosses_a_pedestrian_area_to_higher_sidewalk():
    """Seed 37's pedestrian area rises by a stair across its whole width; the ground goes on
    higher beyond it and is sidewalk on both levels (docs/method.md section 2.3)."""
    scene = generate_random_scene(37, azimuth_deg=90.0)
    stair = next(s for s in scene.objects["stairs"] if s["kind"] == "level_change")
    xyz = _local(scene)
    fp = np.asarray(stair["footprint"])[:, :2] - np.asarray(scene.origin)[:2]
    x0, x1 = fp[:, 0].min(), fp[:, 0].max()
    on = (xyz[:, 0] > x0 + 0.05) & (xyz[:, 0] < x1 - 0.05) & (np.abs(xyz[:, 1]) < 3.0)
    assert np.isin(scene.truth[on], (C.TREAD, C.RISER)).mean() > 0.95
    sw = scene.truth == C.SIDEWALK
    below = sw & (xyz[:, 0] > x0 - 1.0) & (xyz[:, 0] < x0 - 0.2) & (np.abs(xyz[:, 1]) < 3.0)
    above = sw & (xyz[:, 0] > x1 + 0.2) & (xyz[:, 0] < x1 + 1.0) & (np.abs(xyz[:, 1]) < 3.0)
    rise = np.median(xyz[above, 2]) - np.median(xyz[below, 2])
    assert rise == pytest.approx(stair["total_rise_m"], abs=0.06)


def test_the_vehicle_drives_beside_the_parked_cars():
    """No scanner position inside a parked car, in any driven place of 40 seeds (layouts only)."""
    checked = 0
    for seed in range(40):
        drawn = build_random_layout(np.random.default_rng(seed))
        if drawn.plan.mode != "drive":
            continue
        path = drawn.layout.path_xyz
        for car in (o for o in drawn.layout.objects["obstacles"] if o["what"] == "car"):
            near = np.abs(path[:, 0] - car["xy"][0]) < 2.5
            checked += near.any()
            assert np.all(np.abs(path[near, 1] - car["xy"][1]) > 1.0), (seed, car)
    assert checked
