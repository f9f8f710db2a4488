"""Simulated mobile laser scanner: profile scanners on a vehicle, cast with open3d.

Two scanner heads in the usual "X" layout of MLS systems (Lynx, VMX): each sweeps a
full circle in a vertical plane whose normal is the driving direction turned by
+/- ``head_yaw_deg``, so faces that look along the street are hit too. Rays are cast
against the labelled scene mesh with ``open3d.t.geometry.RaycastingScene``; density
therefore falls with range and objects occlude what is behind them, as in real scans.
"""
import dataclasses

import numpy as np

from ..geometry import resample_polyline

__all__ = ["ScannerConfig", "ScanHits", "scan", "scan_heads", "scan_static"]


@dataclasses.dataclass
class ScannerConfig:
    """Parameters of the simulated MLS system.

    Attributes
    ----------
    speed_mps : float
        Vehicle speed, m/s.
    line_rate_hz : float
        Profiles per second per head.
    angular_step_deg : float
        Angle between two pulses of one profile, degrees.
    head_yaw_deg : float
        Yaw of each head's scanning plane from the cross-track plane, degrees.
    max_range_m, min_range_m : float
        Returns beyond / before these ranges are dropped.
    range_noise_m : float
        Standard deviation of the range error at 0 m.
    range_noise_per_m : float
        Added standard deviation per metre of range.
    """

    speed_mps: float = 6.0
    line_rate_hz: float = 80.0
    angular_step_deg: float = 0.5
    head_yaw_deg: float = 30.0
    max_range_m: float = 50.0
    min_range_m: float = 1.0
    range_noise_m: float = 0.004
    range_noise_per_m: float = 0.0002


@dataclasses.dataclass
class ScanHits:
    """Hits of a scan, in the scene frame.

    Attributes
    ----------
    xyz : ndarray (N, 3) float64
    triangle : ndarray (N,) int64, hit triangle index
    gps_time : ndarray (N,) float64
    range_m : ndarray (N,) float32
    incidence_cos : ndarray (N,) float32, |cos| of the angle between ray and surface normal
    scan_angle_deg : ndarray (N,) float32, angle of the pulse from straight down
    head : ndarray (N,) uint8, 1 or 2
    trajectory_time, trajectory_xyz : the scanner positions, (M,), (M, 3)
    """

    xyz: np.ndarray
    triangle: np.ndarray
    gps_time: np.ndarray
    range_m: np.ndarray
    incidence_cos: np.ndarray
    scan_angle_deg: np.ndarray
    head: np.ndarray
    trajectory_time: np.ndarray
    trajectory_xyz: np.ndarray


