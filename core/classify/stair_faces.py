"""Riser tops: the highest points of a riser face belong to the riser, not to the tread above.

Beyond the paper (its risers are regions, Balado et al. 2018, Sec. 3.2; what a riser holds:
docs/method.md section 2). A scan line that climbs a riser leaves a column of points on its face
(one vertical line, the same x, y to the range noise), up to the nosing. The column's top
points lie within a centimetre or two below the tread above, inside every level tolerance,
so the segmentation (distance to the tread's plane) and the height map (cell levels) give
them to the tread: a tenth to a quarter of a stair's riser points on a street scan (a
riser of 15 cm 10 m from the vehicle holds two or three points per column).

Such a point is told from a tread point at the nosing by two facts, both needed:

1. riser points stand below it in its column: within ``column_m`` horizontally, between
   ``min_drop_m`` and ``max_drop_m`` lower (a tread point at the nosing has its riser's
   column below it too, a few centimetres in front, where the scan line left the face);
2. it lies below the level of its tread: under the median height of the tread points
   within ``level_radius_m`` at that level (within ``min_drop_m``). A face point is below
   the nosing; a tread point is on the level, the median, to the range noise (±3 mm).

Cost: two k-nearest queries over the tread and riser points only (a few thousand in a street).
"""
import numpy as np
from scipy.spatial import cKDTree

from ..geometry import row_median

__all__ = ["points_and_classes", "riser_tops"]


def points_and_classes(xyz, cls):
    """*xyz* and *cls* as arrays of matching shapes.

    Parameters
    ----------
    xyz : array_like (N, 3)
    cls : array_like (N,)

    Returns
    -------
    xyz : ndarray (N, 3) float64
    cls : ndarray (N,)

    Raises
    ------
    ValueError
        If the shapes do not match.
    """
    xyz = np.asarray(xyz, dtype=np.float64)
    cls = np.asarray(cls)
    if xyz.ndim != 2 or xyz.shape[1] != 3 or cls.shape != (len(xyz),):
        raise ValueError(f"xyz must be (N, 3) and cls (N,); got {xyz.shape} and {cls.shape}")
    return xyz, cls


def riser_tops(xyz, cls, tread_code, riser_code, column_m=0.015, min_drop_m=0.03, max_drop_m=0.22,
               level_radius_m=0.25, k=12):
    """The tread points that are the top of a riser face.

    Parameters
    ----------
    xyz : ndarray (N, 3) float64
    cls : ndarray (N,) class codes
    tread_code, riser_code : int
    column_m : float
        Horizontal radius of a scan line's column on a face (m): about 2.5 sigma of the
        range noise, which is mostly horizontal on a face seen from the street.
    min_drop_m, max_drop_m : float
        A riser point below counts from this far down (the stair level tolerance: nearer
        is the same level) to this far (the highest riser).
    level_radius_m : float
        The tread points this near (horizontally) and within *min_drop_m* in height give
        the tread's level; a going is 0.28 m or more.
    k : int
        Riser points looked at per tread point.

    Returns
    -------
    top : ndarray (N,) bool
        Tread points to relabel riser.

    Raises
    ------
    ValueError
        If the arrays do not match or a distance is not positive.
    """
    xyz, cls = points_and_classes(xyz, cls)
    if min(column_m, min_drop_m, level_radius_m) <= 0 or max_drop_m <= min_drop_m:
        raise ValueError("column_m, min_drop_m, level_radius_m must be > 0 and max_drop_m > min_drop_m")
    top = np.zeros(len(xyz), dtype=bool)
    riser = np.flatnonzero(cls == riser_code)
    tread = np.flatnonzero(cls == tread_code)
    if not len(riser) or not len(tread):
        return top
    # 1. riser points below, in the same column
    dist, near = cKDTree(xyz[riser, :2]).query(xyz[tread, :2], k=min(k, len(riser)),
                                               distance_upper_bound=column_m)
    dist, near = dist.reshape(len(tread), -1), near.reshape(len(tread), -1)
    found = np.isfinite(dist)
    drop = xyz[tread, 2][:, None] - np.where(found, xyz[riser[np.minimum(near, len(riser) - 1)], 2], np.inf)
    cand = tread[(found & (drop > min_drop_m) & (drop < max_drop_m)).any(axis=1)]
    if not len(cand):
        return top
    # 2. below the level of its tread (the median of the tread points around at that level)
    n_level = min(48, len(tread))
    dist, near = cKDTree(xyz[tread, :2]).query(xyz[cand, :2], k=n_level, distance_upper_bound=level_radius_m)
    dist, near = dist.reshape(len(cand), -1), near.reshape(len(cand), -1)
    z_near = xyz[tread[np.minimum(near, len(tread) - 1)], 2]
    at_level = np.isfinite(dist) & (np.abs(z_near - xyz[cand, 2][:, None]) < min_drop_m)
    level = row_median(z_near, at_level)  # the point itself is always there: never empty
    top[cand[xyz[cand, 2] < level]] = True
    return top
