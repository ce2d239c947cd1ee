"""``python -m lolnmpc_codegen [MODELS.py --out DIR]``: write each model's IR and golden values.

Without a file: the paper's four models into generated/. With one: the
models that file declares (its ``MODELS``, a sequence of functions that
return ``ModelBuilder(...).build()``; see docs/declaring-models.md) into DIR.
Files are rewritten only when their bytes change, so cargo rebuilds only
what a model change touched.
"""

import argparse
import sys
from pathlib import Path

from . import jsonfmt
from .golden import golden_document
from .ir import model_ir
from .models import ALL_MODELS
from .user_models import UserModelError, load_declarations

DEFAULT_OUT = Path(__file__).resolve().parents[2] / "generated"


def write_if_changed(path, text):
    """Write ``text`` to ``path`` unless it already holds exactly that; True if written."""
    if path.exists() and path.read_text() == text:
        return False
    path.write_text(text)
    return True


def generate(out_dir, declarations=ALL_MODELS):
    """Write the IR and golden file of every model ``declarations`` make into ``out_dir``; the paths written."""
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for declare in declarations:
        model = declare()
        for suffix, document in (("ir", model_ir(model)), ("golden", golden_document(model))):
            path = out_dir / f"{model.name}.{suffix}.json"
            if write_if_changed(path, jsonfmt.dumps(document) + "\n"):
                written.append(path)
    return written


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m lolnmpc_codegen", description=__doc__.splitlines()[0])
    parser.add_argument("models", type=Path, nargs="?", help="a Python file declaring MODELS (default: the paper's models)")
    parser.add_argument("--out", type=Path, help=f"output directory (default without MODELS.py: {DEFAULT_OUT})")
    args = parser.parse_args(argv)
    if args.models is None:
        declarations, out = ALL_MODELS, args.out or DEFAULT_OUT
    else:
        if args.out is None:
            parser.error("--out DIR is required with a declaration file (generated/ holds the paper's models)")
        try:
            declarations = load_declarations(args.models)
        except UserModelError as error:
            print(f"error: {error}", file=sys.stderr)
            return 2
        out = args.out
    try:
        written = generate(out, declarations)
    except ValueError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    for path in written:
        print(f"wrote {path}")
    print(f"{len(written)} file(s) changed in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
