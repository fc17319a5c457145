"""Our 7-joint arm (models/arm/): its kinematics against the iiwa 14 data sheet, its home
pose, and the IK that the reachability stage and the arm's sequencer use."""

import numpy as np
import pytest

from partgrasp_drake.world.transforms import rotation_angle

ARM_URL = "package://partgrasp_drake/arm/iiwa14_style.sdf"
#: KUKA LBR iiwa 14 R820 data sheet: axis ranges and speeds (degrees, degrees/s), reach (m).
RANGES = [170, 120, 170, 120, 170, 120, 175]
SPEEDS = [85, 85, 100, 75, 130, 135, 135]
REACH = 0.820


@pytest.fixture(scope="module")
def arm_plant():
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    from partgrasp_drake.world.models import add_package

    plant = MultibodyPlant(0.0)
    parser = Parser(plant)
    add_package(parser)
    parser.AddModels(url=ARM_URL)
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("iiwa_link_0"))
    plant.Finalize()
    return plant


@pytest.fixture(scope="module")
def kinematics():
    from partgrasp_drake.systems.arm import arm_kinematics_for
    from partgrasp_drake.systems.scene_config import SceneConfig

    return arm_kinematics_for(SceneConfig(robot="arm"))


def _wrist_reach(plant, context, q) -> float:
    """Distance from axis 2 (the shoulder) to axis 6 (the wrist point) at ``q``."""
    plant.SetPositions(context, q)
    p2 = plant.GetFrameByName("iiwa_link_2").CalcPoseInWorld(context).translation()
    p6 = plant.GetFrameByName("iiwa_link_6").CalcPoseInWorld(context).translation()
    return float(np.linalg.norm(p6 - p2))


def test_arm_matches_the_data_sheet(arm_plant):
    plant = arm_plant
    context = plant.CreateDefaultContext()
    assert plant.num_positions() == 7 and plant.num_actuators() == 7
    np.testing.assert_allclose(np.degrees(plant.GetPositionUpperLimits()), RANGES, atol=0.01)
    np.testing.assert_allclose(np.degrees(plant.GetPositionLowerLimits()),
                               -np.array(RANGES), atol=0.01)
    np.testing.assert_allclose(np.degrees(plant.GetVelocityUpperLimits()), SPEEDS, atol=0.01)
    # Stretched straight up: the shoulder 360 mm above the base, the flange 1306 mm.
    plant.SetPositions(context, np.zeros(7))
    z = [plant.GetFrameByName(f"iiwa_link_{k}").CalcPoseInWorld(context).translation()[2]
         for k in (2, 4, 6)]
    np.testing.assert_allclose(z, [0.36, 0.78, 1.18], atol=1e-9)
    flange = plant.GetFrameByName("flange").CalcPoseInWorld(context).translation()
    np.testing.assert_allclose(flange, [0, 0, 1.306], atol=1e-9)
    assert _wrist_reach(plant, context, np.zeros(7)) == pytest.approx(REACH, abs=1e-9)
    # No configuration reaches farther than the published reach.
    rng = np.random.default_rng(0)
    lo, hi = plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits()
    reaches = [_wrist_reach(plant, context, rng.uniform(lo, hi)) for _ in range(300)]
    assert max(reaches) <= REACH + 1e-9
    mass = sum(plant.get_body(b).default_mass() for b in plant.GetBodyIndices(
        plant.GetModelInstanceByName("iiwa14_style")))
    assert mass == pytest.approx(29.9, rel=0.05)  # the data sheet's weight


def test_home_pose_is_free_of_self_collision(kinematics):
    # The IK's own distance query: every non-adjacent pair of links and the table.
    assert kinematics.min_distance(kinematics.home) > kinematics.config.min_distance
    X = kinematics.fk(kinematics.home)
    assert X[2, 3] > 0.4 and X[:3, 2] @ [0, 0, -1] > 0.99  # high above the table, pointing down
    # A folded pose does collide: the check can fail.
    folded = np.radians([0, 115, 0, 118, 0, 115, 0])
    assert kinematics.min_distance(folded) < kinematics.config.min_distance


