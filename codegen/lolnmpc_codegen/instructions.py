"""The instruction walk: a CasADi SX function as a table-driven instruction list."""

import casadi as ca

OP_NAMES = {getattr(ca, name): name[3:] for name in dir(ca) if name.startswith("OP_")}

UNARY = frozenset(
    "ASSIGN NEG EXP LOG SQRT SQ TWICE SIN COS TAN ASIN ACOS ATAN FABS SIGN INV SINH COSH TANH NOT FLOOR CEIL LOG1P EXPM1".split()
)
BINARY = frozenset("ADD SUB MUL DIV POW CONSTPOW ATAN2 COPYSIGN FMIN FMAX LT LE EQ NE AND OR IF_ELSE_ZERO FMOD HYPOT".split())
"""The ops the emitter in build.rs knows (docs/ir-schema.md)."""

EXACT = frozenset(
    "INPUT OUTPUT CONST ASSIGN NEG SQ TWICE SQRT INV FABS SIGN FLOOR CEIL NOT "
    "ADD SUB MUL DIV COPYSIGN FMIN FMAX LT LE EQ NE AND OR IF_ELSE_ZERO FMOD".split()
)
"""Ops whose result IEEE-754 fixes to the bit (exact or correctly rounded
arithmetic, square root, comparisons): a function made of these alone
evaluates to the same bits on every machine. The others (EXP, SIN, POW,
ATAN2, HYPOT, ...) are libm's, whose last bit differs between libm builds
and CPUs."""


class UnsupportedOp(ValueError):
    """An instruction whose op the emitter has no rule for."""


def constant_value(value):
    """A float constant as the IR stores it: the float, or a string for inf/nan."""
    if value != value:
        return "nan"
    if value in (float("inf"), float("-inf")):
        return "inf" if value > 0 else "-inf"
    return float(value)


def instruction_list(function):
    """The IR instruction list of an SX function (see docs/ir-schema.md)."""
    instructions = []
    for k in range(function.n_instructions()):
        op_id = function.instruction_id(k)
        op = OP_NAMES.get(op_id, f"#{op_id}")
        inputs = list(function.instruction_input(k))
        outputs = list(function.instruction_output(k))
        if op == "INPUT":
            instructions.append(["INPUT", outputs[0], inputs[0], inputs[1]])
        elif op == "OUTPUT":
            instructions.append(["OUTPUT", inputs[0], outputs[0], outputs[1]])
        elif op == "CONST":
            instructions.append(["CONST", outputs[0], constant_value(function.instruction_constant(k))])
        elif op in UNARY:
            instructions.append([op, outputs[0], inputs[0]])
        elif op in BINARY:
            instructions.append([op, outputs[0], inputs[0], inputs[1]])
        else:
            raise UnsupportedOp(f"function {function.name()!r}: op {op!r} is not supported by the emitter")
    return instructions


def sparsity(function, index):
    """Output ``index`` of ``function`` as {name, rows, cols, colind, row}."""
    pattern = function.sparsity_out(index)
    colind, row = pattern.get_ccs()
    return {
        "name": function.name_out(index),
        "rows": pattern.size1(),
        "cols": pattern.size2(),
        "colind": list(colind),
        "row": list(row),
    }


def function_ir(function):
    """One function's IR record."""
    for i in range(function.n_in()):
        if not function.sparsity_in(i).is_dense() or function.size2_in(i) != 1:
            raise ValueError(f"function {function.name()!r}: input {function.name_in(i)!r} must be a dense column")
    return {
        "name": function.name(),
        "inputs": [{"name": function.name_in(i), "size": function.size1_in(i)} for i in range(function.n_in())],
        "outputs": [sparsity(function, i) for i in range(function.n_out())],
        "work_size": function.sz_w(),
        "instructions": instruction_list(function),
    }
