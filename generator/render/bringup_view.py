"""What the launch, RViz and bring-up test templates see: the controllers the launch file
spawns (each with its type, where the distro's spawner reads it), the joints the
joint_state_broadcaster adds for the URDF's passive joints, and every link that must then
have a transform. Also the mock URDF's body, with the root link's inertia moved off it.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache

from generator.model.distros import DISTROS
from generator.model.robot import Robot
from generator.source.urdf_prune import top_level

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


def as_written(text: str, root: ET.Element) -> dict[ET.Element, str]:
    """Each top-level element of `root` (just parsed from the canonical URDF `text`) with its
    own text in `text`; empty where that text cannot be told apart exactly: namespaces (an
    element alone would be read otherwise), comments, CDATA or a DOCTYPE ("<!"), text between
    the elements, or cuts that do not fall one per element (urdf_prune.top_level)."""
    if "xmlns" in text or "<!" in text or (root.text or "").strip() \
            or any((e.tail or "").strip() for e in root):
        return {}
    cut = top_level(text, len(root))
    if cut is None:
        return {}
    # Every tail is whitespace, so each element starts at one of the cuts, and there are as
    # many cuts as elements: part k is "\n " and element k.
    return {e: part[2:] for e, part in zip(root, cut.parts, strict=True)}


@lru_cache(maxsize=1024)
def _reindented(element: str) -> str:
    """One top-level element's canonical text as the mock URDF's body writes it (two spaces
    a level, inside <robot>): a function of that text alone, so variants share the elements
    their URDFs have in common (most of them: only the moved parts differ)."""
    return _written(ET.fromstring(element))


def _written(child: ET.Element) -> str:
    """`child` of <robot> as `ET.indent(root, space="  ")` then `ET.tostring(child)` write it,
    its tail left out (the same indentation as the whole root's at this level)."""
    child.tail = None
    ET.indent(child, space="  ", level=1)
    return "  " + ET.tostring(child, encoding="unicode")


def _body(root: ET.Element, written: Mapping[ET.Element, str]) -> str:
    """The top-level elements of `root` written as the mock URDF's body; those in `written`
    (unchanged since parsed, with their canonical text) from that text."""
    if not written:
        ET.indent(root, space="  ", level=0)
        return "\n".join("  " + ET.tostring(child, encoding="unicode").rstrip()
                         for child in root)
    return "\n".join(_reindented(written[child]) if child in written else _written(child)
                     for child in root)


def bringup_view(robot: Robot, controller_type: str, root: ET.Element,
                 written: Mapping[ET.Element, str] | None = None) -> BringupView:
    """`root` is the mock URDF's <robot> (without <ros2_control>); its root inertia is moved.
    `written`: the canonical text of each top-level element unchanged since parsed
    (as_written; the root link is left out here when its inertia moves)."""
    facts = robot.facts
    inertia = move_root_inertia(root, facts.root_link)
    unchanged = dict(written or {})
    if inertia:
        unchanged = {e: text for e, text in unchanged.items()
                     if not (e.tag == "link" and e.get("name") == facts.root_link)}
    tagged = {m.name for m in robot.motors}
    passive = tuple(name for name, j in facts.joints.items() if j.movable and name not in tagged)
    body = _body(root, unchanged)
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
