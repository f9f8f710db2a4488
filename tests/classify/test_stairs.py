"""Tests of core/classify/stairs.py: stairs from the height map (detect_stairs) on constructed flights."""
import numpy as np
import pytest

from urban_ground.core import classes as C
from urban_ground.core.classify.stairs import detect_stairs


def test_stairs_from_height_map_finds_a_sparse_staircase(stair_cloud):
    rng = np.random.default_rng(5)
    xyz, true = stair_cloud(rng, risers=(0.15, 0.16, 0.15))
    # the pipeline before: the steps are sidewalk or other, no tread or riser yet
    found = detect_stairs(xyz, np.ones(len(xyz), bool), ground=true == C.SIDEWALK)
    assert found.n_stairs == 1 and found.risers_per_stair == [3]
    tread_f1 = 2 * np.sum(found.tread & (true == C.TREAD)) / (found.tread.sum() + (true == C.TREAD).sum())
    riser_f1 = 2 * np.sum(found.riser & (true == C.RISER)) / (found.riser.sum() + (true == C.RISER).sum())
    assert tread_f1 > 0.9, tread_f1
    assert riser_f1 > 0.7, riser_f1
    assert not (found.tread & (true == C.SIDEWALK) & (xyz[:, 0] < 1.5)).any()  # the sidewalk stays


def test_stairs_from_height_map_leave_the_side_faces(stair_cloud):
    """The side faces of a flight stand between two levels too, but beside them, not
    between them. Without the offset test half their points were risers; those of the
    first step (the ground in front and beside, the tread behind) then still were, until
    the climb had to follow the riser contact's main axis (side_max_cos)."""
    rng = np.random.default_rng(5)
    xyz, true = stair_cloud(rng, risers=(0.15, 0.16, 0.15), sides=True)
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


def test_stairs_from_height_map_pavement_sloping_to_the_stair_is_no_riser(stair_cloud):
    """On pavement that slopes down from the stair, the pavement's own level lies lower in
    the cells downhill and the first tread stands above: between a riser's two levels.
    A point on its own cell's level is floor (floor_not_face)."""
    rng = np.random.default_rng(5)
    xyz, true = stair_cloud(rng, risers=(0.15, 0.16, 0.15))
    pavement = (true == C.SIDEWALK) & (xyz[:, 0] < 2.0)
    xyz[pavement, 2] += 0.02 * (xyz[pavement, 0] - 2.0)  # 2 % down from the stair
    found = detect_stairs(xyz, np.ones(len(xyz), bool), ground=true == C.SIDEWALK)
    before = detect_stairs(xyz, np.ones(len(xyz), bool), ground=true == C.SIDEWALK, floor_not_face=False)
    assert found.n_stairs == 1
    assert found.riser[pavement].sum() < 0.5 * before.riser[pavement].sum(), (found.riser[pavement].sum(),
                                                                              before.riser[pavement].sum())
    riser = true == C.RISER
    assert found.riser[riser].sum() == before.riser[riser].sum()


def test_stairs_from_height_map_bridge_treads_broken_by_mixed_cells(stair_cloud):
    """In a sparse recess a tread breaks into pieces narrower than a stair: cells that hold
    a face's points too spread over more than cell_max_spread_m and belong to no level.
    Levels reach over one such cell (reach_cells=2) and the flight is found again."""
    rng = np.random.default_rng(5)
    xyz, true = stair_cloud(rng, risers=(0.15, 0.16, 0.15), width_m=1.6)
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


def test_stairs_from_height_map_join_the_pieces_of_a_tread(stair_cloud):
    """Two cells without a level every 0.4 m cut each tread into pieces 0.2 m long, too
    short for a stair, too far apart for the levels' reach: small levels of one height
    within fragment_reach_cells of each other are one tread."""
    rng = np.random.default_rng(5)
    xyz, true = stair_cloud(rng, risers=(0.15, 0.16, 0.15), width_m=1.6)
    row = (true == C.TREAD) & np.isin(np.floor(xyz[:, 1] / 0.1) % 4, (2, 3))
    extra = xyz[row] + [0.0, 0.0, 0.08]
    xyz, true = np.concatenate([xyz, extra]), np.r_[true, np.full(len(extra), C.OTHER)]
    args = (xyz, np.ones(len(xyz), bool))
    assert detect_stairs(*args, ground=true == C.SIDEWALK, fragment_reach_cells=0).n_stairs == 0
    found = detect_stairs(*args, ground=true == C.SIDEWALK)
    assert found.n_stairs == 1
    assert found.riser[true == C.RISER].mean() > 0.5
    assert (found.riser | found.tread)[true == C.SIDEWALK].mean() < 0.02


