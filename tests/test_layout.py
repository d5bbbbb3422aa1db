"""The layout of generator/ shows the architecture: a few folders, one per stage or concept,
each opening with a docstring that says what it holds and what it may use, and imports between
folders that run one way (what each docstring allows, in the order of LAYERS)."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

GENERATOR = Path(__file__).resolve().parent.parent / "generator"
# Bottom to top: a folder may import only folders before it (pipeline.py runs the stages).
LAYERS = ("base", "source", "model", "validate", "kinematics", "render", "integrate", "pipeline",
          "cli")
FOLDERS = tuple(p.name for p in sorted(GENERATOR.iterdir())
                if p.is_dir() and (p / "__init__.py").is_file())


def _imported_parts(folder: str) -> set[str]:
    """The top-level parts of generator (folders, pipeline) that `folder`'s modules import."""
    root = GENERATOR / folder
    files = sorted(root.rglob("*.py")) if root.is_dir() else [GENERATOR / f"{folder}.py"]
    found: set[str] = set()
    for file in files:
        for node in ast.walk(ast.parse(file.read_text(encoding="utf-8"))):
            names = [node.module] if isinstance(node, ast.ImportFrom) and node.module else \
                [a.name for a in node.names] if isinstance(node, ast.Import) else []
            for name in names:
                parts = name.split(".")
                if parts[0] == "generator" and len(parts) > 1 and parts[1] != folder:
                    found.add(parts[1])
    return found


def _allowed(folder: str) -> set[str]:
    """The folders the package docstring's `May use:` line names."""
    doc = ast.get_docstring(ast.parse((GENERATOR / folder / "__init__.py").read_text(
        encoding="utf-8"))) or ""
    line = next((ln for ln in doc.splitlines() if ln.startswith("May use:")), "")
    if "every other part of generator" in line:
        return set(LAYERS) - {folder}
    return set(re.findall(r"generator\.([a-z_]+)", line))


def test_the_top_of_generator_is_a_few_folders() -> None:
    entries = sorted(p.name for p in GENERATOR.iterdir() if p.name != "__pycache__")
    assert entries == sorted(["__init__.py", "__main__.py", *FOLDERS, "pipeline.py"])
    assert len(entries) <= 12
    assert set(FOLDERS) == set(LAYERS) - {"pipeline"}


@pytest.mark.parametrize("folder", FOLDERS)
def test_each_folder_says_what_it_holds_and_may_use(folder: str) -> None:
    doc = ast.get_docstring(ast.parse((GENERATOR / folder / "__init__.py").read_text(
        encoding="utf-8")))
    assert doc and "May use:" in doc, folder
    modules = {p.stem for p in (GENERATOR / folder).glob("*.py")} - {"__init__"}
    for module in modules:  # each module is named in its folder's docstring
        assert re.search(rf"\b{module}\b", doc), (folder, module)


@pytest.mark.parametrize("folder", [*FOLDERS, "pipeline"])
def test_imports_between_folders_run_one_way(folder: str) -> None:
    below = set(LAYERS[:LAYERS.index(folder)])
    used = _imported_parts(folder)
    assert used <= below, f"{folder} imports {sorted(used - below)}, which are not below it"
    if folder != "pipeline":
        assert used <= _allowed(folder), \
            f"{folder} imports {sorted(used - _allowed(folder))} beyond its docstring's May use"
