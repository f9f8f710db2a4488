"""Reading and writing point clouds and trajectories (QGIS-free)."""
from .atomic import atomic_output, check_output_path
from .las import PointCloud, read_cloud, read_header, write_classified, iter_chunks, OUTPUT_POINT_FORMAT
from .trajectory import Trajectory, read_trajectory_csv, write_trajectory_csv

__all__ = ["atomic_output", "check_output_path", "PointCloud", "read_cloud", "read_header",
           "write_classified", "iter_chunks", "OUTPUT_POINT_FORMAT", "Trajectory",
           "read_trajectory_csv", "write_trajectory_csv"]
