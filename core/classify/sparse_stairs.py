"""Sparse stairs: a steep rough slope whose points fit a staircase profile.

Beyond the paper (Balado et al. 2018, Sec. 3.2 finds treads and risers as regions, which a
sparse scan does not give; docs/method.md section 2 for what a stair's classes hold).
Far from the scanner (10-25 m) a stair holds a few points per tread and one or two per
0.1 m of riser: too few for the height map of :mod:`.stairs` (its treads break into
fragments smaller than a tread) and for any per-cell face test. Seen at 0.25 m, though,
a stair is a plane as steep as riser / going (25-85 %, steeper than any ramp, gentler than
a wall) that fits its points badly (the steps stand out of it), and its points lie on a
step profile: in the ascent coordinate *u* and height *z* the risers stand at
:math:`u_0 + k d` and the treads at :math:`z_0 + k h`. So:

1. *steep cells*: a plane fitted by least squares to the points of each 3 x 3 window of
   ``cell_m`` cells; cells whose slope is a stair's and whose residual is a stair's
   roughness (more than noise, less than a car or a bush) are joined into candidates;
2. *the profile*: for each candidate the ascent direction is the mean gradient; the going
   *d* is among the periods at which the face points bunch in *u* (the mean resultant
   length of :math:`e^{2 \\pi i u / d}`, a Rayleigh test; its phase gives :math:`u_0`):
   the one whose profile holds most points. The riser *h* is searched near the slope
   times *d*, and :math:`z_0` is the mode of :math:`z - h \\lceil (u - u_0) / d \\rceil`
   (tread points sit on it); a least-squares line through the risers' positions then
   refines *d* and :math:`u_0`;
3. *acceptance*: most of the candidate's points lie on the profile (a smooth slope, a car
   or a bush do not) and at least ``min_risers`` risers hold points inside their height
   that are not one floor scan line on a cross slope;
4. *labels*: points on a riser of the profile are riser, points on a level between the
   lowest and the highest riser are tread; the ground below and the landing above keep
   their class.

Complexity: O(N) for the rasters and the fits over the N candidate points, O(M P) for the
profile over the M points of the candidates and the P periods tried.
"""
import dataclasses
from typing import NamedTuple

import numpy as np
from scipy import ndimage

from ..geometry import floor_points

__all__ = ["SparseStairs", "SparseStairParams", "StepProfile", "detect_sparse_stairs"]


@dataclasses.dataclass(frozen=True)
class StepProfile:
    """The step profile fitted to one sparse stair.

    Attributes
    ----------
    riser_m : float, the fitted riser height (m)
    going_m : float, the fitted going (tread depth, m)
    ascent_xy : tuple of float, the unit vector (2,) up the stair in plan
    share : float, the share (0-1) of its candidate's points on the profile
    """

    riser_m: float
    going_m: float
    ascent_xy: tuple
    share: float


@dataclasses.dataclass
class SparseStairs:
    """Per-point result of :func:`detect_sparse_stairs`.

    Attributes
    ----------
    tread, riser : ndarray (N,) bool
    stair : ndarray (N,) int32, the stair a tread or riser point belongs to, else -1
    n_stairs : int
    risers_per_stair : list of int
    profiles : list of StepProfile, the profile fitted to each stair
    """

    tread: np.ndarray
    riser: np.ndarray
    stair: np.ndarray
    n_stairs: int
    risers_per_stair: list
    profiles: list


def _no_stairs(n):
    """The :class:`SparseStairs` of *n* points without a stair."""
    return SparseStairs(np.zeros(n, bool), np.zeros(n, bool), np.full(n, -1, np.int32), 0, [], [])


def _window_planes(ij, xy, z, shape, size):
    """Least-squares plane z = a x + b y + c over each size x size window of cells (step 1).

    Parameters
    ----------
    ij : ndarray (M, 2) int64
        Cell of each point.
    xy : ndarray (M, 2) float64
        Point coordinates in cells from the grid's origin.
    z : ndarray (M,) float64
    shape : (int, int)
        Raster shape.
    size : int
        Window side (cells).

    Returns
    -------
    a, b : ndarray shape float64
        Slope per cell (per cell unit), nan in windows of fewer than 6 points.
    resid : ndarray shape float64
        Residual standard deviation (m) of the window's plane.
    n : ndarray shape float64
        Points of the window.
    """
    n_cells = shape[0] * shape[1]
    key = ij[:, 0] * shape[1] + ij[:, 1]
    # coordinates in cells from the grid's origin (hundreds at most): in float64 the
    # moments E[x^2] - E[x]^2 keep far more precision than a cell needs
    x, y = xy[:, 0], xy[:, 1]
    sums = {}
    for name, w in (("n", None), ("x", x), ("y", y), ("z", z), ("xx", x * x), ("yy", y * y), ("xy", x * y),
                    ("xz", x * z), ("yz", y * z), ("zz", z * z)):
        grid = np.bincount(key, weights=w, minlength=n_cells).reshape(shape).astype(np.float64)
        sums[name] = ndimage.uniform_filter(grid, size=size, mode="constant") * size * size
    n = sums["n"]
    with np.errstate(invalid="ignore", divide="ignore"):
        mx, my, mz = sums["x"] / n, sums["y"] / n, sums["z"] / n
        sxx = sums["xx"] / n - mx * mx
        syy = sums["yy"] / n - my * my
        sxy = sums["xy"] / n - mx * my
        sxz = sums["xz"] / n - mx * mz
        syz = sums["yz"] / n - my * mz
        szz = sums["zz"] / n - mz * mz
        det = sxx * syy - sxy * sxy
        a = (sxz * syy - syz * sxy) / det
        b = (syz * sxx - sxz * sxy) / det
        resid = szz - a * sxz - b * syz
    bad = (n < 6) | ~(det > 0.05)
    a[bad] = b[bad] = np.nan
    return a, b, np.sqrt(np.maximum(resid, 0.0)), n


