"""Tests of core/classify/params.py: ClassifierParams' defaults (the paper's Table 4) and load_params
(TOML/JSON configuration files and their error messages)."""
import pytest

from urban_ground.core import InputError
from urban_ground.core.classify.params import ClassifierParams, load_params


def test_defaults_are_the_papers_table_4():
    p = ClassifierParams()
    assert (p.k_normals, p.segment_normal_threshold_rad, p.segment_distance_m,
            p.min_region_points) == (50, 0.5, 0.2, 25)
    assert (p.split_radius_m, p.merge_normal_threshold_rad, p.coplanar_min_points, p.k_variance) == (0.1, 0.2, 100, 100)
    assert (p.variance_threshold, p.coplanar_height_step_m, p.passage_width_m) == (0.0005, 0.25, 1.2)


def test_config_files(tmp_path):
    (tmp_path / "a.toml").write_text("[segmentation]\nk_normals = 30\n[topology]\ntopology = false\n")
    p = load_params(tmp_path / "a.toml")
    assert p.k_normals == 30 and p.topology is False
    (tmp_path / "b.json").write_text('{"k_normal": 30}')
    with pytest.raises(InputError, match="unknown parameter.*k_normal"):
        load_params(tmp_path / "b.json")
    (tmp_path / "c.json").write_text('{"segment_distance_m": -1}')
    with pytest.raises(InputError, match="segment_distance_m = -1.0 is out of range"):
        load_params(tmp_path / "c.json")
    (tmp_path / "d.json").write_text('{"k_normals": 2.5}')
    with pytest.raises(InputError, match="wrong type"):
        load_params(tmp_path / "d.json")
    (tmp_path / "e.json").write_text('{not json')
    with pytest.raises(InputError, match="cannot be parsed"):
        load_params(tmp_path / "e.json")
