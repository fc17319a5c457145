"""The planner plans exactly the grasps of the reference (``tests/replay_plans.py``) for
every preset it covers: a change that is not meant to change behaviour must pass this."""

import json

import numpy as np
import pytest

from replay_plans import REFERENCE, cases, make_planners, plan_record

pytestmark = pytest.mark.slow


def test_the_planner_plans_the_reference_grasps_on_every_replayed_cloud():
    reference = json.loads(REFERENCE.read_text())
    planners = make_planners()
    seen, differ = set(), []
    for name, preset, cloud, cams in cases():
        key = f"{preset}: {name}"
        seen.add(key)
        got, want = plan_record(planners[preset], cloud, cams), reference[key]
        same = got["code"] == want["code"] and len(got["grasps"]) == len(want["grasps"]) and all(
            a["method"] == b["method"] and a["prototype"] == b["prototype"]
            and np.allclose(a["X_WG"], b["X_WG"], atol=1e-6)
            and abs(a["width"] - b["width"]) <= 1e-6
            for a, b in zip(got["grasps"], want["grasps"]))
        if not same:
            differ.append(key)
    assert seen == set(reference), "the replayed cases are not those of the reference"
    assert not differ, f"{len(differ)} of {len(seen)} plans differ: {differ[:5]}"