def _period(values, periods):
    """Mean resultant length and phase of *values* at each of *periods* (step 2).

    Parameters
    ----------
    values : ndarray (N,) float64
    periods : ndarray (P,) float64

    Returns
    -------
    resultant : ndarray (P,) float64
        Mean resultant length of :math:`e^{2 \\pi i v / d}`, 0 to 1.
    phase : ndarray (P,) float64
        Where in each period the values bunch, 0 to the period.
    """
    ang = (2 * np.pi) * values[:, None] / periods[None, :]
    c, s = np.cos(ang).mean(axis=0), np.sin(ang).mean(axis=0)
    return np.hypot(c, s), np.mod(np.arctan2(s, c), 2 * np.pi) / (2 * np.pi) * periods


def _sloping_line(points, ascent, line_max_residual_m=0.01, min_spread_m=0.015):
    """Whether a riser's off-level points are one floor scan line on a cross slope (step 3).

    A scan line across sloping ground that lies on a riser's plane spans more height than
    the tread tolerance, but its height is a linear function of the position across the
    stair; a riser's face points spread over its height at any position.

    Parameters
    ----------
    points : ndarray (M, 3) float64
    ascent : ndarray (2,) float64, unit
    line_max_residual_m, min_spread_m : float

    Returns
    -------
    bool
    """
    if len(points) < 3:
        return False
    z = points[:, 2]
    if np.percentile(z, 90) - np.percentile(z, 10) < min_spread_m:
        return False
    across = points[:, :2] @ np.array([-ascent[1], ascent[0]])
    coef = np.polyfit(across, z, 1)
    return float(np.std(z - np.polyval(coef, across))) < line_max_residual_m


def _going_candidates(resultant, fits, keep=0.9):
    """Indices of the periods worth a profile fit, longest first (step 2).

    Local maxima of the resultant length within *fits* reaching *keep* of the best, and
    the longest period that does (harmonics d/2, d/3 bunch too).

    Parameters
    ----------
    resultant : ndarray (P,) float64
    fits : ndarray (P,) bool
    keep : float

    Returns
    -------
    list of int
    """
    r = np.where(fits, resultant, -np.inf)
    top = r.max()
    peak = np.zeros(len(r), bool)
    peak[1:-1] = (r[1:-1] >= r[:-2]) & (r[1:-1] >= r[2:])
    peak[0], peak[-1] = r[0] >= r[1], r[-1] >= r[-2]
    good = np.flatnonzero(r >= keep * top)
    out = set(np.flatnonzero(peak & (r >= keep * top)).tolist()) | {int(good[-1])}
    return sorted(out, reverse=True)


class _Profile(NamedTuple):
    """A step profile fitted to a candidate's points (u along the ascent, z up)."""

    share: float  # of the points on a tread or a riser
    going: float  # d (m)
    riser: float  # h (m)
    z0: float  # level of tread 0 (m)
    on_tread: np.ndarray  # (M,) bool
    on_riser: np.ndarray  # (M,) bool
    k_riser: np.ndarray  # (M,) the nearest riser's number
    step: np.ndarray  # (M,) the tread's number (tread k spans the going below riser k)
    phase: float  # u0 (m): u of riser 0


def _profile_frame(u, d, u0, riser_tolerance_m):
    """Where points at *u* stand in a profile of going *d* and phase *u0*.

    Independent of the heights.

    Parameters
    ----------
    u : ndarray (M,) float64
        Position along the ascent (m).
    d, u0, riser_tolerance_m : float

    Returns
    -------
    step : ndarray (M,) float64
        The tread's number: tread k spans the going below riser k.
    k_riser : ndarray (M,) float64
        The nearest riser's number.
    near_riser : ndarray (M,) bool
        Within *riser_tolerance_m* of that riser's plane.
    """
    pos = (u - u0) / d
    step = np.ceil(pos - 1e-9)
    k_riser = np.round(pos)
    return step, k_riser, np.abs(u - u0 - k_riser * d) <= riser_tolerance_m


