"""Cluttered tables: which objects, where, and how they come to rest.

Two layouts (after Breyer et al., VGN, and Jiang et al., GIGA), all in a
30 x 30 cm area centred on the table:

- ``packed``: the objects stand upright at their rest orientation (yaw
  uniform), side by side: each is placed 5-30 mm (footprint boxes) from one
  already placed and overlaps none;
- ``pile``: the objects are dropped one after another, in uniformly random
  orientations, their lowest point 20-30 cm above the table, over the area,
  each left to settle before the next, into a box that bounds the area (as
  VGN does: nothing in Drake stops a dropped bottle from rolling off the
  table); the box is then taken away and the pile settles once more.

A scene whose objects do not come to rest within ``settle_time`` (2 s of
simulation) after a drop, or whose objects leave the table, is drawn again
with the next draw's seed; ``ClutterScene.redraws`` counts them. Everything
is a function of the scene seed.

``check_objects`` refuses, before any scene, an object that no draw could place
(wider than the area in the orientation its layout gives it, from its model's
exact extent) or that Drake cannot simulate (no positive mass, an inertia that is
not positive-definite). Each object's model and surface sample are loaded once
per process (``object_model``) and reused by every draw.
"""

from __future__ import annotations

import math
import zlib
from dataclasses import dataclass, field

import numpy as np

from ..errors import ConfigError, PartGraspError
from ..world.transforms import make_pose, rotation_angle

LAYOUTS = ("packed", "pile")
AREA_HALF = 0.15            # the 30 x 30 cm area, metres either side of the centre
GAP_RANGE = (0.005, 0.030)  # packed: gap to the nearest neighbour
DROP_RANGE = (0.20, 0.30)   # pile: lowest point above the table top
#: At rest: every object moved less than this (metres, degrees) over each of two checks
#: (0.1 s) in a row. Displacement, not speed: point contact on meshes jitters at ~1 cm/s
#: while the pose stays put.
REST_MOVE, REST_TURN = 0.0015, 2.0
PARK = np.array([10.0, 0.0, -2.0])  # where removed objects go (far from table and cameras)


def scene_seed(seed: int, layout: str, scene: int, draw: int = 0) -> int:
    """The seed of one draw of one scene: a function of the run seed, layout, scene, draw."""
    return zlib.crc32(f"{int(seed)}/clutter/{layout}/{int(scene)}/{int(draw)}".encode())


@dataclass
class ClutterScene:
    """One drawn scene: the objects (``EvalObject``s) and their settled poses ``X_WO``."""

    objects: list
    X_WO: list
    redraws: int = 0
    seed: int = 0
    notes: list = field(default_factory=list)   # why each redraw happened


def _walls_sdf(height: float = 0.15, thickness: float = 0.01, mass: float = 20.0) -> str:
    """A free, heavy open box (four walls) whose inside is the 30 x 30 cm area."""
    a, t, h = AREA_HALF, thickness, height
    walls = [(a + t / 2, 0, 2 * a + 2 * t, t), (-a - t / 2, 0, 2 * a + 2 * t, t),
             (0, a + t / 2, t, 2 * a), (0, -a - t / 2, t, 2 * a)]
    geometry = "".join(
        f'<collision name="w{i}"><pose>{x} {y} {h / 2} 0 0 0</pose><geometry><box><size>'
        f'{sy if sx == t else sx} {sx if sx == t else sy} {h}</size></box></geometry>'
        f'</collision><visual name="v{i}"><pose>{x} {y} {h / 2} 0 0 0</pose><geometry><box>'
        f'<size>{sy if sx == t else sx} {sx if sx == t else sy} {h}</size></box></geometry>'
        f'</visual>' for i, (x, y, sy, sx) in enumerate(walls))
    i = mass * a * a / 3
    return (f'<?xml version="1.0"?><sdf version="1.9"><model name="pile_box"><link name="box">'
            f'<inertial><mass>{mass}</mass><inertia><ixx>{i}</ixx><iyy>{i}</iyy><izz>{2 * i}'
            f'</izz><ixy>0</ixy><ixz>0</ixz><iyz>0</iyz></inertia></inertial>{geometry}'
            f'</link></model></sdf>')


def parked_pose(k: int) -> np.ndarray:
    """Where removed object ``k`` is put: far away, apart from the others (it falls freely)."""
    return make_pose(PARK + np.array([2.0 * k, 0.0, 0.0]))


