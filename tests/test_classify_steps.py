"""Each step of the classifier on small constructed clouds with a known answer."""
import os

import numpy as np
import pytest

from urban_ground.core import InputError
from urban_ground.core import classes as C
from urban_ground.core.classify import curbs, geometric, refine, segmentation as seg, topology
from urban_ground.core.classify.normals import knn, pca_normals, sym3_smallest_eigen
from urban_ground.core.classify.params import ClassifierParams, load_params

RNG = np.random.default_rng(42)


def grid(x0, x1, y0, y1, step, z=lambda x, y: 0 * x, noise=0.002):
    x, y = np.meshgrid(np.arange(x0, x1, step), np.arange(y0, y1, step), indexing="ij")
    x, y = x.ravel(), y.ravel()
    return np.column_stack([x, y, z(x, y) + RNG.normal(0, noise, len(x))])


def wall(x0, x1, y, z0, z1, step, noise=0.002):
    x, z = np.meshgrid(np.arange(x0, x1, step), np.arange(z0, z1, step), indexing="ij")
    x, z = x.ravel(), z.ravel()
    return np.column_stack([x, y + RNG.normal(0, noise, len(x)), z])


def test_defaults_are_the_papers_table_4():
    p = ClassifierParams()
    assert (p.k_normals, p.segment_normal_threshold_rad, p.segment_distance_m, p.min_region_points) == (50, 0.5, 0.2, 25)
    assert (p.split_radius_m, p.merge_normal_threshold_rad, p.coplanar_min_points, p.k_variance) == (0.1, 0.2, 100, 100)
    assert (p.variance_threshold, p.coplanar_height_step_m, p.passage_width_m) == (0.0005, 0.25, 1.2)


def test_config_files(tmp_path):
    (tmp_path / "a.toml").write_text("[segmentation]\nk_normals = 30\n[topology]\ntopology = false\n")
    p = load_params(tmp_path / "a.toml")
    assert p.k_normals == 30 and p.topology is False
    (tmp_path / "b.json").write_text('{"k_normal": 30}')
    with pytest.raises(InputError, match="unknown parameter.*k_normal"):
        load_params(tmp_path / "b.json")
    (tmp_path / "c.json").write_text('{"segment_distance_m": -1}')
    with pytest.raises(InputError, match="segment_distance_m = -1.0 is out of range"):
        load_params(tmp_path / "c.json")
    (tmp_path / "d.json").write_text('{"k_normals": 2.5}')
    with pytest.raises(InputError, match="wrong type"):
        load_params(tmp_path / "d.json")
    (tmp_path / "e.json").write_text('{not json')
    with pytest.raises(InputError, match="cannot be parsed"):
        load_params(tmp_path / "e.json")


def test_pca_normals_and_residual_of_planes():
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


def test_segmentation_split_and_merge():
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
    la, lb, lw = np.bincount(sp[: len(a)][sp[: len(a)] >= 0]).argmax(), np.bincount(sp[len(a):len(a) + len(b)][sp[len(a):len(a) + len(b)] >= 0]).argmax(), np.bincount(sp[-len(w):][sp[-len(w):] >= 0]).argmax()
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


def test_contact_offsets_of_pairs_that_may_merge_only_are_the_same_offsets():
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


def test_coplanar_refinement_cuts_a_riser_out_of_a_wall():
    left = wall(0, 2, 0.0, 0, 3, 0.04)
    right = wall(3, 5, 0.0, 0, 3, 0.04)
    riser = wall(2, 3, 0.0, 0, 0.16, 0.02)          # bottom riser in the wall's plane
    xyz = np.concatenate([left, right, riser])
    labels = np.zeros(len(xyz), dtype=np.int32)    # merged into one vertical region
    nb = knn(xyz, 20)
    normals_r = np.array([[0.0, 1.0, 0.0]])
    out = refine.coplanar_refinement(xyz, labels, normals_r, np.array([True]), nb.index, nb.distance,
                                     0.25, 0.1, 50, 0.1)
    r_riser = out[-len(riser):]
    main = np.bincount(r_riser[r_riser >= 0]).argmax()
    assert main != out[0] and np.mean(r_riser == main) > 0.8  # the 0.1 m columns on the wall edges stay
    assert np.mean(out[: len(left)] == out[0]) > 0.98


@pytest.mark.parametrize("height", [0.10, 0.03])
def test_curb_profile_finds_the_curb(height):
    road = grid(0, 30, -3.5, 3.0, 0.05, z=lambda x, y: 0.01 * x - 0.02 * np.abs(y))
    # the road edge is 6 cm below the crown (2 % camber over 3 m); the curb rises from there
    side = grid(0, 30, 3.02, 6, 0.05, z=lambda x, y: 0.01 * x - 0.06 + height + 0.02 * (y - 3.0))
    xyz = np.concatenate([road, side])
    traj = np.array([[0.0, -1.5], [30.0, -1.5]])
    s, t = curbs.trajectory_frame(xyz[:, :2], traj)
    lines = curbs.find_curb_lines(s, t, xyz[:, 2], min_curb_height_m=0.02)
    offset = np.nanmedian(lines.offset[1])
    assert offset == pytest.approx(4.5, abs=0.06)   # the curb is 4.5 m left of the trajectory
    measured = np.nanmedian(lines.top_z[1] - lines.foot_z[1])
    assert measured == pytest.approx(height, abs=0.012)
    assert np.all(np.isnan(lines.offset[-1]))      # no curb on the right


@pytest.mark.parametrize("face_at", [4.47, 4.53])
def test_curb_faces_refined_to_the_centimetre(face_at):
    """The profiles place a face to a 5 cm bin; the face's own points put it to 1 cm."""
    road = grid(0, 30, -3.5, face_at - 0.01, 0.05, z=lambda x, y: 0.0 * x)
    side = grid(0, 30, face_at + 0.01, 7, 0.05, z=lambda x, y: 0.12 + 0.0 * x)
    face = wall(0, 30, face_at, 0.0, 0.12, 0.02)
    traj = np.array([[0.0, 0.0], [30.0, 0.0]])
    ground = np.concatenate([road, side])
    s, t = curbs.trajectory_frame(ground[:, :2], traj)
    lines = curbs.find_curb_lines(s, t, ground[:, 2])
    xyz = np.concatenate([ground, face])
    s_all, t_all = curbs.trajectory_frame(xyz[:, :2], traj)
    refined = curbs.refine_faces(lines, s_all, t_all, xyz[:, 2])
    found = lines.found[1]
    assert found.mean() > 0.9
    assert np.nanmax(np.abs(refined.offset[1][found] - face_at)) < 0.01
    assert np.nanmax(np.abs(lines.offset[1][found] - face_at)) > 0.015  # the profile alone was off
    assert refined.offset[1] is not lines.offset[1]  # the input lines are not changed


def test_curb_face_test_keeps_the_bevel_and_gives_the_edge_to_the_sidewalk():
    n_s = 10
    lines = curbs.CurbLines(s0=0.0, ds=1.0, offset={1: np.full(n_s, 4.0), -1: np.full(n_s, np.nan)},
                            foot_z={1: np.zeros(n_s), -1: np.full(n_s, np.nan)},
                            top_z={1: np.full(n_s, 0.12), -1: np.full(n_s, np.nan)},
                            found={1: np.ones(n_s, bool), -1: np.zeros(n_s, bool)})
    # on the face, on the bevel 1 cm behind it, on the pavement 3.5 cm behind it
    t = np.array([4.0, 4.01, 4.035])
    z = np.array([0.06, 0.11, 0.114])
    s = np.full(3, 5.0)
    cls = np.full(3, C.CURB, np.uint8)
    kept, _ = curbs.curb_face_test(s, t, z, cls, lines, 0.04, C.CURB, C.ROAD, C.SIDEWALK)
    assert list(kept) == [C.CURB] * 3  # the symmetric band alone keeps the pavement's edge
    out, moved = curbs.curb_face_test(s, t, z, cls, lines, 0.04, C.CURB, C.ROAD, C.SIDEWALK, bevel_m=0.025)
    assert list(out) == [C.CURB, C.CURB, C.SIDEWALK] and moved == 1


def test_curb_face_column_takes_the_foot_of_the_face():
    """The face's lowest points are at road height and the segmentation gives them to the
    road; on a refined face they are curb, and the road's row 2 cm in front of the face,
    which a curb region took, goes back to the road."""
    face_at = 4.5
    road = grid(0, 30, -3.52, face_at - 0.015, 0.05, z=lambda x, y: 0.0 * x, noise=0.003)
    side = grid(0, 30, face_at + 0.01, 7, 0.05, z=lambda x, y: 0.12 + 0.0 * x, noise=0.003)
    face = wall(0, 30, face_at, -0.005, 0.12, 0.01, noise=0.003)
    stray = road[(road[:, 1] > face_at - 0.03)]   # the road's row nearest the face, 2 cm in front
    traj = np.array([[0.0, 0.0], [30.0, 0.0]])
    xyz = np.concatenate([road, side, face])
    s, t = curbs.trajectory_frame(xyz[:, :2], traj)
    ground = np.arange(len(road) + len(side))
    lines = curbs.refine_faces(curbs.find_curb_lines(s[ground], t[ground], xyz[ground, 2]), s, t, xyz[:, 2])
    assert lines.refined[1].mean() > 0.9 and not lines.refined[-1].any()
    is_face = np.arange(len(xyz)) >= len(road) + len(side)
    foot = is_face & (xyz[:, 2] < 0.02)
    cls = np.where(is_face, C.CURB, C.SIDEWALK).astype(np.uint8)
    cls[:len(road)] = C.ROAD
    cls[foot] = C.ROAD                      # as the segmentation leaves them
    near_road = np.zeros(len(xyz), bool)
    near_road[:len(road)] = road[:, 1] > face_at - 0.03
    cls[near_road] = C.CURB                 # a curb region that took the road's last row
    assert len(stray) == near_road.sum() > 100
    kw = dict(bevel_m=0.025, column_from=(C.ROAD, C.OTHER, C.SIDEWALK), column_foot_front_m=0.005)
    out, moved = curbs.curb_face_test(s, t, xyz[:, 2], cls, lines, 0.04, C.CURB, C.ROAD, C.SIDEWALK,
                                      column_m=0.015, **kw)
    assert (out[foot] == C.CURB).mean() > 0.9
    assert (out[near_road] == C.ROAD).all()
    assert (out[:len(road)][~near_road[:len(road)]] == C.ROAD).all()
    # the pavement from the column on stays sidewalk (its first row, 1 cm behind, is the bevel)
    assert (out[len(road):len(road) + len(side)][side[:, 1] > face_at + 0.02] == C.SIDEWALK).all()
    # without the column (or on an unrefined line) the foot stays road
    plain, _ = curbs.curb_face_test(s, t, xyz[:, 2], cls, lines, 0.04, C.CURB, C.ROAD, C.SIDEWALK, bevel_m=0.025)
    assert (plain[foot] == C.ROAD).all() and (plain[near_road] == C.CURB).mean() > 0.3  # (rel >= 0 kept)
    unrefined = curbs.CurbLines(lines.s0, lines.ds, lines.offset, lines.foot_z, lines.top_z, lines.found)
    same, _ = curbs.curb_face_test(s, t, xyz[:, 2], cls, unrefined, 0.04, C.CURB, C.ROAD, C.SIDEWALK,
                                   column_m=0.015, **kw)
    assert (same[foot] == C.ROAD).all()


