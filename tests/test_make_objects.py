"""Generated objects (``world.object_families``, ``world.make_objects``, ``cli_objects``):
determinism, disjoint splits, watertight outward meshes within the families' stated
ranges, stable resting orientations, loadable files; one Drake drop test (``sim``)."""

import argparse
import json
import math

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from partgrasp_drake.cli_objects import COMMANDS
from partgrasp_drake.errors import ConfigError
from partgrasp_drake.world.make_objects import (FORMAT_VERSION, canonical_families, generate,
                                                make_objects)
from partgrasp_drake.world.object_families import (FAMILIES, FOOT_R, HANDLES, MASS_RANGE,
                                                   make_object)
from partgrasp_drake.world.object_meshes import (MIN_TIP_DEG, central_inertia, moments,
                                                 rpy_matrix, union_moments)
from partgrasp_drake.world.object_sets import load_objects_file
from partgrasp_drake.world.objects import load_object
from partgrasp_drake.world.transforms import make_pose

EPS = 2e-6  # m: vertices are rounded to micrometres
PER_FAMILY = {"hull": 40, "slab": 12, "bar": 12, "handled": 16, "lidded": 12, "chunk": 16,
              "upright": 24, "stand": 12}


@pytest.fixture(scope="module")
def objects():
    """family -> objects drawn with seeds [7, 0, i] (as object i of seed 7's train split)."""
    return {fam: [make_object(fam, np.random.default_rng([7, 0, i])) for i in range(n)]
            for fam, n in PER_FAMILY.items()}


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    """A set of objects (every family twice) written by make_objects."""
    return make_objects(tmp_path_factory.mktemp("set") / "objs", 2 * len(FAMILIES), 0, "train",
                        show_progress=False)


def _files(root):
    return {p.relative_to(root).as_posix(): p.read_bytes()
            for p in sorted(root.rglob("*")) if p.is_file()}


# --- the set on disk ---------------------------------------------------------------------------

def test_same_parameters_give_the_same_bytes_and_a_second_run_is_a_no_op(tmp_path):
    a = make_objects(tmp_path / "a", 5, 3, "validation", show_progress=False).parent
    b = make_objects(tmp_path / "b", 5, 3, "validation", show_progress=False).parent
    assert _files(a) == _files(b)
    assert "manifest.json" in _files(a) and len(_files(a)) > 5 * 2
    assert json.loads((a / "manifest.json").read_text()) == {
        "format_version": FORMAT_VERSION, "count": 5, "seed": 3, "split": "validation",
        "families": list(FAMILIES)}
    stamps = {p: p.stat().st_mtime_ns for p in a.rglob("*")}
    assert make_objects(a, 5, 3, "validation", show_progress=False) == a / "objects.yaml"
    assert {p: p.stat().st_mtime_ns for p in a.rglob("*")} == stamps
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temporary left


def test_a_larger_set_begins_with_the_smaller_one(tmp_path):
    small = _files(make_objects(tmp_path / "s", 3, 1, "train", show_progress=False).parent)
    large = _files(make_objects(tmp_path / "l", 4, 1, "train", show_progress=False).parent)
    models = {k: v for k, v in small.items() if k.startswith("models/")}
    assert models and all(large[k] == v for k, v in models.items())


def test_refuses_a_folder_it_did_not_make_with_these_parameters(tmp_path, made):
    other = tmp_path / "other"
    other.mkdir()
    (other / "notes.txt").write_text("mine")
    for args in [(other, 10, 0, "train"), (made.parent, 11, 0, "train"),
                 (made.parent, 10, 0, "validation"), (made.parent, 10, 1, "train")]:
        with pytest.raises(ConfigError, match="exists and is not empty") as err:
            make_objects(*args, show_progress=False)
        assert "\n" not in str(err.value)
    with pytest.raises(ConfigError, match="exists and is not empty"):
        make_objects(made.parent, 10, 0, "train", families=["hull"], show_progress=False)
    assert (other / "notes.txt").read_text() == "mine"
    empty = tmp_path / "empty"
    empty.mkdir()
    assert make_objects(empty, 1, 0, "train", show_progress=False).is_file()


