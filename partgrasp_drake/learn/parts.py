"""Part candidates (paper Sec. III): object surface inside gripper-centred ROIs, in G.

For every demonstrated grasp, the object's surface cloud is expressed in the
gripper frame G (``p_GQ = X_GO p_OQ``) and cut by each ROI of the grasp's type.
Each non-trivial cut is a *part candidate* that remembers where it came from.
"""

from __future__ import annotations

import logging
import zlib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from .._config import NonEmptyStr, Vector3, from_mapping
from .._io import load_yaml
from .demos import Demonstrations, GraspType
from ..errors import ConfigError
from ..world.gripper import MAX_OPENING
from ..world.objects import DEFAULT_SPACING, ObjectModel, load_object
from ..world.transforms import invert, rotate_vectors, transform_points

log = logging.getLogger(__name__)

ROI_FORMAT_VERSION = 1
DEFAULT_MIN_POINTS = 20


@dataclass(frozen=True)
class ROI:
    """A box region of interest in G: ``center`` and ``half_extents`` (metres)."""

    name: NonEmptyStr
    center: Vector3
    half_extents: Vector3

    def validate(self, where: str) -> None:
        if not all(h > 0 for h in self.half_extents):
            raise ValueError(f"{where}.half_extents: expected a list of 3 positive numbers, "
                             f"got {list(self.half_extents)}")

    def bounded(self, width: float) -> "ROI":
        """The ROI with its x half-extent clipped to the finger opening (``width / 2``)."""
        hx, hy, hz = self.half_extents
        return ROI(self.name, self.center, (min(hx, width / 2), hy, hz))

    def contains(self, p_GQ: np.ndarray) -> np.ndarray:
        return np.all(np.abs(np.asarray(p_GQ) - np.asarray(self.center))
                      <= np.asarray(self.half_extents), axis=1)


@dataclass(frozen=True)
class GraspTypeConfig:
    default_width: float
    rois: tuple[ROI, ...]

    def validate(self, where: str) -> None:
        if not 0 < self.default_width <= MAX_OPENING:
            raise ValueError(f"{where}.default_width: expected a number in (0, {MAX_OPENING}], "
                             f"got {self.default_width!r}")
        if not self.rois:
            raise ValueError(f"{where}.rois: expected a non-empty list")
        names = [r.name for r in self.rois]
        for i, name in enumerate(names):
            if name in names[:i]:
                raise ValueError(f"{where}.rois[{i}].name: expected a unique string, "
                                 f"got {name!r}")


@dataclass(frozen=True)
class ROIConfig:
    """ROI sets per grasp type (see ``partgrasp_drake/rois.yaml``)."""

    grasp_types: dict[GraspType, GraspTypeConfig]

    def validate(self, where: str) -> None:
        if not self.grasp_types:
            raise ValueError(f"{where}: grasp_types: expected a mapping of grasp type -> ROI set")

    def __getitem__(self, grasp_type: str) -> GraspTypeConfig:
        if grasp_type not in self.grasp_types:
            raise ConfigError(f"ROI config has no ROIs for grasp type {grasp_type!r} "
                              f"(it defines {sorted(self.grasp_types)})")
        return self.grasp_types[grasp_type]


def parse_roi_config(data, source: str = "<rois>") -> ROIConfig:
    """Validates the parsed YAML of an ROI file (``format_version`` and ``grasp_types``)."""
    # The version first: a file of another version may have other fields.
    version = data.get("format_version") if isinstance(data, dict) else None
    if version != ROI_FORMAT_VERSION:
        raise ConfigError(f"{source}: format_version must be {ROI_FORMAT_VERSION}, "
                          f"got {version!r}")
    body = {k: v for k, v in data.items() if k != "format_version"}
    return from_mapping(ROIConfig, body, file=source)


