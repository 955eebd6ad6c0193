"""Mirror symmetry: a gait with leg k disabled against its mirror image with the mirror of k
disabled, the largest differences of fitness and end position (``hexapod_ga.config.mirror``).

For the reference tripod and ``--random`` seeded random gaits (the GA's initial distribution),
each disabled leg k (none, 0 to N-1) and each setting, it evaluates the gait with leg k disabled
and ``mirror_genome(gait)`` with ``mirror_leg(k)`` disabled, and prints a markdown table per
setting: both fitnesses and their difference (absolute, m, and relative to the larger), both end
displacements from the window's start (x forward, y left, m: y should flip its sign, so the
table shows |y + y'|) and both counts of window steps simulated (a fall ends a walking
evaluation). Then the largest differences, for the reference gait and for the random gaits.

Settings, composed as ``python -m hexapod_ga`` composes them (window and paper by default):
  window: scale=window fitness=walking (20 s window, 8 ms physics step, the walking fitness)
  paper:  scale=paper fitness=paper    (20 s window, 8 ms physics step, the paper's fitness)
  study:  scale=study fitness=walking  (4.16 s window, 8 ms, walking: tests/evaluate/test_mirror.py)

Run: ``python benchmarks/mirror_symmetry.py [--random 20] [--settings window paper study]
[--window S] [--physics-step S] [--solver-iterations N] [--legs 6]`` (2 x (N + 1) evaluations
per gait and setting; the physics options override every setting's, checked as the run's
config checks them).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np
from common import WINDOW, benchmark_gaits, benchmark_parser

from hexapod_ga.config import robot
from hexapod_ga.config.mirror import MIRROR_SIGN, mirror_genome, mirror_leg, mirror_legs
from hexapod_ga.config.usage import UsageError, integer, one_of
from hexapod_ga.evaluate.gait_evaluator import (
    EvaluationSettings,
    GaitEvaluator,
    evaluation_settings,
)
from hexapod_ga.evolve.compose import compose_config, to_run_config

SETTINGS = {
    "window": ["scale=window", "fitness=walking"],
    "paper": ["scale=paper", "fitness=paper"],
    "study": ["scale=study", "fitness=walking"],
}
DEFAULT_SETTINGS = ["window", "paper"]


@dataclass(frozen=True)
class Outcome:
    """One evaluation: fitness (m), end displacement from the window's start (m), steps."""

    fitness: float
    x: float
    y: float
    steps: int


def outcome(evaluator: GaitEvaluator, genome: np.ndarray) -> Outcome:
    fitness, rollout = evaluator.rollout(genome)
    x, y = rollout.gps[-1, :2] - rollout.gps[0, :2]
    return Outcome(fitness, float(x), float(y), rollout.end_step)


def relative(a: float, b: float) -> float:
    """|a - b| relative to the larger of the two (0 when both are 0)."""
    larger = max(abs(a), abs(b))
    return abs(a - b) / larger if larger else 0.0


def standing_asymmetry(evaluator: GaitEvaluator) -> str:
    """How far the saved standing state, where every evaluation starts, is from its own mirror
    image: the body's sideways offset and roll, and the largest joint angle against its mirror's."""
    import pybullet as p  # imported here, once the command line is checked: it prints a banner

    sim, mantis = evaluator.simulator, evaluator.settings.mantis
    sim.reset()
    states = p.getJointStates(sim.robot, sim.joint_ids, physicsClientId=sim.client)
    angles = np.array([state[0] for state in states]).reshape(mantis.legs, -1)
    mirrored = angles[list(mirror_legs(mantis))] * MIRROR_SIGN
    origin, orientation = sim.base_frame()
    roll = p.getEulerFromQuaternion(orientation)[0]
    return (
        f"the standing state: body y {origin[1]:.2e} m, roll {roll:.2e} rad; joints off their "
        f"mirror's by up to {np.abs(angles - mirrored).max():.2e} rad"
    )


def measure(base: EvaluationSettings, gaits) -> list[dict]:
    """Every gait with each leg disabled against its mirror with the mirror leg disabled."""
    mantis = base.mantis
    evaluators: dict[int | None, GaitEvaluator] = {}
    rows = []
    for leg in (None, *range(mantis.legs)):
        for ablate in (leg, mirror_leg(mantis, leg)):
            if ablate not in evaluators:
                evaluators[ablate] = GaitEvaluator(replace(base, ablate=ablate))
        for name, genome in gaits:
            own = outcome(evaluators[leg], genome)
            mirrored = outcome(evaluators[mirror_leg(mantis, leg)], mirror_genome(genome))
            rows.append({"gait": name, "leg": leg, "own": own, "mirror": mirrored})
    for evaluator in evaluators.values():
        evaluator.close()
    return rows


