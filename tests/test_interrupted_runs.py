"""Killed part way (SIGKILL) and resumed, a run has every trial exactly once, with the same
results as a run that was never interrupted."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest
import yaml

from partgrasp_drake.sim.results import read_records

from conftest import POC_DEMOS, without_timings

#: Fields that measure time, not what happened.
TIMES = {"planning_ms", "sim_wall_s", "run"}


def _cli(*args):
    return [sys.executable, "-m", "partgrasp_drake.cli", *map(str, args)]


def _kill_after_first_record(cmd, records, timeout=240):
    """Starts ``cmd``, SIGKILLs it once ``records`` holds a complete line; returns the count."""
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    t0 = time.time()
    try:
        while time.time() - t0 < timeout:
            if records.exists() and records.read_bytes().count(b"\n") >= 1:
                break
            if proc.poll() is not None:
                pytest.fail(f"{cmd} ended before it could be killed (exit {proc.returncode})")
            time.sleep(0.05)
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.wait(timeout=30)
    return records.read_bytes().count(b"\n")


def _strip(records, key):
    return sorted((without_timings({k: v for k, v in r.items() if k not in TIMES})
                   for r in records), key=key)


@pytest.mark.sim
def test_evaluate_killed_and_resumed_runs_every_trial_once(poc_learner, tmp_path, write_yaml):
    d = poc_learner.dictionary_.save(tmp_path / "d.npz")
    objects = write_yaml({"objects": [
        {"name": "box", "model": "package://partgrasp_drake/objects/poc/box.sdf"},
        {"name": "can", "model": "package://partgrasp_drake/objects/poc/cylinder_small.sdf"}]},
        "objects.yaml")
    common = ["evaluate", "--dictionary", d, "--objects", objects, "--trials-per-object", 2,
              "--seed", 4]
    whole = tmp_path / "whole.jsonl"
    subprocess.run(_cli(*common, "--output", whole), check=True, capture_output=True)
    cut = tmp_path / "cut.jsonl"
    n = _kill_after_first_record(_cli(*common, "--output", cut), cut)
    assert 1 <= n < 4
    r = subprocess.run(_cli(*common, "--output", cut, "--resume"), capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr
    key = lambda x: (x["object"], x["trial"])  # noqa: E731
    a, b = _strip(read_records(whole), key), _strip(read_records(cut), key)
    assert [key(x) for x in b] == [("box", 0), ("box", 1), ("can", 0), ("can", 1)]
    assert a == b


@pytest.mark.sim
def test_validate_demos_killed_and_resumed_keeps_the_same_grasps(tmp_path):
    demos = yaml.safe_load(POC_DEMOS.read_text())
    demos["grasps"] = demos["grasps"][:3]
    demos["objects"] = {k: v for k, v in demos["objects"].items()
                        if any(g["object"] == k for g in demos["grasps"])}
    src = tmp_path / "demos.yaml"
    src.write_text(yaml.safe_dump(demos))
    whole, cut = tmp_path / "whole.yaml", tmp_path / "cut.yaml"
    subprocess.run(_cli("validate-demos", src, "-o", whole), check=True, capture_output=True)
    records = tmp_path / "cut.yaml.trials.jsonl"
    n = _kill_after_first_record(_cli("validate-demos", src, "-o", cut), records)
    assert 1 <= n < 3 and not cut.exists()  # the kept file is written once, at the end
    r = subprocess.run(_cli("validate-demos", src, "-o", cut, "--resume"), capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr
    key = lambda x: (x["grasp"], x["trial"])  # noqa: E731
    a = _strip(read_records(tmp_path / "whole.yaml.trials.jsonl"), key)
    b = _strip(read_records(records), key)
    assert [key(x) for x in b] == [(0, 0), (1, 0), (2, 0)] and a == b
    assert yaml.safe_load(cut.read_text()) == yaml.safe_load(whole.read_text())
    # A run with other parameters is refused, with one line.
    r = subprocess.run(_cli("validate-demos", src, "-o", cut, "--resume", "--seed", 9),
                       capture_output=True, text=True)
    assert r.returncode == 2 and "other parameters" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1, r.stderr
    json.dumps(a)  # records are plain JSON
