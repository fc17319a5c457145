"""What the planner's stages pass each other: ``PlanState`` (frozen; a stage returns a new
one), the ``Target`` it plans on (one object, or a segment of a cluttered cloud), and the
``Stage`` contract.

A stage is an object with a ``name``, a ``scope`` and ``run(state) -> state``:

- ``scope = "scene"``: run once per plan (observe, segment, unseen, choose);
- ``scope = "object"``: run once per target, in order (propose, rank, filter, refine...),
  on a state whose ``target`` is that object.

``GraspPlanner`` runs the scene stages before the first object stage, then the object
stages on each target, then the scene stages after the last object stage. A stage never
mutates the state or anything in it: it returns ``state.but(field=value, ...)``.
"""

from __future__ import annotations

import copy
from dataclasses import asdict, dataclass, field, replace
from functools import cached_property

import numpy as np

from .config import PlannerStatus
from .observation import ObservedCloud

_EMPTY = np.zeros((0, 3))


def with_unseen(obs: ObservedCloud, unseen: np.ndarray) -> ObservedCloud:
    """A copy of ``obs`` (sharing its tables) that carries the guessed unseen space
    ``unseen``, for generators that reason about thickness; ``obs`` is left as it is."""
    out = copy.copy(obs)
    out.unseen = unseen
    return out


@dataclass(frozen=True, eq=False)
class Target:
    """One object to plan on, and what its grasps must stay clear of."""

    #: The object's observed points (a segment of the cloud in clutter).
    obs: ObservedCloud
    #: Every observed point: the gripper must not hit any.
    obstacles: np.ndarray
    #: The guessed space no camera saw behind this object (``unseen.unseen_points``).
    unseen: np.ndarray = field(default_factory=lambda: _EMPTY)
    #: The unseen space the gripper must stay out of (behind every segment, in clutter).
    unseen_all: np.ndarray = field(default_factory=lambda: _EMPTY)
    #: A single object, not a segment among others.
    alone: bool = True
    #: Clutter: distance to the nearest other segment (m; inf alone), and whether a grasp
    #: already failed near it.
    clearance: float = float("inf")
    near_failure: bool = False

    @cached_property
    def body(self) -> np.ndarray:
        """Seen and guessed points of the object: what lies between the fingers."""
        return np.concatenate([self.obs.points, self.unseen])

    @cached_property
    def com(self) -> np.ndarray:
        """The centre of mass estimated from the seen and guessed points."""
        return self.body.mean(axis=0)


@dataclass(frozen=True)
class StageRecord:
    """What one stage did: its name, time (ms) and candidate counts in and out."""

    name: str
    ms: float
    n_in: int
    n_out: int
    #: The target (segment index) it ran on; -1 for scene stages.
    target: int = -1

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True, eq=False)
class PlanState:
    """Everything a plan has found so far (see the module doc)."""

    #: The planner's context: config, generators, the plan's memoised filter.
    context: object
    status: PlannerStatus
    #: The plan's input as given: the cloud (a Drake ``PointCloud`` or (N, 3)), the camera
    #: poses (None: the config's view points), where grasps already failed (M, 3).
    cloud: object = None
    camera_poses: object = None
    avoid: object = None
    obs: ObservedCloud | None = None
    #: The objects to plan on (``segment``); empty until then: the whole observation.
    targets: tuple = ()
    #: Object stages: the target they plan on and its index.
    target: Target | None = None
    index: int = -1
    #: Ranked grasp hypotheses, and those of them that passed the filter (in rank order).
    candidates: tuple = ()
    accepted: tuple = ()
    #: Rejections of the last filter, reason -> count.
    rejections: dict = field(default_factory=dict)
    #: The candidates the last filter ran on (a filter skips when they have not changed).
    filtered: tuple | None = None
    #: How many of ``candidates`` have been ranked (``rank`` ranks the others).
    ranked: int = 0
    #: Where the geometric generators' proposals start in ``candidates`` when they joined
    #: the part grasps (None: they have not).
    joined_at: int | None = None
    #: The ranking has put the joined geometric grasps behind the good part fits and the
    #: poor grasps behind the others (``object_stages.rank``).
    joined_ranked: bool = False
    #: Object results, one final state per planned target (for ``choose``).
    results: tuple = ()
    #: Records of the stages that ran.
    stages: tuple = ()
    #: The plan is over (bad input, nothing observed): later stages do not run.
    done: bool = False

    def but(self, **changes) -> "PlanState":
        return replace(self, **changes)

    @property
    def config(self):
        return self.context.config

    @property
    def joined(self) -> bool:
        """Whether geometric grasps were proposed beside the part grasps."""
        return self.joined_at is not None


class Stage:
    """Base class of the planner's stages (see the module doc for the contract)."""

    name: str = "stage"
    scope: str = "object"

    def run(self, state: PlanState) -> PlanState:  # pragma: no cover - abstract
        raise NotImplementedError

    def counts(self, before: PlanState, after: PlanState) -> tuple[int, int]:
        """Candidate counts in and out, for ``StageRecord`` (default: the candidates)."""
        return len(before.candidates), len(after.candidates)

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.name!r}>"
