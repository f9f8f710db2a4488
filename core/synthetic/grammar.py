"""A layout grammar: kinds of place, their cross-sections, density and scanner, drawn from a seed.

The fixed scene kinds of :mod:`.scenes` are a menu a classifier can be tuned against; the
grammar draws, from one seed, the kind of place and everything about it, so that a benchmark
on fresh seeds measures what the classifier does on places nobody looked at:

- ``pedestrian_area``: no road and no curbs, facades on both sides, stairs (a wide stair up
  to a terrace cut into a retaining wall, entrance and L-shaped stairs, a terrace with a
  ramp), scanned from a backpack or trolley walking a meandering path across it;
- ``dual_carriageway``: a second carriageway beyond a raised median, the vehicle on the
  near one;
- ``sidewalk_scan``: an ordinary street scanned from its sidewalk, by a standing scanner
  (one position: a tripod or a robot that stopped) or walking along it;
- ``street``: an ordinary street driven along, with a random cross-section and density,
  sometimes a single side-looking line scanner, sometimes without a delivered trajectory.

Every draw is made from the generator passed in, in a fixed order, so a seed gives one scene.
Truth follows docs/method.md section 2.3: medians and pedestrian areas are sidewalk; curb is
the face and bevel of a curb stone; a pedestrian area has no curb.
"""
import dataclasses

import numpy as np

from .. import classes as C
from .mesh import Frame
from .scanner import ScannerConfig, scan_heads, scan_static
from .scenes import Layout, StreetBuilder, free_interval

__all__ = ["PLACE_KINDS", "ScanPlan", "RandomLayout", "draw_place_kind", "build_random_layout", "scan_layout"]

#: kind of place -> one-line description
PLACE_KINDS = {
    "pedestrian_area": "a pedestrian area with no road and no curbs, stairs and ramps, scanned from a "
                       "backpack or trolley walking across it",
    "dual_carriageway": "a street with a second carriageway beyond a raised median (sidewalk), driven "
                        "on the near carriageway",
    "sidewalk_scan": "an ordinary street scanned from the sidewalk: one standing position or a walk "
                     "along it",
    "street": "an ordinary street with a random cross-section, lowered stretches and density, driven "
              "along; sometimes a single side-looking line scanner, sometimes no trajectory delivered",
}
_PLACES = tuple(PLACE_KINDS)
#: the range (m) at which a plan's nominal density is reached
_R_REF = 5.0
_STEP = 0.2


@dataclasses.dataclass
class ScanPlan:
    """How a place is scanned.

    Attributes
    ----------
    platform : str
        ``car``, ``backpack``, ``trolley``, ``robot`` or ``tripod``.
    mode : str
        ``drive``, ``walk`` or ``static``.
    config : ScannerConfig
    heads : tuple of (int, float)
        Head number and yaw of its scanning plane (degrees) of the profile scanners.
    theta_range_deg : (float, float)
        Sector of every profile (0 = straight down, +90 = right of the motion).
    azimuth_step_deg : float
        Turn between the profiles of a static scan (0 when moving).
    nominal_density_pts_m2 : float
        Points per square metre at 5 m range facing the scanner.
    trajectory_delivered : bool
        False where the survey comes without its trajectory (the benchmark then gives none).
    """

    platform: str
    mode: str
    config: ScannerConfig
    heads: tuple = ((1, 30.0), (2, -30.0))
    theta_range_deg: tuple = (-180.0, 180.0)
    azimuth_step_deg: float = 0.0
    nominal_density_pts_m2: float = 0.0
    trajectory_delivered: bool = True

    def record(self):
        """The plan as ``objects.json`` keeps it (plain types)."""
        rec = dataclasses.asdict(self)
        rec["heads"] = [list(h) for h in self.heads]
        rec["theta_range_deg"] = list(self.theta_range_deg)
        return rec


@dataclasses.dataclass
class RandomLayout:
    """A drawn place: its layout (mesh, objects, scanner path), scan plan and drawn parameters."""

    layout: Layout
    plan: ScanPlan
    params: dict


def draw_place_kind(rng):
    """The first draw of every random scene: its kind of place (one of :data:`PLACE_KINDS`)."""
    return _PLACES[int(rng.integers(len(_PLACES)))]


# -- scanners ---------------------------------------------------------------------------------------
def _log_uniform(rng, lo, hi):
    return float(np.exp(rng.uniform(np.log(lo), np.log(hi))))


