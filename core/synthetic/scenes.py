"""Layouts of synthetic street scenes with their ground truth.

The scene frame: the street axis is +x from 0 to ``length_m``; the road is centred on
y = 0; side +1 is y > 0 (left of the vehicle), side -1 is y < 0. ``d`` is the distance
from a curb line into the sidewalk. Heights follow the road's longitudinal grade and
camber, the sidewalks' cross slope and the curb heights of each side.

Every surface is built with its class (docs/method.md section 2):
curb = vertical face and bevel of the curb stone (its flat top is sidewalk); tread = the
horizontal surfaces between risers, intermediate landings and porch landings; the level a
stair or ramp leads to is sidewalk when it continues as public ground; stair side walls,
ramp side faces, retaining walls, tree grates, furniture are other.
"""
import dataclasses

import numpy as np

from .. import classes as C
from .mesh import Frame, SceneMesh

__all__ = ["SCENE_KINDS", "Layout", "StreetBuilder", "build_layout", "free_interval", "OTHER_BOX"]

#: kind -> one-line description (the generator's --type choices)
SCENE_KINDS = {
    "street": "two sidewalks with facades, a zebra crossing with lowered curbs and curb ramps, "
              "entrance stairs (one recessed with its bottom riser coplanar with the facade, one "
              "L-shaped), a raised terrace with a ramp and a stair, trees, parked cars, poles, "
              "benches, pedestrians",
    "plaza": "a plaza beside the street rising to a terrace by a wide stair far from the "
             "trajectory, cut into a retaining wall (riser coplanar with the wall), and a ramp",
    "lowcurb": "curbs of 3-5 cm with flush stretches and lowered driveways, parked cars on both sides",
    "slope": "a hillside street: garden slopes with bushes beside the sidewalk, a steep grade, "
             "entrance stairs",
}

_STEP = 0.2  # m, grid step of ground surfaces along the street
#: every face of a box labelled "other" (furniture, cars, railings)
OTHER_BOX = {face: C.OTHER for face in ("top", "bottom", "front", "back", "right", "left")}


@dataclasses.dataclass
class Layout:
    """A scene before scanning: mesh, objects (scene frame) and the vehicle's path."""

    mesh: SceneMesh
    objects: dict
    path_xyz: np.ndarray
    length_m: float
    kind: str


