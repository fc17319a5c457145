"""Property-based tests (hypothesis) of every loader users feed.

The property, for every loader and every input: it returns a valid object, or it raises the
package's own error (a ``PartGraspError`` subclass, the loader's documented one) whose
message is one line starting with the file's path. Never another exception type, never a
silently wrong object.

Strategies per loader: (a) valid files, from a small valid example with fields varied within
their valid ranges, that must load and round-trip; (b) invalid ones: the valid structure
mutated (a value replaced by junk of another type, NaN/inf, huge numbers, nested junk; a
key dropped or added; in YAML files, a value shared with another place or with itself, or
nested lists of aliases: "billion laughs"), and the valid text mutated as bytes (truncated,
bytes flipped, non-UTF-8, deeply nested, alias bombs). Scene files are drawn with cameras
that look at the table and mutated into impossible scenes (a camera under the table, 179.9
degrees of view, a 1e9 s hold...), which must be refused naming the field. Objects files
are read as ``evaluate-clutter`` reads them: every model loaded, broken models among them
(two free bodies, no collision geometry, malformed XML, a missing mesh), their errors
naming the entry. The dictionary gets binary and array-level mutations; the results file
random lines.

Example counts: ``PARTGRASP_FUZZ_EXAMPLES`` (default 20 per test; the scene loader, which
parses with Drake, half of it), deterministic unless ``PARTGRASP_FUZZ_RANDOM=1`` (what
``make fuzz`` sets, with 2000 examples).
"""

from __future__ import annotations

import copy
import io
import json
import math
import os
import zipfile
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from hypothesis.database import DirectoryBasedExampleDatabase

from partgrasp_drake.learn.demos import GRASP_TYPES, load_demos
from partgrasp_drake.learn.dictionary import PartDictionary
from partgrasp_drake.errors import (ConfigError, DemoFileError, DictionaryFileError,
                                    PartGraspError)
from partgrasp_drake.world.gripper import MAX_OPENING
from partgrasp_drake.world.object_sets import load_objects_file
from partgrasp_drake.learn.parts import load_roi_config
from partgrasp_drake.sim.results import ResultsFile, read_records

from conftest import POC_DEMOS, ROOT

SCENE_EXAMPLE = ROOT / "examples" / "sim_scene.yaml"

EXAMPLES = int(os.environ.get("PARTGRASP_FUZZ_EXAMPLES", "20"))
RANDOM = os.environ.get("PARTGRASP_FUZZ_RANDOM", "") not in ("", "0")


def fuzz_settings(fraction: float = 1.0):
    # Random runs keep their failing examples (replayed first next time) in out/, git-ignored.
    database = DirectoryBasedExampleDatabase(ROOT / "out" / "hypothesis") if RANDOM else None
    return settings(max_examples=max(5, int(EXAMPLES * fraction)), deadline=None,
                    derandomize=not RANDOM, database=database,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                           HealthCheck.filter_too_much])


MODELS = [f"package://partgrasp_drake/objects/poc/{n}.sdf"
          for n in ("cylinder_small", "cylinder_medium", "cylinder_large", "box")]


# --- the property ------------------------------------------------------------------------------

def is_one_line(msg: str) -> bool:
    return len(msg.splitlines()) == 1 and "\n" not in msg and "\r" not in msg


def load_or_error(loader, path: Path, error: type[PartGraspError]):
    """``loader(path)``, or None when it raised ``error`` with a one-line message naming the
    file. Any other exception propagates (and fails the test)."""
    try:
        return loader(path)
    except PartGraspError as e:
        msg = str(e)
        assert isinstance(e, error), f"{type(e).__name__} instead of {error.__name__}: {msg}"
        assert msg.startswith(str(path)), f"message does not start with the path: {msg!r}"
        assert is_one_line(msg), f"multi-line message: {msg!r}"
        assert len(msg) < 2000, f"a message of {len(msg)} characters: {msg[:300]!r}..."
        return None


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz")


