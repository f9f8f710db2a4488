"""The sample-scene generator: deterministic, realistic, truth consistent with objects."""
import json

import laspy
import numpy as np
import pytest

from urban_ground.core import InputError
from urban_ground.core import classes as C
from urban_ground.core.synthetic import ScannerConfig, generate_scene


def test_same_seed_same_scene_other_seed_other_scene():
    cfg = ScannerConfig(angular_step_deg=2.0)
    a = generate_scene("street", seed=5, length_m=25, scanner=cfg)
    b = generate_scene("street", seed=5, length_m=25, scanner=cfg)
    c = generate_scene("street", seed=6, length_m=25, scanner=cfg)
    np.testing.assert_array_equal(a.xyz, b.xyz)
    np.testing.assert_array_equal(a.truth, b.truth)
    assert a.objects == b.objects
    assert a.n_points != c.n_points or not np.array_equal(a.xyz, c.xyz)


def test_files_hold_the_same_points_and_truth(small_scene):
    scene, paths = small_scene
    raw = laspy.read(paths["scene"])
    truth = laspy.read(paths["truth"])
    assert len(raw.points) == len(truth.points) == scene.n_points
    assert raw.header.point_format.id == 1 and raw.header.version.minor == 2
    assert np.all(np.asarray(raw.classification) == 0), "scene.laz must carry no truth"
    np.testing.assert_allclose(np.asarray(raw.x), np.asarray(truth.x))
    np.testing.assert_array_equal(np.asarray(truth.classification), scene.truth)
    assert raw.header.parse_crs().to_epsg() == 25829
    # gps_time increases along the file, as a scanner records it
    assert np.all(np.diff(np.asarray(raw.gps_time)) >= 0)
    objects = json.loads(open(paths["objects"]).read())
    assert objects["scene"]["n_points"] == scene.n_points


def test_every_ground_class_present_in_a_street():
    scene = generate_scene("street", seed=1, length_m=100, scanner=ScannerConfig(angular_step_deg=1.0))
    counts = scene.class_counts()
    for name in ("road", "sidewalk", "curb", "tread", "riser", "ramp", "other"):
        assert counts.get(name, 0) > 50, f"{name}: {counts.get(name, 0)} points"
    kinds = {s["kind"] for s in scene.objects["stairs"]}
    assert {"straight", "l_shaped"} <= kinds
    assert any(s["bottom_riser_coplanar_with_wall"] for s in scene.objects["stairs"])
    assert {r["kind"] for r in scene.objects["ramps"]} == {"ramp", "curb_ramp"}
    assert any(sw["min_width_m"] < sw["width_m"] for sw in scene.objects["sidewalks"])


def test_objects_are_consistent_with_the_geometry():
    scene = generate_scene("street", seed=2, length_m=60, scanner=ScannerConfig(angular_step_deg=1.0))
    for stair in scene.objects["stairs"]:
        assert stair["step_count"] == len(stair["riser_heights_m"])
        assert 0.12 < stair["riser_height_mean_m"] < 0.2
        assert stair["total_rise_m"] == pytest.approx(sum(stair["riser_heights_m"]))
        # the points of this stair's object: risers and treads only where the stair is
        ids = scene.object_id == stair["id"]
        assert np.isin(scene.truth[ids], (C.TREAD, C.RISER, C.OTHER)).all()
        # every tread point lies on one of the step levels the record gives (range noise ~1 cm)
        z = scene.xyz[ids & (scene.truth == C.TREAD), 2] - stair["base_z_m"]
        levels = np.cumsum(stair["riser_heights_m"])
        assert len(z) > 0
        assert np.abs(z[:, None] - levels[None]).min(axis=1).max() < 0.04
    for curb in scene.objects["curbs"]:
        assert 0.08 <= curb["height_m"] <= 0.18
        assert curb["lowered"] and curb["lowered"][0]["height_m"] <= 0.02


