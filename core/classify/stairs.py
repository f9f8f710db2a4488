"""Stairs from a height map of the ground: flat levels one riser apart (beyond the paper).

The paper finds treads and risers as planar regions (Sec. 3.1-3.3). A vehicle-mounted
scanner leaves tens of points on a tread and k-nearest-neighbour normals there mix tread
and riser, so those regions are too small or merge with their neighbours. This module
looks at the ground as a 2.5-D surface instead:

1. a raster of the lowest surface (a low percentile of z per cell) of every point that is
   not road or curb; small holes are filled from the nearest cell;
2. *levels*: connected cells whose neighbours differ by at most the level tolerance (a
   flood fill that follows slopes and cambers but stops at a step), reaching over a cell
   without a level; small levels of one height a few cells apart are one (the pieces of a
   tread that face cells cut apart in a sparse recess);
3. *riser contacts*: pairs of levels that meet with a height difference in the riser
   range, gained steeply (a slope cut into contour strips is no stair; METHOD.md section 2:
   a riser is the vertical face between two treads);
4. a *tread* is a flat level, deeper than a contour strip and no deeper than a landing,
   with a riser below and a riser above; a *porch* is the small level a flight leads to
   with nothing above it (labelled tread, METHOD.md section 2); a stair is two or more
   risers (at least one tread between) that climbs from or to walkable ground, or from a
   landing whose own flight the scanner did not see;
5. points on a stair level are tread; points between the two levels of a riser contact,
   within two cells of them, are riser (not a point on its own cell's level, nor one that
   climbs across the contact's main axis: a side face), and so are the foot row of a face
   no higher than a riser (points with face points straight above them; below a wall they
   are neither) and the face of a top riser whose upper level the scanner did not see
   (nothing stands above it).

Complexity: O(N log N) for the raster (one sort), O(C) for the levels over the C cells.
"""
import dataclasses

import numpy as np
from scipy import ndimage
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from ..geometry import grid_levels, group_sorted, reach_offsets

__all__ = ["StairDetection", "detect_stairs"]

#: cells within two of a point's own (5 x 5), for the per-point tests: the cells of a
#: riser's face are not levels, the levels on either side may be two cells away
_NEIGHBOURS = [(di, dj) for di in range(-2, 3) for dj in range(-2, 3)]
#: half of the offsets within three cells: two levels this close meet (a riser's face
#: leaves up to two cells between them)
_CONTACTS = reach_offsets(3)


@dataclasses.dataclass
class StairDetection:
    """Per-point result of :func:`detect_stairs`.

    Attributes
    ----------
    tread : ndarray (N,) bool
    riser : ndarray (N,) bool
    stair : ndarray (N,) int32, the stair a tread or riser point belongs to, else -1
    n_stairs : int
    risers_per_stair : list of int, riser contacts (steps) of each stair
    """

    tread: np.ndarray
    riser: np.ndarray
    stair: np.ndarray
    n_stairs: int
    risers_per_stair: list


def _low_surface(ij, z, shape, percentile, max_spread_m):
    """Low percentile of z per cell (robust lowest surface) and whether a cell holds points.

    Cells whose points spread over more than *max_spread_m* in z (10th to 90th percentile)
    hold a step edge or a wall: they are left empty, so a level does not creep up a face
    from one step to the next. Returns the grid (nan where empty) and the occupied mask.
    """
    cells, start, count, zs = group_sorted(ij[:, 0] * shape[1] + ij[:, 1], z)
    low = zs[start + np.floor(percentile / 100.0 * (count - 1)).astype(np.int64)]
    p10 = zs[start + np.floor(0.1 * (count - 1)).astype(np.int64)]
    p90 = zs[start + np.ceil(0.9 * (count - 1)).astype(np.int64)]
    grid = np.full(shape[0] * shape[1], np.nan)
    flat = (p90 - p10) <= max_spread_m
    grid[cells[flat]] = low[flat]
    occupied = np.zeros(shape[0] * shape[1], bool)
    occupied[cells] = True
    return grid.reshape(shape), occupied.reshape(shape)


