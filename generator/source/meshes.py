"""Mesh files of a URDF: where a `<mesh filename=...>` points, and its vertices.

CAD exports describe wheels and rollers with meshes (STL, binary or ASCII; COLLADA .dae;
Wavefront .obj), so the wheel geometry reads them. A filename is resolved as ROS tools do:
`package://pkg/rel` through the description's `urdf.packages`, `file:///abs` as a path, a
plain path relative to the URDF file (`$(find pkg)` was already expanded by xacro). Vertices
are read with trimesh; a COLLADA `<unit meter=...>` is honoured and its `<up_axis>` is not,
as RViz does. A file that cannot be used is a MeshError naming the path looked for; the
caller turns it into a warning.
"""

from __future__ import annotations

import contextlib
import os
import warnings
import xml.etree.ElementTree as ET
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from stat import S_ISREG as stat_is_file
from typing import Any
from urllib.parse import unquote

import numpy as np

from generator.base.diagnostics import display_path
from generator.base.errors import MulinexError
from generator.source.load import printable

FORMATS = (".stl", ".dae", ".obj")
MAX_MESH_BYTES = 256 * 1024 * 1024  # a CAD wheel is a few MB; refuse what cannot be one


# The files `vertices` looked at while `recording()` is active (the inputs of one robot).
_RECORDERS: list[list[Path]] = []


@contextlib.contextmanager
def recording() -> Iterator[list[Path]]:
    """Collect every mesh file looked up inside (also those missing or refused): they are
    inputs of the robot being described, recorded in its manifest."""
    found: list[Path] = []
    _RECORDERS.append(found)
    try:
        yield found
    finally:
        _RECORDERS.remove(found)


class MeshError(MulinexError):
    """A mesh file that cannot be found or read; the message names the path looked for."""


@dataclass(frozen=True)
class MeshFiles:
    """Resolves and reads the mesh files of one URDF (vertices cached per file version)."""

    urdf_dir: Path
    packages: Mapping[str, Path] = field(default_factory=dict)

    def resolve(self, filename: str) -> Path:
        """The file a URDF `<mesh filename>` names; MeshError when it cannot be resolved."""
        if filename.startswith("package://"):
            package, _, rel = filename.removeprefix("package://").partition("/")
            if package not in self.packages:
                raise MeshError(f"{printable(filename)[:300]}: package {printable(package)!r} is "
                                "not in urdf.packages; map it to its directory there")
            return self.packages[package] / unquote(rel)
        if filename.startswith("file://"):
            return Path(unquote(filename.removeprefix("file://")))
        if "://" in filename:
            raise MeshError(f"{printable(filename)[:300]}: only package://, file:// and plain "
                            "paths are supported")
        path = Path(filename)
        return path if path.is_absolute() else self.urdf_dir / path

    def vertices(self, filename: str) -> np.ndarray:
        """The (n, 3) vertices [m] of the mesh `filename` names, in the mesh's own frame."""
        path = self.resolve(filename)
        for found in _RECORDERS:
            found.append(path)
        shown = printable(display_path(path))[:300]
        try:
            stat = path.stat()
        except (OSError, ValueError) as exc:  # ValueError: a NUL in the name
            reason = "does not exist" if isinstance(exc, FileNotFoundError) else \
                getattr(exc, "strerror", None) or "cannot be used"
            raise MeshError(f"mesh file {shown} {reason}") from exc
        if not stat_is_file(stat.st_mode):
            raise MeshError(f"mesh file {shown} is not a regular file")
        if path.suffix.lower() not in FORMATS:
            raise MeshError(f"mesh file {shown}: unsupported format {path.suffix!r} (STL, DAE "
                            "and OBJ are read)")
        if stat.st_size > MAX_MESH_BYTES:
            raise MeshError(f"mesh file {shown} is larger than {MAX_MESH_BYTES >> 20} MB")
        return _read(os.fspath(path), stat.st_mtime_ns, stat.st_size)


@lru_cache(maxsize=256)
def _read(path: str, mtime_ns: int, size: int) -> np.ndarray:
    """Vertices of one file version (mtime and size are part of the cache key)."""
    del mtime_ns, size
    import trimesh

    try:
        # A NaN vertex makes trimesh's readers warn through numpy: the MeshError below says it.
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            loaded: Any = trimesh.load(path, force="mesh", process=False)
            points: np.ndarray = np.asarray(loaded.vertices, dtype=np.float64).reshape(-1, 3)
    except Exception as exc:  # trimesh and its readers raise many types for a bad file
        detail = " ".join(str(exc).split())[:200] or type(exc).__name__
        raise MeshError(f"mesh file {_shown(path)} cannot be read: {printable(detail)}") \
            from exc
    if points.size == 0:
        raise MeshError(f"mesh file {_shown(path)} has no vertices (empty, truncated or not a "
                        "mesh); export it again")
    bad = int(np.count_nonzero(~np.isfinite(points).all(axis=1)))
    if bad:
        raise MeshError(f"mesh file {_shown(path)} has {bad} vertices that are not finite "
                        "numbers (NaN or infinity); export it again")
    if path.lower().endswith(".dae"):
        points = points * _collada_unit(path)
    points.setflags(write=False)
    return points


def _shown(path: str) -> str:
    return printable(display_path(Path(path)))[:300]


def _collada_unit(path: str) -> float:
    """Metres per unit of a COLLADA file (`<asset><unit meter=...>`), 1 when absent."""
    try:
        for _, elem in ET.iterparse(path, events=("end",)):
            if elem.tag.rsplit("}", 1)[-1] == "unit":
                meter = float(elem.get("meter", "1"))
                return meter if np.isfinite(meter) and meter > 0 else 1.0
            if elem.tag.rsplit("}", 1)[-1] == "asset":
                return 1.0
    except (ET.ParseError, ValueError, OSError):
        return 1.0
    return 1.0