def test_width_test_tells_treads_from_sidewalks():
    strip = grid(0, 3, 0, 0.35, 0.03)
    square = grid(10, 13, 0, 3, 0.03)
    xyz = np.concatenate([strip, square])
    labels = np.concatenate([np.zeros(len(strip)), np.ones(len(square))]).astype(np.int32)
    narrow = geometric.narrow_regions(xyz, labels, [0, 1], passage_width_m=1.2, pixel_m=0.1)
    assert narrow == {0: True, 1: False}


def test_topology_library():
    prelim = np.array(["road", "sidewalk", "riser_or_curb", "tread", "riser_or_curb", "tread", "riser_or_curb",
                       "tread", "riser_or_curb", "sidewalk", "riser_or_curb"], dtype=object)
    pairs = np.array([[0, 2], [1, 2],            # 2: curb between road and sidewalk
                      [1, 4], [4, 3], [3, 6], [6, 5], [5, 10], [10, 9],  # sidewalk, 3 risers, 2 treads, a porch 9
                      [7, 8], [7, 0]])            # 7, 8: a lonely tread and riser
    final, report = topology.verify(prelim, pairs)
    assert final[2] == "curb"
    assert list(final[[3, 4, 5, 6]]) == ["tread", "riser", "tread", "riser"]
    assert final[7] == "other" and final[8] == "other"
    # the landing rule: a small level reached only by risers is a tread (porch, landing)
    assert final[9] == "sidewalk"  # not small enough without an area
    final, _ = topology.verify(prelim, pairs, area_m2=np.full(len(prelim), 3.0))
    assert final[9] == "tread"


def test_unconnected_ground_is_dropped():
    classes = np.array(["road", "sidewalk", "sidewalk", "tread"], dtype=object)
    pairs = np.array([[0, 1], [2, 3]])
    out = topology.drop_unconnected(classes, pairs)
    assert list(out) == ["road", "sidewalk", "other", "other"]


def _stair_cloud(rng, risers=(0.15, 0.15, 0.15), tread_m=0.30, width_m=1.6, slope=None, sides=False):
    """Sidewalk (64) with, from x = 2 m, either a stair of the given risers (treads 66,
    risers 67, top landing 64) or, with *slope*, a sloping bank (other) behind a 15 cm edging.
    Returns xyz, true class."""
    pts, cls = [], []

    def grid(x0, x1, y0, y1, step=0.04):
        x, y = np.meshgrid(np.arange(x0, x1, step), np.arange(y0, y1, step))
        return x.ravel() + rng.uniform(-0.01, 0.01, x.size), y.ravel() + rng.uniform(-0.01, 0.01, x.size)

    x, y = grid(-2.0, 2.0, -1.5, 3.0)
    pts.append(np.column_stack([x, y, 0.01 * y])), cls.append(np.full(x.size, C.SIDEWALK))
    if slope is None:
        z, x0 = 0.0, 2.0
        for k, r in enumerate(risers):
            zf = np.arange(z, z + r, 0.03)
            yy = np.arange(0.0, width_m, 0.03)
            Z, Y = np.meshgrid(zf, yy)
            pts.append(np.column_stack([np.full(Z.size, x0), Y.ravel(), Z.ravel()])), cls.append(np.full(Z.size, C.RISER))
            z += r
            last = k == len(risers) - 1
            # the top is a terrace that goes on (public ground), not a porch
            x, y = grid(x0, x0 + 3.0, -1.5, 3.0) if last else grid(x0, x0 + tread_m, 0.0, width_m)
            pts.append(np.column_stack([x, y, np.full(x.size, z)]))
            cls.append(np.full(x.size, C.SIDEWALK if last else C.TREAD))
            if sides and not last:  # the flight's side faces (other), from the ground up to the tread
                X, Z = np.meshgrid(np.arange(x0, x0 + tread_m, 0.03), np.arange(0.0, z, 0.03))
                for y_side in (-0.005, width_m + 0.005):
                    pts.append(np.column_stack([X.ravel(), np.full(X.size, y_side), Z.ravel()]))
                    cls.append(np.full(X.size, C.OTHER))
            x0 += tread_m
    else:
        x, y = grid(2.0, 6.0, -1.5, 3.0)
        pts.append(np.column_stack([x, y, 0.15 + slope * (x - 2.0)])), cls.append(np.full(x.size, C.OTHER))
    xyz = np.concatenate(pts)
    xyz[:, 2] += rng.normal(0, 0.003, len(xyz))
    return xyz, np.concatenate(cls)


def test_stairs_from_height_map_finds_a_sparse_staircase():
    from urban_ground.core.classify.stairs import detect_stairs

    rng = np.random.default_rng(5)
    xyz, true = _stair_cloud(rng, risers=(0.15, 0.16, 0.15))
    # the pipeline before: the steps are sidewalk or other, no tread or riser yet
    found = detect_stairs(xyz, np.ones(len(xyz), bool), ground=true == C.SIDEWALK)
    assert found.n_stairs == 1 and found.risers_per_stair == [3]
    tread_f1 = 2 * np.sum(found.tread & (true == C.TREAD)) / (found.tread.sum() + (true == C.TREAD).sum())
    riser_f1 = 2 * np.sum(found.riser & (true == C.RISER)) / (found.riser.sum() + (true == C.RISER).sum())
    assert tread_f1 > 0.9, tread_f1
    assert riser_f1 > 0.7, riser_f1
    assert not (found.tread & (true == C.SIDEWALK) & (xyz[:, 0] < 1.5)).any()  # the sidewalk stays


def test_stairs_from_height_map_leave_the_side_faces():
    """The side faces of a flight stand between two levels too, but beside them, not
    between them. Without the offset test half their points were risers; those of the
    first step (the ground in front and beside, the tread behind) then still were, until
    the climb had to follow the riser contact's main axis (side_max_cos)."""
    from urban_ground.core.classify.stairs import detect_stairs

    rng = np.random.default_rng(5)
    xyz, true = _stair_cloud(rng, risers=(0.15, 0.16, 0.15), sides=True)
    found = detect_stairs(xyz, np.ones(len(xyz), bool), ground=true == C.SIDEWALK)
    unaxed = detect_stairs(xyz, np.ones(len(xyz), bool), ground=true == C.SIDEWALK, side_max_cos=None)
    assert found.n_stairs == 1
    side = (true == C.OTHER)
    # 0.05 with levels of 4-neighbours (reach_cells=1); reaching over a cell without a level
    # lets some through above the first step too (0.18 of those), a cost the benchmark pays
    # for the broken treads it finds
    assert found.riser[side].mean() < 0.15, found.riser[side].mean()
    assert unaxed.riser[side].mean() > 2 * found.riser[side].mean()  # the first step's side faces
    riser = true == C.RISER
    assert found.riser[riser].sum() >= unaxed.riser[riser].sum() - 5
    riser_f1 = 2 * np.sum(found.riser & (true == C.RISER)) / (found.riser.sum() + (true == C.RISER).sum())
    assert riser_f1 > 0.65, riser_f1


def test_stairs_from_height_map_pavement_sloping_to_the_stair_is_no_riser():
    """On pavement that slopes down from the stair, the pavement's own level lies lower in
    the cells downhill and the first tread stands above: between a riser's two levels.
    A point on its own cell's level is floor (floor_not_face)."""
    from urban_ground.core.classify.stairs import detect_stairs

    rng = np.random.default_rng(5)
    xyz, true = _stair_cloud(rng, risers=(0.15, 0.16, 0.15))
    pavement = (true == C.SIDEWALK) & (xyz[:, 0] < 2.0)
    xyz[pavement, 2] += 0.02 * (xyz[pavement, 0] - 2.0)  # 2 % down from the stair
    found = detect_stairs(xyz, np.ones(len(xyz), bool), ground=true == C.SIDEWALK)
    before = detect_stairs(xyz, np.ones(len(xyz), bool), ground=true == C.SIDEWALK, floor_not_face=False)
    assert found.n_stairs == 1
    assert found.riser[pavement].sum() < 0.5 * before.riser[pavement].sum(), (found.riser[pavement].sum(),
                                                                              before.riser[pavement].sum())
    riser = true == C.RISER
    assert found.riser[riser].sum() == before.riser[riser].sum()


def test_stairs_from_height_map_bridge_treads_broken_by_mixed_cells():
    """In a sparse recess a tread breaks into pieces narrower than a stair: cells that hold
    a face's points too spread over more than cell_max_spread_m and belong to no level.
    Levels reach over one such cell (reach_cells=2) and the flight is found again."""
    from urban_ground.core.classify.stairs import detect_stairs

    rng = np.random.default_rng(5)
    xyz, true = _stair_cloud(rng, risers=(0.15, 0.16, 0.15), width_m=1.6)
    # every other row of cells across the treads holds a point 8 cm up
    row = (true == C.TREAD) & (np.floor(xyz[:, 1] / 0.1) % 2 == 1)
    extra = xyz[row] + [0.0, 0.0, 0.08]
    xyz, true = np.concatenate([xyz, extra]), np.r_[true, np.full(len(extra), C.OTHER)]
    args = (xyz, np.ones(len(xyz), bool))
    # (without the joining of small levels, which would mend it too)
    assert detect_stairs(*args, ground=true == C.SIDEWALK, reach_cells=1, fragment_reach_cells=0).n_stairs == 0
    found = detect_stairs(*args, ground=true == C.SIDEWALK, fragment_reach_cells=0)
    assert found.n_stairs == 1
    assert found.riser[true == C.RISER].mean() > 0.5
    sidewalk = true == C.SIDEWALK
    assert (found.riser | found.tread)[sidewalk].mean() < 0.02  # the foot rows of the faces at most


def test_stairs_from_height_map_join_the_pieces_of_a_tread():
    """Two cells without a level every 0.4 m cut each tread into pieces 0.2 m long, too
    short for a stair, too far apart for the levels' reach: small levels of one height
    within fragment_reach_cells of each other are one tread."""
    from urban_ground.core.classify.stairs import detect_stairs

    rng = np.random.default_rng(5)
    xyz, true = _stair_cloud(rng, risers=(0.15, 0.16, 0.15), width_m=1.6)
    row = (true == C.TREAD) & np.isin(np.floor(xyz[:, 1] / 0.1) % 4, (2, 3))
    extra = xyz[row] + [0.0, 0.0, 0.08]
    xyz, true = np.concatenate([xyz, extra]), np.r_[true, np.full(len(extra), C.OTHER)]
    args = (xyz, np.ones(len(xyz), bool))
    assert detect_stairs(*args, ground=true == C.SIDEWALK, fragment_reach_cells=0).n_stairs == 0
    found = detect_stairs(*args, ground=true == C.SIDEWALK)
    assert found.n_stairs == 1
    assert found.riser[true == C.RISER].mean() > 0.5
    assert (found.riser | found.tread)[true == C.SIDEWALK].mean() < 0.02


