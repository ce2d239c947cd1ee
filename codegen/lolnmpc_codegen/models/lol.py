"""The LoL-NMPC model: rigid body + state-space PI(D) rate controller + PX4 mixer +
first-order normalised rotor speed (the paper's section "Proposed LoL-NMPC
Methodology")."""

import casadi as ca

from ..geometry import px4_mixer
from ..symbols import ROTORS, SCALAR, XYZ, Group, Parameter
from .rigid_body import F_MAX, F_MIN_PARAMETER, RATE_LIMITS, ROTOR_THRUST_WEIGHT, RigidBodyBuilder

LOL_PARAMETERS = (
    Parameter("kp_x", "1/(rad/s)", 0.060, "model rate P gain, roll"),
    Parameter("kp_y", "1/(rad/s)", 0.060, "model rate P gain, pitch"),
    Parameter("kp_z", "1/(rad/s)", 0.14, "model rate P gain, yaw"),
    Parameter("ki_x", "1/rad", 0.0044, "model rate I gain, roll"),
    Parameter("ki_y", "1/rad", 0.0044, "model rate I gain, pitch"),
    Parameter("ki_z", "1/rad", 0.03, "model rate I gain, yaw"),
    Parameter("kd_x", "1/(rad/s^2)", 0.0, "model rate D gain on the body-rate derivative, roll (0: the paper's PI)", scale=0.002),
    Parameter("kd_y", "1/(rad/s^2)", 0.0, "model rate D gain on the body-rate derivative, pitch (0: the paper's PI)", scale=0.002),
    Parameter("kd_z", "1/(rad/s^2)", 0.0, "model rate D gain on the body-rate derivative, yaw (0: the paper's PI)", scale=0.002),
    Parameter("torque_gain_x", "1", 1.0, "plant rotor-speed change per unit of PX4 roll torque, in model units (1: the paper's model)"),
    Parameter("torque_gain_y", "1", 1.0, "plant rotor-speed change per unit of PX4 pitch torque, in model units (1: the paper's model)"),
    Parameter("torque_gain_z", "1", 1.0, "plant rotor-speed change per unit of PX4 yaw torque, in model units (1: the paper's model)"),
    Parameter("k_mot", "s", 0.05, "first-order rotor speed time constant"),
    Parameter("f_max", "N", F_MAX, "model thrust per rotor at normalised speed 1"),
    F_MIN_PARAMETER,
    Parameter("collective_min", "N", 2.0, "minimum collective thrust command (throttle bound)"),
    Parameter("collective_max", "N", 53.4, "maximum collective thrust command (throttle bound)"),
)

INTEGRAL_WEIGHT = 0.02
COLLECTIVE_WEIGHT = 0.2
RATE_COMMAND_WEIGHT = 12.0

MAX_SUBSTEP = 0.02
"""One RK4 step on 0.08 s makes the rate/motor loop grow above ~18 N collective
(x4.4 per interval at 53.4 N); 0.04 s substeps are stable but miss up to 11 % of
a hard rate reversal's increment; 0.02 s substeps are stable and within 1 %
over 2 - 53.4 N (codegen/tests/test_stability.py)."""