class StreetBuilder:
    """Builds one street scene; all lengths in metres."""

    def __init__(self, rng, length_m, kind):
        self.rng = rng
        self.L = float(length_m)
        self.kind = kind
        self.mesh = SceneMesh()
        self.objects = {"roads": [], "curbs": [], "sidewalks": [], "stairs": [], "ramps": [],
                        "obstacles": []}
        self._ids = 0
        self.busy = {1: [], -1: []}  # x intervals on each sidewalk already used by features
        self.Wr = float(rng.uniform(6.5, 8.0))
        self.grade = float(rng.uniform(0.0, 0.015))
        self.camber = 0.02
        self.cross = 0.02
        self.side = {}
        self.parking_right = False

    # -- ids and bookkeeping ------------------------------------------------------
    def new_id(self):
        self._ids += 1
        return self._ids

    def free(self, s, x0, x1, margin=1.0):
        return all(x1 + margin <= a or x0 - margin >= b for a, b in self.busy[s])

    def reserve(self, s, x0, x1):
        self.busy[s].append((x0, x1))

    # -- surfaces -----------------------------------------------------------------
    def z_edge(self, x):
        return self.grade * np.asarray(x, dtype=np.float64)

    def z_road(self, x, y):
        return self.z_edge(x) + self.camber * (self.Wr / 2 - np.abs(y))

    def curb_height(self, s, x):
        """Curb height of side *s* at stations *x* (lowered stretches included)."""
        x = np.asarray(x, dtype=np.float64)
        sd = self.side[s]
        h = np.full(x.shape, sd["H"])
        for lw in sd["lowered"]:
            ramp = np.clip(1.0 - np.maximum(lw["x0"] - x, x - lw["x1"]) / lw["flare"], 0.0, 1.0)
            h = np.minimum(h, sd["H"] - (sd["H"] - lw["h"]) * np.where((x >= lw["x0"]) & (x <= lw["x1"]), 1.0, ramp))
        return h

    def dip_length(self, s, x):
        """Length of the curb-ramp dip at *x* (0 where the sidewalk is level)."""
        x = np.asarray(x, dtype=np.float64)
        out = np.zeros(x.shape)
        for lw in self.side[s]["lowered"]:
            inside = (x >= lw["x0"] - lw["flare"]) & (x <= lw["x1"] + lw["flare"])
            out = np.where(inside, np.maximum(out, lw["dip"]), out)
        return out

    def z_sidewalk(self, s, x, d):
        """Sidewalk height at station *x*, distance *d* from the curb line."""
        x = np.asarray(x, dtype=np.float64)
        d = np.asarray(d, dtype=np.float64)
        sidewalk_h = self.side[s]["H"]
        h = self.curb_height(s, x)
        dip = self.dip_length(s, x)
        frac = np.where(dip > 0, np.clip(d / np.where(dip > 0, dip, 1.0), 0.0, 1.0), 1.0)
        return self.z_edge(x) + h + (sidewalk_h - h) * frac + self.cross * d

    def xy(self, s, x, d):
        """Scene xy of station *x* at distance *d* behind side *s*'s curb line."""
        x = np.asarray(x, dtype=np.float64)
        y = s * (self.Wr / 2 + np.asarray(d, dtype=np.float64))
        return np.stack(np.broadcast_arrays(x, y), axis=-1)

    @staticmethod
    def toward_facade(frame, s, depth):
        """The v range of *frame* that reaches *depth* metres from its origin toward side *s*'s facade."""
        return (0.0, depth) if frame.left[1] * s > 0 else (-depth, 0.0)

    def frame(self, s, x, d, forward):
        """A Frame at sidewalk point (x, d); *forward* in ('x', '-x', 'in', 'out')."""
        vec = {"x": (1, 0), "-x": (-1, 0), "in": (0, s), "out": (0, -s)}[forward]
        return Frame(self.xy(s, x, d), vec)

    # -- street parts ---------------------------------------------------------------
    def add_road(self):
        rid = self.new_id()
        hw = self.Wr / 2
        self.mesh.add_heightfield(lambda u, v: np.stack([u, v], -1), self.z_road,
                                  (0.0, self.L), (-hw, hw), _STEP, C.ROAD, rid)
        self.objects["roads"].append({"id": rid, "width_m": self.Wr, "grade_pct": 100 * self.grade,
                                      "camber_pct": 100 * self.camber,
                                      "footprint": [[0, -hw], [self.L, -hw], [self.L, hw], [0, hw]]})

    def add_curb_and_sidewalk(self, s):
        sd = self.side[s]
        cid, sid = self.new_id(), self.new_id()
        x = np.linspace(0.0, self.L, int(np.ceil(self.L / 0.1)) + 1)
        h = self.curb_height(s, x)
        bevel = np.minimum(0.02, h / 2)
        foot = np.column_stack([self.xy(s, x, 0.0), self.z_edge(x)])
        face_top = np.column_stack([self.xy(s, x, 0.0), self.z_edge(x) + h - bevel])
        bevel_top = np.column_stack([self.xy(s, x, bevel), self.z_sidewalk(s, x, bevel)])
        self.mesh.add_wall(foot, face_top, C.CURB, cid)
        self.mesh.add_wall(face_top, bevel_top, C.CURB, cid)
        # the sidewalk starts where the bevel ends (about 2 cm behind the curb line)
        sidewalk_w = sd["width"]
        self.mesh.add_heightfield(lambda u, v: self.xy(s, u, v), lambda X, Y: self._z_sw_xy(s, X, Y),
                                  (0.0, self.L), (0.02, sidewalk_w), _STEP, C.SIDEWALK, sid)
        line = np.column_stack([self.xy(s, x[::10], 0.0), self.z_edge(x[::10])])
        self.objects["curbs"].append({
            "id": cid, "side": s, "height_m": sd["H"], "line": line.tolist(),
            "lowered": [{"start_m": lw["x0"], "end_m": lw["x1"], "height_m": lw["h"],
                         "flare_m": lw["flare"], "purpose": lw["purpose"]} for lw in sd["lowered"]],
        })
        sd["curb_id"], sd["sidewalk_id"] = cid, sid
        self.objects["sidewalks"].append({
            "id": sid, "side": s, "width_m": sidewalk_w, "min_width_m": sidewalk_w, "cross_slope_pct": 100 * self.cross,
            "footprint": self.xy(s, np.array([0, self.L, self.L, 0]),
                                 np.array([0, 0, sidewalk_w, sidewalk_w])).tolist(),
        })
        for lw in sd["lowered"]:
            if lw["dip"] > 0:
                rise = sd["H"] - lw["h"]
                self.objects["ramps"].append({
                    "id": self.new_id(), "kind": "curb_ramp", "side": s, "sidewalk_id": sid,
                    "running_slope_pct": 100 * rise / lw["dip"], "rise_m": rise, "length_m": lw["dip"],
                    "width_m": lw["x1"] - lw["x0"],
                    "footprint": self.xy(s, np.array([lw["x0"], lw["x1"], lw["x1"], lw["x0"]]),
                                         np.array([0, 0, lw["dip"], lw["dip"]])).tolist()})

    def _z_sw_xy(self, s, X, Y):
        return self.z_sidewalk(s, X, s * Y - self.Wr / 2)

    def narrow_sidewalk(self, s, x0, x1, depth):
        """A building block standing out of the facade: the sidewalk's narrowest point."""
        sd = self.side[s]
        sidewalk_w = sd["width"]
        oid = self.new_id()
        z0 = float(self.z_sidewalk(s, x0, sidewalk_w - depth)) - 0.3
        f = self.frame(s, x0, sidewalk_w - depth, "x")
        vr = self.toward_facade(f, s, depth)
        self.mesh.add_box(f, (0.0, x1 - x0), vr, (z0, z0 + sd["facade_h"]),
                          {"front": C.OTHER, "back": C.OTHER, "right": C.OTHER, "left": C.OTHER}, oid)
        self.objects["obstacles"].append({"id": oid, "what": "building projection", "side": s})
        self._narrows(s, sidewalk_w - depth)
        self.reserve(s, x0, x1)

    def _narrows(self, s, clear_m):
        """Side *s*'s street-level sidewalk is only *clear_m* wide somewhere (something
        stands on its facade side)."""
        for sw in self.objects["sidewalks"]:
            if sw["side"] == s and "what" not in sw:
                sw["min_width_m"] = min(sw["min_width_m"], clear_m)

    def add_facade(self, s, recesses):
        """Facade wall behind side *s*'s sidewalk; *recesses*: list of (x0, x1, depth)."""
        sd = self.side[s]
        sidewalk_w = sd["width"]
        pts = [(0.0, sidewalk_w)]
        for x0, x1, depth in sorted(recesses):
            pts += [(x0, sidewalk_w), (x0, sidewalk_w + depth), (x1, sidewalk_w + depth), (x1, sidewalk_w)]
        pts.append((self.L, sidewalk_w))
        fid = self.new_id()
        for (xa, da), (xb, db) in zip(pts[:-1], pts[1:]):
            n = max(2, int(np.ceil(max(abs(xb - xa), abs(db - da)) / 0.5)) + 1)
            xs, ds = np.linspace(xa, xb, n), np.linspace(da, db, n)
            base = self.z_sidewalk(s, xs, np.minimum(ds, sidewalk_w)) - 0.3
            xy = self.xy(s, xs, ds)
            self.mesh.add_wall(np.column_stack([xy, base]), np.column_stack([xy, base + sd["facade_h"]]),
                               C.OTHER, fid)

    # -- stairs and ramps -----------------------------------------------------------
    def add_flight(self, frame, u0, z_base, n_risers, riser_m, tread_m, v_range, last_depth,
                   sid, first_is_landing=False, side_labels=C.OTHER, z_top=None):
        """Build a straight flight of boxes in *frame*, ascending along +u from *u0*.

        Riser k (1-based) stands at ``u0 + (k-1)*tread``; the top of the last box is a
        landing of depth *last_depth* (labelled tread). With *z_top* the risers are
        shifted to sum to ``z_top - z_base`` (a flight that must meet a given level; the
        same random numbers are drawn either way). Returns riser heights (m), tread
        depths (m), the top height and the u where the flight ends.
        """
        risers = np.full(n_risers, riser_m) + self.rng.uniform(-0.004, 0.004, n_risers)
        if z_top is not None:
            risers += (z_top - z_base - risers.sum()) / n_risers
        treads = np.full(max(n_risers - 1, 0), tread_m) + self.rng.uniform(-0.005, 0.005, max(n_risers - 1, 0))
        z_bottom = z_base - 0.3
        z = z_base
        u = u0
        end = u0 + treads.sum() + last_depth
        for k in range(n_risers):
            z += risers[k]
            labels = {"top": C.TREAD, "front": C.RISER}
            if side_labels is not None:
                labels.update(right=side_labels, left=side_labels)
            self.mesh.add_box(frame, (u, end), v_range, (z_bottom, z), labels, sid)
            if k < n_risers - 1:
                u += treads[k]
        return risers, treads, z, end

    def add_entrance_stair(self, s, x0, width, n, protrude_steps):
        """Straight stair up from the sidewalk into a facade recess (porch landing inside).

        With ``protrude_steps = 0`` the bottom riser lies in the facade plane (docs/method.md:
        a riser coplanar with a wall).
        """
        sd = self.side[s]
        sidewalk_w = sd["width"]
        riser = float(self.rng.uniform(0.14, 0.18))
        tread = float(self.rng.uniform(0.28, 0.34))
        porch = float(self.rng.uniform(1.2, 1.6))
        d_start = sidewalk_w - protrude_steps * tread
        xm = x0 + width / 2
        z_base = float(self.z_sidewalk(s, xm, d_start))
        depth_in = (n - 1) * tread + porch - protrude_steps * tread
        sid = self.new_id()
        f = self.frame(s, x0 + (width if s == 1 else 0.0), d_start, "in")
        # frame 'left' of 'in' is -x for s=+1 and +x for s=-1: v from 0 to width covers x0..x0+width
        risers, treads, z_top, _ = self.add_flight(f, 0.0, z_base, n, riser, tread, (0.0, width), porch, sid)
        if protrude_steps > 0:  # handrails beside the protruding steps, which take sidewalk
            for v0 in (-0.05, width):
                self.add_railing(f, (0.0, protrude_steps * tread), (v0, v0 + 0.05), z_base, z_top, sid)
            self._narrows(s, d_start)
        self.reserve(s, x0 - 0.2, x0 + width + 0.2)
        footprint = self._fp(f, 0.0, (n - 1) * tread + porch, 0.0, width)
        self.objects["stairs"].append(self._stair_record(sid, "straight", s, risers, treads, width, f,
                                                         coplanar=protrude_steps == 0, base_z=z_base,
                                                         footprint=footprint))
        return x0, x0 + width, max(depth_in, 0.1)

    def add_l_stair(self, s, x0, width, n1, n2):
        """L-shaped stair: a flight along the facade, a landing, a flight into a recess."""
        sd = self.side[s]
        sidewalk_w = sd["width"]
        riser = float(self.rng.uniform(0.15, 0.17))
        tread = float(self.rng.uniform(0.29, 0.33))
        porch = 1.3
        sid = self.new_id()
        d_in = sidewalk_w - width  # flight 1 runs along +x against the facade
        z_base = float(self.z_sidewalk(s, x0, (d_in + sidewalk_w) / 2))
        f1 = self.frame(s, x0, d_in, "x")
        v1 = self.toward_facade(f1, s, width)
        r1, t1, z1, end1 = self.add_flight(f1, 0.0, z_base, n1, riser, tread, v1, width, sid)
        # open side wall (toward the road) along flight 1 and the landing
        vrail = (v1[0] - 0.05, v1[0]) if v1[0] == 0.0 else (v1[1], v1[1] + 0.05)
        self.add_railing(f1, (0.0, end1), vrail, z_base, z1, sid)
        self._narrows(s, d_in - 0.05)  # flight 1 and its railing stand on the sidewalk
        xl = x0 + end1 - width  # the landing spans the last `width` metres of flight 1's box
        f2 = self.frame(s, xl + (width if s == 1 else 0.0), sidewalk_w, "in")
        r2, t2, z2, _ = self.add_flight(f2, 0.0, z1, n2, riser, tread, (0.0, width), porch, sid)
        x1 = x0 + end1
        self.reserve(s, x0 - 0.2, x1 + 0.2)
        risers = np.concatenate([r1, r2])
        treads = np.concatenate([t1, [width], t2])  # the intermediate landing counts as a tread
        fp = self._fp(f1, 0.0, end1, *v1)
        self.objects["stairs"].append(self._stair_record(sid, "l_shaped", s, risers, treads, width, f2,
                                                         coplanar=True, footprint=fp, base_z=z_base,
                                                         landing_depth_m=width, flights=[n1, n2]))
        return xl, xl + width, (n2 - 1) * tread + porch

    def add_terrace(self, s, x0, length, depth, rise, ramp_slope):
        """A raised pedestrian terrace against the facade, a ramp at one end, a stair at the other.

        The terrace stands *rise* above the foot of its stair, so the stair's top riser
        meets its edge on a sloping street too; the ramp keeps its length
        (``rise / ramp_slope``) and climbs from the sidewalk at its foot to the terrace,
        its true running slope recorded. (The layout and the random numbers drawn are
        those of a level street.)
        """
        sd = self.side[s]
        sidewalk_w = sd["width"]
        d0 = sidewalk_w - depth
        z_ground = float(self.z_sidewalk(s, x0, d0))
        tid, rid, stid = self.new_id(), self.new_id(), self.new_id()
        # the stair at the far end, ascending toward -x onto the terrace: its foot's height
        n = max(2, int(np.ceil(rise / 0.17)))
        riser = rise / n
        tread = float(self.rng.uniform(0.30, 0.34))
        run = (n - 1) * tread
        z_base = float(self.z_sidewalk(s, x0 + length + run, d0 + depth / 2))
        z_top = z_base + rise
        f = self.frame(s, x0, d0, "x")
        vr = self.toward_facade(f, s, depth)
        self.mesh.add_box(f, (0.0, length), vr, (min(z_ground, z_base) - 0.3, z_top),
                          {"top": C.SIDEWALK, "right": C.OTHER, "left": C.OTHER}, tid)
        # ramp: from x0 - ramp_len up to the terrace, full terrace depth
        ramp_len = rise / ramp_slope
        fr = self.frame(s, x0 - ramp_len, d0, "x")
        z_foot = float(self.z_sidewalk(s, x0 - ramp_len, d0 + depth / 2))
        ramp_slope = (z_top - z_foot) / ramp_len

        def z_ramp(X, Y):
            base = self._z_sw_xy(s, X, Y)
            plane = z_top - (x0 - X) * ramp_slope
            return np.maximum(base, plane)

        self.mesh.add_heightfield(lambda u, v: self.xy(s, x0 - ramp_len + u, d0 + v),
                                  z_ramp, (0.0, ramp_len), (0.0, depth), 0.1, C.RAMP, rid)
        xs = np.linspace(x0 - ramp_len, x0, 30)
        edge = self.xy(s, xs, d0)
        self.mesh.add_wall(np.column_stack([edge, self.z_sidewalk(s, xs, d0) - 0.05]),
                           np.column_stack([edge, z_ramp(edge[:, 0], edge[:, 1])]), C.OTHER, rid)
        self.objects["ramps"].append({
            "id": rid, "kind": "ramp", "side": s, "running_slope_pct": 100 * ramp_slope, "rise_m": z_top - z_foot,
            "length_m": ramp_len, "width_m": depth, "cross_slope_pct": 0.0,
            "ascent_azimuth_deg": fr.azimuth_deg(),
            "footprint": self._fp(fr, 0.0, ramp_len, *vr)})
        fs = self.frame(s, x0 + length + run, d0, "-x")
        vs = self.toward_facade(fs, s, depth)
        # the last riser meets the terrace edge (risers shifted by their jitter's sum); the
        # terrace top is the landing (sidewalk)
        risers, treads, _, _ = self.add_flight(fs, 0.0, z_base, n, riser, tread, vs, 0.0, stid, z_top=z_top)
        self.objects["stairs"].append(self._stair_record(stid, "straight", s, risers, treads, depth, fs,
                                                         coplanar=False, footprint=self._fp(fs, 0.0, run, *vs),
                                                         base_z=z_base))
        self.objects["sidewalks"].append({"id": tid, "side": s, "what": "terrace", "width_m": depth,
                                          "min_width_m": depth, "elevation_m": rise,
                                          "footprint": self._fp(f, 0.0, length, *vr)})
        # the terrace (and its ramp and stair) take the back of the street-level sidewalk
        self._narrows(s, d0)
        self.reserve(s, x0 - ramp_len - 0.5, x0 + length + run + 0.5)
        return d0

    def add_railing(self, frame, u_range, v_range, z_bottom, z_top, object_id):
        """A handrail 0.9 m above a flight rising from *z_bottom* to *z_top*, on posts."""
        faces = OTHER_BOX
        n_posts = max(2, int(np.ceil((u_range[1] - u_range[0]) / 1.2)) + 1)
        for u in np.linspace(u_range[0], u_range[1] - 0.05, n_posts):
            frac = (u - u_range[0]) / max(u_range[1] - u_range[0], 1e-6)
            z = z_bottom + frac * (z_top - z_bottom)
            self.mesh.add_box(frame, (u, u + 0.05), v_range, (z - 0.3, z + 0.95), faces, object_id)
        self.mesh.add_box(frame, u_range, v_range, (max(z_bottom, z_top - 0.2) + 0.9, z_top + 0.95), faces, object_id)

    def _fp(self, frame, u0, u1, v0, v1):
        return frame.to_scene(np.array([u0, u1, u1, u0]), np.array([v0, v0, v1, v1])).tolist()

    def _stair_record(self, sid, kind, s, risers, treads, width, frame, coplanar, footprint, base_z, **extra):
        rec = {"id": sid, "kind": kind, "side": s, "step_count": int(len(risers)), "base_z_m": float(base_z),
               "riser_heights_m": [float(r) for r in risers], "tread_depths_m": [float(t) for t in treads],
               "riser_height_mean_m": float(np.mean(risers)),
               "tread_depth_mean_m": float(np.mean(treads)) if len(treads) else None,
               "width_m": float(width), "total_rise_m": float(np.sum(risers)),
               "ascent_azimuth_deg": frame.azimuth_deg(), "bottom_riser_coplanar_with_wall": bool(coplanar),
               "footprint": footprint}
        rec.update(extra)
        return rec

    # -- street furniture and other objects ----------------------------------------------
    def _anchor(self, s, x, d):
        """A new object id, the sidewalk height and the scene xy at (x, d) of side *s*."""
        return self.new_id(), float(self.z_sidewalk(s, x, d)), self.xy(s, x, d)

    def add_tree(self, s, x, d):
        import open3d as o3d  # a large native library: loaded when a scene is built, not on import

        oid, z, xy = self._anchor(s, x, d)
        f = Frame(xy, (1, 0))
        self.mesh.add_box(f, (-0.6, 0.6), (-0.6, 0.6), (z - 0.02, z + 0.01), {"top": C.OTHER}, oid)
        h = float(self.rng.uniform(2.5, 3.5))
        trunk = o3d.geometry.TriangleMesh.create_cylinder(radius=float(self.rng.uniform(0.1, 0.2)), height=h,
                                                          resolution=12)
        self.mesh.add_open3d(trunk, C.OTHER, oid, (xy[0], xy[1], z + h / 2))
        r = float(self.rng.uniform(1.5, 2.5))
        crown = o3d.geometry.TriangleMesh.create_sphere(radius=r, resolution=10)
        v = np.asarray(crown.vertices)
        v *= (1.0 + self.rng.uniform(-0.2, 0.2, (len(v), 1)))
        crown.vertices = o3d.utility.Vector3dVector(v)
        self.mesh.add_open3d(crown, C.OTHER, oid, (xy[0], xy[1], z + h + 0.6 * r))
        self.objects["obstacles"].append({"id": oid, "what": "tree", "side": s, "xy": xy.tolist()})

    def add_bush(self, center_xyz, radius):
        import open3d as o3d  # a large native library: loaded when a scene is built, not on import

        oid = self.new_id()
        bush = o3d.geometry.TriangleMesh.create_sphere(radius=radius, resolution=8)
        v = np.asarray(bush.vertices)
        v *= (1.0 + self.rng.uniform(-0.3, 0.3, (len(v), 1)))
        v[:, 2] *= 0.7
        bush.vertices = o3d.utility.Vector3dVector(v)
        self.mesh.add_open3d(bush, C.OTHER, oid, center_xyz)
        self.objects["obstacles"].append({"id": oid, "what": "bush", "xy": list(center_xyz[:2])})

    def add_car(self, x, y, parked=True):
        """A parked car centred at (x, y). *parked* False draws the same random numbers and
        takes the same id but adds nothing: a car that would stand across a driveway is
        left out and the rest of the scene stays as it was."""
        import open3d as o3d  # a large native library: loaded when a scene is built, not on import

        oid = self.new_id()
        length, width = float(self.rng.uniform(4.0, 4.8)), float(self.rng.uniform(1.7, 1.9))
        if not parked:
            return
        z = float(self.z_road(x, y))
        f = Frame((x, y), (1, 0))
        self.mesh.add_box(f, (-length / 2, length / 2), (-width / 2, width / 2), (z + 0.3, z + 1.0), OTHER_BOX, oid)
        self.mesh.add_box(f, (-length / 4, length / 4), (-width / 2 + 0.1, width / 2 - 0.1), (z + 1.0, z + 1.5),
                          OTHER_BOX, oid)
        for du in (-length / 2 + 0.7, length / 2 - 0.7):
            for dv in (-width / 2 + 0.1, width / 2 - 0.1):
                wheel = o3d.geometry.TriangleMesh.create_cylinder(radius=0.32, height=0.2, resolution=12)
                wheel.rotate(o3d.geometry.get_rotation_matrix_from_xyz((np.pi / 2, 0, 0)), center=(0, 0, 0))
                self.mesh.add_open3d(wheel, C.OTHER, oid, (x + du, y + dv, z + 0.32))
        self.objects["obstacles"].append({"id": oid, "what": "car", "xy": [x, y]})

    def add_pole(self, s, x, d):
        import open3d as o3d  # a large native library: loaded when a scene is built, not on import

        oid, z, xy = self._anchor(s, x, d)
        pole = o3d.geometry.TriangleMesh.create_cylinder(radius=0.06, height=4.0, resolution=10)
        self.mesh.add_open3d(pole, C.OTHER, oid, (xy[0], xy[1], z + 2.0))
        sign = Frame(xy, (1, 0))
        self.mesh.add_box(sign, (-0.3, 0.3), (0.07, 0.1), (z + 2.6, z + 3.2),
                          OTHER_BOX, oid)
        self.objects["obstacles"].append({"id": oid, "what": "pole", "side": s, "xy": xy.tolist()})

    def add_bench(self, s, x, d):
        oid, z, _ = self._anchor(s, x, d)
        f = self.frame(s, x, d, "x")
        faces = OTHER_BOX
        self.mesh.add_box(f, (0.0, 1.8), (-0.22, 0.22), (z + 0.42, z + 0.47), faces, oid)  # seat
        for u in (0.1, 1.6):
            self.mesh.add_box(f, (u, u + 0.1), (-0.2, 0.2), (z, z + 0.42), faces, oid)
        self.mesh.add_box(f, (0.0, 1.8), (0.22 * s, 0.27 * s) if s == 1 else (-0.27, -0.22),
                          (z + 0.5, z + 0.85), faces, oid)
        self.objects["obstacles"].append({"id": oid, "what": "bench", "side": s})

    def add_pedestrian(self, s, x, d):
        import open3d as o3d  # a large native library: loaded when a scene is built, not on import

        oid, z, xy = self._anchor(s, x, d)
        body = o3d.geometry.TriangleMesh.create_cylinder(radius=0.2, height=1.45, resolution=10)
        self.mesh.add_open3d(body, C.OTHER, oid, (xy[0], xy[1], z + 0.725))
        head = o3d.geometry.TriangleMesh.create_sphere(radius=0.12, resolution=8)
        self.mesh.add_open3d(head, C.OTHER, oid, (xy[0], xy[1], z + 1.6))
        self.objects["obstacles"].append({"id": oid, "what": "pedestrian", "side": s, "xy": xy.tolist()})

    def add_garden_slope(self, s, x0, x1, rise, n_bushes):
        """A sloping garden bed (other) behind the sidewalk with bushes on it."""
        sd = self.side[s]
        sidewalk_w = sd["width"]
        depth = 4.0
        gid = self.new_id()

        def z0(X):
            return self.z_sidewalk(s, X, sidewalk_w) + 0.15  # a 15 cm edging above the sidewalk

        def z_garden(X, Y):
            d = s * Y - self.Wr / 2 - sidewalk_w
            return z0(X) + rise * np.clip(d / depth, 0.0, 1.0)

        self.mesh.add_heightfield(lambda u, v: self.xy(s, u, sidewalk_w + v), z_garden, (x0, x1), (0.0, depth), 0.25,
                                  C.OTHER, gid)
        xs = np.linspace(x0, x1, int((x1 - x0) / 0.5) + 1)
        edge = self.xy(s, xs, sidewalk_w)
        self.mesh.add_wall(np.column_stack([edge, self.z_sidewalk(s, xs, sidewalk_w) - 0.05]),
                           np.column_stack([edge, z0(xs)]), C.OTHER, gid)
        for _ in range(n_bushes):
            x = float(self.rng.uniform(x0 + 1, x1 - 1))
            d = float(self.rng.uniform(0.8, depth - 0.5))
            xy = self.xy(s, x, sidewalk_w + d)
            r = float(self.rng.uniform(0.4, 0.9))
            self.add_bush((xy[0], xy[1], float(z_garden(xy[0], xy[1])) + 0.5 * r), r)
        self.objects["obstacles"].append({"id": gid, "what": "garden slope", "side": s,
                                          "rise_m": rise, "x_range_m": [x0, x1]})
        self.reserve(s, x0, x1)

    def add_plaza(self, s, x0, x1, depth_front, rise, n_steps):
        """A plaza at sidewalk level, rising to a terrace by a wide stair cut into a retaining wall."""
        sd = self.side[s]
        sidewalk_w = sd["width"]
        pid, tid, stid, wid = self.new_id(), self.new_id(), self.new_id(), self.new_id()
        plaza_d = (sidewalk_w, sidewalk_w + depth_front)

        def z_plaza(X, Y):  # the plaza continues the sidewalk's surface, level beyond its outer edge
            return self.z_sidewalk(s, X, np.minimum(s * Y - self.Wr / 2, sidewalk_w))

        self.mesh.add_heightfield(lambda u, v: self.xy(s, u, v), z_plaza, (0.0, self.L), plaza_d, 0.25,
                                  C.SIDEWALK, pid)
        riser = rise / n_steps
        tread = float(self.rng.uniform(0.33, 0.38))
        d_wall = sidewalk_w + depth_front
        back = 10.0
        z_wall_base = float(self.z_sidewalk(s, (x0 + x1) / 2, sidewalk_w))
        z_top = z_wall_base + rise
        # the stair cut into the wall, ascending away from the road: n - 1 boxes, the last
        # riser is the face of the terrace block behind them
        fs = self.frame(s, x1 if s == 1 else x0, d_wall, "in")
        risers, treads, _, run = self.add_flight(fs, 0.0, z_wall_base, n_steps - 1, riser, tread,
                                                 (0.0, x1 - x0), tread, stid, side_labels=None)
        treads = np.append(treads, tread)
        risers = np.append(risers, z_top - z_wall_base - risers.sum())
        # terrace block left and right of the stair (front face = retaining wall) and behind it
        for xa, xb, da in ((0.0, x0, 0.0), (x1, self.L, 0.0), (x0, x1, run)):
            if xb - xa < 0.05:
                continue
            f = self.frame(s, xa, d_wall + da, "x")
            vr = self.toward_facade(f, s, back - da)
            road_face = "right" if vr[0] == 0.0 else "left"
            labels = {"top": C.SIDEWALK, road_face: C.RISER if da > 0 else C.OTHER}
            if xa > 0.0 and da == 0.0:
                labels["front"] = C.OTHER
            if xb < self.L and da == 0.0:
                labels["back"] = C.OTHER
            self.mesh.add_box(f, (0.0, xb - xa), vr, (z_wall_base - 0.5, z_top), labels, tid if da == 0 else stid)
        self.objects["stairs"].append(self._stair_record(stid, "straight", s, risers, treads, x1 - x0, fs,
                                                         coplanar=True, footprint=self._fp(fs, 0.0, run, 0.0, x1 - x0),
                                                         base_z=z_wall_base))
        self.objects["sidewalks"].append({"id": pid, "side": s, "what": "plaza", "width_m": depth_front,
                                          "min_width_m": depth_front,
                                          "footprint": self.xy(
                                              s, np.array([0, self.L, self.L, 0]),
                                              np.array([sidewalk_w, sidewalk_w, d_wall, d_wall])).tolist()})
        self.objects["sidewalks"].append({"id": tid, "side": s, "what": "terrace", "elevation_m": rise,
                                          "width_m": back, "min_width_m": back})
        self.objects["obstacles"].append({"id": wid, "what": "retaining wall", "side": s, "height_m": rise})
        return d_wall + back

    # -- the path of the vehicle ----------------------------------------------------------
    def path(self):
        # the right-hand lane; beside a parking lane on the right, the lane next to it
        y = -self.Wr / 2 + 3.0 if self.parking_right else -self.Wr / 4
        x = np.linspace(0.0, self.L, 50)
        return np.column_stack([x, np.full_like(x, y), self.z_road(x, y) + 2.3])


