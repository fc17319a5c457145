"""The motion of one grasp, as a function of time: phases, gripper poses, finger commands.

Pure numpy; ``systems.sequencer.GraspSequencer`` wraps it in a Drake system.

A grasp ``X_WG`` (the gripper frame G in the world, see ``gripper``) and an
opening width are executed in these phases, starting at ``latch_time``:

=================  ====================================================================
``wait``           before the grasp is latched: at the home pose, fingers wide open
``to_safe_height`` to above the pre-grasp, at the safe height, turning into the grasp
                   orientation (all rotation happens up here, clear of the object);
                   the fingers go to the grasp width
``to_pregrasp``    straight down to the pre-grasp (10 cm back along -z of G), no rotation
``approach``       along +z of G from the pre-grasp to the grasp
``close``          fingers squeeze, the gripper stays put
``lift``           straight up by ``lift_height``
``hold``           stay there (success is judged over this phase)
``done``           after the hold
``aborted``        the grasp was refused (no grasp, or invalid): stay at home, fingers open
=================  ====================================================================

Poses are interpolated in gantry coordinates ``q = [x, y, z, roll, pitch, yaw]``
(Drake's ``RollPitchYaw``; angles unwrapped to be nearest the home angles), with
a quintic time scaling so that each segment starts and ends at rest. Moving
the angles linearly keeps the pitch between its start and end values, so a
motion never crosses the roll-pitch-yaw singularity at pitch = ±90° unless the
grasp itself lies there.
"""

# No ``from __future__ import annotations``: ``SequencerConfig`` is loaded by
# ``pydrake.common.yaml.yaml_load_typed``, which needs its field types as real types.

import math
from dataclasses import dataclass, field
from enum import IntEnum

import numpy as np

from .gripper import DEFAULT_GRIPPER
from .transforms import rotation_from_rpy, rpy_from_rotation


class Phase(IntEnum):
    """Phase codes, as output by the sequencer's ``phase`` port."""

    WAIT = 0
    TO_SAFE_HEIGHT = 1
    TO_PREGRASP = 2
    APPROACH = 3
    CLOSE = 4
    LIFT = 5
    HOLD = 6
    DONE = 7
    ABORTED = 8


def phase_name(code) -> str:
    """The lower-case name of a phase code, e.g. ``phase_name(4) == "close"``."""
    try:
        return Phase(int(round(float(code)))).name.lower()
    except ValueError:
        return f"unknown({code})"


@dataclass
class PhaseDurations:
    """Seconds spent in each moving phase.

    ``to_safe_height`` 0.45 s: the gantry's PD loops settle above the pre-grasp before it
    descends (a trial simulates 3.55 s). ``to_pregrasp`` 0.5 s: a faster descent to a low
    pre-grasp overshoots into the table. Both are properties of our gantry's gains; an
    arm's controller wants its own.
    """

    to_safe_height: float = 0.45
    to_pregrasp: float = 0.5
    approach: float = 0.5
    close: float = 0.4
    lift: float = 0.6
    hold: float = 1.0


