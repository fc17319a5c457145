"""Clearing a cluttered table: one depth view, one grasp, one attempt at a time.

``ClutterWorld`` builds the diagram of one scene (the table, its objects, the
gripper, one camera, the planner) once and resets its context per attempt: the
objects' poses (those already removed are parked far away), the camera's pose
(``RgbdSensor.SetX_PB``). ``clear_table`` runs the attempts of a scene:

1. one depth snapshot from a random camera (the transfer protocol's:
   ``evaluate.random_camera``) looking at the area's centre;
2. the planner picks one grasp on whatever object it likes (no labels: it
   segments the cloud itself), the sequencer executes it;
3. ``judge_attempt``: success when an object is between both pads at the end
   of the hold and was raised >= ``min_lift`` (10 cm) since the grasp was
   latched; that object is removed. The others stay where they fell (after
   settling again; one that fell off the table is gone, and not cleared).

A scene ends when the table is clear, after 2 failures in a row, or when the
planner returns no grasp (VGN's rule). A scene of one object is judged from the
trial monitor (``build_scene`` adds the clutter monitor only with further objects).
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass

import numpy as np

from ..world.schedule import Phase
from .clutter_scenes import AREA_HALF, on_table, parked_pose

log = logging.getLogger(__name__)

ATTEMPT_FAILURES = ("no_grasp", "simulation_error", "collision_with_table", "missed", "dropped",
                    "slipped")
AREA_TARGET = (0.0, 0.0, 0.05)  # the random camera aims here (the area's centre, raised)


@dataclass
class AttemptResult:
    """The verdict on one attempt: which object (index, or None) was held, and why not."""

    success: bool
    failure_reason: str | None
    grasped: int | None = None     # the object between the pads after closing
    target: int | None = None      # the object nearest the planned grasp
    lift_height: float = 0.0
    #: Largest displacement (m) of another object, from the latch to the end of closing.
    disturbed: float = 0.0
    message: str = ""


def judge_attempt(samples, X_WG, present=None, min_lift: float = 0.10) -> AttemptResult:
    """The verdict from a ``ClutterMonitor``'s samples (pure numpy; see the module doc).
    ``X_WG``: the latched grasp (4x4) or None when the sequencer aborted; ``present``:
    which objects are on the table (the others are parked; default all)."""
    if not samples:
        return AttemptResult(False, "simulation_error", message="no samples were recorded")
    phases = np.array([s.phase for s in samples])
    waiting = [s for s in samples if s.phase == Phase.WAIT]
    start = waiting[-1] if waiting else samples[0]
    present = np.ones(len(start.p_WO), bool) if present is None else np.asarray(present, bool)
    target = None
    if X_WG is not None:
        d = np.linalg.norm(start.p_WO - np.asarray(X_WG)[:3, 3], axis=1)
        target = int(np.argmin(np.where(present, d, np.inf)))
    if (phases == Phase.ABORTED).any() or X_WG is None:
        return AttemptResult(False, "no_grasp", message="the planner returned no grasp")
    before = [s for s in samples if Phase.TO_SAFE_HEIGHT <= s.phase < Phase.CLOSE]
    for s in before:
        if s.gripper_touches_table:
            return AttemptResult(False, "collision_with_table", target=target,
                                 message=f"the gripper hit the table at t = {s.t:.2f} s")
    closing = [s for s in samples if s.phase == Phase.CLOSE]
    if not closing:
        return AttemptResult(False, "simulation_error", target=target,
                             message="the close phase was never reached")
    end_close = closing[-1]
    moved = np.where(present, np.linalg.norm(end_close.p_WO - start.p_WO, axis=1), 0.0)
    held = np.flatnonzero(end_close.between_pads() & present)
    if not len(held):
        others = moved if target is None else np.delete(moved, target)
        return AttemptResult(False, "missed", target=target,
                             disturbed=float(others.max()) if len(others) else 0.0,
                             message="after closing no object was between the pads")
    # Two objects between the pads: the one raised most is the one taken.
    hold = [s for s in samples if s.phase == Phase.HOLD]
    last = hold[-1] if hold else samples[-1]
    k = int(held[np.argmax(last.p_WO[held, 2])])
    others = np.delete(moved, k)
    lift = float(last.p_WO[k, 2] - start.p_WO[k, 2])
    out = dict(grasped=k, target=target, lift_height=lift,
               disturbed=float(others.max()) if len(others) else 0.0)
    if not hold:
        return AttemptResult(False, "simulation_error", message="the hold phase was never "
                             "reached", **out)
    if not last.between_pads()[k]:
        return AttemptResult(False, "dropped", message=f"object {k} left the pads (raised "
                             f"{lift * 100:.1f} cm at the end)", **out)
    if lift < min_lift or not all(s.between_pads()[k] for s in hold):
        return AttemptResult(False, "slipped", message=f"object {k} slipped: raised "
                             f"{lift * 100:.1f} cm", **out)
    return AttemptResult(True, None, message=f"object {k} lifted {lift * 100:.1f} cm and held",
                         **out)


class ClutterWorld:
    """The diagram of one cluttered scene, built once and reset per attempt."""

    def __init__(self, scene, planner, protocol, meshcat=None):
        from pydrake.systems.analysis import Simulator

        from ..systems.scene import build_scene
        from ..systems.scene_config import ObjectConfig, SceneConfig, look_at_camera_config

        config = SceneConfig()
        objs = [ObjectConfig(model=o.model, x=float(X[0, 3]), y=float(X[1, 3]))
                for o, X in zip(scene.objects, scene.X_WO)]
        config.object, config.objects = objs[0], objs[1:]
        config.pad_friction = protocol.pad_friction
        config.cameras = [look_at_camera_config((0.45, 0.0, 0.45), AREA_TARGET)]
        self.config, self.protocol = config, protocol
        self.scene = build_scene(config, grasp_source=planner.clone(),
                                 give_camera_poses=not protocol.blind, meshcat=meshcat)
        self.simulator = Simulator(self.scene.diagram)
        self._defaults = self.scene.diagram.CreateDefaultContext()
        self.n = len(scene.objects)
        #: With a Meshcat: each attempt is recorded after the previous ones (seconds).
        self.recorded_time = 0.0

    def attempt(self, X_WO, removed, camera_seed: int, avoid=()) -> tuple[AttemptResult, list,
                                                                           dict]:
        """Runs one attempt from poses ``X_WO`` (objects ``removed`` are parked; ``avoid``:
        where earlier grasps failed, told to the planner); returns the verdict, the objects'
        poses at the end and what the planner said."""
        from pydrake.math import RigidTransform

        from .evaluate import random_camera
        from .trial import plan_record
        from ..systems.perception import look_at_camera_config

        sc, sim = self.scene, self.simulator
        context = sim.get_mutable_context()
        context.SetTimeStateAndParametersFrom(self._defaults)
        for logger in (sc.clutter_log, sc.monitor_log):
            if logger is not None:  # one object: build_scene adds no clutter monitor
                logger.FindMutableLog(context).Clear()
        pc = sc.plant.GetMyMutableContextFromRoot(context)
        bodies = [sc.plant.get_body(sc.plant.GetBodyIndices(i)[0]) for i in sc.objects]
        for k, body in enumerate(bodies):
            X = parked_pose(k) if removed[k] else np.asarray(X_WO[k], float)
            sc.plant.SetFreeBodyPose(pc, body, RigidTransform(X))
        eye, aim = random_camera(camera_seed, AREA_TARGET, self.protocol) \
            if self.protocol.camera == "random" else ((0.45, 0.0, 0.45), AREA_TARGET)
        cam = look_at_camera_config(eye, aim)
        if hasattr(sc.grasp_source, "set_avoid"):
            sc.grasp_source.set_avoid(sc.grasp_source.GetMyMutableContextFromRoot(context),
                                      np.asarray(avoid, float).reshape(-1, 3))
        sensor = sc.cameras.sensors[0]
        sensor.SetX_PB(sensor.GetMyMutableContextFromRoot(context),
                       cam.X_PB.GetDeterministicValue())
        seq = self.config.sequencer
        end = seq.end_time() + 0.02
        error = None
        visualizer = sc.visualizer
        if visualizer is not None:  # every attempt starts at t = 0: shift it in the replay
            visualizer.get_mutable_recording().set_start_time(-self.recorded_time)
        try:
            sim.Initialize()
            sim.AdvanceTo(seq.latch_time + 2 * self.config.monitor_period)
            motion = sc.sequencer.latched_motion(sc.sequencer.GetMyContextFromRoot(context))
            if motion is not None and not motion.aborted:
                sim.AdvanceTo(end)
        except (RuntimeError, ValueError, SystemExit) as e:
            error = f"{type(e).__name__}: {e}"
        if visualizer is not None:
            self.recorded_time += context.get_time() + 0.2
        motion = sc.sequencer.latched_motion(sc.sequencer.GetMyContextFromRoot(context))
        samples = self.samples(context)
        plan = plan_record(sc.grasp_source, context)
        if error is not None:
            result = AttemptResult(False, "simulation_error", message=error)
        else:
            result = judge_attempt(samples, None if motion is None or motion.aborted
                                   else motion.X_WG, [not r for r in removed])
        poses = [sc.plant.EvalBodyPoseInWorld(pc, b).GetAsMatrix4() for b in bodies]
        plan["camera_eye"] = [round(float(v), 4) for v in eye]
        plan["X_WG"] = None if motion is None or motion.aborted else np.asarray(motion.X_WG)
        return result, poses, plan

    def samples(self, context) -> list:
        """The attempt's ``ClutterSample``s: the clutter monitor's, or with one object (no
        clutter monitor) the trial monitor's read as such."""
        from ..systems.clutter_monitor import clutter_samples, clutter_samples_from_trial
        from ..systems.monitor import samples_from_log

        sc = self.scene
        if sc.clutter_log is not None:
            return clutter_samples(sc.clutter_log.FindLog(context), self.n)
        return clutter_samples_from_trial(samples_from_log(sc.monitor_log.FindLog(context)))


