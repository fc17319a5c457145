"""ArmGraspSequencer: executes one grasp with the arm, through the phases of
``world.schedule`` (``arm_motion`` plans the joint trajectories)."""

from __future__ import annotations

import logging
import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.perception import PointCloud
from pydrake.systems.framework import BasicVector, LeafSystem

from ..world.schedule import Phase, SequencerConfig
from ..world.transforms import is_rigid
from .arm_motion import ArmMotion, arm_sequencer_config, plan_arm_motion

log = logging.getLogger(__name__)

_NEVER_AGAIN = 1e9
#: Points this close above the table (m) are the table's, not obstacles of the first move.
TABLE_MARGIN = 0.005


class ArmGraspSequencer(LeafSystem):
    """Latches a grasp once and drives the arm's joints through pre-grasp, approach, close,
    lift and hold.

    .. pydrake_system::

        name: ArmGraspSequencer
        input_ports:
        - X_WG
        - grasp_width
        - grasp_ok (optional)
        - point_cloud (optional)
        output_ports:
        - arm_desired_state
        - wsg_position
        - phase

    The inputs are those of ``GraspSequencer`` and are read once, at
    ``config.latch_time``. At the latch the motion is planned by IK
    (``arm_motion.plan_arm_motion``, on ``kinematics``: an ``ArmKinematics`` of the
    arm in the scene). With ``grasp_ok`` below 0.5, an invalid grasp or one the arm
    cannot reach, the sequencer aborts: the arm stays home, the fingers open.
    ``point_cloud`` (a Drake ``PointCloud`` in W, e.g. the planner's snapshot), read at
    the latch too: its points more than ``TABLE_MARGIN`` above the table (the
    kinematics' ``table_z``) are what the first move keeps the hand and arm clear of
    (``arm_motion.first_move``); unconnected, the first move goes straight in joint space.

    ``arm_desired_state`` (size 2n: ``[q, v]`` of the arm's n joints) is for
    ``plant.get_desired_state_input_port(arm)``; ``wsg_position`` (size 1) for
    ``SchunkWsgPositionController.desired_position``; ``phase`` (size 1) the current
    ``schedule.Phase`` code. The commands are sampled at the times ``k * step`` (the
    plant's step) once, at the latch, and looked up there; at other times computed.

    ``config`` is the scene's sequencer config; ``move_time`` (s) replaces its
    ``durations.to_safe_height`` (``self.config`` is the result);
    ``waypoint_spacing`` (m) spaces the IK waypoints of the straight moves.
    """

    def __init__(self, kinematics, config: SequencerConfig | None = None, *,
                 move_time: float = 2.0, waypoint_spacing: float = 0.02,
                 step: float | None = None):
        super().__init__()
        if step is not None and not step > 0:
            raise ValueError(f"ArmGraspSequencer: step must be > 0 s, got {step}")
        config = config or SequencerConfig()
        config.validate()
        if not config.latch_time > 0:
            raise ValueError("sequencer.latch_time must be > 0 s (the grasp inputs are read then)")
        self._config = arm_sequencer_config(config, move_time)
        self._kinematics, self._spacing, self._step = kinematics, waypoint_spacing, step
        n = kinematics.num_positions
        self._n = n
        self._X_WG = self.DeclareAbstractInputPort("X_WG", AbstractValue.Make(RigidTransform()))
        self._width = self.DeclareVectorInputPort("grasp_width", 1)
        self._ok = self.DeclareVectorInputPort("grasp_ok", 1)
        self._cloud = self.DeclareAbstractInputPort("point_cloud",
                                                    AbstractValue.Make(PointCloud()))
        self._motion = self.DeclareAbstractState(AbstractValue.Make(_Table(
            _home_motion(kinematics, self._config), None, 0.0)))
        self.DeclarePeriodicUnrestrictedUpdateEvent(_NEVER_AGAIN, self._config.latch_time,
                                                    self._latch)
        deps = {self.time_ticket(), self.abstract_state_ticket(self._motion)}
        self.DeclareVectorOutputPort("arm_desired_state", 2 * n, self._calc_state, deps)
        self.DeclareVectorOutputPort("wsg_position", 1, self._calc_wsg, deps)
        self.DeclareVectorOutputPort("phase", 1, self._calc_phase, deps)

    @property
    def config(self) -> SequencerConfig:
        """The sequencer config the arm runs (``move_time`` in ``to_safe_height``)."""
        return self._config

    def latched_motion(self, context) -> ArmMotion | None:
        """The latched motion (None before the latch)."""
        table = context.get_abstract_state(self._motion).get_value()
        return table.motion if table.latched else None

    def _latch(self, context, state):
        X_WG = self._X_WG.Eval(context).GetAsMatrix4()
        width = float(self._width.Eval(context)[0])
        ok = float(self._ok.Eval(context)[0]) if self._ok.HasValue(context) else 1.0
        abort = False
        if not ok >= 0.5:
            log.info("arm sequencer: grasp_ok = %s at t = %.3f s: aborting", ok,
                     context.get_time())
            abort = True
        elif not is_rigid(X_WG, atol=1e-4) or not np.isfinite(width):
            log.warning("arm sequencer: invalid grasp: aborting")
            abort = True
        motion = plan_arm_motion(self._kinematics, X_WG, width, self._config,
                                 waypoint_spacing=self._spacing, aborted=abort,
                                 obstacles=None if abort else self._obstacles(context))
        state.get_mutable_abstract_state(int(self._motion)).set_value(
            _Table(motion, self._step, context.get_time(), latched=True))

    def _obstacles(self, context):
        """The ``point_cloud`` input's finite points above the table (None unconnected)."""
        if not self._cloud.HasValue(context):
            return None
        p = np.asarray(self._cloud.Eval(context).xyzs(), float).T
        p = p[np.isfinite(p).all(axis=1)]
        z = getattr(self._kinematics, "table_z", None)
        return p if z is None else p[p[:, 2] > z + TABLE_MARGIN]

    def _row(self, context):
        table = context.get_abstract_state(self._motion).get_value()
        return table, table.index(context.get_time())

    def _calc_state(self, context, output: BasicVector):
        table, k = self._row(context)
        if k >= 0:
            output.SetFromVector(table.state[k])
            return
        _, q, q_dot, _ = table.motion.sample(context.get_time())
        output.SetFromVector(np.concatenate([q, q_dot]))

    def _calc_wsg(self, context, output: BasicVector):
        table, k = self._row(context)
        output.SetAtIndex(0, table.wsg[k] if k >= 0 else
                          table.motion.sample(context.get_time())[3])

    def _calc_phase(self, context, output: BasicVector):
        table, k = self._row(context)
        output.SetAtIndex(0, table.phase[k] if k >= 0 else
                          float(table.motion.sample(context.get_time())[0]))


