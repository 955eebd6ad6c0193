"""The suite is laid out like the package (docs/development.md): every test module in a folder
of ``tests/`` named after a stage of ``src/hexapod_ga/`` (or ``workflow``, ``studies``,
``project``), its basename unique across ``tests/``, none over the house's module limit, and
none importing ``conftest`` or another test module (shared helpers live in ``tests/support/``)."""

from __future__ import annotations

import ast
from pathlib import Path

from support.sizes import MODULE_LIMIT

from hexapod_ga.config import robot

TESTS = Path(__file__).resolve().parents[1]
MODULES = sorted(TESTS.rglob("test_*.py"))
# the package's stages; the Snakemake workflow (workflow/), the committed studies
# (docs/results/) and what spans the project (the docs, the package, the import contract, ...)
FOLDERS = {
    *(p.parent.name for p in (robot.REPO_ROOT / "src" / "hexapod_ga").glob("*/__init__.py")),
    "workflow",
    "studies",
    "project",
}


def test_every_test_module_is_in_a_folder_of_a_stage():
    assert len(MODULES) > 40
    misplaced = [
        str(p.relative_to(TESTS))
        for p in MODULES
        if len(p.relative_to(TESTS).parts) != 2 or p.parent.name not in FOLDERS
    ]
    assert misplaced == [], f"not in tests/<{'|'.join(sorted(FOLDERS))}>/"


def test_test_module_basenames_are_unique():
    seen: dict[str, list[str]] = {}
    for p in MODULES:
        seen.setdefault(p.name, []).append(str(p.relative_to(TESTS)))
    assert [paths for paths in seen.values() if len(paths) > 1] == []


def test_no_test_module_is_over_the_module_limit():
    lines = {str(p.relative_to(TESTS)): len(p.read_text().splitlines()) for p in MODULES}
    assert {name: n for name, n in lines.items() if n > MODULE_LIMIT} == {}


def imported_modules(path: Path) -> set[str]:
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            found.add(node.module)
    return found


def test_no_test_module_imports_conftest_or_another_test_module():
    offending = {
        str(p.relative_to(TESTS)): sorted(
            name
            for name in imported_modules(p)
            if name.split(".")[-1] == "conftest" or name.split(".")[-1].startswith("test_")
        )
        for p in MODULES
    }
    assert {name: found for name, found in offending.items() if found} == {}