def _fill_empty(grid, occupied, fill_cells):
    """In place: empty cells (no point at all) within *fill_cells* of a measured cell take
    its height (sparse treads and pavement far from the scanner). Occupied cells left
    empty by the spread test hold a face and stay empty, a barrier between levels."""
    if fill_cells <= 0:
        return
    dist, (ii, jj) = ndimage.distance_transform_edt(~np.isfinite(grid), return_indices=True)
    fill = ~occupied & (dist <= fill_cells)
    grid[fill] = grid[ii[fill], jj[fill]]


def _shifted(a, di, dj, fill):
    """a[i + di, j + dj] at (i, j), *fill* outside."""
    out = np.full_like(a, fill)
    h, w = a.shape
    src = a[max(di, 0):h + min(di, 0), max(dj, 0):w + min(dj, 0)]
    out[max(-di, 0):h + min(-di, 0), max(-dj, 0):w + min(-dj, 0)] = src
    return out


def _join_fragments(level, n_levels, grid, reach, max_cells, max_dz):
    """Join small levels (at most *max_cells* cells) of one height (medians within *max_dz*)
    whose cells come within *reach* cells: the pieces of one tread that cells without a
    level (faces, spread) split. Returns (level, n_levels), relabelled 0..n-1."""
    ok = level >= 0
    cells = np.bincount(level[ok], minlength=n_levels)
    uniq, start, cnt, zs = group_sorted(level[ok], grid[ok])
    z_med = np.full(n_levels, np.nan)
    z_med[uniq] = zs[start + (cnt - 1) // 2]
    small = cells <= max_cells
    a_all, b_all = [], []
    for di, dj in reach_offsets(reach):
        other = _shifted(level, di, dj, -1)
        m = ok & (other >= 0) & (other != level)
        a, b = level[m], other[m]
        keep = small[a] & small[b] & (np.abs(z_med[a] - z_med[b]) <= max_dz)
        a_all.append(a[keep])
        b_all.append(b[keep])
    a_all, b_all = np.concatenate(a_all), np.concatenate(b_all)
    if not len(a_all):
        return level, n_levels
    g = coo_matrix((np.ones(len(a_all)), (a_all, b_all)), shape=(n_levels, n_levels))
    n_new, comp = connected_components(g, directed=False)
    return np.where(ok, comp[np.maximum(level, 0)], -1), n_new


#: neighbourhood of the side-wall test (riser points in plan): a few scan lines' worth
_SIDE_NEIGHBOURS, _SIDE_RADIUS_M = 12, 0.1


def _highest_in_plan(tree, xy, z, k, radius_m):
    """Highest z (M,) among the *k* points of *tree* (built on the points whose heights are
    *z*) nearest to each of *xy* (M, 2) within *radius_m* in plan; -inf where none."""
    dist, nbrs = tree.query(xy, k=k, distance_upper_bound=radius_m)
    return np.where(np.isfinite(dist), np.r_[z, -np.inf][np.minimum(nbrs, len(z))], -np.inf).max(axis=1)


def _pair_axes(keys, axes, code):
    """The main axis (2,) of the riser contact of each *code* (level pair key)."""
    pos = np.clip(np.searchsorted(keys, code), 0, len(keys) - 1)
    return axes[pos]


def detect_stairs(xyz, candidate, ground=None, cell_m=0.1, level_tolerance_m=0.03, riser_min_m=0.08, riser_max_m=0.22,
                  landing_max_m=2.0, porch_max_area_m2=8.0, min_width_m=0.6, fill_cells=2, percentile=10.0,
                  point_tolerance_m=0.015, cell_max_spread_m=0.04, min_riser_steepness=0.45, tread_min_depth_m=0.15,
                  foot_radius_m=0.015, floor_not_face=True, open_top_off_levels=True, side_max_cos=0.7, reach_cells=2,
                  fragment_reach_cells=5, fragment_max_cells=40, wall_foot=True, wall_face=True,
                  end_min_cells=3, landing_ground_min_depth_m=1.0, side_wall_min_linearity=0.8):
    """Find treads and risers of stairs among the *candidate* points.

    Parameters
    ----------
    xyz : ndarray (N, 3) float64
    candidate : ndarray (N,) bool
        Points that may be stairs (not road, not curb).
    ground : ndarray (N,) bool, optional
        Points known to be walkable ground (sidewalk). A stair must climb from or to a
        level that is mostly ground, so that steps on a car, a canopy or a façade ledge are
        not stairs. None: every level counts as ground.
    cell_m : float
        Raster cell (m); a tread of 0.28 m spans about three.
    level_tolerance_m : float
        Largest height difference (m) between neighbouring cells of one level: above noise
        and an 8 % slope over a cell, below the lowest riser.
    riser_min_m, riser_max_m : float
        Height range (m) of a riser between two levels. Detection range, wider than any
        standard's limits so that non-compliant stairs are found (the audit judges them).
    landing_max_m : float
        Deepest level (m, narrow dimension) still taken as a tread or intermediate landing.
    porch_max_area_m2 : float
        Largest top level (m^2) taken as a porch (tread); larger ones are public ground.
    min_width_m : float
        Narrowest stair (m): a tread must be at least this long.
    foot_radius_m : float
        A tread-height point with a point more than twice point_tolerance_m higher within
        this distance in plan stands at the foot of a face: riser (m; the face is vertical).
        0.015: a scan column's radius on a face (as stair_riser_top_column_m, 2.5 sigma of
        the range noise). Benchmark, classifier output, tread / riser F1: 0.010 m 93.60 /
        94.48, 0.015 m 93.59 / 94.52, 0.020 m 93.44 / 94.49 (tread points at the back of a
        tread taken for the next face's foot: 0.02 m took more of them).
    floor_not_face : bool
        A point on its own cell's level (within point_tolerance_m) is never riser: on a
        sloping pavement the same level lies lower in the cells downhill, so with a tread
        above it every pavement point in front of a stair was between a riser's two levels
        (benchmark, this detector's riser points: 916 -> 738 false, 2857 -> 2844 true).
        Nor is a point at its lower level's height (within point_tolerance_m) without a
        point more than twice point_tolerance_m above it within foot_radius_m in plan (the
        foot rule below, for treads): the floor 2-7 cm in front of a face, in the face's
        cell (benchmark riser points, classifier output: false 341 -> 323, true unchanged).
    open_top_off_levels : bool
        A point taken for the face of a top riser whose upper level was not seen must not
        lie on a level of its own or a nearby cell (within point_tolerance_m): the scan
        line of a terrace or a landing just behind the top riser is that level's floor,
        not a face whose top is missing (benchmark: the terrace's first scan line was riser
        in all three street scenes).
    side_max_cos : float or None
        A riser point's climb (from its lower level's cells to its upper level's) must lie
        within arccos(side_max_cos) of the main axis of that riser contact: the side face of
        a first step climbs across it, from the ground beside the flight to the tread.
        0.7 (45 degrees): benchmark riser points of this detector 738 -> 518 false, 2844 ->
        2831 true (0.5 / 0.6 / 0.8 / 0.9: 606 / 543 / 483 / 456 false, 2844 / 2839 / 2807 /
        2768 true). None: no test.
    reach_cells : int
        Cells this many apart are neighbours in the levels (:func:`..geometry.grid_levels`):
        2 bridges one cell without a level (a cell holding a face's points too, spread over
        more than cell_max_spread_m), which in a sparse recess broke the treads into pieces
        narrower than a stair (benchmark street 2's L-shaped stair). Slopes are followed up
        to level_tolerance_m / 2 per cell (15 %). Benchmark, this detector's points: riser
        2831 -> 3133 true, 518 -> 588 false; tread 2911 -> 3073 true, 464 -> 490 false (3:
        2863 / 562, 2734 / 458).
    fragment_reach_cells, fragment_max_cells : int
        Small levels (at most fragment_max_cells cells) of one height (medians within half
        level_tolerance_m) whose cells come within fragment_reach_cells cells are one level:
        the pieces of a tread that faces and spread cells cut apart further than
        reach_cells bridges (street 3's L-shaped stair along its facade, behind a side
        wall: pieces 0.3-0.4 m long, the flight 1.4 m wide). 0: no joining. Benchmark, this
        detector's points: riser 3133 -> 3310 true, 588 -> 632 false; tread 3073 -> 3255
        true, 490 -> 517 false (3 cells: 3163 / 589, 3087 / 495).
    wall_foot : bool
        The foot rule (foot_radius_m) holds below a face no higher than a riser
        (riser_max_m + 2 point_tolerance_m); a tread-height point with a higher face above
        it is the foot row of a wall (a facade behind a porch or landing) and is neither
        tread nor riser. Benchmark, this detector's riser points: 632 -> 390 false, 3310 ->
        3299 true; its tread points unchanged.
    wall_face : bool
        A riser point with a point more than riser_min_m (plus twice point_tolerance_m)
        above its upper level within foot_radius_m in plan (among its 16 nearest in plan)
        is on a wall (the side wall of a recessed flight, which the riser's band reaches at
        its ends), not on a riser: above a riser's face there is only the tread behind its
        nosing, at the upper level.
    end_min_cells : int
        The levels below and above a point (the two ends of the riser it may be on) are
        the nearest with at least this many cells. A level of one or two cells is a
        fragment on a face (a cell in front of it whose floor the scanner did not see);
        taken as an end, no riser contact joins it to a tread, and the face points above
        or below it were lost. 1: every level. Benchmark: riser points 6271 -> 6390 true,
        438 -> 439 false (coplanar entrance stairs and the far L-stairs of street 2 and
        3); tread 218 -> 204 false.
    landing_ground_min_depth_m : float or None
        A stair with a tread level at least this deep (m; a landing) of 1 m^2 or more and
        another tread is kept without a riser to a ground level: the flight below a landing
        can be hidden (street 4's L-shaped stair: its lower flight's risers behind the
        parapet, its landing and upper flight seen). A deep level alone is not enough: the
        landing and a tread. 0 or None: every stair needs its riser to the ground.
    side_wall_min_linearity : float or None
        Riser points whose riser neighbours (the 12 nearest within 0.1 m in plan, at least
        3) lie along a line (linearity (l1 - l2) / l1 of their plan covariance at least
        this) running within arccos(side_max_cos) of the climb of their riser contact are
        on a side face, not a riser: a riser's face runs across the climb, the side wall of
        a recessed flight along it (its points between the levels of a step reach the
        riser band at every step). 0.8: benchmark riser points (classifier output) false
        493 -> 458, true 6584 -> 6574 (street 2's recessed flight 102 -> 80 false).
        None: no test.
    tread_min_depth_m : float
        Shallowest tread (m): above a one-cell contour strip of sloping ground, below any
        real going.
    fill_cells : int
        Empty cells closer than this many cells to a filled one take its height (sparse
        treads far from the scanner).
    percentile : float
        Percentile of z per cell taken as the surface (a low one ignores what stands on it).
    point_tolerance_m : float
        A point within this height of a stair level's cell is on the tread.
    cell_max_spread_m : float
        Cells whose points spread more in z (10th-90th percentile) hold a step's face and
        belong to no level.
    min_riser_steepness : float
        Height over horizontal distance two levels must differ by to meet at a riser: a
        riser's height is gained over its face; sloping ground (a garden bank) cut into
        contour strips gains it gradually.

    Returns
    -------
    StairDetection
    """
    if xyz.ndim != 2 or xyz.shape[1] != 3:
        raise ValueError(f"xyz must have shape (N, 3), got {xyz.shape}")
    if not (0 < riser_min_m < riser_max_m):
        raise ValueError("riser_min_m must be positive and below riser_max_m")
    if not (0 < level_tolerance_m < riser_min_m):
        raise ValueError("level_tolerance_m must be positive and below riser_min_m")
    n = len(xyz)
    empty = StairDetection(np.zeros(n, bool), np.zeros(n, bool), np.full(n, -1, np.int32), 0, [])
    idx = np.flatnonzero(candidate)
    if len(idx) < 10:
        return empty
    p = xyz[idx]
    # the grid is anchored at whole cells of the frame, not at this cloud's corner, so the
    # cells are the same in any tile of the survey (the local origin is in whole metres)
    origin = np.floor(p[:, :2].min(axis=0) / cell_m) * cell_m
    ij = np.floor((p[:, :2] - origin) / cell_m).astype(np.int64)
    shape = (int(ij[:, 0].max()) + 2, int(ij[:, 1].max()) + 2)
    grid, occupied = _low_surface(ij, p[:, 2], shape, percentile, cell_max_spread_m)
    _fill_empty(grid, occupied, fill_cells)

    level, n_levels = grid_levels(grid, level_tolerance_m, reach=reach_cells)
    if fragment_reach_cells and n_levels >= 2:
        level, n_levels = _join_fragments(level, n_levels, grid, fragment_reach_cells, fragment_max_cells,
                                          0.5 * level_tolerance_m)
    if n_levels < 2:
        return empty
    # size of each level: area, length and depth (its narrow dimension)
    cells_per_level = np.bincount(level[level >= 0], minlength=n_levels)
    area = cells_per_level * cell_m ** 2
    # depth and length: the spread of the level's cells across and along their main
    # axis (a strip w cells wide has variance (w^2 - 1)/12 across: w = sqrt(12 var + 1))
    ii, jj = np.nonzero(level >= 0)
    lv = level[ii, jj]
    cnt = np.maximum(cells_per_level, 1).astype(np.float64)
    mi, mj = np.bincount(lv, ii, n_levels) / cnt, np.bincount(lv, jj, n_levels) / cnt
    vii = np.bincount(lv, (ii - mi[lv]) ** 2, n_levels) / cnt
    vjj = np.bincount(lv, (jj - mj[lv]) ** 2, n_levels) / cnt
    vij = np.bincount(lv, (ii - mi[lv]) * (jj - mj[lv]), n_levels) / cnt
    half_tr, det = 0.5 * (vii + vjj), vii * vjj - vij ** 2
    disc = np.sqrt(np.maximum(half_tr ** 2 - det, 0.0))
    depth = np.sqrt(12 * np.maximum(half_tr - disc, 0.0) + 1) * cell_m
    length = np.sqrt(12 * (half_tr + disc) + 1) * cell_m
    # flatness: a tread is level (its cells' heights spread less than the tolerance); a
    # contour strip of a slope is not
    _, start, cnt_i, zs = group_sorted(lv, grid[ii, jj])  # every level has cells: groups 0..n-1
    p10 = zs[start + (0.1 * (cnt_i - 1)).astype(np.int64)]
    p90 = zs[start + np.ceil(0.9 * (cnt_i - 1)).astype(np.int64)]
    flat_level = (p90 - p10) <= level_tolerance_m
    del ii, jj, lv, zs
    significant = (cells_per_level >= 3) & (length >= 0.5 * min_width_m)

    # riser contacts: cells of two significant levels within three cells of each other
    lo_l, hi_l, lo_c, off_c = [], [], [], []
    flat = np.arange(grid.size).reshape(grid.shape)
    for di, dj in _CONTACTS:
        # a riser is steep: the height is gained over the face, not over a slope
        min_dz = max(riser_min_m, min_riser_steepness * np.hypot(di, dj) * cell_m)
        for sgn in (1, -1):
            other = _shifted(level, sgn * di, sgn * dj, -1)
            zo = _shifted(grid, sgn * di, sgn * dj, np.nan)
            dz = zo - grid
            ok = (level >= 0) & (other >= 0) & (dz >= min_dz) & (dz <= riser_max_m)
            ok[ok] &= significant[level[ok]] & significant[other[ok]]
            lo_l.append(level[ok])
            hi_l.append(other[ok])
            lo_c.append(flat[ok])
            off_c.append(np.broadcast_to(np.array([sgn * di, sgn * dj], float) / np.hypot(di, dj),
                                         (int(ok.sum()), 2)))
    lo_l, hi_l, lo_c = np.concatenate(lo_l), np.concatenate(hi_l), np.concatenate(lo_c)
    off_c = np.concatenate(off_c)
    if len(lo_l) == 0:
        return empty
    # a contact must run along at least half the narrowest stair (cells of the lower level)
    pair = lo_l * n_levels + hi_l
    uniq = np.unique(np.column_stack([pair, lo_c]), axis=0)
    pairs, contact_cells = np.unique(uniq[:, 0], return_counts=True)
    pairs = pairs[contact_cells * cell_m >= 0.5 * min_width_m]
    lower, upper = pairs // n_levels, pairs % n_levels
    if len(pairs) == 0:
        return empty
    has_below = np.zeros(n_levels, bool)
    has_above = np.zeros(n_levels, bool)
    has_below[upper] = True
    has_above[lower] = True
    narrow = (depth >= tread_min_depth_m) & (depth <= landing_max_m) & (length >= min_width_m) & flat_level
    tread_level = has_below & has_above & narrow
    # a porch: the small top a flight leads to (its lower neighbour is a tread)
    porch = np.zeros(n_levels, bool)
    porch[upper[tread_level[lower]]] = True
    porch &= ~has_above & (area <= porch_max_area_m2) & ~tread_level
    stair_level = tread_level | porch
    # stairs: stair levels linked by riser contacts; with the bottom and top levels the
    # contacts of a stair are its risers
    keep = stair_level[lower] & stair_level[upper]
    g = coo_matrix((np.ones(int(keep.sum()) + n_levels), (np.r_[lower[keep], np.arange(n_levels)],
                                                           np.r_[upper[keep], np.arange(n_levels)])),
                   shape=(n_levels, n_levels))
    _, comp = connected_components(g, directed=False)
    comp_has_tread = np.zeros(n_levels, bool)
    comp_has_tread[comp[tread_level]] = True
    stair_level &= comp_has_tread[comp]
    if ground is not None:
        # the level each candidate point's cell belongs to; a level is ground when most of
        # its points are and it is no ledge (1 m^2 at least)
        lv_pt = level[ij[:, 0], ij[:, 1]]
        ok = lv_pt >= 0
        n_pt = np.bincount(lv_pt[ok], minlength=n_levels)
        n_ground = np.bincount(lv_pt[ok], weights=ground[idx][ok], minlength=n_levels)
        ground_level = (n_ground >= 0.5 * np.maximum(n_pt, 1)) & (area >= 1.0)
        grounded = np.zeros(n_levels, bool)
        a = stair_level[lower] & ground_level[upper]
        b = stair_level[upper] & ground_level[lower]
        grounded[comp[lower[a]]] = True
        grounded[comp[upper[b]]] = True
        if landing_ground_min_depth_m:
            # a flight may climb from a landing whose own flight is hidden (behind a parapet);
            # the landing and one tread more: a car or a ledge has no level a landing deep
            landing = tread_level & (depth >= landing_ground_min_depth_m) & (area >= 1.0)
            n_landing = np.bincount(comp[landing], minlength=n_levels)
            n_tread = np.bincount(comp[tread_level], minlength=n_levels)
            grounded |= (n_landing > 0) & (n_tread >= 2)
        stair_level &= grounded[comp]
    if not stair_level.any():
        return empty
    stair_ids, stair_of_level = np.unique(comp[stair_level], return_inverse=True)
    stair_index = np.full(n_levels, -1)
    stair_index[np.flatnonzero(stair_level)] = stair_of_level
    riser_pair = stair_level[lower] | stair_level[upper]
    lower, upper = lower[riser_pair], upper[riser_pair]
    stair_of_pair = np.where(stair_level[lower], stair_index[lower], stair_index[upper])
    pair_set = np.unique(lower * n_levels + upper)
    if side_max_cos is not None:
        # the main axis of each riser contact (lower -> upper offsets, sign-free)
        pk, inv = np.unique(lo_l * n_levels + hi_l, return_inverse=True)
        tens = np.zeros((len(pk), 2, 2))
        np.add.at(tens, inv, off_c[:, :, None] * off_c[:, None, :])
        pair_keys, pair_off = pk, np.linalg.eigh(tens)[1][:, :, 1]
    risers_per_stair = np.bincount(stair_of_pair, minlength=len(stair_ids)).tolist()

    # per point near a stair: the levels of its cell and of the cells around it
    near = ndimage.binary_dilation(stair_level[np.maximum(level, 0)] & (level >= 0), iterations=3)
    sel = np.flatnonzero(near[ij[:, 0], ij[:, 1]])
    idx, ij, p = idx[sel], ij[sel], p[sel]
    z = p[:, 2]
    tread_pt = np.zeros(len(idx), bool)
    stair_pt = np.full(len(idx), -1, np.int64)
    best_lo = np.full(len(idx), -np.inf)
    best_hi = np.full(len(idx), np.inf)
    lo_level = np.full(len(idx), -1)
    hi_level = np.full(len(idx), -1)
    tol_pt = point_tolerance_m
    on_a_level = np.zeros(len(idx), bool)
    # a riser ends at a level, not at a fragment of one or two cells on its face
    end_level = cells_per_level >= end_min_cells
    for di, dj in _NEIGHBOURS:
        i2 = np.clip(ij[:, 0] + di, 0, shape[0] - 1)
        j2 = np.clip(ij[:, 1] + dj, 0, shape[1] - 1)
        lv = level[i2, j2]
        zn = grid[i2, j2]
        ok = lv >= 0
        st = ok & stair_level[np.maximum(lv, 0)]
        on_a_level |= ok & (np.abs(z - zn) <= tol_pt)
        on = st & (np.abs(z - zn) <= tol_pt)
        tread_pt |= on
        stair_pt[on] = stair_index[lv[on]]
        end = ok & end_level[np.maximum(lv, 0)]
        below = end & (zn < z - 0.5 * tol_pt) & (zn > best_lo)
        best_lo[below], lo_level[below] = zn[below], lv[below]
        above = end & (zn > z + 0.5 * tol_pt) & (zn < best_hi)
        best_hi[above], hi_level[above] = zn[above], lv[above]
    code = np.where((lo_level >= 0) & (hi_level >= 0), lo_level * n_levels + hi_level, -1)
    riser_pt = ~tread_pt & (code >= 0) & np.isin(code, pair_set)
    if floor_not_face:
        # a point on its own cell's level is floor, not face: on a sloping pavement the
        # same level lies lower in the cells downhill, and with a tread above it in front
        # of a stair every pavement point looked between two levels of a riser
        own = level[ij[:, 0], ij[:, 1]]
        riser_pt &= ~((own >= 0) & (np.abs(z - grid[ij[:, 0], ij[:, 1]]) <= tol_pt))
    if riser_pt.any():
        # a riser's face stands between its levels: the lower one in front, the upper one
        # behind (the mean offsets of their cells from the point point apart). The side
        # face of a flight has both beside it, on the stair's side (asking for more than a
        # right angle between them lost more risers than side faces on the benchmark)
        r = np.flatnonzero(riser_pt)
        off = np.zeros((len(r), 2, 2))
        cnt = np.zeros((len(r), 2))
        for di, dj in _NEIGHBOURS:
            lv = level[np.clip(ij[r, 0] + di, 0, shape[0] - 1), np.clip(ij[r, 1] + dj, 0, shape[1] - 1)]
            for k, which in enumerate((lo_level[r], hi_level[r])):
                m = lv == which
                off[m, k] += (di, dj)
                cnt[m, k] += 1
        mean = off / np.maximum(cnt, 1)[:, :, None]
        riser_pt[r] = np.einsum("ij,ij->i", mean[:, 0], mean[:, 1]) <= 0
        if side_max_cos is not None:
            # the side face of a first step climbs from the ground beside the flight to
            # its tread, across the direction of that riser contact's main run
            axis = _pair_axes(pair_keys, pair_off, code[r])
            step_dir = mean[:, 1] - mean[:, 0]
            norm = np.linalg.norm(step_dir, axis=1)
            cosang = np.abs(np.einsum("ij,ij->i", step_dir, axis)) / np.maximum(norm, 1e-9)
            riser_pt[r] &= (norm == 0) | (cosang >= side_max_cos)
    # the top riser of a flight whose upper level the scanner did not see: points up to a
    # riser above a stair level with nothing above them in their cell (a wall behind a
    # porch goes on up and is not a riser)
    cell_top = np.full(shape[0] * shape[1], -np.inf)
    np.maximum.at(cell_top, ij[:, 0] * shape[1] + ij[:, 1], z)
    cell_top = cell_top[ij[:, 0] * shape[1] + ij[:, 1]]
    on_stair = (lo_level >= 0) & stair_level[np.maximum(lo_level, 0)]
    open_top = (~tread_pt & on_stair & (hi_level < 0) & (z - best_lo > tol_pt) & (z - best_lo <= riser_max_m)
                & (cell_top - best_lo <= riser_max_m + tol_pt))
    if open_top_off_levels:
        open_top &= ~on_a_level
    riser_pt |= open_top
    plan_tree = cKDTree(p[:, :2]) if (riser_pt.any() or tread_pt.any()) else None
    if wall_face and riser_pt.any():
        # a face that goes on above the upper level is a wall's
        r = np.flatnonzero(riser_pt & np.isfinite(best_hi))
        top = _highest_in_plan(plan_tree, p[r, :2], z, 16, foot_radius_m)
        riser_pt[r[top > best_hi[r] + riser_min_m + 2 * tol_pt]] = False
    if side_wall_min_linearity is not None and side_max_cos is not None and riser_pt.any():
        # a riser's face runs across its climb; the points of a side wall between the
        # levels of a step line up along it
        r = np.flatnonzero(riser_pt & (code >= 0))
        if len(r) >= 3:
            xy = p[r, :2]
            dist, nbrs = cKDTree(xy).query(xy, k=_SIDE_NEIGHBOURS, distance_upper_bound=_SIDE_RADIUS_M)
            ok = np.isfinite(dist)
            nb = np.where(ok, nbrs, 0)
            w = ok.astype(float)
            cnt = w.sum(axis=1)
            d = (xy[nb] - (w[:, :, None] * xy[nb]).sum(axis=1)[:, None, :] / cnt[:, None, None]) * w[:, :, None]
            evals, evecs = np.linalg.eigh(np.einsum("nki,nkj->nij", d, d))
            linearity = (evals[:, 1] - evals[:, 0]) / np.maximum(evals[:, 1], 1e-12)
            along = np.abs(np.einsum("ij,ij->i", evecs[:, :, 1], _pair_axes(pair_keys, pair_off, code[r])))
            riser_pt[r[(cnt >= 3) & (linearity >= side_wall_min_linearity) & (along >= side_max_cos)]] = False
    if floor_not_face and riser_pt.any():
        # ...nor is a point at its lower level's height in a cell of no level (the cell of
        # a face's foot) without the face above it: the floor just in front of the step
        r = np.flatnonzero(riser_pt & np.isfinite(best_lo) & (z - best_lo <= tol_pt))
        if len(r):
            top = _highest_in_plan(plan_tree, p[r, :2], z, 8, foot_radius_m)
            riser_pt[r[top <= z[r] + 2 * tol_pt]] = False
    # the foot of a face: a point at tread height with face points straight above it
    # (within foot_radius_m in plan) is the riser's lowest row, not tread
    cand = np.flatnonzero(tread_pt)
    if len(cand):
        top = _highest_in_plan(plan_tree, p[cand, :2], z, 8, foot_radius_m)
        foot = (top > z[cand] + 2 * tol_pt)
        if wall_foot:
            # ...of a riser, no higher than one; the foot row of a wall (on a porch, a
            # landing) has the wall above it: it is the wall's, neither tread nor riser
            above_riser = top > z[cand] + riser_max_m + 2 * tol_pt
            tread_pt[cand[foot & above_riser]] = False
            foot &= ~above_riser
        foot = cand[foot]
        tread_pt[foot] = False
        riser_pt[foot] = True
    sl = np.where(stair_level[np.maximum(lo_level, 0)] & (lo_level >= 0), lo_level, hi_level)
    stair_pt[riser_pt] = stair_index[sl[riser_pt]]

    tread = np.zeros(n, bool)
    riser = np.zeros(n, bool)
    stair = np.full(n, -1, np.int32)
    tread[idx[tread_pt]] = True
    riser[idx[riser_pt]] = True
    stair[idx] = stair_pt
    return StairDetection(tread, riser, stair, len(stair_ids), risers_per_stair)
