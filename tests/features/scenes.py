"""Builders of the small clouds of known geometry the tests of core/features/ measure
(tests/features/test_<module>.py), and the scenes more than one of those files uses: the
straight stair (stairs, ramps) and the curb with a lowered stretch (curbs, ramps).

Every scene is built from surfaces sampled on a jittered grid (about 4 cm spacing, a few
millimetres of Gaussian noise across the surface), each point labelled with its true class
(docs/method.md section 2), so the expected attributes are known exactly. No QGIS needed.
Every builder draws from the generator or the seed it is given: no module-level random state.
Imported by its package path (``urban_ground.tests.features.scenes``): under pytest's
importlib mode no test folder is on sys.path.
"""
import math

import numpy as np

from urban_ground.core import classes as C

SPACING = 0.04
NOISE = 0.0035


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


#: the margin the threshold tests put on either side of a standard's limit
EPS = 1e-3
