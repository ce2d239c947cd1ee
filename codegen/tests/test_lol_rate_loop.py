"""lol's rate loop beyond the paper's PI: PX4's D on the measured rate's
derivative (kd, 0 by default) and the torque gains g (1 by default). The
mixer rows and the rotor dynamics against a hand-computed rigid body, and the
D term against the model's own angular acceleration by finite differences."""

import numpy as np

from lolnmpc_codegen.geometry import QUAD_X, px4_mixer

KD = np.array([0.0011, 0.0009, 0.0004])
GAIN = np.array([0.72, 0.59, 0.93])


def call(functions, name, **args):
    result = functions["lol"][name](**args)
    return {key: np.array(value).ravel() for key, value in result.items()}


def params(models, **values):
    names = [q.name for q in models["lol"].params.declared]
    p = np.array(models["lol"].params.defaults())
    for name, value in values.items():
        p[names.index(name)] = value
    return p, names


def flying_point():
    """A state with every term of w_dot at work: rates, integral, unequal rotor speeds."""
    x = np.zeros(20)
    q = np.array([0.9, 0.1, -0.2, 0.3])
    x[3:7] = q / np.linalg.norm(q)
    x[7:10] = [2.0, -1.0, 0.5]
    x[10:13] = [1.5, -2.0, 0.7]
    x[13:16] = [0.4, -0.3, 0.2]
    x[16:20] = [0.45, 0.62, 0.51, 0.38]
    u = np.array([0.5, 2.0, -1.0, 0.3])
    return x, u


def hand_angular_acceleration(p, names, x):
    """J^-1 (tau(f) + tau_ext - w x J w) with the rotors of PARAMETERS.md (PX4 quad-x, FLU)."""
    get = lambda n: p[names.index(n)]
    f = get("f_max") * x[16:20] ** 2
    tau = np.zeros(3)
    for rotor, fi in zip(QUAD_X, f):
        rx, ry = rotor.sign_x * get("arm_x"), rotor.sign_y * get("arm_y")
        tau += [ry * fi, -rx * fi, -rotor.spin * get("kappa") * fi]
    tau += [get("dist_torque_x"), get("dist_torque_y"), get("dist_torque_z")]
    inertia = np.array([get("inertia_x"), get("inertia_y"), get("inertia_z")])
    w = x[10:13]
    return (tau - np.cross(w, inertia * w)) / inertia


def test_defaults_are_the_papers_pi_model(models):
    p, names = params(models)
    assert all(p[names.index(f"kd_{a}")] == 0.0 for a in "xyz")
    assert all(p[names.index(f"torque_gain_{a}")] == 1.0 for a in "xyz")


def test_mixer_rows_are_the_gained_pid_torque_with_the_rigid_body_angular_acceleration(models, functions):
    gains = {f"torque_gain_{a}": g for a, g in zip("xyz", GAIN)}
    p, names = params(models, kd_x=KD[0], kd_y=KD[1], kd_z=KD[2], dist_torque_x=0.01, dist_torque_z=-0.02, **gains)
    x, u = flying_point()
    get = lambda n: p[names.index(n)]
    kp = np.array([get("kp_x"), get("kp_y"), get("kp_z")])
    ki = np.array([get("ki_x"), get("ki_y"), get("ki_z")])
    torque = kp * (u[1:4] - x[10:13]) + ki * x[13:16] - KD * hand_angular_acceleration(p, names, x)
    expected = np.array(px4_mixer()) @ np.concatenate([[u[0]], GAIN * torque])
    h = call(functions, "constraints", x=x, u=u, p=p)["h"]
    np.testing.assert_allclose(h, expected, rtol=1e-12)
    xdot = call(functions, "dynamics", x=x, u=u, p=p)["xdot"]
    np.testing.assert_allclose(xdot[16:20], (expected - x[16:20]) / get("k_mot"), rtol=1e-12)


def test_d_term_equals_kd_times_the_models_own_rate_derivative_by_finite_differences(models, functions):
    x, u = flying_point()
    p0, names = params(models)
    pd, _ = params(models, kd_x=KD[0], kd_y=KD[1], kd_z=KD[2])
    h = 1e-6
    # The rigid body does not depend on kd: w_dot from a central difference of RK4 steps.
    forward = call(functions, "step", x=x, u=u, p=p0, dt=h)["x_next"][10:13]
    backward = call(functions, "step", x=x, u=u, p=p0, dt=-h)["x_next"][10:13]
    w_dot = (forward - backward) / (2 * h)
    difference = call(functions, "constraints", x=x, u=u, p=pd)["h"] - call(functions, "constraints", x=x, u=u, p=p0)["h"]
    expected = np.array(px4_mixer()) @ np.concatenate([[0.0], -KD * w_dot])
    np.testing.assert_allclose(difference, expected, rtol=1e-6, atol=1e-10)

