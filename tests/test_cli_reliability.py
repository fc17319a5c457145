"""Issue 27: every output path is checked before any work, an output never overwrites an
input, ``--resume`` knows the models' bytes, and the planner names a wrong argument.

No simulation runs here: where a command would start trials, its runner is replaced by
one that fails the test (the check must come first) or that returns made-up records.
"""

import os
import shutil
import time

import pytest
import yaml

from partgrasp_drake.cli import main
from partgrasp_drake.errors import ConfigError
from partgrasp_drake.world.models import models_dir

from conftest import POC_DEMOS

MODEL = "package://partgrasp_drake/objects/poc/box.sdf"


@pytest.fixture
def no_trials(monkeypatch):
    """Any trial that starts fails the test: a bad path must be refused before."""
    def refuse(*args, **kwargs):
        raise AssertionError("work started before the output paths were checked")
    import partgrasp_drake.learn.learning as learning
    import partgrasp_drake.sim.clutter_demo as clutter_demo
    import partgrasp_drake.sim.clutter_eval as clutter_eval
    import partgrasp_drake.sim.evaluate as evaluate
    import partgrasp_drake.sim.trial as trial
    import partgrasp_drake.sim.validate as validate

    for module, name in [(evaluate, "run_tasks"), (validate, "run_tasks"),
                         (clutter_eval, "run_tasks"), (clutter_demo, "run_clutter_demo"),
                         (learning, "learn_dictionary"), (trial, "run_trial")]:
        monkeypatch.setattr(module, name, refuse)


@pytest.fixture
def paths(tmp_path):
    (tmp_path / "adir").mkdir()
    (tmp_path / "afile").write_text("not a folder\n")
    objects = tmp_path / "objects.yaml"
    objects.write_text(yaml.safe_dump({"objects": [{"name": "box", "model": MODEL}]}))
    return tmp_path


def _one_line_error(capsys, command):
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"partgrasp {command}: error: "), err
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    return err


def _in(tmp, flags):
    return [str(tmp / f[1:]) if f.startswith("@") else f for f in flags]


# --- 1. every output path, before any work ------------------------------------------------------

EVALUATE_BAD_OUTPUTS = [
    (["--output", "@afile/r.jsonl"], "is not a directory"),
    (["--output", "@adir", "--resume"], "is a directory"),
    (["--output", "@adir"], "is a directory"),
    (["--summary-json", "@adir"], "is a directory"),
    (["--summary-json", "@afile/s.json"], "is not a directory"),
    (["--output", "@r.jsonl", "--summary-json", "@r.jsonl"], "is the same file as --summary-json"),
    (["--summary-json", "@objects.yaml"], "same file as the input --objects"),
    (["--output", "@objects.yaml"], "same file as the input --objects"),
]


@pytest.mark.parametrize("flags, words", EVALUATE_BAD_OUTPUTS)
def test_evaluate_refuses_a_bad_output_before_any_trial(paths, no_trials, capsys, flags,
                                                        words):
    before = (paths / "objects.yaml").read_bytes()
    t0 = time.perf_counter()
    assert main(["evaluate", "--objects", str(paths / "objects.yaml"), "--planner",
                 "antipodal", "--trials-per-object", "1", *_in(paths, flags)]) == 2
    assert words in _one_line_error(capsys, "evaluate")
    assert time.perf_counter() - t0 < 5.0
    assert (paths / "objects.yaml").read_bytes() == before


@pytest.mark.parametrize("flags, words", EVALUATE_BAD_OUTPUTS)
def test_evaluate_clutter_refuses_a_bad_output_before_any_scene(paths, no_trials, capsys,
                                                                flags, words):
    assert main(["evaluate-clutter", "--objects", str(paths / "objects.yaml"), "--layout",
                 "packed", "--scenes", "1", "--objects-per-scene", "1", "--method",
                 "antipodal", "--no-progress", *_in(paths, flags)]) == 2
    assert words in _one_line_error(capsys, "evaluate-clutter")


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write into a read-only folder")
@pytest.mark.parametrize("flag", ["--output", "--summary-json"])
def test_evaluate_refuses_a_read_only_folder_before_any_trial(paths, no_trials, capsys, flag):
    ro = paths / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        assert main(["evaluate", "--objects", str(paths / "objects.yaml"), "--planner",
                     "antipodal", flag, str(ro / "r.json")]) == 2
        assert "is not writable" in _one_line_error(capsys, "evaluate")
    finally:
        ro.chmod(0o755)


