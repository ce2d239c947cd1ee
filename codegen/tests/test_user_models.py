"""A model declared in a file outside the package (a point mass) goes through
``python -m lolnmpc_codegen FILE --out DIR``: its IR carries the declared
contract, and its golden values are CasADi's evaluation, checked here
against the analytic solution of the point mass."""

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

CODEGEN_DIR = Path(__file__).resolve().parents[1]

POINT_MASS = textwrap.dedent(
    '''
    """A point mass pushed by a force: a user's model, outside the package."""

    import casadi as ca

    from lolnmpc_codegen.declare import ModelBuilder
    from lolnmpc_codegen.symbols import XYZ, Group, Parameter

    FORCE = Group("force", XYZ, "N")


    def point_mass():
        b = ModelBuilder("point_mass", "a point mass pushed by a force (6 states, 3 inputs)")
        x = b.states(Group("p", XYZ, "m"), Group("v", XYZ, "m/s"))
        u = b.inputs(FORCE)
        p = b.parameters(
            Parameter("mass", "kg", 2.0, "mass"),
            Parameter("drag", "N s/m", 0.5, "linear drag"),
            Parameter("force_max", "N", 30.0, "force bound per axis"),
        )
        r = b.reference(Group("p", XYZ, "m"), Group("v", XYZ, "m/s"))
        meas = b.measurement(Group("p", XYZ, "m"), Group("v", XYZ, "m/s"))
        b.dynamics(ca.vertcat(x["v"], (u["force"] - p["drag"] * x["v"]) / p["mass"]))
        b.residual("p", x["p"] - b.states_of(b.xref, "p"), 10.0, XYZ, terminal=True)
        b.residual("v", x["v"] - b.states_of(b.xref, "v"), 1.0, XYZ, terminal=True)
        b.residual("force", u["force"] - b.uref, (0.1, 0.1, 0.2), XYZ)
        b.input_bounds("force", -p["force_max"], p["force_max"])
        b.state_bounds("v", -5.0, 5.0)
        b.reference_map(ca.vertcat(r["p"], r["v"]), ca.SX.zeros(3))
        b.measurement_map(ca.vertcat(meas["p"], meas["v"]))
        b.command(u["force"], FORCE, bounds={"force": (-40.0, 40.0)})
        b.rotor_thrusts(u["force"])
        b.max_substep(0.05)
        return b.build()


    def soft_quad():
        """The paper's rigid body from outside the package, with softer thrust weights."""
        from lolnmpc_codegen.models.rigid_body import RigidBodyBuilder
        from lolnmpc_codegen.models.standard import STANDARD_PARAMETERS
        from lolnmpc_codegen.symbols import ROTORS

        b = RigidBodyBuilder(
            "soft_quad",
            "the paper's rigid body declared outside the package, softer thrust weights",
            extra_states=(),
            inputs=(Group("f", ROTORS, "N"),),
            extra_params=STANDARD_PARAMETERS,
        )
        f = b.u["f"]
        b.dynamics(b.rigid_body_derivative(f))
        b.track()
        b.residual("f", f - b.uref, 0.05, ROTORS)
        b.input_bounds("f", b.p["f_min"], b.p["f_max"])
        b.low_level_command(ca.sum1(f), b.states_of(b.x1, "w"))
        b.rotor_thrusts(f)
        b.rigid_body_reference_map(ca.SX(0, 1), b.r["f"])
        b.rigid_body_measurement_map(ca.SX(0, 1))
        b.max_substep(0.08)
        return b.build()


    MODELS = [point_mass, soft_quad]
    '''
)


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    """The point mass declared in a temporary file and generated into another directory."""
    root = tmp_path_factory.mktemp("user")
    source = root / "my_models.py"
    source.write_text(POINT_MASS)
    out = root / "out"
    result = subprocess.run(
        [sys.executable, "-m", "lolnmpc_codegen", str(source), "--out", str(out)],
        cwd=CODEGEN_DIR,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr
    return {
        "ir": json.loads((out / "point_mass.ir.json").read_text()),
        "golden": json.loads((out / "point_mass.golden.json").read_text()),
        "soft_quad": json.loads((out / "soft_quad.golden.json").read_text()),
        "files": sorted(p.name for p in out.iterdir()),
    }


def test_the_file_generates_its_models_ir_and_golden_values(generated):
    assert generated["files"] == ["point_mass.golden.json", "point_mass.ir.json", "soft_quad.golden.json", "soft_quad.ir.json"]
    ir = generated["ir"]
    assert ir["dims"] == {"nx": 6, "nu": 3, "np": 3, "ny": 9, "nye": 6, "nh": 0, "nref": 6, "nmeas": 6, "ncmd": 3, "nrotors": 3}
    assert [r["weight"] for r in ir["residual"]] == [10.0] * 3 + [1.0] * 3 + [0.1, 0.1, 0.2]
    assert ir["residual_groups"] == [
        {"name": "p", "start": 0, "len": 3},
        {"name": "v", "start": 3, "len": 3},
        {"name": "force", "start": 6, "len": 3},
    ]
    assert ir["state_bounds"] == [{"index": i, "lower": -5.0, "upper": 5.0} for i in (3, 4, 5)]
    assert [c["lower"] for c in ir["command"]["components"]] == [-40.0] * 3
    # The reference's p and v reach the p and v rows; no reference feeds the force rows (uref = 0).
    assert ir["reference"]["feeds"] == [
        {"group": "p", "residual": ["p"], "terminal_residual": ["p"]},
        {"group": "v", "residual": ["v"], "terminal_residual": ["v"]},
    ]
    assert ir["measurement"]["sets"] == [{"group": "p", "states": ["p"]}, {"group": "v", "states": ["v"]}]


def test_the_golden_values_are_the_point_mass_physics(generated):
    # 24 points even without an attitude or body rates (random ones instead).
    points = generated["golden"]["points"]
    assert len(points) == 24
    for point in points:
        x, u, p = (np.array(point[k]) for k in ("x", "u", "p"))
        mass, drag, force_max = p
        xdot = np.array(point["outputs"]["dynamics"]["xdot"])
        np.testing.assert_allclose(xdot, np.concatenate([x[3:], (u - drag * x[3:]) / mass]), rtol=1e-14, atol=1e-14)
        bounds = point["outputs"]["bounds"]
        assert bounds["lbu"] == [-force_max] * 3 and bounds["ubu"] == [force_max] * 3
        y = np.array(point["outputs"]["residual"]["y"])
        np.testing.assert_allclose(y, np.concatenate([x - np.array(point["xref"]), u - np.array(point["uref"])]), atol=1e-14)
        # Linear dynamics: RK4 is exact up to the quartic term of exp(A dt).
        dt = point["dt"][0]
        a = np.array(point["outputs"]["step_sens"]["a"]).reshape(6, 6, order="F")
        k = drag / mass
        exact_vv = np.exp(-k * dt)
        taylor_vv = sum((-k * dt) ** n / np.prod(range(1, n + 1)) for n in range(5))
        assert a[3, 3] == pytest.approx(taylor_vv, rel=1e-14)
        assert abs(a[3, 3] - exact_vv) < (k * dt) ** 5


def test_a_users_rigid_body_model_has_the_paper_standard_models_dynamics(generated, functions):
    # Same builder, same equations: at every golden point the user's model's
    # dynamics are what the paper's standard model computes there.
    for point in generated["soft_quad"]["points"]:
        expected = functions["standard"]["dynamics"](point["x"], point["u"], point["p"])
        np.testing.assert_array_equal(point["outputs"]["dynamics"]["xdot"], np.array(expected).ravel(), err_msg=point["label"])
    assert generated["soft_quad"]["points"][0]["outputs"]["residual"]["y"][-4:] == [0.0] * 4


def test_the_source_hash_covers_the_users_file(generated, tmp_path):
    # The same declaration under another directory hashes the same (file name and contents).
    source = tmp_path / "my_models.py"
    source.write_text(POINT_MASS)
    subprocess.run(
        [sys.executable, "-m", "lolnmpc_codegen", str(source), "--out", str(tmp_path / "out")],
        cwd=CODEGEN_DIR,
        check=True,
        capture_output=True,
        timeout=300,
    )
    again = json.loads((tmp_path / "out" / "point_mass.ir.json").read_text())
    assert again["source_hash"] == generated["ir"]["source_hash"]
    source.write_text(POINT_MASS.replace('"mass", "kg", 2.0', '"mass", "kg", 2.5'))
    subprocess.run(
        [sys.executable, "-m", "lolnmpc_codegen", str(source), "--out", str(tmp_path / "out")],
        cwd=CODEGEN_DIR,
        check=True,
        capture_output=True,
        timeout=300,
    )
    changed = json.loads((tmp_path / "out" / "point_mass.ir.json").read_text())
    assert changed["source_hash"] != generated["ir"]["source_hash"]


@pytest.mark.parametrize(
    "text, message",
    [
        ("X = 1\n", "defines no MODELS"),
        ("MODELS = 3\n", "MODELS = 3: expected a non-empty list of functions"),
        ("import nonexistent_module\n", "importing it failed: ModuleNotFoundError"),
        ("MODELS = [lambda: 42]\n", "returned int, expected a built Model"),
        (POINT_MASS + "\nMODELS = [point_mass, lambda: point_mass()]\n", "model point_mass declared by both point_mass() and <lambda>()"),
    ],
)
def test_a_bad_declaration_file_is_named(tmp_path, text, message):
    source = tmp_path / "bad_models.py"
    source.write_text(text)
    result = subprocess.run(
        [sys.executable, "-m", "lolnmpc_codegen", str(source), "--out", str(tmp_path / "out")],
        cwd=CODEGEN_DIR,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 2
    assert str(source) in result.stderr and message in result.stderr, result.stderr


def test_a_declaration_file_needs_an_output_directory(tmp_path):
    source = tmp_path / "my_models.py"
    source.write_text(POINT_MASS)
    result = subprocess.run(
        [sys.executable, "-m", "lolnmpc_codegen", str(source)], cwd=CODEGEN_DIR, capture_output=True, text=True, timeout=300
    )
    assert result.returncode == 2 and "--out DIR is required" in result.stderr
