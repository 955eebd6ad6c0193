"""A made-up sweep and its summary, for the report's tests: 3 strategies x 7 conditions x 3 seeds
of complete synthetic runs, aggregated by the aggregation's command line.

The sweep and its summary are session fixtures (a plugin of ``tests/conftest.py``): they cost
seconds to make and every report module reads them, so they are made once in a worker, and the
tests that take them share one worker (``conftest.worker_group``).
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

from hexapod_ga.config import choices
from hexapod_ga.report.summaries import aggregate
from support import fabricate
from support.workflow import SWEEP_STRATEGIES

SEEDS = (0, 1, 2)
BUDGET = 600  # decentralized, centralized and coev end at 600; coev with a leg disabled at 500
WINDOW = 5.0
SCALE = "demo"
ENGINE = "pybullet"
FITNESS = "paper"
FEW_CONDITIONS = ("none", "2")


def run_dir(
    root: Path, strategy: str, ablate: str, seed: int, engine: str = ENGINE, fitness: str = FITNESS
) -> Path:
    return root / "runs" / engine / fitness / SCALE / strategy / f"ablate-{ablate}" / f"seed-{seed}"


def fabricate_sweep(
    root: Path,
    engine: str = ENGINE,
    conditions: tuple[str, ...] = choices.conditions(6),
    fitness: str = FITNESS,
) -> list[Path]:
    return [
        fabricate.fabricate_run(
            run_dir(root, strategy, ablate, seed, engine, fitness),
            strategy,
            ablate,
            seed,
            scale=SCALE,
            budget=BUDGET,
            window=WINDOW,
            engine=engine,
            fitness=fitness,
        )
        for strategy in SWEEP_STRATEGIES
        for ablate in conditions
        for seed in SEEDS
    ]


def write_summary(
    runs: list[Path], out: Path, engine: str = ENGINE, fitness: str = FITNESS
) -> dict[str, Path]:
    """The summary of one setting's runs, written by the aggregation's command line."""
    out.mkdir(parents=True, exist_ok=True)
    paths = {
        name: out / f"{name}.{ext}"
        for name, ext in (("curves", "parquet"), ("finals", "parquet"), ("meta", "json"))
    }
    aggregate.main(
        [
            "--engine",
            engine,
            "--fitness",
            fitness,
            "--scale",
            SCALE,
            "--curves",
            str(paths["curves"]),
            "--finals",
            str(paths["finals"]),
            "--meta",
            str(paths["meta"]),
            *map(str, runs),
        ]
    )
    return paths


def read_summary(files: dict[str, Path]) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    return (
        pd.read_parquet(files["curves"]),
        pd.read_parquet(files["finals"]),
        json.loads(files["meta"].read_text()),
    )


def summary_args(out: Path, *summaries: dict[str, Path]) -> list[str]:
    """The command line the report steps share: the summary files of each setting (one
    ``--curves``, ``--finals``, ``--meta`` list each) and an output."""
    return [
        *("--curves", *(str(files["curves"]) for files in summaries)),
        *("--finals", *(str(files["finals"]) for files in summaries)),
        *("--meta", *(str(files["meta"]) for files in summaries)),
        *("--out", str(out)),
    ]


@pytest.fixture(scope="session")
def sweep(tmp_path_factory) -> list[Path]:
    """63 complete synthetic runs: 3 strategies x 7 conditions x 3 seeds."""
    return fabricate_sweep(tmp_path_factory.mktemp("sweep"))


@pytest.fixture(scope="session")
def summary_files(sweep, tmp_path_factory) -> dict[str, Path]:
    """The summary written by the aggregation's command line."""
    return write_summary(sweep, tmp_path_factory.mktemp("summary"))


@pytest.fixture(scope="session")
def summary(summary_files):
    return read_summary(summary_files)