@pytest.mark.parametrize("command", [
    ["evaluate", "--output", "@ro/r.jsonl"], ["evaluate", "--summary-json", "@ro/s.json"],
    ["evaluate-clutter", "--output", "@ro/r.jsonl"],
    ["evaluate-clutter", "--summary-json", "@ro/sub/s.json"],
    ["demo", "--output", "@ro/demo"], ["demo", "--clutter", "--output", "@ro"],
    ["validate-demos", str(POC_DEMOS), "-o", "@ro/kept.yaml"],
    ["simulate", "--object", MODEL, "--grasp", "0 0 0 180 0 0", "--record", "@ro/t.html"],
    ["learn", str(POC_DEMOS), "-o", "@d.npz", "--figures", "@ro/figs"]])
def test_a_folder_the_user_cannot_write_is_refused_before_any_work(paths, no_trials, capsys,
                                                                   monkeypatch, command):
    """As root every folder is writable: the check is shown with ``os.access`` saying no."""
    ro = paths / "ro"
    ro.mkdir()
    access = os.access
    monkeypatch.setattr(os, "access", lambda p, mode, **kw: (
        False if os.path.abspath(p) == str(ro) and mode & os.W_OK else access(p, mode, **kw)))
    extra = {"evaluate": ["--objects", "@objects.yaml", "--planner", "antipodal"],
             "evaluate-clutter": ["--objects", "@objects.yaml", "--layout", "packed",
                                  "--scenes", "1", "--objects-per-scene", "1", "--method",
                                  "antipodal"]}.get(command[0], [])
    assert main(_in(paths, command + extra)) == 2
    assert f"{ro} is not writable" in _one_line_error(capsys, command[0])


@pytest.mark.parametrize("flags, words", [
    (["--output", "@afile"], "is not a directory"),
    (["--output", "@afile/sub"], "is not a directory"),
    (["--output", "@out"], "is a directory"),  # out/trial.json is a folder
    (["--output", "@out", "--dictionary", "@out/dictionary.npz"], "the input --dictionary"),
    (["--clutter", "--output", "@afile"], "is not a directory"),
    (["--clutter", "--output", "@afile/sub"], "is not a directory"),
    (["--clutter", "--output", "@out2"], "is a directory"),  # out2/clutter.json is a folder
])
def test_demo_refuses_a_bad_output_folder_before_any_work(paths, no_trials, capsys, flags,
                                                          words):
    (paths / "out" / "trial.json").mkdir(parents=True)
    (paths / "out2" / "clutter.json").mkdir(parents=True)
    if "--dictionary" in flags:
        shutil.rmtree(paths / "out" / "trial.json")
        (paths / "out" / "dictionary.npz").write_bytes(b"mine")
    assert main(["demo", *_in(paths, flags)]) == 2
    assert words in _one_line_error(capsys, "demo")
    if "--dictionary" in flags:
        assert (paths / "out" / "dictionary.npz").read_bytes() == b"mine"


@pytest.mark.parametrize("where, words", [("afile/t.html", "is not a directory"),
                                          ("adir", "is a directory"),
                                          ("scene.yaml", "the input --config")])
def test_simulate_refuses_a_bad_record_path_before_the_trial(paths, no_trials, capsys, where,
                                                             words):
    from conftest import ROOT

    shutil.copy(ROOT / "examples" / "sim_scene.yaml", paths / "scene.yaml")
    assert main(["simulate", "--object", MODEL, "--grasp", "0 0 0 180 0 0", "--config",
                 str(paths / "scene.yaml"), "--record", str(paths / where)]) == 2
    assert words in _one_line_error(capsys, "simulate")


@pytest.mark.parametrize("where", ["afile", "afile/figs"])
def test_learn_refuses_a_bad_figures_folder_before_learning(paths, no_trials, capsys, where):
    assert main(["learn", str(POC_DEMOS), "-o", str(paths / "d.npz"), "--figures",
                 str(paths / where)]) == 2
    assert "is not a directory" in _one_line_error(capsys, "learn")


def test_validate_demos_refuses_a_bad_records_path_before_any_trial(paths, no_trials, capsys):
    (paths / "kept.yaml.trials.jsonl").mkdir()
    assert main(["validate-demos", str(POC_DEMOS), "-o", str(paths / "kept.yaml"),
                 "--resume"]) == 2
    assert "is a directory" in _one_line_error(capsys, "validate-demos")


