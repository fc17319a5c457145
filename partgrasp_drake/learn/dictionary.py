"""The part dictionary and its file: prototypes with their grasps, plus the experience.

A ``PartDictionary`` (learned by ``learning.PartDictionaryLearner``) holds
the prototypes and the training experience they came from (demonstrated
grasps, all candidates, each grasp's whole object cloud in G), so that the
baselines can be built from the same data. ``PartDictionary.default()`` is
the dictionary learned from the package's training library, shipped inside
the package.

File format (``PartDictionary.save``): one ``.npz`` read with
``allow_pickle=False``, holding numeric arrays plus a ``metadata`` JSON string
with ``format`` = ``"partgrasp_drake.PartDictionary"`` and ``format_version``.
See the README for the list of arrays.
"""

from __future__ import annotations

import io
import json
import zipfile
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np

from .._io import atomic_path
from .._version import __version__
from .demos import GRASP_TYPES
from .dictionary_checks import (BadField, check_finite_number, check_index, check_pose,
                                check_roi, check_unpack)
from ..errors import DictionaryFileError
from ..world.gripper import MAX_OPENING
from .parts import ROI, PartCandidate
from ..world.transforms import invert, rotate_vectors, transform_points

FORMAT = "partgrasp_drake.PartDictionary"
#: 2: each object's cloud once (float32, in O), candidates as point indices into it, the
#: distance matrix optional (left out of compact files), member timestamps fixed.
#: Version 1 files (every cloud in G, float64) read too.
FORMAT_VERSION = 2
READABLE_VERSIONS = (1, 2)


@dataclass(frozen=True)
class DemoGrasp:
    """A demonstrated grasp as kept in the training experience."""

    object: str
    grasp_type: str
    width: float
    X_OG: np.ndarray
    whole_object: np.ndarray          # (n, 3): the object's whole surface cloud, in G
    whole_object_normals: np.ndarray  # (n, 3)


@dataclass(frozen=True)
class Prototype:
    """A cluster's central part, with the grasp it predicts.

    ``points`` are in the gripper frame G; executing the prototype's grasp on a
    matched object means putting G where the part was matched, opened to
    ``width``. ``cluster_size`` and ``n_objects`` are its support: how many
    candidates, from how many distinct objects, its cluster holds.
    """

    index: int
    points: np.ndarray
    normals: np.ndarray
    grasp_type: str
    width: float
    roi: ROI
    cluster_size: int
    n_objects: int
    source_object: str
    source_grasp: int
    candidate_index: int

    def __len__(self) -> int:
        return len(self.points)


