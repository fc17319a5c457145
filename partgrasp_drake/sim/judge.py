"""The verdict on one grasp trial, from the trial monitor's samples (pure numpy).

``judge`` fills a ``TrialResult``. A trial succeeds when the object is
raised by at least ``min_lift`` (10 cm) and stays between the pads (touching
both fingers) at every monitor sample of the 1 s hold. Otherwise
``failure_reason`` is the first of these that applies:

=========================  ==============================================================
``simulation_error``       the simulator raised (e.g. the contact solver failed)
``no_grasp``               the sequencer refused the grasp (``grasp_ok`` < 0.5 or an
                           invalid ``X_WG``): the gripper stayed home
``object_unstable``        the object moved by itself (> ``unstable_distance``) before the
                           grasp was latched: it does not rest stably where it was put
``collision_with_table``   the gripper touched the table before closing (on the way in)
``collision_on_approach``  only with ``TrialCriteria.push_fails``: the object was pushed
                           before closing (see below)
``missed``                 when closing ended, the object was not between the pads, and
                           it was not lifted and held after (one pad's contact missing at
                           the last close sample does not fail a held object)
``jammed``                 both fingers touch the object but closed by less than
                           ``min_closure`` from their opening: not held between the pads
``dropped``                at the end of the hold the object was no longer between the pads
``slipped``                the object stayed in the hand but was raised by less than
                           ``min_lift`` or lost contact with a finger during the hold
``unreachable``            ``robot: arm`` only (set by ``sim.trial``): the arm's sequencer
                           found no IK solution for the grasp, its pre-grasp or its lift
``arm_collision``          ``robot: arm`` only (set by ``sim.trial``): the trial failed and
                           an arm link (not the gripper) touched the object or the table
=========================  ==============================================================

A push before closing -- the object moved by more than ``approach_distance`` or
``approach_angle_deg`` from where it rested, while only the gripper moves -- is recorded
(``pushed_before_close``, with the largest ``push_distance`` and ``push_angle_deg``) and the
trial goes on: success is lifted and held, as grasping benchmarks count it (VGN, GIGA),
whatever the approach did. ``TrialCriteria(push_fails=True)`` is the stricter protocol that
fails the trial there (``collision_on_approach``). A touch that does not move the object is
recorded too (``touched_object_before_close``). The lift height is measured from where the
object rested when the grasp was latched.
"""


from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

import numpy as np

from ..world.schedule import Phase, phase_name
from ..world.transforms import invert, rotation_angle

FAILURE_REASONS = ("simulation_error", "no_grasp", "object_unstable", "collision_with_table",
                   "collision_on_approach", "missed", "jammed", "dropped", "slipped",
                   "unreachable", "arm_collision")


@dataclass
class TrialCriteria:
    """Thresholds used to judge a trial (metres, degrees)."""

    min_lift: float = 0.10
    #: A push before closing: the object moved more than this (m) or turned more than this
    #: (degrees) from where it rested.
    approach_distance: float = 0.005
    approach_angle_deg: float = 5.0
    #: A push before closing fails the trial (``collision_on_approach``) instead of being
    #: recorded while the trial goes on.
    push_fails: bool = False
    unstable_distance: float = 0.01
    #: The fingers must close at least this much (sum of both, from their opening before
    #: the close) for a grasp: fingertips jammed on a rim at full opening can raise a
    #: body without holding it between the pads.
    min_closure: float = 0.004


