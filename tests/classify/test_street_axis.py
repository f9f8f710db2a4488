"""Tests of core/classify/street_axis.py: the street's direction from the ground's curb steps."""
import numpy as np

from urban_ground.core.classify.street_axis import step_orientation, street_direction


def _ground_with_a_curb(rng, azimuth_deg, step_m=0.12, spacing=0.05):
    """Flat ground 20 x 20 m with a curb step along *azimuth_deg* through the origin."""
    x, y = np.meshgrid(np.arange(-10, 10, spacing), np.arange(-10, 10, spacing), indexing="ij")
    x, y = x.ravel(), y.ravel()
    a = np.radians(azimuth_deg)
    offset = -x * np.sin(a) + y * np.cos(a)  # signed distance across the curb
    z = np.where(offset > 0, step_m, 0.0) + rng.normal(0, 0.003, x.size)
    return np.column_stack([x, y, z])


def test_the_steps_run_along_the_curb_whatever_its_direction(rng):
    for azimuth in (0.0, 33.0, 90.0, 141.0):
        xyz = _ground_with_a_curb(rng, azimuth)
        steps = step_orientation(xyz, np.ones(len(xyz), bool))
        found = np.degrees(np.arctan2(steps.along[1], steps.along[0])) % 180
        assert min(abs(found - azimuth), 180 - abs(found - azimuth)) < 2.0, (azimuth, found)
        assert steps.coherence > 0.8


def test_flat_ground_or_a_camber_gives_no_steps(rng):
    x, y = np.meshgrid(np.arange(-10, 10, 0.05), np.arange(-5, 5, 0.05), indexing="ij")
    camber = 0.02 * np.abs(y.ravel())  # a 2 % crown: no step
    xyz = np.column_stack([x.ravel(), y.ravel(), camber + rng.normal(0, 0.003, x.size)])
    steps = step_orientation(xyz, np.ones(len(xyz), bool))
    assert steps.along is None and steps.cells < 20


def test_the_road_axis_is_kept_unless_the_curbs_disagree(rng):
    xyz = _ground_with_a_curb(rng, 0.0)
    steps = step_orientation(xyz, np.ones(len(xyz), bool))
    t = np.linspace(0, 30, 500)
    for road_deg, source in ((5.0, "road"), (30.0, "curbs")):
        a = np.radians(road_deg)
        road_xy = np.column_stack([t * np.cos(a), t * np.sin(a)]) + rng.normal(0, 0.5, (len(t), 2))
        along, got = street_direction(road_xy, steps, min_coherence=0.3, max_disagreement_deg=10.0)
        assert got == source
    # steps that run every way are no evidence
    weak = steps.__class__(steps.along, 0.1, steps.cells)
    assert street_direction(road_xy, weak, 0.3, 10.0)[1] == "road"
