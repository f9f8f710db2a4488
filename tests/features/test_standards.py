"""Tests of core/features/standards.py: the accessibility standard profiles and their loader
(plain Python, no QGIS)."""
import copy
import json
import os

import pytest

from urban_ground.core.errors import InputError
from urban_ground.core.features import standards
from urban_ground.core.features.standards import STANDARD_IDS, Standard, load_standard

#: key -> (low, high) sane range every shipped profile must fall in
SANE = {
    "curb_flush_max_m": (0.001, 0.01),
    "curb_lowered_max_m": (0.001, 0.03),
    "curb_wheelchair_limited_max_m": (0.01, 0.08),
    "riser_min_m": (0.08, 0.16),
    "riser_max_m": (0.1, 0.2),
    "tread_min_m": (0.25, 0.35),
    "riser_uniformity_max_m": (0.001, 0.02),
    "tread_uniformity_max_m": (0.001, 0.02),
    "steps_per_flight_min": (1, 4),
    "steps_per_flight_max": (8, 25),
    "stair_width_min_m": (0.8, 1.8),
    "walk_clear_width_min_m": (0.8, 2.0),
    "walk_running_slope_max_pct": (4, 8),
    "walk_cross_slope_max_pct": (1, 3),
    "ramp_cross_slope_max_pct": (1, 3),
    "ramp_width_min_m": (0.8, 2.0),
    "ramp_rise_max_m": (0.2, 1.0),
    "curb_ramp_running_slope_max_pct": (5, 12.5),
    "curb_ramp_cross_slope_max_pct": (1, 3),
    "curb_ramp_width_min_m": (0.8, 2.0),
    "ramp_required_within_m": (10, 200),
    "wheelchair_passage_min_m": (0.6, 1.0),
}


def shipped_data(std_id="ada2010"):
    path = os.path.join(standards.DATA_DIR, std_id + ".json")
    with open(path, encoding="utf-8") as fh:
        return json.load(fh)


def write(tmp_path, data, name="mine.json"):
    path = tmp_path / name
    path.write_text(json.dumps(data), encoding="utf-8")
    return path


@pytest.mark.parametrize("std_id", STANDARD_IDS)
def test_shipped_profile_loads_with_sane_values(std_id):
    std = load_standard(std_id)
    assert isinstance(std, Standard) and std.id == std_id and std.name and std.source
    assert set(SANE) == set(standards.REQUIRED_KEYS)
    for key, (low, high) in SANE.items():
        assert low <= std.value(key) <= high, std.describe(key)
        assert isinstance(std.value(key), float)
        assert std.clause(key)
    assert std.value("curb_flush_max_m") <= std.value("curb_lowered_max_m") \
        <= std.value("curb_wheelchair_limited_max_m")
    assert std.value("riser_min_m") < std.value("riser_max_m")


@pytest.mark.parametrize("std_id", STANDARD_IDS)
def test_ramp_slope_is_non_increasing_with_length(std_id):
    std = load_standard(std_id)
    last = std.ramp_table[-1].max_length_m
    lengths = [i * 0.25 for i in range(int(last * 4) + 12)]
    slopes = [std.ramp_max_slope_pct(x) for x in lengths]
    assert all(a >= b for a, b in zip(slopes, slopes[1:]))
    assert slopes[0] == std.ramp_table[0].max_slope_pct > 0
    assert std.ramp_max_slope_pct(last) == std.ramp_table[-1].max_slope_pct
    assert std.ramp_max_slope_pct(last + 0.01) == 0.0  # longer than the table: not a compliant run
    # the steepest ramp is steeper than the steepest walk
    assert slopes[0] > std.value("walk_running_slope_max_pct")


def test_known_values_and_describe():
    ada = load_standard("ada2010")
    assert ada.value("riser_max_m") == pytest.approx(7 * 0.0254)
    assert ada.value("ramp_rise_max_m") == pytest.approx(30 * 0.0254)
    assert ada.clause("riser_max_m") == "§504.2"
    assert ada.ramp_max_slope_pct(3.0) == pytest.approx(100 / 12, abs=1e-3)
    assert ada.describe("riser_max_m") == "riser_max_m = 0.1778 (2010 ADA Standards §504.2)"
    es = load_standard("ES-TMA851 ")  # ids are case- and blank-insensitive
    assert es.value("walk_clear_width_min_m") == 1.8
    assert es.ramp_max_slope_pct(2.5) == 10.0 and es.ramp_max_slope_pct(6.0) == 8.0
    assert es.ramp_max_slope_pct(9.5) == 0.0
    assert es.describe("riser_max_m") == "riser_max_m = 0.175 (Orden TMA/851/2021 art. 15.3.a)"
    iso = load_standard("iso21542")
    assert iso.describe("steps_per_flight_max").startswith("steps_per_flight_max = 12 (ISO 21542:2021 ")
    with pytest.raises(KeyError):
        iso.value("no_such_key")
    with pytest.raises(ValueError):
        iso.ramp_max_slope_pct(-1)


def test_every_chosen_or_derived_value_says_so():
    for std_id in STANDARD_IDS:
        data = shipped_data(std_id)
        for key, entry in data["thresholds"].items():
            clause = entry["clause"].lower()
            if "chosen" in clause or "derived" in clause or clause.startswith("none"):
                assert entry.get("note"), f"{std_id}.{key} needs a note"
        assert data["thresholds"]["ramp_required_within_m"].get("note")


