"""Preliminary geometric classification (Balado et al. 2018, Sec. 3.2, Fig. 6).

Each region gets one of: horizontal -> sidewalk or tread (by width); vertical ->
riser-or-curb or high vertical element (by stretch-averaged height); else other
(docs/method.md section 1).
"""
import dataclasses

import numpy as np
from scipy import ndimage

from .refine import in_plane_columns
from .segmentation import region_planes

__all__ = ["PRELIM", "tilt_deg", "stretch_heights", "narrow_regions", "geometric_classes", "region_areas",
           "RegionFeatures"]


@dataclasses.dataclass
class RegionFeatures:
    """What the geometric step measured of every region (R regions).

    Attributes
    ----------
    normal : ndarray (R, 3), unit normal of the region's plane
    tilt_deg : ndarray (R,), its tilt (Eq. 1)
    height_m : ndarray (R,), mean height over short stretches (vertical regions; nan elsewhere)
    count : ndarray (R,), points
    centroid : ndarray (R, 3)
    area_m2 : ndarray (R,), plan area
    """

    normal: np.ndarray
    tilt_deg: np.ndarray
    height_m: np.ndarray
    count: np.ndarray
    centroid: np.ndarray
    area_m2: np.ndarray

#: preliminary classes (strings keep the graph library readable)
PRELIM = ("road", "sidewalk", "tread", "riser_or_curb", "hve", "other")


def tilt_deg(normals):
    """Eq. 1 (Sec. 3.2): tilt = |atan(sqrt(Nx^2 + Ny^2) / Nz)|, degrees; 0 = horizontal surface.

    Parameters
    ----------
    normals : array_like (R, 3)

    Returns
    -------
    ndarray (R,) float64
    """
    normals = np.asarray(normals, dtype=np.float64)
    return np.degrees(np.abs(np.arctan2(np.hypot(normals[:, 0], normals[:, 1]), np.abs(normals[:, 2]))))


def stretch_heights(xyz, labels, normals_r, regions, stretch_m=0.5, min_points=3):
    """Mean height of short stretches of each vertical region (Sec. 3.2, Fig. 7).

    The region is cut along its horizontal direction into stretches of *stretch_m*; the
    height of a stretch is its z range; the region's height is the mean over stretches
    with at least *min_points* points, which ignores the grade of an inclined curb.

    Parameters
    ----------
    xyz : ndarray (N, 3)
    labels : ndarray (N,) int
    normals_r : ndarray (R, 3)
        Region normals.
    regions : array_like (V,) int
        The vertical regions to measure.
    stretch_m : float
    min_points : int

    Returns
    -------
    height : ndarray (R,) float, NaN for regions not in *regions*
    """
    r = len(normals_r)
    height = np.full(r, np.nan)
    sel = np.flatnonzero(np.isin(labels, regions))
    if len(sel) == 0:
        return height
    lab = labels[sel]
    uniq, _, cnt, zmin, zmax = in_plane_columns(xyz, sel, lab, normals_r, stretch_m)
    reg = (uniq >> 32).astype(np.int64)
    ok = cnt >= min_points
    sums = np.bincount(reg[ok], (zmax - zmin)[ok], minlength=r)
    n = np.bincount(reg[ok], minlength=r)
    with np.errstate(invalid="ignore", divide="ignore"):
        h = sums / n
    # a region with no well-sampled stretch: its overall z range
    present = np.unique(lab)
    zr_min = np.full(r, np.inf)
    zr_max = np.full(r, -np.inf)
    np.minimum.at(zr_min, lab, xyz[sel, 2])
    np.maximum.at(zr_max, lab, xyz[sel, 2])
    height[present] = np.where(n[present] > 0, h[present], (zr_max - zr_min)[present])
    return height


def narrow_regions(xyz, labels, regions, passage_width_m=1.2, pixel_m=0.1, spacing_m=None):
    """Width test (Sec. 3.2, Fig. 8): True where erosion by the passage width consumes the region.

    Each region is rasterised in xy at *pixel_m* (at least the local point spacing when
    *spacing_m* is given, so sparse regions are not full of holes), closed by one pixel,
    then eroded with a disc of diameter *passage_width_m*.

    Parameters
    ----------
    xyz : ndarray (N, 3)
    labels : ndarray (N,) int
    regions : array_like (H,) int
        The horizontal regions to test.
    passage_width_m, pixel_m : float
    spacing_m : ndarray (N,) float, optional
        Local point spacing (m).

    Returns
    -------
    narrow : dict region -> bool
    """
    out = {}
    sel = np.flatnonzero(np.isin(labels, regions))
    if len(sel) == 0:
        return out
    order = np.argsort(labels[sel], kind="stable")
    sel = sel[order]
    lab = labels[sel]
    bounds = np.flatnonzero(np.diff(lab)) + 1
    for chunk in np.split(sel, bounds):
        rid = int(labels[chunk[0]])
        px = pixel_m
        if spacing_m is not None:
            px = max(pixel_m, float(np.median(spacing_m[chunk])))
        corner = np.floor(xyz[chunk, :2].min(axis=0) / px) * px  # whole pixels: the same in every tile
        ij = np.floor((xyz[chunk, :2] - corner) / px).astype(np.int64)
        radius = max(1, int(round(passage_width_m / 2 / px)))
        shape = ij.max(axis=0) + 1 + 2 * (radius + 2)
        if shape[0] * shape[1] > 4e7:  # huge region: certainly not narrow
            out[rid] = False
            continue
        img = np.zeros(shape, dtype=bool)
        img[ij[:, 0] + radius + 2, ij[:, 1] + radius + 2] = True
        img = ndimage.binary_closing(img, structure=np.ones((3, 3), bool))
        yy, xx = np.mgrid[-radius:radius + 1, -radius:radius + 1]
        disc = (xx ** 2 + yy ** 2) <= radius ** 2
        out[rid] = not ndimage.binary_erosion(img, structure=disc).any()
    return out


