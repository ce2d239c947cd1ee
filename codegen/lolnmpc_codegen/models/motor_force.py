"""The paper's first-order motor force model: rigid body + rotor thrusts
following commanded thrusts (section "Choice of control inputs")."""

import casadi as ca

from ..symbols import ROTORS, Group, Parameter
from .rigid_body import F_MAX, F_MIN_PARAMETER, ROTOR_THRUST_WEIGHT, RigidBodyBuilder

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
    b = RigidBodyBuilder(
        "motor_force",
        "first-order rotor thrust model: rigid body + rotor thrusts (17 states, 4 inputs)",
        extra_states=(Group("f", ROTORS, "N"),),
        inputs=(Group("f_c", ROTORS, "N"),),
        extra_params=MOTOR_FORCE_PARAMETERS,
    )
    thrusts, f_c, p = b.x["f"], b.u["f_c"], b.p
    b.dynamics(ca.vertcat(b.rigid_body_derivative(thrusts), (f_c - thrusts) / p["k_mot_f"]))
    b.track()
    b.residual("f", thrusts - b.states_of(b.xref, "f"), ROTOR_THRUST_WEIGHT, ROTORS, terminal=True)
    b.residual("f_c", f_c - b.uref, ROTOR_THRUST_WEIGHT, ROTORS)
    b.input_bounds("f_c", p["f_min"], p["f_max"])
    b.low_level_command(ca.sum1(f_c), b.states_of(b.x1, "w"))
    b.rotor_thrusts(thrusts)
    b.rigid_body_reference_map(b.r["f"], b.r["f"])
    b.rigid_body_measurement_map(b.meas["f_esc"])
    b.max_substep(MAX_SUBSTEP)
    return b.build()
