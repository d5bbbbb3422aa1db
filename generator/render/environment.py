"""Stage 5 — render: the single Jinja environment, its escaping filters, and formatting.

Templates are rendered into memory as (path, text) pairs. Every free-text value goes
through the filter of its target language (C++ string, XML, YAML, Python, CMake), so user
text is inert wherever it lands. Generated C++ is formatted with the pinned clang-format
wheel and the committed `.clang-format` (formatter), so the bytes do not depend on the machine.
"""

from __future__ import annotations

import re
import unicodedata
from collections.abc import MutableMapping
from functools import cache
from typing import Any

import jinja2

from generator.base.errors import MulinexError
from generator.base.literals import cpp_double
from generator.base.resources import cache_dir, resource
from generator.render.formatter import clang_format_style

TEMPLATES = resource("templates")


class RenderError(MulinexError):
    """A template or the formatter failed: a bug in mulinex-gen, not in the description."""


def cpp_string(text: str) -> str:
    """Contents of a C++ string literal (no surrounding quotes)."""
    if text.isascii() and text.isprintable():  # most text: only the escapes of `\"?`
        return text.replace("\\", "\\\\").replace('"', '\\"').replace("?", "\\?")
    return _cpp_string_chars(text)


def _cpp_string_chars(text: str) -> str:
    """cpp_string, one character at a time."""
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


def cpp_format(text: str) -> str:
    """Contents of a C++ string literal used as a printf format (RCLCPP_*): `%` doubled."""
    return cpp_string(text).replace("%", "%%")


# Invisible or line-breaking characters: controls, format characters (bidi overrides of
# "Trojan Source", zero-width joiners), surrogates, line and paragraph separators.
_INVISIBLE = frozenset(("Cc", "Cf", "Cs", "Zl", "Zp"))


def _visible(text: str) -> str:
    """`text` with invisible characters shown as <U+XXXX> (comments stay what they look),
    and U+FFFE/U+FFFF, which neither YAML nor XML allow anywhere in a file."""
    if text.isprintable():  # none of them is printable (categories C* and Z* but space)
        return text
    return _visible_chars(text)


def _visible_chars(text: str) -> str:
    """_visible, one character at a time."""
    return "".join(f"<U+{ord(c):04X}>" if unicodedata.category(c) in _INVISIBLE
                   or c in "\ufffe\uffff" else c for c in text)


def _one_line(text: str) -> str:
    return _visible(" ".join(text.split()))


def cpp_comment(text: str) -> str:
    """Text safe inside a // comment: one line, no trigraphs or line splices."""
    text = text.replace("\\", "/")
    while "??" in text:
        text = text.replace("??", "?")
    return _one_line(text)


def _xml_char(c: str) -> bool:
    """A character XML 1.0 can carry (not even a character reference can hold the others)."""
    code = ord(c)
    return (code >= 0x20 or c in "\t\n\r") and not 0xD800 <= code <= 0xDFFF \
        and code not in (0xFFFE, 0xFFFF)


_XML_ESCAPES = {"&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&apos;",
                "\t": "&#9;", "\n": "&#10;", "\r": "&#13;"}


def xml_text(text: str) -> str:
    """XML character data / attribute value: markup and quotes escaped, tab/newline/CR as
    character references (attribute normalisation and CRLF handling keep them), characters
    XML cannot hold (NUL and other C0 controls, U+FFFE/U+FFFF) dropped."""
    if text.isprintable():  # no control, surrogate, U+FFFE/U+FFFF, tab, newline or CR
        return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;") \
            .replace('"', "&quot;").replace("'", "&apos;")
    return _xml_text_chars(text)


def _xml_text_chars(text: str) -> str:
    """xml_text, one character at a time."""
    return "".join(_XML_ESCAPES.get(c, c) for c in text if _xml_char(c))


_XACRO_SUBSTITUTION = re.compile(r"(\$+)(?=[{(])")


def xacro_text(text: str) -> str:
    """XML text inside a xacro file, taken literally by xacro: a run of `$` before `{` or
    `(` gets one more `$` (xacro reads `$${` as `${` and `$$(` as `$(`); a lone `$` before
    anything else is already literal. Runs of two or more `$` before anything else cannot be
    written at all (xacro refuses them); checks.py rejects such values."""
    return xml_text(_XACRO_SUBSTITUTION.sub(r"$\1", text))


def xacro_markup(xml: str) -> str:
    """Serialised XML (a URDF body) inside a xacro file, taken literally by xacro: only the
    `$` runs before `{` or `(` are escaped (the markup already is XML)."""
    return _XACRO_SUBSTITUTION.sub(r"$\1", xml)


