"""A finished run's evolution as a recording, ``evolution.rrd``: what the live view showed.

``hexapod-ga runs --evolution RUN_DIR`` draws, from the run's logs, what ``viewer=live`` streams
while the run goes (:mod:`hexapod_ga.tracking.evolution_view`): per effective generation
(``generations.parquet``) the best so far, the mean, best and worst, their spread and the
clocks; and each best gait so far (its genome from ``evaluations.parquet``) simulated again
with the run's settings and walking, shown from the end of the effective generation that found
it. The recording is written atomically into the run folder, beside ``best.rrd``; open it with
``rerun RUN_DIR/evolution.rrd`` and scrub the timeline ``evaluations``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import rerun as rr

from hexapod_ga.config import robot
from hexapod_ga.config.settings import EFFECTIVE_GENERATION
from hexapod_ga.evaluate.gait_evaluator import GaitEvaluator, evaluation_settings
from hexapod_ga.evolve.compose import run_config_from_dict
from hexapod_ga.replay.recording import APPLICATION_ID
from hexapod_ga.replay.viewer_layout import recording_info, run_title
from hexapod_ga.runfolder import atomic, layout
from hexapod_ga.tracking.catalog import State, read_run_folder
from hexapod_ga.tracking.evolution_view import EvolutionLog, GenerationPoint
from hexapod_ga.tracking.lock_view import LockTable


class NotFinished(ValueError):
    """The folder holds no finished run: the recording is drawn from a finished run's logs."""


def improvements(evaluations: pd.DataFrame) -> pd.DataFrame:
    """The evaluations that raised the run's best, the last of each effective generation, each
    with ``shown_at``: the evaluations done at the end of its effective generation."""
    fitness = evaluations["fitness"].to_numpy()
    before = np.maximum.accumulate(np.concatenate([[-np.inf], fitness[:-1]]))
    raised = evaluations[fitness > before].copy()
    raised["shown_at"] = (raised["evaluation"] // EFFECTIVE_GENERATION + 1) * EFFECTIVE_GENERATION
    return raised.drop_duplicates("shown_at", keep="last")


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
    mantis = robot.mantis(cfg.robot.legs)
    genome_columns = list(mantis.genome_column_names())
    generations = atomic.read_parquet(run_dir / layout.GENERATIONS)
    evaluations = atomic.read_parquet(
        run_dir / layout.EVALUATIONS, ["evaluation", "fitness", *genome_columns]
    )
    title = run_title(cfg)
    rec = rr.RecordingStream(APPLICATION_ID, make_default=False)
    memory = rec.memory_recording()
    log = EvolutionLog(rec, title, cfg.robot.legs)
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
    raised = improvements(evaluations)
    genomes = raised[genome_columns].to_numpy().reshape(-1, *mantis.genome_shape)
    with GaitEvaluator(evaluation_settings(cfg)) as evaluator:
        for shown_at, genome in zip(raised["shown_at"], genomes, strict=True):
            fitness, rollout = evaluator.rollout(genome, record=True)
            log.best_gait(int(shown_at), rollout, recording_info(cfg, fitness, title))
    rec.flush()
    data = memory.drain_as_bytes()
    rec.disconnect()
    return data


def write_evolution(run_dir: Path) -> Path:
    """Write ``run_dir/evolution.rrd`` atomically; return its path.

    Raises:
        NotFinished: the folder holds no finished run.
    """
    path = Path(run_dir) / layout.EVOLUTION
    atomic.atomic_write_bytes(path, evolution_bytes(run_dir))
    return path