def _cast_profiles(cast, p, la, t0, theta, head, config, rng, chunks):
    """Cast every pulse of a batch of profiles of one head and append the returns to *chunks*.

    Parameters
    ----------
    cast : callable
        Rays (R, 6) float32 (origin, direction) -> open3d's ``cast_rays`` answer.
    p : ndarray (m, 3)
        Scanner positions of the profiles.
    la : ndarray (m, 2)
        Lateral axis of each profile's scanning plane.
    t0 : ndarray (m,)
        GPS time of each profile's start.
    theta : ndarray (n_theta,)
        Pulse angles in the scanning plane from straight down (rad).
    head : int
        1 or 2.
    config : ScannerConfig
    rng : numpy.random.Generator
        Source of the range noise (one draw per return, in ray order).
    chunks : dict str -> list
        The returns so far (``xyz``, ``tri``, ``time``, ``range``, ``cos``, ``angle``, ``head``).

    Returns
    -------
    int: the number of profiles cast (m).
    """
    n_theta = len(theta)
    m = len(p)
    dirs = np.empty((m, n_theta, 3))
    dirs[..., 0] = la[:, None, 0] * np.sin(theta)[None]
    dirs[..., 1] = la[:, None, 1] * np.sin(theta)[None]
    dirs[..., 2] = -np.cos(theta)[None]
    origins = np.broadcast_to(p[:, None, :], dirs.shape)
    rays = np.concatenate([origins, dirs], axis=2).reshape(-1, 6).astype(np.float32)
    ans = cast(rays)
    t_hit = ans["t_hit"].numpy()
    ok = np.isfinite(t_hit) & (t_hit >= config.min_range_m) & (t_hit <= config.max_range_m)
    idx = np.flatnonzero(ok)
    rng_m = t_hit[idx].astype(np.float64)
    noisy = rng_m + rng.normal(0.0, 1.0, len(idx)) * (config.range_noise_m + config.range_noise_per_m * rng_m)
    d = dirs.reshape(-1, 3)[idx]
    o = origins.reshape(-1, 3)[idx]
    normals = ans["primitive_normals"].numpy()[idx]
    chunks["xyz"].append(o + d * noisy[:, None])
    chunks["tri"].append(ans["primitive_ids"].numpy()[idx].astype(np.int64))
    profile = idx // n_theta
    pulse = idx % n_theta
    chunks["time"].append(t0[profile] + (pulse / n_theta) / config.line_rate_hz)
    chunks["range"].append(rng_m.astype(np.float32))
    chunks["cos"].append(np.abs(np.einsum("ij,ij->i", normals, d)).astype(np.float32))
    chunks["angle"].append(np.degrees(theta[pulse]).astype(np.float32))
    chunks["head"].append(np.full(len(idx), head, dtype=np.uint8))
    return m


def scan(vertices, triangles, path_xyz, config=None, rng=None, start_time_s=0.0,
         batch_rays=2_000_000, progress=None):
    """Scan a mesh from a vehicle driving along *path_xyz*.

    Parameters
    ----------
    vertices : ndarray (V, 3) float64
    triangles : ndarray (T, 3) int
    path_xyz : ndarray (K, 3)
        Polyline of scanner positions (the trajectory), scene frame.
    config : ScannerConfig, optional
    rng : numpy.random.Generator, optional
        Source of the range noise.
    start_time_s : float
        GPS time of the first profile.
    batch_rays : int
        Rays cast per call (bounds memory).
    progress : callable(float), optional
        Called with the fraction done, 0-1.

    Returns
    -------
    ScanHits
    """
    config = config or ScannerConfig()
    # two heads in an "X", the second's plane yawed the other way, over the full circle
    return scan_heads(vertices, triangles, path_xyz, config, ((1, config.head_yaw_deg), (2, -config.head_yaw_deg)),
                      rng=rng, start_time_s=start_time_s, batch_rays=batch_rays, progress=progress)


def _raycaster(vertices, triangles):
    """A function casting rays (R, 6) float32 against the mesh (open3d's ``cast_rays`` answer)."""
    import open3d as o3d  # a large native library, loaded only when a scene is generated

    scene = o3d.t.geometry.RaycastingScene()
    scene.add_triangles(o3d.core.Tensor(vertices.astype(np.float32)),
                        o3d.core.Tensor(triangles.astype(np.uint32)))

    def cast(rays):
        return scene.cast_rays(o3d.core.Tensor(rays))

    return cast


def _collect(chunks, times, pos):
    """The returns of *chunks* in acquisition order, as in real files, with the scanner positions."""
    cat = {k: np.concatenate(v) for k, v in chunks.items()}
    order = np.argsort(cat["time"], kind="stable")
    return ScanHits(xyz=cat["xyz"][order], triangle=cat["tri"][order], gps_time=cat["time"][order],
                    range_m=cat["range"][order], incidence_cos=cat["cos"][order],
                    scan_angle_deg=cat["angle"][order], head=cat["head"][order],
                    trajectory_time=times, trajectory_xyz=pos)


