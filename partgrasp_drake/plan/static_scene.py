"""The known static scene (the table, or any welded model) as Drake geometry, for the
filter's ``collision_with_scene`` check (``filtering.GraspFilter``): signed-distance
queries of the gripper's own collision geometry against it with SceneGraph."""

from __future__ import annotations

import numpy as np

from ..world.gripper import DEFAULT_GRIPPER, GripperModel

#: Table slab used when only the table's height is known (no model): its thickness (m),
#: and its half-size across (m), ample for any reach of the gripper.
_SLAB_THICKNESS, _SLAB_HALF_SIZE = 0.1, 2.0


class StaticScene:
    """Drake geometry queries of a gripper against the known static scene.

    The scene is ``models``: (SDF/URDF path or package:// URL, 4x4 pose X_WM)
    pairs welded to the world, e.g. the table model of the scene; when there
    are none and ``table_z`` is given, a slab whose top is at ``table_z``
    stands for the table. Only gripper-vs-scene pairs count.
    """

    def __init__(self, gripper: GripperModel = DEFAULT_GRIPPER, table_z: float | None = 0.0,
                 models=(), margin: float = 0.003):
        from pydrake.geometry import Box as DrakeBox, ProximityProperties
        from pydrake.math import RigidTransform
        from pydrake.multibody.parsing import Parser
        from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
        from pydrake.systems.framework import DiagramBuilder

        from ..world.models import add_package, add_static_model

        self.margin = float(margin)
        builder = DiagramBuilder()
        plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
        parser = Parser(plant)
        add_package(parser)
        parser.SetAutoRenaming(True)
        (instance,) = _add_models(parser, gripper.model)
        static_ids = []
        if table_z is not None and not models:
            static_ids.append(plant.RegisterCollisionGeometry(
                plant.world_body(),
                RigidTransform([0.0, 0.0, float(table_z) - _SLAB_THICKNESS / 2]),
                DrakeBox(2 * _SLAB_HALF_SIZE, 2 * _SLAB_HALF_SIZE, _SLAB_THICKNESS), "table",
                ProximityProperties()))
        for k, (uri, X_WM) in enumerate(models):
            for inst in add_static_model(parser, uri, X_WM, f"static_{k}"):
                for b in plant.GetBodyIndices(inst):
                    static_ids += plant.GetCollisionGeometriesForBody(plant.get_body(b))
        plant.Finalize()
        self._diagram = builder.Build()
        self._context = self._diagram.CreateDefaultContext()
        self._plant, self._sg = plant, scene_graph
        self._plant_context = plant.GetMyMutableContextFromRoot(self._context)
        self._sg_context = scene_graph.GetMyContextFromRoot(self._context)
        self._palm = plant.GetBodyByName(gripper.palm_body, instance)
        # The pose asked for is that of G; the palm body is moved there through X_BG.
        self._X_GB = plant.GetFrameByName(gripper.grasp_frame, instance) \
            .GetFixedPoseInBodyFrame().inverse()
        self._q0 = plant.GetJointByName(gripper.left_joint, instance)
        self._q1 = plant.GetJointByName(gripper.right_joint, instance)
        self._static = set(static_ids)
        self._RigidTransform = RigidTransform
        self._bounds = self._bounding_shapes(gripper, instance, static_ids)

    def _bounding_shapes(self, gripper, instance, static_ids):
        """Boxes around the gripper's collision geometry (centres in G at width 0, their
        motion per metre of width, orientations in G, half extents; spheres stay spheres)
        and axis-aligned boxes in W around the static geometry; None when a shape has no
        simple bound or the fingers do not slide. A pose whose boxes all keep clear of every
        static box by more than ``margin`` cannot collide: it needs no query
        (``collides``)."""
        from pydrake.geometry import Box, Capsule, Cylinder, Ellipsoid, Sphere

        def half_extents(shape):  # of the shape's box in its own frame
            if isinstance(shape, Box):
                return np.array([shape.width(), shape.depth(), shape.height()]) / 2
            if isinstance(shape, Sphere):
                return np.full(3, shape.radius())
            if isinstance(shape, Cylinder):
                return np.array([shape.radius(), shape.radius(), shape.length() / 2])
            if isinstance(shape, Capsule):
                return np.array([shape.radius(), shape.radius(),
                                 shape.length() / 2 + shape.radius()])
            if isinstance(shape, Ellipsoid):
                return np.array([shape.a(), shape.b(), shape.c()])
            return None  # a mesh, a half space: always ask Drake

        inspector = self._sg.model_inspector()
        query = self._sg.get_query_output_port().Eval(self._sg_context)
        lo, hi = [], []
        for gid in static_ids:
            h = half_extents(inspector.GetShape(gid))
            if h is None:
                return None
            X = query.GetPoseInWorld(gid)
            e = np.abs(X.rotation().matrix()) @ h
            lo.append(X.translation() - e)
            hi.append(X.translation() + e)
        ids = [gid for b in self._plant.GetBodyIndices(instance)
               for gid in self._plant.GetCollisionGeometriesForBody(self._plant.get_body(b))]
        halves, spheres = [], []
        for gid in ids:
            shape = inspector.GetShape(gid)
            h = half_extents(shape)
            if h is None:
                return None
            halves.append(h)
            spheres.append(isinstance(shape, Sphere))
        if not ids or not lo:
            return None

        def placed(width):  # in G: the gripper placed at the identity
            self._place(np.eye(4), width)
            q = self._sg.get_query_output_port().Eval(self._sg_context)
            X = [q.GetPoseInWorld(gid) for gid in ids]
            return (np.array([x.translation() for x in X]),
                    np.array([x.rotation().matrix() for x in X]))

        w = float(gripper.stroke)
        (c0, R0), (c1, R1), (cm, _) = placed(0.0), placed(w), placed(w / 2)
        slope = (c1 - c0) / w
        if not (np.allclose(c0 + slope * (w / 2), cm, rtol=0, atol=1e-9)
                and np.allclose(R0, R1, rtol=0, atol=1e-12)):
            return None
        return (c0, slope, R0, np.array(halves), np.array(spheres), np.array(lo),
                np.array(hi))

    def _clear(self, X_WG, width: float) -> bool:
        """True if boxes around the gripper's geometry (axis-aligned in W) keep clear of the
        static boxes by more than ``margin`` (and 1 micrometre for rounding): then the
        gripper cannot come that close to the scene."""
        import partgrasp_drake.plan.kernels as K

        return bool(K.boxes_clear(*self._bounds, np.ascontiguousarray(X_WG, float),
                                  float(width), self.margin + 1e-6))

    def _place(self, X_WG, width: float) -> None:
        self._plant.SetFreeBodyPose(self._plant_context, self._palm,
                                    self._RigidTransform(np.asarray(X_WG, float)) @ self._X_GB)
        self._q0.set_translation(self._plant_context, -width / 2)
        self._q1.set_translation(self._plant_context, width / 2)

    def all_clear(self, poses, width: float) -> bool:
        """True if ``_clear`` holds at every pose (4x4 each): then none collides. One
        compiled call for the few poses a check asks about (``kernels.posed``)."""
        import partgrasp_drake.plan.kernels.posed as KP

        return self._bounds is not None and bool(KP.all_boxes_clear(
            *self._bounds, np.ascontiguousarray(np.stack(poses), float), float(width),
            self.margin + 1e-6))

    def collides(self, X_WG, width: float) -> bool:
        """True if the gripper at X_WG, opened to width, is within ``margin`` of the scene."""
        if self._bounds is not None and self._clear(X_WG, width):
            return False  # far from the scene: what the query below would find
        self._place(X_WG, width)
        query = self._sg.get_query_output_port().Eval(self._sg_context)
        for pair in query.ComputeSignedDistancePairwiseClosestPoints(self.margin):
            if (pair.id_A in self._static) != (pair.id_B in self._static):
                return True
        return False


def _add_models(parser, uri):
    uri = str(uri)
    return parser.AddModels(url=uri) if "://" in uri else parser.AddModels(uri)
