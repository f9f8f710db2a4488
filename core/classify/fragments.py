"""Points and small regions the segmentation left over (docs/method.md section 1).

- :func:`assign_fragments`: a point in no region (fragments under the minimum region
  size) still gets a class: its nearest classified neighbour's when that one is close,
  else "other". No point is dropped.
- :func:`walk_fragments` (beyond the paper): the horizontal fragments of one sparse
  walking surface, which the geometric step calls treads and topology rejects, become
  sidewalk.
"""
import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from .. import classes as C
from . import curbs

__all__ = ["assign_fragments", "walk_fragments"]


def assign_fragments(cls, index, distance, max_distance_m, passes=3):
    """Points in no region take the class of their nearest classified neighbour.

    Parameters
    ----------
    cls : ndarray (N,) uint8
        Class codes, 0 for points in no region.
    index, distance : ndarray (N, k)
        The k nearest neighbours of every point and their distances (m).
    max_distance_m : float
        A neighbour further than this gives no class.
    passes : int
        Rounds of spreading (a fragment's inner points get the class of its outer ones).

    Returns
    -------
    ndarray (N,) uint8, no 0 left: what stays unreached is ``other``.

    Complexity O(passes N k).
    """
    cls = cls.copy()
    for _ in range(passes):
        todo = np.flatnonzero(cls == 0)
        if len(todo) == 0:
            break
        nbc = cls[index[todo]]
        ok = (nbc != 0) & (distance[todo] < max_distance_m)
        has = ok.any(axis=1)
        first = np.argmax(ok, axis=1)
        cls[todo[has]] = nbc[has, first[has]]
    cls[cls == 0] = C.OTHER
    return cls


def walk_fragments(xyz, labels, prelim, final, pairs, centroid, area_m2, frame, params):
    """Rejected horizontal fragments of one walking surface become sidewalk.

    Where the scan is sparse (a plaza 10-30 m from the vehicle) one surface breaks into
    many horizontal regions, each narrower than the passage width: the geometric step calls
    them treads and topology rejects them (no riser). Adjacent horizontal regions whose
    centroids lie within ``walk_fragment_level_m`` of each other form one surface; its
    rejected regions become sidewalk when the surface holds a verified sidewalk, or when
    it covers at least ``walk_fragment_min_area_m2`` at most ``walk_fragment_max_height_m``
    above the road (car roofs stand higher), or when one of its regions touches a curb
    and lies ``min_curb_height_m`` or more above the road (``walk_fragment_behind_curb``:
    the sidewalk behind a curb seen between parked cars).

    Parameters
    ----------
    xyz : ndarray (N, 3)
    labels : ndarray (N,) int, region of every point (-1: none)
    prelim, final : ndarray (R,) of str
        The geometric step's and topology's class of every region.
    pairs : ndarray (P, 2) int, adjacent regions
    centroid : ndarray (R, 3), every region's centroid
    area_m2 : ndarray (R,), every region's plan area
    frame : tuple of ndarray or None
        (station, offset, ...) of every point along the trajectory.
    params : ClassifierParams

    Returns
    -------
    final : ndarray (R,) of str
    changed : int, number of regions that became sidewalk
    """
    final = np.asarray(final, dtype=object).copy()
    n = len(final)
    horizontal = np.isin(prelim, ("tread", "sidewalk"))
    rejected = horizontal & (final == "other")
    if not rejected.any() or not len(pairs):
        return final, 0
    member = rejected | (horizontal & (final == "sidewalk"))
    z = centroid[:, 2]
    a, b = pairs[:, 0], pairs[:, 1]
    keep = member[a] & member[b] & (np.abs(z[a] - z[b]) < params.walk_fragment_level_m)
    graph = coo_matrix((np.ones(int(keep.sum())), (a[keep], b[keep])), shape=(n, n))
    _, comp = connected_components(graph, directed=False)
    area = np.bincount(comp, weights=np.where(member, area_m2, 0.0), minlength=comp.max() + 1)
    has_walk = np.bincount(comp, weights=(member & (final == "sidewalk")).astype(float), minlength=comp.max() + 1) > 0
    ok_height, level, above = _height_above_road(xyz, labels, final, z, frame, n, params)
    big = area[comp] >= params.walk_fragment_min_area_m2
    behind_curb = np.zeros(len(area), dtype=bool)
    if params.walk_fragment_behind_curb and level is not None:
        # a narrow fragment on top of a curb is the sidewalk behind it, seen between parked
        # cars (a tread rises from the sidewalk, never from the curb; a road fragment between
        # cars lies at road level, under the lowest curb)
        curb = final == "curb"
        touches = np.zeros(n, dtype=bool)
        touches[a[curb[b]]] = True
        touches[b[curb[a]]] = True
        raised = touches & rejected & (above >= params.min_curb_height_m)
        behind_curb[comp[raised]] = True
    change = rejected & (has_walk[comp] | big | behind_curb[comp]) & ok_height
    final[change] = "sidewalk"
    return final, int(change.sum())


def _height_above_road(xyz, labels, final, z, frame, n, params):
    """Which regions lie at a walkable height above the road level at their station.

    Returns (ok_height (R,) bool, the road level function or None, the height (R,) of
    every region's centroid above it or None).
    """
    ok_height = np.ones(n, dtype=bool)
    level = above = None
    road = final == "road"
    if frame is not None and road.any():
        s_pts = frame[0]
        pts = labels >= 0
        s_region = np.bincount(labels[pts], weights=s_pts[pts], minlength=n) / np.maximum(
            np.bincount(labels[pts], minlength=n), 1)
        on_road = np.isin(labels, np.flatnonzero(road))
        level = curbs.road_level(s_pts[on_road], np.zeros(int(on_road.sum())), xyz[on_road, 2])
        if level is not None:
            above = z - level(s_region)
            ok_height = (above > -0.3) & (above < params.walk_fragment_max_height_m)
    return ok_height, level, above
