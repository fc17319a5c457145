"""PartGraspPlanner as a Drake system: ports, caching, bad input."""

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.perception import PointCloud
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource

from partgrasp_drake import PartGraspPlanner
from partgrasp_drake.errors import ConfigError
from partgrasp_drake.systems.planner import (INVALID_INPUT, NO_GRASP, PLANNED, PlannerConfig,
                                             PlannerStatus, planner_config_from_mapping)

from test_matching import CAMERA, single_view


def drake_cloud(points):
    pc = PointCloud(len(points))
    if len(points):
        pc.mutable_xyzs()[:] = np.asarray(points, np.float32).T
    return pc


@pytest.fixture(scope="module")
def planner(poc_learner):
    config = PlannerConfig()
    config.matching.view_points = (tuple(CAMERA),)
    return PartGraspPlanner(poc_learner.dictionary_, config)


def _diagram(planner, cloud):
    builder = DiagramBuilder()
    source = builder.AddSystem(ConstantValueSource(AbstractValue.Make(drake_cloud(cloud))))
    system = builder.AddSystem(planner.clone())
    builder.Connect(source.get_output_port(), system.get_input_port())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    return diagram, system, system.GetMyContextFromRoot(context), source, context


def test_ports_are_those_of_the_docstring(planner):
    doc = PartGraspPlanner.__doc__
    assert ".. pydrake_system::" in doc
    names_in = [planner.get_input_port(i).get_name() for i in range(planner.num_input_ports())]
    names_out = [planner.get_output_port(i).get_name() for i in range(planner.num_output_ports())]
    assert names_in == ["point_cloud"]
    assert names_out == ["X_WG", "grasp_width", "grasp_candidates", "status"]
    for n in names_in + names_out:
        assert f"- {n}" in doc


def test_plans_a_grasp_on_a_cylinder(planner):
    cloud, X_WO = single_view("package://partgrasp_drake/objects/poc/cylinder_medium.sdf")
    _, system, ctx, _, _ = _diagram(planner, cloud)
    status = system.GetOutputPort("status").Eval(ctx)
    cands = system.GetOutputPort("grasp_candidates").Eval(ctx)
    X_WG = system.GetOutputPort("X_WG").Eval(ctx)
    width = system.GetOutputPort("grasp_width").Eval(ctx)[0]
    assert status.code == PLANNED and 1 <= len(cands) <= planner.config.max_candidates
    assert isinstance(X_WG, RigidTransform)
    np.testing.assert_allclose(X_WG.GetAsMatrix4(), cands[0].X_WG)
    assert width == cands[0].width and 0.07 < width <= 0.11
    assert status.planning_ms > 0 and status.n_points > 100
    assert np.linalg.norm(X_WG.translation()[:2] - X_WO[:2, 3]) < 0.015


def test_plans_once_per_cloud(planner, monkeypatch):
    cloud, _ = single_view("package://partgrasp_drake/objects/poc/box.sdf")
    system = planner.clone()
    ctx = system.CreateDefaultContext()
    system.get_input_port().FixValue(ctx, drake_cloud(cloud))
    calls = []
    original = system._generator
    system._generator = lambda p: calls.append(1) or original(p)
    for _ in range(3):
        system.GetOutputPort("X_WG").Eval(ctx)
        system.GetOutputPort("status").Eval(ctx)
        ctx.SetTime(ctx.get_time() + 0.01)  # time passing does not replan
    assert len(calls) == 1
    # A new cloud is a new plan; the same points again are not.
    moved = cloud + [0.02, 0, 0]
    system.get_input_port().FixValue(ctx, drake_cloud(moved))
    X2 = system.GetOutputPort("X_WG").Eval(ctx)
    lo, hi = moved.min(axis=0), moved.max(axis=0)
    assert len(calls) == 2 and np.all((X2.translation()[:2] > lo[:2]) & (X2.translation()[:2] < hi[:2]))
    system.get_input_port().FixValue(ctx, drake_cloud(moved))
    system.GetOutputPort("X_WG").Eval(ctx)
    assert len(calls) == 2


@pytest.mark.parametrize("cloud, code, words", [
    (np.zeros((0, 3)), INVALID_INPUT, "empty"),
    (np.full((300, 3), np.nan), INVALID_INPUT, "NaN"),
    (np.random.default_rng(0).normal(size=(12, 3)) * 0.01 + [0, 0, 0.1], NO_GRASP, "only 12"),
    (np.column_stack([np.random.default_rng(0).uniform(-0.1, 0.1, (3000, 2)), np.zeros(3000)]),
     NO_GRASP, "above the table"),
])
def test_bad_clouds_give_a_status_not_an_exception(planner, cloud, code, words):
    _, system, ctx, _, _ = _diagram(planner, cloud)
    status = system.GetOutputPort("status").Eval(ctx)
    assert status.code == code and words in status.message
    assert system.GetOutputPort("grasp_width").Eval(ctx)[0] == 0.0
    assert system.GetOutputPort("grasp_candidates").Eval(ctx) == []
    np.testing.assert_array_equal(system.GetOutputPort("X_WG").Eval(ctx).GetAsMatrix4(), np.eye(4))


def test_an_exception_while_planning_becomes_a_status(planner):
    system = planner.clone()
    system._generator = lambda p: 1 / 0
    cands, status = system.plan(single_view(
        "package://partgrasp_drake/objects/poc/box.sdf")[0])
    assert cands == [] and status.code == INVALID_INPUT and "planning failed" in status.message


def test_config_from_mapping_names_bad_fields():
    c = planner_config_from_mapping({"method": "antipodal", "max_candidates": 3,
                                     "matching": {"view_points": [[1, 2, 3]], "n_seeds": 8}})
    assert c.method == "antipodal" and c.matching.view_points == ((1.0, 2.0, 3.0),)
    with pytest.raises(ConfigError, match=r"planner.method: expected one of"):
        planner_config_from_mapping({"method": "magic"})
    with pytest.raises(ConfigError, match=r"planner.matching: unknown field\(s\) n_seed"):
        planner_config_from_mapping({"matching": {"n_seed": 3}})
    with pytest.raises(ConfigError, match=r"planner.max_candidates"):
        planner_config_from_mapping({"max_candidates": 0})


def test_status_round_trip():
    s = PlannerStatus(PLANNED, "3 grasps", 100, 12, {"collision_at_grasp": 2}, 31.5)
    assert s.to_dict()["rejections"] == {"collision_at_grasp": 2}