def _on_levels(z, h, z0, step, k_riser, near_riser, tread_tolerance_m):
    """On a tread, on a riser, given the frame (:func:`_profile_frame`).

    Parameters
    ----------
    z : ndarray (M,) float64
    h, z0 : float
        Riser height and level of tread 0 (m).
    step, k_riser, near_riser : ndarray (M,)
        The frame of :func:`_profile_frame`.
    tread_tolerance_m : float

    Returns
    -------
    on_tread, on_riser : ndarray (M,) bool
    """
    on_tread = np.abs(z - h * step - z0) <= tread_tolerance_m
    on_riser = (near_riser & (z >= z0 + k_riser * h - tread_tolerance_m)
                & (z <= z0 + (k_riser + 1) * h + tread_tolerance_m))
    return on_tread, on_riser


def _face(on_tread, on_riser, u, u0, d, k_riser, edge_m):
    """The riser points of a profile where the riser band meets a tread (step 4).

    A point on both stays on the face only within *edge_m* (m, horizontal) of the riser's
    plane (None: the whole band). The tread level is the one on the point's side of the
    plane (:func:`_profile_frame`), so this takes the foot's and the nosing's tread lines
    off the face.

    Parameters
    ----------
    on_tread, on_riser : ndarray (M,) bool
    u : ndarray (M,) float64
    u0, d : float
    k_riser : ndarray (M,) float64
    edge_m : float or None

    Returns
    -------
    ndarray (M,) bool
    """
    if edge_m is None:
        return on_riser
    return on_riser & ~(on_tread & (np.abs(u - u0 - k_riser * d) > edge_m))


def _labels(on_tread, on_riser, u, u0, d, k_riser, step, k_lo, k_hi, edge_m):
    """Riser and tread points of an accepted profile (step 4).

    Faces of the risers k_lo..k_hi (:func:`_face`), and the tread levels between them that
    are not face.

    Parameters
    ----------
    on_tread, on_riser : ndarray (M,) bool
    u : ndarray (M,) float64
    u0, d : float
    k_riser, step : ndarray (M,) float64
    k_lo, k_hi : float
        The lowest and the highest riser of the flight.
    edge_m : float or None

    Returns
    -------
    riser, tread : ndarray (M,) bool
    """
    riser = _face(on_tread, on_riser, u, u0, d, k_riser, edge_m) & (k_riser >= k_lo) & (k_riser <= k_hi)
    tread = on_tread & (step > k_lo) & (step <= k_hi) & ~riser
    return riser, tread


def _fit_profile(u, z, d, u0, slope, riser_min_m, riser_max_m, riser_tolerance_m, tread_tolerance_m):
    """The riser height that puts most points on the step profile of going *d* and phase *u0*.

    The riser *h* is searched near slope x d; the level of tread 0 is the mode of
    z - h step (treads sit on it, riser points spread over a riser either side).

    Parameters
    ----------
    u, z : ndarray (M,) float64
        Position along the ascent and height (m).
    d, u0, slope : float
    riser_min_m, riser_max_m, riser_tolerance_m, tread_tolerance_m : float

    Returns
    -------
    _Profile or None
        None where the riser range holds no height.
    """
    step, k_riser, near_riser = _profile_frame(u, d, u0, riser_tolerance_m)
    best = None
    for h in np.arange(max(riser_min_m, 0.8 * slope * d), min(riser_max_m, 1.2 * slope * d) + 1e-9, 0.002):
        est = z - h * step
        hist, edges = np.histogram(est, bins=np.arange(est.min(), est.max() + 0.01, 0.005))
        z0 = edges[np.argmax(hist)] + 0.0025
        on_tread, on_riser = _on_levels(z, h, z0, step, k_riser, near_riser, tread_tolerance_m)
        share = (on_tread | on_riser).mean()
        if best is None or share > best.share:
            best = _Profile(share, d, h, z0, on_tread, on_riser, k_riser, step, u0)
    return best


def _refine_direction(fit, g, u, xy, z, floor, slope, riser_min_m, riser_max_m, going_min_m, going_max_m,
                      riser_tolerance_m, tread_tolerance_m):
    """The profile refitted along the ascent turned by the risers' tilt (step 2).

    The cells' mean gradient *g* is off by a degree or so, which puts the ends of a wide
    flight's risers (8.7 m) outside riser_tolerance_m. Least squares
    u = u0 + k d + tilt v over the face points of *fit* (v across the flight, over 1 m of it);
    the ascent turns by the tilt, and the refit is kept if it holds as many points.

    Parameters
    ----------
    fit : _Profile
    g : ndarray (2,) float64
        Unit ascent.
    u : ndarray (M,) float64
        Position along *g*.
    xy : ndarray (M, 2) float64
    z : ndarray (M,) float64
    floor : ndarray (M,) bool
        Floor points (:func:`..geometry.floor_points`).
    slope : float
    riser_min_m, riser_max_m, going_min_m, going_max_m, riser_tolerance_m, tread_tolerance_m : float

    Returns
    -------
    fit : _Profile
    g : ndarray (2,) float64
    u : ndarray (M,) float64
        The inputs where nothing is gained.
    """
    across = np.array([-g[1], g[0]])
    face = fit.on_riser & ~fit.on_tread & ~floor
    v = xy @ across
    if len(np.unique(fit.k_riser[face])) < 2 or np.ptp(v[face]) <= 1.0:
        return fit, g, u
    design = np.column_stack([fit.k_riser[face], np.ones(int(face.sum())), v[face] - v[face].mean()])
    tilt = np.linalg.lstsq(design, u[face], rcond=None)[0][2]
    if not 0.002 < abs(tilt) < 0.1:
        return fit, g, u
    g2 = g - tilt * across
    g2 /= np.linalg.norm(g2)
    u2 = xy @ g2
    d2, u02 = np.polyfit(fit.k_riser[face], u2[face], 1)
    if not going_min_m <= d2 <= going_max_m:
        return fit, g, u
    trial = _fit_profile(u2, z, d2, u02, slope, riser_min_m, riser_max_m, riser_tolerance_m, tread_tolerance_m)
    if trial is not None and trial.share >= fit.share:
        return trial, g2, u2
    return fit, g, u


