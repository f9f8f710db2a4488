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
   range, gained steeply (a slope cut into contour strips is no stair; docs/method.md section 2:
   a riser is the vertical face between two treads);
4. a *tread* is a flat level, deeper than a contour strip and no deeper than a landing,
   with a riser below and a riser above; a *porch* is the small level a flight leads to
   with nothing above it (labelled tread, docs/method.md section 2); a stair is two or more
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
from .height_map import fill_empty, low_surface

__all__ = ["StairDetection", "StairParams", "detect_stairs"]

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


@dataclasses.dataclass(frozen=True)
class StairParams:
    """Settings of :func:`detect_stairs`, built once from the classifier's parameters.

    :meth:`from_classifier` takes those the user sets (``ClassifierParams.stair_*``); the
    rest are the detector's own, each with its reason.

    Attributes
    ----------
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
    tread_min_depth_m : float
        Shallowest tread (m): above a one-cell contour strip of sloping ground, below any
        real going.
    foot_radius_m : float
        A tread-height point with a point more than twice point_tolerance_m higher within
        this distance in plan stands at the foot of a face: riser (m; the face is vertical).
        0.015: a scan column's radius on a face (as stair_riser_top_column_m, 2.5 sigma of
        the range noise); wider radii take the tread points at the back of a tread for the
        next face's foot.
    floor_not_face : bool
        A point on its own cell's level (within point_tolerance_m) is never riser: on a
        sloping pavement the same level lies lower in the cells downhill, so with a tread
        above it every pavement point in front of a stair was between a riser's two levels.
        Nor is a point at its lower level's height (within point_tolerance_m) without a
        point more than twice point_tolerance_m above it within foot_radius_m in plan (the
        foot rule below, for treads): the floor 2-7 cm in front of a face, in the face's cell.
    open_top_off_levels : bool
        A point taken for the face of a top riser whose upper level was not seen must not
        lie on a level of its own or a nearby cell (within point_tolerance_m): the scan
        line of a terrace or a landing just behind the top riser is that level's floor,
        not a face whose top is missing.
    side_max_cos : float or None
        A riser point's climb (from its lower level's cells to its upper level's) must lie
        within arccos(side_max_cos) of the main axis of that riser contact: the side face of
        a first step climbs across it, from the ground beside the flight to the tread.
        0.7: 45 degrees. None: no test.
    reach_cells : int
        Cells this many apart are neighbours in the levels (:func:`..geometry.grid_levels`):
        2 bridges one cell without a level (a cell holding a face's points too, spread over
        more than cell_max_spread_m), which in a sparse recess broke the treads into pieces
        narrower than a stair. Slopes are followed up to level_tolerance_m / 2 per cell (15 %).
    fragment_reach_cells, fragment_max_cells : int
        Small levels (at most fragment_max_cells cells) of one height (medians within half
        level_tolerance_m) whose cells come within fragment_reach_cells cells are one level:
        the pieces of a tread that faces and spread cells cut apart further than
        reach_cells bridges (an L-shaped stair along a facade, behind a side wall: pieces
        0.3-0.4 m long of a flight 1.4 m wide). 0: no joining.
    wall_foot : bool
        The foot rule (foot_radius_m) holds below a face no higher than a riser
        (riser_max_m + 2 point_tolerance_m); a tread-height point with a higher face above
        it is the foot row of a wall (a facade behind a porch or landing) and is neither
        tread nor riser.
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
        or below it were lost. 1: every level.
    landing_ground_min_depth_m : float or None
        A stair with a tread level at least this deep (m; a landing) of 1 m^2 or more and
        another tread is kept without a riser to a ground level: the flight below a landing
        can be hidden (an L-shaped stair whose lower flight's risers are behind a parapet).
        A deep level alone is not enough: the landing and a tread. 0 or None: every stair
        needs its riser to the ground.
    side_wall_min_linearity : float or None
        Riser points whose riser neighbours (the 12 nearest within 0.1 m in plan, at least
        3) lie along a line (linearity (l1 - l2) / l1 of their plan covariance at least
        this) running within arccos(side_max_cos) of the climb of their riser contact are
        on a side face, not a riser: a riser's face runs across the climb, the side wall of
        a recessed flight along it (its points between the levels of a step reach the
        riser band at every step). None: no test.
    """

    cell_m: float = 0.1
    level_tolerance_m: float = 0.03
    riser_min_m: float = 0.08
    riser_max_m: float = 0.22
    landing_max_m: float = 2.0
    porch_max_area_m2: float = 8.0
    min_width_m: float = 0.6
    fill_cells: int = 2
    percentile: float = 10.0
    point_tolerance_m: float = 0.015
    cell_max_spread_m: float = 0.04
    min_riser_steepness: float = 0.45
    tread_min_depth_m: float = 0.15
    foot_radius_m: float = 0.015
    floor_not_face: bool = True
    open_top_off_levels: bool = True
    side_max_cos: float = 0.7
    reach_cells: int = 2
    fragment_reach_cells: int = 5
    fragment_max_cells: int = 40
    wall_foot: bool = True
    wall_face: bool = True
    end_min_cells: int = 3
    landing_ground_min_depth_m: float = 1.0
    side_wall_min_linearity: float = 0.8

    @classmethod
    def from_classifier(cls, params):
        """The detector's settings from a :class:`~.params.ClassifierParams`."""
        return cls(cell_m=params.stair_cell_m, level_tolerance_m=params.stair_level_tolerance_m,
                   riser_min_m=params.stair_riser_min_m, riser_max_m=params.stair_riser_max_m,
                   landing_max_m=params.stair_landing_max_m, porch_max_area_m2=params.stair_porch_max_area_m2,
                   min_width_m=params.stair_min_width_m, open_top_off_levels=params.stair_open_top_off_levels,
                   wall_face=params.stair_wall_face, end_min_cells=params.stair_end_min_cells,
                   side_wall_min_linearity=params.stair_side_wall_min_linearity or None,
                   landing_ground_min_depth_m=params.stair_landing_ground_min_depth_m)

    def validate(self):
        """Raise ValueError for settings the detector cannot work with; return self."""
        if not (0 < self.riser_min_m < self.riser_max_m):
            raise ValueError("riser_min_m must be positive and below riser_max_m")
        if not (0 < self.level_tolerance_m < self.riser_min_m):
            raise ValueError("level_tolerance_m must be positive and below riser_min_m")
        return self


