"""A leg failing in the middle of evolution (``damage.leg``, ``damage.at``), with real runs, and
its recovery replayed.

Before the damage a run is the undamaged run of the same seed, bit for bit; from it on every
gait is simulated with the leg failed, no evaluation from before it is reused after it, the best
gait so far is scored again with the leg failed (the robustness test's number for that gait and
failure), and a kill after the damage resumes to the same bytes.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from support.commands import error_lines, evolve, kill_when_journal_holds, start

from hexapod_ga.config import robot
from hexapod_ga.config.settings import AblateMode
from hexapod_ga.evaluate.gait_evaluator import Evaluation, evaluation_settings
from hexapod_ga.evolve.compose import compose_config, to_run_config
from hexapod_ga.evolve.memo import GaitMemo
from hexapod_ga.replay import recovery, robustness_tests
from hexapod_ga.runfolder import layout
from hexapod_ga.runfolder.journal import journal_dtype, journal_records
from hexapod_ga.sim.simulator import Ending

# 1,500 evaluations of a 64 ms window: seconds a run. 600 is a generation boundary of every
# strategy at six legs (coev's second, the others' twelfth)
SHORT = ("scale=smoke", "sim.window=0.064", "seed=5")
DAMAGE = ("damage.leg=1", "damage.at=600")
AT = 600


def tables(folder: Path) -> tuple[pd.DataFrame, pd.DataFrame]:
    """A run's evaluations and generations, without the clocks and the damage column."""
    evaluations = pd.read_parquet(folder / layout.EVALUATIONS)
    generations = pd.read_parquet(folder / layout.GENERATIONS)
    generations = generations.drop(columns=list(layout.CLOCK_COLUMNS))
    return (
        evaluations.drop(columns=["damaged"], errors="ignore"),
        generations.drop(columns=["damaged"], errors="ignore"),
    )


@pytest.fixture(scope="module")
def twins(tmp_path_factory) -> dict[str, Path]:
    """For each strategy, the undamaged run and the run whose leg 1 fails at 600."""
    cwd = tmp_path_factory.mktemp("twins")
    folders = {}
    for strategy in ("decentralized", "coev", "centralized", "cmaes"):
        evolve(f"strategy={strategy}", *SHORT, f"out={strategy}-whole", cwd=cwd)
        evolve(f"strategy={strategy}", *SHORT, *DAMAGE, f"out={strategy}-damaged", cwd=cwd)
        folders[strategy] = cwd
    return folders


pytestmark = [pytest.mark.slow, pytest.mark.sim]


@pytest.mark.parametrize("strategy", ["decentralized", "coev", "centralized", "cmaes"])
def test_before_the_damage_a_run_is_the_undamaged_run_bit_for_bit(twins, strategy):
    cwd = twins[strategy]
    whole, damaged = (tables(cwd / f"{strategy}-{kind}") for kind in ("whole", "damaged"))
    before = damaged[0]["evaluation"] < AT
    assert damaged[0][before].equals(whole[0][before])
    assert (
        not damaged[0][~before]
        .reset_index(drop=True)
        .equals(whole[0][~before].reset_index(drop=True))
    )
    rows = damaged[1]["evaluations"] <= AT
    assert damaged[1][rows].equals(whole[1][rows])
    evaluations = pd.read_parquet(cwd / f"{strategy}-damaged" / layout.EVALUATIONS)
    assert (evaluations["damaged"] == (evaluations["evaluation"] >= AT)).all()
    assert "damaged" not in pd.read_parquet(cwd / f"{strategy}-whole" / layout.EVALUATIONS)


@pytest.mark.parametrize("strategy", ["decentralized", "coev", "centralized", "cmaes"])
def test_the_best_so_far_restarts_from_the_best_gait_scored_again_with_the_leg_failed(
    twins, strategy
):
    folder = twins[strategy] / f"{strategy}-damaged"
    best = json.loads((folder / layout.BEST).read_text())
    damage = best["damage"]
    assert (damage["at"], damage["leg"], damage["mode"]) == (AT, 1, "locked")
    generations = pd.read_parquet(folder / layout.GENERATIONS)
    first_after = generations[generations["evaluations"] > AT].iloc[0]
    assert first_after["best_so_far"] == max(
        damage["rescored"]["fitness"], first_after["fitness_max"]
    )
    assert best["fitness"] >= damage["rescored"]["fitness"]
    whole = pd.read_parquet(twins[strategy] / f"{strategy}-whole" / layout.GENERATIONS)
    assert (
        damage["before"]["fitness"] == whole.loc[whole["evaluations"] == AT, "best_so_far"].item()
    )
    manifest = json.loads((folder / layout.MANIFEST).read_text())
    assert manifest["config"]["damage"] == {"leg": "1", "at": AT, "mode": "locked"}
    assert (
        "damage"
        not in json.loads((twins[strategy] / f"{strategy}-whole" / layout.MANIFEST).read_text())[
            "config"
        ]
    )


