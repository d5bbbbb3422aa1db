"""The clang-format cache keyed by the digit-masked text: a robot whose numbers differ from
one formatted before gets exactly what clang-format gives for its own text, without running
it; what the mask cannot stand for (`#if 0`, a change beyond whitespace, a damaged entry) is
formatted as it is."""

from __future__ import annotations

import os
import random
import re
from pathlib import Path

import pytest

from generator.base.recent import Recent
from generator.pipeline import describe
from generator.render import formatter, plan
from generator.render.environment import render
from generator.render.view import controller_view

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(autouse=True)
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A cache folder of the test's own, and the layouts kept in memory as a new process has
    them: none."""
    monkeypatch.setenv("MULINEX_GEN_CACHE", str(tmp_path / "cache"))
    monkeypatch.setattr(formatter, "_LAYOUTS", Recent(formatter.LAYOUTS_KEPT))
    return tmp_path / "cache" / "clang-format"


@pytest.fixture
def runs(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    """The number of texts of each clang-format process started."""
    real = formatter.run_clang_format
    count: list[int] = []

    def counting(targets: dict[str, str]) -> dict[str, str]:
        count.append(len(targets))
        return real(targets)

    monkeypatch.setattr(formatter, "run_clang_format", counting)
    return count


def unformatted_omnicar() -> dict[str, str]:
    """The omnicar's C++ as the templates render it, before clang-format."""
    described = describe(ROOT / "robots" / "omnicar")
    assert described.robot is not None and described.kinematics is not None
    view = controller_view(described.robot, described.kinematics)
    return {path: render(entry.template, v=view, f=view.features)
            for entry, path in plan.controller_entries(view)
            if path.endswith(formatter.CPP_SUFFIXES)}


def other_digits(text: str, seed: int) -> str:
    """`text` with other digits where the cache key has a `1`: any digit inside a number or a
    name, a digit 1-9 where a number starts (a zero there stays)."""
    rng = random.Random(seed)

    def other(m: re.Match[str]) -> str:
        return str(rng.randint(1, 9)) if m["first"] else str(rng.randint(0, 9))

    return re.sub(r"(?P<first>(?<![0-9A-Za-z_.])[1-9])|(?<=[0-9A-Za-z_.])[0-9]", other, text)


def test_other_numbers_take_the_cached_layout_and_equal_clang_format(runs: list[int]) -> None:
    texts = unformatted_omnicar()
    assert len(texts) > 20
    formatter.format_cpp(texts)
    assert runs == [len(texts)]  # every file formatted, every layout cached
    for seed in (1, 2):
        variant = {p: other_digits(t, seed) for p, t in texts.items()}
        assert variant != texts
        runs.clear()
        got = formatter.format_cpp(variant)
        assert runs == []  # no clang-format process for the variant
        assert got == formatter.run_clang_format(variant)


def test_if_zero_keeps_its_own_layout(runs: list[int]) -> None:
    # clang-format leaves the code of an `#if 0` block as it is and formats an `#if 1` block
    zero, one = (f"#if {k}\nint   a =  2;\n#endif\n" for k in (0, 1))
    assert formatter.run_clang_format({"a.cpp": zero})["a.cpp"] != \
        formatter.run_clang_format({"a.cpp": one})["a.cpp"]
    runs.clear()
    for text in (zero, one):
        assert formatter.format_cpp({"a.cpp": text}) == formatter.run_clang_format(
            {"a.cpp": text})
    assert runs == [1, 1, 1, 1]  # the second text was not taken from the first one's entry


def test_a_change_beyond_whitespace_is_formatted_as_it_is(runs: list[int],
                                                           cache: Path) -> None:
    # clang-format adds `// namespace n2` at the end of a namespace: a digit the input lacks
    text = "namespace n2 {\nint a = 2;\nint b = 3;\n}\n"
    for _ in range(2):
        got = formatter.format_cpp({"a.hpp": text})["a.hpp"]
        assert got == formatter.run_clang_format({"a.hpp": text})["a.hpp"]
        assert got.endswith("}  // namespace n2\n")
    assert not any(cache.iterdir())  # nothing was kept
    assert runs == [1, 1, 1, 1, 1, 1]  # masked, then as it is, then the reference, twice


def test_a_damaged_entry_is_not_used(runs: list[int], cache: Path) -> None:
    text = "int main(){return 2;}\n"
    expected = formatter.run_clang_format({"a.cpp": text})["a.cpp"]
    formatter.format_cpp({"a.cpp": text})
    (entry,) = list(cache.iterdir())
    entry.write_text("int main() { return 1 + 1; }\n", encoding="utf-8")
    formatter._LAYOUTS.clear()  # another process: only the folder holds the layout
    runs.clear()
    assert formatter.format_cpp({"a.cpp": text.replace("2", "7")})["a.cpp"] == \
        expected.replace("2", "7")
    assert runs == [1]