def test_the_check_helpers_name_the_problem(paths):
    from partgrasp_drake.sim.results import (ResultsFile, check_output_dir,
                                             check_results_path)

    with pytest.raises(ConfigError, match="afile is not a directory"):
        ResultsFile(paths / "afile" / "r.jsonl", {"seed": 0})  # before: NotADirectoryError
    with pytest.raises(ConfigError, match="is a directory"):
        ResultsFile(paths / "adir", {"seed": 0}, resume=True)  # before: IsADirectoryError
    with pytest.raises(ConfigError, match="is a directory"):
        check_results_path(paths / "adir", resume=True)
    with pytest.raises(ConfigError, match="pass --resume"):
        check_results_path(paths / "afile")
    assert check_results_path(paths / "afile", resume=True) == paths / "afile"
    assert check_results_path(paths / "new" / "deeper" / "r.jsonl") is not None
    with pytest.raises(ConfigError, match="is not a directory"):
        check_output_dir(paths / "afile")
    with pytest.raises(ConfigError, match="afile is not a directory"):
        check_output_dir(paths / "afile" / "sub")
    with pytest.raises(ConfigError, match="is a directory"):
        check_output_dir(paths, files=["adir"])
    assert check_output_dir(paths / "new" / "folder", files=["x.json"]) is not None
    assert not (paths / "new").exists()  # checking writes nothing


# --- 2. an output is never the input ------------------------------------------------------------

@pytest.fixture
def demos(tmp_path):
    src = tmp_path / "D.yaml"
    src.write_text("# my comments\n" + POC_DEMOS.read_text())  # package:// models: relocatable
    return src


@pytest.mark.parametrize("spelling", ["same", "dotted", "symlink", "hardlink"])
def test_validate_demos_refuses_to_overwrite_its_input(demos, no_trials, capsys, spelling):
    before = demos.read_bytes()
    out = {"same": lambda: demos,
           "dotted": lambda: demos.parent / "sub" / ".." / demos.name,
           "symlink": lambda: (demos.parent / "link.yaml").symlink_to(demos) or
           demos.parent / "link.yaml",
           "hardlink": lambda: os.link(demos, demos.parent / "hard.yaml") or
           demos.parent / "hard.yaml"}[spelling]()
    (demos.parent / "sub").mkdir(exist_ok=True)
    assert main(["validate-demos", str(demos), "-o", str(out)]) == 2
    err = _one_line_error(capsys, "validate-demos")
    assert "same file as the input DEMOS" in err
    assert demos.read_bytes() == before
    assert not (demos.parent / (out.name + ".trials.jsonl")).exists()


# --- 3. --resume knows the models' bytes --------------------------------------------------------

@pytest.fixture
def own_model(tmp_path):
    """A copy of a packaged model with a mesh: the SDF and the OBJ it names."""
    src = models_dir() / "objects" / "novel"
    folder = tmp_path / "models"
    folder.mkdir()
    for name in ("wine_bottle.sdf", "wine_bottle__shoulder.obj"):
        shutil.copy(src / name, folder / name)
    objects = tmp_path / "objects.yaml"
    objects.write_text(yaml.safe_dump({"objects": [
        {"name": "bottle", "model": "models/wine_bottle.sdf", "group": "g"}]}))
    return objects, folder / "wine_bottle.sdf", folder / "wine_bottle__shoulder.obj"


@pytest.fixture
def fake_trials(monkeypatch):
    """Trials that finish at once, with made-up outcomes."""
    import partgrasp_drake.sim.evaluate as evaluate
    import partgrasp_drake.sim.validate as validate

    def trials(fn, tasks, workers=1, scheduler=None):
        for i, task in enumerate(tasks):
            if fn is validate.run_validation_trial:
                yield i, {"grasp": task[0], "trial": task[1], "object": task[2],
                          "success": True, "failure_reason": None, "message": "",
                          "lift_height": 0.1}
            else:
                obj, trial = task[0], task[1]
                yield i, {"object": obj.name, "group": obj.group, "trial": trial,
                          "success": True, "failure_reason": None, "planning_ms": 1.0}
    monkeypatch.setattr(evaluate, "run_tasks", trials)
    monkeypatch.setattr(validate, "run_tasks", trials)


