"""Tests of core/features/curbs.py: the curbs layer's raised and lowered stretches (kerb type,
length, height, wheelchair access) on a constructed curb lowered over part of its length."""
import pytest

from urban_ground.core.features import extract_features, load_standard
from urban_ground.tests.features.scenes import CURB_H, CURB_LEN, LOW_A, LOW_B, RAMP_X, curb_scene, within


def _curb_stretches(seed, **scene):
    curbs = extract_features(*curb_scene(seed, **scene), "iso21542")["curbs"]
    summary = [(c["kerb"], c["length_m"], c["height_m"], tuple(round(v, 2) for v in c["geometry"].bounds))
               for c in curbs]
    low = [c for c in curbs if c["kerb"] in ("lowered", "flush")]
    raised = [c for c in curbs if c["kerb"] == "raised"]
    return curbs, low, raised, summary


@pytest.mark.parametrize("seed", [5, 7, 9, 11])
def test_curb_lowered_stretch(seed):
    curbs, low, raised, summary = _curb_stretches(seed)
    assert len(low) == 1, summary
    lo = low[0]
    assert within(lo["length_m"], LOW_B - LOW_A, 1.5), summary
    x0, _, x1, _ = lo["geometry"].bounds
    assert LOW_A <= 0.5 * (x0 + x1) <= LOW_B, summary
    assert x0 >= LOW_A - RAMP_X - 0.5 and x1 <= LOW_B + RAMP_X + 0.5, summary
    assert lo["wheelchair"] == "yes" and lo["barrier"] == 0, summary
    assert lo["height_m"] <= load_standard("iso21542").value("curb_lowered_max_m"), summary
    # raised on both sides of it, impassable
    assert len(raised) == 2, summary
    assert {c["geometry"].bounds[2] <= x0 + 0.05 for c in raised} == {True, False}, summary
    for c in raised:
        assert c["wheelchair"] == "no" and c["barrier"] == 1, summary
        assert within(c["height_max_m"], CURB_H, 0.01), summary
    # together the stretches cover the curb
    assert sum(c["length_m"] for c in curbs) >= CURB_LEN - 1.5, summary
    # last: the raised height is the strictest check
    for c in raised:
        assert within(c["height_m"], CURB_H, 0.01), summary


@pytest.mark.parametrize("seed", [5, 7, 9, 11])
def test_curb_lowered_height_at_the_ramp_foot(seed):
    """A low curb (4 cm, the benchmark's 'lowcurb' streets) lowered to 1 cm at the foot of
    a short curb ramp (0.4 m at 7.5 %): the step is measured at the step, to 5 mm. A line
    fitted to the 0.8 m behind the face, over the ramp's bend, reads about 2 cm."""
    _, low, _, summary = _curb_stretches(seed, curb_h=0.04, low_h=0.01, dip_m=0.4)
    assert len(low) == 1, summary
    assert within(low[0]["height_m"], 0.01, 0.005), summary
