"""Fixtures shared by the tests of the classifier's steps (tests/classify/): constructed
stair scenes used by more than one step's tests. The point-cloud builders ``grid`` and
``wall`` and the seeded ``rng`` are in tests/conftest.py."""
import numpy as np
import pytest

from urban_ground.core import classes as C


def make_stair_cloud(rng, risers=(0.15, 0.15, 0.15), tread_m=0.30, width_m=1.6, slope=None, sides=False):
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
            pts.append(np.column_stack([np.full(Z.size, x0), Y.ravel(), Z.ravel()]))
            cls.append(np.full(Z.size, C.RISER))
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


@pytest.fixture
def stair_cloud():
    """``stair_cloud(rng, risers=..., tread_m=..., width_m=..., slope=..., sides=...)`` builds a
    sidewalk with a stair or a sloping bank (see make_stair_cloud); returns xyz, true class."""
    return make_stair_cloud
