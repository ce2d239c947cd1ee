"""The CPC nonlinear program (Foehn et al. 2021): minimum total time T over
N uniform RK4 intervals of the 13-state model, rotor thrusts in [0, f_max],
body-rate bounds, rest-to-rest, waypoints passed in order by complementary
progress constraints.

Per waypoint j and interval k: progress lambda (1 before, 0 after passing),
its decrease mu_k = lambda_k - lambda_{k+1} in [0, 1], and a slack
nu_k in [0, tol^2] with the complementarity mu_k (|p_{k+1} - w_j|^2 - nu_k) = 0:
progress can only be made where the vehicle is within tol of the waypoint.
Waypoint j+1 cannot be passed before j: lambda^j_k <= lambda^{j+1}_k.

Sparsification: waypoint j's progress variables live only on a window of
nodes (a_j, b_j) around its passing node in the initial guess; lambda^j is 1
up to a_j and 0 from b_j. The solver reports whether any progress sits at a
window edge (then the window constrained the solution and must be widened).
"""

from dataclasses import dataclass

import casadi as ca
import numpy as np

from .cases import RATE_LIMITS, WAYPOINT_TOLERANCE

NX = 13
NU = 4
POSITION = slice(0, 3)
ATTITUDE = slice(3, 7)
VELOCITY = slice(7, 10)
RATES = slice(10, 13)

TIME_BOUNDS = (0.3, 3.0)
"""Total time is bounded to [0.3, 3] times the guessed time."""


@dataclass
class Window:
    """Nodes a < k < b where waypoint j's progress lambda is free."""

    first: int  # a: lambda = 1 at and before
    last: int  # b: lambda = 0 at and after

    @property
    def steps(self):
        return self.last - self.first


@dataclass
class Program:
    """The NLP in CasADi's nlpsol form plus the layout to read a solution back."""

    nlp: dict
    lbx: np.ndarray
    ubx: np.ndarray
    lbg: np.ndarray
    ubg: np.ndarray
    x0: np.ndarray
    unpack: ca.Function  # w -> T, X (13, N+1), U (4, N), lambda per waypoint (M, N+1), mu (M, N)
    windows: list


def windows_around(passing_nodes, intervals, half_width):
    """A window of +-half_width nodes around each guessed passing node."""
    return [Window(max(0, k - half_width), min(intervals, k + half_width)) for k in passing_nodes]


