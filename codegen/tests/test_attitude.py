"""The tilt/yaw attitude error: zero at the reference, the same for q and -q,
half the rotation angle for small rotations about each axis."""

import casadi as ca
import numpy as np
import pytest

from lolnmpc_codegen.quaternion import attitude_error, multiply, rotation_matrix

q_sym = ca.SX.sym("q", 4)
q_ref_sym = ca.SX.sym("q_ref", 4)
ERROR = ca.Function("e", [q_sym, q_ref_sym], [attitude_error(q_sym, q_ref_sym)])


def axis_angle(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    return np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * axis])


def error(q, q_ref):
    return np.array(ERROR(q, q_ref)).ravel()


@pytest.mark.parametrize("seed", range(10))
def test_error_is_zero_at_the_reference_and_sign_invariant(seed):
    rng = np.random.default_rng(seed)
    q_ref = rng.normal(size=4)
    q_ref /= np.linalg.norm(q_ref)
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    np.testing.assert_allclose(error(q_ref, q_ref), 0, atol=1e-12)
    np.testing.assert_allclose(error(-q_ref, q_ref), 0, atol=1e-12)
    np.testing.assert_allclose(error(q, q_ref), error(-q, q_ref), atol=1e-12)
    np.testing.assert_allclose(error(q, q_ref), error(q, -q_ref), atol=1e-12)


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_small_rotation_gives_half_the_angle_on_its_axis(axis):
    angle = 1e-3
    direction = np.eye(3)[axis]
    e = error(axis_angle(direction, angle), axis_angle([0, 0, 1], 0.0))
    expected = direction * angle / 2 / (1 + 1e-3)  # eps in the denominator
    np.testing.assert_allclose(e, expected, rtol=2e-3, atol=1e-9)


def test_error_is_measured_in_the_body_frame_of_the_reference():
    # The same body-frame deviation from two references yawed differently gives the same error.
    deviation = axis_angle([1, 0, 0], 0.3)
    for yaw in (0.0, 1.0, 2.5):
        q_ref = axis_angle([0, 0, 1], yaw)
        q = np.array(ca.DM(multiply(ca.DM(q_ref), ca.DM(deviation)))).ravel()
        np.testing.assert_allclose(error(q, q_ref), error(deviation, axis_angle([0, 0, 1], 0)), atol=1e-12)


def test_rotation_matrix_of_a_yaw_turns_x_into_y():
    r = np.array(ca.DM(rotation_matrix(ca.DM(axis_angle([0, 0, 1], np.pi / 2)))))
    np.testing.assert_allclose(r @ [1, 0, 0], [0, 1, 0], atol=1e-12)
