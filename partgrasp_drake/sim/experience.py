"""``partgrasp collect-experience``: grasps of every generator executed on many snapshots,
one row each, for a grasp-success model to learn from.

Per snapshot (an object placed and yawed at random, a random camera, pad friction drawn in
``PAD_FRICTION``, with ``object_friction`` the object's friction drawn in that range, and,
with ``depth_noise_max`` or ``dropout_max``, the camera's depth noise and dropout drawn per
object up to those), the camera's cloud is planned on by every generator -- the part
matcher and the geometric ones, none gated by another -- and filtered and refined as the
planner does; of the grasps that pass, the ``candidates`` best-ranked distinct ones (taken
in turn from each generator, so that every generator is tried) are each executed from the
same initial state. A row holds the snapshot, the grasp, its features
(``plan.grasp_features``) and the outcome (``success``, ``failure_reason``, lift, slip,
whether it pushed the object before closing).

The output is a Parquet dataset: a folder with ``_manifest.json`` (format version, the run's
parameters) and one ``part-OOOO-SSS.parquet`` per snapshot, written atomically as each
finishes; ``read_experience`` reads them as one table. ``--resume`` skips the snapshots
done and refuses a folder made with other parameters.
"""

from __future__ import annotations

import json
import logging
import os
from dataclasses import asdict
from pathlib import Path

import numpy as np

from .._progress import progress
from ..plan.config import RANKED_GEOMETRIC
from ..errors import ConfigError
from ..world.object_sets import load_objects_file
from .evaluate import Protocol, trial_scene, trial_seed
from .judge import TrialCriteria
from .results import file_sha256, models_sha256
from .runner import run_tasks

log = logging.getLogger(__name__)

EXPERIENCE_FORMAT = 1
MANIFEST = "_manifest.json"
#: Pad friction of a snapshot: drawn uniformly in this range (the pads' rubber, worn to new).
PAD_FRICTION = (0.3, 1.0)
#: The planner filters and refines up to this many grasps per snapshot before the
#: experience picks its candidates among them.
POOL = 60
#: The geometric generators that propose beside the part matcher: those the learned
#: planner ranks (``plan.config.RANKED_GEOMETRIC``).
GEOMETRIC = RANKED_GEOMETRIC


def experience_planner(dictionary_path, method: str = "part"):
    """The plain-Python planner of a snapshot: every generator proposes (none gated), the
    grasps are ranked, filtered and refined as the default planner does."""
    from ..learn.dictionary import PartDictionary
    from ..plan.object_stages import Filter, Propose, Rank, Refine
    from ..plan.pipeline import GraspPlanner
    from ..plan.scene_stages import Choose, Observe, Segment, Unseen
    from ..systems.planner import planner_config_for
    from ..systems.scene_config import SceneConfig

    # The rules' settings (no ranker: the experience is what a ranker learns from).
    config = planner_config_for(SceneConfig(), method, "rules")
    config.max_candidates = POOL
    geometric = [m for m in GEOMETRIC if m != method]
    stages = [Observe(), Segment(), Unseen(), Propose(method), *map(Propose, geometric),
              Rank(), Filter(), Refine(), Choose()]
    dictionary = PartDictionary.load(dictionary_path) if dictionary_path else None
    return GraspPlanner(dictionary, config, stages=stages)


def pick(accepted, k: int, start: int = 0) -> list:
    """``(grasp, its rank among its generator's)`` for ``k`` distinct grasps of ``accepted``
    (in rank order), taken in turn from each generator: the best of each, then the second
    best of each, and so on, the generators in order of first appearance turned by
    ``start`` (so that with fewer candidates than generators each gets its turn)."""
    by = {}
    for c in accepted:
        by.setdefault(c.method, []).append(c)
    order = list(by)
    order = order[start % len(order):] + order[:start % len(order)] if order else order
    by = {m: by[m] for m in order}
    out, seen, rank = [], set(), 0
    while len(out) < k and any(rank < len(v) for v in by.values()):
        for m in by:
            if rank < len(by[m]) and len(out) < k:
                c = by[m][rank]
                key = (c.method, np.round(np.asarray(c.X_WG, float), 4).tobytes(),
                       round(float(c.width), 4))
                if key not in seen:
                    seen.add(key)
                    out.append((c, rank))
        rank += 1
    return out