def test_stairs_from_height_map_the_foot_of_a_wall_is_no_riser():
    """A porch with a facade behind it: the porch's points at the facade's foot have face
    points straight above them, as a riser's foot row has, but the face goes up higher
    than any riser (wall_foot)."""
    from urban_ground.core.classify.stairs import detect_stairs

    rng = np.random.default_rng(5)
    xyz, true = _stair_cloud(rng, risers=(0.15, 0.16, 0.15))
    keep = xyz[:, 0] < 3.6
    xyz, true = xyz[keep], true[keep]
    true[(true == C.SIDEWALK) & (xyz[:, 0] > 2.5)] = C.TREAD  # the top is now a porch
    yy, zz = np.meshgrid(np.arange(-1.5, 3.0, 0.03), np.arange(0.46, 2.5, 0.03))
    facade = np.column_stack([np.full(yy.size, 3.605) + rng.normal(0, 0.003, yy.size), yy.ravel(), zz.ravel()])
    xyz, true = np.concatenate([xyz, facade]), np.r_[true, np.full(len(facade), C.OTHER)]
    foot_row = (true == C.TREAD) & (xyz[:, 0] > 3.58)
    args = (xyz, np.ones(len(xyz), bool))
    # a foot row 2.5 cm deep: the foot radius reaches all of it (the rule, not the radius, is tested)
    before = detect_stairs(*args, ground=true == C.SIDEWALK, wall_foot=False, foot_radius_m=0.02)
    found = detect_stairs(*args, ground=true == C.SIDEWALK, foot_radius_m=0.02)
    assert found.n_stairs == 1 and found.risers_per_stair == [3]
    assert foot_row.sum() > 20 and before.riser[foot_row].all()
    assert not found.riser[foot_row].any()
    assert (found.riser & (true == C.RISER)).sum() == (before.riser & (true == C.RISER)).sum()


def test_stairs_from_height_map_terrace_behind_the_top_riser_is_no_riser():
    """The flight of _stair_cloud climbs to a terrace that goes on: its level is no stair
    level, so its first scan lines behind the top riser stood above the top tread, with no
    level over them, like the face of a top riser whose upper level was not seen. A point
    on a level of a nearby cell is that level's floor (open_top_off_levels)."""
    from urban_ground.core.classify.stairs import detect_stairs

    rng = np.random.default_rng(5)
    xyz, true = _stair_cloud(rng, risers=(0.15, 0.16, 0.15))
    terrace_edge = (true == C.SIDEWALK) & (xyz[:, 0] > 2.6) & (xyz[:, 0] < 2.8)  # the top riser: x = 2.6
    args = (xyz, np.ones(len(xyz), bool))
    before = detect_stairs(*args, ground=true == C.SIDEWALK, open_top_off_levels=False)
    found = detect_stairs(*args, ground=true == C.SIDEWALK)
    assert found.n_stairs == 1 and found.risers_per_stair == [3]
    assert before.riser[terrace_edge].sum() >= 20, before.riser[terrace_edge].sum()
    assert not found.riser[terrace_edge].any()
    riser = true == C.RISER
    assert found.riser[riser].sum() >= before.riser[riser].sum() - 2


def test_stairs_from_height_map_side_faces_lined_up_along_the_climb_are_no_riser():
    """The side faces of a flight that still pass the climb test (above the first step,
    where the level beside is a tread) line up along the climb in plan; a riser's points
    line up across it (side_wall_min_linearity). The risers are all kept."""
    from urban_ground.core.classify.stairs import detect_stairs

    rng = np.random.default_rng(5)
    xyz, true = _stair_cloud(rng, risers=(0.15, 0.16, 0.15), sides=True)
    args = (xyz, np.ones(len(xyz), bool))
    before = detect_stairs(*args, ground=true == C.SIDEWALK, side_wall_min_linearity=None)
    found = detect_stairs(*args, ground=true == C.SIDEWALK)
    side, riser = true == C.OTHER, true == C.RISER
    assert before.riser[side].sum() > 20, before.riser[side].sum()
    assert found.riser[side].sum() < 0.5 * before.riser[side].sum(), (found.riser[side].sum(),
                                                                        before.riser[side].sum())
    assert found.riser[riser].sum() >= 0.99 * before.riser[riser].sum()


def test_stairs_from_height_map_side_walls_of_a_recess_are_no_riser():
    """A flight between two walls: at the ends of each riser the walls stand between the
    riser's two levels too, but their face goes on above the upper level (wall_face)."""
    from urban_ground.core.classify.stairs import detect_stairs

    rng = np.random.default_rng(5)
    xyz, true = _stair_cloud(rng, risers=(0.15, 0.16, 0.15), width_m=1.6)
    walls = []
    for y_wall in (-0.01, 1.61):
        X, Z = np.meshgrid(np.arange(1.9, 2.9, 0.03), np.arange(0.0, 1.5, 0.03))
        walls.append(np.column_stack([X.ravel(), np.full(X.size, y_wall) + rng.normal(0, 0.003, X.size),
                                      Z.ravel()]))
    walls = np.concatenate(walls)
    xyz, true = np.concatenate([xyz, walls]), np.r_[true, np.full(len(walls), C.OTHER)]
    args = (xyz, np.ones(len(xyz), bool))
    # the wall-face test alone (the side-wall line test takes many of these points too)
    before = detect_stairs(*args, ground=true == C.SIDEWALK, wall_face=False, side_wall_min_linearity=None)
    found = detect_stairs(*args, ground=true == C.SIDEWALK, side_wall_min_linearity=None)
    assert found.n_stairs == 1
    wall = true == C.OTHER
    assert before.riser[wall].sum() > 20, before.riser[wall].sum()
    assert found.riser[wall].sum() < 0.25 * before.riser[wall].sum(), (found.riser[wall].sum(),
                                                                         before.riser[wall].sum())
    riser = true == C.RISER
    assert found.riser[riser].sum() >= 0.95 * before.riser[riser].sum()


def test_stairs_from_height_map_a_fragment_on_a_face_is_no_riser_end():
    """A one-cell level in front of a riser (a patch the scanner saw where it missed the
    floor: a recess's corner, a pot) stood between the face points above it and the tread
    below: their levels were the fragment and the upper tread, no riser contact. A riser
    ends at levels of end_min_cells cells or more."""
    from urban_ground.core.classify.stairs import detect_stairs

    rng = np.random.default_rng(5)
    xyz, true = _stair_cloud(rng, risers=(0.15, 0.16, 0.15), width_m=1.6)
    patches, hidden = [], np.zeros(len(xyz), bool)
    for x_face, z_mid in ((2.0, 0.075), (2.3, 0.23), (2.6, 0.385)):
        # a patch two cells in front of each face, hiding the floor of its cell
        y0 = 0.7
        Y, X = np.meshgrid(np.arange(y0 + 0.01, y0 + 0.09, 0.01), np.arange(x_face - 0.19, x_face - 0.11, 0.01))
        patches.append(np.column_stack([X.ravel(), Y.ravel(), np.full(X.size, z_mid)]))
        hidden |= ((xyz[:, 0] >= x_face - 0.2) & (xyz[:, 0] < x_face - 0.1) & (xyz[:, 1] >= y0)
                   & (xyz[:, 1] < y0 + 0.1))
    xyz, true = xyz[~hidden], true[~hidden]
    patches = np.concatenate(patches)
    xyz, true = np.concatenate([xyz, patches]), np.r_[true, np.full(len(patches), C.OTHER)]
    args = (xyz, np.ones(len(xyz), bool))
    before = detect_stairs(*args, ground=true == C.SIDEWALK, end_min_cells=1)
    found = detect_stairs(*args, ground=true == C.SIDEWALK)
    assert found.n_stairs == 1
    riser = true == C.RISER
    # 557 -> 760 of 864 true riser points, as many as without the patches
    assert found.riser[riser].sum() > before.riser[riser].sum() + 100, (found.riser[riser].sum(),
                                                                           before.riser[riser].sum())
    assert (found.riser & ~riser).sum() <= (before.riser & ~riser).sum() + 15


def test_stairs_from_height_map_a_flight_from_a_landing_whose_flight_is_hidden():
    """An L-shaped stair's lower flight behind its parapet: its treads seen in strips
    narrower than a stair, its risers not at all. The landing (1.4 m deep) and the upper
    flight were found but dropped, as no riser joined them to the sidewalk. A flight that
    climbs from a landing is kept (landing_ground_min_depth_m); a deep level alone is not."""
    from urban_ground.core.classify.stairs import detect_stairs

    rng = np.random.default_rng(5)

    def floor(x0, x1, y0, y1, z, code, step=0.04):
        x, y = np.meshgrid(np.arange(x0, x1, step), np.arange(y0, y1, step))
        x, y = x.ravel() + rng.uniform(-0.01, 0.01, x.size), y.ravel() + rng.uniform(-0.01, 0.01, x.size)
        return np.column_stack([x, y, np.full(x.size, z)]), np.full(x.size, code)

    def face(x, z0, z1, y0=0.0, y1=1.4):
        Z, Y = np.meshgrid(np.arange(z0, z1, 0.03), np.arange(y0, y1, 0.03))
        return np.column_stack([np.full(Z.size, x), Y.ravel(), Z.ravel()]), np.full(Z.size, C.RISER)

    parts = [floor(-2.0, 2.0, -1.5, 3.0, 0.0, C.SIDEWALK),
             # the lower flight: 0.2 m of each tread's 1.4 m seen over the parapet, no riser
             floor(2.0, 2.3, 1.2, 1.4, 0.16, C.TREAD), floor(2.3, 2.6, 1.2, 1.4, 0.32, C.TREAD),
             floor(2.6, 4.0, 0.0, 1.4, 0.48, C.TREAD),                 # the landing
             face(4.0, 0.48, 0.64), floor(4.0, 4.3, 0.0, 1.4, 0.64, C.TREAD),
             face(4.3, 0.64, 0.80), floor(4.3, 4.6, 0.0, 1.4, 0.80, C.TREAD),
             face(4.6, 0.80, 0.96), floor(4.6, 5.2, 0.0, 1.4, 0.96, C.TREAD)]  # a porch at a door
    xyz = np.concatenate([q for q, _ in parts])
    xyz[:, 2] += rng.normal(0, 0.003, len(xyz))
    true = np.concatenate([c for _, c in parts])
    args = (xyz, np.ones(len(xyz), bool))
    before = detect_stairs(*args, ground=true == C.SIDEWALK, landing_ground_min_depth_m=0)
    found = detect_stairs(*args, ground=true == C.SIDEWALK)
    assert before.n_stairs == 0
    # the upper flight's 3 risers and the contacts down to the strips of the lower one
    assert found.n_stairs == 1 and found.risers_per_stair[0] >= 3, found.risers_per_stair
    landing = (true == C.TREAD) & (xyz[:, 0] > 2.7) & (xyz[:, 0] < 3.9)
    assert found.tread[landing].mean() > 0.95
    riser = true == C.RISER
    assert found.riser[riser].mean() > 0.8, found.riser[riser].mean()
    assert not (found.tread | found.riser)[true == C.SIDEWALK].any()
    # the landing alone, with no flight above it, is no stair
    low = xyz[:, 0] < 4.0 - 0.05
    alone = detect_stairs(xyz[low], np.ones(int(low.sum()), bool), ground=true[low] == C.SIDEWALK)
    assert alone.n_stairs == 0


