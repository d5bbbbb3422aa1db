"""Injection: user text never becomes code, markup or structure in any generated language.

Names (robot, controller, system, message package, plugin, parameter and xacro-arg keys,
joints, distributors, base link, posture and safety keys) must be rejected at validation with a
clean diagnostic at their own path, or else be emitted inertly. Every payload below is
rejected for every name target today.

Free text (the description, hardware.custom.parameters values, and the robot directory, whose path
is the provenance line of every file) is generated, and the output is proved inert against a
baseline generation without the payload:

* C++: the token stream outside comments and string literals is identical (trigraphs and
  line splices applied first, as a pessimistic compiler would), core.hpp compiles
  (g++ -fsyntax-only), the core tests compile once with all path payloads at once, and the
  printf format string that carries the provenance decodes back to it (`%` doubled);
* XML (package.xml, plugin description, xacro, mock URDF, SVG): parses, has the baseline's
  element/attribute structure, the payload round-trips as text (minus the characters XML
  1.0 cannot carry at all: NUL, other C0 controls, U+FFFE, U+FFFF), and xacro expands the
  generated <ros2_control> macro to exactly the parameter value (no `${}`/`$()` evaluation);
* YAML and .clang-format: yaml.safe_load equals the baseline's data;
* Python: the launch file's AST equals the baseline's;
* CMake: only `# ...` comment lines differ, none opens a bracket comment `#[[`;
* JSON manifest: loads, lists the same files; .msg files: unchanged bytes;
* Jinja: payloads such as `{{ 7*7 }}` come out literally (never evaluated).

The JSON Schema `pattern`s restrict many names already: each one is enforced end to end
(test_every_schema_pattern_is_enforced), including a trailing newline, which Python's `$`
accepts (schema.py implements JSON Schema's ECMA-262 `$`).
"""

from __future__ import annotations

import ast
import json
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st
from secutil import ORIGINALS, ROOT, copy_robot, run_cli, stderr_problems

from generator.render import environment as render
from generator.source import schema
from generator.source.load import PathKey, dotted

PAYLOADS: dict[str, str] = {
    "c_breakout": '"); system("rm -rf /"); //',
    "xml_breakout": "]]></name><evil/>",
    "jinja_expr": "{{ 7*7 }}",
    "jinja_block": "{% raw %}",
    "jinja_dollar": "${{ }}",
    "xacro_expr": "${7*7}",
    "xacro_find": "$(find x)",
    "xacro_dollar_brace_run": "$$${x} $$(y)",
    "newline": "line one\nline two",
    "crlf": "a\r\nb\rc",
    "c_comment": "*/ /*",
    "backslash": "\\",
    "trailing_backslash": "end\\",
    "trigraph": "??/ ???/ ??=",
    "dotdot": "../..",
    "double_dash": "-- x --",
    "sql": "'; DROP TABLE robots; --",
    "bidi": "\u202eevil\u202c \u2066x\u2069",
    "nul": "a\x00b",
    "controls": "\x01\x1b[31m\x7f",
    "printf": "%s%n%x %%",
    "xml_comment": "<!-- --> ]]>",
    "entities": "&amp; &lt; &#0; &bogus;",
    "hash": "# not a comment",
    "yaml_structure": "--- !!python/object:x\n... : [a, {b: c}]",
    "python_quotes": "\"\"\" ''' \\N{BULLET} \\x00",
    "cmake": "${CMAKE_COMMAND} $ENV{HOME} ) ]] [[",
    "shell": "`id` $(id) ; rm -rf ~",
    "unicode": "é 日本 😀 \U0001f4a9",
    "separators": "a\x85b\u2028c\u2029d\x0be\x0cf",
    "nonchars": "\ufffe\uffff",
    "zero_width": "a\u200db\ufeff",
}
XACRO_UNREADABLE = {"dollars": "US$$5", "dollars_end": "cost $$"}  # no literal form in xacro


def _xml_representable(text: str) -> str:
    return "".join(c for c in text if render._xml_char(c))


def _set(data: Any, path: PathKey, value: Any, key: bool) -> PathKey:
    """Set `value` at `path` (or rename the key at `path` to `value`); the path of it."""
    node = data
    for part in path[:-1]:
        node = node[part]
    last = path[-1]
    if key:
        node[value] = node.pop(last) if last in node else "x"
        return (*path[:-1], value)
    if isinstance(node, list) and isinstance(last, int) and last >= len(node):
        node.append(value)
        return (*path[:-1], len(node) - 1)
    node[last] = value
    return path


