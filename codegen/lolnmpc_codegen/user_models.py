"""Model declarations from a user's file outside the package.

The file is an ordinary Python module that imports ``lolnmpc_codegen`` and
defines ``MODELS``: a sequence of functions, each returning a built model
(``ModelBuilder(...).build()``). Each model's source hash covers the
package and that file.
"""

import dataclasses
import importlib.util
from pathlib import Path

from .model import Model


class UserModelError(ValueError):
    """A declaration file that cannot be loaded: names the file and what is wrong."""


def load_declarations(path):
    """The declaration functions of the file at ``path``, each returning its
    ``Model`` with the file recorded as a source; model names must be unique."""
    path = Path(path)
    if not path.is_file():
        raise UserModelError(f"{path}: no such file")
    spec = importlib.util.spec_from_file_location(f"lolnmpc_user_models_{path.stem}", path)
    module = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(module)
    except Exception as error:
        raise UserModelError(f"{path}: importing it failed: {type(error).__name__}: {error}") from error
    declared = getattr(module, "MODELS", None)
    if declared is None:
        raise UserModelError(f"{path}: defines no MODELS (a sequence of functions returning ModelBuilder(...).build())")
    if not isinstance(declared, (list, tuple)) or not declared or not all(callable(d) for d in declared):
        raise UserModelError(f"{path}: MODELS = {declared!r}: expected a non-empty list of functions")

    names = {}

    def with_source(declare):
        def build():
            model = declare()
            if not isinstance(model, Model):
                raise UserModelError(f"{path}: {declare.__name__}() returned {type(model).__name__}, expected a built Model")
            if names.setdefault(model.name, declare.__name__) != declare.__name__:
                raise UserModelError(f"{path}: model {model.name} declared by both {names[model.name]}() and {declare.__name__}()")
            return dataclasses.replace(model, sources=model.sources + (path,))

        return build

    return [with_source(declare) for declare in declared]
