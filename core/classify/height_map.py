"""The height map of the ground: the low surface of a raster of points (beyond the paper).

Shared by the height-map stairs (:mod:`.stairs`) and the walkable levels (:mod:`.walkable`).
"""
import numpy as np
from scipy import ndimage

from ..geometry import group_sorted

__all__ = ["low_surface", "fill_empty"]


def low_surface(ij, z, shape, percentile, max_spread_m):
    """Low percentile of z per cell (robust lowest surface) and whether a cell holds points.

    Cells whose points spread over more than *max_spread_m* in z (10th to 90th percentile)
    hold a step edge or a wall: they are left empty, so a level does not creep up a face
    from one step to the next.

    Parameters
    ----------
    ij : ndarray (M, 2) int64, the cell of every point
    z : ndarray (M,), the points' heights (m)
    shape : tuple (H, W), the raster's shape
    percentile : float, percentile of z per cell taken as the surface
    max_spread_m : float

    Returns
    -------
    grid : ndarray (H, W) float64, nan where empty
    occupied : ndarray (H, W) bool, cells that hold a point

    O(M log M) (one sort).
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


def fill_empty(grid, occupied, fill_cells):
    """In place: empty cells (no point at all) within *fill_cells* of a measured cell take
    its height (sparse treads and pavement far from the scanner). Occupied cells left
    empty by the spread test hold a face and stay empty, a barrier between levels."""
    if fill_cells <= 0:
        return
    dist, (ii, jj) = ndimage.distance_transform_edt(~np.isfinite(grid), return_indices=True)
    fill = ~occupied & (dist <= fill_cells)
    grid[fill] = grid[ii[fill], jj[fill]]