def _profile_plan(rng, platform, mode, speed, heads, theta_range, density, min_range):
    """A moving profile scanner reaching *density* (pts/m2 at 5 m): line spacing and angular step
    share the spacing, with a random anisotropy, within the line rates real heads have."""
    n = len(heads)
    spacing = np.sqrt(n / density)
    aniso = _log_uniform(rng, 0.6, 1.6)
    line_rate = float(np.clip(speed / (aniso * spacing), 5.0, 400.0))
    line_spacing = speed / line_rate
    step = float(np.clip(np.degrees(n / (density * line_spacing) / _R_REF), 0.05, 4.0))
    config = ScannerConfig(speed_mps=speed, line_rate_hz=line_rate, angular_step_deg=step,
                           head_yaw_deg=abs(heads[0][1]), min_range_m=min_range)
    real = n / (line_spacing * np.radians(step) * _R_REF)
    return ScanPlan(platform=platform, mode=mode, config=config, heads=tuple(heads),
                    theta_range_deg=tuple(theta_range), nominal_density_pts_m2=float(real))


def _drive_plan(rng, allow_single):
    """A vehicle: two heads in an X, or (sometimes) one line scanner looking to the right."""
    density = _log_uniform(rng, 30.0, 2000.0)
    speed = float(rng.uniform(4.0, 12.0))
    single = allow_single and rng.random() < 0.35
    if single:
        plan = _profile_plan(rng, "car", "drive", speed, [(1, 0.0)], (-40.0, 150.0), density, 1.0)
        plan.trajectory_delivered = bool(rng.random() < 0.5)
    else:
        yaw = float(rng.uniform(20.0, 40.0))
        plan = _profile_plan(rng, "car", "drive", speed, [(1, yaw), (2, -yaw)], (-180.0, 180.0), density, 1.0)
    return plan, float(rng.uniform(2.0, 2.6))


def _walk_plan(rng):
    """A backpack (two heads in an X at head height) or a trolley (one vertical head, lower)."""
    density = _log_uniform(rng, 60.0, 2000.0)
    if rng.random() < 0.6:
        yaw = float(rng.uniform(30.0, 45.0))
        plan = _profile_plan(rng, "backpack", "walk", float(rng.uniform(0.9, 1.5)), [(1, yaw), (2, -yaw)],
                             (-180.0, 180.0), density, 0.6)
        return plan, float(rng.uniform(1.8, 2.0))
    plan = _profile_plan(rng, "trolley", "walk", float(rng.uniform(0.7, 1.2)), [(1, 0.0)], (-180.0, 180.0),
                         density, 0.5)
    return plan, float(rng.uniform(0.9, 1.3))


def _static_plan(rng):
    """A standing scanner: the same angular step in elevation and azimuth."""
    density = _log_uniform(rng, 300.0, 2000.0)
    step = float(np.degrees(np.sqrt(1.0 / density) / _R_REF))
    platform = "robot" if rng.random() < 0.5 else "tripod"
    config = ScannerConfig(speed_mps=0.0, line_rate_hz=50.0, angular_step_deg=step, head_yaw_deg=0.0,
                           max_range_m=60.0, min_range_m=0.5)
    plan = ScanPlan(platform=platform, mode="static", config=config, heads=((1, 0.0),), azimuth_step_deg=step,
                    nominal_density_pts_m2=density)
    return plan, float(rng.uniform(0.8, 1.2) if platform == "robot" else rng.uniform(1.4, 1.9))


def _length_for(rng, plan, lo, hi):
    """A street length that gives the plan about 0.5-1.1 M points (bounded by *lo*, *hi*)."""
    target = float(rng.uniform(0.4e6, 0.9e6))
    span = plan.theta_range_deg[1] - plan.theta_range_deg[0]
    hit_fraction = 0.5 if span >= 360.0 else 0.8
    per_m = len(plan.heads) * span / plan.config.angular_step_deg * plan.config.line_rate_hz / plan.config.speed_mps
    return float(np.clip(target / (hit_fraction * per_m), lo, hi))


