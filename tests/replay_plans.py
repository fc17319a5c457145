"""Plans on a fixed set of clouds, per planner preset, kept as the reference that
``tests/test_replayed_plans.py`` compares the planner against: a refactoring of the
planner must plan exactly the same grasps.

The clouds are made here, deterministically by seed, from the repository's object models
(the training library and the novel set in their resting poses, seen by one or two
cameras; pairs of objects side by side for the clutter preset): surface samples facing a
camera, with depth noise (as ``conftest.single_view``). Nothing is read from a results run.

    python tests/replay_plans.py --write   # regenerate tests/data/replayed_plans.json

Regenerate only for a change that is meant to change the plans, and say so in its commit.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
REFERENCE = HERE / "data" / "replayed_plans.json"
CAMERAS = (np.array([0.45, 0.0, 0.45]), np.array([-0.25, 0.4, 0.35]),
           np.array([0.05, -0.5, 0.3]))


def _view(model, rpy_deg, camera, seed, offset=(0.0, 0.0)):
    from partgrasp_drake.world.objects import load_object
    from partgrasp_drake.world.transforms import make_pose, rotate_vectors, transform_points

    m = load_object(model)
    R = make_pose((0, 0, 0), rpy=np.radians(rpy_deg))[:3, :3]
    X_WO = make_pose((offset[0], offset[1], -m.lowest_point_z(R)), rpy=np.radians(rpy_deg))
    p, n = m.sample_surface(0.004, seed=seed)
    p_W, n_W = transform_points(X_WO, p), rotate_vectors(X_WO, n)
    vis = np.einsum("ij,ij->i", n_W, camera - p_W) > 0
    rng = np.random.default_rng(seed)
    return p_W[vis] + rng.normal(scale=0.001, size=(int(vis.sum()), 3))


def cases():
    """``(name, preset, cloud, cameras)`` for every reference plan."""
    from partgrasp_drake.world.object_sets import load_objects_file

    novel = load_objects_file(ROOT / "examples" / "novel" / "objects.yaml")
    library = sorted((ROOT / "models" / "objects" / "library").glob("*.sdf"))[::3]
    singles = [(o.name, o.model, o.rest_rpy_deg) for o in novel] + \
        [(p.stem, f"package://partgrasp_drake/objects/library/{p.name}", (0, 0, 0))
         for p in library]
    for i, (name, model, rpy) in enumerate(singles):
        cam = CAMERAS[i % len(CAMERAS)]
        cloud = _view(model, rpy, cam, seed=i)
        yield f"{name}", "rules", cloud, [cam]
        yield f"{name} blind", "rules", cloud, None
        if i % 2 == 0:
            yield f"{name} learned-only", "learned-only", cloud, [cam]
        if i % 3 == 0:
            yield f"{name} clutter-single", "clutter", cloud, [cam]
    for i in range(0, len(novel) - 1, 2):
        a, b = novel[i], novel[i + 1]
        cam = CAMERAS[i % len(CAMERAS)]
        cloud = np.concatenate([_view(a.model, a.rest_rpy_deg, cam, i, (0.0, -0.08)),
                                _view(b.model, b.rest_rpy_deg, cam, i + 1, (0.02, 0.08))])
        yield f"{a.name} + {b.name}", "clutter", cloud, [cam]


def make_planners():
    """The planner of each preset the reference covers (built once)."""
    from partgrasp_drake.plan.config import PlannerConfig, planner_config_from_mapping
    from partgrasp_drake.plan.pipeline import GraspPlanner

    return {"rules": GraspPlanner(None, PlannerConfig.rules()),
            "learned-only": GraspPlanner(None, planner_config_from_mapping(
                {"ranker": None, "fallback": {"methods": []}})),
            "clutter": GraspPlanner(None, PlannerConfig.clutter())}


def plan_record(planner, cloud, cameras) -> dict:
    """What a plan decided: the status code and every accepted grasp, in order."""
    poses = None if cameras is None else [np.block([[np.eye(3), c[:, None]], [0, 0, 0, 1]])
                                          for c in cameras]
    cands, status = planner.plan(cloud, poses)
    return {"code": status.code,
            "grasps": [{"method": k.method, "prototype": int(k.prototype),
                        "X_WG": np.asarray(k.X_WG, float).round(9).tolist(),
                        "width": round(float(k.width), 9)} for k in cands]}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help=f"write {REFERENCE.name}")
    args = ap.parse_args(argv)
    planners = make_planners()
    out = {}
    for name, preset, cloud, cams in cases():
        out[f"{preset}: {name}"] = plan_record(planners[preset], cloud, cams)
    if args.write:
        REFERENCE.parent.mkdir(exist_ok=True)
        REFERENCE.write_text(json.dumps(out, indent=0, sort_keys=True) + "\n")
    planned = sum(r["code"] == "planned" for r in out.values())
    methods = {}
    for r in out.values():
        if r["grasps"]:
            methods[r["grasps"][0]["method"]] = methods.get(r["grasps"][0]["method"], 0) + 1
    print(f"{len(out)} plans, {planned} planned; chosen {methods}")


if __name__ == "__main__":
    sys.exit(main())
