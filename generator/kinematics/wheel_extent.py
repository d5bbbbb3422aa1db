"""How far a wheel reaches from its spin axis, measured on its meshes.

A CAD export models a wheel as a hub mesh and (mecanum/omni wheels) one mesh per roller
link. The outer radius is the largest distance of any vertex — transformed into base_link,
mesh scale and origin applied — from the spin axis, over the wheel link, its roller links and
the links fixed to them. A roller's own radius is the largest distance of its vertices from
its own axis. Per link the collision meshes are used, the visual ones when it has none.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import PurePosixPath

import numpy as np

from generator.source.meshes import MeshError, MeshFiles
from generator.source.urdf import Shape, UrdfFacts

Placement = Callable[[str], tuple[np.ndarray, np.ndarray]]  # link -> (rotation, translation)
SAME_REACH = 1e-4  # [m] meshes reaching this close to the largest radius are named its source
TREAD_BAND = 0.02  # vertices within 2 % of the radius form the tread (plain wheels)


@dataclass(frozen=True)
class MeshPart:
    """One mesh instance placed in base_link."""

    link: str
    file: str  # the file name, for messages
    points: np.ndarray  # (n, 3) in base_link


@dataclass(frozen=True)
class Extent:
    radius: float  # largest distance from the spin axis [m]
    tread_offset: float  # along the axis from the joint origin: the tread's centre plane [m]
    source: str  # "mesh: roller_1.STL x10"
    roller_radius: float | None  # largest roller radius [m] (modelled rollers)
    # What the roller meshes alone reach [m] and their source, when something else (the hub)
    # reaches farther: the radius then does not come from the rollers, which touch the ground.
    roller_reach: tuple[float, str] | None = None


def _rpy_matrix(rpy: tuple[float, float, float]) -> np.ndarray:
    """URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _meshes_of(shapes: Sequence[Shape]) -> list[Shape]:
    for role in ("collision", "visual"):
        found = [s for s in shapes if s.role == role and s.kind == "mesh" and s.mesh]
        if found:
            return found
    return []


def mesh_parts(facts: UrdfFacts, links: Sequence[str], placement: Placement,
               meshes: MeshFiles) -> tuple[list[MeshPart], list[tuple[str, str]]]:
    """The mesh instances of `links` in base_link, and (link, problem) per mesh not usable."""
    parts: list[MeshPart] = []
    problems: list[tuple[str, str]] = []
    for link in links:
        rotation, translation = placement(link)
        for shape in _meshes_of(facts.links[link].shapes):
            assert shape.mesh is not None
            try:
                local = meshes.vertices(shape.mesh) * np.asarray(shape.scale)
            except MeshError as exc:
                problems.append((link, str(exc)))
                continue
            in_link = local @ _rpy_matrix(shape.rpy).T + np.asarray(shape.xyz)
            parts.append(MeshPart(link, PurePosixPath(shape.mesh).name,
                                  in_link @ rotation.T + translation))
    return parts, problems


def distances(points: np.ndarray, origin: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """Distance of each point from the line through `origin` along unit `axis`."""
    rel = points - origin
    return np.asarray(np.linalg.norm(rel - np.outer(rel @ axis, axis), axis=1))


def roller_centre(parts: Sequence[MeshPart], at: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """The middle of a roller along its own axis: the joint origin moved to the centre of
    its meshes' axial extent (CAD frames often sit at an end of the part)."""
    if not parts:
        return at
    along = np.concatenate([(p.points - at) @ axis for p in parts])
    return np.asarray(at + axis * (float(along.min()) + float(along.max())) / 2.0)


def _source(reach: Sequence[tuple[MeshPart, float]], radius: float) -> str:
    counts: dict[str, int] = {}
    for part, far in reach:
        if far >= radius - SAME_REACH:
            counts[part.file] = counts.get(part.file, 0) + 1
    return "mesh: " + ", ".join(f"{name} \u00d7{n}" if n > 1 else name
                                for name, n in sorted(counts.items()))


def mesh_extent(hub: Sequence[MeshPart],
                rollers: Sequence[tuple[Sequence[MeshPart], np.ndarray, np.ndarray]],
                origin: np.ndarray, axis: np.ndarray) -> Extent | None:
    """Outer radius, tread plane and roller radius of a wheel from its meshes; `rollers`
    holds (parts, joint origin, unit axis) per roller. None without any mesh."""
    every = [*hub, *(p for parts, _, _ in rollers for p in parts)]
    if not every:
        return None
    reach = [(p, float(distances(p.points, origin, axis).max())) for p in every]
    radius = round(max(far for _, far in reach), 12)
    points = np.concatenate([p.points for p in every])
    outer = distances(points, origin, axis) >= radius * (1.0 - TREAD_BAND)
    along = (points[outer] - origin) @ axis
    tread = (float(along.min()) + float(along.max())) / 2.0
    own = [float(distances(p.points, at, roller_axis).max())
           for parts, at, roller_axis in rollers for p in parts]
    return Extent(radius, tread, _source(reach, radius), round(max(own), 12) if own else None,
                  _roller_reach(reach[len(hub):], radius))


def _roller_reach(reach: Sequence[tuple[MeshPart, float]], radius: float) \
        -> tuple[float, str] | None:
    """(reach, source) of the roller meshes when they fall short of `radius`."""
    if not reach:
        return None
    rollers = round(max(far for _, far in reach), 12)
    if rollers >= radius - SAME_REACH:
        return None
    return rollers, _source(reach, rollers)
