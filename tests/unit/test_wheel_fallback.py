"""No silent fallback: a wheel radius that does not come from the rollers, where the URDF
would normally give it, is a warning at the wheel link naming both sources and the change."""

from __future__ import annotations

from pathlib import Path

import pytest
from exports import hub, mecanum_export, stl_ascii

from generator.base.diagnostics import Severity
from generator.pipeline import describe

ROLLER_MESH = '<mesh filename="meshes/roller_1.STL"/>'
ROLLER_COLLISION = '<collision><origin xyz="0 0 0" rpy="0 0 0"/>\n      <geometry><mesh'


@pytest.fixture(autouse=True)
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("MULINEX_GEN_CACHE", str(tmp_path / "cache"))


def warnings_at_links(description: Path) -> list[str]:
    result = describe(description)
    assert result.ok
    return [d.format(description.parent) for d in result.diagnostics
            if d.severity is Severity.WARNING and d.path.startswith("link[")]


def test_normal_export_has_no_fallback(tmp_path: Path) -> None:
    assert warnings_at_links(mecanum_export(tmp_path)) == []


def test_hub_reaching_beyond_the_rollers(tmp_path: Path) -> None:
    description = mecanum_export(tmp_path)
    (tmp_path / "fake_description" / "meshes" / "hub.stl").write_text(
        stl_ascii(hub(0.0475, 0.06)), encoding="ascii")
    found = warnings_at_links(description)
    assert len(found) == 4
    assert found[0] == (
        "fake_description/urdf/car.urdf:11:3: link[LF_WHEEL]: warning: wheel joint "
        "LF_WHEEL_JNT: radius 0.0475 m from hub.stl instead of 0.0470004 m from roller_1.STL "
        "\u00d78 (+1.1 %): the wheel reaches beyond its rollers, which should touch the "
        "ground; check the meshes' origins and scales")


def test_roller_cylinders_not_about_their_joint_axes(tmp_path: Path) -> None:
    description = mecanum_export(tmp_path)
    urdf = tmp_path / "fake_description" / "urdf" / "car.urdf"
    text = urdf.read_text(encoding="utf-8")
    assert ROLLER_COLLISION in text
    urdf.write_text(text.replace(ROLLER_COLLISION, ROLLER_COLLISION.replace(
        'rpy="0 0 0"', 'rpy="1.5708 0 0"')).replace(
        ROLLER_MESH, '<cylinder radius="0.012" length="0.02"/>'), encoding="utf-8")
    found = warnings_at_links(description)
    assert len(found) == 4
    assert found[2] == (
        "fake_description/urdf/car.urdf:175:3: link[RF_WHEEL]: warning: wheel joint "
        "RF_WHEEL_JNT: radius 0.03 m from hub.stl instead of 0.0470004 m from 8 roller "
        "cylinders (\u221236.2 %): the roller cylinders are not about their joint axes "
        "(RF_rol1: 0 0 1), so they are not measured as rollers; fix the roller joint axes or "
        "shapes, or declare wheels.radius")


def test_rollers_without_shapes(tmp_path: Path) -> None:
    description = mecanum_export(tmp_path)
    urdf = tmp_path / "fake_description" / "urdf" / "car.urdf"
    text = urdf.read_text(encoding="utf-8")
    urdf.write_text(text.replace(f"{ROLLER_COLLISION[:-5]}{ROLLER_MESH}</geometry></collision>",
                                 ""), encoding="utf-8")
    found = warnings_at_links(description)
    assert found[1] == (
        "fake_description/urdf/car.urdf:85:3: link[LH_WHEEL]: warning: wheel joint "
        "LH_WHEEL_JNT: radius 0.03 m from hub.stl instead of the rollers: the rollers have no "
        "cylinder, sphere or mesh; fix the roller joint axes or shapes, or declare "
        "wheels.radius")
