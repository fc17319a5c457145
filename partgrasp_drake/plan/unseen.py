"""The space the cameras could not see, guessed: where hidden parts of the object may be.

A body seen from one side is, roughly, as deep behind its visible surface as
that surface is wide. ``unseen_points`` lays points in that shadow (for the
collision filter, the planner's centre-of-mass estimate and the edge-pinch
generator); ``estimated_view_point`` and ``guess_view_point`` say where the
camera most likely stood when nobody says (blind planning). Compiled loops:
``plan.kernels``.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np

import partgrasp_drake.plan.kernels as K
from .observation import ObservedCloud, voxel_downsample


@dataclass
class UnseenConfig:
    """How the space a camera could not see behind the object is guessed (metres)."""

    #: Coarse grid on which the guess is made (and its points spaced).
    voxel_size: float = 0.01
    #: Each point's shadow is as deep as the surface around it (within this radius) is
    #: wide across its narrower side, seen from the camera ...
    radius: float = 0.055
    #: ... but no deeper than this.
    max_depth: float = 0.12
    #: Blind (no camera known): the camera is assumed this far from the centroid, along
    #: the mean outward normal raised to at least this elevation (degrees).
    blind_distance: float = 0.7
    blind_min_elevation_deg: float = 20.0
    #: Blind, the planner plans as if that guessed camera had taken the cloud (normals,
    #: what a camera saw, unseen space); False: with no camera at all.
    guess_view_when_blind: bool = True

    def validate(self, where: str = "unseen") -> None:
        """Raises ValueError naming the field when a value has the wrong type or is out of
        range."""
        for name in ("voxel_size", "radius", "max_depth", "blind_distance"):
            v = getattr(self, name)
            if not (_is_real(v) and v > 0):
                raise ValueError(f"{where}.{name}: expected a length > 0 m, got {v!r}")
        e = self.blind_min_elevation_deg
        if not (_is_real(e) and -90 <= e <= 90):
            raise ValueError(f"{where}.blind_min_elevation_deg: expected an elevation in "
                             f"[-90, 90] degrees, got {e!r}")
        if not isinstance(self.guess_view_when_blind, bool):
            raise ValueError(f"{where}.guess_view_when_blind: expected true or false, got "
                             f"{self.guess_view_when_blind!r}")


def _is_real(v) -> bool:
    """A finite number, not a bool."""
    return isinstance(v, numbers.Real) and not isinstance(v, bool) and math.isfinite(v)


def estimated_view_point(points: np.ndarray, normals: np.ndarray,
                         config: UnseenConfig | None = None) -> np.ndarray:
    """Where a single camera that saw ``points`` most likely was, when nobody says.

    A camera sees the faces that turn toward it: the mean of the outward surface
    normals (oriented away from the points' centroid) points at it. The camera is
    put ``blind_distance`` away along that direction, raised to at least
    ``blind_min_elevation_deg`` (cameras look down on a table).
    """
    config = config or UnseenConfig()
    c = points.mean(axis=0)
    u = normals.mean(axis=0)
    n = np.linalg.norm(u)
    u = u / n if n > 1e-9 else np.array([0.0, 0.0, 1.0])
    s = np.sin(np.radians(config.blind_min_elevation_deg))
    if u[2] < s:  # keep the horizontal heading, raise the elevation
        h = np.linalg.norm(u[:2])
        u = np.array([*(u[:2] / h * np.sqrt(1 - s * s)), s]) if h > 1e-9 else \
            np.array([0.0, 0.0, 1.0])
    return c + config.blind_distance * u


def guess_view_point(obs: ObservedCloud, config: UnseenConfig | None = None) -> np.ndarray:
    """``estimated_view_point`` of an observation made by no known camera (on the coarse
    grid of ``config.voxel_size``, normals outward from the centroid)."""
    config = config or UnseenConfig()
    coarse = voxel_downsample(obs.points, config.voxel_size)
    c = ObservedCloud.from_points(coarse, (), obs.table_z, occlusion=False)
    n, _ = c.local_frames()
    return estimated_view_point(coarse, n, config)


def unseen_points(obs: ObservedCloud, view_points=None,
                  config: UnseenConfig | None = None) -> np.ndarray:
    """Points standing for the space behind the observed surface that may hold the object.

    A body seen from one side is, roughly, as deep behind its visible surface as
    that surface is wide: behind each observed point (on a coarse grid), along
    the ray from its camera, points are laid every ``voxel_size`` down to a depth
    equal to the width of the surface around it (``radius``) across its narrower
    side, as the camera saw it (the smaller spread of the neighbours in the plane
    across the ray, times sqrt(12): the width of a uniform patch), capped at
    ``max_depth``. Kept are those hidden from every camera and above the table.
    ``view_points`` default to the observation's; with none,
    ``estimated_view_point`` stands in. (M, 3) in W, on the coarse grid.
    """
    config = config or UnseenConfig()
    views = obs.view_points if view_points is None else np.asarray(view_points, float)
    views = np.asarray(views, float).reshape(-1, 3)
    h = config.voxel_size
    p = voxel_downsample(obs.points, h)
    if len(p) < 3:
        return np.zeros((0, 3))
    # Each point's neighbourhood covariance, compiled (the pairs of a KD-tree, summed).
    cov = K.neighbourhood_covariances(p, float(config.radius))
    if not len(views):  # normals of the coarse surface, outward from the centroid
        n = np.linalg.eigh(cov)[1][:, :, 0]
        n *= np.sign(np.einsum("ij,ij->i", n, p - p.mean(axis=0)) + 1e-12)[:, None]
        views = estimated_view_point(p, n, config)[None]
    steps = np.arange(1, int(np.ceil(config.max_depth / h)) + 1) * h
    out = []
    for v in views:
        ray, depth = K.shadow_depths(p, cov, np.ascontiguousarray(v, float),
                                     float(config.max_depth))
        keep = steps[None, :] <= depth[:, None]
        q = p[:, None, :] + ray[:, None, :] * steps[None, :, None]
        out.append(q[keep])
    q = np.concatenate(out) if out else np.zeros((0, 3))
    if obs.table_z is not None:
        q = q[q[:, 2] > obs.table_z + h / 2]
    if len(q) and obs.buffers:  # several cameras: hidden from all of them
        q = q[obs.occluded(q)]
    return voxel_downsample(q, h) if len(q) else q
