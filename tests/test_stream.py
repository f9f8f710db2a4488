"""Large files in strips (core/stream.py) and tasks on Dask (core/executor.py)."""
import os

import laspy
import numpy as np
import pytest

from urban_ground.core import classes as C
from urban_ground.core.classify import classify_file
from urban_ground.core.errors import Cancelled, InputError
from urban_ground.core.executor import run_tasks
from urban_ground.core.io.memory import memory_needed_mb
from urban_ground.core.stream import (
    DEFAULT_STRIP_M,
    StripSplit,
    classify_large,
    default_strip_m,
    split_strips,
    strip_edges,
    too_big_for_memory,
)


@pytest.fixture(scope="module")
def whole_path(small_scene, tmp_path_factory):
    """The small scene classified in one piece (the reference for the strips)."""
    _, paths = small_scene
    out = tmp_path_factory.mktemp("whole") / "whole.laz"
    classify_file(paths["scene"], out, trajectory=paths["trajectory"])
    return out


@pytest.fixture(scope="module")
def whole(whole_path):
    return laspy.read(whole_path)


@pytest.fixture(scope="module")
def strips(small_scene, tmp_path_factory):
    _, paths = small_scene
    out = tmp_path_factory.mktemp("strips") / "strips.laz"
    res = classify_large(paths["scene"], out, trajectory=paths["trajectory"], tile_m=10.0, overlap_m=3.0,
                         chunk_points=20_000)
    return res, laspy.read(out), out


def test_strips_keep_every_point_in_order_with_every_dimension(small_scene, whole, strips):
    _, paths = small_scene
    res, las, _ = strips
    src = laspy.read(paths["scene"])
    assert res.strips >= 3 and res.points == len(src.points) == len(las.points)
    assert set(res.seconds) == {"split", "classify", "stitch", "write"} and res.strip_m == 10.0
    # the same output layout as the whole-file writer, and the input's values in every field
    assert list(las.point_format.dimension_names) == list(whole.point_format.dimension_names)
    for name in src.point_format.dimension_names:
        if name in ("classification", "scan_angle_rank"):
            continue
        np.testing.assert_array_equal(np.asarray(las[name]), np.asarray(src[name]), err_msg=name)


def test_split_strips_gives_every_point_one_owner(small_scene, tmp_path):
    """split_strips: every point of the file is owned by one strip (its index >= 0 there);
    the other copies are buffer points within overlap_m of a border."""
    _, paths = small_scene
    split = split_strips(paths["scene"], str(tmp_path), 10.0, 3.0, chunk_points=20_000)
    assert isinstance(split, StripSplit) and split.edges == strip_edges(split.header, 10.0)
    assert len(split.paths) == len(split.index_paths) == len(split.numbers) >= 3
    assert split.numbers == sorted(split.numbers) and split.numbers[-1] < split.edges.count
    index = [np.fromfile(p, dtype=np.int64) for p in split.index_paths]
    owned = np.concatenate([idx[idx >= 0] for idx in index])
    np.testing.assert_array_equal(np.sort(owned), np.arange(split.n_points))
    u = np.asarray(laspy.read(paths["scene"]).xyz[:, split.edges.axis])
    for number, path, idx in zip(split.numbers, split.paths, index):
        with laspy.open(path) as reader:
            assert reader.header.point_count == len(idx)
        buffer = -idx[idx < 0] - 1
        lo = split.edges.origin + number * split.edges.width
        outside = np.minimum(np.abs(u[buffer] - lo), np.abs(u[buffer] - (lo + split.edges.width)))
        assert np.all(outside <= 3.0 + 1e-6)


def test_strips_classify_like_the_whole_file(whole, strips):
    res, las, _ = strips
    a, b = np.asarray(whole.classification), np.asarray(las.classification)
    assert (a == b).mean() > 0.97
    for code in (C.ROAD, C.SIDEWALK, C.CURB):  # each class keeps its size within a few per cent
        assert abs(int((b == code).sum()) - int((a == code).sum())) <= 0.05 * (a == code).sum() + 50
    # the road is one region across the strip borders, not one per strip
    region = np.asarray(las.region)
    assert res.regions_joined > 0
    road_regions, sizes = np.unique(region[(b == C.ROAD) & (region >= 0)], return_counts=True)
    assert sizes.max() > 0.9 * (b == C.ROAD).sum()


