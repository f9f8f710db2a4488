"""A routable pedestrian network from the accessibility layers, and accessible routes.

The network is a grid graph (networkx) over every walkable surface of the layers:
sidewalks, ramps and curb ramps, stairs, and the road (where people cross). A node is a
cell of ``cell_m`` (default 0.5 m) whose centre lies on a surface; an edge joins two
8-neighbour cells and carries what a user profile is checked against:

- ``width_m``: the clear width there, twice the larger clearance of its two cells, the
  clearance of a cell being its distance to the nearest ground of another kind
  (pedestrian surfaces end at the road and at whatever is not walkable; the road ends at
  whatever is not walkable). A 0.8 m passage has no cell with more than 0.4 m clearance.
- ``slope_pct``: the steeper running slope of the surfaces of its cells (sidewalk, ramp;
  the road counts 0);
- ``kerb_height_m``: the height of the highest curb stretch the edge crosses (0 if
  none); an edge from road to a pedestrian surface that crosses no measured curb gets
  ``None`` (unmeasured, see :class:`Profile`);
- ``step_count``: the stair's step count on an edge that touches a stair, else 0;
- ``length_m``, and the source features of its cells (layer and fid).

:func:`route` finds the shortest route a :class:`Profile` allows between two points, or
says which edges block it (a :class:`RouteResult`); :func:`unreachable` outlines the places that cannot be reached
from the street (the road) with a profile.

Complexity: O(C) nodes and edges for C cells (C = walkable area / cell_m²); a route is a
Dijkstra search, O(E log V).
"""
import dataclasses
import math

import networkx as nx
import numpy as np
import shapely
from scipy import ndimage
from scipy.spatial import cKDTree

from .errors import InputError
from .features.raster import Grid, polygonize, rasterize

__all__ = ["Profile", "PedestrianNetwork", "RouteResult", "AccessibleRoute", "build_network", "route", "unreachable",
           "accessible_route", "ROUTE_LAYERS", "BLOCK_REASONS"]

#: surface layers of the network; a cell on several takes the first
SURFACES = ("stairs", "ramps", "sidewalks", "roads")
#: edge attribute -> barrier reason when a profile refuses it
BLOCK_REASONS = {"kerb_height_m": "kerb_too_high", "unmeasured_kerb": "unmeasured_kerb",
                 "width_m": "too_narrow", "slope_pct": "too_steep", "step_count": "steps"}
_NEIGHBOURS = ((1, 0), (0, 1), (1, 1), (1, -1))  # each undirected 8-neighbour pair once


@dataclasses.dataclass(frozen=True)
class Profile:
    """What a user can pass.

    Attributes
    ----------
    name : str
    max_kerb_m : float
        Highest curb the user can cross (m).
    min_width_m : float
        Narrowest clear width the user needs (m).
    max_slope_pct : float
        Steepest running slope the user can climb (%).
    steps_allowed : bool
    unmeasured_kerb_passable : bool
        Whether a road-to-pedestrian transition with no measured curb is taken as passable
        (True for walking; False for a wheelchair: unmeasured is not barrier-free).
    """

    name: str = "custom"
    max_kerb_m: float = math.inf
    min_width_m: float = 0.0
    max_slope_pct: float = math.inf
    steps_allowed: bool = True
    unmeasured_kerb_passable: bool = True

    @classmethod
    def walking(cls):
        return cls(name="walking")

    @classmethod
    def wheelchair(cls, standard):
        """The wheelchair user of a standard profile: its limit for a kerb a wheelchair can
        still cross, its wheelchair passage width and its steepest (shortest) ramp."""
        return cls(name=f"wheelchair ({standard.id})",
                   max_kerb_m=standard.value("curb_wheelchair_limited_max_m"),
                   min_width_m=standard.value("wheelchair_passage_min_m"),
                   max_slope_pct=standard.ramp_max_slope_pct(0.0), steps_allowed=False,
                   unmeasured_kerb_passable=False)

    @classmethod
    def named(cls, kind, standard="iso21542", **limits):
        """'wheelchair' (of *standard*, an id, path or Standard), 'walking', or 'custom'
        with *limits* (max_kerb_m, min_width_m, max_slope_pct, steps_allowed); a custom
        profile takes an unmeasured kerb as a barrier."""
        if kind == "wheelchair":
            from .features.standards import load_standard

            return cls.wheelchair(load_standard(standard))
        if kind == "walking":
            return cls.walking()
        if kind == "custom":
            return cls(name="custom", unmeasured_kerb_passable=False, **limits)
        raise InputError(f"Unknown user profile {kind!r}: use wheelchair, walking or custom.")

    def violations(self, edge):
        """[(attribute, value, limit)] of an edge's attributes this profile refuses."""
        out = []
        kerb = edge["kerb_height_m"]
        if kerb is None:
            if not self.unmeasured_kerb_passable:
                out.append(("unmeasured_kerb", None, self.max_kerb_m))
        elif kerb > self.max_kerb_m:
            out.append(("kerb_height_m", kerb, self.max_kerb_m))
        if edge["width_m"] < self.min_width_m:
            out.append(("width_m", edge["width_m"], self.min_width_m))
        if edge["slope_pct"] > self.max_slope_pct:
            out.append(("slope_pct", edge["slope_pct"], self.max_slope_pct))
        if edge["step_count"] and not self.steps_allowed:
            out.append(("step_count", edge["step_count"], 0))
        return out

    def allows(self, edge):
        return not self.violations(edge)


