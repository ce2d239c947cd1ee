"""models.py: the LoL-NMPC model with PX4's rate-loop D term on a filtered
rate derivative (`lol_d`), declared outside the lolnmpc package with its
public API, over the shared rigid-body builder.

    .venv/bin/python -m lolnmpc_codegen examples/custom_model/models.py --out examples/custom_model/generated

PX4's rate controller differentiates the (filtered) gyro and low-passes the
derivative at IMU_DGYRO_CUTOFF before the D gain acts on it. The paper's lol
model (and its `kd` parameters) differentiates the rate ideally; `lol_d`
adds the filter as three states `dw` (the filtered body-rate derivative),
dw_dot = 2 pi f_c (w_dot - dw), and feeds kd with it. Everything else is
lol's: rigid body, PI(D) rate loop, PX4 mixer, first-order rotor speed.

The reference, measurement and command layouts are the shared ones (the Rust
runtime fixes their sizes, 17 / 20 / 4, and 4 rotors), so the filter state is
estimated from the measurement: dw is set to the rigid body's w_dot at the
measured state and rotor thrusts (the filter's steady state).
"""

import dataclasses
import math

import casadi as ca

from lolnmpc_codegen.geometry import px4_mixer
from lolnmpc_codegen.models.lol import COLLECTIVE_WEIGHT, INTEGRAL_WEIGHT, LOL_PARAMETERS, RATE_COMMAND_WEIGHT
from lolnmpc_codegen.models.rigid_body import RATE_LIMITS, ROTOR_THRUST_WEIGHT, RigidBodyBuilder
from lolnmpc_codegen.symbols import ROTORS, SCALAR, XYZ, Group, Parameter

KD_DEFAULTS = {"kd_x": 0.0015, "kd_y": 0.0015, "kd_z": 0.0}
"""The D gains lol flies (config/tuning/tuned/lol.toml), in the model's normalised units."""

DGYRO_CUTOFF = Parameter(
    "dgyro_cutoff_hz", "Hz", 30.0, "cutoff of the first-order low-pass on the rate derivative (PX4 IMU_DGYRO_CUTOFF, config/vehicle/paper.toml)"
)

AXES = {"kd_x": "roll", "kd_y": "pitch", "kd_z": "yaw"}

LOL_D_PARAMETERS = tuple(
    dataclasses.replace(p, default=KD_DEFAULTS[p.name], description=f"model rate D gain on the low-passed body-rate derivative, {AXES[p.name]}")
    if p.name in KD_DEFAULTS
    else p
    for p in LOL_PARAMETERS
) + (DGYRO_CUTOFF,)

MAX_SUBSTEP = 0.004
"""The filter's time constant at 30 Hz is 5.3 ms: 4 ms RK4 substeps keep
h / tau below 0.8 (RK4 is stable to 2.78 and within 0.1 % of the exponential
per step there); lol's 0.02 s would be unstable."""


def lol_d_model():
    """State p, q, v, w, z (3), r (4), dw (3) = 23; input [t_c, w_c(3)].

    tau_c = kp (w_c - w) + ki z - kd dw, r_c = G [t_c; g (.) tau_c],
    r_dot = (r_c - r) / k_mot, dw_dot = 2 pi f_c (w_dot(x) - dw), f = f_max r (.) r.
    Bounds, residuals and maps are lol's; the mixer-row constraints include
    the filtered D term, as PX4 computes it.
    """
    b = RigidBodyBuilder(
        "lol_d",
        "LoL-NMPC with PX4's D term on a low-passed rate derivative (23 states, 4 inputs)",
        extra_states=(Group("z", XYZ, "rad"), Group("r", ROTORS, "1"), Group("dw", XYZ, "rad/s^2")),
        inputs=(Group("t_c", SCALAR, "1"), Group("w_c", XYZ, "rad/s")),
        extra_params=LOL_D_PARAMETERS,
    )
    x, p = b.x, b.p
    f_max = p["f_max"]
    kp = p.vector("kp_x", "kp_y", "kp_z")
    ki = p.vector("ki_x", "ki_y", "ki_z")
    kd = p.vector("kd_x", "kd_y", "kd_z")
    torque_gain = p.vector("torque_gain_x", "torque_gain_y", "torque_gain_z")
    t_c, w_c = b.u["t_c"], b.u["w_c"]
    speed = x["r"]
    thrusts = f_max * speed * speed
    rigid_body = b.rigid_body_derivative(thrusts)
    w_dot = b.states_of(rigid_body, "w")
    rate_error = w_c - x["w"]
    torque_command = kp * rate_error + ki * x["z"] - kd * x["dw"]
    rotor_command = px4_mixer() @ ca.vertcat(t_c, torque_gain * torque_command)
    cutoff_rad_s = 2 * math.pi * p["dgyro_cutoff_hz"]
    b.dynamics(ca.vertcat(rigid_body, rate_error, (rotor_command - speed) / p["k_mot"], cutoff_rad_s * (w_dot - x["dw"])))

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

    b.constraint("r_c", rotor_command, ca.sqrt(p["f_min"] / f_max), 1.0, ROTORS)
    b.input_bounds("t_c", throttle_of(p["collective_min"]), throttle_of(p["collective_max"]))
    b.input_bounds("w_c", [-limit for limit in RATE_LIMITS], list(RATE_LIMITS))

    b.low_level_command(collective_of(t_c), w_c)
    b.rotor_thrusts(thrusts)
    reference_thrusts = ca.fmax(b.r["f"], 0)
    reference_speeds = ca.sqrt(reference_thrusts / f_max)
    reference_throttle = ca.sqrt(ca.sum1(reference_thrusts) / (4 * f_max))
    b.rigid_body_reference_map(ca.vertcat(ca.DM.zeros(3), reference_speeds, ca.DM.zeros(3)), ca.vertcat(reference_throttle, b.r["w"]))

    rigid = ca.vertcat(*[b.meas[g] for g in ("p", "q", "v", "w")])
    measured_speeds = ca.sqrt(ca.fmax(b.meas["f_esc"], 0) / f_max)
    measured_state = ca.vertcat(rigid, b.meas["i_rate"] / ki, measured_speeds, ca.DM.zeros(3))
    measured_w_dot = ca.substitute(w_dot, x.symbol, measured_state)
    b.rigid_body_measurement_map(ca.vertcat(b.meas["i_rate"] / ki, measured_speeds, measured_w_dot))
    b.max_substep(MAX_SUBSTEP)
    return b.build()


MODELS = [lol_d_model]
