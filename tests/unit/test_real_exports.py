"""Descriptions that look like real CAD exports and vendor URDFs (made by tests/unit/exports.py):
mesh wheels and rollers, rounded rpy, a roller plane offset from the joint origin, xacro in a
.urdf file. Every measured value is asserted exactly, and every deviation's message both
within the tolerance (a warning) and beyond it (an error at its file:line:col)."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from exports import (
    MecanumExport,
    barrel,
    differential_export,
    mecanum_export,
    stl_ascii,
    stl_binary,
)

from generator.base.diagnostics import Mark, Severity
from generator.cli.main import main
from generator.integrate.scaffold import scaffold
from generator.kinematics.derive import NO_SLIP, _dot, _twists, slip_directions
from generator.kinematics.tolerances import roller_angle
from generator.kinematics.wheel_geometry import contact_slip
from generator.pipeline import Described, describe
from generator.source.meshes import MeshError, MeshFiles

E = MecanumExport()


def _messages(result: Described, severity: Severity) -> list[tuple[Mark, str, str]]:
    return [(d.mark, d.path, d.message) for d in result.diagnostics if d.severity is severity]


def _ok(result: Described) -> None:
    assert result.ok, [d.format() for d in result.diagnostics if d.is_error]
    assert result.kinematics is not None
    assert all(c.ok for c in result.kinematics.checks), result.kinematics.checks


# --------------------------------------------------------------------------- mesh files


TRIANGLE = [((0.001, 0.002, 0.003), (0.5, -0.25, 0.125), (-1.0, 2.0, 0.0625))]
DAE = """<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="millimeter" meter="0.001"/><up_axis>Y_UP</up_axis></asset>
  <library_geometries>
    <geometry id="tri" name="tri"><mesh>
      <source id="pos"><float_array id="pos-array" count="9">NUMBERS</float_array>
        <technique_common><accessor source="#pos-array" count="3" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/>
          <param name="Z" type="float"/></accessor></technique_common></source>
      <vertices id="vtx"><input semantic="POSITION" source="#pos"/></vertices>
      <triangles count="1"><input semantic="VERTEX" source="#vtx" offset="0"/><p>0 1 2</p>
      </triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="scene"><node id="n" name="n">
    <instance_geometry url="#tri"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
