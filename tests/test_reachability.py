"""The reachability stage (reach/): its configuration, its place in the pipeline, and what
it keeps and rejects; ``SceneConfig.robot`` and ``arm``."""

import pytest
from conftest import single_view

from partgrasp_drake.errors import ConfigError
from partgrasp_drake.plan.config import PlannerConfig, planner_config_from_mapping
from partgrasp_drake.plan.pipeline import GraspPlanner, stages_for
from partgrasp_drake.reach.config import ReachabilityConfig
from partgrasp_drake.systems.scene_config import SceneConfig, scene_config_from_yaml

BOTTLE = "package://partgrasp_drake/objects/novel/wine_bottle.sdf"


def _arm_reachability(**changes):
    from partgrasp_drake.systems.arm import reachability_for

    rc = reachability_for(SceneConfig(robot="arm"))
    for k, v in changes.items():
        setattr(rc, k, v)
    return rc


def test_robot_field_defaults_to_the_gantry_and_is_checked():
    assert SceneConfig().robot == "gantry"
    config = scene_config_from_yaml("robot: arm\narm: {base_xyz: [0.1, -0.6, 0.0]}")
    assert config.robot == "arm" and config.arm.base_xyz == [0.1, -0.6, 0.0]
    with pytest.raises(ConfigError, match=r"^scene\.robot: expected one of \['gantry', "
                                          r"'arm'\], got 'crane'$"):
        scene_config_from_yaml("robot: crane")
    with pytest.raises(ConfigError, match=r"scene\.arm\.home_q_deg: expected 7 finite numbers"):
        scene_config_from_yaml("robot: arm\narm: {home_q_deg: [0, 0, 0]}")
    with pytest.raises(ConfigError, match=r"scene\.arm\.move_time"):
        scene_config_from_yaml("arm: {move_time: 0}")


def test_reachability_config_is_checked_and_loads_from_a_mapping():
    with pytest.raises(ConfigError, match=r"^planner\.reachability\.keep: expected >= 1"):
        PlannerConfig(reachability=ReachabilityConfig(keep=0)).validate()
    with pytest.raises(ConfigError, match=r"planner\.reachability\.base_xyz"):
        PlannerConfig(reachability=ReachabilityConfig(base_xyz=(0, 0))).validate()
    c = planner_config_from_mapping({"reachability": {
        "model": "package://partgrasp_drake/arm/iiwa14_style.sdf", "base_xyz": [0, -0.62, 0],
        "base_rpy_deg": [0, 0, 90], "end_effector_frame": "flange",
        "X_EG_xyz": [0, 0, 0.122], "home_q_deg": [0, -5, 0, -95, 0, 90, 0]}})
    assert c.reachability.base_xyz == (0.0, -0.62, 0.0)
    assert PlannerConfig().reachability is None  # off by default


def test_the_stage_runs_just_before_choose_only_when_configured():
    from partgrasp_drake.systems.planner import planner_config_for

    names = [s.name for s in stages_for(PlannerConfig())]
    assert "reachability" not in names
    for config in (PlannerConfig(reachability=ReachabilityConfig()),
                   PlannerConfig.paper(reachability=ReachabilityConfig())):
        names = [s.name for s in stages_for(config)]
        assert names[-2:] == ["reachability", "choose"]
    # Ranked with an arm, the reachability stage gets the whole ranked pool to walk.
    keeps = [[s.keep for s in stages_for(c) if s.name == "rank:predicted"]
             for c in (PlannerConfig(), PlannerConfig(reachability=ReachabilityConfig()))]
    assert keeps == [[PlannerConfig().max_candidates], [None]]
    assert planner_config_for(SceneConfig()).reachability is None
    rc = planner_config_for(SceneConfig(robot="arm")).reachability
    assert rc is not None and rc.end_effector_frame == "flange"
    assert rc.base_xyz == pytest.approx((0.0, -0.62, 0.0))


@pytest.mark.slow
def test_unreachable_grasps_are_rejected_and_counted():
    from partgrasp_drake.reach.ik import ArmKinematics

    cloud, _ = single_view(BOTTLE)
    near = _arm_reachability()
    far = _arm_reachability(base_xyz=(0.0, -2.0, 0.0))  # 2 m away: nothing in reach
    planned, status = GraspPlanner(None, PlannerConfig(reachability=near)).plan(cloud)
    assert status.code == "planned" and planned
    kin = ArmKinematics(near, table_z=0.0)
    best = planned[0]
    assert kin.reach(best.X_WG, 0.10, 0.15) is not None
    assert status.stages[-2].name == "reachability"

    none, status = GraspPlanner(None, PlannerConfig(reachability=far)).plan(cloud)
    assert none == [] and status.code == "no_grasp"
    assert status.rejections["unreachable"] >= 1
    assert "unreachable" in status.message
