"""The reachability stage (reach/): its configuration, its place in the pipeline, and what
it keeps and rejects; ``SceneConfig.robot`` and ``arm``."""

from dataclasses import replace

import numpy as np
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
    # Its straight moves are checked as our sequencer executes them; another robot's not.
    arm = SceneConfig(robot="arm")
    arm.arm.waypoint_spacing = 0.03
    assert planner_config_for(arm).reachability.line_spacing == 0.03
    assert ReachabilityConfig().line_spacing is None
    with pytest.raises(ValueError, match="r.line_spacing: expected metres"):
        ReachabilityConfig(line_spacing=0.0).validate("r")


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


def test_a_turn_about_the_closing_line_keeps_the_pads_and_moves_the_approach():
    from partgrasp_drake.reach.stage import turned_about_closing_line
    from partgrasp_drake.world.transforms import make_pose

    X = make_pose((0.1, -0.2, 0.07), rpy=(1.2, -0.3, 0.4))
    T = turned_about_closing_line(X, 60.0)
    assert np.allclose(T[:3, 3], X[:3, 3]) and np.allclose(T[:3, 0], X[:3, 0])
    assert np.degrees(np.arccos(T[:3, 2] @ X[:3, 2])) == pytest.approx(60.0)
    assert T[:3, 2] @ X[:3, 1] == pytest.approx(-np.sin(np.radians(60.0)))  # toward -y of G
    assert np.allclose(turned_about_closing_line(T, -60.0), X)
    with pytest.raises(ConfigError, match=r"^planner\.reachability\.turns_deg: expected "
                                          r"angles in \(0, 180\)"):
        PlannerConfig(reachability=ReachabilityConfig(turns_deg=(30.0, 0.0))).validate()


def _candidate(p, x=0.0):
    from partgrasp_drake.plan.candidates import GraspCandidate

    X = np.eye(4)
    X[0, 3] = x
    return GraspCandidate(X_WG=X, width=0.05, prototype=-1, score=None, rank_key=x,
                          method="antipodal", predicted_success=p)


def test_turns_wait_their_turn_by_predicted_success():
    from types import SimpleNamespace as NS

    from partgrasp_drake.reach.stage import Reachability

    refused = []

    def check(X, width, p_W, p_unseen):  # the filter refuses the turns toward +y of G
        refused.append(X[1, 2] > 0)
        return "collision_at_grasp" if refused[-1] else None

    state = NS(target=NS(obstacles=None, unseen_all=None),
               context=NS(filter=NS(check=check)))
    # The scorer: a turn toward -y of G holds less the more it turns.
    scorer = NS(predict=lambda s, ks: np.array([0.9 - abs(np.arccos(k.X_WG[2, 2])) / 3
                                                 for k in ks]))
    rc = ReachabilityConfig(turns_deg=(30.0, 60.0), yaw_turns_deg=())
    pool = [(_candidate(0.8, 1.0), False), (_candidate(0.6, 2.0), False),
            (_candidate(0.1, 3.0), False)]
    out = Reachability(scorer=scorer)._with_turns(state, rc, _candidate(0.95), pool)
    assert len(refused) == 4 and sum(refused) == 2
    ps = [round(k.predicted_success, 3) for k, _ in out]
    turns = [t for _, t in out]
    # 30 degrees: 0.9 - 0.175 = 0.725 (between 0.8 and 0.6); 60: 0.551 (between 0.6, 0.1)
    assert ps == [0.8, 0.725, 0.6, 0.551, 0.1] and turns == [False, True, False, True, False]
    # Without a scorer the turns come first, right after the grasp they turn.
    plain = Reachability()._with_turns(state, rc, _candidate(0.95), pool)
    assert [t for _, t in plain] == [True, True, False, False, False]
    assert [k.X_WG[0, 3] for k, _ in plain[:2]] == [0.0, 0.0]


def test_yaw_turns_bring_the_hand_from_other_sides_of_the_same_place():
    from types import SimpleNamespace as NS

    from partgrasp_drake.reach.stage import Reachability, turned_about_vertical

    X = np.eye(4)
    X[:3, :3] = [[0, 0, 1], [1, 0, 0], [0, 1, 0]]  # a side grasp: approach +x, closing +y
    X[:3, 3] = [0.1, 0.2, 0.15]
    Y = turned_about_vertical(X, 180.0)
    np.testing.assert_allclose(Y[:3, 3], X[:3, 3])
    np.testing.assert_allclose(Y[:3, 2], [-1, 0, 0], atol=1e-12)  # from the other side
    np.testing.assert_allclose(Y[:3, 0], [0, -1, 0], atol=1e-12)  # the same closing line
    seen = []
    state = NS(target=NS(obstacles=None, unseen_all=None),
               context=NS(filter=NS(check=lambda X, *a: seen.append(X) or None)))
    rc = ReachabilityConfig(turns_deg=(), yaw_turns_deg=(90.0, 180.0))
    k = _candidate(0.9)
    out = Reachability()._with_turns(state, rc, replace(k, X_WG=X), [])
    approaches = sorted(tuple(np.round(t.X_WG[:3, 2], 6)) for t, _ in out)
    assert len(seen) == 3 and approaches == [(-1, 0, 0), (0, -1, 0), (0, 1, 0)]
    with pytest.raises(ValueError, match="r.yaw_turns_deg: expected angles"):
        ReachabilityConfig(yaw_turns_deg=(0.0,)).validate("r")


@pytest.mark.slow
def test_a_grasp_out_of_reach_is_turned_until_the_arm_reaches_it(monkeypatch):
    from types import SimpleNamespace as NS

    from partgrasp_drake.reach.stage import Reachability

    cloud, _ = single_view(BOTTLE)
    first = {}

    class OnlyTurns:
        """Reaches nothing but turns of the first grasp it is asked for."""

        def reach(self, X_WG, pregrasp, lift, seeds=(), line_spacing=None):
            X = first.setdefault("X", np.asarray(X_WG).copy())
            same_pads = (np.allclose(X_WG[:3, 3], X[:3, 3])
                         and abs(abs(X_WG[:3, 0] @ X[:3, 0]) - 1) < 1e-9)
            if same_pads and X_WG[:3, 2] @ X[:3, 2] < 0.99:
                return NS(grasp=np.zeros(7))
            return None

    monkeypatch.setattr(Reachability, "kinematics", lambda self, c: OnlyTurns())
    rc = ReachabilityConfig(cloud_clearance=None)
    planned, status = GraspPlanner(None, PlannerConfig(reachability=rc)).plan(cloud)
    assert status.code == "planned" and len(planned) == 1
    X, got = first["X"], planned[0]
    assert np.allclose(got.X_WG[:3, 3], X[:3, 3])
    angle = np.degrees(np.arccos(np.clip(got.X_WG[:3, 2] @ X[:3, 2], -1, 1)))
    assert min(abs(angle - a) for a in rc.turns_deg) < 1e-6
    assert 0 <= got.predicted_success <= 1 and status.rejections["unreachable"] >= 1

    first.clear()
    rc = ReachabilityConfig(cloud_clearance=None, turns_deg=())
    none, status = GraspPlanner(None, PlannerConfig(reachability=rc)).plan(cloud)
    assert none == [] and status.code == "no_grasp"