@dataclasses.dataclass
class _Levels:
    """The height map's levels and which of them are stairs (cells of the raster)."""

    ij: np.ndarray  # (M, 2) cell of every candidate point
    shape: tuple
    grid: np.ndarray  # (H, W) low surface, nan where empty
    level: np.ndarray  # (H, W) level of every cell, -1 for none
    n_levels: int
    cells: np.ndarray = None  # (L,) cells of every level
    stair_level: np.ndarray = None  # (L,) bool
    stair_index: np.ndarray = None  # (L,) stair of a stair level, else -1
    n_stairs: int = 0
    risers_per_stair: list = None
    pair_set: np.ndarray = None  # keys lower * L + upper of the riser contacts of the stairs
    pair_keys: np.ndarray = None  # keys of every riser contact and its main axis (2,)
    pair_axes: np.ndarray = None


def detect_stairs(xyz, candidate, ground=None, params=None, **overrides):
    """Find treads and risers of stairs among the *candidate* points.

    The steps of the module's docstring, in order: the raster of the low surface, its
    levels, their sizes, the riser contacts between them, the stair levels, then per
    point tread or riser.

    Parameters
    ----------
    xyz : ndarray (N, 3) float64
    candidate : ndarray (N,) bool
        Points that may be stairs (not road, not curb).
    ground : ndarray (N,) bool, optional
        Points known to be walkable ground (sidewalk). A stair must climb from or to a
        level that is mostly ground, so that steps on a car, a canopy or a façade ledge are
        not stairs. None: every level counts as ground.
    params : StairParams, optional
        The detector's settings (default: :class:`StairParams`'s).
    **overrides
        Fields of :class:`StairParams` to replace (``riser_max_m=0.25``).

    Returns
    -------
    StairDetection
    """
    sp = dataclasses.replace(params or StairParams(), **overrides).validate()
    if xyz.ndim != 2 or xyz.shape[1] != 3:
        raise ValueError(f"xyz must have shape (N, 3), got {xyz.shape}")
    n = len(xyz)
    empty = StairDetection(np.zeros(n, bool), np.zeros(n, bool), np.full(n, -1, np.int32), 0, [])
    idx = np.flatnonzero(candidate)
    if len(idx) < 10:
        return empty
    p = xyz[idx]
    lv = _raster_levels(p, sp)
    if lv.n_levels < 2:
        return empty
    area, depth, length, flat_level = _level_shapes(lv, sp)
    significant = (lv.cells >= 3) & (length >= 0.5 * sp.min_width_m)
    contacts = _riser_contacts(lv, significant, sp)
    if contacts is None:
        return empty
    if not _stair_levels(lv, contacts, area, depth, length, flat_level, ground, idx, sp):
        return empty
    # per point near a stair: the levels of its cell and of the cells around it
    near = ndimage.binary_dilation(lv.stair_level[np.maximum(lv.level, 0)] & (lv.level >= 0), iterations=3)
    sel = np.flatnonzero(near[lv.ij[:, 0], lv.ij[:, 1]])
    idx, p = idx[sel], p[sel]
    lv.ij = lv.ij[sel]
    tread_pt, riser_pt, stair_pt = _point_classes(p, lv, sp)
    tread = np.zeros(n, bool)
    riser = np.zeros(n, bool)
    stair = np.full(n, -1, np.int32)
    tread[idx[tread_pt]] = True
    riser[idx[riser_pt]] = True
    stair[idx] = stair_pt
    return StairDetection(tread, riser, stair, lv.n_stairs, lv.risers_per_stair)