def lol_model():
    """State p, q, v, w, z (3), r (4) = 20; input [t_c, w_c(3)].

    The rate controller works on e = w_c - w with z_dot = e and normalised
    torque tau_c = kp e + ki z - kd w_dot; PX4's mixer G maps [t_c, tau_c]
    to the rotor speed commands r_c (normalised speed == throttle, no
    clipping in the model: the mixer rows are constrained instead);
    r_dot = (r_c - r) / k_mot and f = f_max r (.) r.

    The torque gains g scale PX4's normalised torque into the model's rotor
    speeds, r_c = G [t_c; g (.) tau_c]: one unit of PX4 torque moves the
    plant's rotors by its ESC gain, and the model's rotors (another f_max,
    other arms) must turn the model's rigid body as the plant's turn the
    plant (`src/ident/px4_gains.rs` derives g from a vehicle file). With
    that g the gains are PX4's own and z = I / ki is PX4's integral exactly;
    with g = 1 (the paper's model) the gains absorb the scale, and the
    integrator estimate I / ki is off by it.

    The D term is PX4's: it acts on the derivative of the measured rate, not
    on the error. With rotor speeds as states, w_dot = J^-1 (tau(r) + tau_ext
    - w x J w) is a function of the state (the rigid body's own w_dot), so it
    closes no algebraic loop. kd = 0 (the default) is the paper's PI model
    exactly.

    The path constraints h = r_c = G [t_c; g (.) (kp (w_c - w) + ki z - kd w_dot)]
    include the ki z and kd terms (what the low-level controller really
    computes; the paper's C matrix omits the integral), bounded by
    [sqrt(f_min / f_max), 1]; the throttle by the collective limits,
    [sqrt(collective_min / (4 f_max)), sqrt(collective_max / (4 f_max))].
    Every bound is an expression of the parameters, so it follows f_max and
    the limits at run time.
    """
    b = RigidBodyBuilder(
        "lol",
        "LoL-NMPC: rigid body + PI rate controller + PX4 mixer + first-order rotor speed (20 states, 4 inputs)",
        extra_states=(Group("z", XYZ, "rad"), Group("r", ROTORS, "1")),
        inputs=(Group("t_c", SCALAR, "1"), Group("w_c", XYZ, "rad/s")),
        extra_params=LOL_PARAMETERS,
    )
    x, p = b.x, b.p
    f_max = p["f_max"]
    kp = p.vector("kp_x", "kp_y", "kp_z")
    ki = p.vector("ki_x", "ki_y", "ki_z")
    kd = p.vector("kd_x", "kd_y", "kd_z")
    t_c, w_c = b.u["t_c"], b.u["w_c"]
    speed = x["r"]
    thrusts = f_max * speed * speed
    rigid_body = b.rigid_body_derivative(thrusts)
    rate_error = w_c - x["w"]
    torque_command = kp * rate_error + ki * x["z"] - kd * b.states_of(rigid_body, "w")
    torque_gain = p.vector("torque_gain_x", "torque_gain_y", "torque_gain_z")
    rotor_command = px4_mixer() @ ca.vertcat(t_c, torque_gain * torque_command)
    b.dynamics(ca.vertcat(rigid_body, rate_error, (rotor_command - speed) / p["k_mot"]))

    def thrusts_of(vector):
        rotor_speed = b.states_of(vector, "r")
        return f_max * rotor_speed * rotor_speed

    def collective_of(throttle):
        return 4 * f_max * throttle * throttle

    def throttle_of(collective):
        return ca.sqrt(collective / (4 * f_max))

    b.track()
    b.residual("z", x["z"] - b.states_of(b.xref, "z"), INTEGRAL_WEIGHT, XYZ, terminal=True)
    b.residual("f", thrusts - thrusts_of(b.xref), ROTOR_THRUST_WEIGHT, ROTORS, terminal=True)
    b.residual("collective", collective_of(t_c) - collective_of(b.inputs_of(b.uref, "t_c")), COLLECTIVE_WEIGHT)
    b.residual("w_c", w_c - b.inputs_of(b.uref, "w_c"), RATE_COMMAND_WEIGHT, XYZ)

    # No bounds on z: it is estimated as PX4's integrator over the model's ki
    # (z = I / ki), so the paper configuration's |z| <= 1 would bound PX4's
    # integral torque to |ki| (0.0044) and make the QP infeasible whenever the
    # measured integrator exceeds it; PX4 limits its integrator itself (INT_LIM).
    b.constraint("r_c", rotor_command, ca.sqrt(p["f_min"] / f_max), 1.0, ROTORS)
    b.input_bounds("t_c", throttle_of(p["collective_min"]), throttle_of(p["collective_max"]))
    b.input_bounds("w_c", [-limit for limit in RATE_LIMITS], list(RATE_LIMITS))

    b.low_level_command(collective_of(t_c), w_c)
    b.rotor_thrusts(thrusts)
    reference_thrusts = ca.fmax(b.r["f"], 0)
    reference_speeds = ca.sqrt(reference_thrusts / f_max)
    reference_throttle = ca.sqrt(ca.sum1(reference_thrusts) / (4 * f_max))
    b.rigid_body_reference_map(ca.vertcat(ca.DM.zeros(3), reference_speeds), ca.vertcat(reference_throttle, b.r["w"]))
    b.rigid_body_measurement_map(
        ca.vertcat(b.meas["i_rate"] / ki, ca.sqrt(ca.fmax(b.meas["f_esc"], 0) / f_max))
    )
    b.max_substep(MAX_SUBSTEP)
    return b.build()
