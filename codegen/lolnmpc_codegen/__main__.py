"""``python -m lolnmpc_codegen [--out DIR]``: regenerate generated/ (IR + golden values).

Files are rewritten only when their bytes change, so cargo rebuilds only what
a model change touched.
"""

import argparse
import sys
from pathlib import Path

from . import jsonfmt
from .golden import golden_document
from .ir import model_ir
from .models import ALL_MODELS

DEFAULT_OUT = Path(__file__).resolve().parents[2] / "generated"


def write_if_changed(path, text):
    """Write ``text`` to ``path`` unless it already holds exactly that; True if written."""
    if path.exists() and path.read_text() == text:
        return False
    path.write_text(text)
    return True


def generate(out_dir):
    """Write every model's IR and golden file into ``out_dir``; the paths written."""
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for declare in ALL_MODELS:
        model = declare()
        for suffix, document in (("ir", model_ir(model)), ("golden", golden_document(model))):
            path = out_dir / f"{model.name}.{suffix}.json"
            if write_if_changed(path, jsonfmt.dumps(document) + "\n"):
                written.append(path)
    return written


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m lolnmpc_codegen", description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help=f"output directory (default {DEFAULT_OUT})")
    args = parser.parse_args(argv)
    written = generate(args.out)
    for path in written:
        print(f"wrote {path}")
    print(f"{len(written)} file(s) changed in {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
