"""Small geometric helpers shared by the generator, the classifier and the feature layers."""
import numpy as np
from scipy import ndimage
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

__all__ = ["resample_polyline", "group_sorted", "group_median", "row_median", "reach_offsets", "grid_levels",
           "floor_points", "spatial_order", "near_points"]


def resample_polyline(path, step_m):
    """Resample a polyline at arc-length steps of *step_m*, with its tangents.

    Parameters
    ----------
    path : ndarray (K, D), D >= 2
        Vertices; arc length is measured in the first two columns (xy), the others are
        interpolated along it. Zero-length segments are dropped.
    step_m : float

    Returns
    -------
    stations : (M,) arc length of each sample, 0, step, 2 step, ...
    samples : (M, D) resampled vertices
    tangent : (M, 2) unit xy direction of the segment each sample lies on

    Complexity O(K + M).
    """
    path = np.asarray(path, dtype=np.float64)
    seg = np.diff(path, axis=0)
    seg_len = np.linalg.norm(seg[:, :2], axis=1)
    keep = seg_len > 1e-6
    path = np.concatenate([path[:1], path[1:][keep]])
    seg, seg_len = seg[keep], seg_len[keep]
    s = np.concatenate([[0.0], np.cumsum(seg_len)])
    stations = np.arange(0.0, s[-1] + 1e-9, step_m)
    samples = np.column_stack([np.interp(stations, s, path[:, k]) for k in range(path.shape[1])])
    seg_idx = np.clip(np.searchsorted(s, stations, side="right") - 1, 0, len(seg) - 1)
    tangent = seg[seg_idx, :2] / seg_len[seg_idx, None]
    return stations, samples, tangent


def group_sorted(keys, values):
    """*values* sorted by key, then by value, with where each key's run starts.

    Returns ``(unique_keys, start, count, sorted_values)``: the values of key
    ``unique_keys[g]`` are ``sorted_values[start[g]:start[g] + count[g]]``, ascending, so
    any order statistic of a group is one index. O(N log N): two argsorts.
    """
    # by value, then stably by key: the order of np.lexsort((values, keys)) up to ties of
    # equal values (which return the same arrays), a fifth faster
    keys, values = np.asarray(keys), np.asarray(values)
    by_value = np.argsort(values)
    order = by_value[np.argsort(keys[by_value], kind="stable")]
    keys_sorted = keys[order]
    start = np.flatnonzero(_run_starts(keys_sorted))
    count = np.diff(np.append(start, len(keys_sorted)))
    return keys_sorted[start], start, count, values[order]


def _run_starts(sorted_keys):
    """Where each run of equal values of *sorted_keys* (N,) starts: (N,) bool. O(N)
    (np.unique would sort the sorted keys again)."""
    first = np.empty(len(sorted_keys), dtype=bool)
    if len(first):
        first[0] = True
        np.not_equal(sorted_keys[1:], sorted_keys[:-1], out=first[1:])
    return first


