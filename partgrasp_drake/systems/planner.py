"""The grasp planner as a Drake system: point cloud in, ranked collision-free grasps out.

``plan_grasps`` is the whole pipeline as a free function (matching or a
baseline generator, then the filter); ``PartGraspPlanner`` wraps it in a
``LeafSystem`` that plans when its input cloud changes and caches the result.
"""

from __future__ import annotations

import logging
import time
import zlib
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.perception import PointCloud
from pydrake.systems.framework import BasicVector, LeafSystem, ValueProducer

from .._config import from_mapping
from ..baselines import METHODS, make_generator
from ..dictionary import PartDictionary
from ..errors import ConfigError
from ..filtering import FilterConfig, GraspFilter, StaticScene
from ..matching import GraspCandidate, MatchingConfig
from ..observation import clean_points, voxel_downsample

log = logging.getLogger(__name__)

PLANNED, NO_GRASP, INVALID_INPUT = "planned", "no_grasp", "invalid_input"


@dataclass
class PlannerConfig:
    """How ``PartGraspPlanner`` plans (lengths in metres)."""

    #: part (the dictionary's prototypes) | per-example | whole-object | antipodal | centroid
    method: str = "part"
    matching: MatchingConfig = field(default_factory=MatchingConfig)
    filtering: FilterConfig = field(default_factory=FilterConfig)
    #: Length of the ranked, filtered candidate list.
    max_candidates: int = 5
    #: Check the gripper against the known static scene with Drake queries: the table,
    #: whose top is at ``matching.table_z`` (the height below which points are table).
    check_static_scene: bool = True

    def validate(self, where: str = "planner") -> None:
        """Raises ``ConfigError`` naming the field when a value is out of range."""
        if self.method not in METHODS:
            raise ConfigError(f"{where}.method: expected one of {list(METHODS)}, "
                              f"got {self.method!r}")
        if self.max_candidates < 1:
            raise ConfigError(f"{where}.max_candidates: expected >= 1, got {self.max_candidates}")
        views = np.asarray(self.matching.view_points, float)
        if views.size and (views.ndim != 2 or views.shape[1] != 3):
            raise ConfigError(f"{where}.matching.view_points: expected a list of [x, y, z]")


def planner_config_from_mapping(data, where: str = "planner") -> PlannerConfig:
    """A ``PlannerConfig`` from a mapping (e.g. YAML), with errors naming the field."""
    return from_mapping(PlannerConfig, data, where)


@dataclass(frozen=True)
class PlannerStatus:
    """What the planner did: ``code`` is planned, no_grasp or invalid_input."""

    code: str
    message: str
    n_points: int = 0
    n_candidates: int = 0               # before filtering
    rejections: dict = field(default_factory=dict)   # reason -> count
    planning_ms: float = 0.0

    def to_dict(self) -> dict:
        return {"code": self.code, "message": self.message, "n_points": self.n_points,
                "n_candidates": self.n_candidates, "rejections": dict(self.rejections),
                "planning_ms": self.planning_ms}


def points_from_cloud(cloud) -> np.ndarray:
    """(N, 3) points of a Drake ``PointCloud`` or an array-like."""
    if isinstance(cloud, PointCloud):
        return np.asarray(cloud.xyzs(), dtype=float).T
    a = np.asarray(cloud, dtype=float)
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError(f"expected an (N, 3) array of points, got shape {a.shape}")
    return a


def observe(points, config: PlannerConfig):
    """The object points of a cloud, voxel-averaged: ``(obs, n_object_points, status)``.

    ``status`` is None when the cloud is usable; otherwise it says why not.
    """
    try:
        p = points_from_cloud(points)
    except ValueError as e:
        return None, 0, PlannerStatus(INVALID_INPUT, str(e))
    if len(p) == 0:
        return None, 0, PlannerStatus(INVALID_INPUT, "the point cloud is empty")
    above = clean_points(p, config.matching)
    if len(above) == 0 and not np.isfinite(p).all(axis=1).any():
        return None, 0, PlannerStatus(INVALID_INPUT, f"all {len(p)} points are NaN or infinite")
    if len(above) < config.matching.min_points:
        return None, len(above), PlannerStatus(
            NO_GRASP, f"only {len(above)} object points above the table "
            f"(need {config.matching.min_points})", n_points=len(above))
    # One voxel-averaged cloud for matching and filtering alike: a dense snapshot
    # (two fused 640x480 views hold ~15k object points) costs no more than a sparse one.
    return voxel_downsample(above, config.matching.voxel_size), len(above), None


def plan_grasps(points, generator, grasp_filter: GraspFilter, config: PlannerConfig,
                observation=None) -> tuple[list[GraspCandidate], PlannerStatus]:
    """Candidates from ``generator``, filtered, best first; and the status.

    ``observation`` is ``observe(points, config)`` when the caller has it already.
    """
    t0 = time.perf_counter()
    obs, n_points, bad = observation or observe(points, config)

    def status(code, message, **kw):
        return PlannerStatus(code, message, n_points=n_points,
                             planning_ms=(time.perf_counter() - t0) * 1e3, **kw)

    if bad is not None:
        return [], status(bad.code, bad.message)
    candidates = generator(obs)
    if not candidates:
        return [], status(NO_GRASP, "no grasp hypothesis fits the cloud")
    result = grasp_filter.filter(candidates, obs, config.max_candidates)
    if not result.accepted:
        counts = ", ".join(f"{k} {v}" for k, v in sorted(result.counts.items()))
        return [], status(NO_GRASP, f"all {len(candidates)} candidates rejected ({counts})",
                          n_candidates=len(candidates), rejections=result.counts)
    return result.accepted, status(PLANNED, f"{len(result.accepted)} grasps",
                                   n_candidates=len(candidates), rejections=result.counts)


