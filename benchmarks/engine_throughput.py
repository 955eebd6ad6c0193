"""Evaluations per core-second of each engine at its settings, side by side in one run.

Three simulators are built once: PyBullet at its defaults, MuJoCo at its defaults, and MuJoCo at
the demo scale's physics (conf/scale/demo.yaml). Each round evaluates the same batch of gaits (the
reference tripod and seeded random genomes, 20 s window) with each in turn, so that the machine's
drift hits all alike, and measures the process's CPU time. Prints evaluations per core-second of
each, and MuJoCo's speed-up over PyBullet: of the totals and the median of the per-round ratios.

Run: ``python benchmarks/engine_throughput.py [--gaits 10] [--repeats 5]``.
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np
from common import benchmark_gaits, benchmark_parser

from hexapod_ga.config.settings import Engine, SimConfig
from hexapod_ga.config.usage import integer
from hexapod_ga.evaluate.gait_evaluator import EvaluationSettings, GaitEvaluator
from hexapod_ga.evolve.compose import compose_config, to_run_config


def demo_physics() -> SimConfig:
    """MuJoCo's physics at the demo scale, as ``conf/scale/demo.yaml`` composes it, 20 s window."""
    cfg, _ = to_run_config(compose_config(["scale=demo", "sim.engine=mujoco"]))
    return replace(cfg.sim, window=SimConfig().window)


def engines() -> dict[str, SimConfig]:
    demo = demo_physics()
    return {
        "PyBullet (defaults)": SimConfig(),
        "MuJoCo (defaults)": replace(SimConfig(), engine=Engine.mujoco),
        f"MuJoCo (demo scale: {demo.mujoco.timestep * 1000:g} ms)": demo,
    }


def main(argv: list[str] | None = None) -> None:
    parser = benchmark_parser(__file__, __doc__)
    parser.add_argument("--gaits", type=integer(1), default=10, help="gaits per round")
    parser.add_argument("--repeats", type=integer(1), default=5, help="rounds")
    args = parser.parse_args(argv)
    genomes = [g for _, g in benchmark_gaits(args.gaits - 1)]
    settings = engines()
    for name, sim in settings.items():
        print(f"  {name}: {sim}", flush=True)
    evaluators = {
        name: GaitEvaluator(EvaluationSettings(sim=sim)) for name, sim in settings.items()
    }
    cpu = {name: [] for name in settings}
    for round_ in range(args.repeats):
        for name, evaluator in evaluators.items():
            start = time.process_time()
            for genome in genomes:
                evaluator.fitness(genome)
            cpu[name].append(time.process_time() - start)
        print(
            f"  round {round_ + 1}: "
            + ", ".join(f"{c[-1] / len(genomes):.3f}" for c in cpu.values())
            + " CPU s/evaluation",
            flush=True,
        )
    for evaluator in evaluators.values():
        evaluator.close()
    names = list(settings)
    reference = np.asarray(cpu[names[0]])
    print()
    print(f"{args.repeats} rounds of {len(genomes)} evaluations of 20 s, one process, interleaved")
    print()
    print(
        "| engine | CPU s / evaluation | evaluations / core-second | vs PyBullet (totals) "
        "| vs PyBullet (median of rounds) |"
    )
    print("|---|---|---|---|---|")
    n = args.repeats * len(genomes)
    for name in names:
        seconds = np.asarray(cpu[name])
        print(
            f"| {name} | {seconds.sum() / n:.3f} | {n / seconds.sum():.2f} | "
            f"{reference.sum() / seconds.sum():.2f}x | {np.median(reference / seconds):.2f}x |"
        )


if __name__ == "__main__":
    main()
