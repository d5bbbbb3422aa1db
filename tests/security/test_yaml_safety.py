"""YAML safety: only safe loading (no tag ever builds an object or runs code), duplicate
keys are errors with both positions, anchors/aliases work but cannot blow up.

Each tag payload would create a sentinel file if it were executed; the test proves the
payload is live (PyYAML's unsafe loader does run it) and that mulinex-gen refuses it with a
diagnostic while the sentinel never appears.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest
import yaml
from secutil import ROOT, copy_robot, run_cli, stderr_problems

from generator.pipeline import describe
from generator.source import load

# {s} is the sentinel path; each payload replaces the description value of omnicar.
TAG_PAYLOADS = {
    "apply_os_system": 'description: !!python/object/apply:os.system ["touch {s}"]',
    "apply_subprocess": 'description: !!python/object/apply:subprocess.call [["touch", "{s}"]]',
    "new_popen": 'description: !!python/object/new:subprocess.Popen [["touch", "{s}"]]',
    "apply_exec": "description: !!python/object/apply:builtins.exec [\"open('{s}', 'w')\"]",
    "verbatim_tag": 'description: !<tag:yaml.org,2002:python/object/apply:os.system> '
                    '["touch {s}"]',
    "as_key": '? !!python/object/apply:os.system ["touch {s}"]\n: 1',
    "behind_alias": 'x-payload: &p !!python/object/apply:os.system ["touch {s}"]\n'
                    "description: *p",
    "in_merge": 'safety: {<<: !!python/object/apply:os.system ["touch {s}"]}',
    "in_list": 'second_encoder_joints: [!!python/object/apply:os.system ["touch {s}"]]',
    "python_name": "description: !!python/name:os.system",
    "python_module": "description: !!python/module:os",
}
TAG_DIRECTIVE = ('%TAG !py! tag:yaml.org,2002:python/object/apply:\n---\n{doc}'
                 'description: !py!os.system ["touch {s}"]\n')


@pytest.fixture
def omnicar(tmp_path: Path) -> Path:
    return copy_robot("omnicar", tmp_path / "robots") / "robot.yaml"


def _without_description(text: str) -> str:
    return "".join(line + "\n" for line in text.splitlines()
                   if not line.startswith(("description:", "#")))


def _refused(path: Path, out: Path, content: str) -> list[str]:
    """Run validate and generate on `content`; both exit 1 with clean diagnostics."""
    path.write_text(content, encoding="utf-8")
    lines = []
    for argv in (["validate", str(path)], ["generate", "--out", str(out), str(path)]):
        r = run_cli(argv)
        assert r.crash is None, r.crash
        assert r.code == 1, (argv, r.stdout, r.stderr)
        assert not stderr_problems(r.stderr, path.resolve(), content.encode())
        lines += r.stderr.splitlines()
    assert not out.exists()
    return lines


def test_the_loader_is_safe() -> None:
    """No unsafe entry point of PyYAML is referenced anywhere in generator/."""
    unsafe = {"load", "load_all", "full_load", "full_load_all", "unsafe_load", "unsafe_load_all",
              "Loader", "FullLoader", "UnsafeLoader", "CLoader", "CFullLoader", "CUnsafeLoader",
              "Constructor", "FullConstructor", "UnsafeConstructor", "add_constructor",
              "add_multi_constructor"}
    found = []
    for source in sorted((ROOT / "generator").glob("*.py")):
        tree = ast.parse(source.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) \
                    and node.value.id == "yaml" and node.attr in unsafe:
                found.append(f"{source.name}:{node.lineno}: yaml.{node.attr}")
    assert found == []
    assert issubclass(load._Loader, yaml.constructor.SafeConstructor)
    assert not issubclass(load._Loader, yaml.constructor.FullConstructor)


@pytest.mark.parametrize("name", sorted(TAG_PAYLOADS))
def test_python_tags_are_refused_and_never_run(omnicar: Path, tmp_path: Path,
                                               name: str) -> None:
    sentinel = tmp_path / "executed"
    payload = TAG_PAYLOADS[name].replace("{s}", str(sentinel))
    content = _without_description(omnicar.read_text(encoding="utf-8")) + payload + "\n"
    lines = _refused(omnicar, tmp_path / "out", content)
    assert any("the YAML tag !!python/" in line and "is not allowed" in line
               for line in lines), lines
    assert not sentinel.exists()


def test_tag_directive_smuggling_is_refused(omnicar: Path, tmp_path: Path) -> None:
    """`%TAG !py! tag:yaml.org,2002:python/...` spells the python tags differently."""
    sentinel = tmp_path / "executed"
    body = _without_description(omnicar.read_text(encoding="utf-8"))
    content = TAG_DIRECTIVE.replace("{doc}", body).replace("{s}", str(sentinel))
    lines = _refused(omnicar, tmp_path / "out", content)
    assert any("!!python/object/apply:os.system is not allowed" in line for line in lines), \
        lines
    assert not sentinel.exists()


def test_the_payloads_are_live(tmp_path: Path) -> None:
    """What the refused documents would do with an unsafe loader: create the sentinel."""
    for name in ("apply_os_system", "apply_subprocess", "apply_exec"):
        sentinel = tmp_path / f"proof-{name}"
        yaml.unsafe_load(TAG_PAYLOADS[name].replace("{s}", str(sentinel)))
        assert sentinel.exists(), name


@pytest.mark.parametrize(("text", "line", "where"), [
    ("name: a\nname: b\n", 2, "first defined at line 1, again at line 2"),
    ("urdf:\n  file: a\n  args: {}\n  file: b\n", 4, "first defined at line 2, again at line 4"),
    ("ros: {distro: jazzy, distro: humble}\n", 1,
     "first defined at line 1, column 7, again at line 1, column 22"),
    ("postures:\n  stand:\n    joints:\n      A: 1\n\n      A: 2\n", 6,
     "first defined at line 4, again at line 6"),
    ("hardware:\n  motors:\n    k: {id: 1}\n    k: {id: 2}\n", 4,
     "first defined at line 3, again at line 4"),
])
def test_duplicate_keys_report_both_lines(tmp_path: Path, text: str, line: int,
                                          where: str) -> None:
    _, found = load.parse_yaml(text.encode(), tmp_path / "robot.yaml")
    duplicates = [d for d in found if "duplicate key" in d.message]
    assert len(duplicates) == 1, found
    assert duplicates[0].mark.line == line
    assert f"({where})" in duplicates[0].message


def test_duplicate_key_through_the_cli(omnicar: Path, tmp_path: Path) -> None:
    text = omnicar.read_text(encoding="utf-8")
    content = text.replace("  profile: pi3hat\n", "  profile: pi3hat\n  profile: mock\n")
    lines = _refused(omnicar, tmp_path / "out", content)
    first = text.splitlines().index("  profile: pi3hat") + 1
    assert any(f":{first + 1}:3: hardware.profile: duplicate key 'profile' (first defined at "
               f"line {first}, again at line {first + 1}); keep one of them" in x
               for x in lines), lines


def test_merge_keys_are_not_duplicates(tmp_path: Path) -> None:
    """An explicit key overrides a merged one (YAML merge semantics), without an error."""
    text = "d: &d {qm: 1.0, qf: 2.0}\nj: {<<: *d, qf: 3.0}\n"
    doc, found = load.parse_yaml(text.encode(), tmp_path / "robot.yaml")
    assert found == []
    assert doc.data["j"] == {"qm": 1.0, "qf": 3.0}


ANCHORED_POSTURES = """postures:
  rest:  # legs straight, then passive (omni_controller's rest)
    duration: &five 5.0
    joints: &straight {LF_HFE: 0.0, LF_KFE: 0.0, LH_HFE: 0.0, LH_KFE: 0.0,
                       RF_HFE: 0.0, RF_KFE: 0.0, RH_HFE: 0.0, RH_KFE: 0.0}
    end_kp_scale: 0.0
  stand:
    duration: *five
    joints: &bent {LF_HFE: 0.5, LF_KFE: -1.1, LH_HFE: -0.5, LH_KFE: 1.1,
                   RF_HFE: 0.5, RF_KFE: -1.1, RH_HFE: -0.5, RH_KFE: 1.1}
  homing:  # the seed's two-phase homing: measured -> qm (2 s) -> qf (3 s), wheels locked
    waypoints:
      - duration: 2.0
        joints: {<<: *straight, LF_HFE: 0.3, LF_KFE: -0.6, LH_HFE: -0.3, LH_KFE: 0.6,
                 RF_HFE: 0.3, RF_KFE: -0.6, RH_HFE: -0.3, RH_KFE: 0.6}
    duration: 3.0
    joints: *bent
    profile: quintic
    lock_wheels: true
