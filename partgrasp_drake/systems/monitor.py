"""TrialMonitor: samples poses, finger opening and contacts during a grasp trial."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.plant import ContactResults, MultibodyPlant
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.framework import LeafSystem


@dataclass(frozen=True)
class Sample:
    """One sample of a trial. Poses are 4x4 arrays in W; contact flags are booleans."""

    t: float
    phase: int
    X_WO: np.ndarray
    X_WG: np.ndarray
    finger_width: float
    left_touches_object: bool
    right_touches_object: bool
    palm_touches_object: bool
    gripper_touches_table: bool
    object_touches_table: bool

    @property
    def gripper_touches_object(self) -> bool:
        return self.left_touches_object or self.right_touches_object or self.palm_touches_object

    @property
    def object_between_pads(self) -> bool:
        """Both fingers touch the object."""
        return self.left_touches_object and self.right_touches_object


class TrialMonitor(LeafSystem):
    """Records a ``Sample`` every ``period`` seconds into ``samples`` (a Python list).

    .. pydrake_system::

        name: TrialMonitor
        input_ports:
        - body_poses
        - contact_results
        - gripper_state
        - phase
        output_ports:

    Connect ``body_poses`` and ``contact_results`` to the plant's outputs of
    those names, ``gripper_state`` to the gripper instance's state [q0, q1,
    v0, v1] and ``phase`` to the sequencer's. Contacts are classified by
    body: the gripper's palm and fingers, the object's bodies, the table's.
    The samples live on the system, not in a context: use one monitor per
    simulation (``clear()`` resets it).
    """

    def __init__(self, plant: MultibodyPlant, *, gripper_instance, object_instance,
                 table_instance, palm_body_name: str = "body",
                 left_finger_name: str = "left_finger", right_finger_name: str = "right_finger",
                 period: float = 0.005):
        super().__init__()
        self.samples: list[Sample] = []
        self._object_body = plant.GetBodyIndices(object_instance)[0]
        self._palm = plant.GetBodyByName(palm_body_name, gripper_instance).index()
        self._left = plant.GetBodyByName(left_finger_name, gripper_instance).index()
        self._right = plant.GetBodyByName(right_finger_name, gripper_instance).index()
        self._gripper = {self._palm, self._left, self._right}
        self._object = set(plant.GetBodyIndices(object_instance))
        self._table = set(plant.GetBodyIndices(table_instance))
        # Hydroelastic contacts name geometries, not bodies.
        self._geometry_body = {}
        for b in range(plant.num_bodies()):
            body = plant.get_body(BodyIndex(b))
            for gid in plant.GetCollisionGeometriesForBody(body):
                self._geometry_body[gid] = body.index()
        self._poses = self.DeclareAbstractInputPort(
            "body_poses", AbstractValue.Make([RigidTransform()]))
        self._contacts = self.DeclareAbstractInputPort(
            "contact_results", AbstractValue.Make(ContactResults()))
        self._gripper_state = self.DeclareVectorInputPort("gripper_state", 4)
        self._phase = self.DeclareVectorInputPort("phase", 1)
        self.DeclarePeriodicPublishEvent(period, 0.0, self._record)

    def clear(self) -> None:
        self.samples.clear()

    def _pairs(self, contacts: ContactResults):
        for i in range(contacts.num_point_pair_contacts()):
            info = contacts.point_pair_contact_info(i)
            yield info.bodyA_index(), info.bodyB_index()
        for i in range(contacts.num_hydroelastic_contacts()):
            surface = contacts.hydroelastic_contact_info(i).contact_surface()
            yield self._geometry_body.get(surface.id_M()), self._geometry_body.get(surface.id_N())

    def _record(self, context):
        poses = self._poses.Eval(context)
        flags = dict(left=False, right=False, palm=False, gripper_table=False, object_table=False)
        for a, b in self._pairs(self._contacts.Eval(context)):
            for x, y in ((a, b), (b, a)):
                if y in self._object:
                    flags["left"] |= x == self._left
                    flags["right"] |= x == self._right
                    flags["palm"] |= x == self._palm
                    flags["object_table"] |= x in self._table
                elif y in self._table and x in self._gripper:
                    flags["gripper_table"] = True
        q = self._gripper_state.Eval(context)
        self.samples.append(Sample(
            t=context.get_time(), phase=int(round(self._phase.Eval(context)[0])),
            X_WO=poses[int(self._object_body)].GetAsMatrix4(),
            X_WG=poses[int(self._palm)].GetAsMatrix4(),
            finger_width=float(q[1] - q[0]),
            left_touches_object=flags["left"], right_touches_object=flags["right"],
            palm_touches_object=flags["palm"], gripper_touches_table=flags["gripper_table"],
            object_touches_table=flags["object_table"]))