def _dump(data: Any) -> str:
    return yaml.dump(data, Dumper=yaml.SafeDumper, sort_keys=False, allow_unicode=False,
                     width=1000)


# --------------------------------------------------------------------------- names

# (robot, path, edits the key at the path instead of the value, prepare the data)
NAME_TARGETS: dict[str, tuple[str, PathKey, bool]] = {
    "name": ("skidsteer", ("name",), False),
    "controller_name": ("skidsteer", ("ros", "controller_name"), False),
    "system_name": ("skidsteer", ("hardware", "system_name"), False),
    "messages_package": ("skidsteer", ("ros", "messages", "package"), False),
    "hardware_plugin": ("skidsteer", ("hardware", "custom", "plugin"), False),
    "hardware_parameter_key": ("skidsteer", ("hardware", "custom", "parameters", "bus"), True),
    "base_link": ("skidsteer", ("urdf", "base_link"), False),
    "wheel_joint": ("skidsteer", ("wheels", "joints", "LEFT", 0), False),
    "distributor": ("skidsteer", ("distributors", 0), False),
    "second_encoder_joint": ("skidsteer", ("second_encoder_joints", 0), False),
    "joint": ("omniquad", ("joints", 0), False),
    "xacro_arg_name": ("omniquad", ("urdf", "args", "feet"), True),
    "xacro_arg_value": ("omniquad", ("urdf", "args", "feet"), False),
    "posture_joint_key": ("omniquad", ("postures", "stand", "joints", "LF_HFE"), True),
    "posture_name": ("omniquad", ("postures", "stand"), True),
    "posture_service": ("omniquad", ("postures", "stand", "service"), False),
    "safety_default_config_key": ("omniquad", ("safety", "default_config", "LF_HFE"), True),
    "heartbeat_topic": ("omniquad", ("safety", "heartbeat_topic"), False),
    "nominal_posture_key": ("omniquad", ("wheels", "nominal_posture", "LF_HFE"), True),
}


def _prepared(robot: str) -> Any:
    original = ORIGINALS.get(robot) or (ROOT / "robots" / robot / "robot.yaml").read_bytes()
    data = yaml.safe_load(original)
    data.setdefault("ros", {}).setdefault("messages", {})
    data["hardware"].setdefault("custom", {}).setdefault("parameters", {})
    data["urdf"].setdefault("base_link", "base_link")
    data["urdf"].setdefault("args", {})
    data["urdf"].setdefault("packages", {})
    data.setdefault("distributors", [])
    data.setdefault("second_encoder_joints", [])
    if robot == "octocar":
        data["wheels"].setdefault("roller_axes", {"L1": -45.0})  # as its URDF models them
    if robot == "omniquad":
        data["wheels"].setdefault("nominal_posture", {"LF_HFE": 0.5})
        data["safety"].setdefault("default_config", {"LF_HFE": 0.5})
    return data


@pytest.mark.parametrize("target", sorted(NAME_TARGETS))
def test_hostile_names_are_rejected_at_their_path(tmp_path: Path, target: str) -> None:
    robot, path, key = NAME_TARGETS[target]
    yaml_path = copy_robot(robot, tmp_path / "robots") / "robot.yaml"
    problems: list[str] = []
    for label, payload in sorted({**PAYLOADS, **XACRO_UNREADABLE}.items()):
        data = _prepared(robot)
        at = _set(data, path, payload, key)
        text = _dump(data)
        yaml_path.write_text(text, encoding="utf-8")
        r = run_cli(["validate", str(yaml_path)])
        bad = stderr_problems(r.stderr, yaml_path.resolve(), text.encode())
        where = "urdf.file" if target == "xacro_arg_value" else dotted(at)
        if r.crash or r.code != 1 or bad:
            problems.append(f"{label}: exit {r.code} {r.crash or ''} {bad} {r.stderr[:300]}")
        elif f" {where}: " not in r.stderr:
            problems.append(f"{label}: no diagnostic at {where}: {r.stderr[:300]}")
    assert not problems, "\n".join(problems)


