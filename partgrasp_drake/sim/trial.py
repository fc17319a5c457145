"""One grasp trial: build the scene, simulate the grasp, judge what happened.

``run_trial`` returns a ``TrialResult``; ``judge`` (``sim.judge``, re-exported here)
says whether it succeeded and, if not, why. ``TrialWorld`` builds a trial's diagram
once and resets its Context per trial.
"""
from __future__ import annotations

import logging
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from .._io import write_text_atomic
from ..world.schedule import phase_name
from .judge import (FAILURE_REASONS, TrialCriteria, TrialResult,  # noqa: F401 (exported)
                    jsonable, judge)

log = logging.getLogger(__name__)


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
        self._accepted = None  # (config, repr) last accepted: see ``accepts``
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
        # ``world_key`` is a YAML dump (about 4 ms); ``shared_world`` and ``run`` ask about
        # the same config object one after the other, so the last answer is kept with the
        # config's repr (a tenth of the cost), which a change to the config would alter.
        memo = self._accepted
        if memo is not None and memo[0] is config and memo[1] == repr(config):
            return True
        ok = world_key(config) == self.key
        self._accepted = (config, repr(config)) if ok else None
        return ok

    def _reset(self, config, X_OG, grasp_width):
        from pydrake.math import RigidTransform

        from ..world.gripper import DEFAULT_GRIPPER
        from ..systems.scene import object_config_pose

        sc, context = self.scene, self.simulator.get_mutable_context()
        context.SetTimeStateAndParametersFrom(self._defaults)
        sc.monitor_log.FindMutableLog(context).Clear()
        if sc.arm_log is not None:
            sc.arm_log.FindMutableLog(context).Clear()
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
            # The arm stands at the table's -y edge: look from across the table, farther
            # back, so that it and the object are both in view.
            view = dict(azimuth_deg=40.0, distance=1.5, elevation_deg=30.0,
                        target_height=0.2) if sc.arm is not None else {}
            frame_workspace(meshcat, config.table.top_z, X_WO, **view)
        # The sequencer's own config: the arm's first move lasts ``arm.move_time``.
        end = sc.sequencer.config.end_time() + 0.02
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
            if motion is not None and hasattr(motion, "end_time"):  # the arm's: its own
                end = max(end, motion.end_time() + 0.02)             # pace (arm_motion)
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
            result = _arm_verdict(result, sc, motion, context)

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


def _arm_verdict(result, scene, motion, context):
    """The judge's verdict with the arm's failures: ``unreachable`` for a grasp the arm's
    sequencer refused as out of reach; ``arm_collision`` for a failed trial in which an
    arm link (not the gripper) touched the object or the table. ``extra`` records the
    arm's contacts (``arm_touched_object``, ``arm_touched_table``)."""
    if scene.arm_log is None:
        return result
    from ..systems.arm_monitor import arm_contacts_from_log

    if getattr(motion, "unreachable", False) and result.failure_reason == "no_grasp":
        return replace(result, failure_reason="unreachable",
                       message="the arm cannot reach the grasp (or its pre-grasp or lift): "
                               "it stayed home")
    touched_object, touched_table = arm_contacts_from_log(scene.arm_log.FindLog(context))
    extra = {**result.extra, "arm_touched_object": touched_object,
             "arm_touched_table": touched_table}
    if not result.success and (touched_object or touched_table):
        what = "the object" if touched_object else "the table"
        return replace(result, failure_reason="arm_collision", extra=extra,
                       message=f"an arm link touched {what} ({result.failure_reason}: "
                               f"{result.message})")
    return replace(result, extra=extra)


_SHARED: dict = {}


def shared_world(config, grasp_source=None, give_camera_poses: bool = True) -> TrialWorld:
    """This process's ``TrialWorld`` for ``config`` (and ``grasp_source``: a planner whose
    clone the world holds), built when the last one does not fit. One world at a time:
    evaluations run trial after trial of one object, so a world serves them all."""
    key = (None if grasp_source is None else id(grasp_source), give_camera_poses)
    world = _SHARED.get("world")
    if world is None or _SHARED.get("key") != key or not world.accepts(config):
        _SHARED.clear()
        _SHARED["world"] = TrialWorld(
            config, grasp_source=None if grasp_source is None else grasp_source.clone(),
            give_camera_poses=give_camera_poses)
        _SHARED["key"] = key
    return _SHARED["world"]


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
        out = dict(status.to_dict()) if hasattr(status, "to_dict") else {"code": jsonable(
            status if isinstance(status, (str, int, float, bool)) else str(status))}
    if source.HasOutputPort("grasp_candidates"):
        candidates = list(source.GetOutputPort("grasp_candidates").Eval(context))
        out["n_accepted"] = len(candidates)
        best = candidates[0] if candidates else None
        out["best"] = None if best is None else (
            best.to_dict() if hasattr(best, "to_dict") else str(best))
    return out
