"""Quaternion algebra on CasADi expressions; quaternions are [w, x, y, z] (w first)."""

import casadi as ca


def multiply(a, b):
    """Hamilton product a * b."""
    aw, ax, ay, az = a[0], a[1], a[2], a[3]
    bw, bx, by, bz = b[0], b[1], b[2], b[3]
    return ca.vertcat(
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    )


def conjugate(q):
    """[w, -x, -y, -z]."""
    return ca.vertcat(q[0], -q[1], -q[2], -q[3])


def rotation_matrix(q):
    """Body-to-world rotation matrix of a unit quaternion."""
    w, x, y, z = q[0], q[1], q[2], q[3]
    return ca.vertcat(
        ca.horzcat(1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)),
        ca.horzcat(2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)),
        ca.horzcat(2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)),
    )


def derivative(q, omega):
    """q_dot = 1/2 q * [0, omega] for body rates omega."""
    return 0.5 * multiply(q, ca.vertcat(0, omega))


ATTITUDE_EPSILON = 1e-3
"""Regularisation of the tilt/yaw split's denominator (PARAMETERS.md)."""


def attitude_error(q, q_ref):
    """Tilt/yaw-split attitude error of q relative to q_ref, the same for q and -q.

    With q_e = conj(q_ref) * q = [w, x, y, z] and n^2 = w^2 + z^2 + eps:
    tilt = [w x - y z, w y + x z] / n (the tilt quaternion's vector part) and
    yaw = w z / n^2 (half the sine of the yaw error). Every term is quadratic
    in q_e, so q and -q give the same error; for small errors the three
    components are half the rotation angles about x, y and z.
    """
    e = multiply(conjugate(q_ref), q)
    w, x, y, z = e[0], e[1], e[2], e[3]
    n2 = w * w + z * z + ATTITUDE_EPSILON
    n = ca.sqrt(n2)
    return ca.vertcat((w * x - y * z) / n, (w * y + x * z) / n, w * z / n2)
