"""Parameters of the classifier, with the paper's defaults (Balado et al. 2018, Table 4).

Every parameter has its unit in its name and a documented reason. A configuration file
(JSON or TOML, flat ``name = value`` or grouped by step) overrides the defaults; unknown
names and out-of-range values are refused with a message that names them.
"""
import dataclasses
import json
import math
import os

from ..errors import InputError

__all__ = ["ClassifierParams", "load_params", "PARAM_DOCS"]


@dataclasses.dataclass
class ClassifierParams:
    # --- 3.1.1 normals and planar segmentation ---------------------------------------
    k_normals: int = 50
    """Neighbours for the PCA normal and residual (Table 4: k = 50)."""
    segment_normal_threshold_rad: float = 0.5
    """Max angle between a point's normal and the seed's (Table 4: nth = 0.5 rad)."""
    segment_distance_m: float = 0.2
    """Max distance from the seed's plane (Table 4: d = 0.2 m)."""
    min_region_points: int = 25
    """Regions with fewer points are dropped (Table 4: np = 25)."""
    seed_max_residual: float = 0.05
    """Beyond the paper: points whose PCA residual exceeds this are never seeds (they are
    not planar: foliage, edges). Bounds the work of the seeded collection; 0.05 is far above
    the residual of planar ground (< 0.01 at 1 cm noise)."""
    # --- 3.1.2 split --------------------------------------------------------------------
    split_radius_m: float = 0.1
    """Points closer than this are connected inside a region (Table 4: rds = 0.1 m)."""
    # --- 3.1.3 adjacency and merge ----------------------------------------------------------
    adjacency_max_distance_m: float = 0.3
    """Two regions are adjacent when a point of one has one of its k nearest neighbours in
    the other, closer than this (Alg. 3 uses k nearest; the cap keeps far fragments apart)."""
    merge_normal_threshold_rad: float = 0.2
    """Max angle between two adjacent regions' normals to merge them (Table 4: nth = 0.2 rad)."""
    merge_max_offset_m: float = 0.05
    """Beyond the paper: two adjacent regions merge only if they also meet in one plane
    (median offset at their contact below this). Without it, parallel treads a riser apart
    and the sidewalk below them merge into one region and the treads are lost."""
    # --- 3.1.4 coplanar refinement --------------------------------------------------------
    coplanar_height_step_m: float = 0.25
    """Columns of a tall vertical region lower than this are cut out (Table 4: hs = 0.25 m)."""
    coplanar_pixel_m: float = 0.1
    """Raster pixel along the wall (Table 4: ps = 0.1 m)."""
    coplanar_min_points: int = 100
    """Minimum points of a cut-out region (Table 4: np = 100)."""
    # --- 3.1.5 road-sidewalk refinement -------------------------------------------------------
    k_variance: int = 100
    """Neighbours for the normal variance of the ground (Table 4: k = 100)."""
    variance_threshold: float = 0.0005
    """Points with a larger normal variance break road from sidewalk (Table 4: vth = 0.0005)."""
    trajectory_radius_m: float = 1.5
    """A ground region lies under the trajectory when it has points this close (in xy) to a
    position's footprint (the paper: "the trajectory points are over a region")."""
    # --- 3.2 geometric classification -----------------------------------------------------------
    horizontal_max_tilt_deg: float = 15.0
    """Regions tilted less than this are horizontal (Fig. 6: 0-15 degrees)."""
    vertical_min_tilt_deg: float = 60.0
    """Regions tilted more than this are vertical (Fig. 6: 60-90 degrees)."""
    max_step_height_m: float = 0.25
    """Vertical regions lower than this are risers or curbs, else high vertical elements
    (Sec. 3.2: 25 cm, the maximum height of curbs and risers)."""
    height_stretch_m: float = 0.5
    """Length of the stretches whose heights are averaged (Sec. 3.2, Fig. 7)."""
    passage_width_m: float = 1.2
    """Erosion width: horizontal regions narrower than this are treads (ISO 21542 passage
    width for two persons, Sec. 3.2, Fig. 8)."""
    width_pixel_m: float = 0.1
    """Raster pixel of the width test (Sec. 3.2: 0.1 m)."""
    # --- 3.3 topology ---------------------------------------------------------------------------
    topology: bool = True
    """Verify treads, risers and curbs against the graph library and drop elements not
    connected to the ground (Sec. 3.3). False reproduces the paper's geometry-only ablation."""
    graph_library: str = ""
    """Path of a graph library JSON; empty: the one shipped in core/data."""
    fragment_max_distance_m: float = 0.15
    """A point left in no region takes the class of the nearest region point closer than
    this, else 'other' (METHOD.md section 1)."""
    # --- beyond the paper -----------------------------------------------------------------------
    curb_profiles: bool = True
    """Find curbs and the road edge from height profiles across the trajectory (see
    core/classify/curbs.py): curbs down to 3 cm, lowered and occluded stretches bridged
    along the street. False keeps the paper's variance break alone (Alg. 5)."""
    detect_ramps: bool = True
    """Find ramps between levels (class 68) from the running slope of the sidewalk
    relative to the street's grade (core/classify/ramps.py)."""
    ramp_min_slope: float = 0.035
    """Smallest running slope, relative to the street grade, of a ramp (fraction). METHOD.md
    calls ramps walkable slopes of about 4-12 %; 3.5 % leaves room for normal noise."""
    ramp_max_slope: float = 0.14
    """Largest running slope of a ramp (fraction); steeper walkable ground is not a ramp."""
    ramp_min_rise_m: float = 0.15
    """A ramp joins two levels: it rises at least this much (a curb ramp rises <= the curb)."""
    ramp_max_run_m: float = 15.0
    """Longest run (m) of a ramp. A ramp flight runs at most 9-10 m between landings (ADA
    2010 405.6, ISO 21542); 15 m leaves room for a run measured with its ends. A longer
    sloping run is a street or walk on a grade: without a trajectory, a crossing street
    taken for sidewalk on an Amsterdam tile was a 21 m "ramp" of 1.7 % mean grade."""
    normal_radius_m: float = 0.1
    """With adapt_to_density: normals use only the k nearest within max(this, 2.5 x the local
    point spacing), at least 8 of them, so a normal on a 16 cm riser is not averaged with
    the treads around it (k = 50 spans several steps where the scan is dense)."""
    min_curb_height_m: float = 0.025
    """Smallest height step taken as a curb by the profiles (3 cm curbs are found; the
    paper misses curbs under 5 cm)."""
    curb_band_m: float = 0.06
    """Half-width of the band around a curb line whose points between road and sidewalk
    level are curb (the face and bevel of the stone). Chosen on the street scene of seed 1
    (F1 0.90 there; 0.12 m gave 0.84)."""
    curb_face_refinement: bool = True
    """Move each measured curb line onto its face: the median offset of the points in the
    middle half of the face's height (core/classify/curbs.py refine_faces). The profiles
    place a face to a 5 cm bin, up to 8 cm off, and the curb bands then miss it (benchmark
    curb F1 84.2 -> 88 with it); curbs under 6 cm keep the profile's line."""
    curb_bevel_m: float = 0.025
    """With curb_face_refinement (the line is then on the face), a point more than this
    behind the face and in the upper half of the curb is sidewalk: the curb class is the
    face and the stone's bevel (METHOD.md section 2), about 2 cm deep, plus 5 mm of noise.
    Chosen on the benchmark: 0.02 / 0.025 / 0.03 m moved curb F1 of street 2 from 88.7 to
    90.8 / 91.0 / 90.8 (lowcurb 1: 67.0 / 67.7 / 68.3 from 67.7)."""
    curb_face_column_m: float = 0.015
    """With curb_face_refinement, a point within this distance of a refined face, from the
    road up to the sidewalk level, is curb whatever the segmentation made of it, and a curb
    point further in front of the face and in its lower half is road. The refined line is
    the median of the face's points, and they lie within -0.9 / +0.7 cm of it (5th-95th
    percentile, street 2). The face's lowest centimetres are at road height, where the
    segmentation gives them to the road or to no region (street 2 lost 1 900 curb points
    so). Benchmark curb F1 91.0 -> 94.4 with 0.015 m and curb_face_foot_front_m 0.005
    (0.010 / 0.020 m: 94.3 / 94.3)."""
    curb_face_foot_front_m: float = 0.005
    """In the lowest quarter of a refined face, a point joins the curb only from this
    distance in front of the face line backwards: there the face's points and the road's
    are at the same height, and where the scan's rows reach the face the road's lie 1-2 cm
    in front of it. Chosen on the benchmark: 0.015 (the whole column) / 0.005 / 0 m gave
    curb F1 92.8 / 94.4 / 93.7."""
    curb_face_band_m: float = 0.04
    """Where a curb line was measured, a point keeps the class curb only within this distance
    of the face and between the road and sidewalk levels there; others go to road (below
    half the curb height) or sidewalk (above). The stone's bevel is 2 cm deep and the line
    is placed to about 2 cm. With adapt_to_density the band is at least the local point
    spacing (a sparse scan places the face less precisely). Chosen on the street scene of seed 1 (curb F1 0.83 -> 0.91 in
    a replay of the rule; 0.05 m gave 0.89) and checked on street seed 2 and lowcurb seed 1."""
    walk_fragments: bool = True
    """Join to the sidewalk the horizontal fragments of one walking surface that topology
    rejected as treads (a sparse, far plaza breaks into regions narrower than the passage
    width); see walk_fragment_*."""
    walk_fragment_level_m: float = 0.05
    """Adjacent horizontal regions whose centroids lie this close in height are one
    surface (a riser is at least 8 cm; a 2 % slope over 2 m between centroids is 4 cm)."""
    walk_fragment_min_area_m2: float = 8.0
    """A surface of fragments this large is walkable ground (the largest porch,
    stair_porch_max_area_m2)."""
    walk_fragment_max_height_m: float = 1.2
    """...and at most this high above the road (car roofs stand 1.4 m and more)."""
    walk_fragment_behind_curb: bool = True
    """A rejected fragment touching a curb, at least min_curb_height_m above the road, is
    the sidewalk behind the curb (the part seen between parked cars is narrower than the
    passage width, so the geometric step calls it a tread). Benchmark: sidewalk FN
    23696 -> 22861; the small street of tests/test_audit.py gains a stair whose
    surroundings were other."""
    detect_stairs: bool = True
    """Find stairs in a height map of the ground (core/classify/stairs.py): flat levels one
    riser apart, treads between two risers. Catches the small, sparse steps a vehicle scan
    leaves, whose planar regions are too small for the paper's np = 25."""
    stair_cell_m: float = 0.1
    """Cell of the stair height map: a 0.28 m tread (the shortest common going) spans
    about three, enough to be a level between two risers."""
    stair_level_tolerance_m: float = 0.03
    """Largest height difference between neighbouring cells of one level: above range noise
    and an 8 % slope over a cell (0.8 cm), well below the lowest riser."""
    stair_riser_min_m: float = 0.08
    """Lowest riser detected (m). A detection range, wider than any standard (the audit
    judges compliance); below it a step is a curb or noise."""
    stair_riser_max_m: float = 0.22
    """Highest riser detected (m); above it a step is a wall or a ledge (Sec. 3.2 takes
    25 cm as the highest riser or curb; 22 cm keeps the 25 cm ledges of planters out)."""
    stair_landing_max_m: float = 2.0
    """Deepest level (narrow dimension, m) still taken as a tread or intermediate landing;
    deeper levels are walkable ground."""
    stair_porch_max_area_m2: float = 8.0
    """Largest top level (m^2) a flight leads to that is taken as a porch landing (labelled
    tread, METHOD.md section 2); larger ones are public ground (sidewalk)."""
    stair_min_width_m: float = 0.6
    """Narrowest stair found (m): a tread must be at least this long."""
    stair_open_top_off_levels: bool = True
    """A height-map point taken for the face of a top riser whose upper level was not seen
    must not lie on a level nearby: the first scan line of a terrace behind the top riser
    is floor. Benchmark: riser false points 681 -> 563."""
    stair_wall_face: bool = True
    """A height-map riser point with a point more than a riser above its upper level within
    2 cm in plan is on a wall (the side wall of a recessed flight). Benchmark: riser F1
    90.91 -> 91.56."""
    stair_side_wall_min_linearity: float = 0.8
    """Height-map riser points whose riser neighbours (within 0.1 m in plan) line up along
    the climb of their step, with at least this linearity of their plan spread (0-1), are
    on the side wall of a recessed flight, not on a riser (a riser's face runs across the
    climb). 0: off. Benchmark: riser F1 93.62 -> 93.77 (false 493 -> 458, missed 405 ->
    415), tread 93.34 -> 93.33; 0.6 / 0.9: 93.78 / 93.68."""
    stair_end_min_cells: int = 3
    """The two levels a height-map riser point lies between are the nearest of at least
    this many cells: a one- or two-cell level on a face is a fragment, not a riser's end.
    1: every level. Benchmark: riser F1 91.56 -> 92.49, tread 93.11 -> 93.27."""
    stair_continuation: bool = True
    """The risers of a flight beyond the treads the height map saw (the faces of a far
    L-shaped stair's top steps, the bottom steps of an entrance stair coplanar with the
    facade): a step profile fitted over the height-map stairs and the points around them
    labels the risers within 1 m of a stair found. Benchmark: riser F1 92.66 -> 93.62
    (false 439 -> 493, missed 577 -> 405), tread F1 93.34 both; one more sparse-stair pass
    (well under a second on 1.5 M points)."""
    stair_landing_ground_min_depth_m: float = 1.0
    """A height-map flight that climbs from a landing (a tread level at least this deep, of
    1 m^2 or more, with another tread in the flight) is kept though no riser joins it to
    walkable ground: the flight below the landing can be hidden (an L-shaped stair's lower
    flight behind its parapet). 1 m: the shallowest landing the standards ask for is 1.2 m
    and a partly seen one measures a cell or two less; a tread is at most 0.5 m deep. 0: off."""
    sparse_stairs: bool = True
    """Also find the stairs the height map misses far from the vehicle (10-25 m: a few
    points per tread, one or two per 0.1 m of riser) by fitting a step profile to steep,
    rough ground (core/classify/sparse_stairs.py)."""
    sparse_stair_min_fit: float = 0.7
    """Share of a steep candidate's points that must lie on its fitted step profile to make
    it a stair. The far stairs of the benchmark fit 0.78-0.95; a rough 42 % bank (bushes,
    tests/test_classify_steps.py) fits 0.33-0.51 by chance, as points spread at random fall
    in the profile's bands; a candidate of 0.61 in the plaza scene was no stair."""
    sparse_stair_face_edge_m: float = 0.015
    """Where a sparse stair's riser band (4 cm either side of a riser's plane) meets a
    tread, a point at the tread's level farther than this from the plane is tread, not
    riser: the scan line just behind a nosing or before a riser's foot. Three times the
    range noise of a mobile scanner (about 5 mm). At 20 m a tread is a few scan lines, and
    with the whole band as riser plaza 1 and 2 lost a quarter of a far flight's tread
    points. Benchmark (bench/accuracy.py): tread F1 92.45 -> 93.12 and riser 89.95 -> 90.19
    against the whole band; 0.04 gives the whole band."""
    sparse_stairs_without_walls: bool = True
    """A second pass of the sparse stairs leaves out the points of high vertical elements
    (walls, facades): a stair in a recess between walls otherwise has 3 x 3 windows that
    hold wall points, too rough for a stair. The first pass keeps them: a riser coplanar
    with a wall is in the wall's region (the plaza stairs are found only so)."""
    walk_level_treads: bool = True
    """After the stairs, tread points on a height-map level that is mostly sidewalk (see
    walk_level_tread_share) join the sidewalk: a tread lies between two risers on a level of
    its own, and a pavement strip along a facade that the segmentation joined to a stair's
    first tread is no tread. Benchmark replay on the classes of 8837845: 290 tread points
    changed, none truly tread (street 2: 210 of a facade strip; slope 1: 80), tread F1
    80.4 -> 83.2."""
    walk_level_tread_share: float = 0.5
    """Share of a level's floor points that must be sidewalk for its treads to join it:
    "mostly" (0.5 and 0.8 changed the same points on the benchmark)."""
    stair_riser_tops: bool = True
    """Give the riser the top points of its face that the tread took (core/classify/stair_faces.py):
    a tread point with riser points below it in its scan column, and below its tread's level.
    Benchmark (replayed on the classes of 8837845): tread F1 80.4 -> 83.5, riser 81.8 -> 84.3."""
    stair_corners: bool = True
    """At a nosing or a face's foot, give each tread or riser point to the surface it is
    nearer to, each distance in that surface's own scatter (core/classify/stair_corners.py):
    a face's points scatter millimetres about its plane, a tread's far less about its level."""
    stair_corner_radius_m: float = 0.25
    """Plan radius of the face line and the level fitted around a corner point (m): several
    scan columns on the face (scan lines 7-8 cm apart), under a going (0.28 m) so that the
    next face is out of reach. Benchmark replay: 0.20 / 0.25 / 0.30 m gave 675 / 673 / 696
    riser errors."""
    stair_unclaimed_other: bool = True
    """Tread and riser points on no stair found are other: points in no region, which took
    the class of their nearest neighbour (beside a stair often tread or riser, for a bush,
    a bin or a railing's foot), and what is left of a segmentation region classified riser
    once the stairs took its face, when that is no vertical face (vertical_min_tilt_deg):
    the floor in front of the step, which the region growing joined at the corner. The
    stairs (height map, sparse, continuation) make each of their stairs a region of its
    own. Benchmark (8 scenes): riser F1 93.77 -> 94.37 (FP 458 -> 341, FN 415 -> 441),
    tread 93.33 -> 93.44 (FP 193 -> 183), sidewalk TP +34."""
    stair_riser_top_column_m: float = 0.015
    """Horizontal radius of a scan column on a riser face (m): about 2.5 sigma of the range
    noise, mostly horizontal on a face seen from the street. Benchmark replay: 0.010 / 0.015 /
    0.020 m gave tread F1 83.1 / 83.0 / 82.4 and riser 84.2 / 84.3 / 84.1 (without the level test)."""
    walk_levels: bool = True
    """Join to the sidewalk the unclassified floor points of height-map levels that are
    mostly sidewalk already (core/classify/walkable.py): pavement near a facade or far from
    the vehicle that broke into regions too small for the geometric step. Runs before the
    stairs, so that a far stair has the walkable ground it climbs from."""
    walk_level_reach_cells: int = 3
    """Cells of that height map (stair_cell_m) this many apart are neighbours: bridges the
    gaps between sparse scan lines; a level then follows slopes up to
    stair_level_tolerance_m / (reach x cell) = 10 %, and stops at any curb or riser."""
    walk_level_min_share: float = 0.2
    """Share of a level's floor points that must be sidewalk already for the level to be
    walkable ground (far pavement is mostly unclassified; a car roof or a wall top holds
    no sidewalk)."""
    walk_level_coarse_cell_m: float = 1.0
    """A second pass of the walkable levels on cells this large (0 = none): 15-40 m from
    the vehicle a plaza is single scan lines 1-3 m apart, which no stair_cell_m cell bridges.
    The levels then follow only slopes up to stair_level_tolerance_m / (reach x cell)
    = 1 %, so it joins flat far ground and leaves sloping ground to the fine pass."""
    walk_level_coarse_road_m: float = 2.0
    """The coarse pass leaves the points within this distance of road or curb points: at a
    lowered curb the road's level and the pavement's are one, and unclassified points at
    road level (under cars, in a sparse scan) would join the sidewalk (in a tiled audit of
    a coarse scan a 3.5 m curb stretch was lost so). Far plazas lie well beyond."""
    tree_pits: bool = True
    """Sidewalk points on a tree grate standing proud of the pavement around a trunk become
    other (METHOD.md section 2: tree pits are other; core/classify/tree_pits.py). Trunks
    are thin vertical clusters of other points; the pit is the raised part of the pavement
    around one, against the pavement's plane on a ring 1.2-1.8 m from the trunk (a 1.5 m grate
    reaches 1.06 m from its centre)."""
    tree_pit_min_rise_m: float = 0.005
    """How far above the pavement's plane a tree pit's 0.1 m cells stand (median). A grate
    is set about 1 cm proud; the pavement's cells scatter by +-2-3 mm about its plane
    (range noise 4 mm), so 5 mm parts them."""
    adapt_to_density: bool = True
    """Scale the split radius and raster pixels with the local point spacing where the cloud
    is sparser than they assume (the paper's future work: results fall far from the
    trajectory)."""

    def validate(self):
        """Raise :class:`InputError` naming the first out-of-range parameter."""
        checks = {
            "k_normals": (3 <= self.k_normals <= 500, "3 <= k_normals <= 500"),
            "k_variance": (3 <= self.k_variance <= 1000, "3 <= k_variance <= 1000"),
            "segment_normal_threshold_rad": (0 < self.segment_normal_threshold_rad < math.pi / 2, "0 < segment_normal_threshold_rad < pi/2"),
            "merge_normal_threshold_rad": (0 < self.merge_normal_threshold_rad < math.pi / 2, "0 < merge_normal_threshold_rad < pi/2"),
            "segment_distance_m": (0 < self.segment_distance_m <= 5, "0 < segment_distance_m <= 5"),
            "min_region_points": (1 <= self.min_region_points <= 1_000_000, "1 <= min_region_points <= 1_000_000"),
            "coplanar_min_points": (1 <= self.coplanar_min_points <= 1_000_000, "1 <= coplanar_min_points <= 1_000_000"),
            "split_radius_m": (0 < self.split_radius_m <= 5, "0 < split_radius_m <= 5"),
            "adjacency_max_distance_m": (0 < self.adjacency_max_distance_m <= 5, "0 < adjacency_max_distance_m <= 5"),
            "coplanar_height_step_m": (0 < self.coplanar_height_step_m <= 5, "0 < coplanar_height_step_m <= 5"),
            "coplanar_pixel_m": (0.01 <= self.coplanar_pixel_m <= 2, "0.01 <= coplanar_pixel_m <= 2"),
            "variance_threshold": (0 < self.variance_threshold < 1, "0 < variance_threshold < 1"),
            "seed_max_residual": (0 < self.seed_max_residual <= 1 / 3, "0 < seed_max_residual <= 1/3"),
            "trajectory_radius_m": (0 < self.trajectory_radius_m <= 20, "0 < trajectory_radius_m <= 20"),
            "horizontal_max_tilt_deg": (0 < self.horizontal_max_tilt_deg < self.vertical_min_tilt_deg, "0 < horizontal_max_tilt_deg < vertical_min_tilt_deg"),
            "vertical_min_tilt_deg": (self.horizontal_max_tilt_deg < self.vertical_min_tilt_deg <= 90, "horizontal_max_tilt_deg < vertical_min_tilt_deg <= 90"),
            "max_step_height_m": (0 < self.max_step_height_m <= 2, "0 < max_step_height_m <= 2"),
            "height_stretch_m": (0.05 <= self.height_stretch_m <= 20, "0.05 <= height_stretch_m <= 20"),
            "passage_width_m": (0 < self.passage_width_m <= 20, "0 < passage_width_m <= 20"),
            "width_pixel_m": (0.01 <= self.width_pixel_m <= 2, "0.01 <= width_pixel_m <= 2"),
            "fragment_max_distance_m": (0 <= self.fragment_max_distance_m <= 5, "0 <= fragment_max_distance_m <= 5"),
            "min_curb_height_m": (0.005 <= self.min_curb_height_m <= 0.3, "0.005 <= min_curb_height_m <= 0.3"),
            "curb_band_m": (0.01 <= self.curb_band_m <= 1, "0.01 <= curb_band_m <= 1"),
            "curb_face_band_m": (0.005 <= self.curb_face_band_m <= 1, "0.005 <= curb_face_band_m <= 1"),
            "walk_fragment_level_m": (0.0 < self.walk_fragment_level_m <= 0.5, "0.0 < walk_fragment_level_m <= 0.5"),
            "walk_fragment_min_area_m2": (0.0 <= self.walk_fragment_min_area_m2, "0.0 <= walk_fragment_min_area_m2"),
            "walk_fragment_max_height_m": (0.0 < self.walk_fragment_max_height_m <= 10, "0.0 < walk_fragment_max_height_m <= 10"),
            "normal_radius_m": (0.01 <= self.normal_radius_m <= 5, "0.01 <= normal_radius_m <= 5"),
            "ramp_min_slope": (0 < self.ramp_min_slope < self.ramp_max_slope, "0 < ramp_min_slope < ramp_max_slope"),
            "ramp_max_slope": (self.ramp_min_slope < self.ramp_max_slope <= 1, "ramp_min_slope < ramp_max_slope <= 1"),
            "ramp_min_rise_m": (0 <= self.ramp_min_rise_m <= 10, "0 <= ramp_min_rise_m <= 10"),
            "ramp_max_run_m": (2 <= self.ramp_max_run_m <= 1000, "2 <= ramp_max_run_m <= 1000"),
            "merge_max_offset_m": (0 < self.merge_max_offset_m <= 5, "0 < merge_max_offset_m <= 5"),
            "stair_cell_m": (0.02 <= self.stair_cell_m <= 1, "0.02 <= stair_cell_m <= 1"),
            "stair_level_tolerance_m": (0 < self.stair_level_tolerance_m < self.stair_riser_min_m, "0 < stair_level_tolerance_m < stair_riser_min_m"),
            "stair_riser_min_m": (self.stair_level_tolerance_m < self.stair_riser_min_m < self.stair_riser_max_m, "stair_level_tolerance_m < stair_riser_min_m < stair_riser_max_m"),
            "stair_riser_max_m": (self.stair_riser_min_m < self.stair_riser_max_m <= 1, "stair_riser_min_m < stair_riser_max_m <= 1"),
            "stair_landing_max_m": (0.1 <= self.stair_landing_max_m <= 20, "0.1 <= stair_landing_max_m <= 20"),
            "stair_porch_max_area_m2": (0 <= self.stair_porch_max_area_m2 <= 1000, "0 <= stair_porch_max_area_m2 <= 1000"),
            "stair_min_width_m": (0.1 <= self.stair_min_width_m <= 20, "0.1 <= stair_min_width_m <= 20"),
            "stair_side_wall_min_linearity": (0 <= self.stair_side_wall_min_linearity <= 1,
                                              "0 <= stair_side_wall_min_linearity <= 1"),
            "stair_end_min_cells": (1 <= self.stair_end_min_cells <= 100, "1 <= stair_end_min_cells <= 100"),
            "stair_landing_ground_min_depth_m": (0 <= self.stair_landing_ground_min_depth_m <= self.stair_landing_max_m,
                                                 "0 <= stair_landing_ground_min_depth_m <= stair_landing_max_m"),
            "walk_level_tread_share": (0 < self.walk_level_tread_share <= 1, "0 < walk_level_tread_share <= 1"),
            "stair_riser_top_column_m": (0.001 <= self.stair_riser_top_column_m <= 0.2, "0.001 <= stair_riser_top_column_m <= 0.2"),
            "stair_corner_radius_m": (0.02 <= self.stair_corner_radius_m <= 0.3, "0.02 <= stair_corner_radius_m <= 0.3"),
            "curb_bevel_m": (0 < self.curb_bevel_m <= 0.2, "0 < curb_bevel_m <= 0.2"),
            "curb_face_column_m": (0 < self.curb_face_column_m <= 0.1, "0 < curb_face_column_m <= 0.1"),
            "curb_face_foot_front_m": (0 <= self.curb_face_foot_front_m <= self.curb_face_column_m,
                                       "0 <= curb_face_foot_front_m <= curb_face_column_m"),
            "sparse_stair_min_fit": (0 < self.sparse_stair_min_fit <= 1, "0 < sparse_stair_min_fit <= 1"),
            "sparse_stair_face_edge_m": (0 <= self.sparse_stair_face_edge_m <= 0.2,
                                         "0 <= sparse_stair_face_edge_m <= 0.2"),
            "walk_level_reach_cells": (1 <= self.walk_level_reach_cells <= 10, "1 <= walk_level_reach_cells <= 10"),
            "walk_level_min_share": (0 < self.walk_level_min_share <= 1, "0 < walk_level_min_share <= 1"),
            "walk_level_coarse_cell_m": (0 <= self.walk_level_coarse_cell_m <= 5, "0 <= walk_level_coarse_cell_m <= 5"),
            "walk_level_coarse_road_m": (0 <= self.walk_level_coarse_road_m <= 50, "0 <= walk_level_coarse_road_m <= 50"),
            "tree_pit_min_rise_m": (0 <= self.tree_pit_min_rise_m < 0.05, "0 <= tree_pit_min_rise_m < 0.05"),
        }
        for name, (ok, rule) in checks.items():
            if not ok:
                err = InputError(f"Parameter {name} = {getattr(self, name)} is out of range (it needs {rule}); "
                                 f"see 'python -m urban_ground classify --help-params'.")
                err.param = name
                raise err
        if self.graph_library and not os.path.isfile(self.graph_library):
            raise InputError(f"Graph library '{self.graph_library}' does not exist.")
        return self


