"""The classifier: Balado et al. 2018 sections 3.1-3.3, every step its own module.

:func:`classify_points` runs the pipeline on local coordinates; :func:`classify_file`
reads a LAS/LAZ, classifies it and writes every input point with its class (METHOD.md
section 2) and region.

Stages (progress is reported across them; a progress callback may raise ``Cancelled``):
neighbours -> normals -> planar segmentation -> split -> adjacency + merge -> coplanar
refinement -> road-sidewalk refinement -> geometric classification -> topology ->
fragments (and ramps) -> walkable levels -> stairs (height-map levels and sparse step profiles, beyond
the paper).
"""
import dataclasses
import logging
import time

import os

import numpy as np

from .. import classes as C
from ..errors import InputError
from ..parallel import pipeline_memory
from .params import PARAM_DOCS, ClassifierParams, load_params

__all__ = ["ClassifierParams", "load_params", "PARAM_DOCS", "ClassificationResult", "classify_points", "classify_cloud",
           "classify_file", "STAGES"]

log = logging.getLogger(__name__)

#: stage name -> share of the total progress
STAGES = {"neighbours": 0.15, "normals": 0.2, "segmentation": 0.1, "split": 0.08, "merge": 0.05,
          "coplanar": 0.04, "road_sidewalk": 0.16, "geometric": 0.1, "topology": 0.04, "fragments": 0.05,
          "walkable": 0.01, "stairs": 0.02}

_CODE = {"road": C.ROAD, "sidewalk": C.SIDEWALK, "curb": C.CURB, "tread": C.TREAD, "riser": C.RISER,
         "ramp": C.RAMP}


@dataclasses.dataclass
class ClassificationResult:
    """Per-point output and what the run did.

    Attributes
    ----------
    classification : ndarray (N,) uint8, METHOD.md section 2 codes
    region : ndarray (N,) int32, -1 where in no region
    region_class : ndarray (R,) of str
    messages : list of str, what was assumed or found (for the log)
    seconds : dict stage -> wall seconds
    """

    classification: np.ndarray
    region: np.ndarray
    region_class: np.ndarray
    messages: list
    seconds: dict
    region_prelim: np.ndarray = None


class _Stages:
    def __init__(self, progress):
        self.progress = progress
        self.done = 0.0
        self.seconds = {}
        self.name = None
        self.t0 = None

    def start(self, name):
        self.finish()
        self.name, self.t0 = name, time.perf_counter()
        self.report(0.0)

    def report(self, fraction):
        if self.progress:
            self.progress(min(1.0, self.done + STAGES[self.name] * fraction))

    def sub(self):
        return self.report

    def finish(self):
        if self.name is not None:
            self.seconds[self.name] = time.perf_counter() - self.t0
            self.done += STAGES[self.name]
            self.name = None


