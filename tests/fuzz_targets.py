"""Fuzz targets of the readers (issue 7), shared by tests/test_fuzz.py (a fixed, small
budget in every test run) and bench/fuzz.py (a time budget, for hunting).

Each target takes what hypothesis generated, writes it to a file when the reader reads
files, and calls the reader. The property: the reader returns something valid or raises
:class:`~urban_ground.core.errors.InputError` (a one-line message naming the file); any
other exception is a crash the fuzzer found. Crashes found become regression cases in
``REGRESSIONS`` below.
"""
import contextlib
import json
import os
import struct
import tempfile

import numpy as np
from hypothesis import strategies as st

from urban_ground.core.errors import InputError

__all__ = ["seed_files", "las_mutation", "fuzz_las", "fuzz_trajectory", "fuzz_standard", "fuzz_config",
           "json_like", "REGRESSIONS"]

_WORK = tempfile.mkdtemp(prefix="urban_ground_fuzz_")


def _tmp(name, data):
    path = os.path.join(_WORK, name)
    with open(path, "wb" if isinstance(data, bytes) else "w") as fh:
        fh.write(data)
    return path


def seed_files():
    """Small valid LAS 1.2 (format 1, extra bytes), LAS 1.4 (format 6) and LAZ files, as bytes."""
    import laspy

    rng = np.random.default_rng(0)
    seeds = {}
    for name, fmt, version, compress in (("f1.las", 1, "1.2", False), ("f6.las", 6, "1.4", False),
                                         ("f3.laz", 3, "1.2", True), ("f7.laz", 7, "1.4", True)):
        header = laspy.LasHeader(point_format=fmt, version=version)
        header.offsets = [527000.0, 4677000.0, 40.0]
        header.scales = [0.001, 0.001, 0.001]
        header.add_extra_dim(laspy.ExtraBytesParams(name="reflectance", type=np.float32))
        las = laspy.LasData(header)
        n = 300
        las.points = laspy.ScaleAwarePointRecord.zeros(n, header=header)
        las.x = 527000 + rng.uniform(0, 20, n)
        las.y = 4677000 + rng.uniform(0, 20, n)
        las.z = 40 + rng.uniform(0, 2, n)
        las.intensity = rng.integers(0, 65535, n)
        las.reflectance = rng.uniform(-10, 10, n).astype(np.float32)
        path = _tmp(name, b"")
        las.write(path, do_compress=compress)
        with open(path, "rb") as fh:
            seeds[name] = fh.read()
    return seeds


_SEEDS = None


def _seeds():
    global _SEEDS
    if _SEEDS is None:
        _SEEDS = seed_files()
    return _SEEDS


@st.composite
def las_mutation(draw):
    """A valid seed file with some bytes overwritten, inserted or cut (header-heavy)."""
    seeds = _seeds()
    name = draw(st.sampled_from(sorted(seeds)))
    data = bytearray(seeds[name])
    for _ in range(draw(st.integers(1, 6))):
        kind = draw(st.sampled_from(["overwrite_header", "overwrite", "truncate", "insert"]))
        if kind == "truncate":
            data = data[: draw(st.integers(0, len(data)))]
            continue
        # most of the interest is in the 227-375 header bytes and the VLRs after them
        limit = 400 if kind == "overwrite_header" else max(1, len(data))
        pos = draw(st.integers(0, max(0, min(limit, len(data)) - 1)))
        blob = draw(st.binary(min_size=1, max_size=8))
        if kind == "insert":
            data[pos:pos] = blob
        else:
            data[pos:pos + len(blob)] = blob
    return name, bytes(data)


@contextlib.contextmanager
def _memory_cap(mb=2000):
    """Readers see *mb* of memory (URBAN_GROUND_MEMORY_MB), so a header that lies about its
    point count is refused before a huge allocation; the fuzzer first found that one."""
    old = os.environ.get("URBAN_GROUND_MEMORY_MB")
    os.environ["URBAN_GROUND_MEMORY_MB"] = str(mb)
    try:
        yield
    finally:
        if old is None:
            os.environ.pop("URBAN_GROUND_MEMORY_MB", None)
        else:
            os.environ["URBAN_GROUND_MEMORY_MB"] = old


def fuzz_las(name, data):
    """read_header, read_cloud and iter_chunks on a mutated file: valid data or InputError."""
    with _memory_cap():
        return _fuzz_las(name, data)


