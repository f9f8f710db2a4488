"""Cut the ground at the measured curb lines (beyond the paper; docs/method.md section 1).

The paper's Alg. 5 (Sec. 3.1.5) separates road from sidewalk by normal variance, which
misses curbs under about 5 cm. Here the curb lines measured in cross sections of the
trajectory's frame (:mod:`.curbs`) cut the horizontal ground: between the curbs and at
road level is road, outside them sidewalk parts, the faces themselves curb regions.
"""
import dataclasses

import numpy as np

from . import curbs
from .segmentation import connected_components_within, relabel

__all__ = ["CurbRefinement", "curb_profile_refinement", "pseudo_trajectory"]


@dataclasses.dataclass
class CurbRefinement:
    """What :func:`curb_profile_refinement` decided.

    Attributes
    ----------
    labels : ndarray (N,) int32, the new regions
    fixed : dict int -> str, the class of the regions it settled ('road', 'curb', 'other')
    message : str, for the log
    lines : curbs.CurbLines, the curb lines measured
    """

    labels: np.ndarray
    fixed: dict
    message: str
    lines: object


def pseudo_trajectory(road_xy, along=None):
    """A straight line through the road's points, end to end.

    Parameters
    ----------
    road_xy : ndarray (M, 2)
    along : ndarray (2,), optional
        The line's direction (unit vector); default: the main axis of *road_xy*.

    Returns
    -------
    ndarray (2, 2), the two ends.
    """
    centre = road_xy.mean(axis=0)
    if along is None:
        _, _, vt = np.linalg.svd(road_xy - centre, full_matrices=False)
        along = vt[0]
    u = (road_xy - centre) @ along
    return np.array([centre + u.min() * along, centre + u.max() * along])


def curb_profile_refinement(xyz, labels, ground_pts, road_regions, frame, params, nb, split_radius):
    """Cut the ground at the curb lines: inside is road, outside sidewalk; curb faces apart.

    Parameters
    ----------
    xyz : ndarray (N, 3)
    labels : ndarray (N,) int, regions after the road-sidewalk refinement
    ground_pts : ndarray (N,) bool, points of horizontal regions
    road_regions : sequence of int, the regions taken as road so far
    frame : tuple (s, t) of ndarray (N,)
        Station and signed offset of every point in the trajectory's frame.
    params : ClassifierParams
    nb : normals.Neighbourhood, the k nearest neighbours of every point
    split_radius : float or ndarray (N,), the split step's radius (m)

    Returns
    -------
    CurbRefinement
    """
    s, t = frame
    g = np.flatnonzero(ground_pts)
    lines = curbs.find_curb_lines(s[g], t[g], xyz[g, 2], min_curb_height_m=params.min_curb_height_m)
    if params.curb_face_refinement:
        lines = curbs.refine_faces(lines, s, t, xyz[:, 2])
    left = lines.at(1, s[g])
    right = lines.at(-1, s[g])
    left = np.where(np.isfinite(left), left, np.inf)
    right = np.where(np.isfinite(right), right, np.inf)
    inside = (t[g] < left) & (t[g] > -right)
    level = curbs.road_level(s[g], t[g], xyz[g, 2])
    if level is not None:  # only ground at road level: a car's roof between the curbs is no road
        inside &= xyz[g, 2] < level(s[g]) + params.max_step_height_m
    curb = curbs.curb_points(s, t, xyz[:, 2], lines, band_m=params.curb_band_m)
    labels = labels.copy()
    base = int(labels.max()) + 1
    road_id, curb_left, curb_right = base, base + 1, base + 2
    labels[g[inside]] = road_id
    # ground outside the curbs that the refinement had called road becomes sidewalk parts
    was_road = np.isin(labels[g], road_regions) & ~inside
    if was_road.any():
        tmp = np.full(len(labels), -1, dtype=np.int32)
        tmp[g[was_road]] = 0
        comp = connected_components_within(tmp, nb.index, nb.distance, split_radius)
        labels[g[was_road]] = base + 3 + comp[g[was_road]]
    labels[curb & (t >= 0)] = curb_left
    labels[curb & (t < 0)] = curb_right
    elevated_id = int(labels.max()) + 1
    if level is not None:
        # whatever the refinement left in road parts above road level (a car's roof
        # beside the vehicle that joined the ground) is not road
        in_road = np.isin(labels, list(road_regions) + [road_id])
        high = in_road & (xyz[:, 2] > level(s) + params.max_step_height_m)
        labels[high] = elevated_id
    keep_road = np.isin(labels, list(road_regions) + [road_id])
    keep_cl, keep_cr = labels == curb_left, labels == curb_right
    keep_high = labels == elevated_id
    labels = relabel(labels)
    fixed = {}
    for mask, cls in ((keep_road, "road"), (keep_cl, "curb"), (keep_cr, "curb"), (keep_high, "other")):
        ids = np.unique(labels[mask])
        for rid in ids[ids >= 0]:
            fixed[int(rid)] = cls
    return CurbRefinement(labels=labels, fixed=fixed, message=_curb_message(lines, curb), lines=lines)


def _curb_message(lines, curb):
    """The log line: how much of the street each curb was measured on, and its height."""
    found = {side: float(np.mean(lines.found[side])) for side in (1, -1)}
    heights = {side: float(np.nanmedian(lines.top_z[side] - lines.foot_z[side])) if lines.found[side].any() else None
               for side in (1, -1)}
    return (f"curb profiles: left curb measured on {100 * found[1]:.0f} % of the street "
            f"(median {heights[1] if heights[1] is None else round(heights[1], 3)} m), right on "
            f"{100 * found[-1]:.0f} % (median {heights[-1] if heights[-1] is None else round(heights[-1], 3)} m); "
            f"{int(curb.sum())} curb points")