def test_dask_local_cluster_gives_the_serial_result(small_scene, strips, tmp_path):
    pytest.importorskip("distributed")
    _, paths = small_scene
    _, serial, _ = strips
    out = tmp_path / "dask.laz"
    classify_large(paths["scene"], out, trajectory=paths["trajectory"], tile_m=10.0, overlap_m=3.0,
                   chunk_points=20_000, scheduler="local")
    las = laspy.read(out)
    assert np.array_equal(np.asarray(las.classification), np.asarray(serial.classification))
    assert np.array_equal(np.asarray(las.region), np.asarray(serial.region))


def test_a_running_scheduler_given_by_address_gives_the_serial_result(small_scene, strips, tmp_path):
    distributed = pytest.importorskip("distributed")
    _, paths = small_scene
    _, serial, _ = strips
    out = tmp_path / "remote.laz"
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        classify_large(paths["scene"], out, trajectory=paths["trajectory"], tile_m=10.0, overlap_m=3.0,
                       chunk_points=20_000, scheduler=cluster.scheduler_address)
    las = laspy.read(out)
    assert np.array_equal(np.asarray(las.classification), np.asarray(serial.classification))


def test_cancel_while_splitting_or_classifying_leaves_nothing(small_scene, tmp_path):
    _, paths = small_scene
    for at in (0.05, 0.5):
        def progress(f, at=at):
            if f >= at:
                raise Cancelled("cancelled")

        with pytest.raises(Cancelled):
            classify_large(paths["scene"], tmp_path / "c.laz", trajectory=paths["trajectory"], tile_m=10.0,
                           overlap_m=3.0, chunk_points=20_000, progress=progress)
        assert os.listdir(tmp_path) == []  # no output, no partial file, no strips


def test_bad_strip_parameters_are_refused(small_scene, tmp_path):
    _, paths = small_scene
    with pytest.raises(InputError, match="tile_m"):
        classify_large(paths["scene"], tmp_path / "x.laz", tile_m=0)
    with pytest.raises(InputError, match="overlap_m"):
        classify_large(paths["scene"], tmp_path / "x.laz", tile_m=10, overlap_m=6)
    assert os.listdir(tmp_path) == []


def test_serial_tasks_report_progress_inside_each_task():
    seen = []

    def task(x, progress=None):
        progress(0.5)
        return x * 2

    assert run_tasks(task, [(1,), (2,)], progress=seen.append, task_progress=True) == [2, 4]
    assert seen == [0.25, 0.5, 0.75, 1.0]


def test_unreachable_scheduler_is_a_clear_error():
    pytest.importorskip("distributed")
    with pytest.raises(InputError, match="Dask scheduler"):
        run_tasks(abs, [(1,)], scheduler="tcp://127.0.0.1:1")


def test_cli_classify_in_strips(small_scene, tmp_path, cli):
    _, paths = small_scene
    out = tmp_path / "cli.laz"
    result = cli("classify", paths["scene"], "--trajectory", paths["trajectory"], "--output", out,
                 "--tile-m", "10", "--overlap-m", "3")
    assert result.returncode == 0, result.stderr
    assert "strips" in result.stdout and os.path.isfile(out)
    bad = cli("classify", paths["scene"], "--output", tmp_path / "b.laz", "--tile-m", "-1")
    assert bad.returncode == 2 and "tile_m" in bad.stderr and "Traceback" not in bad.stderr


def test_qgis_process_classify_in_strips(small_scene, whole, tmp_path, qgis_process):
    _, paths = small_scene
    out = tmp_path / "qp.laz"
    result = qgis_process("run", "urbanground:classify", f"--INPUT={paths['scene']}",
                          f"--TRAJECTORY_CSV={paths['trajectory']}", "--STRIP_WIDTH=12", f"--OUTPUT={out}")
    assert result.returncode == 0, result.stdout + result.stderr
    assert "strips" in result.stdout
    las = laspy.read(out)
    assert len(las.points) == len(whole.points)
    assert (np.asarray(las.classification) == np.asarray(whole.classification)).mean() > 0.97
    local = qgis_process("run", "urbanground:classify", f"--INPUT={paths['scene']}", "--SCHEDULER=local",
                         f"--OUTPUT={tmp_path / 'l.laz'}")
    assert local.returncode != 0 and "running Dask scheduler" in local.stdout + local.stderr
    assert "Traceback" not in local.stdout + local.stderr
    assert not os.path.exists(tmp_path / "l.laz")


