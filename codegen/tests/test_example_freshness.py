"""examples/custom_model/generated/ is what its models.py declares now:
regenerate it into a temporary directory through the command a user runs
and compare, as test_freshness.py does for generated/."""

import filecmp
from pathlib import Path

from lolnmpc_codegen.__main__ import main
from test_freshness import golden_differences, libm_functions

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "custom_model"
REGENERATE = ".venv/bin/python -m lolnmpc_codegen examples/custom_model/models.py --out examples/custom_model/generated"


def test_example_generated_directory_is_fresh(tmp_path):
    assert main([str(EXAMPLE / "models.py"), "--out", str(tmp_path)]) == 0
    fresh = sorted(p.name for p in tmp_path.iterdir())
    checked_in = sorted(p.name for p in (EXAMPLE / "generated").glob("*.json"))
    assert fresh == checked_in, f"examples/custom_model/generated/ holds {checked_in}, codegen makes {fresh}; run: {REGENERATE}"
    stale = []
    for name in fresh:
        new, old = tmp_path / name, EXAMPLE / "generated" / name
        if filecmp.cmp(new, old, shallow=False):
            continue
        if name.endswith(".golden.json"):
            differences = golden_differences(new, old, libm_functions(tmp_path / name.replace(".golden.json", ".ir.json")))
            if differences:
                stale.append(f"{name}: {'; '.join(differences[:5])}")
        else:
            stale.append(name)
    assert not stale, f"examples/custom_model/generated/ is stale ({', '.join(stale)}); run: {REGENERATE}"
