"""The declaration API rejects every malformed declaration with an error that
names the model and the field; a valid one builds the model the OCP
functions are made from."""

import casadi as ca
import numpy as np
import pytest

from lolnmpc_codegen.declare import DeclarationError, ModelBuilder
from lolnmpc_codegen.functions import model_functions
from lolnmpc_codegen.golden import golden_document
from lolnmpc_codegen.symbols import UNIT_QUATERNION, XYZ, Group, Parameter

P = Group("p", XYZ, "m")
V = Group("v", XYZ, "m/s")
A = Group("a", XYZ, "m/s^2")


def declare(**replace):
    """A point mass driven by an acceleration; ``replace[step](b)`` replaces a
    declaration step (``None`` skips it)."""
    b = ModelBuilder("pm", "a point mass")

    def default_steps():
        yield "states", lambda b: b.states(P, V)
        yield "inputs", lambda b: b.inputs(A)
        yield "parameters", lambda b: b.parameters(Parameter("a_max", "m/s^2", 10.0, "acceleration bound"))
        yield "reference", lambda b: b.reference(P, V)
        yield "measurement", lambda b: b.measurement(P, V)
        yield "dynamics", lambda b: b.dynamics(ca.vertcat(b.layout("states")["v"], b.layout("inputs")["a"]))
        yield "residual", lambda b: b.residual("p", b.layout("states")["p"] - b.states_of(b.xref, "p"), 1.0, XYZ, terminal=True)
        yield "input_residual", lambda b: b.residual("a", b.layout("inputs")["a"] - b.uref, 0.1, XYZ)
        yield "input_bounds", lambda b: b.input_bounds("a", -b.p["a_max"], b.p["a_max"])
        yield "state_bounds", lambda b: b.state_bounds("v", -3.0, 3.0)
        yield "reference_map", lambda b: b.reference_map(b.layout("reference").symbol, ca.SX.zeros(3))
        yield "measurement_map", lambda b: b.measurement_map(b.layout("measurement").symbol)
        yield "command", lambda b: b.command(b.layout("inputs")["a"], A)
        yield "rotor_thrusts", lambda b: b.rotor_thrusts(b.layout("inputs")["a"])
        yield "max_substep", lambda b: b.max_substep(0.05)

    for name, step in default_steps():
        step = replace.pop(name, step)
        if step is not None:
            step(b)
    assert not replace, f"unknown steps {replace}"
    return b.build()


def error(**replace):
    with pytest.raises(DeclarationError) as raised:
        declare(**replace)
    return str(raised.value)


def test_a_valid_declaration_builds_the_models_functions():
    model = declare()
    functions = model_functions(model)
    lbu, ubu, _, _ = functions["bounds"](np.array([4.0]))
    assert list(np.array(lbu).ravel()) == [-4.0] * 3 and list(np.array(ubu).ravel()) == [4.0] * 3
    assert [t.name for t in model.residual] == ["p_x", "p_y", "p_z", "a_x", "a_y", "a_z"]
    assert [t.name for t in model.terminal_residual] == ["p_x", "p_y", "p_z"]
    assert sorted(model.state_bounds) == ["v_x", "v_y", "v_z"]


@pytest.mark.parametrize(
    "name, description, message",
    [
        ("Point", "x", "model Point: name: 'Point' is not a lower-case identifier"),
        ("fn", "x", "model fn: name"),
        ("pm", " ", "model pm: description: expected one line"),
    ],
)
def test_names_and_descriptions(name, description, message):
    with pytest.raises(DeclarationError, match=message):
        ModelBuilder(name, description)


@pytest.mark.parametrize(
    "replace, message",
    [
        ({"states": lambda b: (b.states(P, V), b.states(P))}, "model pm: states: declared twice"),
        ({"states": lambda b: b.states()}, "model pm: states: no groups declared"),
        ({"states": lambda b: b.states(P, P)}, "model pm: states.p: group declared twice"),
        ({"states": lambda b: b.states(Group("p-x", XYZ, "m"), V)}, "model pm: states.p-x: the group name is not an identifier"),
        ({"states": lambda b: b.states(Group("p", ("x", "x", "y"), "m"), V)}, "model pm: states.p: components"),
        ({"states": lambda b: b.states(Group("p", XYZ, "m", kind=UNIT_QUATERNION), V)}, "model pm: states.p: a unit_quaternion group has 4 components, found 3"),
        ({"states": lambda b: b.states(Group("p", XYZ, "m", kind="angle"), V)}, "model pm: states.p: kind 'angle'"),
        ({"inputs": lambda b: b.inputs(Group("a", XYZ, "m/s^2", typical=(1.0, -1.0)))}, "model pm: inputs.a.typical"),
        ({"parameters": lambda b: b.parameters(Parameter("k", "1", 1.0, ""), Parameter("k", "1", 2.0, ""))}, "model pm: parameters.k: declared twice"),
        ({"parameters": lambda b: b.parameters(Parameter("a_max", "1", float("nan"), ""))}, "model pm: parameters.a_max.default"),
        ({"parameters": lambda b: b.parameters(Parameter("a max", "1", 1.0, ""))}, "model pm: parameters.a max: the name is not an identifier"),
    ],
)
def test_layout_and_parameter_errors_name_the_field(replace, message):
    assert message in error(**replace)


