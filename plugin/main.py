"""The plugin object: registers the Processing provider in desktop QGIS and qgis_process."""
from qgis.core import Qgis, QgsApplication, QgsMessageLog

from ..core.deps import install_hint, missing_dependencies

__all__ = ["UrbanGroundPlugin"]

LOG_TAG = "Urban Ground"


class UrbanGroundPlugin:
    """QGIS calls ``initProcessing()`` in qgis_process and ``initGui()`` in the desktop."""

    def __init__(self, iface):
        self.iface = iface
        self.provider = None

    def initProcessing(self):  # noqa: N802 (QGIS's name)
        if self.provider is not None:
            return
        from ..processing.provider import UrbanGroundProvider

        self.provider = UrbanGroundProvider()
        QgsApplication.processingRegistry().addProvider(self.provider)

    def initGui(self):  # noqa: N802
        self.initProcessing()
        missing = missing_dependencies()
        if missing:
            message = install_hint(missing)
            QgsMessageLog.logMessage(message, LOG_TAG, Qgis.MessageLevel.Warning)
            if self.iface is not None:
                self.iface.messageBar().pushMessage(LOG_TAG, message, Qgis.MessageLevel.Warning, 0)

    def unload(self):
        if self.provider is not None:
            QgsApplication.processingRegistry().removeProvider(self.provider)
            self.provider = None
