"""Neighbourhoods and PCA normals (Balado et al. 2018, Sec. 3.1.1; docs/method.md section 1).

One k-nearest-neighbour query (scipy cKDTree, both cores) serves the normals, the split
graph, the region adjacency and the fragment assignment.
"""
import dataclasses

import numpy as np
from scipy.spatial import cKDTree

from ..parallel import map_chunks, n_threads

__all__ = ["Neighbourhood", "knn", "pca_normals", "sym3_smallest_eigen"]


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
        """Neighbours per point (int)."""
        return self.index.shape[1]


def knn(xyz, k, tree=None, chunk=20_000, progress=None, keep=None):
    """k nearest neighbours of every point of *xyz* (N, 3); O(N k log N).

    Parameters
    ----------
    xyz : ndarray (N, 3) float64, local coordinates
    k : int
    tree : cKDTree, optional
        A tree already built on *xyz*.
    chunk : int
        Points queried per call. It bounds the memory of scipy's int64 and float64
        answers (8 MB each at k = 50, 16 MB at k = 100), small enough for glibc to reuse
        the freed block instead of mapping and faulting in fresh pages on every call
        (larger blocks cost system time in page faults, unless
        ``core.parallel.reused_heap`` is on, which also avoids it).
    progress : callable(float), optional
    keep : int, optional
        Store only the nearest *keep* of the *k* neighbours. With it, returns
        ``(Neighbourhood, residual)``: the PCA residual of each point from all *k*
        neighbours, computed chunk by chunk, so the (N, k) neighbour table never exists
        whole (Alg. 5's k = 100 variance then costs the memory of *keep* columns).

    Returns
    -------
    Neighbourhood
        Or ``(Neighbourhood, residual)`` with *keep*, residual ndarray (N,) float32.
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
    x32 = _centred_f32(xyz) if keep is not None else None
    threads = n_threads()
    for start in range(0, n, chunk):
        d, i = tree.query(xyz[start:start + chunk], k=k + 1, workers=-1)
        # the first neighbour is the point itself (or a duplicate at distance 0)
        index[start:start + chunk] = i[:, 1:stored + 1]
        distance[start:start + chunk] = d[:, 1:stored + 1]
        if keep is not None:
            rows = np.arange(start, min(start + chunk, n))
            # scipy's int64 indices as they are (a cast to int32 was a copy of the block),
            # in one piece per thread
            per_thread = -(-len(rows) // threads)
            residual[start:start + chunk] = _pca(x32, i[:, 1:], per_thread, None, rows, False)[1]
        if progress:
            progress(min(1.0, (start + chunk) / n))
    nb = Neighbourhood(tree=tree, index=index, distance=distance)
    return nb if keep is None else (nb, residual)


def pca_normals(xyz, index, chunk=20_000, weights=None, rows=None, vectors=True):
    """PCA normal and residual of every point from its neighbours (Sec. 3.1.1).

    The normal is the eigenvector of the smallest eigenvalue of the neighbourhood's
    covariance; the residual ("normal variance" in the paper) is that eigenvalue over
    the sum of the three (0 for a perfect plane, 1/3 for an isotropic blob).

    The covariance is accumulated in float32 from offsets to the point itself (so the
    precision is that of the neighbourhood's size, not of the coordinates), six moments
    per point, each coordinate gathered into its own contiguous (c, k) block, in chunks
    of *chunk* points on all cores; its eigen decomposition is the closed form of
    :func:`sym3_smallest_eigen` (a quarter of the time of LAPACK's batched ``eigh``).
    O(N k).

    Parameters
    ----------
    xyz : ndarray (N, 3)
    index : ndarray (N, k) int
        Neighbours of each point; the point itself is added.
    weights : ndarray (N, k) bool or float, optional
        Which neighbours count (for a radius-limited neighbourhood inside the k nearest).
    rows : ndarray (M,) int, optional
        The points that the rows of *index* (M, k) belong to (default: all, M = N).
    vectors : bool
        Compute the normals; without, only the residual (returns ``None`` for normals).

    Returns
    -------
    normals : ndarray (M, 3) float32, unit, oriented with n_z >= 0 (or None)
    residual : ndarray (M,) float32
    """
    return _pca(_centred_f32(xyz), index, chunk, weights, rows, vectors)


def _centred_f32(xyz):
    """Coordinates relative to the cloud's centre, in float32, one row per axis.

    0.1 mm at 1 km, and the PCA's offsets are taken between points metres apart, where
    float32 is exact to a micrometre. O(N): computed once per cloud, not once per chunk
    of queries.

    Parameters
    ----------
    xyz : array_like (N, 3)

    Returns
    -------
    ndarray (3, N) float32, C-contiguous
    """
    xyz = np.asarray(xyz)
    return np.ascontiguousarray((xyz - xyz.mean(axis=0)).astype(np.float32).T)


def _pca(x32, index, chunk, weights, rows, vectors):
    """:func:`pca_normals` on the coordinates of :func:`_centred_f32`.

    Parameters
    ----------
    x32 : ndarray (3, N) float32
    index : ndarray (M, k) int
    chunk : int
    weights : ndarray (M, k), optional
    rows : ndarray (M,) int, optional
    vectors : bool

    Returns
    -------
    normals : ndarray (M, 3) float32 or None
    residual : ndarray (M,) float32
    """
    n = len(index)
    rows = np.arange(n) if rows is None else np.asarray(rows)
    normals = np.empty((n, 3), dtype=np.float32) if vectors else None
    residual = np.empty(n, dtype=np.float32)
    upper_i, upper_j = np.triu_indices(3)

    def work(sl):
        # the covariance and its smallest eigenpair of a chunk of points, written in place
        nbr, own = index[sl], rows[sl]
        # offsets to the point, one contiguous (c, k) block per coordinate
        d = [x32[a][nbr] - x32[a][own][:, None] for a in range(3)]
        if weights is None:
            wsum = np.float32(index.shape[1] + 1)
            wd = d
        else:
            w = np.asarray(weights[sl], dtype=np.float32)
            wsum = 1.0 + w.sum(axis=1, dtype=np.float32)
            wd = [da * w for da in d]
        s1 = [wda.sum(axis=1) / wsum for wda in wd]
        cov = np.empty((len(own), 3, 3), dtype=np.float32)
        for i, j in zip(upper_i, upper_j):
            m = np.einsum("ck,ck->c", wd[i], d[j]) / wsum
            cov[:, i, j] = cov[:, j, i] = m - s1[i] * s1[j]
        evals, nrm = sym3_smallest_eigen(cov, vectors=vectors)
        if vectors:
            nrm *= np.where(nrm[:, 2:3] < 0, -1.0, 1.0)
            normals[sl] = nrm
        total = evals.sum(axis=1)
        residual[sl] = np.where(total > 0, np.maximum(evals[:, 0], 0) / np.where(total > 0, total, 1.0), 0.0)

    map_chunks(work, n, chunk)
    return normals, residual


def sym3_smallest_eigen(cov, vectors=True):
    """Eigenvalues of symmetric 3 x 3 matrices, and the eigenvector of the smallest.

    The closed form of the characteristic cubic (O. K. Smith, "Eigenvalues of a symmetric
    3 x 3 matrix", Comm. ACM 4(4), 1961), in float64; the eigenvector is the longest cross
    product of two rows of A - l_min I (exact when l_min is a simple eigenvalue; for a
    neighbourhood on a line or a blob, where the normal is undefined anyway, some unit
    vector orthogonal to the rows' span). O(c).

    Parameters
    ----------
    cov : ndarray (c, 3, 3), symmetric
    vectors : bool
        Also return the smallest eigenvalue's eigenvector.

    Returns
    -------
    evals : ndarray (c, 3) float64, ascending
    vec : ndarray (c, 3) float64, unit (``None`` without *vectors*); (0, 0, 1) where A is a
        multiple of the identity
    """
    a = np.asarray(cov, dtype=np.float64)
    a00, a11, a22 = a[:, 0, 0], a[:, 1, 1], a[:, 2, 2]
    a01, a02, a12 = a[:, 0, 1], a[:, 0, 2], a[:, 1, 2]
    q = (a00 + a11 + a22) / 3.0
    b00, b11, b22 = a00 - q, a11 - q, a22 - q
    p = np.sqrt((b00 * b00 + b11 * b11 + b22 * b22 + 2.0 * (a01 * a01 + a02 * a02 + a12 * a12)) / 6.0)
    det = b00 * (b11 * b22 - a12 * a12) - a01 * (a01 * b22 - a12 * a02) + a02 * (a01 * a12 - b11 * a02)
    r = np.clip(det / (2.0 * np.where(p > 0, p, 1.0) ** 3), -1.0, 1.0)
    phi = np.arccos(r) / 3.0
    l_max = q + 2.0 * p * np.cos(phi)
    l_min = q + 2.0 * p * np.cos(phi + 2.0 * np.pi / 3.0)
    evals = np.column_stack([l_min, 3.0 * q - l_max - l_min, l_max])
    if not vectors:
        return evals, None
    r0 = np.column_stack([a00 - l_min, a01, a02])
    r1 = np.column_stack([a01, a11 - l_min, a12])
    r2 = np.column_stack([a02, a12, a22 - l_min])
    cands = np.stack([np.cross(r0, r1), np.cross(r0, r2), np.cross(r1, r2)], axis=1)  # (c, 3, 3)
    norm2 = np.einsum("cki,cki->ck", cands, cands)
    best = norm2.argmax(axis=1)
    pick = np.arange(len(a))
    vec, length = cands[pick, best], np.sqrt(norm2[pick, best])
    ok = length > 0
    vec = np.where(ok[:, None], vec / np.where(ok, length, 1.0)[:, None], np.array([0.0, 0.0, 1.0]))
    return evals, vec
