"""Tests of core/io/las.py: LAS/LAZ in and out (read_cloud, write_classified, iter_chunks):
every point, order and dimension survives, in the file's local frame, with its CRS; clear errors
for missing, empty, foreign, truncated and pointless files."""
import os

import laspy
import numpy as np
import pytest

from urban_ground.core import InputError
from urban_ground.core.io import OUTPUT_POINT_FORMAT, read_cloud, write_classified
from urban_ground.core.io.las import ORIGINAL_CLASS_DIMENSION, REGION_DIMENSION


def _assert_same_points(src, out):
    """Every input dimension of *src* holds the same values in *out*, point by point."""
    assert len(out.points) == len(src.points)
    out_dims = set(out.point_format.dimension_names)
    for name in src.point_format.dimension_names:
        if name == "classification":
            continue
        if name == "scan_angle_rank":
            np.testing.assert_allclose(np.asarray(out.scan_angle) * 0.006, np.asarray(src.scan_angle_rank), atol=0.003)
            continue
        assert name in out_dims, f"dimension {name} lost"
        np.testing.assert_array_equal(np.asarray(out[name]), np.asarray(src[name]), err_msg=name)
    if np.any(np.asarray(src.classification) != 0):
        np.testing.assert_array_equal(np.asarray(out[ORIGINAL_CLASS_DIMENSION]), np.asarray(src.classification))


@pytest.mark.parametrize("point_format,suffix", [(0, ".las"), (1, ".las"), (2, ".las"), (3, ".las"), (4, ".las"),
                                                 (5, ".las"), (6, ".las"), (9, ".las"),
                                                 (7, ".las"), (8, ".las"), (10, ".las"), (1, ".laz"),
                                                 (3, ".laz"), (6, ".laz"), (7, ".laz")])
def test_round_trip_keeps_every_point_and_dimension(tmp_path, las_file, point_format, suffix):
    src_path = tmp_path / f"in{suffix}"
    src = las_file(src_path, point_format=point_format, n=2000)
    before = src_path.read_bytes()
    cloud = read_cloud(src_path)
    assert cloud.n_points == 2000 and cloud.point_format == point_format
    rng = np.random.default_rng(1)
    classes = rng.choice([1, 11, 64, 65, 66, 67, 68], 2000).astype(np.uint8)
    region = rng.integers(-1, 500, 2000).astype(np.int32)
    out_path = tmp_path / f"out{suffix}"
    write_classified(out_path, cloud, classes, region)
    out = laspy.read(out_path)
    assert out.header.version.minor == 4
    assert out.point_format.id == OUTPUT_POINT_FORMAT[point_format]
    _assert_same_points(src, out)
    np.testing.assert_array_equal(np.asarray(out.classification), classes)  # codes > 31 survive
    np.testing.assert_array_equal(np.asarray(out[REGION_DIMENSION]), region)
    assert src_path.read_bytes() == before, "input was modified"
    assert not [p for p in os.listdir(tmp_path) if ".partial" in p], "temporary file left behind"


def test_local_coordinates_keep_millimetres_at_utm_offsets(tmp_path, las_file):
    src = las_file(tmp_path / "utm.las", point_format=1, n=500, offset=(5.3e5, 4.7e6, 250.0))
    cloud = read_cloud(tmp_path / "utm.las")
    assert np.all(np.abs(cloud.xyz) < 1000), "local frame must be near the origin"
    np.testing.assert_allclose(cloud.absolute_xyz()[:, 0], np.asarray(src.x), atol=1e-6)
    np.testing.assert_allclose(cloud.absolute_xyz()[:, 1], np.asarray(src.y), atol=1e-6)
    # differences between neighbours are exact to the file's 1 mm resolution in the local frame
    d_local = np.diff(cloud.xyz[:, 0])
    d_file = np.diff(np.asarray(src.X)) * 0.001
    np.testing.assert_allclose(d_local, d_file, atol=1e-9)