def test_a_file_too_big_for_memory_is_classified_in_strips(small_scene, tmp_path, cli, monkeypatch):

    _, paths = small_scene
    n = laspy.open(paths["scene"]).header.point_count
    monkeypatch.setenv("URBAN_GROUND_MEMORY_MB", str(memory_needed_mb(n) * 10))
    assert too_big_for_memory(paths["scene"]) is None
    monkeypatch.setenv("URBAN_GROUND_MEMORY_MB", str(memory_needed_mb(n) / 2))
    assert "needs about" in too_big_for_memory(paths["scene"])
    out = tmp_path / "guarded.laz"
    result = cli("classify", paths["scene"], "--trajectory", paths["trajectory"], "--output", out)
    assert result.returncode == 0, result.stderr
    # the scene is shorter than one strip, and half the memory it needs is available: the
    # strips narrow until one fits (or reach the narrowest), and the note says how wide
    width = default_strip_m(paths["scene"], 5.0)
    assert width < 120
    assert f"{width:g} m strips" in result.stderr and "strips" in result.stdout
    assert len(laspy.read(out).points) == n


@pytest.mark.parametrize("memory_mb, width_m", [(400, 120.0), (270, 30.0), (100, 15.0)])
def test_default_strip_width_narrows_for_a_dense_scan(tmp_path, monkeypatch, memory_mb, width_m):
    """120 m strips unless a strip of the file's mean density would not fit in the memory
    available; then halved, down to 15 m. 200 000 points over 1 km: a 120 m strip with its
    2 x 5 m of context holds 26 000 points, about 235 MB by io.memory.memory_needed_mb."""

    rng = np.random.default_rng(2)
    header = laspy.LasHeader(point_format=3, version="1.2")
    header.scales, header.offsets = [0.001] * 3, [0.0] * 3
    las = laspy.LasData(header)
    las.x, las.y, las.z = rng.uniform(0, 1000, 200_000), rng.uniform(0, 20, 200_000), np.zeros(200_000)
    path = tmp_path / "long.las"
    las.write(path)
    assert DEFAULT_STRIP_M == 120.0 and 230 < memory_needed_mb(26_000) < 240
    monkeypatch.setenv("URBAN_GROUND_MEMORY_MB", str(memory_mb))
    assert default_strip_m(path, overlap_m=5.0) == width_m


def test_layers_extracted_in_strips_are_the_layers_of_one_piece(whole_path):
    """Curbs, sidewalks and roads cut at the strip borders are joined again (not one
    feature per strip), stairs and ramps are kept once, barriers derived from the whole."""
    from collections import Counter

    from urban_ground.core.features import extract_cloud_file
    from urban_ground.core.features.strips import extract_large

    whole = extract_cloud_file(whole_path)
    one, crs = whole.layers, whole.crs_wkt
    cut = extract_large(whole_path, tile_m=8.0, overlap_m=3.9)
    strips, crs_strips, n_strips = cut.layers, cut.crs_wkt, cut.strips
    assert n_strips >= 3 and crs_strips == crs
    for name in ("stairs", "steps", "ramps", "roads"):
        assert len(strips[name]) == len(one[name]), name
    assert len(one["curbs"]) and len(one["sidewalks"])
    # joined across the borders: about as many features as in one piece, not n_strips times
    assert len(strips["curbs"]) <= len(one["curbs"]) + 2
    assert len(strips["sidewalks"]) <= len(one["sidewalks"]) + 1
    length = [sum(r["length_m"] for r in layer["curbs"]) for layer in (one, strips)]
    assert abs(length[1] - length[0]) <= 0.03 * length[0]
    for name in ("sidewalks", "roads"):
        area = [sum(r["area_m2"] for r in layer[name]) for layer in (one, strips)]
        assert abs(area[1] - area[0]) <= 0.02 * area[0], name
        assert all(r["geometry"].is_valid and r["geometry"].geom_type == "Polygon" for r in strips[name])
    assert all(r["geometry"].geom_type == "LineString" for r in strips["curbs"])
    widths = [sorted(r["min_width_m"] for r in layer["sidewalks"]) for layer in (one, strips)]
    assert min(widths[1]) == pytest.approx(min(widths[0]), abs=0.1)
    reasons = [Counter(r["reason"] for r in layer["barriers"]) for layer in (one, strips)]
    assert set(reasons[1]) == set(reasons[0])
    # the records are in the CRS frame, like extract_cloud_file's
    xy = np.array([r["geometry"].centroid.coords[0] for r in strips["curbs"]])
    xy_one = np.array([r["geometry"].centroid.coords[0] for r in one["curbs"]])
    assert np.abs(xy.mean(axis=0) - xy_one.mean(axis=0)).max() < 5.0
