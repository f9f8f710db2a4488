"""Accessibility layers from a classified cloud (docs/method.md section 4), QGIS-free.

:func:`extract_features` turns classified points into one record per real object (curbs,
stairs, steps, sidewalks, ramps, roads, barriers) with measured attributes and the
compliance of a standard profile; :func:`extract_file` reads a classified LAS/LAZ and
writes them to a GeoPackage.
"""
import logging

import numpy as np
import shapely

from ..errors import InputError
from ..parallel import pipeline_memory
from .schema import CODED_VALUES, LAYERS, layer_fields
from .standards import STANDARD_IDS, load_standard

__all__ = ["LAYERS", "CODED_VALUES", "layer_fields", "STANDARD_IDS", "load_standard", "extract_features",
           "extract_file", "FEATURE_STAGES"]

log = logging.getLogger(__name__)

#: stage -> share of the progress
FEATURE_STAGES = {"curbs": 0.25, "stairs": 0.15, "sidewalks": 0.35, "ramps": 0.1, "roads": 0.1, "barriers": 0.05}


@pipeline_memory()
def extract_features(xyz, classification, standard="iso21542", progress=None):
    """All accessibility layers of a classified cloud, in its local frame.

    Parameters
    ----------
    xyz : ndarray (N, 3), local coordinates (m)
    classification : ndarray (N,), class codes of docs/method.md section 2
    standard : str or Standard
        A profile id (see :data:`STANDARD_IDS`) or a path to a profile JSON.
    progress : callable(float), optional; may raise ``Cancelled``

    Returns
    -------
    dict layer -> list of records (dict with ``geometry`` in the local frame and the
    fields of :data:`LAYERS`).
    """
    from . import barriers, curbs, ramps, roads, sidewalks, stairs

    std = standard if hasattr(standard, "value") else load_standard(standard)
    xyz = np.asarray(xyz, dtype=np.float64)
    cls = np.asarray(classification)
    if xyz.ndim != 2 or xyz.shape[1] != 3 or len(xyz) != len(cls):
        raise ValueError("xyz must have shape (N, 3) and classification (N,)")
    from .. import classes as C

    if not np.isin(cls, (C.ROAD, C.SIDEWALK)).any():
        raise InputError("The cloud has no road or sidewalk points (classes 11, 64): classify it first "
                         "with 'python -m urban_ground classify' or urbanground:classify.")
    done = [0.0]

    def stage(name):
        if progress:
            progress(min(1.0, done[0]))
        done[0] += FEATURE_STAGES[name]

    out = {}
    stage("curbs")
    out["curbs"] = curbs.extract_curbs(xyz, cls, std)
    stage("stairs")
    out["stairs"], out["steps"] = stairs.extract_stairs(xyz, cls, std)
    stage("sidewalks")
    out["sidewalks"] = sidewalks.extract_sidewalks(xyz, cls, std)
    stage("ramps")
    out["ramps"] = ramps.extract_ramps(xyz, cls, out["curbs"], std)
    stage("roads")
    out["roads"] = roads.extract_roads(xyz, cls)
    stage("barriers")
    out["barriers"] = barriers.extract_barriers(out, std)
    for rec in out["barriers"]:
        rec["geometry"] = shapely.Point(rec["xy"])
    for rec in out["steps"]:
        rec["stair_fid"] = rec["stair_index"] + 1
    if progress:
        progress(1.0)
    return out


def to_crs_frame(layers, origin):
    """Records with geometries moved from the local frame to the CRS (adds *origin*), and
    elevations (``level_z_m``) to the cloud's vertical datum."""
    ox, oy, oz = (float(v) for v in origin)
    moved = {}
    for name, recs in layers.items():
        moved[name] = []
        for rec in recs:
            rec = dict(rec)
            rec["geometry"] = shapely.transform(rec["geometry"], lambda c: c + np.array([ox, oy]))
            if rec.get("level_z_m") is not None:
                rec["level_z_m"] = round(rec["level_z_m"] + oz, 3)
            for key in ("xy", "narrowest_xy"):
                if key in rec:
                    rec[key] = np.asarray(rec[key]) + np.array([ox, oy])
            moved[name].append(rec)
    return moved


def extract_cloud(cloud, standard="iso21542", progress=None):
    """Extract every layer of a classified PointCloud (as read by ``io.read_cloud``);
    *standard*: an id, a path or a Standard.

    Returns (layers in the CRS frame, the Standard).
    """
    std = load_standard(standard)
    if cloud.crs_is_geographic:
        raise InputError(f"Input '{cloud.path}' is in a geographic CRS (degrees); measurements need metres: "
                         f"reproject it to a projected CRS first.")
    cls = np.asarray(cloud.las.classification)
    return to_crs_frame(extract_features(cloud.xyz, cls, std, progress), cloud.origin), std


def extract_cloud_file(classified_path, standard="iso21542", progress=None, tile_m=None, scheduler=None):
    """Read a classified LAS/LAZ and extract every layer.

    With *tile_m* (m), or when the file is too big to handle in one piece in the memory
    available, the layers are extracted strip by strip and stitched
    (:func:`urban_ground.core.features.strips.extract_large`): memory is then set by the
    strip, not the file. *scheduler*: where the strips go (core/executor.py).

    Returns (layers in the CRS frame, the Standard, the cloud's CRS as WKT or None).
    """
    from ..io import read_cloud
    from ..stream import too_big_for_memory

    std = load_standard(standard)  # a bad profile is reported before the cloud is read
    asked = tile_m is not None or scheduler is not None
    reason = None if asked else too_big_for_memory(classified_path)
    if asked or reason:
        from .strips import extract_large

        if reason:
            log.info("%s: the layers are extracted in strips", reason)
        layers, std, crs_wkt, _ = extract_large(classified_path, std, tile_m=tile_m, scheduler=scheduler,
                                                progress=progress)
        return layers, std, crs_wkt
    cloud = read_cloud(classified_path)
    layers, _ = extract_cloud(cloud, std, progress)
    return layers, std, cloud.crs_wkt


def write_layers(path, layers, crs_wkt=None, overwrite=True, schema=None):
    """Write every layer of *schema* (default :data:`LAYERS`; empty ones too) to a
    GeoPackage, atomically. *layers*: layer -> records with a ``geometry``."""
    from ..io.vector import write_gpkg

    schema = LAYERS if schema is None else schema
    write_gpkg(path, {k: [(r["geometry"], r) for r in layers.get(k, [])] for k in schema}, schema, crs_wkt,
               overwrite=overwrite)


def extract_file(classified_path, output_path, standard="iso21542", progress=None, overwrite=True, tile_m=None,
                 scheduler=None):
    """Read a classified LAS/LAZ, extract every layer and write them to a GeoPackage
    (*tile_m*, *scheduler*: see :func:`extract_cloud_file`).

    Returns the layers (CRS frame), the standard used and the CRS (WKT).
    """
    from ..io import check_output_path

    check_output_path(output_path, inputs=[classified_path], overwrite=overwrite)
    layers, std, crs_wkt = extract_cloud_file(classified_path, standard, progress, tile_m=tile_m, scheduler=scheduler)
    write_layers(output_path, layers, crs_wkt, overwrite=overwrite)
    for name in LAYERS:
        log.info("%s: %d features", name, len(layers.get(name, [])))
    return layers, std, crs_wkt


__all__ += ["to_crs_frame", "extract_cloud", "extract_cloud_file", "write_layers"]
