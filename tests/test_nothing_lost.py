"""Issue 7 item 6, "Nothing lost": the classified output holds exactly the input's points, in
input order, with every dimension of the input (extra bytes included).

Every check compares the output with the *input file read again with laspy*, field by field,
as raw stored values (floats bit for bit, so NaN payloads count too). The only differences
allowed are the documented ones (core/io/las.py, ``write_classified`` and
``ClassifiedLayout``):

- the output is LAS 1.4 in point format 6-10 (0, 1 -> 6; 2, 3 -> 7; 4 -> 9; 5 -> 10; 6-10 kept);
- ``scan_angle_rank`` (whole degrees, formats 0-5) becomes ``scan_angle`` in 0.006 degree
  steps: ``scan_angle == round(scan_angle_rank / 0.006)``;
- ``classification`` holds Urban Ground's classes; the input's own classification, when any
  point has one, is kept in the extra dimension ``original_classification``;
- the extra dimension ``region`` (int32) is appended;
- fields that the input format lacks (``overlap``, ``scanner_channel``, and ``gps_time`` or
  ``nir`` when absent) are zero.

Losses found while writing these tests were fixed and are kept as regression tests at the end
of the file; one in lazrs (the LAZ codec) remains, as a strict xfail that fails once fixed.
An input extra dimension named like a standard field of the output format is kept as
``<name>_extra``.
"""
import glob
import os
import tempfile
from pathlib import Path

import laspy
import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from urban_ground.core.classify import classify_file
from urban_ground.core.io import read_cloud
from urban_ground.core.io.las import write_classified
from urban_ground.core.stream import classify_large
from urban_ground.core.synthetic import ScannerConfig, generate_scene, write_scene
from urban_ground.core.synthetic.scenes import SCENE_KINDS

# The documented output layout, written out here rather than imported, so that a change in
# core/io/las.py shows up as a failing test.
OUTPUT_FORMAT = {0: 6, 1: 6, 2: 7, 3: 7, 4: 9, 5: 10, 6: 6, 7: 7, 8: 8, 9: 9, 10: 10}
SCAN_ANGLE_STEP_DEG = 0.006
REGION = "region"
ORIGINAL = "original_classification"
OUR_CLASSES = np.array([1, 11, 64, 65, 66, 67, 68], dtype=np.uint8)
#: LAS versions that may hold each point format (LAS 1.1-1.4)
VERSIONS = {f: [v for v, fmts in (("1.1", (0, 1)), ("1.2", range(4)), ("1.3", range(6)), ("1.4", range(11)))
                if f in fmts] for f in range(11)}

SHARED = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                      "shared", "data", "real")
REAL_FILES = sorted(glob.glob(os.path.join(SHARED, "*", "*.laz")))

# Extra dimension names the property test must not draw: the standard dimensions (and laspy's
# packed fields) of every point format, and the two dimensions Urban Ground adds. Collisions
# are covered by test_extra_dimension_named_like_a_format_6_field_is_kept_renamed.
_RESERVED = {name.lower() for f in range(11) for name in laspy.PointFormat(f).dimension_names}
_RESERVED |= {name.lower() for f in range(11) for name in laspy.PointFormat(f).dtype().names}
_RESERVED |= {"x", "y", "z", REGION, ORIGINAL, "extrabytes"}


# --------------------------------------------------------------------------------------------
# the comparison


def _bits(a):
    """A stored field as integers (floats by their bit pattern: NaN == NaN, -0.0 != 0.0)."""
    a = np.ascontiguousarray(a)
    return a.view(f"u{a.dtype.itemsize}") if a.dtype.kind == "f" else a


def _same_field(name, expected, got):
    expected, got = np.asarray(expected), np.asarray(got)
    assert got.shape == expected.shape, f"{name}: shape {got.shape}, input {expected.shape}"
    bad = np.flatnonzero(np.any((_bits(expected) != _bits(got)).reshape(len(expected), -1), axis=1))
    assert len(bad) == 0, (f"{name}: {len(bad)} of {len(expected)} points changed, first at index {bad[0]}: "
                           f"input {expected[bad[0]]!r}, output {got[bad[0]]!r}")


