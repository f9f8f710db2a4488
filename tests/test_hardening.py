"""Issue 7: bad input through every entry point, and the documented fallbacks.

Each case of tests/bad_inputs.py runs through the CLI (exit code 2), processing.run
(QgsProcessingException) and scripts/qgis_process (exit code 1); each must give its
one-line message that names the file and what to do, print no traceback, leave no file
behind and leave every input byte for byte as it was. The fallback cases must classify.
"""
import os
import sys

import laspy
import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bad_inputs import CASES, RUNNERS, judge, make_base_scan, snapshot  # noqa: E402


@pytest.fixture(scope="module")
def base_scan(tmp_path_factory):
    return make_base_scan(tmp_path_factory.mktemp("base"))


def _run(case, base, folder, interface):
    paths = case.build(str(folder), base)
    before = snapshot(paths)
    res = RUNNERS[interface](paths)
    outcome = judge(case, paths, before, str(folder), res, interface)
    assert outcome == case.outcome, f"{case.name} via {interface}: {outcome} (message: {res['message']!r})"
    return paths, res


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name)
def test_cli(case, base_scan, tmp_path):
    _run(case, base_scan, tmp_path, "cli")


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name)
def test_processing_run(case, base_scan, tmp_path, qgis_app):
    _run(case, base_scan, tmp_path, "processing")


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name)
def test_qgis_process(case, base_scan, tmp_path):
    _run(case, base_scan, tmp_path, "qgis_process")


def test_huge_coordinates_classify_like_the_original(base_scan, tmp_path):
    """1e7 m offsets: the local frame keeps every class (float32 stages work near zero)."""
    from urban_ground.core.classify import classify_file

    case = next(c for c in CASES if c.name == "huge_coordinates")
    paths = case.build(str(tmp_path), base_scan)
    near = classify_file(base_scan["laz"], tmp_path / "near.laz", trajectory=base_scan["trajectory"])
    far = classify_file(paths["input"], tmp_path / "far_out.laz", trajectory=paths["trajectory"])
    assert np.array_equal(near.classification, far.classification)
    out = laspy.read(tmp_path / "far_out.laz")
    np.testing.assert_array_equal(np.asarray(out.X), np.asarray(laspy.read(paths["input"]).X))
    assert float(np.min(out.x)) > 1e7


# ---- native crashes: the classifier in a worker process --------------------------------

def _children():
    """Pids of this process's live worker children (other tests may leave Dask helpers)."""
    pids = []
    for tid in os.listdir(f"/proc/{os.getpid()}/task"):
        with open(f"/proc/{os.getpid()}/task/{tid}/children") as fh:
            pids += [int(p) for p in fh.read().split()]
    workers = []
    for pid in pids:
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as fh:
                if b"urban_ground.core.worker" in fh.read():
                    workers.append(pid)
        except OSError:
            pass
    return workers


def _killer(sig, at=0.15):
    """A progress callback that kills the worker once it has got *at* of the way."""
    import signal

    state = {"killed": None}

    def progress(fraction):
        if fraction >= at and state["killed"] is None:
            pid = _children()[0]
            os.kill(pid, getattr(signal, sig))
            state["killed"] = pid

    return progress, state


def _files(folder):
    return sorted(os.path.relpath(os.path.join(r, f), folder) for r, _, fs in os.walk(folder) for f in fs)


def test_worker_gives_the_in_process_result(base_scan, tmp_path):
    from urban_ground.core.stream import classify_scan

    seen = []
    res = classify_scan(base_scan["laz"], tmp_path / "w.laz", trajectory=base_scan["trajectory"], worker=True,
                        progress=seen.append)
    here = []
    classify_scan(base_scan["laz"], tmp_path / "p.laz", trajectory=base_scan["trajectory"], progress=here.append)
    assert res.points == len(laspy.read(base_scan["laz"]).points)
    assert np.array_equal(laspy.read(tmp_path / "w.laz").classification, laspy.read(tmp_path / "p.laz").classification)
    # the worker forwards the same progress (thinned to steps of 0.2 %), ending where it ends here
    assert set(seen) <= set(here) and seen[-1] == here[-1] and np.all(np.diff(seen) >= 0)
    assert _children() == []


@pytest.mark.parametrize("sig, strips", [("SIGSEGV", None), ("SIGKILL", 12.0)])
def test_a_killed_worker_is_an_error_and_leaves_nothing(base_scan, tmp_path, sig, strips):
    """A segfault (or the OOM killer) in the worker: one message, no output, no strip folder."""
    from urban_ground.core.errors import WorkerCrashed
    from urban_ground.core.stream import classify_scan

    out = tmp_path / "out" / "classified.laz"
    out.parent.mkdir()
    progress, state = _killer(sig)
    with pytest.raises(WorkerCrashed, match=sig) as err:
        classify_scan(base_scan["laz"], out, trajectory=base_scan["trajectory"], worker=True, progress=progress,
                      tile_m=strips)
    assert state["killed"] and "no output was kept" in str(err.value) and "\n" not in str(err.value)
    assert _files(out.parent) == []
    assert _children() == []


