"""Golden values: CasADi's own evaluation of every generated function at
seeded points (hover, large body rates, saturated inputs, quaternions far
from identity, random), for the Rust golden tests.

The points are the same bits on every machine: they are made with IEEE-754
arithmetic and square roots only (correctly rounded everywhere), from
numpy's uniform draws in [0, 1) (the bit generator's integers times 2^-53). No
BLAS call (``np.linalg.norm`` goes through ``dot``, whose summation order
depends on the OpenBLAS kernel), no libm function (``sin``, ``cos``, and
``exp``/``log`` inside ``Generator.normal``, differ in the last bit between
libm builds, SIMD paths and CPUs).
"""

import math

import casadi as ca
import numpy as np

from .functions import model_functions
from .ir import SCHEMA_VERSION
from .declare import DeclarationError
from .symbols import BODY_RATES, UNIT_QUATERNION

SEED = 20261213
GRID_STEPS = (0.01, 0.02, 0.04, 0.08)
"""The paper's interval lengths, plus the 100 Hz control period."""

ARGUMENTS = ("x", "x1", "u", "p", "dt", "xref", "uref", "r", "meas")
"""Every value a point carries; each function reads the ones it names (x0 = x, u0 = u)."""


def uniform(rng, low, high, size):
    """Uniform draws in [low, high): ``rng.random`` (an integer times 2^-53,
    exact) scaled and shifted by two separate numpy ops. ``Generator.uniform``
    computes the same ``low + (high - low) * r`` in one C expression, which a
    compiler may fuse into an FMA (clang does by default, as on arm64 macOS)."""
    return low + (high - low) * rng.random(size)


def normalised(vector):
    """``vector`` over its Euclidean norm (an exactly rounded sum of squares, one sqrt)."""
    vector = np.asarray(vector, dtype=float)
    return vector / math.sqrt(math.fsum(float(v) * float(v) for v in vector))


def random_quaternion(rng):
    """A unit quaternion from a uniform draw in [-1, 1]^4 (away from the origin)."""
    while True:
        q = uniform(rng, -1.0, 1.0, 4)
        if math.fsum(float(v) * float(v) for v in q) > 0.01:
            return normalised(q)


def cos_sin(angle):
    """(cos, sin) of ``angle`` (|angle| <= 4) by their Taylor series in IEEE-754 arithmetic.

    Not libm's, whose last bit differs between builds and CPUs: 60 terms
    summed in a fixed order, accurate to ~1e-16 for these angles and the
    same bits everywhere.
    """
    if abs(angle) > 4.0:
        raise ValueError(f"cos_sin: |{angle}| > 4")
    cos, sin, term = 0.0, 0.0, 1.0
    for k in range(60):  # term = angle^k / k!, signs + + - - in turn
        signed = -term if k % 4 >= 2 else term
        if k % 2 == 0:
            cos += signed
        else:
            sin += signed
        term = term * angle / (k + 1)
    return cos, sin


def axis_angle(axis, angle):
    cos, sin = cos_sin(angle / 2)
    return np.concatenate([[cos], sin * normalised(axis)])


def centred_uniform(rng, scale, size):
    """Uniform draws centred on 0 with standard deviation ``scale``: where
    normal draws would do, without their sampler's libm calls."""
    return uniform(rng, -math.sqrt(3.0) * scale, math.sqrt(3.0) * scale, size)