def _setup_sides(st, rng, kind):
    for s in (1, -1):
        if kind == "lowcurb":
            sidewalk_h = float(rng.uniform(0.03, 0.05))
        else:
            sidewalk_h = float(rng.uniform(0.08, 0.18))
        width = float(rng.uniform(2.5, 5.0)) if kind != "plaza" or s == -1 else float(rng.uniform(3.0, 4.0))
        st.side[s] = {"H": sidewalk_h, "width": width, "lowered": [], "facade_h": float(rng.uniform(8.0, 16.0))}
    if kind == "street":
        st.side[-1]["width"] = float(rng.uniform(4.5, 5.5))  # room for the terrace
    # a zebra crossing: lowered curbs and curb ramps on both sides
    xc = float(rng.uniform(0.3, 0.4) * st.L)
    cw = 4.0
    for s in (1, -1):
        sidewalk_h = st.side[s]["H"]
        h_low = float(rng.uniform(0.0, 0.02))
        slope = float(rng.uniform(0.06, 0.10))
        # the sidewalk comes down to the lowered curb over a curb ramp (a curb lowered under
        # a sidewalk that stays up would leave its step behind the face)
        dip = (sidewalk_h - h_low) / slope if sidewalk_h - h_low > 0.005 else 0.0
        st.side[s]["lowered"].append({"x0": xc - cw / 2, "x1": xc + cw / 2, "h": h_low, "flare": 1.0,
                                      "dip": min(dip, st.side[s]["width"] - 1.0), "purpose": "crossing"})
        st.reserve(s, xc - cw / 2 - 1.0, xc + cw / 2 + 1.0)
    if kind == "lowcurb":
        for s in (1, -1):
            x0 = float(rng.uniform(0.6, 0.75) * st.L)
            # a driveway: the sidewalk ramps down to road level at 8 % (no random draw, so the
            # rest of the scene is as before)
            st.side[s]["lowered"].append({"x0": x0, "x1": x0 + 3.0, "h": 0.0, "flare": 0.5,
                                          "dip": min(st.side[s]["H"] / 0.08, st.side[s]["width"] - 1.0),
                                          "purpose": "flush"})
            st.reserve(s, x0 - 0.5, x0 + 3.5)
    return xc, cw