def test_a_crashed_worker_in_qgis_keeps_the_project_and_qgis_runs_on(qgis_app, base_scan, tmp_path):
    import processing
    from qgis.core import QgsProcessingException, QgsProcessingFeedback, QgsProject, QgsVectorLayer

    project = QgsProject.instance()
    layer = QgsVectorLayer("Point?crs=EPSG:25831&field=note:string", "unsaved work", "memory")
    layer.dataProvider().addFeatures([])
    project.addMapLayer(layer)
    kill, state = _killer("SIGSEGV", at=0.2)

    class KillingFeedback(QgsProcessingFeedback):
        def setProgress(self, percent):  # noqa: N802
            kill(percent / 100.0)
            super().setProgress(percent)

    out = tmp_path / "classified.laz"
    params = {"INPUT": base_scan["laz"], "TRAJECTORY_CSV": base_scan["trajectory"], "OUTPUT": str(out)}
    with pytest.raises(QgsProcessingException, match="SIGSEGV.*QGIS and your project are unaffected"):
        processing.run("urbanground:classify", params, feedback=KillingFeedback())
    assert state["killed"] and not out.exists() and _files(tmp_path) == []
    assert project.mapLayer(layer.id()) is layer and layer.isValid()
    # the same session classifies the same file right after
    res = processing.run("urbanground:classify", params)
    assert res["POINT_COUNT"] == len(laspy.read(base_scan["laz"]).points) and out.exists()
    project.removeMapLayer(layer.id())


def test_cancel_stops_the_worker_and_leaves_nothing(qgis_app, base_scan, tmp_path):
    import processing
    from qgis.core import QgsProcessingException, QgsProcessingFeedback

    class CancellingFeedback(QgsProcessingFeedback):
        def setProgress(self, percent):  # noqa: N802
            if percent >= 30:
                self.cancel()
            super().setProgress(percent)

    out = tmp_path / "classified.laz"
    with pytest.raises(QgsProcessingException, match="Cancelled"):
        processing.run("urbanground:classify", {"INPUT": base_scan["laz"], "OUTPUT": str(out), "STRIP_WIDTH": 12.0},
                       feedback=CancellingFeedback())
    assert _files(tmp_path) == [] and _children() == []


# ---- re-running over existing outputs ---------------------------------------------------

def test_cli_refuses_an_existing_output_unless_asked(base_scan, tmp_path, cli):
    out = tmp_path / "classified.laz"
    first = cli("classify", base_scan["laz"], "--trajectory", base_scan["trajectory"], "--output", out)
    assert first.returncode == 0, first.stderr
    before = out.read_bytes()
    again = cli("classify", base_scan["laz"], "--output", out)
    assert again.returncode == 2 and "exists" in again.stderr and "--overwrite" in again.stderr
    assert "Traceback" not in again.stderr and out.read_bytes() == before
    gpkg = tmp_path / "layers.gpkg"
    assert cli("extract", out, "--output", gpkg).returncode == 0
    layers_before = gpkg.read_bytes()
    refused = cli("extract", out, "--output", gpkg)
    assert refused.returncode == 2 and "--overwrite" in refused.stderr and gpkg.read_bytes() == layers_before
    replaced = cli("classify", base_scan["laz"], "--output", out, "--overwrite")
    assert replaced.returncode == 0, replaced.stderr
    assert len(laspy.read(out).points) == len(laspy.read(base_scan["laz"]).points)
    assert sorted(os.listdir(tmp_path)) == ["classified.laz", "layers.gpkg"]


def test_processing_replaces_an_existing_output_as_qgis_does(qgis_app, base_scan, tmp_path):
    """Processing's convention: the file dialog asked; the algorithm replaces, atomically."""
    import processing

    out = tmp_path / "classified.laz"
    out.write_bytes(b"an older result")
    res = processing.run("urbanground:classify", {"INPUT": base_scan["laz"], "OUTPUT": str(out),
                                                   "SEPARATE_PROCESS": False})
    assert res["POINT_COUNT"] == len(laspy.read(out).points)
    assert os.listdir(tmp_path) == ["classified.laz"]


def test_a_worker_that_cannot_start_is_a_clear_error(base_scan, tmp_path, monkeypatch):
    from urban_ground.core.errors import WorkerCrashed
    from urban_ground.core.stream import classify_scan

    monkeypatch.setenv("URBAN_GROUND_PYTHON", "/bin/false")
    with pytest.raises(WorkerCrashed, match="exited with code 1 before finishing") as err:
        classify_scan(base_scan["laz"], tmp_path / "out.laz", worker=True)
    assert os.listdir(tmp_path) == []
    log = str(err.value).rsplit("log: ", 1)[1]
    assert os.path.isfile(log)  # the message names a log that exists
    os.remove(log)


def test_the_worker_resolves_relative_paths_like_the_caller(base_scan, tmp_path, monkeypatch):
    """make demo passes relative paths; the worker must see the caller's folder."""
    import shutil

    from urban_ground.core.stream import classify_scan

    shutil.copy(base_scan["laz"], tmp_path / "scene.laz")
    monkeypatch.chdir(tmp_path)
    res = classify_scan("scene.laz", "classified.laz", worker=True)
    assert res.points == len(laspy.read(tmp_path / "classified.laz").points)
