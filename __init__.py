"""Urban Ground: accessibility maps from mobile laser scans (QGIS plugin).

QGIS loads this package and calls :func:`classFactory`. Nothing else happens at import
time, so the QGIS-free pipeline in :mod:`urban_ground.core` stays importable without QGIS.
"""


def classFactory(iface):
    """Return the plugin instance QGIS asks for; *iface* is None in qgis_process."""
    from .plugin.main import UrbanGroundPlugin

    return UrbanGroundPlugin(iface)
