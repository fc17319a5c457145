"""The motion of one grasp executed by the arm: joint trajectories through IK keyframes.

The phases are those of ``world.schedule`` (``Phase``); what differs from the gantry is
that the arm moves its joints. ``plan_arm_motion`` solves, with ``reach.ik.ArmKinematics``:

- the grasp, its pre-grasp and its lift (``ArmKinematics.reach``; the grasp or its half-
  turn twin, whichever is reachable and nearer home in joint space), with the straight
  approach along +z of G and lift along +z of W as IK waypoints ``arm.waypoint_spacing``
  apart, chained from the grasp's solution so that the arm keeps one configuration along
  them (a twin whose straight moves have waypoints first; keyframes alone, moved between
  in joint space, only when neither twin's have);
- the straight move down from above the pre-grasp, the same way;
- the first move (home to above the pre-grasp, at ``sequencer.safe_height`` or, if that
  is out of reach, 5 to 10 cm above the pre-grasp; a side grasp near the base may have
  nothing above its pre-grasp in reach, and then the arm goes to the pre-grasp
  directly), straight in joint space, in ``arm.move_time``.

Each segment follows a cubic spline through its waypoints (continuous velocities and
accelerations), with the quintic time scaling of the gantry (at rest at both ends). A
phase that would drive a joint faster than 1/1.1 of its velocity limit lasts as long as
it takes not to: the motion's ``config`` has the longer durations, and every later phase
starts that much later (``ArmMotion.end_time``).

A grasp that the arm cannot reach gives an aborted motion (``unreachable``): the arm stays
home.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, replace

import numpy as np

from ..world.gripper import DEFAULT_GRIPPER
from ..world.schedule import Phase, SequencerConfig
from ..reach.ik import grasp_poses

log = logging.getLogger(__name__)


def arm_sequencer_config(config: SequencerConfig, move_time: float) -> SequencerConfig:
    """The sequencer config the arm runs: ``config`` with the first move lasting
    ``move_time`` (``durations.to_safe_height``)."""
    return replace(config, durations=replace(config.durations, to_safe_height=move_time))


@dataclass(frozen=True)
class ArmSegment:
    """One phase's joint path: a cubic spline (not-a-knot: continuous accelerations)
    through the waypoints ``path`` at evenly spaced path parameters s in [0, 1]."""

    phase: Phase
    t0: float
    t1: float
    path: np.ndarray   #: (m, n) joint positions from start to end
    wsg: float

    def __post_init__(self):
        from scipy.interpolate import CubicSpline

        spline = None if len(self.path) < 2 else CubicSpline(
            np.linspace(0.0, 1.0, len(self.path)), self.path, axis=0, bc_type="not-a-knot")
        object.__setattr__(self, "_spline", spline)

    def at(self, s):
        """Joint positions and their derivatives with respect to s at ``s`` (k,)."""
        if self._spline is None:
            return np.tile(self.path[0], (len(s), 1)), np.zeros((len(s), self.path.shape[1]))
        return self._spline(s), self._spline(s, 1)


@dataclass(frozen=True)
class ArmMotion:
    """A latched grasp as joint trajectories; ``sample_many(times)`` gives the commands."""

    config: SequencerConfig
    home: np.ndarray
    X_WG: np.ndarray
    X_WG_executed: np.ndarray
    width: float
    segments: tuple = ()
    aborted: bool = False
    #: Aborted because the arm cannot reach the grasp (its pre-grasp or lift).
    unreachable: bool = False

    def sample(self, t: float):
        """``(phase, q, q_dot, finger command)`` at time ``t``."""
        phase, q, q_dot, wsg = self.sample_many([t])
        return Phase(int(phase[0])), q[0], q_dot[0], float(wsg[0])

    def sample_many(self, times):
        """``sample`` at each of ``times``: arrays (phase[k], q[k, n], q_dot[k, n], wsg[k])."""
        cfg, t = self.config, np.asarray(times, float)
        k, n = len(t), len(self.home)
        phase = np.full(k, int(Phase.WAIT), np.int64)
        q, q_dot = np.tile(self.home, (k, 1)), np.zeros((k, n))
        wsg = np.full(k, float(cfg.open_width))
        after = t >= cfg.latch_time
        if self.aborted or not self.segments:
            phase[after] = int(Phase.ABORTED) if self.aborted else int(Phase.WAIT)
            return phase, q, q_dot, wsg
        todo = after.copy()
        for seg in self.segments:
            i = np.flatnonzero(todo & (t < seg.t1))
            todo[i] = False
            dt = seg.t1 - seg.t0
            tau = np.clip((t[i] - seg.t0) / dt, 0.0, 1.0)
            s = tau ** 3 * (10 - 15 * tau + 6 * tau * tau)
            ds = 30 * tau * tau * (1 - tau) ** 2 / dt
            phase[i], wsg[i] = int(seg.phase), seg.wsg
            q_s, dq_ds = seg.at(s)
            q[i], q_dot[i] = q_s, dq_ds * ds[:, None]
        last = self.segments[-1]
        phase[todo], q[todo], wsg[todo] = int(Phase.DONE), last.path[-1], last.wsg
        return phase, q, q_dot, wsg

    def end_time(self) -> float:
        return self.config.end_time()


def plan_arm_motion(kinematics, X_WG, width: float, config: SequencerConfig, *,
                    waypoint_spacing: float = 0.02, aborted: bool = False,
                    obstacles=None, gripper=DEFAULT_GRIPPER) -> ArmMotion:
    """The arm's motion for grasp ``X_WG`` (4x4) with pre-grasp opening ``width`` (see the
    module doc); ``config`` is the arm's sequencer config (``arm_sequencer_config``).
    ``obstacles`` (N, 3): observed points in W (above the table) that the first move must
    keep the hand and the arm clear of (``first_move``); None: not checked."""
    X_WG = np.asarray(X_WG, float)
    home = np.asarray(kinematics.home, float)
    base = dict(config=config, home=home, X_WG=X_WG, X_WG_executed=X_WG, width=float(width))
    if aborted:
        return ArmMotion(**base, aborted=True)
    twins = [X_WG]
    if config.use_gripper_symmetry:
        twins.append(X_WG @ np.diag([-1.0, -1.0, 1.0, 1.0]))
    best = None
    # Straight approach and lift first (what the planner's reach check asks when its
    # ``ReachabilityConfig.line_spacing`` is set); keyframes alone when no twin has them.
    for spacing in (waypoint_spacing, None):
        for X in twins:
            r = kinematics.reach(X, config.pregrasp_distance, config.lift_height,
                                 seeds=[home], line_spacing=spacing)
            if r is not None:
                cost = float(np.max(np.abs(r.grasp - home)))
                if best is None or cost < best[0]:
                    best = (cost, X, r)
        if best is not None:
            break
    if best is None:
        log.info("arm: the grasp at %s is out of reach: aborting", X_WG[:3, 3].round(3))
        return ArmMotion(**base, aborted=True, unreachable=True)
    _, X_exec, r = best
    poses = grasp_poses(X_exec, config.pregrasp_distance, config.lift_height)
    step = waypoint_spacing
    approach, lift = r.approach, r.lift_path
    q_pre = approach[-1] if approach is not None else r.pregrasp
    descent, above = None, None
    z_pre = poses["pregrasp"][2, 3]
    heights = () if z_pre >= config.safe_height else (
        config.safe_height, 0.5 * (config.safe_height + z_pre), z_pre + 0.10, z_pre + 0.05)
    if not heights:  # the pre-grasp is above the safe height: no descent
        above, descent = q_pre, np.array([q_pre])
    for height in heights:
        if height <= z_pre:
            continue
        X_above = poses["pregrasp"].copy()
        X_above[2, 3] = height
        descent = kinematics.line(poses["pregrasp"], X_above, q_pre, step)
        if descent is not None:
            above = descent[-1]
            break
    if approach is None or lift is None:
        log.warning("arm: a straight move has no IK waypoints; moving between keyframes")
        approach = np.array([r.grasp, r.pregrasp]) if approach is None else approach
        lift = np.array([r.grasp, r.lift]) if lift is None else lift
    if descent is None:
        log.info("arm: no pose above the pre-grasp in reach: going to the pre-grasp directly")
        above, descent = q_pre, np.array([q_pre])
    w_open = float(np.clip(width + config.width_margin, 0.0, gripper.stroke))
    first = first_move(kinematics, home, above, config.safe_height, obstacles, gripper,
                       w_open)
    legs = [(Phase.TO_SAFE_HEIGHT, first, w_open),
            (Phase.TO_PREGRASP, descent[::-1], w_open),
            (Phase.APPROACH, approach[::-1], w_open),
            (Phase.CLOSE, approach[:1], config.close_command),
            (Phase.LIFT, lift, config.close_command),
            (Phase.HOLD, lift[-1:], config.close_command)]
    config = _paced(kinematics, config, legs)
    times = config.phase_times()
    segments = tuple(ArmSegment(ph, *times[ph], np.asarray(path, float), w)
                     for ph, path, w in legs)
    return ArmMotion(**{**base, "config": config, "X_WG_executed": X_exec},
                     segments=segments)


#: How close (m) the first move may bring the hand or an arm link to an observed point.
FIRST_MOVE_CLEARANCE = 0.01
#: Samples of a first move checked against the observed points.
_FIRST_MOVE_SAMPLES = 40
#: How far (m) back from the grasp a first move may end before going on to the descent.
RETREATS = (0.10, 0.15)
#: How far (0: home's, 1: the descent's) the hand has turned at a via at the safe height.
TURNED_VIAS = (0.5, 0.75, 0.0)


def first_move(kinematics, home, above, safe_height: float, obstacles, gripper,
               width: float) -> np.ndarray:
    """The waypoints of the move from ``home`` to ``above`` (joint positions: the start of
    the descent to the pre-grasp). Straight in joint space when that keeps the open hand
    (``gripper``'s boxes at ``width``) and the arm's links ``FIRST_MOVE_CLEARANCE`` clear
    of ``obstacles``; else through the first of these poses of G from which the path is
    clear: the descent's start raised to ``safe_height``, moved back from the grasp (-z
    of G) by ``RETREATS``, or at ``safe_height`` above it with the hand turned
    ``TURNED_VIAS`` of the way from home's orientation to the descent's. A
    descent that starts below the object's top (a side grasp whose column above the
    pre-grasp is out of reach higher up) otherwise swings the fingers through the object;
    when none is clear, the straight move stands."""
    home, above = np.asarray(home, float), np.asarray(above, float)
    direct = np.array([home, above])
    pts = None if obstacles is None else np.asarray(obstacles, float).reshape(-1, 3)
    if pts is None or not len(pts) or path_clear(kinematics, direct, pts, gripper, width):
        return direct
    from scipy.spatial.transform import Rotation, Slerp

    X_above, X_home = kinematics.fk(above), kinematics.fk(home)
    vias = []
    low = X_above[2, 3] < safe_height
    if low:
        vias.append(_moved(X_above, X_above[:3, :3], z=safe_height))
    for d in RETREATS:
        vias.append(_moved(X_above, X_above[:3, :3], back=d))
    if low:  # the hand turned part of the way from home's orientation, high above
        turn = Slerp([0.0, 1.0], Rotation.from_matrix([X_home[:3, :3], X_above[:3, :3]]))
        for t in TURNED_VIAS:
            vias.append(_moved(X_above, turn([t]).as_matrix()[0], z=safe_height))
    for X in vias:
        q = kinematics.solve(X, [above, home])
        if q is None:
            continue
        path = np.array([home, q, above])
        if path_clear(kinematics, path, pts, gripper, width):
            return path
    log.info("arm: no clear first move to above the pre-grasp found: moving straight")
    return direct



def _moved(X, R, z=None, back: float = 0.0) -> np.ndarray:
    """A pose with orientation ``R`` at ``X``'s position moved ``back`` along -z of ``X``,
    at height ``z`` (None: as it is)."""
    out = np.eye(4)
    out[:3, :3] = R
    out[:3, 3] = X[:3, 3] - back * X[:3, 2]
    if z is not None:
        out[2, 3] = z
    return out


def path_clear(kinematics, path, points, gripper, width: float,
               clearance: float = FIRST_MOVE_CLEARANCE) -> bool:
    """Whether the spline through ``path`` (as ``ArmSegment`` runs it) keeps the hand
    (``gripper``'s boxes at ``width``, posed by forward kinematics) and the arm's links
    (``kinematics.hits_points``) ``clearance`` from ``points`` (N, 3, W) at every one of
    ``_FIRST_MOVE_SAMPLES`` samples."""
    q, _ = ArmSegment(Phase.TO_SAFE_HEIGHT, 0.0, 1.0, np.asarray(path, float), 0.0).at(
        np.linspace(0.0, 1.0, _FIRST_MOVE_SAMPLES))
    boxes = gripper.boxes(gripper.clip_width(width))
    for qi in q:
        X = kinematics.fk(qi)
        p_G = (points - X[:3, 3]) @ X[:3, :3]
        if any(b.contains(p_G, clearance).any() for b in boxes):
            return False
        if kinematics.hits_points(qi, points, clearance):
            return False
    return True


#: The moving phases and their ``PhaseDurations`` fields.
_MOVES = {Phase.TO_SAFE_HEIGHT: "to_safe_height", Phase.TO_PREGRASP: "to_pregrasp",
          Phase.APPROACH: "approach", Phase.LIFT: "lift"}


def _paced(kinematics, config: SequencerConfig, legs, margin: float = 1.1):
    """``config`` with each moving phase lasting at least the time in which its path keeps
    every joint within ``1/margin`` of its velocity limit (the quintic time scaling peaks
    at 15/8 of the mean rate); unchanged where the configured durations are enough."""
    vmax = kinematics.plant.GetVelocityUpperLimits()
    if not np.all(np.isfinite(vmax) & (vmax > 0)):
        return config
    s = np.linspace(0.0, 1.0, 101)
    longer = {}
    for phase, path, _ in legs:
        name = _MOVES.get(phase)
        if name is None or len(path) < 2:
            continue
        _, dq_ds = ArmSegment(phase, 0.0, 1.0, np.asarray(path, float), 0.0).at(s)
        needed = float(margin * 1.875 * np.max(np.abs(dq_ds) / vmax))
        if needed > getattr(config.durations, name):
            longer[name] = needed
    return replace(config, durations=replace(config.durations, **longer)) if longer else config