def _raster_levels(p, sp):
    """Steps 1-2: the raster of the low surface of points *p* (M, 3) and its levels."""
    # the grid is anchored at whole cells of the frame, not at this cloud's corner, so the
    # cells are the same in any tile of the survey (the local origin is in whole metres)
    cell_m = sp.cell_m
    origin = np.floor(p[:, :2].min(axis=0) / cell_m) * cell_m
    ij = np.floor((p[:, :2] - origin) / cell_m).astype(np.int64)
    shape = (int(ij[:, 0].max()) + 2, int(ij[:, 1].max()) + 2)
    grid, occupied = low_surface(ij, p[:, 2], shape, sp.percentile, sp.cell_max_spread_m)
    fill_empty(grid, occupied, sp.fill_cells)
    level, n_levels = grid_levels(grid, sp.level_tolerance_m, reach=sp.reach_cells)
    if sp.fragment_reach_cells and n_levels >= 2:
        level, n_levels = _join_fragments(level, n_levels, grid, sp.fragment_reach_cells, sp.fragment_max_cells,
                                          0.5 * sp.level_tolerance_m)
    return _Levels(ij=ij, shape=shape, grid=grid, level=level, n_levels=n_levels)


def _level_shapes(lv, sp):
    """Size of each level: area, depth (its narrow dimension), length, and whether it is flat.

    Sets ``lv.cells``; returns (area, depth, length, flat), each (L,).
    """
    level, n_levels, cell_m = lv.level, lv.n_levels, sp.cell_m
    cells_per_level = np.bincount(level[level >= 0], minlength=n_levels)
    area = cells_per_level * cell_m ** 2
    # depth and length: the spread of the level's cells across and along their main
    # axis (a strip w cells wide has variance (w^2 - 1)/12 across: w = sqrt(12 var + 1))
    ii, jj = np.nonzero(level >= 0)
    lvl = level[ii, jj]
    cnt = np.maximum(cells_per_level, 1).astype(np.float64)
    mi, mj = np.bincount(lvl, ii, n_levels) / cnt, np.bincount(lvl, jj, n_levels) / cnt
    vii = np.bincount(lvl, (ii - mi[lvl]) ** 2, n_levels) / cnt
    vjj = np.bincount(lvl, (jj - mj[lvl]) ** 2, n_levels) / cnt
    vij = np.bincount(lvl, (ii - mi[lvl]) * (jj - mj[lvl]), n_levels) / cnt
    half_tr, det = 0.5 * (vii + vjj), vii * vjj - vij ** 2
    disc = np.sqrt(np.maximum(half_tr ** 2 - det, 0.0))
    depth = np.sqrt(12 * np.maximum(half_tr - disc, 0.0) + 1) * cell_m
    length = np.sqrt(12 * (half_tr + disc) + 1) * cell_m
    # flatness: a tread is level (its cells' heights spread less than the tolerance); a
    # contour strip of a slope is not
    _, start, cnt_i, zs = group_sorted(lvl, lv.grid[ii, jj])  # every level has cells: groups 0..n-1
    p10 = zs[start + (0.1 * (cnt_i - 1)).astype(np.int64)]
    p90 = zs[start + np.ceil(0.9 * (cnt_i - 1)).astype(np.int64)]
    flat_level = (p90 - p10) <= sp.level_tolerance_m
    lv.cells = cells_per_level
    return area, depth, length, flat_level