def test_sidewalk_min_width_counts_what_stands_on_it():
    """A stair standing out of the facade (protruding entrance steps, an L-stair's flight
    along the facade) narrows the street-level sidewalk: its recorded ``min_width_m`` is no
    more than the distance from the curb line to the nearest stair point on it."""
    scene = generate_scene("street", seed=2, length_m=60, scanner=ScannerConfig(angular_step_deg=1.0))
    stair_ids = [st["id"] for st in scene.objects["stairs"]]
    on_stairs = np.isin(scene.object_id, stair_ids) & np.isin(scene.truth, (C.TREAD, C.RISER))
    checked = 0
    for sw in scene.objects["sidewalks"]:
        if "what" in sw:
            continue
        fp = np.asarray(sw["footprint"])  # corners (0, 0), (L, 0), (L, W), (0, W) along the curb
        along = (fp[1] - fp[0]) / np.linalg.norm(fp[1] - fp[0])
        across = (fp[3] - fp[0]) / np.linalg.norm(fp[3] - fp[0])
        rel = scene.xyz[on_stairs, :2] - fp[0]
        u, v = rel @ along, rel @ across
        inside = (u > 0) & (u < np.linalg.norm(fp[1] - fp[0])) & (v > 0.05) & (v < sw["width_m"] - 0.05)
        if inside.any():
            checked += 1
            assert sw["min_width_m"] <= v[inside].min() + 0.02, (sw["id"], sw["min_width_m"], v[inside].min())
    assert checked, "no stair stands on a sidewalk in this scene: choose another seed"


def test_low_curbs_and_density_falls_with_range():
    scene = generate_scene("lowcurb", seed=1, length_m=40, scanner=ScannerConfig(angular_step_deg=1.0))
    assert all(0.03 <= c["height_m"] <= 0.05 for c in scene.objects["curbs"])
    traj = scene.trajectory_xyz
    ground = np.isin(scene.truth, (C.ROAD, C.SIDEWALK))
    xy = scene.xyz[ground, :2]
    from scipy.spatial import cKDTree

    dist = cKDTree(traj[:, :2]).query(xy)[0]
    near = np.sum(dist < 3.0) / (2 * 3.0)
    far = np.sum((dist > 6.0) & (dist < 9.0)) / (2 * 3.0)
    assert near > 3 * far, "density must fall with range from the trajectory"


@pytest.mark.parametrize("seed,length_m", [(1, 100.0), (2, 80.0)])
def test_no_car_parks_across_a_driveway(seed, length_m):
    """Parking across a driveway is forbidden: the benchmark's lowered stretches must be
    in the scan. (Before, three of the four driveways of its lowcurb scenes had a car in
    front and no point of them was seen.)"""
    import shapely

    scene = generate_scene("lowcurb", seed=seed, length_m=length_m, scanner=ScannerConfig(angular_step_deg=2.0))
    curbs = [(shapely.LineString(np.asarray(c["line"])[:, :2]), c) for c in scene.objects["curbs"]]
    driveways = 0
    for car in (o for o in scene.objects["obstacles"] if o["what"] == "car"):
        centre = shapely.Point(car["xy"])
        line, curb = min(curbs, key=lambda lc: lc[0].distance(centre))
        along = line.project(centre)
        for lw in curb["lowered"]:
            if lw["purpose"] != "flush":
                continue
            driveways += 1
            # a car is at most 4.8 m long; it keeps 0.5 m off the driveway's ends
            assert along + 2.4 <= lw["start_m"] - 0.5 + 0.05 or along - 2.4 >= lw["end_m"] + 0.5 - 0.05, (
                car, lw)
    assert driveways, "no driveway in this scene: choose another seed"


def test_plaza_stair_is_far_from_the_trajectory():
    scene = generate_scene("plaza", seed=1, length_m=60, scanner=ScannerConfig(angular_step_deg=1.0))
    stair = scene.objects["stairs"][0]
    assert stair["bottom_riser_coplanar_with_wall"]
    centre = np.mean(np.asarray(stair["footprint"])[:, :2], axis=0)
    assert np.min(np.linalg.norm(scene.trajectory_xyz[:, :2] - centre, axis=1)) > 12.0


def test_slope_scene_has_bushes_on_a_slope():
    scene = generate_scene("slope", seed=1, length_m=60, scanner=ScannerConfig(angular_step_deg=1.0))
    whats = [o["what"] for o in scene.objects["obstacles"]]
    assert "garden slope" in whats and whats.count("bush") >= 5


def test_bad_arguments():
    with pytest.raises(InputError, match="Unknown scene type"):
        generate_scene("moon")
    with pytest.raises(InputError, match="out of range"):
        generate_scene("street", length_m=5)
