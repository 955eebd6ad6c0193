"""``python -m hexapod_ga.demo``: the Mantis walks. Evaluates the reference tripod and random gaits.

Prints the fitness of the Webots-style reference tripod (moved inside the paper's ranges) and the
median of 20 seeded random genomes drawn as the GA's first population is, over the default 20 s
window. A quick check that the model, the controller and the simulator are sound.
"""

from __future__ import annotations

import time

import numpy as np

from hexapod_ga.config import robot
from hexapod_ga.config.settings import InitConfig
from hexapod_ga.config.usage import CommandParser, integer
from hexapod_ga.evaluate.gait_evaluator import EvaluationSettings, GaitEvaluator
from hexapod_ga.evolve.operators import random_chromosomes


def main(argv: list[str] | None = None) -> None:
    parser = CommandParser(
        "hexapod_ga.demo", prog="python -m hexapod_ga.demo", description=__doc__.splitlines()[0]
    )
    parser.add_argument("--random", type=integer(1), default=20, help="number of random genomes")
    parser.add_argument("--seed", type=integer(0), default=7, help="their random seed")
    args = parser.parse_args(argv)
    settings = EvaluationSettings()
    with GaitEvaluator(settings) as evaluator:
        t0 = time.perf_counter()
        tripod = evaluator.fitness(robot.reference_tripod_genome())
        seconds = time.perf_counter() - t0
        print(
            f"reference tripod: {tripod:.3f} m in {settings.sim.window:g} s "
            f"(evaluated in {seconds:.2f} s)",
            flush=True,
        )
        genomes = random_chromosomes(
            (args.random, robot.N_LEGS), InitConfig(), np.random.default_rng(args.seed)
        )
        values = np.array([evaluator.fitness(g) for g in genomes])
    print(
        f"{args.random} random genomes (seed {args.seed}): median {np.median(values):.3f} m, "
        f"best {values.max():.3f} m, worst {values.min():.3f} m"
    )