def _riser_contacts(lv, significant, sp):
    """Step 3: cells of two significant levels within three cells, one riser apart, steeply.

    Returns (lower level, upper level, lower cell, unit offset (K, 2)) of every contact
    cell pair, or None where there is none.
    """
    level, grid = lv.level, lv.grid
    lo_l, hi_l, lo_c, off_c = [], [], [], []
    flat = np.arange(grid.size).reshape(grid.shape)
    for di, dj in _CONTACTS:
        # a riser is steep: the height is gained over the face, not over a slope
        min_dz = max(sp.riser_min_m, sp.min_riser_steepness * np.hypot(di, dj) * sp.cell_m)
        for sgn in (1, -1):
            other = _shifted(level, sgn * di, sgn * dj, -1)
            zo = _shifted(grid, sgn * di, sgn * dj, np.nan)
            dz = zo - grid
            ok = (level >= 0) & (other >= 0) & (dz >= min_dz) & (dz <= sp.riser_max_m)
            ok[ok] &= significant[level[ok]] & significant[other[ok]]
            lo_l.append(level[ok])
            hi_l.append(other[ok])
            lo_c.append(flat[ok])
            off_c.append(np.broadcast_to(np.array([sgn * di, sgn * dj], float) / np.hypot(di, dj),
                                         (int(ok.sum()), 2)))
    lo_l, hi_l, lo_c = np.concatenate(lo_l), np.concatenate(hi_l), np.concatenate(lo_c)
    off_c = np.concatenate(off_c)
    if len(lo_l) == 0:
        return None
    return lo_l, hi_l, lo_c, off_c


def _stair_levels(lv, contacts, area, depth, length, flat_level, ground, idx, sp):
    """Step 4: treads, porches and the stairs they form; sets the stair fields of *lv*.

    Returns False where no stair is left.
    """
    n_levels = lv.n_levels
    lo_l, hi_l, lo_c, off_c = contacts
    # a contact must run along at least half the narrowest stair (cells of the lower level)
    pair = lo_l * n_levels + hi_l
    uniq = np.unique(np.column_stack([pair, lo_c]), axis=0)
    pairs, contact_cells = np.unique(uniq[:, 0], return_counts=True)
    pairs = pairs[contact_cells * sp.cell_m >= 0.5 * sp.min_width_m]
    lower, upper = pairs // n_levels, pairs % n_levels
    if len(pairs) == 0:
        return False
    has_below = np.zeros(n_levels, bool)
    has_above = np.zeros(n_levels, bool)
    has_below[upper] = True
    has_above[lower] = True
    narrow = (depth >= sp.tread_min_depth_m) & (depth <= sp.landing_max_m) & (length >= sp.min_width_m) & flat_level
    tread_level = has_below & has_above & narrow
    # a porch: the small top a flight leads to (its lower neighbour is a tread)
    porch = np.zeros(n_levels, bool)
    porch[upper[tread_level[lower]]] = True
    porch &= ~has_above & (area <= sp.porch_max_area_m2) & ~tread_level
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
        stair_level &= _grounded(lv, comp, lower, upper, stair_level, tread_level, area, depth, ground, idx, sp)
    if not stair_level.any():
        return False
    stair_ids, stair_of_level = np.unique(comp[stair_level], return_inverse=True)
    stair_index = np.full(n_levels, -1)
    stair_index[np.flatnonzero(stair_level)] = stair_of_level
    riser_pair = stair_level[lower] | stair_level[upper]
    lower, upper = lower[riser_pair], upper[riser_pair]
    stair_of_pair = np.where(stair_level[lower], stair_index[lower], stair_index[upper])
    lv.pair_set = np.unique(lower * n_levels + upper)
    if sp.side_max_cos is not None:
        # the main axis of each riser contact (lower -> upper offsets, sign-free)
        pk, inv = np.unique(lo_l * n_levels + hi_l, return_inverse=True)
        tens = np.zeros((len(pk), 2, 2))
        np.add.at(tens, inv, off_c[:, :, None] * off_c[:, None, :])
        lv.pair_keys, lv.pair_axes = pk, np.linalg.eigh(tens)[1][:, :, 1]
    lv.risers_per_stair = np.bincount(stair_of_pair, minlength=len(stair_ids)).tolist()
    lv.stair_level, lv.stair_index, lv.n_stairs = stair_level, stair_index, len(stair_ids)
    return True


