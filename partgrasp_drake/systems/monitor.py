"""TrialMonitor: poses, finger opening and contacts during a grasp trial, logged in the Context.

The monitor is stateless: its ``sample`` output is a vector (``SAMPLE_SIZE``)
computed from the plant's outputs; ``add_trial_monitor`` logs it periodically
with a ``VectorLogSink``, whose log lives in the root context, and
``samples_from_log`` turns that log into ``Sample``s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.plant import ContactResults, MultibodyPlant
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.framework import BasicVector, LeafSystem, TriggerType
from pydrake.systems.primitives import LogVectorOutput, VectorLog

#: Layout of the ``sample`` vector: phase, X_WO (16, row-major), X_WG (16), finger
#: width, the five contact flags of ``Sample`` (0 or 1) in their field order, then one
#: gripper-object contact point in W (3; NaN when none touches).
_FLAGS = ("left_touches_object", "right_touches_object", "palm_touches_object",
          "gripper_touches_table", "object_touches_table")
SAMPLE_SIZE = 1 + 16 + 16 + 1 + len(_FLAGS) + 3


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
    #: A point (W) where the gripper touches the object (the first such contact found;
    #: None when none does).
    touch_point: np.ndarray | None = None

    @property
    def gripper_touches_object(self) -> bool:
        return self.left_touches_object or self.right_touches_object or self.palm_touches_object

    @property
    def object_between_pads(self) -> bool:
        """Both fingers touch the object."""
        return self.left_touches_object and self.right_touches_object


def samples_from_log(log: VectorLog) -> list[Sample]:
    """The ``Sample``s of a monitor's log (``VectorLogSink.FindLog(root_context)``)."""
    times, data = log.sample_times(), log.data()
    out = []
    for k, t in enumerate(times):
        v = data[:, k]
        out.append(Sample(float(t), int(round(v[0])), v[1:17].reshape(4, 4).copy(),
                          v[17:33].reshape(4, 4).copy(), float(v[33]),
                          *(bool(f > 0.5) for f in v[34:34 + len(_FLAGS)]),
                          _point(v[34 + len(_FLAGS):37 + len(_FLAGS)])))
    return out


def _point(v):
    return None if not np.all(np.isfinite(v)) else np.array(v, float)


