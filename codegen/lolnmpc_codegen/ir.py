"""A model declaration as its versioned IR (docs/ir-schema.md)."""

import hashlib
from pathlib import Path

import casadi as ca

from . import __version__
from .functions import model_functions
from .instructions import function_ir

SCHEMA_VERSION = 2
"""Bump on any change of the IR's shape; build.rs checks it."""

PACKAGE_DIR = Path(__file__).resolve().parent

NOT_IR_SOURCES = ("cpc", "qp_reference.py")
"""Parts of the package the model IR does not depend on (trajectory and QP tools)."""


def ir_sources():
    """The codegen sources the IR is made from, sorted."""
    return sorted(
        path
        for path in PACKAGE_DIR.rglob("*.py")
        if path.relative_to(PACKAGE_DIR).parts[0] not in NOT_IR_SOURCES
    ) + [PACKAGE_DIR.parent / "pyproject.toml"]


def source_hash():
    """sha256 over the IR's codegen sources: sorted relative paths and their contents."""
    digest = hashlib.sha256()
    root = PACKAGE_DIR.parent
    files = ir_sources()
    for path in files:
        digest.update(path.relative_to(root).as_posix().encode())
        digest.update(b"\0")
        digest.update(path.read_bytes())
        digest.update(b"\0")
    return digest.hexdigest()


def _state_bound(model, name, bound):
    """A state bound as plain numbers (a state bound may not depend on a parameter)."""
    ends = []
    for end in (bound.lower, bound.upper):
        if end is not None and not isinstance(end, (int, float)):
            raise ValueError(f"model {model.name}: state bound {name} must be numbers, found {end}")
        ends.append(None if end is None else float(end))
    return {"lower": ends[0], "upper": ends[1]}


def model_ir(model):
    """The IR document of ``model`` as plain data, in the schema's key order."""
    functions = model_functions(model)
    state_names = model.states.names()
    unknown = set(model.state_bounds) - set(state_names)
    if unknown:
        raise ValueError(f"model {model.name}: state bounds name unknown states {sorted(unknown)}")
    nh = model.constraints.shape[0]
    if len(model.constraint_bounds) != nh:
        raise ValueError(f"model {model.name}: {nh} constraints but {len(model.constraint_bounds)} bounds")
    if len(model.input_bounds) != model.nu:
        raise ValueError(f"model {model.name}: {model.nu} inputs but {len(model.input_bounds)} bounds")
    return {
        "schema_version": SCHEMA_VERSION,
        "generator": f"lolnmpc_codegen {__version__}",
        "casadi_version": ca.__version__,
        "source_hash": source_hash(),
        "model": model.name,
        "description": model.description,
        "dims": {
            "nx": model.nx,
            "nu": model.nu,
            "np": model.np,
            "ny": len(model.residual),
            "nye": len(model.terminal_residual),
            "nh": nh,
        },
        "states": [{"name": n, "unit": u} for n, u in zip(state_names, model.states.units())],
        "state_groups": model.states.describe_groups(),
        "inputs": [{"name": n, "unit": u} for n, u in zip(model.inputs.names(), model.inputs.units())],
        "params": [
            {"name": p.name, "unit": p.unit, "default": float(p.default), "description": p.description}
            for p in model.params.declared
        ],
        "residual": [{"name": t.name, "weight": float(t.weight)} for t in model.residual],
        "terminal_residual": [{"name": t.name, "weight": float(t.weight)} for t in model.terminal_residual],
        "state_bounds": [
            {"index": state_names.index(name), **_state_bound(model, name, bound)}
            for name, bound in sorted(model.state_bounds.items(), key=lambda item: state_names.index(item[0]))
        ],
        "max_substep": float(model.max_substep),
        "functions": [function_ir(function) for function in functions.values()],
    }
