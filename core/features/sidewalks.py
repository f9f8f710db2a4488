"""Sidewalks: walkable surfaces with their clear width and slopes.

A sidewalk is a connected part of the sidewalk-class cells (a closing bridges sampling
gaps). Its *clear width* is the narrowest of its cross sections across the direction of
travel (its main axis), each the longest unobstructed run of walkable cells
(:func:`min_clear_width`). Obstacles (other-class points
standing 0.05-2.2 m above the walkable surface: poles, tree pits, benches, bollards) are
taken out of the surface first; ``surface_min_width_m`` is the same measure with them
ignored. Slopes come from planes fitted to 2 m stretches along the main axis.

What the scanner did not see is filled where the geometry says what it is: a scan shadow
between the walk and the road (a parked car) is walk; the walk runs on to its curb line,
interpolated between the stretches of curb seen between parked cars (:func:`curb_side`);
and a width runs on to the wall or curb just beyond the last scan row.
"""
import dataclasses

import numpy as np
from scipy import ndimage

from .. import classes as C
from ..geometry import grid_levels, group_median
from .raster import Grid, dilate_disk, fill_gaps, fill_holes, gaussian_filter, parts, polygonize
from .standards import breach_text

__all__ = ["curb_side", "extract_sidewalks", "min_clear_width", "sidewalk_issues", "judge_sidewalk"]


def min_clear_width(mask, cell_m, axis, edge_known=None, end_margin_m=0.5, window_m=0.5, observed=None,
                    observed_min=0.6, edge_gap_m=0.0):
    """Narrowest clear width (m) of *mask* across its direction of travel, and where.

    Parameters
    ----------
    mask : ndarray (H, W) bool
        The walkable cells (obstacles already taken out).
    cell_m : float
    axis : ndarray (2,)
        Unit direction of travel in cell-index space (i, j).
    end_margin_m : float
        Cross sections this close to either end are not measured (the scan's cut).
    edge_known : ndarray (H, W) bool, optional
        Cells where something other than walkable ground was observed (road, curb, a
        wall, an obstacle). A section whose run does not end against such cells on both
        sides ends in a scan shadow and is not measured (unless no section is).
    window_m : float
        The width of each cross section is the median over this length, so one missing
        row of samples does not count as a narrowing.
    observed : ndarray (H, W) bool, optional
        Cells where the walk itself was seen (not bridged over a scan shadow). A section
        whose run is less than *observed_min* seen is not measured (unless no section is):
        a sidewalk hidden behind parked cars is not measured across its shadows.
    edge_gap_m : float
        A run that stops this close (m) short of an *edge_known* cell is carried on to
        it: the last scan row on a walk stops short of the wall or the curb that bounds it
        by up to a row's spacing.

    Returns
    -------
    width_m : float
    where_ij : (i, j) float cell indices of the narrowest section's middle

    The steps: cross sections two cells thick are cut perpendicular to *axis*, a
    section's clear width being its longest run of walkable cells (a gap of more than 1.5
    cells ends a run; :func:`_cross_sections`); runs are carried on to an edge just beyond
    them (:func:`_carry_to_edges`); the sections whose widest run ends against something
    seen are trusted (:func:`_trusted_sections`); the narrowest of their windowed medians
    is the width (:func:`_narrowest`). O(C log C).
    """
    ii, jj = np.nonzero(mask)
    if len(ii) < 4:
        return 0.0, (float(np.mean(ii)) if len(ii) else 0.0, float(np.mean(jj)) if len(jj) else 0.0)
    pts = np.column_stack([ii, jj]).astype(np.float64)
    sec = _cross_sections(pts, axis)
    if edge_known is not None:
        sec.run_len = _carry_to_edges(sec, edge_known, int(np.floor(edge_gap_m / cell_m)))
    width = np.zeros(sec.n_sl)
    np.maximum.at(width, sec.run_slice, sec.run_len)
    best_run = np.full(sec.n_sl, -1)
    is_best = sec.run_len >= width[sec.run_slice] - 1e-9
    best_run[sec.run_slice[is_best]] = np.flatnonzero(is_best)
    real = _trusted_sections(sec, pts, is_best, edge_known, observed, observed_min)
    k, w = _narrowest(width, real, cell_m, end_margin_m, window_m)
    if not np.isfinite(w):
        return 0.0, tuple(pts.mean(axis=0))
    r = best_run[k]
    mid_v = 0.5 * (sec.sv[sec.first[r]] + sec.sv[sec.last[r]])
    mid_u = sec.u0 + 2.0 * k + 1.0
    where = mid_u * axis + mid_v * sec.perp
    return w * cell_m, (float(where[0]), float(where[1]))