def test_stairs_from_height_map_the_foot_of_a_wall_is_no_riser(stair_cloud):
    """A porch with a facade behind it: the porch's points at the facade's foot have face
    points straight above them, as a riser's foot row has, but the face goes up higher
    than any riser (wall_foot)."""
    rng = np.random.default_rng(5)
    xyz, true = stair_cloud(rng, risers=(0.15, 0.16, 0.15))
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


def test_stairs_from_height_map_terrace_behind_the_top_riser_is_no_riser(stair_cloud):
    """The flight of stair_cloud climbs to a terrace that goes on: its level is no stair
    level, so its first scan lines behind the top riser stood above the top tread, with no
    level over them, like the face of a top riser whose upper level was not seen. A point
    on a level of a nearby cell is that level's floor (open_top_off_levels)."""
    rng = np.random.default_rng(5)
    xyz, true = stair_cloud(rng, risers=(0.15, 0.16, 0.15))
    terrace_edge = (true == C.SIDEWALK) & (xyz[:, 0] > 2.6) & (xyz[:, 0] < 2.8)  # the top riser: x = 2.6
    args = (xyz, np.ones(len(xyz), bool))
    before = detect_stairs(*args, ground=true == C.SIDEWALK, open_top_off_levels=False)
    found = detect_stairs(*args, ground=true == C.SIDEWALK)
    assert found.n_stairs == 1 and found.risers_per_stair == [3]
    assert before.riser[terrace_edge].sum() >= 20, before.riser[terrace_edge].sum()
    assert not found.riser[terrace_edge].any()
    riser = true == C.RISER
    assert found.riser[riser].sum() >= before.riser[riser].sum() - 2


def test_stairs_from_height_map_side_faces_lined_up_along_the_climb_are_no_riser(stair_cloud):
    """The side faces of a flight that still pass the climb test (above the first step,
    where the level beside is a tread) line up along the climb in plan; a riser's points
    line up across it (side_wall_min_linearity). The risers are all kept."""
    rng = np.random.default_rng(5)
    xyz, true = stair_cloud(rng, risers=(0.15, 0.16, 0.15), sides=True)
    args = (xyz, np.ones(len(xyz), bool))
    before = detect_stairs(*args, ground=true == C.SIDEWALK, side_wall_min_linearity=None)
    found = detect_stairs(*args, ground=true == C.SIDEWALK)
    side, riser = true == C.OTHER, true == C.RISER
    assert before.riser[side].sum() > 20, before.riser[side].sum()
    assert found.riser[side].sum() < 0.5 * before.riser[side].sum(), (found.riser[side].sum(),
                                                                        before.riser[side].sum())
    assert found.riser[riser].sum() >= 0.99 * before.riser[riser].sum()


def test_stairs_from_height_map_side_walls_of_a_recess_are_no_riser(stair_cloud):
    """A flight between two walls: at the ends of each riser the walls stand between the
    riser's two levels too, but their face goes on above the upper level (wall_face)."""
    rng = np.random.default_rng(5)
    xyz, true = stair_cloud(rng, risers=(0.15, 0.16, 0.15), width_m=1.6)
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


def test_stairs_from_height_map_a_fragment_on_a_face_is_no_riser_end(stair_cloud):
    """A one-cell level in front of a riser (a patch the scanner saw where it missed the
    floor: a recess's corner, a pot) stood between the face points above it and the tread
    below: their levels were the fragment and the upper tread, no riser contact. A riser
    ends at levels of end_min_cells cells or more."""
    rng = np.random.default_rng(5)
    xyz, true = stair_cloud(rng, risers=(0.15, 0.16, 0.15), width_m=1.6)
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


@pytest.mark.parametrize("slope", [0.15, 0.25, 0.4])
def test_stairs_from_height_map_ignores_sloping_ground(slope, stair_cloud):
    rng = np.random.default_rng(6)
    xyz, true = stair_cloud(rng, slope=slope)
    found = detect_stairs(xyz, np.ones(len(xyz), bool), ground=true == C.SIDEWALK)
    assert found.n_stairs == 0 and not found.tread.any()


def test_stairs_from_height_map_bad_input():
    with pytest.raises(ValueError):
        detect_stairs(np.zeros((10, 2)), np.ones(10, bool))
    with pytest.raises(ValueError):
        detect_stairs(np.zeros((10, 3)), np.ones(10, bool), riser_min_m=0.3, riser_max_m=0.2)
    empty = detect_stairs(np.zeros((5, 3)), np.ones(5, bool))
    assert empty.n_stairs == 0 and not empty.tread.any()


def test_stairs_from_height_map_floor_in_front_of_a_face_in_its_cell_is_no_riser():
    """A flight whose first face stands mid-cell (x = 2.05 m, cells of 0.1 m): the floor
    points 2.5-5 cm in front of it share the face's cell, which holds no level; at the floor's
    height with no face above them they are floor, while the face's own foot row stays
    riser."""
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