def _edit(path, what):
    if what == "sdf":
        path.write_text(path.read_text().replace("<mass>", "<mass>0", 1))
    else:  # the mesh: move its first vertex by 1 mm
        lines = path.read_text().splitlines()
        i = next(i for i, line in enumerate(lines) if line.startswith("v "))
        x, y, z = map(float, lines[i].split()[1:4])
        lines[i] = f"v {x + 0.001} {y} {z}"
        path.write_text("\n".join(lines) + "\n")


@pytest.mark.parametrize("what", ["sdf", "mesh"])
def test_evaluate_resume_refuses_a_run_whose_model_was_edited(own_model, fake_trials, capsys,
                                                              tmp_path, what):
    objects, sdf, mesh = own_model
    cmd = ["evaluate", "--objects", str(objects), "--planner", "antipodal",
           "--trials-per-object", "2", "--output", str(tmp_path / "r.jsonl")]
    assert main(cmd) == 0
    assert main([*cmd, "--resume"]) == 0  # the same models: resumed (nothing left to run)
    capsys.readouterr()
    _edit(sdf if what == "sdf" else mesh, what)
    assert main([*cmd, "--resume"]) == 2
    err = _one_line_error(capsys, "evaluate")
    assert "made with other parameters (models_sha256" in err


def test_validate_demos_resume_refuses_a_run_whose_model_was_edited(own_model, fake_trials,
                                                                    capsys, tmp_path):
    _, sdf, mesh = own_model
    demos = tmp_path / "demos.yaml"
    demos.write_text(yaml.safe_dump({
        "objects": {"bottle": {"model": "models/wine_bottle.sdf"}},
        "grasps": [{"object": "bottle", "type": "parallel",
                    "width": 0.09,
                    "X_OG": {"translation": [0, 0, 0.05], "rpy_deg": [90, 0, -90]}}]}))
    cmd = ["validate-demos", str(demos), "-o", str(tmp_path / "kept.yaml")]
    assert main(cmd) == 0
    capsys.readouterr()
    _edit(mesh, "mesh")
    assert main([*cmd, "--resume"]) == 2
    assert "made with other parameters (models_sha256" in _one_line_error(capsys,
                                                                         "validate-demos")


def test_models_sha256_follows_bytes_not_places(own_model, tmp_path):
    from partgrasp_drake.sim.results import models_sha256
    from partgrasp_drake.world.object_sets import load_objects_file

    objects, sdf, mesh = own_model
    before = models_sha256(load_objects_file(objects))
    assert models_sha256(load_objects_file(objects)) == before  # deterministic
    moved = tmp_path / "elsewhere"
    shutil.copytree(tmp_path, moved, ignore=shutil.ignore_patterns("elsewhere"))
    assert models_sha256(load_objects_file(moved / "objects.yaml")) == before
    assert models_sha256({"bottle": sdf}) == before  # a mapping name -> model
    (mesh.parent / "unrelated.obj").write_text("v 0 0 0\n")  # not named by the model
    assert models_sha256(load_objects_file(objects)) == before
    _edit(mesh, "mesh")
    assert models_sha256(load_objects_file(objects)) != before


# --- 4. the planner names a wrong argument ------------------------------------------------------

def test_the_planner_names_a_wrong_argument():
    from partgrasp_drake import PartGraspPlanner
    from partgrasp_drake.systems.planner import PlannerConfig

    with pytest.raises(TypeError, match=r"config=\.\.\."):
        PartGraspPlanner(PlannerConfig())  # the config where the dictionary goes
    with pytest.raises(TypeError, match="dictionary: expected a PartDictionary, the path of "
                                        "its .npz file or None, got float 3.0"):
        PartGraspPlanner(dictionary=3.0)
    with pytest.raises(TypeError, match="config: expected a PlannerConfig, a mapping of its "
                                        "fields or None, got str"):
        PartGraspPlanner(config="paper")
    with pytest.raises(ConfigError, match="config: unknown field.*table_zz"):
        PartGraspPlanner(config={"table_zz": 0})


def test_the_planner_takes_a_mapping_as_its_config():
    from partgrasp_drake import PartGraspPlanner

    p = PartGraspPlanner(config={"table_z": 0, "method": "antipodal"})
    assert p.config.table_z == 0.0 and p.config.method == "antipodal"