# -- the place builder -----------------------------------------------------------------------------
class PlaceBuilder(StreetBuilder):
    """A :class:`StreetBuilder` with the parts the fixed kinds do not have: pavement without
    curbs, a level change across it by a stair, a far carriageway beyond a median, and a
    random cross-section."""

    #: a level change: the ground from station ``level_x`` on stands ``level_rise`` higher
    level_x = None
    level_rise = 0.0
    #: cars park along side -1's curb: the vehicle drives in the lane beside them
    parked_right = False

    def z_edge(self, x):
        z = super().z_edge(x)
        if self.level_x is None:
            return z
        return z + self.level_rise * (np.asarray(x, dtype=np.float64) >= self.level_x)

    def draw_cross_section(self, widths=(1.5, 6.0), heights=(0.03, 0.20), road=(5.5, 12.0)):
        """Road width, grade, camber, cross slope; each side's curb height, width, facade height."""
        rng = self.rng
        self.Wr = float(rng.uniform(*road))
        self.grade = float(rng.uniform(0.0, 0.05))
        self.camber = float(rng.uniform(0.01, 0.03))
        self.cross = float(rng.uniform(0.005, 0.025))
        for s in (1, -1):
            self.side[s] = {"H": float(rng.uniform(*heights)), "width": float(rng.uniform(*widths)),
                            "lowered": [], "facade_h": float(rng.uniform(6.0, 18.0))}

    def draw_lowered(self, sides=(1, -1)):
        """Zebra crossings (both sides at one station) and driveways, each with its curb ramp."""
        rng = self.rng
        if sides == (1, -1):
            for _ in range(int(rng.integers(0, 3))):
                cw = float(rng.uniform(3.0, 5.0))
                x0 = free_interval(self, 1, cw + 2.0)
                if x0 is None or not self.free(-1, x0, x0 + cw + 2.0):
                    continue
                for s in sides:
                    self._lower(s, x0 + 1.0, x0 + 1.0 + cw, float(rng.uniform(0.0, 0.02)), 1.0,
                                float(rng.uniform(0.06, 0.10)), "crossing")
        for s in sides:
            for _ in range(int(rng.integers(0, 3))):
                w = float(rng.uniform(2.5, 4.0))
                x0 = free_interval(self, s, w + 1.0)
                if x0 is not None:
                    self._lower(s, x0 + 0.5, x0 + 0.5 + w, 0.0, 0.5, 0.08, "flush")

    def _lower(self, s, x0, x1, h, flare, slope, purpose):
        sd = self.side[s]
        rise = sd["H"] - h
        dip = rise / slope if rise > 0.005 else 0.0
        sd["lowered"].append({"x0": x0, "x1": x1, "h": h, "flare": flare, "dip": min(dip, sd["width"] - 1.0),
                              "purpose": purpose})
        self.reserve(s, x0 - flare, x1 + flare)

    def add_open_ground(self, x_range=None, side_x1=None, label_what="pedestrian area"):
        """Pavement without road or curbs over stations *x_range* (default the whole length): the
        middle strip and both sides, all sidewalk; *side_x1* {side: x} ends a side earlier."""
        x0, x1 = x_range or (0.0, self.L)
        hw = self.Wr / 2
        mid = self.new_id()
        self.mesh.add_heightfield(lambda u, v: np.stack([u, v], -1), self.z_road, (x0, x1), (-hw, hw),
                                  _STEP, C.SIDEWALK, mid)
        self.objects["sidewalks"].append({"id": mid, "side": 0, "what": label_what, "width_m": self.Wr,
                                          "min_width_m": self.Wr,
                                          "footprint": [[x0, -hw], [x1, -hw], [x1, hw], [x0, hw]]})
        for s in (1, -1):
            sd = self.side[s]
            sid = self.new_id()
            sd["sidewalk_id"] = sid
            xe = (side_x1 or {}).get(s, x1)
            self.mesh.add_heightfield(lambda u, v, s=s: self.xy(s, u, v),
                                      lambda X, Y, s=s: self.z_sidewalk(s, X, s * Y - self.Wr / 2),
                                      (x0, xe), (0.0, sd["width"]), _STEP, C.SIDEWALK, sid)
            self.objects["sidewalks"].append({
                "id": sid, "side": s, "what": label_what, "width_m": sd["width"], "min_width_m": sd["width"],
                "footprint": self.xy(s, np.array([x0, xe, xe, x0]),
                                     np.array([0, 0, sd["width"], sd["width"]])).tolist()})

    def add_level_change(self, x0, n_risers, riser_m, tread_m, ramp_slope=None):
        """A stair across the pavement at station *x0*, ascending along +x to ground that goes on
        higher (sidewalk, docs/method.md section 2.3), with a ramp beside it in side -1's margin
        when *ramp_slope* is given and the ramp fits; the ground is built before and after it
        (:meth:`add_open_ground`), and later surfaces follow the new level. Returns the run (m)."""
        sid = self.new_id()
        ramp_len = n_risers * riser_m / ramp_slope if ramp_slope else 0.0
        ramp = ramp_slope is not None and x0 + (n_risers - 1) * tread_m - ramp_len > 2.0
        v0 = -self.Wr / 2 if ramp else -(self.Wr / 2 + self.side[-1]["width"])
        v1 = self.Wr / 2 + self.side[1]["width"]
        z_base = float(self.z_road(x0, 0.0))
        f = Frame(np.array([x0, 0.0]), (1, 0))
        risers, treads, z_top, end = self.add_flight(f, 0.0, z_base, n_risers, riser_m, tread_m, (v0, v1), 0.0, sid)
        x_r0 = x0 + end - ramp_len
        self.add_open_ground((0.0, x0), side_x1={-1: x_r0} if ramp else None)
        if ramp:
            self.add_level_ramp(x_r0, x0 + end, z_top)
        # the upper ground meets the top riser's edge and goes on with the street's grade
        self.level_rise = z_top - float(self.z_edge(x0 + end))
        self.level_x = x0 + end
        self.add_open_ground((x0 + end, self.L))
        for s in (1, -1):
            self.reserve(s, (x_r0 if ramp and s == -1 else x0) - 1.0, x0 + end + 1.0)
        self.objects["stairs"].append({
            "id": sid, "kind": "level_change", "side": 0, "step_count": int(n_risers), "base_z_m": z_base,
            "riser_heights_m": [float(r) for r in risers], "tread_depths_m": [float(t) for t in treads],
            "riser_height_mean_m": float(np.mean(risers)),
            "tread_depth_mean_m": float(np.mean(treads)) if len(treads) else None,
            "width_m": float(v1 - v0), "total_rise_m": float(np.sum(risers)),
            "ascent_azimuth_deg": f.azimuth_deg(), "bottom_riser_coplanar_with_wall": False,
            "footprint": f.to_scene(np.array([0.0, end, end, 0.0]), np.array([v0, v0, v1, v1])).tolist()})
        return end

    def add_level_ramp(self, x_r0, x_r1, z_top):
        """A ramp in side -1's margin from the lower ground at station *x_r0* up to *z_top* at
        *x_r1*, its side face toward the area (other, docs/method.md section 2.3)."""
        rid = self.new_id()
        width = self.side[-1]["width"]
        z_r0 = float(self.z_edge(x_r0))
        slope = (z_top - z_r0) / (x_r1 - x_r0)

        def z_ramp(X, Y):
            return z_r0 + (X - x_r0) * slope

        self.mesh.add_heightfield(lambda u, v: self.xy(-1, u, v), z_ramp, (x_r0, x_r1), (0.0, width), 0.1,
                                  C.RAMP, rid)
        xs = np.linspace(x_r0, x_r1, max(2, int(np.ceil((x_r1 - x_r0) / 0.25)) + 1))
        edge = self.xy(-1, xs, 0.0)
        self.mesh.add_wall(np.column_stack([edge, self.z_edge(xs) - 0.05]),
                           np.column_stack([edge, z_ramp(edge[:, 0], edge[:, 1])]), C.OTHER, rid)
        self.objects["ramps"].append({
            "id": rid, "kind": "ramp", "side": -1, "running_slope_pct": 100 * slope, "rise_m": z_top - z_r0,
            "length_m": x_r1 - x_r0, "width_m": width, "cross_slope_pct": 0.0,
            "ascent_azimuth_deg": Frame(np.zeros(2), (1, 0)).azimuth_deg(),
            "footprint": self.xy(-1, np.array([x_r0, x_r1, x_r1, x_r0]), np.array([0, 0, width, width])).tolist()})

    def add_curb_line(self, y, z_low, z_high, toward, label_id, height_m, side):
        """A straight curb along x at *y*: face from *z_low* (callable of x) up to *z_high*, bevel
        2 cm toward *toward* (+1 / -1 in y)."""
        x = np.linspace(0.0, self.L, int(np.ceil(self.L / 0.1)) + 1)
        lo, hi = z_low(x), z_high(x)
        bevel = np.minimum(0.02, (hi - lo) / 2)
        yy = np.full_like(x, y)
        self.mesh.add_wall(np.column_stack([x, yy, lo]), np.column_stack([x, yy, hi - bevel]), C.CURB, label_id)
        self.mesh.add_wall(np.column_stack([x, yy, hi - bevel]), np.column_stack([x, yy + toward * 0.02, hi]),
                           C.CURB, label_id)
        self.objects["curbs"].append({"id": label_id, "side": side, "height_m": float(np.median(hi - lo)),
                                      "line": np.column_stack([x[::10], yy[::10], lo[::10]]).tolist(),
                                      "lowered": []})

    def add_far_carriageway(self, far):
        """Beyond side +1 (the median): its far curb, a second carriageway, a curb, a sidewalk and a
        facade. *far*: ``road_w``, ``H``, ``width``, ``facade_h``."""
        y_m = self.Wr / 2 + self.side[1]["width"] + 0.02
        y_f = y_m + far["road_w"]
        z_median = self.z_sidewalk(1, np.array(0.0), self.side[1]["width"]) - self.z_edge(0.0)

        def z_far_road(X, Y):
            return self.z_edge(X) + self.camber * (far["road_w"] / 2 - np.abs(Y - (y_m + y_f) / 2))

        def z_far_sw(X, Y):
            return self.z_edge(X) + far["H"] + self.cross * (Y - y_f)

        self.add_curb_line(y_m, self.z_edge, lambda x: self.z_edge(x) + z_median, -1, self.new_id(),
                           float(z_median), "median far")
        rid = self.new_id()
        self.mesh.add_heightfield(lambda u, v: np.stack([u, v], -1), z_far_road, (0.0, self.L), (y_m, y_f),
                                  _STEP, C.ROAD, rid)
        self.objects["roads"].append({"id": rid, "width_m": far["road_w"], "what": "far carriageway",
                                      "footprint": [[0, y_m], [self.L, y_m], [self.L, y_f], [0, y_f]]})
        self.add_curb_line(y_f, self.z_edge, lambda x: self.z_edge(x) + far["H"], 1, self.new_id(), far["H"],
                           "far")
        sid = self.new_id()
        y_b = y_f + far["width"]
        self.mesh.add_heightfield(lambda u, v: np.stack([u, v], -1), z_far_sw, (0.0, self.L), (y_f + 0.02, y_b),
                                  _STEP, C.SIDEWALK, sid)
        self.objects["sidewalks"].append({"id": sid, "side": "far", "width_m": far["width"],
                                          "min_width_m": far["width"],
                                          "footprint": [[0, y_f], [self.L, y_f], [self.L, y_b], [0, y_b]]})
        xs = np.linspace(0.0, self.L, int(np.ceil(self.L / 0.5)) + 1)
        base = z_far_sw(xs, y_b) - 0.3
        self.mesh.add_wall(np.column_stack([xs, np.full_like(xs, y_b), base]),
                           np.column_stack([xs, np.full_like(xs, y_b), base + far["facade_h"]]), C.OTHER,
                           self.new_id())
        return (y_m + y_f) / 2

    def add_side_features(self, s, protruding=True, l_stair=True, terrace=True, entrances=(0, 3)):
        """Entrance stairs (their number drawn from *entrances*, [lo, hi)), maybe an L-shaped
        stair and a terrace with a ramp on side *s*; returns the facade recesses (x0, x1, depth)."""
        rng = self.rng
        width = self.side[s]["width"]
        recesses = []
        for _ in range(int(rng.integers(*entrances))):
            n = int(rng.integers(2, 9))
            w = float(rng.uniform(1.2, 2.5))
            x0 = free_interval(self, s, w + 0.5)
            steps = int(rng.integers(0, min(n, 3) + 1)) if protruding else 0
            if width - steps * 0.34 < 1.2:
                steps = 0
            if x0 is not None:
                recesses.append(self.add_entrance_stair(s, x0, w, n, protrude_steps=steps))
        if l_stair and width >= 2.6 and rng.random() < 0.35:
            x0 = free_interval(self, s, 6.5)
            if x0 is not None:
                recesses.append(self.add_l_stair(s, x0, 1.4, int(rng.integers(2, 6)), int(rng.integers(2, 7))))
        if terrace and width >= 4.2 and rng.random() < 0.5:
            rise, slope = float(rng.uniform(0.3, 0.8)), float(rng.uniform(0.05, 0.08))
            length, depth = float(rng.uniform(6.0, 12.0)), float(rng.uniform(2.0, min(2.6, width - 1.6)))
            x0 = free_interval(self, s, rise / slope + length + 3.0, lo=0.05, hi=0.95)
            if x0 is not None:
                self.add_terrace(s, x0 + rise / slope, length, depth, rise, slope)
        return recesses

    def add_furniture(self, s, clear=None):
        """Trees, poles, a bench and pedestrians on side *s*; *clear* (d0, d1) is kept free (the
        corridor a scanner walks)."""
        rng = self.rng
        width = self.side[s]["width"]

        def ok(d0, d1):
            return clear is None or d1 < clear[0] or d0 > clear[1]

        if width >= 3.0 and ok(0.4, 1.6) and rng.random() < 0.6:
            for x in np.arange(float(rng.uniform(3, 8)), self.L - 3, float(rng.uniform(8, 15))):
                if self.free(s, x - 0.8, x + 0.8):
                    self.add_tree(s, float(x), 1.0)
                    self.reserve(s, x - 0.8, x + 0.8)
        if ok(0.3, 0.5):
            for x in np.arange(float(rng.uniform(5, 15)), self.L - 2, float(rng.uniform(15, 30))):
                if self.free(s, x - 0.3, x + 0.3, margin=0.2):
                    self.add_pole(s, float(x), 0.4)
        xb = free_interval(self, s, 2.0)
        if xb is not None and width >= 3.0 and ok(width - 1.0, width - 0.4):
            self.add_bench(s, xb, width - 0.7)
            self.reserve(s, xb, xb + 1.8)
        for _ in range(int(rng.integers(0, 4))):
            xp = free_interval(self, s, 0.5)
            d = float(rng.uniform(0.8, max(width - 0.6, 0.9)))
            if xp is not None and ok(d - 0.3, d + 0.3):
                self.add_pedestrian(s, xp, d)

    def add_parked_cars(self, s, y=None):
        """Parked cars along side *s*'s curb, none across a lowered stretch."""
        rng = self.rng
        y = s * (self.Wr / 2 - 1.1) if y is None else y
        self.parked_right = self.parked_right or s == -1
        x = float(rng.uniform(2.0, 8.0))
        while x < self.L - 5.0:
            blocked = any(x - 0.1 < lw["x1"] + lw["flare"] + 0.5 and x + 4.7 > lw["x0"] - lw["flare"] - 0.5
                          for lw in self.side[s]["lowered"]) if s in self.side else False
            self.add_car(x + 2.3, y, parked=not blocked)
            x += float(rng.uniform(5.5, 12.0))

    def drive_path(self, height, y=None):
        """The vehicle's path: the right-hand lane (beside a parking lane on the right, the lane
        next to it, as :meth:`StreetBuilder.path`) unless *y* is given."""
        if y is None:
            y = -self.Wr / 2 + 3.0 if self.parked_right else -self.Wr / 4
        x = np.linspace(0.0, self.L, 50)
        return np.column_stack([x, np.full_like(x, y), self.z_road(x, y) + height])

    def sidewalk_path(self, s, d, height):
        """A walk along side *s*'s sidewalk at distance *d* behind the curb line."""
        x = np.linspace(0.5, self.L - 0.5, 60)
        xy = self.xy(s, x, d)
        return np.column_stack([xy, self.z_sidewalk(s, x, d) + height])


