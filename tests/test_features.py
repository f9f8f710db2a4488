"""Accessibility layers (core.features) measured on small clouds of known geometry.

Every scene is built from surfaces sampled on a jittered grid (about 4 cm spacing, a few
millimetres of Gaussian noise across the surface), each point labelled with its true class
(docs/method.md section 2), so the expected attributes are known exactly. No QGIS needed.
"""
import math

import numpy as np
import pytest

from urban_ground.core import classes as C
from urban_ground.core.errors import InputError
from urban_ground.core.features import extract_features, load_standard
from urban_ground.core.features.ramps import ramp_issues
from urban_ground.core.features.sidewalks import sidewalk_issues
from urban_ground.core.features.stairs import stair_issues
from urban_ground.core.features.standards import STANDARD_IDS

SPACING = 0.04
NOISE = 0.0035


# ---------------------------------------------------------------- scene builders

def _grid(rng, a0, a1, b0, b1, spacing=SPACING):
    """Jittered grid over [a0, a1] x [b0, b1] (two 1-d arrays)."""
    a, b = np.meshgrid(np.arange(a0 + spacing / 2, a1, spacing), np.arange(b0 + spacing / 2, b1, spacing),
                       indexing="ij")
    a = a.ravel() + rng.uniform(-0.3, 0.3, a.size) * spacing
    b = b.ravel() + rng.uniform(-0.3, 0.3, b.size) * spacing
    return np.clip(a, a0, a1), np.clip(b, b0, b1)


def horizontal(rng, u0, u1, v0, v1, zf, spacing=SPACING):
    """Surface z = zf(u, v) over the rectangle, noise in z. (N, 3) in (u, v, z)."""
    u, v = _grid(rng, u0, u1, v0, v1, spacing)
    return np.column_stack([u, v, zf(u, v) + rng.normal(0, NOISE, u.size)])


def face_u(rng, u, v0, v1, z0f, z1f, spacing=SPACING):
    """Vertical face at u = const (normal along u), from z0f(v) up to z1f(v); noise along u."""
    probe = np.linspace(v0, v1, 200)
    lo, hi = float(np.min(z0f(probe))), float(np.max(z1f(probe)))
    v, z = _grid(rng, v0, v1, lo, hi + spacing, spacing)
    keep = (z >= z0f(v)) & (z <= z1f(v))
    v, z = v[keep], z[keep]
    return np.column_stack([np.full(v.size, u) + rng.normal(0, NOISE, v.size), v, z])


def face_v(rng, v, u0, u1, z0f, z1f, spacing=SPACING):
    """Vertical face at v = const (normal along v)."""
    p = face_u(rng, v, u0, u1, z0f, z1f, spacing)
    return p[:, [1, 0, 2]]


def vertical_rect(rng, u, v0, v1, z0, z1, spacing=SPACING):
    """A plain rectangle of vertical face at u = const, z0..z1 (noise along u)."""
    v, z = _grid(rng, v0, v1, z0, z1, spacing)
    return np.column_stack([np.full(v.size, u) + rng.normal(0, NOISE, v.size), v, z])


def to_world(parts, azimuth_deg=0.0, offset=(0.0, 0.0)):
    """Concatenate (points (u, v, z), class) parts and place them: u runs toward
    *azimuth_deg* (0 = +y / north, clockwise), v to its right."""
    pts = np.concatenate([p for p, _ in parts])
    cls = np.concatenate([np.full(len(p), c, dtype=np.uint8) for p, c in parts])
    a = math.radians(azimuth_deg)
    along = np.array([math.sin(a), math.cos(a)])
    right = np.array([math.cos(a), -math.sin(a)])
    xy = pts[:, :1] * along + pts[:, 1:2] * right + np.asarray(offset)
    return np.column_stack([xy, pts[:, 2]]), cls


def angle_diff(a, b):
    return abs((a - b + 180.0) % 360.0 - 180.0)


def within(measured, expected, tol):
    """|measured - expected| <= tol; the 1e-9 only absorbs binary rounding of values the
    code rounds to mm (e.g. 3.0 - 2.9 = 0.10000000000000009)."""
    return measured is not None and abs(measured - expected) <= tol + 1e-9


