"""The IR: schema, determinism, the instruction walk, unsupported ops."""

import casadi as ca
import numpy as np
import pytest

from lolnmpc_codegen import jsonfmt
from lolnmpc_codegen.functions import FUNCTION_ORDER
from lolnmpc_codegen.golden import golden_document
from lolnmpc_codegen.instructions import UnsupportedOp, function_ir
from lolnmpc_codegen.ir import SCHEMA_VERSION, model_ir


@pytest.fixture(scope="module")
def documents(models):
    return {name: model_ir(model) for name, model in models.items()}


def test_every_model_has_every_function_in_order(documents):
    for document in documents.values():
        assert [f["name"] for f in document["functions"]] == list(FUNCTION_ORDER)


def test_header_carries_version_casadi_and_hash(documents):
    for document in documents.values():
        assert document["schema_version"] == SCHEMA_VERSION
        assert document["casadi_version"] == ca.__version__
        assert len(document["source_hash"]) == 64


def test_dims_match_the_name_lists(documents):
    for document in documents.values():
        dims = document["dims"]
        assert len(document["states"]) == dims["nx"]
        assert len(document["inputs"]) == dims["nu"]
        assert len(document["params"]) == dims["np"]
        assert len(document["residual"]) == dims["ny"]
        assert len(document["terminal_residual"]) == dims["nye"]
        bounds = {o["name"]: o["rows"] for o in document["functions"][FUNCTION_ORDER.index("bounds")]["outputs"]}
        assert bounds == {"lbu": dims["nu"], "ubu": dims["nu"], "lbh": dims["nh"], "ubh": dims["nh"]}


def test_the_paper_dimensions(documents):
    # The paper's, plus the tilt residual (stage and terminal) and its three
    # parameters, max_tilt, tilt_margin and tilt_lookahead (rigid_body.py).
    contract = {"nref": 17, "nmeas": 20, "ncmd": 4, "nrotors": 4}
    assert documents["standard"]["dims"] == {"nx": 13, "nu": 4, "np": 19, "ny": 17, "nye": 13, "nh": 0, **contract}
    assert documents["lol"]["dims"] == {"nx": 20, "nu": 4, "np": 34, "ny": 24, "nye": 20, "nh": 4, **contract}


def test_the_contract_maps_follow_the_models_equations(documents):
    # lol: f_esc sets the rotor speeds (r = sqrt(f / f_max)), i_rate the
    # integrator (z = I / ki); the reference's f feeds the thrust and
    # collective rows, its w the rate, tilt (its look-ahead) and rate-command rows,
    # its q the attitude and tilt rows.
    lol = documents["lol"]
    assert lol["measurement"]["sets"] == [
        {"group": "p", "states": ["p"]},
        {"group": "q", "states": ["q"]},
        {"group": "v", "states": ["v"]},
        {"group": "w", "states": ["w"]},
        {"group": "f_esc", "states": ["r"]},
        {"group": "i_rate", "states": ["z"]},
    ]
    feeds = {feed["group"]: feed for feed in lol["reference"]["feeds"]}
    assert feeds["f"] == {"group": "f", "residual": ["f", "collective"], "terminal_residual": ["f"]}
    assert feeds["w"] == {"group": "w", "residual": ["w", "tilt", "w_c"], "terminal_residual": ["w", "tilt"]}
    assert feeds["q"]["residual"] == ["att", "tilt"]
    # standard: no state takes the ESC thrusts or the integrator; f feeds the input rows only.
    standard = documents["standard"]
    assert {s["group"]: s["states"] for s in standard["measurement"]["sets"]}["f_esc"] == []
    assert {s["group"]: s["states"] for s in standard["measurement"]["sets"]}["i_rate"] == []
    assert {f["group"]: f for f in standard["reference"]["feeds"]}["f"] == {"group": "f", "residual": ["f"], "terminal_residual": []}
    # motor_force: the reference thrusts feed its thrust state and thrust command rows.
    motor_force = {f["group"]: f for f in documents["motor_force"]["reference"]["feeds"]}
    assert motor_force["f"] == {"group": "f", "residual": ["f", "f_c"], "terminal_residual": ["f"]}


