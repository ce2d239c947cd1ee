"""Solve one CPC case with IPOPT and collect the solution and solver statistics."""

import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .cases import NODES_PER_WAYPOINT
from .dynamics import rk4_step, vehicle_dynamics
from .guess import ACCELERATION_MARGINS, Guess, initial_guess
from .problem import build_program

IPOPT_OPTIONS = {
    "linear_solver": "mumps",
    "tol": 1e-6,
    "acceptable_tol": 1e-4,
    "acceptable_iter": 15,
    "constr_viol_tol": 1e-6,
    "max_iter": 3000,
    "mu_strategy": "adaptive",
    "mumps_mem_percent": 400,
    "print_level": 0,
    "print_frequency_iter": 50,
    "sb": "yes",
}
"""IPOPT settings: MUMPS, exact Hessian (CasADi's default), tolerance 1e-6
(constraint violation 1e-6, so the stored RK4 steps are consistent to that),
adaptive barrier update, at most 3000 iterations."""

COARSE_NODES_PER_WAYPOINT = 10
"""Intervals per waypoint of the first stage, solved from the waypoint guess."""

COARSE_WINDOW = 20
"""Progress window half-width (coarse nodes) of the first stage: two waypoints' worth."""

FINE_WINDOW = 20
"""Progress window half-width (fine nodes) of the second stage, around the coarse passing nodes."""

WINDOW_EDGE_LIMIT = 1e-3
"""Progress above this at a window's edge means the window constrained the solution."""

MAX_RECENTRES = 3
"""Re-solves per stage with windows recentred on the latest passing nodes."""

START = np.zeros(3)
"""Every case starts at rest, level, at the origin."""


@dataclass
class Solution:
    """A solved case: T, states (N+1, 13), inputs (N, 4), progress, solver statistics."""

    total_time: float
    states: np.ndarray
    inputs: np.ndarray
    progress: np.ndarray  # lambda, (M, N+1)
    progress_rate: np.ndarray  # mu, (M, N)
    status: str
    success: bool
    iterations: int
    solve_seconds: float
    window_edge_progress: float  # largest mu at a window's first or last step

    @property
    def times(self):
        return np.linspace(0.0, self.total_time, self.states.shape[0])

    @property
    def passing_nodes(self):
        """Per waypoint, the node reached by its largest progress step."""
        return np.argmax(self.progress_rate, axis=1) + 1


def solve_program(program, options):
    """Run IPOPT on ``program`` (the CasADi graph expanded to SX for fast evaluation)."""
    solver = ca.nlpsol("cpc", "ipopt", program.nlp, {"ipopt": options, "print_time": False, "expand": True})
    began = time.perf_counter()
    result = solver(x0=program.x0, lbx=program.lbx, ubx=program.ubx, lbg=program.lbg, ubg=program.ubg)
    elapsed = time.perf_counter() - began
    stats = solver.stats()
    total_time, states, inputs, lam, mu = (np.array(v) for v in program.unpack(result["x"]))
    intervals = inputs.shape[1]
    edges = [mu[j, w.first] for j, w in enumerate(program.windows) if w.first > 0]
    edges += [mu[j, w.last - 1] for j, w in enumerate(program.windows) if w.last < intervals]
    return Solution(
        total_time=float(total_time.item()),
        states=states.T,
        inputs=inputs.T,
        progress=lam,
        progress_rate=mu,
        status=stats["return_status"],
        success=bool(stats["success"]),
        iterations=int(stats["iter_count"]),
        solve_seconds=elapsed,
        window_edge_progress=float(max(edges, default=0.0)),
    )


def resampled_guess(solution, intervals):
    """A guess on ``intervals`` uniform steps from ``solution`` (linear in normalised time)."""
    old = np.linspace(0.0, 1.0, solution.states.shape[0])
    new = np.linspace(0.0, 1.0, intervals + 1)
    states = np.column_stack([np.interp(new, old, column) for column in solution.states.T])
    states[:, 3:7] /= np.linalg.norm(states[:, 3:7], axis=1, keepdims=True)
    old_steps = (old[:-1] + old[1:]) / 2
    new_steps = (new[:-1] + new[1:]) / 2
    inputs = np.column_stack([np.interp(new_steps, old_steps, column) for column in solution.inputs.T])
    scale = intervals / solution.inputs.shape[0]
    passing = np.round(solution.passing_nodes * scale).astype(int).clip(1, intervals)
    return Guess(states, inputs, solution.total_time, passing)


def solve_stage(case, step, guess, half_width, options, log):
    """Solve with windows around ``guess``'s passing nodes; while progress sits at a
    window edge, recentre the windows on the solution and re-solve from it."""
    spent_seconds, spent_iterations = 0.0, 0
    for attempt in range(MAX_RECENTRES + 1):
        program = build_program(case, step, guess, START, half_width)
        solution = solve_program(program, options)
        spent_seconds += solution.solve_seconds
        spent_iterations += solution.iterations
        log(f"  {guess.inputs.shape[0]} intervals, attempt {attempt}: {solution.status}, "
            f"{solution.iterations} it, {solution.solve_seconds:.1f} s, T = {solution.total_time:.3f} s, "
            f"window-edge progress {solution.window_edge_progress:.2e}")
        if solution.window_edge_progress <= WINDOW_EDGE_LIMIT or not solution.success:
            break
        guess = resampled_guess(solution, guess.inputs.shape[0])
    solution.solve_seconds, solution.iterations = spent_seconds, spent_iterations
    return solution


def solve_case(case, nodes_per_waypoint=NODES_PER_WAYPOINT, ipopt_options=None, verbose=False, log=print):
    """Coarse stage from the waypoint guess at each acceleration margin, then
    the fine stage from the fastest converged coarse solution; returns the
    fine Solution (solve time and iterations summed over every solve) whatever
    IPOPT's status."""
    options = dict(IPOPT_OPTIONS, **(ipopt_options or {}))
    if verbose:
        options["print_level"] = 5
    step = rk4_step(vehicle_dynamics())
    coarse_intervals = COARSE_NODES_PER_WAYPOINT * len(case.waypoints)
    starts = []
    for margin in ACCELERATION_MARGINS:
        log(f"  coarse start, guess acceleration margin {margin}")
        guess = initial_guess(case, START, coarse_intervals, margin)
        starts.append(solve_stage(case, step, guess, COARSE_WINDOW, options, log))
    converged = [s for s in starts if s.success and s.window_edge_progress <= WINDOW_EDGE_LIMIT]
    if not converged:
        return starts[-1]
    coarse = min(converged, key=lambda s: s.total_time)
    coarse.solve_seconds = sum(s.solve_seconds for s in starts)
    coarse.iterations = sum(s.iterations for s in starts)
    fine_intervals = nodes_per_waypoint * len(case.waypoints)
    fine = solve_stage(case, step, resampled_guess(coarse, fine_intervals), FINE_WINDOW, options, log)
    fine.solve_seconds += coarse.solve_seconds
    fine.iterations += coarse.iterations
    return fine