def build_program(case, step, guess, start, half_width):
    """The CPC program for ``case`` with RK4 ``step``, from ``guess`` (see guess.py)."""
    intervals = guess.inputs.shape[0]
    waypoints = case.waypoints
    windows = windows_around(guess.passing_nodes, intervals, half_width)

    total_time = ca.MX.sym("T")
    states = ca.MX.sym("X", NX, intervals + 1)
    inputs = ca.MX.sym("U", NU, intervals)
    lam = [ca.MX.sym(f"lambda_{j}", 1, max(w.steps - 1, 0)) for j, w in enumerate(windows)]
    mu = [ca.MX.sym(f"mu_{j}", 1, w.steps) for j, w in enumerate(windows)]
    nu = [ca.MX.sym(f"nu_{j}", 1, w.steps) for j, w in enumerate(windows)]

    def full_progress(j):
        w = windows[j]
        return ca.horzcat(ca.DM.ones(1, w.first + 1), lam[j], ca.DM.zeros(1, intervals - w.last + 1))

    progress = [full_progress(j) for j in range(len(windows))]
    dt = total_time / intervals
    rollout = step.map(intervals)(states[:, :-1], inputs, ca.repmat(dt, 1, intervals))
    constraints = [(ca.vec(states[:, 1:] - rollout), 0.0, 0.0)]
    for j, w in enumerate(windows):
        span = slice(w.first, w.last)
        after = slice(w.first + 1, w.last + 1)
        decrease = progress[j][:, span] - progress[j][:, after] - mu[j]
        constraints.append((decrease.T, 0.0, 0.0))
        offset = states[POSITION, after] - ca.repmat(ca.DM(waypoints[j]), 1, w.steps)
        distance2 = ca.sum1(offset**2)
        constraints.append(((mu[j] * (distance2 - nu[j])).T, 0.0, 0.0))
    for j in range(len(windows) - 1):
        nodes = slice(windows[j + 1].first + 1, windows[j].last)
        if nodes.stop > nodes.start:
            order = progress[j][:, nodes] - progress[j + 1][:, nodes]
            constraints.append((order.T, -np.inf, 0.0))

    g = ca.vertcat(*[c[0] for c in constraints])
    lbg = np.concatenate([np.full(c[0].numel(), c[1]) for c in constraints])
    ubg = np.concatenate([np.full(c[0].numel(), c[2]) for c in constraints])

    blocks = [total_time, ca.vec(states), ca.vec(inputs)] + [ca.vec(v) for v in lam + mu + nu]
    w_all = ca.vertcat(*blocks)
    lbx, ubx, x0 = _bounds_and_start(case, guess, start, windows, intervals)
    lam_full = ca.vertcat(*progress)
    mu_full = ca.vertcat(*[ca.horzcat(ca.DM.zeros(1, w.first), mu[j], ca.DM.zeros(1, intervals - w.last))
                           for j, w in enumerate(windows)])
    unpack = ca.Function("unpack", [w_all], [total_time, states, inputs, lam_full, mu_full],
                         ["w"], ["T", "X", "U", "lambda", "mu"])
    nlp = {"x": w_all, "f": total_time, "g": g}
    return Program(nlp, lbx, ubx, lbg, ubg, x0, unpack, windows)


def _bounds_and_start(case, guess, start, windows, intervals):
    """Variable bounds (rest at start and end, thrust, body rates, progress) and the start point."""
    x_lo = np.full((intervals + 1, NX), -np.inf)
    x_hi = np.full((intervals + 1, NX), np.inf)
    x_lo[:, ATTITUDE], x_hi[:, ATTITUDE] = -1.0, 1.0
    x_lo[:, RATES], x_hi[:, RATES] = -np.array(RATE_LIMITS), np.array(RATE_LIMITS)
    rest = np.concatenate([start, [1.0, 0.0, 0.0, 0.0], np.zeros(6)])
    x_lo[0], x_hi[0] = rest, rest
    for part in (VELOCITY, RATES):
        x_lo[-1, part], x_hi[-1, part] = 0.0, 0.0

    lo = [[guess.total_time * TIME_BOUNDS[0]], x_lo.ravel(), np.zeros(intervals * NU)]
    hi = [[guess.total_time * TIME_BOUNDS[1]], x_hi.ravel(), np.full(intervals * NU, case.max_rotor_thrust)]
    start_states = guess.states.copy()
    start_states[0] = rest
    x0 = [[guess.total_time], start_states.ravel(), guess.inputs.ravel()]
    lam0, mu0, nu0 = [], [], []
    for j, w in enumerate(windows):
        k_pass = guess.passing_nodes[j]
        nodes = np.arange(w.first + 1, w.last)
        lam0.append((nodes < k_pass).astype(float))
        steps = np.arange(w.first, w.last)
        mu0.append((steps == k_pass - 1).astype(float))
        distance2 = np.sum((guess.states[steps + 1, POSITION] - case.waypoints[j]) ** 2, axis=1)
        nu0.append(np.minimum(distance2, WAYPOINT_TOLERANCE**2))
    for group, low, high in ((lam0, 0.0, 1.0), (mu0, 0.0, 1.0), (nu0, 0.0, WAYPOINT_TOLERANCE**2)):
        lo += [np.full(v.size, low) for v in group]
        hi += [np.full(v.size, high) for v in group]
        x0 += group
    return np.concatenate(lo), np.concatenate(hi), np.concatenate(x0)