# -- the kinds of place ----------------------------------------------------------------------------
def _pedestrian_area(rng):
    plan, height = _walk_plan(rng)
    st = PlaceBuilder(rng, _length_for(rng, plan, 30.0, 90.0), "pedestrian_area")
    st.Wr = float(rng.uniform(6.0, 18.0))
    st.grade, st.camber, st.cross = float(rng.uniform(0.0, 0.03)), 0.0, 0.0
    for s in (1, -1):
        st.side[s] = {"H": 0.0, "width": float(rng.uniform(2.5, 6.0)), "lowered": [],
                      "facade_h": float(rng.uniform(6.0, 18.0))}
    level = rng.random() < 0.5
    if level:  # a flight of 2-12 steps across the whole area, far from the walker where it is wide
        n = int(rng.integers(2, 13))
        x0, riser, tread = float(rng.uniform(0.25, 0.6) * st.L), float(rng.uniform(0.12, 0.17)), float(
            rng.uniform(0.30, 0.40))
        st.add_level_change(x0, n, riser, tread, float(rng.uniform(0.05, 0.08)) if rng.random() < 0.6 else None)
    else:
        st.add_open_ground()
    recesses = {1: [], -1: []}
    plaza = rng.random() < 0.6 and not level  # the plaza's terrace runs the whole length: one level
    if plaza:
        w = float(rng.uniform(4.0, 10.0))
        x0 = float(rng.uniform(0.3, 0.6) * st.L)
        st.add_plaza(1, x0, x0 + w, float(rng.uniform(3.0, 10.0)), float(rng.uniform(0.5, 1.6)),
                     int(rng.integers(3, 11)))
    else:
        recesses[1] = st.add_side_features(1, entrances=(1, 4))
    recesses[-1] = st.add_side_features(-1, entrances=(1, 4))
    if not st.objects["stairs"]:  # the kind is for stairs: one at least
        x0 = free_interval(st, -1, 3.0)
        if x0 is not None:
            recesses[-1].append(st.add_entrance_stair(-1, x0, 2.0, int(rng.integers(3, 8)), protrude_steps=0))
    for s in (1, -1):
        if not (plaza and s == 1):
            st.add_facade(s, recesses[s])
    # the walk: a meandering line across the area, kept 1.5 m inside it
    amp = float(rng.uniform(0.0, max(st.Wr / 2 - 1.5, 0.0)))
    wave, phase = float(rng.uniform(20.0, 60.0)), float(rng.uniform(0.0, 2 * np.pi))
    x = np.linspace(0.5, st.L - 0.5, 80)
    y = amp * np.sin(2 * np.pi * x / wave + phase)
    path = np.column_stack([x, y, st.z_road(x, y) + height])
    for s in (1, -1):
        if not (plaza and s == 1):
            st.add_furniture(s)
    params = {"area_width_m": st.Wr + st.side[1]["width"] + st.side[-1]["width"], "grade_pct": 100 * st.grade,
              "plaza_stair": bool(plaza), "level_change": bool(level), "path_amplitude_m": amp}
    return st, path, plan, params


