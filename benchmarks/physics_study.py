"""Which physics settings to simulate with, per engine: cost against fidelity.

Evaluates a fixed set of gaits (the reference tripod and 20 seeded random genomes) for the
paper's 20 s window under a grid of physics settings of one engine, the first row of which is the
engine's reference (its finest setting), and prints for each setting the CPU cost of one
evaluation and how far its fitness values are from the reference's: Spearman's rank correlation
over all gaits (does the GA see the same ranking?) and the tripod's relative error. For MuJoCo it
also prints rho against PyBullet at PyBullet's default settings (the project's reference engine).
The chosen setting is the cheapest whose rho >= 0.95 and whose tripod error <= 5 %, or, where no
coarser setting meets that, says so and names the cheapest meeting a looser rho >= 0.9.

Run: ``python benchmarks/physics_study.py [--engine pybullet|mujoco] [--random 20] [--window 20]``
(PyBullet about 3 minutes on one core, MuJoCo about 1).
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np
from common import WINDOW, benchmark_gaits, benchmark_parser
from scipy.stats import spearmanr

from hexapod_ga.config.settings import Engine, MujocoConfig, MujocoIntegrator, SimConfig
from hexapod_ga.config.usage import integer, one_of
from hexapod_ga.evaluate.gait_evaluator import EvaluationSettings, GaitEvaluator

PYBULLET = [  # (physics step in ms, solver iterations); the first is the reference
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
# (timestep in ms, integrator, solver iterations, contact time constant in ms); the first is the
# reference. The contact time constant must be at least twice the timestep.
MUJOCO = [
    (1, "implicitfast", 50, 20),
    (2, "implicitfast", 50, 20),
    (4, "implicitfast", 50, 20),
    (8, "implicitfast", 50, 20),
    (16, "implicitfast", 50, 40),
    (4, "implicit", 50, 20),
    (4, "rk4", 50, 20),
    (4, "euler", 50, 20),
    (8, "implicitfast", 10, 20),
    (8, "implicitfast", 3, 20),
    (4, "implicitfast", 50, 10),
    (8, "implicitfast", 50, 40),
]
MIN_RHO, LOOSE_RHO, MAX_TRIPOD_ERROR = 0.95, 0.9, 0.05


def pybullet_setting(step_ms: int, iterations: int) -> tuple[str, SimConfig]:
    sim = replace(SimConfig(), physics_step=step_ms / 1000, solver_iterations=iterations)
    return f"{step_ms} ms, {iterations} iterations", sim


def mujoco_setting(step_ms: int, integrator: str, iterations: int, tc_ms: int):
    mj = replace(
        MujocoConfig(),
        timestep=step_ms / 1000,
        integrator=MujocoIntegrator(integrator),
        iterations=iterations,
        contact_timeconst=tc_ms / 1000,
    )
    label = f"{step_ms} ms, {integrator}, {iterations} iterations, contact {tc_ms} ms"
    return label, replace(SimConfig(), engine=Engine.mujoco, mujoco=mj)


def measure(sim: SimConfig, gaits) -> tuple[np.ndarray, float, float]:
    """Fitness of every gait, and wall and CPU seconds per evaluation."""
    with GaitEvaluator(EvaluationSettings(sim=sim)) as evaluator:
        wall, cpu = time.perf_counter(), time.process_time()
        values = np.array([evaluator.fitness(genome) for _, genome in gaits])
        wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    return values, wall / len(gaits), cpu / len(gaits)


def main(argv: list[str] | None = None) -> None:
    parser = benchmark_parser(__file__, __doc__)
    parser.add_argument(
        "--engine", type=one_of([e.value for e in Engine]), default="pybullet", help="the engine"
    )
    parser.add_argument("--random", type=integer(2), default=20, help="number of random genomes")
    parser.add_argument(
        "--window", type=WINDOW, default=20.0, help="evaluation window in s (the paper's: 20)"
    )
    args = parser.parse_args(argv)
    gaits = benchmark_gaits(args.random)
    if args.engine == Engine.pybullet:
        settings = [pybullet_setting(*row) for row in PYBULLET]
        pybullet = None
    else:
        settings = [mujoco_setting(*row) for row in MUJOCO]
        pybullet, _, _ = measure(SimConfig(window=args.window), gaits)
        print(f"  PyBullet at its defaults: tripod {pybullet[0]:.3f} m", flush=True)
    settings = [(label, replace(sim, window=args.window)) for label, sim in settings]
    rows = []
    reference = None
    for label, sim in settings:
        values, wall, cpu = measure(sim, gaits)
        if reference is None:
            reference = values
        rho = float(spearmanr(values, reference).statistic)
        rho_pb = float(spearmanr(values, pybullet).statistic) if pybullet is not None else None
        tripod_error = abs(values[0] - reference[0]) / reference[0]
        rows.append((label, wall, cpu, rho, tripod_error, values, rho_pb))
        print(
            f"  measured {label}: {cpu:.3f} CPU s/evaluation, rho {rho:.3f}, "
            f"tripod {values[0]:.3f} m",
            flush=True,
        )

    def meets(row, min_rho):
        return row[3] >= min_rho and row[4] <= MAX_TRIPOD_ERROR

    coarser = rows[1:]
    strict = [r for r in coarser if meets(r, MIN_RHO)]
    chosen = min(strict or [r for r in coarser if meets(r, LOOSE_RHO)] or rows, key=lambda r: r[2])
    print()
    print(
        f"{args.engine}: {len(gaits)} gaits (reference tripod + {args.random} random), "
        f"{args.window:g} s "
        f"window, 32 ms control; fidelity to the first row ({rows[0][0]})"
    )
    print()
    extra = " Spearman rho vs PyBullet |" if pybullet is not None else ""
    print(
        "| setting | wall s / eval | CPU s / eval | Spearman rho | tripod fitness (m) | "
        f"tripod error | median random (m) |{extra} meets rho >= {MIN_RHO} |"
    )
    print("|---|---|---|---|---|---|---|" + ("---|" if pybullet is not None else "") + "---|")
    for row in rows:
        label, wall, cpu, rho, err, values, rho_pb = row
        mark = " **chosen**" if row is chosen else ""
        pb = f" {rho_pb:.3f} |" if rho_pb is not None else ""
        print(
            f"| {label} | {wall:.3f} | {cpu:.3f} | {rho:.3f} | {values[0]:.3f} | "
            f"{100 * err:.1f} % | {np.median(values[1:]):.3f} |{pb} "
            f"{'yes' if meets(row, MIN_RHO) else 'no'}{mark} |"
        )
    print()
    rule = (
        f"rho >= {MIN_RHO}"
        if strict
        else f"no coarser setting has rho >= {MIN_RHO}; rho >= {LOOSE_RHO}"
    )
    print(f"chosen: {chosen[0]} (cheapest with {rule} and tripod error <= 5 %)")


if __name__ == "__main__":
    main()
