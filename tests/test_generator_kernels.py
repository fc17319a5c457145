"""The geometric generators' compiled loops against the numpy code they replaced
(``plan_reference.py``): the same candidates to the last bit, on random inputs and on
single views of novel objects with handles, rims and bars."""

import numpy as np

import plan_reference as REF
import partgrasp_drake.plan.kernels as K
from partgrasp_drake.plan.generators.antipodal import antipodal_grasps
from partgrasp_drake.plan.generators.edge_pinch import edge_pinch_grasps

from conftest import observed, single_view

OBJECTS = ["novel/stock_pot", "novel/casserole", "novel/kettle", "novel/frying_pan",
           "poc/cylinder_medium"]
CAMERAS = [np.array([0.45, 0.0, 0.45]), np.array([-0.3, 0.4, 0.5])]


def _same(a, b):
    assert len(a) == len(b)
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x.X_WG, y.X_WG)
        assert (x.width, x.score, x.rank_key, x.method) == (y.width, y.score, y.rank_key,
                                                             y.method)


def test_bar_runs_equal_the_reference():
    rng = np.random.default_rng(8)
    found = 0
    for trial in range(30):
        R, C = rng.integers(6, 20), rng.integers(20, 90)
        rows = rng.uniform(0.0, 0.08, (R, C))
        rows[rng.random((R, C)) < rng.uniform(0.1, 0.7)] = -np.inf
        rows[:, :6] = rows[:, -6:] = -np.inf
        if trial % 3 == 0:  # bars across the rows, some with gaps beside them
            rows[:] = -np.inf
            for c in rng.integers(6, C - 12, 3):
                rows[1:-1, c:c + rng.integers(1, 6)] = rng.uniform(0.02, 0.06)
        args = (rows, 4, 5, 0.02, -0.01, 0.018, 0.002, 5, 2, 50)
        a, ga = K.bar_runs(*args)
        b, gb = REF.bar_runs(*args)
        np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(ga, gb)
        found += len(a)
    assert found > 10  # the comparison saw runs, not only empty answers


def test_antipodal_and_edge_pinch_equal_the_reference():
    n_anti = n_edge = 0
    for k, name in enumerate(OBJECTS):
        camera = CAMERAS[k % 2]
        cloud, _ = single_view(f"package://partgrasp_drake/objects/{name}.sdf", camera=camera)
        obs = observed(cloud, views=(camera,))
        a, e = antipodal_grasps(obs), edge_pinch_grasps(obs)
        _same(a, REF.antipodal_grasps(obs))
        _same(e, REF.edge_pinch_grasps(obs))
        n_anti, n_edge = n_anti + len(a), n_edge + len(e)
    assert n_anti > 10 and n_edge > 0  # compared on grasps, not only on empty lists


def test_column_extents_equal_numpy():
    rng = np.random.default_rng(9)
    solid = rng.uniform(-0.1, 0.1, (3000, 3))
    centres = np.vstack([solid[:50], [[5.0, 5.0, 0.0]]])
    top, bottom = K.column_extents(solid, centres, 0.01)
    for c, t, b in zip(centres, top, bottom):
        z = solid[np.sum((solid[:, :2] - c[:2]) ** 2, axis=1) <= 0.01 ** 2, 2]
        assert (t, b) == ((z.max(), z.min()) if len(z) else (-np.inf, np.inf))