def test_the_rescored_best_is_the_robustness_tests_leg_failed_fitness_of_that_gait(twins):
    folder = twins["coev"] / "coev-damaged"
    damage = json.loads((folder / layout.BEST).read_text())["damage"]
    cfg, _ = to_run_config(compose_config(["strategy=coev", *SHORT]))
    tests = robustness_tests.failed_leg_tests(evaluation_settings(cfg))
    [test] = [t for t in tests if t.name == "fail-RM-locked"]
    genome = np.array(damage["before"]["genome"])
    [fitness] = robustness_tests.evaluate_tests(genome, [test])
    assert fitness == damage["rescored"]["fitness"]


def test_after_the_damage_no_evaluation_from_before_it_is_reused(twins):
    # centralized asks its elites again every generation: the memo's reuse at its most
    evaluations = pd.read_parquet(twins["centralized"] / "centralized-damaged" / layout.EVALUATIONS)
    after = evaluations[evaluations["evaluation"] >= AT]
    assert after["reused"].any()
    genes = [c for c in evaluations.columns if c.startswith(("L", "R"))]
    first_after = after.drop_duplicates(subset=genes, keep="first")
    assert not first_after["reused"].any()  # the first sighting after the damage is simulated


def test_the_memo_keys_an_evaluation_on_the_damage_too():
    genomes = np.zeros((2, 6, 3, 3))
    records = journal_records(0, 0, np.full(2, -1), [1.0, 2.0], genomes, 0, 10, False)
    records["evaluation"] = [10, 20]
    memo = GaitMemo()
    memo.add_records(records, damaged_from=20)
    known = memo._known  # the keys are the point here
    assert (False, genomes[0].tobytes()) in known and (True, genomes[1].tobytes()) in known
    assert known[(True, genomes[1].tobytes())] == Evaluation(2.0, Ending.from_code(0), 10)


def test_a_run_killed_after_the_damage_resumes_to_the_same_bytes(tmp_path, twins):
    args = ("strategy=coev", *SHORT, *DAMAGE, "workers=2")
    proc = start(*args, "out=killed", cwd=tmp_path)
    kill_when_journal_holds(
        proc, tmp_path / "killed" / layout.JOURNAL, 950 * journal_dtype().itemsize
    )
    checkpoint = tmp_path / "killed" / layout.CHECKPOINT
    assert checkpoint.exists() and not (tmp_path / "killed" / layout.EVALUATIONS).exists()
    evolve(*args, "out=killed", cwd=tmp_path)
    reference = twins["coev"] / "coev-damaged"  # one worker, never interrupted
    for name in (layout.EVALUATIONS, layout.BEST):
        assert (tmp_path / "killed" / name).read_bytes() == (reference / name).read_bytes()
    assert tables(tmp_path / "killed")[1].equals(tables(reference)[1])


def test_a_damaged_runs_replay_applies_its_damage(twins):
    folder = twins["decentralized"] / "decentralized-damaged"
    out = subprocess.run(
        [sys.executable, "-m", "hexapod_ga.replay", str(folder)], capture_output=True, text=True
    )
    assert out.returncode == 0, out.stderr  # the replay checks best.json's fitness again
    gait = json.loads((folder / layout.GAIT_JSON).read_text())
    best = json.loads((folder / layout.BEST).read_text())
    assert gait["fitness"] == best["fitness"]


@pytest.mark.parametrize(
    ("overrides", "expected"),
    [
        (("damage.leg=8", "damage.at=600"), "damage.leg=8 is not allowed: none or a leg index 0-5"),
        (
            ("strategy=coev", "damage.leg=1", "damage.at=610"),
            "damage.at=610 is not allowed: a generation boundary of coev inside the budget: a "
            "multiple of 300 from 300 to 1200",
        ),
        (
            ("damage.leg=1", "damage.at=1500"),
            "damage.at=1500 is not allowed: a generation boundary of decentralized inside the "
            "budget: a multiple of 50 from 50 to 1450",
        ),
        (
            ("ablate=1", "damage.leg=1", "damage.at=600"),
            "damage.leg=1 is not allowed: a leg other than the disabled one (ablate=1): it is "
            "disabled from the start",
        ),
        (("damage.mode=broken",), "damage.mode=broken is not allowed"),
    ],
    ids=["no-such-leg", "not-a-boundary", "outside-the-budget", "the-disabled-leg", "mode"],
)
def test_a_damage_the_run_cannot_have_gets_one_line_exit_2_nothing_written(
    tmp_path, overrides, expected
):
    out = evolve("strategy=decentralized", *SHORT, *overrides, "out=run", cwd=tmp_path, check=False)
    assert out.returncode == 2
    [line] = error_lines(out.stderr)
    assert line.startswith("hexapod_ga: error: " + expected), line
    assert not (tmp_path / "run").exists()


