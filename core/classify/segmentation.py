"""Planar segmentation, split, adjacency and merge (Balado et al. 2018, Sec. 3.1.1-3.1.3).

The first steps of the pipeline of docs/method.md section 1.

Regions are integer labels per point, -1 for "in no region". Every step is vectorised;
the seeded collection loops over regions (not points), each pass O(remaining points).
"""
import dataclasses

import numpy as np
from scipy import sparse
from scipy.sparse import csgraph

from ..geometry import group_median
from ..parallel import map_chunks

__all__ = ["planar_segmentation", "split_regions", "region_adjacency", "region_planes",
           "contact_offsets", "merge_regions", "relabel", "connected_components_within"]


def relabel(labels, min_points=1):
    """Renumber labels 0..R-1 by decreasing size; labels of fewer than *min_points* -> -1.

    Parameters
    ----------
    labels : array_like (N,) int, -1 = in no region
    min_points : int

    Returns
    -------
    ndarray (N,) int32
    """
    labels = np.asarray(labels)
    out = np.full(labels.shape, -1, dtype=np.int32)
    valid = labels >= 0
    if not valid.any():
        return out
    lab = labels[valid]
    # sizes by bincount and a lookup table: O(N + max label), where np.unique would sort all
    # N labels (this runs after every step that makes regions)
    counts_all = np.bincount(lab)
    present = np.flatnonzero(counts_all)  # the labels in use, increasing (np.unique's order)
    counts = counts_all[present]
    order = np.argsort(-counts, kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    # ranks of kept labels are contiguous because sizes are sorted
    lut = np.full(len(counts_all), -1, dtype=np.int32)
    lut[present] = np.where(counts >= min_points, rank, -1)
    out[valid] = lut[lab]
    return out


def planar_segmentation(xyz, normals, residual, normal_threshold_rad=0.5, distance_m=0.2,
                        min_points=25, seed_max_residual=0.05, progress=None):
    """Seeded planar region collection (Sec. 3.1.1).

    Repeat: the unassigned point with the lowest residual is the seed; its region is every
    unassigned point (anywhere in the cloud) whose normal is within *normal_threshold_rad*
    of the seed's and whose distance to the seed's plane is below *distance_m*. A region
    of more than *min_points* points is kept; otherwise its points stay unassigned but are
    no longer seeds (so the loop ends). Complexity O(R N) for R seeds tried.

    Parameters
    ----------
    xyz : ndarray (N, 3)
    normals : ndarray (N, 3), unit
    residual : ndarray (N,)
    normal_threshold_rad, distance_m : float
    min_points : int
    seed_max_residual : float
        Points less planar than this are never seeds.
    progress : callable(float), optional

    Returns
    -------
    labels : ndarray (N,) int32, -1 for unassigned
    """
    n = len(xyz)
    labels = np.full(n, -1, dtype=np.int32)
    cos_t = np.float32(np.cos(normal_threshold_rad))
    seedable = residual < seed_max_residual
    seed_order = np.argsort(residual, kind="stable")
    seed_order = seed_order[seedable[seed_order]]
    is_seed_candidate = np.zeros(n, dtype=bool)
    is_seed_candidate[seed_order] = True
    # the pool of unassigned points as (3, P) float32 matrices of normals and positions:
    # two matrix-vector products per seed. Positions are relative to the cloud's centre
    # (float32: 0.1 mm at 1 km, far below distance_m). Assigned points get a zero normal,
    # which no seed accepts (hence cos_t > 0); the pool is copied without them only once a
    # quarter of it is dead (copying after every region was the loop's main cost).
    cos_t = max(cos_t, np.float32(1e-6))
    centre = xyz.mean(axis=0)
    pool = np.arange(n)
    nrm = np.ascontiguousarray(normals.T, dtype=np.float32)
    pos = np.ascontiguousarray((xyz - centre).T, dtype=np.float32)
    dead = 0
    cursor = tries = region = 0
    n_candidates = len(seed_order)
    while cursor < n_candidates:
        # the next seed still unassigned, looked up a window at a time (most candidates
        # were taken by earlier regions: no Python step per point)
        window = seed_order[cursor:cursor + 4096]
        alive = is_seed_candidate[window]
        if not alive.any():
            cursor += len(window)
            continue
        first = int(np.argmax(alive))
        seed = window[first]
        cursor += first + 1
        tries += 1
        ns = np.asarray(normals[seed], dtype=np.float32)
        # Sec. 3.1.1: R_i = {P : N_s ~ N_j and |R_s perp P_j| < d}
        ok = np.abs(ns @ nrm) >= cos_t
        dist = ns @ pos
        dist -= np.float32((xyz[seed] - centre) @ ns)
        np.abs(dist, out=dist)
        ok &= dist < distance_m
        members = pool[ok]
        is_seed_candidate[members] = False
        is_seed_candidate[seed] = False
        if len(members) > min_points:
            labels[members] = region
            region += 1
            nrm[:, ok] = 0.0
            dead += len(members)
            if dead > len(pool) // 4:
                keep = nrm.any(axis=0)
                pool, nrm, pos, dead = pool[keep], nrm[:, keep], pos[:, keep], 0
        if progress and tries % 32 == 0:
            progress(cursor / n_candidates)
    return labels


@dataclasses.dataclass
class _Graph:
    """The graph "same label and closer than the radius" of :func:`connected_components_within`.

    Its nodes are every point, or only the labelled ones when they are fewer than half (a
    curb band, trunk candidates, a wall's cut columns), which saves gathering the
    neighbours of points that have no edges.

    Attributes
    ----------
    labels : ndarray (N,) int
    index, distance : ndarray (N, k)
        Neighbour graph.
    r : ndarray () or (N,) float32
        Edge length limit.
    valid : ndarray (N,) bool
        Labelled points.
    few : bool
        The nodes are the labelled points only.
    nodes : ndarray (M,) int64 or None
        The points that are nodes (None: all, M = N).
    node_of : ndarray (N,) int64 or None
        The node of each point, -1 for none (None: the point's own index).
    """

    labels: np.ndarray
    index: np.ndarray
    distance: np.ndarray
    r: np.ndarray
    valid: np.ndarray
    few: bool
    nodes: np.ndarray = None
    node_of: np.ndarray = None

    @property
    def m(self):
        """Number of nodes."""
        return len(self.nodes) if self.few else len(self.labels)

    def kept(self, sl, cols):
        """The neighbours in columns *cols* of a chunk *sl* of nodes that an edge joins to it.

        Returns
        -------
        keep : ndarray (c, k') bool
        nbr : ndarray (c, k') int, the neighbours' nodes
        """
        own = self.nodes[sl] if self.few else sl
        nbr = self.index[own, cols]
        r = self.r
        limit = np.maximum(r[own][:, None], r[nbr]) if r.ndim else r
        keep = ((self.distance[own, cols] < limit) & (self.labels[nbr] == self.labels[own][:, None])
                & self.valid[own][:, None])
        return keep, (self.node_of[nbr] if self.few else nbr)


def _first_components(graph, k1):
    """Components of the edges to the *k1* nearest neighbours (the first pass).

    Parameters
    ----------
    graph : _Graph
    k1 : int

    Returns
    -------
    n_first : int
    sub : ndarray (M,) int32, component of each node, numbered by their lowest node
    """
    m = graph.m

    def edges(sl):
        # row-major: already the CSR layout, so no (row, col) list is built and nothing sorted
        keep, nbr = graph.kept(sl, slice(0, k1))
        return keep.sum(axis=1), nbr[keep]

    parts = map_chunks(edges, m, 100_000)
    indptr = np.zeros(m + 1, dtype=np.int64)
    np.cumsum(np.concatenate([p[0] for p in parts]), out=indptr[1:])
    cols = np.concatenate([p[1] for p in parts]).astype(np.int32, copy=False)
    del parts  # (the chunks' copies of the columns)
    if indptr[-1] < np.iinfo(np.int32).max:
        indptr = indptr.astype(np.int32)
    csr = sparse.csr_matrix((np.ones(len(cols), dtype=np.int8), cols, indptr), shape=(m, m))
    return csgraph.connected_components(csr, directed=False)


def _join_far_links(graph, k1, n_first, sub):
    """The first pass's components joined by the edges to the farther neighbours.

    Parameters
    ----------
    graph : _Graph
    k1 : int
    n_first : int
    sub : ndarray (M,) int32
        First-pass component of each node.

    Returns
    -------
    ndarray (M,) int32, component of each node
    """
    def links(sl):
        # the farther neighbours' edges that join two first-pass components
        keep, nbr = graph.kept(sl, slice(k1, None))
        a = np.broadcast_to(sub[sl][:, None], keep.shape)
        b = sub[np.where(keep, nbr, 0)]
        keep &= a != b
        return a[keep], b[keep]

    parts = map_chunks(links, graph.m, 100_000)
    a = np.concatenate([p[0] for p in parts])
    b = np.concatenate([p[1] for p in parts])
    del parts
    if len(a):
        key = np.unique(np.minimum(a, b).astype(np.int64) * n_first + np.maximum(a, b))
        joins = sparse.csr_matrix((np.ones(len(key), dtype=np.int8), (key // n_first, key % n_first)),
                                  shape=(n_first, n_first))
        # first-pass components are numbered by their lowest node, so numbering their
        # unions by the lowest component numbers them by the lowest node too
        sub = csgraph.connected_components(joins, directed=False)[1][sub]
    return sub


def connected_components_within(labels, index, distance, radius, first_k=8):
    """Connected components of the graph "same label and closer than *radius*".

    The graph of Alg. 1 (split, Balado et al. 2018, Sec. 3.1.2), also used for other point
    sets (curb bands, trunks, ramps, cut columns).

    Parameters
    ----------
    labels : ndarray (N,) int, -1 = excluded
    index, distance : ndarray (N, k) neighbour graph (see normals.knn)
    radius : float or ndarray (N,)
        Edge length limit, per point when an array (an edge is kept when shorter than
        the larger radius of its two ends).
    first_k : int
        The components are found in two passes: on the edges to the *first_k* nearest
        neighbours (:func:`_first_components`), then on the few links that the farther
        neighbours add between those components (:func:`_join_far_links`). The answer is
        that of the whole graph; the second pass only saves scipy's transpose of it
        (csc_tocsr, most of the split's time with 50 neighbours), which the small first
        graph and the contracted second one make cheap.

    Returns
    -------
    comp : ndarray (N,) int32, component id; -1 where labels is -1. Components are
        numbered as scipy numbers those of the whole graph: by their lowest point.

    Notes
    -----
    O(N k) for the edges, plus the sort of the links between first-pass components.
    """
    labels = np.asarray(labels)
    n = len(labels)
    valid = labels >= 0
    few = valid.sum() < n // 2
    graph = _Graph(labels, index, distance, np.asarray(radius, dtype=np.float32), valid, few)
    comp = np.full(n, -1, dtype=np.int32)
    if few:
        graph.nodes = np.flatnonzero(valid)
        if not len(graph.nodes):
            return comp
        graph.node_of = np.full(n, -1, dtype=np.int64)
        graph.node_of[graph.nodes] = np.arange(len(graph.nodes))
    elif n == 0:
        return comp
    k1 = int(min(max(first_k, 1), index.shape[1]))
    n_first, sub = _first_components(graph, k1)
    if index.shape[1] > k1:
        sub = _join_far_links(graph, k1, n_first, sub)
    if not few:
        comp[:] = sub
        comp[~valid] = -1
        return comp
    # numbered as on the graph of every point, where each unlabelled point is a component
    # of its own (scipy numbers components by their lowest node): component c starts at
    # node p_c, point nodes[p_c], and the nodes[p_c] - p_c unlabelled points before it are
    # as many components numbered before it
    nodes = graph.nodes
    _, first = np.unique(sub, return_index=True)
    comp[nodes] = sub + (nodes[first] - first)[sub]
    return comp


def split_regions(labels, index, distance, radius_m, min_points):
    """Split (Alg. 1): connected components inside each region; keep those > min_points.

    Components are found on the k-nearest-neighbour graph limited to edges shorter than
    *radius_m* (a scalar, or one radius per point when adapting to density).
    Balado et al. 2018, Sec. 3.1.2.

    Parameters
    ----------
    labels : ndarray (N,) int, -1 = in no region
    index, distance : ndarray (N, k)
        Neighbour graph (normals.knn).
    radius_m : float or ndarray (N,)
    min_points : int

    Returns
    -------
    ndarray (N,) int32, the new regions by decreasing size
    """
    comp = connected_components_within(labels, index, distance, radius_m)
    return relabel(comp, min_points=min_points + 1)


def _cross_links(labels, index, distance, max_distance_m):
    """Neighbour links shorter than *max_distance_m* between two different regions.

    Found in chunks on all cores without building the full (N k) edge list.

    Parameters
    ----------
    labels : ndarray (N,) int
    index, distance : ndarray (N, k)
    max_distance_m : float

    Returns
    -------
    rows, cols : ndarray (L,) int32
        The two points of each link.
    a, b : ndarray (L,)
        Their regions.
    """
    def links(sl):
        # the links of a chunk of points
        nbr = index[sl]
        a = labels[sl][:, None]
        b = labels[nbr]
        ok = (a >= 0) & (b >= 0) & (a != b) & (distance[sl] < max_distance_m)
        r, c = np.nonzero(ok)
        return (r + sl.start).astype(np.int32), nbr[r, c].astype(np.int32), np.broadcast_to(a, ok.shape)[r, c], b[r, c]

    parts = map_chunks(links, len(labels), 100_000)
    return tuple(np.concatenate([p[i] for p in parts]) for i in range(4))


def region_adjacency(labels, index, distance, max_distance_m, min_links=1):
    """Adjacent regions (Alg. 3, Sec. 3.1.3): pairs linked by a k-nearest-neighbour edge.

    Parameters
    ----------
    labels : ndarray (N,) int, -1 = in no region
    index, distance : ndarray (N, k)
    max_distance_m : float
        Longest link (m).
    min_links : int
        Fewest links of an adjacent pair.

    Returns
    -------
    pairs : ndarray (E, 2) int32, i < j
    links : ndarray (E,) int, number of point links between the two regions
    """
    _, _, a, b = _cross_links(labels, index, distance, max_distance_m)
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    if len(lo) == 0:
        return np.zeros((0, 2), dtype=np.int32), np.zeros(0, dtype=np.int64)
    key = lo.astype(np.int64) * (int(labels.max()) + 1) + hi
    uniq, counts = np.unique(key, return_counts=True)
    m = int(labels.max()) + 1
    pairs = np.column_stack([uniq // m, uniq % m]).astype(np.int32)
    keep = counts >= min_links
    return pairs[keep], counts[keep]


def region_planes(xyz, labels, n_regions=None):
    """Least-squares plane of every region from per-region moments (bincount).

    Parameters
    ----------
    xyz : ndarray (N, 3)
    labels : ndarray (N,) int, -1 = in no region
    n_regions : int, optional
        R (default: the largest label + 1).

    Returns
    -------
    centroid : ndarray (R, 3)
    normal : ndarray (R, 3), unit, n_z >= 0
    eigenvalues : ndarray (R, 3), ascending
    count : ndarray (R,)
    """
    valid = labels >= 0
    lab = labels[valid]
    pts = xyz[valid]
    r = int(n_regions if n_regions is not None else (lab.max() + 1 if len(lab) else 0))
    count = np.bincount(lab, minlength=r).astype(np.float64)
    safe = np.maximum(count, 1)
    centroid = np.column_stack([np.bincount(lab, pts[:, i], minlength=r) for i in range(3)]) / safe[:, None]
    d = pts - centroid[lab]
    cov = np.empty((r, 3, 3))
    for i in range(3):
        for j in range(i, 3):
            cov[:, i, j] = cov[:, j, i] = np.bincount(lab, d[:, i] * d[:, j], minlength=r) / safe
    evals, evecs = np.linalg.eigh(cov)
    normal = evecs[:, :, 0]
    normal *= np.where(normal[:, 2:3] < 0, -1.0, 1.0)
    return centroid, normal, evals, count


def contact_offsets(xyz, labels, index, distance, max_distance_m, centroid, normal, normal_threshold_rad=None):
    """Median distance, at their contact, of each adjacent region's points to the other's plane.

    For every k-nearest-neighbour link from a point of region A to a point of region B,
    the distance of the B point to A's plane (and vice versa); the median per pair.
    Two pieces of one surface give ~0; two treads a riser apart give the riser height.

    With *normal_threshold_rad*, only the pairs whose normals are within that angle (the
    pairs :func:`merge_regions` may merge): a wall and the ground beside it are
    adjacent, but their offset is never asked for. O(L log L) for L links.

    Parameters
    ----------
    xyz : ndarray (N, 3)
    labels : ndarray (N,) int
    index, distance : ndarray (N, k)
    max_distance_m : float
    centroid, normal : ndarray (R, 3)
        The regions' planes (:func:`region_planes`).
    normal_threshold_rad : float, optional

    Returns
    -------
    pairs : ndarray (E, 2) int32
    offsets : ndarray (E,) float64
    """
    _, cols, a, b = _cross_links(labels, index, distance, max_distance_m)
    if normal_threshold_rad is not None and len(a):
        # merge_regions' own test, link by link: a pair keeps all of its links or none
        similar = _normals_within(normal[a], normal[b], normal_threshold_rad)
        cols, a, b = cols[similar], a[similar], b[similar]
    if len(a) == 0:
        return np.zeros((0, 2), dtype=np.int32), np.zeros(0)
    off = np.abs(np.einsum("ij,ij->i", xyz[cols] - centroid[a], normal[a]))
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    m = int(labels.max()) + 1
    uniq, med = group_median(lo.astype(np.int64) * m + hi, off)
    return np.column_stack([uniq // m, uniq % m]).astype(np.int32), med


def _normals_within(normal_a, normal_b, threshold_rad):
    """Whether the unit normals of each row are within *threshold_rad* (either orientation).

    The merge's test, shared with contact_offsets' filter. O(M).

    Parameters
    ----------
    normal_a, normal_b : ndarray (M, 3)
    threshold_rad : float

    Returns
    -------
    ndarray (M,) bool
    """
    return np.abs(np.einsum("ij,ij->i", normal_a, normal_b)) >= np.cos(threshold_rad)


def merge_regions(labels, pairs, normals, normal_threshold_rad, offsets=None, max_offset_m=None):
    """Merge (Alg. 2, Sec. 3.1.3): components of "adjacent and normals within the threshold".

    With *offsets* (see :func:`contact_offsets`) two regions must also meet in one plane
    (offset below *max_offset_m*): parallel surfaces a step apart, such as two treads or a
    tread and the sidewalk, are adjacent with similar normals but are not one surface.

    Parameters
    ----------
    labels : ndarray (N,) int, -1 = in no region
    pairs : ndarray (E, 2)
        Adjacent regions (:func:`region_adjacency`).
    normals : ndarray (R, 3)
        Region normals.
    normal_threshold_rad : float
    offsets : ndarray (E,), optional
    max_offset_m : float, optional

    Returns
    -------
    ndarray (N,) int32, the merged regions by decreasing size
    """
    r = int(labels.max()) + 1 if (labels >= 0).any() else 0
    if r == 0:
        return labels.copy()
    if len(pairs):
        ok = _normals_within(normals[pairs[:, 0]], normals[pairs[:, 1]], normal_threshold_rad)
        if offsets is not None and max_offset_m is not None:
            ok &= offsets < max_offset_m
        e = pairs[ok]
    else:
        e = np.zeros((0, 2), dtype=np.int32)
    graph = sparse.coo_matrix((np.ones(len(e), dtype=np.int8), (e[:, 0], e[:, 1])), shape=(r, r))
    _, comp = csgraph.connected_components(graph, directed=False)
    out = np.where(labels >= 0, comp[np.maximum(labels, 0)], -1)
    return relabel(out)
