import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw

from partgrasp_drake.world.transforms import (invert, look_at_rotation, make_pose, rotation_from_rpy,
                                        rpy_from_rotation, transform_points)


@pytest.mark.parametrize("rpy", [(0.1, -0.4, 2.0), (np.pi, 0, 0), (np.pi / 2, 0, -np.pi / 2),
                                 (0.3, 1.2, -2.9)])
def test_rpy_matches_drake(rpy):
    X = make_pose([0.1, -0.2, 0.3], rpy=rpy)
    X_drake = RigidTransform(RollPitchYaw(rpy), [0.1, -0.2, 0.3]).GetAsMatrix4()
    np.testing.assert_allclose(X, X_drake, atol=1e-12)
    np.testing.assert_allclose(rotation_from_rpy(rpy_from_rotation(X[:3, :3])), X[:3, :3],
                               atol=1e-9)


def test_rpy_round_trip_at_gimbal_lock():
    R = rotation_from_rpy([0.3, np.pi / 2, 0.5])
    np.testing.assert_allclose(rotation_from_rpy(rpy_from_rotation(R)), R, atol=1e-9)


def test_invert_and_transform_points():
    X_AB = make_pose([1, 2, 3], rpy=[0.2, 0.3, -0.4])
    p_B = np.random.default_rng(0).normal(size=(5, 3))
    p_A = transform_points(X_AB, p_B)
    np.testing.assert_allclose(transform_points(invert(X_AB), p_A), p_B, atol=1e-12)
    np.testing.assert_allclose(invert(X_AB) @ X_AB, np.eye(4), atol=1e-12)


def test_look_at_rotation_follows_the_gripper_convention():
    R = look_at_rotation([0, 0, -1], [1, 1, 0])
    np.testing.assert_allclose(R[:, 2], [0, 0, -1])
    np.testing.assert_allclose(np.cross(R[:, 2], R[:, 0]), R[:, 1], atol=1e-12)  # y = z × x
    assert abs(np.linalg.det(R) - 1) < 1e-12
    with pytest.raises(ValueError):
        look_at_rotation([0, 0, 1], [0, 0, 2])
