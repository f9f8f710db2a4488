"""Tests of core/classify/pipeline.py: the trajectory is a hint (issue 28, item 1)."""
import numpy as np

from urban_ground.core import classes as C
from urban_ground.core.classify import ClassifierParams, classify_points
from urban_ground.core.io import read_trajectory_csv


def test_a_static_scanner_position_is_accepted_as_a_hint(small_scene):
    """A static scan (the scanner's position, twice) is no vehicle path: the classifier does
    not refuse it, says it found the road from the scan alone, and still finds road."""
    from urban_ground.core.io import read_cloud

    scene, paths = small_scene
    cloud = read_cloud(paths["scene"])
    traj = read_trajectory_csv(paths["trajectory"]).local(cloud.origin)
    one_spot = np.repeat(traj[len(traj) // 2][None, :], 2, axis=0)
    res = classify_points(cloud.xyz, one_spot, ClassifierParams(topology=False))
    assert any("static scan" in m for m in res.messages), res.messages
    assert (res.classification == C.ROAD).sum() > 0.2 * (scene.truth == C.ROAD).sum()


def test_a_trajectory_with_no_ground_under_it_is_a_hint_not_a_refusal(small_scene):
    """A scanner carried along a sidewalk at hand height has no ground region 1.2 m below it:
    the run goes on from the scan alone and the log says why."""
    from urban_ground.core.io import read_cloud

    scene, paths = small_scene
    cloud = read_cloud(paths["scene"])
    traj = read_trajectory_csv(paths["trajectory"]).local(cloud.origin)
    low = traj.copy()
    low[:, 2] = np.percentile(cloud.xyz[:, 2], 1) + 0.3  # 30 cm above the lowest ground
    res = classify_points(cloud.xyz, low, ClassifierParams(topology=False))
    assert any("did not drive on the road" in m for m in res.messages), res.messages
    assert set(np.unique(res.classification)) >= {C.ROAD, C.SIDEWALK}