def _fingerprint(points: np.ndarray) -> int:
    return zlib.crc32(np.ascontiguousarray(points, dtype=np.float32).tobytes()) ^ len(points)


class PartGraspPlanner(LeafSystem):
    """Plans a grasp on the object in a point cloud, by fitting dictionary parts.

    .. pydrake_system::

        name: PartGraspPlanner
        input_ports:
        - point_cloud
        output_ports:
        - X_WG
        - grasp_width
        - grasp_candidates
        - status

    ``point_cloud`` is a ``PointCloud`` in the world frame W (non-finite
    points are ignored; the table is removed above ``matching.table_z``).
    ``X_WG`` (``RigidTransform``) and ``grasp_width`` (metres, size 1) are the
    best grasp: put the gripper frame G there, opened to the width. With no
    grasp they hold the identity and 0 and ``status`` says why.
    ``grasp_candidates`` is the ranked, filtered ``list[GraspCandidate]``;
    ``status`` a ``PlannerStatus`` (``code`` planned, no_grasp or
    invalid_input, a message, rejection counts per reason, planning time).

    The plan is a cache entry that depends only on the input port: it is
    computed when the cloud changes, not every step, and a cloud with the same
    points as the last one reuses the last plan. Bad clouds never raise inside
    the simulator; they give ``invalid_input`` or ``no_grasp``.

    Args:
        dictionary: a ``PartDictionary`` or the path of its ``.npz`` file
            (``None`` is allowed for the antipodal and centroid methods).
        config: a ``PlannerConfig``. Set ``config.matching.view_points`` to the
            camera positions so that unseen surface is not held against a part.
    """

    def __init__(self, dictionary=None, config: PlannerConfig | None = None, *, _share=None):
        super().__init__()
        if _share is not None:  # see clone(): same planner, new system
            self._config, self._dictionary = _share._config, _share._dictionary
            self._generator, self._filter = _share._generator, _share._filter
        else:
            self._config = config or PlannerConfig()
            self._config.validate()
            if isinstance(dictionary, (str, Path)):
                dictionary = PartDictionary.load(dictionary)
            self._dictionary = dictionary
            self._generator = make_generator(self._config.method, dictionary,
                                             self._config.matching)
            scene = (StaticScene(self._config.matching.table_z,
                                 margin=self._config.filtering.margin)
                     if self._config.check_static_scene else None)
            self._filter = GraspFilter(self._config.filtering, scene)
        self._last = None  # (fingerprint, plan, points): the same cloud gets the same plan

        self._cloud = self.DeclareAbstractInputPort("point_cloud",
                                                    AbstractValue.Make(PointCloud(0)))
        self._plan = self.DeclareCacheEntry(
            "plan", ValueProducer(allocate=AbstractValue.Make((([], None))).Clone,
                                  calc=self._calc_plan),
            {self._cloud.ticket()})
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
        """A new system with the same (already prepared) planner, for another diagram.

        Preparing the templates takes a fraction of a second; a diagram owns its
        systems, so running many trials wants one system each but not that cost.
        """
        return PartGraspPlanner(_share=self)

    @property
    def config(self) -> PlannerConfig:
        return self._config

    @property
    def last_plan(self) -> tuple[list[GraspCandidate], PlannerStatus] | None:
        """The most recent (candidates, status) this system computed, if any."""
        return self._last[1] if self._last is not None else None

    @property
    def last_cloud(self) -> np.ndarray | None:
        """The object points (voxel-averaged, (N, 3)) that ``last_plan`` was planned on."""
        return self._last[2] if self._last is not None else None

    @property
    def dictionary(self):
        return self._dictionary

    def plan(self, cloud) -> tuple[list[GraspCandidate], PlannerStatus]:
        """Plans for a cloud outside any diagram (a PointCloud or an (N, 3) array)."""
        t0 = time.perf_counter()
        try:
            observation = observe(cloud, self._config)
            obs = observation[0]
            key = None if obs is None else _fingerprint(obs)
            if key is not None and self._last is not None and self._last[0] == key:
                return self._last[1]
            result = plan_grasps(None, self._generator, self._filter, self._config, observation)
        except Exception as e:  # never let a bad cloud take the simulation down
            log.warning("planning failed", exc_info=True)
            obs, key = None, None
            result = ([], PlannerStatus(INVALID_INPUT, f"planning failed: {e}"))
        # Report the time from the raw cloud, observation included.
        cands, status = result
        status = replace(status, planning_ms=(time.perf_counter() - t0) * 1e3)
        result = (cands, status)
        self._last = (key, result, obs)
        return result

    def _calc_plan(self, context, value):
        value.set_value(self.plan(self._cloud.Eval(context)))

    def _result(self, context):
        return self._plan.Eval(context)

    def _calc_X_WG(self, context, output):
        cands, _ = self._result(context)
        output.set_value(RigidTransform(cands[0].X_WG) if cands else RigidTransform())

    def _calc_width(self, context, output: BasicVector):
        cands, _ = self._result(context)
        output.SetAtIndex(0, cands[0].width if cands else 0.0)

    def _calc_candidates(self, context, output):
        output.set_value(list(self._result(context)[0]))

    def _calc_status(self, context, output):
        status = self._result(context)[1]
        output.set_value(status if status is not None else PlannerStatus(NO_GRASP, "not planned"))