#: This process's scripted trial world and snapshot planner (``snapshot_rows``).
_PREPARED: dict = {}


def _prepared(config, dictionary_path):
    """The world for ``config`` (rebuilt when it does not fit) and the planner."""
    from .trial import TrialWorld

    if _PREPARED.get("dictionary") != dictionary_path:
        _PREPARED.clear()
        _PREPARED["dictionary"] = dictionary_path
        _PREPARED["planner"] = experience_planner(dictionary_path)
    world = _PREPARED.get("world")
    if world is None or not world.accepts(config):
        world = _PREPARED["world"] = TrialWorld(config)
    return world, _PREPARED["planner"]


def snapshot_rows(task) -> list[dict]:
    """The rows of one snapshot (see the module doc); runs in whichever process."""
    from ..plan.grasp_features import grasp_features
    from ..systems.scene_config import camera_poses
    from ..world.transforms import invert

    obj, index, snapshot, seed, k, dictionary_path, noise_max, dropout_max, friction = task
    s = trial_seed(seed, obj.name, snapshot)
    mu = float(np.random.default_rng([s, 7]).uniform(*PAD_FRICTION))
    # Noise per object, not per snapshot: its snapshots share one trial world.
    sigma, dropout = snapshot_noise(seed, obj.name, noise_max, dropout_max)
    # The object's material, drawn in the range ``friction``; the planner is not told.
    mu_o = None if friction is None else float(np.random.default_rng([s, 9]).uniform(*friction))
    config = trial_scene(obj, s, Protocol(camera="random", pad_friction=mu,
                                          depth_noise=sigma, dropout=dropout,
                                          object_friction=mu_o))
    world, planner = _prepared(config, dictionary_path)
    look = world.run(config)  # no grasp: the camera's snapshot of the resting object
    cams = camera_poses(config)
    state = planner.run(look.snapshot_cloud, cams)
    base = {"object": obj.name, "group": obj.group, "object_index": index,
            "snapshot": snapshot, "seed": s, "pad_friction": mu, "depth_noise": sigma,
            "dropout": dropout, "object_friction": mu_o,
            "camera_eye": [float(v) for v in cams[0].translation()]}
    if state.done or not state.results or not state.results[0].accepted:
        return [dict(base, candidate=-1, plan_status=state.status.code)]
    r = state.results[0]
    X_WO = np.asarray(look.X_WO, float)
    rows = []
    for n, (c, rank) in enumerate(pick(r.accepted, k, start=snapshot)):
        res = world.run(config, X_OG=invert(X_WO) @ np.asarray(c.X_WG, float),
                        grasp_width=float(c.width), criteria=TrialCriteria())
        # The features as planned; ``base`` holds the pads' friction the snapshot really had.
        features = grasp_features(r, c)
        rows.append(dict(
            base, candidate=n, plan_status=state.status.code, method=c.method,
            prototype=int(c.prototype), method_rank=rank, rank_key=float(c.rank_key),
            width=float(c.width), X_WG=np.asarray(c.X_WG, float).ravel().tolist(),
            **{k: v for k, v in features.items() if k != "pad_friction"},
            success=bool(res.success),
            failure_reason=res.failure_reason, lift_height=float(res.lift_height),
            slip_distance=float(res.slip_distance),
            pushed_before_close=bool(res.pushed_before_close),
            push_distance=float(res.push_distance)))
    return rows