@dataclass
class SequencerConfig:
    """When and how a latched grasp is executed. Lengths in metres, angles in degrees."""

    #: The grasp inputs are read once, at this time (after the object has settled
    #: and the camera snapshot was taken).
    latch_time: float = 0.1
    home_xyz: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.45])
    #: Home orientation of G: pointing down (approach -z of W), closing along x of W.
    home_rpy_deg: list[float] = field(default_factory=lambda: [180.0, 0.0, 0.0])
    #: Height of G (world z) at which the gripper turns into the grasp orientation;
    #: the pre-grasp is used instead when it is higher.
    safe_height: float = 0.40
    #: Distance (m) back along -z of G from the grasp to the pre-grasp. The one source of
    #: the pre-grasp distance: planners read it from ``SceneConfig.sequencer``.
    pregrasp_distance: float = 0.10
    lift_height: float = 0.15
    #: Finger command (opening width, m) before the grasp is latched and after an abort.
    open_width: float = DEFAULT_GRIPPER.stroke
    #: Finger command while closing. Negative: the position error then saturates the
    #: controller's force limit (a command of 0 squeezes with only ~7 N per finger).
    close_command: float = -0.2
    #: The fingers are opened this much wider than the grasp width on the way in.
    width_margin: float = 0.0
    #: A parallel gripper is symmetric under a half turn about z of G: execute
    #: whichever of the two equivalent poses is closer to home.
    use_gripper_symmetry: bool = True
    durations: PhaseDurations = field(default_factory=PhaseDurations)

    def validate(self, where: str = "sequencer") -> None:
        """Raises ValueError naming the field when a value is out of range."""
        if not self.latch_time >= 0:
            raise ValueError(f"{where}.latch_time: expected >= 0 s, got {self.latch_time}")
        for name in ("to_safe_height", "to_pregrasp", "approach", "close", "lift", "hold"):
            v = getattr(self.durations, name)
            if not v > 0:
                raise ValueError(f"{where}.durations.{name}: expected > 0 s, got {v}")
        for name in ("pregrasp_distance", "lift_height"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"{where}.{name}: expected >= 0 m, got {getattr(self, name)}")
        for name in ("home_xyz", "home_rpy_deg"):
            if len(getattr(self, name)) != 3:
                raise ValueError(f"{where}.{name}: expected 3 values, got "
                                 f"{len(getattr(self, name))}")
        stroke = DEFAULT_GRIPPER.stroke
        if not 0 <= self.open_width <= stroke + 1e-9:
            raise ValueError(f"{where}.open_width: expected in [0, {stroke}] m, "
                             f"got {self.open_width}")

    def phase_times(self) -> dict[Phase, tuple[float, float]]:
        """Start and end time of every moving phase (absolute simulation time)."""
        d = self.durations
        out, t = {}, self.latch_time
        for phase, dt in ((Phase.TO_SAFE_HEIGHT, d.to_safe_height),
                          (Phase.TO_PREGRASP, d.to_pregrasp), (Phase.APPROACH, d.approach),
                          (Phase.CLOSE, d.close), (Phase.LIFT, d.lift), (Phase.HOLD, d.hold)):
            out[phase] = (t, t + dt)
            t += dt
        return out

    def end_time(self) -> float:
        return self.phase_times()[Phase.HOLD][1]

    def home_q(self) -> np.ndarray:
        return np.concatenate([np.asarray(self.home_xyz, float),
                               np.radians(np.asarray(self.home_rpy_deg, float))])


def unwrap_near(angles, reference) -> np.ndarray:
    """``angles`` shifted by multiples of 2π to lie within π of ``reference``."""
    a, r = np.asarray(angles, float), np.asarray(reference, float)
    return r + (a - r + math.pi) % (2 * math.pi) - math.pi


#: Within this of pitch = ±90° (cos pitch below it) roll and yaw are split as a pair.
_GIMBAL_LOCK_COS = 1e-3


def rpy_near(R, reference_rpy) -> np.ndarray:
    """Roll, pitch, yaw of rotation ``R``, each angle unwrapped to be nearest ``reference_rpy``.

    At (or very near) the gimbal lock, pitch = ±90°, only roll - yaw (pitch
    +90°) or roll + yaw (pitch -90°) is determined: it is split so that roll
    and yaw move as little as possible from the reference.
    """
    ref = np.asarray(reference_rpy, float)
    rpy = unwrap_near(rpy_from_rotation(R), ref)
    if math.cos(rpy[1]) < _GIMBAL_LOCK_COS:
        sign = 1.0 if rpy[1] > 0 else -1.0  # R depends on roll - sign * yaw only
        combo = rpy[0] - sign * rpy[2]
        ref_combo = ref[0] - sign * ref[2]
        combo = float(unwrap_near(combo, ref_combo))
        delta = (combo - ref_combo) / 2
        rpy[0], rpy[2] = ref[0] + delta, ref[2] - sign * delta
    return rpy


