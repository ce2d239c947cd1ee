"""RK4 with the declared substeps is stable and accurate over the whole thrust
range on the paper's grid (10 x 0.02 s, 5 x 0.04 s, 5 x 0.08 s).

Reference: CasADi's CVODES integrator (adaptive BDF, tight tolerances), an
independent integration of the same ODE."""

import math

import casadi as ca
import numpy as np
import pytest

from lolnmpc_codegen.functions import model_functions
from lolnmpc_codegen.models import ALL_MODELS
from lolnmpc_codegen.models.rigid_body import F_MAX, GRAVITY

PAPER_INTERVALS = (0.02, 0.04, 0.08)
COLLECTIVE_RANGE = np.linspace(2.0, 53.4, 12)  # N, the lol model's collective thrust range


def thrust_state(model, functions, collective):
    """State and input that hold the rotors at a collective thrust (level, at rest)."""
    p = np.array(model.params.defaults())
    r = np.zeros(17)
    r[3] = 1.0
    r[13:17] = collective / 4
    xref, uref = functions["reference"](r, p)
    return np.array(xref).ravel(), np.array(uref).ravel(), p


def chained_step(functions, x, u, p, dt, substeps):
    """x_next and A = dx_next/dx of ``substeps`` RK4 steps of dt / substeps."""
    a_total = np.eye(len(x))
    for _ in range(substeps):
        x_next, a, _ = functions["step_sens"](x, u, p, dt / substeps)
        a_total = np.array(a) @ a_total
        x = np.array(x_next).ravel()
    return x, a_total


@pytest.mark.parametrize("declare", ALL_MODELS, ids=lambda d: d.__name__)
@pytest.mark.parametrize("dt", PAPER_INTERVALS)
def test_declared_substeps_are_stable_over_the_thrust_range(declare, dt):
    model = declare()
    functions = model_functions(model)
    substeps = math.ceil(dt / model.max_substep - 1e-12)
    for collective in COLLECTIVE_RANGE:
        x, u, p = thrust_state(model, functions, collective)
        _, a = chained_step(functions, x, u, p, dt, substeps)
        radius = max(abs(np.linalg.eigvals(a)))
        assert radius <= 1.0 + 1e-9, f"{model.name}: dt {dt}, {collective:.1f} N: spectral radius {radius}"


def test_one_lol_step_on_the_longest_interval_is_unstable_at_full_thrust():
    # Why lol needs substeps: a single 0.08 s step amplifies the rate/motor mode.
    model = next(declare() for declare in ALL_MODELS if declare.__name__ == "lol_model")
    functions = model_functions(model)
    x, u, p = thrust_state(model, functions, 53.4)
    _, a = chained_step(functions, x, u, p, 0.08, 1)
    assert max(abs(np.linalg.eigvals(a))) > 4.0
    assert model.max_substep < 0.08


def cvodes_reference(model, x, u, p, dt):
    """The exact-to-1e-12 solution of the model ODE over dt (CVODES)."""
    xs, us, ps = model.states.symbol, model.inputs.symbol, model.params.symbol
    ode = {"x": xs, "p": ca.vertcat(us, ps), "ode": model.xdot}
    integrator = ca.integrator("reference", "cvodes", ode, 0.0, dt, {"abstol": 1e-13, "reltol": 1e-13})
    return np.array(integrator(x0=x, p=np.concatenate([u, p]))["xf"]).ravel()


def manoeuvre(model, functions, collective):
    """A hard rate reversal at speed: rolling/pitching/yawing, commanded the other way."""
    x, u, p = thrust_state(model, functions, collective)
    w = model.states.start("w")
    x[w : w + 3] = [2.0, -1.5, 1.0]
    x[model.states.start("v")] = 10.0
    u = u.copy()
    if model.name == "lol":
        u[1:4] = [-3.0, 3.0, -1.0]
    else:
        u = u * np.array([1.15, 0.85, 1.1, 0.9])  # differential thrust
    return x, u, p


