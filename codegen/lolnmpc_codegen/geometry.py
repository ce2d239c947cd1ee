"""The one declaration of the rotor geometry, and the two matrices derived from it.

Rotors are declared once, in PX4's quad-x order (m1 front-right, m2 rear-left,
m3 front-left, m4 rear-right), with their position signs in the body FLU frame
and their spin direction. Every model uses this order for rotor-indexed
quantities (thrusts, speeds, mixer rows).

- ``allocation_matrix`` maps rotor thrusts f (N) to [collective thrust (N),
  body torque (N m, FLU)], with symbolic arm offsets and torque constant
  (runtime parameters).
- ``px4_mixer`` is PX4's normalised quad-x mixer in FLU, the constant matrix G
  mapping [collective throttle, normalised torque (FLU)] to per-rotor
  throttles, derived from the same geometry the way PX4's
  ``px_generate_mixers.py`` does it (pseudo-inverse, then normalisation), in
  exact arithmetic: its entries are the same bits on every machine.
"""

import math
from dataclasses import dataclass
from fractions import Fraction

import casadi as ca


@dataclass(frozen=True)
class Rotor:
    """One rotor: PX4 name, position signs in FLU, spin direction."""

    name: str
    sign_x: int  # +1 front, -1 rear
    sign_y: int  # +1 left, -1 right
    spin: int  # +1 counter-clockwise seen from above (reaction torque -z), -1 clockwise


QUAD_X = (
    Rotor("front_right", +1, -1, +1),
    Rotor("rear_left", -1, +1, +1),
    Rotor("front_left", +1, +1, -1),
    Rotor("rear_right", -1, -1, -1),
)
"""PX4 quad_x, in PX4 motor order m1..m4."""

NROTORS = len(QUAD_X)


def allocation_matrix(arm_x, arm_y, kappa, rotors=QUAD_X):
    """[T; tau_x; tau_y; tau_z] = M f for rotors at (sign_x arm_x, sign_y arm_y).

    Thrust acts along +z (FLU), so rotor i contributes tau = r_i x (0, 0, f_i)
    = (y_i f_i, -x_i f_i, 0) plus the reaction torque -spin_i kappa f_i about z.
    Works for numbers and CasADi symbols alike.
    """
    rows = [[], [], [], []]
    for rotor in rotors:
        x = rotor.sign_x * arm_x
        y = rotor.sign_y * arm_y
        rows[0].append(1)
        rows[1].append(y)
        rows[2].append(-x)
        rows[3].append(-rotor.spin * kappa)
    return ca.vertcat(*[ca.horzcat(*row) for row in rows])


def px4_mixer(rotors=QUAD_X):
    """PX4's normalised mixer G (rows: rotors; columns: thrust, roll, pitch, yaw; FLU).

    PX4 builds its mixer from unit-length arms at 45 degrees: the
    pseudo-inverse of the effectiveness B (rows roll sign_y / sqrt(2), pitch
    -sign_x / sqrt(2), yaw -spin, thrust 1), with roll and pitch columns
    scaled together by max(norm) / sqrt(n/2), yaw by its max magnitude and
    thrust by its mean. Derived here exactly, with no floating-point linear
    algebra (whose rounding differs between BLAS kernels and CPUs): B = D R
    with D = diag(1/sqrt(2), 1/sqrt(2), 1, 1) and R the rotors' signs, so
    pinv(B) = pinv(R) D^-1 (R has full row rank), and the joint roll/pitch
    scaling cancels D. pinv(R) and every scale are rational; the one
    irrational factor, sqrt(n/2) / max(norm), is the square root of a
    rational, rounded once to the nearest double (quad-x: G has entries 1,
    +-1/sqrt(2), +-1).
    """
    signs = [
        [rotor.sign_y for rotor in rotors],
        [-rotor.sign_x for rotor in rotors],
        [-rotor.spin for rotor in rotors],
        [1 for _ in rotors],
    ]
    roll, pitch, yaw, thrust = zip(*_pseudo_inverse([[Fraction(v) for v in row] for row in signs]))
    roll_pitch_norm_squared = max(sum(v * v for v in roll), sum(v * v for v in pitch))
    roll_pitch_factor_squared = Fraction(len(rotors), 2) / roll_pitch_norm_squared
    yaw_scale = max(abs(v) for v in yaw)
    thrust_nonzero = [v for v in thrust if v != 0]
    thrust_scale = sum(thrust_nonzero) / len(thrust_nonzero)

    def scaled(value):
        """value * sqrt(roll_pitch_factor_squared), correctly rounded."""
        magnitude = sqrt_nearest(value * value * roll_pitch_factor_squared)
        return -magnitude if value < 0 else magnitude

    rows = [
        [float(t / thrust_scale), scaled(r), scaled(p), float(y / yaw_scale)]
        for t, r, p, y in zip(thrust, roll, pitch, yaw)
    ]
    return ca.DM(rows)


def _pseudo_inverse(matrix):
    """pinv(M) = M^T (M M^T)^-1 of a rational matrix with full row rank, exactly."""
    rows, cols = len(matrix), len(matrix[0])
    gram = [[sum(matrix[i][k] * matrix[j][k] for k in range(cols)) for j in range(rows)] for i in range(rows)]
    inverse = _inverse(gram)
    return [[sum(matrix[k][i] * inverse[k][j] for k in range(rows)) for j in range(rows)] for i in range(cols)]


def _inverse(matrix):
    """The inverse of a square rational matrix by Gauss-Jordan elimination, exactly."""
    n = len(matrix)
    work = [list(row) + [Fraction(int(i == j)) for j in range(n)] for i, row in enumerate(matrix)]
    for column in range(n):
        pivot = next((r for r in range(column, n) if work[r][column] != 0), None)
        if pivot is None:
            raise ValueError("rotor geometry: the effectiveness matrix has no full row rank")
        work[column], work[pivot] = work[pivot], work[column]
        lead = work[column][column]
        work[column] = [v / lead for v in work[column]]
        for r in range(n):
            if r != column and work[r][column] != 0:
                factor = work[r][column]
                work[r] = [a - factor * b for a, b in zip(work[r], work[column])]
    return [row[n:] for row in work]


def sqrt_nearest(value):
    """The double nearest to sqrt(value) for a rational value >= 0 (exact rounding).

    The integer square root of value * 4^k with k making it ~128 bits gives
    sqrt(value) to ~64 bits; below the exact root (when value * 4^k is not a
    square) a half is added, strictly inside the gap between consecutive
    integers, where no rounding boundary of a 53-bit double lies. Python
    converts that rational to float with correct rounding.
    """
    value = Fraction(value)
    if value < 0:
        raise ValueError(f"sqrt_nearest: {value} < 0")
    if value == 0:
        return 0.0
    half_shift = max(0, 64 - (value.numerator.bit_length() - value.denominator.bit_length()) // 2)
    scaled_num = value.numerator << (2 * half_shift)
    root = math.isqrt(scaled_num // value.denominator)
    if root * root * value.denominator == scaled_num:
        return float(Fraction(root, 1 << half_shift))
    return float(Fraction(2 * root + 1, 1 << (half_shift + 1)))
