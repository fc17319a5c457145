"""Hostile clouds through the planner's ports: every one answers with a status, in bounded
time and memory, and what is far from the object changes nothing but the message."""

import time
import tracemalloc

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.perception import PointCloud
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource

from partgrasp_drake.systems.planner import INVALID_INPUT, NO_GRASP, PLANNED

from conftest import single_view

CAN = "package://partgrasp_drake/objects/poc/cylinder_medium.sdf"
RNG = np.random.default_rng(7)


def can():
    return single_view(CAN, spacing=0.003)[0]


def wall_and_floor():
    """A wall 0.45 m behind the object and a floor 0.75 m below the table, both in view."""
    g = np.arange(-0.5, 0.5, 0.004)
    wall = np.array([[-0.45, y, z] for y in g for z in np.arange(0.0, 0.6, 0.004)])
    floor = np.array([[x, y, -0.75] for x in g for y in g])
    return np.vstack([can(), wall, floor])


CLOUDS = {
    "empty": (lambda: np.zeros((0, 3)), {INVALID_INPUT}, "empty"),
    "one_point": (lambda: np.array([[0.0, 0.0, 0.05]]), {NO_GRASP}, "object points"),
    "all_nan": (lambda: np.full((5000, 3), np.nan), {INVALID_INPUT}, "NaN"),
    "inf_mixed": (lambda: np.vstack([can(), np.full((3000, 3), np.inf),
                                     -np.full((3000, 3), np.inf)]), {PLANNED}, ""),
    "two_million": (lambda: np.repeat(can(), 2_000_000 // len(can()) + 1, axis=0)[:2_000_000]
                    + RNG.normal(0, 5e-4, (2_000_000, 3)), {PLANNED}, ""),
    "stray_far_point": (lambda: np.vstack([can(), [[1000.0, 3.0, 0.1]]]), {PLANNED}, ""),
    "stray_near_point": (lambda: np.vstack([can(), [[0.4, -0.4, 0.5]]]), {PLANNED}, ""),
    "wall_and_floor": (wall_and_floor, {PLANNED}, ""),
    "one_km_away": (lambda: can() + [1000.0, 0.0, 0.0], {NO_GRASP}, "outside the workspace"),
    "duplicates": (lambda: np.repeat(can(), 20, axis=0), {PLANNED}, ""),
    "thin_line": (lambda: np.column_stack([np.zeros(400), np.zeros(400),
                                           np.linspace(0.01, 0.2, 400)]),
                  {PLANNED, NO_GRASP}, ""),
}


def _through_ports(planner, points):
    pc = PointCloud(len(points))
    if len(points):
        pc.mutable_xyzs()[:] = np.asarray(points, np.float32).T
    builder = DiagramBuilder()
    src = builder.AddSystem(ConstantValueSource(AbstractValue.Make(pc)))
    system = builder.AddSystem(planner.clone())
    builder.Connect(src.get_output_port(), system.GetInputPort("point_cloud"))
    diagram = builder.Build()
    ctx = system.GetMyContextFromRoot(diagram.CreateDefaultContext())
    return (system.GetOutputPort("status").Eval(ctx),
            system.GetOutputPort("grasp_candidates").Eval(ctx))


@pytest.mark.parametrize("name", list(CLOUDS))
def test_a_hostile_cloud_gets_a_status_in_bounded_time_and_memory(planner, name):
    make, codes, words = CLOUDS[name]
    points = make()
    tracemalloc.start()
    t0 = time.perf_counter()
    status, cands = _through_ports(planner, points)
    seconds = time.perf_counter() - t0
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert status.code in codes and words in status.message, status
    assert (status.code == PLANNED) == bool(cands)
    # A bound on cost, not a benchmark: twice the targets (1 s up to 100k points, 3 s for
    # 2 M), so that a loaded machine does not fail it while a cost that grows with the
    # cloud's extent (seconds and gigabytes before) does.
    limit = 6.0 if len(points) > 100_000 else 3.0
    assert seconds < limit, f"{name}: {seconds:.2f} s"
    assert peak < 1e9, f"{name}: peak {peak / 1e6:.0f} MB"


def test_far_points_change_nothing_but_the_counts(planner):
    base_c, base_s = planner.plan(can())
    for name in ("stray_far_point", "stray_near_point", "inf_mixed", "wall_and_floor"):
        cands, status = planner.plan(CLOUDS[name][0]())
        assert status.code == PLANNED
        np.testing.assert_allclose(cands[0].X_WG, base_c[0].X_WG, atol=1e-9, err_msg=name)


def _flat_pan(rng):
    """A pan's top seen from above: a disc of radius 0.12 m and a 0.23 x 0.028 m handle
    3 mm lower, 0.465 m long in all (like ``objects/novel/frying_pan.sdf``)."""
    disc = rng.uniform(-0.12, 0.12, (6000, 2))
    disc = disc[np.linalg.norm(disc, axis=1) <= 0.12]
    handle = np.column_stack([rng.uniform(0.12, 0.345, 1500), rng.uniform(-0.014, 0.014, 1500)])
    return np.vstack([np.column_stack([disc, np.full(len(disc), 0.045)]),
                      np.column_stack([handle, np.full(len(handle), 0.042)])]) - [0.11, 0, 0]


def test_background_removal_takes_walls_but_not_a_wide_flat_object():
    """A plane wide in both directions is background; one wide in a single direction (a
    pan's top and its long handle: 0.465 x 0.24 m) is the object and is kept whole."""
    from partgrasp_drake.plan.observation import ObservationConfig, observe

    rng = np.random.default_rng(11)
    pan = _flat_pan(rng)
    obs, counts = observe(pan, ObservationConfig(), table_z=0.0)
    assert counts.get("background", 0) == 0
    assert np.ptp(obs.points[:, 0]) > 0.44
    wall = np.column_stack([np.full(20000, -0.5), rng.uniform(-0.5, 0.5, 20000),
                            rng.uniform(0.01, 0.6, 20000)])
    obs, counts = observe(np.vstack([pan, wall]), ObservationConfig(), table_z=0.0)
    assert counts["background"] > 0 and obs.points[:, 0].min() > -0.45
    assert np.ptp(obs.points[:, 0]) > 0.44


def test_a_simulation_fed_a_hostile_cloud_keeps_running(planner):
    """The cloud of every step is junk: the diagram advances and the plan stays a status."""
    from pydrake.systems.analysis import Simulator

    pc = PointCloud(4)
    pc.mutable_xyzs()[:] = np.array([[np.nan, np.inf, -np.inf, 1e30]] * 3, np.float32)
    builder = DiagramBuilder()
    src = builder.AddSystem(ConstantValueSource(AbstractValue.Make(pc)))
    system = builder.AddSystem(planner.clone())
    builder.Connect(src.get_output_port(), system.GetInputPort("point_cloud"))
    sim = Simulator(builder.Build())
    sim.AdvanceTo(0.1)
    status = system.GetOutputPort("status").Eval(system.GetMyContextFromRoot(sim.get_context()))
    assert status.code in (INVALID_INPUT, NO_GRASP)
