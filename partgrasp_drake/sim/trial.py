"""One grasp trial: build the scene, simulate the grasp, judge what happened.

``run_trial`` returns a ``TrialResult``. A trial succeeds when the object is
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
``collision_on_approach``  the object was pushed before closing, by more than
                           ``approach_distance`` / ``approach_angle_deg`` from where it
                           rested (only the gripper moves then)
``missed``                 when closing ended, the object was not between the pads
``dropped``                at the end of the hold the object was no longer between the pads
``slipped``                the object stayed in the hand but was raised by less than
                           ``min_lift`` or lost contact with a finger during the hold
=========================  ==============================================================

A touch of the object before closing that does not move it is recorded
(``touched_object_before_close``) but is not a failure. The lift height is
measured from where the object rested when the grasp was latched.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass, field, fields, replace
from pathlib import Path

import numpy as np

from .._io import write_text_atomic
from ..schedule import Phase, phase_name
from ..transforms import invert, rotation_angle

log = logging.getLogger(__name__)

FAILURE_REASONS = ("simulation_error", "no_grasp", "object_unstable", "collision_with_table",
                   "collision_on_approach", "missed", "dropped", "slipped")


@dataclass
class TrialCriteria:
    """Thresholds used to judge a trial (metres, degrees)."""

    min_lift: float = 0.10
    approach_distance: float = 0.005
    approach_angle_deg: float = 5.0
    unstable_distance: float = 0.01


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
        return {f.name: _jsonable(getattr(self, f.name)) for f in fields(self)
                if f.name != "snapshot_cloud"}


def _jsonable(v):
    if isinstance(v, np.ndarray):
        return _jsonable(v.tolist())
    if isinstance(v, (np.floating, np.integer, np.bool_)):
        return _jsonable(v.item())
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_jsonable(x) for x in v]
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
    base = dict(lift_height=0.0, held_through_hold=False, slip_distance=0.0, slip_angle_deg=0.0,
                phase_reached=reached, finger_width_after_close=None,
                touched_object_before_close=touched, object_displacement_before_close=disp,
                object_rotation_before_close_deg=turn,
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
        if d > criteria.approach_distance or a > criteria.approach_angle_deg:
            return fail("collision_on_approach",
                        f"the gripper pushed the object {d * 100:.1f} cm / {a:.0f} deg before "
                        f"closing (t = {s.t:.2f} s, {phase_name(s.phase)})")

    closing = [s for s in samples if s.phase == Phase.CLOSE]
    if not closing:
        return fail("simulation_error", "the close phase was never reached")
    end_close = closing[-1]
    base["finger_width_after_close"] = end_close.finger_width
    if not end_close.object_between_pads:
        return fail("missed", f"after closing the object was not between the pads "
                              f"(opening {max(end_close.finger_width, 0.0) * 1000:.0f} mm)")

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


def world_key(config) -> str:
    """What must be equal for two scene configs to share a ``TrialWorld``: everything but
    the object's placement (x, y, yaw), the cameras' poses and the depth-noise seeds."""
    from copy import deepcopy

    from pydrake.common.schema import Transform
    from pydrake.common.yaml import yaml_dump_typed

    c = deepcopy(config)
    c.object.x = c.object.y = c.object.yaw_deg = 0.0
    for cam in c.cameras:
        cam.X_PB = Transform()
    for noise in (c.depth_noise or {}).values():
        noise.seed = 0
    return yaml_dump_typed(c)


class TrialWorld:
    """The diagram of a trial, built once and reset for each trial run in it.

    ``run`` resets the context to the diagram's defaults and sets in it what
    may change between the trials of one world: the object's placement, the
    cameras' poses (``RgbdSensor.SetX_PB``), the depth-noise seeds and, for a
    scripted world, the grasp (all of them live in the context). Everything
    else of the ``SceneConfig`` (object model, cameras' intrinsics, friction,
    plant, sequencer) is fixed at construction: ``accepts(config)`` says
    whether a config fits. A world has a grasp source (a planner: its state is
    in the context too, so it starts afresh each trial) or is scripted. Results
    equal those of a world built for the trial alone (tested).
    """

    def __init__(self, config=None, *, grasp_source=None, give_camera_poses: bool = True,
                 meshcat=None, caching: bool = True, realtime_rate: float = 0.0):
        from pydrake.systems.analysis import Simulator

        from ..systems.scene import SceneConfig, build_scene

        config = config or SceneConfig()
        t0 = time.perf_counter()
        self.key = world_key(config)
        self.scene = build_scene(config, grasp_source=grasp_source,
                                 give_camera_poses=give_camera_poses, meshcat=meshcat)
        self.simulator = Simulator(self.scene.diagram)
        self.simulator.set_target_realtime_rate(realtime_rate)
        if not caching:
            self.simulator.get_mutable_context().DisableCaching()
        self._defaults = self.scene.diagram.CreateDefaultContext()
        self.build_time = time.perf_counter() - t0
        self.trials_run = 0

    def accepts(self, config) -> bool:
        return world_key(config) == self.key

    def _reset(self, config, X_OG, grasp_width):
        from pydrake.math import RigidTransform

        from ..gripper import DEFAULT_GRIPPER
        from ..systems.scene import object_config_pose

        sc, context = self.scene, self.simulator.get_mutable_context()
        context.SetTimeStateAndParametersFrom(self._defaults)
        sc.monitor_log.FindMutableLog(context).Clear()
        oc = config.object
        X_WO = object_config_pose(sc.object_model, oc, config.table.top_z)
        sc.plant.SetFreeBodyPose(sc.plant.GetMyMutableContextFromRoot(context), sc.object_body,
                                 RigidTransform(X_WO))
        if sc.cameras is not None:
            for sensor, noise, cam in zip(sc.cameras.sensors, sc.cameras.noises, config.cameras):
                sensor.SetX_PB(sensor.GetMyMutableContextFromRoot(context),
                               cam.X_PB.GetDeterministicValue())
                if noise is not None:
                    noise.set_seed(noise.GetMyMutableContextFromRoot(context),
                                   config.depth_noise[cam.name].seed)
        X_WG = width = None
        if sc.scripted is not None:
            if X_OG is not None:
                X_WG = X_WO @ np.asarray(X_OG, float)
                width = DEFAULT_GRIPPER.stroke if grasp_width is None else float(grasp_width)
            sc.scripted.set_grasp(sc.scripted.GetMyMutableContextFromRoot(context),
                                  X_WG if X_WG is not None else np.eye(4),
                                  width if width is not None else 0.0,
                                  1.0 if X_WG is not None else 0.0)
        return X_WO, X_WG, width

    def run(self, config=None, *, X_OG=None, grasp_width: float | None = None,
            criteria: TrialCriteria | None = None, record: str | Path | None = None,
            live: bool = False) -> TrialResult:
        """Runs one trial of ``config`` (which must be ``accepts``-ed) in this world."""
        from pydrake.geometry import Rgba

        from ..errors import ConfigError
        from ..systems.scene import SceneConfig
        from ..systems.visualization import frame_workspace

        config = config or SceneConfig()
        criteria = criteria or TrialCriteria()
        sc, simulator = self.scene, self.simulator
        if not self.accepts(config):
            raise ConfigError("TrialWorld.run: this scene config differs from the world's in "
                              "more than the placement, camera poses and noise seeds")
        if X_OG is not None:
            if sc.scripted is None:
                raise ConfigError("TrialWorld.run: a scripted grasp X_OG in a world with a "
                                  "grasp source")
            if np.asarray(X_OG).shape != (4, 4):
                raise ConfigError(f"run_trial: X_OG must be a 4x4 pose, got shape "
                                  f"{np.asarray(X_OG).shape}")
        meshcat = sc.meshcat
        X_WO, X_WG_scripted, width_scripted = self._reset(config, X_OG, grasp_width)
        context = simulator.get_mutable_context()
        if meshcat is not None:
            frame_workspace(meshcat, config.table.top_z, X_WO)
        end = config.sequencer.end_time() + 0.02
        error = None
        t_wall = time.perf_counter()
        if sc.visualizer is not None:
            sc.visualizer.DeleteRecording()
            sc.visualizer.StartRecording(set_transforms_while_recording=live or record is None)
        try:
            simulator.Initialize()
            # Stop early when the sequencer refuses the grasp: nothing more will happen.
            simulator.AdvanceTo(min(end, config.sequencer.latch_time + 2 * config.monitor_period))
            motion = sc.sequencer.latched_motion(sc.sequencer.GetMyContextFromRoot(context))
            if motion is None or not motion.aborted:
                simulator.AdvanceTo(end)
        except (RuntimeError, ValueError, SystemExit) as e:  # Drake's failed checks may SystemExit
            error = f"{type(e).__name__}: {e}"
            log.warning("trial: simulation failed at t = %.3f s: %s", context.get_time(), error)
        wall = time.perf_counter() - t_wall
        self.trials_run += 1

        motion = sc.sequencer.latched_motion(sc.sequencer.GetMyContextFromRoot(context))
        X_WG = X_WG_scripted if X_WG_scripted is not None else (motion.X_WG if motion else None)
        width = (width_scripted if X_WG_scripted is not None
                 else (motion.width if motion else None))

        samples = sc.samples(context)
        if error is not None:
            result = TrialResult(False, "simulation_error", message=error,
                                 phase_reached=phase_name(samples[-1].phase) if samples
                                 else "wait")
        else:
            result = judge(samples, X_WO, criteria)

        snapshot = None
        if sc.cameras is not None:
            cloud = sc.cameras.snapshot_port().Eval(
                sc.cameras.snapshot.GetMyContextFromRoot(context))
            snapshot = np.array(cloud.xyzs().T)  # a copy: the port's memory is reused
            if meshcat is not None and cloud.size() > 0:
                meshcat.SetObject("snapshot_cloud", cloud, point_size=0.003,
                                  rgba=Rgba(0.1, 0.4, 0.9, 1.0))
        if meshcat is not None:
            if sc.visualizer is not None:
                sc.visualizer.StopRecording()
                sc.visualizer.PublishRecording()  # a replay in the live viewer too
            if record is not None:
                write_text_atomic(record, meshcat.StaticHtml())
                log.info("trial: wrote the Meshcat recording to %s", record)

        return replace(
            result, sim_time=float(context.get_time()), wall_time=wall,
            build_time=self.build_time if self.trials_run == 1 else 0.0,
            X_WO=np.asarray(X_WO).tolist(),
            X_WG=None if X_WG is None else np.asarray(X_WG).tolist(),
            grasp_width=None if width is None else float(width), object=str(config.object.model),
            plan=None if sc.grasp_source is None else plan_record(sc.grasp_source, context),
            snapshot_cloud=snapshot)


_SHARED: dict = {}


def shared_world(config, grasp_source=None, give_camera_poses: bool = True) -> TrialWorld:
    """This process's ``TrialWorld`` for ``config`` (and ``grasp_source``: a planner whose
    clone the world holds), built when the last one does not fit. One world at a time:
    evaluations run trial after trial of one object, so a world serves them all."""
    key = (world_key(config), None if grasp_source is None else id(grasp_source),
           give_camera_poses)
    if _SHARED.get("key") != key:
        _SHARED.clear()
        _SHARED["world"] = TrialWorld(
            config, grasp_source=None if grasp_source is None else grasp_source.clone(),
            give_camera_poses=give_camera_poses)
        _SHARED["key"] = key
    return _SHARED["world"]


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


def run_trial(config=None, *, X_OG=None, grasp_width: float | None = None, grasp_source=None,
              criteria: TrialCriteria | None = None, meshcat=None, live: bool = False,
              record: str | Path | None = None, realtime_rate: float = 0.0,
              caching: bool = True, give_camera_poses: bool = True) -> TrialResult:
    """Simulates one grasp in a world built for it and returns its ``TrialResult``.

    ``config`` is a ``SceneConfig`` (default scene if None). The grasp is
    either scripted (``X_OG``, 4x4 pose of G in the object frame O, and
    ``grasp_width``) or planned by ``grasp_source`` (see ``build_scene``).
    ``meshcat`` (a ``pydrake.geometry.Meshcat``) shows the trial live;
    ``record`` writes a standalone HTML replay to that path (a Meshcat is
    created for it if none is given); both open with the camera framed on the
    workspace (``systems.visualization.frame_workspace``). ``caching=False``
    runs with Drake's caching disabled (slow: for checking that no result
    hangs on a stale cache). Bad input raises a ``PartGraspError``; a failing simulation is a
    result (``simulation_error``), not an exception. Many trials of one object:
    ``TrialWorld`` builds the diagram once.
    """
    from pydrake.geometry import Meshcat

    from ..errors import ConfigError

    if X_OG is not None and grasp_source is not None:
        raise ConfigError("build_scene: give a scripted grasp X_OG or a grasp_source, not both")
    if record is not None and meshcat is None:
        meshcat = Meshcat()
    world = TrialWorld(config, grasp_source=grasp_source, give_camera_poses=give_camera_poses,
                       meshcat=meshcat, caching=caching, realtime_rate=realtime_rate)
    return world.run(config, X_OG=X_OG, grasp_width=grasp_width, criteria=criteria,
                     record=record, live=live)


def plan_record(source, root_context) -> dict:
    """What a grasp source decided, from its ``status`` and ``grasp_candidates`` output ports
    in ``root_context`` (each optional): see ``TrialResult.plan``."""
    context = source.GetMyContextFromRoot(root_context)
    out = {}
    if source.HasOutputPort("status"):
        status = source.GetOutputPort("status").Eval(context)
        out = dict(status.to_dict()) if hasattr(status, "to_dict") else {"code": _jsonable(
            status if isinstance(status, (str, int, float, bool)) else str(status))}
    if source.HasOutputPort("grasp_candidates"):
        candidates = list(source.GetOutputPort("grasp_candidates").Eval(context))
        out["n_accepted"] = len(candidates)
        best = candidates[0] if candidates else None
        out["best"] = None if best is None else (
            best.to_dict() if hasattr(best, "to_dict") else str(best))
    return out
