"""urbanground:cloudinfo: read a LAS/LAZ file and report what it holds."""
from qgis.core import QgsProcessingOutputNumber, QgsProcessingOutputString, QgsProcessingParameterFile

from .base import UrbanGroundAlgorithm, core_call

__all__ = ["CloudInfoAlgorithm"]


class CloudInfoAlgorithm(UrbanGroundAlgorithm):
    INPUT = "INPUT"
    POINT_COUNT = "POINT_COUNT"
    POINT_FORMAT = "POINT_FORMAT"
    CRS = "CRS"
    DIMENSIONS = "DIMENSIONS"
    EXTENT = "EXTENT"

    def name(self):
        return "cloudinfo"

    def displayName(self):
        return self.tr("Point cloud information")

    def shortHelpString(self):
        return self.tr(
            "Reads a LAS or LAZ file (LAS 1.2-1.4, point formats 0-10) with every dimension and "
            "reports its number of points, point format, dimensions (extra bytes included), "
            "coordinate reference system and extent. Use it to check a scan before classifying "
            "it: damaged, truncated or non-LAS files are reported with what to do.")

    def initAlgorithm(self, config=None):
        self.addParameter(QgsProcessingParameterFile(
            self.INPUT, self.tr("Point cloud (LAS/LAZ)"), extension="", fileFilter="LAS/LAZ (*.las *.laz *.LAS *.LAZ)"))
        self.addOutput(QgsProcessingOutputNumber(self.POINT_COUNT, self.tr("Number of points")))
        self.addOutput(QgsProcessingOutputNumber(self.POINT_FORMAT, self.tr("LAS point format")))
        self.addOutput(QgsProcessingOutputString(self.CRS, self.tr("Coordinate reference system (WKT)")))
        self.addOutput(QgsProcessingOutputString(self.DIMENSIONS, self.tr("Dimensions")))
        self.addOutput(QgsProcessingOutputString(self.EXTENT, self.tr("Extent (xmin, ymin, zmin, xmax, ymax, zmax)")))

    def processAlgorithm(self, parameters, context, feedback):
        from ..core.io import read_cloud

        path = self.parameterAsFile(parameters, self.INPUT, context)
        cloud = core_call(read_cloud, path)
        xyz = cloud.absolute_xyz()
        lo, hi = xyz.min(axis=0), xyz.max(axis=0)
        dims = ", ".join(cloud.las.point_format.dimension_names)
        extent = ", ".join(f"{v:.3f}" for v in (*lo, *hi))
        feedback.pushInfo(self.tr("{0} points, LAS {1}, point format {2}").format(
            cloud.n_points, cloud.las.header.version, cloud.point_format))
        feedback.pushInfo(self.tr("Dimensions: {0}").format(dims))
        crs = cloud.crs_wkt[:80] + "..." if cloud.crs_wkt else self.tr("none recorded")
        feedback.pushInfo(self.tr("CRS: {0}").format(crs))
        feedback.pushInfo(self.tr("Extent: {0}").format(extent))
        return {self.POINT_COUNT: cloud.n_points, self.POINT_FORMAT: cloud.point_format,
                self.CRS: cloud.crs_wkt or "", self.DIMENSIONS: dims, self.EXTENT: extent}