def test_home_pose_has_no_contact_in_the_scene():
    from partgrasp_drake.systems.scene import build_scene
    from partgrasp_drake.systems.scene_config import SceneConfig

    scene = build_scene(SceneConfig(robot="arm"))
    context = scene.diagram.CreateDefaultContext()
    sg_context = scene.scene_graph.GetMyContextFromRoot(context)
    query = scene.scene_graph.get_query_output_port().Eval(sg_context)
    inspector = query.inspector()
    arm_bodies = {scene.plant.GetBodyFrameIdOrThrow(b)
                  for b in scene.plant.GetBodyIndices(scene.arm)}
    touching = [p for p in query.ComputePointPairPenetration()
                if inspector.GetFrameId(p.id_A) in arm_bodies
                or inspector.GetFrameId(p.id_B) in arm_bodies]
    assert touching == []


def _free_poses(k, rng, scale: float, tries: int):
    """(q, X_WG) of random configurations within ``scale`` of the joint limits, G at least
    5 cm up and the links at least 2 cm apart: poses the IK must solve back."""
    for _ in range(tries):
        q = rng.uniform(k.lower * scale, k.upper * scale)
        X = k.fk(q)
        if X[2, 3] >= 0.05 and k.min_distance(q) >= 0.02:
            yield q, X


def test_ik_agrees_with_forward_kinematics(kinematics):
    """Poses made by forward kinematics of random collision-free configurations are solved
    back to within 1 mm and 1 degree."""
    rng = np.random.default_rng(1)
    k = kinematics
    solved = 0
    for q, X in _free_poses(k, rng, 0.8, 40):
        q_ik = k.solve(X, [k.home, q + rng.normal(scale=0.3, size=7)])
        if q_ik is None:
            continue
        solved += 1
        X_ik = k.fk(q_ik)
        assert np.linalg.norm(X_ik[:3, 3] - X[:3, 3]) <= 1e-3
        assert np.degrees(rotation_angle(X_ik[:3, :3], X[:3, :3])) <= 1.0
        assert np.all(q_ik >= k.lower - 1e-6) and np.all(q_ik <= k.upper + 1e-6)
        assert k.min_distance(q_ik) >= k.config.min_distance - 1e-4
        if solved == 8:
            break
    assert solved >= 8


def test_the_executed_motion_is_solved_to_the_arms_tight_tolerances(kinematics):
    """The sequencer's kinematics (``exact``) tighten a solution from the reach check's
    0.5 mm / 0.5 degrees to ``ArmConfig``'s 0.1 mm / 0.05 degrees."""
    from partgrasp_drake.systems.arm import arm_kinematics_for
    from partgrasp_drake.systems.scene_config import SceneConfig

    config = SceneConfig(robot="arm")
    loose, exact = kinematics, arm_kinematics_for(config, exact=True)
    rng = np.random.default_rng(3)
    worst = {"loose": 0.0, "exact": 0.0}
    solved = 0
    for q, X in _free_poses(exact, rng, 0.7, 30):
        got = {name: k.solve(X, [k.home]) for name, k in (("loose", loose), ("exact", exact))}
        if any(v is None for v in got.values()):
            continue
        solved += 1
        for name, q_ik in got.items():
            X_ik = exact.fk(q_ik)
            worst[name] = max(worst[name],
                              np.degrees(rotation_angle(X_ik[:3, :3], X[:3, :3])))
            if name == "exact":
                assert np.linalg.norm(X_ik[:3, 3] - X[:3, 3]) <= 1e-4 + 1e-7
        if solved == 6:
            break
    assert solved >= 6
    assert worst["exact"] <= config.arm.orientation_tolerance_deg + 1e-6
    assert worst["loose"] > 2 * config.arm.orientation_tolerance_deg  # the check is looser


