"""Run inside desktop QGIS (``scripts/qgis_desktop --code scripts/screenshot_toolbox.py``):
show the Processing toolbox filtered to Urban Ground, save a PNG of the main window,
and quit. The PNG goes to $URBAN_GROUND_SHOT (default build/screenshots/toolbox.png).
"""
import os

from qgis.PyQt.QtCore import QTimer
from qgis.PyQt.QtWidgets import QDockWidget
from qgis.utils import iface

OUT = os.environ.get("URBAN_GROUND_SHOT", os.path.abspath("build/screenshots/toolbox.png"))


def _shoot():
    window = iface.mainWindow()
    window.resize(1600, 1000)
    dock = window.findChild(QDockWidget, "ProcessingToolbox")
    report = []
    if dock is not None:
        dock.setVisible(True)
        dock.raise_()
        search = getattr(dock, "searchBox", None)
        if search is not None:
            search.setText("Urban Ground")
        tree = getattr(dock, "algorithmTree", None)
        if tree is not None:
            tree.expandAll()
    else:
        report.append("no ProcessingToolbox dock")
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    QTimer.singleShot(1500, lambda: _save(window, report))


def _save(window, report):
    window.grab().save(OUT)
    from qgis.core import QgsApplication

    ids = [p.id() for p in QgsApplication.processingRegistry().providers()]
    with open(OUT + ".txt", "w") as fh:
        fh.write("providers: " + " ".join(ids) + "\n" + "\n".join(report) + "\n")
    iface.actionExit().trigger()


QTimer.singleShot(4000, _shoot)
