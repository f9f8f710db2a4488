"""Classify a LAS/LAZ of any size in bounded memory: tiles with an overlap buffer, stitched.

1. *split*: one chunked pass over the file (laspy's chunk iterator) cuts it into strips
   ``tile_m`` wide across its longer horizontal side. Every point goes to the strip that
   owns it and to a neighbouring strip when it lies within ``overlap_m`` of the border,
   so each strip is classified with its surroundings. Strips are temporary uncompressed
   LAS files, with the file index of each of their points beside them.
2. *classify*: each strip on its own, one after another or on Dask
   (:mod:`urban_ground.core.executor`).
3. *stitch*: a point takes its class and region from the strip that owns it. Region ids
   are made global, and two regions that share a point in an overlap are one region
   (connected components of those pairs, scipy.sparse.csgraph).
4. *write*: a second chunked pass writes the output in input order with every dimension.

Peak memory: one strip being classified plus 5 bytes per point of the file (class and
region), whatever the file size. Strips, not a 2-D grid, because the classifier needs the
street under the trajectory in every tile and a strip across a street always holds it.
Complexity O(N) I/O plus the classifier's cost per strip.
"""
import glob
import os
import shutil
import tempfile
import time

import laspy
import numpy as np

from .errors import InputError, OutputError
from .io.atomic import atomic_output, check_output_path
from .io.las import DECODE_ERRORS

__all__ = ["classify_scan", "classify_large", "classify_strip", "memory_needed_mb", "available_memory_mb",
           "too_big_for_memory", "DEFAULT_STRIP_M", "default_strip_m"]

_LAS_SUFFIXES = (".las", ".laz")
#: peak memory of the in-memory classifier per point (bench/perf.json: 1.22 KB at 1.6 M
#: points, 1.18 KB at 5 M), with a margin
_BYTES_PER_POINT = 1400
#: share of the available memory a run may plan to use
_MEMORY_SHARE = 0.8
#: strip width when strips are used without one being given: about 1.7 M points of a
#: street scan (2.4 GB peak). Each strip also reads its *overlap_m* of context on both
#: sides, which 120 m strips pay with 8 % more points and 60 m strips with 17 %
#: (bench/perf.py --sizes 16 --strip-m: 16.4 M points in 337 s against 382 s).
#: :func:`default_strip_m` narrows it for a scan too dense for this machine's memory.
DEFAULT_STRIP_M = 120.0
#: the narrowest strip :func:`default_strip_m` chooses
_MIN_STRIP_M = 15.0


def memory_needed_mb(n_points):
    """Estimated peak memory (MB) of classifying *n_points* in one piece."""
    return 200.0 + n_points * _BYTES_PER_POINT / 2 ** 20


def available_memory_mb():
    """Memory this process can still use (MB): ``URBAN_GROUND_MEMORY_MB`` if set, else the
    kernel's MemAvailable (None where unknown)."""
    env = os.environ.get("URBAN_GROUND_MEMORY_MB", "").strip()
    if env:
        try:
            return float(env)
        except ValueError:
            raise InputError(f"URBAN_GROUND_MEMORY_MB must be a number of megabytes, not {env!r}") from None
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        return None
    return None


def too_big_for_memory(path):
    """A one-line reason when classifying *path* in one piece would not fit in memory, else None."""
    from .io import read_header

    n = read_header(path).point_count
    need, have = memory_needed_mb(n), available_memory_mb()
    if have is None or need <= _MEMORY_SHARE * have:
        return None
    return (f"'{os.path.basename(os.fspath(path))}' has {n} points: classifying it in one piece needs about "
            f"{need / 1024:.1f} GB, more than the {have / 1024:.1f} GB available")


def default_strip_m(path, overlap_m=5.0):
    """Strip width (m) for *path* when none is given: :data:`DEFAULT_STRIP_M`, halved (down
    to 15 m) while a strip of the file's mean density along its longer side, with its
    context, would need more than the memory available (:func:`memory_needed_mb`).
    Halving keeps the strips' borders on whole multiples of the wider width."""
    from .io import read_header

    header = read_header(path)
    lo, hi = np.asarray(header.mins[:2], dtype=np.float64), np.asarray(header.maxs[:2], dtype=np.float64)
    length_m = max(float(np.max(hi - lo)), 1e-9)
    have = available_memory_mb()
    width = DEFAULT_STRIP_M
    while have is not None and width / 2 >= max(_MIN_STRIP_M, 2 * overlap_m + 1e-9):
        points = header.point_count * min(1.0, (width + 2 * overlap_m) / length_m)
        if memory_needed_mb(points) <= _MEMORY_SHARE * have:
            break
        width /= 2
    return width