def test_a_missing_piece_is_named():
    for step in ("dynamics", "reference_map", "measurement_map", "rotor_thrusts", "max_substep"):
        assert f"model pm: {step}: not declared" in error(**{step: None})
    assert "model pm: command: not declared yet" in error(command=None)
    assert "model pm: parameters: not declared yet" in error(parameters=None, input_bounds=None)
    assert "model pm: residual: no terminal residual declared" in error(residual=None)


def test_expression_sizes_and_dependencies_are_checked():
    states = lambda b: b.layout("states")  # noqa: E731
    assert "model pm: dynamics: 3 rows, expected 6" in error(dynamics=lambda b: b.dynamics(states(b)["v"]))
    message = error(dynamics=lambda b: b.dynamics(ca.vertcat(states(b)["v"], b.xref[:3])))
    assert "model pm: dynamics: depends on xref_0, xref_1, xref_2; it may depend on x, u, p only" in message
    message = error(residual=lambda b: b.residual("p", states(b)["p"] - b.uref, 1.0, XYZ, terminal=True))
    assert "model pm: residual p: depends on uref_0, uref_1, uref_2; it may depend on x, p, xref only" in message
    assert "model pm: residual p: 3 rows, expected 1" in error(residual=lambda b: b.residual("p", states(b)["p"], 1.0, terminal=True))
    message = error(reference_map=lambda b: b.reference_map(states(b).symbol, ca.SX.zeros(3)))
    assert "model pm: reference_map.xref: depends on" in message and "it may depend on r, p only" in message
    assert "model pm: reference_map.uref: 2 rows, expected 3" in error(reference_map=lambda b: b.reference_map(b.layout("reference").symbol, ca.SX.zeros(2)))
    message = error(measurement_map=lambda b: b.measurement_map(b.layout("reference").symbol))
    assert "model pm: measurement_map: depends on r_0" in message
    message = error(command=lambda b: b.command(b.layout("inputs")["a"][:2], A))
    assert "model pm: command: 2 rows, expected 3" in message
    message = error(dynamics=lambda b: b.dynamics(ca.MX.sym("x", 6)))
    assert "model pm: dynamics: an MX expression" in message


def test_residual_weights_and_groups_are_checked():
    inputs = lambda b: b.layout("inputs")  # noqa: E731
    message = error(input_residual=lambda b: b.residual("a", inputs(b)["a"], -1.0, XYZ))
    assert "model pm: residual a.weight: -1.0: expected a number >= 0, or one per component (3)" in message
    message = error(input_residual=lambda b: b.residual("a", inputs(b)["a"], (1.0, 2.0), XYZ))
    assert "model pm: residual a.weight: (1.0, 2.0)" in message
    message = error(input_residual=lambda b: b.residual("p", inputs(b)["a"], 1.0, XYZ))
    assert "model pm: residual p: group declared twice" in message


def test_bounds_are_numbers_or_expressions_of_the_parameters():
    states = lambda b: b.layout("states")  # noqa: E731
    message = error(input_bounds=lambda b: b.input_bounds("a", -states(b)["v"], None))
    assert "model pm: input_bounds.a.lower: depends on x_3; it may depend on p only" in message
    message = error(input_bounds=lambda b: b.input_bounds("acc", -1.0, 1.0))
    assert "model pm: input_bounds.acc: no such group; declared: ['a']" in message
    assert "model pm: input_bounds.a: component 0: lower 2.0 > upper 1.0" in error(input_bounds=lambda b: b.input_bounds("a", 2.0, 1.0))
    assert "model pm: input_bounds.a.upper: 2 values, expected 3" in error(input_bounds=lambda b: b.input_bounds("a", None, [1.0, 2.0]))
    message = error(state_bounds=lambda b: b.state_bounds("v", -b.p["a_max"], 3.0))
    assert "model pm: state_bounds.v.lower: " in message and "expected a number" in message
    message = error(command=lambda b: b.command(b.layout("inputs")["a"], A, bounds={"a": (-b.p["a_max"], 1.0)}))
    assert "model pm: command.bounds.a.lower:" in message and "expected a number" in message
    message = error(command=lambda b: b.command(b.layout("inputs")["a"], A, bounds={"a": 1.0}))
    assert "model pm: command.bounds.a: 1.0: expected a (lower, upper) pair" in message
    message = error(max_substep=lambda b: b.max_substep(0))
    assert "model pm: max_substep: 0: expected a positive number of seconds" in message


def test_the_golden_points_need_typical_ranges_where_nothing_else_fixes_them():
    model = declare(input_bounds=None)
    with pytest.raises(DeclarationError, match="model pm: inputs.a: unbounded, so the golden points need its typical range"):
        golden_document(model)
    model = declare(input_bounds=None, inputs=lambda b: b.inputs(Group("a", XYZ, "m/s^2", typical=(-2.0, 2.0))))
    assert len(golden_document(model)["points"]) == 24
    model = declare(measurement=lambda b: b.measurement(P, Group("v_gps", XYZ, "m/s")))
    with pytest.raises(DeclarationError, match="model pm: measurement.v_gps: no state group of that name and size"):
        golden_document(model)
