"""The training library (examples/library): generated files, counts, Drake models, grasps."""

import importlib.util
import sys
from collections import Counter

import numpy as np
import pytest
import yaml

from partgrasp_drake.learn.demos import GRASP_TYPES, load_demos
from partgrasp_drake.world.gripper import DEFAULT_GRIPPER as GRIP
from partgrasp_drake.world.objects import load_object

from conftest import ROOT

LIB = ROOT / "examples" / "library"
DEMOS = LIB / "demos_raw.yaml"


def _load(name):
    if str(LIB) not in sys.path:
        sys.path.insert(0, str(LIB))
    spec = importlib.util.spec_from_file_location(name, LIB / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules.setdefault(name, mod)
    spec.loader.exec_module(mod)
    return sys.modules[name]


@pytest.fixture(scope="module")
def lib():
    return _load("make_library")


@pytest.fixture(scope="module")
def specs(lib):
    return lib.build_library()


@pytest.fixture(scope="module")
def demos_data():
    return yaml.safe_load(DEMOS.read_text())


def test_committed_files_match_the_generator(lib, specs):
    assert lib.write_all(specs, check=True) == []


def test_total_size_is_small(lib):
    total = sum(p.stat().st_size for p in lib.OUT_DIR.iterdir())
    assert total < 3e6
    for p in lib.OUT_DIR.glob("*.obj"):
        n_tri = sum(1 for ln in p.read_text().splitlines() if ln.startswith("f "))
        assert n_tri <= 400, p.name
        assert "\nvn " in p.read_text(), f"{p.name}: no vertex normals"


def test_counts(lib, specs, demos_data):
    fams = Counter(s.family for s in specs)
    assert len(fams) >= 8 and len(specs) >= 60
    grasps = demos_data["grasps"]
    assert len(grasps) >= 400
    fam_of = {s.name: s.family for s in specs}
    with_grasps = Counter(fam_of[g["object"]] for g in grasps)
    assert set(with_grasps) == set(fams)
    assert {g["type"] for g in grasps} == set(GRASP_TYPES)
    assert set(demos_data["objects"]) == {s.name for s in specs}


def test_every_model_parses_and_is_physical(specs):
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
    from pydrake.systems.framework import DiagramBuilder

    from partgrasp_drake.world.models import add_package

    plant, _ = AddMultibodyPlantSceneGraph(DiagramBuilder(), 0.0)
    parser = Parser(plant)
    add_package(parser)
    instances = {s.name: parser.AddModels(url=s.uri)[0] for s in specs}
    plant.Finalize()
    for s in specs:
        body = plant.GetBodyByName("body", instances[s.name])
        M = body.default_spatial_inertia()
        assert M.IsPhysicallyValid(), s.name
        assert 0.02 <= M.get_mass() <= 2.0, (s.name, M.get_mass())
        assert M.get_mass() == pytest.approx(s.mass(), abs=1e-6)
        assert len(plant.GetCollisionGeometriesForBody(body)) == len(s.parts)


def test_inertia_is_the_sum_of_the_pieces(lib):
    # a box and a sphere side by side, against hand-computed numbers
    b = lib.Part("b", "box", (0.1, 0.04, 0.02), (0.0, 0.0, 0.01), 1000.0, (1, 1, 1, 1))
    s = lib.Part("s", "sphere", (0.02,), (0.1, 0.0, 0.02), 1000.0, (1, 1, 1, 1))
    spec = lib.ObjectSpec("t", "test", "", [b, s])
    m, com, I = spec.inertia_about_com()
    mb, ms = 1000 * 0.1 * 0.04 * 0.02, 1000 * 4 / 3 * np.pi * 0.02 ** 3
    assert m == pytest.approx(mb + ms)
    xb, xs = 0.0, 0.1
    xc = (mb * xb + ms * xs) / (mb + ms)
    Iyy = (mb * (0.1 ** 2 + 0.02 ** 2) / 12 + mb * (xb - xc) ** 2 + mb * (0.01 - 0.0) ** 2 * 0
           + 0.4 * ms * 0.02 ** 2 + ms * (xs - xc) ** 2)
    # z offsets: box centre z 0.01, sphere 0.02 -> add their parallel-axis terms
    zc = (mb * 0.01 + ms * 0.02) / (mb + ms)
    Iyy += mb * (0.01 - zc) ** 2 + ms * (0.02 - zc) ** 2
    assert I[1, 1] == pytest.approx(Iyy, rel=1e-9)


def test_convex_piece_inertia_matches_a_box(lib):
    pts = np.array([[x, y, z] for x in (-0.05, 0.05) for y in (-0.02, 0.02) for z in (-0.01, 0.01)])
    vol, com, J = lib.polyhedron_mass_properties(*lib.hull_mesh(pts))
    assert vol == pytest.approx(0.1 * 0.04 * 0.02)
    assert np.allclose(com, 0, atol=1e-12)
    assert J[0, 0] == pytest.approx(vol * (0.04 ** 2 + 0.02 ** 2) / 12)


def test_demos_file_loads():
    demos = load_demos(DEMOS)
    assert len(demos) >= 400
    assert all(0 < g.width <= 0.110 for g in demos.grasps)


@pytest.fixture(scope="module")
def clouds(demos_data):
    out = {}
    for name, entry in demos_data["objects"].items():
        out[name] = load_object(entry["model"]).sample_surface(0.004, seed=1)[0]
    return out


def test_every_grasp_fits_the_opening(demos_data, clouds, specs):
    """Something of the object lies between the pads, nothing where the fingers are (in the
    pads' band), and the fingers and palm stay above the table."""
    from partgrasp_drake.world.transforms import invert, make_pose

    height = {s.name: s.size()[2] for s in specs}
    for i, g in enumerate(demos_data["grasps"]):
        w = g["width"]
        assert 0 < w <= GRIP.stroke
        X_OG = make_pose(g["X_OG"]["translation"], rpy=np.radians(g["X_OG"]["rpy_deg"]))
        X_GO = invert(X_OG)
        p = clouds[g["object"]] @ X_GO[:3, :3].T + X_GO[:3, 3]
        band = (np.abs(p[:, 1]) <= GRIP.pad_width_y / 2) & (np.abs(p[:, 2]) <= GRIP.pad_length_z / 2)
        ax = np.abs(p[band, 0])
        where = f"grasp {i} on {g['object']}"
        assert np.any(ax < w / 2), f"{where}: nothing between the pads"
        in_finger = (ax > w / 2 - 0.001) & (ax < w / 2 + GRIP.pad_inset + GRIP.finger_thickness_x)
        assert not in_finger.any(), f"{where}: the part does not fit the opening {w}"
        for b in GRIP.boxes(w):
            z_W = (X_OG[:3, :3] @ b.corners().T)[2] + X_OG[2, 3] + height[g["object"]] / 2
            assert z_W.min() >= 0.004, f"{where}: {b.name} reaches the table"


def test_training_grasps_come_from_above_or_the_side(demos_data):
    from partgrasp_drake.world.transforms import make_pose

    for g in demos_data["grasps"]:
        z_G = make_pose([0, 0, 0], rpy=np.radians(g["X_OG"]["rpy_deg"]))[:3, 2]
        assert z_G[2] <= 1e-6, g  # never approaching upward


@pytest.mark.slow
@pytest.mark.sim
def test_a_few_objects_rest_stably(lib, specs):
    by_name = {s.name: s for s in specs}
    for name in ("bottle_00", "pan_01", "hammer_00", "pebble_03"):
        r = lib.check_stable(by_name[name])
        assert r["stable"], r
