"""The pedestrian network and accessible routes on constructed layers."""
import math

import pytest
import shapely

from urban_ground.core.errors import InputError
from urban_ground.core.features.standards import load_standard
from urban_ground.core.network import Profile, accessible_route, build_network, route, unreachable

WHEELCHAIR = Profile.wheelchair(load_standard("iso21542"))


def _street(lowered=False, neck_m=None, stairs=False):
    """A 20 x 6 m road, a 3 m sidewalk beyond a 12 cm curb along y = 6; optionally a 4 m
    lowered stretch (x 8-12), a neck of the sidewalk (x 14-15) and a terrace up 3 steps."""
    road = shapely.box(0, 0, 20, 6)
    walk = shapely.box(0, 6, 20, 9)
    if neck_m is not None:  # a wall standing into the sidewalk leaves neck_m of it
        walk = walk.difference(shapely.box(14, 6 + neck_m, 15, 9))
    if lowered:
        curbs = [{"geometry": shapely.LineString([(0, 6), (8, 6)]), "height_m": 0.12, "kerb": "raised"},
                 {"geometry": shapely.LineString([(8, 6), (12, 6)]), "height_m": 0.01, "kerb": "lowered"},
                 {"geometry": shapely.LineString([(12, 6), (20, 6)]), "height_m": 0.12, "kerb": "raised"}]
    else:
        curbs = [{"geometry": shapely.LineString([(0, 6), (20, 6)]), "height_m": 0.12, "kerb": "raised"}]
    layers = {"roads": [{"geometry": road, "fid": 1}],
              "sidewalks": [{"geometry": walk, "fid": 1, "running_slope_pct": 1.0}],
              "curbs": [dict(c, fid=i + 1) for i, c in enumerate(curbs)], "ramps": [], "stairs": []}
    if stairs:
        layers["stairs"] = [{"geometry": shapely.box(2, 9, 4, 10), "fid": 1, "step_count": 3}]
        layers["sidewalks"].append({"geometry": shapely.box(0, 10, 6, 14), "fid": 2, "running_slope_pct": 0.5})
    return layers


def test_network_edges_carry_width_slope_kerb_and_steps():
    net = build_network(_street(stairs=True))
    g = net.graph
    kerbs = {d["kerb_height_m"] for _, _, d in g.edges(data=True)}
    assert 0.12 in kerbs and 0.0 in kerbs
    assert max(d["step_count"] for _, _, d in g.edges(data=True)) == 3
    assert max(d["slope_pct"] for _, _, d in g.edges(data=True)) == 1.0
    # the middle of the 3 m sidewalk has 1.5 m of clearance on either side: width 3 m
    widths = [d["width_m"] for u, v, d in g.edges(data=True)
              if g.nodes[u]["surface"] == g.nodes[v]["surface"] == "sidewalks"
              and g.nodes[u]["fid"] == g.nodes[v]["fid"] == 1]
    assert max(widths) == pytest.approx(3.0, abs=0.25)


def test_raised_curb_blocks_a_wheelchair_and_not_a_walker():
    net = build_network(_street())
    walk = route(net, (10, 3), (10, 8), Profile.walking())
    assert walk.found and walk.length_m == pytest.approx(5.0, abs=0.8)
    wheel = route(net, (10, 3), (10, 8), WHEELCHAIR)
    assert not wheel.found
    assert [b["reason"] for b in wheel.blocking] == ["kerb_too_high"]
    assert wheel.blocking[0]["value"] == pytest.approx(0.12)
    assert wheel.blocking[0]["limit"] == pytest.approx(0.03)
    assert abs(wheel.blocking[0]["xy"][1] - 6.0) < 0.5  # at the curb
    assert "kerb_too_high" in wheel.message


def test_wheelchair_detours_over_the_lowered_stretch():
    net = build_network(_street(lowered=True))
    walk = route(net, (2, 3), (2, 8), Profile.walking())
    wheel = route(net, (2, 3), (2, 8), WHEELCHAIR)
    assert walk.found and wheel.found
    assert wheel.length_m > walk.length_m + 8  # via x = 8-12 and back
    xs = [x for x, _ in wheel.geometry.coords]
    crossing = [x for (x, y0), (_, y1) in zip(wheel.geometry.coords[:-1], wheel.geometry.coords[1:])
                if (y0 - 6) * (y1 - 6) < 0]
    assert crossing and all(7.5 <= x <= 12.5 for x in crossing) and max(xs) >= 7.5


def test_narrow_passage_blocks_a_wheelchair():
    net = build_network(_street(lowered=True, neck_m=0.6))
    wheel = route(net, (10, 8), (18, 8), WHEELCHAIR)
    assert not wheel.found
    assert "too_narrow" in [b["reason"] for b in wheel.blocking]
    narrow = [b for b in wheel.blocking if b["reason"] == "too_narrow"][0]
    assert narrow["value"] < 0.8 and 13.5 <= narrow["xy"][0] <= 15.5
    wide = Profile(name="narrow chair", min_width_m=0.5)
    assert route(net, (10, 8), (18, 8), wide).found


