"""Figures like the paper's: candidates (Fig. 5c), embedding (Fig. 7), projections
(Fig. 8), prototypes with the gripper (Fig. 9), and a grasp on an observed cloud
(Fig. 10). Matplotlib with the Agg backend: no display needed.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .._io import atomic_path  # noqa: E402
from ..world.gripper import DEFAULT_GRIPPER, Box, GripperModel  # noqa: E402
from ..world.transforms import transform_points  # noqa: E402

_CMAP = plt.get_cmap("tab10")
#: Panels per figure at most (a large library's candidates are sampled evenly).
MAX_PANELS = 49


def _save(fig, path: Path) -> Path:
    path = Path(path)
    with atomic_path(path, suffix=".png") as tmp:
        fig.savefig(tmp, dpi=110, bbox_inches="tight", format="png")
    plt.close(fig)
    return path


def _thin(points, n=900, seed=0):
    """At most ``n`` points, for legible scatter plots."""
    if len(points) <= n:
        return points
    return points[np.random.default_rng(seed).choice(len(points), n, replace=False)]


def _box_edges(box: Box, X=None):
    corners = box.corners()
    if X is not None:
        corners = transform_points(X, corners)
    edges = [(i, j) for i in range(8) for j in range(i + 1, 8)
             if bin(i ^ j).count("1") == 1]
    return [(corners[i], corners[j]) for i, j in edges]


def draw_gripper(ax, width: float, X=None, color="0.35", lw=1.0,
                 gripper: GripperModel = DEFAULT_GRIPPER):
    """Wireframe of a gripper (ours by default) at opening ``width``, in G or posed by ``X``."""
    for box in gripper.boxes(gripper.clip_width(width)):
        for a, b in _box_edges(box, X):
            ax.plot(*zip(a, b), color=color, lw=lw)


def _equal_3d(ax, pts):
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    c, r = (lo + hi) / 2, max((hi - lo).max() / 2, 1e-3)
    ax.set_xlim(c[0] - r, c[0] + r)
    ax.set_ylim(c[1] - r, c[1] + r)
    ax.set_zlim(c[2] - r, c[2] + r)


def _candidate_title(c, names):
    return f"#{c.grasp_index + 1} {names.get(c.grasp_index, '')}\n{c.roi.name}"


def plot_candidates(dictionary, path) -> Path:
    """Fig. 5c: every part candidate in G, coloured by the object it was cut from."""
    cands, grasps = dictionary.candidates, dictionary.grasps
    objects = sorted({g.object for g in grasps})
    colour = {o: _CMAP(i % 10) for i, o in enumerate(objects)}
    names = {i: g.object for i, g in enumerate(grasps)}
    if len(cands) > MAX_PANELS:  # a large library: an even sample of its candidates
        keep = np.linspace(0, len(cands) - 1, MAX_PANELS).round().astype(int)
        cands = [cands[i] for i in keep]
    n = len(cands)
    cols = min(7, n)
    rows = int(np.ceil(n / cols))
    fig = plt.figure(figsize=(2.1 * cols, 2.3 * rows))
    for i, c in enumerate(cands):
        ax = fig.add_subplot(rows, cols, i + 1, projection="3d")
        p = _thin(c.points, 500)
        ax.scatter(p[:, 0], p[:, 1], p[:, 2], s=0.6, color=colour[grasps[c.grasp_index].object])
        _equal_3d(ax, c.points)
        ax.set_title(_candidate_title(c, names), fontsize=7)
        ax.set_axis_off()
        ax.view_init(elev=20, azim=-60)
    fig.suptitle("Part candidates in the gripper frame G (colour: source object)", fontsize=10)
    return _save(fig, path)


def plot_embedding(dictionary, path) -> Path:
    """Fig. 7: 2-D kernel-PCA embedding of the candidates, coloured by cluster."""
    X, labels = dictionary.embedding, dictionary.labels
    fig, ax = plt.subplots(figsize=(6.5, 5))
    x1 = X[:, 1] if X.shape[1] > 1 else np.zeros(len(X))
    for k in range(labels.max() + 1):
        m = labels == k
        ax.scatter(x1[m], X[m, 0], s=40, color=_CMAP(k % 10), label=f"prototype {k}",
                   edgecolor="k", lw=0.4)
    for p in dictionary.prototypes:
        ax.scatter(x1[p.candidate_index], X[p.candidate_index, 0], s=160, facecolor="none",
                   edgecolor="k", lw=1.2)
    if len(X) <= 60:  # numbers are legible on a small set only
        for i, c in enumerate(dictionary.candidates):
            ax.annotate(str(i), (x1[i], X[i, 0]), fontsize=6, xytext=(3, 3),
                        textcoords="offset points")
    ax.set_xlabel("2nd kernel principal component")
    ax.set_ylabel("1st kernel principal component")
    ax.set_title("Kernel-PCA embedding of the part candidates\n"
                 "(colour: cluster; ring: prototype = medoid; axes not equally scaled)",
                 fontsize=9)
    if labels.max() < 12:
        ax.legend(fontsize=7, loc="best")
    return _save(fig, path)


def plot_embedding_by_group(dictionary, path, group_of, title="family") -> Path:
    """The kernel-PCA embedding (first two components) coloured by a group of the source
    object (``group_of(object name) -> str``, e.g. its family); prototypes ringed."""
    X = dictionary.embedding
    x1 = X[:, 1] if X.shape[1] > 1 else np.zeros(len(X))
    groups = [group_of(c.object) for c in dictionary.candidates]
    names = sorted(set(groups))
    cmap = plt.get_cmap("tab20")
    fig, ax = plt.subplots(figsize=(7.5, 6))
    for k, g in enumerate(names):
        m = np.array([x == g for x in groups])
        ax.scatter(x1[m], X[m, 0], s=10, color=cmap(k % 20), label=g, edgecolor="none")
    idx = [p.candidate_index for p in dictionary.prototypes]
    ax.scatter(x1[idx], X[idx, 0], s=60, facecolor="none", edgecolor="k", lw=0.8,
               label="prototypes")
    ax.set_xlabel("2nd kernel principal component")
    ax.set_ylabel("1st kernel principal component")
    ax.set_title(f"Kernel-PCA embedding of {len(X)} part candidates, coloured by {title}",
                 fontsize=9)
    ax.legend(fontsize=7, loc="best", markerscale=2)
    return _save(fig, path)


def plot_projections(dictionary, path) -> Path:
    """Fig. 8: the candidates projected on the 1st and on the 2nd principal component."""
    X, labels = dictionary.embedding, dictionary.labels
    fig, axes = plt.subplots(1, 2, figsize=(10, 2.8))
    for j, ax in enumerate(axes):
        if j >= X.shape[1]:
            ax.set_axis_off()
            continue
        for k in range(labels.max() + 1):
            m = np.flatnonzero(labels == k)
            # Stack points of a cluster at a small height so overlapping ones stay visible.
            ax.scatter(X[m, j], 0.2 + 0.1 * k + 0 * m, s=30, color=_CMAP(k % 10),
                       edgecolor="k", lw=0.3)
        ax.axhline(0, color="k", lw=0.8)
        ax.set_yticks([])
        ax.set_xlabel(f"projection on principal component {j + 1}")
    fig.suptitle("Candidates on the first two kernel principal components (colour: cluster)",
                 fontsize=10)
    return _save(fig, path)


def plot_prototypes(dictionary, path, page: int = 0, per_page: int = 24) -> Path:
    """Fig. 9: each prototype in G, drawn with the gripper at its grasp width (prototypes
    ``page * per_page`` to the next ``per_page``)."""
    protos = dictionary.prototypes[page * per_page:(page + 1) * per_page]
    cols = min(4, len(protos))
    rows = int(np.ceil(len(protos) / cols))
    fig = plt.figure(figsize=(3.2 * cols, 3.4 * rows))
    for i, p in enumerate(protos):
        ax = fig.add_subplot(rows, cols, i + 1, projection="3d")
        q = _thin(p.points, 700)
        ax.scatter(q[:, 0], q[:, 1], q[:, 2], s=0.8, color=_CMAP(p.index % 10))
        draw_gripper(ax, p.width)
        boxes = np.vstack([b.corners() for b in DEFAULT_GRIPPER.boxes(p.width)])
        _equal_3d(ax, np.vstack([p.points, boxes]))
        ax.set_xlabel("x (closing)", fontsize=7)
        ax.set_ylabel("y", fontsize=7)
        ax.set_zlabel("z (approach)", fontsize=7)
        ax.tick_params(labelsize=5)
        ax.invert_zaxis()  # approach pointing down: the gripper seen coming from above
        ax.view_init(elev=18, azim=-55)
        ax.set_title(f"prototype {p.index}: {p.grasp_type}, {p.roi.name}\n"
                     f"{p.cluster_size} candidates, {p.n_objects} object(s)", fontsize=8)
    fig.suptitle("Prototype parts in the gripper frame G, with the gripper at the grasp width",
                 fontsize=10)
    return _save(fig, path)


def write_learning_figures(dictionary, directory) -> list[Path]:
    """Writes the four learning figures into ``directory``; returns their paths."""
    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    out = [plot_candidates(dictionary, d / "fig5c_candidates.png"),
           plot_embedding(dictionary, d / "fig7_embedding.png"),
           plot_projections(dictionary, d / "fig8_projections.png"),
           plot_prototypes(dictionary, d / "fig9_prototypes.png")]
    # More prototypes than one page holds: the others on further pages.
    pages = -(-len(dictionary.prototypes) // 24)
    out += [plot_prototypes(dictionary, d / f"fig9_prototypes_{k + 1}.png", page=k)
            for k in range(1, pages)]
    return out


def plot_grasp_on_cloud(p_WQ, X_WG, width, path, title="", matched_points_W=None) -> Path:
    """Fig. 10: the chosen grasp (gripper wireframe) on the observed cloud in W."""
    fig = plt.figure(figsize=(6, 5.5))
    ax = fig.add_subplot(111, projection="3d")
    q = _thin(np.asarray(p_WQ), 4000)
    ax.scatter(q[:, 0], q[:, 1], q[:, 2], s=0.5, c=q[:, 2], cmap="viridis")
    if matched_points_W is not None and len(matched_points_W):
        m = _thin(np.asarray(matched_points_W), 800)
        ax.scatter(m[:, 0], m[:, 1], m[:, 2], s=1.5, color="tab:red", label="matched prototype")
        ax.legend(fontsize=7)
    draw_gripper(ax, width, np.asarray(X_WG), color="tab:orange", lw=1.4)
    g = DEFAULT_GRIPPER
    corners = transform_points(X_WG, np.vstack([b.corners()
                                                for b in g.boxes(g.clip_width(width))]))
    _equal_3d(ax, np.vstack([q, corners]))
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.set_title(title or "Chosen grasp on the observed point cloud", fontsize=9)
    return _save(fig, path)
