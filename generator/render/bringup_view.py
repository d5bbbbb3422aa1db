"""What the launch, RViz and bring-up test templates see: the controllers the launch file
spawns (each with its type, where the distro's spawner reads it), the joints the
joint_state_broadcaster adds for the URDF's passive joints, and every link that must then
have a transform. Also the mock URDF's body, with the root link's inertia moved off it,
written from the texts of the URDF's elements (body_elements: a fleet's variants parse only
the elements that differ) or, when the text cannot be cut into them, from the whole tree.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from generator.model.distros import DISTROS
from generator.model.robot import Robot
from generator.render import body_elements
from generator.render.body_elements import written

JOINT_STATE_BROADCASTER = "joint_state_broadcaster"
JOINT_STATE_BROADCASTER_TYPE = "joint_state_broadcaster/JointStateBroadcaster"
# spawner --controller-manager-timeout default of the launch file [s]; 0 waits forever
# (the spawner's own default, retrying every 10 s).
CONTROLLER_MANAGER_TIMEOUT = "30.0"
INERTIA_SUFFIX = "_inertia"


@dataclass(frozen=True)
class Spawned:
    name: str
    type: str


@dataclass(frozen=True)
class BringupView:
    spawned: tuple[Spawned, ...]  # in spawn order: the joint_state_broadcaster first
    type_option: bool  # the spawner takes --controller-type (Humble)
    controller_manager_timeout: str
    joints: tuple[str, ...]  # every movable URDF joint (each must be in /joint_states)
    passive_joints: tuple[str, ...]  # those not in <ros2_control> (the broadcaster's extra_joints)
    root_link: str  # RViz's fixed frame, the root of every transform
    links: tuple[str, ...]  # every link of the mock URDF (each must get a transform)
    inertia_link: str  # the mock URDF's link carrying the root's inertia ("" if none)
    urdf_body: str  # links and joints of the mock and Gazebo URDFs (canonical XML)


def _free_name(taken: frozenset[str], root_link: str) -> str:
    """The name of the link holding the root's inertia: one no link or joint has (`taken`),
    nor its joint."""
    candidate = root_link + INERTIA_SUFFIX
    while candidate in taken or candidate + "_joint" in taken:
        candidate += "_"
    return candidate


def move_root_inertia(root: ET.Element, root_link: str, name: str | None = None) -> str:
    """KDL (robot_state_publisher's kdl_parser) warns on a root link with an <inertial> and
    ignores it. Moving the inertial unchanged onto a new child link on a fixed joint at the
    root's origin keeps the mass model (KDL, Pinocchio and Gazebo count a fixed child's
    inertia as part of the body it is fixed to) and every existing frame (the root stays the
    root, so the controller's base link and odometry frames are unchanged); returns the new
    link, named `name` when given (bringup(), which knows every name), else the first free
    name."""
    link = next((e for e in root.findall("link") if e.get("name") == root_link), None)
    inertial = None if link is None else link.find("inertial")
    if link is None or inertial is None:
        return ""
    if name is None:
        name = _free_name(frozenset(e.get("name", "") for e in root.iter()
                                    if e.tag in ("link", "joint")), root_link)
    link.remove(inertial)
    child = ET.Element("link", {"name": name})
    child.append(inertial)
    joint = ET.Element("joint", {"name": name + "_joint", "type": "fixed"})
    ET.SubElement(joint, "parent", {"link": root_link})
    ET.SubElement(joint, "child", {"link": name})
    ET.SubElement(joint, "origin", {"xyz": "0 0 0", "rpy": "0 0 0"})
    index = list(root).index(link) + 1
    root.insert(index, child)
    root.insert(index + 1, joint)
    return name


def _body(root: ET.Element) -> str:
    """The top-level elements of `root` written as the mock URDF's body."""
    return "\n".join(written(child) for child in root)


def bringup_view(robot: Robot, controller_type: str, root: ET.Element) -> BringupView:
    """`root` is the mock URDF's <robot> (without <ros2_control>, meshes machine independent:
    urdf_root); its root inertia is moved. The reference for bringup(), which writes the same
    from the texts of the elements."""
    inertia = move_root_inertia(root, robot.facts.root_link)
    return _view(robot, controller_type, tuple(e.get("name", "") for e in root.findall("link")),
                 inertia, _body(root))


def _view(robot: Robot, controller_type: str, links: tuple[str, ...], inertia: str,
          body: str) -> BringupView:
    facts = robot.facts
    tagged = {m.name for m in robot.motors}
    passive = tuple(name for name, j in facts.joints.items() if j.movable and name not in tagged)
    return BringupView(
        spawned=(Spawned(JOINT_STATE_BROADCASTER, JOINT_STATE_BROADCASTER_TYPE),
                 Spawned(robot.ros.controller_name, controller_type)),
        type_option=DISTROS[robot.ros.distro].spawner_type_option,
        controller_manager_timeout=CONTROLLER_MANAGER_TIMEOUT,
        joints=tuple(name for name, j in facts.joints.items() if j.movable),
        passive_joints=passive,
        root_link=facts.root_link,
        links=links,
        inertia_link=inertia,
        urdf_body=body,
    )


def portable_path(path: str, robot: Robot) -> str:
    """Mesh paths that $(find) made absolute go back to package:// (machine independent)."""
    if not path.startswith("/"):
        return path
    for name, directory in sorted(robot.urdf.packages.items()):
        root = directory.resolve()
        if Path(path).is_relative_to(root):
            return f"package://{name}/{Path(path).relative_to(root).as_posix()}"
    here = robot.source.parent
    if Path(path).is_relative_to(here):
        return Path(path).relative_to(here).as_posix()
    return path


def urdf_root(robot: Robot) -> ET.Element:
    """The robot's URDF without its ros2_control tags, meshes machine independent."""
    root = ET.fromstring(robot.facts.xml)
    for old in root.findall("ros2_control"):
        root.remove(old)
    for mesh in root.iter("mesh"):
        filename = mesh.get("filename")
        if filename:
            portable = portable_path(filename, robot)
            if portable != filename:
                mesh.set("filename", portable)
    return root


def bringup(robot: Robot, controller_type: str) -> BringupView:
    """bringup_view(robot, controller_type, urdf_root(robot)), from the texts of the URDF's
    top-level elements when it can be cut into them (body_elements)."""
    elements = body_elements.elements(robot.facts.xml)
    if elements is None:
        return bringup_view(robot, controller_type, urdf_root(robot))
    elements = [(text, e) for text, e in elements if e.tag != "ros2_control"]
    root_link = robot.facts.root_link
    moved = next((e for _, e in elements if e.tag == "link" and e.name == root_link), None)
    inertia = ""
    if moved is not None and moved.inertial:
        inertia = _free_name(frozenset().union(*(e.names for _, e in elements)), root_link)
    links: list[str] = []
    body: list[str] = []
    for text, e in elements:
        portable = {f: portable_path(f, robot) for f in e.meshes} if e.meshes else {}
        if e is moved and inertia:
            body.extend(_moved_inertia(text, portable, root_link, inertia))
            moved = None  # the first link of that name only, as move_root_inertia
            links += [e.name, inertia]
            continue
        if e.tag == "link":
            links.append(e.name)
        if portable and any(f != p for f, p in portable.items()):
            body.append(written(_with_meshes(ET.fromstring(text), portable)))
        else:
            body.append(e.written)
    return _view(robot, controller_type, tuple(links), inertia, "\n".join(body))


def _with_meshes(element: ET.Element, portable: Mapping[str, str]) -> ET.Element:
    for mesh in element.iter("mesh"):
        filename = mesh.get("filename")
        if filename and portable[filename] != filename:
            mesh.set("filename", portable[filename])
    return element


def _moved_inertia(text: str, portable: Mapping[str, str], root_link: str,
                   name: str) -> list[str]:
    """The root link (its canonical `text`) without its <inertial>, then the link `name`
    holding it and the fixed joint to it, as move_root_inertia makes them."""
    robot = ET.Element("robot")
    robot.append(_with_meshes(ET.fromstring(text), portable))
    move_root_inertia(robot, root_link, name)
    return [written(child) for child in robot]
