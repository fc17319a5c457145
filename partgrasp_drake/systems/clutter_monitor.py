"""ClutterMonitor: where each of several objects is and which gripper bodies touch it.

The single-object ``TrialMonitor`` says everything about one object; in clutter
the judge must first find *which* object the gripper took. This monitor logs,
per object, its position and whether the left finger, the right finger or the
palm touch it, with the sequencer's phase and whether the gripper touches the
table. Like ``TrialMonitor`` it is stateless and logged by a ``VectorLogSink``
(the log lives in the root context); ``clutter_samples`` reads it back.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.plant import ContactResults
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.framework import BasicVector, LeafSystem, TriggerType
from pydrake.systems.primitives import LogVectorOutput

#: Per object: x, y, z of its body origin in W, then left, right, palm contact flags.
_PER_OBJECT = 6


@dataclass(frozen=True)
class ClutterSample:
    """One sample: ``p_WO`` (K, 3) object positions, ``touch`` (K, 3) booleans (left,
    right, palm touch object k), and whether the gripper touches the table."""

    t: float
    phase: int
    p_WO: np.ndarray
    touch: np.ndarray
    gripper_touches_table: bool

    def between_pads(self) -> np.ndarray:
        """(K,) booleans: both fingers touch object k."""
        return self.touch[:, 0] & self.touch[:, 1]


def clutter_samples(log, n_objects: int) -> list[ClutterSample]:
    """The samples of a ``ClutterMonitor``'s log (``VectorLogSink.FindLog(root_context)``)."""
    times, data = log.sample_times(), log.data()
    out = []
    for k, t in enumerate(times):
        v = data[:, k]
        per = v[2:].reshape(n_objects, _PER_OBJECT)
        out.append(ClutterSample(float(t), int(round(v[0])), per[:, :3].copy(),
                                 per[:, 3:] > 0.5, bool(v[1] > 0.5)))
    return out


def clutter_samples_from_trial(samples) -> list[ClutterSample]:
    """``ClutterSample``s of one object from a ``TrialMonitor``'s ``Sample``s
    (``monitor.samples_from_log``). A scene of one object has no ``ClutterMonitor``
    (``build_scene`` adds one only with further objects); the trial monitor sees the same:
    the object's first body's origin, the left finger, right finger and palm touching any
    of its bodies, and the gripper touching the table."""
    return [ClutterSample(s.t, s.phase, np.asarray(s.X_WO, float)[:3, 3].reshape(1, 3).copy(),
                          np.array([[s.left_touches_object, s.right_touches_object,
                                     s.palm_touches_object]], bool),
                          bool(s.gripper_touches_table))
            for s in samples]


class ClutterMonitor(LeafSystem):
    """Outputs the positions and gripper contacts of several objects as one vector.

    .. pydrake_system::

        name: ClutterMonitor
        input_ports:
        - body_poses
        - contact_results
        - phase
        output_ports:
        - sample

    Connect ``body_poses`` and ``contact_results`` to the plant's outputs of
    those names and ``phase`` to the sequencer's. ``sample`` is [phase,
    gripper touches table, then per object x, y, z, left, right, palm] (flags
    0 or 1); an object is its model instance's first body.
    """

    def __init__(self, plant, *, gripper_instance, object_instances, table_instances,
                 palm_body_name: str = "body", left_finger_name: str = "left_finger",
                 right_finger_name: str = "right_finger"):
        super().__init__()
        self._bodies = [int(plant.GetBodyIndices(i)[0]) for i in object_instances]
        self._object_of = {int(b): k for k, inst in enumerate(object_instances)
                           for b in plant.GetBodyIndices(inst)}
        self._finger = {int(plant.GetBodyByName(left_finger_name, gripper_instance).index()): 0,
                        int(plant.GetBodyByName(right_finger_name, gripper_instance).index()): 1,
                        int(plant.GetBodyByName(palm_body_name, gripper_instance).index()): 2}
        self._table = {int(b) for t in table_instances for b in plant.GetBodyIndices(t)}
        self._geometry_body = {}  # hydroelastic contacts name geometries, not bodies
        for b in range(plant.num_bodies()):
            for gid in plant.GetCollisionGeometriesForBody(plant.get_body(BodyIndex(b))):
                self._geometry_body[gid] = b
        self._poses = self.DeclareAbstractInputPort(
            "body_poses", AbstractValue.Make([RigidTransform()]))
        self._contacts = self.DeclareAbstractInputPort(
            "contact_results", AbstractValue.Make(ContactResults()))
        self._phase = self.DeclareVectorInputPort("phase", 1)
        self.size = 2 + _PER_OBJECT * len(self._bodies)
        self.DeclareVectorOutputPort("sample", self.size, self._calc)

    def _pairs(self, contacts: ContactResults):
        for i in range(contacts.num_point_pair_contacts()):
            info = contacts.point_pair_contact_info(i)
            yield int(info.bodyA_index()), int(info.bodyB_index())
        for i in range(contacts.num_hydroelastic_contacts()):
            s = contacts.hydroelastic_contact_info(i).contact_surface()
            yield self._geometry_body.get(s.id_M()), self._geometry_body.get(s.id_N())

    def _calc(self, context, output: BasicVector):
        poses = self._poses.Eval(context)
        touch = np.zeros((len(self._bodies), 3))
        on_table = 0.0
        for a, b in self._pairs(self._contacts.Eval(context)):
            for x, y in ((a, b), (b, a)):
                if x in self._finger and y in self._object_of:
                    touch[self._object_of[y], self._finger[x]] = 1.0
                elif x in self._finger and y in self._table:
                    on_table = 1.0
        p = np.array([poses[b].translation() for b in self._bodies]).reshape(-1, 3)
        output.SetFromVector(np.concatenate([[self._phase.Eval(context)[0], on_table],
                                             np.hstack([p, touch]).ravel()]))


def add_clutter_monitor(builder, plant, *, gripper_instance, object_instances, table_instances,
                        period: float = 0.01):
    """Adds a connected ``ClutterMonitor`` and a periodic ``VectorLogSink`` of it; returns
    (monitor, logger). Connect the monitor's ``phase`` input."""
    monitor = builder.AddNamedSystem("clutter_monitor", ClutterMonitor(
        plant, gripper_instance=gripper_instance, object_instances=object_instances,
        table_instances=table_instances))
    builder.Connect(plant.get_body_poses_output_port(), monitor.GetInputPort("body_poses"))
    builder.Connect(plant.get_contact_results_output_port(),
                    monitor.GetInputPort("contact_results"))
    logger = LogVectorOutput(monitor.get_output_port(), builder, {TriggerType.kPeriodic}, period)
    logger.set_name("clutter_monitor_log")
    return monitor, logger
