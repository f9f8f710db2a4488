"""urbanground:classify: classify the ground of a street scan."""
import os

from qgis.core import (QgsProcessing, QgsProcessingException, QgsProcessingOutputNumber,
                       QgsProcessingParameterBoolean, QgsProcessingParameterDefinition,
                       QgsProcessingParameterFeatureSource, QgsProcessingParameterFile,
                       QgsProcessingParameterFileDestination, QgsProcessingParameterNumber)

from .base import (UrbanGroundAlgorithm, core_call, progress_callback, read_strip_parameters, strip_parameters,
                   worker_parameter)

__all__ = ["ClassifyAlgorithm"]

# (parameter key, ClassifierParams field, label, type, min, max); defaults come from core
_ADVANCED = (
    ("K_NORMALS", "k_normals", "Neighbours for normals, k (paper: 50)", "int", 3, 500),
    ("SEGMENT_ANGLE", "segment_normal_threshold_rad", "Segmentation normal threshold (rad; paper: 0.5)", "float", 0.01, 1.5),
    ("SEGMENT_DISTANCE", "segment_distance_m", "Segmentation distance to the seed plane (m; paper: 0.2)", "float", 0.01, 5),
    ("MIN_REGION_POINTS", "min_region_points", "Minimum points of a region (paper: 25)", "int", 1, 100000),
    ("SPLIT_RADIUS", "split_radius_m", "Split radius (m; paper: 0.1)", "float", 0.01, 5),
    ("MERGE_ANGLE", "merge_normal_threshold_rad", "Merge normal threshold (rad; paper: 0.2)", "float", 0.01, 1.5),
    ("STEP_HEIGHT", "max_step_height_m", "Maximum height of a curb or riser (m; paper: 0.25)", "float", 0.01, 2),
    ("PASSAGE_WIDTH", "passage_width_m", "Passage width: narrower horizontal regions are treads (m; paper: 1.2)", "float", 0.1, 20),
    ("K_VARIANCE", "k_variance", "Neighbours for the road-sidewalk normal variance (paper: 100)", "int", 3, 1000),
    ("VARIANCE_THRESHOLD", "variance_threshold", "Normal variance threshold (paper: 0.0005)", "float", 1e-7, 0.5),
    ("MIN_CURB_HEIGHT", "min_curb_height_m", "Smallest curb found by height profiles (m)", "float", 0.005, 0.3),
    ("STAIR_RISER_MIN", "stair_riser_min_m", "Lowest riser found in the stair height map (m)", "float", 0.04, 0.5),
    ("STAIR_RISER_MAX", "stair_riser_max_m", "Highest riser found in the stair height map (m)", "float", 0.05, 1),
)
_SWITCHES = (
    ("TOPOLOGY", "topology", "Topological verification against the graph library (off: geometry only, the paper's ablation)"),
    ("CURB_PROFILES", "curb_profiles", "Find curbs from height profiles across the trajectory (beyond the paper)"),
    ("ADAPT_DENSITY", "adapt_to_density", "Adapt radii to the local point density (beyond the paper)"),
    ("DETECT_RAMPS", "detect_ramps", "Find ramps between levels (class 68, beyond the paper)"),
    ("DETECT_STAIRS", "detect_stairs", "Find stairs in a height map of the ground (beyond the paper)"),
    ("TREE_PITS", "tree_pits", "Set tree grates around trunks apart from the sidewalk, as other (beyond the paper)"),
)


