"""Initial guess from the waypoints: a Catmull-Rom curve through the start
and the waypoints, flown rest to rest at the fastest speed a point mass with
the thrust limit's horizontal acceleration could hold on it; the attitude
tilts the thrust axis along the guessed acceleration (zero yaw), the rotor
thrusts share that acceleration, the body rates are zero."""

import math
from dataclasses import dataclass

import numpy as np

from .cases import VEHICLE

ACCELERATION_MARGINS = (0.6, 0.8, 1.0)
"""Fractions of the hover-compensated thrust acceleration sqrt(n^2 - 1) g a
guess may use; the coarse stage starts from each (the problem has several
local optima and which one IPOPT finds depends on the start)."""

SPEED_CAP = 30.0
"""Speed cap (m/s) of the guess (drag, ignored by the guess, limits the real speed)."""

CURVE_SAMPLES_PER_SEGMENT = 200
"""Dense samples per curve segment for the arc-length lookup."""


@dataclass(frozen=True)
class Guess:
    """States (N+1, 13), inputs (N, 4), total time, and the node nearest each waypoint."""

    states: np.ndarray
    inputs: np.ndarray
    total_time: float
    passing_nodes: np.ndarray


def catmull_rom(points):
    """Dense samples (S, 3) of the uniform Catmull-Rom curve through ``points``
    and the sample index of each point."""
    padded = np.vstack([2 * points[0] - points[1], points, 2 * points[-1] - points[-2]])
    samples, knots = [], []
    u = np.linspace(0.0, 1.0, CURVE_SAMPLES_PER_SEGMENT, endpoint=False)[:, None]
    for i in range(len(points) - 1):
        p0, p1, p2, p3 = padded[i : i + 4]
        knots.append(len(samples) * CURVE_SAMPLES_PER_SEGMENT)
        samples.append(
            0.5
            * (
                2 * p1
                + (p2 - p0) * u
                + (2 * p0 - 5 * p1 + 4 * p2 - p3) * u**2
                + (-p0 + 3 * p1 - 3 * p2 + p3) * u**3
            )
        )
    knots.append(len(samples) * CURVE_SAMPLES_PER_SEGMENT)
    return np.vstack(samples + [points[-1:]]), np.array(knots)


def tilt_quaternion(direction):
    """Unit quaternion (w, x, y, z) turning body z onto ``direction`` with no yaw about it."""
    b = direction / np.linalg.norm(direction)
    q = np.array([1.0 + b[2], -b[1], b[0], 0.0])
    return q / np.linalg.norm(q)


def speed_profile(arc, curve, acceleration, speed_cap):
    """Fastest rest-to-rest speed (m/s) at each curve sample under a total
    acceleration bound: curvature limits the speed, a forward and a backward
    pass limit the tangential acceleration."""
    step = np.diff(arc)
    tangent = np.gradient(curve, arc, axis=0)
    curvature = np.linalg.norm(np.gradient(tangent, arc, axis=0), axis=1)
    speed = np.minimum(np.sqrt(acceleration / np.maximum(curvature, 1e-9)), speed_cap)
    speed[0] = speed[-1] = 0.0
    for i in range(1, speed.size):
        speed[i] = min(speed[i], math.sqrt(speed[i - 1] ** 2 + 2 * acceleration * step[i - 1]))
    for i in range(speed.size - 2, -1, -1):
        speed[i] = min(speed[i], math.sqrt(speed[i + 1] ** 2 + 2 * acceleration * step[i]))
    return speed


def initial_guess(case, start, intervals, margin):
    """Guess for ``intervals`` RK4 steps from rest at ``start`` through
    ``case.waypoints``, using ``margin`` of the thrust's horizontal acceleration."""
    gravity = VEHICLE["gravity"]
    acceleration = margin * math.sqrt(case.thrust_to_weight**2 - 1.0) * gravity

    curve, knots = catmull_rom(np.vstack([start, case.waypoints]))
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(curve, axis=0), axis=1))])
    speed = speed_profile(arc, curve, acceleration, SPEED_CAP)
    mean_speed = 0.5 * (speed[1:] + speed[:-1])
    clock = np.concatenate([[0.0], np.cumsum(np.diff(arc) / np.maximum(mean_speed, 1e-3))])
    total_time = clock[-1]

    t = np.linspace(0.0, total_time, intervals + 1)
    s = np.interp(t, clock, arc)
    position = np.column_stack([np.interp(s, arc, curve[:, i]) for i in range(3)])
    dt = total_time / intervals
    velocity = np.gradient(position, dt, axis=0)
    velocity[0] = velocity[-1] = 0.0
    acceleration_guess = np.gradient(velocity, dt, axis=0)
    thrust_acceleration = acceleration_guess + np.array([0.0, 0.0, gravity])
    attitude = np.array([tilt_quaternion(a) for a in thrust_acceleration])

    rotor = VEHICLE["mass"] * np.linalg.norm(thrust_acceleration, axis=1) / 4.0
    rotor = np.clip(rotor, 0.0, case.max_rotor_thrust)
    inputs = np.repeat(rotor[:-1, None], 4, axis=1)
    states = np.hstack([position, attitude, velocity, np.zeros((intervals + 1, 3))])
    passing = np.searchsorted(s, arc[knots[1:]]).clip(1, intervals)
    return Guess(states, inputs, total_time, passing)
