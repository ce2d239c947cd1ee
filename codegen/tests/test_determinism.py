"""The codegen output is a pure function of its source: the generator, run in
fresh processes under different numeric back ends (OpenBLAS kernels for two
CPU kinds and the machine's own, one and two BLAS threads, numpy's AVX-512
paths on and off where the CPU has them), writes the same bytes."""

import os
import platform
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

CODEGEN_DIR = Path(__file__).resolve().parents[1]

BACK_ENDS = {
    "machine default": {},
    "OpenBLAS Haswell, 1 thread": {"OPENBLAS_CORETYPE": "Haswell", "OPENBLAS_NUM_THREADS": "1"},
    "OpenBLAS Prescott, 2 threads": {"OPENBLAS_CORETYPE": "Prescott", "OPENBLAS_NUM_THREADS": "2"},
}
"""Back-end settings, each one process. Haswell (AVX2, FMA) and Prescott
(SSE3) kernels round differently: see test_the_back_ends_round_differently."""

NUMPY_AVX512 = [name for name, present in np._core._multiarray_umath.__cpu_features__.items() if present and name.startswith("AVX512")]
if NUMPY_AVX512:
    BACK_ENDS["numpy without AVX-512"] = {"NPY_DISABLE_CPU_FEATURES": " ".join(NUMPY_AVX512)}

PINV_PROBE = """
import numpy as np
d = 0.5 ** 0.5
b = np.array([[-d, d, d, -d], [-d, d, -d, d], [-1.0, -1.0, 1.0, 1.0], [1.0, 1.0, 1.0, 1.0]])
print(" ".join(float(v).hex() for v in np.linalg.pinv(b).ravel()))
"""
"""PX4's mixer derivation in floating point (what geometry.px4_mixer did before it was exact)."""


def environment(settings):
    env = {k: v for k, v in os.environ.items() if not k.startswith(("OPENBLAS_", "NPY_", "OMP_"))}
    env.update(settings)
    return env


def run(args, settings):
    result = subprocess.run(
        [sys.executable, *args], cwd=CODEGEN_DIR, env=environment(settings), capture_output=True, text=True, timeout=300
    )
    assert result.returncode == 0, f"{args} under {settings} failed:\n{result.stderr}"
    return result.stdout


def generate_under(out_dir, settings):
    """Every generated file (model IR, golden values, condensed-QP golden) under ``settings``: {name: bytes}."""
    out_dir.mkdir()
    run(["-m", "lolnmpc_codegen", "--out", str(out_dir)], settings)
    run(["-m", "lolnmpc_codegen.qp_reference", "--out", str(out_dir / "qp_golden.json")], settings)
    return {path.name: path.read_bytes() for path in sorted(out_dir.iterdir())}


def test_the_generator_writes_the_same_bytes_under_every_numeric_back_end(tmp_path):
    labels = list(BACK_ENDS)
    with ThreadPoolExecutor(max_workers=2) as pool:
        outputs = list(pool.map(lambda i: generate_under(tmp_path / f"back_end_{i}", BACK_ENDS[labels[i]]), range(len(labels))))
    reference = outputs[0]
    assert len(reference) == 9, sorted(reference)
    for label, output in zip(labels[1:], outputs[1:]):
        assert list(output) == list(reference), f"{label}: files {list(output)}, machine default {list(reference)}"
        differing = [name for name in reference if output[name] != reference[name]]
        assert not differing, f"under {label} ({BACK_ENDS[label]}) the generator writes other bytes in {differing}"


@pytest.mark.skipif(platform.machine() not in ("x86_64", "AMD64"), reason="OPENBLAS_CORETYPE names x86-64 kernels")
def test_the_back_ends_round_differently():
    # Without this the test above could pass only because the settings change nothing.
    haswell = run(["-c", PINV_PROBE], BACK_ENDS["OpenBLAS Haswell, 1 thread"])
    prescott = run(["-c", PINV_PROBE], BACK_ENDS["OpenBLAS Prescott, 2 threads"])
    assert haswell != prescott, f"the Haswell and Prescott kernels give the same pseudo-inverse bits: {haswell}"
