"""The run loop, the same for every strategy: ask -> evaluate -> tell, log, checkpoint, resume.

The budget is counted in evaluations (simulated gaits). A strategy spends it in whole generations
up to the budget: ``budget // evaluations_per_generation`` generations (a budget that is a
multiple of 1500 is met exactly by every strategy on six legs, with or without a disabled leg; a
scale's budget is whole generations of every strategy with all legs working at any leg count,
``hexapod_ga.config.settings.whole_budget``). After
every batch the run appends the batch's evaluations to the journal and saves a checkpoint; the
same command on a folder with a checkpoint resumes from it and finishes with outputs bit-identical
to those of a run never interrupted (``generations.parquet``'s ``wall_time`` and ``cpu_time``
aside: the run's clocks, which go on over its sessions).

Exact reuse (``reuse=true``, the default): a gait whose N x 9 numbers (54 on six legs) are
bit-identical to one the run has already simulated is given that evaluation's fitness and ending
instead of a new simulation (an evaluation is deterministic, so the number is the same); it still
counts against the budget, as in the paper, and ``evaluations.parquet`` marks it (``reused``). The
memo is rebuilt from the journal on resume.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from hexapod_ga.config import robot
from hexapod_ga.config.settings import EFFECTIVE_GENERATION, AblateMode, RunConfig, parse_ablate
from hexapod_ga.evaluate.gait_evaluator import evaluation_settings
from hexapod_ga.evaluate.pool import Evaluator
from hexapod_ga.evolve.memo import BatchResult, GaitMemo, evaluate_batch
from hexapod_ga.evolve.progress import Progress
from hexapod_ga.evolve.run_state import (
    RunState,
    fail_leg,
    read_state,
    record_batch,
    write_state,
)
from hexapod_ga.evolve.strategies import STRATEGIES, make_strategy
from hexapod_ga.evolve.watch import GenerationSeen, Watcher
from hexapod_ga.runfolder import atomic, layout
from hexapod_ga.runfolder.journal import Journal, evaluations_frame, journal_records
from hexapod_ga.runfolder.lock import RunFolderLock
from hexapod_ga.runfolder.manifest import new_manifest, now
from hexapod_ga.runfolder.occupancy import Occupancy, check_occupancy, read_manifest
from hexapod_ga.sim.simulator import Ending

log = logging.getLogger("hexapod_ga")


def evaluations_per_generation(cfg: RunConfig) -> int:
    """How many evaluations one generation of the configured strategy takes (none built)."""
    strategy = STRATEGIES[cfg.strategy.name]
    return strategy.generation_size(cfg.ga, cfg.robot.legs, parse_ablate(cfg.ablate))


def _strategy(cfg: RunConfig, seed: int):
    """The configured strategy, its generator seeded with ``seed``."""
    ablate = parse_ablate(cfg.ablate)
    return make_strategy(cfg.strategy, cfg.ga, ablate, _seeded_rng(seed), cfg.robot.legs)


def generations_in_budget(budget: int, evaluations_per_generation: int) -> int:
    return budget // evaluations_per_generation


def _seeded_rng(seed: int) -> np.random.Generator:
    # one stream for the strategy; SeedSequence keeps room for more streams later
    return np.random.default_rng(np.random.SeedSequence(seed))


def run(
    cfg: RunConfig,
    run_dir: Path,
    resolved_config: dict[str, Any],
    watcher: Watcher | None = None,
) -> Path:
    """Evolve gaits as ``cfg`` says, in ``run_dir``; resume if a checkpoint is there.

    Args:
        cfg: the validated configuration.
        run_dir: the run folder.
        resolved_config: the config as a plain dict, for the manifest.
        watcher: told of every generation (``hexapod_ga.evolve.watch``); it changes nothing.

    Returns:
        The run folder.

    Raises:
        RunFolderBusy: another process runs the folder.
        UsageError: the folder holds a run of another configuration.
        atomic.UnreadableRunFile: the manifest, the checkpoint or the journal is unreadable.
    """
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    # one process per run folder, until this one ends; RunFolderBusy if another runs it
    RunFolderLock.hold(run_dir)
    # UsageError if the folder holds a run of another configuration, as the command checked
    if check_occupancy(run_dir, resolved_config) is Occupancy.complete:
        _clear_leftovers(run_dir)
        return run_dir
    strategy = _strategy(cfg, cfg.seed)
    n_generations = generations_in_budget(cfg.budget, strategy.evaluations_per_generation)
    total = n_generations * strategy.evaluations_per_generation
    journal = Journal(run_dir / layout.JOURNAL, cfg.robot.legs)
    state, manifest, resumed_records = _start_or_resume(
        cfg, run_dir, resolved_config, strategy, journal, total
    )
    memo = GaitMemo() if cfg.reuse else None
    if memo is not None and resumed_records is not None:
        memo.add_records(resumed_records, state.damage and state.damage["at"])
    progress = Progress(total, state.evaluations, cfg.progress)
    watch = _Watching(run_dir, total, watcher)
    loop = _Loop(cfg, run_dir, resolved_config, strategy, n_generations, journal, memo)
    try:
        _generations(loop, state, progress, watch)
    except BaseException as exc:
        interrupted = isinstance(exc, KeyboardInterrupt | SystemExit)
        manifest.update(
            status="failed",
            error=("interrupted" if interrupted else repr(exc)) + "; resumable from checkpoint",
            evaluations=state.evaluations,
        )
        atomic.atomic_write_json(run_dir / layout.MANIFEST, manifest)
        raise
    finally:
        progress.close()
        watch.close()
    _finish(cfg, run_dir, state, journal, manifest)
    return run_dir


@dataclass
class _Watching:
    """The run's watcher, if any, told of each generation as the loop records it."""

    run_dir: Path
    total: int
    watcher: Watcher | None

    def seen(self, state: RunState, batch, fitness: np.ndarray, best_before: float) -> None:
        if self.watcher is None:
            return
        self.watcher.seen(
            GenerationSeen(
                run_dir=self.run_dir,
                generation=batch.generation,
                evaluations=state.evaluations,
                total=self.total,
                genomes=batch.genomes,
                fitness=fitness,
                best_fitness=state.best_fitness,
                best_genome=state.best_genome,
                improved=state.best_fitness > best_before,
                cpu_time=state.cpu_time,
                wall_time=state.wall_time,
            )
        )

    def close(self) -> None:
        if self.watcher is not None:
            self.watcher.close()


