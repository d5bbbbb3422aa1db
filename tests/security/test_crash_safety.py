"""Crash safety: `generate` killed with SIGKILL at any point leaves every file either in its
old or in its new version, never partial, and the next run recovers.

Two versions of omnicar alternate: A (the example) and B (drive none: no wheel kinematics and
no docs/wheel_layout.svg, another description text). They live in robots_a/ and robots_b/,
so the provenance line of every file differs too: each run rewrites every controller file,
and A after B adds a file (the manifest then first lists it: output.write's interim
manifest). Both versions are rendered in memory with generator.render.assemble to know every
file's two legal contents.

Kill points are seeded: some uniform over a whole run, most a random 0-60 ms after the
first temporary file appears (the write phase is short next to start-up and rendering).

Temporary files `.<name>.<8 chars>.tmp` can survive a SIGKILL; the next generate removes
those of the files it writes (output._remove_stale_temporaries). clang-format's scratch
directory can survive in $TMPDIR too: the runs get a private TMPDIR.
"""

from __future__ import annotations

import hashlib
import json
import os
import random
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from secutil import ROOT, copy_robot

from generator.pipeline import describe
from generator.render.assemble import outputs
from generator.render.output import MANIFEST

KILLS = 22
SEED = 20240612
TEMP = re.compile(r"\.(?P<name>.+)\.[a-z0-9_]{8}\.tmp")


def _variant_b(text: str) -> str:
    text = text.replace("drive: mecanum", "drive: none")
    for line in ("  radius: 0.05\n", "  driveshaft: {x: 0.235, y: 0.188}\n",
                 "  mecanum_angle: 135.0\n",
                 "  twist_filter: {enabled: true, cutoff_frequency: 1.2}  # as docker_nuc_mulinex's"
                 " omnicar_sim\n"):
        assert line in text
        text = text.replace(line, "")
    text = text.replace("twist_limits: {x: 1.0, y: 0.8, z: 1.5}", "twist_limits: {x: 0.3}")
    return text.replace("description: Mulinex mecanum car",
                        "description: Mulinex car on a test stand, wheels driven directly")


def _expected(robot_yaml: Path) -> dict[str, bytes]:
    """Every file `generate` writes for this description: path below --out -> bytes."""
    result = describe(robot_yaml)
    assert result.ok and result.robot is not None and result.kinematics is not None
    files: dict[str, bytes] = {}
    for s in outputs([(result.robot, result.kinematics)]):
        files.update({f"{s.folder}/{rel}": data for rel, data in s.with_manifest().items()})
    return files


def _tree(out: Path) -> dict[str, bytes]:
    return {p.relative_to(out).as_posix(): p.read_bytes()
            for p in sorted(out.rglob("*")) if p.is_file()}


def _problems(out: Path, a: dict[str, bytes], b: dict[str, bytes]) -> list[str]:
    """Every file is A's or B's version of itself (manifests: every entry is A's or B's
    hash of that path), or a temporary file of one of them."""
    found = []
    for rel, data in _tree(out).items():
        name = rel.rsplit("/", 1)[-1]
        temp = TEMP.fullmatch(name)
        if temp:
            parent = rel[: -len(name)]
            if f"{parent}{temp['name']}" not in a.keys() | b.keys():
                found.append(f"stray temporary file {rel}")
            continue
        if name == MANIFEST:
            try:
                entries = json.loads(data)["files"]
            except (ValueError, KeyError) as exc:
                found.append(f"{rel}: not a manifest ({exc})")
                continue
            folder = rel[: -len(name)]
            for path, digest in entries.items():
                legal = {hashlib.sha256(v[folder + path]).hexdigest()
                         for v in (a, b) if folder + path in v}
                if digest not in legal:
                    found.append(f"{rel}: entry {path} has neither hash")
            continue
        if data not in (a.get(rel), b.get(rel)):
            found.append(f"{rel}: partial or foreign content ({len(data)} bytes)")
    return found


@pytest.fixture(scope="module")
def versions(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path, Path]:
    base = tmp_path_factory.mktemp("crash")
    a = copy_robot("omnicar", base / "robots_a") / "robot.yaml"
    b = copy_robot("omnicar", base / "robots_b") / "robot.yaml"
    b.write_text(_variant_b(b.read_text(encoding="utf-8")), encoding="utf-8")
    scratch = base / "tmp"
    scratch.mkdir()
    return a, b, scratch