def _fuzz_las(name, data):
    from urban_ground.core.io import read_cloud, read_header
    from urban_ground.core.io.las import iter_chunks

    path = _tmp("fuzz_" + name, data)
    try:
        header = read_header(path)
    except InputError:
        return "refused"
    try:
        cloud = read_cloud(path)
    except InputError:
        cloud = None
    if cloud is not None:
        assert cloud.n_points == header.point_count and cloud.xyz.shape == (cloud.n_points, 3)
        assert np.all(np.isfinite(cloud.xyz)) or not np.all(np.isfinite(header.scales))
    try:
        total = sum(len(points) for _, points in iter_chunks(path, chunk_points=128))
    except InputError:
        total = None
    if cloud is not None and total is not None:
        assert total == cloud.n_points
    return "read" if cloud is not None else "refused"


_CSV_ALPHABET = st.sampled_from(list("0123456789.,;-+eE \t\n#xyzXYZtime_GPSnaninf\ufeff\"'"))


@st.composite
def trajectory_text(draw):
    """CSV-like text: a plausible header, then rows of numbers and junk."""
    header = draw(st.sampled_from(["time,x,y,z", "x,y", "X;Y;Z;GPS_Time", "t x y z", "", "x,y,z,x"]))
    rows = draw(st.lists(st.text(_CSV_ALPHABET, max_size=40), max_size=8))
    numbers = draw(st.lists(st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=0, max_size=5),
                            max_size=6))
    lines = [header] + rows + [",".join(repr(v) for v in row) for row in numbers]
    draw(st.randoms()).shuffle(lines[1:])
    return "\n".join(lines)


def fuzz_trajectory(text):
    """read_trajectory_csv: at least one finite position, sorted by time, or InputError."""
    from urban_ground.core.io import read_trajectory_csv

    path = _tmp("fuzz_trajectory.csv", text.encode("utf-8", "surrogatepass") if isinstance(text, str) else text)
    try:
        traj = read_trajectory_csv(path)
    except InputError:
        return "refused"
    assert len(traj) >= 1 and np.all(np.isfinite(traj.xyz[:, :2]))
    if traj.time is not None:
        assert np.all(np.isfinite(traj.time)) and np.all(np.diff(traj.time) >= 0)
    return "read"


def json_like(leaves=None):
    leaves = leaves or (st.none() | st.booleans() | st.integers(-10**6, 10**6)
                        | st.floats(allow_nan=True, allow_infinity=True) | st.text(max_size=12))
    return st.recursive(leaves, lambda kids: st.lists(kids, max_size=4)
                        | st.dictionaries(st.text(max_size=12), kids, max_size=4), max_leaves=12)


def _shipped_standard():
    from urban_ground.core.features import standards

    path = os.path.join(os.path.dirname(standards.__file__), "..", "data", "standards", "iso21542.json")
    with open(path, encoding="utf-8") as fh:
        return json.load(fh)


@st.composite
def standard_document(draw):
    """The shipped ISO profile with a few keys replaced, removed or added."""
    doc = _shipped_standard()
    for _ in range(draw(st.integers(1, 4))):
        where = draw(st.sampled_from(["top", "threshold", "field", "ramp"]))
        if where == "top":
            key = draw(st.sampled_from(sorted(doc) + ["extra"]))
            if draw(st.booleans()):
                doc.pop(key, None)
            else:
                doc[key] = draw(json_like())
        elif where == "threshold" and isinstance(doc.get("thresholds"), dict) and doc["thresholds"]:
            key = draw(st.sampled_from(sorted(doc["thresholds"])))
            doc["thresholds"][key] = draw(json_like())
        elif where == "field" and isinstance(doc.get("thresholds"), dict) and doc["thresholds"]:
            key = draw(st.sampled_from(sorted(doc["thresholds"])))
            if isinstance(doc["thresholds"][key], dict):
                doc["thresholds"][key]["value"] = draw(st.floats(allow_nan=True, allow_infinity=True)
                                                       | st.integers() | st.text(max_size=5) | st.none())
        elif where == "ramp":
            table = [k for k, v in doc.items() if isinstance(v, list)]
            if table:
                doc[table[0]] = draw(json_like())
    text = json.dumps(doc, allow_nan=True)
    if draw(st.booleans()):  # and sometimes the text itself is broken
        cut = draw(st.integers(0, len(text)))
        text = text[:cut] + draw(st.text(max_size=4)) + text[cut:]
    return text


