"""The live view of a run (``viewer=live``): its evolution streamed to the rerun viewer as it goes.

A :class:`LiveView` is the run loop's watcher (``hexapod_ga.evolve.watch``): after each
generation is checkpointed it logs the generation's fitness (best so far, mean, best, worst),
its spread and the run's cost so far, and, when the generation found a new best, that gait
simulated once more with traces in a simulator of its own, walking in 3-D
(:mod:`hexapod_ga.tracking.evolution_view`). A run whose leg fails mid-run has the gaits of its
generations after the damage simulated with the leg failed, those before with it working; the
first generation after the damage shows the best gait so far, improved or not, with the leg
failed. The view only reads what the loop gives it and writes nothing into the run folder: a
run's outputs are the same bytes with it or without it.

The stream goes to the viewer listening at ``127.0.0.1:9876`` (rerun's default), which is
started if none listens (``rerun``'s native viewer, beside the interpreter); on a machine
without a display, start ``rerun --serve-web`` first and open ``http://localhost:9090``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import rerun as rr

from hexapod_ga.config.settings import RunConfig
from hexapod_ga.evaluate.gait_evaluator import with_leg_failed
from hexapod_ga.evolve.watch import GenerationSeen
from hexapod_ga.replay.recording import APPLICATION_ID
from hexapod_ga.replay.viewer_layout import recording_info, run_title
from hexapod_ga.tracking.evolution_view import (
    EvolutionLog,
    GenerationPoint,
    RunGaits,
    leg_failed_text,
)

VIEWER_PORT = 9876  # rerun's default gRPC port


class LiveView:
    """Streams a run's evolution to the rerun viewer (the module's docstring).

    Args:
        cfg: the run's configuration (the best gaits are simulated with its settings, the
            damaged leg failed after the damage).
        rec: the stream; by default one of its own, connected to the viewer at
            :data:`VIEWER_PORT` (started if none listens there).
    """

    def __init__(self, cfg: RunConfig, rec: rr.RecordingStream | None = None) -> None:
        self.cfg = cfg
        self.title = run_title(cfg)
        if rec is None:
            rec = rr.RecordingStream(APPLICATION_ID, make_default=False)
            rr.spawn(port=VIEWER_PORT, connect=True, recording=rec, **_rerun_executable())
        self.rec = rec
        self.log = EvolutionLog(rec, self.title, cfg.robot.legs)
        self._gaits = RunGaits(cfg)
        self._leg_failed_shown = False

    def seen(self, generation: GenerationSeen) -> None:
        fitness = np.asarray(generation.fitness, dtype=float)
        self.log.generation(
            GenerationPoint(
                evaluations=generation.evaluations,
                best=generation.best_fitness,
                mean=float(fitness.mean()),
                max=float(fitness.max()),
                min=float(fitness.min()),
                std=float(fitness.std()),
                cpu_time=generation.cpu_time,
                wall_time=generation.wall_time,
            )
        )
        # the generation's gaits, its last one's included, were simulated with the leg failed
        damaged = with_leg_failed(self.cfg, generation.evaluations - 1)
        leg_failed = damaged and not self._leg_failed_shown
        if generation.improved or leg_failed:
            self._show_best(generation, damaged, leg_failed)
        self._leg_failed_shown |= damaged

    def _show_best(self, generation: GenerationSeen, damaged: bool, leg_failed: bool) -> None:
        """The best gait so far, simulated as the generation's gaits were; at the first
        generation after the damage, with the line of the leg failing."""
        evaluations = generation.evaluations
        fitness, rollout = self._gaits.rollout(np.asarray(generation.best_genome), damaged)
        info = recording_info(self.cfg, fitness, self.title, damaged=damaged)
        text = leg_failed_text(self.cfg, evaluations, fitness) if leg_failed else None
        self.log.best_gait(evaluations, rollout, info, text)

    def close(self) -> None:
        self._gaits.close()
        self.rec.flush()
        self.rec.disconnect()


def _rerun_executable() -> dict[str, str]:
    """The viewer beside this interpreter (``.venv/bin/rerun``), whether or not it is on PATH."""
    beside = Path(sys.executable).with_name("rerun")
    return {"executable_path": str(beside)} if beside.is_file() else {}
