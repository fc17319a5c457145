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

from ..errors import ConfigError
from ..world.models import TABLE_MODULUS
from ..world.transforms import make_pose, rotation_angle
from .clutter_checks import (AREA_HALF, check_objects, extent,  # noqa: F401 (API)
                             object_model, supports)

LAYOUTS = ("packed", "pile")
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
    lets objects fall and come to rest. Built once per scene's set of objects. The objects
    rest on the table as in a trial's scene (``systems.table_contact``, ``table_modulus``)."""

    def __init__(self, objects, plant_config, table_model: str, table_z: float = 0.0,
                 walls: bool = False, table_modulus: float | None = TABLE_MODULUS):
        from pydrake.multibody.parsing import Parser
        from pydrake.multibody.plant import AddMultibodyPlant
        from pydrake.systems.analysis import Simulator
        from pydrake.systems.framework import DiagramBuilder

        from ..systems.table_contact import add_table_contact
        from ..world.models import add_package, add_static_model

        builder = DiagramBuilder()
        plant, scene_graph = AddMultibodyPlant(plant_config, builder)
        parser = Parser(plant)
        add_package(parser)
        parser.SetAutoRenaming(True)
        X_WT = np.eye(4)
        X_WT[2, 3] = table_z
        table = add_static_model(parser, table_model, X_WT, "table")
        self.bodies, instances = [], []
        for o in objects:
            (inst,) = parser.AddModels(str(o.model))
            instances.append(inst)
            self.bodies.append(plant.get_body(plant.GetBodyIndices(inst)[0]))
        add_table_contact(plant, scene_graph, table[:1], instances, table_modulus)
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
