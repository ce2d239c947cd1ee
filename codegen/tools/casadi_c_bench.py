"""Times every model function as CasADi's own C code generator emits it,
compiled with gcc -O3, for comparison with the Rust criterion benchmark
(benches/models.rs). Prints JSON: {model: {function: ns_per_call}}.

    .venv/bin/python codegen/tools/casadi_c_bench.py [--models lol,standard] [--cflags "-O3"] [--callgrind [--rust BIN]] [--out FILE]

Each function is called in batches on a golden point's inputs; the figure is
the median over batches of the mean time per call. With --callgrind it is
instead the instructions per call counted by valgrind's callgrind (load
independent): the difference between runs of N and 0 calls, divided by N
(examples/model_calls.rs counts the Rust side the same way; pass its binary
as --rust to count both, e.g. --rust target/release/examples/model_calls).
"""

import argparse
import json
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import casadi as ca
import numpy as np

from lolnmpc_codegen.functions import model_functions
from lolnmpc_codegen.golden import PointFactory
from lolnmpc_codegen.models import ALL_MODELS

# The golden point the functions are called at (the one benches/models.rs times).
POINT = "random 0"

HARNESS = r"""
#include <stdio.h>
#include <time.h>
#include <stdlib.h>
#include <string.h>
#include "{header}"

static double now_ns(void) {{
  struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1e9 + t.tv_nsec;
}}
static int compare(const void* a, const void* b) {{
  double x = *(const double*)a, y = *(const double*)b; return (x > y) - (x < y);
}}
volatile double sink;
int main(int argc, char** argv) {{
  /* No arguments: time every function. `<function> <calls>`: call one function `calls` times. */
  const char* only = argc > 2 ? argv[1] : 0;
  long count = argc > 2 ? atol(argv[2]) : -1;
{body}
  return 0;
}}
"""

FUNCTION_BLOCK = r"""
  if (!only || strcmp(only, "{name}") == 0) {{
    static const casadi_real {name}_in[{n_in}][{max_in}] = {{ {inputs} }};
    static casadi_real {name}_out[{n_out}][{max_out}];
    const casadi_real* arg[{n_arg}]; casadi_real* res[{n_res}];
    casadi_int iw[{sz_iw} + 1]; casadi_real w[{sz_w} + 1];
    for (int i = 0; i < {n_in}; ++i) arg[i] = {name}_in[i];
    for (int i = 0; i < {n_out}; ++i) res[i] = {name}_out[i];
    for (long k = 0; k < count; ++k) {{ {name}(arg, res, iw, w, 0); sink = {name}_out[0][0]; }}
    if (count < 0) {{
      double batches[31];
      int calls = {calls};
      for (int b = 0; b < 31; ++b) {{
        double t0 = now_ns();
        for (int k = 0; k < calls; ++k) {{ {name}(arg, res, iw, w, 0); sink = {name}_out[0][0]; }}
        batches[b] = (now_ns() - t0) / calls;
      }}
      qsort(batches, 31, sizeof(double), compare);
      printf("%s %.3f\n", "{name}", batches[15]);
    }}
  }}
"""


def c_array(values):
    return "{" + ", ".join(repr(float(v)) for v in values) + "}"


def callgrind_instructions(command):
    """Instructions callgrind counts for running `command`."""
    run = subprocess.run(
        ["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", *command],
        check=True, capture_output=True, text=True,
    )
    match = re.search(r"Collected : (\d+)", run.stderr)
    if not match:
        raise RuntimeError(f"no instruction count in callgrind's output for {command}:\n{run.stderr}")
    return int(match.group(1))


def per_call(command, calls):
    """Instructions per call of `command + [calls]`: the difference to 0 calls, divided by `calls`."""
    return (callgrind_instructions([*command, str(calls)]) - callgrind_instructions([*command, "0"])) // calls


def bench_model(model, work_dir, cflags, callgrind=False, rust=None):
    functions = model_functions(model)
    factory = PointFactory(model, functions, np.random.default_rng(0))
    point = dict(factory.all_points())[POINT]
    aliases = {"x0": "x", "u0": "u"}
    generator = ca.CodeGenerator(f"{model.name}_fns.c", {"with_header": True})
    blocks = []
    names = []
    for name, function in functions.items():
        if function.nnz_out() == 0:
            continue
        names.append(name)
        c_name = f"{model.name}_{name}"
        symbols = function.sx_in()
        generator.add(ca.Function(c_name, symbols, function.call(symbols)))
        inputs = [point[aliases.get(function.name_in(i), function.name_in(i))] for i in range(function.n_in())]
        max_in = max(len(v) for v in inputs)
        max_out = max(function.nnz_out(i) for i in range(function.n_out())) or 1
        blocks.append(
            FUNCTION_BLOCK.format(
                name=c_name,
                n_in=function.n_in(),
                max_in=max_in,
                inputs=", ".join(c_array(v) for v in inputs),
                n_out=function.n_out(),
                max_out=max_out,
                n_arg=function.sz_arg(),
                n_res=function.sz_res(),
                sz_iw=function.sz_iw(),
                sz_w=function.sz_w(),
                calls=2000 if function.n_instructions() > 2000 else 20000,
            )
        )
    generator.generate(str(work_dir) + "/")
    harness = work_dir / f"{model.name}_bench.c"
    harness.write_text(HARNESS.format(header=f"{model.name}_fns.h", body="".join(blocks)))
    binary = work_dir / f"{model.name}_bench"
    subprocess.run(
        ["gcc", *cflags.split(), "-o", str(binary), str(harness), str(work_dir / f"{model.name}_fns.c"), "-lm"],
        check=True,
    )
    if callgrind:
        counts = {}
        for name in names:
            calls = 100 if functions[name].n_instructions() > 2000 else 1000
            counts[name] = per_call([str(binary), f"{model.name}_{name}"], calls)
            if rust:
                rust_count = per_call([str(rust), model.name, name], calls)
                counts[name] = {"casadi_c": counts[name], "rust": rust_count, "ratio": round(rust_count / counts[name], 3)}
        return counts
    output = subprocess.run([str(binary)], check=True, capture_output=True, text=True).stdout
    timings = {}
    for line in output.splitlines():
        name, value = line.split()
        timings[name[len(model.name) + 1 :]] = float(value)
    return timings


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--models", default=",".join(d().name for d in ALL_MODELS))
    parser.add_argument("--cflags", default="-O3 -march=native", help="gcc flags (default: -O3 -march=native)")
    parser.add_argument("--callgrind", action="store_true", help="count instructions per call with valgrind instead of timing")
    parser.add_argument("--rust", type=Path, help="with --callgrind: also count this build of examples/model_calls.rs")
    parser.add_argument("--out", type=Path)
    args = parser.parse_args(argv)
    if args.rust and not args.callgrind:
        parser.error("--rust needs --callgrind")
    wanted = set(args.models.split(","))
    unit = "instructions_per_call" if args.callgrind else "ns_per_call"
    results = {"compiler": f"gcc {args.cflags}", "casadi_version": ca.__version__, "point": POINT, unit: {}}
    with tempfile.TemporaryDirectory() as tmp:
        for declare in ALL_MODELS:
            model = declare()
            if model.name in wanted:
                results[unit][model.name] = bench_model(model, Path(tmp), args.cflags, args.callgrind, args.rust)
    text = json.dumps(results, indent=2)
    if args.out:
        args.out.write_text(text + "\n")
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