def test_other_files_pass_through() -> None:
    files = {"a.txt": "x  =  1\n", "CMakeLists.txt": "project(x)\n"}
    assert formatter.format_cpp(files) == files


def test_mask_keeps_zeros_and_lengths() -> None:
    text = "double x = 0.1250; // 90 deg\n#if 0\n#elif 30\nint v30 = 0x7F; // é 4\n"
    assert formatter.masked(text) == "double x = 0.1111; // 11 deg\n#if 0\n#elif 11\n" \
        "int v11 = 0x1F; // é 1\n"
    layout = formatter.masked(text).replace("; //", ";  //")
    assert formatter.unmasked(layout, text) == text.replace("; //", ";  //")


def test_no_cache_directory_still_formats(monkeypatch: pytest.MonkeyPatch,
                                          tmp_path: Path) -> None:
    blocked = tmp_path / "file"
    blocked.write_text("", encoding="utf-8")
    monkeypatch.setenv("MULINEX_GEN_CACHE", os.fspath(blocked))
    text = "int main(){return 2;}\n"
    assert formatter.format_cpp({"a.cpp": text}) == formatter.run_clang_format({"a.cpp": text})


def test_a_full_cache_drops_its_older_half(monkeypatch: pytest.MonkeyPatch, cache: Path,
                                           runs: list[int]) -> None:
    monkeypatch.setattr(formatter, "CACHE_ENTRIES", 4)
    cache.mkdir(parents=True)
    for i in range(5):
        (cache / f"old{i}").write_text("x", encoding="utf-8")
        os.utime(cache / f"old{i}", (1000 + i, 1000 + i))
    text = "int main(){return 2;}\n"
    formatter.format_cpp({"a.cpp": text})
    assert sorted(p.name for p in cache.iterdir() if p.name.startswith("old")) == ["old3", "old4"]
    runs.clear()
    formatter.format_cpp({"a.cpp": text.replace("2", "5")})
    assert runs == []  # the new layout was kept


def test_one_text_through_a_pipe_as_through_a_file() -> None:
    texts = unformatted_omnicar()
    path = max(texts, key=lambda p: len(texts[p]))  # the largest, the adapter
    piped = formatter.run_clang_format({path: texts[path]})[path]
    assert piped == formatter.run_clang_format({path: texts[path], "b.hpp": "int b;\n"})[path]
    assert piped != texts[path]


def other_lengths(text: str, seed: int) -> str:
    """`text` with every number inside its clang-format off regions replaced by a number of
    another length (repr of a random double: 3 to 24 characters)."""
    rng = random.Random(seed)

    def number(_: re.Match[str]) -> str:
        return repr(rng.choice([rng.uniform(-40, 40), rng.uniform(-1e-3, 1e-3), 0.5,
                                float(rng.randint(-9, 9)), rng.uniform(-1, 1) * 1e-300]))

    return formatter._REGION.sub(
        lambda m: m.group(0).replace(m.group(1), re.sub(
            r"(?<![\w\[])-?\d+\.\d+(?:e[-+]?\d+)?", number, m.group(1))), text)


def test_numbers_of_other_lengths_in_a_disabled_region_take_the_cached_layout(
        runs: list[int]) -> None:
    """The kinematics test's numbers sit in clang-format off regions: other geometry (numbers
    of any length) is the same cache key, and the result is what clang-format gives."""
    texts = unformatted_omnicar()
    path = next(p for p in texts if p.endswith("test/test_kinematics.cpp"))
    assert len(formatter._regions(texts[path])) == 4
    formatter.format_cpp({path: texts[path]})
    assert runs == [1]
    for seed in (1, 2, 3):
        variant = other_lengths(texts[path], seed)
        assert [len(r) for r in formatter._regions(variant)] != \
            [len(r) for r in formatter._regions(texts[path])]
        runs.clear()
        got = formatter.format_cpp({path: variant})
        assert runs == []  # no clang-format process for the variant
        assert got == formatter.run_clang_format({path: variant})
        assert formatter._regions(got[path]) == formatter._regions(variant)  # verbatim


def test_a_disabled_region_with_a_preprocessor_line_is_not_collapsed() -> None:
    text = "void f()\n{\n  // clang-format off\n#if 0\n  int a = 25;\n#endif\n" \
        "  // clang-format on\n}\n"
    assert formatter.collapsed(text) == text
    plain = "  // clang-format off: why\n  int a = 25, b = -0.125;\n  // clang-format on\n"
    assert formatter.collapsed(plain) == \
        "  // clang-format off: why\n  int a = 1, b = 1;\n  // clang-format on\n"


