"""The stair pass: stairs the regions missed, added after the walkable levels (beyond the paper).

The paper finds treads and risers as planar regions (Sec. 3.1-3.3), which a vehicle's scan
leaves too sparse far from it. This pass runs, in order:

1. the height-map stairs (:mod:`.stairs`): flat levels one riser apart;
2. the sparse stairs (:mod:`.sparse_stairs`), a step profile fitted to what is left, once
   with and once without the walls (a stair in a recess between walls);
3. the continuation: risers of a found stair's flight beyond the treads found of it.

Each stair found becomes one region of its own. :func:`unclaimed_stair_points` is the
clean-up after the later steps: tread and riser points that no stair claimed.
"""
import numpy as np
from scipy.spatial import cKDTree

from .. import classes as C
from . import geometric
from . import segmentation as seg
from .sparse_stairs import SparseStairParams, detect_sparse_stairs
from .stairs import StairParams, detect_stairs

__all__ = ["find_stairs", "continue_stairs", "unclaimed_stair_points", "add_stairs"]


def find_stairs(xyz, cls, labels, params, wall=None):
    """Add the stairs of the height map and of the step profiles to the regions' classes.

    Parameters
    ----------
    xyz : ndarray (N, 3)
    cls : ndarray (N,) uint8, class codes so far
    labels : ndarray (N,) int32, regions so far
    params : ClassifierParams
    wall : ndarray (N,) bool, optional
        Points of high vertical elements, which a second pass of the sparse stairs leaves out.

    Returns
    -------
    cls : ndarray (N,) uint8, with the treads and risers found
    labels : ndarray (N,) int32, each stair found a new region
    message : str, for the log
    """
    found = detect_stairs(xyz, ~np.isin(cls, (C.ROAD, C.CURB)), ground=np.isin(cls, (C.SIDEWALK, C.RAMP)),
                          params=StairParams.from_classifier(params))
    cls = cls.copy()
    labels = labels.copy()
    add_stairs(cls, labels, found)
    contacts = f" ({', '.join(str(k) for k in found.risers_per_stair)} riser contacts)" if found.n_stairs else ""
    msg = (f"stairs: {found.n_stairs} found in the height map{contacts}; "
           f"{int(found.tread.sum())} tread and {int(found.riser.sum())} riser points")
    if params.sparse_stairs:
        avoid = np.isin(cls, (C.ROAD, C.CURB))  # the stairs added between passes change neither
        msg += _sparse_passes(xyz, cls, labels, params, wall, avoid)
        if params.stair_continuation and found.n_stairs:
            n_new = continue_stairs(xyz, cls, labels, found, params, avoid, wall)
            msg += f"; {n_new} riser points of the stairs' flights beyond their treads, on a step profile"
    return cls, labels, msg


def _sparse(xyz, cand, params, avoid):
    """The step-profile stairs among *cand* (core/classify/sparse_stairs.py)."""
    return detect_sparse_stairs(xyz, cand, avoid=avoid, params=SparseStairParams.from_classifier(params))


def _sparse_passes(xyz, cls, labels, params, wall, avoid):
    """In place: the sparse stairs, with the walls and (where there are walls) without.

    The second pass leaves the walls out: a stair in a recess between walls has 3 x 3
    windows that hold wall points, too rough for a stair; the first keeps them, as a riser
    coplanar with a wall is in the wall's region. Returns the log message's part.
    """
    passes = [None] if wall is None or not wall.any() else [None, wall]
    n_sparse, fits, n_tread, n_riser = 0, [], 0, 0
    for leave_out in passes:
        cand = ~np.isin(cls, (C.ROAD, C.CURB, C.TREAD, C.RISER))
        if leave_out is not None:
            cand &= ~leave_out
        sparse = _sparse(xyz, cand, params, avoid)
        add_stairs(cls, labels, sparse)
        n_sparse += sparse.n_stairs
        n_tread += int(sparse.tread.sum())
        n_riser += int(sparse.riser.sum())
        fits += [f"{k} risers of {f.riser_m * 100:.1f} cm, going {f.going_m * 100:.0f} cm, "
                 f"{f.share * 100:.0f} % of points on the profile"
                 for k, f in zip(sparse.risers_per_stair, sparse.profiles)]
    msg = f"; {n_sparse} sparse stair(s) fitted by a step profile"
    if n_sparse:
        msg += f" ({'; '.join(fits)}), {n_tread} tread and {n_riser} riser points"
    return msg


