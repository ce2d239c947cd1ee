"""The codegen's FUNCTION_ORDER is the one function list, lolnmpc-ir's
SIGNATURES (crates/ir/src/signature.rs), which every loaded IR is checked
against and tests/models_golden.rs checks the Model trait against."""

import re
from pathlib import Path

from lolnmpc_codegen.functions import FUNCTION_ORDER

SIGNATURES = Path(__file__).resolve().parents[2] / "crates" / "ir" / "src" / "signature.rs"


def test_function_order_is_the_signatures():
    names = re.findall(r'^\s*name: "([a-z_]+)",$', SIGNATURES.read_text(), flags=re.MULTILINE)
    assert len(names) > 10, f"found only {names} in {SIGNATURES}"
    assert tuple(names) == FUNCTION_ORDER
