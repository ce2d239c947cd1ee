"""The OCP pieces of a model as named CasADi functions, in the IR's fixed order.

Every function's inputs are dense column vectors; see docs/ir-schema.md.
"""

import casadi as ca

FUNCTION_ORDER = (
    "dynamics",
    "step",
    "step_sens",
    "residual",
    "residual_jac",
    "terminal_residual",
    "terminal_residual_jac",
    "constraints",
    "constraints_jac",
    "command",
    "rotor_thrusts",
    "reference",
    "state_from_measurement",
    "bounds",
)


def rk4_step(dynamics, x, u, dt):
    """One explicit RK4 step of length dt of x_dot = dynamics(x, u)."""
    k1 = dynamics(x, u)
    k2 = dynamics(x + dt / 2 * k1, u)
    k3 = dynamics(x + dt / 2 * k2, u)
    k4 = dynamics(x + dt * k3, u)
    return x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def bound_ends(bounds):
    """The lower and upper ends of ``bounds`` as column vectors (+-inf where unbounded)."""
    lower = ca.vertcat(*[-ca.inf if b.lower is None else b.lower for b in bounds]) if bounds else ca.SX(0, 1)
    upper = ca.vertcat(*[ca.inf if b.upper is None else b.upper for b in bounds]) if bounds else ca.SX(0, 1)
    return ca.SX(lower), ca.SX(upper)


def model_functions(model):
    """Every generated function of ``model``, keyed by name, in FUNCTION_ORDER."""
    x, u, p = model.states.symbol, model.inputs.symbol, model.params.symbol
    xref, uref, x1 = model.xref, model.uref, model.x1
    dt = ca.SX.sym("dt")
    r, meas = model.reference, model.measurement

    continuous = ca.Function("f", [x, u, p], [model.xdot])
    x_next = rk4_step(lambda xs, us: continuous(xs, us, p), x, u, dt)
    y = ca.vertcat(*[term.expression for term in model.residual])
    y_e = ca.vertcat(*[term.expression for term in model.terminal_residual])
    h = model.constraints

    def function(name, inputs, outputs):
        return ca.Function(
            name,
            [symbol for _, symbol in inputs],
            [expression for _, expression in outputs],
            [label for label, _ in inputs],
            [label for label, _ in outputs],
        )

    xup = [("x", x), ("u", u), ("p", p)]
    functions = {
        "dynamics": function("dynamics", xup, [("xdot", model.xdot)]),
        "step": function("step", xup + [("dt", dt)], [("x_next", x_next)]),
        "step_sens": function(
            "step_sens",
            xup + [("dt", dt)],
            [("x_next", x_next), ("a", ca.jacobian(x_next, x)), ("b", ca.jacobian(x_next, u))],
        ),
        "residual": function("residual", xup + [("xref", xref), ("uref", uref)], [("y", y)]),
        "residual_jac": function(
            "residual_jac",
            xup + [("xref", xref), ("uref", uref)],
            [("y", y), ("jx", ca.jacobian(y, x)), ("ju", ca.jacobian(y, u))],
        ),
        "terminal_residual": function("terminal_residual", [("x", x), ("p", p), ("xref", xref)], [("y", y_e)]),
        "terminal_residual_jac": function(
            "terminal_residual_jac",
            [("x", x), ("p", p), ("xref", xref)],
            [("y", y_e), ("jx", ca.jacobian(y_e, x))],
        ),
        "constraints": function("constraints", xup, [("h", h)]),
        "constraints_jac": function(
            "constraints_jac", xup, [("h", h), ("jx", ca.jacobian(h, x)), ("ju", ca.jacobian(h, u))]
        ),
        "command": function("command", [("x0", x), ("u0", u), ("x1", x1), ("p", p)], [("cmd", model.command)]),
        "rotor_thrusts": function("rotor_thrusts", xup, [("f", model.rotor_thrusts)]),
        "reference": function(
            "reference", [("r", r), ("p", p)], [("xref", model.reference_state), ("uref", model.reference_input)]
        ),
        "state_from_measurement": function(
            "state_from_measurement", [("meas", meas), ("p", p)], [("x", model.state_from_measurement)]
        ),
        "bounds": function(
            "bounds",
            [("p", p)],
            list(zip(("lbu", "ubu"), bound_ends(model.input_bounds)))
            + list(zip(("lbh", "ubh"), bound_ends(model.constraint_bounds))),
        ),
    }
    assert tuple(functions) == FUNCTION_ORDER
    return functions