# ---------------------------------------------------------------- 1. stairs

N_STEPS, RISER, TREAD, STAIR_W = 7, 0.16, 0.30, 1.5


def stair_scene(seed, azimuth_deg, offset=(3.0, -2.0)):
    """A straight flight of N_STEPS risers going up along u from a sidewalk to a sidewalk
    level at the top: riser k at u = k * TREAD from k * RISER to (k + 1) * RISER, tread k
    (k = 1..N-1) at z = k * RISER between risers k-1 and k."""
    rng = np.random.default_rng(seed)
    top_z = N_STEPS * RISER
    run = (N_STEPS - 1) * TREAD
    parts = [
        (horizontal(rng, -2.0, 0.0, -1.0, STAIR_W + 1.0, lambda u, v: 0 * u), C.SIDEWALK),
        (horizontal(rng, run, run + 2.0, -1.0, STAIR_W + 1.0, lambda u, v: 0 * u + top_z), C.SIDEWALK),
    ]
    for k in range(N_STEPS):
        parts.append((vertical_rect(rng, k * TREAD, 0.0, STAIR_W, k * RISER, (k + 1) * RISER), C.RISER))
    for k in range(1, N_STEPS):
        parts.append((horizontal(rng, (k - 1) * TREAD, k * TREAD, 0.0, STAIR_W,
                                 lambda u, v, z=k * RISER: 0 * u + z), C.TREAD))
    return to_world(parts, azimuth_deg, offset)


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


# ---------------------------------------------------------------- 2. curbs

CURB_H, LOW_H, CURB_LEN = 0.12, 0.01, 20.0
LOW_A, LOW_B, RAMP_X = 8.5, 11.5, 1.0  # lowered flat part and the transitions' length


def curb_height(x):
    """0.12 m, lowered to 0.01 m over [LOW_A, LOW_B] with linear 1 m transitions."""
    down = np.clip((x - (LOW_A - RAMP_X)) / RAMP_X, 0, 1)
    up = np.clip(((LOW_B + RAMP_X) - x) / RAMP_X, 0, 1)
    return CURB_H - (CURB_H - LOW_H) * np.minimum(down, up)


def curb_scene(seed, curb_h=CURB_H, low_h=LOW_H, dip_m=1.5):
    """Road (y < 0) with 2 % cross fall toward the curb at y = 0, a 3 m sidewalk (y > 0)
    with 2 % cross slope; where the curb is lowered the sidewalk dips to it over *dip_m*
    (a curb ramp, labelled sidewalk); the curb face is labelled curb. Built in the world
    frame directly (x along the curb, y across it)."""
    rng = np.random.default_rng(seed)

    def height(x):
        return curb_h - (curb_h - low_h) * (CURB_H - curb_height(x)) / (CURB_H - LOW_H)

    def sidewalk_z(x, y):
        dip = (curb_h - height(x)) * np.clip(1 - y / dip_m, 0, 1)
        return curb_h + 0.02 * y - dip

    road = horizontal(rng, 0.0, CURB_LEN, -3.0, 0.0, lambda x, y: 0.02 * (-y))
    walk = horizontal(rng, 0.0, CURB_LEN, 0.0, 3.0, sidewalk_z)
    face = face_v(rng, 0.0, 0.0, CURB_LEN, lambda x: 0 * x, height)
    pts = np.concatenate([road, walk, face])
    cls = np.concatenate([np.full(len(road), C.ROAD), np.full(len(walk), C.SIDEWALK),
                          np.full(len(face), C.CURB)]).astype(np.uint8)
    return pts, cls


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


# ---------------------------------------------------------------- 3. sidewalk width

WALK_W, NARROW_W, WALK_LEN = 3.0, 0.9, 12.0
NARROW_A, NARROW_B = 5.0, 7.0