@dataclass
class PartDictionary:
    """Prototypes (the dictionary proper) plus the experience they were learned from."""

    prototypes: list[Prototype]
    grasps: list[DemoGrasp]
    candidates: list[PartCandidate]
    labels: np.ndarray            # cluster (= prototype index) of each candidate
    embedding: np.ndarray         # (n_candidates, d) kernel-PCA coordinates
    distance_matrix: np.ndarray | None  # (n_candidates, n_candidates); None in compact files
    params: dict = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.prototypes)

    def __iter__(self):
        return iter(self.prototypes)

    def __getitem__(self, i) -> Prototype:
        return self.prototypes[i]

    # -- reporting ---------------------------------------------------------------------------
    def summary_table(self) -> str:
        rows = [("id", "type", "width", "ROI", "source", "points", "members", "objects")]
        for p in self.prototypes:
            rows.append((str(p.index), p.grasp_type, f"{p.width:.3f}", p.roi.name,
                         f"{p.source_object}#{p.source_grasp + 1}", str(len(p)),
                         str(p.cluster_size), str(p.n_objects)))
        widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
        lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip() for r in rows]
        lines.insert(1, "  ".join("-" * w for w in widths))
        return "\n".join(lines)

    # -- persistence -------------------------------------------------------------------------
    def save(self, path: str | Path, compact: bool = False) -> Path:
        """Writes the dictionary atomically to ``path`` (``.npz``, see ``FORMAT_VERSION``).

        The same dictionary gives the same bytes. ``compact`` leaves out the distance
        matrix (n x n: what only the learning figures and analyses use), as the shipped
        default dictionary does.
        """
        path = Path(path)
        if path.suffix != ".npz":
            raise DictionaryFileError(f"{path}: a dictionary file must end in .npz")
        # Each object's cloud once, in its frame O; each grasp's whole object and each
        # candidate are recovered from it (X_OG, and the candidate's point indices).
        names = list(dict.fromkeys(g.object for g in self.grasps))
        first = {n: next(g for g in self.grasps if g.object == n) for n in names}
        obj_pts, obj_off = _pack([_to_O(g.X_OG, g.whole_object) for g in first.values()])
        obj_nrm, _ = _pack([g.whole_object_normals @ np.asarray(g.X_OG)[:3, :3].T
                            for g in first.values()])
        cand_idx, cand_off = _pack_indices(self.candidates)
        meta = {
            "format": FORMAT,
            "format_version": FORMAT_VERSION,
            "written_by": f"partgrasp_drake {__version__}",
            "params": self.params,
            "objects": names,
            "prototypes": [{"candidate_index": p.candidate_index, "cluster_size": p.cluster_size,
                            "n_objects": p.n_objects} for p in self.prototypes],
            "grasps": [{"object": g.object, "grasp_type": g.grasp_type, "width": g.width,
                        "X_OG": np.asarray(g.X_OG).tolist()} for g in self.grasps],
            "candidates": [{"grasp_index": c.grasp_index, "roi": _roi_to_json(c.roi)}
                           for c in self.candidates],
        }
        arrays = {
            "metadata": np.array(json.dumps(meta)),
            "object_points": obj_pts, "object_normals": obj_nrm, "object_offsets": obj_off,
            "candidate_point_indices": cand_idx, "candidate_offsets": cand_off,
            "labels": np.asarray(self.labels, dtype=np.int64),
            "embedding": np.asarray(self.embedding, dtype=np.float32),
        }
        if not compact and self.distance_matrix is not None:
            arrays["distance_matrix"] = np.asarray(self.distance_matrix, dtype=np.float32)
        with atomic_path(path, suffix=".npz") as tmp:
            _write_npz(tmp, arrays)
        return path

    @classmethod
    def load(cls, path: str | Path) -> "PartDictionary":
        """Reads a dictionary written by ``save``; ``DictionaryFileError`` naming the array
        or field for anything else (checked now, not at planning time)."""
        path = Path(path)
        if not path.is_file():
            raise DictionaryFileError(f"{path}: dictionary file not found")
        try:
            with np.load(path, allow_pickle=False) as z:
                arrays = {k: z[k] for k in z.files}
        except Exception as e:  # noqa: BLE001 - zipfile, zlib and numpy's header parser raise
            # BadZipFile, zlib.error, OSError, ValueError, EOFError, SyntaxError, TokenError, ...
            raise DictionaryFileError(f"{path}: not a readable .npz dictionary ({type(e).__name__}:"
                                      f" {' '.join(str(e).split())[:120]})") from None
        return _from_arrays(path, arrays)

    @classmethod
    def default(cls) -> "PartDictionary":
        """The dictionary learned from the package's training library (shipped with it;
        ``make dictionary`` rebuilds it). Loaded once per process."""
        return _load_default(str(DEFAULT_DICTIONARY))


#: The shipped default dictionary.
DEFAULT_DICTIONARY = Path(__file__).resolve().parents[1] / "data" / "default_dictionary.npz"


@lru_cache(maxsize=2)
def _load_default(path: str) -> PartDictionary:
    if not Path(path).is_file():
        raise DictionaryFileError(f"{path}: the default dictionary is missing from this "
                                  "installation (rebuild it with `make dictionary`)")
    return PartDictionary.load(path)


def _write_npz(path: Path, arrays: dict) -> None:
    """``np.savez_compressed`` with fixed member timestamps: the same arrays, the same bytes."""
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        for name, a in arrays.items():
            buf = io.BytesIO()
            np.lib.format.write_array(buf, np.asanyarray(a), allow_pickle=False)
            info = zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            zf.writestr(info, buf.getvalue())


def _to_O(X_OG, p_G) -> np.ndarray:
    X = np.asarray(X_OG, float)
    return np.asarray(p_G, float) @ X[:3, :3].T + X[:3, 3]


def _pack_indices(candidates):
    """Candidates as indices into their object's cloud (all must have them)."""
    if any(c.point_indices is None for c in candidates):
        raise DictionaryFileError("cannot save candidates without point indices (made by "
                                  "parts.extract_candidates)")
    offsets = np.cumsum([0] + [len(c.point_indices) for c in candidates]).astype(np.int64)
    idx = (np.concatenate([c.point_indices for c in candidates]) if candidates
           else np.zeros(0))
    return np.asarray(idx, dtype=np.int32), offsets


def _roi_to_json(roi: ROI) -> dict:
    return {"name": roi.name, "center": list(roi.center), "half_extents": list(roi.half_extents)}


def _pack(clouds):
    offsets = np.cumsum([0] + [len(c) for c in clouds]).astype(np.int64)
    pts = np.vstack(clouds) if clouds else np.zeros((0, 3))
    return np.asarray(pts, dtype=np.float32), offsets


