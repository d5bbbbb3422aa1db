"""Loading descriptions: values with their source marks, and hostile or broken input refused
with one precise diagnostic instead of an exception."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

from generator.base import resources
from generator.base.diagnostics import Diagnostic, Mark
from generator.source import load as loader
from generator.source.load import (
    MAX_DEPTH,
    MAX_FILE_BYTES,
    MAX_NODES,
    SourceDoc,
    UsageError,
    dotted,
    load_yaml,
    parse_yaml,
)

FILE = Path("robot.yaml")

NESTED = b"""\
name: demo
urdf:
  file: demo.urdf
  args: {feet: mecanum, side: left}
joints:
  - LF_HFE
  - LF_KFE
homing:
  joints:
    LF_HFE: {qm: 0.3, qf: 0.5}
"""


def load(text: str | bytes) -> tuple[SourceDoc, list[Diagnostic]]:
    return parse_yaml(text.encode() if isinstance(text, str) else text, FILE)


def only(text: str | bytes) -> str:
    """The single diagnostic of `text` as `line:col path: message`."""
    _, found = load(text)
    assert len(found) == 1, found
    d = found[0]
    return f"{d.mark.line}:{d.mark.column} {d.path}: {d.message}"


def test_values_and_their_marks() -> None:
    doc, found = load(NESTED)
    assert found == []
    assert doc.data == {
        "name": "demo",
        "urdf": {"file": "demo.urdf", "args": {"feet": "mecanum", "side": "left"}},
        "joints": ["LF_HFE", "LF_KFE"],
        "homing": {"joints": {"LF_HFE": {"qm": 0.3, "qf": 0.5}}},
    }
    assert doc.marks[()] == Mark(1, 1)
    assert doc.mark(("name",)) == Mark(1, 7)
    assert doc.mark(("urdf",)) == Mark(3, 3)  # a block mapping starts at its first key
    assert doc.mark(("urdf", "file")) == Mark(3, 9)
    assert doc.mark(("urdf", "args", "side")) == Mark(4, 31)
    assert doc.mark(("joints", 1)) == Mark(7, 5)
    assert doc.mark(("homing", "joints", "LF_HFE", "qf")) == Mark(10, 27)


def test_key_marks() -> None:
    doc, _ = load(NESTED)
    assert doc.key_mark(("urdf",)) == Mark(2, 1)
    assert doc.key_mark(("urdf", "args", "side")) == Mark(4, 25)
    assert doc.key_mark(("homing", "joints", "LF_HFE")) == Mark(10, 5)
    assert doc.key_mark(("homing", "joints", "LF_HFE", "qf")) == Mark(10, 23)
    # list items have no key: the value's position
    assert doc.key_mark(("joints", 0)) == Mark(6, 5)


def test_mark_falls_back_to_the_nearest_ancestor() -> None:
    doc, _ = load(NESTED)
    assert doc.mark(("homing", "joints", "LF_HFE", "qi")) == Mark(10, 13)
    assert doc.mark(("homing", "joints", "LF_KFE", "qf")) == doc.mark(("homing", "joints"))
    assert doc.mark(("joints", 7)) == Mark(6, 3)
    assert doc.mark(("nothing", "here")) == Mark(1, 1)
    assert doc.key_mark(("homing", "phases")) == doc.mark(("homing",))


def test_get() -> None:
    doc, _ = load(NESTED)
    assert doc.get(("joints", 1)) == "LF_KFE"
    assert doc.get(("joints", -1)) == "LF_KFE"
    assert doc.get(("joints", 2), "none") == "none"
    assert doc.get(("joints", "x")) is None
    assert doc.get(("name", "x"), 0) == 0
    assert doc.get(()) == doc.data


def test_dotted_paths() -> None:
    assert dotted(()) == ""
    assert dotted(("homing", "joints", "LF_HFE", "qf")) == "homing.joints.LF_HFE.qf"
    assert dotted(("joints", 3)) == "joints[3]"
    assert dotted(("wheels", "joints", "LEFT", 0)) == "wheels.joints.LEFT[0]"
    assert dotted((0, 1, "a")) == "[0][1].a"


def test_empty_value_is_marked_at_its_key() -> None:
    doc, _ = load("urdf:\nname:\n  # nothing\njoints: []\n")
    assert doc.data == {"urdf": None, "name": None, "joints": []}
    assert doc.mark(("urdf",)) == Mark(1, 1)
    assert doc.mark(("name",)) == Mark(2, 1)
    doc, _ = load('urdf: ""\n')
    assert doc.data == {"urdf": ""}
    assert doc.mark(("urdf",)) == Mark(1, 7)


def test_scalars() -> None:
    doc, found = load(
        "on: yes\n1: 2\nday: 2024-01-01\nnull_: ~\ni: 0x10\nf: 2.5\nexp: 5e-2\n"
        "exp2: 1.5E3\nquoted: \"1e3\"\nneg: -3\n")
    assert found == []
    assert doc.data == {  # keys are names, YAML 1.1 values, exponents are numbers
        "on": True, "1": 2, "day": "2024-01-01", "null_": None, "i": 16, "f": 2.5,
        "exp": 0.05, "exp2": 1500.0, "quoted": "1e3", "neg": -3}


def test_empty_documents() -> None:
    for text in (b"", b"\n\n", b"# just a comment\n"):
        doc, found = load(text)
        assert (doc.data, found) == (None, [])
        assert doc.mark(()) == Mark(1, 1)
    doc, found = load(b"# an explicit document start\n---\n")
    assert (doc.data, found) == (None, [])


def test_duplicate_keys_name_both_lines() -> None:
    assert only("name: a\nurdf: {}\nname: b\n") == (
        "3:1 name: duplicate key 'name' (first defined at line 1, again at line 3); "
        "keep one of them")
    assert only("a:\n  b: 1\n  c: 2\n  b: 3\n").startswith(
        "4:3 a.b: duplicate key 'b' (first defined at line 2, again at line 4)")
    assert only("a: {b: 1, b: 2}\n").startswith(
        "1:11 a.b: duplicate key 'b' (first defined at line 1, column 5, again at line 1, "
        "column 11)")


def test_first_of_duplicate_keys_is_kept() -> None:
    doc, _ = load("name: a\nname: b\n")
    assert doc.data == {"name": "a"}


@pytest.mark.parametrize(("text", "tag"), [
    ("x: !!python/object/apply:os.system [ls]\n", "!!python/object/apply:os.system"),
    ("x: !!python/object:collections.OrderedDict {}\n", "!!python/object:collections.OrderedDict"),
    ("x: !!python/name:os.system ''\n", "!!python/name:os.system"),
    ("x: !!binary aGVsbG8=\n", "!!binary"),
    ("x: !!set {a, b}\n", "!!set"),
    ("x: !!omap [a: 1]\n", "!!omap"),
    ("x: !custom value\n", "!custom"),
    ("x: !<tag:example.com,2000:thing> 1\n", "tag:example.com,2000:thing"),
])
def test_tags_are_refused(text: str, tag: str) -> None:
    doc, found = load(text)
    assert doc.data == {"x": None}
    assert [(d.mark, d.path, d.message) for d in found] == [
        (Mark(1, 4), "x", f"the YAML tag {tag} is not allowed; remove it (only plain YAML "
                          "values are accepted)")]


def test_standard_tags_are_accepted() -> None:
    doc, found = load("a: !!str 5\nb: !!int '7'\nc: !!map {d: !!seq [1]}\n")
    assert (doc.data, found) == ({"a": "5", "b": 7, "c": {"d": [1]}}, [])


def test_merge_keys() -> None:
    doc, found = load(
        "gains: &g {kp: 40.0, kd: 0.8}\n"
        "base: &b {mode: sim}\n"
        "one: {<<: *g, kd: 1.0}\n"
        "two:\n  <<: [*b, *g]\n  kp: 5.0\n")
    assert found == []
    assert doc.data["one"] == {"kp": 40.0, "kd": 1.0}  # explicit keys win
    assert doc.data["two"] == {"mode": "sim", "kd": 0.8, "kp": 5.0}
    assert doc.mark(("one", "kp")) == Mark(1, 16)  # merged values keep their own marks


def test_merge_of_a_non_mapping() -> None:
    assert only("a: {<<: 1}\n") == "1:9 a: a merge key `<<` needs a mapping (or a list of them)"


def test_anchors_and_aliases() -> None:
    doc, found = load("knees: &k [LF_KFE, RH_KFE]\nsecond_encoder_joints: *k\n")
    assert found == []
    assert doc.data["second_encoder_joints"] == ["LF_KFE", "RH_KFE"]


def _laughs(levels: int) -> str:
    lines = ['a0: &a0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    lines += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 9)}]" for i in range(1, levels)]
    return "\n".join(lines) + "\n"


def _seconds(text: str) -> float:
    """The fastest of three loads (the machine's load varies; the work does not)."""
    times = []
    for _ in range(3):
        started = time.perf_counter()
        load(text)
        times.append(time.perf_counter() - started)
    return min(times)


def test_alias_bomb_is_bounded_and_quick() -> None:
    _, found = load(_laughs(9))  # 9**9 = 387 million strings if expanded
    assert len(found) == 1
    assert found[0].message == (
        f"the document expands to more than {MAX_NODES} values (anchors/aliases); write "
        "the values out or simplify the aliases")
    # at the key whose value crosses the bound (not at the anchor of the expanded node)
    assert (found[0].mark, found[0].path) == (Mark(5, 1), "a4[5][5][7][5][0]")
    # bounded: four more levels (9**4 = 6561 times the values if expanded) cost about the same
    assert _seconds(_laughs(9)) < 20 * max(_seconds(_laughs(5)), 1e-3)


def test_merge_bomb_is_bounded() -> None:
    """Merged values count towards the bound like any other value."""
    lines = ["m0: &m0 {" + ", ".join(f"k{j}: {j}" for j in range(10)) + "}"]
    lines += [f"m{i}: &m{i} {{<<: *m{i - 1}, " + ", ".join(f"x{j}: *m{i - 1}" for j in range(9))
              + "}" for i in range(1, 9)]
    doc, found = load("\n".join(lines) + "\n")
    assert doc.data["m1"]["k3"] == 3 and doc.data["m1"]["x0"] == doc.data["m0"]
    assert [(d.mark, d.message.split(" (")[0]) for d in found] == [
        (Mark(5, 1), f"the document expands to more than {MAX_NODES} values")]


def test_deep_nesting_costs_no_more_than_its_length() -> None:
    def nested(depth: int) -> str:
        return "a: " + "[" * depth + "]" * depth + "\n"
    # linear in the text: 10 times the length, about 10 times the time (quadratic: 100)
    assert _seconds(nested(300_000)) < 40 * max(_seconds(nested(30_000)), 1e-3)


@pytest.mark.parametrize("depth", [MAX_DEPTH + 1, 1000, 300_000])
def test_deep_nesting_is_bounded(depth: int) -> None:
    message = only("a: " + "[" * depth + "]" * depth + "\n")
    assert message == (f"1:{MAX_DEPTH + 3} : nesting is deeper than {MAX_DEPTH} levels; "
                       "a robot description is never this deep")


def test_nesting_up_to_the_bound_is_fine() -> None:
    _, found = load("a: " + "[" * (MAX_DEPTH - 1) + "]" * (MAX_DEPTH - 1) + "\n")
    assert found == []


def test_deep_nesting_through_aliases_is_bounded() -> None:
    lines = ["a0: &a0 [x]"] + [f"a{i}: &a{i} [*a{i - 1}]" for i in range(1, MAX_DEPTH + 5)]
    _, found = load("\n".join(lines) + "\n")
    assert [(d.mark, d.message) for d in found] == [
        (Mark(MAX_DEPTH, 1), f"nesting is deeper than {MAX_DEPTH} levels (anchors/aliases); "
         "a robot description is never this deep")]


def test_non_utf8_bytes() -> None:
    assert only("name: ok\ndescription: caf\xe9\n".encode("latin-1")) == (
        "2:17 : the file is not valid UTF-8 text; save it as UTF-8")


@pytest.mark.parametrize(("raw", "expected"), [
    (bytes(range(256)), "2:118 : the file is not valid UTF-8 text; save it as UTF-8"),
    (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR", "1:1 : the file is not valid UTF-8 text; "
                                              "save it as UTF-8"),
    (b"name: a\n\x00\x01\x02", "2:1 : the file contains the character #x00, which YAML "
                              "does not allow (control characters are not allowed); remove it"),
    (bytes(range(1, 128)), "1:1 : the file contains the character #x01, which YAML does not "
                           "allow (control characters are not allowed); remove it"),
])
def test_binary_garbage(raw: bytes, expected: str) -> None:
    assert only(raw) == expected


def test_utf8_bom_is_accepted() -> None:
    doc, found = load(b"\xef\xbb\xbfname: x\n")
    assert (doc.data, found) == ({"name": "x"}, [])


def test_file_size_is_bounded() -> None:
    assert only(b"# " + b"x" * MAX_FILE_BYTES) == (
        f"1:1 : the file is larger than {MAX_FILE_BYTES} bytes; a robot description is a few "
        "kilobytes")


def test_keys_must_be_names() -> None:
    assert only("? [a, b]\n: 1\n") == "1:3 : a key must be a plain name, not a list or mapping"


@pytest.mark.parametrize(("text", "expected"), [
    (".nan", "1:4 x: .nan is not a finite number; write a real value"),
    ("-.inf", "1:4 x: -.inf is not a finite number; write a real value"),
    (".Inf", "1:4 x: .Inf is not a finite number; write a real value"),
])
def test_non_finite_numbers(text: str, expected: str) -> None:
    assert only(f"x: {text}\n") == expected


@pytest.mark.parametrize(("text", "expected"), [
    ("a:\n  b: 1\n   c: 2\n", "3:4 : YAML syntax error: mapping values are not allowed in this "
     "context; check the indentation, or quote a value that contains ': '"),
    ("a: b: c\n", "1:4 : YAML syntax error: mapping values are not allowed in this context; "
     "check the indentation, or quote a value that contains ': '"),
    ("a:\n\tb: 1\n", "2:1 : YAML syntax error: found character that cannot start any token: "
     "a tab; indent YAML with spaces"),
    ("a: `x`\n", "1:4 : YAML syntax error: found character that cannot start any token: '`'; "
     "quote the value"),
    ("a: 'open\nb: 1\n", "1:4 : YAML syntax error: a quoted scalar that starts here is not "
     "closed before the end of the file; close it"),
    ("a: [1, 2\nb: 3\n", "2:2 : YAML syntax error: did not find expected ',' or ']' (while "
     "parsing a flow sequence at line 1, column 4); fix the YAML syntax"),
    ("a: 1\n---\nb: 2\n", "2:1 : YAML syntax error: found another document (expected a single "
     "document in the stream at line 1, column 1); fix the YAML syntax"),
    ("a: *nope\n", "1:4 : YAML syntax error: found undefined alias *nope; define the anchor "
     "&nope before using it"),
    ("- a\nb: 1\n", "2:1 : YAML syntax error: did not find expected '-' indicator (while "
     "parsing a block collection at line 1, column 1); fix the YAML syntax"),
])
def test_syntax_errors(text: str, expected: str) -> None:
    assert only(text) == expected


def test_load_yaml_reads_files(tmp_path: Path) -> None:
    file = tmp_path / "robot.yaml"
    file.write_bytes(NESTED)
    doc, found = load_yaml(file)
    assert (doc.file, doc.data["name"], found) == (file, "demo", [])


def test_load_yaml_of_a_missing_file_is_a_usage_error(tmp_path: Path) -> None:
    with pytest.raises(UsageError, match=r"cannot read .*nope\.yaml: No such file or directory"):
        load_yaml(tmp_path / "nope.yaml")


def test_kept_expansions_stay_bounded(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    """One expansion per xacro file and arguments: a fleet of variants would leave one per
    variant; the older half goes when the folder is full, the new one is kept."""
    monkeypatch.setenv("MULINEX_GEN_CACHE", str(tmp_path / "cache"))
    monkeypatch.setattr(loader, "EXPANSIONS", 4)
    resources.room_made.cache_clear()
    folder = tmp_path / "cache" / "expanded"
    folder.mkdir(parents=True)
    for i in range(5):
        (folder / f"old{i}.urdf").write_text("x", encoding="utf-8")
        os.utime(folder / f"old{i}.urdf", (1000 + i, 1000 + i))
    kept = loader.keep_expansion(tmp_path / "robot.urdf.xacro", {"a": "1"}, "<robot/>")
    resources.room_made.cache_clear()
    assert kept is not None and kept.read_text(encoding="utf-8") == "<robot/>"
    assert sorted(p.name for p in folder.iterdir()) == sorted(["old3.urdf", "old4.urdf",
                                                                kept.name])


# ---- a text with few indicators is composed at once; the same as measuring its nesting first

ROOT = Path(__file__).resolve().parents[2]
_BLOCK_DEEP = "".join(f"{' ' * i}k{i}:\n" for i in range(MAX_DEPTH + 3)) + f"{' ' * 70}v\n"
_FLOW_DEEP = "a: " + "[" * (MAX_DEPTH + 1) + "]" * (MAX_DEPTH + 1) + "\n"
COMPOSED_AT_ONCE = {
    "an example": (ROOT / "robots" / "omnicar" / "robot.yaml").read_text(encoding="utf-8"),
    "nested by indentation past the bound": _BLOCK_DEEP,
    "nested in flow past the bound": _FLOW_DEEP,
    "sequences in sequences": "".join(f"{'  ' * i}- \n" for i in range(MAX_DEPTH + 2)) + "x\n",
    "past the bound, then a syntax error": _FLOW_DEEP + "b: [\n",
    "a syntax error, then past the bound": "b: [\n" + _FLOW_DEEP,
    "an undefined alias before a syntax error": "a: *nowhere\nb: [1\n",
    "an undefined alias": "a: *nowhere\n",
    "two documents": "a: 1\n---\nb: 2\n",
    "an alias of a deep anchor": "x: &a " + "[" * 40 + "]" * 40 + "\ny: [[*a]]\n",
    "empty": "",
}


@pytest.mark.parametrize("text", COMPOSED_AT_ONCE.values(), ids=COMPOSED_AT_ONCE.keys())
def test_composing_at_once_reports_what_measuring_first_does(
        text: str, monkeypatch: pytest.MonkeyPatch) -> None:
    file = Path("robot.yaml")
    at_once = parse_yaml(text.encode(), file)
    monkeypatch.setattr(loader, "_composed", lambda _: loader._UNKNOWN)
    measured = parse_yaml(text.encode(), file)
    assert (at_once[0].data, dict(at_once[0].marks), at_once[1]) == \
        (measured[0].data, dict(measured[0].marks), measured[1])


@pytest.mark.parametrize(("text", "deep"), [
    (_BLOCK_DEEP, True), (_FLOW_DEEP, True),
    ("a: [" + "{b: [" * 31 + "]}" * 31 + "]\n", False),  # 64 levels: at the bound
    ("a: [" + "{b: [" * 31 + "[]" + "]}" * 31 + "]\n", True),
])
def test_the_deepest_node_is_where_the_events_nest_too_deep(text: str, deep: bool) -> None:
    node = loader._composed(text)
    assert node is not loader._UNKNOWN
    assert loader._deepest(node) == loader._too_deep(text)
    assert (loader._too_deep(text) is not None) == deep
