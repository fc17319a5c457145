"""``ArmKinematics``: a robot arm's forward and collision-free inverse kinematics, in Drake.

The robot (``ReachabilityConfig``: any SDF/URDF model, its base welded in W, an
end-effector frame E and the gripper frame G in it) is loaded into a plant of its own
with the static scene (the planner's static models, or a slab at the table's height) and
registered with a ``SceneGraph``. ``solve(X_WG, seeds)`` asks Drake's
``InverseKinematics`` (under SNOPT) for joint positions that put G at ``X_WG`` within
the configured tolerances, inside the joint limits, with every pair of the arm's links
and every link and the static scene at least ``min_distance`` apart
(``MinimumDistanceLowerBoundConstraint``), trying each seed in turn (warm starts).
``reach(X_WG, ...)`` solves the grasp, its pre-grasp and its lift, each later pose
warm-started from the grasp's solution and kept within ``max_joint_step_deg`` of it (with
``line_spacing``, the straight moves between them too, ``line``); with
``exact`` tolerances it falls back to the loose grasp solution when the tight one's later
poses fail, so that what is reachable without ``exact`` stays reachable with it.
``hits_points(q, points)`` tells whether the arm's links (not E's body or anything
carried by it: the gripper is the filter's business) come within ``cloud_clearance`` of
observed points.

The gripper, when ``attach_gripper``, is its model's palm and finger boxes (``GripperModel``
at full opening) fixed to E. The hand (those boxes, E's body and whatever it carries: a
model's own gripper) counts against the arm's other links only, not against the static
scene: that is the planner's filter's check (``collision_with_scene``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ..world.gripper import DEFAULT_GRIPPER, GripperModel
from .config import ReachabilityConfig

_SLAB_HALF, _SLAB_THICKNESS = 1.0, 0.05


@dataclass(frozen=True)
class Reach:
    """The joint positions that reach one grasp: at the grasp, pre-grasp and lift; with
    ``line_spacing``, the waypoints of the straight moves from the grasp to the pre-grasp
    (``approach``, grasp first) and to the lift (``lift_path``)."""

    X_WG: np.ndarray
    grasp: np.ndarray
    pregrasp: np.ndarray
    lift: np.ndarray
    approach: np.ndarray | None = None
    lift_path: np.ndarray | None = None


#: Straight moves of G (approach, lift, descent) are solved at waypoints (``line``), no
#: joint moving more than this (degrees) between two.
WAYPOINT_STEP_DEG = 15.0


def grasp_poses(X_WG, pregrasp_distance: float, lift_height: float) -> dict:
    """The grasp's poses of G: the grasp, the pre-grasp (back along -z of G) and the lift
    (raised along z of W), as 4x4 arrays."""
    X = np.asarray(X_WG, float)
    pre, lift = X.copy(), X.copy()
    pre[:3, 3] -= pregrasp_distance * X[:3, 2]
    lift[2, 3] += lift_height
    return {"grasp": X, "pregrasp": pre, "lift": lift}


class ArmKinematics:
    """The robot of a ``ReachabilityConfig`` in its own Drake plant (see the module doc).

    ``static_models``: (URL or path, 4x4 ``X_WM``) pairs welded to W; none and a
    ``table_z``: a 2 m slab whose top is at ``table_z``. ``gripper``: the boxes attached
    to E (``config.attach_gripper``). ``exact``: (m, degrees) tolerances that every
    solution is then tightened to, from the solution to the config's tolerances (the
    motion a robot executes; a reach check needs no more than the config's); where the
    tighter problem fails, the looser solution stands. Bad models raise ``ModelError``.
    """

    def __init__(self, config: ReachabilityConfig, *, static_models=(),
                 table_z: float | None = None, gripper: GripperModel = DEFAULT_GRIPPER,
                 exact: tuple[float, float] | None = None):
        from pydrake.geometry import (Box, CollisionFilterDeclaration, GeometrySet,
                                      ProximityProperties)
        from pydrake.math import RigidTransform
        from pydrake.multibody.parsing import Parser
        from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
        from pydrake.solvers import SnoptSolver
        from pydrake.systems.framework import DiagramBuilder

        from ..world.models import add_package, add_static_model

        config.validate()
        self.config, self.exact = config, exact
        #: The table's top (m in W; None: no table), for those who check against points.
        self.table_z = table_z
        builder = DiagramBuilder()
        plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
        parser = Parser(plant)
        add_package(parser)
        for xml in config.package_xmls:
            parser.package_map().AddPackageXml(str(xml))
        parser.SetAutoRenaming(True)
        try:
            instances = parser.AddModels(url=config.model) if "://" in config.model \
                else parser.AddModels(config.model)
        except (RuntimeError, ValueError, SystemExit) as e:  # Drake may raise SystemExit
            raise ModelError(f"reachability.model: {config.model}: Drake could not parse "
                             f"it: {e}") from None
        if len(instances) != 1:
            raise ModelError(f"reachability.model: {config.model}: expected one model, "
                             f"found {len(instances)}")
        (robot,) = instances
        try:
            base = (plant.GetFrameByName(config.base_frame, robot) if config.base_frame else
                    plant.get_body(plant.GetBodyIndices(robot)[0]).body_frame())
            ee = plant.GetFrameByName(config.end_effector_frame, robot)
        except RuntimeError as e:
            raise ModelError(f"reachability: {config.model}: {e}") from None
        plant.WeldFrames(plant.world_frame(), base, RigidTransform(config.X_WB()))
        static_ids = []
        if table_z is not None and not static_models:
            static_ids.append(plant.RegisterCollisionGeometry(
                plant.world_body(), RigidTransform([0.0, 0.0, table_z - _SLAB_THICKNESS / 2]),
                Box(2 * _SLAB_HALF, 2 * _SLAB_HALF, _SLAB_THICKNESS), "table",
                ProximityProperties()))
        for k, (url, X_WM) in enumerate(static_models):
            for inst in add_static_model(parser, url, X_WM, f"static_{k}"):
                for b in plant.GetBodyIndices(inst):
                    static_ids += plant.GetCollisionGeometriesForBody(plant.get_body(b))
        ee_body = ee.body()
        X_BE = ee.GetFixedPoseInBodyFrame().GetAsMatrix4()
        X_BG = X_BE @ config.X_EG()
        tool_ids = []
        if config.attach_gripper:
            for box in gripper.boxes(gripper.stroke):
                X = X_BG.copy()
                X[:3, 3] = X_BG[:3, :3] @ box.center + X_BG[:3, 3]
                tool_ids.append(plant.RegisterCollisionGeometry(
                    ee_body, RigidTransform(X), Box(*(2 * box.half_extents)),
                    f"gripper_{box.name}", ProximityProperties()))
        plant.Finalize()
        # The hand (E's body, what it carries, the attached boxes) against the static scene
        # is the planner's filter's business: not constrained here.
        hand = list(tool_ids) + [gid for b in _carried(plant, robot, ee_body)
                                 for gid in plant.GetCollisionGeometriesForBody(
                                     plant.get_body(b))]
        if hand and static_ids:
            scene_graph.collision_filter_manager().Apply(
                CollisionFilterDeclaration().ExcludeBetween(GeometrySet(hand),
                                                            GeometrySet(static_ids)))
        self._diagram = builder.Build()
        self._context = self._diagram.CreateDefaultContext()
        self.plant, self._scene_graph = plant, scene_graph
        self._plant_context = plant.GetMyMutableContextFromRoot(self._context)
        self._ee, self._X_BG = ee, X_BG
        self._R_EG = RigidTransform(config.X_EG()).rotation()
        self._p_EG = config.X_EG()[:3, 3]
        n = plant.num_positions()
        home = config.home_q()
        if home.size == 0:
            home = np.zeros(n)
        if home.shape != (n,):
            raise ModelError(f"reachability.home_q_deg: expected {n} values (the model's "
                             f"positions), got {home.size}")
        self.home = home
        self.lower = plant.GetPositionLowerLimits()
        self.upper = plant.GetPositionUpperLimits()
        self._solver = SnoptSolver()
        from pydrake.solvers import SolverOptions

        self._options = SolverOptions()
        self._options.SetOption(SnoptSolver.id(), "Major iterations limit",
                                int(config.max_iterations))
        self._shapes = _link_shapes(plant, scene_graph, robot, ee_body, set(tool_ids))

    @property
    def num_positions(self) -> int:
        return self.plant.num_positions()

    def fk(self, q) -> np.ndarray:
        """``X_WG`` (4x4) at joint positions ``q``."""
        self.plant.SetPositions(self._plant_context, np.asarray(q, float))
        X_WB = self._ee.body().EvalPoseInWorld(self._plant_context).GetAsMatrix4()
        return X_WB @ self._X_BG

    def min_distance(self, q) -> float:
        """The smallest signed distance among the pairs the IK constrains, at ``q`` (inf:
        no pair within 1 m)."""
        self.plant.SetPositions(self._plant_context, np.asarray(q, float))
        query = self._scene_graph.get_query_output_port().Eval(
            self._scene_graph.GetMyContextFromRoot(self._context))
        pairs = query.ComputeSignedDistancePairwiseClosestPoints(1.0)
        return min((p.distance for p in pairs), default=float("inf"))

    def solve(self, X_WG, seeds, q_ref=None, max_step: float | None = None,
              collision: bool = True):
        """Joint positions that put G at ``X_WG`` (4x4), or None. Drawn toward ``q_ref``
        (default home); ``max_step`` (radians): no joint farther than that from ``q_ref``.

        From each of ``seeds`` in turn, SNOPT solves the pose and limits alone (fast, and
        where no pose solution exists it fails fast); a solution whose pairs keep
        ``min_distance`` apart is returned as it is, one that does not seeds the problem
        with the ``MinimumDistanceLowerBoundConstraint`` added. ``collision=False``: the
        pose and limits only. With ``exact``, the solution then seeds the same problem at
        those tolerances (kept when that fails)."""
        ref = self.home if q_ref is None else np.asarray(q_ref, float)
        q = self._solve(X_WG, seeds, ref, max_step, collision, None)
        if q is None or self.exact is None:
            return q
        tight = self._solve(X_WG, [q], ref, max_step, collision, self.exact)
        return q if tight is None else tight

    def _solve(self, X_WG, seeds, ref, max_step, collision, tolerances):
        free = self._program(X_WG, ref, max_step, False, tolerances)
        constrained = None
        for seed in seeds:
            q = self._run(free, seed)
            if q is None:
                continue
            if not collision or self.min_distance(q) >= self.config.min_distance - 1e-6:
                return q
            if constrained is None:
                constrained = self._program(X_WG, ref, max_step, True, tolerances)
            q = self._run(constrained, q)
            if q is not None:
                return q
        return None

    def _program(self, X_WG, ref, max_step, collision: bool, tolerances=None):
        """(program, q) of one IK problem (see ``solve``); ``tolerances`` (m, degrees):
        instead of the config's."""
        from pydrake.math import RigidTransform
        from pydrake.multibody.inverse_kinematics import InverseKinematics

        c, plant = self.config, self.plant
        p_tol, o_tol = tolerances or (c.position_tolerance, c.orientation_tolerance_deg)
        X = RigidTransform(np.asarray(X_WG, float))
        ik = InverseKinematics(plant, self._plant_context)
        q = ik.q()
        tol = p_tol / np.sqrt(3)  # a box whose corners are within tolerance
        p = X.translation()
        ik.AddPositionConstraint(self._ee, self._p_EG, plant.world_frame(), p - tol, p + tol)
        ik.AddOrientationConstraint(plant.world_frame(), X.rotation(), self._ee, self._R_EG,
                                    np.radians(o_tol))
        if collision:
            ik.AddMinimumDistanceLowerBoundConstraint(c.min_distance, c.influence_distance)
        prog = ik.get_mutable_prog()
        prog.AddQuadraticErrorCost(np.eye(len(ref)), ref, q)
        if max_step is not None:
            prog.AddBoundingBoxConstraint(np.maximum(self.lower, ref - max_step),
                                          np.minimum(self.upper, ref + max_step), q)
        return ik, prog, q

    def _run(self, problem, seed):
        _ik, prog, q = problem  # the InverseKinematics owns the program: keep it alive
        seed = np.clip(np.asarray(seed, float), self.lower, self.upper)
        result = self._solver.Solve(prog, seed, self._options)
        return np.asarray(result.GetSolution(q), float) if result.is_success() else None

    def reach(self, X_WG, pregrasp_distance: float, lift_height: float,
              seeds=(), line_spacing: float | None = None) -> Reach | None:
        """The joint positions of the grasp, its pre-grasp and its lift, or None when one
        of them has none (see the module doc). ``seeds``: warm starts for the grasp, tried
        before home. ``line_spacing`` (m): the straight approach and lift must have their
        waypoints that far apart too (``line``: what the sequencer executes; a move between
        keyframes alone may sweep the fingers into the object); None: keyframes only."""
        poses = grasp_poses(X_WG, pregrasp_distance, lift_height)
        starts = [s for s in seeds if s is not None] + [self.home]
        ref = self.home
        q_loose = self._solve(poses["grasp"], starts, ref, None, True, None)
        if q_loose is None:
            return None
        # With ``exact``, the tight grasp first; when its pre-grasp or lift is not within
        # the step, the loose one's, so that a grasp reached without ``exact`` (the
        # planner's stage) is reached with it (the sequencer's).
        grasps = [q_loose]
        if self.exact is not None:
            tight = self._solve(poses["grasp"], [q_loose], ref, None, True, self.exact)
            if tight is not None:
                grasps.insert(0, tight)
        step = np.radians(self.config.max_joint_step_deg)
        for q_grasp in grasps:
            out = {"grasp": q_grasp}
            for name in ("pregrasp", "lift"):
                q = self.solve(poses[name], [q_grasp], q_ref=q_grasp, max_step=step)
                if q is None:
                    break
                out[name] = q
            else:
                if line_spacing is not None:
                    out["approach"] = self.line(poses["grasp"], poses["pregrasp"], q_grasp,
                                                line_spacing)
                    out["lift_path"] = (None if out["approach"] is None else self.line(
                        poses["grasp"], poses["lift"], q_grasp, line_spacing))
                    if out["lift_path"] is None:
                        continue
                return Reach(np.asarray(X_WG, float), **out)
        return None

    def line(self, X_from, X_to, q_from, spacing: float):
        """Joint positions along the straight move of G from ``X_from`` (solved: ``q_from``)
        to ``X_to`` (same orientation), ``spacing`` apart, each solved from the last within
        ``WAYPOINT_STEP_DEG``; None when one has no solution."""
        X_from, X_to = np.asarray(X_from, float), np.asarray(X_to, float)
        d = float(np.linalg.norm(X_to[:3, 3] - X_from[:3, 3]))
        n = max(1, int(np.ceil(d / spacing)))
        out, q = [np.asarray(q_from, float)], np.asarray(q_from, float)
        step = np.radians(WAYPOINT_STEP_DEG)
        for i in range(1, n + 1):
            X = X_to.copy()
            X[:3, 3] = X_from[:3, 3] + (i / n) * (X_to[:3, 3] - X_from[:3, 3])
            q = self.solve(X, [q], q_ref=q, max_step=step)
            if q is None:
                return None
            out.append(q)
        return np.array(out)

    def hits_points(self, q, points, clearance: float | None = None) -> bool:
        """Whether a link of the arm (not E's body, nor what it carries) comes within
        ``clearance`` (default ``config.cloud_clearance``) of any of ``points`` (N, 3) at
        joint positions ``q``. Spheres, cylinders, capsules and boxes are checked; other
        shapes are not."""
        c = self.config.cloud_clearance if clearance is None else clearance
        pts = np.asarray(points, float).reshape(-1, 3)
        if c is None or not len(pts) or not self._shapes:
            return False
        self.plant.SetPositions(self._plant_context, np.asarray(q, float))
        for body, X_BS, kind, dims in self._shapes:
            X_WS = body.EvalPoseInWorld(self._plant_context).GetAsMatrix4() @ X_BS
            p = (pts - X_WS[:3, 3]) @ X_WS[:3, :3]
            if np.any(_inside(kind, dims, p, c)):
                return True
        return False


