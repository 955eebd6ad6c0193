"""A finished run's evolution as a recording, ``evolution.rrd``: what the live view showed.

``hexapod-ga runs --evolution RUN_DIR`` draws, from the run's logs, what ``viewer=live`` streams
while the run goes (:mod:`hexapod_ga.tracking.evolution_view`): per effective generation
(``generations.parquet``) the best so far, the mean, best and worst, their spread and the
clocks; and each best gait so far (its genome from ``evaluations.parquet``) simulated again
with the run's settings and walking, shown from the end of the effective generation that found
it. The recording is written atomically into the run folder, beside ``best.rrd``; open it with
``rerun RUN_DIR/evolution.rrd`` and scrub the timeline ``evaluations``.

A run whose leg fails mid-run (``docs/damage.md``) shows, in order:

==========================  ==================================================================
when                        the best gaits drawn
==========================  ==================================================================
before the damage           each improvement, simulated with the leg working
at the damage (``at``)      the best gait so far simulated with the leg failed, its fitness
                            ``best.json``'s ``damage.rescored``, and a line saying so
after the damage            each improvement over that fitness, simulated with the leg failed
==========================  ==================================================================

Each gait drawn has the fitness its run logged for it; the legends mark the failed leg where it
was simulated failed.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import rerun as rr

from hexapod_ga.config import robot
from hexapod_ga.config.settings import EFFECTIVE_GENERATION, RunConfig
from hexapod_ga.evaluate.gait_evaluator import with_leg_failed
from hexapod_ga.evolve.compose import run_config_from_dict
from hexapod_ga.replay.recording import APPLICATION_ID
from hexapod_ga.replay.viewer_layout import recording_info, run_title
from hexapod_ga.runfolder import atomic, layout
from hexapod_ga.sim import Rollout
from hexapod_ga.tracking.catalog import State, read_run_folder
from hexapod_ga.tracking.evolution_view import (
    EvolutionLog,
    GenerationPoint,
    RunGaits,
    leg_failed_text,
)
from hexapod_ga.tracking.lock_view import LockTable


class NotFinished(ValueError):
    """The folder holds no finished run: the recording is drawn from a finished run's logs."""


