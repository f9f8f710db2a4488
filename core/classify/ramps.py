"""Ramps between levels (class 68), beyond the paper.

A ramp is walkable ground whose slope along its run differs from the street's own grade
by about 4-12 % (METHOD.md section 2). The paper's tilt test (0-15 degrees horizontal)
puts ramps with the sidewalk, and planar segmentation merges them with the levels they
join, so ramps are found per point: the surface gradient of each sidewalk point (from its
normal, averaged over its neighbours) is compared with the street's grade at the same
station, and connected runs that rise enough and do not touch the road become ramps.
A curb ramp (the sidewalk's dip to a lowered curb) touches the road and stays sidewalk.
"""
import numpy as np

from .segmentation import connected_components_within, group_median

__all__ = ["street_grade", "detect_ramps"]


def _street_profile(s_road, z_road, ds):
    """Median road height per *ds* bin along the trajectory: (bin centres, heights)."""
    s0 = np.floor(s_road.min())
    uniq, med = group_median(np.floor((s_road - s0) / ds).astype(np.int64), z_road)
    return s0 + (uniq + 0.5) * ds, med


def street_grade(s_road, z_road, ds=2.0, smooth=5):
    """Grade dz/ds of the road along the trajectory: per-bin medians, differentiated.

    Returns a function s -> grade (fraction).
    """
    centres, med = _street_profile(s_road, z_road, ds)
    if len(centres) < 3:
        return lambda s: np.zeros(np.shape(s))
    grade = np.gradient(med, centres)
    if smooth > 1 and len(grade) >= smooth:
        kernel = np.ones(smooth) / smooth
        grade = np.convolve(np.pad(grade, smooth // 2, mode="edge"), kernel, mode="valid")[: len(centres)]
    return lambda s: np.interp(s, centres, grade)


def _street_height(s_road, z_road, ds=2.0):
    """Height of the road along the trajectory: per-bin medians, interpolated (s -> z)."""
    centres, med = _street_profile(s_road, z_road, ds)
    return lambda s: np.interp(s, centres, med)


def detect_ramps(xyz, cls, normals, s, tangent_xy, index, distance, road_code, walk_code,
                 min_slope=0.035, max_slope=0.14, min_rise_m=0.15, min_run_m=2.0, road_clearance_m=0.5,
                 radius_m=0.2, cross_allowance=0.025):
    """Points of *walk_code* that lie on a ramp.

    Parameters
    ----------
    xyz : (N, 3); cls : (N,) codes; normals : (N, 3) unit
    s : (N,) station along the trajectory; tangent_xy : (N, 2) trajectory direction at each point
    index, distance : k-nearest-neighbour graph
    min_slope, max_slope : fractions of the running slope relative to the street grade
    min_rise_m, min_run_m : a ramp rises at least this much (relative to the street) over at
        least this run
    road_clearance_m : runs closer than this to the road are curb ramps, not ramps
    cross_allowance : cross slope (fraction) that ordinary sidewalks have and that does not count

    Returns
    -------
    mask : (N,) bool
    """
    walk = cls == walk_code
    road = cls == road_code
    if walk.sum() < 50 or road.sum() < 50:
        return np.zeros(len(cls), dtype=bool)
    nz = np.maximum(np.abs(normals[:, 2]), 1e-3)
    g = -normals[:, :2] / nz[:, None] * np.sign(normals[:, 2:3] + 1e-12)
    # average the gradient over walkable neighbours to beat the noise of single normals
    from ..parallel import map_chunks

    g32 = g.astype(np.float32)

    def mean_gradient(sl):
        nbr = index[sl]
        nbw = walk[nbr] & (distance[sl] < radius_m)
        gsum = np.einsum("ck,cki->ci", nbw.astype(np.float32), g32[nbr]) + g32[sl]
        return gsum / (nbw.sum(axis=1) + 1)[:, None]

    g_mean = np.concatenate(map_chunks(mean_gradient, len(cls), 50_000)).astype(np.float64)
    grade = street_grade(s[road], xyz[road, 2])(s)
    # the gradient and the height relative to the street: a sidewalk that follows the
    # street's grade for 60 m rises as much as a ramp, but is none
    g_rel = g_mean - grade[:, None] * tangent_xy
    z_rel = xyz[:, 2] - _street_height(s[road], xyz[road, 2])(s)
    along = np.einsum("ij,ij->i", g_rel, tangent_xy)
    across = tangent_xy[:, 0] * g_mean[:, 1] - tangent_xy[:, 1] * g_mean[:, 0]
    # sidewalks slope up to ~2 % across for drainage: only slope beyond that counts across
    across_excess = np.maximum(np.abs(across) - cross_allowance, 0.0)
    slope = np.hypot(along, across_excess)
    cand = walk & (slope >= min_slope) & (np.hypot(along, across) <= max_slope)
    labels = np.where(cand, 0, -1).astype(np.int32)
    comp = connected_components_within(labels, index, distance, radius_m)
    out = np.zeros(len(cls), dtype=bool)
    # one pass over the runs of 30 points or more: points sorted by run, cut at the run
    # boundaries (a loop over the few candidate runs, never over points)
    on = np.flatnonzero(comp >= 0)
    if not len(on):
        return out
    sizes = np.bincount(comp[on])
    on = on[sizes[comp[on]] >= 30]
    if not len(on):
        return out
    order = on[np.argsort(comp[on], kind="stable")]
    cuts = np.flatnonzero(np.diff(comp[order])) + 1
    from scipy.spatial import cKDTree

    road_tree = cKDTree(xyz[road, :2])
    for pts in np.split(order, cuts):
        p = xyz[pts]
        direction = g_rel[pts].mean(axis=0)
        norm = np.linalg.norm(direction)
        if norm == 0:
            continue
        u = p[:, :2] @ (direction / norm)
        run = np.percentile(u, 98) - np.percentile(u, 2)
        rise = np.percentile(z_rel[pts], 98) - np.percentile(z_rel[pts], 2)
        if run < min_run_m or rise < min_rise_m:
            continue
        d_road, _ = road_tree.query(p[:, :2], k=1, distance_upper_bound=road_clearance_m)
        if np.isfinite(d_road).any():
            continue
        out[pts] = True
    return out