#: records laspy rebuilds (extra bytes description, LAZ parameters) and the CRS records, which
#: the writer replaces by one WKT record (compared as a CRS below)
_REBUILT = {("LASF_Spec", 4), ("laszip encoded", 22204)}
_CRS_RECORDS = {("LASF_Projection", i) for i in (2111, 2112, 34735, 34736, 34737)}


def _records(vlrs, skip=()):
    return [(v.user_id, v.record_id, v.record_data_bytes()) for v in (vlrs or [])
            if (v.user_id, v.record_id) not in skip]


def _same_records(src, out):
    """The input's VLRs and EVLRs are in the output, and its CRS, if any."""
    got = _records(out.header.vlrs)
    for record in _records(src.header.vlrs, _REBUILT | _CRS_RECORDS):
        assert record in got, f"VLR {record[:2]} lost"
    assert _records(getattr(out, "evlrs", None)) == _records(getattr(src, "evlrs", None)), "EVLRs differ"
    src_crs = src.header.parse_crs()
    if src_crs is not None:
        out_crs = out.header.parse_crs()
        assert out_crs is not None, "CRS lost"
        assert out_crs.to_epsg() == src_crs.to_epsg() and out_crs.equals(src_crs, ignore_axis_order=True)


def _same_header(src, out):
    """Point count, LAS 1.4, the documented point format, the input's scales and offsets."""
    n = len(src.points)
    assert len(out.points) == n, f"{len(out.points)} points written, the input has {n}"
    assert out.header.point_count == n
    assert (out.header.version.major, out.header.version.minor) == (1, 4)
    src_fmt, out_fmt = src.point_format.id, out.point_format.id
    assert out_fmt == OUTPUT_FORMAT[src_fmt], f"point format {src_fmt} became {out_fmt}"
    np.testing.assert_array_equal(out.header.scales, src.header.scales)
    np.testing.assert_array_equal(out.header.offsets, src.header.offsets)


def _same_dimensions(src, out):
    """The coordinates and every input dimension but the classification, as stored
    (``scan_angle_rank`` as its ``scan_angle``)."""
    sa, oa = src.points.array, out.points.array
    out_dims = list(out.point_format.dimension_names)
    # coordinates: the stored integers, and the scaled coordinates (same scales and offsets)
    for axis in "XYZ":
        _same_field(axis, sa[axis], oa[axis])
    for axis in "xyz":
        np.testing.assert_array_equal(np.asarray(out[axis]), np.asarray(src[axis]), err_msg=axis)
    for name in src.point_format.dimension_names:
        if name in "XYZ" or name == "classification":
            continue  # the classification: _same_classes
        if name == "scan_angle_rank":
            rank = np.asarray(src.scan_angle_rank, dtype=np.float64)
            angle = np.asarray(out.scan_angle)
            np.testing.assert_array_equal(angle, np.round(rank / SCAN_ANGLE_STEP_DEG).astype(np.int16),
                                          err_msg="scan_angle_rank -> scan_angle")
            assert np.all(np.abs(angle * SCAN_ANGLE_STEP_DEG - rank) <= SCAN_ANGLE_STEP_DEG / 2 + 1e-9)
            continue
        assert name in out_dims, f"dimension {name!r} lost"
        if name in sa.dtype.names:  # a whole field (extra bytes: the raw stored values)
            assert oa.dtype[name] == sa.dtype[name], f"{name}: type {oa.dtype[name]}, input {sa.dtype[name]}"
            _same_field(name, sa[name], oa[name])
        else:  # a bit field (returns, flags, 5-bit classification...)
            _same_field(name, src[name], out[name])


def _same_extra_dimensions(src, out):
    """The extra dimensions: the input's with their names, types, scales, offsets and
    descriptions, then ours (``original_classification`` when the input has classes, ``region``)."""
    src_extra = {d.name: d for d in src.point_format.extra_dimensions}
    out_extra = {d.name: d for d in out.point_format.extra_dimensions}
    for name, d in src_extra.items():
        o = out_extra[name]
        assert (o.dtype, o.num_elements, o.description) == (d.dtype, d.num_elements, d.description), name
        for attr in ("scales", "offsets"):
            a, b = getattr(d, attr), getattr(o, attr)
            assert (a is None) == (b is None), f"{name}.{attr}: {b}, input {a}"
            if a is not None:
                np.testing.assert_array_equal(b, a, err_msg=f"{name}.{attr}")
    has_classes = bool(np.any(np.asarray(src.classification) != 0))
    expected_extra = list(src_extra) + ([ORIGINAL] if has_classes else []) + [REGION]
    assert list(out_extra) == expected_extra