def _from_arrays(path, a) -> PartDictionary:
    if "metadata" not in a:
        raise DictionaryFileError(f"{path}: not a partgrasp_drake dictionary (no metadata)")
    try:
        meta = json.loads(str(a["metadata"]))
    except (json.JSONDecodeError, TypeError, ValueError, RecursionError) as e:
        raise DictionaryFileError(f"{path}: metadata: not valid JSON "
                                  f"({type(e).__name__}: {str(e)[:120]})") from None
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        raise DictionaryFileError(f"{path}: not a partgrasp_drake dictionary "
                                  f"(format {meta.get('format') if isinstance(meta, dict) else None!r})")
    if meta.get("format_version") not in READABLE_VERSIONS:
        raise DictionaryFileError(
            f"{path}: dictionary format version {meta.get('format_version')!r}; this "
            f"partgrasp_drake ({__version__}) reads versions {list(READABLE_VERSIONS)}: "
            "re-learn it with `partgrasp learn`")
    if meta["format_version"] == 1:
        need = ["candidate_points", "candidate_normals", "candidate_offsets",
                "whole_object_points", "whole_object_normals", "whole_object_offsets", "labels",
                "embedding", "distance_matrix"]
    else:
        need = ["object_points", "object_normals", "object_offsets", "candidate_point_indices",
                "candidate_offsets", "labels", "embedding"]
    missing = [k for k in need if k not in a]
    if missing:
        raise DictionaryFileError(f"{path}: missing array(s) {missing}")
    try:
        return _build(a, meta)
    except BadField as e:
        raise DictionaryFileError(f"{path}: {e}") from None
    except (KeyError, TypeError, ValueError, IndexError, AttributeError) as e:
        raise DictionaryFileError(f"{path}: inconsistent dictionary contents "
                                  f"({type(e).__name__}: {e})") from None


def _whole_objects_v1(a, meta):
    whole = check_unpack(a["whole_object_points"], a["whole_object_offsets"], "whole_object")
    if a["whole_object_normals"].shape != a["whole_object_points"].shape:
        raise BadField("whole_object_normals: do not match whole_object_points")
    whole_n = check_unpack(a["whole_object_normals"], a["whole_object_offsets"], "whole_object")
    if len(meta["grasps"]) != len(whole):
        raise BadField(f"metadata.grasps: {len(meta['grasps'])} grasps but {len(whole)} whole "
                   "objects")
    return whole, whole_n


def _whole_objects_v2(a, meta):
    """Each grasp's whole object in G, from its object's cloud in O."""
    names = meta.get("objects")
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        raise BadField("metadata.objects: expected a list of object names")
    clouds = check_unpack(a["object_points"], a["object_offsets"], "object")
    if a["object_normals"].shape != a["object_points"].shape:
        raise BadField("object_normals: do not match object_points")
    normals = check_unpack(a["object_normals"], a["object_offsets"], "object")
    if len(clouds) != len(names):
        raise BadField(f"metadata.objects: {len(names)} names but {len(clouds)} object clouds")
    index = {n: i for i, n in enumerate(names)}
    whole, whole_n = [], []
    for i, g in enumerate(meta["grasps"]):
        name = g.get("object") if isinstance(g, dict) else None
        if name not in index:
            raise BadField(f"metadata.grasps[{i}].object: expected one of metadata.objects, "
                       f"got {name!r}")
        X_GO = invert(check_pose(g.get("X_OG"), f"metadata.grasps[{i}].X_OG"))
        # The same operations as parts.extract_candidates: the same clouds, bit for bit.
        whole.append(transform_points(X_GO, clouds[index[name]]))
        whole_n.append(rotate_vectors(X_GO, normals[index[name]]))
    return whole, whole_n


def _candidate_clouds_v2(a, meta, whole, whole_n):
    idx, off = a["candidate_point_indices"], a["candidate_offsets"]
    if (idx.ndim != 1 or idx.dtype.kind not in "iu" or off.ndim != 1 or off.dtype.kind not in "iu"
            or len(off) != len(meta["candidates"]) + 1 or off[0] != 0 or off[-1] != len(idx)
            or np.any(off[1:] < off[:-1])):
        raise BadField("candidate_offsets: do not partition candidate_point_indices into "
                   f"{len(meta['candidates'])} candidates")
    pts, nrm, sel = [], [], []
    for i, (c, lo, hi) in enumerate(zip(meta["candidates"], off[:-1], off[1:])):
        gi = check_index(c.get("grasp_index") if isinstance(c, dict) else None, len(whole),
                    f"metadata.candidates[{i}].grasp_index")
        k = idx[lo:hi].astype(np.int64)
        if len(k) and (k.min() < 0 or k.max() >= len(whole[gi])):
            raise BadField(f"candidate_point_indices: candidate {i} indexes outside its object")
        pts.append(whole[gi][k])
        nrm.append(whole_n[gi][k])
        sel.append(k)
    return pts, nrm, sel


