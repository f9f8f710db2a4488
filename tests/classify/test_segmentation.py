"""Tests of core/classify/segmentation.py: planar region growing, split and merge of regions,
contact offsets, connected components within labels, relabel."""
import numpy as np
import pytest
from scipy import sparse
from scipy.sparse import csgraph

from urban_ground.core.classify import segmentation as seg
from urban_ground.core.classify.normals import knn, pca_normals
from urban_ground.core.classify.segmentation import relabel


def test_segmentation_split_and_merge(grid, wall):
    a = grid(0, 2, 0, 2, 0.05)                       # a floor
    b = grid(4, 6, 0, 2, 0.05)                       # the same plane, 2 m away: split separates it
    w = wall(0, 2, 2.0, 0.05, 1.5, 0.05)             # a wall
    xyz = np.concatenate([a, b, w])
    nb = knn(xyz, 20)
    n, r = pca_normals(xyz, nb.index)
    lab = seg.planar_segmentation(xyz, n, r, 0.5, 0.2, 25)
    floors = lab[: len(a) + len(b)]
    main = np.bincount(floors[floors >= 0]).argmax()
    assert np.mean(floors[: len(a)] == main) > 0.9 and np.mean(floors[len(a):] == main) > 0.9  # collected anywhere
    sp = seg.split_regions(lab, nb.index, nb.distance, 0.1, 25)
    la, lb, lw = (np.bincount(sp[: len(a)][sp[: len(a)] >= 0]).argmax(),
                  np.bincount(sp[len(a):len(a) + len(b)][sp[len(a):len(a) + len(b)] >= 0]).argmax(),
                  np.bincount(sp[-len(w):][sp[-len(w):] >= 0]).argmax())
    assert len({la, lb, lw}) == 3
    # merge: one floor cut in two labels merges back; two treads a riser apart do not
    floor = grid(0, 4, 0, 1, 0.05)
    upper = grid(0, 4, 1.0, 1.3, 0.05, z=lambda x, y: 0 * x + 0.16)
    xyz = np.concatenate([floor, upper])
    labels = np.concatenate([np.where(floor[:, 0] < 2, 0, 1), np.full(len(upper), 2)]).astype(np.int32)
    nb = knn(xyz, 30)
    cen, nrm, _, _ = seg.region_planes(xyz, labels)
    pairs, offsets = seg.contact_offsets(xyz, labels, nb.index, nb.distance, 0.3, cen, nrm)
    merged = seg.merge_regions(labels, pairs, nrm, 0.2, offsets, 0.05)
    assert merged[0] == merged[len(floor) - 1]
    assert merged[0] != merged[-1]
    unguarded = seg.merge_regions(labels, pairs, nrm, 0.2)  # the paper's merge alone joins them
    assert unguarded[0] == unguarded[-1]


def test_contact_offsets_of_pairs_that_may_merge_only_are_the_same_offsets(grid, wall):
    """With the merge's normal threshold, contact_offsets leaves out the pairs whose normals
    differ (a wall on a floor), keeps every other pair's median as it was, and the merge
    comes out the same."""
    floor = grid(0, 4, 0, 1, 0.05)
    upper = grid(0, 4, 1.0, 1.3, 0.05, z=lambda x, y: 0 * x + 0.16)
    back = wall(0, 4, 1.3, 0.16, 1.5, 0.05)
    xyz = np.concatenate([floor, upper, back])
    labels = np.concatenate([np.where(floor[:, 0] < 2, 0, 1), np.full(len(upper), 2),
                             np.where(back[:, 0] < 1.5, 3, 4)]).astype(np.int32)
    nb = knn(xyz, 30)
    cen, nrm, _, _ = seg.region_planes(xyz, labels)
    pairs, offsets = seg.contact_offsets(xyz, labels, nb.index, nb.distance, 0.3, cen, nrm)
    some, some_offsets = seg.contact_offsets(xyz, labels, nb.index, nb.distance, 0.3, cen, nrm, 0.2)
    similar = np.abs(np.einsum("ij,ij->i", nrm[pairs[:, 0]], nrm[pairs[:, 1]])) >= np.cos(0.2)
    assert (~similar).any() and similar.sum() >= 2  # the wall meets the upper tread; 0-1 and 3-4 are one plane
    np.testing.assert_array_equal(some, pairs[similar])
    np.testing.assert_array_equal(some_offsets, offsets[similar])
    np.testing.assert_array_equal(seg.merge_regions(labels, some, nrm, 0.2, some_offsets, 0.05),
                                  seg.merge_regions(labels, pairs, nrm, 0.2, offsets, 0.05))