def group_median(keys, values, upper=True):
    """Median of *values* per unique key, by one sort; O(N log N).

    Returns ``(unique_keys, medians)``. With *upper*, the upper middle value of even
    groups (a value that occurs); else the mean of the two middle values.
    """
    uniq, start, count, v = group_sorted(keys, values)
    hi = v[start + count // 2]
    if upper:
        return uniq, hi
    return uniq, 0.5 * (v[start + (count - 1) // 2] + hi)


def row_median(values, mask):
    """Median of each row of *values* (M, K >= 1) over its *mask* (M, K) entries; NaN
    where a row has none. O(M K log K): one sort, the masked-out entries as NaN sorting last (as
    np.nanmedian, whose masked arrays were a quarter of the tree-pit step's time)."""
    v = np.sort(np.where(mask, values, np.nan), axis=1)
    n = np.asarray(mask).sum(axis=1)
    rows = np.arange(len(v))
    return 0.5 * (v[rows, np.maximum(n - 1, 0) // 2] + v[rows, n // 2])


def reach_offsets(reach):
    """Half of the raster offsets (di, dj) up to *reach* cells (Euclidean), one of each
    pair +-(di, dj): every pair of cells that near is met once, as (i, j) and (i + di, j + dj)."""
    return [(di, dj) for di in range(0, reach + 1) for dj in range(-reach, reach + 1)
            if (di > 0 or dj > 0) and di * di + dj * dj <= reach * reach]


def grid_levels(zgrid, tolerance_m, mask=None, reach=1):
    """Connected parts of a raster whose neighbouring cells differ in height by at most
    *tolerance_m* (a flood fill that follows slopes but stops at a step).

    Parameters
    ----------
    zgrid : ndarray (H, W) float, nan where empty
    tolerance_m : float
    mask : ndarray (H, W) bool, optional
        Cells to label; default the finite cells of *zgrid*.
    reach : int
        Cells up to this many apart (Euclidean, in cells) are neighbours: 1 is the
        4-neighbourhood; more bridges gaps of empty cells between the scan lines of a
        sparse surface (two cells *reach* apart still differ by at most *tolerance_m*, so a
        step is not bridged and a slope is followed only up to tolerance / reach per cell).

    Returns
    -------
    labels : ndarray (H, W) int64, 0..n-1, -1 outside the mask
    n : int

    O(C reach^2) in the cells (scipy.sparse.csgraph connected components).
    """
    mask = np.isfinite(zgrid) if mask is None else mask
    flat = np.arange(zgrid.size).reshape(zgrid.shape)
    h, w = zgrid.shape
    rows, cols = [], []
    for di, dj in reach_offsets(reach):
        a = (slice(0, h - di), slice(max(-dj, 0), w - max(dj, 0)))
        b = (slice(di, h), slice(max(dj, 0), w - max(-dj, 0)))
        ok = mask[a] & mask[b] & (np.abs(zgrid[a] - zgrid[b]) <= tolerance_m)
        rows.append(flat[a][ok])
        cols.append(flat[b][ok])
    rows, cols = np.concatenate(rows), np.concatenate(cols)
    g = coo_matrix((np.ones(len(rows), dtype=np.int8), (rows, cols)), shape=(zgrid.size, zgrid.size))
    _, comp = connected_components(g, directed=False)
    labels = np.full(zgrid.size, -1, dtype=np.int64)
    ids, inv = np.unique(comp[mask.ravel()], return_inverse=True)
    labels[mask.ravel()] = inv
    return labels.reshape(zgrid.shape), len(ids)


def floor_points(xyz, cell_m=0.025, max_spread_m=0.02):
    """Points on a floor, not a face: their neighbourhood spans at most *max_spread_m* in z.

    The neighbourhood is the 3 x 3 cells of *cell_m* around the point's cell. On a riser, a
    curb's face or a wall the points within a few centimetres in plan span the face's
    height; on a tread or a pavement they span the noise. Only occupied cells are stored
    (a sorted key array), so memory grows with the points, not with the extent.

    Parameters
    ----------
    xyz : ndarray (N, 3)
    cell_m : float
    max_spread_m : float

    Returns
    -------
    ndarray (N,) bool

    O(N log N) (one sort, eight binary searches).
    """
    if xyz.ndim != 2 or xyz.shape[1] != 3:
        raise ValueError(f"xyz must have shape (N, 3), got {xyz.shape}")
    if len(xyz) == 0:
        return np.zeros(0, bool)
    ij = np.floor((xyz[:, :2] - xyz[:, :2].min(axis=0)) / cell_m).astype(np.int64) + 1
    width = int(ij[:, 1].max()) + 2
    key = ij[:, 0] * width + ij[:, 1]
    # only each cell's lowest and highest z are needed: one sort by key and two segment
    # reductions (a third of the time of group_sorted's sort by key and z)
    order = np.argsort(key, kind="stable")
    key_sorted = key[order]
    first = _run_starts(key_sorted)
    start = np.flatnonzero(first)
    cells = key_sorted[start]
    zs = xyz[order, 2]
    lo_cell, hi_cell = np.minimum.reduceat(zs, start), np.maximum.reduceat(zs, start)
    cell_of_point = np.empty(len(key), dtype=np.int64)
    cell_of_point[order] = np.cumsum(first) - 1
    lo, hi = lo_cell.copy(), hi_cell.copy()
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            if di == 0 and dj == 0:
                continue
            other = cells + di * width + dj
            at = np.minimum(np.searchsorted(cells, other), len(cells) - 1)
            found = cells[at] == other
            lo[found] = np.minimum(lo[found], lo_cell[at[found]])
            hi[found] = np.maximum(hi[found], hi_cell[at[found]])
    return (hi - lo)[cell_of_point] <= max_spread_m


def spatial_order(xy, cell_m=1.0):
    """Permutation that sorts points along a Z-order (Morton) curve of *cell_m* cells.

    Points near each other in the plane end up near each other in memory, so the
    neighbour gathers of every later step (``xyz[index]``) read few cache lines. O(N log N).

    Parameters
    ----------
    xy : ndarray (N, 2)

    Returns
    -------
    order : ndarray (N,) int64
    """
    xy = np.asarray(xy, dtype=np.float64)
    if len(xy) == 0:
        return np.zeros(0, dtype=np.int64)
    cells = np.floor((xy - xy.min(axis=0)) / cell_m)
    cells = np.clip(cells, 0, 2 ** 31 - 1).astype(np.uint64)

    def spread(v):  # the bits of v (< 2^32) moved to the even bit positions
        for shift, mask in ((16, 0x0000FFFF0000FFFF), (8, 0x00FF00FF00FF00FF), (4, 0x0F0F0F0F0F0F0F0F),
                            (2, 0x3333333333333333), (1, 0x5555555555555555)):
            v = (v | (v << np.uint64(shift))) & np.uint64(mask)
        return v

    code = spread(cells[:, 0]) | (spread(cells[:, 1]) << np.uint64(1))
    return np.argsort(code, kind="stable")


def near_points(xy, source, distance_m, cell_m=0.25):
    """Which points of *xy* lie within about *distance_m* of a *source* point (in 2-D).

    On a raster of *cell_m* cells: the cells holding a source point, dilated by a disc of
    *distance_m* (so the distance is met to a cell). O(N + cells).

    Parameters
    ----------
    xy : ndarray (N, 2) float64
    source : ndarray (N,) bool
    distance_m, cell_m : float

    Returns
    -------
    ndarray (N,) bool
    """
    if distance_m < 0 or cell_m <= 0:
        raise ValueError("distance_m must be >= 0 and cell_m positive")
    out = np.zeros(len(xy), bool)
    if not source.any():
        return out
    origin = xy.min(axis=0)
    ij = np.floor((xy - origin) / cell_m).astype(np.int64)
    shape = tuple(ij.max(axis=0) + 1)
    grid = np.zeros(shape, bool)
    grid[ij[source, 0], ij[source, 1]] = True
    r = int(np.ceil(distance_m / cell_m))
    di, dj = np.mgrid[-r:r + 1, -r:r + 1]
    grid = ndimage.binary_dilation(grid, structure=di * di + dj * dj <= r * r)
    return grid[ij[:, 0], ij[:, 1]]