def _inside(kind: str, dims, p: np.ndarray, c: float) -> np.ndarray:
    """Which points ``p`` (in the shape's frame) lie within ``c`` of the shape."""
    if kind == "sphere":
        return np.einsum("ij,ij->i", p, p) < (dims[0] + c) ** 2
    if kind == "cylinder":
        r, half = dims[0] + c, dims[1] / 2 + c
        return (p[:, 0] ** 2 + p[:, 1] ** 2 < r * r) & (np.abs(p[:, 2]) < half)
    if kind == "capsule":
        z = np.clip(p[:, 2], -dims[1] / 2, dims[1] / 2)
        d = p.copy()
        d[:, 2] -= z
        return np.einsum("ij,ij->i", d, d) < (dims[0] + c) ** 2
    return np.all(np.abs(p) < np.asarray(dims) / 2 + c, axis=1)  # box: dims are the sizes


def _carried(plant, robot, ee_body) -> set:
    """The robot's bodies that E's body carries: itself and those outboard of it."""
    parent = {}
    for j in plant.GetJointIndices(robot):
        joint = plant.get_joint(j)
        parent[joint.child_body().index()] = joint.parent_body().index()
    out = set()
    for b in plant.GetBodyIndices(robot):
        index = b
        while True:
            if index == ee_body.index():
                out.add(b)
                break
            if index not in parent:
                break
            index = parent[index]
    return out


def _link_shapes(plant, scene_graph, robot, ee_body, skip: set) -> list:
    """(body, X_BS, kind, dims) of the robot's collision shapes that the cloud check reads:
    every body but E's and those outboard of it."""
    from pydrake.geometry import Box, Capsule, Cylinder, Sphere

    hand = _carried(plant, robot, ee_body)
    inspector = scene_graph.model_inspector()
    out = []
    for b in plant.GetBodyIndices(robot):
        if b in hand:
            continue
        body = plant.get_body(b)
        for gid in plant.GetCollisionGeometriesForBody(body):
            if gid in skip:
                continue
            shape = inspector.GetShape(gid)
            X_BS = inspector.GetPoseInFrame(gid).GetAsMatrix4()
            if isinstance(shape, Sphere):
                out.append((body, X_BS, "sphere", (shape.radius(),)))
            elif isinstance(shape, Cylinder):
                out.append((body, X_BS, "cylinder", (shape.radius(), shape.length())))
            elif isinstance(shape, Capsule):
                out.append((body, X_BS, "capsule", (shape.radius(), shape.length())))
            elif isinstance(shape, Box):
                out.append((body, X_BS, "box", (shape.width(), shape.depth(),
                                                shape.height())))
    return out
