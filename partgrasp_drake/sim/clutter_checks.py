"""What ``evaluate-clutter`` and ``demo --clutter`` check of their objects before any scene:
``check_objects`` refuses an object that no draw could place (wider than the area in the
orientation its layout gives it, from its model's exact extent) or that Drake cannot
simulate (no positive mass, an inertia that is not positive-definite). ``object_model``
loads each model (and its surface sample) once per process for every draw."""

from __future__ import annotations

import math

import numpy as np

from ..errors import ConfigError, PartGraspError
from ..world.transforms import make_pose

AREA_HALF = 0.15            # the 30 x 30 cm area, metres either side of the centre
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