@dataclasses.dataclass
class PedestrianNetwork:
    """The graph and its grid: ``graph`` (networkx.Graph, nodes are flat cell indices
    with ``xy``, ``surface``, ``fid``), ``grid`` (the cells), ``xy`` (V, 2) node centres
    and ``nodes`` (V,) their ids, for nearest-node lookups."""

    graph: nx.Graph
    grid: Grid
    xy: np.ndarray
    nodes: np.ndarray

    def nearest(self, point, max_distance_m=5.0):
        """The node nearest *point* (x, y); InputError if none lies within *max_distance_m*."""
        d, i = cKDTree(self.xy).query(np.asarray(point, dtype=float)[:2])
        if not np.isfinite(d) or d > max_distance_m:
            raise InputError(f"Point ({point[0]:.2f}, {point[1]:.2f}) is {d:.1f} m from the nearest walkable "
                             f"surface of the layers (more than {max_distance_m:g} m): pick a point on a "
                             f"sidewalk, ramp, stair or road.")
        return int(self.nodes[i])


def _surface_value(rec, layer):
    """(running slope %, step count) a cell on this feature carries."""
    slope = 0.0
    steps = 0
    if layer in ("sidewalks", "ramps"):
        slope = abs(float(rec.get("running_slope_pct") or 0.0))
    if layer == "stairs":
        steps = int(rec.get("step_count") or 0)
    return slope, steps


def build_network(layers, cell_m=0.5, clearance_cell_m=0.1):
    """The pedestrian network of accessibility layers (records with shapely geometries).

    Parameters
    ----------
    layers : dict layer -> records (``extract_features`` output or ``read_gpkg``)
    cell_m : float
        Node spacing (m).
    clearance_cell_m : float
        Resolution of the clearance (distance) raster (m).

    Returns
    -------
    PedestrianNetwork

    The steps: the features of the :data:`SURFACES` burnt onto the node grid, the first
    layer winning (:func:`_on_cells`); each cell's clearance, on a finer raster
    (:func:`_clearance`); the edges between 8-neighbour walkable cells
    (:func:`_neighbour_pairs`) with their length, width, slope and steps, and the highest
    curb each crosses (:func:`_kerbs_crossed`); the graph of them (:func:`_graph`).
    """
    if cell_m <= 0 or clearance_cell_m <= 0:
        raise ValueError("cell_m and clearance_cell_m must be > 0")
    feats = [(layer, i, rec) for layer in SURFACES for i, rec in enumerate(layers.get(layer, []))
             if rec.get("geometry") is not None and not rec["geometry"].is_empty]
    if not any(layer != "roads" for layer, _, _ in feats):
        raise InputError("The layers hold no sidewalk, ramp or stair: there is nothing to route on; "
                         "extract the layers from a classified scan first.")
    bounds = np.array([rec["geometry"].bounds for _, _, rec in feats])
    corners = np.vstack([bounds[:, :2], bounds[:, 2:]])
    grid = Grid(corners, cell_m, pad=2)
    fine = Grid(corners, clearance_cell_m, pad=4)
    geoms = [rec["geometry"] for _, _, rec in feats]
    layer_code = np.array([SURFACES.index(layer) for layer, _, _ in feats], dtype=np.int16)
    road_code = SURFACES.index("roads")
    feature, surface = _on_cells(geoms, layer_code, grid)
    ii, jj = np.meshgrid(np.arange(grid.shape[0]), np.arange(grid.shape[1]), indexing="ij")
    centres = grid.centres(ii.ravel(), jj.ravel())
    _, fine_surface = _on_cells(geoms, layer_code, fine)
    clearance = _clearance(fine, fine_surface, centres, surface.ravel() == road_code, road_code, clearance_cell_m)

    slope = np.zeros(len(feats))
    steps = np.zeros(len(feats), dtype=np.int64)
    for k, (layer, _, rec) in enumerate(feats):
        slope[k], steps[k] = _surface_value(rec, layer)

    # edges between 8-neighbour walkable cells
    flat_surface = surface.ravel()
    walk = flat_surface >= 0
    a, b = _neighbour_pairs(walk, ii, jj, grid.shape)
    length = np.linalg.norm(centres[a] - centres[b], axis=1)
    width = 2.0 * np.maximum(clearance[a], clearance[b])
    fa, fb = feature.ravel()[a], feature.ravel()[b]
    edge_slope = np.maximum(slope[fa], slope[fb])
    edge_steps = np.maximum(steps[fa], steps[fb])
    kerb, crossed = _kerbs_crossed(layers.get("curbs", []), centres, a, b)
    transition = (flat_surface[a] == road_code) != (flat_surface[b] == road_code)
    unmeasured = transition & ~crossed

    node_ids = np.flatnonzero(walk)
    fids = [rec.get("fid", index + 1) for _, index, rec in feats]
    kerb_values = [None if u else k for u, k in zip(unmeasured.tolist(), np.round(kerb, 3).tolist())]
    graph = _graph(node_ids, centres, flat_surface, [fids[f] for f in feature.ravel()[node_ids].tolist()],
                   zip(a.tolist(), b.tolist(), length.tolist(), np.round(width, 3).tolist(), edge_slope.tolist(),
                       edge_steps.tolist(), kerb_values))
    return PedestrianNetwork(graph=graph, grid=grid, xy=centres[node_ids], nodes=node_ids)


