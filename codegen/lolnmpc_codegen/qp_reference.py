"""Reference RTI QP for the Rust golden test (tests/qp_golden.rs).

``python -m lolnmpc_codegen.qp_reference`` writes ``generated/qp_golden.json``:
for the standard and lol models, a horizon of N = 3 intervals (0.02, 0.04,
0.08 s; RK4 substeps ``ceil(dt / max_substep)``) and seeded linearisation
points, the fully condensed QP in the input deltas ``du`` built here with
CasADi from the model declaration alone:

- prediction ``dx_{k+1} = A_k dx_k + B_k du_k + (F_k(xbar_k, ubar_k) - xbar_{k+1})``
  with ``dx_0 = x_measured - xbar_0`` and ``A_k, B_k`` CasADi Jacobians of the
  substepped RK4 map ``F_k``;
- cost ``1/2 sum_k dt_k sum_i w_i (y_i + Jx dx_k + Ju du_k)_i^2`` plus the
  terminal ``1/2 sum_i we_i (ye + Je dx_N)_i^2`` (Gauss-Newton, acados' cost
  scaling), giving the Hessian ``H`` and gradient ``g`` at ``du = 0``;
- constraint rows, node by node: the bounded states at nodes 1..N, then the
  path constraints ``h + Hx dx_k + Hu du_k`` at nodes 0..N-1, each as its
  coefficients in ``du`` and its value at ``du = 0``.
"""

import argparse
import json
import math
from pathlib import Path

import casadi as ca
import numpy as np

from .functions import rk4_step
from .golden import centred_uniform, normalised
from .models import lol_model, standard_model

GRID = (0.02, 0.04, 0.08)
SEEDS = (11, 12)
OUT = Path(__file__).resolve().parents[2] / "generated" / "qp_golden.json"


def substeps(dt, max_substep):
    """RK4 substeps of an interval (the same slack as the Rust runtime)."""
    return max(1, math.ceil(dt / max_substep * (1 - 1e-12)))


def hover_point(model, params):
    """The model's own state and input for a hover reference at (0, 0, 1)."""
    r = np.zeros(model.reference.numel())
    r[2], r[3] = 1.0, 1.0
    mass = params[[p.name for p in model.params.declared].index("mass")]
    gravity = params[[p.name for p in model.params.declared].index("gravity")]
    r[13:17] = mass * gravity / 4
    ref = ca.Function("ref", [model.reference, model.params.symbol], [model.reference_state, model.reference_input])
    xs, us = ref(r, params)
    return np.array(xs).ravel(), np.array(us).ravel()


def perturbed(model, x, u, rng, scale):
    """A seeded point near (x, u) with a unit quaternion (no BLAS or libm call:
    the same bits on every machine, as the golden points)."""
    x = x + centred_uniform(rng, scale, x.size)
    u = u + centred_uniform(rng, 0.1 * scale, u.size)
    q = model.states.start("q")
    x[q : q + 4] = normalised(x[q : q + 4])
    return x, u


def case(model, seed):
    """One golden case: seeded points and the condensed QP built from them."""
    rng = np.random.default_rng(seed)
    nx, nu, n = model.nx, model.nu, len(GRID)
    x, u, p = model.states.symbol, model.inputs.symbol, model.params.symbol
    params = np.array([pr.default for pr in model.params.declared])
    x_h, u_h = hover_point(model, params)
    xbar, ubar, xref, uref = [], [], [], []
    for _ in range(n + 1):
        xk, uk = perturbed(model, x_h, u_h, rng, 0.05)
        xbar.append(xk)
        ubar.append(uk)
        xr, ur = perturbed(model, x_h, u_h, rng, 0.05)
        xref.append(xr)
        uref.append(ur)
    ubar = ubar[:n]
    x_measured, _ = perturbed(model, xbar[0], ubar[0], rng, 0.02)

    continuous = ca.Function("f", [x, u, p], [model.xdot])
    y = ca.vertcat(*[t.expression for t in model.residual])
    w = np.array([t.weight for t in model.residual])
    ye = ca.vertcat(*[t.expression for t in model.terminal_residual])
    we = np.array([t.weight for t in model.terminal_residual])
    stage = ca.Function("stage", [x, u, p, model.xref, model.uref], [y, ca.jacobian(y, x), ca.jacobian(y, u)])
    terminal = ca.Function("terminal", [x, p, model.xref], [ye, ca.jacobian(ye, x)])
    path = ca.Function("path", [x, u, p], [model.constraints, ca.jacobian(model.constraints, x), ca.jacobian(model.constraints, u)])
    names = model.states.names()
    bounded = sorted(names.index(name) for name in model.state_bounds)

    du = ca.SX.sym("du", n * nu)
    dx = ca.DM(x_measured - xbar[0])
    cost = 0
    rows = []
    for k in range(n + 1):
        if k >= 1:
            rows += [xbar[k][i] + dx[i] for i in bounded]
        if k == n:
            break
        duk = du[k * nu : (k + 1) * nu]
        hk, hx, hu = path(xbar[k], ubar[k], params)
        rows += [hk[i] + (hx @ dx + hu @ duk)[i] for i in range(hk.numel())]
        yk, jx, ju = stage(xbar[k], ubar[k], params, xref[k], uref[k])
        res = yk + jx @ dx + ju @ duk
        cost += 0.5 * GRID[k] * ca.sum1(w * res**2)
        s = substeps(GRID[k], model.max_substep)
        xn = x
        for _ in range(s):
            xn = rk4_step(lambda xs, us: continuous(xs, us, p), xn, u, GRID[k] / s)
        step = ca.Function("step", [x, u, p], [xn, ca.jacobian(xn, x), ca.jacobian(xn, u)])
        fk, ak, bk = step(xbar[k], ubar[k], params)
        dx = ak @ dx + bk @ duk + (fk - xbar[k + 1])
    yn, jn = terminal(xbar[n], params, xref[n])
    cost += 0.5 * ca.sum1(we * (yn + jn @ dx) ** 2)

    hessian, gradient = ca.hessian(cost, du)
    evaluate = ca.Function("qp", [du], [hessian, gradient, ca.jacobian(ca.vertcat(*rows), du), ca.vertcat(*rows)])
    h_val, g_val, coef, offset = (np.array(v) for v in evaluate(np.zeros(n * nu)))
    flat = lambda vs: [float(v) for vec in vs for v in vec]
    return {
        "model": model.name,
        "seed": seed,
        "x_measured": [float(v) for v in x_measured],
        "xbar": flat(xbar),
        "ubar": flat(ubar),
        "xref": flat(xref),
        "uref": flat(uref),
        "hessian": [float(v) for v in h_val.ravel(order="F")],
        "gradient": [float(v) for v in g_val.ravel()],
        "rows": [{"coef": [float(c) for c in coef[i]], "offset": float(offset[i, 0])} for i in range(coef.shape[0])],
    }


def document():
    """The golden document: every model and seed."""
    cases = [case(make(), seed) for make in (standard_model, lol_model) for seed in SEEDS]
    return {"schema_version": 1, "casadi_version": ca.__version__, "grid": list(GRID), "cases": cases}


def dumps(doc):
    """The golden document as the file's text."""
    return json.dumps(doc, indent=1) + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m lolnmpc_codegen.qp_reference", description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=OUT, help=f"output file (default {OUT})")
    args = parser.parse_args(argv)
    args.out.write_text(dumps(document()))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