@dataclasses.dataclass
class _Candidates:
    """The candidates of step 1: components of steep, rough cells and their points.

    Attributes
    ----------
    n : int
        Candidates, numbered 1..n.
    area : ndarray (n + 1,) float64
        Area (m^2) of each candidate's steep cells.
    touches : ndarray (n + 1,) bool
        Candidates within the avoid distance of a road or curb point.
    order, bounds : ndarray (M,), (n + 2,) int64
        The points of candidate c are ``order[bounds[c]:bounds[c + 1]]``.
    grad_a, grad_b : ndarray (n + 1,) float64
        Mean gradient (dz/dx, dz/dy) of each candidate's steep cells.
    """

    n: int
    area: np.ndarray
    touches: np.ndarray
    order: np.ndarray
    bounds: np.ndarray
    grad_a: np.ndarray
    grad_b: np.ndarray

    def members(self, c):
        """Indices (into the candidate points) of candidate *c*: ndarray (M,) int64."""
        return self.order[self.bounds[c]:self.bounds[c + 1]]


def _near_cells(xyz, avoid, origin, shape, cell_m, avoid_distance_m):
    """Cells within *avoid_distance_m* of a point of *avoid* (road and curbs), step 1.

    Parameters
    ----------
    xyz : ndarray (N, 3) float64
    avoid : ndarray (N,) bool or None
    origin : ndarray (2,) float64
        The raster's corner.
    shape : (int, int)
    cell_m, avoid_distance_m : float

    Returns
    -------
    ndarray shape bool
    """
    if avoid is not None and avoid.any():
        # cells within avoid_distance_m of a road or curb point take no part
        a_ij = np.floor((xyz[avoid, :2] - origin) / cell_m).astype(np.int64)
        inside = (a_ij[:, 0] >= 0) & (a_ij[:, 0] < shape[0]) & (a_ij[:, 1] >= 0) & (a_ij[:, 1] < shape[1])
        near = np.zeros(shape, bool)
        near[a_ij[inside, 0], a_ij[inside, 1]] = True
        return ndimage.binary_dilation(near, iterations=int(np.ceil(avoid_distance_m / cell_m)))
    return np.zeros(shape, bool)


def _steep_candidates(xyz, p, cell_m, slope_min, slope_max, rough_min_m, rough_max_m, avoid, avoid_distance_m):
    """Step 1: steep, rough cells joined into candidates, with their points.

    Parameters
    ----------
    xyz : ndarray (N, 3) float64
        The whole cloud (for *avoid*).
    p : ndarray (M, 3) float64
        The candidate points.
    cell_m, slope_min, slope_max, rough_min_m, rough_max_m, avoid_distance_m : float
        As :func:`detect_sparse_stairs`.
    avoid : ndarray (N,) bool or None

    Returns
    -------
    _Candidates or None
        None where no cell is steep and rough.
    """
    z = p[:, 2]
    origin = np.floor(p[:, :2].min(axis=0) / cell_m) * cell_m  # whole cells: the same in every tile
    ij = np.floor((p[:, :2] - origin) / cell_m).astype(np.int64)
    shape = (int(ij[:, 0].max()) + 2, int(ij[:, 1].max()) + 2)
    # slopes per cell unit -> per metre
    a, b, rough, _ = _window_planes(ij, (p[:, :2] - origin) / cell_m, z, shape, 3)
    a, b = a / cell_m, b / cell_m
    slope = np.hypot(a, b)
    occupied = np.zeros(shape, bool)
    occupied[ij[:, 0], ij[:, 1]] = True
    steep = (occupied & (slope >= slope_min) & (slope <= slope_max) & (rough >= rough_min_m)
             & (rough <= rough_max_m))
    near = _near_cells(xyz, avoid, origin, shape, cell_m, avoid_distance_m)
    comp, n_comp = ndimage.label(steep, structure=np.ones((3, 3)))
    if n_comp == 0:
        return None
    touches = np.zeros(n_comp + 1, bool)
    touches[np.unique(comp[near & (comp > 0)])] = True
    area = np.bincount(comp.ravel(), minlength=n_comp + 1) * cell_m ** 2
    # each candidate takes the points of its cells and of the cells around them
    grown = ndimage.grey_dilation(comp, size=(3, 3))
    comp_pt = grown[ij[:, 0], ij[:, 1]]
    order = np.argsort(comp_pt, kind="stable")
    bounds = np.searchsorted(comp_pt[order], np.arange(n_comp + 2))
    # the mean gradient of each candidate's cells
    lab = comp[steep]
    n_grad = np.bincount(lab, minlength=n_comp + 1)
    grad_a = np.bincount(lab, weights=a[steep], minlength=n_comp + 1) / np.maximum(n_grad, 1)
    grad_b = np.bincount(lab, weights=b[steep], minlength=n_comp + 1) / np.maximum(n_grad, 1)
    return _Candidates(n_comp, area, touches, order, bounds, grad_a, grad_b)


