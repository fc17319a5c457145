"""What the planner is told: its configuration (the world and the method) and what it
reports back (``PlannerStatus``). ``planning.GraspPlanner`` plans with them; everything
here is re-exported there."""

from __future__ import annotations

from dataclasses import dataclass, field, fields, replace

import numpy as np

from .._config import from_mapping
from .generators.common import BaselineConfig
from ..errors import ConfigError
from .filtering import FilterConfig
from .generators import LEARNED, METHODS
from ..world.gripper import DEFAULT_GRIPPER, GripperModel
from .matching import MatchingConfig
from .observation import ObservationConfig
from ..reach.config import ReachabilityConfig
from .ranking import FallbackConfig, RankingConfig
from ..world.schedule import SequencerConfig
from .segmentation import SegmentationConfig
from ..world.transforms import make_pose
from .unseen import UnseenConfig

PLANNED, NO_GRASP, INVALID_INPUT = "planned", "no_grasp", "invalid_input"
#: The geometric generators that propose beside the dictionary's parts when a ranker
#: chooses among them: those of the rules' fallback, the naive centroid grasp and its
#: relatives (``box``), which a ranker must be able to choose where they are what holds.
RANKED_GEOMETRIC = ("antipodal", "top-down", "edge-pinch", "bar-pinch", "centroid", "box")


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
class ContactConfig:
    """How the contact judgement (``filtering.max_contact_angle_deg``, ``min_pad_coverage``)
    reads the observed points between the pads (``contacts.contact_angle``)."""

    #: Points within this of a side's outermost point are where that pad first touches (m).
    band: float = 0.004
    #: Only points whose normals lie within this of the closing direction face a pad
    #: (degrees): a surface seen edge-on is not where a pad presses.
    max_facing_deg: float = 75.0
    #: Fewer facing points than this between the pads: the judgement cannot say.
    min_facing_points: int = 6
    #: The judgement ranks this many times ``max_candidates`` filtered grasps: those whose
    #: contacts hold may rank below others that do not.
    pool: int = 4

    def validate(self, where: str = "contacts") -> None:
        if not self.band > 0:
            raise ValueError(f"{where}.band: expected > 0 m, got {self.band}")
        if not 0 < self.max_facing_deg <= 90:
            raise ValueError(f"{where}.max_facing_deg: expected in (0, 90] degrees, "
                             f"got {self.max_facing_deg}")
        if self.min_facing_points < 1:
            raise ValueError(f"{where}.min_facing_points: expected >= 1, "
                             f"got {self.min_facing_points}")
        if self.pool < 1:
            raise ValueError(f"{where}.pool: expected >= 1, got {self.pool}")


