"""Neighbourhoods and PCA normals (paper section 3.1.1).

One k-nearest-neighbour query (scipy cKDTree, both cores) serves the normals, the split
graph, the region adjacency and the fragment assignment.
"""
import dataclasses

import numpy as np
from scipy.spatial import cKDTree

__all__ = ["Neighbourhood", "knn", "pca_normals"]


@dataclasses.dataclass
class Neighbourhood:
    """k nearest neighbours of every point (the point itself excluded).

    Attributes
    ----------
    tree : scipy.spatial.cKDTree
    index : ndarray (N, k) int32
    distance : ndarray (N, k) float32, increasing along axis 1
    """

    tree: cKDTree
    index: np.ndarray
    distance: np.ndarray

    @property
    def k(self):
        return self.index.shape[1]


def knn(xyz, k, tree=None, chunk=100_000, progress=None, keep=None):
    """k nearest neighbours of every point of *xyz* (N, 3); O(N k log N).

    Parameters
    ----------
    xyz : ndarray (N, 3) float64, local coordinates
    k : int
    tree : cKDTree, optional
        A tree already built on *xyz*.
    chunk : int
        Points queried per call (bounds memory of the temporary float64 distances).
    progress : callable(float), optional
    keep : int, optional
        Store only the nearest *keep* of the *k* neighbours. With it, returns
        ``(Neighbourhood, residual)``: the PCA residual of each point from all *k*
        neighbours, computed chunk by chunk, so the (N, k) neighbour table never exists
        whole (Alg. 5's k = 100 variance then costs the memory of *keep* columns).
    """
    n = len(xyz)
    if n < 2:
        raise ValueError("need at least two points")
    k = int(min(k, n - 1))
    tree = tree if tree is not None else cKDTree(xyz, balanced_tree=False, compact_nodes=False)
    stored = k if keep is None else int(min(keep, k))
    index = np.empty((n, stored), dtype=np.int32)
    distance = np.empty((n, stored), dtype=np.float32)
    residual = np.empty(n, dtype=np.float32) if keep is not None else None
    for start in range(0, n, chunk):
        d, i = tree.query(xyz[start:start + chunk], k=k + 1, workers=-1)
        # the first neighbour is the point itself (or a duplicate at distance 0)
        index[start:start + chunk] = i[:, 1:stored + 1]
        distance[start:start + chunk] = d[:, 1:stored + 1]
        if keep is not None:
            rows = np.arange(start, min(start + chunk, n))
            residual[start:start + chunk] = pca_normals(xyz, i[:, 1:].astype(np.int32), rows=rows)[1]
        if progress:
            progress(min(1.0, (start + chunk) / n))
    nb = Neighbourhood(tree=tree, index=index, distance=distance)
    return nb if keep is None else (nb, residual)


def pca_normals(xyz, index, chunk=20_000, weights=None, rows=None):
    """PCA normal and residual of every point from its neighbours (Sec. 3.1.1).

    The normal is the eigenvector of the smallest eigenvalue of the neighbourhood's
    covariance; the residual ("normal variance" in the paper) is that eigenvalue over
    the sum of the three (0 for a perfect plane, 1/3 for an isotropic blob).

    The covariance is accumulated in float32 from offsets to the point itself (so the
    precision is that of the neighbourhood's size, not of the coordinates), six moments
    per point, in chunks of *chunk* points on all cores. O(N k).

    Parameters
    ----------
    xyz : ndarray (N, 3)
    index : ndarray (N, k) int
        Neighbours of each point; the point itself is added.
    weights : ndarray (N, k) bool or float, optional
        Which neighbours count (for a radius-limited neighbourhood inside the k nearest).
    rows : ndarray (M,) int, optional
        The points that the rows of *index* (M, k) belong to (default: all, M = N).

    Returns
    -------
    normals : ndarray (M, 3) float32, unit, oriented with n_z >= 0
    residual : ndarray (M,) float32
    """
    from ..parallel import map_chunks

    xyz = np.asarray(xyz)
    n = len(index)
    rows = np.arange(n) if rows is None else np.asarray(rows)
    # float32 relative to the cloud's centre: 0.1 mm at 1 km, and the offsets below are
    # taken between points metres apart, where float32 is exact to a micrometre
    x32 = (xyz - xyz.mean(axis=0)).astype(np.float32)
    normals = np.empty((n, 3), dtype=np.float32)
    residual = np.empty(n, dtype=np.float32)
    upper_i, upper_j = np.triu_indices(3)

    def work(sl):
        d = x32[index[sl]]                      # (c, k, 3) neighbours
        d -= x32[rows[sl]][:, None, :]          # offsets to the point (its own offset is 0)
        if weights is None:
            wsum = np.float32(index.shape[1] + 1)
            s1 = d.sum(axis=1) / wsum
            wd = d
        else:
            w = np.asarray(weights[sl], dtype=np.float32)
            wsum = (1.0 + w.sum(axis=1, dtype=np.float32))[:, None]
            wd = d * w[:, :, None]
            s1 = wd.sum(axis=1) / wsum
        cov = np.empty((len(d), 3, 3), dtype=np.float32)
        for i, j in zip(upper_i, upper_j):
            m = np.einsum("ck,ck->c", wd[:, :, i], d[:, :, j]) / np.squeeze(wsum)
            cov[:, i, j] = cov[:, j, i] = m - s1[:, i] * s1[:, j]
        evals, evecs = np.linalg.eigh(cov)      # ascending eigenvalues
        nrm = evecs[:, :, 0]
        nrm *= np.where(nrm[:, 2:3] < 0, -1.0, 1.0).astype(np.float32)
        normals[sl] = nrm
        total = evals.sum(axis=1)
        residual[sl] = np.where(total > 0, np.maximum(evals[:, 0], 0) / np.where(total > 0, total, 1.0), 0.0)

    map_chunks(work, n, chunk)
    return normals, residual