def free_interval(st, s, length, lo=0.1, hi=0.9, tries=50):
    """A free x interval of *length* on side *s*, or None."""
    if hi * st.L - length <= lo * st.L:
        return None
    for _ in range(tries):
        x0 = float(st.rng.uniform(lo * st.L, hi * st.L - length))
        if x0 > 0.5 and x0 + length < st.L - 0.5 and st.free(s, x0, x0 + length):
            return x0
    return None


def _add_kind_features(st, rng, kind):
    """The stairs, terraces, gardens and plazas of a scene *kind*, in the order their random
    draws are made. Returns each side's facade recesses (x0, x1, depth)."""
    recesses = {1: [], -1: []}
    if kind == "slope":  # the garden first: it is what this kind is for
        garden_len = min(25.0, 0.4 * st.L)
        x0 = free_interval(st, 1, garden_len)
        if x0 is not None:
            st.add_garden_slope(1, x0, x0 + garden_len, float(rng.uniform(0.8, 1.8)), int(rng.integers(6, 12)))
            recesses[1].append((x0, x0 + garden_len, 4.0))
    if kind in ("street", "slope", "lowcurb"):
        n = int(rng.integers(3, 7))
        x0 = free_interval(st, 1, 2.5)
        if x0 is not None:
            recesses[1].append(st.add_entrance_stair(1, x0, float(rng.uniform(1.5, 2.5)), n, protrude_steps=0))
        n = int(rng.integers(3, 6))
        x0 = free_interval(st, -1, 2.5)
        if x0 is not None:
            recesses[-1].append(st.add_entrance_stair(-1, x0, float(rng.uniform(1.5, 2.5)), n,
                                                      protrude_steps=int(rng.integers(1, min(n, 3) + 1))))
    if kind == "street":
        x0 = free_interval(st, 1, 6.0)
        if x0 is not None:
            recesses[1].append(st.add_l_stair(1, x0, 1.4, int(rng.integers(3, 6)), int(rng.integers(3, 7))))
        rise = float(rng.uniform(0.35, 0.6))
        slope = float(rng.uniform(0.05, 0.08))
        x0 = free_interval(st, -1, rise / slope + 14.0, lo=0.15, hi=0.95)
        if x0 is not None:
            st.add_terrace(-1, x0 + rise / slope, 10.0, 2.2, rise, slope)
        x0 = free_interval(st, 1, 3.0)
        if x0 is not None:
            st.narrow_sidewalk(1, x0, x0 + 3.0, st.side[1]["width"] - float(rng.uniform(0.9, 1.4)))
    if kind == "plaza":
        width = float(rng.uniform(6.0, 10.0))
        x0 = float(rng.uniform(0.45, 0.55) * st.L)
        st.add_plaza(1, x0, x0 + width, float(rng.uniform(8.0, 14.0)), float(rng.uniform(0.9, 1.6)),
                     int(rng.integers(6, 11)))
    return recesses


