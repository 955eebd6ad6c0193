"""A pool of simulators: evaluates batches of gaits, in order, in persistent worker processes.

Each worker process holds its own ``GaitEvaluator`` (its own PyBullet client, URDF loaded once)
for the life of the pool. Because every evaluation starts from the simulator's saved state and
the engine is deterministic from it, a gait's fitness does not depend on which worker flew it or
what that worker flew before: results are bit-identical for any number of workers.
With ``workers=1`` the simulator lives in the calling process (no inter-process traffic).
The pool counts the CPU seconds its simulations took, in whichever process ran them
(``Evaluator.cpu_seconds``): each evaluation is timed by the process's CPU clock where it runs.
"""

from __future__ import annotations

import multiprocessing as mp
import time
from pathlib import Path

import numpy as np

from hexapod_ga.evaluate.gait_evaluator import Evaluation, EvaluationSettings, GaitEvaluator

_worker_evaluator: GaitEvaluator | None = None


def _start_worker(settings: EvaluationSettings, urdf_path: str | None) -> None:
    global _worker_evaluator
    _worker_evaluator = GaitEvaluator(settings, urdf_path)


def _timed(evaluator: GaitEvaluator, genome: np.ndarray) -> tuple[Evaluation, float]:
    """The evaluation and the CPU seconds it took in this process."""
    start = time.process_time()
    evaluation = evaluator.evaluate(genome)
    return evaluation, time.process_time() - start


def _evaluate_in_worker(genome: np.ndarray) -> tuple[Evaluation, float]:
    assert _worker_evaluator is not None, "worker not started"
    return _timed(_worker_evaluator, genome)


class Evaluator:
    """Evaluates batches of whole gaits.

    Args:
        settings: what every evaluation depends on besides the genome.
        workers: number of worker processes (>= 1).
        urdf_path: the robot's model; ``settings.mantis.urdf_path`` by default.
    """

    def __init__(
        self,
        settings: EvaluationSettings,
        workers: int = 1,
        urdf_path: Path | str | None = None,
    ) -> None:
        if workers < 1:
            raise ValueError(f"workers={workers} must be at least 1")
        self.workers = workers
        self.cpu_seconds = 0.0  # CPU time of every simulation so far, whichever process ran it
        self._local: GaitEvaluator | None = None
        self._pool = None
        if workers == 1:
            self._local = GaitEvaluator(settings, urdf_path)
        else:
            # spawn: a fresh interpreter per worker, no PyBullet state inherited through fork
            ctx = mp.get_context("spawn")
            path = None if urdf_path is None else str(urdf_path)
            self._pool = ctx.Pool(workers, _start_worker, (settings, path))

    def evaluate(self, genomes: np.ndarray) -> list[Evaluation]:
        """Simulate and score each gait.

        Args:
            genomes: (n, N, 3, 3) gaits.

        Returns:
            n evaluations (fitness in m, and how each ended), in the order of ``genomes``.
        """
        genomes = np.asarray(genomes, dtype=float)
        if self._local is not None:
            timed = [_timed(self._local, g) for g in genomes]
        else:
            # chunks of one: evaluations take ~0.1-0.5 s, the round trip ~0.1 ms; small chunks
            # balance the load best.
            timed = self._pool.map(_evaluate_in_worker, list(genomes), chunksize=1)
        self.cpu_seconds += sum(cpu for _, cpu in timed)
        return [evaluation for evaluation, _ in timed]

    def close(self) -> None:
        if self._local is not None:
            self._local.close()
            self._local = None
        if self._pool is not None:
            self._pool.terminate()
            self._pool.join()
            self._pool = None

    def __enter__(self) -> Evaluator:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
