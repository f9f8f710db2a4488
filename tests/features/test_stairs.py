"""Tests of core/features/stairs.py: the stairs layer (steps, riser heights, tread depths,
width, direction) measured on constructed flights, straight and L-shaped, with treads and
risers unseen or misclassified; stair_issues at each standard's thresholds."""
import numpy as np
import pytest

from urban_ground.core import classes as C
from urban_ground.core.features import extract_features, load_standard
from urban_ground.core.features.stairs import stair_issues
from urban_ground.core.features.standards import STANDARD_IDS
from urban_ground.tests.features.scenes import (
    EPS,
    N_STEPS,
    RISER,
    STAIR_W,
    TREAD,
    angle_diff,
    face_v,
    horizontal,
    stair_scene,
    to_world,
    vertical_rect,
    within,
)


@pytest.mark.parametrize("azimuth", [0.0, 30.0])
def test_straight_stair(azimuth):
    xyz, cls = stair_scene(seed=1 + int(azimuth), azimuth_deg=azimuth)
    layers = extract_features(xyz, cls, "iso21542")
    stairs = layers["stairs"]
    assert len(stairs) == 1, [s["step_count"] for s in stairs]
    s = stairs[0]
    assert s["step_count"] == N_STEPS
    assert within(s["riser_height_m"], RISER, 0.01), s["riser_heights_m"]
    assert within(s["riser_min_m"], RISER, 0.015), s["riser_heights_m"]
    assert within(s["riser_max_m"], RISER, 0.015), s["riser_heights_m"]
    assert within(s["tread_depth_m"], TREAD, 0.02), s["tread_depths_m"]
    assert within(s["width_m"], STAIR_W, 0.10)
    assert within(s["total_rise_m"], N_STEPS * RISER, 0.02)
    assert angle_diff(s["ascent_azimuth_deg"], azimuth) <= 5.0, s["ascent_azimuth_deg"]
    assert s["incline"] == "up" and s["highway"] == "steps"
    steps = [t for t in layers["steps"] if t["stair_fid"] == 1]
    assert len(steps) in (N_STEPS - 1, N_STEPS), len(steps)
    # treads numbered from the bottom, each a riser above the one below
    z = [t["level_z_m"] for t in sorted(steps, key=lambda t: t["step_index"])]
    assert np.all(np.diff(z) > RISER - 0.02)
    # 7 risers of 0.16 m and treads of 0.30 m, 1.5 m wide: ISO 21542 passes
    assert s["compliant"] == 1, s["issues"]


def l_stair_scene(seed, azimuth_deg, n1=3, n2=5, width=1.4):
    """An L-shaped stair: n1 risers up along u, a square landing (width x width), then
    n2 risers up along v (a right turn), sidewalks at the foot and at the top."""
    rng = np.random.default_rng(seed)
    u_land = (n1 - 1) * TREAD  # the landing starts where flight 1's last riser stands
    z_land = n1 * RISER
    parts = [(horizontal(rng, -1.5, 0.0, -0.5, width + 0.5, lambda u, v: 0 * u), C.SIDEWALK)]
    for k in range(n1):
        parts.append((vertical_rect(rng, k * TREAD, 0.0, width, k * RISER, (k + 1) * RISER), C.RISER))
    for k in range(1, n1):
        parts.append((horizontal(rng, (k - 1) * TREAD, k * TREAD, 0.0, width,
                                 lambda u, v, z=k * RISER: 0 * u + z), C.TREAD))
    parts.append((horizontal(rng, u_land, u_land + width, 0.0, width, lambda u, v: 0 * u + z_land), C.TREAD))
    for j in range(n2):
        z0 = z_land + j * RISER
        parts.append((face_v(rng, width + j * TREAD, u_land, u_land + width, lambda v, z=z0: 0 * v + z,
                             lambda v, z=z0 + RISER: 0 * v + z), C.RISER))
    for j in range(1, n2):
        parts.append((horizontal(rng, u_land, u_land + width, width + (j - 1) * TREAD, width + j * TREAD,
                                 lambda u, v, z=z_land + j * RISER: 0 * u + z), C.TREAD))
    top_v = width + (n2 - 1) * TREAD
    parts.append((horizontal(rng, u_land - 0.5, u_land + width + 0.5, top_v, top_v + 1.5,
                             lambda u, v: 0 * u + (n1 + n2) * RISER), C.SIDEWALK))
    return to_world(parts, azimuth_deg, (2.0, 1.0))


@pytest.mark.parametrize("azimuth", [0.0, 250.0])
def test_l_shaped_stair(azimuth):
    """Both flights' risers count; the turn is a landing, not a tread; each flight is
    as wide as its risers."""
    xyz, cls = l_stair_scene(seed=3 + int(azimuth), azimuth_deg=azimuth)
    stairs = extract_features(xyz, cls, "iso21542")["stairs"]
    assert len(stairs) == 1, [s["step_count"] for s in stairs]
    s = stairs[0]
    assert s["step_count"] == 8, s["riser_heights_m"]
    assert s["max_flight_steps"] == 5, s["tread_depths_m"]
    assert within(s["riser_height_m"], RISER, 0.005), s["riser_heights_m"]
    assert within(s["tread_depth_m"], TREAD, 0.01), s["tread_depths_m"]
    assert within(s["tread_max_m"], TREAD, 0.02), s["tread_depths_m"]
    assert within(s["width_m"], 1.4, 0.10), s["width_m"]
    assert within(s["total_rise_m"], 8 * RISER, 0.02)
    assert angle_diff(s["ascent_azimuth_deg"], azimuth) <= 5.0, s["ascent_azimuth_deg"]