@dataclasses.dataclass
class _Sections:
    """The runs of walkable cells along the cross sections of a mask (:func:`min_clear_width`).

    Attributes
    ----------
    axis, perp : ndarray (2,)
        Direction of travel and across it, in cell-index space.
    u0 : float
        The smallest position of a cell along *axis* (cells).
    sv : ndarray (C,)
        Positions across (along *perp*) of the cells, sorted by section, then across.
    order : ndarray (C,) int
        The cells (rows of the points given) in that order.
    first, last : ndarray (R,) int
        Each run's first and last cell in that order.
    run_slice : ndarray (R,) int
        The section of each run.
    run_len : ndarray (R,) float
        Each run's length across (cells).
    n_sl : int
        Number of sections.
    """

    axis: np.ndarray
    perp: np.ndarray
    u0: float
    sv: np.ndarray
    order: np.ndarray
    first: np.ndarray
    last: np.ndarray
    run_slice: np.ndarray
    run_len: np.ndarray
    n_sl: int

    @property
    def u_mid(self):
        """ndarray (R,): the middle of each run's section along the axis (cells)."""
        return self.u0 + 2.0 * self.run_slice + 1.0


def _cross_sections(pts, axis):
    """The cross sections, two cells thick, of the cells *pts* (C, 2) across *axis* and
    the runs of cells along each (a gap of more than 1.5 cells ends a run): a
    :class:`_Sections`. O(C log C)."""
    perp = np.array([-axis[1], axis[0]])
    u, v = pts @ axis, pts @ perp
    sl = np.floor((u - u.min()) / 2.0).astype(np.int64)
    order = np.lexsort((v, sl))
    sv, ss = v[order], sl[order]
    new_run = np.r_[True, (np.diff(ss) != 0) | (np.diff(sv) > 1.5)]
    first = np.flatnonzero(new_run)
    last = np.r_[first[1:] - 1, len(sv) - 1]
    return _Sections(axis=axis, perp=perp, u0=u.min(), sv=sv, order=order, first=first, last=last,
                     run_slice=ss[first], run_len=sv[last] - sv[first] + 1.0, n_sl=int(sl.max()) + 1)


def _carry_to_edges(sec, edge_known, reach):
    """The runs' lengths (R,) with the cells between a run's end and an *edge_known* cell
    at most *reach* cells beyond it counted in (the run belongs to them)."""
    run_len = sec.run_len
    if reach > 0:
        k = np.arange(1, reach + 1)
        for end, sign in ((sec.sv[sec.first], -1.0), (sec.sv[sec.last], 1.0)):
            hit = _cells_at(edge_known, sec.u_mid, end[:, None] + sign * k[None, :], sec.axis, sec.perp)
            run_len = run_len + np.where(hit.any(axis=1), hit.argmax(axis=1), 0)  # cells before the edge
    return run_len


def _trusted_sections(sec, pts, is_best, edge_known, observed, observed_min):
    """Sections (n_sl,) bool whose widest run (*is_best*, (R,)) ends against observed
    non-walkable cells on both sides and is at least *observed_min* seen; when none is,
    those that end against something seen (see :func:`min_clear_width`)."""
    first, last = sec.first, sec.last
    if edge_known is not None:
        # a run's ends are real edges when observed non-walkable cells lie just beyond them
        known = ndimage.binary_dilation(edge_known, iterations=2)
        ends_ok = (_cells_at(known, sec.u_mid, sec.sv[first] - 1.5, sec.axis, sec.perp)
                   & _cells_at(known, sec.u_mid, sec.sv[last] + 1.5, sec.axis, sec.perp))
    else:
        ends_ok = np.ones(len(first), bool)
    ends_known = ends_ok.copy()
    if observed is not None:
        seen = observed[pts[sec.order, 0].astype(np.int64), pts[sec.order, 1].astype(np.int64)].astype(np.int64)
        ends_ok &= np.add.reduceat(seen, first) >= observed_min * (last - first + 1)
    real = np.zeros(sec.n_sl, bool)
    real[sec.run_slice[is_best & ends_ok]] = True
    if not real.any() and observed is not None and edge_known is not None:
        # none seen enough: the sections that end against something seen
        real[sec.run_slice[is_best & ends_known]] = True
    return real