def _candidate_profile(xy, zm, fl, g, s, goings, riser_min_m, riser_max_m, going_min_m, going_max_m,
                       riser_tolerance_m, tread_tolerance_m, refine_direction):
    """Step 2: the step profile of one candidate.

    Parameters
    ----------
    xy : ndarray (M, 2) float64
    zm : ndarray (M,) float64
    fl : ndarray (M,) bool
        Floor points (:func:`..geometry.floor_points`).
    g : ndarray (2,) float64
        Unit ascent: the candidate's mean gradient.
    s : float
        The candidate's slope (rise over run).
    goings : ndarray (P,) float64
        Periods tried (m).
    riser_min_m, riser_max_m, going_min_m, going_max_m, riser_tolerance_m, tread_tolerance_m : float
    refine_direction : bool

    Returns
    -------
    fit : _Profile
    g : ndarray (2,) float64
        The ascent, turned by :func:`_refine_direction`.
    u : ndarray (M,) float64
        Position along *g*.
    Or None where no profile fits.
    """
    u = xy @ g
    # the periods at which the risers bunch in u (face points)
    r_u, ph_u = _period(u[~fl] if (~fl).sum() >= 10 else u, goings)
    fits = (goings >= riser_min_m / s) & (goings <= riser_max_m / s)
    if not fits.any():
        return None
    # the going: the profile that holds most points, over the periods that bunch
    # nearly as well as the best (local maxima of the resultant length); the longest
    # of those alone often overshoots, the resultant length being broad where a stair
    # has few risers (a recessed flight of four: 0.33 m chosen, 0.30 m true)
    fit = None
    for best in _going_candidates(r_u, fits):
        d, u0 = goings[best], ph_u[best]
        trial = _fit_profile(u, zm, d, u0, s, riser_min_m, riser_max_m, riser_tolerance_m, tread_tolerance_m)
        if trial is not None and (fit is None or trial.share > fit.share + 0.01):
            fit = trial
    if fit is None:
        return None
    # the risers' own positions refine the going and the phase (least squares of u on
    # the riser number over the face points: the resultant length's grid and its
    # drift over many steps misplace the last risers by centimetres)
    face = fit.on_riser & ~fit.on_tread & ~fl
    if len(np.unique(fit.k_riser[face])) >= 2:
        d_ls, u0_ls = np.polyfit(fit.k_riser[face], u[face], 1)
        if going_min_m <= d_ls <= going_max_m:
            trial = _fit_profile(u, zm, d_ls, u0_ls, s, riser_min_m, riser_max_m, riser_tolerance_m,
                                 tread_tolerance_m)
            if trial is not None and trial.share >= fit.share:
                fit = trial
        if refine_direction:
            fit, g, u = _refine_direction(fit, g, u, xy, zm, fl, s, riser_min_m, riser_max_m,
                                          going_min_m, going_max_m, riser_tolerance_m, tread_tolerance_m)
    return fit, g, u


def _risers_holding_points(fit, pm, g, tread_tolerance_m):
    """Step 3: the risers of a profile that hold points inside their height.

    Flat ground a going or more in front of the bottom riser lies off the profile's levels
    at the top of a riser below it, so only points between a riser's levels count, at least
    3 (and 2 % of the candidate's) per riser, and not one floor scan line on a cross slope
    that happens to lie on a riser's plane (:func:`_sloping_line`).

    Parameters
    ----------
    fit : _Profile
    pm : ndarray (M, 3) float64
        The candidate's points.
    g : ndarray (2,) float64
        Unit ascent.
    tread_tolerance_m : float

    Returns
    -------
    ndarray (K,) float64
        Numbers of the risers that hold points, increasing.
    """
    zm, h, z0, k_riser = pm[:, 2], fit.riser, fit.z0, fit.k_riser
    off_level = (fit.on_riser & ~fit.on_tread & (zm > z0 + k_riser * h + tread_tolerance_m)
                 & (zm < z0 + (k_riser + 1) * h - tread_tolerance_m))
    ks, kc = np.unique(k_riser[off_level], return_counts=True)
    ks = ks[kc >= max(3, 0.02 * len(pm))]
    return ks[[not _sloping_line(pm[off_level & (k_riser == k)], g) for k in ks]]


