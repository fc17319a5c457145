"""Scale-robust part descriptors: local FPFH histograms plus global shape moments.

The paper's discussion (Sec. VI) proposes a dissimilarity built from local
shape features (FPFH) and global ones (the first moments of the cloud), to be
robust to scale: cylinders of different radii grasped the same way. This
module is that alternative to ``dissimilarity``: the learner
(``PartDictionaryLearner(dissimilarity="fpfh")``) clusters with it, the
matcher (``MatchingConfig(dissimilarity="fpfh")``) ranks with it. Pure
numpy/scipy. The normals and FPFH histograms it aggregates are ``fpfh``'s;
parts of more than ``MAX_POINTS`` (512) points get their FPFH on an even
subsample of that many (the normals still come from all points).

Part descriptor (``DESCRIPTOR_SIZE`` = 42 numbers)
    ``[0:33]``  hist: the mean FPFH over the part's points, each block of 11
                normalized to sum 1/3 (the whole histogram sums 1).
    ``[33:36]`` shape: the eigenvalues of the points' covariance, largest
                first, divided by their sum (the part's proportions: a rod,
                a sheet, a blob). Invariant to rigid transforms and scale.
    ``[36:39]`` skew: along each principal axis (same order), the third
                moment ``s = m3 / (lambda + 0.01 sum(lambda))^1.5``, as
                ``|s| / (1 + |s|)`` (sign-free: axes have no sign). Invariant
                to rigid transforms and scale.
    ``[39:42]`` frame: the diagonal of the covariance *in G* divided by its
                trace -- the part's spread along x (closing), y and z
                (approach) of the gripper. Invariant to translation and
                scale, not to rotation, on purpose: a part's pose relative to
                the gripper is what its grasp depends on (a handle held across
                is not a handle held along). With ``frame`` weight 0 the
                distance is invariant to every rigid transform.

Distances between descriptors and their use in matching: ``descriptors``. Timing (the
learner's ``timings_["descriptors"]``): the training library's 1745
candidates (1.78 M points) take 12-13 s (CPU) on one core, 13-30 s wall on 2 shared
cores; their distance matrix about 1 s.
"""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np

from .fpfh import (FPFH_RADIUS, HIST_SIZE, NORMAL_RADIUS, fpfh_from_pairs, normalize_blocks,
                   pca_normals, point_pairs)

DESCRIPTOR_SIZE = HIST_SIZE + 9
HIST, SHAPE, SKEW, FRAME = (slice(0, HIST_SIZE), slice(HIST_SIZE, HIST_SIZE + 3),
                            slice(HIST_SIZE + 3, HIST_SIZE + 6),
                            slice(HIST_SIZE + 6, HIST_SIZE + 9))
#: Weights of the four terms of ``descriptor_distance`` (see the module doc).
DEFAULT_WEIGHTS = {"hist": 2.0, "shape": 1.0, "skew": 0.5, "frame": 1.0}
#: Overall factor: distances read like the paper's mean truncated cost per point.
SCALE = 3.3
#: Regularizes the skewness along a flat direction (fraction of the total variance).
_SKEW_EPS = 0.01
#: Descriptors are computed over blocks of parts of about this many points (memory).
_BLOCK_POINTS = 60_000
#: The FPFH of a part is computed on at most this many of its points, evenly spaced in
#: its point order (surface samples come in random order: a uniform subsample), with the
#: normals estimated on all its points. Pairs grow as the square of the points; the
#: histogram's expectation does not depend on their density (only its noise does).
MAX_POINTS = 512
#: Fewer points than this: no descriptor (``descriptor_distance`` to it is SCALE, the most).
MIN_POINTS = 8

DISSIMILARITIES = ("paper", "fpfh")


def check_dissimilarity(value, where: str = "dissimilarity") -> str:
    """``value`` if it names a dissimilarity (``paper`` or ``fpfh``), else ``ValueError``."""
    if not isinstance(value, str) or value not in DISSIMILARITIES:
        raise ValueError(f"{where}: expected one of {list(DISSIMILARITIES)}, got {value!r}")
    return value


