"""The paper's standard NMPC model: rigid body driven directly by rotor thrusts."""

import casadi as ca

from ..model import Bound, Model
from ..symbols import ROTORS, Group, Layout, Parameter, Parameters
from .common import (
    F_MAX,
    F_MIN_PARAMETER,
    REFERENCE,
    MEASUREMENT,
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

STANDARD_PARAMETERS = (
    F_MIN_PARAMETER,
    Parameter("f_max", "N", F_MAX, "maximum thrust per rotor (input bound)"),
)

MAX_SUBSTEP = 0.08
"""The rigid body has no fast mode: one RK4 step covers the paper's longest interval."""


def standard_model():
    """State p, q, v, w (13); input the four rotor thrusts f (N), PX4 order.

    The command sent is the predicted body rate at node 1 and the collective
    thrust of the first input, sum(f_0) (the paper's section "Choice of
    control inputs").
    """
    states = Layout("x", RIGID_BODY_GROUPS)
    inputs = Layout("u", (Group("f", ROTORS, "N"),))
    params = Parameters(RIGID_BODY_PARAMETERS + STANDARD_PARAMETERS)
    x, u, p = states.symbol, inputs.symbol, params
    xref = ca.SX.sym("xref", states.size)
    uref = ca.SX.sym("uref", inputs.size)
    x1 = ca.SX.sym("x1", states.size)
    r = REFERENCE.symbol
    meas = MEASUREMENT.symbol

    tracking = tracking_residual(states, x, xref)
    return Model(
        name="standard",
        description="standard NMPC: rigid body, rotor thrust inputs (13 states, 4 inputs)",
        states=states,
        inputs=inputs,
        params=params,
        xdot=rigid_body_derivative(states, p, u),
        xref=xref,
        uref=uref,
        residual=tracking + vector_residual("f", u - uref, ROTOR_THRUST_WEIGHT),
        terminal_residual=tracking,
        constraints=ca.SX(0, 1),
        constraint_bounds=[],
        input_bounds=[Bound(p["f_min"], p["f_max"])] * inputs.size,
        state_bounds=rate_bounds(states),
        x1=x1,
        command=ca.vertcat(ca.sum1(u), states.of(x1, "w")),
        rotor_thrusts=u,
        reference=r,
        reference_state=rigid_body_reference(states, r, ca.SX(0, 1)),
        reference_input=REFERENCE.of(r, "f"),
        measurement=meas,
        state_from_measurement=rigid_body_measurement(meas),
        max_substep=MAX_SUBSTEP,
    )