def _on_cells(geoms, layer_code, g):
    """Feature index and surface code of every cell of grid *g* ((nx, ny) int32 and
    int16; -1: none) of the geometries *geoms* with layer codes *layer_code* (F,); the
    first of :data:`SURFACES` wins (it is burnt last)."""
    burnt = rasterize(geoms[::-1], g)
    feature = np.where(burnt >= 0, len(geoms) - 1 - burnt, -1).astype(np.int32)
    return feature, np.where(feature >= 0, layer_code[np.clip(feature, 0, None)], -1).astype(np.int16)


def _clearance(fine, fine_surface, centres, is_road, road_code, clearance_cell_m):
    """Each node cell's clearance (C,) in metres: the distance from its centre (*centres*
    (C, 2)) to the nearest ground of another kind, on the finer grid *fine* with its
    surface codes *fine_surface*. Pedestrian surfaces end at the road and at whatever is
    not walkable; the road (*is_road* (C,)) ends at whatever is not walkable."""
    clear_ped = ndimage.distance_transform_edt((fine_surface >= 0) & (fine_surface != road_code)) * clearance_cell_m
    clear_road = ndimage.distance_transform_edt(fine_surface >= 0) * clearance_cell_m
    fidx = fine.index(centres)
    return np.where(is_road, clear_road[fidx[:, 0], fidx[:, 1]], clear_ped[fidx[:, 0], fidx[:, 1]])


def _neighbour_pairs(walk, ii, jj, shape):
    """The pairs of 8-neighbour cells (flat indices a, b (E,)) that are both *walk* (C,),
    each undirected pair once; *ii*, *jj*: the cells' indices on the grid of *shape*."""
    a_list, b_list = [], []
    ni, nj = shape
    for di, dj in _NEIGHBOURS:
        i0, i1 = max(0, -di), ni - max(0, di)
        j0, j1 = max(0, -dj), nj - max(0, dj)
        a = (ii[i0:i1, j0:j1] * nj + jj[i0:i1, j0:j1]).ravel()
        b = ((ii[i0:i1, j0:j1] + di) * nj + jj[i0:i1, j0:j1] + dj).ravel()
        keep = walk[a] & walk[b]
        a_list.append(a[keep])
        b_list.append(b[keep])
    return np.concatenate(a_list), np.concatenate(b_list)


def _kerbs_crossed(curbs, centres, a, b):
    """The height of the highest curb stretch (of the records *curbs*) each edge's segment
    between the cell centres *a* and *b* intersects (E,), 0 where none, and whether it
    crosses any (E,) bool."""
    kerb = np.zeros(len(a))
    crossed = np.zeros(len(a), dtype=bool)
    curbs = [r for r in curbs if r.get("geometry") is not None]
    if curbs and len(a):
        segments = shapely.linestrings(np.stack([centres[a], centres[b]], axis=1))
        tree = shapely.STRtree([r["geometry"] for r in curbs])
        edge_i, curb_i = tree.query(segments, predicate="intersects")
        heights = np.array([float(r.get("height_m") or 0.0) for r in curbs])
        np.maximum.at(kerb, edge_i, np.clip(heights[curb_i], 0, None))
        crossed[edge_i] = True
    return kerb, crossed


