"""The declaration API: a model is declared piece by piece on a ``ModelBuilder``
and checked as a whole by ``build()``, which returns the ``Model`` the IR is
made from. Every error is a ``DeclarationError`` naming the model and the
field (``model point_mass: residual p: ...``).

    b = ModelBuilder("point_mass", "a point mass pushed by a force")
    x = b.states(Group("p", XYZ, "m"), Group("v", XYZ, "m/s"))
    u = b.inputs(Group("F", XYZ, "N"))
    p = b.parameters(Parameter("mass", "kg", 1.0, "mass"))
    b.dynamics(ca.vertcat(x["v"], u["F"] / p["mass"]))
    b.residual("p", x["p"] - b.states_of(b.xref, "p"), 10.0, XYZ, terminal=True)
    ...
    model = b.build()

The pieces, each declared once: the layouts (``states``, ``inputs``,
``parameters``, ``reference``, ``measurement``), ``dynamics``, residual
groups with default weights (``residual``, stage and optionally terminal),
``input_bounds`` / ``state_bounds`` / ``constraint`` (bounds are numbers or
expressions of the parameters, so they follow the parameters at run time;
state bounds are numbers), the reference map (``reference_map``: the
model's (xref, uref) from the flat reference r), the measurement map
(``measurement_map``: the state from a measurement), the ``command`` sent
to the vehicle with its layout and bounds, ``rotor_thrusts``,
``nominal_reference`` (r at rest) and ``max_substep``.
"""

import math
import re

import casadi as ca

from .model import Bound, Model, ResidualTerm
from .symbols import BODY_RATES, GROUP_KINDS, SCALAR, UNIT_QUATERNION, Group, Layout, Parameters

MODEL_NAME = re.compile(r"[a-z_][a-z0-9_]*\Z")
"""A model name: a lower-case identifier (it becomes a Rust module)."""

RUST_KEYWORDS = frozenset(
    "as async await break const continue crate dyn else enum extern false fn for gen if impl in let loop match "
    "mod move mut pub ref return self static struct super trait true type unsafe use where while abstract become "
    "box do final macro override priv try typeof unsized virtual yield".split()
)
"""Names a model (a Rust module) cannot have: the IR loader rejects them too (src/ir/validate.rs)."""

IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
"""Group, component and parameter names become Rust constants."""

KIND_SIZES = {UNIT_QUATERNION: 4, BODY_RATES: 3}

LAYOUTS = {
    "states": "x",
    "inputs": "u",
    "reference": "r",
    "measurement": "meas",
    "command": "cmd",
}
"""Each declared layout and the name of its CasADi symbol."""


class DeclarationError(ValueError):
    """A declaration that cannot become a model: names the model and the field."""

    def __init__(self, model, field, problem):
        super().__init__(f"model {model}: {field}: {problem}")
        self.model = model
        self.field = field


def column(model, field, expression):
    """``expression`` (SX, DM or a number) as an SX column vector."""
    if isinstance(expression, ca.MX):
        raise DeclarationError(model, field, "an MX expression; declare models with SX symbols")
    try:
        value = ca.SX(expression)
    except (NotImplementedError, TypeError, RuntimeError) as error:
        raise DeclarationError(model, field, f"not a CasADi expression ({type(expression).__name__}): {error}") from None
    if value.shape[1] != 1 and value.numel() > 0:
        raise DeclarationError(model, field, f"a {value.shape[0]} x {value.shape[1]} matrix, expected a column vector")
    return ca.reshape(value, value.numel(), 1)


def free_symbols(inputs, expression):
    """Names of the symbols ``expression`` depends on beyond ``inputs``."""
    check = ca.Function("check", list(inputs), [expression], {"allow_free": True})
    return [str(symbol) for symbol in check.free_sx()]


