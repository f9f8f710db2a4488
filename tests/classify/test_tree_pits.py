"""Tests of core/classify/tree_pits.py: tree grates around trunks (find_tree_pits)."""
import numpy as np
import pytest

from urban_ground.core import classes as C
from urban_ground.core.classify.normals import knn
from urban_ground.core.classify.tree_pits import find_tree_pits


def test_tree_pits_around_trunks_not_around_poles(grid, rng):
    """A 1.2 m grate 1 cm proud of a pavement with a 2 % cross slope around a trunk is
    other; the pavement around it, and around a pole with no grate, stays sidewalk."""
    def pave(x, y):
        return 0.12 + 0.02 * y

    ground = grid(0, 20, 0, 4, 0.05, z=pave, noise=0.002)
    tree, pole = np.array([6.0, 2.0]), np.array([14.0, 2.0])
    in_plate = (np.abs(ground[:, 0] - tree[0]) < 0.6) & (np.abs(ground[:, 1] - tree[1]) < 0.6)
    plate_z = pave(*tree) + 0.01
    # the grate where it stands above the pavement (uphill the pavement hides it)
    on_plate = in_plate & (plate_z > pave(ground[:, 0], ground[:, 1]))
    ground[on_plate, 2] = plate_z + rng.normal(0, 0.002, on_plate.sum())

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
