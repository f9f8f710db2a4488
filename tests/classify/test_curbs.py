"""Tests of core/classify/curbs.py: the trajectory frame, curb lines from the road's profiles, faces
refined to the centimetre and the curb-face test (bevel, face column)."""
import numpy as np
import pytest

from urban_ground.core import classes as C
from urban_ground.core.classify import curbs


@pytest.mark.parametrize("height", [0.10, 0.03])
def test_curb_profile_finds_the_curb(height, grid):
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
def test_curb_faces_refined_to_the_centimetre(face_at, grid, wall):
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


def test_curb_face_column_takes_the_foot_of_the_face(grid, wall):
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
