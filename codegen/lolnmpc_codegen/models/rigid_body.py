"""The rigid-body quadrotor builder the paper's four models share: the rigid
body, its parameters, the tracking residual, the rate bounds, the reference,
measurement and command layouts and the hover reference, declared once over
``declare.ModelBuilder``. A model adds its own states, inputs, parameters,
residuals and maps."""

import math

import casadi as ca

from .. import quaternion
from ..declare import ModelBuilder
from ..geometry import NROTORS, allocation_matrix
from ..symbols import BODY_RATES, ROTORS, SCALAR, UNIT_QUATERNION, WXYZ, XYZ, Group, Parameter

GRAVITY = 9.8066

RIGID_BODY_GROUPS = (
    Group("p", XYZ, "m"),
    Group("q", WXYZ, "1", kind=UNIT_QUATERNION),
    Group("v", XYZ, "m/s"),
    Group("w", XYZ, "rad/s", kind=BODY_RATES),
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
    Parameter("max_tilt", "rad", 1.4835, "largest tilt (body z from world up) the tilt residual leaves free, 85 deg (more where the reference tilts more)"),
    Parameter("tilt_margin", "rad", 0.0873, "largest tilt beyond the reference's the tilt residual leaves free where the reference exceeds max_tilt (5 deg)"),
    Parameter("tilt_lookahead", "s", 0.2, "how far ahead (s) the tilt residual extrapolates a roll toward more tilt at the current body rates"),
)

F_MAX = 17.0
"""Default maximum thrust per rotor (N), the paper's NMPC configuration (parameter ``f_max``)."""

F_MIN_PARAMETER = Parameter("f_min", "N", 0.5, "minimum thrust per rotor (input or mixer bound: the rotors never stop)")
"""The per-rotor thrust floor, a runtime parameter like ``f_max``: bounds are
expressions of the parameters (``ModelBuilder.input_bounds``), never numbers
baked from them."""

RATE_LIMITS = (6.0, 6.0, 3.0)
"""Body-rate bounds (rad/s) on x, y, z: the state bounds on w, lol's rate
command bounds and the command's bounds in the IR (what the vehicle accepts)."""

TRACKING_WEIGHTS = {
    "p": (100.0, 100.0, 100.0),
    "att": (26.0, 26.0, 20.0),
    "v": (2.0, 2.0, 2.0),
    "w": (2.0, 2.0, 2.0),
}
"""The paper's state weights (PARAMETERS.md section 3), shared by every model."""

TILT_WEIGHT = 10000.0
"""Weight on the tilt residual (the upright component of body z below what the
limit or the reference allows); zero wherever the limit holds."""

ROTOR_THRUST_WEIGHT = 0.2
"""Weight on each rotor thrust residual (N), the paper's motor thrust weight."""

TYPICAL_THRUST = (0.5, F_MAX)
"""Rotor thrusts (N) the golden points draw for reference and measurement thrusts."""

REFERENCE_GROUPS = RIGID_BODY_GROUPS + (Group("f", ROTORS, "N", typical=TYPICAL_THRUST),)
"""The flat full-state reference every model maps into its own (xref, uref)."""

MEASUREMENT_GROUPS = RIGID_BODY_GROUPS + (
    Group("f_esc", ROTORS, "N", typical=TYPICAL_THRUST),
    Group("i_rate", XYZ, "1", typical=(-0.2, 0.2)),
)
"""What the vehicle reports: rigid-body state, ESC-telemetry thrusts, rate integrator."""

COMMAND_GROUPS = (Group("collective", SCALAR, "N"), Group("w_c", XYZ, "rad/s"))
"""What the vehicle's low-level controller takes: collective thrust, body rates."""


