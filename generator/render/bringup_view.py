"""What the launch, RViz and bring-up test templates see: the controllers the launch file
spawns (each with its type, where the distro's spawner reads it), the joints the
joint_state_broadcaster adds for the URDF's passive joints, and every link that must then
have a transform. Also the mock URDF's body, with the root link's inertia moved off it.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass

from generator.model.distros import DISTROS
from generator.model.robot import Robot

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


def _inertia_link(root: ET.Element, name: str) -> str:
    taken = {e.get("name", "") for e in root.iter() if e.tag in ("link", "joint")}
    candidate = name + INERTIA_SUFFIX
    while candidate in taken or candidate + "_joint" in taken:
        candidate += "_"
    return candidate


def move_root_inertia(root: ET.Element, root_link: str) -> str:
    """KDL (robot_state_publisher's kdl_parser) warns on a root link with an <inertial> and
    ignores it. Moving the inertial unchanged onto a new child link on a fixed joint at the
    root's origin keeps the mass model (KDL, Pinocchio and Gazebo count a fixed child's
    inertia as part of the body it is fixed to) and every existing frame (the root stays the
    root, so the controller's base link and odometry frames are unchanged); returns the new
    link."""
    link = next((e for e in root.findall("link") if e.get("name") == root_link), None)
    inertial = None if link is None else link.find("inertial")
    if link is None or inertial is None:
        return ""
    name = _inertia_link(root, root_link)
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


def bringup_view(robot: Robot, controller_type: str, root: ET.Element) -> BringupView:
    """`root` is the mock URDF's <robot> (without <ros2_control>); its root inertia is moved."""
    facts = robot.facts
    inertia = move_root_inertia(root, facts.root_link)
    tagged = {m.name for m in robot.motors}
    passive = tuple(name for name, j in facts.joints.items() if j.movable and name not in tagged)
    ET.indent(root, space="  ", level=0)
    body = "\n".join("  " + ET.tostring(child, encoding="unicode").rstrip() for child in root)
    return BringupView(
        spawned=(Spawned(JOINT_STATE_BROADCASTER, JOINT_STATE_BROADCASTER_TYPE),
                 Spawned(robot.ros.controller_name, controller_type)),
        type_option=DISTROS[robot.ros.distro].spawner_type_option,
        controller_manager_timeout=CONTROLLER_MANAGER_TIMEOUT,
        joints=tuple(name for name, j in facts.joints.items() if j.movable),
        passive_joints=passive,
        root_link=facts.root_link,
        links=tuple(e.get("name", "") for e in root.findall("link")),
        inertia_link=inertia,
        urdf_body=body,
    )