@pytest.mark.parametrize("first_k", [3, 12])
@pytest.mark.parametrize("share", [0.02, 0.3, 0.9])
def test_components_within_few_or_many_labelled_points_are_the_whole_graphs(share, first_k):
    """connected_components_within works on the labelled points only when they are few,
    and in two passes (the first_k nearest, then the links the others add): same
    components, same numbering as scipy's on the whole graph."""
    rng = np.random.default_rng(int(share * 100))
    xyz = rng.uniform(0, 4, (6000, 3)) * [1, 1, 0.05]
    nb = knn(xyz, 12)
    labels = np.where(rng.random(len(xyz)) < share, rng.integers(0, 3, len(xyz)), -1)
    radius = rng.uniform(0.03, 0.12, len(xyz)).astype(np.float32)
    limit = np.maximum(radius[:, None], radius[nb.index])
    keep = (nb.distance < limit) & (labels[nb.index] == labels[:, None]) & (labels >= 0)[:, None]
    rows = np.repeat(np.arange(len(xyz)), keep.sum(axis=1))
    graph = sparse.csr_matrix((np.ones(len(rows)), (rows, nb.index[keep])), shape=(len(xyz), len(xyz)))
    expected = csgraph.connected_components(graph, directed=False)[1]
    expected[labels < 0] = -1
    comp = seg.connected_components_within(labels, nb.index, nb.distance, radius, first_k=first_k)
    assert len(np.unique(comp[comp >= 0])) > 10
    if first_k < nb.k and share > 0.1:  # the second pass had links to add: the first alone is not the answer
        alone = seg.connected_components_within(labels, nb.index[:, :first_k], nb.distance[:, :first_k], radius)
        assert len(np.unique(alone[alone >= 0])) > len(np.unique(comp[comp >= 0]))
    np.testing.assert_array_equal(comp, expected)


def test_relabel_numbers_regions_by_decreasing_size_and_drops_small_ones():
    """Labels 0..R-1 by decreasing size, ties in the order of the old labels, regions under
    min_points and the excluded points -1; any label values (gaps, large ids)."""
    labels = np.array([7, 7, 3, -1, 900, 900, 900, 3, 12, 7, 5, 5])
    # sizes: 7 -> 3, 900 -> 3, 3 -> 2, 5 -> 2, 12 -> 1
    np.testing.assert_array_equal(relabel(labels), [0, 0, 2, -1, 1, 1, 1, 2, 4, 0, 3, 3])
    np.testing.assert_array_equal(relabel(labels, min_points=2), [0, 0, 2, -1, 1, 1, 1, 2, -1, 0, 3, 3])
    np.testing.assert_array_equal(relabel(labels, min_points=4), np.full(12, -1))
    assert relabel(np.full(4, -1)).tolist() == [-1] * 4
    rng = np.random.default_rng(0)
    big = rng.integers(-1, 5000, 20000)
    out = relabel(big, min_points=3)
    assert out.dtype == np.int32
    sizes = np.bincount(out[out >= 0])
    assert (np.diff(sizes) <= 0).all() and sizes.min() >= 3
    # the same partition of the points that stay
    kept = out >= 0
    pairs = np.unique(np.column_stack([big[kept], out[kept]]), axis=0)
    assert len(np.unique(pairs[:, 0])) == len(pairs) == len(np.unique(pairs[:, 1]))
