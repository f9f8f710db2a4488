"""Tests of core/features/barriers.py: extract_barriers turns a non-compliant stair into a barrier
that carries the rule it fails, or a stair without a ramp nearby into one for want of a ramp."""
import numpy as np

from urban_ground.core.features import load_standard


def test_noncompliant_stair_barrier_carries_the_failed_rule():
    import shapely

    from urban_ground.core.features.barriers import extract_barriers
    from urban_ground.core.features.stairs import stair_failures

    std = load_standard("iso21542")
    rec = {"riser_max_m": 0.16, "riser_min_m": 0.10, "tread_min_m": 0.30, "tread_max_m": 0.30,
           "max_flight_steps": 4, "step_count": 4, "width_m": 1.5, "xy": np.zeros(2)}
    rec["failures"] = stair_failures(rec, std)
    rec["compliant"] = int(not rec["failures"])
    text, value, limit, unit = rec["failures"][0]
    assert value == 0.10 and limit == std.value("riser_min_m") and unit == "m"
    ramp = {"kind": "ramp", "xy": np.array([5.0, 0.0]), "running_slope_pct": 4.0, "slope_limit_pct": 8.0,
            "wheelchair": "yes", "geometry": shapely.Point(5, 0).buffer(1)}
    out = extract_barriers({"stairs": [rec], "ramps": [ramp]}, std)
    stair = [b for b in out if b["source_layer"] == "stairs"]
    assert len(stair) == 1 and stair[0]["reason"] == "noncompliant_stairs"
    assert stair[0]["value"] == 0.1 and stair[0]["limit"] == round(std.value("riser_min_m"), 3)
    # without the ramp nearby the same stair is a barrier for want of a ramp
    out = extract_barriers({"stairs": [rec]}, std)
    assert [b["reason"] for b in out] == ["stairs_without_ramp"]