def _build(a, meta) -> PartDictionary:
    for key in ("grasps", "candidates", "prototypes"):
        if not isinstance(meta.get(key), list):
            raise BadField(f"metadata.{key}: expected a list")
    if meta["format_version"] == 1:
        whole, whole_n = _whole_objects_v1(a, meta)
        cand_clouds = check_unpack(a["candidate_points"], a["candidate_offsets"], "candidate")
        if a["candidate_normals"].shape != a["candidate_points"].shape:
            raise BadField("candidate_normals: do not match candidate_points")
        cand_normals = check_unpack(a["candidate_normals"], a["candidate_offsets"], "candidate")
        cand_idx = [None] * len(cand_clouds)
    else:
        whole, whole_n = _whole_objects_v2(a, meta)
        cand_clouds, cand_normals, cand_idx = _candidate_clouds_v2(a, meta, whole, whole_n)
    grasps = []
    for i, g in enumerate(meta["grasps"]):
        where = f"metadata.grasps[{i}]"
        if not isinstance(g, dict) or not isinstance(g.get("object"), str):
            raise BadField(f"{where}: expected a mapping with object, grasp_type, width, X_OG")
        if g.get("grasp_type") not in GRASP_TYPES:
            raise BadField(f"{where}.grasp_type: expected one of {list(GRASP_TYPES)}, "
                       f"got {g.get('grasp_type')!r}")
        width = check_finite_number(g.get("width"), f"{where}.width", 1e-6, MAX_OPENING + 1e-9)
        grasps.append(DemoGrasp(g["object"], g["grasp_type"], width,
                                check_pose(g.get("X_OG"), f"{where}.X_OG"), whole[i], whole_n[i]))
    if len(meta["candidates"]) != len(cand_clouds):
        raise BadField(f"metadata.candidates: {len(meta['candidates'])} entries but "
                   f"{len(cand_clouds)} candidate clouds")
    candidates = []
    for i, (c, p, n, k) in enumerate(zip(meta["candidates"], cand_clouds, cand_normals,
                                         cand_idx)):
        where = f"metadata.candidates[{i}]"
        if not isinstance(c, dict):
            raise BadField(f"{where}: expected a mapping with grasp_index and roi")
        g = grasps[check_index(c.get("grasp_index"), len(grasps), f"{where}.grasp_index")]
        candidates.append(PartCandidate(p, n, c["grasp_index"], g.object, g.grasp_type,
                                        check_roi(c.get("roi"), f"{where}.roi"), g.width, g.X_OG,
                                        k))
    if not meta["prototypes"]:
        raise BadField("metadata.prototypes: the dictionary has no prototype")
    labels = a["labels"]
    if labels.shape != (len(candidates),) or labels.dtype.kind not in "iu":
        raise BadField(f"labels: expected {len(candidates)} integers, got shape {labels.shape}")
    if len(labels) and (labels.min() < 0 or labels.max() >= len(meta["prototypes"])):
        raise BadField(f"labels: expected values in [0, {len(meta['prototypes'])})")
    protos = []
    for i, p in enumerate(meta["prototypes"]):
        where = f"metadata.prototypes[{i}]"
        if not isinstance(p, dict):
            raise BadField(f"{where}: expected a mapping")
        ci = check_index(p.get("candidate_index"), len(candidates), f"{where}.candidate_index")
        size = check_index(p.get("cluster_size"), len(candidates) + 1, f"{where}.cluster_size")
        n_obj = check_index(p.get("n_objects"), len(candidates) + 1, f"{where}.n_objects")
        c = candidates[ci]
        protos.append(Prototype(i, c.points, c.normals, c.grasp_type, c.width, c.roi, size,
                                n_obj, c.object, c.grasp_index, ci))
    E = a["embedding"]
    if E.ndim != 2 or E.shape[0] != len(candidates) or E.dtype.kind != "f":
        raise BadField(f"embedding: expected ({len(candidates)}, d) floats, got shape {E.shape}")
    if not np.all(np.isfinite(E)):
        raise BadField("embedding: expected finite values")
    D = a.get("distance_matrix")
    if D is not None:
        if D.shape != (len(candidates),) * 2 or D.dtype.kind != "f":
            raise BadField(f"distance_matrix: expected {len(candidates)} x {len(candidates)} floats,"
                       f" got shape {D.shape}")
        if not np.all(np.isfinite(D)) or np.any(D < 0):
            raise BadField("distance_matrix: expected finite, non-negative values")
        D = D.astype(float)
    params = meta.get("params", {})
    if not isinstance(params, dict):
        raise BadField("metadata.params: expected a mapping")
    return PartDictionary(protos, grasps, candidates, labels.astype(int), E.astype(float), D,
                          params)