def _clear_leftovers(run_dir: Path) -> None:
    """A complete run's folder, with the journal and checkpoint of a kill at its very end gone."""
    log.info("run already complete: %s (nothing to do)", run_dir)
    Journal(run_dir / layout.JOURNAL).remove()  # its records' size does not matter here
    (run_dir / layout.CHECKPOINT).unlink(missing_ok=True)


def _start_or_resume(cfg, run_dir, resolved_config, strategy, journal, total):
    """The run's state, its manifest (written, status running) and, on resume with reuse, the
    journal's committed records; from the checkpoint if there is one."""
    manifest_path = run_dir / layout.MANIFEST
    checkpoint_path = run_dir / layout.CHECKPOINT
    if checkpoint_path.exists():
        # its config checked by check_occupancy; what it may name: the strategy's types
        state = read_state(checkpoint_path, strategy.checkpoint_types)
        try:
            strategy.restore(state.strategy)
        except (ValueError, TypeError, KeyError) as exc:
            raise atomic.UnreadableRunFile(
                checkpoint_path, f"not this run's strategy: {exc}"
            ) from None
        journal.truncate(state.evaluations)
        resumed_records = journal.read() if cfg.reuse else None
        manifest = read_manifest(run_dir)
        if manifest is None:
            manifest = new_manifest(resolved_config)
        manifest["resumed"].append({"at": now(), "evaluations": state.evaluations})
        log.info("resuming from checkpoint at %d/%d evaluations", state.evaluations, total)
    else:
        state = RunState(strategy=strategy.state())
        journal.truncate(0)
        resumed_records = None
        manifest = new_manifest(resolved_config)
    manifest["status"] = "running"
    atomic.atomic_write_json(manifest_path, manifest)
    return state, manifest, resumed_records


@dataclass(frozen=True)
class _Loop:
    """What the generations of one run share."""

    cfg: RunConfig
    run_dir: Path
    resolved_config: dict[str, Any]
    strategy: Any
    n_generations: int
    journal: Journal
    memo: GaitMemo | None


def _generations(loop: _Loop, state: RunState, progress: Progress, watch: _Watching) -> None:
    """Ask, evaluate, tell, journal and checkpoint, generation by generation, to the budget;
    with a damage, up to it with the leg working, then on with it failed."""
    damage = loop.cfg.damage
    if str(damage.leg) == "none":
        _evolve(loop, state, progress, watch, damaged=False)
        return
    if state.damage is None:
        _evolve(loop, state, progress, watch, damaged=False, until=damage.at)
    _evolve(loop, state, progress, watch, damaged=True)


def _evolve(
    loop: _Loop,
    state: RunState,
    progress: Progress,
    watch: _Watching,
    damaged: bool,
    until: int | None = None,
) -> None:
    """Generations with one simulator setting (the leg working or failed), to the budget or to
    evaluation ``until``; the leg fails first if it is to and has not yet."""
    clock = time.monotonic()
    cfg, strategy = loop.cfg, loop.strategy
    checkpoint_path = loop.run_dir / layout.CHECKPOINT
    with Evaluator(evaluation_settings(cfg, damaged), cfg.workers) as evaluator:
        if damaged and state.damage is None:
            _fail_leg(loop, state, evaluator)
        while strategy.generation < loop.n_generations and (
            until is None or state.evaluations < until
        ):
            batch = strategy.ask()
            cpu_before = evaluator.cpu_seconds
            result = evaluate_batch(evaluator, batch.genomes, loop.memo, damaged)
            state.cpu_time += evaluator.cpu_seconds - cpu_before
            _report_unstable(loop.run_dir, state.evaluations, result)
            strategy.tell(result.fitness)
            # the clock of a resumed run goes on from its checkpoint's; time spent after the
            # last checkpoint of a killed session is not counted (its work is done again)
            now = time.monotonic()
            state.wall_time += now - clock
            clock = now
            best_before = state.best_fitness
            loop.journal.append(
                journal_records(
                    state.evaluations,
                    batch.generation,
                    batch.scored_leg,
                    result.fitness,
                    batch.genomes,
                    result.ending,
                    result.end_step,
                    result.reused,
                )
            )
            record_batch(state, batch, result)
            state.strategy = strategy.state()
            write_state(checkpoint_path, loop.resolved_config, state, strategy.checkpoint_types)
            progress.update(state.evaluations, len(result.fitness), state.best_fitness)
            watch.seen(state, batch, result.fitness, best_before)