@pytest.mark.parametrize("kw, field", [
    (dict(count=0), "count"), (dict(count=2.5), "count"), (dict(seed=-1), "seed"),
    (dict(split="test"), "split"), (dict(families=["hull", "teapot"]), "families"),
    (dict(families=[]), "families")])
def test_bad_parameters_are_one_line_errors(tmp_path, kw, field):
    args = {"count": 2, "seed": 0, "split": "train", **kw}
    with pytest.raises(ConfigError, match=f"^{field}: ") as err:
        make_objects(tmp_path / "x", show_progress=False, **args)
    assert "\n" not in str(err.value)
    assert not (tmp_path / "x").exists()


def test_a_folder_it_cannot_write_is_a_one_line_error(tmp_path):
    (tmp_path / "file").write_text("")
    with pytest.raises(ConfigError, match="cannot write there") as err:
        make_objects(tmp_path / "file" / "objs", 1, 0, "train", show_progress=False)
    assert "\n" not in str(err.value)
    with pytest.raises(ConfigError, match="is not a folder"):
        make_objects(tmp_path / "file", 1, 0, "train", show_progress=False)


def test_families_are_drawn_in_turn_in_a_fixed_order():
    assert canonical_families(["slab", "hull", "slab"]) == ["hull", "slab"]
    names = [generate(i, 0, "train", ["hull", "bar"])[0] for i in range(4)]
    assert names == ["train_00000_hull", "train_00001_bar", "train_00002_hull",
                     "train_00003_bar"]


def test_splits_draw_different_objects_for_the_same_index():
    fams = list(FAMILIES)
    for i in range(len(fams)):
        (na, a), (nb, b) = generate(i, 0, "train", fams), generate(i, 0, "validation", fams)
        assert na != nb and a.family == b.family
        assert a.mass != b.mass
        va, vb = np.vstack([v for v, _ in a.parts]), np.vstack([v for v, _ in b.parts])
        assert va.shape != vb.shape or not np.allclose(va, vb)


def test_objects_file_and_every_model_load(made):
    entries = load_objects_file(made)  # loads every model with load_object
    catalog = json.loads((made.parent / "catalog.json").read_text())
    assert [e.name for e in entries] == list(catalog)
    assert [e.group for e in entries] == list(FAMILIES) * 2
    for e in entries:
        model = load_object(e.model)
        kinds = [s.kind for s in model.shapes]
        assert set(kinds) == {"convex", "sphere"} and 3 <= kinds.count("sphere") <= 6
        info = catalog[e.name]
        assert tuple(info["rest_rpy_deg"]) == pytest.approx(e.rest_rpy_deg, abs=1e-6)
        assert MASS_RANGE[0] <= info["mass"] <= MASS_RANGE[1]
        _check_rest(model, e.rest_rpy_deg)


def test_sdf_mass_and_inertia_are_drakes(made):
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    entries = load_objects_file(made)
    catalog = json.loads((made.parent / "catalog.json").read_text())
    for e in entries[:5]:
        plant = MultibodyPlant(0.0)
        Parser(plant).AddModels(e.model)
        plant.Finalize()
        body = plant.GetBodyByName("body")
        M = body.default_spatial_inertia()
        assert M.get_mass() == pytest.approx(catalog[e.name]["mass"], rel=1e-5)
        assert np.allclose(M.get_com(), 0.0)
        assert M.IsPhysicallyValid()