@dataclass
class TrialResult:
    """What happened in one trial. ``to_dict()`` is JSON-ready (poses as 4x4 nested lists).

    ``judge`` fills the verdict (the fields up to ``message``); ``run_trial`` the rest.
    ``plan`` is what the grasp source decided, read from its output ports at the end
    of the trial (None for a scripted grasp): ``status.to_dict()`` (or ``{"code":
    status}``), ``n_accepted`` (the number of ``grasp_candidates``) and ``best`` (the
    first candidate's ``to_dict()``, or None). ``snapshot_cloud`` is the camera
    snapshot the grasp source saw, (N, 3) in W; it is not part of ``to_dict()``.
    """

    success: bool
    failure_reason: str | None
    lift_height: float = 0.0
    held_through_hold: bool = False
    slip_distance: float = 0.0
    slip_angle_deg: float = 0.0
    phase_reached: str = "wait"
    finger_width_after_close: float | None = None
    touched_object_before_close: bool = False
    object_displacement_before_close: float = 0.0
    #: ... and its rotation then (degrees).
    object_rotation_before_close_deg: float = 0.0
    #: The gripper pushed the object before closing (see the module doc), by at most this
    #: far (m) and this much (degrees) from where it rested.
    pushed_before_close: bool = False
    push_distance: float = 0.0
    push_angle_deg: float = 0.0
    #: Where the gripper first touched the object: ``{"t", "phase", "by"`` (left, right,
    #: palm or several joined by +), ``"p_W"``, ``"p_O"`` (in the object's rest frame)}``;
    #: None if it never did.
    first_touch: dict | None = None
    message: str = ""
    sim_time: float = 0.0
    wall_time: float = 0.0
    build_time: float = 0.0
    X_WO: list | None = None
    X_WG: list | None = None
    grasp_width: float | None = None
    object: str = ""
    plan: dict | None = None
    extra: dict = field(default_factory=dict)
    snapshot_cloud: np.ndarray | None = field(default=None, repr=False, compare=False)

    def to_dict(self) -> dict:
        return {f.name: jsonable(getattr(self, f.name)) for f in fields(self)
                if f.name != "snapshot_cloud"}


def jsonable(v):
    if isinstance(v, np.ndarray):
        return jsonable(v.tolist())
    if isinstance(v, (np.floating, np.integer, np.bool_)):
        return jsonable(v.item())
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [jsonable(x) for x in v]
    return v


