"""``python -m hexapod_ga [key=value ...]``, or ``hexapod-ga``: evolve gaits of the Mantis, one run.

Examples::

    python -m hexapod_ga strategy=coev ablate=2          # the demo scale, a few minutes
    python -m hexapod_ga strategy=decentralized seed=3 workers=2 scale=paper
    python -m hexapod_ga --help                          # what it does, the main keys
    python -m hexapod_ga --cfg job                       # print the composed config

The configuration lives in ``conf/`` (Hydra); its schema in ``hexapod_ga.config.settings``. Every
check that can refuse a command runs before anything is written, Hydra's ``.hydra/`` and log
included, for each run of a ``-m`` sweep too: a wrong key or value, a run folder that holds a run
of another configuration, that another process is running, or whose manifest, checkpoint or
journal is unreadable, gets one line naming the key, the value and what is allowed, and exit code 2.
"""

from __future__ import annotations

import logging
import sys
from collections.abc import Callable
from pathlib import Path

import hydra
from omegaconf import DictConfig

from hexapod_ga.config import robot
from hexapod_ga.config.settings import EFFECTIVE_GENERATION, RunConfig, Viewer
from hexapod_ga.config.usage import UsageError, refuse
from hexapod_ga.evolve.compose import (
    CONF_DIR,
    check_out_dir,
    compose_config,
    parse_overrides,
    register_configs,
    to_run_config,
)
from hexapod_ga.evolve.watch import Watcher
from hexapod_ga.runfolder import atomic, lock
from hexapod_ga.runfolder.occupancy import Occupancy, check_occupancy

log = logging.getLogger("hexapod_ga")
PROGRAM = "hexapod_ga"
MULTIRUN = {"-m", "--multirun"}
HELP = {"-h", "--help"}
# The watcher of each run (its ``viewer`` key's), given by the command line that starts the runs
# (``hexapod_ga.cli``: the live view lives in a stage above this one)
WatcherFor = Callable[[RunConfig], Watcher | None]
_watcher_for: WatcherFor | None = None


def _fail(error: UsageError | lock.RunFolderBusy | atomic.UnreadableRunFile) -> None:
    """One line and exit code 2; a run folder's trouble is named by the key that chose it."""
    if isinstance(error, atomic.UnreadableRunFile):
        error = error.as_usage("out")
    elif isinstance(error, lock.RunFolderBusy):
        error = UsageError("out", error.run_dir, str(error))
    refuse(PROGRAM, error)


def describe(cfg: RunConfig) -> str:
    """The first line a run prints: what it will run."""
    from hexapod_ga.evolve.loop import evaluations_per_generation

    mantis = robot.mantis(cfg.robot.legs)
    ablate = (
        "none"
        if cfg.ablate == "none"
        else (f"{mantis.leg_label(int(cfg.ablate))}, {cfg.ablate_mode.value}")
    )
    per_generation = evaluations_per_generation(cfg)
    generations = cfg.budget // per_generation
    return (
        f"hexapod_ga: strategy={cfg.strategy.name} ablate={cfg.ablate} ({ablate}) seed={cfg.seed} "
        f"scale={cfg.scale} budget={cfg.budget} evaluations ({generations} generations x "
        f"{per_generation} = {generations * per_generation}, "
        f"{generations * per_generation // EFFECTIVE_GENERATION} effective generations) "
        f"legs={mantis.legs} engine={cfg.sim.engine} fitness={cfg.fitness.name} "
        f"window={cfg.sim.window:g} s "
        + (
            ""
            if str(cfg.damage.leg) == "none"
            else f"damage={mantis.leg_label(int(cfg.damage.leg))} {cfg.damage.mode.value} at "
            f"evaluation {cfg.damage.at} "
        )
        + f"workers={cfg.workers} out={cfg.out}"
    )


def _checked(cfg: DictConfig) -> tuple[RunConfig, dict]:
    from hexapod_ga.evolve.loop import evaluations_per_generation

    run_cfg, resolved = to_run_config(cfg)
    per_generation = evaluations_per_generation(run_cfg)
    if run_cfg.budget < per_generation:
        raise UsageError(
            "budget",
            run_cfg.budget,
            f"at least one {run_cfg.strategy.name} generation ({per_generation} evaluations)",
        )
    return run_cfg, resolved


