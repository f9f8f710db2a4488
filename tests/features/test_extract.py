"""Tests of core/features/extract.py: extract_features as a whole (a cloud with neither road
nor sidewalk is refused). Each layer's measurements are tested in tests/features/test_<module>.py."""
import numpy as np
import pytest

from urban_ground.core import classes as C
from urban_ground.core.errors import InputError
from urban_ground.core.features import extract_features
from urban_ground.tests.features.scenes import horizontal, to_world


def test_no_road_no_sidewalk_raises():
    rng = np.random.default_rng(31)
    xyz, cls = to_world([
        (horizontal(rng, 0.0, 2.0, 0.0, 2.0, lambda u, v: 0 * u), C.OTHER),
        (horizontal(rng, 2.0, 3.0, 0.0, 2.0, lambda u, v: 0.08 * u), C.RAMP),
    ])
    with pytest.raises(InputError):
        extract_features(xyz, cls, "iso21542")
