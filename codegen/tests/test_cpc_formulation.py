"""One tiny CPC problem solved end to end (two waypoints, 24 intervals, a few seconds).

Waypoints (4, 0.25, 0) then (8, 0, 0): the first lies 0.25 m beside the
straight line to the second, inside the 0.3 m tolerance, so the time-optimal
flight goes straight and passes it at 0.25..0.3 m; a formulation that forced
exact passing (or ignored the waypoint) would pass it at ~0 m (or skip the
check). The other checks come from outside the solver too: the RK4 steps
reproduced with CVODES, the bounds, the progress order, and a lower bound on
the time: no thrust direction gives more than (n + 1) g of acceleration, so
covering the at least 7.7 m to within 0.3 m of (8, 0, 0) from rest to rest
takes at least 2 sqrt(7.7 m / ((n + 1) g)).
"""

import math

import casadi as ca
import numpy as np
import pytest

from lolnmpc_codegen.cpc.cases import RATE_LIMITS, VEHICLE, WAYPOINT_TOLERANCE, Case
from lolnmpc_codegen.cpc.dynamics import rk4_step, vehicle_dynamics
from lolnmpc_codegen.cpc.guess import ACCELERATION_MARGINS, initial_guess
from lolnmpc_codegen.cpc.metrics import passing_errors
from lolnmpc_codegen.cpc.solve import IPOPT_OPTIONS, START, solve_stage

INTERVALS_PER_WAYPOINT = 12


@pytest.fixture(scope="module")
def beside():
    case = Case("beside", 3.5, np.array([[4.0, 0.25, 0.0], [8.0, 0.0, 0.0]]))
    guess = initial_guess(case, START, INTERVALS_PER_WAYPOINT * 2, ACCELERATION_MARGINS[1])
    step = rk4_step(vehicle_dynamics())
    solution = solve_stage(case, step, guess, INTERVALS_PER_WAYPOINT, IPOPT_OPTIONS, log=lambda line: None)
    return case, solution


def test_tiny_problem_converges(beside):
    _, solution = beside
    assert solution.status == "Solve_Succeeded"


def test_tiny_solution_follows_the_model(beside):
    """RK4 at this coarse ~54 ms step is off the exact flow by up to 1.6e-3
    (m/s, in v_z); a wrong step length or input would be off by a step's change
    (~0.5 m, ~1 m/s)."""
    _, solution = beside
    dt = solution.total_time / solution.inputs.shape[0]
    x = ca.MX.sym("x", 13)
    f = ca.MX.sym("f", 4)
    ode = {"x": x, "p": f, "ode": vehicle_dynamics()(x, f)}
    flow = ca.integrator("flow", "cvodes", ode, 0.0, dt, {"abstol": 1e-10, "reltol": 1e-10})
    for k in range(solution.inputs.shape[0]):
        predicted = np.array(flow(x0=solution.states[k], p=solution.inputs[k])["xf"]).ravel()
        assert np.abs(predicted - solution.states[k + 1]).max() < 1e-2


def test_tiny_solution_respects_bounds_and_rest(beside):
    case, solution = beside
    assert solution.inputs.min() >= -1e-6 and solution.inputs.max() <= case.max_rotor_thrust + 1e-6
    assert np.all(np.abs(solution.states[:, 10:13]).max(axis=0) <= np.array(RATE_LIMITS) + 1e-6)
    assert np.abs(solution.states[-1, 7:13]).max() < 1e-6
    assert np.abs(solution.states[0, 0:3]).max() == 0.0


def test_tiny_solution_passes_both_waypoints_using_the_tolerance(beside):
    case, solution = beside
    errors = passing_errors(solution.states[:, 0:3], case.waypoints, WAYPOINT_TOLERANCE)
    assert max(errors) <= WAYPOINT_TOLERANCE + 1e-6
    assert errors[0] >= 0.2, f"side waypoint passed at {errors[0]:.3f} m: the flight detoured to it"
    for j, node in enumerate(solution.passing_nodes):
        distance = np.linalg.norm(solution.states[node, 0:3] - case.waypoints[j])
        assert distance <= WAYPOINT_TOLERANCE + 1e-6, f"waypoint {j} progress made {distance:.3f} m away"
    progress = solution.progress
    assert np.all(np.diff(progress, axis=1) <= 1e-6), "progress lambda increases somewhere"
    assert np.all(progress[0] <= progress[1] + 1e-6), "second waypoint completed before the first"


def test_tiny_solution_is_no_faster_than_the_acceleration_bound(beside):
    case, solution = beside
    bound = 2 * math.sqrt(7.7 / ((case.thrust_to_weight + 1) * VEHICLE["gravity"]))
    assert solution.total_time >= bound
