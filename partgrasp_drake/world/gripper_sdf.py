"""The fields of a ``gripper.GripperModel`` read from a gripper's Drake model (SDFormat or URDF).

The model must have a palm body carrying two prismatic finger joints whose
children are the fingers, and a frame G (``grasp_frame``) as described in
``gripper.py``: the fingers at q = -w/2 and +w/2 put the pad surfaces w apart,
symmetric about G's y-z plane. Box collision geometry gives the palm and the
finger boxes; sphere collision geometry on a finger is read as pad studs
(their innermost points are the pad surface). A finger without studs is its
own pad: inset 0, contact area the box's inner face.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import ModelError
from .models import PACKAGE_PREFIX, add_package, resolve_uri

_TOL = 1e-6  # metres: how far "the same" or "at" may be off (SDF poses are rounded)


def gripper_from_sdf(path, grasp_frame: str = "grasp_frame", palm_body: str | None = None,
                     left_joint: str | None = None, right_joint: str | None = None
                     ) -> dict:
    """The ``GripperModel`` fields of the gripper in ``path`` (a file or a package:// URL).

    Joints, palm and frame are found by name when given, else the two
    prismatic joints of the model (left = the finger at -x of G), their common
    parent body and ``grasp_frame``. Raises ``ModelError`` (one line naming
    the file) when the model is not such a gripper.
    """
    spec = str(path)
    plant, inspector, instance = _load(spec)

    def fail(msg):
        raise ModelError(f"{spec}: {msg}")

    if not plant.HasFrameNamed(grasp_frame, instance):
        fail(f"no frame named {grasp_frame!r} (expected the grasp frame G)")
    frame_G = plant.GetFrameByName(grasp_frame, instance)
    left, right = _finger_joints(plant, instance, left_joint, right_joint, fail)
    context = plant.CreateDefaultContext()
    if left_joint is None and right_joint is None:
        # The left finger is the one at -x of G in the default configuration.
        x = [_geometry(plant, inspector, context, frame_G, j.child_body(), fail)[0]
             for j in (left, right)]
        if x[0] and x[1] and _union(x[0])[1][0] > _union(x[1])[1][0]:
            left, right = right, left
    palm = left.parent_body()
    if right.parent_body().index() != palm.index():
        fail(f"expected both finger joints on one palm body, got {palm.name()!r} and "
             f"{right.parent_body().name()!r}")
    if palm_body is not None and palm.name() != palm_body:
        fail(f"expected the finger joints on palm body {palm_body!r}, got {palm.name()!r}")

    lo_l, hi_r = left.position_lower_limits()[0], right.position_upper_limits()[0]
    if not (np.isfinite(lo_l) and np.isfinite(hi_r) and hi_r > 0):
        fail(f"expected finite joint limits with {right.name()} opening to q > 0, "
             f"got [{lo_l}, {hi_r}]")
    if abs(-lo_l - hi_r) > _TOL:
        fail(f"asymmetric fingers: {left.name()} opens to {lo_l} m but {right.name()} to "
             f"{hi_r} m (expected -q and +q)")
    stroke = float(hi_r - lo_l)

    def finger(joint, sign, width):
        """(box lo, box hi, studs [(centre, radius)]) of one finger in G, opened to ``width``."""
        left.set_translation(context, -width / 2)
        right.set_translation(context, width / 2)
        boxes, studs = _geometry(plant, inspector, context, frame_G, joint.child_body(), fail)
        if not boxes:
            fail(f"no box collision geometry on finger body {joint.child_body().name()!r}")
        lo, hi = _union(boxes)
        # Left of G means outer (x) on the negative side; mirror it to check both alike.
        if sign * (lo[0] + hi[0]) <= 0:
            fail(f"expected {joint.name()}'s finger on the {'-+'[sign > 0]}x side of "
                 f"{grasp_frame!r}")
        return lo, hi, studs

    fingers = {}
    for width in (0.0, stroke):
        for joint, sign in ((left, -1), (right, 1)):
            lo, hi, studs = finger(joint, sign, width)
            inner = -hi[0] if sign < 0 else lo[0]   # the box's inner face, as a distance from G
            pad = min((sign * c[0] - r for c, r in studs), default=inner)
            if abs(pad - width / 2) > _TOL:
                fail(f"expected {joint.name()}'s pad surface at {width / 2:.6g} m from "
                     f"{grasp_frame!r} with the fingers at q = -w/2, +w/2 (w = {width:.6g}), "
                     f"got {pad:.6g} m")
            fingers[width, sign] = _finger_numbers(lo, hi, studs, inner - pad)
    for width in (0.0, stroke):
        a, b = fingers[width, -1], fingers[width, 1]
        bad = [k for k in a if abs(a[k] - b[k]) > _TOL]
        if bad:
            fail(f"asymmetric fingers: {left.child_body().name()} and "
                 f"{right.child_body().name()} differ in {', '.join(bad)}")
    f = fingers[stroke, 1]
    if abs(f["center_y"]) > _TOL:
        fail(f"expected the finger boxes centred on y = 0 of {grasp_frame!r}, got "
             f"y = {f['center_y']:.6g} m")

    left.set_translation(context, 0.0)
    right.set_translation(context, 0.0)
    palm_boxes, _ = _geometry(plant, inspector, context, frame_G, palm, fail)
    if not palm_boxes:
        fail(f"no box collision geometry on palm body {palm.name()!r}")
    plo, phi = _union(palm_boxes)

    return dict(pad_friction=_finger_friction(plant, inspector, (left, right)),
        stroke=_r(stroke), pad_length_z=_r(f["pad_z"]), pad_width_y=_r(f["pad_y"]),
        finger_thickness_x=_r(f["thickness"]), finger_depth_y=_r(f["depth"]),
        finger_base_z=_r(f["base_z"]), tip_z=_r(f["tip_z"]), pad_inset=_r(f["inset"]),
        palm_center=tuple(_r(v) for v in (plo + phi) / 2),
        palm_size=tuple(_r(v) for v in phi - plo),
        model=spec, palm_body=palm.name(), left_joint=left.name(), right_joint=right.name(),
        grasp_frame=grasp_frame)


def _finger_friction(plant, inspector, joints) -> float | None:
    """The least dynamic Coulomb friction on the fingers' collision geometry (what slides
    first), as Drake simulates it: the parser gives geometry whose model sets none its
    default (1.0). None only when no finger geometry carries a friction at all."""
    values = []
    for joint in joints:
        for gid in plant.GetCollisionGeometriesForBody(joint.child_body()):
            props = inspector.GetProximityProperties(gid)
            if props is not None and props.HasProperty("material", "coulomb_friction"):
                values.append(props.GetProperty("material", "coulomb_friction")
                              .dynamic_friction())
    return _r(min(values)) if values else None


def _r(v) -> float:
    # Drop the last bits of float noise from the pose arithmetic.
    return float(round(float(v), 12))


def _load(spec: str):
    """A finalized plant with the one model of ``spec``, its geometry inspector, the instance."""
    from pydrake.geometry import SceneGraph
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    if spec.startswith(PACKAGE_PREFIX):
        if not resolve_uri(spec).is_file():
            raise ModelError(f"{spec}: file not found")
    elif not spec.startswith("package://") and not Path(spec).expanduser().is_file():
        raise ModelError(f"{spec}: file not found")
    plant = MultibodyPlant(0.0)
    scene_graph = SceneGraph()
    plant.RegisterAsSourceForSceneGraph(scene_graph)
    parser = Parser(plant)
    add_package(parser)
    try:
        if spec.startswith("package://"):
            instances = parser.AddModels(url=spec)
        else:
            instances = parser.AddModels(file_name=str(Path(spec).expanduser()))
        plant.Finalize()
    except (RuntimeError, SystemExit) as e:
        # Drake's messages span lines; the first says what is wrong.
        first = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
        raise ModelError(f"{spec}: not a model Drake can load ({first})") from None
    if len(instances) != 1:
        raise ModelError(f"{spec}: expected one gripper model, found {len(instances)}")
    return plant, scene_graph.model_inspector(), instances[0]


def _finger_joints(plant, instance, left_name, right_name, fail):
    def named(name):
        if not plant.HasJointNamed(name, instance):
            fail(f"no joint named {name!r} (expected a prismatic finger joint)")
        joint = plant.GetJointByName(name, instance)
        if joint.type_name() != "prismatic":
            fail(f"joint {name!r} is {joint.type_name()}, expected prismatic")
        return joint

    prismatic = [plant.get_joint(i) for i in plant.GetJointIndices(instance)]
    prismatic = [j for j in prismatic if j.type_name() == "prismatic"]
    chosen = [named(n) for n in (left_name, right_name) if n is not None]
    others = [j for j in prismatic if j.name() not in {c.name() for c in chosen}]
    if len(chosen) + len(others) != 2 and len(chosen) < 2:
        fail(f"expected two prismatic finger joints, found {len(prismatic)}"
             + (f" ({', '.join(j.name() for j in prismatic)})" if prismatic else ""))
    if left_name is not None and right_name is not None:
        return chosen
    if left_name is not None:
        return chosen[0], others[0]
    if right_name is not None:
        return others[0], chosen[0]
    return others  # unordered: the caller tells left from right


def _geometry(plant, inspector, context, frame_G, body, fail):
    """Box corners (lo, hi) and spheres (centre, radius) of ``body``'s collision geometry, in G."""
    from pydrake.geometry import Box, Sphere

    X_GB = plant.CalcRelativeTransform(context, frame_G, body.body_frame())
    boxes, spheres = [], []
    for gid in plant.GetCollisionGeometriesForBody(body):
        shape = inspector.GetShape(gid)
        X_GS = X_GB @ inspector.GetPoseInFrame(gid)
        if isinstance(shape, Box):
            R = np.abs(X_GS.rotation().matrix())
            if not np.all((R < 1e-9) | (R > 1 - 1e-9)):
                fail(f"box {inspector.GetName(gid)!r} on {body.name()!r} is not aligned with "
                     "the axes of the grasp frame")
            half = R @ (np.asarray(shape.size()) / 2)
            c = X_GS.translation()
            boxes.append((c - half, c + half))
        elif isinstance(shape, Sphere):
            spheres.append((np.asarray(X_GS.translation()), float(shape.radius())))
    return boxes, spheres


def _union(boxes):
    return (np.min([lo for lo, _ in boxes], axis=0), np.max([hi for _, hi in boxes], axis=0))


def _finger_numbers(lo, hi, studs, inset) -> dict:
    """A finger's GripperModel numbers (mirror-invariant, so both fingers can be compared)."""
    if studs:
        ys = [c[1] + s * r for c, r in studs for s in (-1, 1)]
        zs = [c[2] + s * r for c, r in studs for s in (-1, 1)]
        pad_y, pad_z = max(ys) - min(ys), max(zs) - min(zs)
    else:
        pad_y, pad_z = hi[1] - lo[1], hi[2] - lo[2]
    return {"thickness": hi[0] - lo[0], "depth": hi[1] - lo[1], "center_y": (hi[1] + lo[1]) / 2,
            "base_z": lo[2], "tip_z": hi[2], "inset": inset, "pad_y": pad_y, "pad_z": pad_z}
