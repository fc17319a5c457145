"""How objects rest on the table (``systems.table_contact``): a footless convex hull resting
on a face creeps under point contact and stays put on the compliant hydroelastic table."""

import dataclasses

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlant
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from partgrasp_drake.systems.scene import object_rest_pose
from partgrasp_drake.systems.scene_config import SceneConfig, default_plant_config
from partgrasp_drake.systems.table_contact import add_table_contact
from partgrasp_drake.world.make_objects import files_of
from partgrasp_drake.world.models import TABLE_MODULUS, TABLE_URI, add_package, add_static_model
from partgrasp_drake.world.object_families import make_object
from partgrasp_drake.world.objects import load_object


@pytest.fixture(scope="module")
def footless(tmp_path_factory):
    """Broad convex hulls (``chunk``) without their sphere feet: faces flat on the table,
    as objects made by others rest."""
    root = tmp_path_factory.mktemp("footless")
    paths = []
    for i in range(4):
        obj = make_object("chunk", np.random.default_rng([11, i]))
        obj = dataclasses.replace(obj, feet=np.zeros((0, 3)))
        for name, text in files_of(f"footless_{i}", obj).items():
            (root / name).write_text(text)
        paths.append((root / f"footless_{i}.sdf", obj.rest_rpy_deg))
    return paths


def _plant(contact_model="hydroelastic_with_fallback"):
    builder = DiagramBuilder()
    config = default_plant_config()
    config.contact_model = contact_model
    plant, scene_graph = AddMultibodyPlant(config, builder)
    parser = Parser(plant)
    add_package(parser)
    table = add_static_model(parser, TABLE_URI, np.eye(4), "table")
    return builder, plant, scene_graph, parser, table


def _creep(path, rpy, modulus, seconds=1.5):
    """Horizontal travel (m) of the object left at rest for ``seconds``."""
    builder, plant, scene_graph, parser, table = _plant()
    (inst,) = parser.AddModels(str(path))
    add_table_contact(plant, scene_graph, table, [inst], modulus)
    plant.Finalize()
    body = plant.GetBodyByName("body", inst)
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    pc = plant.GetMyMutableContextFromRoot(context)
    X = object_rest_pose(load_object(path), 0.0, 0.0, 0.0, rpy)
    plant.SetFreeBodyPose(pc, body, RigidTransform(X))
    Simulator(diagram, context).AdvanceTo(seconds)
    return float(np.linalg.norm(plant.EvalBodyPoseInWorld(pc, body).translation()[:2]
                                - X[:2, 3]))


def test_only_the_table_and_the_objects_become_hydroelastic(footless):
    builder, plant, scene_graph, parser, table = _plant()
    (inst,) = parser.AddModels(str(footless[0][0]))
    n_table = len(plant.GetCollisionGeometriesForBody(plant.GetBodyByName("table_top")))
    assert add_table_contact(plant, scene_graph, table, [inst], TABLE_MODULUS) == n_table + 1
    inspector = scene_graph.model_inspector()
    (gid,) = plant.GetCollisionGeometriesForBody(plant.GetBodyByName("body", inst))
    props = inspector.GetProximityProperties(gid)
    assert props.HasProperty("hydroelastic", "compliance_type")
    # Geometries that already have hydroelastic properties keep them; a second call
    # changes nothing.
    assert add_table_contact(plant, scene_graph, table, [inst], TABLE_MODULUS) == 0


def test_point_contact_or_no_modulus_changes_nothing(footless):
    for model, modulus in (("point", TABLE_MODULUS), ("hydroelastic_with_fallback", None)):
        builder, plant, scene_graph, parser, table = _plant(model)
        (inst,) = parser.AddModels(str(footless[0][0]))
        assert add_table_contact(plant, scene_graph, table, [inst], modulus) == 0
    builder, plant, scene_graph, parser, table = _plant()
    with pytest.raises(ValueError, match="hydroelastic_modulus"):
        add_table_contact(plant, scene_graph, table, [], -1.0)


def test_scene_config_checks_the_modulus():
    config = SceneConfig()
    config.table.hydroelastic_modulus = 0.0
    with pytest.raises(ValueError, match="table.hydroelastic_modulus"):
        config.validate()


@pytest.mark.sim
def test_a_face_on_the_table_creeps_on_points_and_rests_on_the_hydroelastic_table(footless):
    point = [_creep(p, rpy, None) for p, rpy in footless]
    patch = [_creep(p, rpy, TABLE_MODULUS) for p, rpy in footless]
    assert max(point) > 0.002            # millimetres of creep, untouched
    assert max(patch) < 0.0005
