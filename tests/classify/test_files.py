"""Tests of core/classify/files.py: the classifier from a file to a file (classify_file, and
classify_cloud under it), also through the CLI, Processing and qgis_process: every point and
dimension kept, cancellation leaves no output, geographic CRS and far trajectories refused."""
import os

import laspy
import numpy as np
import pytest

from urban_ground.core import Cancelled, InputError
from urban_ground.core import classes as C
from urban_ground.core.classify import classify_file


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


def test_cancel_leaves_no_output(tmp_path, small_scene):
    _, paths = small_scene
    out = tmp_path / "classified.laz"

    def progress(fraction):
        if fraction > 0.4:
            raise Cancelled("test")

    with pytest.raises(Cancelled):
        classify_file(paths["scene"], out, trajectory=paths["trajectory"], progress=progress)
    assert os.listdir(tmp_path) == []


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


SHARED = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))),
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
