"""generator/render/kinematics_view.py: the fixed kinematics view, shared by the variants whose
rows are the same (a hit is the view a miss builds; any changed number builds another)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from generator.kinematics.derive import Kinematics
from generator.pipeline import describe
from generator.render import kinematics_view

ROOT = Path(__file__).resolve().parents[2]


def _kinematics(name: str) -> Kinematics:
    described = describe(ROOT / "robots" / name)
    assert described.ok and described.kinematics is not None
    return described.kinematics


@pytest.fixture(autouse=True)
def _empty_cache() -> None:
    kinematics_view._VIEWS.clear()


@pytest.mark.parametrize("name", ["omnicar", "kiwi", "octocar", "skidsteer"])
def test_a_hit_is_the_view_a_miss_builds(name: str) -> None:
    kin = _kinematics(name)
    missed = kinematics_view.fixed_kinematics_view(kin)
    hit = kinematics_view.fixed_kinematics_view(kin)
    assert hit is missed  # the second call did not build
    kinematics_view._VIEWS.clear()
    assert kinematics_view.fixed_kinematics_view(kin) == missed
    assert missed == kinematics_view._fixed_view(kin.drive, kin.rows)


def test_a_changed_contact_builds_another_function() -> None:
    kin = _kinematics("kiwi")  # omni: each row's contact point is a number of the function
    first = kinematics_view.fixed_kinematics_view(kin)
    row = kin.rows[0]
    moved = dataclasses.replace(kin, rows=(dataclasses.replace(
        row, contact=(row.contact[0] + 0.001, row.contact[1])), *kin.rows[1:]))
    other = kinematics_view.fixed_kinematics_view(moved)
    assert first is not None and other is not None
    assert other.function.body != first.function.body
    assert other == kinematics_view._fixed_view(moved.drive, moved.rows)
    assert kinematics_view.fixed_kinematics_view(kin) is first  # both kept


def test_a_flipped_sign_builds_another_function() -> None:
    kin = _kinematics("omnicar")  # mecanum: the geometry is symbolic, the signs are not
    first = kinematics_view.fixed_kinematics_view(kin)
    row = kin.rows[0]
    flipped = dataclasses.replace(kin, rows=(dataclasses.replace(row, sign=-row.sign),
                                             *kin.rows[1:]))
    other = kinematics_view.fixed_kinematics_view(flipped)
    assert first is not None and other is not None
    assert other.function.body != first.function.body
    assert other.rows[0][2] == "-1.0" and first.rows[0][2] == "1.0"


def test_negative_zero_is_its_own_key() -> None:
    kin = _kinematics("kiwi")
    row = kin.rows[0]
    assert row.contact[1] == 0.0
    signed = dataclasses.replace(kin, rows=(dataclasses.replace(
        row, contact=(row.contact[0], -0.0)), *kin.rows[1:]))
    kinematics_view.fixed_kinematics_view(kin)
    view = kinematics_view.fixed_kinematics_view(signed)
    assert len(kinematics_view._VIEWS) == 2
    assert view == kinematics_view._fixed_view(signed.drive, signed.rows)


def test_the_cache_keeps_a_bounded_number_of_views() -> None:
    kin = _kinematics("kiwi")
    row = kin.rows[0]
    for k in range(kinematics_view._VIEWS.limit + 5):
        kinematics_view.fixed_kinematics_view(dataclasses.replace(kin, rows=(
            dataclasses.replace(row, contact=(row.contact[0] + k * 1e-3, 0.0)), *kin.rows[1:])))
    assert len(kinematics_view._VIEWS) == kinematics_view._VIEWS.limit
