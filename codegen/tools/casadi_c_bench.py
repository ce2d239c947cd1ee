"""Times every model function as CasADi's own C code generator emits it,
compiled with gcc -O3, for comparison with the Rust criterion benchmark
(benches/models.rs). Prints JSON: {model: {function: ns_per_call}}.

    .venv/bin/python codegen/tools/casadi_c_bench.py [--models lol,standard] [--cflags "-O3"] [--out FILE]

Each function is called in batches on a golden point's inputs; the figure is
the median over batches of the mean time per call.
"""

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import casadi as ca
import numpy as np

from lolnmpc_codegen.functions import model_functions
from lolnmpc_codegen.golden import PointFactory
from lolnmpc_codegen.models import ALL_MODELS

HARNESS = r"""
#include <stdio.h>
#include <time.h>
#include <stdlib.h>
#include "{header}"

static double now_ns(void) {{
  struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1e9 + t.tv_nsec;
}}
static int compare(const void* a, const void* b) {{
  double x = *(const double*)a, y = *(const double*)b; return (x > y) - (x < y);
}}
volatile double sink;
int main(void) {{
{body}
  return 0;
}}
"""

FUNCTION_BLOCK = r"""
  {{
    static const casadi_real {name}_in[{n_in}][{max_in}] = {{ {inputs} }};
    static casadi_real {name}_out[{n_out}][{max_out}];
    const casadi_real* arg[{n_arg}]; casadi_real* res[{n_res}];
    casadi_int iw[{sz_iw} + 1]; casadi_real w[{sz_w} + 1];
    for (int i = 0; i < {n_in}; ++i) arg[i] = {name}_in[i];
    for (int i = 0; i < {n_out}; ++i) res[i] = {name}_out[i];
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
"""


def c_array(values):
    return "{" + ", ".join(repr(float(v)) for v in values) + "}"


def bench_model(model, work_dir, cflags):
    functions = model_functions(model)
    factory = PointFactory(model, functions, np.random.default_rng(0))
    _, point = factory.all_points()[2]  # large body rates
    aliases = {"x0": "x", "u0": "u"}
    generator = ca.CodeGenerator(f"{model.name}_fns.c", {"with_header": True})
    blocks = []
    for name, function in functions.items():
        if function.nnz_out() == 0:
            continue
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
    parser.add_argument("--out", type=Path)
    args = parser.parse_args(argv)
    wanted = set(args.models.split(","))
    results = {"compiler": f"gcc {args.cflags}", "casadi_version": ca.__version__, "ns_per_call": {}}
    with tempfile.TemporaryDirectory() as tmp:
        for declare in ALL_MODELS:
            model = declare()
            if model.name in wanted:
                results["ns_per_call"][model.name] = bench_model(model, Path(tmp), args.cflags)
    text = json.dumps(results, indent=2)
    if args.out:
        args.out.write_text(text + "\n")
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