def _same_classes(src, out, classes, region):
    """The classification is ours (*classes* when given), the input's is kept in
    ``original_classification``, ``region`` is int32 (*region* when given)."""
    oa = out.points.array
    src_classes = np.asarray(src.classification)
    got = np.asarray(out.classification)
    if classes is not None:
        np.testing.assert_array_equal(got, classes, err_msg="classification")
    else:
        assert set(np.unique(got).tolist()) <= set(OUR_CLASSES.tolist()), np.unique(got)
    if np.any(src_classes != 0):
        assert oa.dtype[ORIGINAL] == np.uint8
        np.testing.assert_array_equal(oa[ORIGINAL], src_classes, err_msg=ORIGINAL)
    assert oa.dtype[REGION] == np.int32
    if region is not None:
        np.testing.assert_array_equal(oa[REGION], region, err_msg=REGION)


def _lacking_is_zero(src, out):
    """What the input format lacks is zero in the output, not noise."""
    src_dims = list(src.point_format.dimension_names)
    out_extra = {d.name for d in out.point_format.extra_dimensions}
    for name in out.point_format.dimension_names:
        if name in src_dims or name in out_extra or name in ("classification",):
            continue
        if name == "scan_angle" and "scan_angle_rank" in src_dims:
            continue
        assert not np.any(np.asarray(out[name])), f"{name} (not in the input format) is not zero"


def assert_nothing_lost(src, out, classes=None, region=None):
    """*out* (the classified file, read with laspy) has every point and dimension of *src* (the
    input file, read with laspy) in the same order, with only the documented conversions.

    *classes* / *region*: what was given to the writer, when known; otherwise the classes are
    only checked to be Urban Ground codes.
    """
    _same_header(src, out)
    _same_dimensions(src, out)
    _same_extra_dimensions(src, out)
    _same_classes(src, out, classes, region)
    _same_records(src, out)
    _lacking_is_zero(src, out)


# --------------------------------------------------------------------------------------------
# random input files


def _fill_random(points, rng):
    """Random bytes in every field of *points*: every bit of every field (bit fields included) varies."""
    arr = points.array
    arr.view(np.uint8)[:] = rng.integers(0, 256, arr.nbytes, dtype=np.uint8)


@st.composite
def extra_dims(draw):
    """Up to 5 extra byte dimensions of random types (scalar or 2-3 element arrays), some scaled."""
    n_dims = draw(st.integers(0, 5))
    names = draw(st.lists(st.from_regex(r"[A-Za-z]([A-Za-z0-9_ ]{0,30}[A-Za-z0-9_])?", fullmatch=True)
                          .filter(lambda s: s.lower() not in _RESERVED),
                          min_size=n_dims, max_size=n_dims, unique_by=str.lower))
    params = []
    for name in names:
        base = draw(st.sampled_from(["u1", "i1", "u2", "i2", "u4", "i4", "u8", "i8", "f4", "f8"]))
        count = draw(st.sampled_from([1, 1, 1, 2, 3]))
        description = draw(st.text("abcdefghijklmnopqrstuvwxyz0123456789 ", max_size=31))
        scales = offsets = None
        if draw(st.booleans()):  # scaled, each element with its own scale and offset
            scales = [draw(st.sampled_from([1e-7, 0.001, 0.01, 0.25, 1.0, 10.0])) for _ in range(count)]
            offsets = [draw(st.sampled_from([0.0, -1234.5, 0.125, 1e7, -1e7])) for _ in range(count)]
        params.append(laspy.ExtraBytesParams(name=name, type=base if count == 1 else f"{count}{base}",
                                             description=description, scales=scales, offsets=offsets))
    return params