def test_user_file_same_shape_loads(tmp_path):
    data = shipped_data("es-tma851")
    data["id"] = "my-city"
    data["thresholds"]["walk_clear_width_min_m"]["value"] = 1.5
    std = load_standard(write(tmp_path, data))
    assert std.id == "my-city" and std.value("walk_clear_width_min_m") == 1.5
    assert load_standard(str(write(tmp_path, data))) == std
    assert load_standard(std) is std


def test_missing_key_is_named(tmp_path):
    data = shipped_data()
    del data["thresholds"]["riser_max_m"]
    with pytest.raises(InputError, match="riser_max_m"):
        load_standard(write(tmp_path, data))


@pytest.mark.parametrize("bad", [-0.175, 0, "0.175", None, True, float("nan")])
def test_non_positive_or_non_number_is_named(tmp_path, bad):
    data = shipped_data()
    data["thresholds"]["riser_max_m"]["value"] = bad
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data, allow_nan=True), encoding="utf-8")
    with pytest.raises(InputError, match="riser_max_m"):
        load_standard(path)


def test_missing_clause_and_unknown_key_are_named(tmp_path):
    data = shipped_data()
    del data["thresholds"]["tread_min_m"]["clause"]
    with pytest.raises(InputError, match="tread_min_m"):
        load_standard(write(tmp_path, data))
    data = shipped_data()
    data["thresholds"]["riser_maximum_m"] = {"value": 0.2, "clause": "x"}
    with pytest.raises(InputError, match="riser_maximum_m"):
        load_standard(write(tmp_path, data))


def test_fractional_step_count_and_swapped_limits(tmp_path):
    data = shipped_data()
    data["thresholds"]["steps_per_flight_max"]["value"] = 12.5
    with pytest.raises(InputError, match="steps_per_flight_max"):
        load_standard(write(tmp_path, data))
    data = shipped_data()
    data["thresholds"]["riser_min_m"]["value"] = 0.19
    with pytest.raises(InputError, match="riser_min_m"):
        load_standard(write(tmp_path, data))


def test_ramp_table_must_be_sorted_and_positive(tmp_path):
    data = shipped_data()
    rows = data["ramp_running_slope_max_pct"]
    data["ramp_running_slope_max_pct"] = list(reversed(rows))
    with pytest.raises(InputError, match="not sorted"):
        load_standard(write(tmp_path, data))
    data = copy.deepcopy(shipped_data())
    data["ramp_running_slope_max_pct"][1]["max_slope_pct"] = 12.0  # longer run, steeper slope
    with pytest.raises(InputError, match="ramp_running_slope_max_pct"):
        load_standard(write(tmp_path, data))
    data = shipped_data()
    data["ramp_running_slope_max_pct"][0]["max_length_m"] = -3
    with pytest.raises(InputError, match=r"max_length_m"):
        load_standard(write(tmp_path, data))
    data = shipped_data()
    data["ramp_running_slope_max_pct"] = []
    with pytest.raises(InputError, match="ramp_running_slope_max_pct"):
        load_standard(write(tmp_path, data))


def test_unknown_id_missing_file_and_bad_json(tmp_path):
    with pytest.raises(InputError, match="Unknown standard 'ada2020'.*iso21542"):
        load_standard("ada2020")
    with pytest.raises(InputError, match="does not exist"):
        load_standard(tmp_path / "nope.json")
    bad = tmp_path / "broken.json"
    bad.write_text('{"id": "x", "thresholds": {', encoding="utf-8")
    with pytest.raises(InputError, match="not valid JSON"):
        load_standard(bad)
    notobj = write(tmp_path, [1, 2, 3], "list.json")
    with pytest.raises(InputError, match="JSON object"):
        load_standard(notobj)
    with pytest.raises(InputError):
        load_standard(42)


def test_errors_are_one_line(tmp_path):
    data = shipped_data()
    del data["thresholds"]["riser_max_m"]
    for arg in ("nope", write(tmp_path, data)):
        with pytest.raises(InputError) as info:
            load_standard(arg)
        assert "\n" not in str(info.value)


def test_no_qgis_or_qt_imports():
    import ast

    with open(standards.__file__, encoding="utf-8") as fh:
        tree = ast.parse(fh.read())
    names = [a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names]
    names += [n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)]
    assert not [n for n in names if n.split(".")[0].lower() in ("qgis", "pyqt5", "pyqt6", "qtpy", "pyside2")]


def test_a_breach_reads_as_one():
    """A value just over its limit is shown with the decimals that tell them apart."""
    from urban_ground.core.features.standards import breach_text

    assert breach_text("cross slope", 2.01, ">", 2.0, "%", 1) == "cross slope 2.01 % > 2.00 %"
    assert breach_text("cross slope", 3.4, ">", 2.0, "%", 1) == "cross slope 3.4 % > 2.0 %"
    assert breach_text("clear width", 0.385, "<", 1.2, "m", 2) == "clear width 0.39 m < 1.20 m"
    assert breach_text("width", 1.1996, "<", 1.2, "m", 2) == "width 1.1996 m < 1.2000 m"
