"""Exact reuse: a gait bit-identical to one the run already simulated gets its stored fitness.

It still counts against the budget and is marked (``reused``); every other column of the logs is
what simulating it again would give, and the memo survives a resume.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from hexapod_ga.config import robot
from hexapod_ga.evaluate.gait_evaluator import Evaluation
from hexapod_ga.evolve import loop
from hexapod_ga.evolve.compose import compose_config, to_run_config
from hexapod_ga.evolve.memo import GaitMemo, evaluate_batch
from hexapod_ga.runfolder import layout
from hexapod_ga.sim.simulator import Ending


class CountingEvaluator:
    """A stand-in for the simulator pool: fitness = sum of the genome; counts what it simulates."""

    def __init__(self) -> None:
        self.simulated = 0

    def evaluate(self, genomes):
        self.simulated += len(genomes)
        return [Evaluation(float(np.sum(g)), Ending.window, 10) for g in genomes]


def test_memo_simulates_each_new_gait_once_and_gives_repeats_the_same_numbers():
    rng = np.random.default_rng(3)
    a, b, c = rng.random((3, *robot.mantis().genome_shape))
    evaluator, memo = CountingEvaluator(), GaitMemo()
    first = evaluate_batch(evaluator, np.stack([a, b, a]), memo)
    assert evaluator.simulated == 2 and first.reused.tolist() == [False, False, True]
    second = evaluate_batch(evaluator, np.stack([c, b, a]), memo)
    assert evaluator.simulated == 3 and second.reused.tolist() == [False, True, True]
    plain = evaluate_batch(CountingEvaluator(), np.stack([c, b, a]), None)
    assert np.array_equal(second.fitness, plain.fitness) and not plain.reused.any()
    # a genome that differs in one bit of one number is another gait
    nudged = a.copy()
    nudged[0, 0, 0] = np.nextafter(nudged[0, 0, 0], 1.0)
    assert not evaluate_batch(evaluator, nudged[None], memo).reused.any()


def smoke_config(*overrides: str):
    return to_run_config(
        compose_config(
            ["scale=smoke", "strategy=centralized", "budget=500", "progress=false", *overrides]
        )
    )


@pytest.fixture(scope="module")
def with_and_without(tmp_path_factory):
    """The same centralized smoke run made with reuse and without it."""
    folders = {}
    for reuse in ("true", "false"):
        folder = tmp_path_factory.mktemp(f"reuse-{reuse}")
        loop.run(*_args(smoke_config(f"reuse={reuse}"), folder))
        folders[reuse] = folder
    return folders


def _args(config, folder):
    cfg, resolved = config
    return cfg, folder, resolved


@pytest.mark.slow  # two real smoke runs and a resumed one
@pytest.mark.sim
def test_reuse_changes_no_number_of_the_run_and_marks_the_repeats(with_and_without):
    reused = pd.read_parquet(with_and_without["true"] / layout.EVALUATIONS)
    simulated = pd.read_parquet(with_and_without["false"] / layout.EVALUATIONS)
    assert not simulated["reused"].any()
    # the centralized GA's elites come back every generation: about half its evaluations
    assert 0.3 < reused["reused"].mean() < 0.6
    pd.testing.assert_frame_equal(reused.drop(columns="reused"), simulated.drop(columns="reused"))
    # each reused gait is a repeat of an earlier evaluation of the run, with its numbers
    genome = robot.mantis().genome_column_names()
    first = reused[~reused["reused"]].drop_duplicates(genome).set_index(genome)
    repeats = reused[reused["reused"]].set_index(genome)
    assert repeats.index.isin(first.index).all()
    assert np.array_equal(
        repeats["fitness"].to_numpy(), first.loc[repeats.index, "fitness"].to_numpy()
    )
    generations = pd.read_parquet(with_and_without["true"] / layout.GENERATIONS)
    assert generations["reused"].sum() == reused["reused"].sum()


@pytest.mark.slow  # two real smoke runs and a resumed one
@pytest.mark.sim
def test_the_memo_survives_a_resume(with_and_without, tmp_path, monkeypatch):
    cfg, resolved = smoke_config("reuse=true")
    batches = {"n": 0}
    evaluate = loop.GaitMemo.evaluate

    def interrupted(self, evaluator, genomes, damaged=False):
        batches["n"] += 1
        if batches["n"] == 5:
            raise KeyboardInterrupt
        return evaluate(self, evaluator, genomes, damaged)

    monkeypatch.setattr(loop.GaitMemo, "evaluate", interrupted)
    with pytest.raises(KeyboardInterrupt):
        loop.run(cfg, tmp_path, resolved)
    assert (tmp_path / layout.CHECKPOINT).exists()
    monkeypatch.setattr(loop.GaitMemo, "evaluate", evaluate)
    loop.run(cfg, tmp_path, resolved)
    resumed = (tmp_path / layout.EVALUATIONS).read_bytes()
    # the same bytes as the run never interrupted: its `reused` marks too, which only a memo
    # rebuilt from the journal gives the elites of the generations before the interruption
    assert resumed == (with_and_without["true"] / layout.EVALUATIONS).read_bytes()
