"""Stair corners: a point at a nosing or at the foot of a face goes to the nearer surface.

Beyond the paper. Near the edge where a tread meets a riser, both the height map (cell
levels, ``point_tolerance_m``) and the riser-top and foot rules decide on height alone, with
tolerances of a centimetre or more. The two surfaces are measured very differently: a
tread's points lie within a millimetre or two of its level (the range noise runs mostly
along the ray, which meets a tread at a grazing angle), a face's points scatter several
millimetres in front of and behind its plane (the ray meets it nearly head on). So a point
a few millimetres below a nosing may well be the face's, and one a centimetre in front of
a face, at the level's height, is the tread's.

Here every tread or riser point with a face beside it and a level at its height is given to
the surface it is nearer to, each distance counted in that surface's own scatter:

- the face: a line fitted in plan to the riser points within ``radius_m`` (PCA, refitted once
  on the points within 2.5 sigma); the point's distance to it, in units of ``sigma_face``;
- the level: the median height of the tread (or floor) points within ``radius_m`` at the
  point's height (within ``band_m``) and clear of the face; the point's height above or
  below it, in units of ``sigma_level``.

The point is riser when the first is the smaller. Both scatters (1.4826 x the median
absolute residual) are pooled over the corners of each stair (its region): a corner has
too few points for a sigma of its own, and a stair's answer then depends on its own points
only. They come out at a few millimetres for a face and about one for a level (the
millimetre of the LAS coordinates; the tread's own noise is below it).

On straight stairs this rule puts fewer corner points on the wrong surface than the height
rules, with fitted planes as with a stair's true ones. Skipped (class kept) where the riser
points around do not line up in plan (a corner of two faces, two faces of a shallow going)
or no level is found. A tread and a riser are the paper's (Balado et al. 2018, Sec. 3.2)
and docs/method.md section 2.

Cost: two k-nearest queries in plan over the tread and riser points only (a few thousand in a
street) and a 2 x 2 eigen-decomposition per point: O(M k log M) for M such points.
"""
import dataclasses

import numpy as np
from scipy.spatial import cKDTree

from ..geometry import group_median, row_median
from .stair_faces import points_and_classes

__all__ = ["refine_stair_corners"]

_MAD = 1.4826  # median absolute deviation -> sigma of a normal distribution


@dataclasses.dataclass
class _Faces:
    """The face beside each corner point: a line in plan through the riser points around.

    Attributes
    ----------
    cand : ndarray (M,) int64
        The tread and riser points with enough riser points around (indices into the cloud).
    centre : ndarray (M, 2) float64
        A point of each face's line.
    normal : ndarray (M, 2) float64
        Unit normal of the line, across the face, in plan.
    sigma_face : ndarray (M,) float64
        Scatter of the face's points about it (m).
    to_face : ndarray (M,) float64
        Distance of the point to it (m).
    ok : ndarray (M,) bool
        The face holds enough inliers and they line up.
    """

    cand: np.ndarray
    centre: np.ndarray
    normal: np.ndarray
    sigma_face: np.ndarray
    to_face: np.ndarray
    ok: np.ndarray


