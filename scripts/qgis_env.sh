# Sourced by scripts/qgis_process and scripts/qgis_desktop: the environment in which QGIS
# runs with this checkout installed as the plugin 'urban_ground' in a private profile
# (.qgis-profile/, ignored by git) and the project's venv first on PATH, so the
# embedded Python finds open3d and laspy.
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="$ROOT/.venv"
PROFILES="$ROOT/.qgis-profile"
PLUGINS="$PROFILES/profiles/default/python/plugins"
if [ ! -x "$VENV/bin/python" ]; then
    echo "$(basename "$0"): no venv at $VENV; run 'make setup' first" >&2
    exit 2
fi
export QGIS_CUSTOM_CONFIG_PATH="$PROFILES"
export PATH="$VENV/bin:$PATH"
export VIRTUAL_ENV="$VENV"
mkdir -p "$PLUGINS"
ln -sfn "$ROOT" "$PLUGINS/urban_ground"
if ! grep -qs "^urban_ground=true" "$PROFILES/profiles/default/QGIS/QGIS3.ini"; then
    QT_QPA_PLATFORM=offscreen /usr/bin/qgis_process.bin plugins enable urban_ground >/dev/null 2>&1 || true
fi
