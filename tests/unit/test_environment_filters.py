"""The escaping filters of render/environment.py take a short cut for printable text (most
of a description's text): it gives exactly what escaping one character at a time gives, for
every character and any text."""

from __future__ import annotations

import sys
from collections.abc import Callable

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from generator.render import environment as env

FILTERS: dict[str, tuple[Callable[[str], str], Callable[[str], str]]] = {
    "cpp_string": (env.cpp_string, env._cpp_string_chars),
    "visible": (env._visible, env._visible_chars),
    "xml_text": (env.xml_text, env._xml_text_chars),
    "double_quoted": (env._double_quoted, env._double_quoted_chars),
}
# every character class the filters tell apart: ASCII, Latin-1, the BMP's format
# characters and separators, surrogates, U+FFFE/U+FFFF, beyond the BMP
SAMPLES = [chr(c) for c in (*range(0x100), 0x200B, 0x202E, 0x2028, 0x2029, 0x3000, 0xD800,
                            0xDFFF, 0xE000, 0xFFFD, 0xFFFE, 0xFFFF, 0x1F600, 0xE0001,
                            sys.maxunicode)]


def outcome(f: Callable[[str], str], text: str) -> str | type[Exception]:
    """What `f` gives for `text`, or the exception it raises (a lone surrogate has no UTF-8
    encoding: cpp_string refuses it either way)."""
    try:
        return f(text)
    except UnicodeEncodeError as exc:
        return type(exc)


@pytest.mark.parametrize("name", sorted(FILTERS))
def test_every_character_alone_and_among_printable_text(name: str) -> None:
    fast, chars = FILTERS[name]
    for c in SAMPLES:
        for text in (c, f"a {c} b", f'"{c}\\?&'):
            assert outcome(fast, text) == outcome(chars, text), (name, text)


@pytest.mark.parametrize("name", sorted(FILTERS))
def test_printable_text_takes_the_short_cut(name: str) -> None:
    fast, chars = FILTERS[name]
    text = "".join(chr(c) for c in range(0x20, 0x7F)) + " µ° é"
    assert fast(text) == chars(text)
    assert fast("") == chars("")


@settings(max_examples=300, derandomize=True, database=None, deadline=None)
@given(st.text(alphabet=st.characters(codec=None), max_size=40))
def test_any_text(text: str) -> None:
    for name, (fast, chars) in FILTERS.items():
        assert outcome(fast, text) == outcome(chars, text), name
