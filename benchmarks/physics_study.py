"""Which physics step and solver iterations to simulate with: cost against fidelity.

Evaluates a fixed set of gaits (the reference tripod and 20 seeded random genomes) at physics
steps of 1, 2, 4, 8 and 16 ms (50 solver iterations) and at a few solver-iteration counts, and
prints for each setting the cost of one 20 s evaluation and how far its fitness values are from
the 1 ms / 50-iteration ones: Spearman's rank correlation over all gaits and the tripod's relative
error. The chosen setting is the cheapest whose rho >= 0.95 and whose tripod error <= 5 %.

Run: ``python benchmarks/physics_study.py`` (about 3 minutes on one core).
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace

import numpy as np
from scipy.stats import spearmanr

from benchmarks.common import benchmark_gaits
from hexapod_ga.config import SimConfig
from hexapod_ga.evaluation import EvaluationSettings, GaitEvaluator

SETTINGS = [  # (physics step in ms, solver iterations); the first is the reference
    (1, 50),
    (2, 50),
    (4, 50),
    (8, 50),
    (16, 50),
    (4, 20),
    (8, 20),
    (8, 10),
    (16, 20),
    (16, 10),
]
MIN_RHO, MAX_TRIPOD_ERROR = 0.95, 0.05


def measure(step_ms: int, iterations: int, gaits) -> tuple[np.ndarray, float, float]:
    sim = replace(SimConfig(), physics_step=step_ms / 1000, solver_iterations=iterations)
    with GaitEvaluator(EvaluationSettings(sim=sim)) as evaluator:
        wall, cpu = time.perf_counter(), time.process_time()
        values = np.array([evaluator.fitness(genome) for _, genome in gaits])
        wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    return values, wall / len(gaits), cpu / len(gaits)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--random", type=int, default=20, help="number of random genomes")
    args = parser.parse_args()
    gaits = benchmark_gaits(args.random)
    rows = []
    reference = None
    for step_ms, iterations in SETTINGS:
        values, wall, cpu = measure(step_ms, iterations, gaits)
        if reference is None:
            reference = values
        rho = float(spearmanr(values, reference).statistic)
        tripod_error = abs(values[0] - reference[0]) / reference[0]
        rows.append((step_ms, iterations, wall, cpu, rho, tripod_error, values[0], values))
        print(
            f"  measured {step_ms:>2} ms x {iterations:>2} iterations: {cpu:.3f} CPU s/evaluation, "
            f"rho {rho:.3f}, tripod {values[0]:.3f} m",
            flush=True,
        )
    ok = [r for r in rows if r[4] >= MIN_RHO and r[5] <= MAX_TRIPOD_ERROR]
    chosen = min(ok, key=lambda r: r[3])
    print()
    print(
        f"{len(gaits)} gaits (reference tripod + {args.random} random), 20 s window, 32 ms control"
    )
    print("step, iterations: the cost of one 20 s evaluation and fidelity to 1 ms / 50 iterations")
    print()
    print(
        "| physics step | solver iterations | wall s / eval | CPU s / eval | Spearman rho | "
        "tripod fitness (m) | tripod error | median random (m) | meets both |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for step_ms, it, wall, cpu, rho, err, tripod, values in rows:
        meets = "yes" if rho >= MIN_RHO and err <= MAX_TRIPOD_ERROR else "no"
        mark = " **chosen**" if (step_ms, it) == chosen[:2] else ""
        print(
            f"| {step_ms} ms | {it} | {wall:.3f} | {cpu:.3f} | {rho:.3f} | {tripod:.3f} | "
            f"{100 * err:.1f} % | {np.median(values[1:]):.3f} | {meets}{mark} |"
        )
    print()
    print(
        f"chosen: physics_step={chosen[0] / 1000} s, solver_iterations={chosen[1]} "
        f"(cheapest with rho >= {MIN_RHO} and tripod error <= {100 * MAX_TRIPOD_ERROR:.0f} %)"
    )


if __name__ == "__main__":
    main()
