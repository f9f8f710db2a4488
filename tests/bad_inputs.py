"""The bad-input battery of issue 7: one small builder per case, shared by
tests/test_hardening.py (CLI, processing.run, qgis_process) and bench/bad_inputs.py
(which prints the table case / message / outcome).

A builder gets an empty folder and the path of a small valid scan (with its trajectory)
and returns the run's files: ``input``, optionally ``trajectory`` and ``config``, and
``output``. ``expect`` is a regular expression the one-line message must match, or None
for the cases with a documented fallback that must classify (``outcome == "ok"``).
"""
import dataclasses
import json
import os
import re
import shutil
import struct
import subprocess

import numpy as np

__all__ = ["Case", "CASES", "RUNNERS", "make_base_scan", "snapshot", "leftovers", "judge"]

# byte offsets in the LAS 1.0-1.4 public header block (ASPRS LAS 1.4 R15, Table 3)
_LEGACY_COUNT = 107   # uint32 legacy number of point records
_X_SCALE, _Z_SCALE = 131, 147
_X_OFFSET = 155
_COUNT_14 = 247       # uint64 number of point records (LAS 1.4)


@dataclasses.dataclass(frozen=True)
class Case:
    name: str
    what: str          # the case in words, for the table
    build: object      # build(folder, base) -> dict of paths
    expect: str | None  # regex of the message; None: must succeed
    outcome: str = "error"


def make_base_scan(folder):
    """A 20 m generated street (~62 k points), its trajectory, and the same as LAS."""
    import laspy

    from urban_ground.core.synthetic import ScannerConfig, generate_scene, write_scene

    scene = generate_scene("street", seed=2, length_m=20.0, scanner=ScannerConfig(angular_step_deg=2.0))
    paths = write_scene(scene, folder)
    las = laspy.read(paths["scene"])
    las_path = os.path.join(folder, "scene.las")
    las.write(las_path)
    return {"laz": paths["scene"], "las": las_path, "trajectory": paths["trajectory"]}


def _copy(base, key, folder, name=None):
    dst = os.path.join(folder, name or os.path.basename(base[key]))
    shutil.copyfile(base[key], dst)
    return dst


def _out(folder):
    return os.path.join(folder, "out.laz")


def _write_points(path, xyz, epsg=None):
    import laspy

    header = laspy.LasHeader(point_format=6, version="1.4")
    header.offsets = np.floor(xyz.min(axis=0)) if len(xyz) else np.zeros(3)
    header.scales = np.full(3, 0.001)
    if epsg:
        import pyproj

        header.add_crs(pyproj.CRS.from_epsg(epsg))
    las = laspy.LasData(header)
    las.points = laspy.ScaleAwarePointRecord.zeros(len(xyz), header=header)
    if len(xyz):
        las.x, las.y, las.z = xyz[:, 0], xyz[:, 1], xyz[:, 2]
    las.write(path)
    return path


def _patch(path, offset, fmt, value):
    with open(path, "r+b") as fh:
        fh.seek(offset)
        fh.write(struct.pack(fmt, value))
    return path


# ---- the input cloud --------------------------------------------------------------------

def _empty_file(folder, base):
    path = os.path.join(folder, "empty.las")
    open(path, "wb").close()
    return {"input": path, "output": _out(folder)}


def _zero_points(folder, base):
    return {"input": _write_points(os.path.join(folder, "zero.las"), np.zeros((0, 3))), "output": _out(folder)}


def _one_point(folder, base):
    return {"input": _write_points(os.path.join(folder, "one.las"), np.array([[527000.0, 4677000.0, 40.0]])),
            "output": _out(folder)}


def _text_as_las(folder, base):
    path = os.path.join(folder, "notes.las")
    with open(path, "w") as fh:
        fh.write("x,y,z\n" + "527000.1,4677000.2,40.3\n" * 200)
    return {"input": path, "output": _out(folder)}


def _truncated_laz(folder, base):
    path = os.path.join(folder, "cut.laz")
    data = _read(base["laz"])
    with open(path, "wb") as fh:
        fh.write(data[: int(len(data) * 0.6)])
    return {"input": path, "output": _out(folder)}


def _count(path):
    import laspy

    with laspy.open(path) as reader:
        return reader.header.point_count