def _dual_carriageway(rng):
    plan, height = _drive_plan(rng, allow_single=False)
    st = PlaceBuilder(rng, _length_for(rng, plan, 30.0, 160.0), "dual_carriageway")
    st.draw_cross_section(widths=(1.5, 6.0), heights=(0.06, 0.20), road=(6.0, 9.5))
    median_w = float(rng.uniform(1.2, 6.0))
    st.side[1]["width"] = median_w - 0.02
    far = {"road_w": float(rng.uniform(6.0, 9.5)), "H": float(rng.uniform(0.06, 0.20)),
           "width": float(rng.uniform(1.5, 5.0)), "facade_h": float(rng.uniform(6.0, 18.0))}
    st.draw_lowered(sides=(-1,))
    st.add_road()
    for s in (1, -1):
        st.add_curb_and_sidewalk(s)
    for sw in st.objects["sidewalks"]:
        if sw["side"] == 1:
            sw.update(what="median", width_m=median_w, min_width_m=median_w)
    y_far = st.add_far_carriageway(far)
    recesses = st.add_side_features(-1)
    st.add_facade(-1, recesses)
    st.add_furniture(-1)
    if median_w >= 3.0 and rng.random() < 0.6:
        for x in np.arange(float(rng.uniform(3, 8)), st.L - 3, float(rng.uniform(8, 15))):
            st.add_tree(1, float(x), median_w / 2)
    if rng.random() < 0.6:
        st.add_parked_cars(-1)
    st.add_parked_cars(2, y=y_far + far["road_w"] / 2 - 1.1)
    params = {"road_width_m": st.Wr, "median_width_m": median_w, "median_curb_m": st.side[1]["H"],
              "far_road_width_m": far["road_w"], "far_curb_m": far["H"], "far_sidewalk_m": far["width"],
              "sidewalk_m": st.side[-1]["width"], "curb_m": st.side[-1]["H"]}
    return st, st.drive_path(height), plan, params


