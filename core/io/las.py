"""LAS/LAZ input and output with laspy.

Reading keeps every dimension of the file (extra bytes included) in a ``laspy.LasData``
and gives the coordinates as float64 *relative to a local origin*: UTM coordinates
(~5e5 m, ~4.7e6 m) lose millimetres in float32 and make PCA ill-conditioned, so every
computation works in the local frame and only I/O sees absolute coordinates.

Writing produces LAS 1.4 in point formats 6-10 (docs/method.md section 2: class codes above
31 need the 8-bit classification of those formats), with exactly the input points, in
input order, every input dimension carried over, plus ``classification`` and the extra
dimension ``region``.
"""
import dataclasses
import logging
import os
import struct

import laspy
import numpy as np

from ..errors import InputError, OutputError
from .atomic import atomic_output, check_output_path
from .memory import MEMORY_SHARE, available_memory_mb, memory_to_read_mb

__all__ = ["PointCloud", "read_cloud", "read_header", "write_classified", "iter_chunks", "ClassifiedLayout",
           "OUTPUT_POINT_FORMAT", "REGION_DIMENSION", "ORIGINAL_CLASS_DIMENSION", "LAS_SUFFIXES", "DECODE_ERRORS",
           "header_crs_wkt", "local_origin", "not_las_error"]

log = logging.getLogger(__name__)

#: input point format -> output point format (docs/method.md section 2)
OUTPUT_POINT_FORMAT = {0: 6, 1: 6, 2: 7, 3: 7, 4: 9, 5: 10, 6: 6, 7: 7, 8: 8, 9: 9, 10: 10}
REGION_DIMENSION = "region"
#: the input's own classification, kept when Urban Ground writes its classes over it
ORIGINAL_CLASS_DIMENSION = "original_classification"
#: LAS 1.4 stores scan angles in steps of 0.006 degrees; formats 0-5 in whole degrees
_SCAN_ANGLE_STEP_DEG = 0.006
#: the file names a point cloud may have (lower case)
LAS_SUFFIXES = (".las", ".laz")


@dataclasses.dataclass
class PointCloud:
    """A point cloud as read: all dimensions, local coordinates and CRS.

    Attributes
    ----------
    las : laspy.LasData
        Every point record and header field of the file.
    origin : ndarray, shape (3,), float64
        Absolute coordinates of the local origin.
    xyz : ndarray, shape (N, 3), float64
        Point coordinates relative to ``origin``, in metres.
    crs_wkt : str or None
        WKT of the coordinate reference system, when the file records one.
    path : str or None
        File the cloud was read from.
    """

    las: laspy.LasData
    origin: np.ndarray
    xyz: np.ndarray
    crs_wkt: str | None = None
    path: str | None = None

    @property
    def n_points(self):
        return len(self.xyz)

    @property
    def point_format(self):
        return self.las.header.point_format.id

    @property
    def crs_is_geographic(self):
        """True when the CRS is in degrees (the pipeline needs metres)."""
        crs = _crs_from_wkt(self.crs_wkt)
        return bool(crs is not None and crs.is_geographic)

    def absolute_xyz(self):
        """Return absolute coordinates, shape (N, 3), float64."""
        return self.xyz + self.origin


#: what laspy and lazrs raise on a damaged file (the fuzzer of tests/test_fuzz.py found the
#: arithmetic and indexing ones inside laspy's decoding of corrupt headers and VLRs)
DECODE_ERRORS = (laspy.errors.LaspyException, OSError, ValueError, EOFError, RuntimeError, ZeroDivisionError,
                 OverflowError, IndexError, KeyError, TypeError, struct.error)


def _check_input_file(path):
    path = os.fspath(path)
    if not os.path.exists(path):
        raise InputError(f"Input '{path}' does not exist; check the path.")
    if os.path.isdir(path):
        raise InputError(f"Input '{path}' is a folder; give a .las or .laz file.")
    if not os.access(path, os.R_OK):
        raise InputError(f"Input '{path}' is not readable; check its permissions.")
    if os.path.getsize(path) == 0:
        raise InputError(f"Input '{path}' is an empty file (0 bytes); give a LAS/LAZ point cloud.")
    return path


