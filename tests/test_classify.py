"""Tests of the whole classifier, core/classify's public entry points (classify_points,
classify_file; the pipeline in core/classify/pipeline.py under issue 27): constructed scenes
with known answers, generated scenes with F1 floors, the CLI and Processing end to end,
cancellation, bad input. Each step's own tests are in tests/classify/test_<module>.py."""
import os

import laspy
import numpy as np
import pytest

from urban_ground.core import Cancelled, InputError
from urban_ground.core import classes as C
from urban_ground.core.classify import ClassifierParams, classify_file, classify_points
from urban_ground.core.metrics import evaluate


def _grid(rng, x0, x1, y0, y1, step, z):
    x, y = np.meshgrid(np.arange(x0, x1, step), np.arange(y0, y1, step), indexing="ij")
    x, y = x.ravel(), y.ravel()
    return np.column_stack([x, y, z(x, y) + rng.normal(0, 0.003, len(x))])


def _vgrid(rng, x0, x1, y, z0, z1, step):
    x, z = np.meshgrid(np.arange(x0, x1, step), np.arange(z0, z1, step), indexing="ij")
    x, z = x.ravel(), z.ravel()
    return np.column_stack([x, y + rng.normal(0, 0.003, len(x)), z])


def staircase_scene(rng, n_steps=3, riser=0.16, tread=0.32, curb=0.12, step=0.03):
    """A road, a 12 cm curb, a 4 m sidewalk and a 2 m wide staircase climbing away from
    the road to a porch, sampled on a regular grid with noise from *rng*; returns xyz,
    truth, trajectory."""
    parts = [(_grid(rng, 0, 20, -4, 0, step, lambda x, y: 0.02 * (y + 4) * 0 + 0 * x), C.ROAD),
             (_vgrid(rng, 0, 20, 0.0, 0.005, curb, step / 2), C.CURB),
             (_grid(rng, 0, 20, 0.02, 4.0, step, lambda x, y: curb + 0 * x), C.SIDEWALK)]
    y0 = 4.0
    for k in range(n_steps):
        z_top = curb + riser * (k + 1)
        parts.append((_vgrid(rng, 8, 10, y0 + k * tread, curb + riser * k + 0.005, z_top, step / 2), C.RISER))
        depth = tread if k < n_steps - 1 else 1.5
        parts.append((_grid(rng, 8, 10, y0 + k * tread + 0.01, y0 + k * tread + depth, step,
                            lambda x, y, z=z_top: z + 0 * x), C.TREAD))
    back = y0 + (n_steps - 1) * tread + 1.5
    for x0, x1 in ((0, 8), (10, 20)):   # facade beside the stair, and behind the porch
        parts.append((_vgrid(rng, x0, x1, 4.0, curb, 4.0, 0.05), C.OTHER))
    parts.append((_vgrid(rng, 8, 10, back, curb + riser * n_steps, 4.0, 0.05), C.OTHER))
    xyz = np.concatenate([p for p, _ in parts])
    truth = np.concatenate([np.full(len(p), c, dtype=np.uint8) for p, c in parts])
    traj = np.column_stack([np.linspace(0, 20, 21), np.full(21, -2.0), np.full(21, 2.3)])
    return xyz, truth, traj


def test_a_constructed_staircase_is_found():
    xyz, truth, traj = staircase_scene(np.random.default_rng(7))
    res = classify_points(xyz, traj, ClassifierParams())
    scores = evaluate(res.classification, truth).by_name()
    for name, floor in (("road", 99), ("sidewalk", 95), ("curb", 80), ("tread", 85), ("riser", 80)):
        assert scores[name].f1 >= floor, (name, scores[name].f1)


def test_pipeline_on_a_generated_street(small_scene):
    from urban_ground.core.io import read_cloud, read_trajectory_csv

    scene, paths = small_scene
    cloud = read_cloud(paths["scene"])
    traj = read_trajectory_csv(paths["trajectory"]).local(cloud.origin)
    res = classify_points(cloud.xyz, traj)
    scores = evaluate(res.classification, scene.truth).by_name()
    # floors a few points under what this scene gives today (a regression guard)
    for name, floor in (("road", 97.0), ("sidewalk", 84.0), ("curb", 62.0)):
        assert scores[name].f1 >= floor, (name, scores[name].f1)
    assert len(res.region) == len(cloud.xyz) and res.region.max() > 10