def _add_furniture(st, rng):
    """Trees, poles, a bench and pedestrians on both sidewalks."""
    for s in (1, -1):
        sidewalk_w = st.side[s]["width"]
        for x in np.arange(float(rng.uniform(3, 8)), st.L - 3, float(rng.uniform(9, 13))):
            if sidewalk_w >= 3.0 and st.free(s, x - 0.8, x + 0.8):
                st.add_tree(s, float(x), 1.0)
                st.reserve(s, x - 0.8, x + 0.8)
        for x in np.arange(float(rng.uniform(5, 15)), st.L - 2, 20.0):
            if st.free(s, x - 0.3, x + 0.3, margin=0.2):
                st.add_pole(s, float(x), 0.4)
        xb = free_interval(st, s, 2.0)
        if xb is not None and sidewalk_w >= 3.0:
            st.add_bench(s, xb, sidewalk_w - 0.7)
            st.reserve(s, xb, xb + 1.8)
        for _ in range(int(rng.integers(1, 4))):
            xp = free_interval(st, s, 0.5)
            if xp is not None:
                st.add_pedestrian(s, xp, float(rng.uniform(0.8, sidewalk_w - 0.6)))


def _add_cars(st, rng, kind, xc, cw):
    """Cars along the road (both sides for ``lowcurb``), parked or driving past the zebra
    crossing at *xc* (width *cw*) and the driveways."""
    car_sides = (1, -1) if kind == "lowcurb" else (1,)
    st.parking_right = -1 in car_sides
    for s in car_sides:
        x = float(rng.uniform(2.0, 6.0))
        while x < st.L - 5.0:
            if abs(x - xc) > cw / 2 + 3.0:
                # nobody may park across a driveway (e.g. Spain's Reglamento General de
                # Circulacion art. 94, France's Code de la route R417-10): a car spans
                # about x - 0.1 .. x + 4.7; it keeps 0.5 m off the driveway's flares
                st.add_car(x + 2.3, s * (st.Wr / 2 - 1.1),
                           parked=not any(lw["purpose"] == "flush" and x - 0.1 < lw["x1"] + 0.5
                                          and x + 4.7 > lw["x0"] - 0.5 for lw in st.side[s]["lowered"]))
            x += float(rng.uniform(5.5, 9.0))