def test_cli_writes_the_set_and_reports_bad_families(tmp_path, capsys):
    parser = argparse.ArgumentParser(prog="partgrasp")
    sub = parser.add_subparsers(dest="command", required=True)
    for add in COMMANDS:
        add(sub)
    out = tmp_path / "cli"
    args = parser.parse_args(["make-objects", "--count", "2", "--seed", "4", "--split",
                              "validation", "--families", "bar", "slab", "-o", str(out),
                              "--no-progress"])
    assert args.func(args) == 0
    assert capsys.readouterr().out.strip() == str(out / "objects.yaml")
    names = [e.name for e in load_objects_file(out / "objects.yaml")]
    assert names == ["validation_00000_slab", "validation_00001_bar"]
    bad = parser.parse_args(["make-objects", "--count", "2", "--split", "train",
                             "--families", "teapot", "-o", str(tmp_path / "bad")])
    with pytest.raises(ConfigError, match="families"):
        bad.func(bad)


# --- the families ---------------------------------------------------------------------------

def _watertight(t) -> bool:
    edges = [tuple(e) for e in np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])]
    directed = set(edges)
    return len(directed) == len(edges) and all((b, a) in directed for a, b in directed)


def test_every_part_is_a_watertight_convex_mesh_with_outward_normals(objects):
    for fam, objs in objects.items():
        for o in objs:
            for v, t in o.parts:
                assert _watertight(t), fam
                vol, _, _ = moments(v, t)
                assert vol > 0, fam
                n = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]])
                n /= np.linalg.norm(n, axis=1, keepdims=True)
                assert (np.einsum("fj,vfj->vf", n, v[:, None] - v[t[:, 0]][None]) < 2e-6).all()


def test_mass_properties_are_those_of_the_union_about_its_centre_of_mass(objects):
    masses = []
    for objs in objects.values():
        for o in objs:
            masses.append(o.mass)
            vol, m1, _ = union_moments(o.parts)
            assert vol == pytest.approx(o.volume) and np.abs(m1 / vol).max() < 2e-6
            ev = np.linalg.eigvalsh(o.inertia)
            assert ev.min() > 0 and ev[2] <= ev[0] + ev[1] + 1e-12
    assert min(masses) >= MASS_RANGE[0] and max(masses) <= MASS_RANGE[1]
    assert np.median(masses) == pytest.approx(math.sqrt(MASS_RANGE[0] * MASS_RANGE[1]), rel=0.6)


def test_union_volume_counts_overlaps_once():
    from partgrasp_drake.world.object_meshes import box_points, hull_mesh

    a, b = hull_mesh(box_points((0.02, 0.02, 0.02))), hull_mesh(box_points((0.02, 0.02, 0.02),
                                                                           (0.01, 0, 0)))
    vol, m1, m2 = union_moments([a, b])
    assert vol == pytest.approx(0.03 * 0.02 * 0.02) and m1[0] / vol == pytest.approx(0.005)
    com, inertia = central_inertia(vol, m1, m2, 2.0)   # = a solid 3 x 2 x 2 cm box of 2 kg
    expected = 2.0 / 12 * np.diag([0.02**2 + 0.02**2, 0.03**2 + 0.02**2, 0.03**2 + 0.02**2])
    assert np.allclose(inertia, expected, atol=1e-12)


def _in(x, lo, hi):
    return lo - EPS <= x <= hi + EPS