def _grounded(lv, comp, lower, upper, stair_level, tread_level, area, depth, ground, idx, sp):
    """Which levels' stairs climb from or to walkable ground (or from a landing): (L,) bool."""
    n_levels = lv.n_levels
    # the level each candidate point's cell belongs to; a level is ground when most of
    # its points are and it is no ledge (1 m^2 at least)
    lv_pt = lv.level[lv.ij[:, 0], lv.ij[:, 1]]
    ok = lv_pt >= 0
    n_pt = np.bincount(lv_pt[ok], minlength=n_levels)
    n_ground = np.bincount(lv_pt[ok], weights=ground[idx][ok], minlength=n_levels)
    ground_level = (n_ground >= 0.5 * np.maximum(n_pt, 1)) & (area >= 1.0)
    grounded = np.zeros(n_levels, bool)
    a = stair_level[lower] & ground_level[upper]
    b = stair_level[upper] & ground_level[lower]
    grounded[comp[lower[a]]] = True
    grounded[comp[upper[b]]] = True
    if sp.landing_ground_min_depth_m:
        # a flight may climb from a landing whose own flight is hidden (behind a parapet);
        # the landing and one tread more: a car or a ledge has no level a landing deep
        landing = tread_level & (depth >= sp.landing_ground_min_depth_m) & (area >= 1.0)
        n_landing = np.bincount(comp[landing], minlength=n_levels)
        n_tread = np.bincount(comp[tread_level], minlength=n_levels)
        grounded |= (n_landing > 0) & (n_tread >= 2)
    return grounded[comp]


@dataclasses.dataclass
class _PointLevels:
    """Per candidate point near a stair: the levels around it (step 5)."""

    z: np.ndarray
    tread: np.ndarray  # on a stair level's cell (within point_tolerance_m)
    stair: np.ndarray  # the stair of that level, else -1
    best_lo: np.ndarray  # height of the nearest end level below, -inf
    best_hi: np.ndarray  # ... above, +inf
    lo_level: np.ndarray
    hi_level: np.ndarray
    on_a_level: np.ndarray  # on any level's cell


def _point_classes(p, lv, sp):
    """Step 5: tread and riser points, and the stair of each, among points *p* (M, 3).

    Returns (tread (M,) bool, riser (M,) bool, stair (M,) int64).
    """
    pt = _point_levels(p[:, 2], lv, sp)
    tread_pt = pt.tread
    n_levels = lv.n_levels
    code = np.where((pt.lo_level >= 0) & (pt.hi_level >= 0), pt.lo_level * n_levels + pt.hi_level, -1)
    riser_pt = ~tread_pt & (code >= 0) & np.isin(code, lv.pair_set)
    if sp.floor_not_face:
        # a point on its own cell's level is floor, not face: on a sloping pavement the
        # same level lies lower in the cells downhill, and with a tread above it in front
        # of a stair every pavement point looked between two levels of a riser
        own = lv.level[lv.ij[:, 0], lv.ij[:, 1]]
        riser_pt &= ~((own >= 0) & (np.abs(pt.z - lv.grid[lv.ij[:, 0], lv.ij[:, 1]]) <= sp.point_tolerance_m))
    if riser_pt.any():
        _between_levels(riser_pt, code, pt, lv, sp)
    riser_pt |= _open_top(tread_pt, pt, lv, sp)
    plan_tree = cKDTree(p[:, :2]) if (riser_pt.any() or tread_pt.any()) else None
    _not_faces(riser_pt, code, p, plan_tree, pt, lv, sp)
    _tread_feet(tread_pt, riser_pt, p, plan_tree, pt, sp)
    sl = np.where(lv.stair_level[np.maximum(pt.lo_level, 0)] & (pt.lo_level >= 0), pt.lo_level, pt.hi_level)
    stair_pt = pt.stair
    stair_pt[riser_pt] = lv.stair_index[sl[riser_pt]]
    return tread_pt, riser_pt, stair_pt