def _header_says_more(folder, base):
    path = _copy(base, "las", folder, "more.las")
    n = _count(path) + 5000
    _patch(path, _LEGACY_COUNT, "<I", n)
    _patch(path, _COUNT_14, "<Q", n)
    return {"input": path, "output": _out(folder)}


def _header_says_fewer(folder, base):
    path = _copy(base, "las", folder, "fewer.las")
    n = _count(path) - 5000
    _patch(path, _LEGACY_COUNT, "<I", n)
    _patch(path, _COUNT_14, "<Q", n)
    return {"input": path, "output": _out(folder)}


def _nan_offset(folder, base):
    path = _copy(base, "las", folder, "nan.las")
    _patch(path, _X_OFFSET, "<d", float("nan"))
    return {"input": path, "output": _out(folder)}


def _inf_scale(folder, base):
    path = _copy(base, "las", folder, "inf.las")
    _patch(path, _Z_SCALE, "<d", float("inf"))
    return {"input": path, "output": _out(folder)}


def _identical(folder, base):
    xyz = np.tile([[527000.0, 4677000.0, 40.0]], (500, 1))
    return {"input": _write_points(os.path.join(folder, "same.las"), xyz, epsg=25831), "output": _out(folder)}


def _line(folder, base):
    t = np.linspace(0, 50, 2000)[:, None]
    xyz = np.array([527000.0, 4677000.0, 40.0]) + t * np.array([1.0, 0.0, 0.01])
    return {"input": _write_points(os.path.join(folder, "line.las"), xyz, epsg=25831), "output": _out(folder)}


def _plane(folder, base):
    rng = np.random.default_rng(0)
    xy = rng.uniform(0, 20, (20000, 2))
    xyz = np.column_stack([527000.0 + xy[:, 0], 4677000.0 + xy[:, 1], np.full(len(xy), 40.0)])
    return {"input": _write_points(os.path.join(folder, "plane.las"), xyz, epsg=25831), "output": _out(folder)}


def _vertical_plane(folder, base):
    rng = np.random.default_rng(0)
    u = rng.uniform(0, 20, (20000, 2))
    xyz = np.column_stack([527000.0 + u[:, 0], np.full(len(u), 4677000.0), 40.0 + u[:, 1] / 4])
    return {"input": _write_points(os.path.join(folder, "wall.las"), xyz, epsg=25831), "output": _out(folder)}


def _shifted(folder, base, shift):
    import laspy

    las = laspy.read(base["laz"])
    header = laspy.LasHeader(point_format=las.header.point_format, version=las.header.version)
    header.offsets, header.scales = las.header.offsets + shift, las.header.scales
    header.vlrs.extend(las.header.vlrs)  # the CRS
    far = laspy.LasData(header)
    # the same integer records under shifted offsets: every point moves by exactly *shift*
    far.points = laspy.ScaleAwarePointRecord(las.points.array.copy(), las.point_format, header.scales,
                                             header.offsets)
    path = os.path.join(folder, "far.laz")
    far.write(path)
    traj = np.genfromtxt(base["trajectory"], delimiter=",", names=True)
    tpath = os.path.join(folder, "far_trajectory.csv")
    with open(tpath, "w") as fh:
        fh.write("time,x,y,z\n")
        for row in traj:
            fh.write(f"{row['time']:.3f},{row['x'] + shift[0]:.3f},{row['y'] + shift[1]:.3f},"
                     f"{row['z'] + shift[2]:.3f}\n")
    return path, tpath


def _huge_coordinates(folder, base):
    path, tpath = _shifted(folder, base, np.array([1e7, 1e7, 0.0]))
    return {"input": path, "trajectory": tpath, "output": _out(folder)}


def _geographic(folder, base):
    rng = np.random.default_rng(0)
    xyz = np.column_stack([2.35 + rng.uniform(0, 2e-4, 5000), 48.85 + rng.uniform(0, 2e-4, 5000),
                           rng.uniform(30, 31, 5000)])
    import laspy

    path = os.path.join(folder, "degrees.las")
    header = laspy.LasHeader(point_format=6, version="1.4")
    header.offsets = [2.0, 48.0, 0.0]
    header.scales = [1e-7, 1e-7, 0.001]
    import pyproj

    header.add_crs(pyproj.CRS.from_epsg(4326))
    las = laspy.LasData(header)
    las.points = laspy.ScaleAwarePointRecord.zeros(len(xyz), header=header)
    las.x, las.y, las.z = xyz.T
    las.write(path)
    return {"input": path, "output": _out(folder)}