def _schema_patterns(node: Any, where: tuple[str, ...] = ()) -> Iterator[tuple[str, ...]]:
    if isinstance(node, dict):
        if "pattern" in node:
            yield where
        for k, v in node.items():
            yield from _schema_patterns(v, (*where, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _schema_patterns(v, (*where, str(i)))


# schema location of each pattern -> (path in skidsteer, a valid value, the key is the name)
# schema path of the pattern -> (path in the description, a valid value, is a key); on
# skidsteer, except the posture names, which need a robot with joints (omniquad), and the
# wheel names, free only on an omni drive (kiwi).
PATTERNS: dict[tuple[str, ...], tuple[PathKey, str, bool]] = {
    ("properties", "name"): (("name",), "skidsteer", False),
    ("properties", "ros", "properties", "controller_name"):
        (("ros", "controller_name"), "skid_controller", False),
    ("properties", "ros", "properties", "messages", "properties", "package"):
        (("ros", "messages", "package"), "my_msgs", False),
    ("properties", "hardware", "properties", "system_name"):
        (("hardware", "system_name"), "Pi3Hat", False),
    ("properties", "hardware", "properties", "custom", "properties", "plugin"):
        (("hardware", "custom", "plugin"), "pkg/Class", False),
    ("properties", "hardware", "properties", "custom", "properties", "parameters",
     "propertyNames"):
        (("hardware", "custom", "parameters", "bus"), "bus", True),
    ("properties", "urdf", "properties", "args", "propertyNames"):
        (("urdf", "args", "unused"), "unused", True),
    ("properties", "urdf", "properties", "packages", "propertyNames"):
        (("urdf", "packages", "unused"), "unused", True),
    ("properties", "postures", "propertyNames"): (("postures", "stand"), "stand", True),
    ("properties", "postures", "additionalProperties", "properties", "service"):
        (("postures", "stand", "service"), "stand_srv", False),
    ("properties", "safety", "properties", "heartbeat_topic"):
        (("safety", "heartbeat_topic"), "/nuc_heartbeat", False),
    # the wheel names of an omni drive are free (capitals): on kiwi
    ("properties", "wheels", "properties", "joints", "propertyNames"):
        (("wheels", "joints", "FRONT"), "FRONT", True),
    # a declared roller axis is keyed by a wheel name: on octocar (its L1 rollers at -45 deg)
    ("properties", "wheels", "properties", "roller_axes", "propertyNames"):
        (("wheels", "roller_axes", "L1"), "L1", True),
}
ON_OMNIQUAD = ("postures",)
ON_KIWI = ("wheels",)
ON_OCTOCAR = (("wheels", "roller_axes"),)


def test_every_schema_pattern_is_enforced(tmp_path: Path) -> None:
    assert set(_schema_patterns(schema.schema())) == set(PATTERNS)  # a new pattern needs a case
    paths = {robot: copy_robot(robot, tmp_path / "robots") / "robot.yaml"
             for robot in ("skidsteer", "omniquad", "kiwi", "octocar")}
    (paths["skidsteer"].parent / "unused").mkdir()
    problems = []
    for (path, valid, key) in PATTERNS.values():
        robot = "octocar" if path[:2] in ON_OCTOCAR else "omniquad" if path[0] in ON_OMNIQUAD \
            else "kiwi" if path[0] in ON_KIWI else "skidsteer"
        yaml_path = paths[robot]
        for value, expect in [(valid, 0), (valid + "\n", 1), ("\n" + valid, 1),
                              (valid + "-x", 1), (valid + " ", 1), ("9" + valid, 1)]:
            data = _prepared(robot)
            at = _set(data, path, value, key)
            if path[:2] == ("urdf", "packages"):
                _set(data, at, "unused", False)
            text = _dump(data)
            yaml_path.write_text(text, encoding="utf-8")
            r = run_cli(["validate", str(yaml_path)])
            if r.code != expect or r.crash or (expect and f" {dotted(at)}: " not in r.stderr):
                problems.append(f"{dotted(path)} = {value!r}: exit {r.code}, {r.stderr[:200]}")
    assert not problems, "\n".join(problems)


# --------------------------------------------------------------------------- free text


_TRIGRAPHS = {"=": "#", "/": "\\", "'": "^", "(": "[", ")": "]", "!": "|", "<": "{", ">": "}",
              "-": "~"}


def cpp_lex(text: str) -> tuple[list[str], list[list[str]]]:
    """(code tokens with every literal as a placeholder, literal bodies) of C++ source as a
    compiler sees it, trigraphs replaced and line splices removed first (pessimistic: the
    generated packages use C++17, where trigraphs are gone). Adjacent string literals are
    one token and one group of bodies (clang-format splits long ones)."""
    text = re.sub(r"\?\?([=/'()!<>-])", lambda m: _TRIGRAPHS[m[1]], text)
    text = text.replace("\\\n", "")
    code: list[str] = []
    literals: list[list[str]] = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            end = text.find("\n", i)
            i = n if end < 0 else end
        elif text.startswith("/*", i):
            end = text.find("*/", i + 2)
            assert end >= 0, "unterminated /* comment"
            i = end + 2
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                assert text[j] != "\n", f"newline in a literal at {text[i:i + 60]!r}"
                j += 2 if text[j] == "\\" else 1
            assert j < n, "unterminated literal"
            if c == '"' and code and code[-1] == '""':  # adjacent literals are one
                literals[-1].append(text[i + 1:j])
            else:
                literals.append([text[i + 1:j]])
                code.append(c + c)
            i = j + 1
        elif c.isspace():
            i += 1
        elif c.isalnum() or c == "_":
            j = i
            while j < n and (text[j].isalnum() or text[j] == "_"):
                j += 1
            code.append(text[i:j])
            i = j
        else:
            code.append(c)
            i += 1
    return code, literals


def cpp_value(group: list[str]) -> bytes:
    return b"".join(cpp_decode(body) for body in group)


def cpp_decode(body: str) -> bytes:
    """The bytes of a C++ narrow string literal body (\\x takes every hex digit, as in C++)."""
    out = bytearray()
    simple = {"n": 10, "t": 9, "r": 13, "0": 0, "\\": 92, '"': 34, "'": 39, "?": 63, "a": 7,
              "b": 8, "f": 12, "v": 11}
    i = 0
    while i < len(body):
        c = body[i]
        if c != "\\":
            out += c.encode("utf-8")
            i += 1
            continue
        e = body[i + 1]
        if e == "x":
            j = i + 2
            while j < len(body) and body[j] in "0123456789abcdefABCDEF":
                j += 1
            value = int(body[i + 2:j], 16)
            assert value < 256, f"\\x escape out of range in {body!r}"
            out.append(value)
            i = j
        else:
            out.append(simple[e])
            i += 2
    return bytes(out)


def xml_shape(elem: ET.Element) -> tuple[Any, ...]:
    return (elem.tag, tuple(sorted(elem.attrib)), tuple(xml_shape(c) for c in elem))


def _tree(out: Path) -> dict[str, bytes]:
    return {p.relative_to(out).as_posix(): p.read_bytes()
            for p in sorted(out.rglob("*")) if p.is_file()}


def _generate(robot_dir: Path, out: Path) -> dict[str, bytes]:
    r = run_cli(["generate", "--out", str(out), str(robot_dir / "robot.yaml")])
    assert (r.crash, r.code) == (None, 0), r.stderr
    return _tree(out)


def inertness_problems(base: dict[str, bytes], got: dict[str, bytes]) -> list[str]:
    """Why `got` (with a payload) is not the baseline up to comments and literal text."""
    problems = []
    if set(base) != set(got):
        return [f"other files: {sorted(set(base) ^ set(got))}"]
    for rel in sorted(got):
        a, b = base[rel].decode("utf-8"), got[rel].decode("utf-8")
        name = rel.rsplit("/", 1)[-1]
        try:
            if name.endswith((".hpp", ".cpp")):
                (code_a, _), (code_b, lit_b) = cpp_lex(a), cpp_lex(b)
                if code_a != code_b:
                    problems.append(f"{rel}: C++ tokens differ")
                for group in lit_b:
                    cpp_value(group)
            elif name.endswith((".xml", ".xacro", ".urdf", ".svg")):
                if xml_shape(ET.fromstring(a)) != xml_shape(ET.fromstring(b)):
                    problems.append(f"{rel}: XML structure differs")
            elif name.endswith((".yaml", ".rviz")) or name == ".clang-format":  # .rviz is YAML
                if yaml.safe_load(a) != yaml.safe_load(b):
                    problems.append(f"{rel}: YAML data differs")
            elif name.endswith(".py"):
                compile(b, rel, "exec")
                if ast.dump(ast.parse(a)) != ast.dump(ast.parse(b)):
                    problems.append(f"{rel}: Python AST differs")
            elif name == "CMakeLists.txt":
                la, lb = a.splitlines(), b.splitlines()
                differ = [y for x, y in zip(la, lb, strict=False) if x != y]
                if len(la) != len(lb) or any(not y.startswith("# ") or y.startswith("#[")
                                             for y in differ):
                    problems.append(f"{rel}: CMake code differs")
            elif name.endswith(".json"):
                if set(json.loads(a)["files"]) != set(json.loads(b)["files"]):
                    problems.append(f"{rel}: manifest lists other files")
            elif name.endswith(".msg"):
                if a != b:
                    problems.append(f"{rel}: message definition differs")
            elif name == "README.md":
                if "<evil/>" in b or "<!-- -->" in b.split("-->", 1)[-1]:
                    problems.append(f"{rel}: raw markup from the payload")
            else:
                problems.append(f"{rel}: no inertness check for this kind of file")
        except (AssertionError, ET.ParseError, yaml.YAMLError, SyntaxError, ValueError,
                KeyError) as exc:
            problems.append(f"{rel}: {type(exc).__name__}: {exc}")
    return problems


def _xacro_parameter(xacro_file: Path, robot: str, name: str) -> str | None:
    """The value xacro gives the <param name=...> of the generated <ros2_control> macro."""
    import xacro

    wrapper = xacro_file.parent / "wrapper.urdf.xacro"
    wrapper.write_text(
        '<?xml version="1.0"?>\n<robot name="t" xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
        f'  <xacro:include filename="{xacro_file}"/>\n'
        f'  <xacro:{robot}_ros2_control use_mock_hardware="false"/>\n</robot>\n',
        encoding="utf-8")
    try:
        doc = xacro.process_file(str(wrapper))  # a DOM: serialising it would lose a CR
    finally:
        wrapper.unlink()
    for param in doc.getElementsByTagName("param"):
        if param.getAttribute("name") == name:
            return "".join(t.data for t in param.childNodes if t.nodeType == t.TEXT_NODE)
    return None


@pytest.fixture(scope="module")
def baseline(tmp_path_factory: pytest.TempPathFactory) -> dict[str, bytes]:
    base = tmp_path_factory.mktemp("baseline")
    robot_dir = copy_robot("skidsteer", base / "robots")
    data = yaml.safe_load(ORIGINALS["skidsteer"])
    data["hardware"] |= {"profile": "custom", "interfaces": "sim",
                         "custom": {"plugin": "my_hw/MySystem", "parameters": {"bus": "plain"}}}
    data["description"] = "plain"
    (robot_dir / "robot.yaml").write_text(_dump(data), encoding="utf-8")
    return _generate(robot_dir, base / "out")


@pytest.mark.parametrize("label", sorted(PAYLOADS))
def test_free_text_is_inert(tmp_path: Path, baseline: dict[str, bytes], label: str) -> None:
    """The description and a hardware parameter value carry the payload."""
    payload = PAYLOADS[label]
    robot_dir = copy_robot("skidsteer", tmp_path / "robots")
    data = yaml.safe_load(ORIGINALS["skidsteer"])
    data["hardware"] |= {"profile": "custom", "interfaces": "sim",
                         "custom": {"plugin": "my_hw/MySystem", "parameters": {"bus": payload}}}
    data["description"] = payload
    (robot_dir / "robot.yaml").write_text(_dump(data), encoding="utf-8")
    out = tmp_path / "out"
    got = _generate(robot_dir, out)
    assert inertness_problems(baseline, got) == []
    text = _xml_representable(payload)
    pkg = ET.fromstring(got["skidsteer/skidsteer_controller/package.xml"])
    assert pkg.findtext("description") == f"Tailored ros2_control controller of skidsteer: {text}"
    plugin = ET.fromstring(got["skidsteer/skidsteer_controller/skidsteer_controller.xml"])
    assert (plugin.findtext("class/description") or "").endswith(f": {text}")
    xacro_file = out / "skidsteer/skidsteer_controller/urdf/skidsteer.ros2_control.xacro"
    assert _xacro_parameter(xacro_file, "skidsteer", "bus") == text
    if "{{" in payload or "{%" in payload:
        assert payload in pkg.findtext("description", "")  # rendered as data, not evaluated


@pytest.mark.parametrize("label", sorted(XACRO_UNREADABLE))
def test_parameter_values_xacro_cannot_read_are_rejected(tmp_path: Path, label: str) -> None:
    robot_dir = copy_robot("skidsteer", tmp_path / "robots")
    data = yaml.safe_load(ORIGINALS["skidsteer"])
    data["hardware"]["custom"] = {"parameters": {"bus": XACRO_UNREADABLE[label]}}
    text = _dump(data)
    (robot_dir / "robot.yaml").write_text(text, encoding="utf-8")
    r = run_cli(["validate", str(robot_dir / "robot.yaml")])
    assert (r.crash, r.code) == (None, 1)
    assert " hardware.custom.parameters.bus: " in r.stderr and "xacro cannot read" in r.stderr
    assert not stderr_problems(r.stderr, (robot_dir / "robot.yaml").resolve(), text.encode())


def _as_directory(payload: str) -> str | None:
    name = payload.replace("/", "\u2215")  # a path component cannot hold "/" ...
    if "\x00" in name or name in (".", "..") or len(name.encode()) > 200:
        return None  # ... nor NUL
    return name


PATH_PAYLOADS = sorted(k for k, v in PAYLOADS.items() if _as_directory(v) is not None)


@pytest.fixture(scope="module")
def path_baseline(tmp_path_factory: pytest.TempPathFactory) -> dict[str, bytes]:
    base = tmp_path_factory.mktemp("path-baseline")
    robot_dir = copy_robot("skidsteer", base / "robots")
    plain = robot_dir.parent / "plain"
    robot_dir.rename(plain)
    return _generate(plain, base / "out")


def _provenance_format_string(cpp: str) -> str | None:
    for group in cpp_lex(cpp)[1]:
        text = cpp_value(group).decode("utf-8", "replace")
        if "regenerate the package with mulinex-gen from " in text:
            return text
    return None


@pytest.mark.parametrize("label", PATH_PAYLOADS)
def test_the_robot_directory_is_inert(tmp_path: Path, path_baseline: dict[str, bytes],
                                      label: str) -> None:
    """The directory name is in the provenance line of every file (comments in every
    language, a C++ printf format string, XML comments)."""
    name = _as_directory(PAYLOADS[label])
    assert name is not None
    robot_dir = copy_robot("skidsteer", tmp_path / "robots")
    target = robot_dir.parent / name
    robot_dir.rename(target)
    out = tmp_path / "out"
    got = _generate(target, out)
    assert inertness_problems(path_baseline, got) == []
    adapter = got["skidsteer/skidsteer_controller/src/skidsteer_controller.cpp"].decode()
    fmt = _provenance_format_string(adapter)
    assert fmt is not None
    assert fmt.replace("%%", "%").endswith(f"from robots/{name}/robot.yaml")
    assert "%" not in fmt.replace("%%", "").replace("%s;", "", 1)  # only its own %s
    if shutil.which("g++"):
        include = out / "skidsteer/skidsteer_controller/include"
        core = include / "skidsteer_controller/core.hpp"
        done = subprocess.run(["g++", "-std=c++17", "-fsyntax-only", "-Wall", "-Werror",
                               "-Wno-pragma-once-outside-header", f"-I{include}", str(core)],
                              capture_output=True, text=True, check=False)
        assert done.returncode == 0, done.stderr[-3000:]


SVG = "skidsteer/docs/wheel_layout.svg"


@pytest.mark.parametrize("label", PATH_PAYLOADS)
def test_the_svg_provenance_comment_is_well_formed(label: str) -> None:
    from generator.render.assemble import _with_provenance_comment

    line = f"Generated by mulinex-gen from robots/{_as_directory(PAYLOADS[label])}/robot.yaml"
    svg = _with_provenance_comment('<?xml version="1.0"?>\n<svg/>\n', line)
    ET.fromstring(svg)


def test_all_directory_payloads_at_once_compile_with_the_core_tests(tmp_path: Path) -> None:
    if not shutil.which("g++") or not Path("/usr/include/gtest/gtest.h").is_file():
        pytest.skip("needs g++ and GoogleTest headers")
    names = [_as_directory(PAYLOADS[k]) or "" for k in PATH_PAYLOADS]
    name = "".join(names)[:200]
    robot_dir = copy_robot("skidsteer", tmp_path / "robots")
    target = robot_dir.parent / name
    robot_dir.rename(target)
    out = tmp_path / "out"
    _generate(target, out)
    pkg = out / "skidsteer/skidsteer_controller"
    core_tests = sorted(f for f in pkg.glob("test/test_*.cpp")
                        if not f.name.startswith("test_load_"))  # that one needs ROS
    done = subprocess.run(["g++", "-std=c++17", "-fsyntax-only", f"-I{pkg / 'include'}",
                           f"-I{pkg / 'test'}", *map(str, core_tests)],
                          capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr[-3000:]


def test_jinja_renders_user_text_as_data() -> None:
    env = render.environment()
    assert env.undefined is __import__("jinja2").StrictUndefined
    for payload in ("{{ 7*7 }}", "{% raw %}", "{# x #}", "${{ x }}", "{{ v.__class__ }}"):
        for name in ("xml", "xacro", "cpp_string", "cpp_comment", "hash_comment", "yaml_str",
                     "py_str", "xml_comment"):
            rendered = env.from_string("{{ x | " + name + " }}").render(x=payload)
            assert "49" not in rendered and "class" not in rendered.replace(payload, "")
            assert "{" in rendered


@pytest.mark.parametrize("label", sorted(PAYLOADS))
def test_escaping_filters_round_trip(label: str) -> None:
    """Each filter's output parses back to the text in its language."""
    text = PAYLOADS[label]
    assert yaml.safe_load("k: " + render.yaml_string(text)) == {"k": text}
    assert ast.literal_eval(render.py_string(text)) == text
    code, literals = cpp_lex('"' + render.cpp_string(text) + '"')
    assert code == ['""']
    assert cpp_value(literals[0]) == text.encode("utf-8")
    fmt = cpp_value(cpp_lex('"' + render.cpp_format(text) + '"')[1][0])
    assert fmt.replace(b"%%", b"%") == text.encode("utf-8")
    assert "%" not in fmt.decode().replace("%%", "")
    element = ET.fromstring(f'<a b="{render.xml_text(text)}">{render.xml_text(text)}</a>')
    assert (element.text or "") == element.get("b") == _xml_representable(text)
    comment = render.xml_comment(text)
    assert "--" not in comment and "\n" not in comment
    ET.fromstring(f"<a><!-- {comment} --></a>")
    for one_line in (render.cpp_comment(text), render.hash_comment(text)):
        assert not any(c in one_line for c in "\n\r\x0b\x0c\x85\u2028\u2029")
        assert not any(0x202A <= ord(c) <= 0x202E or 0x2066 <= ord(c) <= 0x2069
                       for c in one_line)  # no bidi controls (Trojan Source)
    assert "\\" not in render.cpp_comment(text) and "??" not in render.cpp_comment(text)


def _filter_problems(text: str) -> list[str]:
    """Each filter's output, put where the templates put it, parses back as inert text."""
    problems = []
    if yaml.safe_load("k: " + render.yaml_string(text)) != {"k": text}:
        problems.append("yaml_str")
    if ast.literal_eval(render.py_string(text)) != text:
        problems.append("py_str")
    code, literals = cpp_lex('x = "' + render.cpp_string(text) + '";')
    if code != ["x", "=", '""', ";"] or cpp_value(literals[0]) != text.encode("utf-8"):
        problems.append("cpp_string")
    if cpp_lex("// " + render.cpp_comment(text) + "\nint x;")[0] != ["int", "x", ";"]:
        problems.append("cpp_comment")
    if yaml.safe_load("# " + render.hash_comment(text) + "\nk: 1\n") != {"k": 1}:
        problems.append("hash_comment (YAML)")
    if ast.dump(ast.parse("# " + render.hash_comment(text) + "\nk = 1\n")) != \
            ast.dump(ast.parse("k = 1\n")):
        problems.append("hash_comment (Python)")
    element = ET.fromstring(f'<a b="{render.xml_text(text)}"><!-- {render.xml_comment(text)} '
                            f'-->{render.xml_text(text)}</a>')
    if not ((element.text or "") == element.get("b") == _xml_representable(text)):
        problems.append("xml / xml_comment")
    return problems


@settings(max_examples=400, derandomize=True, database=None, deadline=None)
@given(st.text(alphabet=st.characters(codec="utf-8")))  # no lone surrogates
def test_escaping_filters_are_inert_for_any_text(text: str) -> None:
    assert _filter_problems(text) == []