def geometric_classes(xyz, labels, params, fixed, spacing=None):
    """Preliminary class of every region (Fig. 6) and the region planes.

    Parameters
    ----------
    xyz : ndarray (N, 3)
    labels : ndarray (N,) int, -1 = in no region
    params : ClassifierParams
        The tilt ranges, the step height, the stretch, the passage width and its pixel.
    fixed : dict int -> str
        Regions whose class is already known (road, curb), and that class.
    spacing : ndarray (N,) float, optional
        Local point spacing (m), used when ``params.adapt_to_density``.

    Returns
    -------
    prelim : ndarray (R,) of str (one of PRELIM)
    features : RegionFeatures
    """
    r = int(labels.max()) + 1
    centroid, normal, _, count = region_planes(xyz, labels, r)
    tilt = tilt_deg(normal)
    prelim = np.full(r, "other", dtype=object)
    horizontal = tilt <= params.horizontal_max_tilt_deg
    vertical = tilt >= params.vertical_min_tilt_deg
    height = stretch_heights(xyz, labels, normal, np.flatnonzero(vertical), params.height_stretch_m)
    prelim[vertical & (height < params.max_step_height_m)] = "riser_or_curb"
    prelim[vertical & ~(height < params.max_step_height_m)] = "hve"
    hz = np.array([r_ for r_ in np.flatnonzero(horizontal) if int(r_) not in fixed], dtype=np.int64)
    narrow = narrow_regions(xyz, labels, hz, params.passage_width_m, params.width_pixel_m,
                            spacing if params.adapt_to_density else None)
    for rid in hz:
        prelim[rid] = "tread" if narrow.get(int(rid), False) else "sidewalk"
    area = region_areas(xyz, labels, r, params.width_pixel_m, spacing if params.adapt_to_density else None)
    for rid, cls in fixed.items():
        prelim[rid] = cls
    return prelim, RegionFeatures(normal=normal, tilt_deg=tilt, height_m=height, count=count, centroid=centroid,
                                  area_m2=area)


def region_areas(xyz, labels, n_regions, pixel_m=0.1, spacing=None):
    """Plan area of each region: occupied xy cells of *pixel_m* (of the local spacing when coarser).

    O(N log N).

    Parameters
    ----------
    xyz : ndarray (N, 3)
    labels : ndarray (N,) int, -1 = in no region
    n_regions : int
    pixel_m : float
    spacing : ndarray (N,) float, optional

    Returns
    -------
    ndarray (R,) float64, m^2
    """
    ok = labels >= 0
    lab = labels[ok]
    px = np.full(len(lab), pixel_m)
    if spacing is not None:
        px = np.maximum(pixel_m, spacing[ok])
    # one pixel size per region: the median of its points' sizes
    order = np.argsort(lab, kind="stable")
    counts = np.bincount(lab, minlength=n_regions)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    sorted_px = px[order]
    med = np.array([np.median(sorted_px[s:s + c]) if c else pixel_m for s, c in zip(starts, counts)])
    size = med[lab]
    cell = np.floor(xyz[ok, :2] / size[:, None]).astype(np.int64)
    cell -= cell.min(axis=0)
    span = cell.max(axis=0) + 1
    if len(cell) and float(n_regions) * float(span[0]) * float(span[1]) < 2.0 ** 62:
        # one int64 key per (region, cell): a 1-D unique, several times faster than rows
        key = (lab.astype(np.int64) * span[0] + cell[:, 0]) * span[1] + cell[:, 1]
        n_cells = np.bincount(np.unique(key) // (span[0] * span[1]), minlength=n_regions)
    else:
        key = np.stack([lab.astype(np.int64), cell[:, 0], cell[:, 1]], axis=1)
        n_cells = np.bincount(np.unique(key, axis=0)[:, 0], minlength=n_regions)
    return n_cells * med ** 2
