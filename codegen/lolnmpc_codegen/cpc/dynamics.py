"""The standard model (13 states, rotor-thrust inputs) with the flown
vehicle's parameters substituted, and its RK4 discretisation."""

import casadi as ca

from ..models import standard_model
from .cases import VEHICLE


def vehicle_dynamics():
    """CasADi Function ``xdot(x[13], f[4]) -> xdot[13]`` of the flown vehicle.

    Every runtime parameter the standard model's dynamics depend on must have
    a value in ``VEHICLE``; a missing one raises naming it. (The thrust
    limits ``f_min``, ``f_max`` only bound the NMPC's inputs; the CPC cases
    carry their own.)
    """
    model = standard_model()
    names = [p.name for p in model.params.declared if ca.depends_on(model.xdot, model.params[p.name])]
    missing = [name for name in names if name not in VEHICLE]
    if missing:
        raise ValueError(f"cpc.cases.VEHICLE has no value for standard-model parameter(s) {missing}")
    symbols = ca.vertcat(*[model.params[name] for name in names])
    xdot = ca.substitute(model.xdot, symbols, ca.DM([VEHICLE[name] for name in names]))
    return ca.Function("xdot", [model.states.symbol, model.inputs.symbol], [xdot], ["x", "f"], ["xdot"])


def rk4_step(xdot):
    """CasADi Function ``step(x, f, dt) -> x_next``: one explicit RK4 step, f held constant."""
    x = ca.SX.sym("x", xdot.size1_in(0))
    f = ca.SX.sym("f", xdot.size1_in(1))
    dt = ca.SX.sym("dt")
    k1 = xdot(x, f)
    k2 = xdot(x + dt / 2 * k1, f)
    k3 = xdot(x + dt / 2 * k2, f)
    k4 = xdot(x + dt * k3, f)
    x_next = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return ca.Function("rk4_step", [x, f, dt], [x_next], ["x", "f", "dt"], ["x_next"])
