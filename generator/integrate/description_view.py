"""What `templates/description/robot.yaml.j2` sees: a robot description to write, with a
comment on every value that was guessed (`new`) or converted (`import-params`).

Values are YAML literals, formatted here; the template only lays them out.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path

from generator.base.literals import yaml_double
from generator.source.schema import SCHEMA_FILE


def yaml_value(value: object) -> str:
    """A YAML flow literal: JSON is valid YAML, and quotes every string (no `on`/`no` traps)."""
    if isinstance(value, float):
        return yaml_double(value)
    return json.dumps(value, ensure_ascii=True)


@dataclass(frozen=True)
class Item:
    """One `key: value  # comment` line (or a list entry when key is empty)."""

    key: str
    value: str
    comment: str = ""


@dataclass(frozen=True)
class DescriptionView:
    modeline: str  # path of the schema, relative to the written file
    header: tuple[str, ...]  # comment lines at the top
    name: str
    description: str
    urdf_file: str
    urdf_args: tuple[Item, ...]
    urdf_packages: tuple[Item, ...]
    base_link: Item
    ros: tuple[Item, ...]
    hardware: tuple[Item, ...]
    drive: Item
    wheel_joints: tuple[Item, ...]
    wheel_params: tuple[Item, ...]
    twist_limits: tuple[Item, ...]
    joints: tuple[Item, ...]
    second_encoder_joints: tuple[Item, ...]
    distributors: tuple[Item, ...]
    postures: tuple[tuple[str, tuple[Item, ...]], ...]  # (name, its keys)
    command: tuple[Item, ...]
    safety: tuple[Item, ...]
    publish: tuple[Item, ...]
    notes: tuple[str, ...] = field(default=())  # comment lines at the end
    odometry: tuple[Item, ...] = field(default=())  # the pose odometry (publish.odometry: pose)
    roller_axes: tuple[Item, ...] = field(default=())  # wheels.roller_axes, one per wheel


def modeline_for(target: Path) -> str:
    return Path(os.path.relpath(SCHEMA_FILE, target.parent.resolve())).as_posix()


def relative(path: Path, target: Path) -> str:
    """`path` as written in a description at `target` (relative to the file's directory)."""
    return Path(os.path.relpath(path.resolve(), target.parent.resolve())).as_posix()