def build_layout(kind="street", rng=None, length_m=100.0):
    """Lay out a scene of *kind* (one of :data:`SCENE_KINDS`).

    In order (each step draws from *rng*, so the order is part of the scene): the sides,
    road, curbs and sidewalks; the kind's stairs, terraces, garden or plaza; the facades;
    street furniture and people; the cars.

    Parameters
    ----------
    kind : str
    rng : numpy.random.Generator
    length_m : float
        Length of the street, >= 20 m.

    Returns
    -------
    Layout
    """
    if kind not in SCENE_KINDS:
        raise ValueError(f"unknown scene kind {kind!r}; choose one of {', '.join(SCENE_KINDS)}")
    if length_m < 20:
        raise ValueError(f"length_m must be >= 20, got {length_m}")
    rng = np.random.default_rng() if rng is None else rng
    st = StreetBuilder(rng, length_m, kind)
    if kind == "slope":
        st.grade = float(rng.uniform(0.04, 0.07))
    xc, cw = _setup_sides(st, rng, kind)
    st.add_road()
    for s in (1, -1):
        st.add_curb_and_sidewalk(s)
    recesses = _add_kind_features(st, rng, kind)
    for s in (1, -1):
        if kind == "plaza" and s == 1:
            continue
        st.add_facade(s, recesses[s])
    _add_furniture(st, rng)
    _add_cars(st, rng, kind, xc, cw)
    return Layout(mesh=st.mesh, objects=st.objects, path_xyz=st.path(), length_m=st.L, kind=kind)
