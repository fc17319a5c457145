"""Shared fixtures and helpers. Everything here is headless.

Plain helpers (``single_view``, ``observed``, ``box_cloud``, ``CAMERA``, ``TOP_DOWN``,
``ROOT``) are imported by the tests as ``from conftest import ...`` (tests/ is on the path).
"""

from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
POC_DEMOS = ROOT / "examples" / "poc" / "demos.yaml"
#: The camera of the single-view clouds (``single_view``, ``observed``).
CAMERA = np.array([0.45, 0.0, 0.45])
#: The rotation (roll, pitch, yaw) of a top-down G: z_G = -z_W, x_G = x_W.
TOP_DOWN = [np.pi, 0, 0]


def single_view(uri, X_WO=None, camera=CAMERA, spacing=0.003, noise=0.001, seed=0):
    """Surface samples of a model that face the camera (a convex object's visible side), with
    depth noise, and the model's pose X_WO (default: resting on z = 0 at the origin)."""
    from partgrasp_drake.world.objects import load_object
    from partgrasp_drake.world.transforms import rotate_vectors, transform_points

    m = load_object(uri)
    p, n = m.sample_surface(spacing, seed=seed)
    if X_WO is None:
        X_WO = np.eye(4)
        X_WO[2, 3] = -m.lowest_point_z(np.eye(3))
    p_W, n_W = transform_points(X_WO, p), rotate_vectors(X_WO, n)
    vis = np.einsum("ij,ij->i", n_W, camera - p_W) > 0
    rng = np.random.default_rng(seed)
    return p_W[vis] + rng.normal(scale=noise, size=(vis.sum(), 3)), X_WO


def observed(cloud, views=(CAMERA,), table_z=0.0):
    """The ObservedCloud the planner would make of ``cloud`` (None if too few points)."""
    from partgrasp_drake.plan.observation import observe

    return observe(cloud, table_z=table_z, view_points=np.reshape(views, (-1, 3)))[0]


def box_cloud(center, size, spacing=0.004):
    """Points on the surface of an axis-aligned box."""
    c, s = np.asarray(center, float), np.asarray(size, float)
    g = [np.arange(-v / 2, v / 2 + 1e-9, spacing) for v in s]
    pts = []
    for ax in range(3):
        a, b = [i for i in range(3) if i != ax]
        A, B = np.meshgrid(g[a], g[b], indexing="ij")
        for sign in (-1, 1):
            p = np.zeros((A.size, 3))
            p[:, a], p[:, b], p[:, ax] = A.ravel(), B.ravel(), sign * s[ax] / 2
            pts.append(p)
    return np.vstack(pts) + c


@pytest.fixture(scope="session")
def poc_demos_path():
    return POC_DEMOS


@pytest.fixture(scope="session")
def poc_learner():
    """The proof-of-concept dictionary, learned once per test session (about 2 s)."""
    from partgrasp_drake import PartDictionaryLearner

    return PartDictionaryLearner(random_state=0).fit(POC_DEMOS)


@pytest.fixture(scope="module")
def matcher(poc_learner):
    """A ``PartMatcher`` of the proof-of-concept dictionary, default configuration."""
    from partgrasp_drake.plan.matching import MatchingConfig, PartMatcher
    from partgrasp_drake.plan.templates import prototype_templates

    return PartMatcher(prototype_templates(poc_learner.dictionary_), MatchingConfig())


@pytest.fixture(scope="module")
def planner(poc_learner):
    """The Drake planner system on the proof-of-concept dictionary, told the camera."""
    from partgrasp_drake import PartGraspPlanner
    from partgrasp_drake.systems.planner import PlannerConfig

    return PartGraspPlanner(poc_learner.dictionary_, PlannerConfig(view_points=(tuple(CAMERA),)))


@pytest.fixture
def write_yaml(tmp_path):
    """``write_yaml(data, name)``: ``data`` (a mapping, or raw text) as a YAML file in tmp_path."""
    import yaml

    def write(data, name="file.yaml"):
        path = tmp_path / name
        path.write_text(data if isinstance(data, str) else yaml.safe_dump(data))
        return path

    return write


#: Fields of trial records and results that measure time, not what happened.
TIMINGS = {"planning_ms", "sim_wall_s", "wall_time", "build_time", "ms"}


def without_timings(value):
    """``value`` (a record: nested dicts and lists) without its timing fields (``TIMINGS``
    and any key ending in ``_ms``, the planner's stage times included)."""
    if isinstance(value, dict):
        return {k: without_timings(v) for k, v in value.items()
                if k not in TIMINGS and not k.endswith("_ms")}
    if isinstance(value, list):
        return [without_timings(v) for v in value]
    return value

