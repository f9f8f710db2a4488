"""Tree pits: the grate or frame around a tree's trunk is not sidewalk (docs/method.md section 2).

Beyond the paper. A tree grate lies flat in the pavement and stands a little proud of it
(about a centimetre), so the segmentation joins it to the sidewalk. It is found from the
trunk it surrounds:

1. trunks: thin vertical clusters of ``other`` points 0.3-1.2 m above the walkable ground
   beside them (below the crown: a street tree keeps 2.2 m of clearance over the
   footway), at most ``max_trunk_width_m`` across and at least ``min_trunk_height_m``
   tall (poles and bollards qualify too; step 2 leaves them, having no pit);
2. per trunk, the pavement's plane is fitted on a ring of walkable points around it
   (``ring_m``), and the walkable points inside the ring whose 0.1 m cell stands
   ``min_rise_m`` to ``max_rise_m`` above that plane, connected to the trunk, are the pit;
   a pit must cover at least half of the cells next to the trunk and be an island: raised
   cells that reach the ring mean the plane does not fit there.

A grate flush with the pavement is not found (it is walkable, if not comfortably).
Cost: one neighbour query per trunk point and a small raster per trunk (a loop over the
trunks, a few per 100 m of street, never over points).
"""
import numpy as np
from scipy import ndimage
from scipy.spatial import cKDTree

from ..geometry import group_sorted, row_median
from .segmentation import connected_components_within

__all__ = ["find_tree_pits"]


def _trunk_groups(xyz, walk, other, walk_tree, index, distance):
    """Step 1: clusters of *other* points 0.3-1.2 m above the walkable ground beside them.

    Parameters
    ----------
    xyz : ndarray (N, 3) float64
    walk, other : ndarray int64
        The walkable and the other points (indices into *xyz*).
    walk_tree : cKDTree
        Of the walkable points in plan.
    index, distance : ndarray (N, k)
        k-nearest-neighbour graph.

    Returns
    -------
    start, count : ndarray (G,) int64
    members : ndarray (B,) int64
        The points of cluster g are ``members[start[g]:start[g] + count[g]]``; None where
        fewer than 20 points are in the height band.
    """
    # other points 0.3-1.2 m above the walkable ground within 1.5 m of them
    dist, nn = walk_tree.query(xyz[other, :2], k=8, distance_upper_bound=1.5, workers=-1)
    has = np.isfinite(dist)
    ground = row_median(xyz[walk[np.minimum(nn, len(walk) - 1)], 2], has)  # of the found neighbours
    n_found = has.sum(axis=1)
    h = xyz[other, 2] - ground
    band = other[(n_found > 0) & (h > 0.3) & (h < 1.2)]
    if len(band) < 20:
        return None
    labels = np.full(len(xyz), -1, dtype=np.int32)
    labels[band] = 0
    comp = connected_components_within(labels, index, distance, 0.15)
    _, start, count, band_sorted = group_sorted(comp[band], band)
    return start, count, band_sorted


def _pavement_rise(q, centre, ring):
    """Step 2: height of the points *q* above the pavement's plane fitted on the ring.

    The plane has the pavement's cross slope; it is fitted once more without the ring's
    outliers (a curb's edge, a stray point).

    Parameters
    ----------
    q : ndarray (M, 3) float64
        Walkable points around the trunk.
    centre : ndarray (2,) float64
        The trunk's axis.
    ring : ndarray (M,) bool
        Points on the ring.

    Returns
    -------
    ndarray (M,) float64, or None where the ring holds fewer than 20 inliers
    """
    design = np.column_stack([q[:, 0] - centre[0], q[:, 1] - centre[1], np.ones(len(q))])
    coef, *_ = np.linalg.lstsq(design[ring], q[ring, 2], rcond=None)
    fit = ring & (np.abs(q[:, 2] - design @ coef) < 0.01)
    if fit.sum() < 20:
        return None
    coef, *_ = np.linalg.lstsq(design[fit], q[fit, 2], rcond=None)
    return q[:, 2] - design @ coef


