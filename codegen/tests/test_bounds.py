"""Bounds are expressions of the parameters: the generated ``bounds`` function
gives the closed forms at any f_max, f_min and collective limit."""

import math

import numpy as np
import pytest

RATE_LIMITS = [6.0, 6.0, 3.0]


def bounds_at(models, functions, name, **overrides):
    model = models[name]
    names = [p.name for p in model.params.declared]
    p = np.array(model.params.defaults())
    for key, value in overrides.items():
        p[names.index(key)] = value
    return [np.array(v).ravel() for v in functions[name]["bounds"](p)]


@pytest.mark.parametrize("f_max", [17.0, 20.0, 9.5])
def test_lol_throttle_and_mixer_bounds_follow_f_max(models, functions, f_max):
    lbu, ubu, lbh, ubh = bounds_at(models, functions, "lol", f_max=f_max)
    # The throttle bounds the collective 4 f_max t_c^2 to [2.0, 53.4] N; the mixer rows
    # bound each rotor's thrust f_max r^2 to [0.5, f_max] N.
    np.testing.assert_array_equal(lbu, [math.sqrt(2.0 / (4 * f_max))] + [-l for l in RATE_LIMITS])
    np.testing.assert_array_equal(ubu, [math.sqrt(53.4 / (4 * f_max))] + RATE_LIMITS)
    np.testing.assert_array_equal(lbh, [math.sqrt(0.5 / f_max)] * 4)
    np.testing.assert_array_equal(ubh, [1.0] * 4)


def test_lol_collective_limits_are_newtons(models, functions):
    lbu, ubu, _, _ = bounds_at(models, functions, "lol", collective_min=4.0, collective_max=40.0, f_max=17.0)
    assert 4 * 17.0 * lbu[0] ** 2 == pytest.approx(4.0, rel=1e-15)
    assert 4 * 17.0 * ubu[0] ** 2 == pytest.approx(40.0, rel=1e-15)


@pytest.mark.parametrize("name", ["standard", "motor_force"])
def test_thrust_input_bounds_follow_f_min_and_f_max(models, functions, name):
    lbu, ubu, lbh, ubh = bounds_at(models, functions, name, f_min=0.8, f_max=21.0)
    np.testing.assert_array_equal(lbu, [0.8] * 4)
    np.testing.assert_array_equal(ubu, [21.0] * 4)
    assert lbh.size == ubh.size == 0


def test_motor_speed_bounds_follow_f_max(models, functions):
    lbu, ubu, _, _ = bounds_at(models, functions, "motor_speed", f_max=20.0)
    np.testing.assert_array_equal(lbu, [math.sqrt(0.5 / 20.0)] * 4)
    np.testing.assert_array_equal(ubu, [1.0] * 4)


def test_default_bounds_are_the_papers_configuration(models, functions):
    # f_max 17 N, f_min 0.5 N, collective 2.0 - 53.4 N (PARAMETERS.md).
    lbu, ubu, lbh, _ = bounds_at(models, functions, "lol")
    assert (lbu[0], ubu[0], lbh[0]) == (math.sqrt(0.5 / 17.0), math.sqrt(53.4 / 68.0), math.sqrt(0.5 / 17.0))
    lbu, ubu, _, _ = bounds_at(models, functions, "standard")
    assert (lbu[0], ubu[0]) == (0.5, 17.0)