def q_from_pose(X_WG, reference_rpy) -> np.ndarray:
    """Gantry coordinates ``[x, y, z, roll, pitch, yaw]`` of a 4x4 pose, angles unwrapped."""
    X_WG = np.asarray(X_WG, float)
    return np.concatenate([X_WG[:3, 3], rpy_near(X_WG[:3, :3], reference_rpy)])


def pose_from_q(q) -> np.ndarray:
    X = np.eye(4)
    X[:3, :3] = rotation_from_rpy(q[3:6])
    X[:3, 3] = q[:3]
    return X


def _rate_matrix(rpy) -> np.ndarray:
    """E with w_WG = E(rpy) * d(rpy)/dt, for ``R = Rz(yaw) Ry(pitch) Rx(roll)``."""
    _, p, y = rpy
    cp, sp, cy, sy = math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([[cy * cp, -sy, 0.0], [sy * cp, cy, 0.0], [-sp, 0.0, 1.0]])


def angular_velocity_from_rpy_dot(rpy, rpy_dot) -> np.ndarray:
    """Angular velocity w_WG (in W) from the roll-pitch-yaw rates."""
    return _rate_matrix(rpy) @ np.asarray(rpy_dot, float)


def rpy_dot_from_angular_velocity(rpy, w_WG, damping: float = 1e-6) -> np.ndarray:
    """The roll-pitch-yaw rates for angular velocity ``w_WG``; finite even at the gimbal lock.

    A damped least-squares inverse: exact where the map is well conditioned,
    and the smallest rates that best give ``w_WG`` near pitch = ±90°.
    """
    E = _rate_matrix(rpy)
    return np.linalg.solve(E.T @ E + damping * np.eye(3), E.T @ np.asarray(w_WG, float))


def _quintic(tau: float) -> tuple[float, float]:
    """Smooth 0 -> 1 time scaling s(tau) with zero rate and acceleration at both ends, and ds/dtau."""
    tau = min(max(tau, 0.0), 1.0)
    return (tau ** 3 * (10 - 15 * tau + 6 * tau * tau),
            30 * tau * tau * (1 - tau) ** 2)


@dataclass(frozen=True)
class Segment:
    phase: Phase
    t0: float
    t1: float
    q0: np.ndarray
    q1: np.ndarray
    wsg: float


