"""CasADi's C code generator, emitted into the controller's header-only core.

CasADi writes a C file with an exported API per function (sparsity queries, memory
management, `extern "C"` entry points) around a `static int casadi_fN(arg, res, iw, w, mem)`
that evaluates the expression graph on local variables. The core needs only that body: it is
taken from CasADi's output, its scalar type and math functions made C++ (`double`,
`std::cos`), and wrapped as an `inline` function of fixed-size arrays in the package's
namespace, so that every translation unit may include it (no ODR clash, no unused static
functions). SX functions evaluate on locals; a body that would need CasADi's work arrays is
refused here rather than emitted with a heap or a guessed size. The text depends on the
CasADi version, which pyproject.toml pins; the header names it.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import casadi as ca

from generator.base.errors import MulinexError

_BODY = re.compile(r"^static int casadi_f0\(const casadi_real\*\* arg, casadi_real\*\* res, "
                   r"casadi_int\* iw, casadi_real\* w, int mem\) \{\n"
                   r"(?P<body>.*?)\n  return 0;\n\}", re.MULTILINE | re.DOTALL)
_HELPER = re.compile(r"^casadi_real (casadi_\w+)\((.*?)\) \{(.*?)\}$", re.MULTILINE | re.DOTALL)
# CasADi's pre-C99 fallbacks inside a helper: C++17 has the C99 functions
_PRE_C99 = re.compile(r"#if __STDC_VERSION__ < 199901L.*?#else\n(.*?)#endif\n", re.DOTALL)
_MATH = re.compile(r"(?<![\w:])(cos|sin|tan|sqrt|fabs|atan2|exp|log|pow|floor|ceil|fmin|fmax)\(")


class CodegenError(MulinexError):
    """CasADi's output is not in the form this module can embed."""


@dataclass(frozen=True)
class Emitted:
    name: str
    signature: str  # CasADi's own description, e.g. wheel_kinematics:(i0[8],i1)->(o0[4x3],...)
    inputs: tuple[int, ...]  # dense sizes of the inputs
    outputs: tuple[int, ...]
    helpers: tuple[str, ...]  # C++ definitions of the scalar helpers it uses
    body: str  # C++ statements on `arg` and `res`
    instructions: int


def version() -> str:
    return str(getattr(ca, "__version__", "unknown"))


def emit(function: ca.Function) -> Emitted:
    """The C++ body of `function` (dense inputs and outputs)."""
    cg = ca.CodeGenerator(f"{function.name()}_gen", {
        "with_header": False, "cpp": True, "casadi_real": "double", "casadi_int": "long long int",
        "with_export": False, "indent": 2, "verbose": False, "main": False})
    cg.add(function)
    text = cg.dump()
    match = _BODY.search(text)
    if match is None:
        raise CodegenError(f"CasADi {version()} wrote {function.name()} in an unexpected form")
    body = match.group("body")
    helpers = {name: (args, " ".join(re.sub(r"/\*.*?\*/", "", _PRE_C99.sub(r"\1", impl)).split()))
               for name, args, impl in _HELPER.findall(text)}
    used = set(re.findall(r"\bcasadi_\w+", body)) - {"casadi_real"}
    if re.search(r"\b(iw|w)\[", body) or used - set(helpers):
        raise CodegenError(f"{function.name()} needs CasADi's work arrays or runtime "
                           f"({', '.join(sorted(used - set(helpers))) or 'w/iw'})")
    body = _MATH.sub(lambda m: f"std::{m.group(1)}(", body.replace("casadi_real", "double"))
    definitions = tuple(
        f"inline double {name}({args.replace('casadi_real', 'double')}) noexcept {{ "
        f"{_MATH.sub(lambda m: f'std::{m.group(1)}(', impl)} }}"
        for name, (args, impl) in sorted(helpers.items()) if name in used)
    sig = re.search(r"/\* (" + re.escape(function.name()) + r":.*?) \*/", text)
    return Emitted(function.name(), sig.group(1) if sig else function.name(),
                   tuple(function.nnz_in(i) for i in range(function.n_in())),
                   tuple(function.nnz_out(i) for i in range(function.n_out())),
                   definitions, body, int(function.n_instructions()))