def _strip_edges(header, tile_m):
    """Axis (0: x, 1: y), origin and number of strips of *tile_m* across the longer side."""
    lo, hi = np.asarray(header.mins[:2], dtype=np.float64), np.asarray(header.maxs[:2], dtype=np.float64)
    axis = int(np.argmax(hi - lo))
    origin = np.floor(lo[axis] / tile_m) * tile_m  # whole multiples: the same strips for any cut
    n = max(1, int(np.ceil((hi[axis] - origin) / tile_m + 1e-9)))
    return axis, origin, n


def classify_strip(strip_path, trajectory, params, result_path, origin=None, progress=None):
    """Classify one strip file and save its classes and regions to *result_path* (.npz).

    *origin*: the whole file's local origin (``io.read_cloud``), so that the strip is
    classified in the same coordinates as the file would be in one piece.

    Returns the classifier's messages. A strip the trajectory does not cross is classified
    without it (said in the messages).
    """
    from .classify import classify_cloud
    from .io import read_cloud

    from . import classes as C

    cloud = read_cloud(strip_path, origin=origin)
    messages = []
    try:
        try:
            res = classify_cloud(cloud, trajectory, params, progress)
        except InputError as exc:
            if trajectory is None:
                raise
            messages.append(f"classified without the trajectory ({exc})")
            res = classify_cloud(cloud, None, params, progress)
    except InputError as exc:
        # a sliver at the end of the survey (a few points, no street): its points are kept
        # and called 'other' rather than failing the whole file
        messages.append(f"could not be classified ({exc}); its {cloud.n_points} points are 'other'")
        np.savez(result_path, classification=np.full(cloud.n_points, C.OTHER, dtype=np.uint8),
                 region=np.full(cloud.n_points, -1, dtype=np.int32))
        return messages
    np.savez(result_path, classification=res.classification, region=res.region)
    return messages + list(res.messages)


def _split(path, work, tile_m, overlap_m, chunk_points, progress):
    """Pass 1: write the strips. Returns (strip paths, index paths, n points, has classes,
    header, strip numbers): only the strips that got points, in order along the axis."""
    from .io.las import _not_las

    try:
        reader = laspy.open(path)
    except DECODE_ERRORS as exc:
        raise _not_las(path, exc) from exc
    with reader:
        header = reader.header
        axis, origin, n_strips = _strip_edges(header, tile_m)
        total = header.point_count
        writers, index_files, paths = {}, {}, {}
        has_classes = False
        start = 0
        try:
            for points in reader.chunk_iterator(chunk_points):
                u = np.asarray(points.x if axis == 0 else points.y, dtype=np.float64)
                owner = np.clip(np.floor((u - origin) / tile_m).astype(np.int64), 0, n_strips - 1)
                within = u - (origin + owner * tile_m)
                has_classes = has_classes or bool(np.any(np.asarray(points.classification) != 0))
                for shift in (0, -1, 1):  # the owner, then the buffers of the two neighbours
                    if shift == 0:
                        member = np.ones(len(u), dtype=bool)
                    elif shift < 0:
                        member = (within < overlap_m) & (owner > 0)
                    else:
                        member = (within > tile_m - overlap_m) & (owner < n_strips - 1)
                    strip = owner + shift
                    for s in np.unique(strip[member]):
                        sel = np.flatnonzero(member & (strip == s))
                        if s not in writers:
                            paths[s] = os.path.join(work, f"strip_{s:05d}.las")
                            writers[s] = laspy.open(paths[s], mode="w", header=_strip_header(header),
                                                    do_compress=False)
                            index_files[s] = open(os.path.join(work, f"strip_{s:05d}.idx"), "wb")
                        writers[s].write_points(points[sel])
                        # owned points keep their index, buffer points are stored as -(i + 1)
                        idx = start + sel
                        index_files[s].write((idx if shift == 0 else -idx - 1).astype(np.int64).tobytes())
                start += len(u)
                if progress:
                    progress(start / max(total, 1))
        except DECODE_ERRORS as exc:
            raise InputError(f"Input '{path}' could not be read to the end ({exc}); copy or export it "
                             f"again.") from exc
        finally:
            for w in writers.values():
                w.close()
            for f in index_files.values():
                f.close()
    if start != total:
        raise InputError(f"Input '{path}' is truncated or its header is wrong: the header says {total} points, "
                         f"the file holds {start}; copy or export it again.")
    order = sorted(paths)
    return ([paths[s] for s in order], [paths[s][:-4] + ".idx" for s in order], total, has_classes, header,
            [int(s) for s in order])


