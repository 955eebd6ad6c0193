"""The damage study's recoveries looked at (docs/results/damage/, "Seed 0's four recoveries,
looked at"): each replay's recovery.json is of the study's own runs, and every number the page
gives of them is one those replays printed."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest
from support.studies import DECIMAL, section

from hexapod_ga.config import robot
from hexapod_ga.replay import recovery

STUDY = robot.REPO_ROOT / "docs" / "results" / "damage"
PAGE = STUDY / "README.md"
HEADING = "Seed 0's four recoveries, looked at"
RECOVERIES = sorted((STUDY / "recoveries").glob("*-seed-0.json"))
DAMAGED = Path("data/summary/pybullet/walking/window/damage-1-locked-at-600")
# seed 0's piece: its summaries, made at the study's commit
FINALS = STUDY / "pieces" / "seeds-0" / DAMAGED / "finals.parquet"
# the numbers of the section that are not a replay's: the viewer's version, the oscillators' Hz
NOT_MEASURED = {"0.41", "0.5"}


def records() -> dict[str, dict]:
    return {
        path.name.removesuffix("-seed-0.json"): json.loads(path.read_text()) for path in RECOVERIES
    }


def printed(value) -> set[str]:
    """A replay's number as the page may print it."""
    if isinstance(value, dict):
        return set().union(*(printed(v) for v in value.values())) if value else set()
    if isinstance(value, float):
        return {f"{value:.2f}", f"{value:.1f}"}
    return set()


def test_each_recovery_is_a_damaged_run_of_seed_0_with_its_summarys_three_fitnesses():
    assert sorted(records()) == ["centralized", "cmaes", "coev", "decentralized"]
    finals = pd.read_parquet(FINALS).set_index("strategy")
    for strategy, record in records().items():
        run = finals.loc[strategy]
        assert record["run"]["damage"] == "1@600" and record["run"]["seed"] == 0
        gaits = record["gaits"]
        assert gaits["before"]["fitness"] == run["before_damage"]
        assert gaits["at_damage"]["fitness"] == run["at_damage"]
        assert gaits["recovered"]["fitness"] == run["best_fitness"]
        assert all(gaits[name]["fitness_matches"] for name in recovery.GAITS)
        assert (STUDY / "recoveries" / f"{strategy}-seed-0.png").stat().st_size > 10_000


@pytest.mark.parametrize("strategy", ["decentralized", "coev", "centralized", "cmaes"])
def test_every_number_the_page_gives_of_a_recovery_is_one_its_replay_printed(strategy):
    text = section(PAGE, HEADING)
    rows = [line for line in text.splitlines() if line.startswith(f"| {strategy}")]
    if strategy == "cmaes":
        rows = [line for line in text.splitlines() if line.startswith("| CMA-ES")]
    (row,) = rows
    numbers = set(DECIMAL.findall(row)) - NOT_MEASURED
    assert len(numbers) >= 5
    missing = numbers - printed(records()[strategy])
    assert not missing, f"{strategy}: numbers on the page that its recovery.json does not hold"


def test_the_sections_other_numbers_are_the_replays_too():
    text = section(PAGE, HEADING)
    prose = "\n".join(line for line in text.splitlines() if not line.startswith("|"))
    everything = set().union(*(printed(record) for record in records().values()))
    assert set(DECIMAL.findall(prose)) - NOT_MEASURED <= everything
