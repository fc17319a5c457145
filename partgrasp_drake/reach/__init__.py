"""Whether a robot arm can reach a grasp: collision-free inverse kinematics.

``config`` (``ReachabilityConfig``, pure data: the user's robot) is what
``PlannerConfig.reachability`` holds; ``ik`` (``ArmKinematics``) is the Drake part (the
robot's plant, ``InverseKinematics`` under SNOPT, forward kinematics); ``stage``
(``Reachability``) is the planner stage that rejects the grasps the arm cannot reach
(reason ``unreachable``). Only ``config`` is imported here: Drake loads when a stage or an
``ArmKinematics`` is made.
"""

from .config import ReachabilityConfig

__all__ = ["ReachabilityConfig"]
