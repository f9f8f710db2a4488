"""Small geometric helpers shared by the generator and the classifier."""
import numpy as np

__all__ = ["resample_polyline"]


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
