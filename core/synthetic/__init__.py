"""Synthetic MLS street scenes with ground truth.

A scene is laid out as a labelled mesh (:mod:`.scenes`), scanned by a simulated
two-head profile scanner driving along the street (:mod:`.scanner`, open3d ray casting:
density falls with range, objects occlude), then placed in a projected CRS at a UTM-sized
offset with a random street azimuth. Deterministic for a given seed.

Outputs (:func:`write_scene`):

- ``scene.laz``: LAS 1.2 point format 1 as a scanner delivers it (intensity, gps_time,
  scan angle, head as point_source_id), classification 0, CRS recorded; no truth inside.
- ``trajectory.csv``: ``time,x,y,z`` of the scanner.
- ``truth.laz``: the same points in the same order, LAS 1.4 point format 6, with the true
  class (docs/method.md section 2) in ``classification`` and an extra dimension ``object_id``.
- ``objects.json``: every staircase, curb, sidewalk, ramp, road and obstacle with its
  measurements, in the file's CRS.
"""
import dataclasses
import json
import os

import laspy
import numpy as np

from .. import classes as C
from ..errors import InputError
from ..io.atomic import atomic_output, check_output_path
from ..io.trajectory import Trajectory, write_trajectory_csv
from .grammar import PLACE_KINDS, build_random_layout, scan_layout
from .scanner import ScannerConfig, scan
from .scenes import SCENE_KINDS, build_layout

__all__ = ["SCENE_KINDS", "PLACE_KINDS", "ScannerConfig", "SyntheticScene", "generate_scene",
           "generate_random_scene", "assemble_scene", "write_scene", "DEFAULT_CRS_EPSG", "DEFAULT_ORIGIN"]

#: ETRS89 / UTM zone 29N, where the paper's scans were taken (Galicia)
DEFAULT_CRS_EPSG = 25829
#: a local origin of UTM size, so precision bugs show (easting, northing, height in m)
DEFAULT_ORIGIN = (527_000.0, 4_677_000.0, 40.0)


@dataclasses.dataclass
class SyntheticScene:
    """A scanned scene. Coordinates are absolute, float64, in ``crs_epsg``."""

    kind: str
    seed: int
    xyz: np.ndarray            # (N, 3)
    truth: np.ndarray          # (N,) uint8 class codes
    object_id: np.ndarray      # (N,) int32, -1 where none
    intensity: np.ndarray      # (N,) uint16
    gps_time: np.ndarray       # (N,) float64
    scan_angle_deg: np.ndarray  # (N,) float32
    head: np.ndarray           # (N,) uint8
    trajectory_time: np.ndarray  # (M,)
    trajectory_xyz: np.ndarray   # (M, 3)
    objects: dict
    crs_epsg: int
    origin: tuple
    azimuth_deg: float

    @property
    def n_points(self):
        return len(self.xyz)

    def class_counts(self):
        codes, counts = np.unique(self.truth, return_counts=True)
        return {C.CLASS_NAMES.get(int(c), str(int(c))): int(n) for c, n in zip(codes, counts)}


def _transform_objects(obj, rot, origin):
    """Apply the scene-to-world placement to every coordinate list in *obj*."""
    if isinstance(obj, dict):
        out = {}
        for key, val in obj.items():
            if key in ("footprint", "line", "xy"):
                arr = np.asarray(val, dtype=np.float64)
                xy = arr[..., :2] @ rot.T + origin[:2]
                if arr.shape[-1] == 3:
                    arr = np.concatenate([xy, arr[..., 2:] + origin[2]], axis=-1)
                else:
                    arr = xy
                out[key] = np.round(arr, 4).tolist()
            elif key.endswith("_z_m"):
                out[key] = float(val) + float(origin[2])
            else:
                out[key] = _transform_objects(val, rot, origin)
        return out
    if isinstance(obj, list):
        return [_transform_objects(v, rot, origin) for v in obj]
    return obj