class Tagged(dict):
    """A mapping written with a YAML tag (a Drake scene's ``!Rpy``, ``!FovDegrees``)."""

    def __init__(self, tag: str, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.tag = tag


class _Dumper(yaml.SafeDumper):
    """``yaml.safe_dump``'s dumper, and ``Tagged`` mappings. Objects met twice (a list in two
    places, or in itself) are written as an anchor and aliases."""


_Dumper.add_representer(Tagged, lambda d, v: d.represent_mapping(v.tag, dict(v)))


def write(path: Path, content) -> Path:
    if isinstance(content, bytes):
        path.write_bytes(content)
    elif isinstance(content, str):
        path.write_bytes(content.encode("utf-8", "surrogatepass"))
    else:
        # Non-ASCII escaped: written raw, U+0085 (NEL) in a scalar would be a line break.
        path.write_text(yaml.dump(content, Dumper=_Dumper, sort_keys=False))
    return path


# --- generic strategies: junk values, structural and textual mutations -------------------------

finite = st.floats(allow_nan=False, allow_infinity=False, width=64)
scalars = st.one_of(
    st.none(), st.booleans(), st.integers(), st.integers(min_value=10 ** 20, max_value=10 ** 400),
    st.floats(), st.sampled_from([math.nan, math.inf, -math.inf, 0.0, -0.0, 1e308, 5e-324]),
    st.text(max_size=12), st.sampled_from(["", "a\nb", "x\ry", "tab\there", "\u2028", "~", "yes",
                                           "1e-3", ".nan", "package://", "/", "-"]),
)
def _containers(kids):
    return st.one_of(st.lists(kids, max_size=4),
                     st.dictionaries(st.one_of(st.text(max_size=8), st.integers()), kids,
                                     max_size=4))


junk = st.recursive(scalars, _containers, max_leaves=12)


def paths_of(data, prefix=(), seen=None):
    """Every path (tuple of keys / indices) into nested dicts and lists; a container met
    again (shared, or inside itself) is not entered again."""
    seen = set() if seen is None else seen
    yield prefix
    if isinstance(data, (dict, list)):
        if id(data) in seen:
            return
        seen.add(id(data))
    if isinstance(data, dict):
        for k, v in data.items():
            yield from paths_of(v, prefix + (k,), seen)
    elif isinstance(data, list):
        for i, v in enumerate(data):
            yield from paths_of(v, prefix + (i,), seen)


def get_at(data, path):
    for k in path:
        data = data[k]
    return data


@st.composite
def mutated(draw, base, aliases: bool = False):
    """``base`` (plain YAML data) with one to three structural mutations; with ``aliases``
    (data written as YAML) also "share" (a value made the same object as another's, or as
    one of its ancestors': written as an alias, or a recursive one) and "laughs" (nested
    lists of one shared list: ``width ** depth`` values once the aliases are expanded)."""
    data = copy.deepcopy(base)
    kinds = ["replace", "drop", "add", "wrap", "empty", "deep"] + (
        ["share", "laughs"] if aliases else [])
    for _ in range(draw(st.integers(1, 3))):
        paths = list(paths_of(data))
        path = draw(st.sampled_from(paths))
        kind = draw(st.sampled_from(kinds))
        if not path:
            if kind in ("replace", "wrap"):
                data = draw(junk) if kind == "replace" else [data]
            continue
        parent, key = get_at(data, path[:-1]), path[-1]
        if kind == "replace":
            parent[key] = draw(junk)
        elif kind == "drop":
            del parent[key]
        elif kind == "add":
            if isinstance(parent, dict):
                parent[draw(st.text(max_size=10))] = draw(junk)
            else:
                parent.insert(key, draw(junk))
        elif kind == "wrap":          # a list where a scalar (or a mapping) is expected
            parent[key] = [parent[key]]
        elif kind == "empty":
            v = parent[key]
            parent[key] = {} if isinstance(v, dict) else "" if isinstance(v, str) else []
        elif kind == "deep":
            v = draw(junk)
            for _ in range(draw(st.integers(5, 60))):
                v = [v] if draw(st.booleans()) else {"k": v}
            parent[key] = v
        elif kind == "share":
            parent[key] = get_at(data, draw(st.sampled_from(paths)))
        elif kind == "laughs":
            v = draw(st.sampled_from([0.0, "lol", [1, 2, 3]]))
            width = draw(st.integers(2, 9))
            for _ in range(draw(st.integers(1, 12))):
                v = [v] * width
            parent[key] = v
    return data


def yaml_mutated(base):
    return mutated(base, aliases=True)


def lol(width: int = 9, depth: int = 9) -> str:
    """A flow list of ``depth`` anchored items, each ``width`` aliases of the one before."""
    items = ["&a0 [" + ", ".join(["lol"] * width) + "]"]
    items += [f"&a{k} [" + ", ".join([f"*a{k - 1}"] * width) + "]" for k in range(1, depth)]
    return "[" + ", ".join(items) + "]"


@st.composite
def mutated_text(draw, text: str):
    """The bytes of ``text`` truncated, with bytes flipped or inserted, or garbled."""
    b = bytearray(text.encode())
    kind = draw(st.sampled_from(["truncate", "flip", "insert", "non_utf8", "deep", "random",
                                 "tags", "aliases"]))
    if kind == "truncate":
        return bytes(b[:draw(st.integers(0, len(b)))])
    if kind == "flip":
        for _ in range(draw(st.integers(1, 8))):
            i = draw(st.integers(0, len(b) - 1))
            b[i] ^= draw(st.integers(1, 255))
        return bytes(b)
    if kind == "insert":
        i = draw(st.integers(0, len(b)))
        return bytes(b[:i]) + draw(st.sampled_from(
            [b"\t", b"\x00", b": ", b"- ", b"{", b"]", b"&a ", b"*a", b"!!binary ", b"\xef\xbb\xbf",
             b"\n  x: 1\n", b"'", b'"', b"%YAML 1.1\n", b"---\n", b"..."])) + bytes(b[i:])
    if kind == "non_utf8":
        i = draw(st.integers(0, len(b)))
        return bytes(b[:i]) + draw(st.binary(min_size=1, max_size=4).map(lambda x: b"\xff" + x)) \
            + bytes(b[i:])
    if kind == "deep":
        n = draw(st.sampled_from([50, 1200]))
        return draw(st.sampled_from([b"[" * n + b"]" * n, b"[" * n, b"a: " + b"{a: " * n,
                                     b"- " * n + b"x"]))
    if kind == "aliases":  # a value of the file replaced by an alias bomb or a recursive alias
        cuts = [i for i in range(len(b) - 1) if b[i:i + 2] == b": "]
        i = draw(st.sampled_from(cuts)) + 2 if cuts else 0
        j = b.find(b"\n", i)
        j = len(b) if j < 0 else j
        bomb = draw(st.sampled_from([lol().encode(), lol(3, 4).encode(), b"&r [*r]",
                                     b"&r {k: *r}", b"&r [1, 2, 3]"]))
        return bytes(b[:i]) + bomb + bytes(b[j:])
    if kind == "tags":
        return draw(st.sampled_from([
            b"a: 2001-02-30\n", b"objects: 2001-13-01 10:00:00\n",
            b"a: !!python/object:os.system x",
            b"a: !!binary '%%%'\n", b"a: !!timestamp nope\n", b"? [a, b]\n: 1\n",
            b"a: &x [*x]\n", b"a: !!int 1.5\n", b"a: !!float x\n", b"<<: 3\n", b"a: {<<: [1]}\n",
            b"a: !!set {1, 2}\n", b"a: 0o8\n", b"a: 1_000\n", b"a: !!str\n",
        ]))
    return draw(st.binary(max_size=200))


# --- demonstrations YAML -----------------------------------------------------------------------

POC = yaml.safe_load(POC_DEMOS.read_text())


@st.composite
def valid_demos(draw):
    names = draw(st.lists(st.sampled_from(sorted(POC["objects"])), min_size=1, max_size=4,
                          unique=True))
    objects = {n: {"model": POC["objects"][n]["model"]} for n in names}
    grasps = []
    for _ in range(draw(st.integers(1, 5))):
        g = {"object": draw(st.sampled_from(names)), "type": draw(st.sampled_from(GRASP_TYPES)),
             "X_OG": {"translation": draw(st.lists(st.floats(-1, 1), min_size=3, max_size=3))}}
        if draw(st.booleans()):
            g["X_OG"]["rpy_deg"] = draw(st.lists(st.floats(-180, 180), min_size=3, max_size=3))
        if draw(st.booleans()):
            g["width"] = draw(st.floats(1e-4, MAX_OPENING))
        grasps.append(g)
    return {"objects": objects, "grasps": grasps}


def check_demos(d):
    assert d.objects and d.grasps
    for name, p in d.objects.items():
        assert isinstance(name, str) and Path(p).is_file()
    for g in d.grasps:
        assert g.object in d.objects and g.grasp_type in GRASP_TYPES
        assert g.width is None or 0 < g.width <= MAX_OPENING
        X = np.asarray(g.X_OG)
        assert X.shape == (4, 4) and np.all(np.isfinite(X))
        assert np.allclose(X[:3, :3].T @ X[:3, :3], np.eye(3), atol=1e-9)


@fuzz_settings()
@given(data=valid_demos())
def test_valid_demos_load(workdir, data):
    d = load_demos(write(workdir / "demos.yaml", data))
    check_demos(d)
    assert list(d.objects) == list(data["objects"]) and len(d.grasps) == len(data["grasps"])
    for g, spec in zip(d.grasps, data["grasps"]):
        assert (g.object, g.grasp_type, g.width) == (spec["object"], spec["type"],
                                                     spec.get("width"))
        assert np.allclose(g.X_OG[:3, 3], spec["X_OG"]["translation"])


@fuzz_settings()
@given(data=valid_demos().flatmap(yaml_mutated))
@example(data={"objects": {"a\nb": {"model": "nowhere.sdf"}}, "grasps": []})
@example(data={"objects": {"box": {"model": MODELS[3]}}, "bad\nkey": 1, "grasps": []})
def test_mutated_demos(workdir, data):
    path = write(workdir / "demos.yaml", data)
    d = load_or_error(load_demos, path, DemoFileError)
    if d is not None:
        check_demos(d)


@fuzz_settings()
@given(content=mutated_text(POC_DEMOS.read_text()))
@example(content=b"a: 2001-02-30\n")        # regression: ValueError from pyyaml
@example(content=b"a: !!timestamp nope\n")  # regression: AttributeError from pyyaml
@example(content=b"[" * 1200)               # regression: RecursionError
@example(content=(f"objects: {{box: {{model: '{MODELS[3]}'}}}}\ngrasps: [{{object: box, "
                  f"type: parallel, X_OG: {{translation: {lol()}}}}}]\n").encode())
def test_garbled_demos(workdir, content):
    d = load_or_error(load_demos, write(workdir / "demos.yaml", content), DemoFileError)
    if d is not None:
        check_demos(d)


# --- ROI YAML ----------------------------------------------------------------------------------

ROIS = yaml.safe_load((ROOT / "partgrasp_drake" / "rois.yaml").read_text())


@st.composite
def valid_rois(draw):
    types = draw(st.lists(st.sampled_from(GRASP_TYPES), min_size=1, max_size=3, unique=True))
    gt = {}
    for t in types:
        names = draw(st.lists(st.text(min_size=1, max_size=8), min_size=1, max_size=4,
                              unique=True))
        gt[t] = {"default_width": draw(st.floats(1e-4, MAX_OPENING)),
                 "rois": [{"name": n,
                           "center": draw(st.lists(finite, min_size=3, max_size=3)),
                           "half_extents": draw(st.lists(st.floats(1e-6, 1.0), min_size=3,
                                                         max_size=3))} for n in names]}
    return {"format_version": 1, "grasp_types": gt}


def check_rois(cfg):
    assert cfg.grasp_types
    for t, tc in cfg.grasp_types.items():
        assert t in GRASP_TYPES and 0 < tc.default_width <= MAX_OPENING and tc.rois
        assert len({r.name for r in tc.rois}) == len(tc.rois)
        for r in tc.rois:
            assert isinstance(r.name, str) and r.name
            assert len(r.center) == 3 and all(math.isfinite(c) for c in r.center)
            assert len(r.half_extents) == 3 and all(0 < h < math.inf for h in r.half_extents)


@fuzz_settings()
@given(data=valid_rois())
def test_valid_rois_load(workdir, data):
    cfg = load_roi_config(write(workdir / "rois.yaml", data))
    check_rois(cfg)
    assert set(cfg.grasp_types) == set(data["grasp_types"])
    for t, spec in data["grasp_types"].items():
        assert cfg[t].default_width == spec["default_width"]
        assert [r.name for r in cfg[t].rois] == [r["name"] for r in spec["rois"]]
        assert [list(r.center) for r in cfg[t].rois] == [r["center"] for r in spec["rois"]]


@fuzz_settings()
@given(data=st.one_of(st.just(ROIS), valid_rois()).flatmap(yaml_mutated))
@example(data={"format_version": 1, "grasp_types": {"pinch": {  # regression: OverflowError
    "default_width": 0.07, "rois": [{"name": "a", "center": [0, 0, 0],
                                     "half_extents": [0.05, 10 ** 400, 0.05]}]}}})
@example(data={"format_version": 1, "grasp_types": {"pinch": {
    "default_width": 10 ** 400, "rois": [{"name": "a", "center": [0, 0, 0],
                                          "half_extents": [0.05, 0.05, 0.05]}]}}})
def test_mutated_rois(workdir, data):
    cfg = load_or_error(load_roi_config, write(workdir / "rois.yaml", data), ConfigError)
    if cfg is not None:
        check_rois(cfg)


@fuzz_settings()
@given(content=mutated_text((ROOT / "partgrasp_drake" / "rois.yaml").read_text()))
@example(content=b"grasp_types: !!timestamp 2001-13-01\n")
def test_garbled_rois(workdir, content):
    cfg = load_or_error(load_roi_config, write(workdir / "rois.yaml", content), ConfigError)
    if cfg is not None:
        check_rois(cfg)


# --- objects YAML ------------------------------------------------------------------------------

CLUTTER_OBJECTS = ROOT / "examples" / "clutter" / "objects.yaml"


@st.composite
def valid_objects(draw):
    names = draw(st.lists(st.text(min_size=1, max_size=10), min_size=1, max_size=4, unique=True))
    out = []
    for n in names:
        o = {"name": n, "model": draw(st.sampled_from(MODELS))}
        if draw(st.booleans()):
            o["rest_rpy_deg"] = draw(st.lists(st.floats(-360, 360), min_size=3, max_size=3))
        if draw(st.booleans()):
            o["group"] = draw(st.text(max_size=8))
        out.append(o)
    return {"objects": out}


def check_objects(objs):
    """What ``evaluate`` and ``evaluate-clutter`` need of a loaded objects file, and every
    model loading as they load it."""
    from partgrasp_drake.world.objects import load_object

    assert objs and len({o.name for o in objs}) == len(objs)
    for o in objs:
        assert isinstance(o.name, str) and o.name and Path(o.model).is_file()
        assert len(o.rest_rpy_deg) == 3 and all(math.isfinite(v) for v in o.rest_rpy_deg)
        assert isinstance(o.group, str)
        assert load_object(o.model).shapes


@fuzz_settings()
@given(data=valid_objects())
def test_valid_objects_load(workdir, data):
    objs = load_objects_file(write(workdir / "objects.yaml", data))
    check_objects(objs)
    assert [o.name for o in objs] == [o["name"] for o in data["objects"]]
    for o, spec in zip(objs, data["objects"]):
        assert list(o.rest_rpy_deg) == spec.get("rest_rpy_deg", [0.0, 0.0, 0.0])
        assert o.group == spec.get("group", "")
        assert Path(o.model).name == spec["model"].rsplit("/", 1)[1]


@fuzz_settings()
@given(data=st.one_of(valid_objects(), st.just(yaml.safe_load(CLUTTER_OBJECTS.read_text())))
       .flatmap(yaml_mutated))
@example(data={"objects": [{"name": "x", "model": "m.sdf", "colour\nname": 1}]})
@example(data={"objects": [{"name": "x", "model": MODELS[0],
                            "rest_rpy_deg": [[[0.0] * 9] * 9] * 9}]})   # shared: aliases
def test_mutated_objects(workdir, data):
    objs = load_or_error(load_objects_file, write(workdir / "objects.yaml", data), ConfigError)
    if objs is not None:
        check_objects(objs)


@fuzz_settings()
@given(content=st.one_of(mutated_text((ROOT / "examples" / "novel" / "objects.yaml").read_text()),
                         mutated_text(CLUTTER_OBJECTS.read_text())))
@example(content=b"objects: [{name: !!timestamp x}]\n")
@example(content=f"objects: [{{name: a, model: '{MODELS[0]}', rest_rpy_deg: {lol()}}}]".encode())
@example(content=f"objects: [{{name: a, model: '{MODELS[0]}', group: {lol()}}}]".encode())
def test_garbled_objects(workdir, content):
    objs = load_or_error(load_objects_file, write(workdir / "objects.yaml", content), ConfigError)
    if objs is not None:
        check_objects(objs)


#: Broken models (file name: what the message says), written beside the objects file.
BROKEN_MODELS = {"two_bodies.sdf": "2 bodies not joined", "empty.sdf": "no collision geometry",
                 "broken.sdf": "Drake could not parse", "no_mesh.sdf": "gone.obj"}


@pytest.fixture(scope="module")
def broken_models(workdir):
    def link(name, x=0.0, geometry=True):
        c = ("<collision name='c'><geometry><box><size>0.04 0.04 0.04</size></box></geometry>"
             "</collision>") if geometry else ""
        return (f"<link name='{name}'><pose>{x} 0 0 0 0 0</pose><inertial><mass>0.1</mass>"
                f"</inertial>{c}</link>")

    def sdf(body):
        return f"<?xml version='1.0'?><sdf version='1.9'><model name='m'>{body}</model></sdf>"

    folder = workdir / "models"
    folder.mkdir(exist_ok=True)
    (folder / "two_bodies.sdf").write_text(sdf(link("a") + link("b", 0.1)))
    (folder / "empty.sdf").write_text(sdf(link("a", geometry=False)))
    (folder / "broken.sdf").write_text("<sdf version='1.9'><model name='x'><link")
    (folder / "no_mesh.sdf").write_text(sdf(
        "<link name='a'><collision name='c'><geometry><mesh><uri>gone.obj</uri></mesh>"
        "</geometry></collision></link>"))
    return folder


@fuzz_settings(0.5)
@given(data=valid_objects(), broken=st.dictionaries(st.integers(0, 3),
                                                    st.sampled_from(sorted(BROKEN_MODELS)),
                                                    min_size=1, max_size=3))
def test_objects_with_broken_models_name_the_entry(workdir, broken_models, data, broken):
    """As ``evaluate-clutter`` reads an objects file: the first broken model is named by its
    entry, ``objects[i].model``, and what is wrong with it."""
    n = len(data["objects"])
    broken = {i % n: name for i, name in broken.items()}
    for i, name in broken.items():
        data["objects"][i]["model"] = f"models/{name}"
    path = write(workdir / "objects.yaml", data)
    assert load_or_error(load_objects_file, path, ConfigError) is None
    with pytest.raises(ConfigError) as e:
        load_objects_file(path)
    first = min(broken)
    assert str(e.value).startswith(f"{path}: objects[{first}].model: ")
    assert BROKEN_MODELS[broken[first]] in str(e.value)


# --- scene YAML (Drake's yaml_load_typed underneath) -------------------------------------------

def _scene_loader():
    from partgrasp_drake.systems.scene_config import load_scene_config

    return load_scene_config


def _camera(draw, name: str, place) -> dict:
    """A camera above the table looking at (just above) ``place``, the object's place on it."""
    from pydrake.math import RollPitchYaw

    from partgrasp_drake.systems.perception import camera_pose_look_at

    az, el = draw(st.floats(0, 2 * math.pi)), math.radians(draw(st.floats(20, 80)))
    aim = np.asarray(place, float) + [0.0, 0.0, draw(st.floats(0, 0.03))]
    eye = aim + draw(st.floats(0.3, 1.2)) * np.array([math.cos(el) * math.cos(az),
                                                      math.cos(el) * math.sin(az), math.sin(el)])
    rpy = np.degrees(RollPitchYaw(camera_pose_look_at(eye, aim).rotation()).vector())
    height = draw(st.integers(16, 480))
    cam = {"name": name, "height": height,
           "width": draw(st.integers(max(16, height // 2), max(16, min(640, 2 * height)))),
           "X_PB": {"translation": [float(v) for v in eye],
                    "rotation": Tagged("!Rpy", deg=[float(v) for v in rpy])}}
    if draw(st.booleans()):
        cam["focal"] = Tagged("!FovDegrees", y=draw(st.floats(20, 90)))
    return cam


@st.composite
def valid_scene(draw, min_cameras: int = 0):
    """A scene that can be simulated: cameras above the table looking at the object, the
    workspace over the table, times within their bounds."""
    top = draw(st.floats(-0.2, 0.3))
    x, y = draw(st.floats(-0.2, 0.2)), draw(st.floats(-0.2, 0.2))
    cams = draw(st.lists(st.text("abcdefgh", min_size=1, max_size=6), min_size=min_cameras,
                         max_size=2, unique=True))
    durations = {k: draw(st.floats(0.05, 2.0)) for k in draw(st.lists(st.sampled_from(
        ["to_safe_height", "to_pregrasp", "approach", "close", "lift", "hold"]), unique=True))}
    data = {
        "plant": {"time_step": draw(st.floats(1e-4, 0.02)),
                  "contact_model": draw(st.sampled_from(["point", "hydroelastic",
                                                         "hydroelastic_with_fallback"])),
                  "discrete_contact_approximation": draw(st.sampled_from(["sap", "similar",
                                                                          "lagged"]))},
        "table": {"top_z": top},
        "object": {"x": x, "y": y, "yaw_deg": draw(st.floats(-180, 180)),
                   "rest_rpy_deg": draw(st.lists(st.floats(-180, 180), min_size=3, max_size=3))},
        "wsg": {"force_limit": draw(st.floats(1, 200)), "time_step": draw(st.floats(1e-4, 0.05))},
        "sequencer": {"home_xyz": [0.0, 0.0, top + 0.45], "durations": durations},
        "perception": {"crop_min": [-0.3, -0.3, top + 0.005], "crop_max": [0.3, 0.3, top + 0.4]},
        "cameras": [_camera(draw, c, (x, y, top)) for c in cams],
        "depth_noise": {c: {"sigma": draw(st.floats(0, 0.01)), "seed": draw(st.integers(0, 99))}
                        for c in cams[:1]},
        "monitor_period": draw(st.floats(1e-3, 0.05)),
        "gripper_visible_to_cameras": draw(st.booleans()),
    }
    if draw(st.booleans()):
        data["pad_friction"] = draw(st.floats(0.1, 2.0))
    return data


def check_scene(cfg):
    """What ``load_scene_config`` guarantees: every value finite and within its bounds, the
    scene simulated in bounded time, its cameras above the table and seeing the object."""
    from partgrasp_drake.systems import scene_checks as sc
    from partgrasp_drake.systems.scene_config import camera_poses

    cfg.validate("scene")   # again
    for v in (cfg.table.top_z, cfg.object.x, cfg.object.y, cfg.object.yaw_deg,
              *cfg.object.rest_rpy_deg, cfg.wsg.force_limit, cfg.wsg.time_step,
              cfg.plant.time_step, cfg.plant.penetration_allowance, cfg.monitor_period,
              cfg.perception.snapshot_time, cfg.perception.voxel_size, cfg.sequencer.latch_time,
              *cfg.perception.crop_min, *cfg.perception.crop_max):
        assert math.isfinite(v), v
    for period in (cfg.plant.time_step, cfg.wsg.time_step, cfg.monitor_period):
        assert sc.MIN_PERIOD <= period <= 0.05, period
    d = cfg.sequencer.durations
    for v in (cfg.sequencer.latch_time, d.to_safe_height, d.to_pregrasp, d.approach, d.close,
              d.lift, d.hold):
        assert 0 <= v <= sc.MAX_DURATION, v
    end = cfg.sequencer.end_time()
    assert end / cfg.plant.time_step <= sc.MAX_STEPS + 1
    assert end / cfg.monitor_period <= sc.MAX_SAMPLES + 1
    for o in (cfg.object, *cfg.objects):
        assert cfg.perception.crop_min[0] <= o.x <= cfg.perception.crop_max[0]
        assert cfg.perception.crop_min[1] <= o.y <= cfg.perception.crop_max[1]
    for cam, X_WC in zip(cfg.cameras, camera_poses(cfg)):
        assert 0 < cam.width <= sc.MAX_IMAGE_SIDE and 0 < cam.height <= sc.MAX_IMAGE_SIDE
        assert X_WC.translation()[2] > cfg.table.top_z
        to_object = np.array([cfg.object.x, cfg.object.y, cfg.table.top_z]) - X_WC.translation()
        assert to_object @ X_WC.rotation().matrix()[:, 2] > 0  # in front of the camera


@fuzz_settings(0.5)
@given(data=valid_scene())
def test_valid_scene_loads(workdir, data):
    from partgrasp_drake.systems.scene_config import camera_poses

    cfg = _scene_loader()(write(workdir / "scene.yaml", data))
    check_scene(cfg)
    assert cfg.plant.time_step == data["plant"]["time_step"]
    assert cfg.object.rest_rpy_deg == data["object"]["rest_rpy_deg"]
    assert [c.name for c in cfg.cameras] == [c["name"] for c in data["cameras"]]
    assert [c.width for c in cfg.cameras] == [c["width"] for c in data["cameras"]]
    for X_WC, c in zip(camera_poses(cfg), data["cameras"]):
        np.testing.assert_allclose(X_WC.translation(), c["X_PB"]["translation"], atol=1e-12)
    assert set(cfg.depth_noise) == set(data["depth_noise"])
    assert cfg.pad_friction == data.get("pad_friction")


def _set(path, value):
    def edit(d):
        get_at(d, path[:-1])[path[-1]] = value
    return edit


def _raise_table_over(cam: int):
    def edit(d):
        d["table"]["top_z"] = d["cameras"][cam]["X_PB"]["translation"][2] + 0.5
    return edit


def _lower_camera_under_the_table(d):
    d["cameras"][0]["X_PB"]["translation"][2] = d["table"]["top_z"] - 0.3


#: An edit that makes a valid scene (with a camera) impossible, and the field it is named by.
IMPOSSIBLE = {
    "1e9 s hold": (_set(("sequencer", "durations", "hold"), 1e9), "sequencer.durations.hold"),
    "1e9 s latch": (_set(("sequencer", "latch_time"), 1e9), "sequencer.latch_time"),
    "1 ns monitor": (_set(("monitor_period",), 1e-9), "monitor_period"),
    "1 ns plant step": (_set(("plant", "time_step"), 1e-9), "plant.time_step"),
    "1 ns wsg step": (_set(("wsg", "time_step"), 1e-9), "wsg.time_step"),
    "a 1e9 Hz camera": (_set(("cameras", 0, "fps"), 1e9), "cameras[0].fps"),
    "table over the camera": (_raise_table_over(0), "cameras[0].X_PB.translation"),
    "camera under the table": (_lower_camera_under_the_table, "cameras[0].X_PB.translation"),
    "camera looking up": (_set(("cameras", 0, "X_PB", "rotation"), Tagged("!Rpy", deg=[0, 0, 0])),
                          "cameras[0].X_PB.rotation"),
    "179.9 degrees": (_set(("cameras", 0, "focal"), Tagged("!FovDegrees", y=179.9)),
                      "cameras[0].focal.y"),
    "1e9 pixels": (_set(("cameras", 0, "width"), 40000), "cameras[0].width"),
    "object 1e9 m away": (_set(("object", "x"), 1e9), "object.x"),
    "second object off the table": (_set(("objects",), [{"y": -1e9}]), "objects[0].y"),
    "workspace under the table": (_set(("perception", "crop_max"), [0.3, 0.3, -5.0]),
                                  "perception.crop_min/crop_max"),
}


@fuzz_settings(0.5)
@given(data=valid_scene(min_cameras=1), case=st.sampled_from(sorted(IMPOSSIBLE)))
def test_impossible_scenes_are_named(workdir, data, case):
    edit, field = IMPOSSIBLE[case]
    edit(data)
    path = write(workdir / "scene.yaml", data)
    assert load_or_error(_scene_loader(), path, ConfigError) is None, case
    with pytest.raises(ConfigError) as e:
        _scene_loader()(path)
    assert str(e.value).startswith(f"{path}: scene.{field}: "), (case, str(e.value))


@fuzz_settings(0.5)
@given(data=valid_scene().flatmap(yaml_mutated))
@example(data={"object": {"x": math.nan}})
@example(data={"table": {"top_z": math.inf}})
@example(data={"depth_noise": {"a\nb": {"sigma": 0.0}}})
def test_mutated_scene(workdir, data):
    cfg = load_or_error(_scene_loader(), write(workdir / "scene.yaml", data), ConfigError)
    if cfg is not None:
        check_scene(cfg)


@fuzz_settings(0.5)
@given(content=mutated_text(SCENE_EXAMPLE.read_text()))
@example(content=SCENE_EXAMPLE.read_bytes() + b"\xff\xfe")
@example(content=f"table: {{top_z: {lol()}}}\n".encode())
@example(content=f"object: {{rest_rpy_deg: {lol()}}}\n".encode())
@example(content=b"objects: &x [*x]\n")
def test_garbled_scene(workdir, content):
    cfg = load_or_error(_scene_loader(), write(workdir / "scene.yaml", content), ConfigError)
    if cfg is not None:
        check_scene(cfg)


# --- dictionary .npz ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def tiny_dict(tmp_path_factory):
    """The PoC dictionary (learned once per module) as saved arrays, and its file bytes."""
    from partgrasp_drake.learn.learning import PartDictionaryLearner

    d = PartDictionaryLearner(random_state=0).fit(POC_DEMOS).dictionary_
    path = d.save(tmp_path_factory.mktemp("dict") / "poc.npz")
    with np.load(path, allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files}
    return _Quiet((d, arrays, path.read_bytes()))


class _Quiet(tuple):
    """A tuple with a short repr (hypothesis prints the fixtures of a failing example)."""

    def __repr__(self):
        return "<tiny PoC dictionary>"


def check_dictionary(d: PartDictionary):
    n = len(d.candidates)
    assert len(d.prototypes) >= 1
    for i, p in enumerate(d.prototypes):
        assert p.index == i
        assert isinstance(p.points, np.ndarray) and p.points.ndim == 2 and p.points.shape[1] == 3
        assert p.points.dtype.kind == "f" and np.all(np.isfinite(p.points))
        assert p.normals.shape == p.points.shape and np.all(np.isfinite(p.normals))
        assert 0 < p.width <= MAX_OPENING and p.grasp_type in GRASP_TYPES
        assert 0 <= p.candidate_index < n and 0 <= p.source_grasp < len(d.grasps)
        assert p.points is d.candidates[p.candidate_index].points
    for c in d.candidates:
        assert 0 <= c.grasp_index < len(d.grasps)
        g = d.grasps[c.grasp_index]
        assert c.object == g.object and c.grasp_type == g.grasp_type and c.width == g.width
        assert c.points.ndim == 2 and c.points.shape[1] == 3 and np.all(np.isfinite(c.points))
        if c.point_indices is not None:
            np.testing.assert_array_equal(c.points, g.whole_object[c.point_indices])
    for g in d.grasps:
        assert 0 < g.width <= MAX_OPENING and g.grasp_type in GRASP_TYPES
        assert g.whole_object.ndim == 2 and g.whole_object.shape[1] == 3
        assert np.all(np.isfinite(g.whole_object))
        assert g.whole_object_normals.shape == g.whole_object.shape
    labels = np.asarray(d.labels)
    assert labels.shape == (n,) and (n == 0 or 0 <= labels.min() <= labels.max() < len(d))
    assert d.embedding.ndim == 2 and len(d.embedding) == n and np.all(np.isfinite(d.embedding))
    if d.distance_matrix is not None:
        assert d.distance_matrix.shape == (n, n) and np.all(np.isfinite(d.distance_matrix))
        assert np.all(d.distance_matrix >= 0)
    assert isinstance(d.params, dict)


def npz_bytes(arrays: dict, stored: bool = False) -> bytes:
    """An .npz of ``arrays`` (deflated, as ``save`` writes, or stored uncompressed)."""
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_STORED if stored else zipfile.ZIP_DEFLATED) as zf:
        for name, a in arrays.items():
            member = io.BytesIO()
            np.lib.format.write_array(member, np.asanyarray(a), allow_pickle=False)
            zf.writestr(f"{name}.npy", member.getvalue())
    return buf.getvalue()


def meta_of(arrays):
    return json.loads(str(arrays["metadata"]))


def with_meta(arrays, meta):
    return {**arrays, "metadata": np.array(json.dumps(meta))}


def test_the_tiny_dictionary_round_trips(workdir, tiny_dict):
    d, arrays, _ = tiny_dict
    loaded = PartDictionary.load(write(workdir / "d.npz", npz_bytes(arrays)))
    check_dictionary(loaded)
    assert len(loaded) == len(d) and len(loaded.candidates) == len(d.candidates)
    for a, b in zip(loaded.prototypes, d.prototypes):
        np.testing.assert_array_equal(a.points, b.points)
        assert (a.width, a.roi, a.grasp_type) == (b.width, b.roi, b.grasp_type)


@fuzz_settings()
@given(data=st.data())
def test_valid_dictionary_variants_load(workdir, tiny_dict, data):
    """Metadata values varied within their valid ranges load, and read back as written."""
    _, arrays, _ = tiny_dict
    meta = meta_of(arrays)
    meta["params"] = data.draw(st.dictionaries(st.text(max_size=6), junk.filter(
        lambda v: "NaN" not in json.dumps(v) and "Infinity" not in json.dumps(v)), max_size=4))
    for g in meta["grasps"]:
        g["width"] = data.draw(st.floats(1e-4, MAX_OPENING))
    for c in meta["candidates"]:
        c["roi"]["center"] = data.draw(st.lists(st.floats(-1, 1), min_size=3, max_size=3))
    for p in meta["prototypes"]:
        p["cluster_size"] = data.draw(st.integers(0, len(meta["candidates"])))
    compact = data.draw(st.booleans())
    out = with_meta(arrays, meta)
    if compact:
        out.pop("distance_matrix")
    d = PartDictionary.load(write(workdir / "d.npz",
                                  npz_bytes(out, stored=data.draw(st.booleans()))))
    check_dictionary(d)
    assert json.dumps(d.params) == json.dumps(meta["params"])
    assert [g.width for g in d.grasps] == [g["width"] for g in meta["grasps"]]
    assert [list(c.roi.center) for c in d.candidates] == [c["roi"]["center"]
                                                          for c in meta["candidates"]]
    assert [p.cluster_size for p in d] == [p["cluster_size"] for p in meta["prototypes"]]
    assert (d.distance_matrix is None) == compact


def check_dict_file(path: Path):
    d = load_or_error(PartDictionary.load, path, DictionaryFileError)
    if d is not None:
        check_dictionary(d)


@fuzz_settings()
@given(data=st.data())
def test_dictionary_bytes_mutated(workdir, tiny_dict, data):
    """Truncated at a random offset, or random bytes flipped, of the deflated file as saved
    or of an uncompressed one (where a flipped byte lands in an array header or data)."""
    _, arrays, saved = tiny_dict
    content = bytearray(saved if data.draw(st.booleans()) else npz_bytes(arrays, stored=True))
    if data.draw(st.booleans()):
        content = content[:data.draw(st.integers(0, len(content) - 1))]
    else:
        for _ in range(data.draw(st.integers(1, 8))):
            i = data.draw(st.integers(0, len(content) - 1))
            content[i] ^= data.draw(st.integers(1, 255))
    check_dict_file(write(workdir / "d.npz", bytes(content)))


@pytest.mark.parametrize("old, new", [
    (b"{'descr'", b"{\n'descr'"), (b"'shape': (", b"'shape': (("),
    (b"'fortran_order'", b"'fortran_order"), (b"'shape': (", b"'shape': (99999999999999999999, ")])
def test_dictionary_corrupt_array_header(workdir, tiny_dict, old, new):
    """Regression: a corrupt .npy header inside the file raised SyntaxError or
    tokenize.TokenError from numpy's header parser."""
    _, arrays, _ = tiny_dict
    content = npz_bytes(arrays, stored=True)
    assert old in content
    i = content.index(old)
    header_end = content.index(b"\n", i)
    # Same length, so that the zip directory still points at the right places.
    head = (content[i:header_end].replace(old, new, 1))[:header_end - i].ljust(header_end - i)
    path = write(workdir / "d.npz", content[:i] + head + content[header_end:])
    with pytest.raises(DictionaryFileError, match="not a readable"):
        PartDictionary.load(path)


ARRAY_MUTATIONS = ["drop", "ravel", "transpose", "add_axis", "slice", "empty", "retype",
                   "nonfinite", "scalar", "random", "rename", "flip_value"]


@st.composite
def mutated_arrays(draw, arrays):
    out = dict(arrays)
    for _ in range(draw(st.integers(1, 2))):
        name = draw(st.sampled_from(sorted(out)))
        a = np.asarray(out[name])
        kind = draw(st.sampled_from(ARRAY_MUTATIONS))
        if kind == "drop":
            del out[name]
            continue
        if kind == "rename":
            out[name + draw(st.sampled_from(["_", ".npy", "x"]))] = out.pop(name)
            continue
        if kind == "ravel":
            a = a.ravel()
        elif kind == "transpose":
            a = a.T
        elif kind == "add_axis":
            a = a[None]
        elif kind == "slice" and a.ndim:
            a = a[:draw(st.integers(0, max(0, len(a) - 1)))]
        elif kind == "empty":
            a = np.zeros((0,) + a.shape[1:], a.dtype)
        elif kind == "retype":
            dtype = draw(st.sampled_from(["int8", "uint32", "uint64", "int64", "float16", "float64",
                                          "bool", "complex64", "U3", "S4"]))
            try:
                a = a.astype(dtype)
            except (ValueError, TypeError, OverflowError):
                a = np.zeros(a.shape, dtype)
        elif kind == "nonfinite" and a.size and a.dtype.kind == "f":
            a = a.copy()
            a.flat[draw(st.integers(0, a.size - 1))] = draw(st.sampled_from([np.nan, np.inf,
                                                                             -np.inf]))
        elif kind == "scalar":
            a = np.array(draw(st.one_of(st.integers(-5, 5), st.floats(), st.text(max_size=5))))
        elif kind == "random":
            shape = tuple(draw(st.lists(st.integers(0, 4), max_size=3)))
            a = np.asarray(draw(st.lists(st.integers(-3, 30), min_size=int(np.prod(shape)),
                                         max_size=int(np.prod(shape))))).reshape(shape)
        elif kind == "flip_value" and a.size and a.dtype.kind in "iuf":
            a = a.copy()
            a.flat[draw(st.integers(0, a.size - 1))] = draw(st.sampled_from(
                [-1, 0, 1, 7, 10 ** 6, -(10 ** 6)]))
        out[name] = a
    return out


@fuzz_settings()
@given(data=st.data())
def test_dictionary_arrays_mutated(workdir, tiny_dict, data):
    _, arrays, _ = tiny_dict
    out = data.draw(mutated_arrays(arrays))
    check_dict_file(write(workdir / "d.npz", npz_bytes(out)))


@fuzz_settings()
@given(data=st.data())
def test_dictionary_metadata_mutated(workdir, tiny_dict, data):
    """Metadata values replaced by random JSON (huge ints, NaN, nested junk), keys dropped or
    added; or the metadata string itself garbled."""
    _, arrays, _ = tiny_dict
    if data.draw(st.integers(0, 5)) == 0:
        text = str(arrays["metadata"])
        meta_arr = np.array(data.draw(st.one_of(
            st.just(text[:data.draw(st.integers(0, len(text)))]),
            st.just("[" * 100000 + "]" * 100000), st.just('{"a": ' * 5000),
            st.just(text.replace("0.09", "1" * 5000, 1)),
            st.just(text.replace("0.09", "1" + "0" * 400, 1)))))
        out = {**arrays, "metadata": meta_arr}
    else:
        meta = data.draw(mutated(meta_of(arrays)))
        out = with_meta(arrays, meta)
    check_dict_file(write(workdir / "d.npz", npz_bytes(out)))


@pytest.mark.parametrize("where", ["width", "X_OG", "center", "grasp_index"])
def test_dictionary_huge_numbers_in_metadata(workdir, tiny_dict, where):
    """Regression: an integer too large for a float in the metadata raised OverflowError."""
    _, arrays, _ = tiny_dict
    meta = meta_of(arrays)
    huge = 10 ** 400
    if where == "width":
        meta["grasps"][0]["width"] = huge
    elif where == "X_OG":
        meta["grasps"][0]["X_OG"][0][0] = huge
    elif where == "center":
        meta["candidates"][0]["roi"]["center"][0] = huge
    else:
        meta["candidates"][0]["grasp_index"] = huge
    path = write(workdir / "d.npz", npz_bytes(with_meta(arrays, meta)))
    with pytest.raises(DictionaryFileError, match="metadata"):
        PartDictionary.load(path)


@pytest.mark.parametrize("text", ["[" * 100000 + "]" * 100000, '{"format": ' + "[" * 100000])
def test_dictionary_metadata_nested_too_deeply(workdir, tiny_dict, text):
    """Regression: deeply nested metadata JSON raised RecursionError."""
    _, arrays, _ = tiny_dict
    path = write(workdir / "d.npz", npz_bytes({**arrays, "metadata": np.array(text)}))
    with pytest.raises(DictionaryFileError, match="metadata: not valid JSON"):
        PartDictionary.load(path)


def test_dictionary_unsigned_offsets_that_decrease(workdir, tiny_dict):
    """Regression: decreasing offsets in an unsigned array passed the partition check
    (``np.diff`` wraps around) and gave overlapping or empty clouds."""
    _, arrays, _ = tiny_dict
    for name in ("object_offsets", "candidate_offsets"):
        off = arrays[name].astype(np.uint64)
        off[1], off[2] = off[2], off[1]
        path = write(workdir / "d.npz", npz_bytes({**arrays, name: off}))
        with pytest.raises(DictionaryFileError, match=name):
            PartDictionary.load(path)


# --- results JSONL -----------------------------------------------------------------------------

RUN = {"seed": 0, "planner": "part"}
def _json_containers(kids):
    return st.one_of(st.lists(kids, max_size=3),
                     st.dictionaries(st.text(max_size=5), kids, max_size=3))


json_values = st.recursive(
    st.one_of(st.none(), st.booleans(), st.integers(-10 ** 6, 10 ** 6), finite,
              st.text(max_size=8)), _json_containers, max_leaves=8)
records = st.dictionaries(st.text(max_size=6).filter(lambda k: k != "run"), json_values,
                          max_size=4).map(lambda r: {**r, "run": RUN})

# Segments of a results file: (kind, line bytes). Kinds: "record" (a complete JSON object),
# "blank", "bad" (never valid JSON: a torn record, garbage, non-UTF-8), "non_object" (valid
# JSON that is not an object) and "unparseable" (valid JSON Python cannot read: too deep,
# too many digits).
segment = st.one_of(
    records.map(lambda r: ("record", r)),
    st.sampled_from([b"", b"  ", b"\t", b"\r"]).map(lambda b: ("blank", b)),
    records.flatmap(lambda r: st.integers(1, len(json.dumps(r)) - 1).map(
        lambda n: ("bad", json.dumps(r).encode()[:n]))),
    st.sampled_from([b"{garbage", b"{\xff\xfe}", b"\xc3(", b"nul\x00l", b"{'a': 1}"]).map(
        lambda b: ("bad", b)),
    json_values.filter(lambda v: not isinstance(v, dict)).map(
        lambda v: ("non_object", json.dumps(v).encode())),
    st.sampled_from([b'{"a": ' + b"[" * 100000 + b"]" * 100000 + b"}",
                     b'{"a": ' + b"1" * 5000 + b"}"]).map(lambda b: ("unparseable", b)),
)


def results_bytes(segments, final_newline):
    lines = [json.dumps(v).encode() if k == "record" else v for k, v in segments]
    return b"\n".join(lines) + (b"\n" if final_newline and lines else b"")


def expected_records(segments, final_newline):
    """The records ``read_records`` must return, or ("error", line number), or
    ("error or drop", ...) where both are right (an unreadable last line)."""
    out = []
    for i, (kind, v) in enumerate(segments):
        last = i == len(segments) - 1 and not final_newline
        if kind == "record":
            out.append(v)
        elif kind in ("bad", "unparseable") and last:
            pass  # a torn last line: dropped
        elif kind in ("bad", "unparseable", "non_object"):
            return ("error", i + 1)
    return out


@fuzz_settings()
@given(segments=st.lists(segment, max_size=6), final_newline=st.booleans())
@example(segments=[("unparseable", b'{"a": ' + b"1" * 5000 + b"}"), ("record", {"run": RUN})],
         final_newline=True)
@example(segments=[("unparseable", b'{"a": ' + b"[" * 100000 + b"]" * 100000 + b"}")],
         final_newline=True)
@example(segments=[("record", {"run": RUN}), ("record", {"t": 1, "run": RUN})],
         final_newline=False)
def test_results_lines(workdir, segments, final_newline):
    path = write(workdir / "r.jsonl", results_bytes(segments, final_newline))
    want = expected_records(segments, final_newline)
    got = load_or_error(read_records, path, ConfigError)
    if isinstance(want, tuple):
        assert got is None, f"loaded {got!r}; expected an error at line {want[1]}"
        with pytest.raises(ConfigError) as e:
            read_records(path)
        assert str(e.value).startswith(f"{path}:{want[1]}:")
        return
    assert got == want
    # Resuming the same run keeps exactly those records and leaves the file ending on a
    # complete record (or empty), which reads back the same.
    f = load_or_error(lambda p: ResultsFile(p, RUN, resume=True), path, ConfigError)
    assert f is not None and f.records == want
    with f:
        f.append({"trial": "new"})
    assert read_records(path) == want + [{"trial": "new", "run": RUN}]


@fuzz_settings()
@given(content=st.binary(max_size=300))
def test_results_random_bytes(workdir, content):
    path = write(workdir / "r.jsonl", content)
    got = load_or_error(read_records, path, ConfigError)
    assert got is None or all(isinstance(r, dict) for r in got)
    if got is not None:
        load_or_error(lambda p: ResultsFile(p, RUN, resume=True), path, ConfigError)