def _point_levels(z, lv, sp):
    """The levels of each point's cell and of the 5 x 5 cells around it."""
    ij, shape, level, grid = lv.ij, lv.shape, lv.level, lv.grid
    m = len(ij)
    pt = _PointLevels(z=z, tread=np.zeros(m, bool), stair=np.full(m, -1, np.int64), best_lo=np.full(m, -np.inf),
                      best_hi=np.full(m, np.inf), lo_level=np.full(m, -1), hi_level=np.full(m, -1),
                      on_a_level=np.zeros(m, bool))
    tol_pt = sp.point_tolerance_m
    # a riser ends at a level, not at a fragment of one or two cells on its face
    end_level = lv.cells >= sp.end_min_cells
    for di, dj in _NEIGHBOURS:
        i2 = np.clip(ij[:, 0] + di, 0, shape[0] - 1)
        j2 = np.clip(ij[:, 1] + dj, 0, shape[1] - 1)
        lvl = level[i2, j2]
        zn = grid[i2, j2]
        ok = lvl >= 0
        st = ok & lv.stair_level[np.maximum(lvl, 0)]
        pt.on_a_level |= ok & (np.abs(z - zn) <= tol_pt)
        on = st & (np.abs(z - zn) <= tol_pt)
        pt.tread |= on
        pt.stair[on] = lv.stair_index[lvl[on]]
        end = ok & end_level[np.maximum(lvl, 0)]
        below = end & (zn < z - 0.5 * tol_pt) & (zn > pt.best_lo)
        pt.best_lo[below], pt.lo_level[below] = zn[below], lvl[below]
        above = end & (zn > z + 0.5 * tol_pt) & (zn < pt.best_hi)
        pt.best_hi[above], pt.hi_level[above] = zn[above], lvl[above]
    return pt


def _between_levels(riser_pt, code, pt, lv, sp):
    """In place: a riser's face stands between its levels, and not along the climb.

    The lower level in front, the upper one behind (the mean offsets of their cells from
    the point point apart). The side face of a flight has both beside it, on the stair's
    side (asking for more than a right angle between them lost more risers than side
    faces). With ``side_max_cos``, the side face of a first step, which climbs from the
    ground beside the flight to its tread across the riser contact's main run, is no riser.
    """
    ij, shape, level = lv.ij, lv.shape, lv.level
    r = np.flatnonzero(riser_pt)
    off = np.zeros((len(r), 2, 2))
    cnt = np.zeros((len(r), 2))
    for di, dj in _NEIGHBOURS:
        lvl = level[np.clip(ij[r, 0] + di, 0, shape[0] - 1), np.clip(ij[r, 1] + dj, 0, shape[1] - 1)]
        for k, which in enumerate((pt.lo_level[r], pt.hi_level[r])):
            m = lvl == which
            off[m, k] += (di, dj)
            cnt[m, k] += 1
    mean = off / np.maximum(cnt, 1)[:, :, None]
    riser_pt[r] = np.einsum("ij,ij->i", mean[:, 0], mean[:, 1]) <= 0
    if sp.side_max_cos is not None:
        axis = _pair_axes(lv.pair_keys, lv.pair_axes, code[r])
        step_dir = mean[:, 1] - mean[:, 0]
        norm = np.linalg.norm(step_dir, axis=1)
        cosang = np.abs(np.einsum("ij,ij->i", step_dir, axis)) / np.maximum(norm, 1e-9)
        riser_pt[r] &= (norm == 0) | (cosang >= sp.side_max_cos)


def _open_top(tread_pt, pt, lv, sp):
    """The top riser of a flight whose upper level the scanner did not see: (M,) bool.

    Points up to a riser above a stair level with nothing above them in their cell (a
    wall behind a porch goes on up and is not a riser).
    """
    ij, shape, z, tol_pt = lv.ij, lv.shape, pt.z, sp.point_tolerance_m
    cell_top = np.full(shape[0] * shape[1], -np.inf)
    np.maximum.at(cell_top, ij[:, 0] * shape[1] + ij[:, 1], z)
    cell_top = cell_top[ij[:, 0] * shape[1] + ij[:, 1]]
    on_stair = (pt.lo_level >= 0) & lv.stair_level[np.maximum(pt.lo_level, 0)]
    open_top = (~tread_pt & on_stair & (pt.hi_level < 0) & (z - pt.best_lo > tol_pt)
                & (z - pt.best_lo <= sp.riser_max_m) & (cell_top - pt.best_lo <= sp.riser_max_m + tol_pt))
    if sp.open_top_off_levels:
        open_top &= ~pt.on_a_level
    return open_top