def _faces(xyz, riser, cand, radius_m, k, min_face_points, min_linearity, min_sigma_m):
    """The face: riser points around in plan, a line through them (PCA), refitted on inliers.

    Parameters
    ----------
    xyz : ndarray (N, 3) float64
    riser, cand : ndarray int64
        The riser points, and the tread and riser points to decide (indices into *xyz*).
    radius_m, k, min_face_points, min_linearity, min_sigma_m
        As :func:`refine_stair_corners`.

    Returns
    -------
    _Faces or None
        None where no point has *min_face_points* riser points around.
    """
    kf = min(k, len(riser))
    dist, near = cKDTree(xyz[riser, :2]).query(xyz[cand, :2], k=kf, distance_upper_bound=radius_m)
    dist, near = dist.reshape(len(cand), kf), near.reshape(len(cand), kf)
    face_pt = riser[np.minimum(near, len(riser) - 1)]
    w = np.isfinite(dist) & (face_pt != cand[:, None])  # not itself
    keep = w.sum(axis=1) >= min_face_points
    cand, w = cand[keep], w[keep]
    if not len(cand):
        return None
    pts = xyz[face_pt[keep], :2]  # (M, K, 2)
    for _ in range(2):  # fit, keep the points within 2.5 sigma, fit again
        wf = w.astype(np.float64)
        cnt = np.maximum(wf.sum(axis=1), 1.0)
        centre = (wf[:, :, None] * pts).sum(axis=1) / cnt[:, None]
        d = (pts - centre[:, None, :]) * wf[:, :, None]
        evals, evecs = np.linalg.eigh(np.einsum("mki,mkj->mij", d, d))
        linearity = (evals[:, 1] - evals[:, 0]) / np.maximum(evals[:, 1], 1e-12)
        normal = evecs[:, :, 0]  # across the face, in plan
        res = np.abs(np.einsum("mki,mi->mk", pts - centre[:, None, :], normal))
        sigma_face = np.maximum(_MAD * row_median(res, w), min_sigma_m)
        w = w & (res <= 2.5 * sigma_face[:, None])
    sigma_face = np.maximum(_MAD * row_median(res, w), min_sigma_m)
    to_face = np.abs(np.einsum("mi,mi->m", xyz[cand, :2] - centre, normal))
    ok = (w.sum(axis=1) >= min_face_points) & (linearity >= min_linearity)
    return _Faces(cand, centre, normal, sigma_face, to_face, ok)


@dataclasses.dataclass
class _Levels:
    """The level beside each corner point: tread or floor points around at its height.

    Attributes
    ----------
    lp : ndarray (M, K) int64
        The level points looked at (indices into the cloud).
    at : ndarray (M, K) bool
        Those at the point's height and clear of the face.
    sigma_level : ndarray (M,) float64
        Scatter of the level's points about its median height (m).
    above_level : ndarray (M,) float64
        Height of the point above or below that median (m).
    """

    lp: np.ndarray
    at: np.ndarray
    sigma_level: np.ndarray
    above_level: np.ndarray


def _levels(xyz, level_pts, faces, radius_m, band_m, k, min_sigma_m):
    """The level: tread or floor points around at the point's height, clear of the face.

    Parameters
    ----------
    xyz : ndarray (N, 3) float64
    level_pts : ndarray (L,) int64
        Tread and floor points (indices into *xyz*).
    faces : _Faces
    radius_m, band_m, k, min_sigma_m
        As :func:`refine_stair_corners`.

    Returns
    -------
    _Levels
    """
    cand, centre, normal = faces.cand, faces.centre, faces.normal
    kl = min(k, len(level_pts))
    dist, near = cKDTree(xyz[level_pts, :2]).query(xyz[cand, :2], k=kl, distance_upper_bound=radius_m)
    dist, near = dist.reshape(len(cand), kl), near.reshape(len(cand), kl)
    found = np.isfinite(dist)
    lp = level_pts[np.minimum(near, len(level_pts) - 1)]
    z_l = xyz[lp, 2]
    clear = np.abs(np.einsum("mki,mi->mk", xyz[lp, :2] - centre[:, None, :], normal)) > 2.5 * faces.sigma_face[:, None]
    at = found & clear & (np.abs(z_l - xyz[cand, 2][:, None]) < band_m) & (lp != cand[:, None])
    level_z = row_median(z_l, at)
    sigma_level = np.maximum(_MAD * row_median(np.abs(z_l - level_z[:, None]), at), min_sigma_m)
    return _Levels(lp, at, sigma_level, np.abs(xyz[cand, 2] - level_z))


def _nearer_face(faces, levels, ok, groups):
    """Whether each point is nearer the face than the level, in each one's pooled scatter.

    One scatter per surface kind and stair: a handful of points per corner gives a noisy
    sigma of its own, and per stair the answer depends on that stair's points only (a
    strip or tile holding the stair gives the single pass's), its range from the scanner
    setting its noise.

    Parameters
    ----------
    faces : _Faces
    levels : _Levels
    ok : ndarray (M,) bool
        Points with a face and a level; only they set the scatters.
    groups : ndarray (N,) int or None
        The stair of each point of the cloud.

    Returns
    -------
    ndarray (M,) bool
    """
    cand = faces.cand
    group = np.zeros(len(cand), np.int64) if groups is None else np.asarray(groups)[cand].astype(np.int64)
    keys, face_med = group_median(group[ok], faces.sigma_face[ok], upper=False)
    _, level_med = group_median(group[ok], levels.sigma_level[ok], upper=False)
    at_key = np.clip(np.searchsorted(keys, group), 0, len(keys) - 1)  # ok rows always find theirs
    face_score = faces.to_face / face_med[at_key]
    level_score = levels.above_level / level_med[at_key]
    return face_score < level_score


