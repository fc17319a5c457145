"""ArmContactMonitor: whether the arm's links (not the gripper) touch the object or the
table, sampled into a log in the Context (``add_arm_monitor``)."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import ContactResults
from pydrake.systems.framework import BasicVector, LeafSystem, TriggerType
from pydrake.systems.primitives import LogVectorOutput


class ArmContactMonitor(LeafSystem):
    """Flags contacts of the arm's bodies with the object's and the table's.

    .. pydrake_system::

        name: ArmContactMonitor
        input_ports:
        - contact_results
        output_ports:
        - arm_contacts

    ``contact_results`` is the plant's output of that name; ``arm_contacts`` (size 2) is
    [the arm touches an object, the arm touches the table], each 0 or 1. Point contacts
    are classified by body, hydroelastic ones by geometry.
    """

    def __init__(self, plant, *, arm_instance, object_instances, table_instances):
        super().__init__()
        kind = {}
        for b in plant.GetBodyIndices(arm_instance):
            kind[int(b)] = 1
        for inst in object_instances:
            for b in plant.GetBodyIndices(inst):
                kind[int(b)] = 2
        for inst in table_instances:
            for b in plant.GetBodyIndices(inst):
                kind[int(b)] = 3
        self._kind = kind
        self._geometry = {gid: kind.get(int(plant.get_body(b).index()), 0)
                          for b in (plant.GetBodyIndices(arm_instance)
                                    + [i for inst in (*object_instances, *table_instances)
                                       for i in plant.GetBodyIndices(inst)])
                          for gid in plant.GetCollisionGeometriesForBody(plant.get_body(b))}
        self._contacts = self.DeclareAbstractInputPort(
            "contact_results", AbstractValue.Make(ContactResults()))
        self.DeclareVectorOutputPort("arm_contacts", 2, self._calc)

    def _pairs(self, contacts: ContactResults):
        kind = self._kind
        for i in range(contacts.num_point_pair_contacts()):
            info = contacts.point_pair_contact_info(i)
            yield kind.get(int(info.bodyA_index()), 0), kind.get(int(info.bodyB_index()), 0)
        for i in range(contacts.num_hydroelastic_contacts()):
            s = contacts.hydroelastic_contact_info(i).contact_surface()
            yield self._geometry.get(s.id_M(), 0), self._geometry.get(s.id_N(), 0)

    def _calc(self, context, output: BasicVector):
        obj = table = False
        for a, b in self._pairs(self._contacts.Eval(context)):
            if 1 in (a, b):
                other = b if a == 1 else a
                obj, table = obj or other == 2, table or other == 3
        output.SetFromVector(np.array([float(obj), float(table)]))


def add_arm_monitor(builder, plant, *, arm_instance, object_instances, table_instances,
                    period: float = 0.01):
    """Adds a connected ``ArmContactMonitor`` and a log of it every ``period`` seconds;
    returns (monitor, logger)."""
    monitor = builder.AddNamedSystem("arm_contact_monitor", ArmContactMonitor(
        plant, arm_instance=arm_instance, object_instances=object_instances,
        table_instances=table_instances))
    builder.Connect(plant.get_contact_results_output_port(),
                    monitor.GetInputPort("contact_results"))
    logger = LogVectorOutput(monitor.get_output_port(), builder, {TriggerType.kPeriodic}, period)
    logger.set_name("arm_contact_log")
    return monitor, logger


def arm_contacts_from_log(log) -> tuple[bool, bool]:
    """(the arm touched an object, the arm touched the table) at any sample of ``log``."""
    data = log.data()
    if data.size == 0:
        return False, False
    return bool(np.any(data[0] > 0.5)), bool(np.any(data[1] > 0.5))
