"""Reliability of ``evaluate-clutter`` and ``demo --clutter`` (issue 27): a one-object
scene runs; an object that cannot fit the area, or that Drake cannot simulate, is refused
before any scene, named, in one line; the demo speaks its own terms; each object's
surface is sampled once per run, not once per draw.

The refusal tests replace the scene settler and the layouts by sentinels that fail when
called: a refusal must come before any scene is drawn. The two simulations (marked) clear
a one-object scene (about 5 s each) and compare the two monitors on one attempt."""

import json

import numpy as np
import pytest

from partgrasp_drake.cli import main
from partgrasp_drake.errors import ConfigError
from partgrasp_drake.sim import clutter_scenes as C
from partgrasp_drake.world.object_sets import load_objects_file
from partgrasp_drake.world.schedule import Phase

from conftest import ROOT

CLUTTER_OBJECTS = ROOT / "examples" / "clutter" / "objects.yaml"
NOVEL_OBJECTS = ROOT / "examples" / "novel" / "objects.yaml"
BOX = "package://partgrasp_drake/objects/poc/box.sdf"
SPICE_JAR = "package://partgrasp_drake/objects/novel/spice_jar.sdf"
TUMBLER = "package://partgrasp_drake/objects/novel/tumbler.sdf"


def _box_sdf(path, size=(0.05, 0.05, 0.1), mass=0.3, inertia=None, name="brick"):
    """A one-link SDF: a box of ``size`` with the given mass and inertia (default: the solid
    box's)."""
    a, b, c = size
    if inertia is None:
        inertia = [mass / 12 * (b * b + c * c), mass / 12 * (a * a + c * c),
                   mass / 12 * (a * a + b * b)]
    ixx, iyy, izz = inertia
    box = f"<geometry><box><size>{a} {b} {c}</size></box></geometry>"
    path.write_text(
        f'<?xml version="1.0"?><sdf version="1.9"><model name="{name}"><link name="body">'
        f"<inertial><mass>{mass}</mass><inertia><ixx>{ixx}</ixx><iyy>{iyy}</iyy>"
        f"<izz>{izz}</izz><ixy>0</ixy><ixz>0</ixz><iyz>0</iyz></inertia></inertial>"
        f'<collision name="c">{box}</collision><visual name="v">{box}</visual>'
        f"</link></model></sdf>")
    return path


@pytest.fixture
def no_scene(monkeypatch):
    """Makes drawing any scene fail the test: refusals must come before the first draw."""
    def drawn(*args, **kwargs):
        raise AssertionError("a scene was drawn before the objects were refused")

    monkeypatch.setattr(C, "Settler", drawn)
    monkeypatch.setattr(C, "packed_poses", drawn)
    monkeypatch.setattr(C, "drop_pose", drawn)


def _clutter(capsys, *argv):
    code = main(["evaluate-clutter", *map(str, argv)])
    out, err = capsys.readouterr()
    return code, out, err


def _one_line(err):
    return len(err.strip().splitlines()) == 1 and "Traceback" not in err


# --- 1. a scene of one object ------------------------------------------------------------------

@pytest.mark.sim
@pytest.mark.parametrize("layout", ["packed", "pile"])
def test_a_one_object_scene_is_cleared(capsys, tmp_path, write_yaml, layout):
    objects = write_yaml({"objects": [{"name": "spice_jar", "model": SPICE_JAR}]})
    out = tmp_path / "r.jsonl"
    code, text, err = _clutter(capsys, "--objects", objects, "--layout", layout, "--scenes", 1,
                               "--objects-per-scene", 1, "--method", "antipodal", "--output",
                               out, "--no-progress")
    assert code == 0, err
    assert "grasp success" in text and "Traceback" not in err
    rows = [json.loads(line) for line in out.read_text().splitlines()]
    assert rows and [r["attempt"] for r in rows] == list(range(len(rows)))
    last = rows[-1]
    assert last["objects_placed"] == 1 and last["scene_objects"] == ["spice_jar"]
    assert last["scene_end"] in ("clear", "two_failures", "no_grasp", "attempt_limit")
    for r in rows:
        assert r["success"] == (r["failure_reason"] is None)
        assert r["object"] in (None, "spice_jar")
        # A verdict from the samples, not a missing log: the judge saw the attempt's phases.
        assert "no samples" not in r["message"] and "never reached" not in r["message"]
    assert last["objects_removed"] == sum(r["success"] for r in rows) <= 1