"""


def test_binary_and_ascii_stl_obj_and_dae_give_the_same_vertices(tmp_path: Path) -> None:
    (tmp_path / "a.stl").write_bytes(stl_binary(TRIANGLE))
    (tmp_path / "b.STL").write_text(stl_ascii(TRIANGLE), encoding="ascii")
    (tmp_path / "c.obj").write_text("v 0.001 0.002 0.003\nv 0.5 -0.25 0.125\nv -1 2 0.0625\n"
                                    "f 1 2 3\n", encoding="ascii")
    numbers = " ".join(repr(1000.0 * c) for v in TRIANGLE[0] for c in v)
    (tmp_path / "d.dae").write_text(DAE.replace("NUMBERS", numbers), encoding="utf-8")
    files = MeshFiles(tmp_path)
    expected = np.array(TRIANGLE[0])
    for name, tol in (("a.stl", 1e-7), ("b.STL", 0.0), ("c.obj", 0.0), ("d.dae", 1e-12)):
        got = files.vertices(name)
        assert got.shape == (3, 3), name
        assert np.max(np.abs(np.sort(got, axis=0) - np.sort(expected, axis=0))) <= tol, name


def test_mesh_filenames_resolve_like_ros_tools(tmp_path: Path) -> None:
    files = MeshFiles(tmp_path / "urdf", {"pkg": tmp_path / "src/pkg"})
    assert files.resolve("package://pkg/meshes/w.stl") == tmp_path / "src/pkg/meshes/w.stl"
    assert files.resolve("file:///opt/m%20x/w.stl") == Path("/opt/m x/w.stl")
    assert files.resolve("meshes/w.stl") == tmp_path / "urdf/meshes/w.stl"
    with pytest.raises(MeshError, match=r"package://other/w\.stl: package 'other' is not in "
                                        r"urdf\.packages; map it to its directory there"):
        files.resolve("package://other/w.stl")
    with pytest.raises(MeshError, match=r"mesh file .*/urdf/meshes/w\.stl does not exist$"):
        files.vertices("meshes/w.stl")
    (tmp_path / "urdf").mkdir()
    (tmp_path / "urdf/w.ply").write_text("ply\n")
    with pytest.raises(MeshError, match=r"unsupported format '\.ply' \(STL, DAE and OBJ"):
        files.vertices("w.ply")
    (tmp_path / "urdf/bad.stl").write_bytes(b"\0" * 10)
    with pytest.raises(MeshError, match=r"mesh file .*/bad\.stl has no vertices \(empty, "
                                        r"truncated or not a mesh\); export it again$"):
        files.vertices("bad.stl")


# --------------------------------------------------------------------------- a mecanum CAD export


def test_mesh_rollers_give_radius_contact_and_roller_angle_exactly(tmp_path: Path) -> None:
    result = describe(mecanum_export(tmp_path))
    _ok(result)
    kin = result.kinematics
    assert kin is not None and kin.params is not None
    for g, row in zip(kin.geometry, kin.rows, strict=True):
        assert g.radius == pytest.approx(E.radius, abs=1e-9)
        assert g.radius_source == "mesh: roller_1.STL \u00d78"
        assert g.rollers is not None and g.rollers.count == E.rollers
        assert g.rollers.roller_radius == pytest.approx(E.roller_radius, abs=1e-9)
        # the roller plane is 43 mm outboard of the wheel joint origin
        x = E.x if row.sx > 0 else -E.x
        y = (E.y + E.offset) * row.sy
        assert g.contact == pytest.approx((x, y, -g.radius), abs=1e-12)
        assert roller_angle(g, row.rho) == pytest.approx(E.angle, abs=1e-9)
    p = kin.params
    assert (p.mecanum_angle, p.sources["mecanum_angle"]) == (135.0, "URDF")  # snapped
    assert p.radius == pytest.approx(E.radius, abs=1e-9)
    assert (p.driveshaft_x, p.driveshaft_y) == pytest.approx((E.x, E.y + E.offset), abs=1e-12)
    r, arm = p.radius, p.driveshaft_x + p.driveshaft_y
    # the sign pattern of the hand-tuned omni_controller, times (1/r, 1/r, (lx + ly)/r)
    signs = {"LF": (1, -1, -1), "LH": (1, 1, -1), "RF": (-1, -1, -1), "RH": (-1, 1, -1)}
    for row, ik in zip(kin.rows, kin.ik, strict=True):
        assert ik == pytest.approx(np.multiply(signs[row.position], (1 / r, 1 / r, arm / r)),
                                   rel=1e-12)
    assert _messages(result, Severity.WARNING) == [(
        Mark(9, 16), "wheels.joints.LF",
        "rollers at 134.977\u00b0 (modelled, 32 joints); the IK uses 135\u00b0: LF_WHEEL_JNT "
        "is 0.023\u00b0 off, 0.08 % in the vy column; within wheels.angle_tolerance (0.5\u00b0)")]


def test_millimetre_meshes_with_a_scale_give_the_same_radius(tmp_path: Path) -> None:
    result = describe(mecanum_export(tmp_path, dataclasses.replace(E, mm_meshes=True)))
    _ok(result)
    assert result.kinematics is not None
    assert [g.radius for g in result.kinematics.geometry] == pytest.approx([E.radius] * 4,
                                                                           abs=1e-9)


def test_a_declared_angle_within_and_beyond_the_tolerance_has_one_message(tmp_path: Path) -> None:
    def declared(tilt: str, where: Path) -> Described:
        path = mecanum_export(where, dataclasses.replace(E, tilt=tilt))
        path.write_text(path.read_text() + "  mecanum_angle: 135.0\n")
        return describe(path)

    within = declared("0.785", tmp_path / "a")
    _ok(within)
    assert _messages(within, Severity.WARNING) == [(
        Mark(10, 18), "wheels.mecanum_angle",
        "135 differs from the URDF roller angle (modelled rollers) = 134.977 by 0.023\u00b0; "
        "the vy column of the IK is 0.08 % off; within wheels.angle_tolerance (0.5\u00b0)")]
    beyond = declared("0.775", tmp_path / "b")
    assert not beyond.ok
    assert _messages(beyond, Severity.ERROR) == [(
        Mark(10, 18), "wheels.mecanum_angle",
        "135 differs from the URDF roller angle (modelled rollers) = 134.404 by 0.6\u00b0; the "
        "vy column of the IK is 2.1 % off; beyond wheels.angle_tolerance (0.5\u00b0): remove "
        "the key to use the URDF value, or fix the URDF")]


def test_rollers_at_another_angle_are_taken_as_measured(tmp_path: Path) -> None:
    result = describe(mecanum_export(tmp_path, dataclasses.replace(E, tilt="0.775")))
    _ok(result)
    assert result.kinematics is not None and result.kinematics.params is not None
    assert result.kinematics.params.mecanum_angle == pytest.approx(90 + math.degrees(0.775),
                                                                   abs=1e-9)
    assert _messages(result, Severity.WARNING) == []


def test_a_mirrored_wheel_is_an_error_at_its_joint(tmp_path: Path) -> None:
    result = describe(mecanum_export(tmp_path, tilts={"LH": 1}))
    assert _messages(result, Severity.ERROR) == [(
        Mark(9, 34), "wheels.joints.LH",
        "rollers at 45.023..134.977\u00b0 (modelled, 32 joints); the IK uses 135\u00b0: "
        "LH_WHEEL_JNT is 90.0\u00b0 off, 200 % in the vy column; beyond wheels.angle_tolerance "
        "(0.5\u00b0): one wheel is mounted mirrored (X pattern: LF and RH rollers parallel, LH "
        "and RF parallel; a middle pair LM like LF, RM like RF): fix the URDF")]


def test_a_missing_mesh_is_a_warning_and_the_declared_radius_is_used(tmp_path: Path) -> None:
    path = mecanum_export(tmp_path)
    roller = tmp_path / "fake_description/urdf/meshes/roller_1.STL"
    roller.unlink()
    missing = (f"mesh file {roller} does not exist (the mesh of 32 links: LF_Roller1, ..., "
               "RH_Roller8); ")
    result = describe(path)
    assert (Mark(9, 16), "wheels.joints.LF", missing + "make the file available or declare "
            "wheels.radius") in _messages(result, Severity.WARNING)
    assert [m for _, _, m in _messages(result, Severity.ERROR)] == [
        "the URDF gives no radius for LF_WHEEL_JNT, LH_WHEEL_JNT, RF_WHEEL_JNT, RH_WHEEL_JNT "
        "(no cylinder or sphere on the wheel link or its rollers, no usable mesh); declare "
        "wheels.radius"]
    path.write_text(path.read_text() + "  radius: 0.047\n")
    result = describe(path)
    _ok(result)
    assert (Mark(9, 16), "wheels.joints.LF", missing + "the declared wheels.radius is used") \
        in _messages(result, Severity.WARNING)
    assert result.kinematics is not None
    # the contact is on the ground at the declared radius, not at the wheel centre (which
    # made the no-slip check report the whole rolling speed as slip)
    assert [g.contact[2] for g in result.kinematics.geometry] == [-0.047] * 4


def test_the_no_slip_check_fails_on_a_wheel_touching_the_ground_elsewhere(
        tmp_path: Path) -> None:
    result = describe(mecanum_export(tmp_path))
    _ok(result)
    robot, kin = result.robot, result.kinematics
    assert robot is not None and kin is not None and kin.params is not None
    geometry = list(kin.geometry)
    directions = slip_directions(kin.rows, geometry, kin.params, "mecanum")
    motions = [(t, [float(x) for x in _dot(np.array(kin.ik), t)])
               for t in _twists(robot, 5, seed=2)]
    right = max(abs(e) for e in contact_slip(robot, geometry, directions, motions))
    assert right < 2e-3  # the 0.023 deg roller rounding, within the derived tolerance
    at_centre = [dataclasses.replace(g, contact=g.center) for g in geometry]
    wrong = max(abs(e) for e in contact_slip(robot, at_centre, directions, motions))
    assert wrong > 0.1 > 100 * NO_SLIP  # what the check reported before the contact fix


# --------------------------------------------------------------------------- a vendor base


def test_rounded_rpy_of_a_vendor_base_is_a_warning_naming_it(tmp_path: Path) -> None:
    result = describe(differential_export(tmp_path))
    _ok(result)
    kin = result.kinematics
    assert kin is not None and kin.params is not None
    shift = 0.033 * math.sin(math.pi / 2 - 1.57)  # 26 um: the tilted axis' lowest point
    assert [g.contact[1] for g in kin.geometry] == pytest.approx([0.08 + shift, -0.08 + shift],
                                                                 abs=1e-12)
    assert (kin.params.radius, kin.params.track_width) == (0.033, 0.16)
    assert _messages(result, Severity.WARNING) == [
        (Mark(8, 19), "wheels.joints.LEFT[0]",
         "contact lines 26 \u00b5m off centre (axis tilted 0.046\u00b0 by rpy -1.57 of "
         "wheel_left_joint); the IK uses y = +-0.08 m: wheel_left_joint at y = +0.080026, "
         "0.033 % in the yaw column; within wheels.geometry_tolerance (1.0 mm)"),
        (Mark(8, 19), "wheels.joints.LEFT[0]",
         "spin axis of wheel_left_joint tilted 0.046\u00b0 from +-y by rpy -1.57 of "
         "wheel_left_joint (2 wheels tilted): the contact moves 26 \u00b5m sideways; within "
         "wheels.angle_tolerance (0.5\u00b0)")]


def test_an_axis_tilted_beyond_the_angle_tolerance_is_an_error(tmp_path: Path) -> None:
    result = describe(differential_export(tmp_path, rpy="-1.56 0 0"))
    assert not result.ok
    assert _messages(result, Severity.ERROR) == [(
        Mark(8, 19), "wheels.joints.LEFT[0]",
        "spin axis of wheel_left_joint tilted 0.62\u00b0 from +-y by rpy -1.56 of "
        "wheel_left_joint (2 wheels tilted): the contact moves 356 \u00b5m sideways; beyond "
        "wheels.angle_tolerance (0.5\u00b0): the IK assumes spin axes along +-y of base_link: "
        "fix the joint rpy in the URDF")]


def test_a_urdf_file_with_xacro_markup_is_expanded(tmp_path: Path) -> None:
    path = differential_export(tmp_path)
    urdf = tmp_path / "urdf/base.urdf"
    text = urdf.read_text().replace('<robot name="base">', '<robot name="base" '
                                    'xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
                                    '  <xacro:property name="r" value="0.04"/>')
    urdf.write_text(text.replace('radius="0.033"', 'radius="${r}"'))
    result = describe(path)
    assert result.kinematics is not None and result.kinematics.params is not None
    assert result.kinematics.params.radius == 0.04
    urdf.write_text(text.replace('radius="0.033"', 'radius="${undefined_r}"'))
    errors = [d for d in describe(path).diagnostics if d.is_error]
    # located in the file xacro read, at the first use of the undefined name
    line = next(i for i, t in enumerate(urdf.read_text().splitlines(), 1) if "undefined_r" in t)
    assert [(d.file, d.mark.line, d.path) for d in errors] == [(urdf, line, "")]
    assert "undefined_r" in errors[0].message


def test_a_wheel_of_mesh_rollers_only_is_measured_by_new(tmp_path: Path) -> None:
    path = mecanum_export(tmp_path / "src")
    urdf = path.parent / "fake_description/urdf/car.urdf"
    made = scaffold("car", urdf, {}, {"fake_description": path.parent / "fake_description"},
                    None, tmp_path / "robots/car/robot.yaml")
    items = {i.key: i for i in made.view.wheel_params}
    assert float(items["radius"].value) == pytest.approx(E.radius, abs=1e-9)
    assert items["radius"].comment == ("measured in the URDF: mesh: roller_1.STL \u00d78 (remove "
                                       "the key to derive it at every run)")
    assert made.guesses == ()


def test_a_robot_named_twice_is_reported_once(tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    path = differential_export(tmp_path, rpy="-1.56 0 0")
    assert main(["validate", str(tmp_path), str(path)]) == 1
    lines = capsys.readouterr().err.splitlines()
    assert len([line for line in lines if "spin axis of" in line]) == 1


def test_a_disabled_axis_is_valid_and_every_axis_disabled_is_a_warning(tmp_path: Path) -> None:
    path = differential_export(tmp_path, rpy="-1.5707963267948966 0 0")
    _ok(describe(path))  # y: 0.0 in the fixture
    path.write_text(path.read_text().replace("{x: 0.22, y: 0.0, z: 2.84}", "{x: 0, z: 0.0}"))
    result = describe(path)
    _ok(result)
    assert [(d.path, d.message) for d in result.diagnostics if not d.is_error
            and d.severity is Severity.WARNING] == [
        ("wheels.twist_limits", "every twist limit (x, z) is 0, which disables that axis: "
         "the wheels never move")]


def test_the_fixture_rollers_reach_farthest_on_their_radial_line() -> None:
    """The closed-form radius of MecanumExport holds: no barrel vertex of a roller placed
    as the export places it reaches farther from the spin axis than |origin| + radius."""
    points = np.array([v for tri in barrel(E.roller_radius, 0.01, 0.002) for v in tri])
    for k in range(E.rollers):
        x, _, z, phi = E.origin(k)
        roll = float(E.tilt)
        rx = np.array([[1, 0, 0], [0, math.cos(roll), -math.sin(roll)],
                       [0, math.sin(roll), math.cos(roll)]])
        ry = np.array([[math.cos(phi), 0, math.sin(phi)], [0, 1, 0],
                       [-math.sin(phi), 0, math.cos(phi)]])
        placed = points @ (ry @ rx).T + np.array([x, 0.0, z])
        reach = float(np.max(np.hypot(placed[:, 0], placed[:, 2])))
        assert reach == pytest.approx(math.hypot(x, z) + E.roller_radius, abs=1e-10)


def test_mesh_files_are_resolved_only_for_a_robot_whose_wheels_need_a_mesh(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # wheel_geometry resolves the URDF's and packages' paths when a wheel first needs a
    # mesh, once per robot: never for wheels of primitive shapes, once for mesh rollers,
    # with the same geometry as resolved beforehand
    from generator.kinematics import wheel_geometry as wg

    made: list[MeshFiles] = []
    real = wg.mesh_files

    def counted(robot: object) -> MeshFiles:
        made.append(real(robot))  # type: ignore[arg-type]
        return made[-1]

    primitive = describe(Path(__file__).resolve().parents[2] / "robots" / "omnicar").robot
    meshed = describe(mecanum_export(tmp_path)).robot
    assert primitive is not None and meshed is not None
    monkeypatch.setattr(wg, "mesh_files", counted)
    assert wg.wheel_geometry(primitive) and made == []
    lazily = wg.wheel_geometry(meshed)
    assert len(made) == 1
    ev = wg._Evaluator(meshed.facts, meshed.urdf.base_link, meshed.nominal_posture)
    assert lazily == [wg.measure_wheel(meshed.facts, meshed.urdf.base_link, w,
                                       meshed.nominal_posture, {m.name for m in meshed.motors},
                                       real(meshed), ev) for w in meshed.wheels.wheels]