def relative_step_error(model, functions, x, u, p, dt, substeps):
    """Error of the step's increment against CVODES, relative to the increment (2-norms)."""
    ours, _ = chained_step(functions, x, u, p, dt, substeps)
    exact = cvodes_reference(model, x, u, p, dt)
    return np.linalg.norm(ours - exact) / np.linalg.norm(exact - x)


@pytest.mark.parametrize("declare", ALL_MODELS, ids=lambda d: d.__name__)
@pytest.mark.parametrize("collective", [2.0, 24.5, 53.4])
def test_declared_substeps_are_accurate_during_a_manoeuvre(declare, collective):
    # Bound: 2 % of the increment over one interval, in a rate reversal at full authority.
    model = declare()
    functions = model_functions(model)
    x, u, p = manoeuvre(model, functions, collective)
    for dt in PAPER_INTERVALS:
        substeps = math.ceil(dt / model.max_substep - 1e-12)
        worst = relative_step_error(model, functions, x, u, p, dt, substeps)
        assert worst < 0.02, f"{model.name} {collective} N dt {dt}: relative step error {worst}"


@pytest.mark.parametrize("declare", ALL_MODELS, ids=lambda d: d.__name__)
def test_step_error_falls_at_fourth_order(declare):
    model = declare()
    functions = model_functions(model)
    x, u, p = manoeuvre(model, functions, 24.5)
    coarse = relative_step_error(model, functions, x, u, p, 0.04, 2)
    fine = relative_step_error(model, functions, x, u, p, 0.04, 4)
    assert fine < coarse / 8, f"{model.name}: halving the substep took the error from {coarse} to {fine}"


def test_hover_reference_is_an_equilibrium_of_every_model(models, functions):
    for name, model in models.items():
        mass = model.params.defaults()[[pr.name for pr in model.params.declared].index("mass")]
        x, u, p = thrust_state(model, functions[name], mass * GRAVITY)
        xdot = np.array(functions[name]["dynamics"](x, u, p)).ravel()
        np.testing.assert_allclose(xdot, 0, atol=1e-12, err_msg=name)


def test_lol_hover_speed_follows_the_thrust_law(lol, functions):
    x, u, _ = thrust_state(lol, functions["lol"], 20.0)
    np.testing.assert_allclose(x[lol.states.start("r") :], np.sqrt(5.0 / F_MAX), rtol=1e-14)
    np.testing.assert_allclose(u[0], np.sqrt(20.0 / (4 * F_MAX)), rtol=1e-14)


LOL_KD_BOUND = 0.0012
"""PX4's roll/pitch D (0.0015) expressed in the lol model's torque units
(the plant's ESC gain and arms scale it by 0.6-0.75): the largest D the
experiments give the model."""


def with_kd(model, p, kd):
    p = p.copy()
    names = [pr.name for pr in model.params.declared]
    p[names.index("kd_x")] = p[names.index("kd_y")] = kd
    return p


@pytest.mark.parametrize("dt", PAPER_INTERVALS)
def test_lol_substeps_stay_stable_and_accurate_with_the_d_term(dt):
    # The D term feeds the rotor speeds' own torque back into their command
    # (a faster rotor mode): the declared substeps must still hold.
    model = next(declare() for declare in ALL_MODELS if declare.__name__ == "lol_model")
    functions = model_functions(model)
    substeps = math.ceil(dt / model.max_substep - 1e-12)
    for collective in COLLECTIVE_RANGE:
        x, u, p = thrust_state(model, functions, collective)
        _, a = chained_step(functions, x, u, with_kd(model, p, LOL_KD_BOUND), dt, substeps)
        radius = max(abs(np.linalg.eigvals(a)))
        assert radius <= 1.0 + 1e-9, f"kd {LOL_KD_BOUND}, dt {dt}, {collective:.1f} N: spectral radius {radius}"
    for collective in (2.0, 24.5, 53.4):
        x, u, p = manoeuvre(model, functions, collective)
        worst = relative_step_error(model, functions, x, u, with_kd(model, p, LOL_KD_BOUND), dt, substeps)
        assert worst < 0.02, f"kd {LOL_KD_BOUND}, {collective} N dt {dt}: relative step error {worst}"
