"""What the four models share: the rigid body, its parameters, the tracking
residual, the reference and measurement layouts, default weights and bounds."""

import casadi as ca

from .. import quaternion
from ..geometry import NROTORS, allocation_matrix
from ..model import Bound, ResidualTerm
from ..symbols import ROTORS, WXYZ, XYZ, Group, Layout, Parameter

GRAVITY = 9.8066

RIGID_BODY_GROUPS = (
    Group("p", XYZ, "m"),
    Group("q", WXYZ, "1"),
    Group("v", XYZ, "m/s"),
    Group("w", XYZ, "rad/s"),
)
"""Position (world ENU), attitude (body FLU to world), velocity (world), body rates (FLU)."""

RIGID_BODY_PARAMETERS = (
    Parameter("mass", "kg", 1.21, "vehicle mass (1.178 kg frame + 4 x 8 g props)"),
    Parameter("inertia_x", "kg m^2", 0.007, "principal inertia about body x"),
    Parameter("inertia_y", "kg m^2", 0.007, "principal inertia about body y"),
    Parameter("inertia_z", "kg m^2", 0.010, "principal inertia about body z"),
    Parameter("drag_x", "N s/m", 0.38, "linear body drag coefficient along body x (NMPC config)"),
    Parameter("drag_y", "N s/m", 0.47, "linear body drag coefficient along body y (NMPC config)"),
    Parameter("drag_z", "N s/m", 1.5, "linear body drag coefficient along body z (NMPC config)"),
    Parameter("arm_x", "m", 0.15, "rotor offset along body x (NMPC config; vehicle 0.095)"),
    Parameter("arm_y", "m", 0.15, "rotor offset along body y (NMPC config; vehicle 0.117)"),
    Parameter("kappa", "m", 0.012, "rotor yaw torque per unit thrust"),
    Parameter("gravity", "m/s^2", GRAVITY, "gravitational acceleration (world -z)"),
    Parameter("dist_torque_x", "N m", 0.0, "external body torque about body x (a disturbance estimate, updated per tick)"),
    Parameter("dist_torque_y", "N m", 0.0, "external body torque about body y (a disturbance estimate, updated per tick)"),
    Parameter("dist_torque_z", "N m", 0.0, "external body torque about body z (a disturbance estimate, updated per tick)"),
)

F_MAX = 17.0
"""Default maximum thrust per rotor (N), the paper's NMPC configuration (parameter ``f_max``)."""

F_MIN_PARAMETER = Parameter("f_min", "N", 0.5, "minimum thrust per rotor (input or mixer bound: the rotors never stop)")
"""The per-rotor thrust floor, a runtime parameter like ``f_max``: bounds are
expressions of the parameters (``Model.input_bounds``), never numbers baked
from them."""

RATE_LIMITS = (6.0, 6.0, 3.0)
"""Body-rate bounds (rad/s) on x, y, z."""

TRACKING_WEIGHTS = {
    "p": (100.0, 100.0, 100.0),
    "att": (26.0, 26.0, 20.0),
    "v": (2.0, 2.0, 2.0),
    "w": (2.0, 2.0, 2.0),
}
"""The paper's state weights (PARAMETERS.md section 3), shared by every model."""

ROTOR_THRUST_WEIGHT = 0.2
"""Weight on each rotor thrust residual (N), the paper's motor thrust weight."""

REFERENCE = Layout(
    "r",
    RIGID_BODY_GROUPS + (Group("f", ROTORS, "N"),),
)
"""The flat full-state reference every model maps into its own (xref, uref)."""

MEASUREMENT = Layout(
    "meas",
    RIGID_BODY_GROUPS + (Group("f_esc", ROTORS, "N"), Group("i_rate", XYZ, "1")),
)
"""What the vehicle reports: rigid-body state, ESC-telemetry thrusts, rate integrator."""


def rigid_body_derivative(states, params, rotor_thrusts):
    """[p_dot, q_dot, v_dot, w_dot] of the paper's eq. (quad_dyn) for rotor thrusts f.

    Collective thrust and torques come from the allocation matrix of the
    declared geometry, plus the external torque parameters (the estimate of
    what the rotors do not explain: an offset centre of gravity, a weak
    motor); linear drag acts on the body-frame velocity.
    """
    q = states["q"]
    v = states["v"]
    w = states["w"]
    wrench = allocation_matrix(params["arm_x"], params["arm_y"], params["kappa"]) @ rotor_thrusts
    collective, torque = wrench[0], wrench[1:4]
    rotation = quaternion.rotation_matrix(q)
    v_body = rotation.T @ v
    drag = -params.vector("drag_x", "drag_y", "drag_z") * v_body
    body_force = ca.vertcat(0, 0, collective) + drag
    gravity = ca.vertcat(0, 0, -params["gravity"])
    inertia = params.vector("inertia_x", "inertia_y", "inertia_z")
    external = params.vector("dist_torque_x", "dist_torque_y", "dist_torque_z")
    w_dot = (torque + external - ca.cross(w, inertia * w)) / inertia
    return ca.vertcat(
        v,
        quaternion.derivative(q, w),
        rotation @ body_force / params["mass"] + gravity,
        w_dot,
    )


def tracking_residual(states, x, xref):
    """Residual terms p, att (tilt/yaw split), v, w of state x against xref."""
    errors = {
        "p": states.of(x, "p") - states.of(xref, "p"),
        "att": quaternion.attitude_error(states.of(x, "q"), states.of(xref, "q")),
        "v": states.of(x, "v") - states.of(xref, "v"),
        "w": states.of(x, "w") - states.of(xref, "w"),
    }
    return [
        ResidualTerm(f"{name}_{axis}", errors[name][i], TRACKING_WEIGHTS[name][i])
        for name in ("p", "att", "v", "w")
        for i, axis in enumerate(XYZ)
    ]


def vector_residual(prefix, error, weight, suffixes=ROTORS):
    """One residual term per component of ``error``, named ``<prefix>_<suffix>``."""
    return [ResidualTerm(f"{prefix}_{suffix}", error[i], weight) for i, suffix in enumerate(suffixes)]


def rate_bounds(states):
    """Body-rate bounds as state-component bounds."""
    names = states.names()
    return {name: Bound(-limit, limit) for name, limit in zip([n for n in names if n.startswith("w_")], RATE_LIMITS)}


def rigid_body_reference(states, r, xref_tail):
    """xref from the flat reference: its rigid-body part followed by ``xref_tail``."""
    rigid = ca.vertcat(*[REFERENCE.of(r, group.name) for group in RIGID_BODY_GROUPS])
    return ca.vertcat(rigid, xref_tail)


def rigid_body_measurement(meas):
    """The rigid-body part of the measurement."""
    return ca.vertcat(*[MEASUREMENT.of(meas, group.name) for group in RIGID_BODY_GROUPS])


def collective_rotor_thrust(f):
    """Sum of the rotor thrusts."""
    return ca.sum1(f)


assert NROTORS == len(ROTORS)
