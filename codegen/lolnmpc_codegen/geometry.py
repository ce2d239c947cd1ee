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
  ``px_generate_mixers.py`` does it (pseudo-inverse, then normalisation).
"""

from dataclasses import dataclass

import casadi as ca
import numpy as np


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

    PX4 builds its mixer from unit-length arms: the pseudo-inverse of the
    torque/thrust effectiveness, with roll and pitch columns scaled together
    by max(norm) / sqrt(n/2), yaw by its max magnitude and thrust by its mean.
    """
    diagonal = 1.0 / np.sqrt(2.0)
    effectiveness = np.array(
        [
            [rotor.sign_y * diagonal for rotor in rotors],
            [-rotor.sign_x * diagonal for rotor in rotors],
            [-rotor.spin for rotor in rotors],
            [1.0 for _ in rotors],
        ]
    )
    inverse = np.linalg.pinv(effectiveness)  # columns: roll, pitch, yaw, thrust
    norms = np.linalg.norm(inverse, axis=0)
    roll_pitch_scale = max(norms[0], norms[1]) / np.sqrt(len(rotors) / 2.0)
    yaw_scale = np.abs(inverse[:, 2]).max()
    thrust_scale = inverse[:, 3].sum() / np.count_nonzero(inverse[:, 3])
    normalised = inverse / np.array([roll_pitch_scale, roll_pitch_scale, yaw_scale, thrust_scale])
    # Snap pseudo-inverse round-off (~1e-17) to exact zeros.
    normalised[np.abs(normalised) < 1e-12] = 0.0
    thrust_first = np.column_stack([normalised[:, 3], normalised[:, 0], normalised[:, 1], normalised[:, 2]])
    return ca.DM(thrust_first)