def xml_comment(text: str) -> str:
    """Text safe inside <!-- -->: one line, no `--`, only characters XML can hold."""
    cleaned = _one_line(text if text.isprintable() else "".join(c for c in text
                                                                  if _xml_char(c)))
    cleaned = cleaned.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    while "--" in cleaned:
        cleaned = cleaned.replace("--", "- -")
    return cleaned


def xacro_comment(text: str) -> str:
    """xml_comment that cannot switch on xacro's comment evaluation (xacro:eval-comments)."""
    return xml_comment(text).replace("xacro:", "xacro :")


_SHORT_ESCAPES = {'"': '\\"', "\\": "\\\\", "\n": "\\n", "\r": "\\r", "\t": "\\t",
                  "\b": "\\b", "\f": "\\f"}


def _double_quoted(text: str) -> str:
    """A double-quoted ASCII literal valid in YAML and Python (JSON escapes for the BMP, as
    json.dumps writes them, and \\UXXXXXXXX above it: JSON's surrogate pairs are two lone
    surrogates for YAML and Python)."""
    if text.isascii() and text.isprintable():  # most text: only `"` and `\` escaped
        return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'
    return _double_quoted_chars(text)


def _double_quoted_chars(text: str) -> str:
    """_double_quoted, one character at a time."""
    out = ['"']
    for c in text:
        code = ord(c)
        if c in _SHORT_ESCAPES:
            out.append(_SHORT_ESCAPES[c])
        elif 0x20 <= code < 0x7F:
            out.append(c)
        elif code < 0x10000:
            out.append(f"\\u{code:04x}")
        else:
            out.append(f"\\U{code:08x}")
    out.append('"')
    return "".join(out)


def yaml_string(text: str) -> str:
    """A double-quoted YAML scalar."""
    return _double_quoted(text)


def py_string(text: str) -> str:
    """A Python string literal."""
    return _double_quoted(text)


def hash_comment(text: str) -> str:
    """Text safe after `#` in YAML, CMake, Python and .msg files: one line."""
    return _one_line(text)


def cpp_bool(value: bool) -> str:
    return "true" if value else "false"


def cpp_num(value: float | int) -> str:
    if isinstance(value, bool):
        raise RenderError("cpp_num got a bool")
    return cpp_double(float(value))


def yaml_bool(value: bool) -> str:
    return "true" if value else "false"


class _Environment(jinja2.Environment):
    """A template's globals as one dict, not Jinja's ChainMap over the environment's: every
    render copies them into its context and lists their names, which a ChainMap does in
    Python (about a tenth of a robot's rendering). The environment's globals are never
    changed once it is made, so the copy cannot go stale."""

    def make_globals(self, d: MutableMapping[str, Any] | None) -> MutableMapping[str, Any]:
        return {**self.globals, **(d or {})}


@cache
def environment() -> jinja2.Environment:
    bytecode = cache_dir("jinja")
    env = _Environment(
        loader=jinja2.FileSystemLoader(str(TEMPLATES)),
        # compiled templates are cached per user (keyed by template source by Jinja itself)
        bytecode_cache=jinja2.FileSystemBytecodeCache(str(bytecode)) if bytecode else None,
        # each template read once per process, as the tool's fingerprint of them is
        # (render/fresh.py): no stat of its file at every robot
        auto_reload=False,
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        autoescape=False,
    )
    env.filters.update(cpp_string=cpp_string, cpp_format=cpp_format, cpp_comment=cpp_comment,
                       xml=xml_text, xacro=xacro_text, xacro_comment=xacro_comment,
                       xacro_markup=xacro_markup,
                       xml_comment=xml_comment, yaml_str=yaml_string, py_str=py_string,
                       hash_comment=hash_comment, cpp_bool=cpp_bool, cpp_num=cpp_num,
                       yaml_bool=yaml_bool)
    return env


def compile_templates() -> int:
    """Compile every template into the environment's cache (pipeline.warm); their number."""
    env = environment()
    names = env.list_templates(filter_func=lambda name: name.endswith(".j2"))
    for name in names:
        env.get_template(name)
    return len(names)


def render(template: str, **context: Any) -> str:
    try:
        text = environment().get_template(template).render(
            clang_format_style=clang_format_style(), **context)
    except jinja2.TemplateError as exc:
        raise RenderError(f"template {template}: {exc}") from exc
    return text if text.endswith("\n") else text + "\n"