def test_stairs_continue_up_a_flight_whose_top_treads_are_unseen():
    """A far flight seen from below: the faces of its top three risers, none of their
    treads. The height map stops at the last tread it saw; the step profile fitted over
    the height-map stair and the points around it carries its risers on (stair_continuation)."""
    from urban_ground.core.classify import _stairs_from_levels

    rng = np.random.default_rng(5)
    pts, codes = [], []

    def floor(x0, x1, y0, y1, z, code, step=0.04):
        x, y = np.meshgrid(np.arange(x0, x1, step), np.arange(y0, y1, step))
        x, y = x.ravel() + rng.uniform(-0.01, 0.01, x.size), y.ravel() + rng.uniform(-0.01, 0.01, x.size)
        pts.append(np.column_stack([x, y, np.full(x.size, z)])), codes.append(np.full(x.size, code))

    floor(-2.0, 2.0, -1.5, 3.0, 0.0, C.SIDEWALK)
    z, x = 0.0, 2.0
    for k in range(6):
        Z, Y = np.meshgrid(np.arange(z + 0.01, z + 0.15, 0.03), np.arange(0.0, 1.6, 0.03))
        pts.append(np.column_stack([np.full(Z.size, x), Y.ravel(), Z.ravel()])), codes.append(np.full(Z.size, C.RISER))
        z += 0.15
        if k < 3:  # the treads of the top three steps are not seen
            floor(x, x + 0.3, 0.0, 1.6, z, C.TREAD)
        x += 0.3
    floor(x, x + 1.0, 0.0, 1.6, z, C.TREAD)  # the porch
    xyz = np.concatenate(pts)
    xyz[:, 2] += rng.normal(0, 0.003, len(xyz))
    true = np.concatenate(codes)
    cls = np.where(true == C.SIDEWALK, C.SIDEWALK, C.OTHER).astype(np.uint8)
    labels = np.zeros(len(xyz), np.int64)
    top_faces = (true == C.RISER) & (xyz[:, 2] > 0.47)
    out = {}
    for on in (False, True):
        c, lab, msg = _stairs_from_levels(xyz, cls, labels, ClassifierParams(stair_continuation=on))
        out[on] = c
        assert ("beyond their treads" in msg) == on
    assert (out[False][top_faces] == C.RISER).mean() < 0.5
    assert (out[True][top_faces] == C.RISER).mean() > 0.95
    assert np.array_equal(out[True][~top_faces] == C.RISER, out[False][~top_faces] == C.RISER)
    assert ((out[True] == C.TREAD) == (out[False] == C.TREAD)).all()


def test_walk_fragments_behind_a_curb_join_the_sidewalk():
    """Between parked cars the sidewalk behind a curb is seen in pieces narrower than the
    passage width: treads to the geometric step, rejected by topology. A piece touching a
    curb, a curb's height above the road, is sidewalk; one at road level is not."""
    from urban_ground.core.classify import _walk_fragments

    rng = np.random.default_rng(3)

    def patch(x0, x1, y0, y1, z):
        x, y = rng.uniform(x0, x1, 400), rng.uniform(y0, y1, 400)
        return np.column_stack([x, y, np.full(400, z)])

    parts = [patch(0, 10, -3, 3, 0.0),                       # 0 road
             np.column_stack([rng.uniform(0, 10, 200), np.full(200, 3.0), rng.uniform(0, 0.12, 200)]),  # 1 curb
             patch(2, 3, 3.05, 3.8, 0.12),                   # 2 sidewalk behind the curb
             patch(5, 6, 2.2, 2.95, 0.0),                    # 3 road between cars, beside the curb
             patch(7, 8, 3.05, 3.8, 0.12)]                   # 4 a raised piece not touching the curb
    xyz = np.concatenate(parts)
    labels = np.repeat(np.arange(5), [len(q) for q in parts])
    prelim = np.array(["road", "curb", "tread", "tread", "tread"], dtype=object)
    final = np.array(["road", "curb", "other", "other", "other"], dtype=object)
    pairs = np.array([[0, 1], [1, 2], [1, 3], [0, 3]])
    feat = {"centroid": np.array([xyz[labels == r].mean(axis=0) for r in range(5)]),
            "area_m2": np.array([60.0, 1.0, 0.75, 0.75, 0.75])}
    frame = (xyz[:, 0], xyz[:, 1], np.tile([1.0, 0.0], (len(xyz), 1)))
    out, n = _walk_fragments(xyz, labels, prelim, final, pairs, feat, frame, ClassifierParams())
    assert list(out) == ["road", "curb", "sidewalk", "other", "other"] and n == 1
    off, n_off = _walk_fragments(xyz, labels, prelim, final, pairs, feat, frame,
                                 ClassifierParams(walk_fragment_behind_curb=False))
    assert list(off) == list(final) and n_off == 0


@pytest.mark.parametrize("slope", [0.15, 0.25, 0.4])
def test_stairs_from_height_map_ignores_sloping_ground(slope):
    from urban_ground.core.classify.stairs import detect_stairs

    rng = np.random.default_rng(6)
    xyz, true = _stair_cloud(rng, slope=slope)
    found = detect_stairs(xyz, np.ones(len(xyz), bool), ground=true == C.SIDEWALK)
    assert found.n_stairs == 0 and not found.tread.any()


def test_stairs_from_height_map_bad_input():
    from urban_ground.core.classify.stairs import detect_stairs

    with pytest.raises(ValueError):
        detect_stairs(np.zeros((10, 2)), np.ones(10, bool))
    with pytest.raises(ValueError):
        detect_stairs(np.zeros((10, 3)), np.ones(10, bool), riser_min_m=0.3, riser_max_m=0.2)
    empty = detect_stairs(np.zeros((5, 3)), np.ones(5, bool))
    assert empty.n_stairs == 0 and not empty.tread.any()


def test_floor_points_tell_a_floor_from_a_face():
    from urban_ground.core.geometry import floor_points

    rng = np.random.default_rng(7)
    floor = grid(0, 3, 0, 3, 0.03, noise=0.003)
    face = wall(0, 3, 1.5, 0.0, 0.6, 0.02)  # a wall standing on the floor
    xyz = np.concatenate([floor, face])
    xyz[:, :2] += rng.uniform(-0.005, 0.005, (len(xyz), 2))
    on = floor_points(xyz)
    away = np.abs(floor[:, 1] - 1.5) > 0.1
    assert on[: len(floor)][away].mean() > 0.99
    assert on[len(floor):][face[:, 2] > 0.05].mean() < 0.01
    with pytest.raises(ValueError):
        floor_points(np.zeros((4, 2)))


def test_floor_points_match_the_span_of_the_nine_cells_by_hand():
    """The sparse-cell floor test against a dense brute force on a small cloud: each point's
    z span over the points of its cell and the eight around it."""
    from urban_ground.core.geometry import floor_points

    rng = np.random.default_rng(3)
    xyz = np.column_stack([rng.uniform(0, 0.4, 600), rng.uniform(0, 0.3, 600), rng.normal(0, 0.002, 600)])
    xyz[rng.random(600) < 0.01, 2] += 0.1  # spikes: their neighbourhoods are no floor
    cell = 0.025
    ij = np.floor((xyz[:, :2] - xyz[:, :2].min(axis=0)) / cell).astype(int)
    near = (np.abs(ij[:, None, 0] - ij[None, :, 0]) <= 1) & (np.abs(ij[:, None, 1] - ij[None, :, 1]) <= 1)
    z = np.broadcast_to(xyz[:, 2], near.shape)
    span = np.where(near, z, -np.inf).max(axis=1) - np.where(near, z, np.inf).min(axis=1)
    expected = span <= 0.02
    assert 0.05 < expected.mean() < 0.95  # both answers occur
    np.testing.assert_array_equal(floor_points(xyz, cell_m=cell, max_spread_m=0.02), expected)
    assert floor_points(xyz[:1]).tolist() == [True]


def test_group_sorted_is_a_sort_by_key_then_value():
    from urban_ground.core.geometry import group_median, group_sorted

    rng = np.random.default_rng(5)
    keys = rng.integers(-3, 40, 5000)
    values = rng.integers(0, 20, 5000) / 4.0  # many equal values within a key
    values[::97] = np.nan
    order = np.lexsort((values, keys))
    uniq, start, count, sorted_values = group_sorted(keys, values)
    np.testing.assert_array_equal(uniq, np.unique(keys))
    np.testing.assert_array_equal(count, [np.sum(keys == k) for k in uniq])
    np.testing.assert_array_equal(start, np.concatenate([[0], np.cumsum(count)[:-1]]))
    np.testing.assert_array_equal(sorted_values, values[order])
    finite = np.isfinite(values)
    u, med = group_median(keys[finite], values[finite], upper=False)
    np.testing.assert_allclose(med, [np.median(values[finite][keys[finite] == k]) for k in u])
    assert [len(a) for a in group_sorted(np.zeros(0, int), np.zeros(0))] == [0, 0, 0, 0]


def test_row_median_is_the_median_of_each_rows_masked_entries():
    from urban_ground.core.geometry import row_median

    rng = np.random.default_rng(8)
    values = np.round(rng.normal(size=(400, 9)), 2)  # ties within rows
    mask = rng.random((400, 9)) < 0.6
    mask[:5] = False  # rows with nothing: NaN
    got = row_median(values, mask)
    assert np.isnan(got[:5]).all()
    want = [np.median(v[m]) for v, m in zip(values[5:], mask[5:])]
    np.testing.assert_array_equal(got[5:], want)
    # what is masked out never counts, not even a NaN or an infinity there
    values[~mask] = np.where(rng.random((~mask).sum()) < 0.5, np.nan, np.inf)
    np.testing.assert_array_equal(row_median(values, mask)[5:], want)


def test_ground_variance_in_chunks_is_the_variance_of_the_whole_query():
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


@pytest.mark.parametrize("first_k", [3, 12])
@pytest.mark.parametrize("share", [0.02, 0.3, 0.9])
def test_components_within_few_or_many_labelled_points_are_the_whole_graphs(share, first_k):
    """connected_components_within works on the labelled points only when they are few,
    and in two passes (the first_k nearest, then the links the others add): same
    components, same numbering as scipy's on the whole graph."""
    from scipy import sparse
    from scipy.sparse import csgraph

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


def test_grid_levels_reach_bridges_gaps_but_not_steps():
    from urban_ground.core.geometry import grid_levels

    z = np.full((10, 12), np.nan)
    z[:, 0:4] = 0.0
    z[:, 6:9] = 0.01  # two empty columns between: sparse scan lines
    z[:, 10:12] = 0.12  # one empty column and a riser's step
    assert grid_levels(z, 0.03)[1] == 3
    labels, n = grid_levels(z, 0.03, reach=3)
    assert n == 2 and labels[0, 0] == labels[0, 7] != labels[0, 11]