def _pit_cells(xy, rise, centre, r_in, cell_m, min_rise_m, max_rise_m):
    """Step 2: which of the points inside the ring lie on a pit, from a raster of their rise.

    Raised cells connected to the trunk are the pit; a pit covers at least half of the
    cells next to the trunk and is an island in the pavement.

    Parameters
    ----------
    xy : ndarray (M, 2) float64
        Walkable points inside the ring.
    rise : ndarray (M,) float64
        Their height above the pavement's plane (:func:`_pavement_rise`).
    centre : ndarray (2,) float64
    r_in, cell_m, min_rise_m, max_rise_m : float

    Returns
    -------
    ndarray (M,) bool, or None where there is no pit
    """
    n_cells = int(np.ceil(2 * r_in / cell_m))
    ij = np.floor((xy - (centre - r_in)) / cell_m).astype(np.int64).clip(0, n_cells - 1)
    flat = ij[:, 0] * n_cells + ij[:, 1]
    # median rise per cell (the lower middle value; a few hundred cells per trunk)
    uniq, c_start, c_count, rise_sorted = group_sorted(flat, rise)
    med = np.full(n_cells * n_cells, np.nan)
    med[uniq] = rise_sorted[c_start + (c_count - 1) // 2]
    raised = ((med >= min_rise_m) & (med <= max_rise_m)).reshape(n_cells, n_cells)
    occupied = np.isfinite(med).reshape(n_cells, n_cells)
    # the cells next to the trunk (within 0.45 m of its axis, the trunk's own left out)
    gx = (np.arange(n_cells) + 0.5) * cell_m - r_in
    cr = np.hypot(gx[:, None], gx[None, :])
    next_to = occupied & (cr < 0.45)
    if next_to.sum() < 4 or raised[next_to].mean() < 0.5:
        return None
    comp_cells, _ = ndimage.label(raised | ~occupied, structure=np.ones((3, 3)))
    keep = np.unique(comp_cells[next_to & raised])
    pit = np.isin(comp_cells, keep[keep > 0]) & raised
    # a grate is an island in the pavement: raised cells that reach the ring mean the
    # plane does not fit (a slope, a level change), not a pit
    if (pit & (cr > r_in - cell_m)).any():
        return None
    return pit.ravel()[flat]


def find_tree_pits(xyz, cls, walk_code, other_code, index, distance, min_rise_m=0.005, max_rise_m=0.05,
                   ring_m=(1.2, 1.8), max_trunk_width_m=0.6, min_trunk_height_m=0.6, cell_m=0.1):
    """Walkable points that lie on a tree pit (a raised grate around a trunk).

    The two steps of the module's description: trunks (:func:`_trunk_groups`), then per
    trunk the pavement's plane (:func:`_pavement_rise`) and the pit (:func:`_pit_cells`).

    Parameters
    ----------
    xyz : ndarray (N, 3) float64
    cls : ndarray (N,) class codes
    walk_code, other_code : int
        The class searched for pits (sidewalk) and the class of trunks (other).
    index, distance : ndarray (N, k)
        k-nearest-neighbour graph (normals.knn).
    min_rise_m, max_rise_m : float
        How far a pit's cells stand above the pavement's plane.
    ring_m : (float, float)
        Inner and outer radius of the ring on which the pavement's plane is fitted; the pit
        is searched inside the inner radius.
    max_trunk_width_m, min_trunk_height_m : float
        Size of a trunk cluster.
    cell_m : float
        Raster cell of the pit.

    Returns
    -------
    mask : ndarray (N,) bool

    Raises
    ------
    ValueError
        On inconsistent radii or rises.
    """
    if not (0 < ring_m[0] < ring_m[1]):
        raise ValueError(f"ring_m must be (inner, outer) with 0 < inner < outer, got {ring_m}")
    if not (0 <= min_rise_m < max_rise_m):
        raise ValueError("min_rise_m must be >= 0 and below max_rise_m")
    out = np.zeros(len(cls), dtype=bool)
    walk = np.flatnonzero(cls == walk_code)
    other = np.flatnonzero(cls == other_code)
    if len(walk) < 50 or len(other) < 20:
        return out
    walk_tree = cKDTree(xyz[walk, :2])
    # 1. trunks
    groups = _trunk_groups(xyz, walk, other, walk_tree, index, distance)
    if groups is None:
        return out
    start, count, members = groups
    r_in, r_out = ring_m
    for g0, n_g in zip(start, count):  # a loop over the trunk candidates
        if n_g < 20:
            continue
        p = xyz[members[g0:g0 + n_g]]
        lo, hi = np.percentile(p[:, :2], 5, axis=0), np.percentile(p[:, :2], 95, axis=0)
        if np.any(hi - lo > max_trunk_width_m) or np.ptp(p[:, 2]) < min_trunk_height_m:
            continue
        # 2. the pavement's plane on the ring around the trunk, then the pit inside it
        centre = np.median(p[:, :2], axis=0)
        near = walk[walk_tree.query_ball_point(centre, r_out)]
        if len(near) < 30:
            continue
        q = xyz[near]
        ring = np.hypot(q[:, 0] - centre[0], q[:, 1] - centre[1]) >= r_in
        if ring.sum() < 20:
            continue
        rise = _pavement_rise(q, centre, ring)
        if rise is None:
            continue
        inner = ~ring
        pit = _pit_cells(q[inner, :2], rise[inner], centre, r_in, cell_m, min_rise_m, max_rise_m)
        if pit is not None:
            out[near[inner][pit]] = True
    return out
