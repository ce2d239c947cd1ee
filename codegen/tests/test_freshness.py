"""generated/ is what the codegen produces now: regenerate into a temporary
directory and compare byte for byte."""

import filecmp
from pathlib import Path

from lolnmpc_codegen.__main__ import DEFAULT_OUT, generate

REGENERATE = "scripts/setup-python && .venv/bin/python -m lolnmpc_codegen"


def test_generated_directory_is_fresh(tmp_path):
    generate(tmp_path)
    fresh = sorted(p.name for p in tmp_path.iterdir())
    checked_in = sorted(p.name for p in Path(DEFAULT_OUT).glob("*.json") if not p.name.startswith("qp_"))
    assert fresh == checked_in, f"generated/ holds {checked_in}, codegen makes {fresh}; run: {REGENERATE}"
    stale = [name for name in fresh if not filecmp.cmp(tmp_path / name, Path(DEFAULT_OUT) / name, shallow=False)]
    assert not stale, f"generated/ is stale ({', '.join(stale)}); run: {REGENERATE}"