def sidewalk_scene(seed, narrowing):
    """A 3 m sidewalk along x (1 % cross slope) between a road with a 0.12 m curb at y = 0
    and a building wall ('other') at y = 3. With *narrowing*, a block ('other') stands on
    it over x in [5, 7] from y = 0.9 to the wall, leaving 0.9 m."""
    rng = np.random.default_rng(seed)
    zw = lambda x, y: 0.12 + 0.01 * y  # noqa: E731
    parts = [
        (horizontal(rng, 0.0, WALK_LEN, -3.0, 0.0, lambda x, y: 0 * x), C.ROAD),
        (face_v(rng, 0.0, 0.0, WALK_LEN, lambda x: 0 * x, lambda x: 0 * x + 0.12), C.CURB),
        (face_v(rng, WALK_W, 0.0, WALK_LEN, lambda x: 0 * x + zw(0, WALK_W), lambda x: 0 * x + 2.5), C.OTHER),
    ]
    if narrowing:
        for x0, x1 in ((0.0, NARROW_A), (NARROW_B, WALK_LEN)):
            parts.append((horizontal(rng, x0, x1, 0.0, WALK_W, zw), C.SIDEWALK))
        parts.append((horizontal(rng, NARROW_A, NARROW_B, 0.0, NARROW_W, zw), C.SIDEWALK))
        # the block: its face toward the passage, its two ends, its top (1 m high)
        parts.append((face_v(rng, NARROW_W, NARROW_A, NARROW_B, lambda x: zw(x, NARROW_W),
                             lambda x: 0 * x + 1.2), C.OTHER))
        for x in (NARROW_A, NARROW_B):
            parts.append((face_u(rng, x, NARROW_W, WALK_W, lambda y: zw(x, y), lambda y: 0 * y + 1.2), C.OTHER))
        parts.append((horizontal(rng, NARROW_A, NARROW_B, NARROW_W, WALK_W, lambda x, y: 0 * x + 1.2), C.OTHER))
    else:
        parts.append((horizontal(rng, 0.0, WALK_LEN, 0.0, WALK_W, zw), C.SIDEWALK))
    pts = np.concatenate([p for p, _ in parts])
    cls = np.concatenate([np.full(len(p), c, dtype=np.uint8) for p, c in parts])
    return pts, cls


def test_sidewalk_narrowing_not_compliant():
    xyz, cls = sidewalk_scene(seed=11, narrowing=True)
    walks = extract_features(xyz, cls, "iso21542")["sidewalks"]
    assert len(walks) == 1, [(w["area_m2"], w["min_width_m"]) for w in walks]
    w = walks[0]
    # measures 0.80 m, right at the tolerance: see test_sidewalk_bounding_wall_takes_no_width
    assert within(w["min_width_m"], NARROW_W, 0.10), w["min_width_m"]
    nx, _ = w["narrowest_xy"]
    assert NARROW_A - 0.3 <= nx <= NARROW_B + 0.3, w["narrowest_xy"]
    assert w["compliant"] == 0 and "clear width" in w["issues"], w["issues"]


def test_sidewalk_full_width_compliant():
    xyz, cls = sidewalk_scene(seed=12, narrowing=False)
    walks = extract_features(xyz, cls, "iso21542")["sidewalks"]
    assert len(walks) == 1, [(w["area_m2"], w["min_width_m"]) for w in walks]
    w = walks[0]
    # measures 2.90 m, right at the tolerance: see test_sidewalk_bounding_wall_takes_no_width
    assert within(w["min_width_m"], WALK_W, 0.10), w["min_width_m"]
    assert w["compliant"] == 1, w["issues"]
    assert w["wheelchair"] == "yes"


@pytest.mark.parametrize("narrowing", [False, True])
def test_sidewalk_bounding_wall_takes_no_width(narrowing):
    xyz, cls = sidewalk_scene(seed=13, narrowing=narrowing)
    w = extract_features(xyz, cls, "iso21542")["sidewalks"][0]
    # the clear width may lose at most the cell the wall face stands in
    assert within(w["min_width_m"], NARROW_W if narrowing else WALK_W, 0.05), w["min_width_m"]