def snapshot_noise(seed: int, object_name: str, noise_max: float, dropout_max: float):
    """``(sigma, dropout)`` of an object's snapshots: drawn uniformly in ``[0, noise_max]``
    and ``[0, dropout_max]`` from the seed and the object's name (both 0 when the maxima
    are)."""
    if noise_max <= 0 and dropout_max <= 0:
        return 0.0, 0.0
    u = np.random.default_rng([trial_seed(seed, object_name, 0), 8]).uniform(size=2)
    return float(u[0] * noise_max), float(u[1] * dropout_max)


def _part_name(index: int, snapshot: int) -> str:
    return f"part-{index:04d}-{snapshot:03d}.parquet"


def _write_part(folder: Path, name: str, rows: list[dict]) -> None:
    import pyarrow as pa
    import pyarrow.parquet as pq

    tmp = folder / f".{name}.tmp"
    pq.write_table(pa.Table.from_pylist(rows), tmp)
    os.replace(tmp, folder / name)


def _open(folder: Path, run: dict, resume: bool) -> set:
    """The parts already written in ``folder`` (created with ``run``'s manifest), or a
    one-line ``ConfigError``."""
    manifest = folder / MANIFEST
    if folder.exists() and not folder.is_dir():
        raise ConfigError(f"{folder}: expected a folder for the experience, found a file")
    if manifest.exists():
        try:
            made = json.loads(manifest.read_text())
        except (OSError, ValueError) as e:
            raise ConfigError(f"{manifest}: not an experience manifest ({e})") from None
        if made != run:
            diff = sorted(k for k in set(made) | set(run) if made.get(k) != run.get(k))
            raise ConfigError(f"{folder}: made with other parameters ({', '.join(diff)} "
                              "differ): give another -o, or the same parameters")
        if not resume:
            raise ConfigError(f"{folder}: already holds experience; --resume continues it")
        return {p.name for p in folder.glob("part-*.parquet")}
    if folder.exists() and any(folder.iterdir()):
        raise ConfigError(f"{folder}: exists and is not an experience folder")
    folder.mkdir(parents=True, exist_ok=True)
    tmp = folder / f".{MANIFEST}.tmp"
    tmp.write_text(json.dumps(run, indent=1, sort_keys=True) + "\n")
    os.replace(tmp, manifest)
    return set()