def continue_stairs(xyz, cls, labels, found, params, avoid, wall, reach_m=1.0):
    """In place: the risers of a stair's flight beyond the treads found of it.

    Where the scanner sees a step's face but hardly its tread (the top steps of an
    L-shaped stair's upper flight in its recess, 10-20 m from the vehicle; the bottom
    steps of an entrance stair coplanar with the facade) the height map has no level
    there and stops at the last tread it saw, and the sparse stairs missed the rest: they
    take no point of a stair found already, so the steep cells left were too few. Here the
    step profile (:mod:`.sparse_stairs`) is fitted to the other points together with the
    height-map stairs' own; a riser point of a fitted profile within *reach_m* (m, in
    plan) of a stair found already (height map or sparse) joins that stair (class and
    region) when it is "other". Sidewalk points stay sidewalk (more often the floor in
    front of a face than its foot) and treads are left as they are (the profile's levels
    take wall feet and door sills more often than treads).

    Parameters
    ----------
    xyz : ndarray (N, 3)
    cls, labels : ndarray (N,), changed in place
    found : stairs.StairDetection, the height map's stairs
    params : ClassifierParams
    avoid : ndarray (N,) bool, road and curb points
    wall : ndarray (N,) bool or None, points of high vertical elements
    reach_m : float

    Returns
    -------
    int, the number of points added.
    """
    mine = found.tread | found.riser
    cand = ~np.isin(cls, (C.ROAD, C.CURB))
    if wall is not None:
        cand &= ~wall | mine  # as in the sparse stairs' second pass
    fit = _sparse(xyz, cand, params, avoid)
    new = np.flatnonzero(fit.riser & np.isin(cls, (C.OTHER, C.UNCLASSIFIED)))
    stair_pts = np.flatnonzero(np.isin(cls, (C.TREAD, C.RISER)))  # height-map and sparse stairs
    if len(new) == 0 or len(stair_pts) == 0:
        return 0
    dist, nearest = cKDTree(xyz[stair_pts, :2]).query(xyz[new, :2], distance_upper_bound=reach_m)
    near = np.isfinite(dist)
    new, nearest = new[near], stair_pts[nearest[near]]
    cls[new] = C.RISER
    labels[new] = labels[nearest]
    return len(new)


def unclaimed_stair_points(xyz, cls, labels, n_regions, min_tilt_deg, min_points=3):
    """Tread and riser points that no stair detector claimed: (N,) bool.

    - Points in no region (``labels < 0``) labelled tread or riser: they took the class
      of their nearest neighbour (the fragments step), beside a stair often a bush's or a
      bin's; every stair found makes its points a region of its own (labels
      ``>= n_regions``), so these are on none.
    - Riser points of a segmentation region (``0 <= labels < n_regions``) whose remaining
      riser points (at least *min_points*) fit a plane tilted less than *min_tilt_deg*
      (Eq. 1): the stairs took the face, and what is left is the floor in front of it that
      the region growing joined at the corner.

    O(N) (per-region moments by bincount).
    """
    unclaimed = (labels < 0) & np.isin(cls, (C.TREAD, C.RISER))
    sel = (cls == C.RISER) & (labels >= 0) & (labels < n_regions)
    if sel.any():
        lab = np.where(sel, labels, -1)
        _, normal, _, count = seg.region_planes(xyz, lab, n_regions)
        flat_region = (count >= min_points) & (geometric.tilt_deg(normal) < min_tilt_deg)
        unclaimed |= sel & flat_region[np.maximum(lab, 0)]
    return unclaimed


def add_stairs(cls, labels, found):
    """In place: the treads and risers of *found* (a stair detection) into *cls*, each of its
    stairs a new region in *labels*."""
    cls[found.tread] = C.TREAD
    cls[found.riser] = C.RISER
    on = found.stair >= 0
    labels[on] = labels.max() + 1 + found.stair[on]
