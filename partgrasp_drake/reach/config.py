"""``ReachabilityConfig``: the robot arm that will execute the planner's grasps (pure data).

It names the user's own robot: its model (SDF/URDF URL or path), where its base is welded
in W, the end-effector frame E of the model and ``X_EG``, the gripper frame G (see
``world.gripper``) in E. Nothing here is specific to our arm:
``systems.arm.reachability_for(scene_config)`` fills it for ``models/arm/``.
"""

# No ``from __future__ import annotations``: loaded through ``_config.from_mapping`` and
# Drake's typed YAML, which need the field types as real types.

import math
from dataclasses import dataclass

import numpy as np

from ..world.transforms import make_pose

#: The poses of a grasp that must be reachable, in the order they are solved.
POSES = ("grasp", "pregrasp", "lift")


@dataclass
class ReachabilityConfig:
    """The robot that executes the grasps, and how hard to try to reach them.

    Lengths in metres, angles in degrees. ``home_q_deg`` has one value per position of the
    model (its joints in the plant's order); empty: all zeros.
    """

    #: The robot's model: an SDF/URDF URL (``package://partgrasp_drake/...``, or a package
    #: registered by ``package_xmls``) or a file path. It may include its own gripper.
    model: str = "package://partgrasp_drake/arm/iiwa14_style.sdf"
    #: Frame of the model welded to W (empty: the model's first body).
    base_frame: str = ""
    base_xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    base_rpy_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)
    #: The end-effector frame E, and the gripper frame G in it (``X_EG``).
    end_effector_frame: str = "flange"
    X_EG_xyz: tuple[float, float, float] = (0.0, 0.0, 0.122)
    X_EG_rpy_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)
    #: Joint positions the search starts from (and is drawn toward), in degrees.
    home_q_deg: tuple[float, ...] = ()
    #: Further ``package.xml`` files for the model's ``package://`` URLs.
    package_xmls: tuple[str, ...] = ()
    #: Add the planner's gripper boxes (``PlannerConfig.gripper``) to E for the arm's
    #: self-collision check; False when the model carries its gripper already.
    attach_gripper: bool = True
    #: Smallest distance allowed between the arm and the static scene, and between
    #: non-adjacent links (``MinimumDistanceLowerBoundConstraint``). The gripper against
    #: the scene is the filter's business (``collision_with_scene``), not checked here.
    min_distance: float = 0.01
    #: Pairs farther apart than ``min_distance`` plus this are ignored by the constraint.
    influence_distance: float = 0.04
    #: G must be within these of the grasp's pose (m, degrees).
    position_tolerance: float = 0.0005
    orientation_tolerance_deg: float = 0.5
    #: The arm's links must keep this clear of the observed points (m); None: not checked.
    cloud_clearance: float | None = 0.005
    #: Between the grasp's solution and the pre-grasp's or lift's, no joint moves more
    #: than this (degrees): the short straight motions stay in one arm configuration.
    max_joint_step_deg: float = 60.0
    #: SNOPT's major iterations per solve: a pose solved at all is solved in a few dozen;
    #: a search that goes on longer is, nearly always, for a pose out of reach.
    max_iterations: int = 100
    #: A parallel gripper is symmetric under a half turn about z of G: when a grasp is
    #: unreachable its twin is tried (and, if reachable, replaces it).
    use_gripper_symmetry: bool = True
    #: When a grasp and its twin are both unreachable, the same grasp turned about its
    #: closing line (x of G) by plus and minus each of these angles (degrees) is tried:
    #: the pads close on the same points with the hand coming from higher or lower, or
    #: from another side. A low side grasp, say, is out of this arm's reach (its wrist
    #: would meet the table) and in reach turned 60 degrees toward top-down. A turned
    #: grasp must pass the planner's filter; with a ranker it is scored again and waits
    #: its turn among the others by predicted success. Empty: none tried.
    turns_deg: tuple[float, ...] = (30.0, 60.0)
    #: And turned about the vertical through G by plus and minus each of these angles
    #: (degrees; 180 once): the hand comes from another side of the same place, as a
    #: grasp on a stem or a bottle's neck may from the arm's side. Empty: none tried.
    yaw_turns_deg: tuple[float, ...] = (60.0, 120.0, 180.0)
    #: Stop after this many reachable grasps per target (the first is executed); the
    #: others are not checked and are dropped.
    keep: int = 1
    #: Check at most this many grasps per target, turns included (the filter is asked for
    #: more when those it accepted are unreachable). A tall object seen from the far side
    #: of the arm can have 20 unreachable grasps before one in reach (the generated
    #: upright validation objects); checks stop at the first reachable grasp, so the
    #: median plan checks one or two.
    max_checks: int = 40
    #: The straight approach (grasp to pre-grasp) and lift must have IK waypoints this far
    #: apart (m), each within ``ik.WAYPOINT_STEP_DEG`` of the last: what a sequencer that
    #: moves G in straight lines executes (ours: ``arm.waypoint_spacing``). An arm that
    #: reaches both ends but not the line between would move between them in joint space,
    #: sweeping the fingers sideways into the object. None: the keyframes only.
    line_spacing: float | None = None

    def validate(self, where: str = "reachability") -> None:
        """Raises ``ValueError`` naming the field when a value is out of range."""
        if not isinstance(self.model, str) or not self.model:
            raise ValueError(f"{where}.model: expected the robot's model URL or path")
        if not self.end_effector_frame:
            raise ValueError(f"{where}.end_effector_frame: expected a frame name")
        for name in ("base_xyz", "base_rpy_deg", "X_EG_xyz", "X_EG_rpy_deg"):
            v = np.asarray(getattr(self, name), float)
            if v.shape != (3,) or not np.all(np.isfinite(v)):
                raise ValueError(f"{where}.{name}: expected 3 finite numbers, "
                                 f"got {list(getattr(self, name))}")
        if not np.all(np.isfinite(np.asarray(self.home_q_deg, float))):
            raise ValueError(f"{where}.home_q_deg: expected finite numbers")
        for name in ("min_distance", "position_tolerance"):
            if not (math.isfinite(getattr(self, name)) and getattr(self, name) >= 0):
                raise ValueError(f"{where}.{name}: expected >= 0 m, got {getattr(self, name)}")
        if not self.influence_distance > 0:
            raise ValueError(f"{where}.influence_distance: expected > 0 m, "
                             f"got {self.influence_distance}")
        if not 0 < self.orientation_tolerance_deg <= 180:
            raise ValueError(f"{where}.orientation_tolerance_deg: expected in (0, 180], "
                             f"got {self.orientation_tolerance_deg}")
        if self.cloud_clearance is not None and not self.cloud_clearance >= 0:
            raise ValueError(f"{where}.cloud_clearance: expected >= 0 m or None, "
                             f"got {self.cloud_clearance}")
        if not self.max_joint_step_deg > 0:
            raise ValueError(f"{where}.max_joint_step_deg: expected > 0, "
                             f"got {self.max_joint_step_deg}")
        if self.max_iterations < 1:
            raise ValueError(f"{where}.max_iterations: expected >= 1, got {self.max_iterations}")
        if not all(math.isfinite(a) and 0 < a < 180 for a in self.turns_deg):
            raise ValueError(f"{where}.turns_deg: expected angles in (0, 180) degrees, "
                             f"got {list(self.turns_deg)}")
        if not all(math.isfinite(a) and 0 < a <= 180 for a in self.yaw_turns_deg):
            raise ValueError(f"{where}.yaw_turns_deg: expected angles in (0, 180] degrees, "
                             f"got {list(self.yaw_turns_deg)}")
        if self.keep < 1:
            raise ValueError(f"{where}.keep: expected >= 1, got {self.keep}")
        if self.line_spacing is not None and not (math.isfinite(self.line_spacing)
                                                  and 0.002 <= self.line_spacing <= 0.2):
            raise ValueError(f"{where}.line_spacing: expected metres in [0.002, 0.2] or "
                             f"None, got {self.line_spacing}")
        if self.max_checks < 1:
            raise ValueError(f"{where}.max_checks: expected >= 1, got {self.max_checks}")

    def X_WB(self) -> np.ndarray:
        """The base frame's pose in W (4x4)."""
        return make_pose(self.base_xyz, rpy=np.radians(self.base_rpy_deg))

    def X_EG(self) -> np.ndarray:
        """G in the end-effector frame E (4x4)."""
        return make_pose(self.X_EG_xyz, rpy=np.radians(self.X_EG_rpy_deg))

    def home_q(self) -> np.ndarray:
        return np.radians(np.asarray(self.home_q_deg, float))


__all__ = ["ReachabilityConfig", "POSES"]
