"""The paper's first-order motor force model: rigid body + rotor thrusts
following commanded thrusts (section "Choice of control inputs")."""

import casadi as ca

from ..model import Bound, Model
from ..symbols import ROTORS, Group, Layout, Parameter, Parameters
from .common import (
    F_MAX,
    F_MIN_PARAMETER,
    MEASUREMENT,
    REFERENCE,
    RIGID_BODY_GROUPS,
    RIGID_BODY_PARAMETERS,
    ROTOR_THRUST_WEIGHT,
    rate_bounds,
    rigid_body_derivative,
    rigid_body_measurement,
    rigid_body_reference,
    tracking_residual,
    vector_residual,
)

MOTOR_FORCE_PARAMETERS = (
    Parameter("k_mot_f", "s", 0.05, "first-order rotor thrust time constant"),
    F_MIN_PARAMETER,
    Parameter("f_max", "N", F_MAX, "maximum commanded thrust per rotor (input bound)"),
)

MAX_SUBSTEP = 0.04
"""The motor pole (-1/k = -20/s) is stable under RK4 even at 0.08 s, but one
0.08 s step misses 8 % of a manoeuvre's increment; 0.04 s substeps stay within
1 % (codegen/tests/test_stability.py)."""


def motor_force_model():
    """State p, q, v, w, f (4, rotor thrusts N) = 17; input f_c (4, N).

    f_dot = (f_c - f) / k_mot_f. Command: collective thrust sum(f_c,0) and the
    body rate at node 1.
    """
    states = Layout("x", RIGID_BODY_GROUPS + (Group("f", ROTORS, "N"),))
    inputs = Layout("u", (Group("f_c", ROTORS, "N"),))
    params = Parameters(RIGID_BODY_PARAMETERS + MOTOR_FORCE_PARAMETERS)
    x, u, p = states.symbol, inputs.symbol, params
    xref = ca.SX.sym("xref", states.size)
    uref = ca.SX.sym("uref", inputs.size)
    x1 = ca.SX.sym("x1", states.size)
    r = REFERENCE.symbol
    meas = MEASUREMENT.symbol

    thrusts = states["f"]
    tracking = tracking_residual(states, x, xref)
    state_terms = tracking + vector_residual("f", thrusts - states.of(xref, "f"), ROTOR_THRUST_WEIGHT)
    input_terms = vector_residual("f_c", u - uref, ROTOR_THRUST_WEIGHT)
    return Model(
        name="motor_force",
        description="first-order rotor thrust model: rigid body + rotor thrusts (17 states, 4 inputs)",
        states=states,
        inputs=inputs,
        params=params,
        xdot=ca.vertcat(rigid_body_derivative(states, p, thrusts), (u - thrusts) / p["k_mot_f"]),
        xref=xref,
        uref=uref,
        residual=state_terms + input_terms,
        terminal_residual=state_terms,
        constraints=ca.SX(0, 1),
        constraint_bounds=[],
        input_bounds=[Bound(p["f_min"], p["f_max"])] * inputs.size,
        state_bounds=rate_bounds(states),
        x1=x1,
        command=ca.vertcat(ca.sum1(u), states.of(x1, "w")),
        rotor_thrusts=thrusts,
        reference=r,
        reference_state=rigid_body_reference(states, r, REFERENCE.of(r, "f")),
        reference_input=REFERENCE.of(r, "f"),
        measurement=meas,
        state_from_measurement=ca.vertcat(rigid_body_measurement(meas), MEASUREMENT.of(meas, "f_esc")),
        max_substep=MAX_SUBSTEP,
    )