def _home_motion(kinematics, config: SequencerConfig) -> ArmMotion:
    """Before the latch: at home, fingers open."""
    home = np.asarray(kinematics.home, float)
    X = kinematics.fk(home)
    return ArmMotion(config=config, home=home, X_WG=X, X_WG_executed=X,
                     width=float(config.open_width))


class _Table:
    """Abstract state: a motion and, with a step, its commands at the times ``k * step``
    from ``t0`` to past its end (before the latch: one row, at home)."""

    def __init__(self, motion: ArmMotion, step: float | None, t0: float,
                 latched: bool = False):
        self.motion, self.step, self.latched = motion, step, latched
        if not latched:
            phase, q, q_dot, wsg = motion.sample_many([0.0])
            self.first, self.times = 0, None
        elif step is None:
            self.first, self.times = 0, []
            return
        else:
            self.first = int(math.floor(t0 / step))
            times = np.arange(self.first, int(math.ceil((motion.end_time() + 0.1) / step)) + 1)
            times = times * step
            phase, q, q_dot, wsg = motion.sample_many(times)
            self.times = times.tolist()
        self.state = np.concatenate([q, q_dot], axis=1)
        self.wsg, self.phase = wsg.tolist(), phase.astype(float).tolist()

    def index(self, t: float) -> int:
        if self.times is None:
            return 0  # before the latch: the one row, whatever the time
        if not self.times:
            return -1
        k = int(round(t / self.step)) - self.first
        return k if 0 <= k < len(self.times) and self.times[k] == t else -1


__all__ = ["ArmGraspSequencer", "Phase"]