def _sparse_stair(rng, n_risers=7, riser_m=0.142, going_m=0.34, width_m=9.0, riser_pts_per_m=15):
    """A wide stair seen from 20 m: a few oblique scan lines on the ground and treads, one or
    two points per 0.1 m of riser at random heights; plaza below, terrace above (sidewalk).
    Ascends along +x from x = 0. Returns xyz, true class."""
    pts, cls = [], []
    for k in range(n_risers):  # risers: vertical faces at x = k d, from k h to (k + 1) h
        m = int(riser_pts_per_m * width_m)
        pts.append(np.column_stack([np.full(m, k * going_m) + rng.normal(0, 0.005, m), rng.uniform(0, width_m, m),
                                    k * riser_m + rng.uniform(0.005, riser_m - 0.005, m)]))
        cls.append(np.full(m, C.RISER))
    # oblique scan lines over plaza, treads and terrace: z follows the step profile
    for y0 in np.arange(-4.0, width_m + 4.0, 1.3):
        x = np.arange(-4.0, n_risers * going_m + 4.0, 0.05)
        y = y0 + 0.6 * x
        keep = (y > -1) & (y < width_m + 1)
        x, y = x[keep], y[keep]
        step = np.clip(np.ceil(x / going_m - 1e-9), 0, n_risers)
        on_stair = (y >= 0) & (y <= width_m)
        z = np.where(on_stair, step * riser_m, np.where(x > (n_risers - 1) * going_m, n_risers * riser_m, 0.0))
        z = np.where(x <= 0, 0.0, z)
        c = np.where((step >= 1) & (step < n_risers) & on_stair, C.TREAD, C.SIDEWALK)
        pts.append(np.column_stack([x, y, z + rng.normal(0, 0.004, len(x))]))
        cls.append(c)
    return np.concatenate(pts), np.concatenate(cls)


def test_sparse_stairs_fit_a_far_staircase():
    from urban_ground.core.classify.sparse_stairs import detect_sparse_stairs

    rng = np.random.default_rng(11)
    xyz, true = _sparse_stair(rng)
    found = detect_sparse_stairs(xyz, np.ones(len(xyz), bool))
    assert found.n_stairs == 1 and found.risers_per_stair == [7]
    fit = found.profiles[0]
    assert abs(fit["riser_m"] - 0.142) <= 0.01 and abs(fit["going_m"] - 0.34) <= 0.02
    assert fit["ascent_xy"][0] > 0.95  # up the stair, along +x
    for code, got in ((C.RISER, found.riser), (C.TREAD, found.tread)):
        f1 = 2 * np.sum(got & (true == code)) / (got.sum() + (true == code).sum())
        assert f1 > 0.8, (code, f1)


def test_sparse_stairs_direction_from_the_risers():
    """The cells' mean gradient points half a degree off the ascent of this 9 m wide
    flight, which puts the ends of its risers outside the riser tolerance; the risers'
    own positions (u = u0 + k d + tilt v) turn it back. Points outside the candidate's
    cells but inside the flight's footprint are labelled by the profile too."""
    from urban_ground.core.classify.sparse_stairs import detect_sparse_stairs

    for seed in (11, 3):
        xyz, true = _sparse_stair(np.random.default_rng(seed))
        riser = true == C.RISER
        found = detect_sparse_stairs(xyz, np.ones(len(xyz), bool))
        before = detect_sparse_stairs(xyz, np.ones(len(xyz), bool), refine_direction=False,
                                      extend_to_footprint=False)
        assert found.n_stairs == 1 and found.risers_per_stair == [7]
        assert abs(found.profiles[0]["ascent_xy"][1]) < 0.005, found.profiles[0]["ascent_xy"]
        assert found.riser[riser].mean() > 0.98, (seed, found.riser[riser].mean())
        assert (found.riser & riser).sum() / found.riser.sum() > 0.9
        assert before.riser[riser].mean() < 0.95  # 0.89 found, or no stair at all


def test_sparse_stairs_tread_lines_at_a_riser_are_tread():
    """Scan lines cross the treads every 5 cm: some fall inside a riser's 4 cm band, at the
    nosing or the foot. Those more than face_edge_m off the riser's plane are tread; with
    the whole band as riser (face_edge_m=None) they were riser."""
    from urban_ground.core.classify.sparse_stairs import detect_sparse_stairs

    xyz, true = _sparse_stair(np.random.default_rng(11))
    tread, riser = true == C.TREAD, true == C.RISER
    u = xyz[:, 0] - 0.34 * np.round(xyz[:, 0] / 0.34)  # offset from the nearest riser's plane
    edge_lines = tread & (np.abs(u) > 0.02) & (np.abs(u) < 0.04)
    assert edge_lines.sum() > 20
    whole_band = detect_sparse_stairs(xyz, np.ones(len(xyz), bool), face_edge_m=None)
    found = detect_sparse_stairs(xyz, np.ones(len(xyz), bool))
    assert whole_band.riser[edge_lines].mean() > 0.8
    assert found.tread[edge_lines].mean() > 0.9 and not found.riser[edge_lines].any()
    assert found.riser[riser].mean() >= whole_band.riser[riser].mean() - 0.01  # the faces stay risers
    with pytest.raises(ValueError, match="face_edge_m"):
        detect_sparse_stairs(xyz, np.ones(len(xyz), bool), face_edge_m=-0.01)


def test_sparse_stairs_porch_is_tread_terrace_is_not():
    """The level above the top riser is a porch (tread) when it ends 1.3 m behind it, at a
    door; when it goes on for 4 m it is a terrace, public ground."""
    from urban_ground.core.classify.sparse_stairs import detect_sparse_stairs

    xyz, true = _sparse_stair(np.random.default_rng(11), n_risers=5, width_m=3.0)
    top = (true == C.SIDEWALK) & (xyz[:, 2] > 0.5)
    found = detect_sparse_stairs(xyz, np.ones(len(xyz), bool))
    assert found.n_stairs == 1 and not found.tread[top].any()
    keep = ~(top & (xyz[:, 0] > 4 * 0.34 + 1.3))
    xyz, true = xyz[keep], true[keep]
    porch = (true == C.SIDEWALK) & (xyz[:, 2] > 0.5) & (xyz[:, 1] > 0.1) & (xyz[:, 1] < 2.9)
    found = detect_sparse_stairs(xyz, np.ones(len(xyz), bool))
    assert found.n_stairs == 1 and found.tread[porch].mean() > 0.8, found.tread[porch].mean()
    assert not detect_sparse_stairs(xyz, np.ones(len(xyz), bool), porch_max_depth_m=None).tread[porch].any()


def test_sparse_stairs_narrow_flight_going_from_the_profile():
    """A narrow flight of four steps, 1.4 m wide, as in a facade recess 9 m from the
    vehicle: the resultant length is broad over few risers, so the going is the period
    whose profile holds most points (the longest period bunching within 90 % of the best
    overshot: 0.33 m for 0.30 m on the benchmark's recessed flight)."""
    from urban_ground.core.classify.sparse_stairs import detect_sparse_stairs

    rng = np.random.default_rng(5)
    xyz, true = _sparse_stair(rng, n_risers=4, riser_m=0.16, going_m=0.30, width_m=1.4, riser_pts_per_m=25)
    found = detect_sparse_stairs(xyz, np.ones(len(xyz), bool))
    assert found.n_stairs == 1 and found.risers_per_stair == [4]
    fit = found.profiles[0]
    assert abs(fit["going_m"] - 0.30) <= 0.01 and abs(fit["riser_m"] - 0.16) <= 0.01
    f1 = 2 * np.sum(found.riser & (true == C.RISER)) / (found.riser.sum() + (true == C.RISER).sum())
    assert f1 > 0.8


def test_sparse_stairs_floor_line_on_a_riser_plane_is_no_riser():
    """A scan line across the plaza one going in front of the bottom riser, on a cross
    slope (its height spans more than the tread tolerance), lies on the plane of a riser
    below the stair's: it is floor, not an eighth riser."""
    from urban_ground.core.classify.sparse_stairs import detect_sparse_stairs

    rng = np.random.default_rng(11)
    xyz, true = _sparse_stair(rng)
    y = np.arange(0.0, 9.0, 0.02)
    line = np.column_stack([np.full(len(y), -0.34), y, -0.05 + 0.012 * y])  # 1.2 % across the stair
    found = detect_sparse_stairs(np.concatenate([xyz, line]), np.ones(len(xyz) + len(line), bool))
    assert found.n_stairs == 1 and found.risers_per_stair == [7]
    assert not found.riser[len(xyz):].any()


def test_sparse_stairs_stand_back_from_the_road():
    """A candidate within 1 m of road or curb points is no sparse stair (a curb with the
    road's edge and the pavement can fit a step profile); 2 m away it is."""
    from urban_ground.core.classify.sparse_stairs import detect_sparse_stairs

    rng = np.random.default_rng(11)
    xyz, _ = _sparse_stair(rng)
    for gap, found_stairs in ((0.5, 0), (2.0, 1)):
        road = grid(-6.0, -4.0 - gap, 0, 9, 0.1, z=lambda x, y: 0.0 * x - 0.12)
        road[:, 0] += 4.0  # its edge ends *gap* in front of the bottom riser at x = 0
        pts = np.concatenate([xyz, road])
        avoid = np.r_[np.zeros(len(xyz), bool), np.ones(len(road), bool)]
        found = detect_sparse_stairs(pts, ~avoid, avoid=avoid)
        assert found.n_stairs == found_stairs, gap


@pytest.mark.parametrize("bank", ["smooth", "rough"])
def test_sparse_stairs_ignore_banks(bank):
    """A 42 % bank as steep as the stair, sampled as sparsely: smooth, or rough as a
    planted garden bank (bushes), lies on no step profile."""
    from urban_ground.core.classify.sparse_stairs import detect_sparse_stairs

    rng = np.random.default_rng(12)
    xyz, true = _sparse_stair(rng)
    # the scan lines, and as many points as the risers had spread over the bank
    m = int((true == C.RISER).sum())
    xyz = np.concatenate([xyz[true != C.RISER], np.column_stack([rng.uniform(0, 2.4, m), rng.uniform(0, 9, m),
                                                                 np.zeros(m)])])
    x = xyz[:, 0]
    xyz[:, 2] = np.clip(x, 0, 7 * 0.34) * 0.142 / 0.34 + rng.normal(0, 0.004, len(x))
    if bank == "rough":
        xyz[:, 2] += rng.uniform(0, 0.12, len(x)) * ((x > 0) & (x < 2.4))
    found = detect_sparse_stairs(xyz, np.ones(len(xyz), bool))
    assert found.n_stairs == 0 and not found.riser.any()


def test_sparse_stairs_bad_input():
    from urban_ground.core.classify.sparse_stairs import detect_sparse_stairs

    with pytest.raises(ValueError):
        detect_sparse_stairs(np.zeros((10, 2)), np.ones(10, bool))
    with pytest.raises(ValueError):
        detect_sparse_stairs(np.zeros((10, 3)), np.ones(10, bool), going_min_m=0.5, going_max_m=0.3)
    assert detect_sparse_stairs(np.zeros((5, 3)), np.ones(5, bool)).n_stairs == 0


def test_walkable_levels_join_far_pavement_and_nothing_else():
    from urban_ground.core.classify.walkable import walkable_levels

    rng = np.random.default_rng(13)
    near = grid(0, 6, 0, 4, 0.04, z=lambda x, y: 0.01 * x)
    # far pavement of the same surface: scan lines 0.25 m apart, unclassified
    far = np.concatenate([grid(6, 14, y, y + 0.01, 0.05, z=lambda x, y: 0.01 * x) for y in np.arange(0, 4, 0.25)])
    roof = grid(8, 12, 5, 6.8, 0.05, z=lambda x, y: 1.45 + 0 * x)  # a car roof beside it
    facade = wall(0, 14, 4.2, 0.0, 3.0, 0.05)
    xyz = np.concatenate([near, far, roof, facade])
    xyz[:, :2] += rng.uniform(-0.005, 0.005, (len(xyz), 2))
    sidewalk = np.zeros(len(xyz), bool)
    sidewalk[: len(near)] = True
    grow = walkable_levels(xyz, np.ones(len(xyz), bool), sidewalk)
    a, b, c = len(near), len(near) + len(far), len(near) + len(far) + len(roof)
    assert grow[a:b].mean() > 0.95
    assert not grow[b:c].any() and not grow[:a].any()
    assert grow[c:].mean() < 0.05  # at most the facade's foot row
    with pytest.raises(ValueError):
        walkable_levels(xyz, sidewalk, sidewalk, reach=0)