def refine_stair_corners(xyz, cls, tread_code, riser_code, floor_codes=(), radius_m=0.25, band_m=0.03, k=48,
                         min_face_points=6, min_linearity=0.9, min_sigma_m=0.001, groups=None):
    """New classes for the tread and riser points at the corners of steps.

    The steps of the module's description: the face (:func:`_faces`), the level
    (:func:`_levels`), the nearer of the two in pooled scatters (:func:`_nearer_face`).

    Parameters
    ----------
    xyz : ndarray (N, 3) float64
    cls : ndarray (N,) class codes
    tread_code, riser_code : int
    floor_codes : tuple of int
        Classes that are a level too (the pavement in front of a first step).
    radius_m : float
        Plan radius of the face and the level around a point (m). A scan line leaves
        one column of points on a face; the face's line needs several columns (lines
        are 7-8 cm apart at street scan rates), and stays under a going (0.28 m), so
        that the next face is out of reach. 0.20 and 0.30 m did worse than 0.25 m.
    band_m : float
        A level is looked for within this height of the point (m): the stair level
        tolerance; a riser is higher (>= 0.08 m).
    k : int
        Neighbours looked at per point, for the face and for the level (32 does as well).
    min_face_points : int
        Fewer riser points around: no face to measure against, the class stays.
    min_linearity : float
        The riser points around must line up in plan ((l1 - l2) / l1 of their scatter):
        a face's plane, not a corner of two faces nor two faces of a shallow going
        (0.8 does about as well).
    min_sigma_m : float
        Floor of both scatters (m): a handful of points can line up too well.
    groups : ndarray (N,) int, optional
        The stair of each point (its region): the scatters are pooled per stair. None:
        over the whole cloud.

    Returns
    -------
    new_cls : ndarray (N,) class codes, only tread and riser points changed

    Raises
    ------
    ValueError
        If the arrays do not match or a distance is not positive.
    """
    xyz, cls = points_and_classes(xyz, cls)
    if min(radius_m, band_m, min_sigma_m) <= 0 or k < min_face_points or min_face_points < 3:
        raise ValueError("radius_m, band_m, min_sigma_m must be > 0 and 3 <= min_face_points <= k")
    new_cls = cls.copy()
    riser = np.flatnonzero(cls == riser_code)
    level_pts = np.flatnonzero(np.isin(cls, (tread_code,) + tuple(floor_codes)))
    cand = np.flatnonzero(np.isin(cls, (tread_code, riser_code)))
    if len(riser) < min_face_points or not len(level_pts) or not len(cand):
        return new_cls
    faces = _faces(xyz, riser, cand, radius_m, k, min_face_points, min_linearity, min_sigma_m)
    if faces is None:
        return new_cls
    levels = _levels(xyz, level_pts, faces, radius_m, band_m, k, min_sigma_m)
    ok = faces.ok & (levels.at.sum(axis=1) >= 3)
    if not ok.any():
        return new_cls
    is_riser = _nearer_face(faces, levels, ok, groups)
    # a riser point that goes to the level takes the level's class: the most common one of
    # the level points around (the pavement before a first step, the foot of whose face
    # the height rules may have made tread)
    cand, at, lp = faces.cand, levels.at, levels.lp
    codes = np.array((tread_code,) + tuple(floor_codes))
    votes = np.stack([(at & (cls[lp] == c)).sum(axis=1) for c in codes], axis=1)
    level_cls = codes[np.argmax(votes, axis=1)]
    new_cls[cand[ok & is_riser]] = riser_code
    back = ok & ~is_riser & (cls[cand] == riser_code)
    new_cls[cand[back]] = level_cls[back]
    return new_cls