class ModelBuilder:
    """Collects one model's declaration; ``build()`` validates and returns the ``Model``."""

    def __init__(self, name, description, sources=()):
        if not isinstance(name, str) or not MODEL_NAME.match(name) or name in RUST_KEYWORDS:
            raise DeclarationError(name, "name", f"{name!r} is not a lower-case identifier that is not a Rust keyword")
        if not isinstance(description, str) or not description.strip():
            raise DeclarationError(name, "description", "expected one line describing the model")
        self.name = name
        self.description = description
        self.sources = tuple(sources)
        self._layouts = {}
        self._params = None
        self._symbols = {}
        self._pieces = {}
        self._residuals = []
        self._constraints = []
        self._input_bounds = {}
        self._state_bounds = {}

    # Layouts -----------------------------------------------------------------

    def _layout(self, field, groups):
        if field in self._layouts:
            raise DeclarationError(self.name, field, "declared twice")
        if not groups:
            raise DeclarationError(self.name, field, "no groups declared")
        seen = set()
        for group in groups:
            if not isinstance(group, Group):
                raise DeclarationError(self.name, field, f"{group!r} is not a Group")
            where = f"{field}.{group.name}"
            if not isinstance(group.name, str) or not IDENTIFIER.match(group.name):
                raise DeclarationError(self.name, where, "the group name is not an identifier")
            if group.name in seen:
                raise DeclarationError(self.name, where, "group declared twice")
            seen.add(group.name)
            self._check_group(where, group)
        layout = Layout(LAYOUTS[field], groups)
        for i, component in enumerate(layout.names()):
            if not IDENTIFIER.match(component):
                raise DeclarationError(self.name, f"{field}[{i}]", f"component name {component!r} is not an identifier")
        self._layouts[field] = layout
        return layout

    def _check_group(self, where, group):
        components = tuple(group.components)
        if not components or len(set(components)) != len(components):
            raise DeclarationError(self.name, where, f"components {components!r}: expected distinct suffixes")
        if group.kind not in GROUP_KINDS:
            raise DeclarationError(self.name, where, f"kind {group.kind!r}: expected one of {GROUP_KINDS}")
        if group.kind is not None and group.size != KIND_SIZES[group.kind]:
            raise DeclarationError(self.name, where, f"a {group.kind} group has {KIND_SIZES[group.kind]} components, found {group.size}")
        if group.typical is not None:
            low, high = group.typical
            if not (math.isfinite(low) and math.isfinite(high) and low < high):
                raise DeclarationError(self.name, f"{where}.typical", f"{group.typical!r}: expected finite (low, high), low < high")

    def states(self, *groups):
        """Declares the state layout; returns it (``x["p"]`` is the state's p)."""
        return self._layout("states", groups)

    def inputs(self, *groups):
        """Declares the input layout."""
        return self._layout("inputs", groups)

    def reference(self, *groups):
        """Declares the flat reference layout r the runtime fills from a trajectory."""
        return self._layout("reference", groups)

    def measurement(self, *groups):
        """Declares the measurement layout meas the vehicle reports."""
        return self._layout("measurement", groups)

    def parameters(self, *declared):
        """Declares the runtime parameters (name, unit, default, description)."""
        if self._params is not None:
            raise DeclarationError(self.name, "parameters", "declared twice")
        names = set()
        for parameter in declared:
            where = f"parameters.{getattr(parameter, 'name', parameter)}"
            if not IDENTIFIER.match(str(parameter.name)):
                raise DeclarationError(self.name, where, "the name is not an identifier")
            if parameter.name in names:
                raise DeclarationError(self.name, where, "declared twice")
            names.add(parameter.name)
            if not isinstance(parameter.default, (int, float)) or not math.isfinite(parameter.default):
                raise DeclarationError(self.name, f"{where}.default", f"{parameter.default!r}: expected a finite number")
            if not (parameter.scale > 0 and math.isfinite(parameter.scale)):
                raise DeclarationError(self.name, f"{where}.scale", f"{parameter.scale!r}: expected a positive number")
        self._params = Parameters(declared)
        return self._params

    def layout(self, field):
        """A declared layout (``states``, ``inputs``, ``reference``, ``measurement``, ``command``)."""
        if field not in self._layouts:
            raise DeclarationError(self.name, field, "not declared yet")
        return self._layouts[field]

    @property
    def p(self):
        """The parameter vector (``p["mass"]``)."""
        if self._params is None:
            raise DeclarationError(self.name, "parameters", "not declared yet")
        return self._params

    def _symbol(self, name, field):
        if name not in self._symbols:
            self._symbols[name] = ca.SX.sym(name, self.layout(field).size)
        return self._symbols[name]

    @property
    def xref(self):
        """The stage state reference the residuals are written against."""
        return self._symbol("xref", "states")

    @property
    def uref(self):
        """The stage input reference."""
        return self._symbol("uref", "inputs")

    @property
    def x1(self):
        """The predicted state at node 1 (the command may use it)."""
        return self._symbol("x1", "states")

    # Expressions --------------------------------------------------------------

    def _once(self, field, value):
        if field in self._pieces:
            raise DeclarationError(self.name, field, "declared twice")
        self._pieces[field] = value

    def dynamics(self, xdot):
        """The continuous dynamics xdot(x, u, p), in state order."""
        self._once("dynamics", xdot)

    def residual(self, group, expression, weight, components=SCALAR, terminal=False):
        """A residual group ``<group>_<component>`` with its default weight(s)
        (a number or one per component): a stage term, and a terminal one too
        if ``terminal`` (then it may not depend on u or uref)."""
        self._residuals.append((group, tuple(components), expression, weight, terminal))

    def constraint(self, group, expression, lower, upper, components=SCALAR):
        """Path constraints h(x, u, p) bounded by ``lower <= h <= upper`` (ends: None,
        numbers or expressions of the parameters, one or one per component)."""
        self._constraints.append((group, tuple(components), expression, lower, upper))

    def input_bounds(self, group, lower, upper):
        """Bounds on an input group (ends: None, numbers or expressions of the parameters)."""
        if group in self._input_bounds:
            raise DeclarationError(self.name, f"input_bounds.{group}", "declared twice")
        self._input_bounds[group] = (lower, upper)

    def state_bounds(self, group, lower, upper):
        """Bounds on a state group (ends: None or numbers, one or one per component)."""
        if group in self._state_bounds:
            raise DeclarationError(self.name, f"state_bounds.{group}", "declared twice")
        self._state_bounds[group] = (lower, upper)

    def reference_map(self, xref, uref):
        """The stage reference (xref, uref) as expressions of r and p."""
        self._once("reference_map", (xref, uref))

    def measurement_map(self, x):
        """The state as an expression of the measurement meas and p."""
        self._once("measurement_map", x)

    def command(self, expression, *groups, bounds=None):
        """The command sent to the vehicle, an expression of x0 (= x), u0 (= u),
        x1 and p, laid out by ``groups``; ``bounds`` maps a group to the
        (lower, upper) numbers the vehicle accepts (the rate limits)."""
        self._layout("command", groups)
        bounds = dict(bounds or {})
        for group, pair in bounds.items():
            if not isinstance(pair, (tuple, list)) or len(pair) != 2:
                raise DeclarationError(self.name, f"command.bounds.{group}", f"{pair!r}: expected a (lower, upper) pair")
        self._once("command", (expression, bounds))

    def rotor_thrusts(self, f):
        """The predicted rotor thrusts (N) as an expression of x, u, p."""
        self._once("rotor_thrusts", f)

    def nominal_reference(self, r):
        """The flat reference at rest (hover) as an expression of p; zeros if not declared."""
        self._once("nominal_reference", r)

    def max_substep(self, seconds):
        """The longest RK4 substep (s) the dynamics are stable and accurate with."""
        self._once("max_substep", seconds)

    def states_of(self, vector, group):
        """The slice of ``vector`` (laid out like the states) owned by ``group``."""
        return self.layout("states").of(vector, group)

    def inputs_of(self, vector, group):
        """The slice of ``vector`` (laid out like the inputs) owned by ``group``."""
        return self.layout("inputs").of(vector, group)

    # Build --------------------------------------------------------------------

    def _require(self, field):
        if field not in self._pieces:
            raise DeclarationError(self.name, field, "not declared")
        return self._pieces[field]

    def _expression(self, field, expression, inputs, rows=None):
        """``expression`` as a column, checked for its size and to depend on ``inputs`` only."""
        value = column(self.name, field, expression)
        if rows is not None and value.shape[0] != rows:
            raise DeclarationError(self.name, field, f"{value.shape[0]} rows, expected {rows}")
        others = free_symbols([symbol for _, symbol in inputs], value)
        if others:
            allowed = ", ".join(label for label, _ in inputs)
            raise DeclarationError(self.name, field, f"depends on {', '.join(others)}; it may depend on {allowed} only")
        return value

    def _ends(self, field, value, size, inputs):
        """A bound end as ``size`` entries (None, a number or an expression of ``inputs``)."""
        if value is None or isinstance(value, (int, float)):
            values = [value] * size
        elif isinstance(value, (ca.SX, ca.DM)):
            vector = ca.SX(value)
            values = [vector] * size if vector.numel() == 1 else [vector[i] for i in range(vector.numel())]
        else:
            values = list(value)
        if len(values) != size:
            raise DeclarationError(self.name, field, f"{len(values)} values, expected {size}")
        ends = []
        for end in values:
            if end is None or isinstance(end, (int, float)):
                if end is not None and math.isnan(end):
                    raise DeclarationError(self.name, field, "NaN is not a bound")
                ends.append(None if end is None or math.isinf(end) else float(end))
            elif not inputs:
                raise DeclarationError(self.name, field, f"{end}: expected a number")
            else:
                ends.append(self._expression(field, end, inputs, 1))
        return ends

    def _bounds(self, field, lower, upper, size, inputs):
        lowers = self._ends(f"{field}.lower", lower, size, inputs)
        uppers = self._ends(f"{field}.upper", upper, size, inputs)
        for i, (low, high) in enumerate(zip(lowers, uppers)):
            if isinstance(low, float) and isinstance(high, float) and low > high:
                raise DeclarationError(self.name, field, f"component {i}: lower {low} > upper {high}")
        return [Bound(low, high) for low, high in zip(lowers, uppers)]

    def _group_bounds(self, field, layout, declared, inputs):
        """One Bound per component of ``layout`` from the per-group declarations."""
        bounds = [Bound(None, None)] * layout.size
        for group, (lower, upper) in declared.items():
            if not layout.has(group):
                raise DeclarationError(self.name, f"{field}.{group}", f"no such group; declared: {[g.name for g in layout.groups]}")
            start, size = layout.start(group), layout.group(group).size
            bounds[start : start + size] = self._bounds(f"{field}.{group}", lower, upper, size, inputs)
        return bounds

    def _terms(self, field, declared, inputs, terminal_inputs):
        """Residual terms (stage, terminal) from the residual declarations."""
        stage, terminal, names = [], [], set()
        for group, components, expression, weight, is_terminal in declared:
            where = f"{field} {group}"
            if not isinstance(group, str) or not IDENTIFIER.match(group):
                raise DeclarationError(self.name, where, "the group name is not an identifier")
            if group in names:
                raise DeclarationError(self.name, where, "group declared twice")
            names.add(group)
            self._check_group(where, Group(group, components, ""))
            value = self._expression(where, expression, terminal_inputs if is_terminal else inputs, len(components))
            weights = [weight] * len(components) if isinstance(weight, (int, float)) else list(weight)
            if len(weights) != len(components) or not all(isinstance(w, (int, float)) and math.isfinite(w) and w >= 0 for w in weights):
                raise DeclarationError(self.name, f"{where}.weight", f"{weight!r}: expected a number >= 0, or one per component ({len(components)})")
            for i, suffix in enumerate(components):
                term = ResidualTerm(group if components == SCALAR else f"{group}_{suffix}", value[i], float(weights[i]), group)
                stage.append(term)
                if is_terminal:
                    terminal.append(term)
        return stage, terminal

    def build(self):
        """The validated ``Model``; a ``DeclarationError`` names what is wrong."""
        states, inputs = self.layout("states"), self.layout("inputs")
        reference, measurement = self.layout("reference"), self.layout("measurement")
        params = self.p
        x, u, p = states.symbol, inputs.symbol, params.symbol
        xup = [("x", x), ("u", u), ("p", p)]
        xdot = self._expression("dynamics", self._require("dynamics"), xup, states.size)

        if not self._residuals:
            raise DeclarationError(self.name, "residual", "no residual declared")
        stage, terminal = self._terms(
            "residual",
            self._residuals,
            xup + [("xref", self.xref), ("uref", self.uref)],
            [("x", x), ("p", p), ("xref", self.xref)],
        )
        if not terminal:
            raise DeclarationError(self.name, "residual", "no terminal residual declared (residual(..., terminal=True))")

        constraint_rows, constraint_bounds, names = [], [], set()
        for group, components, expression, lower, upper in self._constraints:
            where = f"constraint {group}"
            if group in names:
                raise DeclarationError(self.name, where, "group declared twice")
            names.add(group)
            self._check_group(where, Group(group, components, ""))
            constraint_rows.append(self._expression(where, expression, xup, len(components)))
            constraint_bounds += self._bounds(where, lower, upper, len(components), [("p", p)])
        constraints = ca.vertcat(*constraint_rows) if constraint_rows else ca.SX(0, 1)

        input_bounds = self._group_bounds("input_bounds", inputs, self._input_bounds, [("p", p)])
        state_bound_list = self._group_bounds("state_bounds", states, self._state_bounds, [])
        state_bounds = {
            name: bound
            for name, bound in zip(states.names(), state_bound_list)
            if bound.lower is not None or bound.upper is not None
        }

        xref_r, uref_r = self._require("reference_map")
        rp = [("r", reference.symbol), ("p", p)]
        reference_state = self._expression("reference_map.xref", xref_r, rp, states.size)
        reference_input = self._expression("reference_map.uref", uref_r, rp, inputs.size)
        state_from_measurement = self._expression(
            "measurement_map", self._require("measurement_map"), [("meas", measurement.symbol), ("p", p)], states.size
        )

        command_layout = self.layout("command")
        expression, declared_bounds = self._require("command")
        command = self._expression("command", expression, [("x0", x), ("u0", u), ("x1", self.x1), ("p", p)], command_layout.size)
        command_bounds = self._group_bounds("command.bounds", command_layout, declared_bounds, [])

        rotor_thrusts = self._expression("rotor_thrusts", self._require("rotor_thrusts"), xup)
        if rotor_thrusts.shape[0] == 0:
            raise DeclarationError(self.name, "rotor_thrusts", "no rows")
        nominal = self._pieces.get("nominal_reference", ca.SX.zeros(reference.size))
        nominal_reference = self._expression("nominal_reference", nominal, [("p", p)], reference.size)

        max_substep = self._require("max_substep")
        if not isinstance(max_substep, (int, float)) or not (math.isfinite(max_substep) and max_substep > 0):
            raise DeclarationError(self.name, "max_substep", f"{max_substep!r}: expected a positive number of seconds")

        return Model(
            name=self.name,
            description=self.description,
            states=states,
            inputs=inputs,
            params=params,
            xdot=xdot,
            xref=self.xref,
            uref=self.uref,
            residual=stage,
            terminal_residual=terminal,
            constraints=constraints,
            constraint_bounds=constraint_bounds,
            input_bounds=input_bounds,
            state_bounds=state_bounds,
            x1=self.x1,
            command=command,
            command_layout=command_layout,
            command_bounds=command_bounds,
            rotor_thrusts=rotor_thrusts,
            reference_layout=reference,
            reference_state=reference_state,
            reference_input=reference_input,
            nominal_reference=nominal_reference,
            measurement_layout=measurement,
            state_from_measurement=state_from_measurement,
            max_substep=float(max_substep),
            sources=self.sources,
        )