@dataclass
class PlannerConfig:
    """How the planner plans (lengths in metres), and what it knows of the world."""

    #: part (the dictionary's prototypes) | per-example | whole-object | antipodal | centroid
    #: | top-down | edge-pinch | bar-pinch | box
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
    #: How the contact judgement reads the points between the pads.
    contacts: ContactConfig = field(default_factory=ContactConfig)
    #: Clutter: plan on one segment (object) of the cloud at a time, the rest obstacles.
    segmentation: SegmentationConfig = field(default_factory=SegmentationConfig)
    #: Length of the ranked, filtered candidate list.
    max_candidates: int = 5
    # -- the learned ranking ---------------------------------------------------------------
    #: A grasp-success model that orders the grasps of every generator (``ranker``):
    #: "default" (the one shipped, ``GraspRanker.default()``), an ``.npz`` file, or None:
    #: the hand-set rules (``fallback``, ``ranking``; ``PlannerConfig.rules()``) order them.
    #: Used when ``method`` is a learned one or ``proposers`` is given.
    ranker: str | None = "default"
    #: With a ranker: the generators that propose, none gated by another (None: ``method``
    #: and ``RANKED_GEOMETRIC``) ...
    proposers: tuple[str, ...] | None = None
    #: ... and how many of their grasps that pass the filter, taken in turn from each
    #: generator, the ranker scores (the best ``max_candidates`` are returned).
    ranker_pool: int = 30
    #: Check the gripper's Drake model against the static scene with SceneGraph queries.
    check_static_scene: bool = True
    #: The robot arm that executes the grasps: only those it can reach without collision
    #: are kept (the ``reachability`` stage, ``reach.stage``). None: any pose is reachable.
    reachability: ReachabilityConfig | None = None

    @classmethod
    def default(cls, **world) -> "PlannerConfig":
        """What ``PartGraspPlanner()`` plans with: the dictionary's parts and every
        geometric generator propose, the grasps that pass the filter are refined and
        ordered by the shipped grasp-success model (``GraspRanker.default()``).
        ``world``: facts about the world (``table_z``, ``gripper``, ``motion``,
        ``static_models``, ``workspace``, ``view_points``)."""
        return cls(**world)

    @classmethod
    def rules(cls, **world) -> "PlannerConfig":
        """The hand-set rules that decide among the generators' grasps (the fallback's fit
        and lever thresholds, the oblique band, the penalties, the second look, torque
        ranking; ``docs/heuristics.md``): the default before the learned ranking, kept
        for the comparison (its top-down grasps without the top pinches, as then)."""
        c = cls(**{"ranker": None, **world})
        c.baselines = replace(c.baselines, topdown_top_bands=())
        return c

    @classmethod
    def clutter(cls, **world) -> "PlannerConfig":
        """``default`` for a table of several objects (``evaluate-clutter``): one segment
        at a time (the rest obstacles), grasps whose contacts can hold first (pads within
        25 deg of the surfaces they touch, over 60 % of their length), a stronger
        preference for short levers (objects lying in a pile twist out more easily). The
        hand-set rules order the grasps: the ranker has not been validated in clutter (nor
        the top-down generator's top pinches, left off as in ``rules``)."""
        c = cls(**{"ranker": None, **world})
        c.baselines = replace(c.baselines, topdown_top_bands=())
        c.segmentation = replace(c.segmentation, enabled=True)
        c.filtering = replace(c.filtering, max_contact_angle_deg=25.0, min_pad_coverage=0.6)
        c.ranking = replace(c.ranking, torque_weight=0.5)
        return c

    @classmethod
    def paper(cls, **world) -> "PlannerConfig":
        """The paper's method and nothing else: the dictionary's prototypes fitted to the
        cloud, ranked by the paper's fit cost alone, the best that passes the collision
        filter against the observed cloud and the table executed. No geometric
        generators, no unseen-space guess, no repairs, centring or lowering, no
        preferences beyond the fit (lever arm, centroid, clearance, occlusion,
        alignment, upright), no polish."""
        c = cls(**{"method": "part", "ranker": None, **world})
        c.matching = replace(c.matching, centroid_weight=0.0, clearance_weight=0.0,
                             occlusion_weight=0.0, alignment_weight=0.0, upright_weight=0.0,
                             n_polish=0, adapt_width=False, dissimilarity="paper")
        c.filtering = replace(c.filtering, check_unseen=False, repair_offsets=(),
                              centring_clearance=None, max_lowering=0.0,
                              max_contact_angle_deg=None, min_pad_coverage=None)
        c.fallback = replace(c.fallback, methods=(), second_look=False)
        c.ranking = replace(c.ranking, torque_weight=0.0)
        c.segmentation = replace(c.segmentation, enabled=False)
        return c

    def ranks(self, method: str | None = None) -> bool:
        """Whether a planner with this config (and ``method``, default its own) orders its
        grasps by ``ranker``: the learned pipeline (``ranked_stages``)."""
        m = self.method if method is None else method
        return self.ranker is not None and (m in LEARNED or self.proposers is not None)

    def validate(self, where: str = "planner") -> None:
        """Raises ``ConfigError`` naming the field when a value is out of range."""
        if self.method not in METHODS:
            raise ConfigError(f"{where}.method: expected one of {list(METHODS)}, "
                              f"got {self.method!r}")
        if self.max_candidates < 1:
            raise ConfigError(f"{where}.max_candidates: expected >= 1, got {self.max_candidates}")
        if self.ranker is not None and not (isinstance(self.ranker, str) and self.ranker):
            raise ConfigError(f"{where}.ranker: expected 'default', a ranker file or null, "
                              f"got {self.ranker!r}")
        if self.proposers is not None:
            bad = [m for m in self.proposers if m not in METHODS]
            if bad or not self.proposers:
                raise ConfigError(f"{where}.proposers: expected a non-empty list of "
                                  f"{list(METHODS)}, got {list(self.proposers)!r}")
        if not (isinstance(self.ranker_pool, int) and self.ranker_pool >= 1):
            raise ConfigError(f"{where}.ranker_pool: expected an integer >= 1, got "
                              f"{self.ranker_pool!r}")
        views = np.asarray(self.view_points, float)
        if views.size and (views.ndim != 2 or views.shape[1] != 3):
            raise ConfigError(f"{where}.view_points: expected a list of [x, y, z]")
        if not np.all(np.asarray(self.workspace.half_extents, float) > 0):
            raise ConfigError(f"{where}.workspace.half_extents: expected 3 positive lengths")
        for name in ("gripper", "motion", "observation", "matching", "baselines", "filtering",
                     "fallback", "unseen", "ranking", "contacts", "segmentation"):
            sub = getattr(self, name)
            if not hasattr(sub, "validate"):
                continue
            try:
                sub.validate(f"{where}.{name}")
            except ValueError as e:
                raise ConfigError(str(e)) from None
        if self.reachability is not None:
            if not isinstance(self.reachability, ReachabilityConfig):
                raise ConfigError(f"{where}.reachability: expected a ReachabilityConfig or "
                                  f"None, got {type(self.reachability).__name__}")
            try:
                self.reachability.validate(f"{where}.reachability")
            except ValueError as e:
                raise ConfigError(str(e)) from None


#: The presets by name (``evaluate --preset``): functions of the world's facts.
PRESETS = {"default": PlannerConfig.default, "rules": PlannerConfig.rules,
           "clutter": PlannerConfig.clutter, "paper": PlannerConfig.paper}


def preset_config(preset: str, **world) -> PlannerConfig:
    """``PRESETS[preset](**world)``, or a ``ConfigError`` naming the presets."""
    if preset not in PRESETS:
        raise ConfigError(f"preset: expected one of {sorted(PRESETS)}, got {preset!r}")
    return PRESETS[preset](**world)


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
    #: The stages that ran, in order (``state.StageRecord``: name, ms, counts in and out).
    stages: tuple = ()

    def to_dict(self) -> dict:
        """Every field, JSON-ready (tuples as lists, stage records as dicts)."""
        out = {}
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name == "stages":
                v = [r.to_dict() for r in v]
            elif isinstance(v, tuple):
                v = list(v)
            elif isinstance(v, dict):
                v = dict(v)
            out[f.name] = v
        return out
