"""generator/model/interface_use.py: one row per interface, and the claims that follow from
the enabled features."""

from __future__ import annotations

import dataclasses

import pytest
from examples import EXAMPLES, robot, view

from generator.base.recent import Recent
from generator.model import endpoints
from generator.model import hardware as hw
from generator.model import interface_use as iu
from generator.model.features import Features, features

MOTORS = (hw.Motor("w", True, False), hw.Motor("j", False, True))


def _claimed(f: Features, iset: str = "pi3hat") -> list[str]:
    keep = iu.keep(f)
    return [("cmd " if c.command else "") + c.full
            for c in hw.claims(hw.INTERFACE_SETS[iset], MOTORS, ("d",), keep)]


def test_every_interface_of_every_set_has_one_row() -> None:
    for iset in hw.INTERFACE_SETS.values():
        for c in hw.claims(iset, MOTORS, ("d",)):
            row = iu.use(c.kind, c.command, c.interface, c.joint == "w")
            assert row.why and all(u == iu.CORE or u in endpoints.BY_KEY
                                   or u in {f.name for f in dataclasses.fields(features(
                                       robot("omnicar")))} for u in row.users), row


def test_the_omnicar_features_claim_all_but_the_wheel_effort() -> None:
    f = features(robot("omnicar"))
    assert f.performance and f.distributor_states and f.safety
    assert _claimed(f) == [
        "cmd w/position", "cmd w/velocity", "cmd w/kp_scale_value", "cmd w/kd_scale_value",
        "cmd j/position", "cmd j/velocity", "cmd j/effort", "cmd j/kp_scale_value",
        "cmd j/kd_scale_value",
        "w/position", "w/velocity", "w/effort", "w/temperature", "w/q_current",
        "w/package_loss",
        "j/position", "j/velocity", "j/effort", "j/temperature", "j/q_current",
        "j/package_loss",
        "j_second_encoder/position", "j_second_encoder/velocity",
        "d/voltage", "d/current", "d/temperature", "Pi3Hat/validity_loss",
        "Pi3Hat/cycle_duration"]


def test_without_performance_no_packet_loss_nor_system_states() -> None:
    f = dataclasses.replace(features(robot("omnicar")), performance=False)
    claimed = _claimed(f)
    assert not [c for c in claimed if "package_loss" in c or c.startswith("Pi3Hat/")]
    assert len(claimed) == 28 - 2 - 2


def test_distributor_voltage_stays_for_the_safety_supervisor_alone() -> None:
    f = dataclasses.replace(features(robot("omnicar")), distributor_states=False)
    assert [c for c in _claimed(f) if c.startswith("d/")] == ["d/voltage"]
    g = dataclasses.replace(f, safety=False)
    assert [c for c in _claimed(g) if c.startswith("d/")] == []


def test_the_sim_set_claims_what_it_has() -> None:
    f = features(robot("skidsteer"))
    assert _claimed(f, "sim") == ["cmd w/velocity", "cmd j/effort", "w/position",
                                  "w/velocity", "w/effort", "j/position", "j/velocity",
                                  "j/effort"]


@pytest.mark.parametrize("name", EXAMPLES)
def test_every_state_a_published_topic_carries_is_claimed(name: str) -> None:
    """The message fill reads core::State members: each one an enabled topic carries and the
    set can measure is a member, i.e. claimed."""
    r = robot(name)
    v = view(name)
    members = {f.member for g in v.hardware.state_groups for f in g.fields}
    measurable = {m for kind in hw.STATE_KINDS
                  for m in (f.member for f in hw.INTERFACE_SETS[r.hardware.interfaces]
                            .states(kind))}
    for e in endpoints.enabled(features(r)):
        if e.direction == "publisher":
            for field in e.carries:
                if field in measurable and (
                        not field.startswith("second_encoder")
                        or any(m.second_encoder for m in r.motors)):
                    assert field in members, (name, e.key, field)


@pytest.mark.parametrize("name", EXAMPLES)
def test_the_readme_table_lists_each_claim_once(name: str) -> None:
    v = view(name)
    claimed, unclaimed = v.claimed_uses, v.unclaimed_uses
    assert sum(len(u.components) for u in claimed) == len(v.command_interfaces) + len(
        v.state_interfaces)
    assert all(u.users for u in claimed) and not any(u.users for u in unclaimed)
    wheels = sum(m.role == "wheel" for m in robot(name).motors)
    effort = [u for u in unclaimed if u.interface == "<wheel>/effort"]
    if robot(name).hardware.interfaces == "pi3hat" and wheels:
        assert [len(u.components) for u in effort] == [wheels]
    else:
        assert effort == []


def test_claims_and_rows_kept_for_the_next_robot_are_those_it_would_get(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """A variant with the same set, motors, distributors and features takes the kept claims
    and README rows (equal to what is computed without the memory); a changed one of them
    gets its own."""
    monkeypatch.setattr(iu, "_CLAIMS", Recent(iu.KEPT))
    monkeypatch.setattr(iu, "_TABLES", Recent(iu.KEPT))
    r = robot("omnicar")
    iset = hw.INTERFACE_SETS[r.hardware.interfaces]
    direct = hw.claims(iset, iu.motor_rows(r), r.distributors, iu.keep(features(r)))
    first, rows = iu.claims(r), iu.table(r)
    assert first == direct and len(iu._CLAIMS) == len(iu._TABLES) == 1
    variant = dataclasses.replace(r, name="omnicar_v1")  # shares all that claims read
    assert iu.claims(variant) is first and iu.table(variant) is rows
    quiet = dataclasses.replace(r, publish=dataclasses.replace(r.publish, performance=False))
    assert iu.claims(quiet) == hw.claims(iset, iu.motor_rows(r), r.distributors,
                                         iu.keep(features(quiet))) != first
    assert iu.table(quiet) != rows
    fewer = dataclasses.replace(r, distributors=r.distributors[:-1])
    assert iu.claims(fewer) == hw.claims(iset, iu.motor_rows(r), r.distributors[:-1],
                                         iu.keep(features(r))) != first
    assert len(iu._CLAIMS) == 3


def test_the_kept_states_and_commands_are_those_of_the_set() -> None:
    f = features(robot("omnicar"))
    quiet = dataclasses.replace(f, performance=False, distributor_states=False)
    for interfaces, iset in hw.INTERFACE_SETS.items():
        for g in (f, quiet, f):  # the third from the memory
            for kind in hw.STATE_KINDS:
                assert iu.states(interfaces, g, kind) == iset.states(kind, iu.keep(g))
            for wheel in (True, False):
                assert iu.commands(interfaces, g, wheel) == iset.commands(wheel, iu.keep(g))
    assert iu.states("pi3hat", quiet, "system") != iu.states("pi3hat", f, "system")
