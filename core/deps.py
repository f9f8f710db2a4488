"""Which of the required Python packages are missing, and how to install them.

Checked without importing the packages (``importlib.util.find_spec``), so a broken or
missing open3d never takes the caller down. The plugin calls this at load and from every
algorithm's ``canExecute()``.
"""
import importlib.util
import os
import sys

__all__ = ["REQUIRED", "missing_dependencies", "install_hint"]

#: import name -> pip requirement (pinned versions live in requirements.txt)
REQUIRED = {
    "numpy": "numpy<2",
    "scipy": "scipy",
    "open3d": "open3d-cpu",
    "laspy": "laspy[lazrs]",
    "lazrs": "lazrs",
    "pyproj": "pyproj",
    "networkx": "networkx",
    "shapely": "shapely",
    "geopandas": "geopandas",
}


def missing_dependencies(names=None):
    """Return the import names of required packages that cannot be found.

    Parameters
    ----------
    names : iterable of str, optional
        Import names to check; default all of :data:`REQUIRED`.

    Returns
    -------
    list of str
    """
    missing = []
    for name in names or REQUIRED:
        try:
            found = importlib.util.find_spec(name) is not None
        except (ImportError, ValueError):
            found = False
        if not found:
            missing.append(name)
    return missing


def install_hint(missing):
    """One-line instruction that installs *missing* into the Python QGIS runs."""
    reqs = " ".join(f'"{REQUIRED.get(m, m)}"' for m in missing)
    # Inside QGIS sys.executable is the qgis binary, not a Python interpreter.
    exe = sys.executable or ""
    python = exe if os.path.basename(exe).lower().startswith("python") else "python3"
    return (f"Urban Ground needs the Python package(s) {', '.join(missing)}. "
            f"Install them into the Python that QGIS uses, then restart QGIS: "
            f"{python} -m pip install --user {reqs} "
            f"(or, from a clone of the plugin, run: make setup).")
