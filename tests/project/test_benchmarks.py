"""The benchmark scripts run as the README shows them: ``python benchmarks/NAME.py``.

Only ``--help`` is run here (the benchmarks themselves take minutes and print figures; they are not
timed tests): it proves that the script starts, its imports resolve from any working directory,
and it says what it measures.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pandas as pd
import pytest
from support.commands import evolve

from hexapod_ga.config import robot

BENCHMARKS = robot.REPO_ROOT / "benchmarks"
# common.py holds what the scripts share; it is imported by them, not run
SCRIPTS = sorted(p for p in BENCHMARKS.glob("*.py") if p.name != "common.py")


def test_there_are_benchmark_scripts():
    assert {p.name for p in SCRIPTS} >= {"throughput.py", "parallel.py", "physics_study.py"}


def help_of(script, cwd) -> subprocess.CompletedProcess:
    path = script.relative_to(robot.REPO_ROOT) if cwd == robot.REPO_ROOT else script
    return subprocess.run(
        [sys.executable, str(path), "--help"],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=120,
    )


@pytest.mark.parametrize("script", SCRIPTS, ids=[p.stem for p in SCRIPTS])
def test_benchmark_script_answers_help_from_the_repo_root(script):
    out = help_of(script, robot.REPO_ROOT)
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith(f"usage: {script.name} [-h]")
    # the description: the script docstring's first line, saying what it measures
    first_line = script.read_text().split('"""')[1].splitlines()[0]
    assert first_line in out.stdout
    assert "Prints" in out.stdout or "prints" in out.stdout


def test_a_benchmark_script_runs_from_another_directory(tmp_path):
    # `from common import ...` must not depend on the working directory
    out = help_of(BENCHMARKS / "throughput.py", tmp_path)
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("usage: throughput.py [-h]")


@pytest.mark.sim  # two short runs, then the script on their folder
def test_the_sweep_cost_sums_each_strategys_runs_from_their_own_clocks(tmp_path):
    for strategy in ("decentralized", "coev"):
        for seed in (0, 1):
            evolve(f"strategy={strategy}", f"seed={seed}", "scale=smoke", "sim.window=0.064",
                   cwd=tmp_path)  # fmt: skip
    out = subprocess.run(
        [sys.executable, str(BENCHMARKS / "sweep_cost.py"), str(tmp_path)],
        capture_output=True,
        text=True,
        check=True,
    )
    rows = {
        cells[5]: cells
        for line in out.stdout.splitlines()[2:]
        if (cells := [cell.strip() for cell in line.strip("|").split("|")])
    }
    assert set(rows) == {"decentralized", "coev", ""}  # the whole sweep's row names none
    manifests = [json.loads(p.read_text()) for p in (tmp_path / "data/runs").rglob("manifest.json")]
    cpu = sum(m["simulation_cpu_seconds"] for m in manifests)
    evaluations = sum(m["evaluations"] for m in manifests)
    reused = sum(
        int(pd.read_parquet(p)["reused"].sum())
        for p in (tmp_path / "data/runs").rglob("evaluations.parquet")
    )
    whole = rows[""]
    assert whole[6] == "4" and int(whole[7].replace(",", "")) == evaluations
    assert int(whole[8].replace(",", "")) == evaluations - reused
    assert float(whole[10]) == pytest.approx(cpu / evaluations, abs=0.0006) and cpu > 0
    assert float(whole[11]) == pytest.approx(cpu / (evaluations - reused), abs=0.0006)
    for strategy in ("decentralized", "coev"):
        assert rows[strategy][:5] == ["pybullet", "paper", "smoke", "6", "none"]
        assert rows[strategy][6] == "2"


def test_the_suite_cost_names_when_each_worker_finished_and_how_many_were_busy():
    sys.path.insert(0, str(BENCHMARKS))
    try:
        import suite_cost
    finally:
        sys.path.remove(str(BENCHMARKS))
    # gw0 runs 0-60 s and 60-100 s; gw1 runs 0-50 s: the last 50 s one worker runs alone
    spans = [("a.py::x", "gw0", 50.0, 0.0, 60.0), ("b.py::y", "gw0", 30.0, 60.0, 100.0),
             ("a.py::z", "gw1", 40.0, 0.0, 50.0)]  # fmt: skip
    records = [
        dict(test=test, worker=worker, cpu=cpu, wall=end - start, start=start, end=end)
        for test, worker, cpu, start, end in spans
    ]
    text = suite_cost.tables(records, top=2)
    assert "| gw0 | 2 | 80 | 100 | 100 | b.py::y |" in text
    assert "| gw1 | 1 | 40 | 50 | 50 | a.py::z |" in text
    busy = text.splitlines()[-1].strip("|").split("|")
    assert [cell.strip() for cell in busy] == ["mean", *["2.0"] * 5, *["1.0"] * 5]
