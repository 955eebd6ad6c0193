"""What the walking fitness costs against the paper's, on the same gaits, side by side.

Each gait is evaluated under the paper's fitness and under the walking fitness in turn, in one
process with one simulator (PyBullet by default), for several rounds, so that machine noise hits
both alike. The walking fitness checks for a fall at every control step (the body's tilt, and the
links touching the ground) and stops the simulation at the first one, so a gait that falls costs
only the steps it used. Prints, per group of gaits (the reference tripod, seeded random genomes,
the best gaits of run folders given with ``--runs``) and in all: evaluations per core-second
under each fitness, their ratio, and the fraction of the window the walking fitness simulated.

Run: ``python benchmarks/walking_cost.py [--rounds 3] [--random 50] [--scale paper|demo]
[--runs data/runs/pybullet/paper/demo/*/*/*]``.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np
from common import benchmark_gaits, benchmark_parser, run_folder

from hexapod_ga.config.settings import FitnessConfig, FitnessName, SimConfig
from hexapod_ga.config.usage import integer, one_of
from hexapod_ga.evaluate.gait_evaluator import EvaluationSettings, GaitEvaluator

SCALES = {  # window (s), PyBullet physics step (s): the paper's defaults and the demo's
    "paper": (20.0, 0.008),
    "demo": (4.16, 0.016),
}
WALKING = FitnessConfig(name=FitnessName.walking)
PAPER = FitnessConfig(name=FitnessName.paper)


def best_gaits(folders: list[Path]) -> list[tuple[str, np.ndarray]]:
    """The best gait of each run folder that holds a ``best.json``."""
    gaits = []
    for folder in folders:
        best = folder / "best.json"
        if best.is_file():
            record = json.loads(best.read_text())
            gaits.append((f"best:{folder}", np.asarray(record["genome"], dtype=float)))
    return gaits


def main(argv: list[str] | None = None) -> int:
    parser = benchmark_parser(__file__, __doc__)
    parser.add_argument("--rounds", type=integer(1), default=3, help="rounds over all gaits (3)")
    parser.add_argument("--random", type=integer(0), default=50, help="seeded random genomes (50)")
    parser.add_argument(
        "--scale", type=one_of(sorted(SCALES)), default="paper", help="window, step"
    )
    parser.add_argument(
        "--engine", type=one_of(["pybullet", "mujoco"]), default="pybullet", help="the engine"
    )
    parser.add_argument(
        "--runs",
        nargs="*",
        type=run_folder("best.json"),
        default=[],
        help="run folders' best gaits",
    )
    args = parser.parse_args(argv)

    window, physics_step = SCALES[args.scale]
    sim = SimConfig(engine=args.engine, window=window, physics_step=physics_step)
    gaits = benchmark_gaits(args.random) + best_gaits(args.runs)
    group = {name: name.split("-")[0].split(":")[0] for name, _ in gaits}
    cpu = {(g, f): 0.0 for g in set(group.values()) | {"all"} for f in ("paper", "walking")}
    count = dict.fromkeys(set(group.values()) | {"all"}, 0)
    steps = dict.fromkeys(set(group.values()) | {"all"}, 0)
    fell = dict.fromkeys(set(group.values()) | {"all"}, 0)
    with GaitEvaluator(EvaluationSettings(sim=sim)) as evaluator:
        window_steps = evaluator.settings.window_steps
        print(
            f"{args.engine}, {window:g} s window, physics step {physics_step * 1000:g} ms: "
            f"{len(gaits)} gaits x {args.rounds} rounds, paper and walking in turn"
        )
        for round_ in range(args.rounds):
            for name, genome in gaits:
                for fitness_name, fitness in (("paper", PAPER), ("walking", WALKING)):
                    start = time.process_time()
                    _, rollout = evaluator.rollout(genome, fitness=fitness)
                    spent = time.process_time() - start
                    for key in (group[name], "all"):
                        cpu[key, fitness_name] += spent
                        if fitness_name == "walking" and round_ == 0:
                            steps[key] += rollout.end_step
                            fell[key] += rollout.ending.fell
                for key in (group[name], "all"):
                    count[key] += round_ == 0
            print(f"round {round_ + 1}/{args.rounds} done", file=sys.stderr)
    print(
        f"{'gaits':>8} {'n':>4} {'fell':>5} {'window used':>12} "
        f"{'paper eval/core-s':>18} {'walking eval/core-s':>20} {'walking/paper':>14}"
    )
    for key in sorted(count, key=lambda k: (k == "all", k)):
        n = count[key] * args.rounds
        paper_rate = n / cpu[key, "paper"]
        walking_rate = n / cpu[key, "walking"]
        print(
            f"{key:>8} {count[key]:>4} {fell[key]:>5} "
            f"{steps[key] / (count[key] * window_steps):>12.1%} "
            f"{paper_rate:>18.2f} {walking_rate:>20.2f} {walking_rate / paper_rate:>13.2f}x"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
