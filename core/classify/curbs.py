"""Curb lines from lateral height profiles across the trajectory (beyond the paper).

The paper finds curbs as low vertical regions (Balado et al. 2018, Sec. 3.2) and
separates road from sidewalk by a normal-variance break (Sec. 3.1.5, Alg. 5); both fail
where the curb is low (< 5 cm, the paper's own limit), lowered at a crossing (no break:
the sidewalks join the road) or hidden behind parked cars. Here the ground is put in the
trajectory's frame (s along, t across, left positive), a height profile is taken across
it every metre, and the curb on each side is the first step up of at least
``min_curb_height_m`` going out from the vehicle. Curb positions are then cleaned and
interpolated along the street, so a lowered or occluded stretch inherits the line of its
neighbours. Complexity O(N log N).
"""
import dataclasses
import warnings

import numpy as np
from scipy.ndimage import median_filter
from scipy.spatial import cKDTree

from ..geometry import group_median, resample_polyline

__all__ = ["trajectory_frame", "CurbLines", "find_curb_lines", "refine_faces", "curb_points", "curb_face_test",
           "road_level"]


def trajectory_frame(xy, traj_xy, step_m=0.25, return_tangent=False):
    """Station s (m along) and signed offset t (m, left positive) of points *xy*.

    Parameters
    ----------
    xy : ndarray (N, 2) float64
    traj_xy : array_like (M, 2) or (M, 3)
        The trajectory's positions (only x, y are used).
    step_m : float
        The trajectory is resampled every *step_m* (m); a point takes its nearest sample.
    return_tangent : bool

    Returns
    -------
    s, t : ndarray (N,) float64
    tangent : ndarray (N, 2) float64
        Only with *return_tangent*: the unit xy direction of the trajectory at each
        point's nearest station.
    """
    stations, samples, tangent = resample_polyline(np.asarray(traj_xy, dtype=np.float64)[:, :2], step_m)
    _, i = cKDTree(samples).query(xy, workers=-1)
    d = xy - samples[i]
    s = stations[i] + np.einsum("ij,ij->i", d, tangent[i])
    t = tangent[i, 0] * d[:, 1] - tangent[i, 1] * d[:, 0]
    return (s, t, tangent[i]) if return_tangent else (s, t)


@dataclasses.dataclass
class CurbLines:
    """Curb offset per station bin and side (+1 left, -1 right).

    Attributes
    ----------
    s0, ds : float
        Station of the first bin's start and the bin length (m).
    offset : dict side -> ndarray (S,) float64
        Distance of the curb face from the trajectory (m, positive), NaN where the side
        has no curb.
    foot_z, top_z : dict side -> ndarray (S,) float64
        Road and sidewalk level beside it (m).
    found : dict side -> ndarray (S,) bool
        Bins where a step was measured (not interpolated).
    refined : dict side -> ndarray (S,) bool, or None
        Bins whose offset was put on the face's points by :func:`refine_faces` (None
        before).
    """

    s0: float
    ds: float
    offset: dict
    foot_z: dict
    top_z: dict
    found: dict
    refined: dict = None

    def refined_at(self, side, s):
        """Whether the line at stations *s* was refined onto its face (False outside).

        Parameters
        ----------
        side : int
            +1 left, -1 right.
        s : ndarray (N,) float64

        Returns
        -------
        ndarray (N,) bool
        """
        if self.refined is None:
            return np.zeros(np.shape(s), dtype=bool)
        flags = self.refined[side]
        k = np.floor((np.asarray(s) - self.s0) / self.ds).astype(np.int64)
        inside = (k >= 0) & (k < len(flags))
        return inside & flags[np.clip(k, 0, len(flags) - 1)]

    def at(self, side, s, what="offset"):
        """The line's *what* ("offset", "foot_z" or "top_z") at stations *s*, interpolated.

        Parameters
        ----------
        side : int
            +1 left, -1 right.
        s : ndarray (N,) float64
        what : str

        Returns
        -------
        ndarray (N,) float64, NaN everywhere where the side has no value
        """
        arr = getattr(self, "offset" if what == "offset" else what)[side]
        centres = self.s0 + (np.arange(len(arr)) + 0.5) * self.ds
        ok = np.isfinite(arr)
        if not ok.any():
            return np.full(np.shape(s), np.nan)
        return np.interp(s, centres[ok], arr[ok])


def _profile_medians(sbin, tbin, z, n_s, n_t):
    """Median z per (s, t) cell (NaN where empty).

    Parameters
    ----------
    sbin, tbin : ndarray (N,) int64
        Cell of each point along and across.
    z : ndarray (N,) float64
    n_s, n_t : int

    Returns
    -------
    ndarray (n_s, n_t) float64
    """
    uniq, med = group_median(sbin * n_t + tbin, z, upper=False)
    out = np.full(n_s * n_t, np.nan)
    out[uniq] = med
    return out.reshape(n_s, n_t)