def check_run(overrides: list[str]) -> tuple[RunConfig, dict, Occupancy]:
    """Every check of one run that reads: the configuration, then what its run folder holds.
    Nothing is written (:func:`claim` comes after every run is checked).

    Raises:
        UsageError, atomic.UnreadableRunFile: the command is refused.
    """
    run_cfg, resolved = _checked(compose_config(overrides))
    return run_cfg, resolved, check_occupancy(run_cfg.out, resolved)


def claim(run_cfg: RunConfig) -> None:
    """The run folder made if needed and locked for this process, before Hydra writes
    ``.hydra/`` and ``evolve.log`` into a folder another process may own.

    Raises:
        UsageError, lock.RunFolderBusy: the folder cannot be written, or another process runs it.
    """
    check_out_dir(run_cfg.out)
    lock.RunFolderLock.hold(run_cfg.out)


def check_sweep(jobs: list[list[str]]) -> list[RunConfig]:
    """Every run of a ``-m`` sweep checked, then each folder claimed; two runs of the sweep may
    not share a folder."""
    checked = [check_run(job)[0] for job in jobs]
    folders: dict[Path, list[str]] = {}
    for run_cfg, job in zip(checked, jobs, strict=True):
        folders.setdefault(Path(run_cfg.out).resolve(), []).append(" ".join(job))
    for run_cfg in checked:
        shared = folders[Path(run_cfg.out).resolve()]
        if len(shared) > 1:
            raise UsageError(
                "out",
                run_cfg.out,
                f"one folder for each run of the sweep, not for {len(shared)} ({shared[0]}; "
                f"{shared[1]}); the default out= gives each its own",
            )
    for run_cfg in checked:
        claim(run_cfg)
    return checked


def sweep_jobs(overrides: list[str]) -> list[list[str]]:
    """The overrides of each run of a ``-m`` sweep, as Hydra's basic sweeper splits them."""
    from hydra._internal.core_plugins.basic_sweeper import BasicSweeper

    return BasicSweeper.split_arguments(parse_overrides(overrides), None)[0]


register_configs()


@hydra.main(version_base="1.3", config_path=str(CONF_DIR), config_name="config")
def _evolve(cfg: DictConfig) -> None:
    from hexapod_ga.evolve.loop import run

    try:
        run_cfg, resolved = _checked(cfg)
        check_out_dir(run_cfg.out)
    except UsageError as error:
        _fail(error)
    log.info(describe(run_cfg))
    try:
        run_dir = run(run_cfg, run_cfg.out, resolved, watcher=_watcher(run_cfg))
    except (UsageError, lock.RunFolderBusy, atomic.UnreadableRunFile) as error:
        _fail(error)
    log.info(
        "hexapod_ga: outputs in %s/ (evaluations.parquet, generations.parquet, best.json, "
        "manifest.json)",
        run_dir,
    )


def _watcher(run_cfg: RunConfig) -> Watcher | None:
    """The run's watcher, if its ``viewer`` asks for one and the command line gives one."""
    if _watcher_for is None:
        if run_cfg.viewer is not Viewer.none:
            log.warning(
                "viewer=%s: this command line has no live view (hexapod-ga has)", run_cfg.viewer
            )
        return None
    return _watcher_for(run_cfg)


def main(watcher_for: WatcherFor | None = None) -> None:
    """The command line: checks first (each run of a ``-m`` sweep), then Hydra's run.

    Args:
        watcher_for: the watcher of each run, from its config (``hexapod_ga.cli`` gives the
            live view's); none by default.
    """
    global _watcher_for
    _watcher_for = watcher_for
    argv = sys.argv[1:]
    flags = {arg for arg in argv if arg.startswith("-")}
    overrides = [arg for arg in argv if not arg.startswith("-")]
    try:
        if not flags:
            run_cfg, resolved, occupancy = check_run(overrides)
            claim(run_cfg)
            if occupancy is Occupancy.complete:
                _finished(run_cfg, resolved)
                return
        elif flags <= MULTIRUN:
            check_sweep(sweep_jobs(overrides))
        elif flags <= HELP:
            compose_config(overrides)  # a help page of a configuration that composes
    except (UsageError, lock.RunFolderBusy, atomic.UnreadableRunFile) as error:
        _fail(error)
    _evolve()


def _finished(run_cfg: RunConfig, resolved: dict) -> None:
    """A complete run of this configuration: nothing to do, and nothing written, Hydra's files
    included (a kill at the run's very end leaves a journal and checkpoint, which go)."""
    from hexapod_ga.evolve.loop import run

    run(run_cfg, run_cfg.out, resolved)
    print(f"run already complete: {run_cfg.out} (nothing to do)")
