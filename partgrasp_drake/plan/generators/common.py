"""What the geometric generators share: their configuration and a few helpers.

The geometric generators learn nothing; they are the comparisons for the part
dictionary (and the planner's fallbacks). Each turns an ``ObservedCloud`` into
ranked ``GraspCandidate``s and shares the filter and the executor with the part
planner:

- ``antipodal`` (``antipodal``): pairs of observed points with opposing normals
  that fit between the fingers.
- ``centroid`` (``centroid``): the naive floor: one top-down grasp at the centre
  of the cloud's horizontal bounding box, a little below its top, closing across
  the box's narrower side, fully open.
- ``top-down`` (``top_down``): top-down grasps across the cloud's horizontal minor
  axis at several places along its major axis, each a little below the local top,
  opened to the local width plus clearance (the planner's fallback).
- ``bar-pinch`` (``bar_pinch``): top-down pinches across narrow raised features
  (handles beside a body, rims, bars) in several directions, on height profiles.
- ``edge-pinch`` (``edge_pinch``): thin horizontal parts (handles, rims, flat lips)
  pinched from the side with a vertical closing line: gravity then has no lever arm
  about the closing line, which is what pads at low friction need on a long handle.
- ``box`` (``box``): the centroid grasp's relatives, for a grasp-success model to choose
  among: both horizontal axes, several places and heights, wide open.

The template baselines (``per-example``, ``whole-object``) are the matcher
with other templates (``templates``); the package (``generators``) maps method
names to all of them.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np

from ..candidates import GraspCandidate
from ..observation import ObservedCloud

#: "From the camera's side" when no camera is known: along +x of W (the side our scenes'
#: cameras look from), a convention rather than a setting.
DEFAULT_HEADING = (1.0, 0.0, 0.0)


@dataclass
class BaselineConfig:
    """Parameters of the geometric generators (lengths in metres)."""

    #: Antipodal: observed points tried as the first contact ...
    antipodal_samples: int = 400
    #: ... paired with points whose normal and the closing line make at most this angle ...
    antipodal_max_angle_deg: float = 25.0
    #: ... at least this far away (no pair within one surface patch) ...
    antipodal_min_span: float = 0.01
    #: ... opening this much wider than the pair, per side, within the stroke (the
    #: top-down grasps open by this much too).
    antipodal_finger_clearance: float = 0.02
    #: Distinct antipodal grasps kept (nearer than ``dedupe_distance`` with an approach within
    #: ``dedupe_cos`` of a kept one counts as the same grasp).
    antipodal_n_best: int = 30
    dedupe_distance: float = 0.01
    dedupe_cos: float = 0.9
    #: An approach this close to the closing axis (|sin| below it) is not tried.
    min_approach_sin: float = 0.2
    #: Centroid: G this far below the cloud's top.
    centroid_depth: float = 0.02
    #: Ranking: added cost per 10 cm between G and the observed centroid.
    centroid_weight: float = 0.05
    #: Top-down: places along the major axis (evenly spread over its extent) ...
    topdown_positions: int = 7
    #: ... each taking the points within this half-length along the major axis ...
    topdown_slice: float = 0.015
    #: ... and skipped when fewer than this many points lie there (no local top to trust).
    topdown_min_points: int = 3
    #: A slice wider than the opening is pinched at its top instead when the points within
    #: one of these heights of its top fit it (a knob or a rim above a body beyond the
    #: stroke), tried in this order; G then as high as keeps the fingertips
    #: ``topdown_tip_clearance`` above the points below that band, at most
    #: ``centroid_depth`` below the top. Empty: wide slices are skipped.
    topdown_top_bands: tuple[float, ...] = (0.03, 0.02, 0.012)
    topdown_tip_clearance: float = 0.004
    #: Edge pinch: observed points tried ...
    edge_samples: int = 200
    #: ... each with the observed and unseen points within this horizontal radius as its
    #: column; a
    #: column at most ``edge_max_thickness`` tall whose lowest point stands at least
    #: ``edge_min_bottom_gap`` above the table is a thin part with room for a finger below.
    edge_radius: float = 0.01
    edge_max_thickness: float = 0.045
    edge_min_bottom_gap: float = 0.02
    #: ... opened this much wider than the column, per side (a finger goes under a handle).
    edge_finger_clearance: float = 0.01
    #: The space where the lower finger goes must have been seen free: at most this
    #: fraction of it hidden from every camera (under a body's far rim it all is).
    edge_max_hidden_below: float = 0.5
    #: Bar pinch (``bar_pinch``): closing directions tried, evenly over 180 deg from the
    #: cloud's major axis; height-profile bins; a local top is the highest bin within
    #: ``bar_peak_window`` bins; a run is higher than the tips + ``bar_margin``; runs
    #: narrower than ``bar_min_span`` are noise.
    bar_yaws: int = 8
    bar_bin: float = 0.002
    bar_peak_window: int = 5
    bar_margin: float = 0.002
    bar_min_span: float = 0.004
    #: ... opened this much wider than the run, per side; tips this far above the table.
    bar_finger_clearance: float = 0.01
    bar_tip_clearance: float = 0.006
    #: ... the bands across the closing direction are this many to a finger's depth (the
    #: profile's resolution that way).
    bar_rows_per_finger: int = 4
    #: Box (``box``): fingertips at least this far above the cloud's lowest point ...
    box_tip_clearance: float = 0.006
    #: ... the narrower opening is the local width plus this much per side, proposed
    #: beside the full stroke when they differ by more than ``box_width_step`` ...
    box_finger_clearance: float = 0.01
    box_width_step: float = 0.015
    #: ... and objects longer than this along the fingers' axis are also grasped a quarter
    #: of the way to each end.
    box_long: float = 0.08
    seed: int = 0

    def validate(self, where: str = "baselines") -> None:
        """Raises ValueError naming the field when a value has the wrong type or is out of
        range."""
        for name in ("antipodal_samples", "antipodal_n_best", "topdown_positions",
                     "topdown_min_points", "edge_samples", "bar_yaws", "bar_peak_window",
                     "bar_rows_per_finger"):
            v = getattr(self, name)
            if not (_is_integer(v) and v >= 1):
                raise ValueError(f"{where}.{name}: expected an integer >= 1, got {v!r}")
        if not (_is_integer(self.seed) and self.seed >= 0):
            raise ValueError(f"{where}.seed: expected an integer >= 0, got {self.seed!r}")
        if not all(_is_real(b) and b > 0 for b in self.topdown_top_bands):
            raise ValueError(f"{where}.topdown_top_bands: expected heights > 0 m, got "
                             f"{list(self.topdown_top_bands)!r}")
        for name in ("topdown_slice", "edge_radius", "edge_max_thickness", "bar_bin"):
            v = getattr(self, name)
            if not (_is_real(v) and v > 0):
                raise ValueError(f"{where}.{name}: expected a length > 0 m, got {v!r}")
        for name in ("antipodal_min_span", "antipodal_finger_clearance", "dedupe_distance",
                     "centroid_depth", "topdown_tip_clearance", "edge_min_bottom_gap",
                     "edge_finger_clearance",
                     "bar_margin", "bar_min_span", "bar_finger_clearance", "bar_tip_clearance",
                     "box_tip_clearance", "box_finger_clearance", "box_width_step", "box_long"):
            v = getattr(self, name)
            if not (_is_real(v) and v >= 0):
                raise ValueError(f"{where}.{name}: expected a length >= 0 m, got {v!r}")
        if not (_is_real(self.centroid_weight) and self.centroid_weight >= 0):
            raise ValueError(f"{where}.centroid_weight: expected a number >= 0, got "
                             f"{self.centroid_weight!r}")
        for name in ("dedupe_cos", "min_approach_sin", "edge_max_hidden_below"):
            v = getattr(self, name)
            if not (_is_real(v) and 0 <= v <= 1):
                raise ValueError(f"{where}.{name}: expected a number in [0, 1], got {v!r}")
        a = self.antipodal_max_angle_deg
        if not (_is_real(a) and 0 < a <= 90):
            raise ValueError(f"{where}.antipodal_max_angle_deg: expected an angle in (0, 90] "
                             f"degrees, got {a!r}")


def _is_real(v) -> bool:
    """A finite number, not a bool."""
    return isinstance(v, numbers.Real) and not isinstance(v, bool) and math.isfinite(v)


def _is_integer(v) -> bool:
    return isinstance(v, numbers.Integral) and not isinstance(v, bool)


def camera_heading(obs: ObservedCloud) -> np.ndarray:
    """The horizontal-ish direction from the cameras to the cloud: from the mean camera
    position to the centroid (``DEFAULT_HEADING`` when no camera is known)."""
    views = obs.view_points
    return (obs.centroid - views.mean(axis=0)) if len(views) else np.array(DEFAULT_HEADING)


def horizontal_axes(points: np.ndarray):
    """The horizontal principal axes of ``points``: ``(mean, minor, major, u, v)``, the
    points' horizontal mean, the minor and the major axis (unit 2-vectors) and each point's
    coordinate along the major (u) and the minor (v) axis from the mean."""
    mean = points[:, :2].mean(axis=0)
    xy = points[:, :2] - mean
    _, vecs = np.linalg.eigh(xy.T @ xy)
    minor, major = vecs[:, 0], vecs[:, 1]
    return mean, minor, major, xy @ major, xy @ minor


def horizontal_approaches(x_axis, p, centroid, toward) -> list[np.ndarray]:
    """Approaches across a (near) vertical closing line ``x_axis`` at ``p``: from the
    camera's side, toward the centroid, and both ways along the tangent (the ways a
    hand takes a handle sticking out of a body)."""
    out = []
    radial = np.asarray(centroid, float) - p
    radial[2] = 0.0
    for h in (np.asarray(toward, float), radial):
        h = h - np.dot(h, x_axis) * x_axis
        if np.linalg.norm(h) > 1e-6:
            out.append(h / np.linalg.norm(h))
    if len(out) == 2:
        t = np.cross(x_axis, out[1])
        out += [t, -t]
    return out


def dedupe(ranked, config: BaselineConfig) -> list[GraspCandidate]:
    """The first ``antipodal_n_best`` of ``ranked`` that are not near-duplicates of a kept
    one (nearer than ``dedupe_distance`` with an approach within ``dedupe_cos``)."""
    kept = []
    for c in ranked:
        if all(np.linalg.norm(c.X_WG[:3, 3] - k.X_WG[:3, 3]) > config.dedupe_distance
               or abs(np.dot(c.X_WG[:3, 2], k.X_WG[:3, 2])) < config.dedupe_cos for k in kept):
            kept.append(c)
        if len(kept) == config.antipodal_n_best:
            break
    return kept