def _ffill(a, limit):
    """Forward-fill NaNs along axis 1, at most *limit* cells.

    Parameters
    ----------
    a : ndarray (S, T) float64
    limit : int

    Returns
    -------
    ndarray (S, T) float64, a copy
    """
    out = a.copy()
    last = np.where(np.isfinite(a[:, :1]), a[:, :1], np.nan)
    gap = np.zeros((a.shape[0], 1))
    for j in range(a.shape[1]):
        col = a[:, j:j + 1]
        fin = np.isfinite(col)
        gap = np.where(fin, 0, gap + 1)
        last = np.where(fin, col, last)
        out[:, j:j + 1] = np.where(fin, col, np.where(gap <= limit, last, np.nan))
    return out


def _first_step(prof, w, lvl, dt, min_curb_height_m, max_curb_height_m):
    """The first step up of each profile going out from the vehicle, and its face.

    Parameters
    ----------
    prof : ndarray (S, T) float64
        Height profiles across the trajectory, one per station bin (:func:`_profile_medians`).
    w, lvl : int
        The rise window and the level window (cells).
    dt : float
        Cell across (m).
    min_curb_height_m, max_curb_height_m : float

    Returns
    -------
    has : ndarray (S,) bool
        Profiles with a step.
    foot, top : ndarray (S,) float64
        Road and sidewalk level at the step (NaN without).
    offset : ndarray (S,) float64
        Distance of the face from the trajectory (m; NaN without).
    """
    n_s, n_t = prof.shape
    # rise[j] = level just outside j minus level at j; a curb is the first j (going
    # out) where the rise exceeds the minimum and the outer level stays up
    pad = np.full((n_s, w + lvl + 1), np.nan)
    p = np.concatenate([prof, pad], axis=1)
    with np.errstate(invalid="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN cells beyond the data
        rise = p[:, w:w + n_t] - prof
        outer = np.nanmedian(np.stack([p[:, w + k:w + k + n_t] for k in range(lvl)]), axis=0) - prof
    step = (rise > min_curb_height_m) & (outer > min_curb_height_m) & (outer < max_curb_height_m)
    # the road near the vehicle (first 0.5 m) is never a curb
    step[:, : int(0.5 / dt)] = False
    has = step.any(axis=1)
    j = np.argmax(step, axis=1)
    rows = np.arange(n_s)
    jj = np.clip(j, 0, n_t - 1)
    foot = np.where(has, prof[rows, jj], np.nan)
    top = np.where(has, foot + outer[rows, jj], np.nan)
    # the face is where the profile first passes half-way from foot to top
    ahead = np.stack([p[rows, np.clip(jj + k, 0, p.shape[1] - 1)] for k in range(w + 2)], axis=1)
    with np.errstate(invalid="ignore"):
        past = ahead > (0.5 * (foot + top))[:, None]
    k_mid = np.where(past.any(axis=1), np.argmax(past, axis=1), w)
    offset = np.where(has, (j + k_mid) * dt, np.nan)
    return has, foot, top, offset


def find_curb_lines(s, t, z, min_curb_height_m=0.025, max_curb_height_m=0.3, ds=1.0, dt=0.05,
                    max_offset_m=15.0, rise_window_m=0.2, level_window_m=0.5, smooth_bins=11,
                    outlier_m=0.3, min_found_share=0.2, max_level_above_road_m=0.6):
    """Curb line on each side of the trajectory from ground points (s, t, z).

    The module's method: a height profile across the trajectory every *ds*, the first
    step up going out from the vehicle, then cleaned along the street.

    Parameters
    ----------
    s, t, z : ndarray (N,) float64
        Station, signed offset (:func:`trajectory_frame`) and height of the ground points.
    min_curb_height_m, max_curb_height_m : float
        Heights of a curb's step (m).
    ds, dt : float
        Profile spacing along and cell across (m).
    max_offset_m : float
        Farthest a curb is looked for from the trajectory (m).
    rise_window_m, level_window_m : float
        Distance over which the step rises, and the width of the level beyond it (m).
    smooth_bins : int
        Median filter along the street (bins) against which outliers are found.
    outlier_m : float
        Offsets this far from the filtered line are dropped (m).
    min_found_share : float
        A side where fewer bins measured a step has no curb.
    max_level_above_road_m : float
        Ground this far above the road (car roofs, benches) is left out (m).

    Returns
    -------
    CurbLines
    """
    s0 = float(np.floor(s.min()))
    n_s = int(np.ceil((s.max() - s0) / ds)) + 1
    n_t = int(np.ceil(max_offset_m / dt))
    # keep the ground near road level (cars' roofs and benches are not profiles)
    level = road_level(s, t, z, ds)
    if level is not None:
        low = z < level(s) + max_level_above_road_m
        s, t, z = s[low], t[low], z[low]
    w = max(1, int(round(rise_window_m / dt)))
    lvl = max(2, int(round(level_window_m / dt)))
    lines = {"offset": {}, "foot_z": {}, "top_z": {}, "found": {}}
    for side in (1, -1):
        m = (t * side >= 0) & (np.abs(t) < max_offset_m)
        sb = np.floor((s[m] - s0) / ds).astype(np.int64)
        tb = np.floor(np.abs(t[m]) / dt).astype(np.int64)
        prof = _ffill(_profile_medians(sb, tb, z[m], n_s, n_t), limit=w)
        has, foot, top, offset = _first_step(prof, w, lvl, dt, min_curb_height_m, max_curb_height_m)
        found = has.copy()
        if found.mean() < min_found_share:
            offset[:] = np.nan
            found[:] = False
        else:
            med = _nan_median_filter(offset, smooth_bins)
            bad = np.abs(offset - med) > outlier_m
            offset[bad] = np.nan
            found &= ~bad
        lines["offset"][side] = offset
        lines["foot_z"][side] = np.where(found, foot, np.nan)
        lines["top_z"][side] = np.where(found, top, np.nan)
        lines["found"][side] = found
    return CurbLines(s0=s0, ds=ds, **lines)


def refine_faces(lines, s, t, z, search_m=0.15, min_points=3, min_height_m=0.06):
    """Put each measured curb line on its face: the median offset of the face's points.

    The profiles place a face to a ``dt`` bin (5 cm) and from horizontal points only, so a
    line can stand 5-8 cm off the face and the curb band then misses it. Here, per station
    bin and side where a curb was measured, the points (any, not only the ground) within
    *search_m* of the line whose height lies in the middle half between the road (foot)
    and the sidewalk (top) are on the face; with at least *min_points* of them the line
    moves to their median offset. Curbs lower than *min_height_m* keep the profile's line:
    the middle half of their face is within the noise of the road and the sidewalk.
    O(N log N).

    Parameters
    ----------
    lines : CurbLines
    s, t, z : ndarray (N,) float64
        Station, signed offset and height of every point.
    search_m, min_points, min_height_m : float, int, float

    Returns
    -------
    CurbLines, a copy
    """
    out = CurbLines(s0=lines.s0, ds=lines.ds, offset={k: v.copy() for k, v in lines.offset.items()},
                    foot_z=lines.foot_z, top_z=lines.top_z, found=lines.found,
                    refined={side: np.zeros(len(v), dtype=bool) for side, v in lines.offset.items()})
    sb = np.floor((s - lines.s0) / lines.ds).astype(np.int64)
    for side in (1, -1):
        off = out.offset[side]
        n_s = len(off)
        inside = (sb >= 0) & (sb < n_s) & (t * side > 0)
        k = np.where(inside, sb, 0)
        found = inside & lines.found[side][k]
        foot, top = lines.foot_z[side][k], lines.top_z[side][k]
        with np.errstate(invalid="ignore"):
            face = (found & (top - foot >= min_height_m) & (np.abs(t * side - off[k]) < search_m)
                    & (z > foot + 0.25 * (top - foot))
                    & (z < top - 0.25 * (top - foot)))
        if not face.any():
            continue
        bins, med = group_median(k[face], (t * side)[face], upper=False)
        count = np.bincount(k[face], minlength=n_s)[bins]
        ok = count >= min_points
        off[bins[ok]] = med[ok]
        out.refined[side][bins[ok]] = True
    return out


def road_level(s, t, z, ds=1.0, under_m=1.0):
    """Height of the road under the vehicle along the street.

    The median z of the points within *under_m* of the trajectory, per *ds* bin,
    interpolated along s.

    Parameters
    ----------
    s, t, z : ndarray (N,) float64
    ds, under_m : float

    Returns
    -------
    callable ndarray (M,) -> ndarray (M,) float64, s -> z; None without points under the
    trajectory
    """
    under = np.abs(t) < under_m
    if not under.any():
        return None
    s0 = float(np.floor(s.min()))
    uniq, med = group_median(np.floor((s[under] - s0) / ds).astype(np.int64), z[under])
    centres = s0 + (uniq + 0.5) * ds
    return lambda q: np.interp(q, centres, med)


def _nan_median_filter(a, size):
    """Median filter of *a* (S,) over *size* bins, NaNs filled by interpolation first.

    Returns
    -------
    ndarray (S,) float64 (*a* itself when it holds no finite value)
    """
    filled = a.copy()
    ok = np.isfinite(a)
    if not ok.any():
        return a
    idx = np.arange(len(a))
    filled[~ok] = np.interp(idx[~ok], idx[ok], a[ok])
    return median_filter(filled, size=size, mode="nearest")


def curb_points(s, t, z, lines, band_m=0.12, margin_m=0.006):
    """Points on the face or edge of a curb: near the line, between road and sidewalk level.

    Parameters
    ----------
    s, t, z : ndarray (N,) float64
    lines : CurbLines
    band_m : float
        Horizontal distance from the line (m).
    margin_m : float
        Height above the foot and below the top (m).

    Returns
    -------
    mask : ndarray (N,) bool
    """
    mask = np.zeros(len(s), dtype=bool)
    for side in (1, -1):
        off = lines.at(side, s)
        foot = lines.at(side, s, "foot_z")
        top = lines.at(side, s, "top_z")
        near = np.abs(t * side - off) < band_m
        with np.errstate(invalid="ignore"):
            between = (z > foot + margin_m) & (z < top - margin_m)
        mask |= near & between & np.isfinite(off)
    return mask


def curb_face_test(s, t, z, cls, lines, band_m, curb_code, road_code, sidewalk_code, bevel_m=None,
                   column_m=None, column_from=(), column_foot_front_m=None):
    """Keep the class curb only on the face of a measured curb.

    Where the profiles measured a curb line at a point's station (on its side of the
    trajectory), a curb point must lie within *band_m* of the face and between the road
    (foot) and sidewalk (top) levels there; otherwise it goes to the road, when below half
    the curb height, or to the sidewalk. Curb points where no line was measured keep
    their class. With *bevel_m*, a point more than that behind the face and in the upper
    half of the curb is on the sidewalk's edge, not on the stone's bevel (the band is
    symmetric and allows for the line's placement; behind the face only the bevel is curb).

    With *column_m*, where the line was refined onto the face's points
    (:func:`refine_faces`), the face is known to about a centimetre: a point of a class in
    *column_from* within *column_m* of it, from the foot (less *column_m*) up to the top, is
    on the face and becomes curb (the face's lowest centimetres are at road height, and the
    segmentation gives them to the road or to nothing); a curb point more than *column_m*
    in front of the face and in its lower half is road. In the face's lowest quarter the
    column begins *column_foot_front_m* in front of the line (there road and face points
    are at one height, and the road's can lie 1-2 cm in front of the face).

    Parameters
    ----------
    s, t, z : ndarray (N,) float64
    cls : ndarray (N,) uint8
    lines : CurbLines
    band_m : float or ndarray (N,)
    curb_code, road_code, sidewalk_code : int
    bevel_m, column_m, column_foot_front_m : float or None
    column_from : tuple of int

    Returns
    -------
    cls : ndarray (N,) uint8, a copy
    moved : int
        Points whose class changed.
    """
    cls = cls.copy()
    sel = cls == curb_code
    if column_m is not None and len(column_from):
        sel |= np.isin(cls, column_from)
    idx = np.flatnonzero(sel)
    if not len(idx):
        return cls, 0
    side = np.where(t[idx] >= 0, 1, -1)
    off = np.full(len(idx), np.nan)
    foot = np.full(len(idx), np.nan)
    top = np.full(len(idx), np.nan)
    refined = np.zeros(len(idx), dtype=bool)
    for sd in (1, -1):
        m = side == sd
        off[m] = lines.at(sd, s[idx[m]])
        foot[m] = lines.at(sd, s[idx[m]], "foot_z")
        top[m] = lines.at(sd, s[idx[m]], "top_z")
        refined[m] = lines.refined_at(sd, s[idx[m]])
    measured = np.isfinite(off) & np.isfinite(foot) & np.isfinite(top) & (top > foot)
    d = t[idx] * side - off  # > 0 behind the face, on the sidewalk side
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = (z[idx] - foot) / (top - foot)
    is_curb = cls[idx] == curb_code
    band = np.broadcast_to(np.asarray(band_m, dtype=np.float64), cls.shape)[idx]
    off_face = is_curb & measured & ((np.abs(d) > band) | (rel < 0.0) | (rel > 1.0))
    if bevel_m is not None:
        off_face |= is_curb & measured & (d > bevel_m) & (rel >= 0.5)
    on_column = np.zeros(len(idx), dtype=bool)
    if column_m is not None:
        column = measured & refined
        with np.errstate(invalid="ignore"):
            front = np.where(rel < 0.25, column_foot_front_m if column_foot_front_m is not None else column_m,
                             column_m)
            on_column = column & (d >= -front) & (d <= column_m) & (z[idx] >= foot - column_m) & (rel <= 1.0)
            off_face |= is_curb & column & (d < -column_m) & (rel < 0.5)
        off_face &= ~on_column
    cls[idx[off_face & (rel < 0.5)]] = road_code
    cls[idx[off_face & ~(rel < 0.5)]] = sidewalk_code
    promote = on_column & ~is_curb
    cls[idx[promote]] = curb_code
    return cls, int(off_face.sum() + promote.sum())
