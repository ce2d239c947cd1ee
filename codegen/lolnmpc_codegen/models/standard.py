"""The paper's standard NMPC model: rigid body driven directly by rotor thrusts."""

import casadi as ca

from ..symbols import ROTORS, Group, Parameter
from .rigid_body import F_MAX, F_MIN_PARAMETER, ROTOR_THRUST_WEIGHT, RigidBodyBuilder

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
    b = RigidBodyBuilder(
        "standard",
        "standard NMPC: rigid body, rotor thrust inputs (13 states, 4 inputs)",
        extra_states=(),
        inputs=(Group("f", ROTORS, "N"),),
        extra_params=STANDARD_PARAMETERS,
    )
    f, p = b.u["f"], b.p
    b.dynamics(b.rigid_body_derivative(f))
    b.track()
    b.residual("f", f - b.uref, ROTOR_THRUST_WEIGHT, ROTORS)
    b.input_bounds("f", p["f_min"], p["f_max"])
    b.low_level_command(ca.sum1(f), b.states_of(b.x1, "w"))
    b.rotor_thrusts(f)
    b.rigid_body_reference_map(ca.SX(0, 1), b.r["f"])
    b.rigid_body_measurement_map(ca.SX(0, 1))
    b.max_substep(MAX_SUBSTEP)
    return b.build()