def test_terrace_up_steps_is_unreachable_by_wheelchair():
    layers = _street(lowered=True, stairs=True)
    net = build_network(layers)
    lost = unreachable(net, WHEELCHAIR)
    assert len(lost) == 1
    place = lost[0]
    assert "sidewalks" in place["surfaces"] and "steps" in place["blocked_by"]
    assert place["geometry"].buffer(0.3).contains(shapely.box(0.5, 10.5, 5.5, 13.5))
    assert unreachable(net, Profile.walking()) == []
    up = route(net, (3, 8), (3, 12), WHEELCHAIR)
    assert not up.found and [b["reason"] for b in up.blocking] == ["steps"]


def test_accessible_route_records_and_bad_points():
    out = accessible_route(_street(), (10, 3), (10, 8), WHEELCHAIR)
    assert out.layers["route"][0]["found"] == 0 and out.layers["blocking"][0]["reason"] == "kerb_too_high"
    assert math.isclose(out.layers["blocking"][0]["limit"], 0.03)
    with pytest.raises(InputError, match="walkable surface"):
        accessible_route(_street(), (100, 100), (10, 8), WHEELCHAIR)
    with pytest.raises(InputError, match="no sidewalk"):
        build_network({"roads": _street()["roads"]})


def test_processing_accessible_route(qgis_app, tmp_path):
    import processing
    from qgis.core import QgsVectorLayer

    from urban_ground.core.features.schema import LAYERS
    from urban_ground.core.io.vector import write_gpkg

    layers = _street(lowered=True, stairs=True)
    gpkg = str(tmp_path / "layers.gpkg")
    write_gpkg(gpkg, {k: [(r["geometry"], r) for r in v] for k, v in layers.items()}, LAYERS,
               'PROJCS["ETRS89 / UTM zone 29N",GEOGCS["ETRS89",DATUM["European_Terrestrial_Reference_System_1989",'
               'SPHEROID["GRS 1980",6378137,298.257222101]],PRIMEM["Greenwich",0],UNIT["degree",0.0174532925199433]],'
               'PROJECTION["Transverse_Mercator"],PARAMETER["latitude_of_origin",0],PARAMETER["central_meridian",-9],'
               'PARAMETER["scale_factor",0.9996],PARAMETER["false_easting",500000],PARAMETER["false_northing",0],'
               'UNIT["metre",1],AUTHORITY["EPSG","25829"]]')
    out = {k: str(tmp_path / f"{k.lower()}.gpkg") for k in ("ROUTE", "BLOCKING", "UNREACHABLE")}
    res = processing.run("urbanground:accessibleroute", dict(
        LAYERS=gpkg, START="3,8 [EPSG:25829]", END="3,12 [EPSG:25829]", PROFILE="wheelchair", **out))
    assert res["FOUND"] == 0 and "steps" in res["MESSAGE"]
    blocking = QgsVectorLayer(res["BLOCKING"], "b", "ogr")
    assert [f["reason"] for f in blocking.getFeatures()] == ["steps"]
    lost = QgsVectorLayer(res["UNREACHABLE"], "u", "ogr")
    assert lost.featureCount() == 1
    res = processing.run("urbanground:accessibleroute", dict(
        LAYERS=gpkg, START="3,8 [EPSG:25829]", END="3,12 [EPSG:25829]", PROFILE="walking", **out))
    assert res["FOUND"] == 1 and res["LENGTH_M"] == pytest.approx(4.0, abs=0.8)
    del blocking, lost


def test_qgis_process_accessible_route(tmp_path, qgis_process):
    from urban_ground.core.features.schema import LAYERS
    from urban_ground.core.io.vector import write_gpkg

    gpkg = str(tmp_path / "layers.gpkg")
    layers = _street()
    write_gpkg(gpkg, {k: [(r["geometry"], r) for r in v] for k, v in layers.items()}, LAYERS)
    out = {k: str(tmp_path / f"{k.lower()}.gpkg") for k in ("ROUTE", "BLOCKING", "UNREACHABLE")}
    result = qgis_process("run", "urbanground:accessibleroute", f"--LAYERS={gpkg}", "--START=10,3", "--END=10,8",
                          "--PROFILE=wheelchair", *[f"--{k}={v}" for k, v in out.items()])
    assert result.returncode == 0, result.stdout + result.stderr
    assert "FOUND:\t0" in result.stdout and "kerb_too_high" in result.stdout


def test_cli_route(tmp_path, cli):
    from urban_ground.core.features.schema import LAYERS
    from urban_ground.core.io.vector import read_gpkg, write_gpkg

    gpkg = str(tmp_path / "layers.gpkg")
    write_gpkg(gpkg, {k: [(r["geometry"], r) for r in v] for k, v in _street().items()}, LAYERS)
    out = tmp_path / "route.gpkg"
    blocked = cli("route", gpkg, "--from", "10,3", "--to", "10,8", "--output", out)
    assert blocked.returncode == 1 and "kerb_too_high" in blocked.stdout
    layers, _ = read_gpkg(str(out))
    assert [r["reason"] for r in layers["blocking"]] == ["kerb_too_high"] and layers["route"][0]["found"] == 0
    walked = cli("route", gpkg, "--from", "10,3", "--to", "10,8", "--profile", "walking", "--output", out)
    assert walked.returncode == 0 and "Route for walking" in walked.stdout
    bad = cli("route", gpkg, "--from", "10;3", "--to", "10,8", "--output", out)
    assert bad.returncode == 2 and "X,Y" in bad.stderr and "Traceback" not in bad.stderr