def collect_experience(objects_path, snapshots_per_object: int, candidates: int, output,
                       seed: int = 0, workers: int = 1, scheduler: str | None = None,
                       resume: bool = False, dictionary_path=None,
                       depth_noise_max: float = 0.0, dropout_max: float = 0.0,
                       object_friction=None, show_progress: bool = True) -> dict:
    """Runs the collection (see the module doc); returns counts of what was written.
    ``object_friction``: ``(lo, hi)``, the range each snapshot's object friction is drawn
    in (None: the models' own)."""
    from ..learn.dictionary import DEFAULT_DICTIONARY, PartDictionary
    from .evaluate import config_digests

    for flag, v in (("--snapshots-per-object", snapshots_per_object),
                    ("--candidates", candidates), ("--workers", workers)):
        if v < 1:
            raise ConfigError(f"{flag}: expected >= 1, got {v}")
    if not 0 <= depth_noise_max <= 0.02:
        raise ConfigError(f"--depth-noise-max: expected in [0, 0.02] m, got {depth_noise_max}")
    if not 0 <= dropout_max < 1:
        raise ConfigError(f"--dropout-max: expected in [0, 1), got {dropout_max}")
    if object_friction is not None:
        values = tuple(float(v) for v in object_friction)
        if len(values) != 2 or not (0 < values[0] <= values[1] < np.inf):
            raise ConfigError(f"--object-friction: expected LO HI with 0 < LO <= HI, got "
                              f"{' '.join(map(str, values))}")
        object_friction = values
    objects = load_objects_file(objects_path)
    dictionary_path = str(dictionary_path or DEFAULT_DICTIONARY)
    PartDictionary.load(dictionary_path)  # fail now, with a clear message
    run = {"command": "collect-experience", "format_version": EXPERIENCE_FORMAT,
           "seed": seed, "snapshots_per_object": snapshots_per_object,
           "candidates": candidates, "pool": POOL, "pad_friction": list(PAD_FRICTION),
           "generators": ["part", *GEOMETRIC],
           "objects_sha256": file_sha256(objects_path),
           "models_sha256": models_sha256(objects),
           "dictionary_sha256": file_sha256(dictionary_path),
           "criteria": asdict(TrialCriteria()), **config_digests("part", preset="rules")}
    if depth_noise_max > 0 or dropout_max > 0:  # absent otherwise: older folders resume
        run.update(depth_noise_max=depth_noise_max, dropout_max=dropout_max)
    if object_friction is not None:  # likewise
        run.update(object_friction=list(object_friction))
    folder = Path(output)
    done = _open(folder, run, resume)
    todo = [(o, i, n, seed, candidates, dictionary_path, depth_noise_max, dropout_max,
             object_friction)
            for i, o in enumerate(objects) for n in range(snapshots_per_object)
            if _part_name(i, n) not in done]
    total = len(objects) * snapshots_per_object
    written = 0
    with progress(total, "collect-experience", initial=total - len(todo),
                  enabled=show_progress) as bar:
        for i, rows in run_tasks(snapshot_rows, todo, workers, scheduler):
            o, index, n = todo[i][:3]
            _write_part(folder, _part_name(index, n), rows)
            executed = [r for r in rows if r.get("candidate", -1) >= 0]
            written += len(executed)
            bar.update(note=f"{o.name} #{n}: {sum(r['success'] for r in executed)}/"
                            f"{len(executed)} held")
    return {"snapshots": total, "snapshots_run": len(todo), "executed": written,
            "folder": str(folder)}


def read_experience(*paths):
    """The rows of one or more experience folders as one ``pyarrow.Table`` (executed
    candidates only: snapshots where nothing passed the filter have ``candidate`` -1)."""
    import pyarrow as pa
    import pyarrow.compute as pc
    import pyarrow.parquet as pq

    tables = []
    for p in paths:
        p = Path(p)
        if not (p / MANIFEST).is_file():
            raise ConfigError(f"{p}: not an experience folder (no {MANIFEST})")
        made = json.loads((p / MANIFEST).read_text())
        if made.get("format_version") != EXPERIENCE_FORMAT:
            raise ConfigError(f"{p / MANIFEST}: format_version "
                              f"{made.get('format_version')!r}, expected {EXPERIENCE_FORMAT}")
        for f in sorted(p.glob("part-*.parquet")):
            tables.append(pq.read_table(f))
    if not tables:
        raise ConfigError(f"{', '.join(map(str, paths))}: no experience rows yet")
    table = pa.concat_tables(tables, promote_options="default")
    return table.filter(pc.greater_equal(table["candidate"], 0))


def experience_xy(folders):
    """``(X, y)``: the feature matrix and outcomes of experience folders' rows."""
    from ..plan.grasp_features import FEATURE_NAMES

    table = read_experience(*folders)
    methods = np.asarray(table["method"].to_numpy(zero_copy_only=False), str) \
        if "method" in table.column_names else None
    missing = [n for n in FEATURE_NAMES if n not in table.column_names
               and not (n.startswith("method=") and methods is not None)]
    if missing:
        raise ConfigError(f"{', '.join(map(str, folders))}: rows lack features {missing}")

    def column(n):
        # A generator added after the rows were collected: its one-hot is the method column.
        if n not in table.column_names:
            return (methods == n[len("method="):]).astype(float)
        return np.asarray(table[n].to_numpy(zero_copy_only=False), float)

    X = np.column_stack([column(n) for n in FEATURE_NAMES])
    return X, np.asarray(table["success"].to_numpy(zero_copy_only=False), bool)