def test_geometry_only_skips_topology(small_scene):
    from urban_ground.core.io import read_cloud, read_trajectory_csv

    scene, paths = small_scene
    cloud = read_cloud(paths["scene"])
    traj = read_trajectory_csv(paths["trajectory"]).local(cloud.origin)
    res = classify_points(cloud.xyz, traj, ClassifierParams(topology=False))
    assert any("geometry only" in m for m in res.messages)


def test_classify_file_keeps_every_point_and_dimension(tmp_path, small_scene):
    scene, paths = small_scene
    out = tmp_path / "classified.laz"
    classify_file(paths["scene"], out, trajectory=paths["trajectory"])
    src, dst = laspy.read(paths["scene"]), laspy.read(out)
    assert len(dst.points) == len(src.points)
    for name in src.point_format.dimension_names:
        if name in ("classification", "scan_angle_rank"):
            continue
        np.testing.assert_array_equal(np.asarray(dst[name]), np.asarray(src[name]), err_msg=name)
    assert set(np.unique(dst.classification)) <= {1, 11, 64, 65, 66, 67, 68}
    assert "region" in dst.point_format.extra_dimension_names


def test_without_trajectory_says_what_it_assumed(small_scene):
    from urban_ground.core.io import read_cloud

    scene, paths = small_scene
    cloud = read_cloud(paths["scene"])
    res = classify_points(cloud.xyz, None)
    assert any("no trajectory" in m for m in res.messages)
    assert evaluate(res.classification, scene.truth).by_name()["road"].f1 > 90


def test_cancel_leaves_no_output(tmp_path, small_scene):
    _, paths = small_scene
    out = tmp_path / "classified.laz"

    def progress(fraction):
        if fraction > 0.4:
            raise Cancelled("test")

    with pytest.raises(Cancelled):
        classify_file(paths["scene"], out, trajectory=paths["trajectory"], progress=progress)
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("case", ["line", "nan", "tiny"])
def test_bad_clouds(case, rng):
    n = 2000
    if case == "line":
        xyz = np.column_stack([np.linspace(0, 10, n), np.zeros(n), np.zeros(n)])
    elif case == "nan":
        xyz = rng.uniform(0, 10, (n, 3))
        xyz[5] = np.nan
    else:
        xyz = rng.uniform(0, 10, (50, 3))
    with pytest.raises(InputError) as err:
        classify_points(xyz)
    assert {"line": "on one line", "nan": "NaN", "tiny": "at least 100"}[case] in str(err.value)


def test_geographic_crs_and_far_trajectory(tmp_path, las_file, small_scene):
    las_file(tmp_path / "deg.las", point_format=1, n=500, crs_epsg=4326, offset=(8.0, 50.0, 100.0))
    with pytest.raises(InputError, match="geographic CRS"):
        classify_file(tmp_path / "deg.las", tmp_path / "out.laz")
    _, paths = small_scene
    (tmp_path / "far.csv").write_text("time,x,y,z\n0,100000,200000,10\n1,100010,200000,10\n")
    with pytest.raises(InputError, match="outside the cloud"):
        classify_file(paths["scene"], tmp_path / "out.laz", trajectory=tmp_path / "far.csv")
    assert not (tmp_path / "out.laz").exists()


def test_cli_classify_and_evaluate(tmp_path, cli, small_scene):
    _, paths = small_scene
    out = tmp_path / "c.laz"
    res = cli("classify", paths["scene"], "--trajectory", paths["trajectory"], "--output", out)
    assert res.returncode == 0, res.stderr
    assert "Classified" in res.stdout and out.is_file()
    res = cli("evaluate", out, "--reference", paths["truth"])
    assert res.returncode == 0, res.stderr
    assert "sidewalk" in res.stdout and "reference \\ predicted" in res.stdout
    res = cli("classify", paths["scene"], "--output", paths["scene"])
    assert res.returncode == 2 and "is the input file" in res.stderr and "Traceback" not in res.stderr
    (tmp_path / "bad.json").write_text('{"k_normals": 1}')
    res = cli("classify", paths["scene"], "--output", tmp_path / "x.laz", "--config", tmp_path / "bad.json")
    assert res.returncode == 2 and "k_normals" in res.stderr
    res = cli("evaluate", out, "--reference", paths["truth"], "--reference-field", "nope")
    assert res.returncode == 2 and "no dimension 'nope'" in res.stderr