def _narrowest(width, real, cell_m, end_margin_m, window_m):
    """The section (int) with the narrowest windowed median of *width* (n_sl,) cells over
    the *real* sections (all of them when none is), away from the ends, and that median
    (cells; inf when no section has a width)."""
    n_sl = len(width)
    margin = int(np.ceil(end_margin_m / (2 * cell_m)))
    win = max(1, int(round(window_m / (2 * cell_m))))
    measured = np.arange(n_sl)[margin:n_sl - margin] if n_sl > 2 * margin + win else np.arange(n_sl)
    # sections that end against something seen; all of them when none does
    med = _windowed_median(np.where(real, width, 0.0), measured, win)
    if not np.isfinite(med).any():
        med = _windowed_median(width, measured, win)
    return int(measured[np.argmin(med)]), float(np.min(med))


def _windowed_median(w_sl, measured, win):
    """Median of the widths *w_sl* (n_sl,) over the *win* sections around each section of
    *measured*, sections without a width (0) left out; inf where none has one."""
    present = w_sl > 0
    out = []
    for k in measured:
        lo, hi = max(0, k - win // 2), k + win // 2 + 1
        out.append(np.median(w_sl[lo:hi][present[lo:hi]]) if present[lo:hi].any() else np.inf)
    return np.array(out)


def _cells_at(mask, u, v, axis, perp):
    """*mask* at the points (u, v) of the cross sections' frame (u along *axis*, v along
    *perp*, in cells): *u* (R,), *v* (R,) or (R, K); False outside the raster."""
    u = u.reshape(u.shape + (1,) * (v.ndim - 1))
    pos = np.rint(u[..., None] * axis + v[..., None] * perp).astype(np.int64)
    inside = ((pos >= 0) & (pos < np.array(mask.shape))).all(axis=-1)
    out = np.zeros(v.shape, bool)
    out[inside] = mask[pos[inside][:, 0], pos[inside][:, 1]]
    return out


def _part_box(part, margin):
    """The slices of *part*'s bounding box grown by *margin* cells (clipped to the raster),
    or None for an empty part."""
    ii, jj = np.nonzero(part)
    if not len(ii):
        return None
    return (slice(max(ii.min() - margin, 0), ii.max() + margin + 1),
            slice(max(jj.min() - margin, 0), jj.max() + margin + 1))


def curb_side(part, curb, axis, cell_m, near_m=1.0, min_cover=0.25, max_gap_m=12.0, outlier_m=0.3):
    """The cells between a walk and the curb line along it: what a parked car hides.

    A sidewalk's surface runs to its curb. Behind a car parked at (or on) the curb, the
    scanner sees neither, but the curb shows between the cars: its line is interpolated
    along the walk, and every cross section is extended from the walk's last cell on that
    side to the line.

    Parameters
    ----------
    part : ndarray (H, W) bool
        One walk (its cells).
    curb : ndarray (H, W) bool
        Cells holding curb points.
    axis : ndarray (2,)
        Unit direction of travel in cell-index space (i, j).
    near_m : float
        Curb cells this close to the walk are its curb (m).
    min_cover : float
        A side has a curb when it shows along at least this share of the walk's cross
        sections (a crossing's corner does not make a curb line).
    max_gap_m : float
        The line is interpolated over gaps up to this long (m; a row of two parked cars),
        and carried 1 m beyond its ends.
    outlier_m : float
        Curb cells this far off the line's running median are not on it (m; a curb
        turning a corner).

    Returns
    -------
    ndarray (H, W) bool: the cells between the walk and its curb line (not the walk's).

    Cross sections are 2 cells thick, as in :func:`min_clear_width`: the walk's sections
    and their centre line (:func:`_walk_sections`); on each side, the line of the curb
    cells along the sections (:func:`_curb_line`), and the band from the walk's last cell
    to it (:func:`_band_to_line`). O(C) in the cells of the walk's bounding box.
    """
    out = np.zeros(part.shape, bool)
    if np.count_nonzero(part) < 4 or not curb.any():
        return out
    box = _part_box(part, int(np.ceil(near_m / cell_m)) + 2)
    p, c = part[box], curb[box]
    near = dilate_disk(p, near_m / cell_m)
    ws = _walk_sections(p, axis)
    max_gap = max_gap_m / (2 * cell_m)
    for side in (1.0, -1.0):
        cm = c & near & ws.in_range
        cm &= (ws.v - ws.centre[np.clip(ws.sec, 0, ws.n - 1)]) * side > 0
        if not cm.any():
            continue
        line = _curb_line(ws, cm, cell_m, min_cover, max_gap, outlier_m)
        if line is not None:
            at, valid = line
            out[box] |= _band_to_line(ws, p, side, at, valid) & ~p
    return out


@dataclasses.dataclass
class _WalkSections:
    """The cross sections of one walk's bounding box (:func:`curb_side`).

    Attributes
    ----------
    v : ndarray (H, W) float
        Each cell's position across the direction of travel (cells).
    sec : ndarray (H, W) int
        Each cell's section (2 cells thick along the direction of travel).
    n : int
        Number of sections that hold the walk.
    in_range : ndarray (H, W) bool
        Cells of those sections.
    has : ndarray (n,) bool
        Sections that hold walk cells.
    centre : ndarray (n,) float
        The walk's median position across in each section (interpolated where it has none).
    ks : ndarray (n,) int
        The sections' numbers.
    """

    v: np.ndarray
    sec: np.ndarray
    n: int
    in_range: np.ndarray
    has: np.ndarray
    centre: np.ndarray
    ks: np.ndarray


def _walk_sections(p, axis):
    """The cross sections of the walk *p* (H, W) bool across *axis* (2,): a :class:`_WalkSections`."""
    perp = np.array([-axis[1], axis[0]])
    gi, gj = np.mgrid[0:p.shape[0], 0:p.shape[1]]
    u, v = gi * axis[0] + gj * axis[1], gi * perp[0] + gj * perp[1]
    u0 = u[p].min()
    sec = np.floor((u - u0) / 2.0).astype(np.int64)
    n = int(sec[p].max()) + 1
    in_range = (sec >= 0) & (sec < n)
    has = np.bincount(sec[p], minlength=n) > 0
    centre = np.full(n, np.nan)
    keys, med = group_median(sec[p], v[p])
    centre[keys] = med
    ks = np.arange(n)
    centre = np.interp(ks, ks[has], centre[has])
    return _WalkSections(v=v, sec=sec, n=n, in_range=in_range, has=has, centre=centre, ks=ks)


def _curb_line(ws, cm, cell_m, min_cover, max_gap, outlier_m):
    """The curb line of one side: its position across (n,) in every section, and where
    it holds (n,) bool; None when the curb cells *cm* (H, W) bool do not show along
    *min_cover* of the sections. *max_gap*: in sections; see :func:`curb_side`."""
    keys, line = group_median(ws.sec[cm], ws.v[cm])
    if len(keys) < min_cover * ws.has.sum():
        return None
    # a running median over 5 m drops cells off the line (a corner's return)
    run = ndimage.median_filter(line, size=max(3, int(2.5 / cell_m) | 1), mode="nearest")
    ok = np.abs(line - run) <= outlier_m / cell_m
    keys, line = keys[ok], line[ok]
    if len(keys) < max(2, min_cover * ws.has.sum()):
        return None
    ks = ws.ks
    at = np.interp(ks, keys, line)
    # only where a curb cell lies within half the allowed gap, or 1 m past its ends
    pos = np.searchsorted(keys, ks).clip(1, len(keys) - 1)
    nearest = np.minimum(np.abs(ks - keys[pos - 1]), np.abs(keys[pos] - ks))
    inside = (ks >= keys[0]) & (ks <= keys[-1])
    valid = np.where(inside, nearest <= max_gap / 2, nearest <= 1.0 / (2 * cell_m))
    return at, valid


def _band_to_line(ws, p, side, at, valid):
    """Cells (H, W) bool from the walk *p*'s last cell toward *side* (+1 or -1 across) to
    the curb line *at* (n,), in the sections where it is *valid* (n,)."""
    # the walk's last cell toward this curb, per section
    edge = np.full(ws.n, -np.inf)
    np.maximum.at(edge, ws.sec[p], ws.v[p] * side)
    edge = np.where(ws.has, edge, np.nan)
    s = np.clip(ws.sec, 0, ws.n - 1)
    return (ws.in_range & valid[s] & np.isfinite(edge[s]) & (ws.v * side > edge[s])
            & (ws.v * side <= at[s] * side + 0.5))


def _to_edges(part, edges, radius_cells):
    """Cells of the gaps (narrower than twice *radius_cells*) between *part* and *edges*,
    or between *edges* beside it, within that distance of the part. O(C) in the part's
    bounding box."""
    out = np.zeros(part.shape, bool)
    box = _part_box(part, int(np.ceil(2 * radius_cells)) + 2)
    if box is None:
        return out
    p, e = part[box], edges[box]
    gap = fill_gaps(p | e, radius_cells) & ~p & ~e
    out[box] = gap & dilate_disk(p, 2 * radius_cells)
    return out


def _slopes(xyz, axis, step_m=2.0, samples=None):
    """Median running and cross slope (%) of planes fitted to stretches along *axis*.

    *samples*, a list, gets (x, y, running %, cross %) of every stretch (its centre), from
    which the slopes of a sidewalk joined across strip borders are taken again
    (features.strips)."""
    perp = np.array([-axis[1], axis[0]])
    u = xyz[:, :2] @ axis
    run, cross = [], []
    for s0 in np.arange(u.min(), u.max(), step_m):
        m = (u >= s0) & (u < s0 + step_m)
        if m.sum() < 20:
            continue
        p = xyz[m]
        a = np.column_stack([p[:, :2] @ axis, p[:, :2] @ perp, np.ones(len(p))])
        coef = np.linalg.lstsq(a, p[:, 2], rcond=None)[0]
        res = p[:, 2] - a @ coef
        keep = np.abs(res) < 0.03
        if keep.sum() >= 20:
            coef = np.linalg.lstsq(a[keep], p[keep, 2], rcond=None)[0]
        run.append(abs(coef[0]))
        cross.append(abs(coef[1]))
        if samples is not None:
            centre = p[:, :2].mean(axis=0)
            samples.append((float(centre[0]), float(centre[1]), 100 * float(run[-1]), 100 * float(cross[-1])))
    if not run:
        return None, None
    return 100 * float(np.median(run)), 100 * float(np.median(cross))


def sidewalk_issues(rec, standard):
    """The rules of *standard* a sidewalk record breaks (clear width, running and cross
    slope), as a list of text."""
    v = standard.value
    issues = []
    if rec["min_width_m"] < v("walk_clear_width_min_m"):
        issues.append(breach_text("clear width", rec["min_width_m"], "<", v("walk_clear_width_min_m"), "m", 2))
    if rec["running_slope_pct"] is not None and rec["running_slope_pct"] > v("walk_running_slope_max_pct"):
        issues.append(breach_text("running slope", rec["running_slope_pct"], ">", v("walk_running_slope_max_pct"),
                                  "%", 1))
    if rec["cross_slope_pct"] is not None and rec["cross_slope_pct"] > v("walk_cross_slope_max_pct"):
        issues.append(breach_text("cross slope", rec["cross_slope_pct"], ">", v("walk_cross_slope_max_pct"), "%", 1))
    return issues


def judge_sidewalk(rec, standard, min_width_m):
    """Set *rec*'s ``issues``, ``compliant`` and ``wheelchair`` from the standard;
    *min_width_m*: the narrowest clear width (wheelchair ``no`` below the standard's
    passage, ``limited`` for any other failure)."""
    issues = sidewalk_issues(rec, standard)
    rec["issues"] = "; ".join(issues)
    rec["compliant"] = int(not issues)
    rec["wheelchair"] = "yes" if not issues else (
        "no" if min_width_m < standard.value("wheelchair_passage_min_m") else "limited")
    return rec


def extract_sidewalks(xyz, cls, standard, cell_m=0.05, gap_m=0.25, shadow_m=1.5, level_step_m=0.05,
                      min_area_m2=2.0, obstacle_max_m=2.2, ground_band_m=1.0, hole_max_m2=2.0):
    """Sidewalk polygons of a classified cloud.

    Parameters
    ----------
    xyz : ndarray (N, 3), local coordinates (m)
    cls : ndarray (N,)
    standard : Standard
    cell_m : float
        Raster cell (m); the width is measured to about half a cell.
    gap_m : float
        Sampling gaps up to twice this are bridged (m): the spacing of the scan 15 m from
        the trajectory.
    shadow_m : float
        Scan shadows (cells where nothing at all was observed, behind parked cars) up to
        twice this wide are bridged as walkable (m); ``unobserved_pct`` says how much of a
        sidewalk was bridged this way.
    level_step_m : float
        Neighbouring cells more than this apart in height belong to different sidewalks
        (m; a 2 % cross slope changes 1 mm per cell, a terrace edge 10 cm or more).
    min_area_m2 : float
        Smaller parts are not sidewalks.
    obstacle_max_m : float
        Other points up to this height above the walk level are obstacles and edges (m;
        the clear headroom of a footway, 2.2 m in ISO 21542 and the ADA's 80 in); above
        it they are crowns, awnings, balconies that a pedestrian walks under.
    ground_band_m : float
        Other points up to this height above the walk level stand on the ground there
        (m): walls, kerbs, trunks, posts, a bench's legs. They bound the walk and make the
        ground beside them observed; what only shows higher up (a crown, an awning) does
        not, and the ground under it is bridged like a scan shadow.
    hole_max_m2 : float
        ``surface_min_width_m`` ignores holes in the walk up to this area (m²): a trunk, a
        post, a bench, a bin; a building's projection wrapped by bridged shadows is larger
        and narrows the surface.

    Returns
    -------
    list of dict: ``geometry`` (Polygon) and schema.LAYERS['sidewalks'] fields, plus
    ``narrowest_xy`` (where the clear width is smallest).

    The steps: the walk level on a raster of the sidewalk points, carried across what was
    not seen (:func:`_walk_level`); what else was seen there, by its height above that
    level: the surface with its scan shadows bridged, the obstacles standing on it and the
    edges a width may end against (:func:`_walk_rasters`); one part of the surface per
    level (``geometry.grid_levels``); each part measured and judged
    (:func:`_measure_sidewalk`).
    """
    walk = cls == C.SIDEWALK
    if walk.sum() < 20:
        return []
    grid = Grid(xyz[walk, :2], cell_m, pad=int(np.ceil(gap_m / cell_m)) + 2)
    occ = grid.occupancy(xyz[walk, :2])
    surface = fill_gaps(occ, gap_m / cell_m)
    level = _walk_level(grid, xyz, walk, shadow_m / cell_m, level_step_m)
    ras = _walk_rasters(grid, cell_m, xyz, cls, walk, surface, level, gap_m, shadow_m, obstacle_max_m,
                        ground_band_m)
    # one sidewalk per level: a terrace above the sidewalk is its own, even where they touch
    lab, n = grid_levels(level, level_step_m, mask=ras.surface)
    lab += 1  # parts are numbered from 1, 0 outside
    # a level smaller than a sidewalk (a few cells of a tree pit's grate) is no other level
    ras.levels = np.r_[False, np.bincount(lab.ravel(), minlength=n + 1)[1:] * cell_m ** 2 >= min_area_m2][lab]
    walk_pts = np.flatnonzero(walk)
    walk_ij = grid.index(xyz[walk_pts, :2])
    out = []
    for part, _ in parts(lab, n, cell_m, min_area_m2):
        members = walk_pts[part[walk_ij[:, 0], walk_ij[:, 1]]]
        if len(members) < 20:  # a part of bridged shadow only: nothing measured there
            continue
        rec = _measure_sidewalk(part, xyz[members], ras, standard, gap_m, hole_max_m2)
        if rec is not None:
            out.append(rec)
    return out


def _walk_level(grid, xyz, walk, sigma_cells, level_step_m):
    """The walk level (H, W) everywhere on *grid*: the median height of the sidewalk points
    (*walk*, (N,) bool, of *xyz* (N, 3)) where there are some.

    Where none was seen, a Gaussian-weighted mean (*sigma_cells*) of the seen levels
    around: the nearest seen cell's level alone would make a step halfway across a shadow
    on a sloping street, and cut the sidewalk there. But the nearest level where the mean
    strays more than *level_step_m* from it (across a terrace's edge, which stays a step).
    """
    level = grid.median(xyz[walk, :2], xyz[walk, 2])
    known = np.isfinite(level)
    _, (ni, nj) = ndimage.distance_transform_edt(~known, return_indices=True)
    nearest = level[ni, nj]
    weight = gaussian_filter(known.astype(np.float64), sigma_cells)
    mean = gaussian_filter(np.where(known, level, 0.0), sigma_cells) / np.maximum(weight, 1e-12)
    smooth = ~known & (weight > 1e-6) & (np.abs(mean - nearest) <= level_step_m)
    return np.where(smooth, mean, nearest)


@dataclasses.dataclass
class _WalkRasters:
    """The rasters (H, W) bool a sidewalk is measured on (:func:`extract_sidewalks`).

    Attributes
    ----------
    grid : Grid
    cell_m : float
    surface : walkable cells: the sidewalk's, with its sampling gaps and scan shadows bridged
    seen_walk : the sidewalk's cells with their sampling gaps, not the shadows
    shadow : the scan shadows bridged as walkable
    observed : cells where something was seen on the ground (the walk or other things)
    obstacle : other things standing on the surface, 0.05 m to the headroom above it
    clear : the surface without the obstacles
    seen_other : things seen standing on the ground beside the surface
    standing : of those, the other class (walls, benches, posts)
    classed : the ground of the other classes (road, curb, stairs, ramps)
    ramp_cells : ramps
    flat_other : flat ground of another class (a tree pit, a grate)
    curb_cells : curbs
    levels : cells of a level as large as a sidewalk (set once the levels are known)
    """

    grid: Grid
    cell_m: float
    surface: np.ndarray
    seen_walk: np.ndarray
    shadow: np.ndarray
    observed: np.ndarray
    obstacle: np.ndarray
    clear: np.ndarray
    seen_other: np.ndarray
    standing: np.ndarray
    classed: np.ndarray
    ramp_cells: np.ndarray
    flat_other: np.ndarray
    curb_cells: np.ndarray
    levels: np.ndarray = None


def _walk_rasters(grid, cell_m, xyz, cls, walk, surface, level, gap_m, shadow_m, obstacle_max_m, ground_band_m):
    """What was seen around the sidewalk's *surface* (H, W) bool, by its height above the
    walk *level* (H, W): a :class:`_WalkRasters` (parameters: see :func:`extract_sidewalks`).

    Standing on the ground (walls, kerbs, trunks, posts, the road) bounds the walk and
    makes the ground there observed; what shows only higher up (a tree crown, an awning)
    does neither. *surface* gets the bridged shadows (in place).
    """
    rest = np.flatnonzero(~walk)
    rij = grid.index(xyz[rest, :2])
    above = xyz[rest, 2] - level[rij[:, 0], rij[:, 1]]
    other_seen = grid.occupancy(xyz[rest[above < ground_band_m], :2])
    # the road and the curb, with the road under the cars parked on it
    road_area = fill_gaps(grid.occupancy(xyz[np.isin(cls, (C.ROAD, C.CURB)), :2]), 1.5 / cell_m)
    curb_cells = grid.occupancy(xyz[cls == C.CURB, :2])
    observed = fill_gaps(other_seen | surface, gap_m / cell_m)
    # a shadow is bridged between the sidewalk and the road (a car parked at the curb
    # hides the sidewalk behind it up to the curb line), never onto the road
    shadow = fill_gaps(surface | road_area, shadow_m / cell_m) & ~observed & ~road_area
    seen_walk = surface.copy()
    surface |= shadow
    obstacle = _obstacles(grid, cls, rest, rij, above, surface, obstacle_max_m)
    clear = surface & ~obstacle
    # the edges a width may end against: seen, not walkable
    seen_other = other_seen & ~surface
    # other-class things standing on the ground (walls, benches, posts), and the ground of
    # the other classes (road, curb, stairs, ramps) with its sampling gaps
    low = above < ground_band_m
    standing = grid.occupancy(xyz[rest[low & (cls[rest] == C.OTHER)], :2]) & seen_other
    classed = fill_gaps(grid.occupancy(xyz[rest[low & (cls[rest] != C.OTHER)], :2]), gap_m / cell_m)
    # a walk that runs into a ramp goes on up it: a ramp is no edge of its surface
    ramp_cells = fill_gaps(grid.occupancy(xyz[cls == C.RAMP, :2]), gap_m / cell_m)
    # flat ground of another class: cells whose other points all lie within 5 cm of the
    # walk level (a tree pit, a grate; a wall's cells hold points higher up)
    top = np.full(grid.shape, -np.inf)
    np.maximum.at(top, (rij[:, 0], rij[:, 1]), above)
    flat_other = np.isfinite(top) & (top < 0.05) & ~road_area & ~surface
    return _WalkRasters(grid=grid, cell_m=cell_m, surface=surface, seen_walk=seen_walk, shadow=shadow,
                        observed=observed, obstacle=obstacle, clear=clear, seen_other=seen_other,
                        standing=standing, classed=classed, ramp_cells=ramp_cells, flat_other=flat_other,
                        curb_cells=curb_cells)


def _obstacles(grid, cls, rest, rij, above, surface, obstacle_max_m):
    """Cells (H, W) bool of the obstacles standing on the *surface*: other-class points
    0.05 m to *obstacle_max_m* above the walk level. *rest* (M,): the non-sidewalk points,
    *rij* (M, 2) their cells and *above* (M,) their height over the level there."""
    is_other = cls[rest] == C.OTHER
    ij, hgt = rij[is_other], above[is_other]
    inside = (ij[:, 0] > 0) & (ij[:, 1] > 0) & (ij[:, 0] < grid.shape[0] - 1) & (ij[:, 1] < grid.shape[1] - 1)
    ij, hgt = ij[inside], hgt[inside]
    on = surface[ij[:, 0], ij[:, 1]]
    hgt = hgt[on]
    stand = (hgt > 0.05) & (hgt < obstacle_max_m)
    obstacle = np.zeros(grid.shape, bool)
    obstacle[ij[on][stand, 0], ij[on][stand, 1]] = True
    # close small gaps between an obstacle's cells (a bench's legs) without growing it:
    # a wall along the edge must not take width
    return fill_gaps(obstacle, 1.0) & surface


def _measure_sidewalk(part, members_xyz, ras, standard, gap_m, hole_max_m2):
    """The record of one sidewalk, *part* (H, W) bool of the surface on one level, judged
    by *standard*; None when it has no outline. *members_xyz* (M, 3): its points.

    Its main axis (:func:`_part_axis`); the walk carried on to its curb
    (:func:`_walk_to_curb`); the clear width (:func:`min_clear_width`) and the surface's
    own (:func:`_surface_width`); the slopes (:func:`_slopes`); the outline.
    """
    cell_m = ras.cell_m
    axis, length = _part_axis(part, cell_m)
    # a width ends against something seen: not walkable, an obstacle, or another level
    other_level = ras.levels & ~part
    to_curb, walk_area = _walk_to_curb(part, ras, axis, other_level)
    hidden = to_curb & ~ras.observed
    area = float(walk_area.sum()) * cell_m ** 2
    width, where = min_clear_width((ras.clear & part) | hidden, cell_m, axis,
                                   ras.seen_other | ras.obstacle | other_level,
                                   observed=ras.seen_walk | hidden, edge_gap_m=gap_m)
    surface_width = _surface_width(part, ras, axis, other_level, to_curb, gap_m, hole_max_m2)
    # the surface holds the clear walk, so it is at least as wide; a narrower figure
    # comes from a cross section the clear width did not trust (one ending in a shadow)
    surface_width = max(surface_width, width)
    stretches = []
    running, cross = _slopes(members_xyz, axis, samples=stretches)
    poly = polygonize(walk_area, ras.grid)
    if poly is None:
        return None
    unobserved = 100.0 * float(((ras.shadow & part) | hidden).sum()) / max(1, walk_area.sum())
    rec = {"geometry": poly, "footway": "sidewalk", "min_width_m": round(width, 3),
           "unobserved_pct": round(unobserved, 1),
           "surface_min_width_m": round(surface_width, 3), "mean_width_m": round(area / length, 3),
           "area_m2": round(float(area), 2), "length_m": round(float(length), 2),
           "cross_slope_pct": None if cross is None else round(cross, 2),
           "running_slope_pct": None if running is None else round(running, 2),
           "narrowest_xy": ras.grid.origin + (np.asarray(where) + 0.5) * cell_m, "slope_stretches": stretches}
    return judge_sidewalk(rec, standard, width)


def _part_axis(part, cell_m):
    """The main axis (2,) of the cells of *part* (H, W) bool in cell-index space, and its
    length along it (m)."""
    ii, jj = np.nonzero(part)
    pts = np.column_stack([ii, jj]).astype(np.float64)
    c = pts.mean(axis=0)
    _, vec = np.linalg.eigh(np.cov((pts - c).T))
    axis = vec[:, 1]
    u = pts @ axis
    return axis, (u.max() - u.min() + 1) * cell_m


def _walk_to_curb(part, ras, axis, other_level):
    """The cells between the walk *part* and its curb line (hidden behind or under a
    parked car; seen things there stay obstacles for the clear width), with the slivers of
    shadow left between them and the bridged shadows; and the walk with them. (H, W) bool
    each."""
    to_curb = curb_side(part, ras.curb_cells, axis, ras.cell_m) & ~other_level & ~ras.surface
    walk_area = part | to_curb
    gaps = fill_holes(walk_area) & ~walk_area & ~other_level
    lab_g, n_g = ndimage.label(gaps)
    if n_g:
        seen_share = ndimage.mean(ras.observed, lab_g, np.arange(1, n_g + 1))
        to_curb |= np.r_[False, seen_share < 0.1][lab_g]
        walk_area = part | to_curb
    return to_curb, walk_area


def _surface_width(part, ras, axis, other_level, to_curb, gap_m, hole_max_m2):
    """The narrowest width (m) of the surface itself: what stands on it ignored (its holes
    up to *hole_max_m2*, and flat ground of another class at its edge: a tree pit or a
    grate against the curb, the trunk in it a hole then); not a building or another level."""
    cell_m = ras.cell_m
    flat_here = ras.flat_other & ndimage.binary_dilation(part, iterations=2)
    # the last scan row stops short of a wall (or of a bench by it) by up to a row's
    # spacing: the walk runs on to it
    to_wall = _to_edges(part, ras.standing, gap_m / cell_m) & ~ras.surface & ~ras.classed
    base = part | flat_here | to_curb | to_wall
    # (a bench by the wall is one once the walk runs on to the wall behind it)
    holes = fill_holes(base) & ~base
    lab_h, n_h = ndimage.label(holes)
    if n_h:
        idx = np.arange(1, n_h + 1)
        small = ndimage.sum(holes, lab_h, idx) * cell_m ** 2 <= hole_max_m2
        small &= ndimage.maximum(ndimage.binary_dilation(base), lab_h, idx) > 0  # this walk's
        base = base | np.r_[False, small][lab_h]
    whole = base & ~other_level
    surface_width, _ = min_clear_width(whole, cell_m, axis, (ras.seen_other & ~to_curb & ~ras.ramp_cells) | other_level,
                                       observed=ras.seen_walk | (whole & ~part), edge_gap_m=gap_m)
    return surface_width