@dataclasses.dataclass
class _Found:
    """The labels of step 4 over the M candidate points, filled flight by flight.

    Attributes
    ----------
    tread, riser : ndarray (M,) bool
    stair : ndarray (M,) int64, the flight of a labelled point, else -1
    per_stair : list of int
        Risers of each flight.
    profiles : list of StepProfile
        As :attr:`SparseStairs.profiles`.
    """

    tread: np.ndarray
    riser: np.ndarray
    stair: np.ndarray
    per_stair: list = dataclasses.field(default_factory=list)
    profiles: list = dataclasses.field(default_factory=list)

    @classmethod
    def empty(cls, m):
        """No point labelled among *m*."""
        return cls(np.zeros(m, bool), np.zeros(m, bool), np.full(m, -1, np.int64))

    def result(self, idx, n):
        """The :class:`SparseStairs` of the whole cloud of *n* points, *idx* (M,) the candidates'."""
        out = SparseStairs(np.zeros(n, bool), np.zeros(n, bool), np.full(n, -1, np.int32), len(self.per_stair),
                           self.per_stair, self.profiles)
        out.tread[idx[self.tread]] = True
        out.riser[idx[self.riser]] = True
        out.stair[idx] = self.stair
        return out


def _label_porch(found, sid, fit, k_hi, u_all, z, in_width, porch_max_depth_m, riser_tolerance_m,
                 tread_tolerance_m):
    """In place: the level above the top riser, across the flight's width, as tread (step 4).

    It is a porch (tread, docs/method.md section 2) when it ends within
    *porch_max_depth_m*, at a door or a wall; a level that goes on is public ground (a
    terrace, a plaza's upper part) and stays as it is.

    Parameters
    ----------
    found : _Found
    sid : int
        The flight's number.
    fit : _Profile
    k_hi : float
        The top riser.
    u_all, z : ndarray (M,) float64
        Position along the ascent and height of every candidate point.
    in_width : ndarray (M,) bool
        Candidate points across the flight's width.
    porch_max_depth_m, riser_tolerance_m, tread_tolerance_m : float
    """
    u_top = fit.phase + k_hi * fit.going
    z_top = fit.z0 + (k_hi + 1) * fit.riser
    lane = (in_width & (u_all > u_top + riser_tolerance_m) & (np.abs(z - z_top) <= tread_tolerance_m)
            & (found.stair < 0))
    depth = u_all[lane] - u_top
    if lane.any() and depth.max() <= porch_max_depth_m:
        porch = np.flatnonzero(lane)
        found.tread[porch] = True
        found.stair[porch] = sid


def _label_footprint(found, sid, fit, k_lo, k_hi, u_all, z, in_width, riser_tolerance_m, tread_tolerance_m,
                     face_edge_m):
    """In place: the other candidate points within the flight's footprint on its profile (step 4).

    The profile holds over the whole flight, also where its cells were not steep and rough
    enough to be part of the candidate (the ends of a wide stair, the top riser, where a
    landing or a side wall fills the 3 x 3 windows).

    Parameters
    ----------
    found : _Found
    sid : int
    fit : _Profile
    k_lo, k_hi : float
        The lowest and the highest riser.
    u_all, z : ndarray (M,) float64
    in_width : ndarray (M,) bool
    riser_tolerance_m, tread_tolerance_m : float
    face_edge_m : float or None
    """
    d, h, z0, u0 = fit.going, fit.riser, fit.z0, fit.phase
    box = np.flatnonzero(in_width & (u_all >= u0 + k_lo * d - riser_tolerance_m)
                         & (u_all <= u0 + k_hi * d + riser_tolerance_m) & (found.stair < 0))
    e_step, e_k, e_near = _profile_frame(u_all[box], d, u0, riser_tolerance_m)
    e_tread, e_riser = _on_levels(z[box], h, z0, e_step, e_k, e_near, tread_tolerance_m)
    e_r, e_t = _labels(e_tread, e_riser, u_all[box], u0, d, e_k, e_step, k_lo, k_hi, face_edge_m)
    found.riser[box[e_r]] = True
    found.tread[box[e_t]] = True
    found.stair[box[e_r | e_t]] = sid