@st.composite
def las_inputs(draw):
    point_format = draw(st.integers(0, 10))
    return dict(
        point_format=point_format,
        version=draw(st.sampled_from(VERSIONS[point_format])),
        n=draw(st.one_of(st.integers(1, 3), st.integers(1, 3000))),
        extras=draw(extra_dims()),
        in_suffix=draw(st.sampled_from([".las", ".laz"])),
        out_suffix=draw(st.sampled_from([".las", ".laz"])),
        scales=[draw(st.sampled_from([0.001, 0.01, 0.0001, 0.00025, 1e-7, 0.5])) for _ in range(3)],
        offsets=[draw(st.one_of(st.sampled_from([0.0, 1e7, -1e7, 527000.0, 4677000.0]),
                                st.floats(-1e7, 1e7, allow_nan=False))) for _ in range(3)],
        unclassified=draw(st.booleans()),  # input classification all 0: no original_classification
        crs_epsg=draw(st.sampled_from([None, None, 25829, 28992, 32631])),
        vlr=draw(st.one_of(st.none(), st.tuples(st.from_regex(r"[A-Za-z][A-Za-z0-9_]{0,15}", fullmatch=True)
                                                .filter(lambda u: u not in ("LASF_Spec", "LASF_Projection")),
                                                st.integers(0, 65535), st.binary(max_size=200)))),
        seed=draw(st.integers(0, 2 ** 32 - 1)),
    )


def _write_random_las(path, point_format, version, n, extras, scales, offsets, rng, unclassified=False,
                      xyz_from=None, one_channel=None, crs_epsg=None, vlr=None, evlr=None):
    """Write a LAS/LAZ with random values in every field; return the stored record array.

    *xyz_from*: a LasData whose coordinates (raw integers, scales, offsets) are kept, so that a
    generated scene stays classifiable.
    """
    header = laspy.LasHeader(point_format=point_format, version=version)
    header.scales = np.asarray(xyz_from.header.scales if xyz_from is not None else scales, dtype=np.float64)
    header.offsets = np.asarray(xyz_from.header.offsets if xyz_from is not None else offsets, dtype=np.float64)
    for p in extras:
        header.add_extra_dim(p)
    if crs_epsg:
        import pyproj

        header.add_crs(pyproj.CRS.from_epsg(crs_epsg))
    if vlr:
        user_id, record_id, data = vlr
        header.vlrs.append(laspy.VLR(user_id=user_id, record_id=record_id, description="test record",
                                     record_data=data))
    las = laspy.LasData(header)
    las.points = laspy.ScaleAwarePointRecord.zeros(n, header=header)
    _fill_random(las.points, rng)
    if xyz_from is not None:
        for axis in "XYZ":
            las.points.array[axis] = np.asarray(xyz_from.points.array[axis])
    if unclassified:
        las.classification = np.zeros(n, dtype=np.uint8)
    if one_channel is None:
        one_channel = str(path).endswith(".laz")
    if point_format in (9, 10) and one_channel:
        # lazrs 0.8.2 garbles wave packets of formats 9/10 in LAZ when the scanner channel
        # changes (xfail at the end); then the channel is one random value per file
        las.scanner_channel = np.full(n, rng.integers(0, 4), dtype=np.uint8)
    if evlr:
        from laspy.vlrs.vlrlist import VLRList

        las.evlrs = VLRList([laspy.VLR(user_id=evlr[0], record_id=evlr[1], description="test extended record",
                                       record_data=evlr[2])])
    las.write(str(path), do_compress=str(path).endswith(".laz"))
    return las.points.array.copy()


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(case=las_inputs())
def test_property_every_point_format_and_extra_bytes_survive_write_classified(case):
    """Random point format, version, size, extra bytes, scales/offsets, compression, values."""
    rng = np.random.default_rng(case["seed"])
    n, fmt = case["n"], case["point_format"]
    event(f"point format {fmt}, LAS {case['version']}, {case['in_suffix']} -> {case['out_suffix']}")
    event(f"{len(case['extras'])} extra dimensions, {sum(p.scales is not None for p in case['extras'])} scaled")
    with tempfile.TemporaryDirectory() as tmp:
        src_path = os.path.join(tmp, "in" + case["in_suffix"])
        out_path = os.path.join(tmp, "out" + case["out_suffix"])
        written = _write_random_las(src_path, fmt, case["version"], n, case["extras"], case["scales"],
                                    case["offsets"], rng, unclassified=case["unclassified"],
                                    one_channel=".laz" in (case["in_suffix"], case["out_suffix"]),
                                    crs_epsg=case["crs_epsg"], vlr=case["vlr"])
        before = Path(src_path).read_bytes()
        src = laspy.read(src_path)
        # the generator itself: the input file holds what was drawn
        assert src.points.array.tobytes() == written.tobytes()

        cloud = read_cloud(src_path)
        classes = rng.choice(OUR_CLASSES, n)
        region = rng.integers(-1, 2 ** 31 - 1, n, dtype=np.int32)
        write_classified(out_path, cloud, classes, region)
        out = laspy.read(out_path)
        assert_nothing_lost(src, out, classes, region)
        assert Path(src_path).read_bytes() == before, "the input file was modified"


