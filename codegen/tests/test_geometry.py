"""The mixer G and the allocation matrix M both come from one rotor declaration:
check them against the paper's and PX4's own matrices and against each other."""

import math
import random
from decimal import Decimal, localcontext
from fractions import Fraction

import numpy as np

from lolnmpc_codegen.geometry import QUAD_X, allocation_matrix, px4_mixer, sqrt_nearest

S = 0.7071


def test_mixer_rows_equal_px4_quad_x_converted_to_flu():
    # PX4 1.13 quad_x rows (FRD; columns roll, pitch, yaw, thrust), PARAMETERS.md section 2.
    px4_frd = np.array(
        [
            [-S, +S, +1, 1],  # m1 front-right
            [+S, -S, +1, 1],  # m2 rear-left
            [+S, +S, -1, 1],  # m3 front-left
            [-S, -S, -1, 1],  # m4 rear-right
        ]
    )
    # FRD -> FLU: roll keeps its sign, pitch and yaw flip. Columns to (thrust, roll, pitch, yaw).
    expected = np.column_stack([px4_frd[:, 3], px4_frd[:, 0], -px4_frd[:, 1], -px4_frd[:, 2]])
    np.testing.assert_allclose(np.array(px4_mixer()), expected, atol=1e-4)


def test_mixer_equals_the_papers_g_in_its_motor_order():
    # The paper's eq. (mixer_equation) lists rotors as [FR, RL, RR, FL].
    paper_g = np.array([[1, -S, -S, -1.0], [1, S, S, -1.0], [1, -S, S, 1.0], [1, S, -S, 1.0]])
    order = {rotor.name: i for i, rotor in enumerate(QUAD_X)}
    ours = np.array(px4_mixer())[[order[n] for n in ("front_right", "rear_left", "rear_right", "front_left")]]
    np.testing.assert_allclose(ours, paper_g, atol=1e-4)


def test_allocation_times_mixer_gives_intended_torque_directions():
    # A positive command on each axis must produce a positive wrench on that axis only.
    wrench_per_command = np.array(allocation_matrix(0.15, 0.15, 0.012)) @ np.array(px4_mixer())
    diagonal = np.diag(wrench_per_command)
    assert np.all(diagonal > 0), wrench_per_command
    off_diagonal = wrench_per_command - np.diag(diagonal)
    np.testing.assert_allclose(off_diagonal, 0, atol=1e-12)


def test_allocation_of_the_papers_matrix_in_its_motor_order():
    # The paper's eq. (motor_allocation), rotors [FL, FR, RR, RL], l = arm length along the diagonal.
    arm = 0.15 * np.sqrt(2)
    kappa = 0.012
    d = arm / np.sqrt(2)
    paper_m = np.array([[1, 1, 1, 1], [d, -d, -d, d], [-d, -d, d, d], [kappa, -kappa, kappa, -kappa]])
    order = {rotor.name: i for i, rotor in enumerate(QUAD_X)}
    ours = np.array(allocation_matrix(0.15, 0.15, kappa))[:, [order[n] for n in ("front_left", "front_right", "rear_right", "rear_left")]]
    np.testing.assert_allclose(ours, paper_m, atol=1e-12)


def test_counter_clockwise_rotors_push_yaw_negative():
    m = np.array(allocation_matrix(0.15, 0.15, 0.012))
    for i, rotor in enumerate(QUAD_X):
        assert np.sign(m[3, i]) == -rotor.spin


def test_mixer_entries_are_exact():
    # PX4's normalised quad-x mixer is exactly 1 (thrust), +-1/sqrt(2) (roll, pitch), +-1 (yaw);
    # math.sqrt is IEEE-754's correctly rounded square root.
    s = math.sqrt(0.5)
    expected = np.array([[1, -s, -s, -1], [1, s, s, -1], [1, s, -s, 1], [1, -s, s, 1]])
    np.testing.assert_array_equal(np.array(px4_mixer()), expected)


def test_mixer_equals_px4s_floating_point_derivation():
    # px_generate_mixers.py's steps with numpy's pseudo-inverse: equal up to its round-off.
    d = 1 / np.sqrt(2)
    effectiveness = np.array([[r.sign_y * d for r in QUAD_X], [-r.sign_x * d for r in QUAD_X], [-r.spin for r in QUAD_X], [1.0] * 4])
    inverse = np.linalg.pinv(effectiveness)
    norms = np.linalg.norm(inverse, axis=0)
    inverse[:, :2] /= max(norms[0], norms[1]) / np.sqrt(len(QUAD_X) / 2)
    inverse[:, 2] /= np.abs(inverse[:, 2]).max()
    inverse[:, 3] /= inverse[:, 3].mean()
    np.testing.assert_allclose(np.array(px4_mixer()), inverse[:, [3, 0, 1, 2]], rtol=0, atol=1e-14)


def test_sqrt_nearest_rounds_exactly():
    # Against IEEE-754's sqrt where the argument is a double, and against 60-digit decimal
    # square roots for rationals that are not.
    rng = random.Random(17)
    for _ in range(2000):
        x = rng.uniform(0, 10) * 2.0 ** rng.randint(-60, 60)
        assert sqrt_nearest(Fraction(x)) == math.sqrt(x), x
    with localcontext() as context:
        context.prec = 60
        for num, den in [(1, 3), (2, 7), (53, 68), (10**30 + 1, 7), (1, 10**25)]:
            assert sqrt_nearest(Fraction(num, den)) == float((Decimal(num) / Decimal(den)).sqrt()), (num, den)