def _start(robot_yaml: Path, out: Path, scratch: Path) -> subprocess.Popen[bytes]:
    return subprocess.Popen(
        [sys.executable, "-m", "generator", "generate", "--quiet", "--out", str(out),
         str(robot_yaml)], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        env={**os.environ, "TMPDIR": str(scratch)})


def _temp_files(out: Path) -> bool:
    try:
        return any(TEMP.fullmatch(p.name) for p in out.rglob(".*.tmp"))
    except OSError:  # a directory vanished while walking
        return False


def test_sigkill_leaves_old_or_new_files_and_the_next_run_recovers(
        versions: tuple[Path, Path, Path], tmp_path: Path) -> None:
    yaml_a, yaml_b, scratch = versions
    expected_a, expected_b = _expected(yaml_a), _expected(yaml_b)
    changed = {k for k in expected_a if expected_a.get(k) != expected_b.get(k)}
    assert len(changed) >= 15, sorted(changed)  # every run rewrites all controller files
    out = tmp_path / "out"
    rng = random.Random(SEED)

    started = time.perf_counter()
    full = _start(yaml_a, out, scratch)
    assert full.wait(timeout=60) == 0, full.stderr.read() if full.stderr else ""
    duration = time.perf_counter() - started
    assert _tree(out) == expected_a

    kills = finished = runs = temps = mixed = 0
    log: list[str] = []
    while kills < KILLS:
        runs += 1
        assert runs < 4 * KILLS, log
        target, expected = (yaml_b, expected_b) if runs % 2 else (yaml_a, expected_a)
        proc = _start(target, out, scratch)
        t0 = time.perf_counter()
        if rng.random() < 0.25:  # anywhere in the run
            delay = rng.uniform(0.0, duration)
            time.sleep(delay)
            how = f"at {delay:.3f} s"
        else:  # in the write phase
            # the write phase lasts from a few ms (fast disks) to tens of ms: half the kills
            # land the moment the first temporary file appears, the rest a little later
            extra = rng.choice((0.0, 0.0, rng.uniform(0.0, 0.003), rng.uniform(0.0, 0.015)))
            while proc.poll() is None and not _temp_files(out) \
                    and time.perf_counter() - t0 < 10 * duration:
                time.sleep(0.0005)
            time.sleep(extra)
            how = f"{extra * 1000:.0f} ms into the writes"
        if proc.poll() is None:
            proc.send_signal(signal.SIGKILL)
            # 0: the run ended between poll() and the signal (a busy machine): it finished first
            assert proc.wait(timeout=30) in (0, -signal.SIGKILL), proc.returncode
        if proc.returncode == -signal.SIGKILL:
            kills += 1
            log.append(f"run {runs}: killed {how}")
            problems = _problems(out, expected_a, expected_b)
            assert not problems, (log[-1], problems)
            tree = _tree(out)
            temps += any(TEMP.fullmatch(rel.rsplit("/", 1)[-1]) for rel in tree)
            versions_seen = {"A" if tree[rel] == expected_a.get(rel) else "B"
                             for rel in changed & tree.keys() if not rel.endswith(MANIFEST)}
            mixed += versions_seen == {"A", "B"}
        else:  # it finished first: a complete run from whatever state the last kill left
            assert proc.returncode == 0, proc.stderr.read() if proc.stderr else ""
            finished += 1
            log.append(f"run {runs}: finished before the kill ({how})")
            tree = _tree(out)
            assert tree == expected, (log[-1], sorted(set(tree) ^ set(expected)))
        for stream in (proc.stdout, proc.stderr):
            if stream:
                stream.close()

    # recovery: a complete run, then `check` agrees that everything is up to date
    for target, expected in ((yaml_b, expected_b), (yaml_a, expected_a)):
        done = subprocess.run([sys.executable, "-m", "generator", "generate", "--quiet",
                               "--out", str(out), str(target)], cwd=ROOT, capture_output=True,
                              env={**os.environ, "TMPDIR": str(scratch)}, check=False)
        assert (done.returncode, done.stderr) == (0, b"")
        assert _tree(out) == expected  # also: no temporary file left anywhere
        check = subprocess.run([sys.executable, "-m", "generator", "check", "--out", str(out),
                                str(target)], cwd=ROOT, capture_output=True, check=False)
        assert check.returncode == 0, check.stdout.decode()[-2000:]
    assert mixed + temps >= KILLS // 4, log  # the kills do land in the write phase
    print(f"\ncrash: {kills} kills ({mixed} left old and new files mixed, {temps} left "
          f"temporary files), {finished} runs finished first, {runs} runs in "
          f"{time.perf_counter() - started:.1f} s (a full run takes {duration:.2f} s)")