@pytest.mark.sim
def test_the_trial_monitor_reads_as_the_clutter_monitor():
    """A one-object scene judges from the trial monitor: on a two-object attempt its
    samples, read as clutter samples, equal the clutter monitor's for the first object."""
    from partgrasp_drake.sim.clutter import ClutterWorld
    from partgrasp_drake.sim.clutter_eval import PRESET
    from partgrasp_drake.sim.evaluate import Protocol, make_planner
    from partgrasp_drake.systems.clutter_monitor import (clutter_samples,
                                                         clutter_samples_from_trial)
    from partgrasp_drake.systems.monitor import samples_from_log
    from partgrasp_drake.world.object_sets import EvalObject
    from partgrasp_drake.world.models import resolve_uri

    objs = [EvalObject(n, str(resolve_uri(m))) for n, m in (("spice_jar", SPICE_JAR),
                                                             ("tumbler", TUMBLER))]
    scene = C.ClutterScene(objs, [np.array(X) for X in C.packed_poses(
        [(C.object_model(o.model), np.eye(3)) for o in objs], np.random.default_rng(0))])
    planner = make_planner(None, "antipodal", False, preset=PRESET)
    world = ClutterWorld(scene, planner, Protocol(camera="fixed", pad_friction=0.5))
    world.attempt(scene.X_WO, [False, False], camera_seed=0)
    context = world.simulator.get_context()
    sc = world.scene
    full = clutter_samples(sc.clutter_log.FindLog(context), 2)
    single = clutter_samples_from_trial(samples_from_log(sc.monitor_log.FindLog(context)))
    assert len(full) == len(single) > 100
    assert Phase.HOLD in {s.phase for s in full}  # a grasp was executed to the end
    for a, b in zip(full, single):
        assert a.t == b.t and a.phase == b.phase
        assert np.allclose(a.p_WO[0], b.p_WO[0], atol=1e-12)
        assert np.array_equal(a.touch[0], b.touch[0])
        assert a.gripper_touches_table == b.gripper_touches_table
    assert any(s.touch.any() for s in full)  # the comparison covers contacts


# --- 2. an object that cannot fit the area -----------------------------------------------------

@pytest.mark.parametrize("layout, words", [("packed", "standing at its rest orientation"),
                                           ("pile", "lying on its broadest side")])
def test_an_object_wider_than_the_area_is_refused_before_any_scene(
        capsys, tmp_path, write_yaml, no_scene, layout, words):
    plank = _box_sdf(tmp_path / "plank.sdf", size=(2.0, 0.1, 0.1), mass=5.0, name="plank")
    objects = write_yaml({"objects": [{"name": "box", "model": BOX},
                                      {"name": "plank", "model": str(plank)}]})
    code, _, err = _clutter(capsys, "--objects", objects, "--layout", layout, "--scenes", 1,
                            "--objects-per-scene", 2, "--method", "antipodal")
    assert code == 2 and _one_line(err)
    assert f"{objects}: objects[1] ('plank')" in err and words in err
    assert "0.30 x 0.30 m area" in err and "2.000 x 0.100 x 0.100 m" in err


def test_the_fit_check_keeps_the_clutter_objects_and_refuses_the_frying_pan():
    for layout in C.LAYOUTS:
        C.check_objects(load_objects_file(CLUTTER_OBJECTS), layout, "clutter")
    pan = [o for o in load_objects_file(NOVEL_OBJECTS) if o.name == "frying_pan"]
    for layout in C.LAYOUTS:  # 46.5 cm across: 37 cm at its best yaw
        with pytest.raises(ConfigError, match=r"objects\[0\] \('frying_pan'\).*0\.374 m"):
            C.check_objects(pan, layout, "novel")


def test_the_extent_is_exact_and_holds_the_sampled_surface():
    rng = np.random.default_rng(0)
    U = rng.normal(size=(40, 3))
    U /= np.linalg.norm(U, axis=1, keepdims=True)
    for o in load_objects_file(CLUTTER_OBJECTS)[:8]:
        model = C.object_model(o.model)
        h = C.supports(model, U)
        for u, hu in zip(U, h):  # lowest_point_z of a rotation whose z axis is -u
            x = np.cross(np.eye(3)[np.argmin(np.abs(u))], u)
            x /= np.linalg.norm(x)
            assert abs(hu + model.lowest_point_z(np.array([x, np.cross(-u, x), -u]))) < 1e-12
        p, _ = model.sample_surface()
        assert np.all((p @ U.T).max(axis=0) <= h + 1e-9)
        size = C.extent(model)
        assert np.all(size >= p.max(axis=0) - p.min(axis=0) - 1e-9)


