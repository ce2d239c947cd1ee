"""The paper's first-order motor speed model: rigid body + rotor speeds
following commanded speeds (section "Choice of control inputs")."""

import casadi as ca

from ..symbols import ROTORS, Group, Parameter
from .rigid_body import F_MAX, F_MIN_PARAMETER, ROTOR_THRUST_WEIGHT, RigidBodyBuilder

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
    b = RigidBodyBuilder(
        "motor_speed",
        "first-order rotor speed model: rigid body + normalised rotor speeds (17 states, 4 inputs)",
        extra_states=(Group("omega", ROTORS, "1"),),
        inputs=(Group("omega_c", ROTORS, "1"),),
        extra_params=MOTOR_SPEED_PARAMETERS,
    )
    speed, omega_c, p = b.x["omega"], b.u["omega_c"], b.p
    f_max = p["f_max"]

    def thrust(rotor_speed):
        return f_max * rotor_speed * rotor_speed

    b.dynamics(ca.vertcat(b.rigid_body_derivative(thrust(speed)), (omega_c - speed) / p["k_mot"]))
    b.track()
    b.residual("f", thrust(speed) - thrust(b.states_of(b.xref, "omega")), ROTOR_THRUST_WEIGHT, ROTORS, terminal=True)
    b.residual("f_c", thrust(omega_c) - thrust(b.uref), ROTOR_THRUST_WEIGHT, ROTORS)
    b.input_bounds("omega_c", ca.sqrt(p["f_min"] / f_max), 1.0)
    b.low_level_command(ca.sum1(thrust(omega_c)), b.states_of(b.x1, "w"))
    b.rotor_thrusts(thrust(speed))
    reference_speeds = ca.sqrt(ca.fmax(b.r["f"], 0) / f_max)
    b.rigid_body_reference_map(reference_speeds, reference_speeds)
    b.rigid_body_measurement_map(ca.sqrt(ca.fmax(b.meas["f_esc"], 0) / f_max))
    b.max_substep(MAX_SUBSTEP)
    return b.build()