#: A side grasp (an upright body's, from a validation trial) whose tight grasp solution
#: leaves its pre-grasp or lift beyond the joint step that the loose one keeps within.
_TIGHT_FAILS = [[0.22111868865730228, 0.2932354297968891, 0.9301180076948886,
                 -0.04513286107990688],
                [0.9742459762153455, -0.0232185600475841, -0.22428926924292542,
                 0.002837765248914806],
                [-0.044173559452276336, 0.9557582754970791, -0.29081749511362914, 0.2494942923571473],
                [0.0, 0.0, 0.0, 1.0]]


def test_what_the_planner_reaches_the_sequencer_reaches(kinematics):
    """The planner's stage checks reach without ``exact``; the sequencer solves with it. A
    grasp the first reaches must not leave the arm at home in the second."""
    from partgrasp_drake.systems.arm import arm_kinematics_for
    from partgrasp_drake.systems.scene_config import SceneConfig

    exact = arm_kinematics_for(SceneConfig(robot="arm"), exact=True)
    X = np.array(_TIGHT_FAILS)
    assert kinematics.reach(X, 0.1, 0.15) is not None
    r = exact.reach(X, 0.1, 0.15)
    assert r is not None
    X_ik = exact.fk(r.grasp)
    assert np.linalg.norm(X_ik[:3, 3] - X[:3, 3]) <= 5e-4 + 1e-7


def test_reach_with_lines_solves_the_straight_approach_and_lift(kinematics):
    from partgrasp_drake.reach.ik import WAYPOINT_STEP_DEG, grasp_poses
    from partgrasp_drake.world.transforms import make_pose

    X = make_pose([0.05, 0.0, 0.12], R=np.diag([1.0, -1.0, -1.0]))
    r = kinematics.reach(X, 0.1, 0.15, line_spacing=0.02)
    assert r is not None and kinematics.reach(X, 0.1, 0.15).approach is None
    poses = grasp_poses(X, 0.1, 0.15)
    for path, end, n in ((r.approach, poses["pregrasp"], 6), (r.lift_path, poses["lift"], 9)):
        assert len(path) == n  # the grasp, then a waypoint every 2 cm
        np.testing.assert_array_equal(path[0], r.grasp)
        a, b = X[:3, 3], end[:3, 3]
        for q in path:
            p = kinematics.fk(q)[:3, 3]
            off = (p - a) - np.dot(p - a, b - a) / np.dot(b - a, b - a) * (b - a)
            assert np.linalg.norm(off) <= 1e-3  # on the straight line
        assert np.all(np.abs(np.diff(path, axis=0)) <= np.radians(WAYPOINT_STEP_DEG) + 1e-9)


def test_out_of_reach_has_no_solution(kinematics):
    from partgrasp_drake.world.transforms import make_pose

    k = kinematics
    base = np.array(k.config.base_xyz)
    X = make_pose(base + [0.0, 1.3, 0.3], R=np.diag([1.0, -1.0, -1.0]))  # 1.3 m out
    assert k.solve(X, [k.home]) is None
    assert k.reach(X, 0.1, 0.15) is None
    # Within reach, above the table centre, pointing down: solved, with pre-grasp and lift.
    r = k.reach(make_pose([0.0, 0.0, 0.1], R=np.diag([1.0, -1.0, -1.0])), 0.1, 0.15)
    assert r is not None
    np.testing.assert_allclose(k.fk(r.lift)[:3, 3], [0, 0, 0.25], atol=1e-3)
    np.testing.assert_allclose(k.fk(r.pregrasp)[:3, 3], [0, 0, 0.2], atol=1e-3)


def test_arm_links_near_observed_points_are_found(kinematics):
    k = kinematics
    p_elbow = k.plant.GetFrameByName("iiwa_link_4").CalcPoseInWorld(
        k.plant.CreateDefaultContext()).translation()  # default context: q = 0
    assert k.hits_points(np.zeros(7), p_elbow[None, :])
    assert not k.hits_points(np.zeros(7), np.array([[0.0, 0.0, 0.05]]))
