"""Walkable ground the regions missed: levels of the height map that are mostly sidewalk.

Beyond the paper (its sidewalk is the horizontal regions that survive the width test,
Balado et al. 2018, Sec. 3.2; what is sidewalk: docs/method.md section 2).

Near a facade or 8-20 m from the vehicle the scan is sparse and one pavement breaks into
small regions the geometric step rejects (too narrow for the passage width) and no
fragment rule rescues. Seen as a 2.5-D surface the pavement is still one *level*: cells
whose neighbours differ in height by at most a tolerance (a flood fill that follows a
camber or a slope and stops at a curb, a riser or a wall, :func:`..geometry.grid_levels`).
A level whose floor points are largely sidewalk already is walkable ground; its
unclassified floor points join the sidewalk. Only ``other`` points change, so road, curbs,
ramps and stairs are untouched, and only floor points (not the faces of walls or cars,
:func:`..geometry.floor_points`).

Complexity: O(N log N) (sorts), O(C reach^2) for the levels over the C cells.
"""
import numpy as np

from ..geometry import floor_points, grid_levels
from .height_map import fill_empty, low_surface

__all__ = ["walkable_levels", "treads_on_walkable_levels"]


def walkable_levels(xyz, candidate, walkable, cell_m=0.1, tolerance_m=0.03, reach=3, fill_cells=2, min_share=0.2,
                    min_points=20, point_tolerance_m=0.03, cell_max_spread_m=0.04):
    """Points of *candidate* on a level of the height map that is mostly *walkable*.

    Parameters
    ----------
    xyz : ndarray (N, 3) float64
    candidate : ndarray (N,) bool
        Points that may be walked on (not road, not curb); the height map is theirs.
    walkable : ndarray (N,) bool
        Points already known to be walkable ground (sidewalk).
    cell_m : float
        Raster cell (m).
    tolerance_m : float
        Largest height difference (m) of neighbouring cells of one level: above noise, below
        the lowest curb or riser.
    reach : int
        Cells up to this many apart are neighbours (bridges the gaps between the sparse
        scan lines far from the vehicle; a slope is then followed up to tolerance / reach
        per cell, 10 % at the defaults).
    fill_cells : int
        Empty cells this close to a measured one take its height.
    min_share : float
        Share of a level's floor points that must be walkable already.
    min_points : int
        Fewest walkable floor points of a level.
    point_tolerance_m : float
        A floor point within this height of its cell's surface is on the level.
    cell_max_spread_m : float
        Cells whose floor points spread more (10th-90th percentile) belong to no level.

    Returns
    -------
    ndarray (N,) bool
        Candidate points, not walkable yet, on a walkable level.
    """
    if xyz.ndim != 2 or xyz.shape[1] != 3:
        raise ValueError(f"xyz must have shape (N, 3), got {xyz.shape}")
    if not (0 < tolerance_m) or reach < 1 or not (0 <= min_share <= 1):
        raise ValueError("tolerance_m must be positive, reach >= 1 and 0 <= min_share <= 1")
    n = len(xyz)
    out = np.zeros(n, bool)
    idx = np.flatnonzero(candidate)
    if len(idx) < 10:
        return out
    p = xyz[idx]
    origin = np.floor(p[:, :2].min(axis=0) / cell_m) * cell_m  # whole cells: the same in every tile
    ij = np.floor((p[:, :2] - origin) / cell_m).astype(np.int64)
    shape = (int(ij[:, 0].max()) + 2, int(ij[:, 1].max()) + 2)
    floor = floor_points(p)
    grid, _ = low_surface(ij[floor], p[floor, 2], shape, 10.0, cell_max_spread_m)
    # cells holding only faces stay empty (a barrier between levels); truly empty ones fill
    occupied = np.zeros(shape, bool)
    occupied[ij[:, 0], ij[:, 1]] = True
    fill_empty(grid, occupied, fill_cells)
    level, n_levels = grid_levels(grid, tolerance_m, reach=reach)
    if n_levels == 0:
        return out
    lv = level[ij[:, 0], ij[:, 1]]
    on = floor & (lv >= 0) & (np.abs(p[:, 2] - grid[ij[:, 0], ij[:, 1]]) <= point_tolerance_m)
    n_on = np.bincount(lv[on], minlength=n_levels)
    n_walk = np.bincount(lv[on], weights=walkable[idx][on], minlength=n_levels)
    walk_level = (n_walk >= min_points) & (n_walk >= min_share * n_on)
    out[idx[on & walk_level[np.maximum(lv, 0)] & ~walkable[idx]]] = True
    return out


def treads_on_walkable_levels(xyz, cls, tread_code, walk_code, barrier_codes, min_share=0.5, **kwargs):
    """Tread points on a level of the height map that is mostly *walk_code* (sidewalk).

    A tread lies between two risers, on a level of its own; a "tread" on the pavement's
    level is a strip of that pavement the segmentation joined to a step (a facade strip
    beside a stair's first tread). *barrier_codes* (road, curb) stay out of the height map;
    *kwargs* go to :func:`walkable_levels`.

    Parameters
    ----------
    xyz : ndarray (N, 3) float64
    cls : array_like (N,) class codes
    tread_code, walk_code : int
    barrier_codes : tuple of int
    min_share : float
        Share of a level's floor points that must be *walk_code*.
    **kwargs
        Further arguments of :func:`walkable_levels`.

    Returns
    -------
    ndarray (N,) bool
    """
    cls = np.asarray(cls)
    return walkable_levels(xyz, ~np.isin(cls, barrier_codes), cls == walk_code, min_share=min_share,
                           **kwargs) & (cls == tread_code)
