"""package.xml checked by catkin_pkg and every .msg by rosidl_adapter, in the venv."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest
from ros2build import (
    FIXTURE_MSG_PACKAGE,
    MSG_PACKAGE_DIRS,
    MSG_PACKAGE_IDS,
    PI3HAT_REFERENCE_MSGS,
    InterfaceError,
    parse_msg,
    parse_msgs,
    validate_package_xml,
)

pytestmark = pytest.mark.ros2

#: The messages of pi3hat_moteus_int_msgs, field by field (type, name).
PI3HAT_MESSAGES: dict[str, list[tuple[str, str]]] = {
    name: [(line.split()[0], line.split()[1]) for line in text.splitlines()]
    for name, text in PI3HAT_REFERENCE_MSGS.items()
}

PI3HAT_DIRS = [p for p in MSG_PACKAGE_DIRS if p.name == "pi3hat_moteus_int_msgs"]


@pytest.mark.parametrize("src_dir", MSG_PACKAGE_DIRS, ids=MSG_PACKAGE_IDS)
def test_package_xml_is_a_valid_interface_package(src_dir: Path, ros2_venv: Path) -> None:
    info = validate_package_xml(src_dir / "package.xml", venv=ros2_venv)
    assert info["name"] == src_dir.name
    assert info["format"] == 3
    assert info["warnings"] == []
    assert info["build_type"] == "ament_cmake"
    assert {"ament_cmake", "rosidl_default_generators"} <= set(info["buildtool_depends"])
    assert "rosidl_default_runtime" in info["exec_depends"]
    assert "rosidl_interface_packages" in info["member_of_groups"]
    assert info["licenses"] and info["maintainers"]


@pytest.mark.parametrize("src_dir", PI3HAT_DIRS, ids=[p.parent.name for p in PI3HAT_DIRS])
def test_pi3hat_package_depends_on_std_msgs(src_dir: Path, ros2_venv: Path) -> None:
    info = validate_package_xml(src_dir / "package.xml", venv=ros2_venv)
    # <depend> means build, build-export and exec dependency
    for kind in ("build_depends", "build_export_depends", "exec_depends"):
        assert "std_msgs" in info[kind], kind


@pytest.mark.parametrize("src_dir", MSG_PACKAGE_DIRS, ids=MSG_PACKAGE_IDS)
def test_every_msg_parses_and_documents_its_fields(src_dir: Path, ros2_venv: Path) -> None:
    paths = sorted((src_dir / "msg").glob("*.msg"))
    assert paths, "no .msg files"
    for spec in parse_msgs(paths, src_dir.name, venv=ros2_venv):
        assert spec["package"] == src_dir.name
        for f in spec["fields"]:
            where = f"{spec['name']}.{f['name']}"
            assert f["comment"] and any(line.strip() for line in f["comment"]), (
                f"{where} has no comment line above it"
            )
            if f["base_type"].startswith(("float", "int", "uint", "double")):
                assert f["unit"], f"{where}: the comment names no [unit]"


@pytest.mark.parametrize("src_dir", PI3HAT_DIRS, ids=[p.parent.name for p in PI3HAT_DIRS])
def test_pi3hat_messages_have_exactly_the_expected_fields(src_dir: Path, ros2_venv: Path) -> None:
    paths = sorted((src_dir / "msg").glob("*.msg"))
    specs = {s["name"]: s for s in parse_msgs(paths, venv=ros2_venv)}
    assert set(specs) == set(PI3HAT_MESSAGES)
    for name, expected in PI3HAT_MESSAGES.items():
        got = [(f["type"], f["name"]) for f in specs[name]["fields"]]
        assert got == expected, name
        assert specs[name]["constants"] == []
    units = {f["name"]: f["unit"] for f in specs["JointsStates"]["fields"]}
    assert units["position"] == "rad" and units["velocity"] == "rad/s"
    assert units["current"] == "A" and units["voltage"] == "V" and units["power"] == "W"


def test_broken_msg_is_reported_by_rosidl_adapter(ros2_venv: Path, tmp_path: Path) -> None:
    msg_dir = tmp_path / "pi3hat_moteus_int_msgs" / "msg"
    msg_dir.mkdir(parents=True)
    bad = msg_dir / "JointsCommand.msg"
    bad.write_text("# Position [rad].\nfloat64[] Position\n")
    with pytest.raises(InterfaceError, match="'Position' is an invalid field name"):
        parse_msg(bad, venv=ros2_venv)
    bad.write_text("# Gains.\nfloat64 kp\n# Gains again.\nfloat64 kp\n")
    with pytest.raises(InterfaceError, match="duplicate names: kp"):
        parse_msg(bad, venv=ros2_venv)


def test_broken_package_xml_is_reported_by_catkin_pkg(ros2_venv: Path, tmp_path: Path) -> None:
    pkg = tmp_path / "pi3hat_moteus_int_msgs"
    shutil.copytree(FIXTURE_MSG_PACKAGE, pkg)
    xml = pkg / "package.xml"
    text = xml.read_text()
    assert text.count("<version>") == 1
    xml.write_text(re.sub(r"<version>[^<]*</version>", "<version>one</version>", text))
    with pytest.raises(InterfaceError, match="version"):
        validate_package_xml(xml, venv=ros2_venv)
