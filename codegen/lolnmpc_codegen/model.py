"""What a model declaration produces: symbols, expressions, names, defaults."""

from dataclasses import dataclass, field

import casadi as ca

from .symbols import Layout, Parameters

REFERENCE_SIZE = 17
"""Flat full-state reference: p(3), q(4, w first), v(3), w(3), f(4) rotor thrusts (N)."""

MEASUREMENT_SIZE = 20
"""Measurement: p(3), q(4), v(3), w(3), f_esc(4) (N), i_rate(3) (rate integrator)."""

COMMAND_SIZE = 4
"""Low-level command: collective thrust (N), body rates w_c(3) (rad/s)."""


@dataclass(frozen=True)
class ResidualTerm:
    """One least-squares residual component and its default weight."""

    name: str
    expression: ca.SX
    weight: float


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
    rotor_thrusts: ca.SX
    reference: ca.SX  # flat reference symbol r
    reference_state: ca.SX
    reference_input: ca.SX
    measurement: ca.SX
    state_from_measurement: ca.SX
    max_substep: float
    notes: list = field(default_factory=list)

    @property
    def nx(self):
        return self.states.size

    @property
    def nu(self):
        return self.inputs.size

    @property
    def np(self):
        return self.params.size