def test_a_part_of_a_file_read_in_the_files_frame_has_the_same_coordinates_to_the_bit(tmp_path, las_file):
    """A strip of a big file (core/stream.py) is read in the file's local frame: its points
    have the very same float64 coordinates as in the whole file, not ones off by a whole
    metre's rounding."""
    src = las_file(tmp_path / "whole.las", point_format=1, n=3000, offset=(5.3e5, 4.7e6, 250.0))
    whole = read_cloud(tmp_path / "whole.las")
    part = laspy.LasData(laspy.LasHeader(point_format=src.header.point_format, version=src.header.version))
    part.header.offsets, part.header.scales = src.header.offsets, src.header.scales
    east = np.asarray(src.x) > np.median(np.asarray(src.x))
    part.points = src.points[east].copy()
    part.write(tmp_path / "part.las")
    own = read_cloud(tmp_path / "part.las")
    assert not np.array_equal(own.origin, whole.origin)  # its own minimum is elsewhere
    framed = read_cloud(tmp_path / "part.las", origin=whole.origin)
    np.testing.assert_array_equal(framed.origin, whole.origin)
    assert np.array_equal(framed.xyz, whole.xyz[east])


@pytest.mark.parametrize("point_format,epsg", [(1, 25829), (6, 28992)])
def test_crs_is_read_and_written(tmp_path, las_file, point_format, epsg):
    import pyproj

    las_file(tmp_path / "crs.las", point_format=point_format, n=50, crs_epsg=epsg)
    cloud = read_cloud(tmp_path / "crs.las")
    assert cloud.crs_wkt is not None
    assert pyproj.CRS.from_wkt(cloud.crs_wkt).to_epsg() == epsg
    write_classified(tmp_path / "crs_out.laz", cloud, np.ones(50, np.uint8), np.zeros(50, np.int32))
    out = laspy.read(tmp_path / "crs_out.laz")
    assert out.header.parse_crs().to_epsg() == epsg


def test_no_crs_gives_none(tmp_path, las_file):
    las_file(tmp_path / "nocrs.las", point_format=0, n=10)
    assert read_cloud(tmp_path / "nocrs.las").crs_wkt is None


def test_rewriting_a_classified_file_keeps_its_original_classification(tmp_path, las_file):
    las_file(tmp_path / "a.las", point_format=1, n=100)
    first = read_cloud(tmp_path / "a.las")
    original = np.asarray(first.las.classification).copy()
    write_classified(tmp_path / "b.laz", first, np.full(100, 64, np.uint8), np.arange(100, dtype=np.int32))
    second = read_cloud(tmp_path / "b.laz")
    write_classified(tmp_path / "c.laz", second, np.full(100, 11, np.uint8), np.zeros(100, np.int32))
    out = laspy.read(tmp_path / "c.laz")
    np.testing.assert_array_equal(np.asarray(out[ORIGINAL_CLASS_DIMENSION]), original)
    assert list(out.point_format.extra_dimension_names).count(REGION_DIMENSION) == 1


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="does not exist"):
        read_cloud(tmp_path / "nope.laz")


def test_empty_file(tmp_path):
    (tmp_path / "empty.las").write_bytes(b"")
    with pytest.raises(InputError, match="empty file"):
        read_cloud(tmp_path / "empty.las")


def test_text_file_renamed_las(tmp_path):
    (tmp_path / "notes.las").write_text("x,y,z\n1,2,3\n")
    with pytest.raises(InputError, match="not a readable LAS/LAZ file"):
        read_cloud(tmp_path / "notes.las")


def test_truncated_laz(tmp_path, las_file):
    las_file(tmp_path / "full.laz", point_format=3, n=20000)
    data = (tmp_path / "full.laz").read_bytes()
    (tmp_path / "cut.laz").write_bytes(data[: len(data) // 2])
    with pytest.raises(InputError, match="damaged or truncated LAZ"):
        read_cloud(tmp_path / "cut.laz")


def test_truncated_las(tmp_path, las_file):
    las_file(tmp_path / "full.las", point_format=1, n=2000)
    data = (tmp_path / "full.las").read_bytes()
    (tmp_path / "cut.las").write_bytes(data[: len(data) - 5000])
    with pytest.raises(InputError, match="truncated"):
        read_cloud(tmp_path / "cut.las")


def test_zero_points(tmp_path):
    header = laspy.LasHeader(point_format=1, version="1.2")
    laspy.LasData(header).write(tmp_path / "zero.las")
    with pytest.raises(InputError, match="no points"):
        read_cloud(tmp_path / "zero.las")


def test_chunks_cover_the_file_in_order(tmp_path, las_file):
    from urban_ground.core.io import iter_chunks

    src = las_file(tmp_path / "a.laz", point_format=6, n=2500)
    starts, xs = [], []
    for start, points in iter_chunks(tmp_path / "a.laz", chunk_points=1000):
        starts.append(start)
        xs.append(np.asarray(points.X))
    assert starts == [0, 1000, 2000]
    np.testing.assert_array_equal(np.concatenate(xs), np.asarray(src.X))
