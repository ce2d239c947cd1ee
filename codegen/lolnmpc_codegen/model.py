"""What a model declaration produces: symbols, expressions, names, defaults.

A ``Model`` is built and validated by ``declare.ModelBuilder``; the OCP
function builder (``functions``), the IR writer (``ir``) and the golden
points (``golden``) read it.
"""

from dataclasses import dataclass, field
import casadi as ca

from .symbols import Layout, Parameters


@dataclass(frozen=True)
class ResidualTerm:
    """One least-squares residual component, its default weight and the
    residual group it belongs to (``p``, ``att``, ``f``, ...)."""

    name: str
    expression: ca.SX
    weight: float
    group: str


@dataclass(frozen=True)
class Bound:
    """A closed interval; None for an unbounded end.

    An end is a number or an expression of the parameters (``f_max``,
    ``f_min``, ...): the IR's ``bounds`` function evaluates it at run time,
    so bounds follow the parameters a controller is built with.
    """

    lower: float | ca.SX | None
    upper: float | ca.SX | None


@dataclass
class Model:
    """A complete model declaration, ready for the OCP function builder."""

    name: str
    description: str
    states: Layout
    inputs: Layout
    params: Parameters
    xdot: ca.SX
    # Symbols the residuals and the reference/measurement maps are written in.
    xref: ca.SX
    uref: ca.SX
    residual: list
    terminal_residual: list
    constraints: ca.SX
    constraint_bounds: list
    input_bounds: list
    state_bounds: dict  # state component name -> Bound
    x1: ca.SX  # predicted state at node 1, for the command
    command: ca.SX
    command_layout: Layout
    command_bounds: list  # one Bound of numbers per command component
    rotor_thrusts: ca.SX
    reference_layout: Layout  # the flat reference r, its symbol
    reference_state: ca.SX
    reference_input: ca.SX
    nominal_reference: ca.SX  # r at rest (hover), an expression of the parameters
    measurement_layout: Layout  # the measurement vector meas, its symbol
    state_from_measurement: ca.SX
    max_substep: float
    sources: tuple = field(default_factory=tuple)  # declaration files outside the package (source hash)

    @property
    def reference(self):
        """The flat reference symbol r."""
        return self.reference_layout.symbol

    @property
    def measurement(self):
        """The measurement symbol meas."""
        return self.measurement_layout.symbol

    @property
    def nx(self):
        return self.states.size

    @property
    def nu(self):
        return self.inputs.size

    @property
    def np(self):
        return self.params.size