def _the_one_sidewalk(parts):
    """The sidewalk record of a scene of (points, class) parts; there must be one."""
    xyz = np.concatenate([p for p, _ in parts])
    cls = np.concatenate([np.full(len(p), c, dtype=np.uint8) for p, c in parts])
    walks = extract_features(xyz, cls, "iso21542")["sidewalks"]
    assert len(walks) == 1, [(w["area_m2"], w["surface_min_width_m"]) for w in walks]
    return walks[0]


def test_sidewalk_hidden_behind_a_parked_car_and_under_a_crown():
    """The scanner on the road sees neither the sidewalk behind a car parked at the curb
    nor the ground under a low tree crown: both are bridged, and the sidewalk keeps its
    3 m, where the old closing of the sidewalk alone left a notch 1.8 m deep."""
    rng = np.random.default_rng(14)
    zw = lambda x, y: 0.12 + 0.01 * y  # noqa: E731
    car_x, car_y, shadow_y = (4.0, 8.5), (-1.9, -0.15), 1.8
    crown_x, crown_y = (9.0, 11.0), (0.6, 2.6)
    road = horizontal(rng, 0.0, WALK_LEN, -3.0, 0.0, lambda x, y: 0 * x)
    under_car = (road[:, 0] > car_x[0]) & (road[:, 0] < car_x[1]) & (road[:, 1] > car_y[0])
    walk = horizontal(rng, 0.0, WALK_LEN, 0.0, WALK_W, zw)
    hidden = (((walk[:, 0] > car_x[0] + 0.5) & (walk[:, 0] < car_x[1] - 0.5) & (walk[:, 1] < shadow_y))
              | ((walk[:, 0] > crown_x[0]) & (walk[:, 0] < crown_x[1]) & (walk[:, 1] > crown_y[0])
                 & (walk[:, 1] < crown_y[1])))
    parts = [
        (road[~under_car], C.ROAD),
        (face_v(rng, 0.0, 0.0, WALK_LEN, lambda x: 0 * x, lambda x: 0 * x + 0.12), C.CURB),
        (face_v(rng, WALK_W, 0.0, WALK_LEN, lambda x: 0 * x + zw(0, WALK_W), lambda x: 0 * x + 2.5), C.OTHER),
        (walk[~hidden], C.SIDEWALK),
        # the car: its side toward the scanner, its ends and its roof, 0.3-1.5 m up
        (face_v(rng, car_y[0], *car_x, lambda x: 0 * x + 0.3, lambda x: 0 * x + 1.5), C.OTHER),
        (horizontal(rng, *car_x, *car_y, lambda x, y: 0 * x + 1.5), C.OTHER),
        # the crown: a wavy slab 2.4-2.8 m above the walk (above the 2.2 m headroom)
        (horizontal(rng, *crown_x, *crown_y, lambda x, y: 2.75 + 0.2 * np.sin(3 * x) * np.cos(2 * y)), C.OTHER),
    ]
    for x in car_x:
        parts.append((face_u(rng, x, car_y[0], car_y[1], lambda y: 0 * y + 0.3, lambda y: 0 * y + 1.5), C.OTHER))
    w = _the_one_sidewalk(parts)
    assert within(w["surface_min_width_m"], WALK_W, 0.10), w["surface_min_width_m"]
    assert within(w["min_width_m"], WALK_W, 0.10), w["min_width_m"]
    assert w["unobserved_pct"] > 5.0, w["unobserved_pct"]