def load_roi_config(path: str | Path | None = None) -> ROIConfig:
    """Reads an ROI config; ``None`` gives the packaged default (``rois.yaml``)."""
    if path is None:
        with resources.as_file(resources.files("partgrasp_drake") / "rois.yaml") as p:
            return parse_roi_config(load_yaml(p, ConfigError), "rois.yaml (default)")
    return parse_roi_config(load_yaml(path, ConfigError), str(path))


@dataclass(frozen=True)
class PartCandidate:
    """Surface points ``p_GQ`` of one object inside one ROI of one demonstrated grasp.

    The one candidate type: extraction makes them, and ``PartDictionary.candidates``
    (the training experience, saved and loaded with the dictionary) holds them.
    """

    points: np.ndarray      # (n, 3) in G
    normals: np.ndarray     # (n, 3) in G
    grasp_index: int
    object: str
    grasp_type: str
    roi: ROI                # already bounded by the grasp's width
    width: float
    X_OG: np.ndarray
    #: Indices of the points in the object's sampled cloud (how a dictionary file keeps them).
    point_indices: np.ndarray | None = None

    def __len__(self) -> int:
        return len(self.points)


@dataclass(frozen=True)
class WholeObject:
    """A demonstrated grasp's whole object surface, in G."""

    points: np.ndarray
    normals: np.ndarray


def object_seed(seed: int, name: str) -> int:
    """A per-object sampling seed: stable across runs and independent of object order."""
    return (int(seed) * 1_000_003 + zlib.crc32(name.encode())) % (2 ** 32)


def load_demo_objects(demos: Demonstrations) -> dict[str, ObjectModel]:
    return {name: load_object(path, name) for name, path in demos.objects.items()}


def extract_candidates(demos: Demonstrations, roi_config: ROIConfig | None = None,
                       spacing: float = DEFAULT_SPACING, seed: int = 0,
                       min_points: int = DEFAULT_MIN_POINTS,
                       objects: dict[str, ObjectModel] | None = None, progress=None
                       ) -> tuple[list[PartCandidate], dict[int, WholeObject]]:
    """Cuts the part candidates of every demonstrated grasp.

    Returns the candidates and, per grasp index, the whole object cloud in G
    (the training experience the whole-object baseline needs). Candidates with
    fewer than ``min_points`` points are dropped with a warning. ``progress()`` is
    called once per object sampled and once per grasp cut.
    """
    tick = progress or (lambda: None)
    roi_config = roi_config or load_roi_config()
    objects = objects or load_demo_objects(demos)
    # Clouds at float32 precision: the dictionary file keeps them so, and a saved and
    # reloaded dictionary is then the very one that was learned.
    clouds = {}
    for n, m in objects.items():
        clouds[n] = tuple(np.asarray(a, np.float32).astype(float)
                          for a in m.sample_surface(spacing, object_seed(seed, n)))
        tick()
    candidates, whole = [], {}
    for gi, g in enumerate(demos.grasps):
        tick()
        tcfg = roi_config[g.grasp_type]
        width = g.width if g.width is not None else tcfg.default_width
        p_OQ, n_OQ = clouds[g.object]
        X_GO = invert(g.X_OG)
        p_GQ, n_GQ = transform_points(X_GO, p_OQ), rotate_vectors(X_GO, n_OQ)
        whole[gi] = WholeObject(p_GQ, n_GQ)
        for roi in tcfg.rois:
            roi_b = roi.bounded(width)
            m = roi_b.contains(p_GQ)
            if m.sum() < min_points:
                log.warning("grasp %d (%s, %s), ROI %s: only %d surface points (< %d); "
                            "candidate dropped", gi, g.object, g.grasp_type, roi.name,
                            int(m.sum()), min_points)
                continue
            candidates.append(PartCandidate(p_GQ[m], n_GQ[m], gi, g.object, g.grasp_type,
                                            roi_b, width, g.X_OG, np.flatnonzero(m)))
    if not candidates:
        raise ConfigError("no part candidate has enough points: check the grasp poses "
                          "(X_OG puts G where the object is?) and the ROI sizes")
    return candidates, whole