@pytest.mark.parametrize(
    "setting",
    [
        ("robot.legs=8", "strategy=coev", "damage.at=800", "damage.mode=lifted"),
        ("robot.legs=4", "strategy=centralized", "damage.at=400", "damage.mode=limp"),
        ("sim.engine=mujoco", "strategy=decentralized", "damage.at=600", "damage.mode=limp"),
    ],
    ids=["eight-legs-lifted", "four-legs-limp", "mujoco-limp"],
)
def test_every_robot_engine_and_failure_mode_takes_a_damage(tmp_path, setting):
    evolve(*SHORT, *setting[:2], "out=whole", cwd=tmp_path)
    evolve(*SHORT, *setting, "damage.leg=1", "out=damaged", cwd=tmp_path)
    at = int(setting[2].split("=")[1])
    whole, damaged = tables(tmp_path / "whole"), tables(tmp_path / "damaged")
    before = damaged[0]["evaluation"] < at
    assert damaged[0][before].equals(whole[0][before])
    best = json.loads((tmp_path / "damaged" / layout.BEST).read_text())
    assert best["damage"]["mode"] == AblateMode(setting[3].split("=")[1]).value


def replay_recovery(folder: Path, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "hexapod_ga.replay.recovery", str(folder), *extra],
        capture_output=True,
        text=True,
    )


def test_the_recovery_replays_three_gaits_to_best_jsons_fitness_and_writes_them(twins):
    folder = twins["decentralized"] / "decentralized-damaged"
    out = replay_recovery(folder)
    assert out.returncode == 0, out.stderr
    best = json.loads((folder / layout.BEST).read_text())
    record = json.loads((folder / recovery.RECORD).read_text())
    gaits = record["gaits"]
    assert gaits["before"]["fitness"] == best["damage"]["before"]["fitness"]
    assert gaits["at_damage"]["fitness"] == best["damage"]["rescored"]["fitness"]
    assert gaits["recovered"]["fitness"] == best["fitness"]
    assert [gaits[name]["leg_failed"] for name in recovery.GAITS] == [False, True, True]
    assert all(gaits[name]["fitness_matches"] for name in recovery.GAITS)
    assert record["damage"] == {"leg": 1, "at": 600, "mode": "locked"}
    assert record["run"]["damage"] == "1@600"
    before = np.asarray(best["damage"]["before"]["genome"])
    expected = recovery.leg_changes(before, np.asarray(best["genome"]))
    assert list(record["leg_change"].values()) == pytest.approx(expected.tolist(), abs=0)
    for name in recovery.RECORDINGS.values():
        check = subprocess.run(
            [sys.executable, "-m", "rerun", "rrd", "verify", str(folder / name)],
            capture_output=True,
            text=True,
        )
        assert check.returncode == 0, check.stderr
    assert f"wrote {folder / recovery.RECORD}" in out.stdout


def test_the_recovery_of_a_run_without_a_damage_or_of_no_run_is_refused_in_one_line(
    twins, tmp_path
):
    runs = twins["decentralized"]
    out = replay_recovery(runs / "decentralized-whole")
    assert out.returncode == 2
    assert error_lines(out.stderr) == [
        f"hexapod_ga.replay.recovery: error: RUN_DIR={runs / 'decentralized-whole'} is not "
        "allowed: a complete run folder whose leg failed mid-run (its damage.leg is none)"
    ]
    assert not (runs / "decentralized-whole" / recovery.RECORD).exists()
    out = replay_recovery(tmp_path / "nothing")
    assert out.returncode == 2
    assert len(error_lines(out.stderr)) == 1
    assert "no such folder" in out.stderr


def test_a_legs_change_is_its_largest_number_change_as_a_fraction_of_what_it_can_change():
    before = robot.mantis().reference_gait().copy()
    after = before.copy()
    after[0, 0, robot.AMPLITUDE] += np.pi / 4  # the coxa's amplitude lies in [0, pi/2]
    after[2, 1, robot.PHASE] = robot.wrap_phase(before[2, 1, robot.PHASE] - 0.2)  # across 0 too
    after[4, 2, robot.OFFSET] += np.deg2rad(10.0)  # tibia offset: 10 of its 100 degrees
    change = recovery.leg_changes(before, after)
    low, high = robot.chromosome_bounds()
    assert change[0] == pytest.approx(0.5)
    assert high[0, robot.AMPLITUDE] - low[0, robot.AMPLITUDE] == pytest.approx(np.pi / 2)
    assert change[2] == pytest.approx(0.2 / np.pi)
    assert change[4] == pytest.approx(0.1)
    assert change[[1, 3, 5]].tolist() == [0.0, 0.0, 0.0]
    wrapped = before.copy()
    wrapped[3, 0, robot.PHASE] = 0.05
    after = wrapped.copy()
    after[3, 0, robot.PHASE] = robot.TWO_PI - 0.05  # 0.1 apart around the circle, not 2 pi - 0.1
    assert recovery.leg_changes(wrapped, after)[3] == pytest.approx(0.1 / np.pi)