def _stair_parts(rng, hidden_tread=(), mislabelled_band=None, hidden_riser=()):
    """The parts of stair_scene (u, v, z; not placed), optionally without the points of
    some treads and risers (hidden from the scanner) and with a band of every riser (z
    from its foot, m) classified as tread."""
    top_z = N_STEPS * RISER
    run = (N_STEPS - 1) * TREAD
    parts = [(horizontal(rng, -2.0, 0.0, -1.0, STAIR_W + 1.0, lambda u, v: 0 * u), C.SIDEWALK),
             (horizontal(rng, run, run + 2.0, -1.0, STAIR_W + 1.0, lambda u, v: 0 * u + top_z), C.SIDEWALK)]
    for k in range(N_STEPS):
        p = vertical_rect(rng, k * TREAD, 0.0, STAIR_W, k * RISER, (k + 1) * RISER)
        if k in hidden_riser:
            continue
        if mislabelled_band is None:
            parts.append((p, C.RISER))
        else:
            rel = p[:, 2] - k * RISER
            band = (rel >= mislabelled_band[0]) & (rel <= mislabelled_band[1])
            parts += [(p[~band], C.RISER), (p[band], C.TREAD)]
    for k in range(1, N_STEPS):
        if k not in hidden_tread:
            parts.append((horizontal(rng, (k - 1) * TREAD, k * TREAD, 0.0, STAIR_W,
                                     lambda u, v, z=k * RISER: 0 * u + z), C.TREAD))
    return parts


@pytest.mark.parametrize("hidden_tread, hidden_riser", [((3,), ()), ((3, 4), (2,))])
def test_stair_with_a_tread_not_seen(hidden_tread, hidden_riser):
    """Treads no scan line reached (and a riser between them): the risers between the
    levels seen still count, each its own height, and every tread keeps its depth (the
    faces seen take their own places among the risers, the unseen one its own)."""
    parts = _stair_parts(np.random.default_rng(5), hidden_tread=hidden_tread, hidden_riser=hidden_riser)
    s = extract_features(*to_world(parts, 40.0), "iso21542")["stairs"][0]
    assert s["step_count"] == N_STEPS, s["riser_heights_m"]
    assert within(s["riser_max_m"], RISER, 0.01), s["riser_heights_m"]
    assert within(s["tread_depth_m"], TREAD, 0.01), s["tread_depths_m"]
    assert within(s["tread_min_m"], TREAD, 0.02) and within(s["tread_max_m"], TREAD, 0.02), s["tread_depths_m"]


@pytest.mark.parametrize("band", [(0.05, 0.11), (0.12, 0.16)])
def test_stair_riser_points_classified_as_tread(band):
    """A band of every riser classified as tread (halfway up; the top rows) is no level
    of its own: the steps stay 7 of 0.16 m."""
    xyz, cls = to_world(_stair_parts(np.random.default_rng(6), mislabelled_band=band), 10.0)
    stairs = extract_features(xyz, cls, "iso21542")["stairs"]
    assert len(stairs) == 1
    s = stairs[0]
    assert s["step_count"] == N_STEPS, s["riser_heights_m"]
    assert within(s["riser_min_m"], RISER, 0.01) and within(s["riser_max_m"], RISER, 0.01), s["riser_heights_m"]
    assert within(s["tread_depth_m"], TREAD, 0.01), s["tread_depths_m"]


def test_stair_foot_on_a_sloping_sidewalk():
    """A stair set into a sidewalk that rises 6 % along its ascent, beside it too: the
    bottom riser is measured from the sidewalk in front of it, not from all the ground
    near the stair (which beside its upper steps is higher)."""
    rng = np.random.default_rng(7)
    slope = 0.06
    run = (N_STEPS - 1) * TREAD
    parts = _stair_parts(rng)
    parts[0] = (horizontal(rng, -2.0, 0.0, -1.0, STAIR_W + 1.0, lambda u, v: slope * u), C.SIDEWALK)
    for v0, v1 in ((-1.0, -0.02), (STAIR_W + 0.02, STAIR_W + 1.0)):
        parts.append((horizontal(rng, 0.0, run, v0, v1, lambda u, v: slope * u), C.SIDEWALK))
    xyz, cls = to_world(parts, 0.0)
    s = extract_features(xyz, cls, "iso21542")["stairs"][0]
    assert s["step_count"] == N_STEPS, s["riser_heights_m"]
    assert within(s["riser_heights_m"][0], RISER, 0.01), s["riser_heights_m"]


def _stair_rec(std, **kw):
    v = std.value
    riser = 0.5 * (v("riser_min_m") + v("riser_max_m"))
    tread = v("tread_min_m") + 0.04
    n = int(max(v("steps_per_flight_min"), 4))
    rec = {"riser_min_m": riser, "riser_max_m": riser, "tread_min_m": tread, "tread_max_m": tread,
           "step_count": n, "max_flight_steps": n, "width_m": v("stair_width_min_m") + 0.3}
    rec.update(kw)
    return rec


@pytest.mark.parametrize("std_id", STANDARD_IDS)
def test_stair_thresholds(std_id):
    std = load_standard(std_id)
    assert stair_issues(_stair_rec(std), std) == []
    r = std.value("riser_max_m")
    assert stair_issues(_stair_rec(std, riser_min_m=r - EPS, riser_max_m=r - EPS), std) == []
    fail = stair_issues(_stair_rec(std, riser_min_m=r + EPS, riser_max_m=r + EPS), std)
    assert len(fail) == 1 and "riser" in fail[0], fail
    t = std.value("tread_min_m")
    assert stair_issues(_stair_rec(std, tread_min_m=t + EPS, tread_max_m=t + EPS), std) == []
    fail = stair_issues(_stair_rec(std, tread_min_m=t - EPS, tread_max_m=t - EPS), std)
    assert len(fail) == 1 and "tread" in fail[0], fail
