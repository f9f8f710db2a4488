"""Reading and writing point clouds and trajectories (QGIS-free)."""
from .atomic import atomic_output, check_output_path
from .las import (
    DECODE_ERRORS,
    LAS_SUFFIXES,
    OUTPUT_POINT_FORMAT,
    ClassifiedLayout,
    PointCloud,
    header_crs_wkt,
    iter_chunks,
    local_origin,
    not_las_error,
    read_cloud,
    read_header,
    write_classified,
)
from .memory import available_memory_mb, memory_needed_mb
from .trajectory import Trajectory, read_trajectory_csv, write_trajectory_csv

__all__ = ["atomic_output", "check_output_path", "PointCloud", "read_cloud", "read_header",
           "write_classified", "iter_chunks", "OUTPUT_POINT_FORMAT", "LAS_SUFFIXES", "DECODE_ERRORS",
           "ClassifiedLayout", "header_crs_wkt", "local_origin", "not_las_error", "available_memory_mb",
           "memory_needed_mb", "Trajectory", "read_trajectory_csv", "write_trajectory_csv"]