def test_families_stay_within_their_stated_sizes(objects):
    for o in objects["hull"]:  # size: at rest, x the long horizontal axis, y the narrowest
        assert o.size[0] >= o.size[1] - EPS and _in(o.size[0], 0.03, 0.14)
        assert max(o.size) <= 0.20 + EPS and 2 <= len(o.params["primitives"]) <= 5
        if o.params["wide"]:
            assert o.size[0] >= 0.10 - EPS and o.size[1] <= 0.09 + EPS
        else:
            assert o.size[0] <= 0.095 + EPS
    wide = np.mean([o.params["wide"] for o in objects["hull"]])
    assert 0.1 <= wide <= 0.35
    for o in objects["chunk"]:  # broad both ways: near or beyond the stroke across
        assert _in(o.size[0], 0.07, 0.16) and o.size[1] >= 0.05 - EPS
        assert o.size[1] >= 0.55 * o.size[0] - EPS and o.size[1] <= o.size[0] + EPS
        assert o.size[2] <= 0.15 + EPS and 3 <= len(o.params["primitives"]) <= 8
    assert max(o.size[1] for o in objects["chunk"]) > 0.11   # some beyond the stroke
    for o in objects["slab"]:  # lying flat
        p = o.params
        assert _in(p["thickness"], 0.01, 0.04)
        assert o.size[2] == pytest.approx(p["thickness"], abs=2e-6)
        assert all(_in(s, 0.04, 0.18) for s in p["sides"])
        if p["shape"] != "polygon":
            assert sorted(o.size[:2]) == pytest.approx(sorted(p["sides"]), rel=0.03)
    for o in objects["bar"]:
        p = o.params
        assert o.size[0] == pytest.approx(p["length"], abs=2e-6) and _in(p["length"], 0.10, 0.25)
        assert all(_in(s, 0.01, 0.04) for s in p["section"])
        assert all(_in(s, 0.009, 0.04) for s in o.size[1:])
    kinds = set()
    for o in objects["handled"]:
        p = o.params
        kinds.add(p["handle"])
        assert all(_in(s, 0.04, 0.14) for s in p["body_size"]) and p["handle"] in HANDLES
        assert len(o.parts) == (1 + p["pieces"] if p["handle"] == "loop" else 2)
    assert kinds == set(HANDLES)
    for o in objects["lidded"]:
        p = o.params
        assert all(_in(s, 0.045, 0.14) for s in p["body_size"][:2]) and len(o.parts) == 2
        assert _in(p["body_size"][2], 0.02, 0.06)
        assert p["body_size"][2] <= 0.6 * min(p["body_size"][:2]) + EPS
        assert _in(p["knob_size"][0], 0.015, 0.04) and _in(p["knob_size"][1], 0.01, 0.03)
        assert p["knob_size"][0] <= 0.5 * min(p["body_size"][:2]) + EPS
    tops = set()
    for o in objects["upright"]:  # standing on its base: the design frame's z up at rest
        p, (w, d, H) = o.params, o.params["body_size"]
        tops.add(p["top"])
        assert _in(w, 0.045, 0.10) and _in(d, 0.6 * w, w) and _in(H, 0.12, 0.28)
        assert H <= 4 * min(w, d) + EPS
        assert np.allclose(rpy_matrix(o.rest_rpy_deg)[:, 2], [0, 0, 1], atol=1e-9)
        extra = {"plain": 0.0, "neck": p.get("shoulder", 0) + p.get("neck_length", 0),
                 "flare": p.get("flare_height", 0)}[p["top"]]
        assert o.size[2] == pytest.approx(H + extra, abs=1e-5)
        if p["top"] == "flare":
            assert max(o.size[:2]) >= min(w, d) * 1.15 - EPS and p["flare_diameter"] <= 0.14
    assert tops == {"plain", "neck", "flare"}
    assert any(o.params["handle"] for o in objects["upright"])
    tops = set()
    for o in objects["stand"]:  # a base, a stem, a top: standing on the base
        p = o.params
        tops.add(p["top"])
        assert _in(p["base_radius"], 0.04, 0.08) and _in(p["stem_diameter"], 0.015, 0.035)
        assert _in(p["stem_length"], 0.10, 0.22) and len(o.parts) == 3
        assert np.allclose(rpy_matrix(o.rest_rpy_deg)[:, 2], [0, 0, 1], atol=1e-9)
        assert o.size[2] == pytest.approx(p["base_height"] + p["stem_length"] + p["top_height"],
                                          abs=1e-5)
        if p["top"] == "shade":
            assert _in(p["top_diameter"], 0.12, 0.20)  # beyond the stroke
    assert tops == {"shade", "disc", "cap"}