def _strip_header(header):
    out = laspy.LasHeader(point_format=header.point_format, version=header.version)
    out.offsets = header.offsets
    out.scales = header.scales
    for vlr in header.vlrs:
        out.vlrs.append(vlr)
    return out


def _stitch(n, index_paths, result_paths):
    """Pass 3: class and global region of every point (owner strip), regions joined across overlaps."""
    from scipy import sparse
    from scipy.sparse import csgraph

    cls = np.zeros(n, dtype=np.uint8)
    region = np.full(n, -1, dtype=np.int64)
    owned = np.zeros(n, dtype=bool)
    shared_idx, shared_region = [], []
    offset = 0
    for idx_path, res_path in zip(index_paths, result_paths):
        idx = np.fromfile(idx_path, dtype=np.int64)
        with np.load(res_path) as res:
            c, r = res["classification"], res["region"].astype(np.int64)
        if len(c) != len(idx):
            raise OutputError(f"Strip result '{res_path}' has {len(c)} points, its strip {len(idx)}.")
        g = np.where(r >= 0, r + offset, -1)
        own = idx >= 0
        cls[idx[own]] = c[own]
        region[idx[own]] = g[own]
        owned[idx[own]] = True
        shared_idx.append(-idx[~own] - 1)
        shared_region.append(g[~own])
        offset += int(r.max()) + 1 if len(r) else 0
    if not owned.all():
        raise OutputError(f"{int((~owned).sum())} points were in no strip; this is a bug, please report it.")
    a = np.concatenate(shared_region) if shared_region else np.zeros(0, dtype=np.int64)
    b = region[np.concatenate(shared_idx)] if shared_idx else np.zeros(0, dtype=np.int64)
    ok = (a >= 0) & (b >= 0)
    graph = sparse.coo_matrix((np.ones(int(ok.sum()), dtype=np.int8), (a[ok], b[ok])), shape=(offset, offset))
    n_joined, comp = csgraph.connected_components(graph, directed=False)
    has = region >= 0
    # compact ids 0..R-1 over the regions that own points
    used = np.zeros(n_joined, dtype=bool)
    used[comp[region[has]]] = True
    new_id = np.cumsum(used) - 1
    out = np.full(n, -1, dtype=np.int32)
    out[has] = new_id[comp[region[has]]]
    return cls, out, offset - n_joined


