"""GraspSequencer: executes one grasp through its phases (see ``partgrasp_drake.world.schedule``)."""

from __future__ import annotations

import logging
import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.math import SpatialVelocity
from pydrake.systems.framework import BasicVector, LeafSystem, ValueProducer

from ..world.schedule import (GraspMotion, Phase, SequencerConfig, angular_velocity_from_rpy_dot,
                        phase_name, plan_grasp_motion, pose_from_q)
from ..world.transforms import is_rigid

log = logging.getLogger(__name__)

# Periodic events need a period; the latch fires once at latch_time and then
# never again within any simulation we run.
_NEVER_AGAIN = 1e9
# Sequencer coordinates [x, y, z, roll, pitch, yaw] -> gantry chain order (GANTRY_JOINTS).
_CHAIN = np.array([0, 1, 2, 5, 4, 3])


class GraspSequencer(LeafSystem):
    """Latches a grasp once and commands the gripper through pre-grasp, approach, close, lift, hold.

    .. pydrake_system::

        name: GraspSequencer
        input_ports:
        - X_WG
        - grasp_width
        - grasp_ok (optional)
        output_ports:
        - X_WG_command
        - V_WG_command
        - wsg_position
        - phase
        - gantry_desired_state

    ``X_WG`` (RigidTransform) and ``grasp_width`` (size 1, metres) are the
    grasp: the pose of the gripper frame G in the world and the pre-grasp
    opening between the pads. They are read once, at
    ``config.latch_time``; a planner's outputs of the same names connect
    directly. If ``grasp_ok`` (size 1) is connected and below 0.5 at that
    time, or the grasp is not a finite rigid transform, the sequencer aborts:
    the gripper stays at home with its fingers open.

    ``X_WG_command`` (RigidTransform) and ``V_WG_command`` (SpatialVelocity,
    in W, about G's origin) are the commanded gripper pose and velocity, for
    ``GantryPoseController``; ``wsg_position`` (size 1) is the finger command
    for ``SchunkWsgPositionController.desired_position`` (negative while
    closing, to squeeze at the force limit); ``phase`` (size 1) is the
    current ``schedule.Phase`` code (``phase_name`` gives its name).
    ``gantry_desired_state`` (size 12) is the same command as the gantry's joint
    state ``[q, v]`` in ``gantry.GANTRY_JOINTS`` order, for
    ``plant.get_desired_state_input_port(gantry)`` directly: the planned joint
    trajectory itself, without the pose round trip of ``GantryPoseController``
    (which stays for pose commands from elsewhere).

    ``step`` (seconds, optional): the period at which ``gantry_desired_state``,
    ``wsg_position`` and ``phase`` will be read, the plant's time step. The latch
    then samples the whole motion at the times ``k * step`` at once
    (``GraspMotion.sample_many``, equal to ``sample`` bit for bit) and those
    outputs are looked up at those times, instead of three Python evaluations of
    the motion per step; at any other time they are computed as without it.
    """

    def __init__(self, config: SequencerConfig | None = None, step: float | None = None):
        super().__init__()
        if step is not None and not step > 0:
            raise ValueError(f"GraspSequencer: step must be > 0 s, got {step}")
        self._step = step
        self._config = config or SequencerConfig()
        self._config.validate()
        if not self._config.latch_time > 0:
            raise ValueError("sequencer.latch_time must be > 0 s (the grasp inputs are read then)")
        self._X_WG = self.DeclareAbstractInputPort("X_WG", AbstractValue.Make(RigidTransform()))
        self._width = self.DeclareVectorInputPort("grasp_width", 1)
        self._ok = self.DeclareVectorInputPort("grasp_ok", 1)
        # The latched GraspMotion; before the latch a placeholder (WAIT at home).
        self._motion = self.DeclareAbstractState(AbstractValue.Make(_Unlatched(self._config)))
        self.DeclarePeriodicUnrestrictedUpdateEvent(
            _NEVER_AGAIN, self._config.latch_time, self._latch)
        # The four outputs are evaluated at the same instants: the motion is sampled once
        # per (time, motion) into a cache entry that they all read.
        self._commands = self.DeclareCacheEntry(
            "commands", ValueProducer(allocate=lambda: AbstractValue.Make(()),
                                      calc=self._calc_commands),
            {self.time_ticket(), self.abstract_state_ticket(self._motion)})
        deps = {self._commands.ticket()}
        self.DeclareAbstractOutputPort("X_WG_command", lambda: AbstractValue.Make(RigidTransform()),
                                       self._calc_pose, deps)
        self.DeclareAbstractOutputPort("V_WG_command",
                                       lambda: AbstractValue.Make(SpatialVelocity()),
                                       self._calc_velocity, deps)
        self.DeclareVectorOutputPort("wsg_position", 1, self._calc_wsg, deps)
        self.DeclareVectorOutputPort("phase", 1, self._calc_phase, deps)
        self.DeclareVectorOutputPort("gantry_desired_state", 12, self._calc_gantry, deps)

    @property
    def config(self) -> SequencerConfig:
        return self._config

    def latched_motion(self, context) -> GraspMotion | None:
        """The latched grasp motion (None before the latch)."""
        m = context.get_abstract_state(self._motion).get_value()
        return None if isinstance(m, _Unlatched) else m.motion

    def _latch(self, context, state):
        X_WG = self._X_WG.Eval(context).GetAsMatrix4()
        width = float(self._width.Eval(context)[0])
        ok = float(self._ok.Eval(context)[0]) if self._ok.HasValue(context) else 1.0
        abort = False
        if not ok >= 0.5:
            log.info("sequencer: grasp_ok = %s at t = %.3f s: aborting", ok, context.get_time())
            abort = True
        elif not is_rigid(X_WG, atol=1e-4) or not np.isfinite(width):
            log.warning("sequencer: invalid grasp (X_WG not a finite rigid transform or width "
                        "not finite): aborting")
            abort = True
        motion = plan_grasp_motion(X_WG, width, self._config, aborted=abort)
        state.get_mutable_abstract_state(int(self._motion)).set_value(
            _Latched(motion, self._step, context.get_time()))

    def _calc_commands(self, context, value):
        motion = context.get_abstract_state(self._motion).get_value()
        value.set_value(motion.sample(context.get_time()))

    def _row(self, context):
        """(the abstract state, the index of now in its table or -1; ``_Unlatched``: 0)."""
        m = context.get_abstract_state(self._motion).get_value()
        return m, m.index(context.get_time())

    def _sample(self, context):
        """``(phase, q, q_dot, finger command)`` now (see ``GraspMotion.sample``)."""
        return self._commands.Eval(context)

    def _calc_pose(self, context, output):
        _, q, _, _ = self._sample(context)
        X = pose_from_q(q)
        output.set_value(RigidTransform(RotationMatrix(X[:3, :3]), X[:3, 3]))

    def _calc_velocity(self, context, output):
        _, q, q_dot, _ = self._sample(context)
        w = angular_velocity_from_rpy_dot(q[3:], q_dot[3:])
        output.set_value(SpatialVelocity(w, q_dot[:3]))

    def _calc_gantry(self, context, output: BasicVector):
        m, k = self._row(context)
        if k >= 0:
            output.SetFromVector(m.gantry[k])
            return
        _, q, q_dot, _ = self._sample(context)
        output.SetFromVector(_gantry_state(q, q_dot))

    def _calc_wsg(self, context, output: BasicVector):
        m, k = self._row(context)
        output.SetAtIndex(0, m.wsg[k] if k >= 0 else self._sample(context)[3])

    def _calc_phase(self, context, output: BasicVector):
        m, k = self._row(context)
        output.SetAtIndex(0, m.phase[k] if k >= 0 else float(self._sample(context)[0]))