def _label_flight(found, p, members, fit, g, u, ks, riser_tolerance_m, tread_tolerance_m, face_edge_m,
                  porch_max_depth_m, extend_to_footprint):
    """Step 4, in place: the riser and tread points of an accepted flight.

    Risers between the lowest and the highest riser that holds points, treads between
    them; then the porch above (:func:`_label_porch`) and the rest of the footprint
    (:func:`_label_footprint`).

    Parameters
    ----------
    found : _Found
    p : ndarray (M, 3) float64
        All candidate points.
    members : ndarray (C,) int64
        The flight's candidate (indices into *p*).
    fit : _Profile
    g : ndarray (2,) float64
        Unit ascent.
    u : ndarray (C,) float64
        Position of the members along *g*.
    ks : ndarray (K,) float64
        Risers that hold points (:func:`_risers_holding_points`).
    riser_tolerance_m, tread_tolerance_m, face_edge_m, porch_max_depth_m, extend_to_footprint
        As :func:`detect_sparse_stairs`.
    """
    k_lo, k_hi = ks.min(), ks.max()
    # a point near a riser's plane between its levels is on the face, also at its edges
    r_sel, t_sel = _labels(fit.on_tread, fit.on_riser, u, fit.phase, fit.going, fit.k_riser, fit.step, k_lo, k_hi,
                           face_edge_m)
    sid = len(found.per_stair)
    found.riser[members[r_sel]] = True
    found.tread[members[t_sel]] = True
    found.stair[members[r_sel | t_sel]] = sid
    # the flight's frame for all candidate points: u up the ascent, v across, and the
    # width its labelled points span
    across = np.array([-g[1], g[0]])
    u_all, v_all = p[:, :2] @ g, p[:, :2] @ across
    v_on = v_all[members[r_sel | t_sel]]
    in_width = (v_all >= v_on.min()) & (v_all <= v_on.max())
    if porch_max_depth_m:
        _label_porch(found, sid, fit, k_hi, u_all, p[:, 2], in_width, porch_max_depth_m, riser_tolerance_m,
                     tread_tolerance_m)
    if extend_to_footprint:
        _label_footprint(found, sid, fit, k_lo, k_hi, u_all, p[:, 2], in_width, riser_tolerance_m,
                         tread_tolerance_m, face_edge_m)
    found.per_stair.append(int(k_hi - k_lo + 1))
    found.profiles.append(StepProfile(riser_m=float(fit.riser), going_m=float(fit.going), ascent_xy=tuple(g.tolist()),
                                      share=float(fit.share)))


@dataclasses.dataclass(frozen=True)
class SparseStairParams:
    """Settings of :func:`detect_sparse_stairs`, built once from the classifier's parameters.

    :meth:`from_classifier` takes those the user sets (``ClassifierParams.stair_*`` and
    ``sparse_stair_*``); the rest are the detector's own, each with its reason.

    Attributes
    ----------
    cell_m : float
        Raster cell (m) of the plane fits (3 x 3 windows: about two steps).
    slope_min, slope_max : float
        Slope range (rise over run) of a stair: riser / going, from 0.08 / 0.32 to
        0.22 / 0.25; steeper is a wall, gentler a ramp.
    rough_min_m, rough_max_m : float
        Residual (m, standard deviation) of the window plane: a step profile of riser h
        leaves about h / sqrt(12); noise leaves less, a car or a bush more.
    riser_min_m, riser_max_m, going_min_m, going_max_m : float
        Ranges (m) searched for the riser height and the going.
    min_area_m2 : float
        Smallest candidate (m^2 of steep cells). Half a square metre: the recessed flight
        of an L-shaped stair, 1.4 m wide, 9 m from the vehicle, holds about 0.9 m^2 of steep
        cells; the profile's acceptance, not the area, keeps rough ground out.
    min_points : int
        Fewest points of a candidate.
    avoid_distance_m : float
        How near (m) to the *avoid* points no candidate may come (see :func:`detect_sparse_stairs`).
    min_on_profile : float
        Share of a candidate's points that must lie on the fitted profile.
    min_risers : int
        Fewest risers that hold points. Three: a curb with the strip of road and pavement
        beside it fits a two-riser profile; nearer stairs of two risers are the height
        map's (:mod:`.stairs`).
    riser_tolerance_m, tread_tolerance_m : float
        A point within this horizontal distance of a riser's plane (between its levels) is
        on the riser; within this height of a tread's level (over its going), on the tread.
    extend_to_footprint : bool
        Label by the accepted profile also the candidate points outside the candidate's
        cells but within the flight's footprint (between its lowest and highest riser,
        across the width its labelled points span): the ends of a wide flight and a top
        riser whose windows hold a landing or a side wall.
    porch_max_depth_m : float or None
        The level above the top riser, across the flight's width, is a porch (tread,
        docs/method.md section 2) when none of its points lies farther than this behind the
        top riser: an entrance stair's landing ends at a door; a level that goes on (a
        terrace, a plaza's upper part) stays public ground. The deepest landing
        (stair_landing_max_m). None: no porch.
    face_edge_m : float or None
        A point at a tread's level within *riser_tolerance_m* of a riser's plane is on
        the riser's edge (its foot or its nosing) only within this distance of the plane;
        farther, on the tread side, it is tread. None: the whole band is riser. (At 20 m
        a tread is a few scan lines, its front line often inside the band.)
    refine_direction : bool
        Turn the ascent by the risers' tilt (least squares u = u0 + k d + tilt v over the
        face points) when the flight is over 1 m wide: the cells' mean gradient is off by
        a degree or so, enough to put the ends of a wide flight's risers off the profile.
    """

    cell_m: float = 0.25
    slope_min: float = 0.25
    slope_max: float = 0.9
    rough_min_m: float = 0.02
    rough_max_m: float = 0.09
    riser_min_m: float = 0.08
    riser_max_m: float = 0.22
    going_min_m: float = 0.22
    going_max_m: float = 0.5
    min_area_m2: float = 0.5
    min_points: int = 60
    min_on_profile: float = 0.7
    min_risers: int = 3
    riser_tolerance_m: float = 0.04
    tread_tolerance_m: float = 0.02
    avoid_distance_m: float = 1.0
    extend_to_footprint: bool = True
    refine_direction: bool = True
    porch_max_depth_m: float = 2.0
    face_edge_m: float = 0.015

    @classmethod
    def from_classifier(cls, params):
        """The detector's settings from a :class:`~.params.ClassifierParams`."""
        return cls(riser_min_m=params.stair_riser_min_m, riser_max_m=params.stair_riser_max_m,
                   min_on_profile=params.sparse_stair_min_fit, porch_max_depth_m=params.stair_landing_max_m,
                   face_edge_m=params.sparse_stair_face_edge_m)

    def validate(self):
        """Raise ValueError for settings the detector cannot work with; return self."""
        if self.face_edge_m is not None and not self.face_edge_m >= 0:
            raise ValueError(f"face_edge_m must be >= 0 m or None, got {self.face_edge_m}")
        if not (0 < self.riser_min_m < self.riser_max_m) or not (0 < self.going_min_m < self.going_max_m):
            raise ValueError("riser and going ranges must be positive and increasing")
        return self