def _graph(node_ids, centres, flat_surface, node_fids, edges):
    """The networkx graph of the walkable cells *node_ids* (V,) (their centre, surface and
    source fid *node_fids*, V) and the *edges*: (a, b, length_m, width_m, slope_pct,
    step_count, kerb_height_m) each."""
    graph = nx.Graph()
    graph.add_nodes_from(
        (n, {"xy": (x, y), "surface": SURFACES[s], "fid": f})
        for n, (x, y), s, f in zip(node_ids.tolist(), centres[node_ids].tolist(),
                                   flat_surface[node_ids].tolist(), node_fids))
    graph.add_edges_from(
        (u, v, {"length_m": ln, "width_m": w, "slope_pct": sl, "step_count": st, "kerb_height_m": kb})
        for u, v, ln, w, sl, st, kb in edges)
    return graph


def _allowed(net, profile):
    return nx.subgraph_view(net.graph, filter_edge=lambda u, v: profile.allows(net.graph.edges[u, v]))


@dataclasses.dataclass
class RouteResult:
    """The route :func:`route` found for a profile.

    Attributes
    ----------
    found : bool
        Whether the profile can take the route.
    geometry : shapely LineString or Point, or None
        The route; when none is allowed, the shortest route ignoring the profile; None
        when the two points lie on surfaces that do not connect at all.
    length_m : float or None
        Its length (m).
    blocking : list of dict
        When not found: the edges of that unconstrained route the profile refuses, merged
        into one record per barrier (``reason``, ``value``, ``limit``, ``xy``,
        ``surface``, ``fid``), in route order.
    message : str
        What blocks the route ("" when found).
    """

    found: bool
    geometry: object
    length_m: float
    blocking: list
    message: str


def route(net, start_xy, end_xy, profile):
    """The shortest route *profile* allows from *start_xy* to *end_xy*.

    Returns
    -------
    RouteResult
    """
    s, t = net.nearest(start_xy), net.nearest(end_xy)
    g = net.graph
    try:
        path = nx.shortest_path(_allowed(net, profile), s, t, weight="length_m")
        found = True
    except nx.NetworkXNoPath:
        found = False
        try:
            path = nx.shortest_path(g, s, t, weight="length_m")
        except nx.NetworkXNoPath:
            return RouteResult(found=False, geometry=None, length_m=None, blocking=[],
                               message="the two points lie on surfaces that do not connect at all")
    coords = [g.nodes[n]["xy"] for n in path]
    geometry = shapely.LineString(coords) if len(coords) > 1 else shapely.Point(coords[0])
    length = float(sum(g.edges[u, v]["length_m"] for u, v in zip(path[:-1], path[1:])))
    blocking = [] if found else _blocking(g, path, profile)
    return RouteResult(found=found, geometry=geometry, length_m=round(length, 2), blocking=blocking,
                       message="" if found else f"no route for {profile.name}: "
                                                + "; ".join(f"{b['reason']} at ({b['xy'][0]:.1f}, {b['xy'][1]:.1f})"
                                                            for b in blocking))


def _blocking(g, path, profile):
    """The edges of *path* (node ids) on graph *g* that *profile* refuses, merged into one
    record per barrier (consecutive edges refused for one reason), in route order."""
    blocking = []
    for u, v in zip(path[:-1], path[1:]):
        edge = g.edges[u, v]
        for attr, value, limit in profile.violations(edge):
            reason = BLOCK_REASONS[attr]
            node = g.nodes[v] if g.nodes[v]["surface"] != "roads" else g.nodes[u]
            if blocking and blocking[-1]["reason"] == reason and blocking[-1]["_last"] == u:
                blocking[-1]["_last"] = v  # the same barrier, one cell further
                if value is not None and blocking[-1]["value"] is not None:
                    blocking[-1]["value"] = max(blocking[-1]["value"], value) if attr != "width_m" \
                        else min(blocking[-1]["value"], value)
                continue
            blocking.append({"reason": reason, "value": value, "limit": limit, "_last": v,
                             "xy": tuple(np.mean([g.nodes[u]["xy"], g.nodes[v]["xy"]], axis=0)),
                             "surface": node["surface"], "fid": node["fid"]})
    for b in blocking:
        b.pop("_last")
    return blocking