def _docs():
    import ast
    import inspect

    src = inspect.getsource(ClassifierParams)
    tree = ast.parse(src)
    docs = {}
    body = tree.body[0].body
    for node, nxt in zip(body, body[1:]):
        if isinstance(node, ast.AnnAssign) and isinstance(nxt, ast.Expr) and isinstance(nxt.value, ast.Constant):
            docs[node.target.id] = " ".join(str(nxt.value.value).split())
    return docs


#: parameter name -> its documentation (unit, default's source, reason)
PARAM_DOCS = _docs()


def load_params(path=None, **overrides):
    """Defaults, then the file at *path* (JSON or TOML), then *overrides*; validated."""
    values = {}
    if path:
        path = os.fspath(path)
        if not os.path.isfile(path):
            raise InputError(f"Config file '{path}' does not exist.")
        try:
            if path.lower().endswith(".toml"):
                import tomllib

                with open(path, "rb") as fh:
                    data = tomllib.load(fh)
            else:
                with open(path, encoding="utf-8") as fh:
                    data = json.load(fh)
        except (ValueError, OSError) as exc:
            raise InputError(f"Config file '{path}' cannot be parsed ({exc}); give JSON or TOML.") from exc
        if not isinstance(data, dict):
            raise InputError(f"Config file '{path}' must hold a table of name = value.")
        for key, val in data.items():  # groups ([segmentation] ...) are flattened
            if isinstance(val, dict):
                values.update(val)
            else:
                values[key] = val
    from_file = set(values)
    values.update({k: v for k, v in overrides.items() if v is not None})
    where = f"Config file '{path}': " if path else ""
    fields = {f.name: f for f in dataclasses.fields(ClassifierParams)}
    unknown = sorted(set(values) - set(fields))
    if unknown:
        import difflib

        hints = [f"{u} (did you mean {close[0]}?)" if (close := difflib.get_close_matches(u, fields, 1)) else u
                 for u in unknown]
        raise InputError(f"{where}unknown parameter(s) {', '.join(hints)}; 'python -m urban_ground classify "
                         f"--help-params' lists the known ones.")
    typed = {}
    for key, val in values.items():
        default = fields[key].default
        try:
            if isinstance(default, bool):
                if not isinstance(val, bool):
                    raise ValueError("expected true or false")
                typed[key] = val
            elif isinstance(default, int):
                if isinstance(val, bool) or float(val) != int(val):
                    raise ValueError("expected a whole number")
                typed[key] = int(val)
            elif isinstance(default, float):
                if isinstance(val, bool) or not math.isfinite(float(val)):
                    raise ValueError("expected a finite number")
                typed[key] = float(val)
            else:
                typed[key] = str(val)
        except (TypeError, ValueError, OverflowError) as exc:
            raise InputError(f"{where if key in from_file else ''}parameter {key} = {val!r} has the wrong "
                             f"type ({exc}).") from exc
    try:
        return ClassifierParams(**typed).validate()
    except InputError as exc:
        name = getattr(exc, "param", None)
        if where and name in from_file and name not in overrides:
            text = str(exc)
            raise InputError(f"{where}{text[0].lower()}{text[1:]}") from None
        raise