def _as_part(points, normals=None, what="part"):
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"{what}: expected an (n, 3) array of points, got shape {p.shape}")
    if not np.all(np.isfinite(p)):
        raise ValueError(f"{what}: contains NaN or infinite coordinates")
    if normals is not None:
        n = np.asarray(normals, dtype=float)
        if n.shape != p.shape:
            raise ValueError(f"{what}: normals of shape {n.shape} for points of shape {p.shape}")
        return p, n
    return p, None


# --- batching several parts in one KD-tree --------------------------------------------------

def _spread(parts: Sequence[np.ndarray], gap: float) -> tuple[np.ndarray, np.ndarray]:
    """All parts' points, each part moved to its own cell of a 3-D lattice so that points
    of two parts are at least ``gap`` apart (for neighbour searches); and part ids."""
    pts = np.vstack(parts)
    ids = np.repeat(np.arange(len(parts)), [len(p) for p in parts])
    lo = np.array([p.min(axis=0) for p in parts])
    ext = np.array([np.ptp(p, axis=0) for p in parts]).max()
    cell = ext + gap
    g = int(np.ceil(len(parts) ** (1 / 3)))
    lattice = np.column_stack([np.arange(len(parts)) % g, (np.arange(len(parts)) // g) % g,
                               np.arange(len(parts)) // (g * g)]) * cell
    return pts - lo[ids] + lattice[ids], ids


def _check_radius(radius):
    if not (np.isfinite(radius) and radius > 0):
        raise ValueError(f"radius must be > 0 metres, got {radius}")


# --- descriptors ----------------------------------------------------------------------------

def _moments(points_list):
    """shape, skew and frame blocks (each (N, 3)) of several parts."""
    out = np.zeros((len(points_list), 9))
    for r, p in enumerate(points_list):
        q = p - p.mean(axis=0)
        C = q.T @ q / len(q)
        lam, V = np.linalg.eigh(C)
        lam, V = np.maximum(lam[::-1], 0.0), V[:, ::-1]
        total = lam.sum()
        if total <= 0:
            continue
        out[r, 0:3] = lam / total
        proj = q @ V
        s = np.abs((proj ** 3).mean(axis=0)) / (lam + _SKEW_EPS * total) ** 1.5
        out[r, 3:6] = s / (1.0 + s)
        out[r, 6:9] = np.diag(C) / np.trace(C)
    return out


def subsample(n: int, max_points: int = MAX_POINTS) -> np.ndarray:
    """Indices of at most ``max_points`` of ``n`` points, evenly spaced (all if n is small)."""
    if n <= max_points:
        return np.arange(n)
    return np.unique(np.linspace(0, n - 1, max_points).round().astype(np.int64))


def aggregate(points, point_fpfh) -> np.ndarray:
    """A part's descriptor from its points (in G; for the moments) and the FPFH rows of
    its points or of a subsample of them (for the histogram)."""
    p = np.asarray(points, float)
    desc = np.zeros(DESCRIPTOR_SIZE)
    if len(p) < MIN_POINTS or len(point_fpfh) == 0:
        return np.full(DESCRIPTOR_SIZE, np.nan)
    desc[HIST] = normalize_blocks(np.asarray(point_fpfh).mean(axis=0)[None])[0] / 3.0
    desc[HIST_SIZE:] = _moments([p])[0]
    return desc


def descriptor_settings() -> dict:
    """The settings a descriptor distance depends on (recorded in a dictionary's params)."""
    return {"radius": FPFH_RADIUS, "normal_radius": NORMAL_RADIUS, "max_points": MAX_POINTS,
            "weights": dict(DEFAULT_WEIGHTS), "scale": SCALE}


def block_count(parts) -> int:
    """How many blocks (progress steps) ``part_descriptors`` splits ``parts`` into."""
    return len(_blocks_of(parts, _BLOCK_POINTS))


def _blocks_of(parts, block_points):
    blocks, start, size = [], 0, 0
    for i, p in enumerate(parts):
        size += len(p)
        if size >= block_points or i == len(parts) - 1:
            blocks.append((start, i + 1))
            start, size = i + 1, 0
    return blocks


def part_descriptors(parts: Sequence, normals: Sequence | None = None,
                     radius: float = FPFH_RADIUS, normal_radius: float = NORMAL_RADIUS,
                     progress: Callable | None = None, return_fpfh: bool = False,
                     max_points: int = MAX_POINTS):
    """(N, 42) descriptors of N parts (point arrays in G); ``normals`` orient the PCA normals.

    Batched: the parts of a block (about 60,000 points) are laid out apart in one
    KD-tree, so that one radius search gives every part's pairs and never a pair across
    parts; normals and FPFH then come from those pairs with array operations.
    ``progress(done, total)`` after each block. Normals and moments use all points of a
    part; the FPFH histograms at most ``max_points`` of them (``subsample``: the pairs
    grow as the square of the points of a part of given area).
    With ``return_fpfh``, also the list of per-point FPFH arrays, one row per point of
    ``subsample(len(part), max_points)``. A part with fewer than ``MIN_POINTS`` points
    gets a descriptor of NaNs (at distance ``SCALE`` from everything).
    """
    _check_radius(radius)
    _check_radius(normal_radius)
    if normal_radius > radius:
        raise ValueError(f"normal_radius ({normal_radius}) must not exceed the FPFH radius "
                         f"({radius})")
    parts = [_as_part(p, None, f"part {i}")[0] for i, p in enumerate(parts)]
    if not parts:
        raise ValueError("no parts given")
    if normals is not None:
        if len(normals) != len(parts):
            raise ValueError(f"{len(normals)} normal arrays for {len(parts)} parts")
        normals = [_as_part(p, n, f"part {i}")[1] for i, (p, n) in enumerate(zip(parts, normals))]
    desc = np.full((len(parts), DESCRIPTOR_SIZE), np.nan)
    per_point = []
    blocks = _blocks_of(parts, _BLOCK_POINTS)
    for bi, (a, b) in enumerate(blocks):
        use = [i for i in range(a, b) if len(parts[i]) >= MIN_POINTS]
        split = {}
        if use:
            full = [parts[i] for i in use]
            spread, ids = _spread(full, 2 * radius)
            pts = np.vstack(full)
            ref = np.vstack([normals[i] for i in use]) if normals is not None else None
            # Normals at full density; FPFH on the subsample, with those normals.
            i, j, dist = point_pairs(spread, pts, normal_radius)
            nrm = pca_normals(pts, ids, i, j, dist, normal_radius, ref)
            starts = np.cumsum([0] + [len(p) for p in full[:-1]])
            subs = [subsample(len(p), max_points) for p in full]
            sel = np.concatenate([s0 + k for s0, k in zip(starts, subs)])
            ps = [p[k] for p, k in zip(full, subs)]
            i, j, dist = point_pairs(spread[sel], pts[sel], radius)
            h = fpfh_from_pairs(pts[sel], nrm[sel], i, j, dist, radius)
            off = np.cumsum([0] + [len(p) for p in ps])
            sums = np.add.reduceat(h, off[:-1], axis=0) / np.diff(off)[:, None]
            desc[use, HIST] = normalize_blocks(sums) / 3.0
            desc[use, HIST_SIZE:] = _moments(full)
            if return_fpfh:
                split = dict(zip(use, np.split(h, off[1:-1])))
        if return_fpfh:
            per_point += [split.get(i, np.zeros((len(subsample(len(parts[i]), max_points)),
                                                 HIST_SIZE))) for i in range(a, b)]
        if progress is not None:
            progress(bi + 1, len(blocks))
    return (desc, per_point) if return_fpfh else desc
