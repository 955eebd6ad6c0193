"""The stages' import contract (pyproject.toml, ``lint-imports``) holds, and catches a breach."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

from hexapod_ga.config import robot

LINT_IMPORTS = Path(sys.executable).with_name("lint-imports")


def lint_imports(project: Path) -> subprocess.CompletedProcess:
    """``lint-imports`` on the package under ``project/src`` with ``project/pyproject.toml``."""
    return subprocess.run(
        [str(LINT_IMPORTS), "--no-cache"],
        cwd=project,
        env={"PYTHONPATH": str(project / "src"), "PATH": str(LINT_IMPORTS.parent)},
        capture_output=True,
        text=True,
        timeout=120,
    )


def copy_project(tmp_path: Path) -> Path:
    shutil.copy(robot.REPO_ROOT / "pyproject.toml", tmp_path)
    shutil.copytree(
        robot.REPO_ROOT / "src" / "hexapod_ga",
        tmp_path / "src" / "hexapod_ga",
        ignore=shutil.ignore_patterns("__pycache__"),
    )
    return tmp_path


def test_the_package_keeps_its_stages_contract(tmp_path):
    out = lint_imports(copy_project(tmp_path))
    assert out.returncode == 0, out.stdout + out.stderr
    assert "2 kept, 0 broken" in out.stdout


def test_a_lower_stage_importing_a_higher_one_breaks_the_contract(tmp_path):
    project = copy_project(tmp_path)
    simulator = project / "src" / "hexapod_ga" / "sim" / "simulator.py"
    simulator.write_text(simulator.read_text() + "\nfrom hexapod_ga.evolve import loop  # noqa\n")
    out = lint_imports(project)
    assert out.returncode != 0
    assert "hexapod_ga.sim is not allowed to import hexapod_ga.evolve" in out.stdout


def test_a_room_of_the_report_importing_a_higher_one_breaks_the_rooms_contract(tmp_path):
    project = copy_project(tmp_path)
    summaries = project / "src" / "hexapod_ga" / "report" / "summaries" / "run_order.py"
    summaries.write_text(
        summaries.read_text() + "\nfrom hexapod_ga.report import findings  # noqa\n"
    )
    out = lint_imports(project)
    assert out.returncode != 0
    assert "hexapod_ga.report.summaries is not allowed to import hexapod_ga.report.findings" in (
        out.stdout
    )


# The report's commands that write tables and summaries draw nothing: started as Snakemake
# starts them, they must not load the plotting libraries (about 1.5 s each) or scipy.stats
# (about 1 s) before they need them.
TABLE_COMMANDS = (
    "hexapod_ga.report.summaries.aggregate",
    "hexapod_ga.report.tables.table",
    "hexapod_ga.report.findings",
    "hexapod_ga.report.tables.gait_summary",
    "hexapod_ga.report.tables.robustness_summary",
    "hexapod_ga.report.pieces",
)
DEFERRED = ("matplotlib", "seaborn", "scipy.stats")


def test_the_table_and_summary_commands_import_no_plotting_or_test_library():
    code = (
        f"import sys\nfor m in {TABLE_COMMANDS!r}: __import__(m)\n"
        f"print(sorted(m for m in {DEFERRED!r} if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"


def test_the_catalog_of_runs_imports_no_pandas():
    """``hexapod-ga runs`` reads thousands of folders' JSON and footers: pandas (about 0.3 s)
    is for the summaries, not for it."""
    code = "import sys, hexapod_ga.tracking.runs_command; print('pandas' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "False"
