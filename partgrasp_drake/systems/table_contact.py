"""How objects rest on the table: a compliant hydroelastic table under rigid objects.

Under point contact a body resting on a flat face touches the table at one point, the
deepest vertex, which wanders from vertex to vertex: the body tilts and creeps, a few
millimetres a second (the shared irregular objects, convex hulls resting on a face, moved a
median 3.7 mm in 1.5 s untouched; our generated objects stand on sphere feet for that
reason). A grasp planned on the snapshot then closes on an object that has moved, and the
trial records a push nobody made. With the table compliant hydroelastic and the objects
rigid hydroelastic, each rests on a pressure patch and stays put (under 0.2 mm in 1.5 s).

Only the object-table pairs become hydroelastic: the gripper, the arm and the fingers have
no hydroelastic properties, so under ``hydroelastic_with_fallback`` every pair with them
(and object-object pairs in clutter, both rigid) stays point contact, as grasping was
measured. Geometries that already declare hydroelastic properties keep them. Nothing is
changed when the plant's contact model is ``point`` or ``modulus`` is None.
"""

from __future__ import annotations

from pydrake.geometry import (AddCompliantHydroelasticProperties, AddRigidHydroelasticProperties,
                              ProximityProperties, RoleAssign)
from pydrake.multibody.plant import ContactModel

#: Rigid hydroelastic meshes of spheres and cylinders (sphere feet are 3 mm) are tessellated
#: at this resolution (m); meshes and boxes are used as they are.
RIGID_RESOLUTION = 0.003
#: The compliant table's mesh resolution (m); a box's is exact whatever it is.
TABLE_RESOLUTION = 0.01


def add_table_contact(plant, scene_graph, table_instances, object_instances,
                      modulus: float | None) -> int:
    """Makes the table instances' collision geometry compliant hydroelastic (``modulus``,
    Pa) and the objects' rigid hydroelastic. Before ``Finalize``. Returns how many
    geometries were changed."""
    if modulus is None or plant.get_contact_model() == ContactModel.kPoint:
        return 0
    if not modulus > 0:
        raise ValueError(f"table.hydroelastic_modulus: expected > 0 Pa or null, got {modulus}")
    inspector = scene_graph.model_inspector()
    source = plant.get_source_id()
    changed = 0
    for instances, compliant in ((table_instances, True), (object_instances, False)):
        for instance in instances:
            for index in plant.GetBodyIndices(instance):
                for gid in plant.GetCollisionGeometriesForBody(plant.get_body(index)):
                    props = ProximityProperties(inspector.GetProximityProperties(gid))
                    if props.HasGroup("hydroelastic"):
                        continue
                    if compliant:
                        AddCompliantHydroelasticProperties(TABLE_RESOLUTION, modulus, props)
                    else:
                        AddRigidHydroelasticProperties(RIGID_RESOLUTION, props)
                    scene_graph.AssignRole(source, gid, props, RoleAssign.kReplace)
                    changed += 1
    return changed