def _fail_leg(loop: _Loop, state: RunState, evaluator: Evaluator) -> None:
    """The leg fails: the best gait so far scored again with it failed (one simulation, not
    counted against the budget, its CPU counted with the run's), and the run checkpointed."""
    damage = loop.cfg.damage
    cpu_before = evaluator.cpu_seconds
    [rescored] = evaluator.evaluate(np.asarray(state.best_genome)[None])
    state.cpu_time += evaluator.cpu_seconds - cpu_before
    before = state.best_fitness
    fail_leg(state, int(damage.leg), AblateMode(damage.mode).value, rescored)
    state.strategy = loop.strategy.state()
    write_state(
        loop.run_dir / layout.CHECKPOINT,
        loop.resolved_config,
        state,
        loop.strategy.checkpoint_types,
    )
    log.info(
        "leg %s failed (%s) at evaluation %d: the best gait so far, %.3f m, makes %.3f m with it",
        damage.leg,
        AblateMode(damage.mode).value,
        state.evaluations,
        before,
        state.best_fitness,
    )


def _finish(cfg: RunConfig, run_dir: Path, state: RunState, journal: Journal, manifest) -> None:
    """The run's tables, its manifest saying complete, best.json; then the journal and the
    checkpoint go.

    Order matters for Snakemake, which takes a job as done when its declared outputs exist
    (evaluations, generations, best.json; the manifest is not declared, as it exists from the
    start): the manifest says complete before best.json, the last output, appears; the
    checkpoint goes only after that, so a kill anywhere here resumes and rewrites the outputs.
    """
    _write_tables(cfg, run_dir, state, journal)
    manifest.update(
        status="complete",
        finished=now(),
        evaluations=state.evaluations,
        simulation_cpu_seconds=round(state.cpu_time, 3),
    )
    atomic.atomic_write_json(run_dir / layout.MANIFEST, manifest)
    _write_best(cfg, run_dir, state)
    journal.remove()
    (run_dir / layout.CHECKPOINT).unlink(missing_ok=True)


def _report_unstable(run_dir: Path, first: int, result: BatchResult) -> None:
    """A log line for each simulation that blew up (failed, fitness 0), naming the run."""
    unstable = Ending.unstable.code
    for i in np.flatnonzero((result.ending == unstable) & ~result.reused):
        log.warning(
            "%s: evaluation %d blew up (%s); failed with fitness %g, not scored",
            run_dir,
            first + int(i),
            result.detail[i],
            result.fitness[i],
        )


def _write_tables(cfg: RunConfig, run_dir: Path, state: RunState, journal) -> None:
    strategy_name, ablate, seed = cfg.strategy.name, str(cfg.ablate), cfg.seed
    evaluations = evaluations_frame(
        journal.read()[: state.evaluations],
        strategy_name,
        ablate,
        seed,
        EFFECTIVE_GENERATION,
        robot.mantis(cfg.robot.legs),
    )
    generations = pd.DataFrame(state.generation_rows)
    generations["strategy"] = strategy_name
    generations["ablate"] = ablate
    generations["seed"] = np.int64(seed)
    if state.damage is not None:  # a column only where a leg failed: other runs' tables as before
        at = state.damage["at"]
        evaluations["damaged"] = evaluations["evaluation"] >= at
        generations["damaged"] = generations["evaluations"] > at
    atomic.atomic_write_parquet(run_dir / layout.EVALUATIONS, evaluations)
    atomic.atomic_write_parquet(run_dir / layout.GENERATIONS, generations)


def _write_best(cfg: RunConfig, run_dir: Path, state: RunState) -> None:
    strategy_name, ablate, seed = cfg.strategy.name, str(cfg.ablate), cfg.seed
    atomic.atomic_write_json(
        run_dir / layout.BEST,
        {
            "fitness": state.best_fitness,
            "genome": np.asarray(state.best_genome).tolist(),
            "genome_layout": "legs x joints x (A, phi, O); legs "
            + " ".join(robot.mantis(cfg.robot.legs).leg_names),
            "evaluation": state.best_evaluation,
            "generation": state.best_generation,
            "effective_generation": state.best_evaluation // EFFECTIVE_GENERATION,
            "strategy": strategy_name,
            "ablate": ablate,
            "seed": seed,
        }
        | ({} if state.damage is None else {"damage": state.damage}),
    )