def improvements(
    evaluations: pd.DataFrame, best: float = -np.inf, until: int | None = None
) -> pd.DataFrame:
    """The evaluations that raised the best so far (from ``best``; none yet by default), the
    last of each effective generation, each with ``shown_at``: the evaluations done at the end
    of its effective generation, or ``until`` if that comes first."""
    fitness = evaluations["fitness"].to_numpy()
    before = np.maximum.accumulate(np.concatenate([[best], fitness]))[:-1]
    raised = evaluations[fitness > before].copy()
    shown_at = (raised["evaluation"] // EFFECTIVE_GENERATION + 1) * EFFECTIVE_GENERATION
    raised["shown_at"] = shown_at if until is None else shown_at.clip(upper=until)
    return raised.drop_duplicates("shown_at", keep="last")


@dataclass(frozen=True)
class BestGait:
    """A best gait so far as the recording draws it.

    Attributes:
        shown_at: the evaluations done when it is shown.
        genome: ``(N, 3, 3)`` (rad).
        fitness: what the run logged for it (m): its evaluation's, or ``damage.rescored``'s.
        damaged: simulated with the run's damaged leg failed.
        leg_failed: the best gait so far at the damage, scored again with the leg failed.
    """

    shown_at: int
    genome: np.ndarray
    fitness: float
    damaged: bool
    leg_failed: bool = False


def best_gaits(
    cfg: RunConfig, evaluations: pd.DataFrame, damage: dict[str, Any] | None
) -> list[BestGait]:
    """The best gaits a run's recording draws, in order (the module's table).

    Args:
        cfg: the run's configuration.
        evaluations: its ``evaluations.parquet`` (``evaluation``, ``fitness`` and the genome's
            columns).
        damage: its ``best.json``'s ``damage``, or None.
    """
    failed = with_leg_failed(cfg, evaluations["evaluation"].to_numpy())
    if not failed.any():
        return _drawn(cfg, improvements(evaluations), damaged=False)
    at, rescored = int(damage["at"]), float(damage["rescored"]["fitness"])
    genome = np.asarray(damage["before"]["genome"], dtype=float)
    return [
        *_drawn(cfg, improvements(evaluations[~failed], until=at), damaged=False),
        BestGait(at, genome, rescored, damaged=True, leg_failed=True),
        *_drawn(cfg, improvements(evaluations[failed], best=rescored), damaged=True),
    ]


def _drawn(cfg: RunConfig, raised: pd.DataFrame, damaged: bool) -> list[BestGait]:
    """The gaits of :func:`improvements`' rows."""
    mantis = robot.mantis(cfg.robot.legs)
    genomes = raised[list(mantis.genome_column_names())].to_numpy()
    return [
        BestGait(int(shown_at), genome.reshape(mantis.genome_shape), float(fitness), damaged)
        for shown_at, fitness, genome in zip(
            raised["shown_at"], raised["fitness"], genomes, strict=True
        )
    ]


def simulated(cfg: RunConfig, gaits: list[BestGait]) -> Iterator[tuple[BestGait, float, Rollout]]:
    """Each gait with the fitness (m) and the rollout (with traces) of its simulation again,
    with the leg working or failed as the run simulated it."""
    with RunGaits(cfg) as run_gaits:
        for gait in gaits:
            yield gait, *run_gaits.rollout(gait.genome, gait.damaged)


def evolution_bytes(run_dir: Path) -> bytes:
    """The ``.rrd`` bytes of a finished run's evolution (the module's docstring).

    Raises:
        NotFinished: the folder holds no finished run.
    """
    run_dir = Path(run_dir)
    entry = read_run_folder(run_dir, LockTable())
    if entry.state is not State.finished:
        raise NotFinished(f"a finished run's folder; it is {entry.status}")
    manifest = atomic.read_json(run_dir / layout.MANIFEST)
    cfg = run_config_from_dict(manifest["config"])
    columns = robot.mantis(cfg.robot.legs).genome_column_names()
    evaluations = atomic.read_parquet(
        run_dir / layout.EVALUATIONS, ["evaluation", "fitness", *columns]
    )
    damage = atomic.read_json(run_dir / layout.BEST).get("damage")
    title = run_title(cfg)
    rec = rr.RecordingStream(APPLICATION_ID, make_default=False)
    memory = rec.memory_recording()
    log = EvolutionLog(rec, title, cfg.robot.legs)
    _log_generations(log, atomic.read_parquet(run_dir / layout.GENERATIONS))
    for gait, fitness, rollout in simulated(cfg, best_gaits(cfg, evaluations, damage)):
        info = recording_info(cfg, fitness, title, damaged=gait.damaged)
        text = leg_failed_text(cfg, gait.shown_at, fitness) if gait.leg_failed else None
        log.best_gait(gait.shown_at, rollout, info, text)
    rec.flush()
    data = memory.drain_as_bytes()
    rec.disconnect()
    return data


def _log_generations(log: EvolutionLog, generations: pd.DataFrame) -> None:
    """The curves, one point per row of ``generations.parquet``."""
    for row in generations.itertuples():
        log.generation(
            GenerationPoint(
                evaluations=int(row.evaluations),
                best=float(row.best_so_far),
                mean=float(row.fitness_mean),
                max=float(row.fitness_max),
                min=float(row.fitness_min),
                std=float(row.fitness_std),
                cpu_time=getattr(row, "cpu_time", None),
                wall_time=getattr(row, "wall_time", None),
            )
        )


def write_evolution(run_dir: Path) -> Path:
    """Write ``run_dir/evolution.rrd`` atomically; return its path.

    Raises:
        NotFinished: the folder holds no finished run.
    """
    path = Path(run_dir) / layout.EVOLUTION
    atomic.atomic_write_bytes(path, evolution_bytes(run_dir))
    return path