def clear_table(scene, settler, world: ClutterWorld, seed: int, scene_index: int,
                max_failures: int = 2, before_attempt=None) -> list[dict]:
    """Runs the attempts of one scene (see the module doc); returns one record each."""
    from .clutter_scenes import scene_seed

    n = len(scene.objects)
    X = [np.asarray(x, float) for x in scene.X_WO]
    removed, fell = [False] * n, [False] * n
    rows, failures, attempt, failed_at = [], 0, 0, []
    while not all(removed) and failures < max_failures and attempt < 3 * n + 2:
        t0 = time.perf_counter()
        cam_seed = scene_seed(seed, "camera", scene_index, attempt)
        if before_attempt is not None:
            before_attempt(world)
        result, X_end, plan = world.attempt(X, removed, cam_seed, failed_at)
        best = plan.get("best") or {}
        names = [o.name for o in scene.objects]
        row = {"scene": scene_index, "attempt": attempt,
               "object": names[result.grasped] if result.grasped is not None else None,
               "target": names[result.target] if result.target is not None else None,
               "success": bool(result.success), "failure_reason": result.failure_reason,
               "message": result.message, "planning_ms": plan.get("planning_ms"),
               "plan_status": plan.get("code"), "plan_message": plan.get("message"),
               "n_segments": plan.get("n_segments"), "clearance": plan.get("clearance"),
               "chosen_method": plan.get("chosen_method"), "prototype": best.get("prototype"),
               "score": best.get("score"), "lowered": best.get("lowered"),
               "centred": best.get("centred"), "unseen_ignored": best.get("unseen_ignored"),
               "X_WG": None if plan["X_WG"] is None else np.asarray(plan["X_WG"]).tolist(),
               "width": best.get("width"), "lift_height": result.lift_height,
               "disturbed": result.disturbed, "camera_eye": plan.get("camera_eye"),
               "objects_left": int(n - sum(removed)), "wall_s": 0.0}
        attempt += 1
        if result.success:
            removed[result.grasped] = True
            failures = 0
        else:
            failures += 1
            if plan["X_WG"] is not None:  # the robot remembers where it failed
                failed_at.append(plan["X_WG"][:3, 3])
        # The rest stay where they fell: they settle, and those off the table are gone.
        active = [not r for r in removed]
        if any(active):
            X_end, _, _ = settler.settle([x if a else parked_pose(k) for k, (x, a) in
                                          enumerate(zip(X_end, active))], active)
        for k in range(n):
            if not removed[k] and not (on_table(X_end[k]) and _near_area(X_end[k])):
                removed[k] = fell[k] = True
        X = X_end
        row["fell_off"] = [names[k] for k in range(n) if fell[k]]
        row["wall_s"] = round(time.perf_counter() - t0, 3)
        rows.append(row)
        if result.failure_reason == "no_grasp":
            break
    return rows


def _near_area(X_WO, margin: float = 0.2) -> bool:
    """Whether an object still lies on the table near the area (the camera's view)."""
    p = np.asarray(X_WO)[:3, 3]
    return bool(max(abs(p[0]), abs(p[1])) < AREA_HALF + margin) and math.isfinite(p[2])
