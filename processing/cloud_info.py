"""urbanground:cloudinfo: read a LAS/LAZ file and report what it holds."""
from qgis.core import (QgsProcessingOutputNumber, QgsProcessingOutputString,
                       QgsProcessingParameterFile)

from .base import UrbanGroundAlgorithm, core_call

__all__ = ["CloudInfoAlgorithm"]


class CloudInfoAlgorithm(UrbanGroundAlgorithm):
    INPUT = "INPUT"

    def name(self):
        return "cloudinfo"

    def displayName(self):  # noqa: N802
        return self.tr("Point cloud information")

    def shortHelpString(self):  # noqa: N802
        return self.tr(
            "Reads a LAS or LAZ file (LAS 1.2-1.4, point formats 0-10) with every dimension and "
            "reports its number of points, point format, dimensions (extra bytes included), "
            "coordinate reference system and extent. Use it to check a scan before classifying "
            "it: damaged, truncated or non-LAS files are reported with what to do.")

    def initAlgorithm(self, config=None):  # noqa: N802
        self.addParameter(QgsProcessingParameterFile(
            self.INPUT, self.tr("Point cloud (LAS/LAZ)"), extension="", fileFilter="LAS/LAZ (*.las *.laz *.LAS *.LAZ)"))
        self.addOutput(QgsProcessingOutputNumber("POINT_COUNT", self.tr("Number of points")))
        self.addOutput(QgsProcessingOutputNumber("POINT_FORMAT", self.tr("LAS point format")))
        self.addOutput(QgsProcessingOutputString("CRS", self.tr("Coordinate reference system (WKT)")))
        self.addOutput(QgsProcessingOutputString("DIMENSIONS", self.tr("Dimensions")))
        self.addOutput(QgsProcessingOutputString("EXTENT", self.tr("Extent (xmin, ymin, zmin, xmax, ymax, zmax)")))

    def processAlgorithm(self, parameters, context, feedback):  # noqa: N802
        from ..core.io import read_cloud

        path = self.parameterAsFile(parameters, self.INPUT, context)
        cloud = core_call(read_cloud, path)
        xyz = cloud.absolute_xyz()
        lo, hi = xyz.min(axis=0), xyz.max(axis=0)
        dims = ", ".join(cloud.las.point_format.dimension_names)
        extent = ", ".join(f"{v:.3f}" for v in (*lo, *hi))
        feedback.pushInfo(self.tr(f"{cloud.n_points} points, LAS {cloud.las.header.version}, point format "
                                  f"{cloud.point_format}"))
        feedback.pushInfo(self.tr(f"Dimensions: {dims}"))
        feedback.pushInfo(self.tr(f"CRS: {'none recorded' if not cloud.crs_wkt else cloud.crs_wkt[:80] + '...'}"))
        feedback.pushInfo(self.tr(f"Extent: {extent}"))
        return {"POINT_COUNT": cloud.n_points, "POINT_FORMAT": cloud.point_format,
                "CRS": cloud.crs_wkt or "", "DIMENSIONS": dims, "EXTENT": extent}