def test_walkable_levels_on_coarse_cells_join_lines_metres_apart():
    """A far plaza is single scan lines 1.5 m apart: 0.1 m cells do not bridge them, 1 m
    cells do; lines of a terrace 0.14 m higher, and a 4 % slope that leaves the plaza's
    height, do not join."""
    from urban_ground.core.classify.walkable import walkable_levels

    near = grid(0, 6, 0, 10, 0.04)
    # scan lines across the plaza (along y), 1.5 m apart, the first 1.5 m from the pavement
    lines = lambda x0, x1, z: np.concatenate([grid(x, x + 0.01, 0, 10, 0.05, z=z)  # noqa: E731
                                              for x in np.arange(x0, x1, 1.5)])
    far = lines(7.5, 30, lambda x, y: 0 * x)
    terrace = lines(31.5, 45, lambda x, y: 0.14 + 0 * x)
    bank = lines(-20, -1.5, lambda x, y: 0.04 * (x + 1.5))  # its first line at the plaza's height
    xyz = np.concatenate([near, far, terrace, bank])
    sidewalk = np.zeros(len(xyz), bool)
    sidewalk[: len(near)] = True
    a, b, c = len(near), len(near) + len(far), len(near) + len(far) + len(terrace)
    fine = walkable_levels(xyz, np.ones(len(xyz), bool), sidewalk, cell_m=0.1)
    coarse = walkable_levels(xyz, np.ones(len(xyz), bool), sidewalk, cell_m=1.0)
    assert fine[a:b].mean() < 0.2
    assert coarse[a:b].mean() > 0.95
    assert not coarse[b:c].any()
    assert coarse[c:].mean() < 0.2


def test_ramps_rise_relative_to_the_street():
    """On a street of 6 % grade: a ramp that climbs 0.4 m over 7 m and descends again (its
    descent rises 0.02 m in absolute height) is a ramp both ways; a 1.5 m strip of
    pavement with a 7 % cross slope that follows the grade for 18 m (it rises 1 m, all of
    it the street's) is none."""
    from urban_ground.core.classify.ramps import detect_ramps

    grade = 0.06
    ramp_zone = lambda x, y: (y > 5.2) & (x > 20) & (x < 34)  # noqa: E731
    strip = lambda x, y: (y > 5.5) & (x < 18)  # noqa: E731
    ramp_rise = lambda x: np.clip(x - 20, 0, 7) / 7 * 0.4 - np.clip(x - 27, 0, 7) / 7 * 0.4  # noqa: E731

    def z(x, y):
        base = grade * x + np.where(y > 3.0, 0.12 + 0.02 * (y - 3.0), 0.0)
        base = base + np.where(strip(x, y), 0.07 * (y - 5.5), 0.0)
        return base + np.where(ramp_zone(x, y), ramp_rise(x), 0.0)

    xyz = grid(0, 60, -3.0, 7.0, 0.06, z=z)
    cls = np.where(xyz[:, 1] > 3.0, C.SIDEWALK, C.ROAD).astype(np.uint8)
    nb = knn(xyz, 20)
    normals, _ = pca_normals(xyz, nb.index)
    s = xyz[:, 0].copy()
    tangent = np.tile([1.0, 0.0], (len(xyz), 1))
    on = detect_ramps(xyz, cls, normals, s, tangent, nb.index, nb.distance, C.ROAD, C.SIDEWALK)
    x, y = xyz[:, 0], xyz[:, 1]
    for part in (ramp_zone(x, y) & (x < 27), ramp_zone(x, y) & (x > 27)):  # up, and down
        assert on[part].mean() > 0.7
    assert on[strip(x, y)].mean() < 0.01
    assert on[~ramp_zone(x, y) & (cls == C.SIDEWALK)].mean() < 0.01


def test_ramps_ignore_the_foot_of_a_wall():
    """A terrace 0.32 m above the sidewalk, its wall along the pavement, and a ramp of
    6.4 % down from it. The normals at the wall's foot lean away from the wall (a wide
    neighbourhood, a sparse wall: as at 10 m from the scanner), a 4-10 % "slope" along 20 m
    of pavement that joins the ramp's run (a third of the foot was ramp with the mean
    normal); the gradient of the walkable points alone is flat there."""
    from urban_ground.core.classify.ramps import detect_ramps

    terrace_z, foot_y = 0.12 + 0.06 + 0.32, 6.0
    terrace = lambda x, y: (y >= foot_y) & (x >= 10) & (x < 30)  # noqa: E731
    ramp_zone = lambda x, y: (y >= foot_y) & (y < 8.0) & (x >= 30) & (x < 35)  # noqa: E731

    def z(x, y):
        pave = np.where(y > 3.0, 0.12 + 0.02 * (y - 3.0), 0.0)
        ramp = terrace_z - (x - 30) / 5 * (terrace_z - pave)
        return np.where(terrace(x, y), terrace_z, np.where(ramp_zone(x, y), ramp, pave))

    ground = grid(0, 45, -3.0, 9.0, 0.05, z=z)
    keep = ~((ground[:, 1] >= 8.0) & (ground[:, 0] >= 30) & (ground[:, 0] < 35))  # the ramp's side is open
    ground = ground[keep | (ground[:, 1] < foot_y)]
    x0 = np.arange(10, 30, 0.1)
    zz = np.arange(0.18, terrace_z, 0.1)
    wx, wz = np.meshgrid(x0, zz, indexing="ij")
    wall_pts = np.column_stack([wx.ravel(), np.full(wx.size, foot_y - 0.005), wz.ravel()])
    xyz = np.concatenate([ground, wall_pts])
    cls = np.where(xyz[:, 1] > 3.0, C.SIDEWALK, C.ROAD).astype(np.uint8)
    cls[len(ground):] = C.OTHER
    nb = knn(xyz, 100)
    normals, _ = pca_normals(xyz, nb.index)
    on = detect_ramps(xyz, cls, normals, xyz[:, 0].copy(), np.tile([1.0, 0.0], (len(xyz), 1)), nb.index,
                      nb.distance, C.ROAD, C.SIDEWALK)
    x, y = xyz[:, 0], xyz[:, 1]
    walk = cls == C.SIDEWALK
    foot = walk & (y < foot_y) & (y > foot_y - 0.3) & (x > 11) & (x < 29)
    assert on[walk & ramp_zone(x, y) & (x > 30.3) & (x < 34.7)].mean() > 0.7
    assert on[foot].mean() < 0.05
    assert on[walk & ~ramp_zone(x, y)].mean() < 0.01


def test_tree_pits_around_trunks_not_around_poles():
    """A 1.2 m grate 1 cm proud of a pavement with a 2 % cross slope around a trunk is
    other; the pavement around it, and around a pole with no grate, stays sidewalk."""
    from urban_ground.core.classify.tree_pits import find_tree_pits

    def pave(x, y):
        return 0.12 + 0.02 * y

    ground = grid(0, 20, 0, 4, 0.05, z=pave, noise=0.002)
    tree, pole = np.array([6.0, 2.0]), np.array([14.0, 2.0])
    in_plate = (np.abs(ground[:, 0] - tree[0]) < 0.6) & (np.abs(ground[:, 1] - tree[1]) < 0.6)
    plate_z = pave(*tree) + 0.01
    # the grate where it stands above the pavement (uphill the pavement hides it)
    on_plate = in_plate & (plate_z > pave(ground[:, 0], ground[:, 1]))
    ground[on_plate, 2] = plate_z + RNG.normal(0, 0.002, on_plate.sum())

    def column(centre, radius, z0, height):
        a, zz = np.meshgrid(np.linspace(0, 2 * np.pi, 24, endpoint=False), np.arange(z0, z0 + height, 0.03))
        return np.column_stack([centre[0] + radius * np.cos(a.ravel()), centre[1] + radius * np.sin(a.ravel()),
                                zz.ravel()])

    trunk, post = column(tree, 0.15, plate_z, 3.0), column(pole, 0.05, pave(*pole), 2.5)
    xyz = np.concatenate([ground, trunk, post])
    cls = np.full(len(xyz), C.OTHER, np.uint8)
    cls[: len(ground)] = C.SIDEWALK
    nb = knn(xyz, 16)
    pit = find_tree_pits(xyz, cls, C.SIDEWALK, C.OTHER, nb.index, nb.distance)
    g = pit[: len(ground)]
    rise = plate_z - pave(ground[:, 0], ground[:, 1])
    inside = on_plate & (np.hypot(*(ground[:, :2] - tree).T) > 0.2)
    assert g[inside & (rise >= 0.007)].mean() > 0.9   # where it stands 7 mm proud or more
    assert g[inside].mean() > 0.6                      # (within 5 mm of the pavement it is not told apart)
    assert g[~in_plate].mean() < 0.005
    assert not g[np.hypot(*(ground[:, :2] - pole).T) < 1.5].any()
    assert not pit[len(ground):].any()
    with pytest.raises(ValueError, match="ring_m"):
        find_tree_pits(xyz, cls, C.SIDEWALK, C.OTHER, nb.index, nb.distance, ring_m=(1.6, 1.0))


def test_near_points():
    from urban_ground.core.geometry import near_points

    xy = np.column_stack([np.arange(0, 10, 0.1), np.zeros(100)])
    near = near_points(xy, xy[:, 0] < 1.0, 2.0)
    assert near[xy[:, 0] < 2.9].all() and not near[xy[:, 0] > 3.4].any()
    assert not near_points(xy, np.zeros(100, bool), 2.0).any()
    with pytest.raises(ValueError):
        near_points(xy, near, -1.0)


def test_ramps_are_not_longer_than_a_ramp_flight():
    """A pavement rising 6 % for 25 m beside a flat street is a walk on a grade: a ramp
    flight runs at most 9-10 m between landings (ramp_max_run_m = 15)."""
    from urban_ground.core.classify.ramps import detect_ramps

    def z(x, y):
        return np.where(y > 0.0, 0.12 + 0.06 * np.clip(x - 10, 0, 25), 0.0)

    # a verge of 1 m between the street and the walk (a run touching the road is a curb ramp)
    xyz = np.concatenate([grid(0, 45, -3.0, 0.0, 0.06, z=z), grid(0, 45, 1.0, 4.0, 0.06, z=z)])
    cls = np.where(xyz[:, 1] > 0.0, C.SIDEWALK, C.ROAD).astype(np.uint8)
    nb = knn(xyz, 20)
    normals, _ = pca_normals(xyz, nb.index)
    args = (xyz, cls, normals, xyz[:, 0].copy(), np.tile([1.0, 0.0], (len(xyz), 1)), nb.index, nb.distance,
            C.ROAD, C.SIDEWALK)
    sloping = (xyz[:, 1] > 1.5) & (xyz[:, 0] > 11) & (xyz[:, 0] < 34)
    assert not detect_ramps(*args).any()
    assert detect_ramps(*args, max_run_m=40.0)[sloping].mean() > 0.7


