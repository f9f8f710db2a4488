"""Desktop QGIS under Xvfb with the plugin enabled: a PNG of the Processing toolbox."""
import os
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHOT = os.path.join(ROOT, "build", "screenshots", "toolbox.png")


@pytest.mark.desktop
def test_toolbox_screenshot_shows_the_provider():
    import shutil

    if shutil.which("xvfb-run") is None:
        pytest.skip("xvfb-run is not installed")
    if os.path.exists(SHOT):
        os.remove(SHOT)
    env = dict(os.environ, URBAN_GROUND_SHOT=SHOT)
    env.pop("DISPLAY", None)
    env.pop("QT_QPA_PLATFORM", None)  # make test sets offscreen; the desktop needs Xvfb's display
    result = subprocess.run([os.path.join(ROOT, "scripts", "qgis_desktop"), "--code",
                             os.path.join(ROOT, "scripts", "screenshot_toolbox.py")],
                            capture_output=True, text=True, timeout=180, env=env)
    assert os.path.isfile(SHOT), result.stdout + result.stderr
    assert os.path.getsize(SHOT) > 20_000
    with open(SHOT + ".txt") as fh:
        assert "urbanground" in fh.read().split()
