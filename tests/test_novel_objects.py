"""The novel-object set (examples/novel/objects.yaml, models/objects/novel/): fast checks
without simulation, plus one simulated handle grasp (marked ``sim``)."""

import importlib.util
import json
import math
import sys

import numpy as np
import pytest
import yaml

from partgrasp_drake.world.gripper import DEFAULT_GRIPPER, MAX_OPENING
from partgrasp_drake.world.models import add_package, resolve_uri
from partgrasp_drake.world.objects import load_object
from partgrasp_drake.world.transforms import invert, make_pose, transform_points

from conftest import ROOT

OBJECTS_YAML = ROOT / "examples" / "novel" / "objects.yaml"
GENERATOR = ROOT / "examples" / "novel" / "make_objects.py"

CEILINGS_JSON = ROOT / "examples" / "novel" / "ceilings.json"

#: name -> (group, bounding box in cm (x, y, z) of the collision surface)
EXPECTED = {
    "thermos": ("easy", (7.4, 7.4, 22.5)),
    "wine_bottle": ("easy", (7.4, 7.4, 24.0)),
    "hex_tin": ("easy", (8.8, 7.6, 13.2)),
    "gable_carton": ("easy", (7.5, 7.5, 21.2)),
    "tumbler": ("easy", (8.4, 8.4, 13.0)),
    "pepper_grinder": ("easy", (5.8, 5.8, 18.3)),
    "spice_jar": ("easy", (4.5, 4.5, 12.0)),
    "soap_bottle": ("easy", (8.0, 4.4, 19.0)),
    "goblet": ("easy", (8.0, 8.0, 15.0)),
    "traffic_cone": ("easy", (8.6, 8.6, 17.0)),
    "table_lamp": ("hard", (15.0, 15.0, 22.0)),
    "saucepan": ("hard", (30.3, 18.6, 9.5)),
    "stock_pot": ("hard", (24.0, 16.6, 14.0)),
    "jerrycan": ("hard", (19.0, 12.5, 21.8)),
    "flared_vase": ("hard", (14.0, 14.0, 21.2)),
    "kettle": ("hard", (22.1, 16.9, 21.5)),
    "watering_can": ("hard", (25.3, 14.0, 21.5)),
    "pitcher": ("hard", (21.8, 14.8, 18.0)),
    "frying_pan": ("hard", (46.5, 24.0, 4.5)),
    "desk_lamp": ("hard", (14.4, 14.4, 22.5)),
    "dumbbell": ("hard", (20.0, 13.0, 13.2)),
    "teapot": ("hard", (26.7, 15.0, 16.0)),
    "casserole": ("hard", (31.0, 14.4, 6.8)),
    "blob_long": ("irregular", (14.4, 5.6, 4.3)),
    "blob_tall": ("irregular", (6.3, 5.7, 11.1)),
    "blob_slab": ("irregular", (12.1, 7.4, 4.6)),
    "blob_facet": ("irregular", (10.4, 7.9, 6.5)),
    "blob_lean": ("irregular", (8.8, 5.6, 11.1)),
    "union_a": ("irregular", (9.8, 10.9, 8.7)),
    "union_b": ("irregular", (7.2, 6.5, 7.5)),
    "union_c": ("irregular", (8.6, 8.1, 10.2)),
    "toy_duck": ("irregular", (15.0, 8.2, 11.3)),
    "trigger_sprayer": ("irregular", (10.0, 5.0, 20.5)),
}
GROUPS = ("easy", "hard", "irregular")


@pytest.fixture(scope="module")
def entries():
    data = yaml.safe_load(OBJECTS_YAML.read_text())
    assert isinstance(data, dict) and list(data) == ["objects"]
    return data["objects"]


@pytest.fixture(scope="module")
def generator():
    spec = importlib.util.spec_from_file_location("novel_make_objects", GENERATOR)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up while being built
    try:
        spec.loader.exec_module(module)
    finally:
        del sys.modules[spec.name]
    return module


@pytest.fixture(scope="module")
def specs(generator):
    return {s.name: s for s in generator.build_set()}


@pytest.fixture(scope="module")
def models(entries):
    return {e["name"]: load_object(e["model"]) for e in entries}


@pytest.fixture(scope="module")
def surfaces(models):
    return {name: m.sample_surface(0.003, seed=0)[0] for name, m in models.items()}


def test_yaml_lists_every_object_with_its_group(entries):
    allowed = {"name", "model", "group", "rest_rpy_deg", "ceiling"}
    for e in entries:
        assert {"name", "model", "group", "ceiling"} <= set(e) <= allowed, e
        assert e["group"] in GROUPS
        assert e["model"] == f"package://partgrasp_drake/objects/novel/{e['name']}.sdf"
        assert resolve_uri(e["model"]).is_file()
        if "rest_rpy_deg" in e:
            assert len(e["rest_rpy_deg"]) == 3
    names = [e["name"] for e in entries]
    assert len(set(names)) == len(names)
    assert {e["name"]: e["group"] for e in entries} == {k: v[0] for k, v in EXPECTED.items()}
    groups = [e["group"] for e in entries]
    assert len(entries) >= 30
    assert groups.count("hard") >= 12 and groups.count("irregular") >= 8
    assert groups.count("easy") >= 5


