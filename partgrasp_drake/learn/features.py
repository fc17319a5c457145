"""Scale-robust part descriptors: local FPFH histograms plus global shape moments.

The paper's discussion (Sec. VI) proposes a dissimilarity built from local
shape features (FPFH) and global ones (the first moments of the cloud), to be
robust to scale: cylinders of different radii grasped the same way. This
module is that alternative to ``dissimilarity``: the learner
(``PartDictionaryLearner(dissimilarity="fpfh")``) clusters with it, the
matcher (``MatchingConfig(dissimilarity="fpfh")``) ranks with it. Pure
numpy/scipy.

Normals
    PCA of each point's neighbours within ``NORMAL_RADIUS`` (1 cm) in its own
    part, all its points: the eigenvector of the smallest eigenvalue, oriented
    to agree with a reference normal (the model's for training parts, the
    camera-facing one for observed points) or, without one, away from the
    part's centroid. Both sides of a comparison get the same estimator.

FPFH (Rusu, Blodow and Beetz, ICRA 2009)
    For a pair of points s, t of one part closer than ``FPFH_RADIUS`` (1.5 cm),
    the source is the one whose normal makes the smaller angle with the line
    joining them; with ``d = (p_t - p_s) / |p_t - p_s|``, the Darboux frame
    ``u = n_s, v = u x d / |u x d|, w = u x v`` gives

        alpha = v . n_t,   phi = u . d,   theta = atan2(w . n_t, u . n_t)

    (computed in closed form, see ``pair_features``; a pair with no clear
    source counts both ways at weight 1/2). SPFH(p): the three values over
    p's neighbours, each binned into 11 equal bins of its range ([-1, 1],
    [-1, 1], [-pi, pi]); 33 bins, each block of 11 divided by the number of
    neighbours. FPFH(p) = SPFH(p) + (1/k) sum_i SPFH(p_i) / omega_i over the k
    neighbours p_i, with omega_i the distance |p - p_i| in units of the radius
    (floored at 0.1) -- Rusu's weighting made dimensionless, so that the
    balance between a point and its neighbours does not change with scale.
    Each block of FPFH(p) is then normalized to sum 1. The values depend only
    on distances and angles: FPFH is invariant to rigid transforms. Parts of
    more than ``MAX_POINTS`` (512) points get their FPFH on an even subsample
    of that many (the normals still come from all points).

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
import scipy.sparse as sp
from scipy.spatial import cKDTree

FPFH_BINS = 11
HIST_SIZE = 3 * FPFH_BINS
DESCRIPTOR_SIZE = HIST_SIZE + 9
HIST, SHAPE, SKEW, FRAME = (slice(0, HIST_SIZE), slice(HIST_SIZE, HIST_SIZE + 3),
                            slice(HIST_SIZE + 3, HIST_SIZE + 6),
                            slice(HIST_SIZE + 6, HIST_SIZE + 9))
#: Neighbourhood radius of the PCA normals, metres (about 12 neighbours at the observation's
#: 5 mm voxels, as ``ObservationConfig.normal_neighbours``; about 20 at 4 mm sampling).
NORMAL_RADIUS = 0.01
#: Neighbourhood radius of the FPFH pair features, metres.
FPFH_RADIUS = 0.015
#: Weights of the four terms of ``descriptor_distance`` (see the module doc).
DEFAULT_WEIGHTS = {"hist": 2.0, "shape": 1.0, "skew": 0.5, "frame": 1.0}
#: Overall factor: distances read like the paper's mean truncated cost per point.
SCALE = 3.3
#: Regularizes the skewness along a flat direction (fraction of the total variance).
_SKEW_EPS = 0.01
#: Floor of the FPFH neighbour distance omega, in units of the radius.
_OMEGA_MIN = 0.1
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


# --- neighbours, normals ----------------------------------------------------------------

def _pairs(spread_pts, points, radius):
    """Unordered pairs (i < j) of points closer than ``radius``, and their distances."""
    pairs = cKDTree(spread_pts).query_pairs(radius, output_type="ndarray")
    i, j = pairs[:, 0], pairs[:, 1]
    diff = points[j] - points[i]
    return i, j, np.sqrt(np.einsum("ij,ij->i", diff, diff))


def _smallest_eigenvectors(C):
    """Unit eigenvectors (n, 3) of the smallest eigenvalue of symmetric 3x3 matrices
    (n, 3, 3), in closed form (trigonometric eigenvalues, then the null direction of
    C - lambda I as the cross product of two of its rows); NaN rows where undefined
    (isotropic or line-like neighbourhoods)."""
    a, b, c = C[:, 0, 0], C[:, 1, 1], C[:, 2, 2]
    d, e, f = C[:, 0, 1], C[:, 0, 2], C[:, 1, 2]
    q = (a + b + c) / 3
    p1 = d * d + e * e + f * f
    p = np.sqrt(((a - q) ** 2 + (b - q) ** 2 + (c - q) ** 2 + 2 * p1) / 6)
    ps = np.where(p > 0, p, 1.0)
    A, B, Cc = (a - q) / ps, (b - q) / ps, (c - q) / ps
    D, E, F = d / ps, e / ps, f / ps
    det = A * (B * Cc - F * F) - D * (D * Cc - F * E) + E * (D * F - B * E)
    phi = np.arccos(np.clip(det / 2, -1.0, 1.0)) / 3
    lam = q + 2 * p * np.cos(phi + 2 * np.pi / 3)
    r0 = np.stack([a - lam, d, e], axis=1)
    r1 = np.stack([d, b - lam, f], axis=1)
    r2 = np.stack([e, f, c - lam], axis=1)
    cands = np.stack([np.cross(r0, r1), np.cross(r0, r2), np.cross(r1, r2)], axis=1)
    norms = np.linalg.norm(cands, axis=2)
    best = np.argmax(norms, axis=1)
    v = cands[np.arange(len(C)), best]
    nv = norms[np.arange(len(C)), best]
    ok = (p > 0) & (nv > 1e-12 * np.maximum(p, 1e-300) ** 2)
    return np.where(ok[:, None], v / np.where(nv > 0, nv, 1.0)[:, None], np.nan)


def _normals_from_pairs(points, ids, i, j, dist, radius, reference):
    """PCA normals: each point's neighbours closer than ``radius`` (itself included),
    oriented along ``reference`` (or away from the part's centroid); where the
    neighbourhood is too small or degenerate, the reference (or that outward direction)."""
    n = len(points)
    m = dist < radius
    i, j = i[m], j[m]
    qd = points[j] - points[i]  # offsets relative to the query point: no cancellation
    # Per point: sum of its neighbours' offsets (j seen from i is -(i seen from j)) and of
    # their outer products (the same both ways).
    first = np.column_stack([np.bincount(i, qd[:, c], n) - np.bincount(j, qd[:, c], n)
                             for c in range(3)])
    # The 6 distinct entries of the outer products: xx, yy, zz, xy, xz, yz.
    S2 = np.column_stack([np.bincount(i, w, n) + np.bincount(j, w, n)
                          for w in (qd[:, 0] * qd[:, 0], qd[:, 1] * qd[:, 1],
                                    qd[:, 2] * qd[:, 2], qd[:, 0] * qd[:, 1],
                                    qd[:, 0] * qd[:, 2], qd[:, 1] * qd[:, 2])])
    cnt = 1.0 + np.bincount(i, minlength=n) + np.bincount(j, minlength=n)
    mean = first / cnt[:, None]
    M = S2 / cnt[:, None]
    C = np.empty((n, 3, 3))
    for (r, c), col in zip(((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)), range(6)):
        C[:, r, c] = C[:, c, r] = M[:, col] - mean[:, r] * mean[:, c]
    nrm = _smallest_eigenvectors(C)
    if reference is not None:
        toward = reference
    else:
        centre = np.zeros((ids.max() + 1, 3))
        np.add.at(centre, ids, points)
        centre /= np.bincount(ids)[:, None]
        toward = points - centre[ids]
    bad = ~np.isfinite(nrm).all(axis=1) | (cnt < 4)
    fallback = toward / np.maximum(np.linalg.norm(toward, axis=1, keepdims=True), 1e-300)
    nrm = np.where(bad[:, None], fallback, nrm)
    flip = np.einsum("ij,ij->i", nrm, toward) < 0
    return np.where(flip[:, None], -nrm, nrm)


def estimate_normals(points, reference=None, radius: float = NORMAL_RADIUS) -> np.ndarray:
    """Unit normals of one part by PCA of each point's neighbours within ``radius``,
    oriented to agree with ``reference`` normals (or away from the centroid without them)."""
    p, ref = _as_part(points, reference)
    _check_radius(radius)
    i, j, dist = _pairs(p, p, radius)
    return _normals_from_pairs(p, np.zeros(len(p), int), i, j, dist, radius, ref)


# --- FPFH -----------------------------------------------------------------------------------

def _bins(x, lo, hi):
    return np.clip(((x - lo) * (FPFH_BINS / (hi - lo))).astype(np.int64), 0, FPFH_BINS - 1)


#: Pairs whose normals make angles with the joining line within this (in cosine) of each
#: other have no clear source: both orders count, half each. (Points with the same
#: neighbours have the same PCA normal up to rounding: without this, rounding would pick
#: the source.)
_TIE = 1e-9


def pair_features(ps, ns, pt, nt):
    """Rusu's (alpha, phi, theta) of point pairs (arrays (m, 3), unit normals), and weights.

    The source of each pair is the point whose normal makes the smaller angle with the
    line joining them. With ``a = n_s . d``, ``b = n_t . d``, ``c = n_s . n_t`` and
    ``g = (n_s x d) . n_t`` the Darboux-frame values are, in closed form,
    ``alpha = g / sqrt(1 - a^2)``, ``phi = a``, ``theta = atan2(a c - b, c sqrt(1 - a^2))``
    (and the same with the roles swapped). Ties (within ``_TIE``) count both ways at
    weight 1/2: the returned arrays then hold such a pair twice. Returns ``alpha, phi,
    theta, weight, pair`` (``pair``: the input row each value belongs to).
    """
    d = pt - ps
    d /= np.maximum(np.sqrt(np.einsum("ij,ij->i", d, d)), 1e-300)[:, None]
    a = np.einsum("ij,ij->i", ns, d)
    b = np.einsum("ij,ij->i", nt, d)
    c = np.einsum("ij,ij->i", ns, nt)
    g = np.einsum("ij,ij->i", np.cross(ns, d), nt)
    swap = np.abs(b) > np.abs(a) + _TIE
    tie = np.flatnonzero(np.abs(np.abs(b) - np.abs(a)) <= _TIE)

    def values(a_, b_, c_, g_, sign):
        # Source normal u with u . d = a_, target t with t . d = b_ (d from source to target).
        s = np.sqrt(np.maximum(1.0 - a_ * a_, 0.0))
        ok = s > 1e-12
        alpha = np.where(ok, g_ / np.where(ok, s, 1.0), 0.0)
        y = np.where(ok, sign * (a_ * c_ - b_), 0.0)
        y = np.where(np.abs(y) < _TIE, 0.0, y)  # theta = +-pi (opposite normals): +pi
        theta = np.arctan2(y, np.where(ok, c_ * s, 1.0))
        return alpha, a_, theta

    # Swapped: source n_t, target n_s, direction -d: a' = -b, b' = -a, c and g unchanged.
    au = np.where(swap, -b, a)
    bu = np.where(swap, -a, b)
    alpha, phi, theta = values(au, bu, c, g, 1.0)
    at, bt = -b[tie], -a[tie]
    alpha2, phi2, theta2 = values(at, bt, c[tie], g[tie], 1.0)
    weight = np.ones(len(a) + len(tie))
    weight[tie] = 0.5
    weight[len(a):] = 0.5
    return (np.concatenate([alpha, alpha2]), np.concatenate([phi, phi2]),
            np.concatenate([theta, theta2]), weight, np.concatenate([np.arange(len(a)), tie]))


def _fpfh_from_pairs(points, normals, i, j, dist, radius):
    n = len(points)
    alpha, phi, theta, wt, row = pair_features(points[i], normals[i], points[j], normals[j])
    # Each pair counts in the SPFH of both its points (its values do not depend on which
    # one is the query point).
    owners = np.concatenate([i[row], j[row]]) * HIST_SIZE
    w2 = np.concatenate([wt, wt])
    spfh = np.zeros(n * HIST_SIZE)
    for off, x, lo, hi in ((0, alpha, -1.0, 1.0), (FPFH_BINS, phi, -1.0, 1.0),
                           (2 * FPFH_BINS, theta, -np.pi, np.pi)):
        bins = _bins(x, lo, hi)
        spfh += np.bincount(owners + off + np.concatenate([bins, bins]), w2, n * HIST_SIZE)
    spfh = spfh.reshape(n, HIST_SIZE)
    k = (np.bincount(i, minlength=n) + np.bincount(j, minlength=n)).astype(float)
    spfh /= np.maximum(k, 1.0)[:, None]
    omega = np.maximum(dist / radius, _OMEGA_MIN)
    rows, cols = np.concatenate([i, j]), np.concatenate([j, i])
    W = sp.coo_matrix((1.0 / np.concatenate([omega, omega]) / np.maximum(k, 1.0)[rows],
                       (rows, cols)), shape=(n, n))
    return _normalize_blocks(spfh + W @ spfh)


def _normalize_blocks(h):
    """Each block of 11 bins of each row divided by its sum (rows of zeros stay so)."""
    h = h.reshape(len(h), 3, FPFH_BINS)
    s = h.sum(axis=2, keepdims=True)
    return (h / np.where(s > 0, s, 1.0)).reshape(len(h), HIST_SIZE)


def fpfh(points, normals, radius: float = FPFH_RADIUS) -> np.ndarray:
    """(n, 33) FPFH of each point of one part, from its unit normals."""
    p, n = _as_part(points, normals)
    _check_radius(radius)
    i, j, dist = _pairs(p, p, radius)
    return _fpfh_from_pairs(p, n, i, j, dist, radius)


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
    desc[HIST] = _normalize_blocks(np.asarray(point_fpfh).mean(axis=0)[None])[0] / 3.0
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
            i, j, dist = _pairs(spread, pts, normal_radius)
            nrm = _normals_from_pairs(pts, ids, i, j, dist, normal_radius, ref)
            starts = np.cumsum([0] + [len(p) for p in full[:-1]])
            subs = [subsample(len(p), max_points) for p in full]
            sel = np.concatenate([s0 + k for s0, k in zip(starts, subs)])
            ps = [p[k] for p, k in zip(full, subs)]
            i, j, dist = _pairs(spread[sel], pts[sel], radius)
            h = _fpfh_from_pairs(pts[sel], nrm[sel], i, j, dist, radius)
            off = np.cumsum([0] + [len(p) for p in ps])
            sums = np.add.reduceat(h, off[:-1], axis=0) / np.diff(off)[:, None]
            desc[use, HIST] = _normalize_blocks(sums) / 3.0
            desc[use, HIST_SIZE:] = _moments(full)
            if return_fpfh:
                split = dict(zip(use, np.split(h, off[1:-1])))
        if return_fpfh:
            per_point += [split.get(i, np.zeros((len(subsample(len(parts[i]), max_points)),
                                                 HIST_SIZE))) for i in range(a, b)]
        if progress is not None:
            progress(bi + 1, len(blocks))
    return (desc, per_point) if return_fpfh else desc


def part_descriptor(points, normals=None, radius: float = FPFH_RADIUS,
                    normal_radius: float = NORMAL_RADIUS) -> np.ndarray:
    """The (42,) descriptor of one part (see the module doc)."""
    return part_descriptors([points], None if normals is None else [normals], radius,
                            normal_radius)[0]