def test_processing_classify_with_a_trajectory_layer_then_evaluate(qgis_app, tmp_path, small_scene):
    import processing
    from qgis.core import QgsFeature, QgsGeometry, QgsLineString, QgsPoint, QgsVectorLayer

    from urban_ground.core.io import read_trajectory_csv

    _, paths = small_scene
    traj = read_trajectory_csv(paths["trajectory"])
    layer = QgsVectorLayer("LineStringZ?crs=EPSG:25829", "trajectory", "memory")
    f = QgsFeature()
    f.setGeometry(QgsGeometry(QgsLineString([QgsPoint(*map(float, p)) for p in traj.xyz])))
    layer.dataProvider().addFeatures([f])
    out = tmp_path / "c.laz"
    result = processing.run("urbanground:classify", {"INPUT": paths["scene"], "TRAJECTORY_LAYER": layer,
                                                     "OUTPUT": str(out)})
    assert os.path.isfile(result["OUTPUT"])
    ev = processing.run("urbanground:evaluate", {"PREDICTION": result["OUTPUT"], "REFERENCE": paths["truth"],
                                                 "OUTPUT_TABLE": str(tmp_path / "scores.csv"),
                                                 "OUTPUT_HTML": str(tmp_path / "scores.html")})
    with open(ev["OUTPUT_HTML"]) as fh:
        assert "<table>" in fh.read()
    with open(tmp_path / "scores.csv") as fh:
        assert "sidewalk" in fh.read()
    del layer


def test_processing_cancel_leaves_no_output(qgis_app, tmp_path, small_scene):
    import processing
    from qgis.core import QgsProcessingException, QgsProcessingFeedback

    class CancelAt(QgsProcessingFeedback):
        def __init__(self):
            super().__init__()
            self.progressChanged.connect(lambda p: self.cancel() if p > 30 else None)

    _, paths = small_scene
    out = tmp_path / "c.laz"
    with pytest.raises(QgsProcessingException, match="Cancelled"):
        processing.run("urbanground:classify", {"INPUT": paths["scene"], "TRAJECTORY_CSV": paths["trajectory"],
                                                "OUTPUT": str(out)}, feedback=CancelAt())
    assert os.listdir(tmp_path) == []


SHARED = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                      "shared", "data", "real", "lille", "lille_street_small.laz")


@pytest.mark.realdata
@pytest.mark.skipif(not os.path.exists(SHARED), reason="../shared/data is not present")
def test_qgis_process_classifies_a_real_scan(tmp_path, qgis_process):
    out = tmp_path / "lille.laz"
    res = qgis_process("run", "urbanground:classify", f"--INPUT={SHARED}", f"--OUTPUT={out}")
    assert res.returncode == 0, res.stdout + res.stderr
    las = laspy.read(out)
    assert len(las.points) == 170610
    counts = np.bincount(np.asarray(las.classification), minlength=70)
    assert counts[C.ROAD] > 0.2 * len(las.points)
    assert "no trajectory" in res.stdout + res.stderr


def test_processing_switch_reaches_the_classifier(qgis_app, tmp_path, small_scene):
    """An advanced switch of urbanground:classify (TREE_PITS) changes the classes: the
    small scene's tree grates are other with it and sidewalk without it."""
    import processing

    _, paths = small_scene
    counts = {}
    for on in (True, False):
        out = tmp_path / f"c_{on}.laz"
        processing.run("urbanground:classify", {"INPUT": paths["scene"], "TRAJECTORY_CSV": paths["trajectory"],
                                                "TREE_PITS": on, "OUTPUT": str(out)})
        cls = np.asarray(laspy.read(str(out)).classification)
        counts[on] = {code: int((cls == code).sum()) for code in (1, 64)}
    assert counts[True][1] - counts[False][1] > 100
    assert counts[False][64] - counts[True][64] == counts[True][1] - counts[False][1]