def _street_parts(st, walked_side=None, clear=None):
    """Road, curbs, sidewalks, features, facades, furniture and cars of an ordinary street; the
    side a scanner walks or stands on gets no protruding stair, L stair, terrace or tree."""
    st.draw_lowered()
    st.add_road()
    for s in (1, -1):
        st.add_curb_and_sidewalk(s)
    for s in (1, -1):
        free = s != walked_side
        recesses = st.add_side_features(s, protruding=free, l_stair=free, terrace=free)
        st.add_facade(s, recesses)
    for s in (1, -1):
        st.add_furniture(s, clear=None if s != walked_side else clear)
    for s in (1, -1):
        if st.rng.random() < 0.5:
            st.add_parked_cars(s)


def _sidewalk_scan(rng):
    static = rng.random() < 0.5
    plan, height = _static_plan(rng) if static else _walk_plan(rng)
    length = float(rng.uniform(40.0, 70.0)) if static else _length_for(rng, plan, 30.0, 90.0)
    st = PlaceBuilder(rng, length, "sidewalk_scan")
    st.draw_cross_section()
    s_scan = 1 if rng.random() < 0.5 else -1
    st.side[s_scan]["width"] = float(rng.uniform(2.5, 6.0))
    d = float(rng.uniform(0.35, 0.6) * st.side[s_scan]["width"])
    _street_parts(st, walked_side=s_scan, clear=(d - 0.8, d + 0.8))
    if static:
        x = float(rng.uniform(0.4, 0.6) * st.L)
        path = np.array([[*st.xy(s_scan, x, d), float(st.z_sidewalk(s_scan, x, d)) + height]])
    else:
        path = st.sidewalk_path(s_scan, d, height)
    params = {"road_width_m": st.Wr, "scanned_side": s_scan, "scanner_d_m": d,
              "sidewalk_m": {str(s): st.side[s]["width"] for s in (1, -1)},
              "curb_m": {str(s): st.side[s]["H"] for s in (1, -1)}}
    return st, path, plan, params


