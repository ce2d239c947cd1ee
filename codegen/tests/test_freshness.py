"""generated/ is what the codegen produces now: regenerate into a temporary
directory and compare.

The IR files (structure, constants, instructions) and qp_golden.json are
compared byte for byte. The golden files too, except the outputs of a
function that uses a libm op (EXP, SIN, POW, ...; see
``instructions.EXACT``): libm's last bit differs between machines, so those
values are compared within the Rust golden tests' own tolerance
(tests/models_golden.rs: 1e-12 relative, 1e-10 absolute below 1e-2). Today
no model uses one, and every golden value is compared exactly.
"""

import filecmp
import json
from pathlib import Path

from lolnmpc_codegen import qp_reference
from lolnmpc_codegen.__main__ import DEFAULT_OUT, generate
from lolnmpc_codegen.instructions import EXACT

REGENERATE = "scripts/setup-python && .venv/bin/python -m lolnmpc_codegen"
REGENERATE_QP = ".venv/bin/python -m lolnmpc_codegen.qp_reference"

RELATIVE = 1e-12
"""Relative tolerance on libm-dependent golden outputs (as tests/models_golden.rs)."""
ABSOLUTE_NEAR_ZERO = 1e-10
"""Absolute tolerance on those below 1e-2 in magnitude (as tests/models_golden.rs)."""


def libm_functions(ir_path):
    """Names of the IR's functions that use an op outside ``EXACT``."""
    ir = json.loads(ir_path.read_text())
    return {f["name"] for f in ir["functions"] if any(i[0] not in EXACT for i in f["instructions"])}


def golden_differences(fresh_path, checked_in_path, inexact):
    """Where two golden documents differ beyond what libm may change: a list of places."""
    fresh, checked_in = (json.loads(p.read_text()) for p in (fresh_path, checked_in_path))
    fresh_points, checked_points = fresh.pop("points"), checked_in.pop("points")
    differences = [] if fresh == checked_in else ["header"]
    if len(fresh_points) != len(checked_points):
        return differences + [f"{len(checked_points)} points, codegen makes {len(fresh_points)}"]
    for new, old in zip(fresh_points, checked_points):
        new_outputs, old_outputs = new.pop("outputs"), old.pop("outputs")
        if new != old:
            differences.append(f"point {old['label']!r}: its arguments")
        if {f: list(o) for f, o in new_outputs.items()} != {f: list(o) for f, o in old_outputs.items()}:
            differences.append(f"point {old['label']!r}: the functions or outputs it holds")
            continue
        for function, outputs in new_outputs.items():
            for name, values in outputs.items():
                expected = old_outputs[function][name]
                if function in inexact:
                    same = len(values) == len(expected) and all(
                        abs(a - b) <= RELATIVE * abs(b) or (abs(b) < 1e-2 and abs(a - b) <= ABSOLUTE_NEAR_ZERO)
                        for a, b in zip(values, expected)
                    )
                else:
                    same = values == expected
                if not same:
                    differences.append(f"point {old['label']!r}: {function}.{name}")
    return differences


def test_generated_directory_is_fresh(tmp_path):
    generate(tmp_path)
    fresh = sorted(p.name for p in tmp_path.iterdir())
    checked_in = sorted(p.name for p in Path(DEFAULT_OUT).glob("*.json") if not p.name.startswith("qp_"))
    assert fresh == checked_in, f"generated/ holds {checked_in}, codegen makes {fresh}; run: {REGENERATE}"
    stale = []
    for name in fresh:
        new, old = tmp_path / name, Path(DEFAULT_OUT) / name
        if filecmp.cmp(new, old, shallow=False):
            continue
        if name.endswith(".golden.json"):
            ir = tmp_path / name.replace(".golden.json", ".ir.json")
            differences = golden_differences(new, old, libm_functions(ir))
            if differences:
                stale.append(f"{name}: {'; '.join(differences[:5])}")
        else:
            stale.append(name)
    assert not stale, f"generated/ is stale ({', '.join(stale)}); run: {REGENERATE}"


def test_qp_golden_is_fresh():
    fresh = qp_reference.dumps(qp_reference.document())
    checked_in = qp_reference.OUT.read_text()
    assert fresh == checked_in, f"{qp_reference.OUT} is stale; run: {REGENERATE_QP}"
