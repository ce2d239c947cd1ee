"""Golden values: CasADi's own evaluation of every generated function at
seeded points (hover, large body rates, saturated inputs, quaternions far
from identity, random), for the Rust golden tests."""

import casadi as ca
import numpy as np

from .functions import model_functions
from .ir import SCHEMA_VERSION
from .models.common import GRAVITY, MEASUREMENT, REFERENCE

SEED = 20261213
GRID_STEPS = (0.01, 0.02, 0.04, 0.08)
"""The paper's interval lengths, plus the 100 Hz control period."""

ARGUMENTS = ("x", "x1", "u", "p", "dt", "xref", "uref", "r", "meas")
"""Every value a point carries; each function reads the ones it names (x0 = x, u0 = u)."""


def random_quaternion(rng):
    q = rng.normal(size=4)
    return q / np.linalg.norm(q)


def axis_angle(axis, angle):
    axis = np.asarray(axis, dtype=float)
    axis = axis / np.linalg.norm(axis)
    return np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * axis])


class PointFactory:
    """Builds the evaluation points of one model from its own hover reference."""

    def __init__(self, model, functions, rng):
        self.model = model
        self.rng = rng
        self.p = np.array(model.params.defaults())
        mass = self.p[[pr.name for pr in model.params.declared].index("mass")]
        self.hover_reference = np.zeros(REFERENCE.size)
        self.hover_reference[REFERENCE.start("q")] = 1.0
        self.hover_reference[REFERENCE.start("f") : REFERENCE.start("f") + 4] = mass * GRAVITY / 4
        xref, uref = functions["reference"](self.hover_reference, self.p)
        self.x_hover = np.array(xref).ravel()
        self.u_hover = np.array(uref).ravel()
        self.q_start = model.states.start("q")
        self.w_start = model.states.start("w")
        lower = [b.lower for b in model.input_bounds]
        upper = [b.upper for b in model.input_bounds]
        self.u_lower = np.array(lower, dtype=float)
        self.u_upper = np.array(upper, dtype=float)

    def point(self, label, x=None, u=None, p=None, dt=0.02, **overrides):
        x = self.x_hover.copy() if x is None else x
        values = {
            "x": x,
            "x1": overrides.pop("x1", x),
            "u": self.u_hover.copy() if u is None else u,
            "p": self.p.copy() if p is None else p,
            "dt": np.array([dt]),
            "xref": overrides.pop("xref", self.x_hover.copy()),
            "uref": overrides.pop("uref", self.u_hover.copy()),
            "r": overrides.pop("r", self.hover_reference.copy()),
            "meas": overrides.pop("meas", self.measurement(x)),
        }
        assert not overrides, overrides
        return label, values

    def measurement(self, x):
        """A plausible measurement: the rigid-body part of x, rotor thrusts, small integrator."""
        meas = np.zeros(MEASUREMENT.size)
        meas[:13] = x[:13]
        meas[MEASUREMENT.start("f_esc") : MEASUREMENT.start("f_esc") + 4] = self.rng.uniform(0.5, 17.0, 4)
        meas[MEASUREMENT.start("i_rate") : MEASUREMENT.start("i_rate") + 3] = self.rng.uniform(-0.2, 0.2, 3)
        return meas

    def with_attitude(self, q, base=None):
        x = (self.x_hover if base is None else base).copy()
        x[self.q_start : self.q_start + 4] = q
        return x

    def with_rates(self, w):
        x = self.x_hover.copy()
        x[self.w_start : self.w_start + 3] = w
        return x

    def random_state(self):
        x = self.x_hover * self.rng.uniform(0.5, 1.5, self.model.nx) + self.rng.normal(scale=2.0, size=self.model.nx)
        x[self.q_start : self.q_start + 4] = random_quaternion(self.rng)
        return x

    def random_input(self):
        span = self.u_upper - self.u_lower
        return self.u_lower - 0.1 * span + self.rng.uniform(0, 1.2, self.model.nu) * span

    def random_reference(self):
        r = self.rng.normal(scale=3.0, size=REFERENCE.size)
        r[REFERENCE.start("q") : REFERENCE.start("q") + 4] = random_quaternion(self.rng)
        r[REFERENCE.start("f") : REFERENCE.start("f") + 4] = self.rng.uniform(0.5, 17.0, 4)
        return r

    def all_points(self):
        points = [
            self.point("hover"),
            self.point("hover, yawed 90 deg", x=self.with_attitude(axis_angle([0, 0, 1], np.pi / 2))),
            self.point("large body rates", x=self.with_rates([9.0, -9.0, 4.5]), dt=0.04),
            self.point("large negative body rates", x=self.with_rates([-12.0, 7.0, -6.0]), dt=0.08),
            self.point("inputs at lower bounds", u=self.u_lower.copy(), dt=0.08),
            self.point("inputs at upper bounds", u=self.u_upper.copy(), dt=0.08),
            self.point("inputs beyond upper bounds", u=1.2 * self.u_upper, dt=0.02),
            self.point("upside down", x=self.with_attitude(axis_angle([1, 0, 0], np.pi))),
            self.point("tilted 170 deg", x=self.with_attitude(axis_angle([1, 1, 0], 170 * np.pi / 180)), dt=0.04),
            self.point(
                "attitude far from reference",
                x=self.with_attitude(axis_angle([0.3, -0.5, 0.8], 2.5)),
                xref=self.with_attitude(axis_angle([-0.7, 0.2, 0.4], 1.9)),
            ),
            self.point("negative quaternion hemisphere", x=self.with_attitude(-axis_angle([0.2, 0.9, 0.1], 0.7))),
        ]
        for k in range(13):
            p = self.p * self.rng.uniform(0.8, 1.2, self.model.np)
            scales = np.array([parameter.scale for parameter in self.model.params.declared])
            zero = self.p == 0
            p[zero] = self.rng.uniform(-0.5, 0.5, np.count_nonzero(zero)) * scales[zero]
            points.append(
                self.point(
                    f"random {k}",
                    x=self.random_state(),
                    u=self.random_input(),
                    p=p,
                    dt=GRID_STEPS[k % len(GRID_STEPS)],
                    x1=self.random_state(),
                    xref=self.random_state(),
                    uref=self.random_input(),
                    r=self.random_reference(),
                )
            )
        return points


def _dense(value):
    return [float(v) for v in np.array(ca.DM(value)).ravel(order="F")]


def golden_document(model):
    """Golden evaluations of every function of ``model`` at >= 20 seeded points."""
    functions = model_functions(model)
    factory = PointFactory(model, functions, np.random.default_rng(SEED))
    points = []
    for label, values in factory.all_points():
        outputs = {}
        for name, function in functions.items():
            args = {
                function.name_in(i): values[{"x0": "x", "u0": "u"}.get(function.name_in(i), function.name_in(i))]
                for i in range(function.n_in())
            }
            result = function(**args)
            outputs[name] = {function.name_out(i): _dense(result[function.name_out(i)]) for i in range(function.n_out())}
        record = {"label": label}
        record.update({key: [float(v) for v in values[key]] for key in ARGUMENTS})
        record["outputs"] = outputs
        points.append(record)
    return {
        "schema_version": SCHEMA_VERSION,
        "model": model.name,
        "casadi_version": ca.__version__,
        "points": points,
    }