def fuzz_standard(text):
    """load_standard on a file: a Standard with positive finite thresholds, or InputError."""
    from urban_ground.core.features.standards import load_standard

    path = _tmp("fuzz_standard.json", text.encode("utf-8", "surrogatepass"))
    try:
        std = load_standard(path)
    except InputError:
        return "refused"
    for key, th in std.thresholds.items():
        assert np.isfinite(th.value) and th.value > 0, key
    return "read"


@st.composite
def config_document(draw):
    """A JSON or TOML config: known and unknown keys with any kind of value."""
    import dataclasses

    from urban_ground.core.classify.params import ClassifierParams

    names = [f.name for f in dataclasses.fields(ClassifierParams)]
    keys = st.sampled_from(names) | st.text(max_size=10)
    values = (st.booleans() | st.integers(-10**9, 10**9) | st.floats(allow_nan=True, allow_infinity=True)
              | st.text(max_size=8) | st.none() | st.lists(st.integers(), max_size=2))
    doc = draw(st.dictionaries(keys, values | st.dictionaries(keys, values, max_size=3), max_size=5))
    if draw(st.booleans()):
        return "config.json", json.dumps(doc, allow_nan=True)
    lines = []
    for key, val in doc.items():
        val = val if not isinstance(val, dict) else 0
        text = json.dumps(val) if not isinstance(val, bool) else str(val).lower()
        lines.append(f"{json.dumps(key)} = {text}")
    return "config.toml", "\n".join(lines) + draw(st.sampled_from(["", "\n[x]\n", "= =", "\n\"a\" = 1\n"]))


def fuzz_config(name, text):
    """load_params on a file: validated ClassifierParams, or InputError."""
    from urban_ground.core.classify import load_params

    path = _tmp(name, text.encode("utf-8", "surrogatepass"))
    try:
        params = load_params(path)
    except InputError:
        return "refused"
    assert params.validate() is params
    return "read"


def _patched(name, *patches):
    data = bytearray(_seeds()[name])
    for offset, fmt, value in patches:
        if offset < 0:  # relative to the chunk table of a LAZ
            (table,) = struct.unpack_from("<q", data, struct.unpack_from("<I", data, 96)[0])
            offset = table + (-offset)
        struct.pack_into(fmt, data, offset, value)
    return name, bytes(data)


def _patched_vlr_chunk_size(name, chunk_size):
    data = bytearray(_seeds()[name])
    at = bytes(data).index(b"laszip encoded")  # VLR header: user id at 2, record data at 54
    struct.pack_into("<I", data, at - 2 + 54 + 12, chunk_size)
    return name, bytes(data)


def _huge_evlr(name):
    data = bytearray(_seeds()[name])
    evlr = struct.pack("<H16sHQ32s", 0, b"x", 1, 2 ** 62, b"d")
    struct.pack_into("<QI", data, 235, len(data), 1)
    return name, bytes(data + evlr)


#: damaged files the LAS fuzzer found crashing or exhausting memory (each now refused with
#: InputError); rebuilt from the seeds, so they stay checked
REGRESSIONS = {
    # lazrs aborted the process: "memory allocation of 268435456 bytes failed" (chunk table)
    "laz_chunk_count": lambda: _patched("f7.laz", (-4, "<I", 0xFFFFFFF0)),
    # laspy read 4e9 VLRs until memory ran out (23.9 GB RSS before it was killed)
    "vlr_count": lambda: _patched("f1.las", (100, "<I", 0xFFFFFFFF)),
    # an EVLR of 2**62 bytes
    "evlr_length": lambda: _huge_evlr("f6.las"),
    # lazrs reserved one chunk of 3.2e9 points (126 GB) and aborted: LASzip VLR chunk size
    "laz_chunk_size": lambda: _patched_vlr_chunk_size("f7.laz", 3168319825),
    # a point count far beyond what the file holds
    "laz_point_count": lambda: _patched("f3.laz", (107, "<I", 0xFFFFFFFF)),
    # a point record length of 0: ZeroDivisionError inside laspy
    "record_length_zero": lambda: _patched("f1.las", (105, "<H", 0)),
}
