"""Tests of core/features/ramps.py: ramps between two levels and curb ramps behind a lowered
curb (slope, length, rise, direction), measured on constructed scenes; ramp_issues at each
standard's slope table."""
import numpy as np
import pytest

from urban_ground.core import classes as C
from urban_ground.core.features import extract_features, load_standard
from urban_ground.core.features.ramps import ramp_issues
from urban_ground.core.features.standards import STANDARD_IDS
from urban_ground.tests.features.scenes import (
    CURB_H,
    LOW_H,
    angle_diff,
    curb_scene,
    horizontal,
    stair_scene,
    to_world,
    within,
)


@pytest.mark.parametrize("curb_h, low_h, dip_m", [(CURB_H, LOW_H, 1.5), (0.04, 0.01, 0.4)])
def test_curb_ramp_slope(curb_h, low_h, dip_m):
    """The curb ramp behind the lowered stretch: its slope relative to the sidewalk's
    2 % cross slope, to 1 percentage point, for a long dip (0.11 m over 1.5 m) and a
    short one (3 cm over 0.4 m, where a line fitted to the sidewalk beyond 1.5 m and the
    dip's low points read about half the slope)."""
    ramps = [r for r in extract_features(*curb_scene(7, curb_h=curb_h, low_h=low_h, dip_m=dip_m), "iso21542")["ramps"]
             if r["kind"] == "curb_ramp"]
    assert len(ramps) == 1, [(r["running_slope_pct"], r["length_m"]) for r in ramps]
    expected = 100 * (curb_h - low_h) / dip_m
    assert within(ramps[0]["running_slope_pct"], expected, 1.0), (ramps[0]["running_slope_pct"], expected)
    assert within(ramps[0]["length_m"], dip_m, 0.15), ramps[0]["length_m"]


RAMP_SLOPE, RAMP_LEN, RAMP_W = 0.08, 6.0, 1.5


def ramp_scene(seed, azimuth_deg=20.0):
    """An 8 % ramp 6 m long and 1.5 m wide (class ramp) between two sidewalk levels."""
    rng = np.random.default_rng(seed)
    rise = RAMP_SLOPE * RAMP_LEN
    parts = [
        (horizontal(rng, -2.0, 0.0, -0.5, RAMP_W + 0.5, lambda u, v: 0 * u), C.SIDEWALK),
        (horizontal(rng, 0.0, RAMP_LEN, 0.0, RAMP_W, lambda u, v: RAMP_SLOPE * u), C.RAMP),
        (horizontal(rng, RAMP_LEN, RAMP_LEN + 2.0, -0.5, RAMP_W + 0.5, lambda u, v: 0 * u + rise), C.SIDEWALK),
    ]
    return to_world(parts, azimuth_deg, offset=(-4.0, 6.0))


def test_ramp_between_levels():
    azimuth = 20.0
    xyz, cls = ramp_scene(seed=21, azimuth_deg=azimuth)
    ramps = [r for r in extract_features(xyz, cls, "iso21542")["ramps"] if r["kind"] == "ramp"]
    assert len(ramps) == 1, ramps
    r = ramps[0]
    assert within(r["running_slope_pct"], 100 * RAMP_SLOPE, 1.0)
    assert within(r["length_m"], RAMP_LEN, 0.3)
    assert within(r["rise_m"], RAMP_SLOPE * RAMP_LEN, 0.05)
    assert r["cross_slope_pct"] < 1.0
    assert angle_diff(r["ascent_azimuth_deg"], azimuth) <= 5.0
    # ISO 21542 allows 5 % over a 6 m run: this one is too steep
    assert r["compliant"] == 0 and r["wheelchair"] == "no"


def test_azimuth_in_range_near_north():
    # these seeds put the measured direction a few hundredths of a degree west of north
    stair = extract_features(*stair_scene(seed=1, azimuth_deg=0.0))["stairs"][0]
    ramp = [r for r in extract_features(*ramp_scene(seed=20, azimuth_deg=0.0))["ramps"] if r["kind"] == "ramp"][0]
    assert angle_diff(stair["ascent_azimuth_deg"], 0.0) <= 5.0 and angle_diff(ramp["ascent_azimuth_deg"], 0.0) <= 5.0
    assert 0.0 <= stair["ascent_azimuth_deg"] < 360.0, stair["ascent_azimuth_deg"]
    assert 0.0 <= ramp["ascent_azimuth_deg"] < 360.0, ramp["ascent_azimuth_deg"]


def _ramp_rec(std, length, slope):
    return {"kind": "ramp", "length_m": length, "running_slope_pct": slope, "cross_slope_pct": 0.5,
            "width_m": std.value("ramp_width_min_m") + 0.3, "rise_m": length * slope / 100}


@pytest.mark.parametrize("std_id", STANDARD_IDS)
def test_ramp_slope_threshold(std_id):
    std = load_standard(std_id)
    rise_max = std.value("ramp_rise_max_m")
    checked = 0
    prev = 0.0
    for row in std.ramp_table:
        # a run in the middle of the row's length range, and one just short of its end
        for length in (0.5 * (prev + row.max_length_m), row.max_length_m - 0.05):
            limit = std.ramp_max_slope_pct(length)
            assert limit == pytest.approx(row.max_slope_pct)
            if length * (limit + 0.05) / 100 > rise_max:
                continue  # the rise alone would fail; the slope is not what is tested here
            assert ramp_issues(_ramp_rec(std, length, limit - 0.05), std) == []
            fail = ramp_issues(_ramp_rec(std, length, limit + 0.05), std)
            assert len(fail) == 1 and "running slope" in fail[0], fail
            checked += 1
        prev = row.max_length_m
    assert checked >= len(std.ramp_table)
    # the same slope over a run just longer than the first row falls under a stricter row
    first = std.ramp_table[0]
    longer = first.max_length_m + 0.05
    assert std.ramp_max_slope_pct(longer) < first.max_slope_pct
    fail = ramp_issues(_ramp_rec(std, longer, first.max_slope_pct - 0.05), std)
    assert any("running slope" in f for f in fail), fail
    # longer than the table: no slope is a compliant ramp run
    assert std.ramp_max_slope_pct(std.ramp_table[-1].max_length_m + 1.0) == 0.0