# --------------------------------------------------------------------------------------------
# the whole pipeline on generated scenes


@pytest.fixture(scope="module")
def scenes(tmp_path_factory):
    """Every scene kind, small (20 m, 2 degree pulses: 55-70 k points each), written to disk."""
    out = {}
    for kind in SCENE_KINDS:
        scene = generate_scene(kind, seed=2, length_m=20.0, scanner=ScannerConfig(angular_step_deg=2.0))
        out[kind] = write_scene(scene, tmp_path_factory.mktemp(kind))
    return out


@pytest.mark.parametrize("kind", list(SCENE_KINDS))
def test_classify_file_keeps_every_point_of_every_scene_kind(scenes, kind, tmp_path):
    paths = scenes[kind]
    out_path = tmp_path / "classified.laz"
    res = classify_file(paths["scene"], out_path, trajectory=paths["trajectory"])
    src, out = laspy.read(paths["scene"]), laspy.read(out_path)
    assert len(src.points) < 100_000
    assert_nothing_lost(src, out, classes=np.asarray(res.classification), region=np.asarray(res.region))
    assert REGION in out.point_format.extra_dimension_names
    assert len(np.unique(np.asarray(out.classification))) >= 3  # really classified, not a constant


def test_classify_large_keeps_every_point_in_order(scenes, tmp_path):
    paths = scenes["street"]
    out_path = tmp_path / "strips.laz"
    res = classify_large(paths["scene"], out_path, trajectory=paths["trajectory"], tile_m=8.0, overlap_m=3.0,
                         chunk_points=7_000)
    src, out = laspy.read(paths["scene"]), laspy.read(out_path)
    assert res.strips >= 3 and res.points == len(src.points)
    assert_nothing_lost(src, out)


# A generated street rewritten with random values in every field but the coordinates, in
# another point format with extra bytes, then classified whole or in strips.
REWRITES = {
    "fmt1-laz": (1, "1.2", ".laz", [
        laspy.ExtraBytesParams(name="reflectance", type=np.float32, description="dB"),
        laspy.ExtraBytesParams(name="deviation", type=np.int16, scales=[0.01], offsets=[0.0])]),
    "fmt3-las": (3, "1.2", ".las", [
        laspy.ExtraBytesParams(name="amplitude", type=np.uint32, scales=[0.001], offsets=[1e7]),
        laspy.ExtraBytesParams(name="normal", type="3f8")]),
    "fmt5-laz": (5, "1.3", ".laz", [
        laspy.ExtraBytesParams(name="point id", type=np.int64),
        laspy.ExtraBytesParams(name="rgb2", type="2u1")]),
    "fmt8-las": (8, "1.4", ".las", [laspy.ExtraBytesParams(name="t_local", type=np.float64),
                                    laspy.ExtraBytesParams(name="flags8", type=np.uint8)]),
}


def _rewrite_street(scenes, path, fmt, version, extras, **kw):
    """The generated street with its coordinates and CRS, every other field random."""
    src = laspy.read(scenes["street"]["scene"])
    _write_random_las(path, fmt, version, len(src.points), extras, None, None, np.random.default_rng(fmt),
                      xyz_from=src, crs_epsg=src.header.parse_crs().to_epsg(), **kw)
    return path


@pytest.fixture(scope="module")
def rewritten(scenes, tmp_path_factory):
    return {key: _rewrite_street(scenes, tmp_path_factory.mktemp(key) / f"street{suffix}", fmt, version, extras,
                                 vlr=("UrbanGroundTest", 7, bytes(range(256)) * 3))
            for key, (fmt, version, suffix, extras) in REWRITES.items()}


