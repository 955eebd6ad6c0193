"""Evaluations per second with 1 and with N worker processes, side by side in one run.

Batches of gaits (one generation of 50 by default, different gaits each round) are evaluated by
``Evaluator(workers=1)``, ``Evaluator(workers=N)`` and, for the machine's ceiling, by N processes
that share nothing (each its own simulator and 1/N of the batch, no pool) in turn, for
``--repeats`` rounds, so that the machine's drift (seen here: +-25 % between back-to-back runs)
hits all alike; start-up is outside the timing (a run starts its pool once). Prints
evaluations/s of each, the speed-ups of the totals and the medians of the per-round speed-ups,
and checks that 1 and N workers gave bit-identical fitness.

Run: ``python benchmarks/parallel.py [--workers 2] [--window 5] [--batch 50] [--repeats 8]``.
"""

from __future__ import annotations

import multiprocessing as mp
import time
from dataclasses import replace

import numpy as np
from common import WINDOW, benchmark_parser

from hexapod_ga.config import robot
from hexapod_ga.config.settings import InitConfig, SimConfig
from hexapod_ga.config.usage import integer
from hexapod_ga.evaluate.gait_evaluator import EvaluationSettings, GaitEvaluator
from hexapod_ga.evaluate.pool import Evaluator
from hexapod_ga.evolve.operators import random_chromosomes


def _independent(settings, genomes, start, done) -> None:
    """One of N processes that share nothing: evaluate a slice when told to, report when done."""
    evaluator = GaitEvaluator(settings)
    for batch in genomes:
        start.wait()
        for genome in batch:
            evaluator.fitness(genome)
        done.wait()


def main(argv: list[str] | None = None) -> None:
    parser = benchmark_parser(__file__, __doc__)
    parser.add_argument(
        "--workers", type=integer(2), default=2, help="the pool's processes, against one"
    )
    parser.add_argument("--window", type=WINDOW, default=5.0, help="evaluation window (s)")
    parser.add_argument(
        "--batch", type=integer(1), default=50, help="gaits per batch (a generation)"
    )
    parser.add_argument("--repeats", type=integer(1), default=8, help="alternating rounds")
    args = parser.parse_args(argv)
    settings = EvaluationSettings(sim=replace(SimConfig(), window=args.window))
    batches = random_chromosomes(
        (args.repeats, args.batch, robot.mantis().legs), InitConfig(), np.random.default_rng(0)
    )
    seconds = {1: 0.0, args.workers: 0.0, "independent": 0.0}
    round_ratios, ceiling_ratios = [], []
    same = True
    # The machine's own ceiling: N processes that share nothing, each with its own simulator,
    # evaluating 1/N of the batch (no pool, no pipes), started together by a barrier.
    ctx = mp.get_context("spawn")
    start, done = ctx.Barrier(args.workers + 1), ctx.Barrier(args.workers + 1)
    slices = [batches[:, i :: args.workers] for i in range(args.workers)]
    independents = [
        ctx.Process(target=_independent, args=(settings, part, start, done)) for part in slices
    ]
    for proc in independents:
        proc.start()
    with Evaluator(settings, 1) as serial, Evaluator(settings, args.workers) as pool:
        pool.evaluate(batches[0, : args.workers])  # workers up, simulators built
        for genomes in batches:
            took, results = {}, {}
            for n, ev in ((1, serial), (args.workers, pool)):
                t = time.perf_counter()
                results[n] = np.array([e.fitness for e in ev.evaluate(genomes)])
                took[n] = time.perf_counter() - t
                seconds[n] += took[n]
            start.wait()
            t = time.perf_counter()
            done.wait()
            took["independent"] = time.perf_counter() - t
            seconds["independent"] += took["independent"]
            round_ratios.append(took[1] / took[args.workers])
            ceiling_ratios.append(took[1] / took["independent"])
            same = same and np.array_equal(results[1], results[args.workers])
    for proc in independents:
        proc.join()
    total = args.batch * args.repeats
    print(
        f"{total} evaluations of {args.window:g} s per setting, batches of {args.batch}, "
        f"{settings.sim.physics_step * 1000:g} ms physics step"
    )
    print("| evaluated by | wall s | evaluations / s |")
    print("|---|---|---|")
    names = {
        1: "workers=1",
        args.workers: f"workers={args.workers}",
        "independent": f"{args.workers} independent processes (the machine's ceiling)",
    }
    for n, sec in seconds.items():
        print(f"| {names[n]} | {sec:.2f} | {total / sec:.2f} |")
    print(
        f"speed-up with {args.workers} workers: {seconds[1] / seconds[args.workers]:.2f}x "
        f"(totals); per round: median {np.median(round_ratios):.2f}x, "
        f"range {min(round_ratios):.2f}-{max(round_ratios):.2f}x"
    )
    print(
        f"ceiling, {args.workers} independent processes: "
        f"{seconds[1] / seconds['independent']:.2f}x (totals); per round: median "
        f"{np.median(ceiling_ratios):.2f}x, range {min(ceiling_ratios):.2f}-"
        f"{max(ceiling_ratios):.2f}x"
    )
    print(f"fitness bit-identical between 1 and {args.workers} workers: {same}")


if __name__ == "__main__":
    main()