def _check_rest(model, rest_rpy_deg):
    """The lowest points of ``model`` (O at its centre of mass) in its rest orientation
    surround the centre of mass's projection; its feet are its lowest points. (Every object
    drawn here has a face at least MIN_TIP_DEG steady: none falls back to the steadiest.)"""
    R = make_pose(rpy=np.radians(rest_rpy_deg))[:3, :3]
    assert np.allclose(R, rpy_matrix(rest_rpy_deg))  # Drake's roll-pitch-yaw
    low, feet = [], []
    for s in model.shapes:
        R_WS = R @ s.X_OS[:3, :3]
        p = R @ s.X_OS[:3, 3]
        if s.kind == "sphere":
            feet.append(p - [0, 0, s.params["radius"]])
        else:
            low.append(s.params["vertices"] @ R_WS.T + p)
    low, feet = np.vstack(low), np.array(feet)
    z0 = feet[:, 2].min()
    assert np.abs(feet[:, 2] - z0).max() < 1e-5      # every foot on the table
    assert low[:, 2].min() > z0 + 0.001              # the body just above it
    face = low[low[:, 2] < low[:, 2].min() + 1e-5]
    # both surround the centre of mass (at O) far enough not to tip when tilted a little
    for support, min_deg in ((face, MIN_TIP_DEG - 0.05), (feet, 4.0)):
        margin = -ConvexHull(support[:, :2]).equations[:, 2].max()
        assert math.degrees(math.atan2(margin, -support[:, 2].min())) >= min_deg


def test_resting_orientation_is_stable_for_every_family(objects):
    from partgrasp_drake.world.objects import ObjectModel, Shape

    for objs in objects.values():
        for o in objs:
            shapes = [Shape("convex", {"vertices": v, "triangles": t}, np.eye(4))
                      for v, t in o.parts]
            for c in o.feet:
                X = np.eye(4)
                X[:3, 3] = c
                shapes.append(Shape("sphere", {"radius": FOOT_R}, X))
            _check_rest(ObjectModel(o.family, shapes), o.rest_rpy_deg)


# --- in Drake -------------------------------------------------------------------------------

@pytest.mark.sim
def test_generated_objects_rest_still_on_the_table(made):
    """Each object of the set (every family twice), placed at rest 1 mm above the scene's
    table, moves less than 3 mm and turns less than 2 degrees in 0.5 s (MultibodyPlant, 2 ms
    steps, point contact, SAP: the scene's defaults)."""
    from pydrake.math import RigidTransform
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import AddMultibodyPlant
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder

    from partgrasp_drake.systems.scene import object_rest_pose
    from partgrasp_drake.systems.scene_config import default_plant_config
    from partgrasp_drake.world.models import TABLE_URI, add_package

    for e in load_objects_file(made):
        builder = DiagramBuilder()
        plant, _ = AddMultibodyPlant(default_plant_config(), builder)
        parser = Parser(plant)
        add_package(parser)
        parser.AddModels(url=TABLE_URI)
        (inst,) = parser.AddModels(e.model)
        plant.Finalize()
        body = plant.GetBodyByName("body", inst)
        diagram = builder.Build()
        ctx = diagram.CreateDefaultContext()
        pctx = plant.GetMyMutableContextFromRoot(ctx)
        X0 = object_rest_pose(load_object(e.model), 0.02, -0.03, 30.0, e.rest_rpy_deg)
        X0[2, 3] += 0.001
        plant.SetFreeBodyPose(pctx, body, RigidTransform(X0))
        Simulator(diagram, ctx).AdvanceTo(0.5)
        X1 = plant.EvalBodyPoseInWorld(pctx, body)
        d = X1.translation() - X0[:3, 3]
        d[2] += 0.001
        angle = math.degrees((RigidTransform(X0).rotation().inverse()
                              @ X1.rotation()).ToAngleAxis().angle())
        assert np.linalg.norm(d) < 0.003 and angle < 2.0, (e.name, d, angle)
