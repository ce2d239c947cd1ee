"""Figures of a trajectory: waypoint passing errors (in order) and peak speed."""

import numpy as np


def passing_errors(positions, waypoints, tolerance):
    """Distance (m) at which each waypoint is passed, in order.

    Waypoint j is passed at the closest node of the first run of nodes within
    ``tolerance`` of it after waypoint j-1's passing node; when no node after
    it comes that close, its error is the smallest distance after it (larger
    than the tolerance, so a check against the tolerance fails).
    """
    errors, start = [], 0
    for waypoint in waypoints:
        distance = np.linalg.norm(positions[start:] - waypoint, axis=1)
        inside = np.flatnonzero(distance <= tolerance)
        if inside.size == 0:
            errors.append(float(distance.min()))
            start += int(np.argmin(distance))
            continue
        run_end = inside[0]
        while run_end + 1 < distance.size and distance[run_end + 1] <= tolerance:
            run_end += 1
        closest = inside[0] + int(np.argmin(distance[inside[0] : run_end + 1]))
        errors.append(float(distance[closest]))
        start += closest
    return errors


def max_speed(velocities):
    """Largest speed (m/s) over the nodes."""
    return float(np.linalg.norm(velocities, axis=1).max())
