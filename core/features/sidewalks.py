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

    Cross sections two cells thick are cut perpendicular to *axis*; a section's clear width
    is its longest run of walkable cells (a gap of more than 1.5 cells ends a run). O(C log C).
    """
    ii, jj = np.nonzero(mask)
    if len(ii) < 4:
        return 0.0, (float(np.mean(ii)) if len(ii) else 0.0, float(np.mean(jj)) if len(jj) else 0.0)
    pts = np.column_stack([ii, jj]).astype(np.float64)
    perp = np.array([-axis[1], axis[0]])
    u, v = pts @ axis, pts @ perp
    sl = np.floor((u - u.min()) / 2.0).astype(np.int64)
    order = np.lexsort((v, sl))
    sv, ss = v[order], sl[order]
    new_run = np.r_[True, (np.diff(ss) != 0) | (np.diff(sv) > 1.5)]
    run = np.cumsum(new_run) - 1
    first = np.flatnonzero(new_run)
    last = np.r_[first[1:] - 1, len(sv) - 1]
    run_len = sv[last] - sv[first] + 1.0
    run_slice = ss[first]
    n_sl = int(sl.max()) + 1
    if edge_known is not None:
        u_mid = u.min() + 2.0 * run_slice + 1.0
        reach = int(np.floor(edge_gap_m / cell_m))
        if reach > 0:
            # the cells between a run's end and an edge just beyond it belong to the run
            k = np.arange(1, reach + 1)
            for end, sign in ((sv[first], -1.0), (sv[last], 1.0)):
                hit = _cells_at(edge_known, u_mid, end[:, None] + sign * k[None, :], axis, perp)
                run_len = run_len + np.where(hit.any(axis=1), hit.argmax(axis=1), 0)  # cells before the edge
    width = np.zeros(n_sl)
    np.maximum.at(width, run_slice, run_len)
    best_run = np.full(n_sl, -1)
    is_best = run_len >= width[run_slice] - 1e-9
    best_run[run_slice[is_best]] = np.flatnonzero(is_best)
    if edge_known is not None:
        # a run's ends are real edges when observed non-walkable cells lie just beyond them
        known = ndimage.binary_dilation(edge_known, iterations=2)
        ends_ok = (_cells_at(known, u_mid, sv[first] - 1.5, axis, perp)
                   & _cells_at(known, u_mid, sv[last] + 1.5, axis, perp))
    else:
        ends_ok = np.ones(len(first), bool)
    ends_known = ends_ok.copy()
    if observed is not None:
        seen = observed[pts[order, 0].astype(np.int64), pts[order, 1].astype(np.int64)].astype(np.int64)
        ends_ok &= np.add.reduceat(seen, first) >= observed_min * (last - first + 1)
    real = np.zeros(n_sl, bool)
    real[run_slice[is_best & ends_ok]] = True
    if not real.any() and observed is not None and edge_known is not None:
        # none seen enough: the sections that end against something seen
        real[run_slice[is_best & ends_known]] = True
    margin = int(np.ceil(end_margin_m / (2 * cell_m)))
    win = max(1, int(round(window_m / (2 * cell_m))))
    measured = np.arange(n_sl)[margin:n_sl - margin] if n_sl > 2 * margin + win else np.arange(n_sl)

    def windowed(w_sl):
        present = w_sl > 0
        return np.array([np.median(w_sl[max(0, k - win // 2):k + win // 2 + 1][present[max(0, k - win // 2):k + win // 2 + 1]])
                         if present[max(0, k - win // 2):k + win // 2 + 1].any() else np.inf for k in measured])

    # sections that end against something seen; all of them when none does
    med = windowed(np.where(real, width, 0.0))
    if not np.isfinite(med).any():
        med = windowed(width)
    k = int(measured[np.argmin(med)])
    w = float(np.min(med))
    if not np.isfinite(w):
        return 0.0, tuple(pts.mean(axis=0))
    r = best_run[k]
    mid_v = 0.5 * (sv[first[r]] + sv[last[r]])
    mid_u = u.min() + 2.0 * k + 1.0
    where = mid_u * axis + mid_v * perp
    del run
    return w * cell_m, (float(where[0]), float(where[1]))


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

    Cross sections are 2 cells thick, as in :func:`min_clear_width`. O(C) in the cells of
    the walk's bounding box.
    """
    out = np.zeros(part.shape, bool)
    if np.count_nonzero(part) < 4 or not curb.any():
        return out
    box = _part_box(part, int(np.ceil(near_m / cell_m)) + 2)
    p, c = part[box], curb[box]
    near = dilate_disk(p, near_m / cell_m)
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
    max_gap = max_gap_m / (2 * cell_m)
    for side in (1.0, -1.0):
        cm = c & near & in_range
        cm &= (v - centre[np.clip(sec, 0, n - 1)]) * side > 0
        if not cm.any():
            continue
        keys, line = group_median(sec[cm], v[cm])
        if len(keys) < min_cover * has.sum():
            continue
        # a running median over 5 m drops cells off the line (a corner's return)
        run = ndimage.median_filter(line, size=max(3, int(2.5 / cell_m) | 1), mode="nearest")
        ok = np.abs(line - run) <= outlier_m / cell_m
        keys, line = keys[ok], line[ok]
        if len(keys) < max(2, min_cover * has.sum()):
            continue
        at = np.interp(ks, keys, line)
        # only where a curb cell lies within half the allowed gap, or 1 m past its ends
        pos = np.searchsorted(keys, ks).clip(1, len(keys) - 1)
        nearest = np.minimum(np.abs(ks - keys[pos - 1]), np.abs(keys[pos] - ks))
        inside = (ks >= keys[0]) & (ks <= keys[-1])
        valid = np.where(inside, nearest <= max_gap / 2, nearest <= 1.0 / (2 * cell_m))
        # the walk's last cell toward this curb, per section
        edge = np.full(n, -np.inf)
        np.maximum.at(edge, sec[p], v[p] * side)
        edge = np.where(has, edge, np.nan)
        s = np.clip(sec, 0, n - 1)
        band = in_range & valid[s] & np.isfinite(edge[s]) & (v * side > edge[s]) & (v * side <= at[s] * side + 0.5)
        out[box] |= band & ~p
    return out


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
    v = standard.value
    issues = []
    if rec["min_width_m"] < v("walk_clear_width_min_m"):
        issues.append(breach_text("clear width", rec["min_width_m"], "<", v("walk_clear_width_min_m"), "m", 2))
    if rec["running_slope_pct"] is not None and rec["running_slope_pct"] > v("walk_running_slope_max_pct"):
        issues.append(breach_text("running slope", rec["running_slope_pct"], ">", v("walk_running_slope_max_pct"), "%", 1))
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
    """
    walk = cls == C.SIDEWALK
    if walk.sum() < 20:
        return []
    grid = Grid(xyz[walk, :2], cell_m, pad=int(np.ceil(gap_m / cell_m)) + 2)
    occ = grid.occupancy(xyz[walk, :2])
    surface = fill_gaps(occ, gap_m / cell_m)
    # the walk level everywhere: where none was seen, a Gaussian-weighted mean of the seen
    # levels around (the nearest seen cell's level alone would make a step halfway across
    # a shadow on a sloping street, and cut the sidewalk there), but the nearest level
    # where the mean strays a level step from it (across a terrace's edge, which stays a step)
    level = grid.median(xyz[walk, :2], xyz[walk, 2])
    known = np.isfinite(level)
    _, (ni, nj) = ndimage.distance_transform_edt(~known, return_indices=True)
    nearest = level[ni, nj]
    sigma = shadow_m / cell_m
    weight = gaussian_filter(known.astype(np.float64), sigma)
    mean = gaussian_filter(np.where(known, level, 0.0), sigma) / np.maximum(weight, 1e-12)
    smooth = ~known & (weight > 1e-6) & (np.abs(mean - nearest) <= level_step_m)
    level = np.where(smooth, mean, nearest)
    # what else was seen, by its height above the walk level: standing on the ground
    # (walls, kerbs, trunks, posts, the road) bounds the walk and makes the ground there
    # observed; what shows only higher up (a tree crown, an awning) does neither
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
    # obstacles standing on the surface: other points 0.05-2.2 m above the walk level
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
    obstacle = fill_gaps(obstacle, 1.0) & surface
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
    # one sidewalk per level: a terrace above the sidewalk is its own, even where they touch
    lab, n = grid_levels(level, level_step_m, mask=surface)
    lab += 1  # parts are numbered from 1, 0 outside
    # a level smaller than a sidewalk (a few cells of a tree pit's grate) is no other level
    levels = np.r_[False, np.bincount(lab.ravel(), minlength=n + 1)[1:] * cell_m ** 2 >= min_area_m2][lab]
    walk_pts = np.flatnonzero(walk)
    walk_ij = grid.index(xyz[walk_pts, :2])
    out = []
    for part, area in parts(lab, n, cell_m, min_area_m2):
        members = walk_pts[part[walk_ij[:, 0], walk_ij[:, 1]]]
        if len(members) < 20:  # a part of bridged shadow only: nothing measured there
            continue
        ii, jj = np.nonzero(part)
        pts = np.column_stack([ii, jj]).astype(np.float64)
        c = pts.mean(axis=0)
        _, vec = np.linalg.eigh(np.cov((pts - c).T))
        axis = vec[:, 1]
        u = pts @ axis
        length = (u.max() - u.min() + 1) * cell_m
        # a width ends against something seen: not walkable, an obstacle, or another level
        other_level = levels & ~part
        # the walk runs to its curb: what lies between them, hidden behind or under a
        # parked car, is walk (seen things there stay obstacles for the clear width)
        to_curb = curb_side(part, curb_cells, axis, cell_m) & ~other_level & ~surface
        # slivers of shadow left inside between the bridged shadows and that extension
        walk_area = part | to_curb
        gaps = fill_holes(walk_area) & ~walk_area & ~other_level
        lab_g, n_g = ndimage.label(gaps)
        if n_g:
            seen_share = ndimage.mean(observed, lab_g, np.arange(1, n_g + 1))
            to_curb |= np.r_[False, seen_share < 0.1][lab_g]
            walk_area = part | to_curb
        hidden = to_curb & ~observed
        area = float(walk_area.sum()) * cell_m ** 2
        width, where = min_clear_width((clear & part) | hidden, cell_m, axis, seen_other | obstacle | other_level,
                                       observed=seen_walk | hidden, edge_gap_m=gap_m)
        # the surface's own width ignores what stands on it: its holes up to hole_max_m2,
        # and flat ground of another class at its edge (a tree pit or a grate against the
        # curb, the trunk in it a hole then); not a building or another level
        flat_here = flat_other & ndimage.binary_dilation(part, iterations=2)
        # the last scan row stops short of a wall (or of a bench by it) by up to a row's
        # spacing: the walk runs on to it
        to_wall = _to_edges(part, standing, gap_m / cell_m) & ~surface & ~classed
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
        surface_width, _ = min_clear_width(whole, cell_m, axis, (seen_other & ~to_curb & ~ramp_cells) | other_level,
                                           observed=seen_walk | (whole & ~part), edge_gap_m=gap_m)
        # the surface holds the clear walk, so it is at least as wide; a narrower figure
        # comes from a cross section the clear width did not trust (one ending in a shadow)
        surface_width = max(surface_width, width)
        stretches = []
        running, cross = _slopes(xyz[members], axis, samples=stretches)
        poly = polygonize(walk_area, grid)
        if poly is None:
            continue
        rec = {"geometry": poly, "footway": "sidewalk", "min_width_m": round(width, 3),
               "unobserved_pct": round(100.0 * float(((shadow & part) | hidden).sum()) / max(1, walk_area.sum()), 1),
               "surface_min_width_m": round(surface_width, 3), "mean_width_m": round(area / length, 3),
               "area_m2": round(float(area), 2), "length_m": round(float(length), 2),
               "cross_slope_pct": None if cross is None else round(cross, 2),
               "running_slope_pct": None if running is None else round(running, 2),
               "narrowest_xy": grid.origin + (np.asarray(where) + 0.5) * cell_m, "slope_stretches": stretches}
        judge_sidewalk(rec, standard, width)
        out.append(rec)
    return out
