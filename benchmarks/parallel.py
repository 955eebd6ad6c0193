"""Evaluations per second with 1 and with N worker processes, side by side in one run.

The same batch of gaits (the shape of one coevolution generation, 300 by default) is evaluated by
``Evaluator(workers=1)`` and ``Evaluator(workers=N)``, alternately, ``--repeats`` times; pool
start-up is outside the timing (a run starts its pool once). Prints evaluations/s of each and
the speed-up, and checks that both gave bit-identical fitness.

Run: ``python benchmarks/parallel.py [--workers 2] [--window 5] [--batch 300] [--repeats 2]``.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace

import numpy as np

from hexapod_ga import robot
from hexapod_ga.config import InitConfig, SimConfig
from hexapod_ga.evaluation import EvaluationSettings
from hexapod_ga.evaluator import Evaluator
from hexapod_ga.operators import random_chromosomes


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--window", type=float, default=5.0, help="evaluation window (s)")
    parser.add_argument("--batch", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=2)
    args = parser.parse_args()
    settings = EvaluationSettings(sim=replace(SimConfig(), window=args.window))
    genomes = random_chromosomes((args.batch, robot.N_LEGS), InitConfig(), np.random.default_rng(0))
    seconds = {1: 0.0, args.workers: 0.0}
    results = {}
    with Evaluator(settings, 1) as serial, Evaluator(settings, args.workers) as pool:
        pool.evaluate(genomes[: args.workers])  # workers are up and have built their simulators
        for _ in range(args.repeats):
            for n, ev in ((1, serial), (args.workers, pool)):
                t = time.perf_counter()
                results[n] = ev.evaluate(genomes)
                seconds[n] += time.perf_counter() - t
    total = args.batch * args.repeats
    print(
        f"{total} evaluations of {args.window:g} s per setting, batches of {args.batch}, "
        f"{settings.sim.physics_step * 1000:g} ms physics step"
    )
    print("| workers | wall s | evaluations / s |")
    print("|---|---|---|")
    for n, s in seconds.items():
        print(f"| {n} | {s:.2f} | {total / s:.2f} |")
    print(f"speed-up with {args.workers} workers: {seconds[1] / seconds[args.workers]:.2f}x")
    same = np.array_equal(results[1], results[args.workers])
    print(f"fitness bit-identical between 1 and {args.workers} workers: {same}")


if __name__ == "__main__":
    main()
