"""Tests of core/io/trajectory.py: read_trajectory_csv finds its columns by name, in any order
and with any delimiter, does without z or time, and names what is wrong with a bad file."""
import numpy as np
import pytest

from urban_ground.core import InputError
from urban_ground.core.io import read_trajectory_csv


@pytest.mark.parametrize("text", [
    "time,x,y,z\n0,1,2,3\n1,2,3,4\n2,3,4,5\n",
    "Z;Y;X;GPS_TIME\n3;2;1;0\n5;4;3;2\n4;3;2;1\n",   # other order, other names, semicolons, unsorted
    "# exported by the vehicle\nx\ty\tz\ttime\n1\t2\t3\t0\n2\t3\t4\t1\n3\t4\t5\t2\n",
])
def test_trajectory_columns_by_name(tmp_path, text):
    path = tmp_path / "traj.csv"
    path.write_text(text)
    traj = read_trajectory_csv(path)
    np.testing.assert_allclose(traj.time, [0, 1, 2])
    np.testing.assert_allclose(traj.xyz, [[1, 2, 3], [2, 3, 4], [3, 4, 5]])


def test_trajectory_without_z_or_time(tmp_path):
    path = tmp_path / "traj.csv"
    path.write_text("easting,northing\n10,20\n11,21\n")
    traj = read_trajectory_csv(path)
    assert traj.time is None and np.all(np.isnan(traj.xyz[:, 2]))


@pytest.mark.parametrize("text,match", [
    ("", "is empty"),
    ("time,x,y,z\n", "has no position"),
    ("a,b,c\n1,2,3\n4,5,6\n", "needs columns x and y"),
    ("time,x,y,z\n0,1,2,3\n1,oops,2,3\n", "non-numeric"),
])
def test_bad_trajectories(tmp_path, text, match):
    path = tmp_path / "traj.csv"
    path.write_text(text)
    with pytest.raises(InputError, match=match):
        read_trajectory_csv(path)


def test_one_position_is_a_static_scans_trajectory(tmp_path):
    """A static scanner's trajectory is its one position: read, not refused."""
    path = tmp_path / "traj.csv"
    path.write_text("time,x,y,z\n0,1,2,3\n")
    traj = read_trajectory_csv(path)
    assert len(traj) == 1 and np.allclose(traj.xyz, [[1, 2, 3]])