def _street(rng):
    plan, height = _drive_plan(rng, allow_single=True)
    st = PlaceBuilder(rng, _length_for(rng, plan, 30.0, 160.0), "street")
    st.draw_cross_section()
    _street_parts(st)
    params = {"road_width_m": st.Wr, "grade_pct": 100 * st.grade,
              "sidewalk_m": {str(s): st.side[s]["width"] for s in (1, -1)},
              "curb_m": {str(s): st.side[s]["H"] for s in (1, -1)},
              "lowered": sum(len(st.side[s]["lowered"]) for s in (1, -1))}
    return st, st.drive_path(height), plan, params


_BUILDERS = {"pedestrian_area": _pedestrian_area, "dual_carriageway": _dual_carriageway,
             "sidewalk_scan": _sidewalk_scan, "street": _street}


def build_random_layout(rng, place=None):
    """Draw a place and lay it out.

    Parameters
    ----------
    rng : numpy.random.Generator
        Seeded; the first draw is the kind of place (:func:`draw_place_kind`), the next ones the
        scanner, the length, the cross-section and the features, in that order.
    place : str, optional
        Force a kind of place (the first draw is made anyway).

    Returns
    -------
    RandomLayout
    """
    drawn = draw_place_kind(rng)
    place = drawn if place is None else place
    if place not in _BUILDERS:
        raise ValueError(f"unknown kind of place {place!r}; choose one of {', '.join(_PLACES)}")
    st, path, plan, params = _BUILDERS[place](rng)
    params = dict(params, place=place, length_m=st.L)
    layout = Layout(mesh=st.mesh, objects=st.objects, path_xyz=path, length_m=st.L, kind=place)
    return RandomLayout(layout=layout, plan=plan, params=params)


def scan_layout(drawn, rng, progress=None):
    """Scan a drawn place as its plan says (a static position or profiles along its path).

    Returns
    -------
    ScanHits
    """
    vertices, triangles = drawn.layout.mesh.arrays()[:2]
    plan = drawn.plan
    start = float(rng.uniform(3.0e5, 5.0e5))
    if plan.mode == "static":
        return scan_static(vertices, triangles, drawn.layout.path_xyz[0], plan.config, plan.azimuth_step_deg,
                           rng=rng, start_time_s=start, progress=progress)
    return scan_heads(vertices, triangles, drawn.layout.path_xyz, plan.config, plan.heads, plan.theta_range_deg,
                      rng=rng, start_time_s=start, progress=progress)
