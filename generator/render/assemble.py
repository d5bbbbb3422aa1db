"""Render everything a set of valid robots produces into memory: one OutputSet per robot
folder and one per message package. Nothing is written here (see output.py).
"""

from __future__ import annotations

from generator.kinematics import posture_report
from generator.kinematics.derive import Kinematics
from generator.model.robot import Robot
from generator.render import fresh, plan, plot, posture_plot, saturation_plot
from generator.render.environment import render, xml_comment
from generator.render.formatter import format_cpp
from generator.render.output import OutputSet
from generator.render.view import controller_view, messages_view


def _with_provenance_comment(svg: str, line: str) -> str:
    """Put the provenance comment right after the XML declaration of the SVG."""
    head, sep, rest = svg.partition("?>\n")
    comment = "<!-- " + xml_comment(line) + " -->\n"
    return head + sep + comment + rest if sep else comment + svg


def robot_output(robot: Robot, kin: Kinematics) -> OutputSet:
    view = controller_view(robot, kin)
    texts = {path: render(entry.template, v=view, f=view.features)
             for entry, path in plan.controller_entries(view)}
    texts = format_cpp(texts)
    files = {path: text.encode("utf-8") for path, text in texts.items()}
    if view.has_layout_svg:
        svg = _with_provenance_comment(plot.wheel_layout_svg(robot, kin), view.provenance.line)
        files[plan.LAYOUT_SVG] = svg.encode("utf-8")
    if view.saturation_case is not None:
        svg = saturation_plot.saturation_svg(robot, view.saturation_case)
        files[plan.SATURATION_SVG] = _with_provenance_comment(
            svg, view.provenance.line).encode("utf-8")
    if kin.posture is not None:
        svg = _with_provenance_comment(_postures_svg(robot, kin), view.provenance.line)
        files[plan.POSTURES_SVG] = svg.encode("utf-8")
    urdf = robot.facts.source.xacro_files or (robot.urdf.file,)
    inputs = fresh.robot_inputs(robot.source, (*urdf, *kin.mesh_files), robot.urdf.packages,
                                robot.ros.messages_package)
    return OutputSet(robot.name, files, inputs)


def _postures_svg(robot: Robot, kin: Kinematics) -> str:
    """The layout at the nominal posture and at each posture's final targets."""
    assert kin.posture is not None
    return posture_plot.postures_svg(robot, kin, posture_report.summary(robot, kin.posture))


def messages_output(package: str) -> OutputSet:
    view = messages_view(package)
    files = {path: render(entry.template, v=view).encode("utf-8")
             for entry, path in plan.message_entries(package)}
    return OutputSet(package, files, fresh.messages_inputs(package))


def outputs(robots: list[tuple[Robot, Kinematics]]) -> list[OutputSet]:
    """All output sets, robots in name order, then each distinct message package."""
    sets = [robot_output(robot, kin) for robot, kin in robots]
    return combine(sets, [robot.ros.messages_package for robot, _ in robots])


def combine(robot_sets: list[OutputSet], packages: list[str]) -> list[OutputSet]:
    """Robot output sets in name order, then one set per distinct message package."""
    return sorted(robot_sets, key=lambda s: s.folder) + [messages_output(p)
                                                          for p in sorted(set(packages))]