def test_every_model_commands_collective_thrust_and_rates_within_the_rate_limits(documents):
    for name, document in documents.items():
        command = document["command"]
        assert [(c["name"], c["unit"]) for c in command["components"]] == [
            ("collective", "N"), ("w_c_x", "rad/s"), ("w_c_y", "rad/s"), ("w_c_z", "rad/s")
        ], name
        assert [(c["lower"], c["upper"]) for c in command["components"]] == [
            (None, None), (-6.0, 6.0), (-6.0, 6.0), (-3.0, 3.0)
        ], name
        # The same limits bound the body-rate states.
        w = next(g for g in document["state_groups"] if g["name"] == "w")
        assert [(b["index"], b["lower"], b["upper"]) for b in document["state_bounds"]] == [
            (w["start"] + i, -limit, limit) for i, limit in enumerate((6.0, 6.0, 3.0))
        ], name


def test_generation_is_deterministic(models):
    model = models["lol"]
    assert jsonfmt.dumps(model_ir(model)) == jsonfmt.dumps(model_ir(model))
    assert jsonfmt.dumps(golden_document(model)) == jsonfmt.dumps(golden_document(model))


def execute(record, *args):
    """Interpret an IR instruction list in Python: an independent check of the walk."""
    binary = {"ADD": np.add, "SUB": np.subtract, "MUL": np.multiply, "DIV": np.divide}
    unary = {"SIN": np.sin, "COS": np.cos, "SQ": np.square, "SQRT": np.sqrt, "NEG": np.negative}
    work = [0.0] * record["work_size"]
    outputs = [np.zeros(o["rows"] * o["cols"]) for o in record["outputs"]]
    for instruction in record["instructions"]:
        op = instruction[0]
        if op == "INPUT":
            work[instruction[1]] = args[instruction[2]][instruction[3]]
        elif op == "OUTPUT":
            outputs[instruction[2]][instruction[3]] = work[instruction[1]]
        elif op == "CONST":
            work[instruction[1]] = instruction[2]
        elif op in binary:
            work[instruction[1]] = binary[op](work[instruction[2]], work[instruction[3]])
        else:
            work[instruction[1]] = unary[op](work[instruction[2]])
    return outputs


def test_instruction_walk_reproduces_casadi():
    x = ca.SX.sym("x", 2)
    p = ca.SX.sym("p")
    f = ca.Function("f", [x, p], [ca.sin(x[0]) * p + 2.5, x[1] ** 2 - ca.cos(x[0]) / p], ["x", "p"], ["y", "z"])
    record = function_ir(f)
    assert [i["name"] for i in record["inputs"]] == ["x", "p"]
    values = execute(record, [0.3, -1.7], [2.0])
    expected = f(np.array([0.3, -1.7]), 2.0)
    np.testing.assert_allclose(values[0], np.array(expected[0]).ravel(), rtol=1e-15)
    np.testing.assert_allclose(values[1], np.array(expected[1]).ravel(), rtol=1e-15)


def test_unsupported_op_is_named_with_its_function():
    x = ca.SX.sym("x")
    f = ca.Function("uses_erf", [x], [ca.erf(x)])
    with pytest.raises(UnsupportedOp, match=r"'uses_erf'.*'ERF'"):
        function_ir(f)


def test_constants_keep_every_bit():
    x = ca.SX.sym("x")
    value = 0.1 + 0.2  # 0.30000000000000004
    record = function_ir(ca.Function("c", [x], [x * value]))
    constants = [i[2] for i in record["instructions"] if i[0] == "CONST"]
    assert constants == [value]
    assert jsonfmt.dumps(constants) == "[0.30000000000000004]"


def test_golden_points_cover_the_required_cases(models):
    document = golden_document(models["lol"])
    labels = [point["label"] for point in document["points"]]
    assert len(labels) >= 20
    for required in ("hover", "large body rates", "inputs at upper bounds", "upside down"):
        assert required in labels
    for point in document["points"]:
        q = np.array(point["x"][3:7])
        assert abs(np.linalg.norm(q) - 1) < 1e-12
