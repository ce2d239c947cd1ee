"""Our CPC final times against the paper's own CPC files (within 10 %).

The paper's files are reference data under ../shared (never copied into the
repo); without them this test skips, saying why.
"""

from pathlib import Path

import numpy as np
import pytest

from cpc_stored import CASES, stored

REFERENCE_DIR = Path(__file__).resolve().parents[2] / ".." / "shared" / "reference" / "trajectories"
RELATIVE_TOLERANCE = 0.10


def paper_final_time(case):
    """Last time stamp of the paper's cpc_<shape>_drag_<n>g.csv."""
    path = REFERENCE_DIR / f"cpc_{case.shape}_drag_{case.thrust_to_weight}g.csv"
    if not path.exists():
        pytest.skip(f"paper reference {path} absent (../shared not available)")
    return float(np.loadtxt(path, delimiter=",", skiprows=1, usecols=0)[-1])


@pytest.mark.parametrize("key", sorted(CASES))
def test_final_time_within_ten_percent_of_the_paper(key):
    case = CASES[key]
    expected = paper_final_time(case)
    found = float(stored(key)["t"][-1])
    assert abs(found - expected) <= RELATIVE_TOLERANCE * expected, (
        f"{key}: final time {found:.2f} s, paper {expected:.2f} s (more than 10 % apart)"
    )

