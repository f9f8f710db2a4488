"""Tests of core/features/raster.py: dilate_disk, fill_gaps, gaussian_filter and fill_holes give
the very cells scipy.ndimage gives, on random masks of every density (each test seeds its own
generator)."""
import math

import numpy as np
import pytest


@pytest.mark.parametrize("radius", [0.5, 1.0, math.sqrt(2), 2.5, 0.25 / 0.05, 4.999999, 7.3, 12.0, 1.5 / 0.05])
def test_dilate_disk_is_the_distance_transforms_disk(radius):
    """The column-wise disk is the cells that scipy's Euclidean distance transform puts
    within the radius, also for radii that float division leaves just under a whole
    number (1.5 / 0.05 = 29.999999999999996), on masks of every density and at the edges."""
    from scipy import ndimage

    from urban_ground.core.features.raster import dilate_disk, fill_gaps

    rng = np.random.default_rng(int(radius * 1000))
    for _ in range(12):
        shape = tuple(int(v) for v in rng.integers(1, 70, 2))
        mask = rng.random(shape) < rng.choice([0.005, 0.05, 0.4, 0.95])
        mask.flat[rng.integers(mask.size)] = True
        assert np.array_equal(dilate_disk(mask, radius), ndimage.distance_transform_edt(~mask) <= radius)
        # the closing, against its two transforms
        pad = int(np.ceil(radius)) + 1
        padded = np.pad(mask, pad)
        grown = ndimage.distance_transform_edt(~padded) <= radius
        closed = (ndimage.distance_transform_edt(grown) > radius)[pad:-pad, pad:-pad] | mask
        assert np.array_equal(fill_gaps(mask, radius), closed)


@pytest.mark.parametrize("threads", ["2", "3"])
def test_gaussian_filter_in_row_blocks_is_scipys_bit_for_bit(monkeypatch, threads):
    from scipy import ndimage

    from urban_ground.core.features.raster import gaussian_filter

    monkeypatch.setenv("URBAN_GROUND_THREADS", threads)
    rng = np.random.default_rng(7)
    for rows, sigma in ((400, 3.0), (700, 30.0), (250, 30.0), (90, 7.5)):
        image = rng.random((rows, 130)) * (rng.random((rows, 130)) < 0.3)
        assert np.array_equal(gaussian_filter(image, sigma), ndimage.gaussian_filter(image, sigma))


def test_fill_holes_is_scipys_binary_fill_holes():
    from scipy import ndimage

    from urban_ground.core.features.raster import fill_holes

    rng = np.random.default_rng(11)
    for density in (0.0, 0.2, 0.45, 0.6, 0.9, 1.0):
        for _ in range(6):
            shape = tuple(int(v) for v in rng.integers(1, 80, 2))
            mask = rng.random(shape) < density
            assert np.array_equal(fill_holes(mask), ndimage.binary_fill_holes(mask))
    ring = np.zeros((9, 9), bool)
    ring[2:7, 2:7] = True
    ring[3:6, 3:6] = False
    ring[4, 4] = True  # an island in the hole stays, the hole is filled
    assert fill_holes(ring)[2:7, 2:7].all() and not fill_holes(ring)[:2].any()