def unreachable(net, profile, min_area_m2=1.0):
    """Places (polygons) that *profile* cannot reach from the street.

    The street is the road: every node of the roads layer. A pedestrian cell not
    connected to any of them by edges the profile allows is unreachable.

    Returns
    -------
    list of dict: ``geometry`` (Polygon/MultiPolygon), ``area_m2``, ``surfaces``
    (layers it lies on), ``blocked_by`` (the reasons of the refused edges around it).
    """
    g = net.graph
    allowed = _allowed(net, profile)
    roads = [n for n, d in g.nodes(data=True) if d["surface"] == "roads"]
    reach = set()
    if roads:
        for comp in nx.connected_components(allowed):
            if not comp.isdisjoint(roads):
                reach |= comp
    lost = np.array([n for n in g.nodes if n not in reach and g.nodes[n]["surface"] != "roads"], dtype=np.int64)
    if not len(lost):
        return []
    mask = np.zeros(net.grid.shape, dtype=bool)
    mask.ravel()[lost] = True
    labels, n = ndimage.label(mask, structure=np.ones((3, 3), bool))
    out = []
    for k in range(1, n + 1):
        cells = np.flatnonzero(labels.ravel() == k)
        area = len(cells) * net.grid.cell ** 2
        if area < min_area_m2:
            continue
        part = labels == k
        geom = polygonize(part, net.grid)
        cellset = set(cells.tolist())
        surfaces = sorted({g.nodes[c]["surface"] for c in cells.tolist()})
        reasons = set()
        for c in cells.tolist():
            for nb in g.neighbors(c):
                if nb not in cellset:
                    for attr, _, _ in profile.violations(g.edges[c, nb]):
                        reasons.add(BLOCK_REASONS[attr])
        out.append({"geometry": geom, "area_m2": round(area, 2), "surfaces": ", ".join(surfaces),
                    "blocked_by": ", ".join(sorted(reasons)), "profile": profile.name})
    return out


#: layers written by :func:`accessible_route` (schema like ``features.schema.LAYERS``)
ROUTE_LAYERS = {
    "route": ("LineString", [
        ("found", "int", "1 when the profile can take the route; 0: the line is the shortest route "
                         "ignoring the profile, blocked where the blocking points say"),
        ("length_m", "float", "length of the route (m)"),
        ("profile", "str", "the user profile"),
        ("message", "str", "what blocks the route, if anything"),
    ]),
    "blocking": ("Point", [
        ("reason", "str", "kerb_too_high / unmeasured_kerb / too_narrow / too_steep / steps"),
        ("value", "float", "the measured value (m, %, or steps)"),
        ("limit", "float", "the profile's limit"),
        ("surface", "str", "layer of the surface where it blocks"),
        ("source_fid", "int", "fid of that feature"),
        ("profile", "str", "the user profile"),
    ]),
    "unreachable": ("Polygon", [
        ("area_m2", "float", "area (m^2)"),
        ("surfaces", "str", "layers it lies on"),
        ("blocked_by", "str", "what cuts it off from the street"),
        ("profile", "str", "the user profile"),
    ]),
}


@dataclasses.dataclass
class AccessibleRoute:
    """What :func:`accessible_route` found.

    Attributes
    ----------
    layers : dict layer of :data:`ROUTE_LAYERS` -> records (``geometry`` + fields)
    result : RouteResult
    """

    layers: dict
    result: RouteResult


def accessible_route(layers, start_xy, end_xy, profile, cell_m=0.5):
    """Route, blocking points and unreachable places of *profile* on *layers*.

    Returns
    -------
    AccessibleRoute
    """
    net = build_network(layers, cell_m=cell_m)
    res = route(net, start_xy, end_xy, profile)
    out = {"route": [], "blocking": [], "unreachable": unreachable(net, profile)}
    if res.geometry is not None and res.geometry.geom_type == "LineString":
        out["route"].append({"geometry": res.geometry, "found": int(res.found), "length_m": res.length_m,
                             "profile": profile.name, "message": res.message[:250]})
    for b in res.blocking:
        out["blocking"].append({"geometry": shapely.Point(b["xy"]), "reason": b["reason"], "value": b["value"],
                                "limit": None if b["limit"] is None or math.isinf(b["limit"]) else b["limit"],
                                "surface": b["surface"], "source_fid": b["fid"], "profile": profile.name})
    return AccessibleRoute(layers=out, result=res)

