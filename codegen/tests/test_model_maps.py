"""The per-model maps the runtime relies on: reference, measurement, command,
rotor thrusts and the lol mixer constraint, against hand-computed values."""

import numpy as np

from lolnmpc_codegen.geometry import px4_mixer
from lolnmpc_codegen.models.rigid_body import F_MAX


def call(functions, model, name, **args):
    result = functions[model][name](**args)
    return {key: np.array(value).ravel() for key, value in result.items()}


def default_p(models, name):
    return np.array(models[name].params.defaults())


def test_lol_measurement_map_undoes_px4s_integrator_gain(models, functions):
    p = default_p(models, "lol")
    meas = np.zeros(20)
    meas[3] = 1.0
    meas[13:17] = [4.25, 17.0, 1.0, 9.0]
    meas[17:20] = [0.0044, -0.0022, 0.03]
    x = call(functions, "lol", "state_from_measurement", meas=meas, p=p)["x"]
    np.testing.assert_allclose(x[13:16], [1.0, -0.5, 1.0], rtol=1e-14)  # z = I / ki
    np.testing.assert_allclose(x[16:20], np.sqrt(meas[13:17] / F_MAX), rtol=1e-14)


def test_lol_command_is_collective_thrust_and_rate_command(models, functions):
    p = default_p(models, "lol")
    x = np.zeros(20)
    u = np.array([0.5, 1.0, -2.0, 0.5])
    cmd = call(functions, "lol", "command", x0=x, u0=u, x1=x + 1, p=p)["cmd"]
    np.testing.assert_allclose(cmd, [4 * F_MAX * 0.25, 1.0, -2.0, 0.5], rtol=1e-14)


def test_standard_command_uses_the_rates_predicted_at_node_one(models, functions):
    p = default_p(models, "standard")
    x1 = np.zeros(13)
    x1[10:13] = [0.3, -0.2, 0.1]
    cmd = call(functions, "standard", "command", x0=np.zeros(13), u0=np.array([1.0, 2.0, 3.0, 4.0]), x1=x1, p=p)["cmd"]
    np.testing.assert_allclose(cmd, [10.0, 0.3, -0.2, 0.1], rtol=1e-14)


def test_lol_mixer_rows_are_the_rotor_commands(models, functions):
    p = default_p(models, "lol")
    kp = p[[q.name for q in models["lol"].params.declared].index("kp_x")]
    x = np.zeros(20)
    x[3] = 1.0
    x[10] = 1.0  # rolling at 1 rad/s
    u = np.array([0.4, 0.0, 0.0, 0.0])  # commanded to stop
    h = call(functions, "lol", "constraints", x=x, u=u, p=p)["h"]
    expected = np.array(px4_mixer()) @ np.array([0.4, -kp * 1.0, 0.0, 0.0])
    np.testing.assert_allclose(h, expected, rtol=1e-14)


def test_reference_maps_round_trip_through_rotor_thrusts(models, functions):
    r = np.zeros(17)
    r[3] = 1.0
    r[13:17] = [3.0, 4.0, 5.0, 6.0]
    for name in models:
        p = default_p(models, name)
        ref = call(functions, name, "reference", r=r, p=p)
        f = call(functions, name, "rotor_thrusts", x=ref["xref"], u=ref["uref"], p=p)["f"]
        np.testing.assert_allclose(f, r[13:17], rtol=1e-13, err_msg=name)