def _no_crs(folder, base):
    import laspy

    las = laspy.read(base["laz"])
    header = laspy.LasHeader(point_format=las.header.point_format, version=las.header.version)
    header.offsets, header.scales = las.header.offsets, las.header.scales
    out = laspy.LasData(header)
    out.points = las.points.copy()
    path = os.path.join(folder, "nocrs.laz")
    out.write(path)
    return {"input": path, "trajectory": _copy(base, "trajectory", folder), "output": _out(folder)}


# ---- the trajectory ---------------------------------------------------------------------

def _with_trajectory(folder, base, text):
    tpath = os.path.join(folder, "trajectory.csv")
    with open(tpath, "w") as fh:
        fh.write(text)
    return {"input": _copy(base, "laz", folder), "trajectory": tpath, "output": _out(folder)}


def _traj_rows(base):
    return np.genfromtxt(base["trajectory"], delimiter=",", names=True)


def _traj_empty(folder, base):
    return _with_trajectory(folder, base, "")


def _traj_header_only(folder, base):
    return _with_trajectory(folder, base, "time,x,y,z\n")


def _traj_one_point(folder, base):
    r = _traj_rows(base)[0]
    return _with_trajectory(folder, base, f"time,x,y,z\n{r['time']},{r['x']},{r['y']},{r['z']}\n")


def _traj_outside(folder, base):
    rows = "".join(f"{r['time']},{r['x'] + 10_000},{r['y'] + 10_000},{r['z']}\n" for r in _traj_rows(base))
    return _with_trajectory(folder, base, "time,x,y,z\n" + rows)


def _traj_reordered(folder, base):
    rows = "".join(f"{r['z']};{r['y']};{r['time']};{r['x']}\n" for r in _traj_rows(base))
    return _with_trajectory(folder, base, "Z;Y;GPS_Time;X\n" + rows)


def _traj_degrees(folder, base):
    rows = "".join(f"{r['time']},{2.35 + i * 1e-5},{48.85 + i * 1e-6},{r['z']}\n"
                   for i, r in enumerate(_traj_rows(base)))
    return _with_trajectory(folder, base, "time,x,y,z\n" + rows)


def _traj_not_numbers(folder, base):
    return _with_trajectory(folder, base, "time,x,y,z\n0,a,b,c\n1,d,e,f\n")


# ---- the output -------------------------------------------------------------------------

def _output_is_input(folder, base):
    path = _copy(base, "laz", folder)
    return {"input": path, "trajectory": _copy(base, "trajectory", folder), "output": path}


def _output_missing_folder(folder, base):
    return {"input": _copy(base, "laz", folder), "output": os.path.join(folder, "no", "such", "out.laz")}


def _output_readonly_folder(folder, base):
    path = _copy(base, "laz", folder)
    ro = os.path.join(folder, "readonly")
    os.mkdir(ro)
    os.chmod(ro, 0o555)
    return {"input": path, "output": os.path.join(ro, "out.laz")}


def _output_readonly_file(folder, base):
    path = _copy(base, "laz", folder)
    out = os.path.join(folder, "locked.laz")
    with open(out, "wb") as fh:
        fh.write(b"an earlier result the user protected")
    os.chmod(out, 0o444)
    return {"input": path, "output": out, "keep": out}


def _output_wrong_suffix(folder, base):
    return {"input": _copy(base, "laz", folder), "output": os.path.join(folder, "out.txt")}


# ---- the configuration ------------------------------------------------------------------

def _with_config(folder, base, text, name="config.json"):
    cpath = os.path.join(folder, name)
    with open(cpath, "w") as fh:
        fh.write(text)
    return {"input": _copy(base, "laz", folder), "config": cpath, "output": _out(folder)}


def _config_unknown(folder, base):
    return _with_config(folder, base, json.dumps({"k_normal": 50}))


def _config_out_of_range(folder, base):
    return _with_config(folder, base, json.dumps({"k_normals": -3}))


def _config_wrong_type(folder, base):
    return _with_config(folder, base, json.dumps({"topology": "yes"}))


def _config_bad_syntax(folder, base):
    return _with_config(folder, base, "k_normals = = 5\n", "config.toml")