def judge(samples, X_WO_initial: np.ndarray, criteria: TrialCriteria) -> TrialResult:
    """The verdict on a trial from the monitor's samples (pure numpy; see the module doc).

    A ``TrialResult`` with the verdict fields filled; ``run_trial`` adds the rest.
    """
    if not samples:
        return TrialResult(False, "simulation_error", message="no samples were recorded")
    phases = np.array([s.phase for s in samples])
    reached = phase_name(phases.max() if not (phases == Phase.ABORTED).any() else Phase.ABORTED)

    # The object as it rests once settled: the last sample before the grasp was latched.
    waiting = [s for s in samples if s.phase == Phase.WAIT]
    X_WO_rest = waiting[-1].X_WO if waiting else np.asarray(X_WO_initial, float)

    def moved(s, X_ref):
        d = float(np.linalg.norm(s.X_WO[:3, 3] - X_ref[:3, 3]))
        a = math.degrees(rotation_angle(s.X_WO[:3, :3], X_ref[:3, :3]))
        return d, a

    before = [s for s in samples
              if Phase.TO_SAFE_HEIGHT <= s.phase < Phase.CLOSE or s.phase == Phase.ABORTED]
    touched = any(s.gripper_touches_object for s in before)
    disp, turn = moved(before[-1], X_WO_rest) if before else (0.0, 0.0)
    pushes = [moved(s, X_WO_rest) for s in before]
    push_d = max((d for d, _ in pushes), default=0.0)
    push_a = max((a for _, a in pushes), default=0.0)
    base = dict(lift_height=0.0, held_through_hold=False, slip_distance=0.0, slip_angle_deg=0.0,
                phase_reached=reached, finger_width_after_close=None,
                touched_object_before_close=touched, object_displacement_before_close=disp,
                object_rotation_before_close_deg=turn,
                pushed_before_close=bool(push_d > criteria.approach_distance
                                         or push_a > criteria.approach_angle_deg),
                push_distance=push_d, push_angle_deg=push_a,
                first_touch=_first_touch(samples, X_WO_rest))

    def fail(reason, message, **kw):
        return TrialResult(success=False, failure_reason=reason, message=message,
                           **{**base, **kw})

    # Before the latch only gravity acts: an object that moves then does not rest stably.
    d_rest = moved(waiting[-1], X_WO_initial)[0] if waiting else 0.0
    if d_rest > criteria.unstable_distance:
        return fail("object_unstable", f"the object moved {d_rest * 100:.1f} cm by itself "
                                       "before the grasp started")
    if (phases == Phase.ABORTED).any():
        return fail("no_grasp", "the sequencer aborted: no valid grasp at the latch time")

    # Events on the way in, in time order. After the latch only the gripper moves: any
    # displacement of the object is its doing, even if the push fell between two samples.
    for s in before:
        d, a = moved(s, X_WO_rest)
        if s.gripper_touches_table:
            return fail("collision_with_table",
                        f"the gripper hit the table at t = {s.t:.2f} s ({phase_name(s.phase)})")
        if criteria.push_fails and (d > criteria.approach_distance
                                    or a > criteria.approach_angle_deg):
            return fail("collision_on_approach",
                        f"the gripper pushed the object {d * 100:.1f} cm / {a:.0f} deg before "
                        f"closing (t = {s.t:.2f} s, {phase_name(s.phase)})")

    closing = [s for s in samples if s.phase == Phase.CLOSE]
    if not closing:
        return fail("simulation_error", "the close phase was never reached")
    end_close = closing[-1]
    base["finger_width_after_close"] = end_close.finger_width
    if not end_close.object_between_pads and not _held(samples, X_WO_rest, criteria):
        return fail("missed", f"after closing the object was not between the pads "
                              f"(opening {max(end_close.finger_width, 0.0) * 1000:.0f} mm)")
    w_open = before[-1].finger_width if before else closing[0].finger_width
    if w_open - end_close.finger_width < criteria.min_closure:
        return fail("jammed", f"the fingers did not close (opening {w_open * 1000:.0f} -> "
                              f"{end_close.finger_width * 1000:.0f} mm): the object is not "
                              "held between the pads")

    z0 = X_WO_rest[2, 3]
    lifting = [s for s in samples if s.phase == Phase.LIFT]
    hold = [s for s in samples if s.phase == Phase.HOLD]
    last = hold[-1] if hold else (lifting[-1] if lifting else end_close)
    start = lifting[0] if lifting else end_close
    X_GO_start = invert(start.X_WG) @ start.X_WO
    X_GO_end = invert(last.X_WG) @ last.X_WO
    base.update(
        lift_height=float(last.X_WO[2, 3] - z0),
        held_through_hold=bool(hold) and all(s.object_between_pads for s in hold),
        slip_distance=float(np.linalg.norm(X_GO_end[:3, 3] - X_GO_start[:3, 3])),
        slip_angle_deg=math.degrees(rotation_angle(X_GO_start[:3, :3], X_GO_end[:3, :3])))
    if not hold:
        return fail("simulation_error", "the hold phase was never reached")
    if not last.object_between_pads:
        return fail("dropped", f"the object left the pads (raised {base['lift_height'] * 100:.1f} "
                               "cm at the end)")
    if not base["held_through_hold"] or base["lift_height"] < criteria.min_lift:
        return fail("slipped", f"the object slipped in the hand: raised "
                               f"{base['lift_height'] * 100:.1f} cm, slip "
                               f"{base['slip_distance'] * 100:.1f} cm")
    return TrialResult(success=True, failure_reason=None,
                       message=f"lifted {base['lift_height'] * 100:.1f} cm and held", **base)


def _held(samples, X_WO_rest, criteria) -> bool:
    """Whether the object was raised by ``min_lift`` and between the pads at every hold
    sample: success, whatever one contact sample at the end of the close said (a pad whose
    contact flickers then does not make a lifted and held object a miss)."""
    hold = [s for s in samples if s.phase == Phase.HOLD]
    return (bool(hold) and all(s.object_between_pads for s in hold)
            and hold[-1].X_WO[2, 3] - X_WO_rest[2, 3] >= criteria.min_lift)


def _first_touch(samples, X_WO_rest) -> dict | None:
    """Where and when the gripper first touched the object (see ``TrialResult``)."""
    for s in samples:
        if s.gripper_touches_object:
            by = "+".join(n for n, f in (("left", s.left_touches_object),
                                         ("right", s.right_touches_object),
                                         ("palm", s.palm_touches_object)) if f)
            out = {"t": round(float(s.t), 4), "phase": phase_name(s.phase), "by": by,
                   "p_W": None, "p_O": None}
            if s.touch_point is not None:
                p_O = invert(X_WO_rest) @ np.append(s.touch_point, 1.0)
                out["p_W"] = [round(float(v), 4) for v in s.touch_point]
                out["p_O"] = [round(float(v), 4) for v in p_O[:3]]
            return out
    return None
