"""The command-line interface, run as a user runs it."""
import laspy


def test_sample_writes_a_scene(tmp_path, cli):
    out = tmp_path / "demo"
    result = cli("sample", "--type", "street", "--seed", "1", "--length-m", "25",
                 "--angular-step-deg", "1.5", "--output-dir", out)
    assert result.returncode == 0, result.stderr
    for name in ("scene.laz", "truth.laz", "trajectory.csv", "objects.json"):
        assert (out / name).is_file()
    assert str(len(laspy.read(out / "scene.laz").points)) in result.stdout


def _assert_user_error(result, *words):
    assert result.returncode == 2, (result.returncode, result.stderr)
    assert "Traceback" not in result.stderr
    lines = [ln for ln in result.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, result.stderr
    for word in words:
        assert word in lines[0]


def test_info_missing_file(tmp_path, cli):
    _assert_user_error(cli("info", tmp_path / "nope.laz"), "does not exist", "nope.laz")


def test_info_not_las(tmp_path, cli):
    (tmp_path / "x.las").write_text("hello")
    _assert_user_error(cli("info", tmp_path / "x.las"), "not a readable LAS/LAZ file")


def test_info_truncated_laz(tmp_path, cli, small_scene):
    _, paths = small_scene
    data = open(paths["scene"], "rb").read()
    (tmp_path / "cut.laz").write_bytes(data[: len(data) // 3])
    _assert_user_error(cli("info", tmp_path / "cut.laz"), "truncated LAZ")


def test_info_reports_crs_and_dimensions(cli, small_scene):
    scene, paths = small_scene
    result = cli("info", paths["scene"], "--json")
    assert result.returncode == 0, result.stderr
    import json

    info = json.loads(result.stdout)
    assert info["points"] == scene.n_points
    assert info["crs"] == "ETRS89 / UTM zone 29N"
    assert "gps_time" in info["dimensions"]


def test_sample_into_unwritable_place(tmp_path, cli):
    blocker = tmp_path / "file"
    blocker.write_text("")
    _assert_user_error(cli("sample", "--length-m", "20", "--output-dir", blocker / "sub"),
                       "Cannot create output folder")


def test_bad_parameter_value(tmp_path, cli):
    _assert_user_error(cli("sample", "--length-m", "5", "--output-dir", tmp_path), "out of range")


def test_help_params_lists_every_parameter_from_its_metadata(cli):
    import dataclasses

    from urban_ground.core.classify.params import ClassifierParams, param_spec

    result = cli("classify", "--help-params")
    assert result.returncode == 0, result.stderr
    for field in dataclasses.fields(ClassifierParams):
        spec = param_spec(field.name)
        assert f"\n{field.name} = {spec.default_text()}: {spec.label}" in result.stdout
        if spec.rule():
            assert spec.rule() in result.stdout
    assert "1 <= min_region_points <= 1000000" in result.stdout
    assert "0 < variance_threshold < 1" in result.stdout
