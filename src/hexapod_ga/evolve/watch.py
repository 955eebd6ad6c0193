"""What a run shows whoever watches it, generation by generation: the loop's one outward hook.

The run loop calls :meth:`Watcher.seen` once per generation, after the generation is journalled
and checkpointed, with a :class:`GenerationSeen`; and :meth:`Watcher.close` once at the end, on
success or failure. A watcher only reads what it is given: it draws no random numbers of the
run's and writes nothing into the run folder, so a run's outputs are the same bytes with or
without one. The watchers themselves (the live view in rerun) live above the run loop, in the
stages that draw; the command that starts a run passes one in.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np


@dataclass(frozen=True)
class GenerationSeen:
    """One finished generation of a run, as the watcher sees it.

    Attributes:
        run_dir: the run folder.
        generation: the strategy's generation just finished (0-based).
        evaluations: evaluations done so far, this generation's included.
        total: the run's evaluations at its end (whole generations of its budget).
        genomes: ``(n, N, 3, 3)`` the generation's gaits (rad), read-only.
        fitness: ``(n,)`` their fitness.
        best_fitness: the run's best so far.
        best_genome: ``(N, 3, 3)`` its genome (rad).
        improved: whether this generation found a new best.
        cpu_time: CPU seconds of the run's simulations so far, over all its sessions.
        wall_time: wall seconds of the run so far, over all its sessions.
    """

    run_dir: Path
    generation: int
    evaluations: int
    total: int
    genomes: np.ndarray
    fitness: np.ndarray
    best_fitness: float
    best_genome: np.ndarray
    improved: bool
    cpu_time: float
    wall_time: float


class Watcher(Protocol):
    """Something that watches a run: told of every generation, then closed."""

    def seen(self, generation: GenerationSeen) -> None: ...

    def close(self) -> None: ...
