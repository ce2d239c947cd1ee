"""The paper's first-order motor speed model: rigid body + rotor speeds
following commanded speeds (section "Choice of control inputs")."""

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

MOTOR_SPEED_PARAMETERS = (
    Parameter("k_mot", "s", 0.05, "first-order rotor speed time constant"),
    Parameter("f_max", "N", F_MAX, "thrust at normalised rotor speed 1 (c_f of f = c_f Omega^2)"),
    F_MIN_PARAMETER,
)

MAX_SUBSTEP = 0.04
"""The motor pole (-1/k = -20/s) is stable under RK4 even at 0.08 s, but one
0.08 s step misses 8 % of a manoeuvre's increment; 0.04 s substeps stay within
1 % (codegen/tests/test_stability.py)."""


def motor_speed_model():
    """State p, q, v, w, Omega (4, normalised rotor speed) = 17; input Omega_c (4).

    Omega_dot = (Omega_c - Omega) / k_mot, f = f_max Omega^2 (rotor speed
    normalised by its maximum, so c_f = f_max). Command: collective thrust of
    the commanded speeds, sum f_max Omega_c^2, and the body rate at node 1.
    """
    states = Layout("x", RIGID_BODY_GROUPS + (Group("omega", ROTORS, "1"),))
    inputs = Layout("u", (Group("omega_c", ROTORS, "1"),))
    params = Parameters(RIGID_BODY_PARAMETERS + MOTOR_SPEED_PARAMETERS)
    x, u, p = states.symbol, inputs.symbol, params
    xref = ca.SX.sym("xref", states.size)
    uref = ca.SX.sym("uref", inputs.size)
    x1 = ca.SX.sym("x1", states.size)
    r = REFERENCE.symbol
    meas = MEASUREMENT.symbol
    f_max = p["f_max"]

    def thrust(speed):
        return f_max * speed * speed

    speed = states["omega"]
    tracking = tracking_residual(states, x, xref)
    state_terms = tracking + vector_residual("f", thrust(speed) - thrust(states.of(xref, "omega")), ROTOR_THRUST_WEIGHT)
    input_terms = vector_residual("f_c", thrust(u) - thrust(uref), ROTOR_THRUST_WEIGHT)
    reference_speeds = ca.sqrt(ca.fmax(REFERENCE.of(r, "f"), 0) / f_max)
    min_speed = ca.sqrt(p["f_min"] / f_max)
    return Model(
        name="motor_speed",
        description="first-order rotor speed model: rigid body + normalised rotor speeds (17 states, 4 inputs)",
        states=states,
        inputs=inputs,
        params=params,
        xdot=ca.vertcat(rigid_body_derivative(states, p, thrust(speed)), (u - speed) / p["k_mot"]),
        xref=xref,
        uref=uref,
        residual=state_terms + input_terms,
        terminal_residual=state_terms,
        constraints=ca.SX(0, 1),
        constraint_bounds=[],
        input_bounds=[Bound(min_speed, 1.0)] * inputs.size,
        state_bounds=rate_bounds(states),
        x1=x1,
        command=ca.vertcat(ca.sum1(thrust(u)), states.of(x1, "w")),
        rotor_thrusts=thrust(speed),
        reference=r,
        reference_state=rigid_body_reference(states, r, reference_speeds),
        reference_input=reference_speeds,
        measurement=meas,
        state_from_measurement=ca.vertcat(
            rigid_body_measurement(meas), ca.sqrt(ca.fmax(MEASUREMENT.of(meas, "f_esc"), 0) / f_max)
        ),
        max_substep=MAX_SUBSTEP,
    )