def detect_sparse_stairs(xyz, candidate, avoid=None, params=None, **overrides):
    """Find sparse stairs among the *candidate* points by fitting a step profile.

    The four steps of the module's description: steep cells (:func:`_steep_candidates`),
    the profile (:func:`_candidate_profile`), acceptance (:func:`_risers_holding_points`)
    and labels (:func:`_label_flight`).

    Parameters
    ----------
    xyz : ndarray (N, 3) float64
    candidate : ndarray (N,) bool
        Points that may be stairs (not road, curb, or stairs found already).
    avoid : ndarray (N,) bool, optional
        Points (road and curbs) no candidate may come within ``avoid_distance_m`` of: a stair
        seen this sparsely stands back from the road, while a curb with the road's edge and
        the pavement behind it can fit a step profile of three risers in a sparse scan.
    params : SparseStairParams, optional
        The detector's settings (default: :class:`SparseStairParams`'s).
    **overrides
        Fields of :class:`SparseStairParams` to replace (``min_risers=2``).

    Returns
    -------
    SparseStairs
    """
    sp = dataclasses.replace(params or SparseStairParams(), **overrides)
    if xyz.ndim != 2 or xyz.shape[1] != 3:
        raise ValueError(f"xyz must have shape (N, 3), got {xyz.shape}")
    sp.validate()
    n = len(xyz)
    idx = np.flatnonzero(candidate)
    if len(idx) < sp.min_points:
        return _no_stairs(n)
    p = xyz[idx]
    # 1. steep, rough cells joined into candidates
    cands = _steep_candidates(xyz, p, sp.cell_m, sp.slope_min, sp.slope_max, sp.rough_min_m, sp.rough_max_m, avoid,
                              sp.avoid_distance_m)
    if cands is None:
        return _no_stairs(n)
    floor = floor_points(p)
    goings = np.arange(sp.going_min_m, sp.going_max_m + 1e-9, 0.005)
    found = _Found.empty(len(p))
    for c in range(1, cands.n + 1):  # a loop over candidates (a few per street), not points
        members = cands.members(c)
        if cands.area[c] < sp.min_area_m2 or len(members) < sp.min_points or cands.touches[c]:
            continue
        ga, gb = cands.grad_a[c], cands.grad_b[c]
        s = np.hypot(ga, gb)
        if not (sp.slope_min <= s <= sp.slope_max):
            continue
        # 2. the profile
        fitted = _candidate_profile(p[members, :2], p[members, 2], floor[members], np.array([ga, gb]) / s, s, goings,
                                    sp.riser_min_m, sp.riser_max_m, sp.going_min_m, sp.going_max_m,
                                    sp.riser_tolerance_m, sp.tread_tolerance_m, sp.refine_direction)
        if fitted is None:
            continue
        fit, g, u = fitted
        # 3. acceptance: most points on the profile, risers that hold points off the levels
        ks = _risers_holding_points(fit, p[members], g, sp.tread_tolerance_m)
        if fit.share < sp.min_on_profile or len(ks) < sp.min_risers:
            continue
        # 4. labels
        _label_flight(found, p, members, fit, g, u, ks, sp.riser_tolerance_m, sp.tread_tolerance_m, sp.face_edge_m,
                      sp.porch_max_depth_m, sp.extend_to_footprint)
    return found.result(idx, n)
