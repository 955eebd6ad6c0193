"""CMA-ES over whole gaits (hexapod_ga.evolve.strategies.cmaes): ask/tell in the joint ranges,
seeded, resumed bit-identically from its state, and a run killed mid-way resumes to the bytes of
an uninterrupted one."""

from __future__ import annotations

import os
import pickle
import signal
import time

import numpy as np
import pandas as pd
import pytest
from support.commands import evolve, start

from hexapod_ga.config.robot import JOINT_LOWER, JOINT_UPPER, OFFSET, PHASE, mantis
from hexapod_ga.config.settings import GAConfig
from hexapod_ga.evolve.compose import compose_config, to_run_config
from hexapod_ga.evolve.strategies import make_strategy
from hexapod_ga.evolve.strategies.cmaes import CmaesConfig
from hexapod_ga.runfolder import layout
from hexapod_ga.runfolder.journal import journal_dtype


def cmaes(seed: int = 0, ablate: int | None = None):
    rng = np.random.default_rng(np.random.SeedSequence(seed))
    return make_strategy(CmaesConfig(), GAConfig(), ablate, rng)


def test_a_generation_is_fifty_whole_gaits_inside_the_joint_ranges():
    strategy = cmaes(ablate=2)
    genomes = strategy.ask().genomes
    assert strategy.evaluations_per_generation == 50 and genomes.shape == (50, 6, 3, 3)
    assert np.all(genomes[..., OFFSET] >= JOINT_LOWER) and np.all(
        genomes[..., OFFSET] <= JOINT_UPPER
    )
    assert np.all((genomes[..., PHASE] >= 0) & (genomes[..., PHASE] < 2 * np.pi))
    assert np.all(genomes[:, 2] == mantis().standing_genome()[2])  # the disabled leg stands
    assert len({g.tobytes() for g in genomes}) == 50


def test_the_same_seed_asks_the_same_gaits_whatever_else_uses_numpys_global_generator():
    first = cmaes(seed=3)
    first.ask()
    first.tell(np.arange(50.0))
    np.random.seed(99)  # noqa: NPY002  (the legacy global generator, which cma draws from)
    second = cmaes(seed=3)
    np.random.rand(7)  # noqa: NPY002
    second.ask()
    second.tell(np.arange(50.0))
    assert np.array_equal(first.ask().genomes, second.ask().genomes)
    assert not np.array_equal(first.ask().genomes, cmaes(seed=4).ask().genomes)


def test_it_moves_towards_the_fitter_gaits():
    strategy = cmaes()
    target = mantis().standing_genome()
    for _ in range(15):
        genomes = strategy.ask().genomes
        strategy.tell(1.0 / (1.0 + np.abs(genomes - target).sum(axis=(1, 2, 3))))
    first = np.abs(cmaes().ask().genomes - target).sum(axis=(1, 2, 3)).mean()
    last = np.abs(strategy.ask().genomes - target).sum(axis=(1, 2, 3)).mean()
    assert last < 0.7 * first


def test_a_pickled_state_resumes_bit_identically():
    strategy = cmaes(seed=1)
    for generation in range(3):
        strategy.ask()
        strategy.tell(np.arange(50.0) * (generation + 1))
    saved = pickle.loads(pickle.dumps(strategy.state()))
    resumed = cmaes(seed=8)  # another seed: the state decides
    resumed.restore(saved)
    for _ in range(3):
        asked, again = strategy.ask().genomes, resumed.ask().genomes
        assert np.array_equal(asked, again)
        fitness = np.cos(asked.sum(axis=(1, 2, 3))) + 1
        strategy.tell(fitness)
        resumed.tell(fitness)


def test_strategy_cmaes_composes_from_its_config_file():
    cfg, resolved = to_run_config(compose_config(["strategy=cmaes", "scale=smoke"]))
    assert cfg.strategy == CmaesConfig() and resolved["strategy"]["sigma0"] == 0.3
    assert cfg.out.endswith("/smoke/cmaes/ablate-none/seed-0")


# -- killed and resumed -------------------------------------------------------------------------
RUN = ("scale=smoke", "budget=500", "strategy=cmaes", "ablate=1")


@pytest.mark.slow
@pytest.mark.sim
def test_a_run_killed_mid_way_resumes_to_the_bytes_of_an_uninterrupted_run(tmp_path):
    evolve(*RUN, "out=alone", cwd=tmp_path)
    proc = start(*RUN, "out=killed", cwd=tmp_path)
    journal = tmp_path / "killed" / layout.JOURNAL
    deadline = time.monotonic() + 300
    while proc.poll() is None and time.monotonic() < deadline:  # 4 of its 10 generations done
        if journal.exists() and journal.stat().st_size >= 200 * journal_dtype().itemsize:
            break
        time.sleep(0.02)
    os.kill(proc.pid, signal.SIGKILL)
    proc.communicate()
    assert (tmp_path / "killed" / layout.CHECKPOINT).exists()
    assert not (tmp_path / "killed" / layout.EVALUATIONS).exists()
    resumed = evolve(*RUN, "out=killed", cwd=tmp_path)
    assert "resuming from checkpoint" in resumed.stdout + resumed.stderr
    for name in (layout.EVALUATIONS, layout.BEST):
        assert (tmp_path / "killed" / name).read_bytes() == (tmp_path / "alone" / name).read_bytes()
    generations = [
        pd.read_parquet(tmp_path / out / layout.GENERATIONS).drop(
            columns=list(layout.CLOCK_COLUMNS)
        )
        for out in ("alone", "killed")
    ]
    pd.testing.assert_frame_equal(*generations)