def classify_large(input_path, output_path, trajectory=None, params=None, tile_m=None, overlap_m=5.0,
                   scheduler=None, progress=None, overwrite=True, work_dir=None, chunk_points=1_000_000):
    """Classify a LAS/LAZ of any size strip by strip; write the classified cloud.

    Parameters
    ----------
    input_path, output_path : str
    trajectory : str or Trajectory, optional
    params : ClassifierParams, optional
    tile_m : float, optional
        Strip width in metres (default :func:`default_strip_m`: 120 m, about 1.7 M points
        of a mobile street scan, which the classifier handles in 2.5 GB; narrower where the
        scan is too dense for the memory available).
    overlap_m : float
        Buffer each strip sees beyond its borders (default 5 m: more than the 1 m curb
        profile bins, the 2 m ramp runs and a flight of stairs, so objects at a border are
        classified with their surroundings).
    scheduler : None, "local" or a Dask scheduler address (see core/executor.py); with
        an address, *work_dir* must be on a file system the workers share.
    progress : callable(float), optional; may raise ``Cancelled``
    work_dir : str, optional
        Where the temporary strips go (default: beside the output).
    chunk_points : int
        Points read per chunk in the two passes over the file.

    Returns
    -------
    dict: points, strips, regions_joined (regions merged across strip borders), seconds (per
    pass), class_counts ((256,) points per class code), messages
    """
    from .executor import run_tasks
    from .io.las import ClassifiedLayout, _header_crs_wkt, _local_origin

    if tile_m is None:
        tile_m = default_strip_m(input_path, overlap_m)
    if not tile_m > 0:
        raise InputError(f"tile_m must be > 0 m, got {tile_m}")
    if not 0 <= overlap_m < tile_m / 2:
        raise InputError(f"overlap_m must be between 0 and half the strip width ({tile_m / 2} m), got {overlap_m}")
    output_path = os.fspath(output_path)
    if not output_path.lower().endswith(_LAS_SUFFIXES):
        raise OutputError(f"Output '{output_path}' must end in .las or .laz.")
    check_output_path(output_path, inputs=[input_path], overwrite=overwrite)
    from .io import read_header

    header = read_header(input_path)
    if header.point_count == 0:
        raise InputError(f"Input '{input_path}' holds no points (its header says 0); give a cloud with points.")
    crs_wkt = _header_crs_wkt(header, input_path)
    parent = work_dir or os.path.dirname(os.path.abspath(output_path))
    work = tempfile.mkdtemp(prefix=".urban_ground_strips_", dir=parent)
    seconds = {}

    def part(lo, hi):
        return (lambda f: progress(lo + (hi - lo) * f)) if progress else None

    try:
        t0 = time.perf_counter()
        strips, indices, n, has_classes, header, _ = _split(input_path, work, tile_m, overlap_m, chunk_points,
                                                            part(0.0, 0.1))
        seconds["split"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        results = [p[:-4] + ".npz" for p in strips]
        # every strip in the file's own local frame
        origin = _local_origin(header)
        messages = run_tasks(classify_strip, [(p, trajectory, params, r, origin) for p, r in zip(strips, results)],
                             scheduler=scheduler, progress=part(0.1, 0.9), task_progress=True)
        seconds["classify"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        cls, region, joined = _stitch(n, indices, results)
        seconds["stitch"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        layout = ClassifiedLayout(header, crs_wkt, has_classes)
        write = part(0.95, 1.0)
        with atomic_output(output_path) as tmp:
            with laspy.open(input_path) as reader, laspy.open(
                    tmp, mode="w", header=layout.header, do_compress=output_path.lower().endswith(".laz")) as writer:
                start = 0
                for points in reader.chunk_iterator(chunk_points):
                    stop = start + len(points)
                    writer.write_points(layout.convert(points, cls[start:stop], region[start:stop]))
                    start = stop
                    if write:
                        write(start / n)
                if reader.header.evlrs:
                    writer.write_evlrs(reader.header.evlrs)
        seconds["write"] = time.perf_counter() - t0
    finally:
        shutil.rmtree(work, ignore_errors=True)
    log_lines = [f"strip {i + 1}: {m}" for i, msgs in enumerate(messages) for m in msgs]
    return {"points": int(n), "strips": len(strips), "strip_m": float(tile_m), "regions_joined": int(joined),
            "seconds": seconds,
            "class_counts": np.bincount(cls, minlength=256), "messages": log_lines}


def classify_scan(input_path, output_path, trajectory=None, params=None, tile_m=None, overlap_m=5.0,
                  scheduler=None, progress=None, overwrite=True, on_guard=None, worker=False):
    """Classify one scan in one piece, or in strips when asked (*tile_m* or *scheduler*) or
    when it would not fit in memory; the one decision behind the CLI, the audit and
    ``urbanground:classify``. *on_guard(reason)* is called, before any work, when the
    memory guard chooses strips.

    Returns
    -------
    dict: points, class_counts ((256,)), messages, strips (0: one piece), regions_joined,
    seconds (wall), stage_seconds (the classifier's stages, one piece only), guard (the
    reason strips were chosen without being asked, or None)

    With *worker*, all of it runs in a separate Python process (core.worker): a native
    crash there is a :class:`~urban_ground.core.errors.WorkerCrashed` error here, and the
    partial output and strip folders it left are removed.
    """
    if worker:
        from .worker import run_in_worker

        folder = os.path.dirname(os.path.abspath(output_path))
        stem, suffix = os.path.splitext(os.path.basename(output_path))
        kwargs = dict(input_path=input_path, output_path=output_path, trajectory=trajectory, params=params,
                      tile_m=tile_m, overlap_m=overlap_m, scheduler=scheduler, overwrite=overwrite)
        return run_in_worker(classify_scan, kwargs, progress=progress,
                             callbacks={"on_guard": on_guard} if on_guard else None,
                             cleanup=[os.path.join(folder, f".{glob.escape(stem)}.*.partial{suffix}"),
                                      os.path.join(folder, ".urban_ground_strips_*")])
    guard = None if (tile_m or scheduler) else too_big_for_memory(input_path)
    if guard and on_guard:
        on_guard(guard)
    if tile_m or scheduler or guard:
        t0 = time.perf_counter()
        res = classify_large(input_path, output_path, trajectory=trajectory, params=params,
                             tile_m=tile_m, overlap_m=overlap_m, scheduler=scheduler,
                             progress=progress, overwrite=overwrite)
        return dict(res, seconds=time.perf_counter() - t0, stage_seconds={}, guard=guard)
    from .classify import classify_file

    result = classify_file(input_path, output_path, trajectory=trajectory, params=params, progress=progress,
                           overwrite=overwrite)
    return {"points": len(result.classification), "class_counts": np.bincount(result.classification, minlength=256),
            "messages": list(result.messages), "strips": 0, "regions_joined": 0,
            "seconds": sum(result.seconds.values()), "stage_seconds": result.seconds, "guard": None}
