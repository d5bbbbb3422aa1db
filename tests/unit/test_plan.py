"""generator/render/plan.py: which template produces which output path, and when."""

from __future__ import annotations

from examples import view

from generator.render.plan import Entry, controller_entries, message_entries


def test_an_entry_replaces_every_placeholder_and_drops_j2() -> None:
    names = {"__pkg__": "r_controller", "__robot__": "r", "__controller__": "ctl"}
    assert Entry("controller/__pkg__/src/__pkg___parameters.yaml.j2").output(names) == \
        "r_controller/src/r_controller_parameters.yaml"
    assert Entry("controller/__pkg__/test/test_load___controller__.cpp.j2").output(names) == \
        "r_controller/test/test_load_ctl.cpp"
    assert Entry("controller/__pkg__/urdf/__robot___mock.urdf.j2").output(names) == \
        "r_controller/urdf/r_mock.urdf"


def _outputs(name: str) -> set[str]:
    return {path for _, path in controller_entries(view(name))}


def test_the_concept_headers_follow_the_features() -> None:
    core = "omniquad_controller/include/omniquad_controller/core/"
    omniquad = _outputs("omniquad")
    assert {core + f"{c}.hpp" for c in ("posture_kinematics", "posture_functions", "postures",
                                        "kinematics", "safety")} <= omniquad
    skid = _outputs("skidsteer")
    core = "skidsteer_controller/include/skidsteer_controller/core/"
    assert core + "kinematics.hpp" in skid
    assert core + "postures.hpp" not in skid  # no joints
    assert core + "safety.hpp" not in skid  # safety off in its description
    quad = _outputs("quadruped")
    core = "quadruped_controller/include/quadruped_controller/core/"
    assert core + "kinematics.hpp" not in quad  # no wheels
    assert core + "postures.hpp" in quad


def test_the_gazebo_xacro_exists_only_with_the_gazebo_profile() -> None:
    assert "skidsteer_controller/urdf/skidsteer_gazebo.urdf.xacro" in _outputs("skidsteer")
    assert not any(p.endswith("_gazebo.urdf.xacro") for p in _outputs("omnicar"))


def test_every_controller_has_its_fixed_files() -> None:
    outputs = _outputs("omnicar")
    for path in ("package.xml", "CMakeLists.txt", "omnicar_controller.xml", "README.md",
                 "src/omnicar_controller.cpp", "src/omnicar_controller_parameters.yaml",
                 "config/omnicar_controllers.yaml", "include/omnicar_controller/core.hpp",
                 "include/omnicar_controller/core/robot.hpp",
                 "include/omnicar_controller/core/params.hpp",
                 "test/test_config.cpp", "test/test_load_omni_controller.cpp"):
        assert f"omnicar_controller/{path}" in outputs, path


def test_the_message_package_paths() -> None:
    paths = [path for _, path in message_entries("pi3hat_moteus_int_msgs")]
    assert paths[:2] == ["package.xml", "CMakeLists.txt"]
    assert "msg/JointsStates.msg" in paths and "msg/Counter.msg" in paths
    assert all(not p.startswith("/") for p in paths)