def not_las_error(path, exc):
    """The :class:`InputError` for *path* that laspy could not open as LAS/LAZ (*exc*: what
    laspy raised), with the first line of laspy's reason."""
    reason = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
    return InputError(f"Input '{path}' is not a readable LAS/LAZ file ({reason}); "
                      f"give a LAS 1.2-1.4 or LAZ point cloud.")


def _check_raw_header(path):
    """Check the counts and sizes laspy would trust before it reads VLRs and EVLRs.

    laspy reads ``number_of_vlrs`` records and EVLRs of the stored length; a damaged count
    (the fuzzer found them) makes it allocate until memory runs out. VLRs lie between the
    header and the point data, 54 bytes of header each; EVLRs after the points, 60 each,
    and each EVLR's length must fit in the file (ASPRS LAS 1.4 R15, Tables 3, 15, 19).
    """
    size = os.path.getsize(path)
    with open(path, "rb") as fh:
        raw = fh.read(375)
        if len(raw) < 227 or raw[:4] != b"LASF":
            return  # laspy's own message (not LAS, or too short) is clear
        version = (raw[24], raw[25])
        header_size, point_offset, n_vlrs = struct.unpack_from("<HII", raw, 94)
        damaged = InputError(f"Input '{path}' has a damaged header (its record counts or sizes do not fit the "
                             f"file's {size} bytes); copy or export it again.")
        if header_size < 227 or point_offset < header_size or point_offset > size \
                or n_vlrs * 54 > point_offset - header_size:
            raise damaged
        if version >= (1, 4) and len(raw) >= 247:
            evlr_start, n_evlrs = struct.unpack_from("<QI", raw, 235)
            if n_evlrs:
                if evlr_start < point_offset or evlr_start > size or n_evlrs * 60 > size - evlr_start:
                    raise damaged
                pos = evlr_start
                for _ in range(n_evlrs):
                    fh.seek(pos + 20)
                    length = fh.read(8)
                    if len(length) < 8:
                        raise damaged
                    pos += 60 + struct.unpack("<Q", length)[0]
                    if pos > size:
                        raise damaged


def read_header(path):
    """Read only the header of a LAS/LAZ file (cheap: no points are decoded), checked
    against the file (see :func:`_check_header`), so every reader trusts the same header."""
    path = _check_input_file(path)
    _check_raw_header(path)
    try:
        with laspy.open(path) as reader:
            header = reader.header
    except DECODE_ERRORS as exc:
        raise not_las_error(path, exc) from exc
    _check_header(path, header)
    return header


def _crs_from_wkt(wkt):
    if not wkt:
        return None
    try:
        import pyproj

        return pyproj.CRS.from_wkt(wkt)
    except Exception:  # an unparsable CRS record is reported, not fatal
        return None


def header_crs_wkt(header, path):
    """The CRS of a LAS header as WKT, or None when it records none or an unreadable one
    (logged as a warning for *path*)."""
    try:
        crs = header.parse_crs()
    except Exception as exc:  # pyproj missing or a malformed GeoTIFF/WKT record
        log.warning("%s: CRS record present but unreadable (%s); continuing without CRS", path, exc)
        return None
    return crs.to_wkt() if crs is not None else None


def local_origin(header):
    """Origin of the local frame: the header's minimum, rounded down to whole metres."""
    mins = np.asarray(header.mins, dtype=np.float64)
    if not np.all(np.isfinite(mins)):
        mins = np.asarray(header.offsets, dtype=np.float64)
    return np.floor(mins)


def _local_xyz(points, header, origin):
    """Scaled coordinates minus *origin*, in float64, from the integer records."""
    scales = np.asarray(header.scales, dtype=np.float64)
    shift = np.asarray(header.offsets, dtype=np.float64) - origin
    xyz = np.empty((len(points), 3), dtype=np.float64)
    for axis, name in enumerate("XYZ"):
        xyz[:, axis] = np.asarray(points[name], dtype=np.float64) * scales[axis] + shift[axis]
    return xyz