def _check_cloud(xyz, source="The cloud"):
    """Refuse clouds the pipeline cannot classify, with a message that names *source*."""
    if xyz.ndim != 2 or xyz.shape[1] != 3:
        raise ValueError(f"xyz must have shape (N, 3), got {xyz.shape}")
    n = len(xyz)
    if n < 100:
        raise InputError(f"{source} has {n} point{'' if n == 1 else 's'}; the classifier needs at least 100 "
                         f"(give the whole scan, not a sample of it).")
    finite = np.isfinite(xyz).all(axis=1)
    if not finite.all():
        raise InputError(f"{source} has {int((~finite).sum())} points with NaN or infinite coordinates; "
                         f"remove them (for example with PDAL's filters.range) and try again.")
    extent = np.ptp(xyz, axis=0)
    if extent.max() < 1e-6:
        raise InputError(f"{source}: all {n} points are at one place; this is not a street scan.")
    # singular values of the centred cloud: rank 1 is a line; a degenerate x-y footprint
    # (a wall, or a line seen from above) has no ground to classify
    sample = xyz[:: max(1, n // 100_000)]
    centred = sample - sample.mean(axis=0)
    sv = np.linalg.svd(centred, compute_uv=False) / np.sqrt(len(sample))
    if sv[1] < 1e-3:
        raise InputError(f"{source}: all points lie on one line; this is not a street scan.")
    sv_xy = np.linalg.svd(centred[:, :2], compute_uv=False) / np.sqrt(len(sample))
    if sv_xy[1] < 1e-3:
        raise InputError(f"{source}: seen from above the points have no area (they lie on one vertical "
                         f"plane); a street scan needs ground to classify.")


@pipeline_memory()
def classify_points(xyz, trajectory_xyz=None, params=None, progress=None, source="The cloud"):
    """Classify a street cloud.

    The points are processed in Z-order (geometry.spatial_order, for memory locality)
    and the results returned in the input's order.

    Parameters
    ----------
    xyz : ndarray (N, 3) float64
        Coordinates in metres relative to a local origin (see io.read_cloud).
    trajectory_xyz : ndarray (M, 3), optional
        Scanner positions in the same local frame. Without one, the road is taken as the
        largest low horizontal surface (said in ``messages``).
    params : ClassifierParams, optional
    progress : callable(float), optional
        Fraction done, 0-1; may raise ``Cancelled``.
    source : str
        How error messages name the cloud (for example ``"Input 'scan.laz'"``).

    Returns
    -------
    ClassificationResult
    """
    from ..geometry import spatial_order

    params = (params or ClassifierParams()).validate()
    xyz = np.asarray(xyz, dtype=np.float64)
    _check_cloud(xyz, source)
    order = spatial_order(xyz[:, :2])
    res = _classify_ordered(xyz[order], trajectory_xyz, params, progress, source)
    for name in ("classification", "region"):
        arr = getattr(res, name)
        back = np.empty_like(arr)
        back[order] = arr
        setattr(res, name, back)
    return res


def _classify_ordered(xyz, trajectory_xyz, params, progress, source="The cloud"):
    """classify_points on points already in Z-order."""
    from . import geometric, refine, segmentation as seg, topology
    from .normals import knn, pca_normals

    messages = []
    st = _Stages(progress)

    st.start("neighbours")
    nb = knn(xyz, params.k_normals, progress=st.sub())
    spacing = nb.distance[:, min(3, nb.k - 1)].astype(np.float64)
    if params.adapt_to_density:
        split_radius = np.clip(1.5 * spacing, params.split_radius_m, 0.5).astype(np.float32)
        messages.append(f"density adaptation: split radius {np.percentile(split_radius, 5):.2f}-"
                        f"{np.percentile(split_radius, 95):.2f} m (5th-95th percentile)")
    else:
        split_radius = params.split_radius_m

    st.start("normals")
    if params.adapt_to_density:
        radius = np.maximum(params.normal_radius_m, 2.5 * spacing)[:, None]
        weights = (nb.distance < radius) | (np.arange(nb.k)[None, :] < 8)
        normals, residual = pca_normals(xyz, nb.index, weights=weights)
        del weights
    else:
        normals, residual = pca_normals(xyz, nb.index)

    st.start("segmentation")
    labels = seg.planar_segmentation(xyz, normals, residual, params.segment_normal_threshold_rad,
                                     params.segment_distance_m, params.min_region_points,
                                     params.seed_max_residual, progress=st.sub())

    st.start("split")
    labels = seg.split_regions(labels, nb.index, nb.distance, split_radius, params.min_region_points)

    st.start("merge")
    adj_cap = params.adjacency_max_distance_m
    centroid_r, normal_r, _, _ = seg.region_planes(xyz, labels)
    pairs, offsets = seg.contact_offsets(xyz, labels, nb.index, nb.distance, adj_cap, centroid_r, normal_r,
                                         params.merge_normal_threshold_rad)
    labels = seg.merge_regions(labels, pairs, normal_r, params.merge_normal_threshold_rad, offsets,
                               params.merge_max_offset_m)

    st.start("coplanar")
    centroid_r, normal_r, _, count_r = seg.region_planes(xyz, labels)
    tilt = geometric.tilt_deg(normal_r)
    zr = _region_z_range(xyz, labels, len(normal_r))
    tall = (tilt >= params.vertical_min_tilt_deg) & (zr >= params.coplanar_height_step_m)
    labels = refine.coplanar_refinement(xyz, labels, normal_r, tall, nb.index, nb.distance,
                                        params.coplanar_height_step_m, params.coplanar_pixel_m,
                                        params.coplanar_min_points, split_radius)

    st.start("road_sidewalk")
    centroid_r, normal_r, _, count_r = seg.region_planes(xyz, labels)
    horizontal = geometric.tilt_deg(normal_r) <= params.horizontal_max_tilt_deg
    if trajectory_xyz is not None and len(trajectory_xyz) >= 2:
        traj_xy = np.asarray(trajectory_xyz, dtype=np.float64)[:, :2]
        ground = refine.regions_under_trajectory(xyz, labels, horizontal, trajectory_xyz, params.trajectory_radius_m)
        if len(ground) == 0:
            raise InputError(f"{source}: no horizontal surface lies under the trajectory: it is probably in "
                             f"another CRS or belongs to another scan; check it, or run without a trajectory.")
    else:
        traj_xy = None
        cand = np.flatnonzero(horizontal)
        if len(cand) == 0:
            raise InputError(f"{source} has no horizontal surface to take as the road; a street scan needs "
                             f"ground (check that z is up and in metres).")
        ground = cand[np.argsort(-count_r[cand])[:1]]
        messages.append(f"no trajectory: took the largest horizontal surface ({int(count_r[ground[0]])} points) "
                        f"as the ground under the vehicle")
    # the curb profiles look at every horizontal surface, also sidewalks the split cut off
    ground_pts = horizontal[np.maximum(labels, 0)] & (labels >= 0)
    labels, road_regions = refine.road_sidewalk_refinement(
        xyz, labels, ground, trajectory_xyz if traj_xy is not None else np.zeros((0, 3)),
        params.k_variance, params.variance_threshold, split_radius, params.min_region_points,
        params.trajectory_radius_m)
    if traj_xy is None:
        # without a trajectory the road is the largest part of that surface
        parts, sizes = np.unique(labels[labels >= 0], return_counts=True)
        road_regions = parts[np.argsort(-sizes)[:1]]
        messages.append(f"no trajectory: road = the largest part after the road-sidewalk split "
                        f"({int(sizes.max())} points)")
        traj_xy = _pseudo_trajectory(xyz[labels == road_regions[0], :2])
        messages.append("no trajectory: assumed the vehicle drove along the main axis of that road part "
                        "(a straight line); curved streets need a trajectory")
    fixed = {int(r): "road" for r in road_regions}
    # the trajectory's frame (station, offset, direction) of every point, for curbs and ramps
    frame = None
    if params.curb_profiles or params.detect_ramps:
        from . import curbs

        frame = curbs.trajectory_frame(xyz[:, :2], traj_xy, return_tangent=True)
    if params.curb_profiles:
        labels, fixed, curb_msg, curb_lines = _curb_profile_refinement(xyz, labels, ground_pts, road_regions,
                                                                       frame[:2], params, nb, split_radius)
        messages.append(curb_msg)

    st.start("geometric")
    prelim, feat = geometric.geometric_classes(xyz, labels, params, fixed,
                                               spacing if params.adapt_to_density else None)
    pairs, _ = seg.region_adjacency(labels, nb.index, nb.distance, adj_cap)

    st.start("topology")
    if params.topology:
        # the curb graphs too: the profiles' curbs are fixed already, and a riser-or-curb
        # region they missed (an occluded or low stretch) is a curb between road and
        # sidewalk (benchmark curb F1 +0.4 to +4.6 per scene; skipping them lost it)
        final, report = topology.verify(prelim, pairs, topology.load_library(params.graph_library or None),
                                        area_m2=feat["area_m2"])
        messages.append(f"topology: verified {report['verified']}, rejected {report['rejected']}, "
                        f"{report.get('dropped_unconnected', 0)} elements not connected to the ground dropped")
    else:
        final = _geometry_only(prelim, pairs)
        messages.append("geometry only: topological verification skipped (paper's ablation, Fig. 16)")

    if params.walk_fragments:
        final, n_frag = _walk_fragments(xyz, labels, prelim, final, pairs, feat, frame, params)
        if n_frag:
            messages.append(f"walk fragments: {n_frag} small horizontal regions rejected as treads joined the "
                            f"sidewalk they are part of")

    st.start("fragments")
    code_r = np.array([_CODE.get(c, C.OTHER) for c in final], dtype=np.uint8)
    cls = np.where(labels >= 0, code_r[np.maximum(labels, 0)], 0).astype(np.uint8)
    cls = _assign_fragments(cls, nb.index, nb.distance, params.fragment_max_distance_m)
    if params.curb_profiles:  # (curbs was imported with the frame above)
        # where the scan is sparse the face is placed less precisely: the band widens to the
        # local point spacing
        band = np.maximum(params.curb_face_band_m, spacing) if params.adapt_to_density else params.curb_face_band_m
        cls, n_moved = curbs.curb_face_test(frame[0], frame[1], xyz[:, 2], cls, curb_lines, band,
                                            C.CURB, C.ROAD, C.SIDEWALK,
                                            bevel_m=params.curb_bevel_m if params.curb_face_refinement else None,
                                            column_m=(params.curb_face_column_m if params.curb_face_refinement
                                                      else None),
                                            column_from=(C.ROAD, C.OTHER, C.SIDEWALK, C.UNCLASSIFIED),
                                            column_foot_front_m=params.curb_face_foot_front_m)
        messages.append(f"curb faces: {n_moved} points moved onto or off the measured curb faces")
    if params.detect_ramps:
        from . import ramps

        s_pts, _, tangent = frame
        on_ramp = ramps.detect_ramps(xyz, cls, normals, s_pts, tangent, nb.index, nb.distance, C.ROAD, C.SIDEWALK,
                                     params.ramp_min_slope, params.ramp_max_slope, params.ramp_min_rise_m,
                                     max_run_m=params.ramp_max_run_m)
        cls[on_ramp] = C.RAMP
        if on_ramp.any():
            messages.append(f"ramps: {int(on_ramp.sum())} points on ramps between levels")
    labels = labels.astype(np.int32)
    if params.walk_levels:
        from .walkable import walkable_levels

        def walkable_other(candidate, cell_m):
            """``other`` points of *candidate* on levels (of *cell_m* cells) that are mostly sidewalk."""
            return walkable_levels(xyz, candidate, cls == C.SIDEWALK, cell_m=cell_m,
                                   tolerance_m=params.stair_level_tolerance_m, reach=params.walk_level_reach_cells,
                                   min_share=params.walk_level_min_share) & (cls == C.OTHER)

        st.start("walkable")
        grow = walkable_other(~np.isin(cls, (C.ROAD, C.CURB)), params.stair_cell_m)
        cls[grow] = C.SIDEWALK
        messages.append(f"walkable levels: {int(grow.sum())} points on height-map levels that are mostly sidewalk "
                        f"joined it")
    if params.detect_stairs:
        st.start("stairs")
        n_regions_before_stairs = int(labels.max()) + 1
        wall = None
        if params.sparse_stairs and params.sparse_stairs_without_walls:
            is_hve = np.asarray(prelim) == "hve"
            wall = (labels >= 0) & is_hve[np.maximum(labels, 0)]
        cls, labels, stair_msg = _stairs_from_levels(xyz, cls, labels, params, wall)
        messages.append(stair_msg)
    if params.walk_levels and params.walk_level_treads:
        from .walkable import treads_on_walkable_levels

        flat = treads_on_walkable_levels(xyz, cls, C.TREAD, C.SIDEWALK, (C.ROAD, C.CURB),
                                         min_share=params.walk_level_tread_share, cell_m=params.stair_cell_m,
                                         tolerance_m=params.stair_level_tolerance_m,
                                         reach=params.walk_level_reach_cells)
        cls[flat] = C.SIDEWALK
        messages.append(f"walkable levels: {int(flat.sum())} tread points on levels that are mostly sidewalk "
                        f"joined it")
    if params.stair_riser_tops:
        from .stair_faces import riser_tops

        top = riser_tops(xyz, cls, C.TREAD, C.RISER, column_m=params.stair_riser_top_column_m,
                         min_drop_m=params.stair_level_tolerance_m, max_drop_m=params.stair_riser_max_m)
        cls[top] = C.RISER
        messages.append(f"riser tops: {int(top.sum())} tread points at the top of a riser face joined the riser")
    if params.detect_stairs and params.stair_corners:
        from .stair_corners import refine_stair_corners

        before = cls
        cls = refine_stair_corners(xyz, cls, C.TREAD, C.RISER, floor_codes=(C.SIDEWALK, C.RAMP),
                                   radius_m=params.stair_corner_radius_m, band_m=params.stair_level_tolerance_m,
                                   groups=labels)
        changed = cls != before
        messages.append(f"stair corners: {int((changed & (cls == C.RISER)).sum())} points joined a face, "
                        f"{int((changed & (cls != C.RISER)).sum())} its level")
    if params.detect_stairs and params.stair_unclaimed_other:
        unclaimed = _unclaimed_stair_points(xyz, cls, labels, n_regions_before_stairs, params.vertical_min_tilt_deg)
        cls[unclaimed] = C.OTHER
        if unclaimed.any():
            messages.append(f"stairs: {int(unclaimed.sum())} tread or riser points on no stair found (of no "
                            f"region, or left of a segmentation riser that is no face any more) are other")
    if params.walk_levels and params.walk_level_coarse_cell_m > 0:
        # once more on coarse cells, after the stairs (a 1 m cell holds several treads, and
        # their lowest would join the pavement): far from the vehicle a plaza is single
        # scan lines metres apart, which no 0.1 m cell bridges
        from ..geometry import near_points

        # not near the road: at a lowered curb the road's level and the pavement's are one,
        # and unclassified points at road level (under cars, in a sparse scan) would join
        road_side = near_points(xyz[:, :2], np.isin(cls, (C.ROAD, C.CURB)), params.walk_level_coarse_road_m)
        coarse = walkable_other(~np.isin(cls, (C.ROAD, C.CURB, C.TREAD, C.RISER, C.RAMP)) & ~road_side,
                                params.walk_level_coarse_cell_m)
        cls[coarse] = C.SIDEWALK
        messages.append(f"walkable levels, coarse cells: {int(coarse.sum())} more points joined the sidewalk")
    if params.tree_pits:  # last: the walkable levels would join the grates again
        from .tree_pits import find_tree_pits

        pit = find_tree_pits(xyz, cls, C.SIDEWALK, C.OTHER, nb.index, nb.distance,
                             min_rise_m=params.tree_pit_min_rise_m)
        cls[pit] = C.OTHER
        if pit.any():
            messages.append(f"tree pits: {int(pit.sum())} sidewalk points on raised grates around trunks are other")
    st.finish()
    return ClassificationResult(classification=cls, region=labels, region_class=final,
                                messages=messages, seconds=st.seconds, region_prelim=prelim)


def _walk_fragments(xyz, labels, prelim, final, pairs, feat, frame, params):
    """Rejected horizontal fragments of one walking surface become sidewalk.

    Where the scan is sparse (a plaza 10-30 m from the vehicle) one surface breaks into
    many horizontal regions, each narrower than the passage width: the geometric step calls
    them treads and topology rejects them (no riser). Adjacent horizontal regions whose
    centroids lie within ``walk_fragment_level_m`` of each other form one surface; its
    rejected regions become sidewalk when the surface holds a verified sidewalk, or when
    it covers at least ``walk_fragment_min_area_m2`` at most ``walk_fragment_max_height_m``
    above the road (car roofs stand higher), or when one of its regions touches a curb
    and lies ``min_curb_height_m`` or more above the road (``walk_fragment_behind_curb``:
    the sidewalk behind a curb seen between parked cars). Returns (final, number of
    regions changed).
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    final = np.asarray(final, dtype=object).copy()
    n = len(final)
    horizontal = np.isin(prelim, ("tread", "sidewalk"))
    rejected = horizontal & (final == "other")
    if not rejected.any() or not len(pairs):
        return final, 0
    member = rejected | (horizontal & (final == "sidewalk"))
    z = feat["centroid"][:, 2]
    a, b = pairs[:, 0], pairs[:, 1]
    keep = member[a] & member[b] & (np.abs(z[a] - z[b]) < params.walk_fragment_level_m)
    graph = coo_matrix((np.ones(int(keep.sum())), (a[keep], b[keep])), shape=(n, n))
    _, comp = connected_components(graph, directed=False)
    area = np.bincount(comp, weights=np.where(member, feat["area_m2"], 0.0), minlength=comp.max() + 1)
    has_walk = np.bincount(comp, weights=(member & (final == "sidewalk")).astype(float), minlength=comp.max() + 1) > 0
    ok_height = np.ones(n, dtype=bool)
    level = None
    road = final == "road"
    if frame is not None and road.any():
        from . import curbs

        s_pts = frame[0]
        pts = labels >= 0
        s_region = np.bincount(labels[pts], weights=s_pts[pts], minlength=n) / np.maximum(
            np.bincount(labels[pts], minlength=n), 1)
        on_road = np.isin(labels, np.flatnonzero(road))
        level = curbs.road_level(s_pts[on_road], np.zeros(int(on_road.sum())), xyz[on_road, 2])
        if level is not None:
            above = z - level(s_region)
            ok_height = (above > -0.3) & (above < params.walk_fragment_max_height_m)
    big = area[comp] >= params.walk_fragment_min_area_m2
    behind_curb = np.zeros(len(area), dtype=bool)
    if params.walk_fragment_behind_curb and level is not None:
        # a narrow fragment on top of a curb is the sidewalk behind it, seen between parked
        # cars (a tread rises from the sidewalk, never from the curb; a road fragment between
        # cars lies at road level, under the lowest curb)
        curb = final == "curb"
        touches = np.zeros(n, dtype=bool)
        touches[a[curb[b]]] = True
        touches[b[curb[a]]] = True
        raised = touches & rejected & (above >= params.min_curb_height_m)
        behind_curb[comp[raised]] = True
    change = rejected & (has_walk[comp] | big | behind_curb[comp]) & ok_height
    final[change] = "sidewalk"
    return final, int(change.sum())


def _stairs_from_levels(xyz, cls, labels, params, wall=None):
    """Add the treads and risers found in the height map (core/classify/stairs.py) to
    those of the regions; each stair found becomes one region. *wall*: points of high
    vertical elements, which a second pass of the sparse stairs leaves out. Returns cls,
    labels, message."""
    from .stairs import detect_stairs

    found = detect_stairs(xyz, ~np.isin(cls, (C.ROAD, C.CURB)), ground=np.isin(cls, (C.SIDEWALK, C.RAMP)),
                          cell_m=params.stair_cell_m, level_tolerance_m=params.stair_level_tolerance_m,
                          riser_min_m=params.stair_riser_min_m, riser_max_m=params.stair_riser_max_m,
                          landing_max_m=params.stair_landing_max_m, porch_max_area_m2=params.stair_porch_max_area_m2,
                          min_width_m=params.stair_min_width_m,
                          open_top_off_levels=params.stair_open_top_off_levels, wall_face=params.stair_wall_face,
                          end_min_cells=params.stair_end_min_cells,
                          side_wall_min_linearity=params.stair_side_wall_min_linearity or None,
                          landing_ground_min_depth_m=params.stair_landing_ground_min_depth_m)
    cls = cls.copy()
    labels = labels.copy()
    _add_stairs(cls, labels, found)
    contacts = f" ({', '.join(str(k) for k in found.risers_per_stair)} riser contacts)" if found.n_stairs else ""
    msg = (f"stairs: {found.n_stairs} found in the height map{contacts}; "
           f"{int(found.tread.sum())} tread and {int(found.riser.sum())} riser points")
    if params.sparse_stairs:
        from .sparse_stairs import detect_sparse_stairs

        passes = [None] if wall is None or not wall.any() else [None, wall]
        avoid = np.isin(cls, (C.ROAD, C.CURB))  # the stairs added between passes change neither
        n_sparse, fits, n_tread, n_riser = 0, [], 0, 0
        for leave_out in passes:
            # the second pass without the walls: a stair in a recess between walls has 3 x 3
            # windows that hold wall points, too rough for a stair; the first keeps them, as
            # a riser coplanar with a wall is in the wall's region
            cand = ~np.isin(cls, (C.ROAD, C.CURB, C.TREAD, C.RISER))
            if leave_out is not None:
                cand &= ~leave_out
            sparse = detect_sparse_stairs(xyz, cand,
                                          riser_min_m=params.stair_riser_min_m, riser_max_m=params.stair_riser_max_m,
                                          min_on_profile=params.sparse_stair_min_fit,
                                          porch_max_depth_m=params.stair_landing_max_m, avoid=avoid,
                                          face_edge_m=params.sparse_stair_face_edge_m)
            _add_stairs(cls, labels, sparse)
            n_sparse += sparse.n_stairs
            n_tread += int(sparse.tread.sum())
            n_riser += int(sparse.riser.sum())
            fits += [f"{k} risers of {f['riser_m'] * 100:.1f} cm, going {f['going_m'] * 100:.0f} cm, "
                     f"{f['share'] * 100:.0f} % of points on the profile"
                     for k, f in zip(sparse.risers_per_stair, sparse.profiles)]
        msg += f"; {n_sparse} sparse stair(s) fitted by a step profile"
        if n_sparse:
            msg += f" ({'; '.join(fits)}), {n_tread} tread and {n_riser} riser points"
        if params.stair_continuation and found.n_stairs:
            n_new = _continue_stairs(xyz, cls, labels, found, params, avoid, wall)
            msg += f"; {n_new} riser points of the stairs' flights beyond their treads, on a step profile"
    return cls, labels, msg


def _continue_stairs(xyz, cls, labels, found, params, avoid, wall, reach_m=1.0):
    """In place: the risers of a stair's flight beyond the treads found of it.

    Where the scanner sees a step's face but hardly its tread (the top steps of an
    L-shaped stair's upper flight in its recess, 10-20 m from the vehicle; the bottom
    steps of an entrance stair coplanar with the facade) the height map has no level
    there and stops at the last tread it saw, and the sparse stairs missed the rest: they
    take no point of a stair found already, so the steep cells left were too few. Here the
    step profile (core/classify/sparse_stairs.py) is fitted to the other points together
    with the height-map stairs' own; a riser point of a fitted profile within *reach_m*
    (m, in plan) of a stair found already (height map or sparse) joins that stair (class
    and region) when it is "other". Sidewalk points stay sidewalk (on the benchmark they
    were twice as often the floor in front of a face as its foot) and treads are left as
    they are (the profile's levels took more wall feet and door sills than treads).
    Returns the number of points added.
    """
    from scipy.spatial import cKDTree

    from .sparse_stairs import detect_sparse_stairs

    mine = found.tread | found.riser
    cand = ~np.isin(cls, (C.ROAD, C.CURB))
    if wall is not None:
        cand &= ~wall | mine  # as in the sparse stairs' second pass
    fit = detect_sparse_stairs(xyz, cand, riser_min_m=params.stair_riser_min_m, riser_max_m=params.stair_riser_max_m,
                               min_on_profile=params.sparse_stair_min_fit, porch_max_depth_m=params.stair_landing_max_m,
                               avoid=avoid, face_edge_m=params.sparse_stair_face_edge_m)
    new = np.flatnonzero(fit.riser & np.isin(cls, (C.OTHER, C.UNCLASSIFIED)))
    stair_pts = np.flatnonzero(np.isin(cls, (C.TREAD, C.RISER)))  # height-map and sparse stairs
    if len(new) == 0 or len(stair_pts) == 0:
        return 0
    dist, nearest = cKDTree(xyz[stair_pts, :2]).query(xyz[new, :2], distance_upper_bound=reach_m)
    near = np.isfinite(dist)
    new, nearest = new[near], stair_pts[nearest[near]]
    cls[new] = C.RISER
    labels[new] = labels[nearest]
    return len(new)


def _unclaimed_stair_points(xyz, cls, labels, n_regions, min_tilt_deg, min_points=3):
    """Tread and riser points that no stair detector claimed: (N,) bool.

    - Points in no region (``labels < 0``) labelled tread or riser: they took the class
      of their nearest neighbour (the fragments step), beside a stair often a bush's or a
      bin's; every stair found makes its points a region of its own (labels
      ``>= n_regions``), so these are on none.
    - Riser points of a segmentation region (``0 <= labels < n_regions``) whose remaining
      riser points (at least *min_points*) fit a plane tilted less than *min_tilt_deg*
      (Eq. 1): the stairs took the face, and what is left is the floor in front of it that
      the region growing joined at the corner.

    O(N) (per-region moments by bincount).
    """
    from . import geometric, segmentation as seg

    unclaimed = (labels < 0) & np.isin(cls, (C.TREAD, C.RISER))
    sel = (cls == C.RISER) & (labels >= 0) & (labels < n_regions)
    if sel.any():
        lab = np.where(sel, labels, -1)
        _, normal, _, count = seg.region_planes(xyz, lab, n_regions)
        flat_region = (count >= min_points) & (geometric.tilt_deg(normal) < min_tilt_deg)
        unclaimed |= sel & flat_region[np.maximum(lab, 0)]
    return unclaimed


def _add_stairs(cls, labels, found):
    """In place: the treads and risers of *found* (a stair detection) into *cls*, each of its
    stairs a new region in *labels*."""
    cls[found.tread] = C.TREAD
    cls[found.riser] = C.RISER
    on = found.stair >= 0
    labels[on] = labels.max() + 1 + found.stair[on]


def _pseudo_trajectory(road_xy):
    """A straight line along the main axis of the road's points, end to end."""
    centre = road_xy.mean(axis=0)
    _, _, vt = np.linalg.svd(road_xy - centre, full_matrices=False)
    axis = vt[0]
    u = (road_xy - centre) @ axis
    return np.array([centre + u.min() * axis, centre + u.max() * axis])


def _curb_profile_refinement(xyz, labels, ground_pts, road_regions, frame, params, nb, split_radius):
    """Cut the ground at the curb lines: inside is road, outside sidewalk; curb faces apart.

    *frame*: (s, t) of every point in the trajectory's frame.

    Returns new labels, the fixed classes of regions ({region: 'road' | 'curb'}), a
    message for the log and the CurbLines measured.
    """
    from . import curbs
    from .segmentation import connected_components_within, relabel

    s, t = frame
    g = np.flatnonzero(ground_pts)
    lines = curbs.find_curb_lines(s[g], t[g], xyz[g, 2], min_curb_height_m=params.min_curb_height_m)
    if params.curb_face_refinement:
        lines = curbs.refine_faces(lines, s, t, xyz[:, 2])
    left = lines.at(1, s[g])
    right = lines.at(-1, s[g])
    left = np.where(np.isfinite(left), left, np.inf)
    right = np.where(np.isfinite(right), right, np.inf)
    inside = (t[g] < left) & (t[g] > -right)
    level = curbs.road_level(s[g], t[g], xyz[g, 2])
    if level is not None:  # only ground at road level: a car's roof between the curbs is no road
        inside &= xyz[g, 2] < level(s[g]) + params.max_step_height_m
    curb = curbs.curb_points(s, t, xyz[:, 2], lines, band_m=params.curb_band_m)
    labels = labels.copy()
    base = int(labels.max()) + 1
    road_id, curb_left, curb_right = base, base + 1, base + 2
    labels[g[inside]] = road_id
    # ground outside the curbs that the refinement had called road becomes sidewalk parts
    was_road = np.isin(labels[g], road_regions) & ~inside
    if was_road.any():
        tmp = np.full(len(labels), -1, dtype=np.int32)
        tmp[g[was_road]] = 0
        comp = connected_components_within(tmp, nb.index, nb.distance, split_radius)
        labels[g[was_road]] = base + 3 + comp[g[was_road]]
    labels[curb & (t >= 0)] = curb_left
    labels[curb & (t < 0)] = curb_right
    elevated_id = int(labels.max()) + 1
    if level is not None:
        # whatever the refinement left in road parts above road level (a car's roof
        # beside the vehicle that joined the ground) is not road
        in_road = np.isin(labels, list(road_regions) + [road_id])
        high = in_road & (xyz[:, 2] > level(s) + params.max_step_height_m)
        labels[high] = elevated_id
    keep_road = np.isin(labels, list(road_regions) + [road_id])
    keep_cl, keep_cr = labels == curb_left, labels == curb_right
    keep_high = labels == elevated_id
    labels = relabel(labels)
    fixed = {}
    for mask, cls in ((keep_road, "road"), (keep_cl, "curb"), (keep_cr, "curb"), (keep_high, "other")):
        ids = np.unique(labels[mask])
        for rid in ids[ids >= 0]:
            fixed[int(rid)] = cls
    found = {side: float(np.mean(lines.found[side])) for side in (1, -1)}
    heights = {side: float(np.nanmedian(lines.top_z[side] - lines.foot_z[side])) if lines.found[side].any() else None
               for side in (1, -1)}
    msg = (f"curb profiles: left curb measured on {100 * found[1]:.0f} % of the street "
           f"(median {heights[1] if heights[1] is None else round(heights[1], 3)} m), right on "
           f"{100 * found[-1]:.0f} % (median {heights[-1] if heights[-1] is None else round(heights[-1], 3)} m); "
           f"{int(curb.sum())} curb points")
    return labels, fixed, msg, lines


def _region_z_range(xyz, labels, r):
    zmin = np.full(r, np.inf)
    zmax = np.full(r, -np.inf)
    ok = labels >= 0
    np.minimum.at(zmin, labels[ok], xyz[ok, 2])
    np.maximum.at(zmax, labels[ok], xyz[ok, 2])
    return zmax - zmin


def _geometry_only(prelim, pairs):
    """Without topology, a riser-or-curb touching the road is a curb, else a riser."""
    out = prelim.copy()
    road = prelim == "road"
    touches_road = np.zeros(len(prelim), dtype=bool)
    if len(pairs):
        touches_road[pairs[road[pairs[:, 1]], 0]] = True
        touches_road[pairs[road[pairs[:, 0]], 1]] = True
    rc = prelim == "riser_or_curb"
    out[rc & touches_road] = "curb"
    out[rc & ~touches_road] = "riser"
    return out


def _assign_fragments(cls, index, distance, max_distance_m, passes=3):
    """Points in no region (code 0) take the class of their nearest classified neighbour
    closer than *max_distance_m*; the rest become 'other' (METHOD.md section 1)."""
    cls = cls.copy()
    for _ in range(passes):
        todo = np.flatnonzero(cls == 0)
        if len(todo) == 0:
            break
        nbc = cls[index[todo]]
        ok = (nbc != 0) & (distance[todo] < max_distance_m)
        has = ok.any(axis=1)
        first = np.argmax(ok, axis=1)
        cls[todo[has]] = nbc[has, first[has]]
    cls[cls == 0] = C.OTHER
    return cls


def classify_cloud(cloud, trajectory=None, params=None, progress=None):
    """Classify a read :class:`~urban_ground.core.io.PointCloud`; return the ClassificationResult.

    *trajectory*: a CSV path, a :class:`~urban_ground.core.io.Trajectory` or None.
    """
    from ..io import Trajectory, read_trajectory_csv

    if cloud.crs_is_geographic:
        raise InputError(f"Input '{cloud.path}' is in a geographic CRS (degrees); the classifier needs metres: "
                         f"reproject it to a projected CRS (UTM or the national grid) first.")
    traj = None
    if trajectory is not None:
        traj = trajectory if isinstance(trajectory, Trajectory) else read_trajectory_csv(trajectory)
        local = traj.local(cloud.origin)
        lo, hi = cloud.xyz.min(axis=0), cloud.xyz.max(axis=0)
        inside = (local[:, 0] > lo[0] - 50) & (local[:, 0] < hi[0] + 50) & (local[:, 1] > lo[1] - 50) & (local[:, 1] < hi[1] + 50)
        if not inside.any():
            what = f"Trajectory '{trajectory}'" if not isinstance(trajectory, Trajectory) else "The trajectory"
            raise InputError(f"{what} lies outside the cloud '{cloud.path}' (no position within 50 m of its "
                             f"extent): it is probably in another CRS or belongs to another scan; give the "
                             f"trajectory of this scan in the cloud's CRS.")
        # the whole trajectory, not the part near this cloud: stations along it (and the
        # 1 m bins of the curb profiles) are then the same in every tile of a survey
        traj_local = local
    else:
        traj_local = None
    result = classify_points(cloud.xyz, traj_local, params, progress, source=f"Input '{cloud.path}'")
    for msg in result.messages:
        log.info("%s", msg)
    return result


def classify_file(input_path, output_path, trajectory=None, params=None, progress=None, overwrite=True):
    """Read, classify and write a cloud; return the ClassificationResult.

    *trajectory*: a CSV path, a :class:`~urban_ground.core.io.Trajectory` or None.
    """
    from ..io import check_output_path, read_cloud, write_classified

    from ..errors import OutputError

    if not os.fspath(output_path).lower().endswith((".las", ".laz")):  # found now, not after the work
        raise OutputError(f"Output '{output_path}' must end in .las or .laz.")
    check_output_path(output_path, inputs=[input_path], overwrite=overwrite)
    cloud = read_cloud(input_path)
    result = classify_cloud(cloud, trajectory, params, progress)
    write_classified(output_path, cloud, result.classification, result.region, overwrite=overwrite)
    return result
