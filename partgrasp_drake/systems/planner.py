"""The grasp planner as a Drake system: point cloud (and camera poses) in, ranked
collision-free grasps out. ``planning.GraspPlanner`` does the work; this wraps it
in a ``LeafSystem`` whose plan is a cache entry of its context.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import replace
from functools import lru_cache

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.perception import PointCloud
from pydrake.systems.framework import (AbstractParameterIndex, BasicVector, LeafSystem,
                                       ValueProducer)

from ..learn.dictionary import PartDictionary
from ..plan.config import (INVALID_INPUT, NO_GRASP, PLANNED, PlannerConfig, PlannerStatus,
                           StaticModel, planner_config_from_mapping, preset_config)
from ..plan.pipeline import GraspPlanner
from ..world.transforms import rpy_from_rotation
from .perception import CameraPoseList, camera_poses_model
from .scene_config import camera_poses, static_models

__all__ = ["PartGraspPlanner", "PlannerConfig", "PlannerStatus", "CameraPoseList",
           "planner_config_for", "planner_config_from_mapping", "PLANNED", "NO_GRASP",
           "INVALID_INPUT"]


class PartGraspPlanner(LeafSystem):
    """Plans a grasp on the object in a point cloud: dictionary parts fitted and geometric
    grasps proposed, the best chosen by the shipped grasp-success model
    (``PlannerConfig.default()``; ``PlannerConfig.rules()`` for the hand-set rules).

    .. pydrake_system::

        name: PartGraspPlanner
        input_ports:
        - point_cloud
        - camera_poses (optional)
        output_ports:
        - X_WG
        - grasp_width
        - grasp_candidates
        - status

    ``point_cloud`` is a ``PointCloud`` in the world frame W (non-finite
    points, points outside ``config.workspace`` and points at or below the
    table top ``config.table_z`` are ignored). ``camera_poses`` is a
    ``list[RigidTransform]``: the pose ``X_WC`` of each camera whose view is in
    the cloud (``CameraPoseList`` collects them from ``RgbdSensor``'s
    ``body_pose_in_world`` ports); it tells the planner which surface a camera
    could see and which space it could not. When it is not connected,
    ``config.view_points`` are used; with neither, the planner treats every
    surface as possibly seen.

    ``X_WG`` (``RigidTransform``) and ``grasp_width`` (metres, size 1) are the
    best grasp: put the gripper frame G there and open the gripper to exactly
    ``grasp_width`` before approaching (it is the opening to command, within
    the gripper's stroke). With no grasp they hold the identity and 0 and
    ``status`` says why. ``grasp_candidates`` is the ranked, filtered
    ``list[GraspCandidate]`` (with a ranker, sorted by ``predicted_success``); ``status`` a ``PlannerStatus`` (``code``
    planned, no_grasp or invalid_input, a message, the observed points' count
    and bounds, rejection counts per reason, planning time).

    The plan is a cache entry that depends only on the two input ports: it is
    computed when the cloud (or a camera pose) changes, not every step. Bad
    clouds never raise inside the simulator; they give ``invalid_input`` or
    ``no_grasp``.

    Args:
        dictionary: a ``PartDictionary`` or the path of its ``.npz`` file;
            ``None`` (the default) is the dictionary shipped with the package,
            learned from its training library (``PartDictionary.default()``).
        config: a ``PlannerConfig`` (``planner_config_for(scene_config)`` makes
            the one that fits a ``SceneConfig``), a mapping of its fields (read by
            ``planner_config_from_mapping``: ``{"table_z": 0.75}``), or ``None`` (the
            defaults).

    Raises:
        TypeError: ``dictionary`` or ``config`` of another type (naming the argument).
        PartGraspError: a dictionary file that cannot be read, a config's bad field.
    """

    def __init__(self, dictionary=None, config: PlannerConfig | None = None, *,
                 _planner: GraspPlanner | None = None):
        super().__init__()
        if _planner is None:
            dictionary, config = _checked_arguments(dictionary, config)
            _planner = GraspPlanner(dictionary, config)
        self._planner = _planner
        self._cloud = self.DeclareAbstractInputPort("point_cloud",
                                                    AbstractValue.Make(PointCloud(0)))
        self._cameras = self.DeclareAbstractInputPort("camera_poses", camera_poses_model())
        self._avoid = self.DeclareAbstractParameter(AbstractValue.Make(np.zeros((0, 3))))
        self._plan = self.DeclareCacheEntry(
            "plan", ValueProducer(allocate=AbstractValue.Make(([], None)).Clone,
                                  calc=self._calc_plan),
            {self._cloud.ticket(), self._cameras.ticket(),
             self.abstract_parameter_ticket(AbstractParameterIndex(self._avoid))})
        deps = {self._plan.ticket()}
        self.DeclareAbstractOutputPort("X_WG", lambda: AbstractValue.Make(RigidTransform()),
                                       self._calc_X_WG, deps)
        self.DeclareVectorOutputPort("grasp_width", 1, self._calc_width, deps)
        self.DeclareAbstractOutputPort("grasp_candidates", lambda: AbstractValue.Make([]),
                                       self._calc_candidates, deps)
        self.DeclareAbstractOutputPort(
            "status", lambda: AbstractValue.Make(PlannerStatus(NO_GRASP, "not planned yet")),
            self._calc_status, deps)

    def clone(self) -> "PartGraspPlanner":
        """A new system sharing this one's prepared planner, for another diagram.

        Preparing the templates takes a fraction of a second; a diagram owns its
        systems, so running many trials wants one system each but not that cost.
        The prepared planner holds no per-plan state: plans live in each context.
        """
        return PartGraspPlanner(_planner=self._planner)

    @property
    def config(self) -> PlannerConfig:
        return self._planner.config

    @property
    def dictionary(self):
        return self._planner.dictionary

    def plan(self, cloud, camera_poses=None) -> tuple[list, PlannerStatus]:
        """Plans for a cloud outside any diagram (a PointCloud or an (N, 3) array)."""
        return self._planner.plan(cloud, camera_poses)

    def set_avoid(self, context, points) -> None:
        """Sets the ``avoid`` parameter ((M, 3) points in W) in this system's ``context``."""
        context.get_mutable_abstract_parameter(self._avoid).set_value(
            np.asarray(points, float).reshape(-1, 3))

    def _calc_plan(self, context, value):
        poses = self._cameras.Eval(context) if self._cameras.HasValue(context) else None
        if isinstance(poses, RigidTransform):
            poses = [poses]
        avoid = context.get_abstract_parameter(self._avoid).get_value()
        value.set_value(self._planner.plan(self._cloud.Eval(context), poses,
                                           avoid if len(avoid) else None))

    def _calc_X_WG(self, context, output):
        cands, _ = self._plan.Eval(context)
        output.set_value(RigidTransform(cands[0].X_WG) if cands else RigidTransform())

    def _calc_width(self, context, output: BasicVector):
        cands, _ = self._plan.Eval(context)
        output.SetAtIndex(0, cands[0].width if cands else 0.0)

    def _calc_candidates(self, context, output):
        output.set_value(list(self._plan.Eval(context)[0]))

    def _calc_status(self, context, output):
        status = self._plan.Eval(context)[1]
        output.set_value(status if status is not None else PlannerStatus(NO_GRASP, "not planned"))


def _describe(value) -> str:
    text = repr(value)
    return f"{type(value).__name__} {text if len(text) <= 60 else text[:57] + '...'}"


def _checked_arguments(dictionary, config):
    """``PartGraspPlanner``'s ``dictionary`` and ``config`` as ``GraspPlanner`` takes them
    (a loaded dictionary, a ``PlannerConfig``), or a ``TypeError`` naming the argument."""
    if isinstance(dictionary, PlannerConfig):
        raise TypeError("PartGraspPlanner: dictionary: expected a PartDictionary, the path "
                        "of its .npz file or None, got a PlannerConfig (pass it as "
                        "config=...)")
    if isinstance(dictionary, (str, os.PathLike)):
        dictionary = PartDictionary.load(dictionary)
    elif dictionary is not None and not isinstance(dictionary, PartDictionary):
        raise TypeError("PartGraspPlanner: dictionary: expected a PartDictionary, the path "
                        f"of its .npz file or None, got {_describe(dictionary)}")
    if isinstance(config, Mapping):
        config = planner_config_from_mapping(dict(config), "config")
    elif config is not None and not isinstance(config, PlannerConfig):
        raise TypeError("PartGraspPlanner: config: expected a PlannerConfig, a mapping of "
                        f"its fields or None, got {_describe(config)}")
    return dictionary, config


def planner_config_for(scene_config, method: str = "part", preset: str = "default",
                       **fields) -> PlannerConfig:
    """The ``PlannerConfig`` that fits a ``SceneConfig``: its table (height and model),
    its sequencer's motion, its camera positions (used when ``camera_poses`` is not
    connected) and our gripper with the scene's pad friction (``pad_friction``, else the
    one its model sets), on top of ``preset`` (``PlannerConfig.default``,
    ``clutter`` or ``paper``); with ``robot: arm``, the arm's reachability
    (``arm.reachability_for``: the ``reachability`` stage on). ``fields`` set further
    ``PlannerConfig`` fields."""
    config = preset_config(preset, method=method, **fields)
    config.table_z = float(scene_config.table.top_z)
    config.static_models = [StaticModel(url, tuple(np.asarray(X)[:3, 3]),
                                        tuple(np.degrees(rpy_from_rotation(np.asarray(X)[:3, :3]))))
                            for url, X in static_models(scene_config)]
    config.motion = scene_config.sequencer
    config.view_points = tuple(tuple(X.translation()) for X in camera_poses(scene_config))
    mu = scene_config.pad_friction
    if mu is None and config.gripper.pad_friction is None:
        mu = _model_pad_friction(config.gripper.model)
    if mu is not None:
        config.gripper = replace(config.gripper, pad_friction=float(mu))
    if scene_config.robot == "arm" and "reachability" not in fields:
        from .arm import reachability_for

        config.reachability = reachability_for(scene_config)
    config.validate()
    return config


@lru_cache(maxsize=8)
def _model_pad_friction(model: str) -> float | None:
    """The pad friction the gripper's Drake model sets (``GripperModel.from_sdf``)."""
    from ..world.gripper import GripperModel

    return GripperModel.from_sdf(model).pad_friction
