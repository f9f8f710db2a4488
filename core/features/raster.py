"""Rasters of classified points and their outlines (shared by the feature modules).

Polygons follow the real outline of the points: cells of ``cell_m`` that hold points (after
a morphological closing that bridges the gaps of sparse sampling) are traced by GDAL's
raster polygonisation, then simplified by half a cell. No convex hulls.
"""
import numpy as np
import shapely
from scipy import ndimage

from ..geometry import group_median

__all__ = ["Grid", "polygonize", "fill_gaps", "parts", "rasterize"]


class Grid:
    """An axis-aligned raster over a set of xy points.

    Parameters
    ----------
    xy : ndarray (N, 2)
    cell_m : float
    pad : int
        Empty cells around the points (room for closing and distance transforms).
    """

    def __init__(self, xy, cell_m, pad=4):
        if cell_m <= 0:
            raise ValueError("cell_m must be positive")
        xy = np.asarray(xy, dtype=np.float64)
        self.cell = float(cell_m)
        # whole cells of the frame: the same grid whatever the cloud's extent
        self.origin = (np.floor(xy.min(axis=0) / cell_m) - pad) * cell_m
        top = xy.max(axis=0) + pad * cell_m
        self.shape = tuple(int(v) + 1 for v in np.floor((top - self.origin) / cell_m))

    def index(self, xy):
        """(i, j) of each point, clipped into the grid. Shape (N, 2) int."""
        ij = np.floor((np.asarray(xy) - self.origin) / self.cell).astype(np.int64)
        return np.clip(ij, 0, np.array(self.shape) - 1)

    def centres(self, i, j):
        """xy of cell centres, shape (K, 2)."""
        return self.origin + (np.column_stack([i, j]) + 0.5) * self.cell

    def occupancy(self, xy):
        """Bool raster of the cells that hold at least one point."""
        mask = np.zeros(self.shape, dtype=bool)
        ij = self.index(xy)
        mask[ij[:, 0], ij[:, 1]] = True
        return mask

    def median(self, xy, values):
        """Per-cell median of *values* (nan where empty)."""
        ij = self.index(xy)
        out = np.full(self.shape[0] * self.shape[1], np.nan)
        if len(ij):
            cells, med = group_median(ij[:, 0] * self.shape[1] + ij[:, 1], np.asarray(values, dtype=np.float64),
                                      upper=False)
            out[cells] = med
        return out.reshape(self.shape)


def _mem_raster(grid, data_type, shape):
    """A one-band in-memory GDAL raster of *shape* (nx, ny) cells from *grid*'s origin:
    columns along x, row 0 at the top (largest y), as GDAL wants; arrays go in as
    ``a.T[::-1]`` and come out as ``b[::-1].T``."""
    from osgeo import gdal

    nx_, ny_ = shape
    ds = gdal.GetDriverByName("MEM").Create("", nx_, ny_, 1, data_type)
    ds.SetGeoTransform((grid.origin[0], grid.cell, 0.0, grid.origin[1] + ny_ * grid.cell, 0.0, -grid.cell))
    return ds


def polygonize(mask, grid, simplify=True):
    """Outline of the True cells of *mask* as a shapely (Multi)Polygon in the grid's frame.

    GDAL's raster polygonisation (8-connected) traces the cells' outline, holes included;
    the result is simplified by half a cell so the outline is not a staircase. Returns None
    for an empty mask. Complexity O(C) in the cells.
    """
    if not mask.any():
        return None
    from osgeo import gdal, ogr

    gdal.UseExceptions()
    # raster rows run along j (y), columns along i (x); row 0 at the top (largest y)
    band_data = np.ascontiguousarray(mask.T[::-1].astype(np.uint8))
    ds = _mem_raster(grid, gdal.GDT_Byte, mask.shape)
    band = ds.GetRasterBand(1)
    band.WriteArray(band_data)
    vds = ogr.GetDriverByName("Memory").CreateDataSource("")
    lyr = vds.CreateLayer("p")
    lyr.CreateField(ogr.FieldDefn("v", ogr.OFTInteger))
    gdal.Polygonize(band, band, lyr, 0, ["8CONNECTED=8"])
    polys = [shapely.from_wkb(bytes(f.GetGeometryRef().ExportToWkb())) for f in lyr]
    ds = vds = None
    if not polys:
        return None
    geom = shapely.union_all(polys) if len(polys) > 1 else polys[0]
    if simplify:
        geom = shapely.simplify(geom, 0.5 * grid.cell, preserve_topology=True)
    if not geom.is_valid:
        geom = shapely.make_valid(geom)
        if geom.geom_type == "GeometryCollection":
            parts = [g for g in geom.geoms if g.geom_type in ("Polygon", "MultiPolygon")]
            geom = shapely.union_all(parts) if parts else None
    return geom


def fill_gaps(mask, radius_cells):
    """Morphological closing of *mask* with a disk of *radius_cells*: bridges gaps up to
    twice the radius without growing the outline. Done with two Euclidean distance
    transforms, O(C) whatever the radius."""
    if radius_cells <= 0 or not mask.any():
        return mask
    pad = int(np.ceil(radius_cells)) + 1
    padded = np.pad(mask, pad)
    grown = ndimage.distance_transform_edt(~padded) <= radius_cells
    closed = ndimage.distance_transform_edt(grown) > radius_cells
    return closed[pad:-pad, pad:-pad] | mask


def parts(labels, n, cell_m, min_area_m2):
    """Yield (mask, area_m2) of labelled parts 1..n at least *min_area_m2* large."""
    for k in range(1, n + 1):
        part = labels == k
        area = float(part.sum()) * cell_m ** 2
        if area >= min_area_m2:
            yield part, area


def rasterize(geometries, grid, all_touched=False):
    """Index of the geometry covering each cell of *grid*: (nx, ny) int32, -1 where none.

    Later geometries are burnt over earlier ones, so give them lowest priority first.
    A cell is covered when its centre lies inside (or, with *all_touched*, when the
    geometry touches it). Done by GDAL's rasteriser: shapely's vectorised point-in-polygon
    (``contains_xy``) needs a GEOS newer than the one QGIS 3.22 loads, and crashes there.
    """
    from osgeo import gdal, ogr

    gdal.UseExceptions()
    ds = _mem_raster(grid, gdal.GDT_Int32, grid.shape)
    band = ds.GetRasterBand(1)
    band.Fill(-1)
    vds = ogr.GetDriverByName("Memory").CreateDataSource("")
    lyr = vds.CreateLayer("g")
    lyr.CreateField(ogr.FieldDefn("v", ogr.OFTInteger))
    for k, geom in enumerate(geometries):
        if geom is None or geom.is_empty:
            continue
        f = ogr.Feature(lyr.GetLayerDefn())
        f.SetField("v", k)
        f.SetGeometry(ogr.CreateGeometryFromWkb(shapely.to_wkb(geom, output_dimension=2)))
        lyr.CreateFeature(f)
    options = ["ATTRIBUTE=v"] + (["ALL_TOUCHED=TRUE"] if all_touched else [])
    gdal.PushErrorHandler("CPLQuietErrorHandler")  # "no spatial reference": both are in the grid's frame
    try:
        gdal.RasterizeLayer(ds, [1], lyr, options=options)
    finally:
        gdal.PopErrorHandler()
    data = band.ReadAsArray()  # rows from the top (largest y), columns along x
    ds = vds = None
    return np.ascontiguousarray(data[::-1].T).astype(np.int32)
