"""Rasters of classified points and their outlines (shared by the feature modules).

Polygons follow the real outline of the points: cells of ``cell_m`` that hold points (after
a morphological closing that bridges the gaps of sparse sampling) are traced by GDAL's
raster polygonisation, then simplified by half a cell. No convex hulls.
"""
import numpy as np
import shapely
from scipy import ndimage

from ..geometry import group_median

__all__ = ["Grid", "polygonize", "dilate_disk", "fill_gaps", "fill_holes", "gaussian_filter", "parts", "rasterize"]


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


#: radius (cells) up to which :func:`dilate_disk` builds the disk from its columns; above it
#: a Euclidean distance transform is as cheap (the columns' cost grows with the radius, the
#: transform's does not)
_COLUMNS_MAX_RADIUS = 12


def dilate_disk(mask, radius_cells):
    """Cells of *mask* (nx, ny) bool within *radius_cells* of a True cell, centre to centre.

    The same cells as ``ndimage.distance_transform_edt(~mask) <= radius_cells`` (cells
    beyond the array's edge count as False), with the disk's offsets tested by the same
    float64 square root, so a radius such as 1.5 / 0.05 = 29.999999999999996 draws the
    same disk. Small radii are done as the union of the disk's columns: a 1-D maximum
    filter along axis 1 per column half-height, shifted along axis 0; O(C r) for C cells.
    Larger ones by the distance transform, O(C).
    """
    mask = np.asarray(mask, dtype=bool)
    if radius_cells > _COLUMNS_MAX_RADIUS:
        return ndimage.distance_transform_edt(~mask) <= radius_cells
    if radius_cells < 0:
        return np.zeros_like(mask)
    reach = int(np.floor(radius_cells))
    offset = np.arange(reach + 1)
    within = np.sqrt((offset[:, None] ** 2 + offset[None, :] ** 2).astype(np.float64)) <= radius_cells
    half_height = within.sum(axis=1) - 1  # of the disk's column dx cells off its centre
    nx = mask.shape[0]
    cells = mask.view(np.uint8)
    out = np.zeros_like(mask)
    column = {}
    for dx, h in enumerate(half_height[:nx]):
        if h < 0:
            break  # (the disk's columns only shrink outward)
        if h not in column:
            column[h] = ndimage.maximum_filter1d(cells, 2 * int(h) + 1, axis=1, mode="constant", cval=0).view(bool)
        band = column[h]
        out[dx:] |= band[:nx - dx]
        if dx:
            out[:nx - dx] |= band[dx:]
    return out


def gaussian_filter(image, sigma_cells, truncate=4.0):
    """``ndimage.gaussian_filter(image, sigma_cells, truncate=truncate)`` of a 2-D float
    array, bit for bit, on both cores.

    The rows are cut into one block per thread, each filtered with the kernel's reach of
    rows around it: a row's result only reads rows within that reach, so every block's
    own rows come out as in one call (scipy's filter runs on one thread, and the
    sidewalks' walk level calls it twice on a grid of millions of cells).
    """
    from ..parallel import map_chunks, n_threads

    image = np.asarray(image, dtype=np.float64)
    rows = image.shape[0]
    reach = int(truncate * float(sigma_cells) + 0.5)  # scipy's kernel radius
    threads = n_threads()
    block = -(-rows // threads)
    if threads <= 1 or block <= reach:
        return ndimage.gaussian_filter(image, sigma_cells, truncate=truncate)

    def part(sl):
        lo, hi = max(0, sl.start - reach), min(rows, sl.stop + reach)
        return ndimage.gaussian_filter(image[lo:hi], sigma_cells, truncate=truncate)[sl.start - lo:sl.stop - lo]

    return np.concatenate(map_chunks(part, rows, block, threads))


def fill_gaps(mask, radius_cells):
    """Morphological closing of *mask* with a disk of *radius_cells*: bridges gaps up to
    twice the radius without growing the outline. A dilation and an erosion by
    :func:`dilate_disk` (the cells of two Euclidean distance transforms thresholded at
    the radius)."""
    if radius_cells <= 0 or not mask.any():
        return mask
    pad = int(np.ceil(radius_cells)) + 1
    padded = np.pad(mask, pad)
    grown = dilate_disk(padded, radius_cells)
    # eroded: no cell outside *grown* within the radius
    closed = ~dilate_disk(~grown, radius_cells)
    return closed[pad:-pad, pad:-pad] | mask


def fill_holes(mask):
    """``ndimage.binary_fill_holes(mask)`` of a 2-D mask, in one labelling pass.

    scipy grows the outside in from the border one dilation at a time, as many times as
    the widest background runs (slow on a sidewalk's grid of millions of cells). Here the
    background's 4-connected parts (scipy's default structure) are labelled once; the
    holes are those that do not touch the array's edge. O(C).
    """
    mask = np.asarray(mask, dtype=bool)
    background, _ = ndimage.label(~mask)
    edge = np.unique(np.concatenate([background[0], background[-1], background[:, 0], background[:, -1]]))
    outside = np.zeros(int(background.max()) + 1, dtype=bool)
    outside[edge] = True
    outside[0] = False  # the mask itself
    return ~outside[background]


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
