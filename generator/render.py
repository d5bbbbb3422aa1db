"""Stage 5 — render: the single Jinja environment, its escaping filters, and formatting.

Templates are rendered into memory as (path, text) pairs. Every free-text value goes
through the filter of its target language (C++ string, XML, YAML, Python, CMake), so user
text is inert wherever it lands. Generated C++ is formatted with the pinned clang-format
wheel and the committed `.clang-format`, so the bytes do not depend on the machine.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import tempfile
from functools import cache
from pathlib import Path
from typing import Any

import jinja2

from generator.resources import resource

TEMPLATES = resource("templates")
CLANG_FORMAT_STYLE = TEMPLATES / "style.clang-format"
CPP_SUFFIXES = (".hpp", ".cpp", ".h")


class RenderError(Exception):
    """A template or the formatter failed: a bug in mulinex-gen, not in the description."""


def cpp_string(text: str) -> str:
    """Contents of a C++ string literal (no surrounding quotes)."""
    out = []
    for ch in text:
        code = ord(ch)
        if ch in "\\\"":
            out.append("\\" + ch)
        elif ch == "?":
            out.append("\\?")  # no trigraphs
        elif 32 <= code < 127:
            out.append(ch)
        else:
            out.extend(f"\\x{b:02x}\"\"" for b in ch.encode("utf-8"))
    return "".join(out)


def cpp_comment(text: str) -> str:
    """Text safe inside a // comment: one line, no trigraphs or line splices."""
    return " ".join(text.replace("\\", "/").replace("??", "?").split())


def xml_text(text: str) -> str:
    """XML character data / attribute value (quotes escaped too); drops control characters."""
    cleaned = "".join(c for c in text if c in "\t\n" or ord(c) >= 32)
    return (cleaned.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
            .replace('"', "&quot;").replace("'", "&apos;"))


def xacro_text(text: str) -> str:
    """XML text inside a xacro file: `$` is doubled so `${...}`/`$(...)` stay literal."""
    return xml_text(text).replace("$", "$$")


def xml_comment(text: str) -> str:
    """Text safe inside <!-- -->: no `--`, no control characters."""
    cleaned = " ".join(xml_text(text).split())
    while "--" in cleaned:
        cleaned = cleaned.replace("--", "- -")
    return cleaned


def yaml_string(text: str) -> str:
    """A double-quoted YAML scalar (JSON strings are valid YAML)."""
    return json.dumps(text, ensure_ascii=True)


def py_string(text: str) -> str:
    """A Python string literal."""
    return json.dumps(text, ensure_ascii=True)


def hash_comment(text: str) -> str:
    """Text safe after `#` in YAML, CMake, Python and .msg files: one line."""
    return " ".join(text.split())


def cpp_bool(value: bool) -> str:
    return "true" if value else "false"


def cpp_num(value: float | int) -> str:
    if isinstance(value, bool):
        raise RenderError("cpp_num got a bool")
    if isinstance(value, int):
        return f"{value}.0"
    if math.isinf(value):
        return ("-" if value < 0 else "") + "std::numeric_limits<double>::infinity()"
    text = repr(float(value))
    return text if any(c in text for c in ".en") else text + ".0"


def yaml_bool(value: bool) -> str:
    return "true" if value else "false"


@cache
def environment() -> jinja2.Environment:
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(TEMPLATES)),
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        autoescape=False,
    )
    env.filters.update(cpp_string=cpp_string, cpp_comment=cpp_comment, xml=xml_text,
                       xacro=xacro_text,
                       xml_comment=xml_comment, yaml_str=yaml_string, py_str=py_string,
                       hash_comment=hash_comment, cpp_bool=cpp_bool, cpp_num=cpp_num,
                       yaml_bool=yaml_bool)
    return env


@cache
def clang_format_style() -> str:
    return CLANG_FORMAT_STYLE.read_text(encoding="utf-8").rstrip("\n")


def render(template: str, **context: Any) -> str:
    try:
        text = environment().get_template(template).render(
            clang_format_style=clang_format_style(), **context)
    except jinja2.TemplateError as exc:
        raise RenderError(f"template {template}: {exc}") from exc
    return text if text.endswith("\n") else text + "\n"


def _clang_format_binary() -> str:
    import clang_format

    return str(clang_format.get_executable("clang-format"))


def format_cpp(files: dict[str, str]) -> dict[str, str]:
    """clang-format every C++ file of `files` (path -> text) in one process."""
    targets = {p: t for p, t in files.items() if p.endswith(CPP_SUFFIXES)}
    if not targets:
        return files
    with tempfile.TemporaryDirectory(prefix="mulinex-gen-fmt-") as tmp:
        paths = []
        for i, (path, text) in enumerate(sorted(targets.items())):
            local = Path(tmp) / f"{i}{Path(path).suffix}"
            local.write_text(text, encoding="utf-8")
            paths.append((path, local))
        cmd = [_clang_format_binary(), f"--style=file:{CLANG_FORMAT_STYLE}", "-i",
               *(str(p) for _, p in paths)]
        result = subprocess.run(cmd, capture_output=True, text=True, check=False,
                                env={**os.environ, "LC_ALL": "C"})
        if result.returncode != 0:
            raise RenderError(f"clang-format failed: {result.stderr.strip()}")
        formatted = {path: local.read_text(encoding="utf-8") for path, local in paths}
    return {p: formatted.get(p, t) for p, t in files.items()}
