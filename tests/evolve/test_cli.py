"""``python -m hexapod_ga``: what a run leaves behind, determinism, resume, and bad input."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import pandas as pd
import pytest
from support.commands import evolve

from hexapod_ga.config import robot
from hexapod_ga.config.choices import group_options
from hexapod_ga.runfolder import layout
from hexapod_ga.runfolder.journal import journal_dtype

pytestmark = [pytest.mark.slow, pytest.mark.sim]
EXPECTED_COLUMNS = [
    "evaluation",
    "generation",
    "effective_generation",
    "fitness",
    "scored_leg",
    *robot.mantis().genome_column_names(),
    "strategy",
    "ablate",
    "seed",
    "ended",
    "end_step",
    "reused",
]


# The smoke scale with a window of 2 control steps, not 10: about half a smoke run's CPU, for
# the tests that count evaluations and compare bytes, not what the gaits score
SHORT_SMOKE = ("scale=smoke", "sim.window=0.064")


@pytest.mark.parametrize(
    ("strategy", "ablate", "per_generation"),
    [
        ("coev", "2", 250),
        ("coev", "none", 300),
        ("decentralized", "2", 50),
        ("centralized", "none", 50),
    ],
)
def test_smoke_run_spends_exactly_the_budget_in_whole_generations(
    tmp_path, strategy, ablate, per_generation
):
    out = evolve(f"strategy={strategy}", f"ablate={ablate}", *SHORT_SMOKE, cwd=tmp_path)
    first = out.stdout.splitlines()[0]
    assert first.startswith(f"hexapod_ga: strategy={strategy} ablate={ablate}")
    words = (
        "seed=0",
        "budget=1500",
        "engine=pybullet",
        "fitness=paper",
        "window=0.064 s",
        "workers=1",
        "out=data/runs/pybullet/paper/smoke/",  # engine, fitness (the default), scale
    )
    for word in words:
        assert word in first
    run_dir = tmp_path / "data/runs/pybullet/paper/smoke" / strategy / f"ablate-{ablate}" / "seed-0"
    assert f"outputs in {run_dir.relative_to(tmp_path)}" in out.stdout
    evaluations = pd.read_parquet(run_dir / layout.EVALUATIONS)
    assert list(evaluations.columns) == EXPECTED_COLUMNS
    assert len(evaluations) == 1500
    assert evaluations["evaluation"].tolist() == list(range(1500))
    assert set(evaluations.groupby("generation").size()) == {per_generation}
    assert (evaluations["effective_generation"] == evaluations["evaluation"] // 50).all()
    if strategy == "coev":
        assert set(evaluations["scored_leg"]) == (
            set(range(6)) - ({int(ablate)} if ablate != "none" else set())
        )
    else:
        assert set(evaluations["scored_leg"]) == {-1}
    generations = pd.read_parquet(run_dir / layout.GENERATIONS)
    assert len(generations) == 30
    assert generations["evaluations"].tolist() == list(range(50, 1501, 50))
    by_eg = evaluations.groupby("effective_generation")["fitness"]
    pd.testing.assert_series_equal(
        generations["fitness_max"], by_eg.max().reset_index(drop=True), check_names=False
    )
    assert generations["best_so_far"].is_monotonic_increasing
    best = json.loads((run_dir / layout.BEST).read_text())
    assert best["fitness"] == evaluations["fitness"].max()
    manifest = json.loads((run_dir / layout.MANIFEST).read_text())
    assert manifest["status"] == "complete"
    assert manifest["config"]["strategy"]["name"] == strategy
    assert manifest["git"]["commit"] and "pybullet" in manifest["packages"]
    assert manifest["blas"]["loaded"]  # the BLAS kernel that decided CMA-ES's bits
    assert (run_dir / ".hydra" / "config.yaml").exists()
    assert not (run_dir / layout.CHECKPOINT).exists()
    # run again: it is complete, so nothing happens
    again = evolve(f"strategy={strategy}", f"ablate={ablate}", *SHORT_SMOKE, cwd=tmp_path)
    assert "run already complete" in again.stdout + again.stderr
    assert json.loads((run_dir / layout.MANIFEST).read_text())["finished"] == manifest["finished"]


def test_a_multirun_puts_each_runs_hydra_record_and_log_in_its_run_folder(tmp_path):
    overrides = ["scale=smoke", "budget=50", "seed=0,1", "out=sweep/seed-${seed}", "progress=false"]
    command = [sys.executable, "-m", "hexapod_ga", "-m", *overrides]  # Hydra: flags first
    out = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    for seed in (0, 1):
        run_dir = tmp_path / "sweep" / f"seed-{seed}"
        assert (run_dir / layout.BEST).is_file()
        assert (run_dir / "evolve.log").is_file()
        overrides = (run_dir / ".hydra" / "overrides.yaml").read_text()
        assert f"seed={seed}" in overrides
    # Hydra's record of the whole sweep, and nothing else, goes to multirun/
    (record,) = (tmp_path / "multirun").rglob("*.*")
    assert record.name == "multirun.yaml"


def small(*extra: str) -> list[str]:
    return ["scale=smoke", "budget=300", *extra]


def parquet_bytes(path) -> bytes:
    return (path / layout.EVALUATIONS).read_bytes()


def test_same_seed_same_outputs_any_workers_other_seed_differs(tmp_path):
    runs = {
        "a": small("strategy=coev", "seed=4", "workers=1", "out=a"),
        "b": small("strategy=coev", "seed=4", "workers=1", "out=b"),
        "c": small("strategy=coev", "seed=4", "workers=2", "out=c"),
        "d": small("strategy=coev", "seed=5", "workers=1", "out=d"),
    }
    for args in runs.values():
        evolve(*args, cwd=tmp_path)
    a, b, c, d = (parquet_bytes(tmp_path / name) for name in "abcd")
    assert a == b
    assert a == c
    assert a != d
    fa, fd = (pd.read_parquet(tmp_path / n / layout.EVALUATIONS)["fitness"] for n in "ad")
    assert not fa.equals(fd)


# CMA-ES's kill and resume: tests/evolve/test_cmaes.py
@pytest.mark.parametrize("strategy", ["decentralized", "coev", "centralized"])
def test_a_killed_run_resumes_to_the_same_outputs(tmp_path, strategy):
    args = [f"strategy={strategy}", *SHORT_SMOKE, "seed=11"]
    evolve(*args, "out=whole", cwd=tmp_path)
    cmd = [sys.executable, "-m", "hexapod_ga", "progress=false", *args, "out=killed"]
    proc = subprocess.Popen(cmd, cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    journal = tmp_path / "killed" / layout.JOURNAL
    deadline = time.monotonic() + 120
    # wait until about a third of the budget is on record, then kill without warning
    while time.monotonic() < deadline:
        if journal.exists() and journal.stat().st_size >= 500 * journal_dtype().itemsize:
            break
        time.sleep(0.05)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert (tmp_path / "killed" / layout.CHECKPOINT).exists()
    assert not (tmp_path / "killed" / layout.EVALUATIONS).exists()
    resumed = evolve(*args, "out=killed", cwd=tmp_path)
    assert "resuming from checkpoint" in resumed.stdout + resumed.stderr
    assert parquet_bytes(tmp_path / "killed") == parquet_bytes(tmp_path / "whole")
    manifest = json.loads((tmp_path / "killed" / layout.MANIFEST).read_text())
    assert manifest["status"] == "complete" and len(manifest["resumed"]) == 1
    # the run's clocks go on from its checkpoint's: the seconds before the kill count, and each
    # simulation kept is counted once
    killed, whole = (
        pd.read_parquet(tmp_path / name / layout.GENERATIONS) for name in ("killed", "whole")
    )
    for clock in layout.CLOCK_COLUMNS:
        assert killed[clock].is_monotonic_increasing and killed[clock].iloc[0] > 0
    assert manifest["simulation_cpu_seconds"] == round(killed["cpu_time"].iloc[-1], 3)
    assert 0.5 < killed["cpu_time"].iloc[-1] / whole["cpu_time"].iloc[-1] < 2.0


@pytest.mark.parametrize(
    ("override", "expected"),
    [
        (
            "strategy=genetic",
            # the strategies Hydra knows: conf/strategy/*.yaml
            f"strategy=genetic is not allowed: one of {', '.join(group_options('strategy'))}",
        ),
        ("scale=huge", f"scale=huge is not allowed: one of {', '.join(group_options('scale'))}"),
        ("ablate=6", "ablate=6 is not allowed: none or a leg index 0-5"),
        ("fitness=running", "fitness=running is not allowed: one of paper, walking"),
        (
            "fitness.fall.tilt_limit_deg=0",
            "fitness.fall.tilt_limit_deg=0.0 is not allowed: an angle in (0, 90] degrees",
        ),
        (
            "fitness.fall.tilt_limit_deg=91",
            "fitness.fall.tilt_limit_deg=91.0 is not allowed: an angle in (0, 90] degrees",
        ),
        (
            "fitness.fall.max_flight_time=-1",
            "fitness.fall.max_flight_time=-1.0 is not allowed: null (no limit) or > 0 seconds",
        ),
        ("seed=-1", "seed=-1 is not allowed: an integer >= 0"),
        ("workers=0", "workers=0 is not allowed: an integer >= 1"),
        ("budget=0", "budget=0 is not allowed: a positive number of evaluations"),
        ("budget=-50", "budget=-50 is not allowed: a positive number of evaluations"),
        ("budget=20", "budget=20 is not allowed: at least one decentralized generation (50"),
        ("seed=abc", "seed=abc is not allowed:"),
        ("ablate_mode=broken", "ablate_mode=broken is not allowed:"),
        ("strategy.pairing=best", "strategy.pairing=best is not allowed:"),
        ("sim.physics_step=0.005", "sim.physics_step=0.005 is not allowed:"),
        ("out=/proc/hexapod", "out=/proc/hexapod is not allowed: a folder that can be created"),
    ],
)
def test_bad_input_gets_one_clear_line_and_exit_code_2(tmp_path, override, expected):
    out = evolve("scale=smoke", override, cwd=tmp_path, check=False)
    assert out.returncode == 2, out.stderr
    lines = [line for line in out.stderr.splitlines() if "pybullet build time" not in line]
    assert len(lines) == 1, out.stderr
    assert lines[0].startswith("hexapod_ga: error: ")
    assert expected in lines[0]
    assert "Traceback" not in out.stderr
    assert not (tmp_path / "data").exists()