def _gantry_state(q, q_dot) -> np.ndarray:
    # q = [x, y, z, roll, pitch, yaw]; the chain is x, y, z, yaw, pitch, roll.
    return np.concatenate([q[..., _CHAIN], q_dot[..., _CHAIN]], axis=-1)


class _Latched:
    """Abstract state after the latch: the motion and, with a step, its commands
    precomputed at the times ``k * step`` from the latch to past the end."""

    def __init__(self, motion: GraspMotion, step: float | None, t_latch: float):
        self.motion, self.step = motion, step
        self.first, self.times = 0, []
        if step is None:
            return
        # The simulator's periodic times are k * step (k an integer): sampled at exactly those.
        end = motion.config.end_time() + 0.1
        self.first = int(math.floor(t_latch / step))
        times = np.arange(self.first, int(math.ceil(end / step)) + 1) * step
        phase, q, q_dot, wsg = motion.sample_many(times)
        self.gantry = _gantry_state(q, q_dot)
        # Python floats: the per-step lookup compares and returns them without numpy.
        self.times, self.wsg = times.tolist(), wsg.tolist()
        self.phase = phase.astype(float).tolist()

    def sample(self, t):
        return self.motion.sample(t)

    def index(self, t: float) -> int:
        if self.step is None:
            return -1
        k = int(round(t / self.step)) - self.first
        return k if 0 <= k < len(self.times) and self.times[k] == t else -1


class _Unlatched:
    """Abstract-state placeholder before the latch: at home, fingers open (at any time)."""

    def __init__(self, config: SequencerConfig):
        self.config = config
        self.gantry = [_gantry_state(config.home_q(), np.zeros(6))]
        self.wsg, self.phase = [float(config.open_width)], [float(Phase.WAIT)]

    def sample(self, t):
        return Phase.WAIT, self.config.home_q(), np.zeros(6), self.config.open_width

    def index(self, t: float) -> int:
        return 0


__all__ = ["GraspSequencer", "Phase", "phase_name", "SequencerConfig"]