def test_a_region_clang_format_changed_is_not_taken() -> None:
    original = "  // clang-format off\n  int a = 25;\n  // clang-format on\n"
    layout = "  // clang-format off\n  int a =   1;\n  // clang-format on\n"
    assert formatter.restored(layout, original) is None
    same = formatter.collapsed(original)
    assert formatter.restored(same, original) == original


def test_a_run_takes_its_layouts_from_memory_as_from_the_folder(runs: list[int],
                                                                 cache: Path) -> None:
    texts = unformatted_omnicar()
    first = formatter.format_cpp(texts)
    for entry in cache.iterdir():
        entry.unlink()  # only the layouts kept in memory are left
    runs.clear()
    variant = {p: other_digits(t, 3) for p, t in texts.items()}
    from_memory = formatter.format_cpp(variant)
    assert runs == []  # no clang-format process, no cache folder entry
    assert not any(cache.iterdir())
    assert from_memory != first  # other numbers, other text
    assert from_memory == formatter.run_clang_format(variant)
    assert formatter.format_cpp(texts) == first


def test_the_layouts_in_memory_are_bounded(runs: list[int], cache: Path,
                                           monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(formatter, "_LAYOUTS", Recent(2))
    texts = [f"int f{k}(){{return {'x' * k};}}\n" for k in range(1, 4)]  # three layouts
    for text in texts:
        formatter.format_cpp({"a.cpp": text})
    assert len(formatter._LAYOUTS) == 2
    assert len(list(cache.iterdir())) == 3
    runs.clear()
    for text in texts:  # the first from the folder again, the others from memory
        assert formatter.format_cpp({"a.cpp": text.replace("1", "7")}) == \
            formatter.run_clang_format({"a.cpp": text.replace("1", "7")})
    assert runs == [1, 1, 1]  # the three references only


def test_a_layout_formatted_beyond_whitespace_is_not_kept_in_memory() -> None:
    formatter.format_cpp({"a.hpp": "namespace n2 {\nint a = 2;\nint b = 3;\n}\n"})
    assert len(formatter._LAYOUTS) == 0


def test_several_texts_are_masked_and_unmasked_as_each_alone() -> None:
    texts = ["0.25 x1 é 30\n", "7", "", "0x1F v01 \u00b5 9.0\n", "01"]
    assert formatter.masked_texts(texts) == [formatter.masked(t) for t in texts] == \
        ["0.11 x1 é 11\n", "1", "", "0x1F v11 \u00b5 1.1\n", "01"]
    layouts = [" " + m + " " for m in formatter.masked_texts(texts)]
    assert formatter.unmasked_texts(layouts, texts) == [" " + t + " " for t in texts]
    astral = [*texts, "\U0001f600 42"]  # two UTF-16 units, one character
    layouts = [" " + m + " " for m in formatter.masked_texts(astral)]
    assert formatter.unmasked_texts(layouts, astral) == [" " + t + " " for t in astral]
    with pytest.raises(ValueError, match="different digits"):  # a digit in another text
        formatter.unmasked_texts(["1", "11"], ["11", "1"])


def test_the_characters_that_continue_a_number_are_those_of_the_mask() -> None:
    import numpy as np

    units = np.arange(0x10000, dtype="<u2")
    assert np.flatnonzero(formatter.continues_number(units)).tolist() == \
        sorted(formatter._CONTINUES)


def test_a_zero_after_any_other_character_starts_a_number() -> None:
    text = "\U0001f6000 é0 x0 _0 .0 -0 \u20000"
    assert formatter.masked(text) == "\U0001f6000 é0 x1 _1 .1 -0 \u20000"
    assert formatter.unmasked(" " + formatter.masked(text), text) == " " + text


def test_the_regions_found_with_find_are_the_matches_of_the_pattern() -> None:
    """formatter._spans (str.find) against the _REGION pattern it stands for, on texts made of
    markers that count and markers that do not (a word character after them, text before
    them on their line, no line after them, no `on` after an `off`)."""
    words = ["// clang-format off", "// clang-format on", "// clang-format offx",
             "// clang-format on_", "// clang-format oné", "x // clang-format on", " ", "\t",
             "\n", "\n", "-1.5", "#if 0", "a1", "\n// clang-format off\n",
             "\n  // clang-format on\n"]
    rnd = random.Random(7)
    found = 0
    for _ in range(3000):
        text = "".join(rnd.choice(words) for _ in range(rnd.randint(0, 16)))
        matches = [(m.start(), m.start(1), m.end(1)) for m in formatter._REGION.finditer(text)]
        assert formatter._spans(text) == matches, text
        found += len(matches)
    assert found > 300  # the texts do hold regions