class PointFactory:
    """Builds the evaluation points of one model from its own nominal (hover) reference.

    Points that set an attitude or body rates need a unit-quaternion or
    body-rates state group; a model without one gets as many more random
    points instead. Draws follow the declared groups in order: a reference
    or measurement group that is no state is drawn from its ``typical``
    range, an unbounded input from its group's.
    """

    def __init__(self, model, functions, rng):
        self.model = model
        self.rng = rng
        self.p = np.array(model.params.defaults())
        nominal = ca.Function("nominal", [model.params.symbol], [model.nominal_reference])
        self.hover_reference = np.array(nominal(self.p), dtype=float).ravel()
        xref, uref = functions["reference"](self.hover_reference, self.p)
        self.x_hover = np.array(xref).ravel()
        self.u_hover = np.array(uref).ravel()
        quaternions = model.states.of_kind(UNIT_QUATERNION)
        rates = model.states.of_kind(BODY_RATES)
        self.q_start = model.states.start(quaternions[0].name) if quaternions else None
        self.w_start = model.states.start(rates[0].name) if rates else None
        lower, upper, _, _ = functions["bounds"](self.p)
        self.u_lower = self.finite_input_ends(np.array(lower, dtype=float).ravel(), 0)
        self.u_upper = self.finite_input_ends(np.array(upper, dtype=float).ravel(), 1)

    def finite_input_ends(self, ends, which):
        """Input bound ends at the default parameters, an unbounded end replaced by its group's typical range."""
        inputs = self.model.inputs
        for group in inputs.groups:
            start = inputs.start(group.name)
            for i in range(start, start + group.size):
                if not math.isfinite(ends[i]):
                    if group.typical is None:
                        raise DeclarationError(
                            self.model.name,
                            f"inputs.{group.name}",
                            "unbounded, so the golden points need its typical range: Group(..., typical=(low, high))",
                        )
                    ends[i] = group.typical[which]
        return ends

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
        """A plausible measurement: the state's groups where the measurement has
        them (same name and size), typical values for the others."""
        layout, states = self.model.measurement_layout, self.model.states
        meas = np.zeros(layout.size)
        for group in layout.groups:
            start = layout.start(group.name)
            if states.has(group.name) and states.group(group.name).size == group.size:
                meas[start : start + group.size] = states.of(x, group.name)
            elif group.typical is not None:
                meas[start : start + group.size] = uniform(self.rng, *group.typical, group.size)
            else:
                raise DeclarationError(
                    self.model.name,
                    f"measurement.{group.name}",
                    "no state group of that name and size, so the golden points need its typical range",
                )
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
        x = self.x_hover * uniform(self.rng, 0.5, 1.5, self.model.nx) + centred_uniform(self.rng, 2.0, self.model.nx)
        for group in self.model.states.of_kind(UNIT_QUATERNION):
            start = self.model.states.start(group.name)
            x[start : start + 4] = random_quaternion(self.rng)
        return x

    def random_input(self):
        span = self.u_upper - self.u_lower
        return self.u_lower - 0.1 * span + uniform(self.rng, 0, 1.2, self.model.nu) * span

    def random_reference(self):
        layout = self.model.reference_layout
        r = centred_uniform(self.rng, 3.0, layout.size)
        for group in layout.groups:
            start = layout.start(group.name)
            if group.kind == UNIT_QUATERNION:
                r[start : start + 4] = random_quaternion(self.rng)
            elif group.typical is not None:
                r[start : start + group.size] = uniform(self.rng, *group.typical, group.size)
        return r

    def all_points(self):
        points = [self.point("hover")]
        skipped = 0
        if self.q_start is not None:
            points.append(self.point("hover, yawed 90 deg", x=self.with_attitude(axis_angle([0, 0, 1], np.pi / 2))))
        else:
            skipped += 1
        if self.w_start is not None:
            points.append(self.point("large body rates", x=self.with_rates([9.0, -9.0, 4.5]), dt=0.04))
            points.append(self.point("large negative body rates", x=self.with_rates([-12.0, 7.0, -6.0]), dt=0.08))
        else:
            skipped += 2
        points += [
            self.point("inputs at lower bounds", u=self.u_lower.copy(), dt=0.08),
            self.point("inputs at upper bounds", u=self.u_upper.copy(), dt=0.08),
            self.point("inputs beyond upper bounds", u=1.2 * self.u_upper, dt=0.02),
        ]
        if self.q_start is not None:
            points += [
                self.point("upside down", x=self.with_attitude(axis_angle([1, 0, 0], np.pi))),
                self.point("tilted 170 deg", x=self.with_attitude(axis_angle([1, 1, 0], 170 * np.pi / 180)), dt=0.04),
                self.point(
                    "attitude far from reference",
                    x=self.with_attitude(axis_angle([0.3, -0.5, 0.8], 2.5)),
                    xref=self.with_attitude(axis_angle([-0.7, 0.2, 0.4], 1.9)),
                ),
                self.point("negative quaternion hemisphere", x=self.with_attitude(-axis_angle([0.2, 0.9, 0.1], 0.7))),
            ]
        else:
            skipped += 4
        for k in range(13 + skipped):
            p = self.p * uniform(self.rng, 0.8, 1.2, self.model.np)
            scales = np.array([parameter.scale for parameter in self.model.params.declared])
            zero = self.p == 0
            p[zero] = uniform(self.rng, -0.5, 0.5, np.count_nonzero(zero)) * scales[zero]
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
    """Golden evaluations of every function of ``model`` at 24 seeded points."""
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