def _scanned_flight(rng, risers=(0.15, 0.17, 0.16), going_m=0.30, lines_m=0.075, width_m=1.5):
    """A flight as scan lines leave it: per line (fixed y), points every 5 cm on the treads,
    from 0-5 cm behind the nosing, and a column every 4 cm up each riser face, up to 2-8 mm
    below the nosing. Returns xyz, true class, and the classes a level test gives (a point
    within 3 cm of a tread's level is tread)."""
    pts, true = [], []
    for y in np.arange(0.0, width_m, lines_m):
        z0 = 0.0
        for k, h in enumerate(risers):
            x0 = 1.0 + k * going_m
            zf = np.r_[np.arange(z0 + 0.02, z0 + h - 0.01, 0.04), z0 + h - rng.uniform(0.002, 0.008)]
            pts.append(np.column_stack([x0 + rng.normal(0, 0.004, zf.size), np.full(zf.size, y), zf]))
            true.append(np.full(zf.size, C.RISER))
            z0 += h
            xt = np.arange(x0 + rng.uniform(0.0, 0.05), x0 + going_m - 0.02, 0.05)
            pts.append(np.column_stack([xt, np.full(xt.size, y), z0 + rng.normal(0, 0.002, xt.size)]))
            true.append(np.full(xt.size, C.TREAD))
    xyz, true = np.concatenate(pts), np.concatenate(true)
    levels = np.r_[0.0, np.cumsum(risers)]
    near_level = np.min(np.abs(xyz[:, 2][:, None] - levels[None, :]), axis=1) < 0.03
    return xyz, true, np.where(near_level, C.TREAD, C.RISER)


def test_riser_tops_go_back_to_the_riser():
    from urban_ground.core.classify.stair_faces import riser_tops

    rng = np.random.default_rng(11)
    xyz, true, cls = _scanned_flight(rng)
    # the level test gives the tread every column's top (and the foot of some: those stay)
    took = (cls == C.TREAD) & (true == C.RISER) & ~np.isin(np.round(xyz[:, 2] - 0.02, 3), [0.0, 0.15, 0.32])
    assert took.sum() > 40
    top = riser_tops(xyz, cls, C.TREAD, C.RISER)
    assert top[took].mean() > 0.9, top[took].mean()
    # a tread point within the column's radius behind the nosing has the column below it
    # too; only the level test tells it, to the range noise: a few go (a coin toss each)
    tread = true == C.TREAD
    nosing = tread & ((xyz[:, 0] - 1.0) % 0.30 < 0.015)
    assert nosing.sum() > 10 and top[nosing].mean() < 0.75
    assert top[tread].mean() < 0.05, top[tread].mean()
    fixed = np.where(top, C.RISER, cls)
    assert (fixed == true).mean() > (cls == true).mean() + 0.05


def test_riser_tops_leave_a_flat_floor_and_bad_input():
    from urban_ground.core.classify.stair_faces import riser_tops

    rng = np.random.default_rng(2)
    xyz = np.column_stack([rng.uniform(0, 3, 2000), rng.uniform(0, 3, 2000), rng.normal(0, 0.003, 2000)])
    cls = np.full(2000, C.TREAD)
    assert not riser_tops(xyz, cls, C.TREAD, C.RISER).any()  # no riser at all
    cls[:50] = C.RISER  # riser noise on the floor: nothing stands below a tread point
    assert not riser_tops(xyz, cls, C.TREAD, C.RISER).any()
    with pytest.raises(ValueError):
        riser_tops(xyz[:, :2], cls, C.TREAD, C.RISER)
    with pytest.raises(ValueError):
        riser_tops(xyz, cls, C.TREAD, C.RISER, min_drop_m=0.3, max_drop_m=0.2)


def test_treads_on_a_sidewalk_level_join_it_real_treads_stay():
    """A strip of pavement joined to a stair's first tread (one region in the
    segmentation) is tread on the pavement's level; the treads between risers are not."""
    from urban_ground.core.classify.walkable import treads_on_walkable_levels

    rng = np.random.default_rng(4)
    xyz, true = _stair_cloud(rng, risers=(0.15, 0.16, 0.15))
    cls = true.copy()
    strip = (true == C.SIDEWALK) & (xyz[:, 0] < 2.0) & (xyz[:, 1] > 2.4)  # along a facade
    cls[strip] = C.TREAD
    flat = treads_on_walkable_levels(xyz, cls, C.TREAD, C.SIDEWALK, (C.ROAD, C.CURB))
    assert flat[strip].mean() > 0.95, flat[strip].mean()
    assert not flat[true == C.TREAD].any()
    assert not flat[true == C.RISER].any()


def test_unclaimed_stair_points_are_fragments_and_flat_remnants_of_riser_regions():
    """Tread or riser points in no region, and a segmentation riser region's remnant that
    lies flat (the floor the region growing joined at the face's corner), are on no stair;
    a stair's own region and a segmentation riser that is still a face keep theirs."""
    from urban_ground.core.classify import _unclaimed_stair_points

    rng = np.random.default_rng(5)
    n = 60
    # region 0: a vertical face (x = 0, 0.15 m high) still riser; region 1: floor points
    # (z ~ 0) left of a riser region; region 2 (>= n_regions: a stair found) a flat riser
    # run, which the rule must leave alone; 20 fragment points (label -1) riser and tread
    face = np.column_stack([rng.normal(0, 0.003, n), rng.uniform(0, 1.2, n), rng.uniform(0.0, 0.15, n)])
    floor = np.column_stack([rng.uniform(0.02, 0.07, n), rng.uniform(0, 1.2, n), rng.normal(0, 0.003, n)])
    stair = np.column_stack([rng.uniform(1, 2, n), rng.uniform(0, 1.2, n), rng.normal(0.3, 0.003, n)])
    frag = np.column_stack([rng.uniform(3, 4, 20), rng.uniform(0, 1, 20), rng.uniform(0, 0.5, 20)])
    xyz = np.vstack([face, floor, stair, frag])
    labels = np.repeat([0, 1, 2, -1], [n, n, n, 20]).astype(np.int32)
    cls = np.full(len(xyz), C.RISER, np.uint8)
    cls[-10:] = C.TREAD
    out = _unclaimed_stair_points(xyz, cls, labels, 2, 60.0)
    assert not out[labels == 0].any() and not out[labels == 2].any()
    assert out[labels == 1].all() and out[labels == -1].all()
    # a region of other points (its class not riser) is no concern of the stairs
    cls[labels == 1] = C.OTHER
    assert not _unclaimed_stair_points(xyz, cls, labels, 2, 60.0)[labels == 1].any()
    # under min_points the remnant's plane is undefined: left as it is
    cls[labels == 1] = C.OTHER
    cls[np.flatnonzero(labels == 1)[:2]] = C.RISER
    assert not _unclaimed_stair_points(xyz, cls, labels, 2, 60.0)[labels == 1].any()


def test_stairs_from_height_map_floor_in_front_of_a_face_in_its_cell_is_no_riser():
    """A flight whose first face stands mid-cell (x = 2.05 m, cells of 0.1 m): the floor
    points 2.5-5 cm in front of it share the face's cell, which holds no level; at the floor's
    height with no face above them they are floor, while the face's own foot row stays
    riser."""
    from urban_ground.core.classify.stairs import detect_stairs

    rng = np.random.default_rng(3)
    pts, true = [], []

    def surface(x0, x1, z, cls, y0=-1.0, y1=2.6):
        x, y = np.meshgrid(np.arange(x0, x1, 0.02), np.arange(y0, y1, 0.03))
        pts.append(np.column_stack([x.ravel(), y.ravel(), z + rng.normal(0, 0.004, x.size)]))
        true.append(np.full(x.size, cls))

    surface(-1.0, 2.05, 0.0, C.SIDEWALK)
    z, x0 = 0.0, 2.05
    for k in range(3):
        Z, Y = np.meshgrid(np.arange(z + 0.005, z + 0.15, 0.02), np.arange(0.0, 1.6, 0.03))
        pts.append(np.column_stack([x0 + rng.normal(0, 0.003, Z.size), Y.ravel(), Z.ravel()]))
        true.append(np.full(Z.size, C.RISER))
        z += 0.15
        if k < 2:
            surface(x0 + 0.01, x0 + 0.30, z, C.TREAD, 0.0, 1.6)
        else:
            surface(x0 + 0.01, x0 + 3.0, z, C.SIDEWALK)
        x0 += 0.30
    xyz, true = np.concatenate(pts), np.concatenate(true)
    found = detect_stairs(xyz, np.ones(len(xyz), bool), ground=true == C.SIDEWALK)
    assert found.n_stairs == 1
    front = (true == C.SIDEWALK) & (xyz[:, 0] >= 2.0) & (xyz[:, 0] < 2.025) & (xyz[:, 1] > 0.1) & (xyz[:, 1] < 1.5)
    assert front.sum() > 50
    assert found.riser[front].mean() < 0.02, found.riser[front].mean()
    face = true == C.RISER
    assert found.riser[face].mean() > 0.8, found.riser[face].mean()


def _corner_flight(rng, risers=(0.15, 0.17, 0.16), going_m=0.30, lines_m=0.075, width_m=1.5, face_sigma_m=0.004):
    """A flight with scan lines across it, its corners sampled closely: per line, face
    points scattered 4 mm about the face's plane from 2 mm above its foot to 1 mm below
    its nosing, tread (and pavement) points 1 mm about their level up to 1 mm from the
    faces, coordinates on the LAS millimetre. Returns xyz and the true class."""
    pts, true = [], []
    floor = np.arange(0.0, 1.0, 0.02)
    for y in np.arange(0.0, width_m, lines_m):
        pts.append(np.column_stack([floor, np.full(floor.size, y), rng.normal(0, 0.001, floor.size)]))
        true.append(np.full(floor.size, C.SIDEWALK))
        z0 = 0.0
        for k, h in enumerate(risers):
            x0 = 1.0 + k * going_m
            zf = np.r_[z0 + rng.uniform(0.002, 0.012, 3), np.arange(z0 + 0.02, z0 + h - 0.02, 0.03),
                       z0 + h - rng.uniform(0.001, 0.012, 3)]
            pts.append(np.column_stack([x0 + rng.normal(0, face_sigma_m, zf.size), np.full(zf.size, y), zf]))
            true.append(np.full(zf.size, C.RISER))
            z0 += h
            xt = np.r_[x0 + rng.uniform(0.001, 0.03, 3), np.arange(x0 + 0.04, x0 + going_m - 0.04, 0.03),
                       x0 + going_m - rng.uniform(0.001, 0.03, 3)]
            pts.append(np.column_stack([xt, np.full(xt.size, y), z0 + rng.normal(0, 0.001, xt.size)]))
            true.append(np.full(xt.size, C.TREAD))
    xyz = np.round(np.concatenate(pts), 3)
    return xyz, np.concatenate(true)