#: largest plausible ratio of decoded point bytes to a LAZ file's size: a million points on
#: a regular grid compress 2 600-fold; 100 000-fold is a header that lies (a count of 4e9 in
#: a few kilobytes), which must be refused before laspy allocates memory for it
_MAX_LAZ_RATIO = 100_000


def _stored_point_count(path, header):
    """Points an uncompressed LAS file really holds (from its size), or None for LAZ.

    The point records run from ``offset_to_point_data`` to the first EVLR (LAS 1.4) or
    to the end of the file.
    """
    if header.are_points_compressed:
        return None
    size = os.path.getsize(path)
    end = size
    evlr_start = getattr(header, "start_of_first_evlr", 0) or 0
    if header.number_of_evlrs and header.offset_to_point_data < evlr_start <= size:
        end = evlr_start
    record = header.point_format.size
    return max(0, end - header.offset_to_point_data) // record


def _check_laz_chunk_table(path, header, size):
    """Refuse a LAZ whose chunk table cannot be right, before lazrs reads it.

    lazrs allocates the table from the count stored in the file and aborts the whole
    process when that allocation fails (the fuzzer found it: a few flipped bytes, then
    "memory allocation of 268435456 bytes failed"). The table's offset is the first 8
    bytes of the point data (or the file's last 8 when it is -1); at it, a version and the
    number of chunks (LASzip format). Each chunk holds at least one compressed byte, and a
    fixed chunk size gives the count outright.
    """
    damaged = InputError(f"Input '{path}' is a damaged or truncated LAZ file (its chunk table is missing "
                         f"or wrong); copy or export it again.")
    start = header.offset_to_point_data
    with open(path, "rb") as fh:
        fh.seek(start)
        raw = fh.read(8)
        if len(raw) < 8:
            raise damaged
        (offset,) = struct.unpack("<q", raw)
        if offset == -1:
            fh.seek(max(0, size - 8))
            (offset,) = struct.unpack("<q", fh.read(8))
        if offset < start + 8 or offset + 8 > size:
            raise damaged
        fh.seek(offset)
        _version, n_chunks = struct.unpack("<II", fh.read(8))
    laz_vlr = next((v for v in header.vlrs if getattr(v, "record_id", None) == 22204
                    and getattr(v, "user_id", "") == "laszip encoded"), None)
    vlr_data = laz_vlr.record_data_bytes() if laz_vlr is not None else b""
    chunk_size = struct.unpack_from("<I", vlr_data, 12)[0] if len(vlr_data) >= 16 else None
    fixed = chunk_size not in (None, 0, 0xFFFFFFFF)  # else variable-size chunks
    if fixed and chunk_size > max(header.point_count, 1_000_000):
        raise damaged  # lazrs reserves a whole chunk's points up front (found: 3.2e9 x 40 bytes)
    if n_chunks > (header.point_count // chunk_size + 2 if fixed else size):
        raise damaged
    if laz_vlr is None:
        return
    # the entries (points, bytes) are compressed: let lazrs decode them, then check that
    # the chunks fit in the file; lazrs would reserve a chunk's stated size and abort
    try:
        import lazrs

        with open(path, "rb") as fh:
            fh.seek(start)
            table = lazrs.read_chunk_table(fh, lazrs.LazVlr(vlr_data))
    except Exception:  # noqa: BLE001 - lazrs raises its own types; the decoder reports it later
        return
    if table is None:
        return
    if sum(b for _, b in table) > size or any(b < 0 or p < 0 for p, b in table):
        raise damaged
    # lazrs sizes each chunk's output from the table's point counts: with variable chunks
    # they must add up to the header's count, with fixed ones each is the chunk size
    if (fixed and any(p > chunk_size for p, _ in table)) or \
            (not fixed and sum(p for p, _ in table) != header.point_count):
        raise damaged


def _check_header(path, header):
    """Raise :class:`InputError` when the header contradicts the data or cannot give coordinates.

    A header that claims fewer points than the file stores would make a reader drop the
    rest silently; one that claims more means the file was cut. A NaN or infinite scale
    or offset makes every coordinate NaN.
    """
    scales, offsets = np.asarray(header.scales, float), np.asarray(header.offsets, float)
    if not (np.all(np.isfinite(scales)) and np.all(np.isfinite(offsets))) or np.any(scales == 0):
        raise InputError(f"Input '{path}' has NaN, infinite or zero scale/offset values in its header "
                         f"(scales {scales.tolist()}, offsets {offsets.tolist()}), so its coordinates are "
                         f"NaN or infinite; fix the header (for example with las2las) or export it again.")
    record = header.point_format.size
    if header.are_points_compressed and header.point_count:
        size = os.path.getsize(path)
        if header.point_count * record > _MAX_LAZ_RATIO * size:
            raise InputError(f"Input '{path}' has a damaged header: it says {header.point_count} points, far "
                             f"more than a LAZ file of {size} bytes can hold; copy or export it again.")
        _check_laz_chunk_table(path, header, size)
    stored = _stored_point_count(path, header)
    if stored is not None and stored != header.point_count:
        raise InputError(f"Input '{path}' is truncated or its header is wrong: the header says "
                         f"{header.point_count} points, the file holds {stored}; copy or export it again.")


def _check_fits_in_memory(path, header):
    """Refuse to read a cloud whose raw points alone would not fit in the memory left."""
    need_mb = memory_to_read_mb(header.point_count, header.point_format.size)
    have_mb = available_memory_mb()
    if have_mb is not None and need_mb > MEMORY_SHARE * have_mb:
        raise InputError(f"Input '{path}' holds {header.point_count} points ({need_mb:.0f} MB to read), more "
                         f"than the {have_mb:.0f} MB of memory available; classify it in strips "
                         f"(--tile-m / strip width) instead.")


def read_cloud(path, origin=None):
    """Read a LAS/LAZ file with every dimension.

    Parameters
    ----------
    path : str or os.PathLike
        LAS 1.0-1.4 or LAZ file, point formats 0-10.
    origin : array-like (3,), optional
        The local frame's origin (CRS units). Default: the header's minimum rounded down
        to whole metres. A strip of a bigger file is read in the file's own frame, so it
        is classified in the same coordinates, to the last bit, as the whole file.

    Returns
    -------
    PointCloud

    Raises
    ------
    InputError
        The file is missing, empty, not LAS/LAZ, truncated, or holds no points.
    """
    header = read_header(path)
    expected = header.point_count
    if expected == 0:
        raise InputError(f"Input '{path}' holds no points (its header says 0); give a cloud with points.")
    _check_fits_in_memory(path, header)
    try:
        with laspy.open(path) as reader:
            las = reader.read()
    except DECODE_ERRORS as exc:
        # the header was fine, so the point data is what is broken
        kind = "LAZ" if header.are_points_compressed else "LAS"
        raise InputError(f"Input '{path}' is a damaged or truncated {kind} file ({exc}); "
                         f"copy or export it again.") from exc
    if len(las.points) != expected:
        raise InputError(f"Input '{path}' is truncated or its header is wrong: the header "
                         f"says {expected} points, the file holds {len(las.points)}; "
                         f"copy or export it again.")
    origin = local_origin(las.header) if origin is None else np.asarray(origin, dtype=np.float64).reshape(3)
    xyz = _local_xyz(las.points, las.header, origin)
    if not np.all(np.isfinite(xyz)):  # finite scale and offset can still overflow (found by fuzzing)
        raise InputError(f"Input '{path}' has coordinates that are not finite numbers (scales "
                         f"{np.asarray(las.header.scales).tolist()}, offsets "
                         f"{np.asarray(las.header.offsets).tolist()}); fix the header (for example with las2las) "
                         f"or export it again.")
    return PointCloud(las=las, origin=origin, xyz=xyz, crs_wkt=header_crs_wkt(las.header, path),
                      path=path)


def iter_chunks(path, chunk_points=1_000_000):
    """Yield ``(start, points)`` for consecutive chunks of a LAS/LAZ file.

    Memory stays bounded by *chunk_points* whatever the file size.

    Parameters
    ----------
    path : str
    chunk_points : int
        Points per chunk, > 0.

    Yields
    ------
    start : int
        Index of the chunk's first point in the file.
    points : laspy.ScaleAwarePointRecord
    """
    if chunk_points <= 0:
        raise ValueError(f"chunk_points must be > 0, got {chunk_points}")
    path = _check_input_file(path)
    read_header(path)
    try:
        with laspy.open(path) as reader:
            start = 0
            for points in reader.chunk_iterator(chunk_points):
                yield start, points
                start += len(points)
    except DECODE_ERRORS as exc:
        raise not_las_error(path, exc) from exc


def _extra_params(las):
    """ExtraBytesParams that recreate the input's extra dimensions (*las*: data or header)."""
    params = []
    for dim in las.point_format.extra_dimensions:
        params.append(laspy.ExtraBytesParams(
            name=dim.name, type=dim.dtype, description=dim.description or "",
            offsets=dim.offsets, scales=dim.scales))
    return params


def _output_header(src, crs_wkt, point_format_id, extra):
    """The output header for input header *src*: LAS 1.4, *point_format_id*, *extra* dims."""
    header = laspy.LasHeader(point_format=point_format_id, version="1.4")
    header.offsets = src.offsets
    header.scales = src.scales
    header.file_source_id = src.file_source_id
    header.uuid = src.uuid
    header.system_identifier = src.system_identifier
    header.generating_software = "Urban Ground"
    # GPS week time or adjusted standard GPS time: the same numbers mean different instants
    header.global_encoding.gps_time_type = src.global_encoding.gps_time_type
    header.global_encoding.synthetic_return_numbers = src.global_encoding.synthetic_return_numbers
    # Carry every VLR but the ones laspy rebuilds (extra bytes) and, for formats 6-10,
    # the GeoTIFF keys, which LAS 1.4 replaces by a WKT record written below.
    geotiff_ids = {34735, 34736, 34737}
    crs = _crs_from_wkt(crs_wkt)
    for vlr in src.vlrs:
        if vlr.user_id == "LASF_Spec" and vlr.record_id == 4:
            continue
        if crs is not None and vlr.user_id == "LASF_Projection" and vlr.record_id in geotiff_ids | {2112}:
            continue
        header.vlrs.append(vlr)
    if crs is not None:
        header.add_crs(crs)
    for param in extra:
        header.add_extra_dim(param)
    return header


class ClassifiedLayout:
    """How input points become output points (shared by the whole-file and the chunked writer).

    Parameters
    ----------
    src_header : laspy.LasHeader, the input's
    crs_wkt : str or None
    input_has_classes : bool
        Whether any input point has a non-zero classification (then it is kept in
        ``original_classification``).
    """

    def __init__(self, src_header, crs_wkt, input_has_classes):
        self.src_format = src_header.point_format
        out_format = OUTPUT_POINT_FORMAT[src_header.point_format.id]
        standard = set(laspy.PointFormat(out_format).dimension_names)
        src_extra = _extra_params(src_header)
        # an input extra dimension named like a standard field of the output format (an
        # "overlap" or "gps_time" extra of a format 0-5 file) is kept under a new name
        self.extra_names = {}  # input extra dimension -> its name in the output
        taken = standard | {p.name for p in src_extra}
        for src_name, p in zip(src_header.point_format.extra_dimension_names, src_extra):
            if p.name in standard:
                name = f"{p.name}_extra"
                while name in taken:
                    name = f"{name}_extra"
                taken.add(name)
                p.name = name
            self.extra_names[src_name] = p.name
        extra_names = {p.name for p in src_extra}
        extra = list(src_extra)
        self.keep_original = ORIGINAL_CLASS_DIMENSION not in extra_names and bool(input_has_classes)
        if self.keep_original:
            extra.append(laspy.ExtraBytesParams(
                name=ORIGINAL_CLASS_DIMENSION, type=np.uint8,
                description="class before Urban Ground"))
        if REGION_DIMENSION not in extra_names:
            extra.append(laspy.ExtraBytesParams(
                name=REGION_DIMENSION, type=np.int32, description="Urban Ground region id"))
        self.header = _output_header(src_header, crs_wkt, out_format, extra)

    def convert(self, src, classification, region):
        """Output records for input records *src* (a LasData or a point record chunk)."""
        n = len(src)
        out = laspy.ScaleAwarePointRecord.zeros(n, header=self.header)
        out_dims = set(self.header.point_format.dimension_names)
        src_dims = list(self.src_format.standard_dimension_names)
        for name in src_dims:
            if name in out_dims:
                out[name] = src[name]
        # extra bytes as stored: through their scale and offset they would pass float64
        # and lose 64-bit integers or per-element offsets
        raw = src.points.array if hasattr(src, "points") else src.array
        for name, out_name in self.extra_names.items():
            out.array[out_name] = raw[name]
        if "scan_angle_rank" in src_dims:
            out["scan_angle"] = np.round(np.asarray(src["scan_angle_rank"], dtype=np.float64)
                                         / _SCAN_ANGLE_STEP_DEG).astype(np.int16)
        if self.keep_original:
            out[ORIGINAL_CLASS_DIMENSION] = np.asarray(src["classification"], dtype=np.uint8)
        out["classification"] = np.asarray(classification).astype(np.uint8)
        out[REGION_DIMENSION] = np.asarray(region).astype(np.int32)
        return out


def write_classified(path, cloud, classification, region, overwrite=True):
    """Write the classified cloud: every input point, in order, every dimension.

    Parameters
    ----------
    path : str or os.PathLike
        Output ``.las`` or ``.laz`` file (never the input file).
    cloud : PointCloud
        The cloud as read by :func:`read_cloud`.
    classification : array_like, shape (N,), integer 0-255
        Class code of each point (docs/method.md section 2).
    region : array_like, shape (N,), int32
        Region id of each point (-1: in no region).
    overwrite : bool
        Whether an existing output may be replaced.

    Notes
    -----
    Point formats 0-5 become 6-10 (0, 1 -> 6; 2, 3 -> 7; 4 -> 9; 5 -> 10). Their
    ``scan_angle_rank`` (whole degrees) becomes ``scan_angle`` (0.006 degree steps). The
    input's classification, when it has one, is kept in the extra dimension
    ``original_classification``. Extra dimensions are copied as stored (raw values, not
    through their scale and offset); one named like a standard field of the output format
    (``overlap``, ``gps_time`` of a format 0 file) is kept as ``<name>_extra``. VLRs, EVLRs
    and the GPS time type are kept. The file appears only once written whole.
    """
    path = os.fspath(path)
    if not path.lower().endswith(LAS_SUFFIXES):
        raise OutputError(f"Output '{path}' must end in .las or .laz.")
    check_output_path(path, inputs=[cloud.path], overwrite=overwrite)
    n = cloud.n_points
    classification = np.asarray(classification)
    region = np.asarray(region)
    if classification.shape != (n,) or region.shape != (n,):
        raise ValueError(f"classification and region must have shape ({n},), got "
                         f"{classification.shape} and {region.shape}")
    if classification.min(initial=0) < 0 or classification.max(initial=0) > 255:
        raise ValueError("classification codes must be in 0..255")

    src = cloud.las
    layout = ClassifiedLayout(src.header, cloud.crs_wkt, np.any(np.asarray(src.classification) != 0))
    out = laspy.LasData(layout.header)
    out.points = layout.convert(src, classification, region)
    if getattr(src, "evlrs", None):
        out.evlrs = src.evlrs
    with atomic_output(path) as tmp:
        try:
            out.write(tmp, do_compress=path.lower().endswith(".laz"))
        except (OSError, laspy.errors.LaspyException) as exc:
            raise OutputError(f"Could not write '{path}': {exc}") from exc
    return path
