"""Every stored CPC trajectory obeys its own model, its bounds and its waypoints.

The dynamics check re-integrates each interval's stored rotor thrusts with
CVODES (tolerances 1e-10) from the stored node state and compares with the
next stored node. The stored trajectory satisfies the NLP's RK4 steps to
IPOPT's 1e-6; what remains is RK4's local truncation error, O(dt^5), at the
20-35 ms steps. Measured over the six stored cases it is at most 8e-6 m in
position, 3e-6 in the quaternion, 2.4e-4 m/s in velocity and 4e-7 rad/s in
the body rates (fig-8 slanted at 2.5 g, the longest step). STEP_TOLERANCE is
about ten times that, and still three to five orders of magnitude below the
smallest largest-change-per-step of any case (0.54 m, 0.06, 0.80 m/s,
4.4 rad/s), which is what a mistake in time, columns or inputs
would show.
"""

import casadi as ca
import numpy as np
import pytest

from lolnmpc_codegen.cpc.cases import RATE_LIMITS, VEHICLE, WAYPOINT_TOLERANCE
from lolnmpc_codegen.cpc.dynamics import vehicle_dynamics

from cpc_stored import CASES, columns, stored

STATE_COLUMNS = ("p_x", "p_y", "p_z", "q_w", "q_x", "q_y", "q_z", "v_x", "v_y", "v_z", "w_x", "w_y", "w_z")
THRUST_COLUMNS = ("f_1", "f_2", "f_3", "f_4")
STEP_TOLERANCE = {"p": 1e-4, "q": 1e-4, "v": 3e-3, "w": 1e-5}
GROUPS = {"p": slice(0, 3), "q": slice(3, 7), "v": slice(7, 10), "w": slice(10, 13)}
BOUND_SLACK = 1e-6
"""IPOPT's bound and constraint tolerance."""


def cvodes_flow(dt):
    """x_next = flow of the vehicle model over dt with f held, by CVODES."""
    xdot = vehicle_dynamics()
    x = ca.MX.sym("x", 13)
    f = ca.MX.sym("f", 4)
    ode = {"x": x, "p": f, "ode": xdot(x, f)}
    return ca.integrator("flow", "cvodes", ode, 0.0, dt, {"abstol": 1e-10, "reltol": 1e-10})


@pytest.mark.parametrize("key", sorted(CASES))
def test_stored_steps_follow_the_model(key):
    table = stored(key)
    t = table["t"]
    steps = np.diff(t)
    assert np.allclose(steps, steps[0], rtol=1e-9), f"{key}: CPC steps are uniform, found {steps.min()}..{steps.max()}"
    x = columns(table, *STATE_COLUMNS)
    f = columns(table, *THRUST_COLUMNS)
    flow = cvodes_flow(steps[0]).map(len(steps))
    predicted = np.array(flow(x0=x[:-1].T, p=f[:-1].T)["xf"]).T
    for name, part in GROUPS.items():
        worst = np.abs(predicted[:, part] - x[1:, part]).max()
        assert worst < STEP_TOLERANCE[name], f"{key}: {name} misses the CVODES flow by {worst:.2e}"


@pytest.mark.parametrize("key", sorted(CASES))
def test_stored_acceleration_column_is_the_thrust_drag_gravity_balance(key):
    table = stored(key)
    q = columns(table, "q_w", "q_x", "q_y", "q_z")
    v = columns(table, "v_x", "v_y", "v_z")
    w, x, y, z = q.T
    rotation = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    ).transpose(2, 0, 1)
    v_body = np.einsum("kji,kj->ki", rotation, v)
    drag = -np.array([VEHICLE["drag_x"], VEHICLE["drag_y"], VEHICLE["drag_z"]]) * v_body
    thrust = np.zeros_like(v)
    thrust[:, 2] = columns(table, *THRUST_COLUMNS).sum(axis=1)
    expected = np.einsum("kij,kj->ki", rotation, thrust + drag) / VEHICLE["mass"]
    expected[:, 2] -= VEHICLE["gravity"]
    found = columns(table, "a_x", "a_y", "a_z")
    assert np.abs(found - expected).max() < 1e-6 * (1 + np.abs(expected).max())


@pytest.mark.parametrize("key", sorted(CASES))
def test_stored_inputs_and_rates_respect_their_bounds(key):
    table = stored(key)
    f = columns(table, *THRUST_COLUMNS)
    f_max = CASES[key].max_rotor_thrust
    assert f.min() >= -BOUND_SLACK, f"{key}: rotor thrust {f.min()} below 0"
    assert f.max() <= f_max + BOUND_SLACK, f"{key}: rotor thrust {f.max()} above {f_max}"
    rates = np.abs(columns(table, "w_x", "w_y", "w_z")).max(axis=0)
    assert np.all(rates <= np.array(RATE_LIMITS) + BOUND_SLACK), f"{key}: peak |w| {rates} beyond {RATE_LIMITS}"
    norms = np.linalg.norm(columns(table, "q_w", "q_x", "q_y", "q_z"), axis=1)
    assert np.abs(norms - 1).max() < 1e-4, f"{key}: quaternion norm drifts to {norms.min()}..{norms.max()}"


@pytest.mark.parametrize("key", sorted(CASES))
def test_stored_trajectory_passes_every_waypoint_in_order_from_rest_to_rest(key):
    table = stored(key)
    p = columns(table, "p_x", "p_y", "p_z")
    v = columns(table, "v_x", "v_y", "v_z")
    rates = columns(table, "w_x", "w_y", "w_z")
    assert np.allclose(p[0], 0.0) and np.allclose(v[0], 0.0) and np.allclose(rates[0], 0.0)
    assert np.abs(v[-1]).max() < BOUND_SLACK and np.abs(rates[-1]).max() < BOUND_SLACK
    node = 0
    for j, waypoint in enumerate(CASES[key].waypoints):
        distance = np.linalg.norm(p[node:] - waypoint, axis=1)
        inside = np.flatnonzero(distance <= WAYPOINT_TOLERANCE + BOUND_SLACK)
        assert inside.size, f"{key}: waypoint {j} {waypoint} never within {WAYPOINT_TOLERANCE} m after node {node}"
        node += int(inside[0])