def generate_scene(kind="street", seed=1, length_m=100.0, scanner=None, origin=DEFAULT_ORIGIN,
                   crs_epsg=DEFAULT_CRS_EPSG, azimuth_deg=None, progress=None):
    """Lay out, scan and place a synthetic street scene.

    Parameters
    ----------
    kind : str
        One of :data:`SCENE_KINDS`.
    seed : int
        Seed of every random choice (layout, azimuth, noise): same seed, same scene.
    length_m : float
        Street length; the default street gives about 1 M points.
    scanner : ScannerConfig, optional
    origin : (float, float, float)
        World coordinates of the scene's start.
    crs_epsg : int
        Projected CRS the coordinates are in.
    azimuth_deg : float, optional
        Compass direction of the street axis; random by seed when None.
    progress : callable(float), optional
        Called with the fraction done; may raise :class:`~urban_ground.core.errors.Cancelled`.

    Returns
    -------
    SyntheticScene
    """
    if kind not in SCENE_KINDS:
        raise InputError(f"Unknown scene type '{kind}'; choose one of: {', '.join(SCENE_KINDS)}.")
    if not 20.0 <= float(length_m) <= 2000.0:
        raise InputError(f"Scene length {length_m} m is out of range; give 20 to 2000 m.")
    rng = np.random.default_rng(seed)
    layout = build_layout(kind, rng, length_m)
    vertices, triangles = layout.mesh.arrays()[:2]
    if progress:
        progress(0.05)
    hits = scan(vertices, triangles, layout.path_xyz, scanner or ScannerConfig(), rng=rng,
                start_time_s=float(rng.uniform(3.0e5, 5.0e5)),
                progress=(lambda f: progress(0.05 + 0.9 * f)) if progress else None)

    record = {"length_m": float(length_m), "scanner": dataclasses.asdict(scanner or ScannerConfig())}
    scene = assemble_scene(kind, seed, layout, hits, rng, origin, crs_epsg, azimuth_deg, record)
    if progress:
        progress(1.0)
    return scene


def generate_random_scene(seed, place=None, origin=DEFAULT_ORIGIN, crs_epsg=DEFAULT_CRS_EPSG, azimuth_deg=None,
                          progress=None):
    """Draw a place from the layout grammar (:mod:`.grammar`), scan and place it.

    Everything is drawn from *seed*: the kind of place (one of :data:`PLACE_KINDS`), its
    cross-section, stairs, ramps and furniture, the scanner (vehicle, backpack, trolley,
    standing), its density and path, the azimuth. ``scene.kind`` is the kind of place;
    ``objects["scene"]`` keeps ``place_params`` (what was drawn) and ``scan`` (the plan, with
    ``trajectory_delivered``: False where the survey would come without its trajectory).

    Parameters
    ----------
    seed : int
    place : str, optional
        Force the kind of place; the seed still draws everything else.
    origin, crs_epsg, azimuth_deg, progress
        As in :func:`generate_scene`.

    Returns
    -------
    SyntheticScene
    """
    if place is not None and place not in PLACE_KINDS:
        raise InputError(f"Unknown kind of place '{place}'; choose one of: {', '.join(PLACE_KINDS)}.")
    rng = np.random.default_rng(seed)
    drawn = build_random_layout(rng, place)
    if progress:
        progress(0.05)
    hits = scan_layout(drawn, rng, progress=(lambda f: progress(0.05 + 0.9 * f)) if progress else None)
    record = {"length_m": float(drawn.layout.length_m), "scanner": dataclasses.asdict(drawn.plan.config),
              "grammar": "random", "place": drawn.layout.kind, "place_params": drawn.params,
              "scan": drawn.plan.record()}
    scene = assemble_scene(drawn.layout.kind, seed, drawn.layout, hits, rng, origin, crs_epsg, azimuth_deg, record)
    if progress:
        progress(1.0)
    return scene