"""


def test_anchors_for_repeated_posture_entries_validate(tmp_path: Path) -> None:
    robot_dir = copy_robot("omniquad", tmp_path / "robots")
    path = robot_dir / "robot.yaml"
    original = path.read_text(encoding="utf-8")
    expected = describe(path)
    assert expected.robot is not None
    start = original.index("postures:\n")
    end = original.index("command:\n")
    path.write_text(original[:start] + ANCHORED_POSTURES + original[end:], encoding="utf-8")
    r = run_cli(["validate", str(path)])
    assert (r.code, r.crash, r.stderr) == (0, None, ""), r.stderr
    anchored = describe(path)
    assert anchored.robot is not None
    assert anchored.robot.postures == expected.robot.postures


def _bombs() -> dict[str, str]:
    laughs = ['a0: &a0 "lol"'] + [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]"
                                  for i in range(1, 10)]
    merges = ["m0: &m0 {" + ", ".join(f"k{j}: {j}" for j in range(10)) + "}"]
    merges += [f"m{i}: &m{i} {{<<: *m{i - 1}, " + ", ".join(f"x{j}: *m{i - 1}" for j in range(9))
               + "}" for i in range(1, 9)]
    long_text = "x" * 900_000
    return {
        "billion_laughs": "\n".join(laughs) + "\n",
        "billion_laughs_in_joints": "\n".join(laughs) + "\njoints: *a9\n",
        "nested_merges": "\n".join(merges) + "\n",
        "long_string_repeated": f's: &s "{long_text}"\njoints: [' + ", ".join(["*s"] * 20_000)
                                + "]\n",
        "self_reference": "a: &a [*a]\n",
        "self_merge": "a: &a {<<: *a, b: 1}\n",
    }


def _wide(name: str, n: int) -> str:
    """n list items, each an error; quadratic in jsonschema's uniqueItems before schema.py
    checked it in linear time."""
    if name == "mixed_types":
        return "joints: [" + ", ".join(str(i) if i % 2 else f"j{i}" for i in range(n)) + "]\n"
    return "distributors: [" + ", ".join(f"{{a: {i}}}" for i in range(n)) + "]\n"


WIDE = {"mixed_types": 40_000, "distinct_mappings": 15_000}


def _validate_seconds(path: Path, content: str, runs: int = 2) -> float:
    """The fastest of `runs` `validate` runs of `content` (in this process)."""
    path.write_text(content, encoding="utf-8")
    times = []
    for _ in range(runs):
        r = run_cli(["validate", str(path)], timeout=120)
        assert (r.crash, r.code) == (None, 1)
        times.append(r.seconds)
    return min(times)


@pytest.fixture(scope="module")
def written_out(tmp_path_factory: pytest.TempPathFactory) -> float:
    """Seconds to validate a document that writes out MAX_NODES values."""
    path = tmp_path_factory.mktemp("flat") / "robot.yaml"
    return _validate_seconds(path, _wide("mixed_types", load.MAX_NODES))


@pytest.mark.parametrize("name", sorted(_bombs()))
def test_alias_bombs_cost_no_more_than_the_values_they_may_expand_to(
        tmp_path: Path, name: str, written_out: float) -> None:
    """A bomb is stopped at the expansion bound: it costs about as much as a document that
    writes out MAX_NODES values (same run, same machine; a factor 5 of margin), not the
    minutes its full expansion would take. No absolute time is asserted."""
    path = tmp_path / "robot.yaml"
    content = _bombs()[name]
    bomb = _validate_seconds(path, content)
    r = run_cli(["validate", str(path)], timeout=120)
    assert r.crash is None, r.crash
    assert r.code == 1
    assert not stderr_problems(r.stderr, path.resolve(), content.encode())
    assert len(r.stderr) < 2_000_000  # no message repeats the expansion
    assert bomb < 5 * written_out, f"{name}: {bomb:.3f} s vs {written_out:.3f} s"


@pytest.mark.parametrize("name", sorted(WIDE))
def test_wide_lists_are_linear(tmp_path: Path, name: str) -> None:
    """Tens of thousands of items, each an error: 4 times the items cost about 4 times the
    time (quadratic: 16 times), measured in the same run; no absolute time is asserted."""
    n = WIDE[name]
    small = _validate_seconds(tmp_path / "robot.yaml", _wide(name, n // 4))
    large = _validate_seconds(tmp_path / "robot.yaml", _wide(name, n), runs=1)
    assert large < 9.0 * small, f"{name}: {large:.2f} s for {n} items, {small:.2f} s for {n // 4}"


def test_the_expansion_bounds_are_named(tmp_path: Path) -> None:
    for name, fragment in [("billion_laughs", f"more than {load.MAX_NODES} values"),
                           ("long_string_repeated", f"more than {load.MAX_CHARS} characters"),
                           ("self_reference", f"deeper than {load.MAX_DEPTH} levels"),
                           ("self_merge", "merges a mapping into itself")]:
        _, found = load.parse_yaml(_bombs()[name].encode(), tmp_path / "robot.yaml")
        assert any(fragment in d.message for d in found), (name, [d.message for d in found])