def scan_heads(vertices, triangles, path_xyz, config, heads, theta_range_deg=(-180.0, 180.0), rng=None,
               start_time_s=0.0, batch_rays=2_000_000, progress=None):
    """Scan a mesh from profile scanners moving along *path_xyz*: any number of heads, any sector.

    The general form of :func:`scan` (which is two heads in an "X", full circle): a single
    side-looking line scanner is ``heads=((1, 0.0),)`` with a sector on one side; a trolley
    or backpack is a path at walking speed (``config.speed_mps``) on the pavement.

    Parameters
    ----------
    vertices : ndarray (V, 3) float64
    triangles : ndarray (T, 3) int
    path_xyz : ndarray (K, 3)
        Polyline of scanner positions, scene frame.
    config : ScannerConfig
    heads : sequence of (int, float)
        Head number (1, 2, ...) and yaw of its scanning plane from the cross-track plane, degrees.
    theta_range_deg : (float, float)
        Pulse angles from straight down (0) through the right side (+90), degrees, [lo, hi).
    rng, start_time_s, batch_rays, progress
        As in :func:`scan`.

    Returns
    -------
    ScanHits
    """
    rng = np.random.default_rng() if rng is None else rng
    cast = _raycaster(vertices, triangles)
    spacing = config.speed_mps / config.line_rate_hz
    stations, pos, tangent = resample_polyline(path_xyz, spacing)
    times = start_time_s + stations / config.speed_mps
    theta = np.radians(np.arange(theta_range_deg[0], theta_range_deg[1], config.angular_step_deg))
    right = np.column_stack([tangent[:, 1], -tangent[:, 0]])
    chunks = {k: [] for k in ("xyz", "tri", "time", "range", "cos", "angle", "head")}
    profiles_per_batch = max(1, batch_rays // len(theta))
    total = len(heads) * len(pos)
    done = 0
    for head, yaw_deg in heads:
        yaw = np.radians(yaw_deg)
        lat = right * np.cos(yaw) + tangent * np.sin(yaw)
        for start in range(0, len(pos), profiles_per_batch):
            sl = slice(start, start + profiles_per_batch)
            done += _cast_profiles(cast, pos[sl], lat[sl], times[sl], theta, head, config, rng, chunks)
            if progress is not None:
                progress(done / total)
    return _collect(chunks, times, pos)


def scan_static(vertices, triangles, position, config, azimuth_step_deg, rng=None, start_time_s=0.0,
                batch_rays=2_000_000, progress=None):
    """Scan a mesh from one standing scanner (a tripod, a robot that stopped): a full-circle
    profile turned about the vertical through half a turn, as terrestrial scanners do.

    Parameters
    ----------
    vertices : ndarray (V, 3) float64
    triangles : ndarray (T, 3) int
    position : (3,) scanner position, scene frame
    config : ScannerConfig
        ``angular_step_deg`` is the step within a profile; ``line_rate_hz`` the profiles per second.
    azimuth_step_deg : float
        Turn between two profiles, degrees.
    rng, start_time_s, batch_rays, progress
        As in :func:`scan`.

    Returns
    -------
    ScanHits, with a trajectory of one position (M = 1).
    """
    rng = np.random.default_rng() if rng is None else rng
    cast = _raycaster(vertices, triangles)
    phi = np.radians(np.arange(0.0, 180.0, azimuth_step_deg))
    lat = np.column_stack([np.cos(phi), np.sin(phi)])
    pos = np.broadcast_to(np.asarray(position, dtype=np.float64), (len(phi), 3))
    times = start_time_s + np.arange(len(phi)) / config.line_rate_hz
    theta = np.radians(np.arange(-180.0, 180.0, config.angular_step_deg))
    chunks = {k: [] for k in ("xyz", "tri", "time", "range", "cos", "angle", "head")}
    per_batch = max(1, batch_rays // len(theta))
    for start in range(0, len(phi), per_batch):
        sl = slice(start, start + per_batch)
        _cast_profiles(cast, pos[sl], lat[sl], times[sl], theta, 1, config, rng, chunks)
        if progress is not None:
            progress(min(1.0, (start + per_batch) / len(phi)))
    return _collect(chunks, times[:1], np.asarray(position, dtype=np.float64).reshape(1, 3))