def assemble_scene(kind, seed, layout, hits, rng, origin, crs_epsg, azimuth_deg, record):
    """Place a scanned layout in the world and label its points (the last step of every generator).

    Parameters
    ----------
    kind : str
        The scene's kind (a fixed kind or a kind of place of the layout grammar).
    seed : int
    layout : Layout
    hits : ScanHits
    rng : numpy.random.Generator
        Draws the azimuth when *azimuth_deg* is None (after the scan's draws).
    origin : (float, float, float)
    crs_epsg : int
    azimuth_deg : float or None
    record : dict
        ``length_m`` and ``scanner`` of ``objects["scene"]``, then any further keys (kept in order).

    Returns
    -------
    SyntheticScene
    """
    labels, objects = layout.mesh.arrays()[2:]
    if azimuth_deg is None:
        azimuth_deg = float(rng.uniform(0.0, 360.0))
    # scene +x points to the compass azimuth; rotation about the scene origin
    a = np.radians(90.0 - azimuth_deg)
    rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    origin = np.asarray(origin, dtype=np.float64)

    def place(xyz):
        out = np.empty_like(xyz)
        out[:, :2] = xyz[:, :2] @ rot.T + origin[:2]
        out[:, 2] = xyz[:, 2] + origin[2]
        return out

    tri_label = labels[hits.triangle]
    reflectance = np.where(np.isin(tri_label, (C.ROAD,)), 0.25, 0.45)
    reflectance = np.where(tri_label == C.OTHER, 0.6, reflectance)
    intensity = np.clip(65535 * reflectance * (0.3 + 0.7 * hits.incidence_cos)
                        / (1.0 + (hits.range_m / 30.0) ** 2), 1, 65535).astype(np.uint16)
    objs = _transform_objects(layout.objects, rot, origin)
    for group in objs.values():
        for rec in group:
            if "ascent_azimuth_deg" in rec:
                rec["ascent_azimuth_deg"] = float((rec["ascent_azimuth_deg"] + azimuth_deg - 90.0) % 360.0)
    scene = SyntheticScene(
        kind=kind, seed=int(seed), xyz=place(hits.xyz), truth=tri_label.astype(np.uint8),
        object_id=objects[hits.triangle].astype(np.int32), intensity=intensity, gps_time=hits.gps_time,
        scan_angle_deg=hits.scan_angle_deg, head=hits.head, trajectory_time=hits.trajectory_time,
        trajectory_xyz=place(hits.trajectory_xyz), objects=objs, crs_epsg=int(crs_epsg),
        origin=tuple(float(v) for v in origin), azimuth_deg=float(azimuth_deg))
    scene.objects["scene"] = {
        "kind": kind, "seed": int(seed), "length_m": record["length_m"], "crs": f"EPSG:{crs_epsg}",
        "origin": list(scene.origin), "street_azimuth_deg": scene.azimuth_deg,
        "n_points": scene.n_points, "class_counts": scene.class_counts(),
        "scanner": record["scanner"],
    }
    scene.objects["scene"].update({k: v for k, v in record.items() if k not in ("length_m", "scanner")})
    return scene


def _las_header(version, point_format, scene, extra=()):
    """A LAS header for *scene*'s files: offsets at its origin, millimetre scales, its CRS."""
    import pyproj  # Debian's, imported only where a CRS is written (as core.io.las does)

    header = laspy.LasHeader(point_format=point_format, version=version)
    header.offsets = np.floor(np.asarray(scene.origin))
    header.scales = np.array([0.001, 0.001, 0.001])
    header.system_identifier = "Urban Ground synthetic MLS"
    header.generating_software = "Urban Ground sample scene"
    header.add_crs(pyproj.CRS.from_epsg(scene.crs_epsg))
    for param in extra:
        header.add_extra_dim(param)
    return header


def write_scene(scene, output_dir, overwrite=True):
    """Write a scene's files into *output_dir* (created if missing); return their paths.

    Every file is written atomically.
    """
    output_dir = os.fspath(output_dir)
    try:
        os.makedirs(output_dir, exist_ok=True)
    except OSError as exc:
        raise InputError(f"Cannot create output folder '{output_dir}' ({exc}); choose another.") from exc
    paths = {name: os.path.join(output_dir, fname) for name, fname in (
        ("scene", "scene.laz"), ("trajectory", "trajectory.csv"), ("truth", "truth.laz"),
        ("objects", "objects.json"))}
    for path in paths.values():
        check_output_path(path, overwrite=overwrite)

    las = laspy.LasData(_las_header("1.2", 1, scene))
    las.x, las.y, las.z = scene.xyz[:, 0], scene.xyz[:, 1], scene.xyz[:, 2]
    las.intensity = scene.intensity
    las.gps_time = scene.gps_time
    las.return_number = np.ones(scene.n_points, dtype=np.uint8)
    las.number_of_returns = np.ones(scene.n_points, dtype=np.uint8)
    las.scan_angle_rank = np.clip(np.round(scene.scan_angle_deg), -90, 90).astype(np.int8)
    las.point_source_id = scene.head.astype(np.uint16)
    with atomic_output(paths["scene"]) as tmp:
        las.write(tmp, do_compress=True)

    truth = laspy.LasData(_las_header("1.4", 6, scene, [laspy.ExtraBytesParams(
        name="object_id", type=np.int32, description="synthetic object id")]))
    truth.x, truth.y, truth.z = scene.xyz[:, 0], scene.xyz[:, 1], scene.xyz[:, 2]
    truth.gps_time = scene.gps_time
    truth.classification = scene.truth
    truth.object_id = scene.object_id
    with atomic_output(paths["truth"]) as tmp:
        truth.write(tmp, do_compress=True)

    write_trajectory_csv(paths["trajectory"], Trajectory(xyz=scene.trajectory_xyz, time=scene.trajectory_time))
    with atomic_output(paths["objects"]) as tmp:
        with open(tmp, "w", encoding="utf-8") as fh:
            json.dump(scene.objects, fh, indent=1)
    return paths