def test_every_model_file_in_the_folder_is_listed(entries):
    folder = ROOT / "models" / "objects" / "novel"
    names = {e["name"] for e in entries}
    assert {p.stem for p in folder.glob("*.sdf")} == names
    for p in folder.glob("*.obj"):  # convex pieces: NAME__PIECE.obj
        assert p.stem.split("__")[0] in names, p


def test_committed_files_match_the_generator(generator, specs):
    folder = ROOT / "models" / "objects" / "novel"
    for name, spec in specs.items():
        assert (folder / f"{name}.sdf").read_text() == generator.sdf_text(spec), (
            f"{name}.sdf is stale: run examples/novel/make_objects.py")
    # the OBJ pieces and objects.yaml (with the ceilings) too
    assert generator.write_all(list(specs.values()), check=True) == []


def test_ceilings_are_the_generators_and_were_simulated(specs):
    """objects.yaml's ceilings are the specs' ceiling grasps, and ceilings.json holds 10/10
    for each of them, run on the current model file with the current ceiling."""
    from partgrasp_drake.world.object_sets import load_objects_file
    from partgrasp_drake.sim.results import file_sha256

    results = json.loads(CEILINGS_JSON.read_text())
    assert results["_run"] == {"seed": 0, "trials": 10, "pad_friction": 0.5}
    for obj in load_objects_file(OBJECTS_YAML):
        spec = specs[obj.name]
        g = spec.grasp_X_OG(spec.ceiling_grasp())
        np.testing.assert_allclose(obj.ceiling.xyz, g["translation"], atol=1e-6)
        np.testing.assert_allclose(obj.ceiling.rpy_deg, g["rpy_deg"], atol=1e-3)
        assert obj.ceiling.width == pytest.approx(g["width"])
        entry = results["objects"][obj.name]
        assert entry["ceiling"] == {"xyz": list(obj.ceiling.xyz),
                                    "rpy_deg": list(obj.ceiling.rpy_deg),
                                    "width": obj.ceiling.width}, obj.name
        assert entry["model_sha256"] == file_sha256(obj.model), f"{obj.name}: re-run it"
        assert entry["successes"] == entry["trials"] == 10, (obj.name, entry["failures"])


def test_surface_extents_and_frame(surfaces):
    for name, (_, size_cm) in EXPECTED.items():
        p = surfaces[name]
        lo, hi = p.min(axis=0), p.max(axis=0)
        np.testing.assert_allclose((hi - lo) * 100, size_cm, atol=0.3, err_msg=name)
        # O is the centre of the bounding box.
        np.testing.assert_allclose((hi + lo) / 2, 0.0, atol=0.003, err_msg=name)
        assert hi[2] - lo[2] < 0.25, f"{name}: too tall for the 0.40 m safe height"


def test_hard_objects_are_wider_than_the_opening(surfaces):
    for name, (group, _) in EXPECTED.items():
        ext = np.ptp(surfaces[name][:, :2], axis=0)
        if group == "hard":
            assert ext.min() > MAX_OPENING + 0.01, f"{name}: {ext}"
        elif group == "easy":
            assert ext.min() < 0.09, name


def _drake_plant():
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
    from pydrake.systems.framework import DiagramBuilder

    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
    parser = Parser(plant)
    add_package(parser)
    return plant, scene_graph, parser


def test_masses_inertias_friction_and_colours(entries, specs):
    from pydrake.geometry import Role

    plant, scene_graph, parser = _drake_plant()
    instances = {e["name"]: parser.AddModels(url=e["model"])[0] for e in entries}
    plant.Finalize()
    context = plant.CreateDefaultContext()
    inspector = scene_graph.model_inspector()
    for name, inst in instances.items():
        (index,) = plant.GetBodyIndices(inst)
        body = plant.get_body(index)
        M = body.CalcSpatialInertiaInBodyFrame(context)
        assert 0.1 <= M.get_mass() <= 0.7, name  # light enough for pads of friction 0.5
        assert M.IsPhysicallyValid(), name
        # The composite inertia equals the generator's sum of solid parts.
        mass, com, I_cm = specs[name].inertia_about_com()
        assert math.isclose(M.get_mass(), mass, rel_tol=1e-9)
        np.testing.assert_allclose(M.get_com(), com, atol=1e-6)
        np.testing.assert_allclose(M.Shift(com).CalcRotationalInertia().CopyToFullMatrix3(),
                                   I_cm, rtol=1e-4, atol=1e-9)
        frame_id = plant.GetBodyFrameIdOrThrow(index)
        collisions = inspector.GetGeometries(frame_id, Role.kProximity)
        assert collisions, name
        for gid in collisions:
            friction = inspector.GetProximityProperties(gid).GetProperty(
                "material", "coulomb_friction")
            assert friction.static_friction() == pytest.approx(0.8)
            assert friction.dynamic_friction() == pytest.approx(0.8)
        visuals = inspector.GetGeometries(frame_id, Role.kPerception)
        assert len(visuals) == len(collisions), name  # the camera sees what collides
        for gid in inspector.GetGeometries(frame_id, Role.kIllustration):
            assert inspector.GetIllustrationProperties(gid).HasProperty("phong", "diffuse")


