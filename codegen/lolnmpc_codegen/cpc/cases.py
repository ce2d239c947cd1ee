"""The six CPC cases: waypoint sequences of the paper's shapes, thrust limits,
vehicle parameters and body-rate bounds."""

import math
from dataclasses import dataclass

import numpy as np

from ..models.rigid_body import GRAVITY

VEHICLE = {
    "mass": 1.21,
    "inertia_x": 0.007,
    "inertia_y": 0.007,
    "inertia_z": 0.010,
    "drag_x": 0.28,
    "drag_y": 0.35,
    "drag_z": 0.70,
    "arm_x": 0.095,
    "arm_y": 0.117,
    "kappa": 0.012,
    "gravity": GRAVITY,
    "dist_torque_x": 0.0,
    "dist_torque_y": 0.0,
    "dist_torque_z": 0.0,
}
"""The flown vehicle (PARAMETERS.md section 1), substituted for the standard
model's parameters; the time-optimal plan assumes no external torque."""

RATE_LIMITS = (5.0, 5.0, 1.0)
"""Body-rate bounds (rad/s) on x, y, z: the bounds the paper's own CPC files
saturate at (peak |w| = 5.0, 5.0, 1.0), inside the NMPC's (6, 6, 3)."""

WAYPOINT_TOLERANCE = 0.3
"""A waypoint counts as passed within this distance (m)."""

NODES_PER_WAYPOINT = 40
"""Shooting intervals per waypoint."""

THRUST_TO_WEIGHT = (2.5, 3.5)
"""The paper's two thrust-to-weight limits n: each rotor gives at most n m g / 4."""

FIG8_LAP = ((15, -15), (20, 0), (15, 15), (0, 0), (-15, -15), (-20, 0), (-15, 15))
"""The fig-8's seven waypoints (x, y), flown from the origin."""

FIG8_WAYPOINTS = 20
"""Waypoints of the paper's fig-8 CPC files: the lap with its closing origin
crossing, (lap, origin) twice and the lap's first four (ending at the centre
crossing), as their progress columns show."""

HYPOTROCHOID_TIP_OFFSET = math.radians(60.92)
"""Curve-parameter offset of the waypoints either side of each outer tip."""

HYPOTROCHOID_TIPS = range(1, 8)
"""Tips k of the paper's files, at curve parameter s = 6 pi k / 5 (seven tips, 21 waypoints)."""


@dataclass(frozen=True)
class Case:
    """One trajectory to generate."""

    shape: str
    thrust_to_weight: float
    waypoints: np.ndarray  # (M, 3), in passing order

    @property
    def name(self):
        """File stem, e.g. ``cpc_fig8_3.5g``."""
        return f"cpc_{self.shape}_{self.thrust_to_weight}g"

    @property
    def key(self):
        """Command-line name, e.g. ``fig8_3.5g``."""
        return f"{self.shape}_{self.thrust_to_weight}g"

    @property
    def max_rotor_thrust(self):
        """Upper thrust bound per rotor (N)."""
        return self.thrust_to_weight * VEHICLE["mass"] * VEHICLE["gravity"] / 4.0


def fig8_waypoints(slanted):
    """The paper's fig-8 sequence in 3D; slanted: z = -y / 3."""
    lap = list(FIG8_LAP) + [(0, 0)]
    xy = (lap * 3)[:FIG8_WAYPOINTS]
    return np.array([(x, y, -y / 3.0 if slanted else 0.0) for x, y in xy], dtype=float)


def hypotrochoid_point(s):
    """R = 15, r = 9, d = 15: x = 6 cos s + 15 cos(2s/3), y = 6 sin s - 15 sin(2s/3), z = 0."""
    return (6 * math.cos(s) + 15 * math.cos(2 * s / 3), 6 * math.sin(s) - 15 * math.sin(2 * s / 3), 0.0)


def hypotrochoid_waypoints():
    """Each outer tip and the points +-60.92 deg of curve parameter around it."""
    params = [
        6 * math.pi * k / 5 + offset
        for k in HYPOTROCHOID_TIPS
        for offset in (-HYPOTROCHOID_TIP_OFFSET, 0.0, HYPOTROCHOID_TIP_OFFSET)
    ]
    return np.array([hypotrochoid_point(s) for s in params])


def all_cases():
    """The six cases, by command-line key."""
    shapes = {
        "fig8": fig8_waypoints(slanted=False),
        "fig8_slanted": fig8_waypoints(slanted=True),
        "hypotrochoid": hypotrochoid_waypoints(),
    }
    cases = [Case(shape, n, wps) for shape, wps in shapes.items() for n in THRUST_TO_WEIGHT]
    return {case.key: case for case in cases}
