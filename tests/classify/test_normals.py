"""Tests of core/classify/normals.py: k nearest neighbours (knn, also chunked with keep=), PCA normals
and residuals (pca_normals) and the closed-form 3x3 eigen solution (sym3_smallest_eigen)."""
import numpy as np

from urban_ground.core.classify import geometric
from urban_ground.core.classify.normals import knn, pca_normals, sym3_smallest_eigen


def test_pca_normals_and_residual_of_planes(grid, wall):
    flat = grid(0, 2, 0, 2, 0.05)
    vertical = wall(0, 2, 3.0, 0, 2, 0.05)
    xyz = np.concatenate([flat, vertical])
    nb = knn(xyz, 20)
    n, r = pca_normals(xyz, nb.index)
    inner = (flat[:, 0] > 0.2) & (flat[:, 0] < 1.8) & (flat[:, 1] > 0.2) & (flat[:, 1] < 1.8)
    assert np.all(n[: len(flat)][inner, 2] > 0.99)
    assert np.median(np.abs(n[len(flat):, 1])) > 0.99
    assert np.median(r[: len(flat)][inner]) < 0.005
    np.testing.assert_allclose(geometric.tilt_deg(np.array([[0, 0, 1], [1, 0, 0], [0, 1, 1]])), [0, 90, 45], atol=1e-9)


def test_closed_form_eigen_matches_lapack():
    """The closed-form 3x3 eigen solution agrees with LAPACK's on covariances of planes,
    lines, blobs and random point sets (eigenvalues to 1e-9 of their sum, the smallest
    one's eigenvector up to sign), and gives (0, 0, 1) for a multiple of the identity."""
    rng = np.random.default_rng(3)
    shapes = [(1.0, 0.7, 0.01), (1.0, 0.01, 0.01), (1.0, 1.0, 1.0), (1.0, 0.5, 0.3)]
    pts = np.concatenate([rng.normal(size=(500, 30, 3)) * np.array(s) for s in shapes])
    rot = np.linalg.qr(rng.normal(size=(len(pts), 3, 3)))[0]
    pts = np.einsum("ckj,cij->cki", pts, rot)
    pts -= pts.mean(axis=1, keepdims=True)
    cov = np.einsum("cki,ckj->cij", pts, pts) / pts.shape[1]
    evals, vec = sym3_smallest_eigen(cov)
    ref_vals, ref_vecs = np.linalg.eigh(cov)
    np.testing.assert_allclose(evals, ref_vals, atol=1e-9 * ref_vals.sum(axis=1).max())
    plane_like = ref_vals[:, 1] > 10 * ref_vals[:, 0]
    dots = np.abs(np.einsum("ci,ci->c", vec, ref_vecs[:, :, 0]))
    assert dots[plane_like].min() > 1 - 1e-6
    np.testing.assert_allclose(np.linalg.norm(vec, axis=1), 1.0)
    e, v = sym3_smallest_eigen(np.stack([2.0 * np.eye(3), np.zeros((3, 3))]))
    np.testing.assert_allclose(e, [[2, 2, 2], [0, 0, 0]], atol=1e-12)
    np.testing.assert_allclose(v, [[0, 0, 1], [0, 0, 1]])
    assert sym3_smallest_eigen(cov, vectors=False)[1] is None


def test_ground_variance_in_chunks_is_the_variance_of_the_whole_query(grid, wall):
    """Alg. 5's k-neighbour variance computed chunk by chunk (knn keep=) against the PCA of
    the full (N, k) neighbour table."""
    rng = np.random.default_rng(11)
    xyz = np.concatenate([grid(0, 3, 0, 3, 0.05, noise=0.004), wall(0, 3, 1.5, 0.0, 0.15, 0.03)])
    xyz += [3.0e5, 4.6e6, 40.0]  # map coordinates: the variance is taken about the centre
    xyz[:, :2] += rng.uniform(-0.01, 0.01, (len(xyz), 2))
    nb_small, variance = knn(xyz, 60, keep=8, chunk=700)
    full = knn(xyz, 60)
    np.testing.assert_array_equal(nb_small.index, full.index[:, :8])
    _, residual = pca_normals(xyz, full.index)
    np.testing.assert_allclose(variance, residual, rtol=1e-4, atol=1e-6)
    assert variance.max() > 10 * np.median(variance)  # the curb-like step stands out