def _not_faces(riser_pt, code, p, plan_tree, pt, lv, sp):
    """In place: riser points that are a wall's face, a side wall's, or the floor in front."""
    z, tol_pt = pt.z, sp.point_tolerance_m
    if sp.wall_face and riser_pt.any():
        # a face that goes on above the upper level is a wall's
        r = np.flatnonzero(riser_pt & np.isfinite(pt.best_hi))
        top = _highest_in_plan(plan_tree, p[r, :2], z, 16, sp.foot_radius_m)
        riser_pt[r[top > pt.best_hi[r] + sp.riser_min_m + 2 * tol_pt]] = False
    if sp.side_wall_min_linearity is not None and sp.side_max_cos is not None and riser_pt.any():
        _side_walls(riser_pt, code, p, lv, sp)
    if sp.floor_not_face and riser_pt.any():
        # ...nor is a point at its lower level's height in a cell of no level (the cell of
        # a face's foot) without the face above it: the floor just in front of the step
        r = np.flatnonzero(riser_pt & np.isfinite(pt.best_lo) & (z - pt.best_lo <= tol_pt))
        if len(r):
            top = _highest_in_plan(plan_tree, p[r, :2], z, 8, sp.foot_radius_m)
            riser_pt[r[top <= z[r] + 2 * tol_pt]] = False


def _side_walls(riser_pt, code, p, lv, sp):
    """In place: riser points lined up along their contact's climb are a side wall's.

    A riser's face runs across its climb; the points of a side wall between the levels of
    a step line up along it.
    """
    r = np.flatnonzero(riser_pt & (code >= 0))
    if len(r) < 3:
        return
    xy = p[r, :2]
    dist, nbrs = cKDTree(xy).query(xy, k=_SIDE_NEIGHBOURS, distance_upper_bound=_SIDE_RADIUS_M)
    ok = np.isfinite(dist)
    nb = np.where(ok, nbrs, 0)
    w = ok.astype(float)
    cnt = w.sum(axis=1)
    d = (xy[nb] - (w[:, :, None] * xy[nb]).sum(axis=1)[:, None, :] / cnt[:, None, None]) * w[:, :, None]
    evals, evecs = np.linalg.eigh(np.einsum("nki,nkj->nij", d, d))
    linearity = (evals[:, 1] - evals[:, 0]) / np.maximum(evals[:, 1], 1e-12)
    along = np.abs(np.einsum("ij,ij->i", evecs[:, :, 1], _pair_axes(lv.pair_keys, lv.pair_axes, code[r])))
    riser_pt[r[(cnt >= 3) & (linearity >= sp.side_wall_min_linearity) & (along >= sp.side_max_cos)]] = False


def _tread_feet(tread_pt, riser_pt, p, plan_tree, pt, sp):
    """In place: a point at tread height with face points straight above it is a face's foot.

    Within foot_radius_m in plan: the riser's lowest row, not tread; with ``wall_foot``
    the foot row of a wall (higher than a riser above it) is neither.
    """
    z, tol_pt = pt.z, sp.point_tolerance_m
    cand = np.flatnonzero(tread_pt)
    if not len(cand):
        return
    top = _highest_in_plan(plan_tree, p[cand, :2], z, 8, sp.foot_radius_m)
    foot = (top > z[cand] + 2 * tol_pt)
    if sp.wall_foot:
        # ...of a riser, no higher than one; the foot row of a wall (on a porch, a
        # landing) has the wall above it: it is the wall's, neither tread nor riser
        above_riser = top > z[cand] + sp.riser_max_m + 2 * tol_pt
        tread_pt[cand[foot & above_riser]] = False
        foot &= ~above_riser
    foot = cand[foot]
    tread_pt[foot] = False
    riser_pt[foot] = True