#: Loaded object models by (file, mtime, size): a run's draws sample each surface once.
_MODELS: dict = {}
#: ``check_objects`` verdicts by (file, mtime, size, layout, rest orientation); what
#: ``_mass_problem`` says of a file.
_CHECKED: dict = {}
_MASSES: dict = {}
_CACHE_SIZE = 256


def _file_key(path) -> tuple:
    from pathlib import Path

    p = Path(path)
    try:
        st = p.stat()
        return str(p.resolve()), st.st_mtime_ns, st.st_size
    except OSError:
        return str(p), None, None


def _bounded_put(cache: dict, key, value):
    if len(cache) >= _CACHE_SIZE:
        cache.clear()
    cache[key] = value
    return value


def object_model(path):
    """The ``ObjectModel`` of a model file, loaded once per process (its surface sample is
    cached on it, so every draw of a run reuses it); reloaded when the file changes."""
    from ..world.objects import load_object

    key = _file_key(path)
    if key not in _MODELS:
        _bounded_put(_MODELS, key, load_object(path))
    return _MODELS[key]


def supports(model, U) -> np.ndarray:
    """(n,) max over the model's collision geometry of u . p_OQ, for each row u of ``U``
    (unit vectors in O): exact, shape by shape (the support functions behind
    ``Shape.lowest_point_z``; a sampled surface lies inside them). No sampling: a 2 m
    model is measured as fast as a cup."""
    U = np.atleast_2d(np.asarray(U, float))
    out = np.full(len(U), -np.inf)
    for shape in model.shapes:
        R, c, p, k = shape.X_OS[:3, :3], shape.X_OS[:3, 3], shape.params, shape.kind
        V = U @ R  # each u in the shape's frame S
        if k == "box":
            r = np.abs(V) @ (np.asarray(p["size"], float) / 2)
        elif k in ("cylinder", "capsule"):
            z = np.abs(V[:, 2])
            r = p["length"] / 2 * z + p["radius"] * (
                1.0 if k == "capsule" else np.sqrt(np.clip(1.0 - z * z, 0.0, None)))
        elif k == "sphere":
            r = np.full(len(U), float(p["radius"]))
        elif k == "ellipsoid":
            r = np.linalg.norm(V * np.array([p["a"], p["b"], p["c"]], float), axis=1)
        elif k in ("mesh", "convex"):
            verts = np.asarray(p["vertices"], float)
            step = max(1, 4_000_000 // max(1, len(verts)))  # at most 4 M products at once
            r = np.concatenate([(verts @ V[i:i + step].T).max(axis=0)
                                for i in range(0, len(V), step)])
        else:
            raise AssertionError(k)
        out = np.maximum(out, U @ c + r)
    return out


def extent(model, R_WO=np.eye(3)) -> np.ndarray:
    """(3,) the exact size along x, y, z of W of the model's geometry rotated by ``R_WO``."""
    U = np.asarray(R_WO, float)  # row i: W's axis i in O
    return supports(model, U) + supports(model, -U)


#: Directions (yaws) at which ``check_objects`` measures a footprint: 0.5 degree apart.
_N_YAWS = 360


def _narrowest(model, R) -> tuple[float, float, float]:
    """For the model rotated by ``R`` then yawed: the side of the smallest axis-aligned
    square that holds its footprint at any yaw (over ``_N_YAWS`` yaws), and its footprint's
    x and y sizes at yaw 0. The footprint's x size at yaw psi is the width along -psi, its
    y size the width along 90 degrees - psi; widths repeat every 180 degrees."""
    theta = np.arange(_N_YAWS) * (math.pi / _N_YAWS)
    d_W = np.column_stack([np.cos(theta), np.sin(theta), np.zeros(_N_YAWS)])
    U = d_W @ np.asarray(R, float)  # each direction in O (R^T d as rows)
    width = supports(model, U) + supports(model, -U)
    other = np.roll(width, -(_N_YAWS // 2))  # the width 90 degrees on
    return float(np.maximum(width, other).min()), float(width[0]), float(other[0])


def _declared_mass_problem(path) -> str | None:
    """A link whose SDFormat ``<inertial><mass>`` (URDF ``<mass value=...>``) is not a
    positive number, or None. Drake either cannot simulate such a body (mass and inertia
    zero: its mass matrix is singular) or silently gives it another inertia (mass zero, an
    inertia: it warns and uses 1 kg), so the file is refused whichever it is."""
    import xml.etree.ElementTree as ET

    try:
        root = ET.parse(str(path)).getroot()
    except (ET.ParseError, OSError):
        return None  # Drake's parse says what is wrong
    for link in root.iter("link"):
        mass = link.find("inertial/mass")
        if mass is None:
            continue
        text = mass.get("value") if mass.get("value") is not None else (mass.text or "")
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not (math.isfinite(value) and value > 0):
            return (f"link {link.get('name')!r} has mass {text.strip()!r} in its <inertial>: "
                    "expected a positive mass (kg)")
    return None


def _mass_problem(path) -> str | None:
    """What makes a model impossible to simulate as a free object (Drake's mass matrix must
    be positive-definite, and the file's masses must be Drake's), or None."""
    import logging

    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    from ..world.models import add_package

    declared = _declared_mass_problem(path)
    if declared is not None:
        return declared
    plant = MultibodyPlant(0.0)
    parser = Parser(plant)
    add_package(parser)
    parser.SetAutoRenaming(True)
    drake_log = logging.getLogger("drake")
    level = drake_log.level
    drake_log.setLevel(logging.ERROR)  # load_object's parse shows the model's warnings once
    try:
        instances = parser.AddModels(str(path))
        plant.Finalize()
    except (RuntimeError, ValueError, SystemExit) as e:
        return f"Drake could not load the model: {e}"
    finally:
        drake_log.setLevel(level)
    context = plant.CreateDefaultContext()
    bodies = [b for inst in instances for b in plant.GetBodyIndices(inst)]
    M = plant.CalcSpatialInertia(context, plant.get_body(bodies[0]).body_frame(), bodies)
    mass = float(M.get_mass())
    if not (math.isfinite(mass) and mass > 0):
        return f"its mass is {mass:g} kg: expected a positive mass"
    I = M.Shift(M.get_com()).CalcRotationalInertia().CopyToFullMatrix3()
    moments = np.linalg.eigvalsh(I) if np.all(np.isfinite(I)) else np.array([np.nan])
    if not np.all(moments > 0):
        return (f"its rotational inertia (<inertial><inertia>) has principal moments "
                f"{np.array2string(moments, precision=3)} kg m^2: expected all positive")
    return None


def check_objects(objects, layout: str, source=None) -> None:
    """Refuses (``ConfigError`` naming ``source``, the objects file, the object and why) an
    object that the
    layout can never place in the area or that Drake cannot simulate; see the module doc.

    ``packed`` stands an object at its rest orientation: some yaw must fit its footprint in
    the 30 x 30 cm area. ``pile`` drops it into a box around the area, where it comes to
    rest lying: its footprint on its broadest side (the smallest of its extents along O's
    axes vertical) must fit at some yaw. Verdicts are cached per model file."""
    side = 2 * AREA_HALF
    for i, o in enumerate(objects):
        where = f"{source + ': ' if source else ''}objects[{i}] ({o.name!r})"
        R_rest = make_pose(rpy=np.radians(o.rest_rpy_deg))[:3, :3]
        key = (_file_key(o.model), layout, tuple(np.round(R_rest, 12).ravel()))
        if key not in _CHECKED:
            _bounded_put(_CHECKED, key, _object_problem(o, layout, R_rest, side))
        problem = _CHECKED[key]
        if problem is not None:
            raise ConfigError(f"{where}: {problem}")


def _object_problem(o, layout: str, R_rest, side: float) -> str | None:
    """Why ``check_objects`` refuses object ``o`` (text after its name), or None."""
    key = _file_key(o.model)
    if key not in _MASSES:
        _bounded_put(_MASSES, key, _mass_problem(o.model))
    if _MASSES[key] is not None:
        return f"model {o.model}: {_MASSES[key]}"
    try:
        model = object_model(o.model)
    except PartGraspError as e:
        return str(e)
    size = extent(model)
    if layout == "packed":
        R, how = R_rest, "standing at its rest orientation"
    else:  # lying on its broadest side: its thinnest axis of O vertical
        k = int(np.argmin(size))
        R = np.eye(3)[[(k + 1) % 3, (k + 2) % 3, k]]  # rows: O's axis k becomes W's z
        how = "lying on its broadest side"
    best, sx, sy = _narrowest(model, R)
    if best > side + 1e-9:
        return (f"model {o.model}: {how} it is {sx:.3f} x {sy:.3f} m across (its extent "
                f"{size[0]:.3f} x {size[1]:.3f} x {size[2]:.3f} m) and at no yaw does it fit "
                f"the {layout} layout's {side:.2f} x {side:.2f} m area (the smallest square "
                f"that holds it is {best:.3f} m)")
    return None


def _footprint(model, R_WO) -> tuple[np.ndarray, np.ndarray, float]:
    """(min xy, max xy) of the object's surface rotated by R_WO (about its origin), and
    the height of O above its lowest point."""
    p, _ = model.sample_surface()
    q = p @ R_WO.T
    return q[:, :2].min(axis=0), q[:, :2].max(axis=0), float(-q[:, 2].min())


def _box_gap(a, b) -> float:
    """Distance between two axis-aligned boxes (lo, hi) in the plane (0 when they overlap)."""
    d = np.maximum(0.0, np.maximum(a[0] - b[1], b[0] - a[1]))
    return float(np.hypot(*d))


def packed_poses(models, rng, table_z: float = 0.0, tries: int = 300):
    """``X_WO``s of the packed layout (each object's ``rest_R``: model, R_rest pairs), or None
    when they do not fit."""
    boxes, out = [], []
    for model, R_rest in models:
        for _ in range(tries):
            yaw = rng.uniform(0.0, 2 * math.pi)
            R = make_pose(rpy=(0.0, 0.0, yaw))[:3, :3] @ R_rest
            lo, hi, h = _footprint(model, R)
            span = AREA_HALF - (hi - lo) / 2
            if np.any(span < 0):
                continue  # wider than the area at this yaw
            c = rng.uniform(-span, span)  # the footprint's centre
            box = (c - (hi - lo) / 2, c + (hi - lo) / 2)
            gaps = [_box_gap(box, b) for b in boxes]
            if gaps and (min(gaps) < GAP_RANGE[0] or min(gaps) > GAP_RANGE[1]):
                continue
            boxes.append(box)
            out.append(make_pose([*(c - (lo + hi) / 2), table_z + h], R=R))
            break
        else:
            return None
    return out


def random_rotation(rng) -> np.ndarray:
    """A uniformly random rotation matrix (from a uniform unit quaternion)."""
    q = rng.normal(size=4)
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def drop_pose(model, rng, table_z: float = 0.0) -> np.ndarray:
    """A pile drop: random orientation, over the area, lowest point 20-30 cm up."""
    R = random_rotation(rng)
    lo, hi, h = _footprint(model, R)
    c = rng.uniform(-AREA_HALF * 0.6, AREA_HALF * 0.6, 2)
    return make_pose([*(c - (lo + hi) / 2), table_z + h + rng.uniform(*DROP_RANGE)], R=R)


class Settler:
    """The table and a scene's objects in a plant of their own (no gripper, no camera):
    lets objects fall and come to rest. Built once per scene's set of objects."""

    def __init__(self, objects, plant_config, table_model: str, table_z: float = 0.0,
                 walls: bool = False):
        from pydrake.multibody.parsing import Parser
        from pydrake.multibody.plant import AddMultibodyPlant
        from pydrake.systems.analysis import Simulator
        from pydrake.systems.framework import DiagramBuilder

        from ..world.models import add_package, add_static_model

        builder = DiagramBuilder()
        plant, _ = AddMultibodyPlant(plant_config, builder)
        parser = Parser(plant)
        add_package(parser)
        parser.SetAutoRenaming(True)
        X_WT = np.eye(4)
        X_WT[2, 3] = table_z
        add_static_model(parser, table_model, X_WT, "table")
        self.bodies = []
        for o in objects:
            (inst,) = parser.AddModels(str(o.model))
            self.bodies.append(plant.get_body(plant.GetBodyIndices(inst)[0]))
        self.walls = None
        if walls:
            (inst,) = parser.AddModelsFromString(_walls_sdf(), "sdf")
            self.walls = plant.get_body(plant.GetBodyIndices(inst)[0])
        plant.Finalize()
        self.plant, self.table_z = plant, table_z
        self.simulator = Simulator(builder.Build())
        self._defaults = self.simulator.get_context().Clone()

    def settle(self, X_WO, active, max_time: float = 2.0, check: float = 0.1,
               walls: bool = False):
        """Simulates from poses ``X_WO`` (at rest) until the ``active`` objects rest;
        returns (poses, settled, seconds). Inactive objects are parked; the box's walls
        stand around the area when ``walls``, else they are parked too."""
        from pydrake.math import RigidTransform

        context = self.simulator.get_mutable_context()
        context.SetTimeStateAndParametersFrom(self._defaults)
        pc = self.plant.GetMyMutableContextFromRoot(context)
        for k, (body, X) in enumerate(zip(self.bodies, X_WO)):
            self.plant.SetFreeBodyPose(pc, body, RigidTransform(
                np.asarray(X if active[k] else parked_pose(k), float)))
        if self.walls is not None:
            X_walls = make_pose([0, 0, self.table_z + 1e-4]) if walls else parked_pose(-5)
            self.plant.SetFreeBodyPose(pc, self.walls, RigidTransform(X_walls))
        self.simulator.Initialize()
        calm, t, before = 0, 0.0, self.poses(pc)
        while t < max_time - 1e-9:
            t += check
            self.simulator.AdvanceTo(t)
            now = self.poses(pc)
            still = all(np.linalg.norm(a[:3, 3] - b[:3, 3]) < REST_MOVE
                        and math.degrees(rotation_angle(a[:3, :3], b[:3, :3])) < REST_TURN
                        for k, (a, b) in enumerate(zip(now, before)) if active[k])
            calm, before = (calm + 1 if still else 0), now
            if calm >= 2:
                break
        return before, calm >= 2, t

    def poses(self, pc) -> list:
        return [self.plant.EvalBodyPoseInWorld(pc, b).GetAsMatrix4() for b in self.bodies]


def on_table(X_WO, table_z: float = 0.0, half_size: float = 0.5) -> bool:
    """Whether an object's origin is above the table's top (not fallen off it)."""
    p = np.asarray(X_WO)[:3, 3]
    return bool(p[2] > table_z - 0.01 and abs(p[0]) < half_size and abs(p[1]) < half_size)


def draw_scene(objects, layout: str, k: int, seed: int, scene: int, plant_config=None,
               table_model: str | None = None, table_z: float = 0.0,
               max_draws: int = 100) -> tuple[ClutterScene, "Settler"]:
    """Draws scene ``scene`` of ``k`` objects from ``objects`` (``EvalObject``s) in
    ``layout``, settled (see the module doc); returns it and its ``Settler``.

    ``max_draws``: piles of rolling objects settle rarely (Drake's contact has no rolling
    resistance): with 20, pile scene 42 of seed 0 found none and stopped the run; the
    draws kept are the same whatever the cap, only a scene that needed more is new."""
    from ..world.models import TABLE_URI
    from ..systems.scene_config import default_plant_config

    if layout not in LAYOUTS:
        raise ConfigError(f"--layout: expected one of {list(LAYOUTS)}, got {layout!r}")
    if not 1 <= k <= len(objects):
        raise ConfigError(f"--objects-per-scene: expected 1..{len(objects)} (the objects "
                          f"file's count), got {k}")
    check_objects(objects, layout)
    plant_config = plant_config or default_plant_config()
    notes, drawn = [], []
    for draw in range(max_draws):
        s = scene_seed(seed, layout, scene, draw)
        rng = np.random.default_rng(s)
        chosen = [objects[i] for i in rng.choice(len(objects), size=k, replace=False)]
        drawn.append({o.name for o in chosen})
        models = [(object_model(o.model), make_pose(rpy=np.radians(o.rest_rpy_deg))[:3, :3])
                  for o in chosen]
        if layout == "packed":
            X = packed_poses(models, rng, table_z)
            if X is None:
                notes.append("packed: the objects did not fit the area")
                continue
            settler = Settler(chosen, plant_config, table_model or TABLE_URI, table_z)
            X, ok, _ = settler.settle(X, [True] * k)
        else:
            settler = Settler(chosen, plant_config, table_model or TABLE_URI, table_z,
                              walls=True)
            X, ok = [parked_pose(i) for i in range(k)], True
            for i, (m, _) in enumerate(models):
                X[i] = drop_pose(m, rng, table_z)
                X, ok, _ = settler.settle(X, [j <= i for j in range(k)], walls=True)
                if not ok:
                    break
            if ok:  # the box is taken away
                X, ok, _ = settler.settle(X, [True] * k)
        if ok and all(on_table(x, table_z) for x in X):
            return ClutterScene(chosen, X, redraws=draw, seed=s, notes=notes), settler
        notes.append("did not settle in 2 s" if not ok else "an object left the table")
    why = ", ".join(f"{notes.count(n)} {n}" for n in dict.fromkeys(notes))
    every = sorted(set.intersection(*drawn)) if drawn else []
    who = (f"; in every draw: {', '.join(every)}" if every else
           f"; objects drawn: {', '.join(sorted(set.union(*drawn)))}" if drawn else "")
    raise ConfigError(f"clutter scene {scene}: no settled {layout} scene in {max_draws} draws "
                      f"({why}){who}")
