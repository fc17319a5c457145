"""What the planner is told: its configuration (the world and the method) and what it
reports back (``PlannerStatus``). ``planning.GraspPlanner`` plans with them; everything
here is re-exported there."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._config import from_mapping
from .generators.baselines import BaselineConfig
from ..errors import ConfigError
from .filtering import FilterConfig
from .generators import METHODS
from ..world.gripper import DEFAULT_GRIPPER, GripperModel
from .matching import MatchingConfig
from .observation import ObservationConfig
from .ranking import FallbackConfig, RankingConfig
from ..world.schedule import SequencerConfig
from .segmentation import SegmentationConfig
from ..world.transforms import make_pose
from .unseen import UnseenConfig

PLANNED, NO_GRASP, INVALID_INPUT = "planned", "no_grasp", "invalid_input"


@dataclass
class Workspace:
    """The box of W in which the object may be; points outside it are ignored (metres)."""

    #: Centre of the box; None: above the table's centre, (0, 0, table_z) (0 without a table).
    center: tuple[float, float, float] | None = None
    half_extents: tuple[float, float, float] = (0.6, 0.6, 0.6)

    def box(self, table_z: float | None) -> tuple[np.ndarray, np.ndarray]:
        c = np.asarray(self.center if self.center is not None
                       else (0.0, 0.0, table_z or 0.0), float)
        h = np.asarray(self.half_extents, float)
        return c - h, c + h


@dataclass
class StaticModel:
    """A model of the static scene, welded to W at ``translation`` and ``rpy_deg``."""

    model: str
    translation: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def X_WM(self) -> np.ndarray:
        return make_pose(self.translation, rpy=np.radians(self.rpy_deg))


@dataclass
class PlannerConfig:
    """How the planner plans (lengths in metres), and what it knows of the world."""

    #: part (the dictionary's prototypes) | per-example | whole-object | antipodal | centroid
    method: str = "part"
    # -- the world -------------------------------------------------------------------------
    #: The gripper that executes the grasps.
    gripper: GripperModel = DEFAULT_GRIPPER
    #: The executor's motion: safe height and pre-grasp distance are checked for collisions.
    motion: SequencerConfig = field(default_factory=SequencerConfig)
    #: World height of the table top: points at or below it are not the object (None: no
    #: table).
    table_z: float | None = 0.0
    #: The static scene for the gripper's collision check (e.g. the table model); empty:
    #: a slab with its top at ``table_z``.
    static_models: list[StaticModel] = field(default_factory=list)
    workspace: Workspace = field(default_factory=Workspace)
    #: Camera positions in W, used when the camera poses do not come with the cloud.
    view_points: tuple[tuple[float, float, float], ...] = ()
    # -- the method ------------------------------------------------------------------------
    observation: ObservationConfig = field(default_factory=ObservationConfig)
    matching: MatchingConfig = field(default_factory=MatchingConfig)
    baselines: BaselineConfig = field(default_factory=BaselineConfig)
    filtering: FilterConfig = field(default_factory=FilterConfig)
    fallback: FallbackConfig = field(default_factory=FallbackConfig)
    #: The guess of the space the cameras could not see (for the filter and the ranking).
    unseen: UnseenConfig = field(default_factory=UnseenConfig)
    ranking: RankingConfig = field(default_factory=RankingConfig)
    #: Clutter: plan on one segment (object) of the cloud at a time, the rest obstacles.
    segmentation: SegmentationConfig = field(default_factory=SegmentationConfig)
    #: Length of the ranked, filtered candidate list.
    max_candidates: int = 5
    #: Check the gripper's Drake model against the static scene with SceneGraph queries.
    check_static_scene: bool = True

    def validate(self, where: str = "planner") -> None:
        """Raises ``ConfigError`` naming the field when a value is out of range."""
        if self.method not in METHODS:
            raise ConfigError(f"{where}.method: expected one of {list(METHODS)}, "
                              f"got {self.method!r}")
        if self.max_candidates < 1:
            raise ConfigError(f"{where}.max_candidates: expected >= 1, got {self.max_candidates}")
        views = np.asarray(self.view_points, float)
        if views.size and (views.ndim != 2 or views.shape[1] != 3):
            raise ConfigError(f"{where}.view_points: expected a list of [x, y, z]")
        if not np.all(np.asarray(self.workspace.half_extents, float) > 0):
            raise ConfigError(f"{where}.workspace.half_extents: expected 3 positive lengths")
        for name, sub in (("gripper", self.gripper), ("motion", self.motion),
                          ("observation", self.observation), ("filtering", self.filtering),
                          ("fallback", self.fallback),
                          ("ranking", self.ranking), ("segmentation", self.segmentation)):
            try:
                sub.validate(f"{where}.{name}")
            except ValueError as e:
                raise ConfigError(str(e)) from None


def planner_config_from_mapping(data, where: str = "planner") -> PlannerConfig:
    """A ``PlannerConfig`` from a mapping (e.g. YAML), with errors naming the field."""
    return from_mapping(PlannerConfig, data, where)


@dataclass(frozen=True)
class PlannerStatus:
    """What the planner did: ``code`` is planned, no_grasp or invalid_input."""

    code: str
    message: str
    n_points: int = 0                   # observed object points, voxel-averaged
    n_candidates: int = 0               # before filtering
    rejections: dict = field(default_factory=dict)   # reason -> count
    planning_ms: float = 0.0
    n_input: int = 0                    # points in the cloud as given
    n_object_points: int = 0            # finite, in the workspace, above the table
    #: Lowest and highest corner of the observed object points' box (None: none seen).
    bounds_min: tuple | None = None
    bounds_max: tuple | None = None
    #: Where the camera positions came from: camera_poses (port), config, estimated (blind:
    #: guessed from the cloud, ``unseen.guess_view_point``) or none.
    view_source: str = "none"
    #: The generator of the chosen grasp (a method name; "" when none).
    chosen_method: str = ""
    #: Clutter (segmentation on): segments found, planned on, and the chosen one's
    #: clearance to its nearest neighbour (m; None: not segmented or alone).
    n_segments: int = 0
    segments_planned: int = 0
    clearance: float | None = None

    def to_dict(self) -> dict:
        return {"code": self.code, "message": self.message, "n_points": self.n_points,
                "n_candidates": self.n_candidates, "rejections": dict(self.rejections),
                "planning_ms": self.planning_ms, "n_input": self.n_input,
                "n_object_points": self.n_object_points,
                "bounds_min": None if self.bounds_min is None else list(self.bounds_min),
                "bounds_max": None if self.bounds_max is None else list(self.bounds_max),
                "view_source": self.view_source, "chosen_method": self.chosen_method,
                "n_segments": self.n_segments, "segments_planned": self.segments_planned,
                "clearance": self.clearance}
