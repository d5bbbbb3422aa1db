"""Posture kinematics beyond the example omniquad: the 12-joint quadruped with a wheel at the
end of each leg, hip abduction tilting the wheel axes (camber). The proof against Pinocchio
holds at random postures within the limits, the cambered geometry is what Pinocchio says, and
the generated package's core compiles warning-free and passes its own GoogleTests (including
the CasADi test vectors at the cambered posture)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from generation_support import ROOT, compile_and_run_core_tests

from generator.pipeline import describe

LEGS = ("LF", "LH", "RF", "RH")
JOINTS = [f"{leg}_{j}" for leg in LEGS for j in ("HAA", "HFE", "KFE")]
WHEEL = """  <link name="{leg}_WHEEL">
    <collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.03"/></geometry></collision>
  </link>
  <joint name="{leg}_WHEEL_JNT" type="continuous">
    <parent link="{leg}_LOWER_LEG"/><child link="{leg}_WHEEL"/>
    <origin xyz="0 0 -0.2" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit effort="5" velocity="30"/>
  </joint>
"""


def _stand(sign: float) -> dict[str, float]:
    return {"HAA": 0.0, "HFE": 0.6 * sign, "KFE": -1.2 * sign}


@pytest.fixture(scope="module")
def robot_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    quadruped = describe(ROOT / "robots" / "quadruped")
    assert quadruped.robot is not None
    xml = quadruped.robot.facts.xml
    wheels = "".join(WHEEL.format(leg=leg) for leg in LEGS)
    folder = tmp_path_factory.mktemp("wheeled_quadruped")
    (folder / "wheeled_quadruped.urdf").write_text(xml.replace("</robot>", wheels + "</robot>"),
                                                    encoding="utf-8")
    stand = {f"{leg}_{j}": v for leg in LEGS
             for j, v in _stand(1.0 if leg.endswith("F") else -1.0).items()}
    wide = {**stand, "LF_HAA": 0.3, "LH_HAA": 0.3, "RF_HAA": -0.3, "RH_HAA": -0.3}
    description = {
        "schema_version": 1, "name": "wheeled_quadruped",
        "urdf": {"file": "wheeled_quadruped.urdf"}, "hardware": {"profile": "mock"},
        "wheels": {"drive": "mecanum", "mecanum_angle": 135.0, "kinematics": "posture",
                   "joints": {leg: f"{leg}_WHEEL_JNT" for leg in LEGS}},
        "joints": JOINTS,
        "postures": {"stand": {"duration": 3.0, "joints": stand},
                     "wide": {"duration": 2.0, "joints": wide}},
    }
    (folder / "robot.yaml").write_text(json.dumps(description, indent=1), encoding="utf-8")
    return folder


def test_the_proof_holds_with_cambered_wheels(robot_dir: Path) -> None:
    result = describe(robot_dir)
    assert result.ok, [str(d) for d in result.diagnostics if d.is_error]
    kin = result.kinematics
    assert kin is not None and kin.posture is not None and kin.proof is not None
    assert kin.proof.postures >= 100
    assert max(kin.proof.contact_error, kin.proof.slip_error, kin.proof.fk_error) <= 1e-9
    assert all(c.ok for c in kin.checks)
    model = kin.posture
    assert set(model.chain_joints) == set(JOINTS)
    robot = result.robot
    assert robot is not None
    wide = next(p for p in robot.postures if p.name == "wide").final(robot.joints, {})
    ev = model.evaluate(wide)
    # the left axes tilt by the abduction angle: (0, cos 0.3, sin 0.3) about x ...
    assert ev.axes[:, 0] == pytest.approx([0.0, np.cos(0.3), np.sin(0.3)], abs=1e-12)
    # ... and the contact is still the lowest point of the wheel circle: 0.05 below its centre
    # along z made perpendicular to the axis, i.e. 0.05 cos 0.3 below and 0.05 sin 0.3 inwards
    stand = model.evaluate(next(p for p in robot.postures if p.name == "stand")
                           .final(robot.joints, {}))
    assert ev.arms()[1] > stand.arms()[1] + 0.05  # the wheels splay out
    assert not model.ill_conditioned(ev.conditioning)


@pytest.mark.cpp
def test_the_generated_core_compiles_and_passes_its_tests(robot_dir: Path,
                                                          tmp_path: Path) -> None:
    listed = compile_and_run_core_tests(robot_dir, "wheeled_quadruped", tmp_path)
    assert "PostureKinematics" in listed


@pytest.mark.cpp
def test_differential_wheels_on_slides_stop_where_they_meet(tmp_path: Path) -> None:
    """Prismatic joints, the 2-column (vx, wz) FK, and the C++ test of a refused J: the
    generator finds the limit corner where both wheels meet at y = 0."""
    folder = tmp_path / "robot"
    folder.mkdir()
    shutil.copy(ROOT / "tests" / "invalid" / "urdf" / "sliding_wheels.urdf", folder)
    (folder / "robot.yaml").write_text(
        "schema_version: 1\nname: sliding_wheels\nurdf: {file: sliding_wheels.urdf}\n"
        "wheels:\n  drive: differential\n  joints: {LEFT: [LEFT_WHEEL_JNT], RIGHT: "
        "[RIGHT_WHEEL_JNT]}\n  kinematics: posture\n  twist_limits: {x: 0.5, y: 0.0, z: 1.0}\n"
        "joints: [LEFT_SLIDE, RIGHT_SLIDE]\nhardware: {profile: mock}\npostures:\n  wide:\n"
        "    duration: 2.0\n    joints: {LEFT_SLIDE: 0.1, RIGHT_SLIDE: 0.1}\n",
        encoding="utf-8")
    listed = compile_and_run_core_tests(folder, "sliding_wheels", tmp_path)
    assert "AnIllConditionedPostureStopsTheWheelsAndIsCounted" in listed


def test_a_chain_joint_left_out_of_joints_is_held_with_a_warning(robot_dir: Path,
                                                                 tmp_path: Path) -> None:
    data = json.loads((robot_dir / "robot.yaml").read_text(encoding="utf-8"))
    data["joints"] = [j for j in JOINTS if not j.endswith("HAA")]
    for posture in data["postures"].values():
        posture["joints"] = {j: v for j, v in posture["joints"].items() if not j.endswith("HAA")}
    del data["postures"]["wide"]
    shutil.copy(robot_dir / "wheeled_quadruped.urdf", tmp_path / "wheeled_quadruped.urdf")
    (tmp_path / "robot.yaml").write_text(json.dumps(data), encoding="utf-8")
    result = describe(tmp_path)
    assert result.ok, [str(d) for d in result.diagnostics if d.is_error]
    warnings = [d.message for d in result.diagnostics if d.path == "wheels.kinematics"]
    assert warnings == [f"joint {leg}_HAA moves {leg}_WHEEL_JNT but is not in `joints`: J(q) "
                        "holds it at 0 (its nominal value); add it to `joints` if it is actuated "
                        "and measured" for leg in sorted(LEGS)]
