"""The sequencer's grasp inputs when no planner gives them directly: a scripted grasp held
in the context (``ScriptedGrasp``), and the adapter that turns a planner's ``status`` into
``grasp_ok`` (``GraspOkFromStatus``). ``scene.build_scene`` adds whichever it needs."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import (AbstractParameterIndex, BasicVector, LeafSystem,
                                       NumericParameterIndex)

#: A numeric status (or ``grasp_ok``) at least this means "planned": the port carries 1.0
#: or 0.0, and a bool reads as one of those.
PLANNED_AT_LEAST = 0.5


def rigid_transform(X: np.ndarray) -> RigidTransform:
    """A 4x4 pose as a ``RigidTransform``."""
    X = np.asarray(X, float)
    return RigidTransform(RotationMatrix(X[:3, :3]), X[:3, 3])


class GraspOkFromStatus(LeafSystem):
    """Turns a planner's abstract ``status`` output into ``grasp_ok`` (1.0 when planned).

    .. pydrake_system::

        name: GraspOkFromStatus
        input_ports:
        - status
        output_ports:
        - grasp_ok

    A status counts as planned when it is truthy for ``is_planned`` (default:
    the value itself, or its ``code``/``name``/``status`` attribute, equals
    ``"planned"``, or it is a true bool or a number >= 0.5, ``PLANNED_AT_LEAST``).
    """

    def __init__(self, status_model: AbstractValue, is_planned=None):
        super().__init__()
        self._is_planned = is_planned or status_is_planned
        self._in = self.DeclareAbstractInputPort("status", status_model)
        self.DeclareVectorOutputPort("grasp_ok", 1, self._calc)

    def _calc(self, context, output: BasicVector):
        output.SetAtIndex(0, 1.0 if self._is_planned(self._in.Eval(context)) else 0.0)


class ScriptedGrasp(LeafSystem):
    """A fixed grasp for the sequencer, held as parameters of the context.

    .. pydrake_system::

        name: ScriptedGrasp
        output_ports:
        - X_WG
        - grasp_width
        - grasp_ok

    ``set_grasp`` changes it in a context, so one diagram serves many scripted
    trials (``sim.trial.TrialWorld``).
    """

    def __init__(self, X_WG=None, grasp_width: float = 0.0, ok: float = 1.0):
        super().__init__()
        X = RigidTransform() if X_WG is None else rigid_transform(X_WG)
        self._X = self.DeclareAbstractParameter(AbstractValue.Make(X))
        self._w_ok = self.DeclareNumericParameter(BasicVector([float(grasp_width), float(ok)]))
        self.DeclareAbstractOutputPort(
            "X_WG", lambda: AbstractValue.Make(RigidTransform()),
            lambda c, out: out.set_value(c.get_abstract_parameter(self._X).get_value()),
            {self.abstract_parameter_ticket(AbstractParameterIndex(self._X))})
        deps = {self.numeric_parameter_ticket(NumericParameterIndex(self._w_ok))}
        self.DeclareVectorOutputPort(
            "grasp_width", 1, lambda c, out: out.SetAtIndex(
                0, c.get_numeric_parameter(self._w_ok)[0]), deps)
        self.DeclareVectorOutputPort(
            "grasp_ok", 1, lambda c, out: out.SetAtIndex(
                0, c.get_numeric_parameter(self._w_ok)[1]), deps)

    def set_grasp(self, context, X_WG, grasp_width: float, ok: float = 1.0) -> None:
        """Sets the grasp (4x4 or RigidTransform) in this system's ``context``."""
        X = X_WG if isinstance(X_WG, RigidTransform) else rigid_transform(X_WG)
        context.get_mutable_abstract_parameter(self._X).set_value(X)
        context.get_mutable_numeric_parameter(self._w_ok).SetFromVector(
            [float(grasp_width), float(ok)])


def status_is_planned(status) -> bool:
    """Whether a planner status means "a grasp was planned" (see ``GraspOkFromStatus``)."""
    for attr in ("code", "name", "status"):
        if hasattr(status, attr) and not isinstance(status, (str, bytes)):
            status = getattr(status, attr)
            break
    if isinstance(status, str):
        return status.lower() == "planned"
    if isinstance(status, (bool, int, float, np.floating, np.integer)):
        return float(status) >= PLANNED_AT_LEAST
    return False
