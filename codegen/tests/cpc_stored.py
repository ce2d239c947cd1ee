"""Shared helpers of the CPC tests: the stored trajectories and the case table."""

from pathlib import Path

import numpy as np
import pytest

from lolnmpc_codegen.cpc.cases import all_cases

TRAJECTORY_DIR = Path(__file__).resolve().parents[2] / "generated" / "trajectories"
REGENERATE = ".venv/bin/python -m lolnmpc_codegen.cpc"
CASES = all_cases()


def stored(case_key):
    """The stored CSV of a case as a structured array with named columns."""
    case = CASES[case_key]
    path = TRAJECTORY_DIR / f"{case.name}.csv"
    if not path.exists():
        pytest.fail(f"{path} is missing; run: {REGENERATE} --case {case_key}")
    return np.genfromtxt(path, delimiter=",", names=True)


def columns(table, *names):
    """Stack named columns into an (rows, len(names)) array."""
    return np.column_stack([table[name] for name in names])