class RigidBodyBuilder(ModelBuilder):
    """A ``ModelBuilder`` with the rigid body declared: states p, q, v, w followed
    by ``extra_states``, the rigid-body parameters followed by ``extra_params``,
    the shared reference and measurement layouts, the hover reference and the
    rate bounds."""

    def __init__(self, name, description, extra_states, inputs, extra_params):
        super().__init__(name, description)
        self.x = self.states(*RIGID_BODY_GROUPS, *extra_states)
        self.u = self.inputs(*inputs)
        params = self.parameters(*RIGID_BODY_PARAMETERS, *extra_params)
        self.r = self.reference(*REFERENCE_GROUPS)
        self.meas = self.measurement(*MEASUREMENT_GROUPS)
        hover_thrust = params["mass"] * params["gravity"] / NROTORS
        self.nominal_reference(ca.vertcat(ca.DM.zeros(3), 1, ca.DM.zeros(9), *[hover_thrust] * NROTORS))
        self.state_bounds("w", [-limit for limit in RATE_LIMITS], list(RATE_LIMITS))

    def rigid_body_derivative(self, rotor_thrusts):
        """[p_dot, q_dot, v_dot, w_dot] of the paper's eq. (quad_dyn) for rotor thrusts f.

        Collective thrust and torques come from the allocation matrix of the
        declared geometry, plus the external torque parameters (the estimate of
        what the rotors do not explain: an offset centre of gravity, a weak
        motor); linear drag acts on the body-frame velocity.
        """
        params, q, v, w = self.p, self.x["q"], self.x["v"], self.x["w"]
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

    def track(self):
        """The tracking residual groups p, att (tilt/yaw split), v, w, stage and terminal."""
        x, xref = self.x, self.xref
        errors = {
            "p": x["p"] - self.states_of(xref, "p"),
            "att": quaternion.attitude_error(x["q"], self.states_of(xref, "q")),
            "v": x["v"] - self.states_of(xref, "v"),
            "w": x["w"] - self.states_of(xref, "w"),
        }
        for name in ("p", "att", "v", "w"):
            self.residual(name, errors[name], TRACKING_WEIGHTS[name], XYZ, terminal=True)
        self.residual("tilt", self.tilt_excess(), TILT_WEIGHT, terminal=True)

    def tilt_excess(self):
        """How far body z's world-up component b = 1 - 2 (q_x^2 + q_y^2) (the
        cosine of the tilt), looked ahead, falls below the cosine of the tilt
        allowed: a soft upright constraint, zero (with a zero Jacobian) wherever
        the limit holds.

        Looked ahead: b + tilt_lookahead min(0, db/dt), with db/dt = e3' R (w x e3),
        extrapolates a roll toward more tilt (never away from it) by about the
        low-level rate loop's response time, so the residual brakes the roll
        before the limit; a controller whose model has no rate loop (standard)
        plans to stop a roll at once, and the vehicle overshoots by the loop's
        lag.

        Allowed: max_tilt, or where the reference's own looked-ahead tilt
        exceeds it (CPC solutions fly inverted), the reference's plus its excess
        over max_tilt, at most tilt_margin more: the residual keeps the
        vehicle from overshooting the reference's roll, not from following it.
        A penalty, not a path constraint, so that a state tipped beyond the
        limit (node 0 is the measurement) never makes the QP infeasible.
        """
        p = self.p

        def upright_ahead(q, w):
            rotation = quaternion.rotation_matrix(q)
            rate = rotation[2, 0] * w[1] - rotation[2, 1] * w[0]
            return rotation[2, 2] + p["tilt_lookahead"] * ca.fmin(0, rate)

        vehicle = upright_ahead(self.x["q"], self.x["w"])
        reference = upright_ahead(self.states_of(self.xref, "q"), self.states_of(self.xref, "w"))
        reference_tilt = ca.acos(ca.fmin(1, ca.fmax(-1, reference)))
        beyond = ca.fmax(0, reference_tilt - p["max_tilt"])
        allowed = ca.fmin(math.pi, ca.fmax(p["max_tilt"], reference_tilt + ca.fmin(p["tilt_margin"], beyond)))
        return ca.fmax(0, ca.cos(allowed) - vehicle)

    def rigid_body_reference_map(self, xref_tail, uref):
        """xref = the reference's rigid-body part followed by ``xref_tail``; uref."""
        rigid = ca.vertcat(*[self.r[group.name] for group in RIGID_BODY_GROUPS])
        self.reference_map(ca.vertcat(rigid, xref_tail), uref)

    def rigid_body_measurement_map(self, x_tail):
        """The state = the measurement's rigid-body part followed by ``x_tail``."""
        rigid = ca.vertcat(*[self.meas[group.name] for group in RIGID_BODY_GROUPS])
        self.measurement_map(ca.vertcat(rigid, x_tail))

    def low_level_command(self, collective, rates):
        """The command: collective thrust (N) and body rates (rad/s) within the rate limits."""
        self.command(
            ca.vertcat(collective, rates),
            *COMMAND_GROUPS,
            bounds={"w_c": ([-limit for limit in RATE_LIMITS], list(RATE_LIMITS))},
        )


assert NROTORS == len(ROTORS)
