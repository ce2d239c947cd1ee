"""Deterministic JSON text: pretty objects; lists and objects of scalars on one line.

Floats are printed with ``repr`` (round-trip exact), keys in insertion
order, so the same data always gives the same bytes.
"""

import json


def _is_scalar(value):
    return value is None or isinstance(value, (bool, int, float, str))


def dumps(value, indent=0):
    """``value`` as deterministic JSON text (no trailing newline)."""
    pad = "  " * indent
    inner = "  " * (indent + 1)
    if _is_scalar(value):
        if isinstance(value, float) and (value != value or value in (float("inf"), float("-inf"))):
            raise ValueError(f"non-finite float {value!r} cannot be written as JSON; store it as a string")
        return json.dumps(value)
    if isinstance(value, dict):
        if not value:
            return "{}"
        if all(_is_scalar(item) for item in value.values()):
            return "{" + ", ".join(f"{json.dumps(key)}: {dumps(item)}" for key, item in value.items()) + "}"
        items = [f"{inner}{json.dumps(key)}: {dumps(item, indent + 1)}" for key, item in value.items()]
        return "{\n" + ",\n".join(items) + "\n" + pad + "}"
    if isinstance(value, (list, tuple)):
        if all(_is_scalar(item) for item in value):
            return "[" + ", ".join(dumps(item) for item in value) + "]"
        items = [f"{inner}{dumps(item, indent + 1)}" for item in value]
        return "[\n" + ",\n".join(items) + "\n" + pad + "]"
    raise TypeError(f"cannot write {type(value).__name__} as JSON")
