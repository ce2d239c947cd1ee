"""The project's native trajectory CSV (docs/trajectory-csv.md) and the JSON solve report."""

import json

import numpy as np

from .problem import ATTITUDE, POSITION, RATES, VELOCITY

COLUMNS = (
    "t,p_x,p_y,p_z,v_x,v_y,v_z,a_x,a_y,a_z,q_w,q_x,q_y,q_z,w_x,w_y,w_z,f_1,f_2,f_3,f_4"
).split(",")
"""Native CSV header: time (s), position (m), velocity (m/s), acceleration
(m/s^2, world), attitude quaternion (w first), body rates (rad/s), rotor
thrusts (N, PX4 rotor order)."""


def node_table(solution, xdot):
    """One row per node: the node state, its acceleration under the interval's
    rotor thrusts, and those thrusts. The last node has no interval of its own;
    it repeats the last interval's thrusts (the held input at the final time)."""
    states, inputs = solution.states, solution.inputs
    held = np.vstack([inputs, inputs[-1:]])
    acceleration = np.array([np.array(xdot(x, f)).ravel()[VELOCITY] for x, f in zip(states, held)])
    return np.hstack(
        [
            solution.times[:, None],
            states[:, POSITION],
            states[:, VELOCITY],
            acceleration,
            states[:, ATTITUDE],
            states[:, RATES],
            held,
        ]
    )


def write_trajectory_csv(path, table):
    """Write ``table`` (rows of COLUMNS) with a header; numbers in Python's
    shortest round-trip form (``repr``), so reading gives the same floats."""
    if table.shape[1] != len(COLUMNS):
        raise ValueError(f"trajectory table has {table.shape[1]} columns, expected {len(COLUMNS)} ({COLUMNS})")
    bad = np.argwhere(~np.isfinite(table))
    if bad.size:
        row, column = bad[0]
        raise ValueError(f"{path}: row {row + 1} column {COLUMNS[column]} is {table[row, column]}, expected a finite number")
    lines = [",".join(COLUMNS)] + [",".join(repr(float(x)) for x in row) for row in table]
    with open(path, "w") as handle:
        handle.write("\n".join(lines) + "\n")


def read_trajectory_csv(path):
    """Read a native CSV back as {column: array}; raises naming the file on a wrong header."""
    with open(path) as handle:
        header = handle.readline().strip().split(",")
    if header != COLUMNS:
        raise ValueError(f"{path}: header {header}, expected {COLUMNS}")
    table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {name: table[:, i] for i, name in enumerate(COLUMNS)}


def write_report(path, entries):
    """Write the per-case report (a dict keyed by case name) as indented JSON."""
    with open(path, "w") as handle:
        json.dump(entries, handle, indent=2, sort_keys=True)
        handle.write("\n")