def test_each_surface_is_sampled_once_across_redraws(monkeypatch):
    """Draws that do not fit are drawn again: the model is loaded and its surface sampled
    once, not once per draw (a 2 m object resampled 550k points per draw)."""
    from partgrasp_drake.world import objects as W

    loads, samples = [], []
    load, sample = W.load_object, W.ObjectModel._sample
    monkeypatch.setattr(W, "load_object", lambda *a, **k: loads.append(a) or load(*a, **k))
    monkeypatch.setattr(W.ObjectModel, "_sample",
                        lambda self, *a: samples.append(self.name) or sample(self, *a))
    from partgrasp_drake.sim import clutter_checks

    monkeypatch.setattr(clutter_checks, "_MODELS", {})
    real = C.packed_poses
    calls = []

    def misfit(models, rng, *a, **k):  # the first three draws "do not fit"
        calls.append(1)
        out = real(models, rng, *a, **k)
        return None if len(calls) <= 3 else out

    class Settled:
        def __init__(self, *a, **k):
            pass

        def settle(self, X, active, **k):
            return X, True, 0.1

    monkeypatch.setattr(C, "packed_poses", misfit)
    monkeypatch.setattr(C, "Settler", Settled)
    objs = [o for o in load_objects_file(CLUTTER_OBJECTS) if o.name == "spice_jar"]
    scene, _ = C.draw_scene(objs, "packed", 1, seed=0, scene=0)
    again, _ = C.draw_scene(objs, "packed", 1, seed=0, scene=1)
    assert scene.redraws == 3 and len(calls) == 5
    assert len(loads) == 1 and samples == ["spice_jar"]


def test_a_scene_that_never_settles_names_its_objects_and_why(monkeypatch):
    class Unsettled:
        def __init__(self, *a, **k):
            pass

        def settle(self, X, active, **k):
            return X, False, 2.0

    monkeypatch.setattr(C, "Settler", Unsettled)
    objs = [o for o in load_objects_file(CLUTTER_OBJECTS) if o.name in ("spice_jar", "tumbler")]
    with pytest.raises(ConfigError) as e:
        C.draw_scene(objs, "pile", 2, seed=0, scene=4, max_draws=3)
    text = str(e.value)
    assert "clutter scene 4: no settled pile scene in 3 draws" in text
    assert "3 did not settle in 2 s" in text and "spice_jar" in text and "tumbler" in text


# --- 3. an object Drake cannot simulate --------------------------------------------------------

@pytest.mark.parametrize("mass, inertia, words", [
    (0.0, [0.0, 0.0, 0.0], "link 'body' has mass '0.0' in its <inertial>"),
    (0.0, None, "link 'body' has mass '0.0' in its <inertial>"),  # Drake would use 1 kg
    (0.3, [0.0, 0.0, 0.0], "principal moments"),                 # a point mass
])
@pytest.mark.parametrize("layout", ["packed", "pile"])
def test_an_object_without_mass_is_refused_before_any_scene(
        capsys, tmp_path, write_yaml, no_scene, layout, mass, inertia, words):
    if inertia is None:
        inertia = [1e-4, 1e-4, 1e-4]
    brick = _box_sdf(tmp_path / "brick.sdf", mass=mass, inertia=inertia)
    objects = write_yaml({"objects": [{"name": "box", "model": BOX},
                                      {"name": "brick", "model": str(brick)}]})
    code, _, err = _clutter(capsys, "--objects", objects, "--layout", layout, "--scenes", 1,
                            "--objects-per-scene", 2, "--method", "antipodal")
    assert code == 2 and _one_line(err)
    assert f"{objects}: objects[1] ('brick'): model {brick}" in err and words in err


# --- 4. demo --clutter in its own terms --------------------------------------------------------

def test_the_clutter_demo_says_it_places_five_objects(capsys, tmp_path, write_yaml):
    three = write_yaml({"objects": [{"name": n, "model": BOX} for n in ("a", "b", "c")]})
    out = tmp_path / "demo"
    code = main(["demo", "--clutter", "--objects", str(three), "--output", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and _one_line(err)
    assert "the demo places 5 objects" in err and f"{three} has only 3" in err
    assert "--objects-per-scene" not in err
    assert not out.exists()  # refused before anything was written


def test_the_clutter_demo_refuses_an_object_that_cannot_fit(capsys, tmp_path, write_yaml,
                                                            no_scene):
    plank = _box_sdf(tmp_path / "plank.sdf", size=(2.0, 0.1, 0.1), mass=5.0, name="plank")
    five = write_yaml({"objects": [{"name": n, "model": BOX} for n in "abcd"]
                       + [{"name": "plank", "model": str(plank)}]})
    code = main(["demo", "--clutter", "--objects", str(five), "--output", str(tmp_path / "d")])
    err = capsys.readouterr().err
    assert code == 2 and _one_line(err) and "objects[4] ('plank')" in err
