"""The pre-commit hook `mulinex-gen-check`, run by the real pre-commit in a scratch repo."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
PRE_COMMIT = Path(sys.executable).with_name("pre-commit")


def _git(cwd: Path, *args: str) -> None:
    subprocess.run(["git", *args], cwd=cwd, check=True, capture_output=True)


def _snapshot(dest: Path) -> str:
    """This working tree (tracked and untracked files) as a one-commit repository, so that
    pre-commit installs the hook from exactly what is being tested, once per test."""
    listed = subprocess.run(["git", "ls-files", "-z", "--cached", "--others",
                             "--exclude-standard"], cwd=REPO, check=True, capture_output=True)
    for rel in filter(None, listed.stdout.decode().split("\0")):
        source = REPO / rel
        if source.is_file() and not source.is_symlink():
            (dest / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, dest / rel)
        elif source.is_symlink():
            (dest / rel).parent.mkdir(parents=True, exist_ok=True)
            os.symlink(os.readlink(source), dest / rel)
    _git(dest, "init", "-q")
    _commit(dest)
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=dest, check=True,
                          capture_output=True, text=True)
    return head.stdout.strip()


def _commit(cwd: Path) -> None:
    _git(cwd, "add", "-A")
    _git(cwd, "-c", "user.name=t", "-c", "user.email=t@example.com", "commit", "-qm", "snapshot")


def _hook(cwd: Path, *files: str) -> subprocess.CompletedProcess[str]:
    # The hook's environment (a venv with this repository installed) under the test's own
    # folder: the snapshot is a new revision every run, so a shared cache would only grow.
    env = {**os.environ, "PRE_COMMIT_HOME": str(cwd.parent / "pre-commit-home"),
           "NO_COLOR": "1"}
    return subprocess.run([str(PRE_COMMIT), "run", "mulinex-gen-check", "--files", *files],
                          cwd=cwd, env=env, capture_output=True, text=True, timeout=900,
                          check=False)


@pytest.mark.skipif(not PRE_COMMIT.exists(), reason="pre-commit is a dev dependency")
def test_hook_fails_on_drift_and_passes_after_generate(tmp_path: Path) -> None:
    source = tmp_path / "mulinex-gen"
    rev = _snapshot(source)
    work = tmp_path / "robots_repo"
    shutil.copytree(REPO / "robots", work / "robots")
    shutil.copytree(REPO / "generated", work / "generated")
    (work / ".pre-commit-config.yaml").write_text(
        f"repos:\n  - repo: {source}\n    rev: {rev}\n    hooks:\n"
        "      - id: mulinex-gen-check\n")
    _git(work, "init", "-q")
    _commit(work)

    clean = _hook(work, "robots/omnicar/robot.yaml")
    assert clean.returncode == 0, clean.stdout + clean.stderr
    assert "Passed" in clean.stdout

    description = work / "robots/omnicar/robot.yaml"
    description.write_text(description.read_text().replace("x: 1.0, y: 0.8", "x: 1.25, y: 0.8"))
    drift = _hook(work, "robots/omnicar/robot.yaml")
    assert drift.returncode == 1, drift.stdout + drift.stderr
    assert "Failed" in drift.stdout
    assert "+  double twist_limit_x = 1.25;   // [m/s]" in drift.stdout  # the diff is shown
    assert "run `mulinex-gen generate" in drift.stdout

    # Only the robots whose files changed are checked: skidsteer is untouched and up to date.
    other = _hook(work, "robots/skidsteer/robot.yaml")
    assert other.returncode == 0, other.stdout + other.stderr

    subprocess.run([sys.executable, "-m", "generator", "generate"], cwd=work, check=True,
                   capture_output=True)
    fixed = _hook(work, "robots/omnicar/robot.yaml", "generated/omnicar/.mulinex-gen-manifest.json")
    assert fixed.returncode == 0, fixed.stdout + fixed.stderr