@pytest.mark.parametrize("key,runner", [("fmt1-laz", "file"), ("fmt3-las", "file"), ("fmt3-las", "strips"),
                                        ("fmt5-laz", "strips"), ("fmt8-las", "file")])
def test_pipeline_keeps_random_fields_and_extra_bytes(scenes, rewritten, key, runner, tmp_path):
    src_path = rewritten[key]
    out_path = tmp_path / ("classified.laz" if runner == "file" else "classified.las")
    traj = scenes["street"]["trajectory"]
    if runner == "file":
        classify_file(src_path, out_path, trajectory=traj)
    else:
        res = classify_large(src_path, out_path, trajectory=traj, tile_m=8.0, overlap_m=3.0, chunk_points=9_000)
        assert res.strips >= 3
    src, out = laspy.read(src_path), laspy.read(out_path)
    assert np.any(np.asarray(src.classification) != 0)  # so original_classification is checked
    assert_nothing_lost(src, out)
    assert len(np.unique(np.asarray(out.classification))) >= 3


# --------------------------------------------------------------------------------------------
# real scans (../shared/data)


def _real_cut(path, dest, max_points=200_000, width_m=30.0):
    """The points of *path* in a *width_m* band along x (at most *max_points*), in file order,
    written with the input's header (format, version, scales, offsets, VLRs, extra bytes)."""
    las = laspy.read(path)
    x = np.asarray(las.x)
    keep = np.flatnonzero(x < x.min() + width_m)[:max_points]
    cut = laspy.LasData(las.header)
    cut.points = las.points[keep]
    cut.write(str(dest), do_compress=str(dest).endswith(".laz"))
    return las, keep


REAL_CUTS = [f for f in REAL_FILES if os.path.basename(f) in ("road_ground_labelled_2293_9698.laz",
                                                               "lille_street_small.laz")]


@pytest.mark.realdata
@pytest.mark.skipif(not REAL_CUTS, reason="../shared/data is not present")
@pytest.mark.parametrize("path", REAL_CUTS, ids=[os.path.basename(f) for f in REAL_CUTS])
def test_real_scan_cut_keeps_every_point(path, tmp_path):
    cut_path = tmp_path / "cut.laz"
    full, keep = _real_cut(path, cut_path)
    src = laspy.read(cut_path)
    assert 50_000 < len(src.points) <= 300_000
    assert src.point_format == full.point_format and src.header.version == full.header.version
    assert src.points.array.tobytes() == full.points.array[keep].tobytes()  # the cut is faithful
    out_path = tmp_path / "classified.laz"
    res = classify_file(cut_path, out_path)
    out = laspy.read(out_path)
    assert_nothing_lost(src, out, classes=np.asarray(res.classification), region=np.asarray(res.region))


# --------------------------------------------------------------------------------------------
# losses found while writing these tests: fixed, kept as regressions; the lazrs one is still a strict xfail


def _one_las(path, point_format, extras=(), n=50, seed=0, **fields):
    header = laspy.LasHeader(point_format=point_format, version=VERSIONS[point_format][-1])
    header.scales, header.offsets = [0.001] * 3, [527000.0, 4677000.0, 0.0]
    for p in extras:
        header.add_extra_dim(p)
    las = laspy.LasData(header)
    las.points = laspy.ScaleAwarePointRecord.zeros(n, header=header)
    _fill_random(las.points, np.random.default_rng(seed))
    for name, value in fields.items():
        las[name] = value
    las.write(str(path), do_compress=str(path).endswith(".laz"))
    return laspy.read(str(path))


def _round_trip(tmp_path, src_suffix=".las", out_suffix=".las", **kw):
    src = _one_las(tmp_path / f"in{src_suffix}", **kw)
    n = len(src.points)
    cloud = read_cloud(tmp_path / f"in{src_suffix}")
    write_classified(tmp_path / f"out{out_suffix}", cloud, np.ones(n, np.uint8), np.zeros(n, np.int32))
    return src, laspy.read(tmp_path / f"out{out_suffix}")


@pytest.mark.parametrize("point_format,name,type_", [(1, "overlap", "u1"), (1, "scan_angle", "i2"),
                                                     (0, "gps_time", "f8")])
