"""CasADi's generated code embedded as C++: it compiles warning-free under the core's flags,
computes what CasADi computes, is deterministic, and what it cannot embed is refused."""

from __future__ import annotations

import random
import shutil
import subprocess
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from generator.kinematics import casadi_code

FLAGS = ["-std=c++17", "-O2", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-Wconversion",
         "-Wshadow"]


def _probe() -> ca.Function:
    x = ca.SX.sym("x", 3)
    r = ca.SX.sym("r")
    y = ca.vertcat(ca.sin(x[0]) * r + ca.sqrt(x[1] ** 2 + 1), ca.fmax(x[2], 1e-300),
                   ca.atan2(x[0], x[1]), ca.fabs(x[2]) * ca.cos(x[0]), x[0] / r)
    m = ca.horzcat(ca.vertcat(x[0] * x[1], x[2]), ca.vertcat(ca.tan(x[1]), ca.exp(r)))
    return ca.Function("probe", [x, r], [ca.densify(y), ca.densify(m)])


def test_the_body_is_cpp_without_casadi_runtime() -> None:
    e = casadi_code.emit(_probe())
    assert e.signature == "probe:(i0[3],i1)->(o0[5],o1[2x2])"
    assert (e.inputs, e.outputs) == ((3, 1), (5, 4))
    assert "casadi_real" not in e.body and "std::sin(" in e.body and "std::atan2(" in e.body
    assert not any(word in e.body for word in ("w[", "iw[", "malloc", "new "))
    names = sorted(h.split("(")[0].split()[-1] for h in e.helpers)
    assert names == ["casadi_fabs", "casadi_fmax", "casadi_sq"]
    assert casadi_code.emit(_probe()) == e  # deterministic


@pytest.mark.cpp
def test_the_emitted_function_compiles_strictly_and_equals_casadi(tmp_path: Path) -> None:
    compiler = shutil.which("g++")
    if compiler is None:
        pytest.skip("g++ is not installed")
    f = _probe()
    e = casadi_code.emit(f)
    rng = random.Random(3)
    inputs = [(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(0.1, 2))
              for _ in range(20)]
    rows = ",\n".join("{" + ", ".join(repr(v) for v in row) + "}" for row in inputs)
    source = "\n".join([
        "#include <cmath>", "#include <cstdio>", "namespace gen {", *e.helpers,
        "inline void probe(const double * const * arg, double * const * res) noexcept {",
        e.body, "}", "}  // namespace gen",
        f"static const double kInputs[{len(inputs)}][4] = {{{rows}}};",
        "int main() {",
        f"  for (int k = 0; k < {len(inputs)}; ++k) {{",
        "    double y[5]; double m[4]; const double * arg[2] = {kInputs[k], &kInputs[k][3]};",
        "    double * res[2] = {y, m}; gen::probe(arg, res);",
        '    for (double v : y) std::printf("%.17g ", v);',
        '    for (double v : m) std::printf("%.17g ", v);',
        '    std::printf("\\n");', "  }", "  return 0;", "}"])
    (tmp_path / "probe.cpp").write_text(source, encoding="utf-8")
    build = subprocess.run([compiler, *FLAGS, "probe.cpp", "-o", "probe"], cwd=tmp_path,
                           capture_output=True, text=True, check=False)
    assert build.returncode == 0, build.stderr
    run = subprocess.run([str(tmp_path / "probe")], capture_output=True, text=True, check=True)
    for line, (a, b, c, r) in zip(run.stdout.splitlines(), inputs, strict=True):
        got = np.array([float(v) for v in line.split()])
        y, m = f([a, b, c], r)
        want = np.concatenate([np.asarray(y).ravel(), np.asarray(m).ravel(order="F")])
        assert np.max(np.abs(got - want) / np.maximum(1.0, np.abs(want))) < 1e-14


def test_a_function_that_needs_work_arrays_is_refused() -> None:
    x = ca.MX.sym("x", 3)
    inner = ca.Function("inner", [x], [ca.sin(x) * 2])
    outer = ca.Function("outer", [x], [inner(x) + ca.mtimes(ca.DM.ones(3, 3), x)])
    with pytest.raises(casadi_code.CodegenError, match="outer"):
        casadi_code.emit(outer)
