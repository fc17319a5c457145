"""``ArmConfig``: the arm of ``SceneConfig.robot: arm`` (a field of ``SceneConfig``;
``systems.arm`` builds it). Pure data."""

# No ``from __future__ import annotations``: yaml_load_typed reads the field types.

import math
from dataclasses import dataclass, field

from ..world.models import ARM_URI

#: The robots that can carry the gripper (``SceneConfig.robot``).
ROBOTS = ("gantry", "arm")


@dataclass
class ArmConfig:
    """The arm of ``robot: arm``: our iiwa-14-style arm (``models/arm/``), the gripper
    welded to its flange, its joints driven by the plant's PD actuators (SAP) with gravity
    compensated exactly (gravity is off for the arm's links, as for the gantry's).

    ``base_xyz`` and ``base_rpy_deg`` place the arm's base frame in the table's frame
    (origin on the table top above W's origin, axes those of W): the default is beside
    the table's -y edge (the table is 1 m square), facing +y. ``home_q_deg`` are the
    joint angles (degrees, joints 1 to 7) before and after a grasp: up, clear of the
    cameras' view of the table. ``kp`` (N m/rad) and ``kd`` (N m s/rad) are the joints'
    PD gains: stiff, as a position-controlled arm is (the model's effort limits cap the
    torques). At a quarter of ``kp`` and half of ``kd`` (the same damping ratio) G lagged
    its path by about 1 mm sideways as the lift began, and marginal grasps that the gantry
    holds slid out of the pads (shared irregular validation objects). ``move_time`` (s)
    is the move from home to above the pre-grasp (it replaces
    ``sequencer.durations.to_safe_height``: the arm turns its joints, it does not fly).
    The straight moves (down to the pre-grasp, approach, lift) follow IK waypoints
    ``waypoint_spacing`` (m) apart."""

    model: str = ARM_URI
    base_xyz: list[float] = field(default_factory=lambda: [0.0, -0.62, 0.0])
    base_rpy_deg: list[float] = field(default_factory=lambda: [0.0, 0.0, 90.0])
    home_q_deg: list[float] = field(
        default_factory=lambda: [0.0, -5.0, 0.0, -95.0, 0.0, 90.0, 0.0])
    kp: list[float] = field(
        default_factory=lambda: [32000.0, 32000.0, 16000.0, 16000.0, 6400.0, 4800.0, 3200.0])
    kd: list[float] = field(
        default_factory=lambda: [480.0, 480.0, 200.0, 200.0, 60.0, 40.0, 20.0])
    move_time: float = 2.0
    waypoint_spacing: float = 0.02
    #: The executed keyframes and waypoints put G within these of their poses (m,
    #: degrees), tightened from the planner's reach check (``ReachabilityConfig``: 0.5 mm,
    #: 0.5 degrees, enough to know a grasp is in reach); where the tighter solve fails, the
    #: looser solution is executed. The gantry places G exactly: on the shared irregular
    #: validation objects, grasps it held were squeezed out of the pads by the arm tilted
    #: 0.5 degrees off them.
    position_tolerance: float = 0.0001
    orientation_tolerance_deg: float = 0.05

    def validate(self, where: str = "arm") -> None:
        """Raises ``ValueError`` naming the field when a value is out of range."""
        for name, n in (("base_xyz", 3), ("base_rpy_deg", 3), ("home_q_deg", 7), ("kp", 7),
                        ("kd", 7)):
            v = getattr(self, name)
            if len(v) != n or not all(math.isfinite(x) for x in v):
                raise ValueError(f"{where}.{name}: expected {n} finite numbers, got {list(v)}")
        for name in ("kp", "kd"):
            if not all(x >= 0 for x in getattr(self, name)):
                raise ValueError(f"{where}.{name}: expected gains >= 0")
        if not 0 < self.move_time <= 10:
            raise ValueError(f"{where}.move_time: expected in (0, 10] s, got {self.move_time}")
        if not (math.isfinite(self.position_tolerance) and self.position_tolerance > 0):
            raise ValueError(f"{where}.position_tolerance: expected > 0 m, "
                             f"got {self.position_tolerance}")
        if not 0 < self.orientation_tolerance_deg <= 180:
            raise ValueError(f"{where}.orientation_tolerance_deg: expected in (0, 180], "
                             f"got {self.orientation_tolerance_deg}")
        if not 0.002 <= self.waypoint_spacing <= 0.2:
            raise ValueError(f"{where}.waypoint_spacing: expected in [0.002, 0.2] m, "
                             f"got {self.waypoint_spacing}")
