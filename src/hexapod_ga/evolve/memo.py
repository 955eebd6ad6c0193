"""Exact reuse: a gait bit-identical to one the run has simulated gets that evaluation again.

An evaluation is deterministic, so a gait's N x 9 numbers (54 on six legs), bit for bit, decide
its fitness and ending under the run's settings: :class:`GaitMemo` keeps them by the genome's
bytes and simulates only the gaits it has not seen. The run loop uses it with ``reuse=true``
(the default) and rebuilds it from the journal on resume; a reused evaluation still counts
against the budget, as in the paper, and ``evaluations.parquet`` marks it (``reused``).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from hexapod_ga.evaluate.gait_evaluator import Evaluation
from hexapod_ga.evaluate.pool import Evaluator
from hexapod_ga.sim.simulator import Ending


@dataclass
class BatchResult:
    """A batch's evaluations, in the batch's order: (n,) arrays."""

    fitness: np.ndarray
    ending: np.ndarray  # Ending.code
    end_step: np.ndarray
    reused: np.ndarray
    detail: list[str]

    @classmethod
    def of(cls, results: list[Evaluation], reused: list[bool]) -> BatchResult:
        return cls(
            fitness=np.array([r.fitness for r in results], dtype=float),
            ending=np.array([r.ending.code for r in results], dtype=np.int8),
            end_step=np.array([r.end_step for r in results], dtype=np.int32),
            reused=np.array(reused, dtype=bool),
            detail=[r.detail for r in results],
        )


class GaitMemo:
    """The evaluations of a run by the exact bytes of their genomes (N x 9 float64 numbers) and
    whether the run's leg had failed (``damage``): an evaluation from before a damage is never
    given to a gait after it."""

    def __init__(self) -> None:
        self._known: dict[tuple[bool, bytes], Evaluation] = {}

    def add_records(self, records_: np.ndarray, damaged_from: int | None = None) -> None:
        """Learn the evaluations of journal records (on resume); those from evaluation
        ``damaged_from`` on were made with the leg failed."""
        for rec in records_:
            damaged = damaged_from is not None and int(rec["evaluation"]) >= damaged_from
            self._known.setdefault(
                (damaged, rec["genome"].tobytes()),
                Evaluation(
                    float(rec["fitness"]), Ending.from_code(rec["ending"]), int(rec["end_step"])
                ),
            )

    def evaluate(
        self, evaluator: Evaluator, genomes: np.ndarray, damaged: bool = False
    ) -> BatchResult:
        """Simulate the gaits not seen before (each once), and take the rest from the memo."""
        genomes = np.ascontiguousarray(genomes, dtype=np.float64)
        keys = [(damaged, g.tobytes()) for g in genomes]
        first: dict[tuple[bool, bytes], int] = {}
        for i, key in enumerate(keys):
            if key not in self._known and key not in first:
                first[key] = i
        simulated = evaluator.evaluate(genomes[list(first.values())]) if first else []
        self._known.update(zip(first, simulated, strict=True))
        reused = [first.get(key) != i for i, key in enumerate(keys)]
        # a reused evaluation repeats the numbers, not the log line of its simulation
        results = [
            replace(self._known[key], detail="") if again else self._known[key]
            for key, again in zip(keys, reused, strict=True)
        ]
        return BatchResult.of(results, reused)


def evaluate_batch(
    evaluator: Evaluator, genomes: np.ndarray, memo: GaitMemo | None, damaged: bool = False
) -> BatchResult:
    """A batch's evaluations: through the memo, or every gait simulated (``reuse=false``)."""
    if memo is not None:
        return memo.evaluate(evaluator, genomes, damaged)
    results = evaluator.evaluate(genomes)
    return BatchResult.of(results, [False] * len(results))
