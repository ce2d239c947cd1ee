"""A model declaration as its versioned IR (docs/ir-schema.md)."""

import hashlib
from pathlib import Path

import casadi as ca

from . import __version__
from .functions import model_functions
from .instructions import function_ir

SCHEMA_VERSION = 3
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


def source_hash(extra_sources=()):
    """sha256 over the IR's codegen sources (sorted relative paths and their
    contents), then over each declaration file outside the package (its file
    name and contents: the same on any machine, wherever the file lives)."""
    digest = hashlib.sha256()
    root = PACKAGE_DIR.parent
    named = [(path.relative_to(root).as_posix(), path) for path in ir_sources()]
    named += [(Path(path).name, Path(path)) for path in extra_sources]
    for name, path in named:
        digest.update(name.encode())
        digest.update(b"\0")
        digest.update(path.read_bytes())
        digest.update(b"\0")
    return digest.hexdigest()


def groups_of_terms(terms):
    """Consecutive residual terms of one group as {name, start, len}."""
    groups = []
    for i, term in enumerate(terms):
        if groups and groups[-1]["name"] == term.group:
            groups[-1]["len"] += 1
        else:
            groups.append({"name": term.group, "start": i, "len": 1})
    return groups


def dependent_groups(expression, symbol, symbol_layout, row_groups):
    """For each group of ``symbol_layout``: the ``row_groups`` (dicts with name,
    start, len) whose rows of ``expression`` structurally depend on that group
    of ``symbol``."""
    pattern = ca.jacobian(expression, symbol).sparsity()
    rows_of_column = {}
    for column in range(pattern.size2()):
        rows_of_column[column] = set(pattern.row()[pattern.colind()[column] : pattern.colind()[column + 1]])
    result = {}
    for group in symbol_layout.groups:
        start = symbol_layout.start(group.name)
        rows = set().union(*(rows_of_column[c] for c in range(start, start + group.size)))
        result[group.name] = [g["name"] for g in row_groups if rows & set(range(g["start"], g["start"] + g["len"]))]
    return result


def reference_feeds(model, residual_groups, terminal_groups):
    """Which residual groups each reference group feeds, through (xref, uref)(r)."""
    r = model.reference
    y = ca.vertcat(*[term.expression for term in model.residual])
    y_e = ca.vertcat(*[term.expression for term in model.terminal_residual])
    stage = ca.substitute(y, ca.vertcat(model.xref, model.uref), ca.vertcat(model.reference_state, model.reference_input))
    terminal = ca.substitute(y_e, model.xref, model.reference_state)
    feeds_stage = dependent_groups(stage, r, model.reference_layout, residual_groups)
    feeds_terminal = dependent_groups(terminal, r, model.reference_layout, terminal_groups)
    return [
        {"group": g.name, "residual": feeds_stage[g.name], "terminal_residual": feeds_terminal[g.name]}
        for g in model.reference_layout.groups
    ]


def measurement_sets(model):
    """Which state groups each measurement group sets, through state_from_measurement."""
    state_groups = model.states.describe_groups()
    sets = dependent_groups(model.state_from_measurement, model.measurement, model.measurement_layout, state_groups)
    return [{"group": g.name, "states": sets[g.name]} for g in model.measurement_layout.groups]


def _end(end):
    return None if end is None else float(end)


def model_ir(model):
    """The IR document of ``model`` as plain data, in the schema's key order."""
    functions = model_functions(model)
    state_names = model.states.names()
    residual_groups = groups_of_terms(model.residual)
    terminal_groups = groups_of_terms(model.terminal_residual)
    command = model.command_layout
    return {
        "schema_version": SCHEMA_VERSION,
        "generator": f"lolnmpc_codegen {__version__}",
        "casadi_version": ca.__version__,
        "source_hash": source_hash(model.sources),
        "model": model.name,
        "description": model.description,
        "dims": {
            "nx": model.nx,
            "nu": model.nu,
            "np": model.np,
            "ny": len(model.residual),
            "nye": len(model.terminal_residual),
            "nh": model.constraints.shape[0],
            "nref": model.reference_layout.size,
            "nmeas": model.measurement_layout.size,
            "ncmd": command.size,
            "nrotors": model.rotor_thrusts.shape[0],
        },
        "states": model.states.describe_components(),
        "state_groups": model.states.describe_groups(),
        "inputs": model.inputs.describe_components(),
        "input_groups": model.inputs.describe_groups(),
        "params": [
            {"name": p.name, "unit": p.unit, "default": float(p.default), "description": p.description}
            for p in model.params.declared
        ],
        "residual": [{"name": t.name, "weight": float(t.weight)} for t in model.residual],
        "residual_groups": residual_groups,
        "terminal_residual": [{"name": t.name, "weight": float(t.weight)} for t in model.terminal_residual],
        "terminal_residual_groups": terminal_groups,
        "state_bounds": [
            {"index": state_names.index(name), "lower": _end(bound.lower), "upper": _end(bound.upper)}
            for name, bound in sorted(model.state_bounds.items(), key=lambda item: state_names.index(item[0]))
        ],
        "reference": {
            "components": model.reference_layout.describe_components(),
            "groups": model.reference_layout.describe_groups(),
            "feeds": reference_feeds(model, residual_groups, terminal_groups),
        },
        "measurement": {
            "components": model.measurement_layout.describe_components(),
            "groups": model.measurement_layout.describe_groups(),
            "sets": measurement_sets(model),
        },
        "command": {
            "components": [
                {"name": n, "unit": u, "lower": _end(b.lower), "upper": _end(b.upper)}
                for n, u, b in zip(command.names(), command.units(), model.command_bounds)
            ],
            "groups": command.describe_groups(),
        },
        "max_substep": float(model.max_substep),
        "functions": [function_ir(function) for function in functions.values()],
    }