def test_extra_dimension_named_like_a_format_6_field_is_kept_renamed(tmp_path, point_format, name, type_):
    """An input extra dimension named like a standard field of the output format is kept
    as <name>_extra (documented in write_classified); the standard field stays zero."""
    src, out = _round_trip(tmp_path, point_format=point_format,
                           extras=[laspy.ExtraBytesParams(name=name, type=type_)])
    _same_field(name, src.points.array[name], out.points.array[f"{name}_extra"])
    if name != "scan_angle":  # scan_angle holds the converted scan_angle_rank
        assert not np.any(np.asarray(out[name]))


def test_array_extra_bytes_with_per_element_offsets(tmp_path):
    src, out = _round_trip(tmp_path, point_format=1, extras=[laspy.ExtraBytesParams(
        name="offsets3", type="3i4", scales=[0.01, 0.01, 0.01], offsets=[1e7, 0.0, 5.0])])
    _same_field("offsets3", src.points.array["offsets3"], out.points.array["offsets3"])


@pytest.mark.parametrize("type_,scale", [("i8", 0.001), ("u8", 1.0), ("f4", 0.5)])
def test_scaled_extra_bytes_are_copied_as_stored(tmp_path, type_, scale):
    src, out = _round_trip(tmp_path, point_format=6, extras=[laspy.ExtraBytesParams(
        name="big", type=type_, scales=[scale], offsets=[3.0])])
    _same_field("big", src.points.array["big"], out.points.array["big"])


@pytest.mark.parametrize("point_format", [1, 6])
def test_gps_time_type_is_kept(tmp_path, point_format):
    header = laspy.LasHeader(point_format=point_format, version=VERSIONS[point_format][-1])
    header.global_encoding.gps_time_type = laspy.header.GpsTimeType.STANDARD
    las = laspy.LasData(header)
    las.points = laspy.ScaleAwarePointRecord.zeros(10, header=header)
    las.gps_time = 1.2e9 + np.arange(10.0)
    las.write(str(tmp_path / "in.las"))
    write_classified(tmp_path / "out.las", read_cloud(tmp_path / "in.las"), np.ones(10, np.uint8),
                     np.zeros(10, np.int32))
    src, out = laspy.read(tmp_path / "in.las"), laspy.read(tmp_path / "out.las")
    assert src.header.global_encoding.gps_time_type == laspy.header.GpsTimeType.STANDARD
    assert out.header.global_encoding.gps_time_type == src.header.global_encoding.gps_time_type


@pytest.mark.xfail(strict=True, raises=AssertionError,
                   reason="lazrs 0.8.2 (the LAZ backend): formats 9/10 in LAZ lose wave packet fields "
                          "when the scanner channel changes between points")
def test_xfail_laz_wave_packets_with_several_scanner_channels(tmp_path):
    n = 60
    src, out = _round_trip(tmp_path, out_suffix=".laz", point_format=9, n=n,
                           scanner_channel=np.arange(n) % 4, wavepacket_offset=np.arange(n) * 100)
    assert_nothing_lost(src, out, np.ones(n, np.uint8), np.zeros(n, np.int32))


_EVLR = ("UrbanGroundTest", 8, b"an extended record" * 100)


def test_write_classified_keeps_evlrs(tmp_path):
    n = 30
    _write_random_las(tmp_path / "in.las", 6, "1.4", n, [], [0.001] * 3, [0.0] * 3, np.random.default_rng(0),
                      evlr=_EVLR)
    write_classified(tmp_path / "out.las", read_cloud(tmp_path / "in.las"), np.ones(n, np.uint8),
                     np.zeros(n, np.int32))
    assert_nothing_lost(laspy.read(tmp_path / "in.las"), laspy.read(tmp_path / "out.las"))


def test_classify_large_keeps_evlrs(scenes, tmp_path):
    src_path = _rewrite_street(scenes, tmp_path / "street.las", 6, "1.4", [], evlr=_EVLR)
    classify_large(src_path, tmp_path / "out.las", trajectory=scenes["street"]["trajectory"], tile_m=8.0,
                   overlap_m=3.0)
    assert_nothing_lost(laspy.read(src_path), laspy.read(tmp_path / "out.las"))
