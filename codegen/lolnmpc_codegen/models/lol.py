"""The LoL-NMPC model: rigid body + state-space PI(D) rate controller + PX4 mixer +
first-order normalised rotor speed (the paper's section "Proposed LoL-NMPC
Methodology")."""

import casadi as ca

from ..geometry import px4_mixer
from ..model import Bound, Model, ResidualTerm
from ..symbols import ROTORS, SCALAR, XYZ, Group, Layout, Parameter, Parameters
from .common import (
    F_MAX,
    F_MIN_PARAMETER,
    MEASUREMENT,
    REFERENCE,
    RATE_LIMITS,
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
    states = Layout(
        "x",
        RIGID_BODY_GROUPS + (Group("z", XYZ, "rad"), Group("r", ROTORS, "1")),
    )
    inputs = Layout("u", (Group("t_c", SCALAR, "1"), Group("w_c", XYZ, "rad/s")))
    params = Parameters(RIGID_BODY_PARAMETERS + LOL_PARAMETERS)
    x, u, p = states.symbol, inputs.symbol, params
    xref = ca.SX.sym("xref", states.size)
    uref = ca.SX.sym("uref", inputs.size)
    x1 = ca.SX.sym("x1", states.size)
    r = REFERENCE.symbol
    meas = MEASUREMENT.symbol

    f_max = p["f_max"]
    kp = p.vector("kp_x", "kp_y", "kp_z")
    ki = p.vector("ki_x", "ki_y", "ki_z")
    kd = p.vector("kd_x", "kd_y", "kd_z")
    t_c, w_c = inputs["t_c"], inputs["w_c"]
    speed = states["r"]
    thrusts = f_max * speed * speed
    rigid_body = rigid_body_derivative(states, p, thrusts)
    rate_error = w_c - states["w"]
    torque_command = kp * rate_error + ki * states["z"] - kd * states.of(rigid_body, "w")
    torque_gain = p.vector("torque_gain_x", "torque_gain_y", "torque_gain_z")
    rotor_command = px4_mixer() @ ca.vertcat(t_c, torque_gain * torque_command)
    xdot = ca.vertcat(
        rigid_body,
        rate_error,
        (rotor_command - speed) / p["k_mot"],
    )

    def thrusts_of(vector):
        rotor_speed = states.of(vector, "r")
        return f_max * rotor_speed * rotor_speed

    def collective_of(throttle):
        return 4 * f_max * throttle * throttle

    state_terms = tracking_residual(states, x, xref)
    state_terms += vector_residual("z", states["z"] - states.of(xref, "z"), INTEGRAL_WEIGHT, XYZ)
    state_terms += vector_residual("f", thrusts - thrusts_of(xref), ROTOR_THRUST_WEIGHT)
    input_terms = [
        ResidualTerm("collective", collective_of(t_c) - collective_of(inputs.of(uref, "t_c")), COLLECTIVE_WEIGHT)
    ]
    input_terms += vector_residual("w_c", w_c - inputs.of(uref, "w_c"), RATE_COMMAND_WEIGHT, XYZ)

    reference_thrusts = ca.fmax(REFERENCE.of(r, "f"), 0)
    reference_speeds = ca.sqrt(reference_thrusts / f_max)
    reference_throttle = ca.sqrt(ca.sum1(reference_thrusts) / (4 * f_max))

    # No bounds on z: it is estimated as PX4's integrator over the model's ki
    # (z = I / ki), so the paper configuration's |z| <= 1 would bound PX4's
    # integral torque to |ki| (0.0044) and make the QP infeasible whenever the
    # measured integrator exceeds it; PX4 limits its integrator itself (INT_LIM).
    state_bounds = rate_bounds(states)
    min_speed = ca.sqrt(p["f_min"] / f_max)

    def throttle_of(collective):
        return ca.sqrt(collective / (4 * f_max))

    return Model(
        name="lol",
        description="LoL-NMPC: rigid body + PI rate controller + PX4 mixer + first-order rotor speed (20 states, 4 inputs)",
        states=states,
        inputs=inputs,
        params=params,
        xdot=xdot,
        xref=xref,
        uref=uref,
        residual=state_terms + input_terms,
        terminal_residual=state_terms,
        constraints=rotor_command,
        constraint_bounds=[Bound(min_speed, 1.0)] * 4,
        input_bounds=[Bound(throttle_of(p["collective_min"]), throttle_of(p["collective_max"]))]
        + [Bound(-l, l) for l in RATE_LIMITS],
        state_bounds=state_bounds,
        x1=x1,
        command=ca.vertcat(collective_of(t_c), w_c),
        rotor_thrusts=thrusts,
        reference=r,
        reference_state=rigid_body_reference(states, r, ca.vertcat(ca.DM.zeros(3), reference_speeds)),
        reference_input=ca.vertcat(reference_throttle, REFERENCE.of(r, "w")),
        measurement=meas,
        state_from_measurement=ca.vertcat(
            rigid_body_measurement(meas),
            MEASUREMENT.of(meas, "i_rate") / ki,
            ca.sqrt(ca.fmax(MEASUREMENT.of(meas, "f_esc"), 0) / f_max),
        ),
        max_substep=MAX_SUBSTEP,
    )