CASES = [
    Case("empty_file", "empty file (0 bytes)", _empty_file, r"empty\.las.*empty file \(0 bytes\)"),
    Case("zero_points", "LAS with zero points", _zero_points, r"zero\.las.*holds no points"),
    Case("one_point", "LAS with one point", _one_point, r"one\.las.*1 point\b.*at least 100"),
    Case("text_as_las", "a text file renamed .las", _text_as_las, r"notes\.las.*not a readable LAS/LAZ"),
    Case("truncated_laz", "a LAZ cut at 60 %", _truncated_laz, r"cut\.laz.*(damaged or truncated|header says)"),
    Case("header_says_more", "header claims 5000 more points than the file holds", _header_says_more,
         r"more\.las.*header says \d+ points.*holds \d+"),
    Case("header_says_fewer", "header claims 5000 fewer points than the file holds", _header_says_fewer,
         r"fewer\.las.*header says \d+ points.*holds \d+"),
    Case("nan_coordinates", "x offset NaN in the header (every x is NaN)", _nan_offset,
         r"nan\.las.*NaN or infinite"),
    Case("inf_coordinates", "z scale infinite in the header", _inf_scale, r"inf\.las.*NaN or infinite"),
    Case("identical_points", "500 points at one place", _identical, r"same\.las.*at one place"),
    Case("points_on_a_line", "2000 points on one line", _line, r"line\.las.*on one line"),
    Case("points_on_a_plane", "20 000 points on one horizontal plane (a bare square)", _plane, None, "ok"),
    Case("points_on_a_wall", "20 000 points on one vertical plane", _vertical_plane,
         r"wall\.las.*vertical plane"),
    Case("huge_coordinates", "the scan moved by 1e7 m in x and y", _huge_coordinates, None, "ok"),
    Case("geographic_crs", "a cloud in EPSG:4326 (degrees)", _geographic, r"degrees\.las.*geographic CRS"),
    Case("no_crs", "a cloud without a CRS", _no_crs, None, "ok"),
    Case("trajectory_empty", "trajectory: empty file", _traj_empty, r"trajectory\.csv.*empty"),
    Case("trajectory_header_only", "trajectory: header row only", _traj_header_only,
         r"trajectory\.csv.*no position"),
    Case("trajectory_one_point", "trajectory: one position (a static scan's)", _traj_one_point, None, "ok"),
    Case("trajectory_outside", "trajectory: 10 km away from the cloud", _traj_outside,
         r"trajectory\.csv.*lies outside the cloud.*CRS"),
    Case("trajectory_reordered", "trajectory: columns Z;Y;GPS_Time;X", _traj_reordered, None, "ok"),
    Case("trajectory_other_crs", "trajectory: in degrees (EPSG:4326) for a cloud in metres", _traj_degrees,
         r"trajectory\.csv.*lies outside the cloud.*CRS"),
    Case("trajectory_not_numbers", "trajectory: letters where numbers belong", _traj_not_numbers,
         r"trajectory\.csv.*non-numeric"),
    Case("output_is_input", "output path = input path", _output_is_input, r"is the input file"),
    Case("output_missing_folder", "output in a folder that does not exist", _output_missing_folder,
         r"such.*does not exist"),
    Case("output_readonly_folder", "output in a read-only folder (mode 555)", _output_readonly_folder,
         r"readonly.*not writable"),
    Case("output_readonly_file", "output over a read-only file (mode 444)", _output_readonly_file,
         r"locked\.laz.*read-only"),
    Case("output_not_las", "output named .txt", _output_wrong_suffix, r"out\.txt.*\.las or \.laz"),
    Case("config_unknown", "config: unknown parameter k_normal", _config_unknown,
         r"config\.json.*[Uu]nknown parameter.*k_normal"),
    Case("config_out_of_range", "config: k_normals = -3", _config_out_of_range, r"config\.json.*k_normals"),
    Case("config_wrong_type", "config: topology = \"yes\"", _config_wrong_type, r"config\.json.*topology"),
    Case("config_bad_syntax", "config: TOML that does not parse", _config_bad_syntax,
         r"config\.toml.*cannot be parsed"),
]


ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VENV_PYTHON = os.path.join(ROOT, ".venv", "bin", "python")