class ClassifyAlgorithm(UrbanGroundAlgorithm):
    INPUT = "INPUT"
    TRAJECTORY_CSV = "TRAJECTORY_CSV"
    TRAJECTORY_LAYER = "TRAJECTORY_LAYER"
    CONFIG = "CONFIG"
    STRIP_WIDTH = "STRIP_WIDTH"
    SCHEDULER = "SCHEDULER"
    SEPARATE_PROCESS = "SEPARATE_PROCESS"
    OUTPUT = "OUTPUT"
    REQUIRES = UrbanGroundAlgorithm.REQUIRES + ("scipy",)
    GROUP = ("classification", "Classification")

    def name(self):
        return "classify"

    def displayName(self):  # noqa: N802
        return self.tr("Classify urban ground")

    def shortHelpString(self):  # noqa: N802
        return self.tr(
            "Classifies the ground of a mobile laser scan of a street into road (11), sidewalk (64), "
            "curb (65), stair tread (66), stair riser (67), ramp (68) and other (1), following Balado et "
            "al. 2018 (planar segmentation, split, merge, coplanar and road-sidewalk refinement, a "
            "geometric decision tree and a topological check against a library of adjacency graphs), "
            "with curbs found from height profiles down to 3 cm, stairs from a height map and, far from the "
            "vehicle, from a fitted step profile, ramps from the running slope relative to the street, far "
            "and sparse pavement joined to the sidewalk by its level, tree grates set apart as other, and "
            "radii adapted to the point density.\n\n"
            "Input: a LAS/LAZ file in a projected CRS (metres). Trajectory: the scanner's path, as a CSV "
            "(time,x,y,z; columns by name) or a point/line layer; without one the road is taken as the "
            "largest horizontal surface and the log says so.\n\n"
            "Output: a LAS 1.4 / LAZ file with every input point in input order and every input dimension, "
            "the class in 'classification' and the segmentation in the extra dimension 'region'. Defaults "
            "are the paper's (Table 4); the advanced parameters and a JSON/TOML configuration file override "
            "them.\n\n"
            "Large files: a strip width (advanced, metres; 120 holds about 1.7 M points of a street scan) classifies "
            "the file strip by strip with 5 m of context on each side and stitches the regions across the "
            "borders, so memory is set by the strip, not the file. A Dask scheduler address "
            "(tcp://host:8786) classifies the strips on that cluster; its workers need Urban Ground and must "
            "see the output folder.\n\n"
            "The classification runs in a separate Python process by default (advanced): if a native library "
            "crashes there, the algorithm fails with a message, the partial output is removed and QGIS keeps "
            "running.")

    def initAlgorithm(self, config=None):  # noqa: N802
        from ..core.classify.params import ClassifierParams

        defaults = ClassifierParams()
        self.addParameter(QgsProcessingParameterFile(
            self.INPUT, self.tr("Point cloud (LAS/LAZ)"), fileFilter="LAS/LAZ (*.las *.laz *.LAS *.LAZ)"))
        self.addParameter(QgsProcessingParameterFile(
            self.TRAJECTORY_CSV, self.tr("Trajectory (CSV: time,x,y,z)"), optional=True,
            fileFilter="CSV (*.csv *.txt)"))
        self.addParameter(QgsProcessingParameterFeatureSource(
            self.TRAJECTORY_LAYER, self.tr("Trajectory (point or line layer)"), optional=True,
            types=[QgsProcessing.SourceType.TypeVectorPoint, QgsProcessing.SourceType.TypeVectorLine]))
        for key, field, label in _SWITCHES:
            p = QgsProcessingParameterBoolean(key, self.tr(label), defaultValue=getattr(defaults, field))
            p.setFlags(p.flags() | QgsProcessingParameterDefinition.Flag.FlagAdvanced)
            self.addParameter(p)
        for key, field, label, kind, lo, hi in _ADVANCED:
            num = (QgsProcessingParameterNumber.Type.Integer if kind == "int"
                   else QgsProcessingParameterNumber.Type.Double)
            p = QgsProcessingParameterNumber(key, self.tr(label), type=num, defaultValue=getattr(defaults, field),
                                             minValue=lo, maxValue=hi)
            p.setFlags(p.flags() | QgsProcessingParameterDefinition.Flag.FlagAdvanced)
            self.addParameter(p)
        p = QgsProcessingParameterFile(self.CONFIG, self.tr("Configuration file (JSON/TOML)"), optional=True,
                                       fileFilter="JSON/TOML (*.json *.toml)")
        p.setFlags(p.flags() | QgsProcessingParameterDefinition.Flag.FlagAdvanced)
        self.addParameter(p)
        for p in strip_parameters(self, self.STRIP_WIDTH, self.SCHEDULER):
            self.addParameter(p)
        self.addParameter(worker_parameter(self, self.SEPARATE_PROCESS))
        self.addParameter(QgsProcessingParameterFileDestination(
            self.OUTPUT, self.tr("Classified point cloud"), fileFilter="LAZ (*.laz);;LAS (*.las)"))
        self.addOutput(QgsProcessingOutputNumber("POINT_COUNT", self.tr("Number of points")))

    def processAlgorithm(self, parameters, context, feedback):  # noqa: N802
        from ..core.classify import load_params
        from ..core.classify.params import ClassifierParams

        path = self.parameterAsFile(parameters, self.INPUT, context)
        out = self.parameterAsFileOutput(parameters, self.OUTPUT, context)
        if not os.path.splitext(out)[1]:  # a name typed without extension gets the default one
            out += ".laz"
        defaults = ClassifierParams()
        overrides = {}
        for key, field, _ in _SWITCHES:
            value = self.parameterAsBoolean(parameters, key, context)
            if value != getattr(defaults, field):
                overrides[field] = value
        for key, field, _, kind, _, _ in _ADVANCED:
            value = (self.parameterAsInt if kind == "int" else self.parameterAsDouble)(parameters, key, context)
            if value != getattr(defaults, field):
                overrides[field] = value
        config = self.parameterAsFile(parameters, self.CONFIG, context) or None
        params = core_call(load_params, config, **overrides)

        trajectory = self.parameterAsFile(parameters, self.TRAJECTORY_CSV, context) or None
        source = self.parameterAsSource(parameters, self.TRAJECTORY_LAYER, context)
        if trajectory and source is not None:
            raise QgsProcessingException(self.tr("Give the trajectory as a CSV file or as a layer, not both."))
        if source is not None:
            from .trajectory_layer import trajectory_from_source

            trajectory = core_call(trajectory_from_source, source)
        if trajectory is None:
            feedback.pushWarning(self.tr("No trajectory given: the road is found from the scan alone."))
        strip_m, scheduler = read_strip_parameters(self, parameters, context, self.STRIP_WIDTH, self.SCHEDULER)
        from ..core.stream import classify_scan, default_strip_m

        res = core_call(classify_scan, path, out, trajectory=trajectory, params=params, tile_m=strip_m,
                        scheduler=scheduler, progress=progress_callback(feedback),
                        worker=self.parameterAsBoolean(parameters, self.SEPARATE_PROCESS, context),
                        on_guard=lambda reason: feedback.pushWarning(self.tr(
                            f"{reason}: classifying it in {default_strip_m(path):g} m strips (see the strip width).")))
        for msg in res.messages:
            feedback.pushInfo(msg)
        for stage, sec in res.seconds.items():
            feedback.pushDebugInfo(f"{stage}: {sec:.1f} s")
        how = f" ({res.strips} strips)" if res.strips else ""
        feedback.pushInfo(self.tr(f"Wrote {res.points} classified points{how} to {os.path.abspath(out)}"))
        return {self.OUTPUT: out, "POINT_COUNT": res.points}