def _points_in(boxes, p_G, margin):
    return {b.name: int(b.contains(p_G, margin).sum()) for b in boxes}


def _X(g):
    return make_pose(g["translation"], rpy=np.radians(g["rpy_deg"]))


def test_hand_grasps_fit_around_their_part(specs, surfaces):
    """The gripper opened to the grasp width is clear of the object (3 mm margin) and
    there is surface between the pads: the intended part is where the spec says."""
    for name, spec in specs.items():
        assert spec.grasps, name
        for g in spec.grasps:
            gX = spec.grasp_X_OG(g)
            p_G = transform_points(invert(_X(gX)), surfaces[name])
            hits = _points_in(DEFAULT_GRIPPER.boxes(gX["width"]), p_G, 0.003)
            assert not any(hits.values()), f"{name} {g.name}: gripper hits the object {hits}"
            between = DEFAULT_GRIPPER.closing_region(gX["width"]).contains(p_G).sum()
            assert between > 20, f"{name} {g.name}: nothing between the pads"


def test_naive_centroid_grasp_is_blocked_or_empty_on_hard_objects(specs, surfaces):
    """Top-down at the bounding-box centre, 2 cm below the top, 110 mm open: on every hard
    object the open gripper collides with it or closes on nothing; on the easy ones it is
    clear and has the object between its pads (irregular objects: either)."""
    for name, spec in specs.items():
        cX = spec.centroid_grasp_X_OG()
        assert cX["width"] == pytest.approx(0.110)
        p_G = transform_points(invert(_X(cX)), surfaces[name])
        blocked = any(_points_in(DEFAULT_GRIPPER.boxes(cX["width"]), p_G, 0.0).values())
        between = int(DEFAULT_GRIPPER.closing_region(cX["width"]).contains(p_G).sum())
        if spec.group == "hard":
            assert blocked or between == 0, f"{name}: the centroid grasp looks feasible"
        elif spec.group == "easy":
            assert not blocked and between > 20, f"{name}: blocked={blocked}, {between}"


def test_simulated_evidence_covers_the_set():
    """examples/novel/evidence.json (check_objects.py): every object rests still and each of
    its hand-designed grasps lifted it 5/5; the naive centroid grasp, from the model's box
    and from the camera cloud's, lifted every easy object and no hard one. (Geometry alone
    is not enough: fingers that catch a lid's rim by a few mm can jam on it and lift the
    object without closing, as a first, 13 cm wide pitcher did.)"""
    evidence = json.loads((ROOT / "examples" / "novel" / "evidence.json").read_text())
    assert {k for k in evidence if not k.startswith("_")} == set(EXPECTED)
    for name, (group, _) in EXPECTED.items():
        rec = evidence[name]
        assert rec["group"] == group and rec["stability"]["stable"], name
        for gname, hand in rec["hand"].items():
            assert all(t["success"] for t in hand["trials"]), (name, gname)
        naive = rec["centroid_model"]["trials"] + rec["centroid_cloud"]["trials"]
        if group == "hard":
            assert not any(t["success"] for t in naive), name
        elif group == "easy":
            assert all(t["success"] for t in naive), name


@pytest.mark.sim
def test_saucepan_lifts_by_its_handle_but_not_from_the_centre(specs):
    from partgrasp_drake.sim.trial import run_trial
    from partgrasp_drake.systems.scene import SceneConfig

    spec = specs["saucepan"]
    config = SceneConfig()
    config.cameras = []
    config.object.model = "package://partgrasp_drake/objects/novel/saucepan.sdf"
    config.object.x, config.object.y, config.object.yaw_deg = 0.02, -0.03, 60.0
    g = spec.grasp_X_OG(spec.grasps[0])
    handle = run_trial(config, X_OG=_X(g), grasp_width=g["width"])
    assert handle.success, handle.message
    c = spec.centroid_grasp_X_OG()
    centre = run_trial(config, X_OG=_X(c), grasp_width=c["width"])
    assert not centre.success