def _cli_args(paths):
    args = ["classify", paths["input"], "--output", paths["output"]]
    if paths.get("trajectory"):
        args += ["--trajectory", paths["trajectory"]]
    if paths.get("config"):
        args += ["--config", paths["config"]]
    return args


def run_cli(paths):
    proc = subprocess.run([VENV_PYTHON, "-P", "-m", "urban_ground", *_cli_args(paths)], capture_output=True,
                          text=True, cwd="/", timeout=600)
    err = proc.stderr.strip().splitlines()
    message = next((ln for ln in err if ln.startswith("urban_ground: error:")), err[-1] if err else "")
    return {"code": proc.returncode, "message": message.replace("urban_ground: error: ", ""),
            "traceback": "Traceback" in proc.stderr + proc.stdout}


def _qgis_params(paths):
    params = {"INPUT": paths["input"], "OUTPUT": paths["output"]}
    if paths.get("trajectory"):
        params["TRAJECTORY_CSV"] = paths["trajectory"]
    if paths.get("config"):
        params["CONFIG"] = paths["config"]
    return params


def run_qgis_process(paths):
    args = [os.path.join(ROOT, "scripts", "qgis_process"), "run", "urbanground:classify"]
    args += [f"--{k}={v}" for k, v in _qgis_params(paths).items()]
    proc = subprocess.run(args, capture_output=True, text=True, timeout=600)
    text = proc.stdout + proc.stderr
    # qgis_process reports the algorithm's QgsProcessingException on a line "ERROR:\t<message>"
    errors = [ln.split(":", 1)[1].strip() for ln in text.splitlines() if ln.startswith("ERROR:")]
    message = errors[-1] if errors else ""
    return {"code": proc.returncode, "message": message, "traceback": "Traceback" in text}


def run_processing(paths):
    """processing.run in this process (QGIS, Processing and the provider already loaded)."""
    import processing
    from qgis.core import QgsProcessingException

    try:
        processing.run("urbanground:classify", _qgis_params(paths))
    except QgsProcessingException as exc:
        return {"code": "QgsProcessingException", "message": str(exc).strip(), "traceback": "Traceback" in str(exc)}
    except Exception as exc:  # anything else is a bug the battery must show
        return {"code": type(exc).__name__, "message": str(exc), "traceback": True}
    return {"code": 0, "message": "", "traceback": False}


RUNNERS = {"cli": run_cli, "processing": run_processing, "qgis_process": run_qgis_process}


def judge(case, paths, before, folder, res, interface):
    """The outcome of one run: 'ok', 'error', or what was wrong."""
    problems = []
    if res["traceback"]:
        problems.append("traceback")
    if snapshot(paths) != before:
        problems.append("an input changed")
    left = leftovers(folder, paths)
    out_exists = os.path.exists(paths["output"]) and paths.get("keep") != paths["output"] \
        and paths["output"] != paths["input"]
    if case.outcome == "ok":
        if res["code"] != 0:
            problems.append(f"failed: {res['message']}")
        elif not out_exists:
            problems.append("no output")
        left = [p for p in left if os.path.realpath(os.path.join(folder, p)) != os.path.realpath(paths["output"])]
    else:
        want = {"cli": 2, "processing": "QgsProcessingException", "qgis_process": 1}[interface]
        if res["code"] != want:
            problems.append(f"exit {res['code']}")
        if out_exists:
            problems.append("output left")
        if case.expect and not re.search(case.expect, res["message"]):
            problems.append("message does not match")
        if "\n" in res["message"].strip():
            problems.append("message of several lines")
    if left:
        problems.append(f"left behind: {', '.join(left)}")
    return ("ok" if case.outcome == "ok" else "error") if not problems else "; ".join(problems)


def snapshot(paths):
    """Bytes of every input file of a case, to check none was touched."""
    keys = ("input", "trajectory", "config", "keep")
    return {k: _read(paths[k]) for k in keys if paths.get(k) and os.path.isfile(paths[k])}


def leftovers(folder, paths):
    """Files in *folder* (recursively) that are neither an input of the case nor the output."""
    known = {os.path.realpath(p) for k, p in paths.items() if k != "output"}
    found = []
    for root, _, files in os.walk(folder):
        for name in files:
            p = os.path.realpath(os.path.join(root, name))
            if p not in known:
                found.append(os.path.relpath(p, folder))
    return sorted(found)


def _read(path):
    with open(path, "rb") as fh:
        return fh.read()