def print_table(rows: list[dict], mantis: robot.Mantis) -> None:
    print(
        "| gait | disabled | mirror disabled | fitness | mirror's | abs diff | rel diff "
        "| x | mirror's x | y | mirror's y | abs(y + y') | steps | mirror's |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for row in rows:
        a, b, leg = row["own"], row["mirror"], row["leg"]
        legs = [
            "none" if k is None else mantis.leg_label(k) for k in (leg, mirror_leg(mantis, leg))
        ]
        print(
            f"| {row['gait']} | {legs[0]} | {legs[1]} | {a.fitness:.4f} | {b.fitness:.4f} "
            f"| {abs(a.fitness - b.fitness):.2e} | {relative(a.fitness, b.fitness):.2e} "
            f"| {a.x:.4f} | {b.x:.4f} | {a.y:.4f} | {b.y:.4f} | {abs(a.y + b.y):.2e} "
            f"| {a.steps} | {b.steps} |"
        )


def print_largest(rows: list[dict], what: str) -> None:
    """The largest differences over ``rows``, each with the pair it comes from."""
    if not rows:
        return

    def worst(key) -> str:
        row = max(rows, key=key)
        leg = "none" if row["leg"] is None else row["leg"]
        return f"{key(row):.2e} ({row['gait']}, disabled {leg})"

    fitness = [abs(r["own"].fitness - r["mirror"].fitness) for r in rows]
    falls = sum(r["own"].steps != r["mirror"].steps for r in rows)
    flips = sum(r["own"].y * r["mirror"].y < 0 for r in rows)
    print(
        f"- {what}, {len(rows)} pairs: largest abs fitness diff "
        f"{worst(lambda r: abs(r['own'].fitness - r['mirror'].fitness))} m, median "
        f"{np.median(fitness):.2e} m; largest rel diff "
        f"{worst(lambda r: relative(r['own'].fitness, r['mirror'].fitness))}; largest abs x diff "
        f"{worst(lambda r: abs(r['own'].x - r['mirror'].x))} m; largest abs(y + y') "
        f"{worst(lambda r: abs(r['own'].y + r['mirror'].y))} m, largest abs y "
        f"{max(abs(r['own'].y) for r in rows):.3f} m; y flips its sign in {flips} of "
        f"{len(rows)}; the steps simulated differ in {falls}"
    )


def main(argv: list[str] | None = None) -> None:
    parser = benchmark_parser(__file__, __doc__)
    parser.add_argument("--random", type=integer(0), default=20, help="random gaits")
    parser.add_argument(
        "--settings", type=one_of(list(SETTINGS)), nargs="+", default=DEFAULT_SETTINGS
    )
    parser.add_argument("--window", type=WINDOW, default=None, help="window (s) of every setting")
    parser.add_argument("--physics-step", type=str, default=None, help="sim.physics_step (s)")
    parser.add_argument("--solver-iterations", type=str, default=None, help="PyBullet's")
    legs = one_of([str(n) for n in robot.LEG_COUNTS])
    parser.add_argument("--legs", type=legs, default=str(robot.SIX_LEGS), help="4, 6 or 8")
    args = parser.parse_args(argv)
    overrides = [f"robot.legs={args.legs}"]
    for key, value in (
        ("sim.window", args.window),
        ("sim.physics_step", args.physics_step),
        ("sim.solver_iterations", args.solver_iterations),
    ):
        if value is not None:
            overrides.append(f"{key}={value}")
    gaits = benchmark_gaits(args.random, legs=int(args.legs))
    for name in args.settings:
        try:
            cfg, _ = to_run_config(compose_config([*SETTINGS[name], *overrides]))
        except UsageError as error:
            parser.refuse(error)
        base = evaluation_settings(cfg)
        started = time.process_time()
        with GaitEvaluator(base) as evaluator:
            standing = standing_asymmetry(evaluator)
        rows = measure(base, gaits)
        print(
            f"\n## {name}: {' '.join([*SETTINGS[name], *overrides])} ({base.sim.window:g} s, "
            f"{base.sim.physics_step * 1000:g} ms, {base.fitness.name} fitness), "
            f"{2 * len(rows)} evaluations in {time.process_time() - started:.0f} CPU s\n"
        )
        print_table(rows, base.mantis)
        print(f"\n- {standing}")
        reference = gaits[0][0]
        print_largest([r for r in rows if r["gait"] == reference], f"the {reference}")
        print_largest([r for r in rows if r["gait"] != reference], "the random gaits")
        print_largest(rows, "all gaits")


if __name__ == "__main__":
    main()