def test_sidewalk_behind_a_row_of_cars_on_the_curb_and_a_bench_by_the_wall():
    """A row of cars parked half on the curb hides the curb and 1.8 m of the 3 m sidewalk
    behind each; the curb shows only in the 1 m gaps between them. A bench stands 0.5 m
    from the facade with the ground behind it unseen, and a tree pit's grate holds a few
    stray sidewalk points 6 cm up. The surface is still 3 m wide (the walk runs to its curb
    line, the bench is small and stands on it, the grate is no other level); the old code
    measured about 1.2 m behind the cars."""
    rng = np.random.default_rng(15)
    length = 30.0
    zw = lambda x, y: 0.12 + 0.01 * y  # noqa: E731
    cars = [(1.5 + k * 5.4, 1.5 + k * 5.4 + 4.4) for k in range(5)]
    car_y, shadow_y = (-1.5, 0.4), 1.8
    road = horizontal(rng, 0.0, length, -3.0, 0.0, lambda x, y: 0 * x)
    walk = horizontal(rng, 0.0, length, 0.0, WALK_W, zw)
    curb = face_v(rng, 0.0, 0.0, length, lambda x: 0 * x, lambda x: 0 * x + 0.12)
    under = lambda p, y0, y1: np.any([(p[:, 0] > a) & (p[:, 0] < b) & (p[:, 1] > y0) & (p[:, 1] < y1)  # noqa: E731
                                      for a, b in cars], axis=0)
    bench_x, bench_y = (12.0, 13.6), (WALK_W - 0.55, WALK_W - 0.45)
    behind_bench = (walk[:, 0] > bench_x[0]) & (walk[:, 0] < bench_x[1]) & (walk[:, 1] > bench_y[0] - 0.05)
    parts = [
        (road[~under(road, car_y[0], 0.1)], C.ROAD),
        (curb[~under(curb, -1.0, 1.0)], C.CURB),
        (face_v(rng, WALK_W, 0.0, length, lambda x: 0 * x + zw(0, WALK_W), lambda x: 0 * x + 2.5), C.OTHER),
        (walk[~under(walk, -1.0, shadow_y) & ~behind_bench], C.SIDEWALK),
        # the bench's seat and back, 0.45-0.9 m up
        (face_v(rng, bench_y[0], *bench_x, lambda x: 0 * x + zw(0, bench_y[0]) + 0.45,
                lambda x: 0 * x + zw(0, bench_y[0]) + 0.9), C.OTHER),
        # stray points of a grate 6 cm above the walk
        (np.column_stack([rng.uniform(20.0, 20.2, 6), rng.uniform(2.0, 2.2, 6), np.full(6, zw(0, 2.1) + 0.06)]),
         C.SIDEWALK),
    ]
    for a, b in cars:  # each car's side toward the scanner and its roof, 0.3-1.5 m up
        parts.append((face_v(rng, car_y[0], a, b, lambda x: 0 * x + 0.3, lambda x: 0 * x + 1.5), C.OTHER))
        parts.append((horizontal(rng, a, b, *car_y, lambda x, y: 0 * x + 1.5), C.OTHER))
    w = _the_one_sidewalk(parts)
    assert within(w["surface_min_width_m"], WALK_W, 0.10), w["surface_min_width_m"]
    # its outline too: the cells along both edges count whole (0.2 m of width at most)
    assert within(w["area_m2"], WALK_W * length, 0.2 * length), w["area_m2"]
    assert w["unobserved_pct"] > 15.0, w["unobserved_pct"]
    # the bench narrows the clear width: its seat stands 0.45 m from the wall
    assert within(w["min_width_m"], bench_y[0], 0.10), w["min_width_m"]


# ---------------------------------------------------------------- 4. ramps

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


# ---------------------------------------------------------------- 5. thresholds

EPS = 1e-3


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


def _walk_rec(std, width):
    return {"min_width_m": width, "running_slope_pct": 1.0, "cross_slope_pct": 0.5}


@pytest.mark.parametrize("std_id", STANDARD_IDS)
def test_sidewalk_width_threshold(std_id):
    std = load_standard(std_id)
    w = std.value("walk_clear_width_min_m")
    assert sidewalk_issues(_walk_rec(std, w + EPS), std) == []
    fail = sidewalk_issues(_walk_rec(std, w - EPS), std)
    assert len(fail) == 1 and "clear width" in fail[0], fail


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


# ---------------------------------------------------------------- 6. input errors

def test_no_road_no_sidewalk_raises():
    rng = np.random.default_rng(31)
    xyz, cls = to_world([
        (horizontal(rng, 0.0, 2.0, 0.0, 2.0, lambda u, v: 0 * u), C.OTHER),
        (horizontal(rng, 2.0, 3.0, 0.0, 2.0, lambda u, v: 0.08 * u), C.RAMP),
    ])
    with pytest.raises(InputError):
        extract_features(xyz, cls, "iso21542")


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