@dataclass(frozen=True)
class GraspMotion:
    """The latched grasp as a piecewise trajectory; ``sample(t)`` gives the commands at time t."""

    config: SequencerConfig
    X_WG: np.ndarray          #: the requested grasp
    X_WG_executed: np.ndarray  #: the grasp driven to (``X_WG`` or its half-turn twin)
    width: float
    segments: tuple[Segment, ...]
    aborted: bool = False

    def sample(self, t: float) -> tuple[Phase, np.ndarray, np.ndarray, float]:
        """``(phase, q, q_dot, finger command)`` at time ``t``."""
        cfg = self.config
        if self.aborted and t >= cfg.latch_time:
            return Phase.ABORTED, cfg.home_q(), np.zeros(6), cfg.open_width
        if t < cfg.latch_time or not self.segments:
            return Phase.WAIT, cfg.home_q(), np.zeros(6), cfg.open_width
        for seg in self.segments:
            if t < seg.t1:
                s, ds = _quintic((t - seg.t0) / (seg.t1 - seg.t0))
                q = seg.q0 + s * (seg.q1 - seg.q0)
                q_dot = (seg.q1 - seg.q0) * ds / (seg.t1 - seg.t0)
                return seg.phase, q, q_dot, seg.wsg
        last = self.segments[-1]
        return Phase.DONE, last.q1.copy(), np.zeros(6), last.wsg

    def sample_many(self, times) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``sample`` at every time of ``times`` (1-d), as arrays ``(phase[n], q[n, 6],
        q_dot[n, 6], finger command[n])``: equal to ``sample(t)`` bit for bit (the same
        floating-point operations, element by element; tested)."""
        cfg = self.config
        t = np.asarray(times, float)
        n = len(t)
        phase = np.full(n, int(Phase.WAIT), np.int64)
        q = np.tile(cfg.home_q(), (n, 1))
        q_dot = np.zeros((n, 6))
        wsg = np.full(n, float(cfg.open_width))
        after = t >= cfg.latch_time
        if self.aborted:
            phase[after] = int(Phase.ABORTED)
            return phase, q, q_dot, wsg
        if not self.segments:
            return phase, q, q_dot, wsg
        todo = after.copy()
        for seg in self.segments:
            k = np.flatnonzero(todo & (t < seg.t1))
            todo[k] = False
            # _quintic, vectorised: the powers as Python's float power (libm pow, which
            # differs from numpy's square in the last bit now and then), the rest the same
            # operations in the same order.
            tau = np.minimum(np.maximum((t[k] - seg.t0) / (seg.t1 - seg.t0), 0.0), 1.0)
            tl = tau.tolist()
            s = np.array([x ** 3 for x in tl]) * (10 - 15 * tau + 6 * tau * tau)
            ds = 30 * tau * tau * np.array([(1 - x) ** 2 for x in tl])
            dq = seg.q1 - seg.q0
            phase[k] = int(seg.phase)
            q[k] = seg.q0 + s[:, None] * dq
            q_dot[k] = dq * ds[:, None] / (seg.t1 - seg.t0)
            wsg[k] = seg.wsg
        last = self.segments[-1]
        phase[todo], q[todo], q_dot[todo], wsg[todo] = int(Phase.DONE), last.q1, 0.0, last.wsg
        return phase, q, q_dot, wsg


def plan_grasp_motion(X_WG, width: float, config: SequencerConfig,
                      aborted: bool = False) -> GraspMotion:
    """The phases of executing grasp ``X_WG`` (4x4) with pre-grasp opening ``width``."""
    cfg = config
    X_WG = np.asarray(X_WG, float)
    home = cfg.home_q()
    if aborted:
        return GraspMotion(cfg, X_WG, X_WG, float(width), (), aborted=True)
    candidates = [X_WG]
    if cfg.use_gripper_symmetry:
        flip = np.diag([-1.0, -1.0, 1.0, 1.0])  # half turn about z of G
        candidates.append(X_WG @ flip)
    qs = [q_from_pose(X, home[3:]) for X in candidates]
    k = int(np.argmin([np.max(np.abs(q[3:] - home[3:])) for q in qs]))
    X_exec, q_grasp = candidates[k], qs[k]

    z_G = X_exec[:3, 2]
    q_pre = q_grasp.copy()
    q_pre[:3] = X_exec[:3, 3] - cfg.pregrasp_distance * z_G
    q_safe = q_pre.copy()
    q_safe[2] = max(cfg.safe_height, q_pre[2])
    q_lift = q_grasp.copy()
    q_lift[2] += cfg.lift_height

    w_open = float(np.clip(width + cfg.width_margin, 0.0, DEFAULT_GRIPPER.stroke))
    times = cfg.phase_times()
    legs = [(Phase.TO_SAFE_HEIGHT, home, q_safe, w_open),
            (Phase.TO_PREGRASP, q_safe, q_pre, w_open),
            (Phase.APPROACH, q_pre, q_grasp, w_open),
            (Phase.CLOSE, q_grasp, q_grasp, cfg.close_command),
            (Phase.LIFT, q_grasp, q_lift, cfg.close_command),
            (Phase.HOLD, q_lift, q_lift, cfg.close_command)]
    segments = tuple(Segment(ph, *times[ph], a.copy(), b.copy(), w) for ph, a, b, w in legs)
    return GraspMotion(cfg, X_WG, X_exec, float(width), segments)
