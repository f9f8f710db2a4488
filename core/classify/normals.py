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


def knn(xyz, k, tree=None, chunk=500_000, progress=None):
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
    """
    n = len(xyz)
    if n < 2:
        raise ValueError("need at least two points")
    k = int(min(k, n - 1))
    tree = tree if tree is not None else cKDTree(xyz, balanced_tree=False, compact_nodes=False)
    index = np.empty((n, k), dtype=np.int32)
    distance = np.empty((n, k), dtype=np.float32)
    for start in range(0, n, chunk):
        d, i = tree.query(xyz[start:start + chunk], k=k + 1, workers=-1)
        # the first neighbour is the point itself (or a duplicate at distance 0)
        index[start:start + chunk] = i[:, 1:]
        distance[start:start + chunk] = d[:, 1:]
        if progress:
            progress(min(1.0, (start + chunk) / n))
    return Neighbourhood(tree=tree, index=index, distance=distance)


def pca_normals(xyz, index, chunk=200_000, weights=None):
    """PCA normal and residual of every point from its neighbours.

    The normal is the eigenvector of the smallest eigenvalue of the neighbourhood's
    covariance; the residual ("normal variance" in the paper) is that eigenvalue over
    the sum of the three (0 for a perfect plane, 1/3 for an isotropic blob).

    Parameters
    ----------
    xyz : ndarray (N, 3)
    index : ndarray (N, k) int
        Neighbours of each point; the point itself is added.
    weights : ndarray (N, k) bool or float, optional
        Which neighbours count (for a radius-limited neighbourhood inside the k nearest).

    Returns
    -------
    normals : ndarray (N, 3) float32, unit, oriented with n_z >= 0
    residual : ndarray (N,) float32
    """
    n = len(xyz)
    normals = np.empty((n, 3), dtype=np.float32)
    residual = np.empty(n, dtype=np.float32)
    for start in range(0, n, chunk):
        sl = slice(start, start + chunk)
        nb = np.concatenate([np.arange(start, min(start + chunk, n))[:, None], index[sl]], axis=1)
        pts = xyz[nb]                                   # (c, k+1, 3)
        if weights is None:
            centred = pts - pts.mean(axis=1, keepdims=True)
            cov = np.einsum("cki,ckj->cij", centred, centred) / nb.shape[1]
        else:
            w = np.concatenate([np.ones((len(nb), 1)), np.asarray(weights[sl], dtype=np.float64)], axis=1)
            wsum = w.sum(axis=1, keepdims=True)
            mean = np.einsum("ck,cki->ci", w, pts) / wsum
            centred = pts - mean[:, None, :]
            cov = np.einsum("ck,cki,ckj->cij", w, centred, centred) / wsum[:, :, None]
        evals, evecs = np.linalg.eigh(cov)              # ascending eigenvalues
        nrm = evecs[:, :, 0]
        nrm *= np.where(nrm[:, 2:3] < 0, -1.0, 1.0)
        normals[sl] = nrm
        total = evals.sum(axis=1)
        residual[sl] = np.where(total > 0, evals[:, 0] / np.where(total > 0, total, 1.0), 0.0)
    return normals, residual
