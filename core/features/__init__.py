"""Accessibility layers from a classified cloud (docs/method.md section 4), QGIS-free.

:func:`extract_features` turns classified points into one record per real object (curbs,
stairs, steps, sidewalks, ramps, roads, barriers) with measured attributes and the
compliance of a standard profile; :func:`extract_file` reads a classified LAS/LAZ and
writes them to a GeoPackage.

The modules: ``schema`` (the layers and their fields) and ``standards`` (the profiles);
one module per layer (``curbs``, ``stairs``, ``sidewalks``, ``ramps``, ``roads``,
``barriers``) over ``raster``, ``lines`` and ``profile``; ``extract`` (the layers of a
cloud in memory), ``strips`` (of a file of any size, strip by strip), ``files`` (of a
file, and the GeoPackage); ``osm`` (the OpenStreetMap export).
"""
from .extract import FEATURE_STAGES, ExtractResult, extract_cloud, extract_features, to_crs_frame
from .files import extract_cloud_file, extract_file, write_layers
from .schema import CODED_VALUES, LAYERS, layer_fields
from .standards import STANDARD_IDS, load_standard

__all__ = ["LAYERS", "CODED_VALUES", "layer_fields", "STANDARD_IDS", "load_standard", "FEATURE_STAGES",
           "ExtractResult", "extract_features", "to_crs_frame", "extract_cloud", "extract_cloud_file", "extract_file",
           "write_layers"]