def test_stair_corners_go_to_the_nearer_surface():
    """A point at a nosing or a face's foot goes to the face or the level it is nearer to,
    each distance in that surface's scatter; points away from the corners keep their class.
    A height rule alone (within 1.5 cm of a level: tread) gets most corners wrong."""
    from urban_ground.core.classify.stair_corners import refine_stair_corners

    rng = np.random.default_rng(21)
    xyz, true = _corner_flight(rng)
    levels = np.r_[0.0, np.cumsum((0.15, 0.17, 0.16))]
    near_level = np.min(np.abs(xyz[:, 2][:, None] - levels[None, :]), axis=1) < 0.015
    cls = np.where(true == C.SIDEWALK, C.SIDEWALK, np.where(near_level, C.TREAD, C.RISER)).astype(np.uint8)
    cls[(true == C.SIDEWALK) & (xyz[:, 0] > 0.965)] = C.RISER  # the pavement at the first foot
    new = refine_stair_corners(xyz, cls, C.TREAD, C.RISER, floor_codes=(C.SIDEWALK,))
    corner = np.min(np.abs(xyz[:, 2][:, None] - levels[None, :]), axis=1) < 0.015
    corner &= np.min(np.abs(xyz[:, 0][:, None] - (1.0 + 0.3 * np.arange(3))[None, :]), axis=1) < 0.04
    before, after = (cls != true)[corner].sum(), (new != true)[corner].sum()
    assert before > 100 and after < 0.4 * before, (before, after)
    far = ~corner & np.isin(true, (C.TREAD, C.RISER))
    assert (new[far] == cls[far]).all()
    assert (new[true == C.SIDEWALK] != C.TREAD).all()  # the pavement's points go back to it
    assert (new[(true == C.SIDEWALK) & (xyz[:, 0] > 0.965)] == C.SIDEWALK).mean() > 0.8


def test_stair_corners_leave_corners_of_two_faces_and_bad_input():
    from urban_ground.core.classify.stair_corners import refine_stair_corners

    rng = np.random.default_rng(3)
    # two faces meeting at a right angle (x = 0 and y = 0) with a level at their foot: the
    # riser points around a corner point do not line up, so nothing is decided there
    a = np.column_stack([rng.normal(0, 0.004, 200), rng.uniform(0, 0.25, 200), rng.uniform(0.0, 0.15, 200)])
    b = np.column_stack([rng.uniform(0, 0.25, 200), rng.normal(0, 0.004, 200), rng.uniform(0.0, 0.15, 200)])
    floor = np.column_stack([rng.uniform(-0.25, 0, 200), rng.uniform(-0.25, 0, 200), rng.normal(0, 0.001, 200)])
    xyz = np.vstack([a, b, floor])
    cls = np.repeat([C.RISER, C.RISER, C.TREAD], 200).astype(np.uint8)
    new = refine_stair_corners(xyz, cls, C.TREAD, C.RISER)
    at_corner = np.linalg.norm(xyz[:, :2], axis=1) < 0.03
    assert (new[at_corner] == cls[at_corner]).all()
    assert (refine_stair_corners(xyz, np.full(600, C.TREAD, np.uint8), C.TREAD, C.RISER) == C.TREAD).all()
    with pytest.raises(ValueError):
        refine_stair_corners(xyz[:, :2], cls, C.TREAD, C.RISER)
    with pytest.raises(ValueError):
        refine_stair_corners(xyz, cls, C.TREAD, C.RISER, radius_m=0)


def test_relabel_numbers_regions_by_decreasing_size_and_drops_small_ones():
    """Labels 0..R-1 by decreasing size, ties in the order of the old labels, regions under
    min_points and the excluded points -1; any label values (gaps, large ids)."""
    from urban_ground.core.classify.segmentation import relabel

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


def test_stair_corners_pool_the_scatter_per_stair():
    """With the stairs given (their regions), a stair's corners depend on its own points
    only: a far, noisier flight elsewhere in the cloud (or in another tile) changes nothing."""
    from urban_ground.core.classify.stair_corners import refine_stair_corners

    def height_rule(xyz, true):
        levels = np.r_[0.0, np.cumsum((0.15, 0.17, 0.16))]
        near = np.min(np.abs(xyz[:, 2][:, None] - levels[None, :]), axis=1) < 0.015
        return np.where(true == C.SIDEWALK, C.SIDEWALK, np.where(near, C.TREAD, C.RISER)).astype(np.uint8)

    a_xyz, a_true = _corner_flight(np.random.default_rng(21))
    b_xyz, b_true = _corner_flight(np.random.default_rng(22), face_sigma_m=0.015)
    b_xyz = b_xyz + [20.0, 0.0, 0.0]
    xyz, true = np.vstack([a_xyz, b_xyz]), np.r_[a_true, b_true]
    cls = height_rule(xyz, true)
    groups = np.repeat([0, 1], [len(a_xyz), len(b_xyz)])
    alone = refine_stair_corners(a_xyz, cls[:len(a_xyz)], C.TREAD, C.RISER, floor_codes=(C.SIDEWALK,),
                                 groups=groups[:len(a_xyz)])
    both = refine_stair_corners(xyz, cls, C.TREAD, C.RISER, floor_codes=(C.SIDEWALK,), groups=groups)
    np.testing.assert_array_equal(both[:len(a_xyz)], alone)
    # pooled over the whole cloud instead, the noisy flight's scatter moves the first's answer
    whole = refine_stair_corners(xyz, cls, C.TREAD, C.RISER, floor_codes=(C.SIDEWALK,))
    assert (whole[:len(a_xyz)] != alone).sum() > 5, (whole[:len(a_xyz)] != alone).sum()


def test_small_pages_turns_numpys_huge_page_request_off_only_while_running(monkeypatch):
    """core.parallel.small_pages: numpy's switch is off inside (nested blocks and threads
    counted), back to what it was after, and left alone when the user set the variable."""
    import threading

    from urban_ground.core import parallel

    switch = parallel._madvise_switch()
    if switch is None:
        pytest.skip("this numpy has no huge page switch")
    monkeypatch.delenv("NUMPY_MADVISE_HUGEPAGE", raising=False)

    def state():
        before = switch(True)
        switch(before)
        return bool(before)

    original = switch(True)
    try:
        seen = []
        with parallel.small_pages():
            seen.append(state())
            with parallel.small_pages():
                seen.append(state())
            seen.append(state())  # the inner block's end does not turn it back on
            inside = threading.Event()
            leave = threading.Event()

            def other():
                with parallel.small_pages():
                    inside.set()
                    leave.wait(5)

            t = threading.Thread(target=other)
            t.start()
            inside.wait(5)
        seen.append(state())  # another thread's block still runs
        leave.set()
        t.join()
        assert seen == [False, False, False, False]
        assert state() is True
        monkeypatch.setenv("NUMPY_MADVISE_HUGEPAGE", "1")
        with parallel.small_pages():
            assert state() is True
    finally:
        switch(original)


_HEAP_CHILD = r"""
import json, os, sys
import numpy as np
from urban_ground.core import parallel


def in_heap(address):
    with open("/proc/self/maps") as fh:
        for line in fh:
            if line.rstrip().endswith("[heap]"):
                lo, hi = (int(v, 16) for v in line.split()[0].split("-"))
                if lo <= address < hi:
                    return True
    return False


def rss_mb():
    with open("/proc/self/status") as fh:
        return next(int(line.split()[1]) for line in fh if line.startswith("VmRSS")) / 1024


size = 6_000_000  # float64: 48 MB, above glibc's largest mmap threshold (32 MB)
out = {"glibc": parallel._libc is not None, "before": in_heap(np.empty(size).ctypes.data), "rss_before": rss_mb()}
with parallel.reused_heap():
    with parallel.reused_heap():
        out["nested"] = in_heap(np.empty(size).ctypes.data)
    big = np.ones(40_000_000)  # 320 MB, touched
    out["inside"] = in_heap(big.ctypes.data)
    out["rss_inside"] = rss_mb()
    del big
out["rss_after"] = rss_mb()
print(json.dumps(out))
"""


def _heap_child(**env):
    import json
    import subprocess
    import sys

    clean = {k: v for k, v in os.environ.items() if not k.startswith("MALLOC_") and k != "GLIBC_TUNABLES"}
    clean.update(env, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    run = subprocess.run([sys.executable, "-c", _HEAP_CHILD], env=clean, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout.strip().splitlines()[-1])


def test_reused_heap_serves_large_arrays_from_the_heap_only_while_running():
    """core.parallel.reused_heap, in a fresh interpreter: a 48 MB array is a fresh mapping
    before (glibc's default above its mmap threshold) and comes from the heap inside
    (nested blocks counted), and what the block freed goes back to the system after it;
    a user's MALLOC_ setting leaves glibc alone."""
    if not os.path.exists("/proc/self/maps"):
        pytest.skip("no /proc")
    out = _heap_child()
    if not out["glibc"]:
        pytest.skip("not glibc")
    assert not out["before"] and out["nested"] and out["inside"]
    assert out["rss_inside"] > out["rss_before"] + 250
    assert out["rss_after"] < out["rss_before"] + 60, out  # malloc_trim gave the 320 MB back
    mine = _heap_child(MALLOC_MMAP_MAX_="65536")
    assert not mine["before"] and not mine["nested"] and not mine["inside"]


def test_regions_under_trajectory_are_those_of_a_brute_force_search():
    """refine.regions_under_trajectory against every (sample, point) distance, on a
    trajectory that drives out and back (more samples in reach than the first query asks
    for), with a car hood beside it and a bridge deck above it that are not road."""
    from scipy.spatial.distance import cdist

    rng = np.random.default_rng(7)
    n = 40_000
    xy = rng.uniform([0, -6], [40, 6], (n, 2))
    labels = (np.floor(xy[:, 0] / 2).astype(np.int32) * 3 + np.digitize(xy[:, 1], [-2.0, 2.0])).astype(np.int32)
    z = rng.normal(0, 0.005, n)
    hood = (np.abs(xy[:, 1] - 1.6) < 0.4) & (xy[:, 0] > 10) & (xy[:, 0] < 14)
    z[hood] = 0.9
    labels[hood] = 100
    deck = (xy[:, 0] > 30) & (np.abs(xy[:, 1]) < 1.0)
    z[deck] = 2.5  # above the scanner: never under it
    labels[deck] = 101
    labels[rng.random(n) < 0.02] = -1
    xyz = np.column_stack([xy, z])
    out = np.column_stack([np.linspace(0, 40, 30), np.full(30, 0.3), np.full(30, 2.0)])
    back = np.column_stack([np.linspace(40, 0, 30), np.full(30, -0.3), np.full(30, 2.0)])
    trajectory = np.vstack([out, back])
    candidate = np.ones(int(labels.max()) + 1, dtype=bool)
    radius_m, step_m, depth_m, band_m = 1.5, 0.5, 1.2, 0.5
    got = refine.regions_under_trajectory(xyz, labels, candidate, trajectory, radius_m, step_m, depth_m, band_m)

    station = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(trajectory[:, :2], axis=0), axis=1))])
    at = np.unique(np.concatenate([np.arange(0.0, station[-1], step_m), [station[-1]]]))
    samples = np.column_stack([np.interp(at, station, trajectory[:, i]) for i in range(3)])
    pts = np.flatnonzero(labels >= 0)
    near = cdist(samples[:, :2], xyz[pts, :2]) <= radius_m
    lowest = np.where(near, xyz[pts, 2][None, :], np.inf).min(axis=1)
    kept = near & (xyz[pts, 2][None, :] < lowest[:, None] + band_m) & (xyz[pts, 2][None, :] < samples[:, 2:3] - depth_m)
    expected = np.unique(labels[pts[kept.any(axis=0)]])
    assert 100 not in expected and 101 not in expected and len(expected) > 10
    np.testing.assert_array_equal(got, expected)
