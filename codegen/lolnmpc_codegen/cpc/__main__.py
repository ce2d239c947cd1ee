"""python -m lolnmpc_codegen.cpc [--case fig8_3.5g ...] [--out generated/trajectories]

Solves each case, writes cpc_<shape>_<n>g.csv for every case IPOPT solved
(to optimality or its acceptable level) and merges the case's entry into
cpc_report.json; a case that did not converge gets a report entry only.
"""

import argparse
import json
import sys
import time
from pathlib import Path

from .cases import WAYPOINT_TOLERANCE, all_cases
from .csv_writer import node_table, write_report, write_trajectory_csv
from .dynamics import vehicle_dynamics
from .metrics import max_speed, passing_errors
from .problem import POSITION, VELOCITY
from .solve import WINDOW_EDGE_LIMIT, solve_case

DEFAULT_OUT = Path(__file__).resolve().parents[3] / "generated" / "trajectories"

CONVERGED = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
"""IPOPT statuses whose solution is written as a trajectory."""

CONSTRAINT_SLACK = 1e-6
"""IPOPT's constraint tolerance: a waypoint passed at the tolerance may read a hair beyond it."""


def report_entry(case, solution, seconds_total):
    """The case's figures: solver outcome, final time, peak speed, passing errors."""
    errors = passing_errors(solution.states[:, POSITION], case.waypoints, WAYPOINT_TOLERANCE + CONSTRAINT_SLACK)
    return {
        "ipopt_status": solution.status,
        "iterations": solution.iterations,
        "solve_seconds": round(solution.solve_seconds, 2),
        "total_seconds": round(seconds_total, 2),
        "final_time": solution.total_time,
        "intervals": solution.inputs.shape[0],
        "max_speed": max_speed(solution.states[:, VELOCITY]),
        "max_rotor_thrust": case.max_rotor_thrust,
        "waypoint_errors": errors,
        "max_waypoint_error": max(errors),
        "window_edge_progress": solution.window_edge_progress,
    }


def main(argv=None):
    cases = all_cases()
    parser = argparse.ArgumentParser(prog="python -m lolnmpc_codegen.cpc", description="Solve the CPC time-optimal trajectories and write them as native CSVs.")
    parser.add_argument("--case", action="append", choices=sorted(cases), help="case to solve (repeatable; default all six)")
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help=f"output directory (default {DEFAULT_OUT})")
    parser.add_argument("--verbose", action="store_true", help="print IPOPT's iteration log")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    report_path = args.out / "cpc_report.json"
    xdot = vehicle_dynamics()
    failed = []
    for key in args.case or list(cases):
        case = cases[key]
        began = time.perf_counter()
        print(f"{case.name}: solving", flush=True)
        solution = solve_case(case, verbose=args.verbose, log=lambda line: print(line, flush=True))
        entry = report_entry(case, solution, time.perf_counter() - began)
        constrained = entry["window_edge_progress"] > WINDOW_EDGE_LIMIT
        written = solution.status in CONVERGED and not constrained
        entry["written"] = written
        if written:
            write_trajectory_csv(args.out / f"{case.name}.csv", node_table(solution, xdot))
        else:
            failed.append(key)
        report = json.loads(report_path.read_text()) if report_path.exists() else {}
        report[case.name] = entry
        write_report(report_path, report)
        print(f"{case.name}: {json.dumps(entry)}", flush=True)
    if failed:
        print(f"not written (not converged or window-constrained): {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