class TrialMonitor(LeafSystem):
    """Outputs one ``Sample`` of the trial as a vector; log it with ``add_trial_monitor``.

    .. pydrake_system::

        name: TrialMonitor
        input_ports:
        - body_poses
        - contact_results
        - gripper_state
        - phase
        output_ports:
        - sample

    Connect ``body_poses`` and ``contact_results`` to the plant's outputs of
    those names, ``gripper_state`` to the gripper instance's state [q0, q1,
    v0, v1] and ``phase`` to the sequencer's. Contacts are classified by
    body: the gripper's palm and fingers, the object's bodies, the table's
    (``table_instance`` may be one model instance or several). ``sample`` is
    laid out as described at ``SAMPLE_SIZE``; the time is the log's.
    """

    def __init__(self, plant: MultibodyPlant, *, gripper_instance, object_instance,
                 table_instance, palm_body_name: str = "body",
                 left_finger_name: str = "left_finger", right_finger_name: str = "right_finger"):
        super().__init__()
        self._object_body = plant.GetBodyIndices(object_instance)[0]
        self._palm = plant.GetBodyByName(palm_body_name, gripper_instance).index()
        self._left = plant.GetBodyByName(left_finger_name, gripper_instance).index()
        self._right = plant.GetBodyByName(right_finger_name, gripper_instance).index()
        self._gripper = {self._palm, self._left, self._right}
        self._object = set(plant.GetBodyIndices(object_instance))
        tables = table_instance if isinstance(table_instance, (list, tuple)) else [table_instance]
        self._table = {b for t in tables for b in plant.GetBodyIndices(t)}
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
        self.DeclareVectorOutputPort("sample", SAMPLE_SIZE, self._calc)
        # What each body is, by plain int index (hashing BodyIndex objects per contact, per
        # sample, was most of the monitor's cost): _LEFT, _RIGHT, _PALM, _TABLE, _OBJECT or 0.
        self._kind = [0] * plant.num_bodies()
        for b in self._table:
            self._kind[int(b)] = _TABLE
        for b in self._object:
            self._kind[int(b)] = _OBJECT
        for b, k in ((self._palm, _PALM), (self._left, _LEFT), (self._right, _RIGHT)):
            self._kind[int(b)] = k
        self._geometry_kind = {g: self._kind[int(b)] for g, b in self._geometry_body.items()}
        self._i_object, self._i_palm = int(self._object_body), int(self._palm)

    def _kinds(self, contacts: ContactResults):
        """(kind of A, kind of B, a contact point in W) of every contact."""
        kind = self._kind
        for i in range(contacts.num_point_pair_contacts()):
            info = contacts.point_pair_contact_info(i)
            yield kind[int(info.bodyA_index())], kind[int(info.bodyB_index())], info.contact_point
        for i in range(contacts.num_hydroelastic_contacts()):
            surface = contacts.hydroelastic_contact_info(i).contact_surface()
            yield (self._geometry_kind.get(surface.id_M(), 0),
                   self._geometry_kind.get(surface.id_N(), 0), surface.centroid)

    def _calc(self, context, output: BasicVector):
        # The same flags as classifying each contact both ways round (x touches y):
        # y the object: x a finger, the palm or the table; y the table: x the gripper.
        left = right = palm = gripper_table = object_table = False
        touch = None
        for a, b, point in self._kinds(self._contacts.Eval(context)):
            for x, y in ((a, b), (b, a)):
                if y == _OBJECT:
                    if x == _LEFT:
                        left = True
                    elif x == _RIGHT:
                        right = True
                    elif x == _PALM:
                        palm = True
                    elif x == _TABLE:
                        object_table = True
                    if touch is None and x in _GRIPPER:
                        touch = point  # a bound method: called only for the one kept
                elif y == _TABLE and x in _GRIPPER:
                    gripper_table = True
        poses = self._poses.Eval(context)
        q = self._gripper_state.Eval(context)
        v = np.empty(SAMPLE_SIZE)
        v[0] = self._phase.Eval(context)[0]
        v[1:17] = poses[self._i_object].GetAsMatrix4().ravel()
        v[17:33] = poses[self._i_palm].GetAsMatrix4().ravel()
        v[33] = q[1] - q[0]
        v[34:34 + len(_FLAGS)] = (left, right, palm, gripper_table, object_table)
        v[34 + len(_FLAGS):] = np.nan if touch is None else touch()
        output.SetFromVector(v)


# Body kinds of TrialMonitor._kind (0: anything else).
_LEFT, _RIGHT, _PALM, _TABLE, _OBJECT = 1, 2, 3, 4, 5
_GRIPPER = (_LEFT, _RIGHT, _PALM)


def add_trial_monitor(builder, plant, *, gripper_instance, object_instance, table_instance,
                      period: float = 0.01):
    """Adds a connected ``TrialMonitor`` and a ``VectorLogSink`` sampling it every ``period``
    seconds (from t = 0); returns (monitor, logger). Connect the monitor's ``phase`` input."""
    monitor = builder.AddNamedSystem("trial_monitor", TrialMonitor(
        plant, gripper_instance=gripper_instance, object_instance=object_instance,
        table_instance=table_instance))
    builder.Connect(plant.get_body_poses_output_port(), monitor.GetInputPort("body_poses"))
    builder.Connect(plant.get_contact_results_output_port(),
                    monitor.GetInputPort("contact_results"))
    builder.Connect(plant.get_state_output_port(gripper_instance),
                    monitor.GetInputPort("gripper_state"))
    # Periodic only: a forced publish (e.g. at initialization) would log t = 0 twice.
    logger = LogVectorOutput(monitor.get_output_port(), builder, {TriggerType.kPeriodic}, period)
    logger.set_name("trial_monitor_log")
    return monitor, logger
