"""``python -m hexapod_ga.demo``: the Mantis walks. Evaluates the reference gait and random gaits.

Prints the fitness of the Webots-style reference gait (moved inside the paper's ranges; the
alternating tripod on six legs, ``robot.Mantis.reference_gait``) and the median of 20 seeded
random genomes drawn as the GA's first population is, over the default 20 s window. A quick
check that the model, the controller and the simulator are sound. ``--legs 4`` or ``--legs 8``
does the same for the Mantis with four or eight legs, ``--engine mujoco`` in MuJoCo.
"""

from __future__ import annotations

import time

import numpy as np

from hexapod_ga.config import robot
from hexapod_ga.config.settings import Engine, InitConfig, SimConfig
from hexapod_ga.config.usage import CommandParser, integer, one_of
from hexapod_ga.evaluate.gait_evaluator import EvaluationSettings, GaitEvaluator
from hexapod_ga.evolve.operators import random_chromosomes


def main(argv: list[str] | None = None) -> None:
    parser = CommandParser(
        "hexapod_ga.demo", prog="python -m hexapod_ga.demo", description=__doc__.splitlines()[0]
    )
    parser.add_argument("--random", type=integer(1), default=20, help="number of random genomes")
    parser.add_argument("--seed", type=integer(0), default=7, help="their random seed")
    legs = one_of([str(n) for n in robot.LEG_COUNTS])
    parser.add_argument("--legs", type=legs, default=str(robot.SIX_LEGS), help="4, 6 or 8")
    engines = one_of([e.value for e in Engine])
    parser.add_argument("--engine", type=engines, default=Engine.pybullet.value)
    args = parser.parse_args(argv)
    sim = SimConfig(engine=Engine(args.engine))
    settings = EvaluationSettings(sim=sim, legs=int(args.legs))
    mantis = settings.mantis
    name = "reference tripod" if mantis.legs == robot.SIX_LEGS else "reference alternating gait"
    with GaitEvaluator(settings) as evaluator:
        t0 = time.perf_counter()
        reference = evaluator.fitness(mantis.reference_gait())
        seconds = time.perf_counter() - t0
        print(
            f"{name}: {reference:.3f} m in {settings.sim.window:g} s "
            f"(evaluated in {seconds:.2f} s)",
            flush=True,
        )
        genomes = random_chromosomes(
            (args.random, mantis.legs), InitConfig(), np.random.default_rng(args.seed)
        )
        values = np.array([evaluator.fitness(g) for g in genomes])
    print(
        f"{args.random} random genomes (seed {args.seed}): median {np.median(values):.3f} m, "
        f"best {values.max():.3f} m, worst {values.min():.3f} m"
    )
