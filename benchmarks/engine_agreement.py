"""Do PyBullet and MuJoCo agree on which gaits walk? The two engines side by side.

Evaluates the reference tripod and ``--random`` seeded random genomes (drawn as the GA's initial
population is) under both engines at their default settings, for the paper's 20 s window, and
prints each gait's fitness in both, Spearman's rank correlation between the engines and the
tripod's distance ratio (MuJoCo / PyBullet).

Then it looks for the cause of what disagrees:
- sensitivity: how much each engine's fitness moves when every gait's first phase is nudged by
  1e-7 rad (a chaotic gait's distance is not a property of the gait, and no engine can agree
  with another better than each agrees with itself);
- the velocity cap: how often Webots' 10 rad/s cap on the commanded velocity would bind;
- variants: MuJoCo with one setting changed at a time (the motor law's stiffness, rotor inertia,
  the contact model, friction), each with its rho against PyBullet, to see which part of the
  model the disagreement comes from.

Run: ``python benchmarks/engine_agreement.py [--random 50] [--no-variants]`` (about 10 minutes).
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np
from common import benchmark_gaits, benchmark_parser
from scipy.stats import spearmanr

from hexapod_ga.config import robot
from hexapod_ga.config.settings import Engine, MujocoCone, SimConfig
from hexapod_ga.config.usage import integer
from hexapod_ga.evaluate.gait_evaluator import EvaluationSettings, GaitEvaluator

NUDGE = 1e-7  # rad, added to every gait's first phase for the sensitivity check
MUJOCO = replace(SimConfig(), engine=Engine.mujoco)
VARIANTS = [  # (what changes, MuJoCo's settings with that change)
    ("servo kv 1000 (softer)", {"motor_damping": 1000.0}),
    ("servo kv 10000 (stiffer)", {"motor_damping": 10000.0}),
    ("no rotor inertia (armature 0)", {"armature": 0.0}),
    ("stiffer contact (10 ms)", {"contact_timeconst": 0.01}),
    ("elliptic friction cone", {"cone": MujocoCone.elliptic}),
]


def evaluate(sim: SimConfig, gaits: list[np.ndarray]) -> tuple[np.ndarray, float]:
    """Fitness of every gait under ``sim``, and CPU seconds per evaluation."""
    with GaitEvaluator(EvaluationSettings(sim=sim)) as evaluator:
        start = time.process_time()
        values = np.array([evaluator.fitness(genome) for genome in gaits])
        return values, (time.process_time() - start) / len(gaits)


def over_velocity_cap(sim: SimConfig, gaits: list[np.ndarray]) -> float:
    """Fraction of (control step, joint) samples whose commanded velocity passes the cap."""
    over, total = 0, 0
    with GaitEvaluator(EvaluationSettings(sim=sim)) as evaluator:
        for genome in gaits:
            traces = evaluator.rollout(genome, record=True)[1].traces
            speed = sim.motor_gain * np.abs(traces.commanded - traces.measured)
            over += int((speed > sim.max_velocity).sum())
            total += speed.size
    return over / total


def nudged(gaits: list[np.ndarray]) -> list[np.ndarray]:
    out = []
    for genome in gaits:
        genome = genome.copy()
        genome[0, 0, robot.PHASE] += NUDGE
        out.append(genome)
    return out


def rho(a: np.ndarray, b: np.ndarray) -> float:
    return float(spearmanr(a, b).statistic)


def main(argv: list[str] | None = None) -> None:
    parser = benchmark_parser(__file__, __doc__)
    parser.add_argument("--random", type=integer(2), default=50, help="number of random genomes")
    parser.add_argument("--no-variants", action="store_true", help="skip the MuJoCo variants")
    args = parser.parse_args(argv)
    named = benchmark_gaits(args.random)
    names, gaits = [n for n, _ in named], [g for _, g in named]

    pybullet, pb_cost = evaluate(SimConfig(), gaits)
    mujoco, mj_cost = evaluate(MUJOCO, gaits)
    print(
        f"{len(gaits)} gaits, 20 s window, each engine at its defaults (src/hexapod_ga/config.py)"
    )
    print()
    print("| gait | PyBullet (m) | MuJoCo (m) |")
    print("|---|---|---|")
    for name, a, b in zip(names, pybullet, mujoco, strict=True):
        print(f"| {name} | {a:.3f} | {b:.3f} |")
    print()
    print(f"Spearman rho, MuJoCo vs PyBullet, {len(gaits)} gaits: {rho(mujoco, pybullet):.3f}")
    print(
        f"Spearman rho over the {args.random} random gaits only: "
        f"{rho(mujoco[1:], pybullet[1:]):.3f}"
    )
    print(
        f"tripod: PyBullet {pybullet[0]:.3f} m, MuJoCo {mujoco[0]:.3f} m, "
        f"ratio {mujoco[0] / pybullet[0]:.3f}"
    )
    print(
        f"median random: PyBullet {np.median(pybullet[1:]):.3f} m, "
        f"MuJoCo {np.median(mujoco[1:]):.3f} m"
    )
    print(f"CPU s / evaluation here: PyBullet {pb_cost:.3f}, MuJoCo {mj_cost:.3f}")

    print()
    print(f"Sensitivity: every gait's first phase nudged by {NUDGE:g} rad")
    print()
    print("| engine | rho(nudged, original) | median abs change (m) | gaits moved > 0.1 m |")
    print("|---|---|---|---|")
    for label, sim, values in (("PyBullet", SimConfig(), pybullet), ("MuJoCo", MUJOCO, mujoco)):
        again, _ = evaluate(sim, nudged(gaits))
        change = np.abs(again - values)
        print(
            f"| {label} | {rho(again, values):.3f} | {np.median(change):.4f} | "
            f"{int((change > 0.1).sum())} of {len(gaits)} |"
        )

    print()
    print(
        "Webots' velocity cap: joint-steps where the commanded velocity, gain x error, passes "
        f"{SimConfig().max_velocity:g} rad/s (MuJoCo does not clip it; PyBullet caps the joint)"
    )
    print()
    for label, sim in (("PyBullet", SimConfig()), ("MuJoCo", MUJOCO)):
        print(f"- {label}: {100 * over_velocity_cap(sim, gaits):.3f} % of joint-steps")

    if args.no_variants:
        return
    print()
    print("MuJoCo variants, one setting changed at a time")
    print()
    print("| MuJoCo variant | rho vs PyBullet | tripod (m) | median random (m) |")
    print("|---|---|---|---|")
    print(
        f"| defaults | {rho(mujoco, pybullet):.3f} | {mujoco[0]:.3f} | "
        f"{np.median(mujoco[1:]):.3f} |"
    )
    for label, change in VARIANTS:
        sim = replace(MUJOCO, mujoco=replace(MUJOCO.mujoco, **change))
        values, _ = evaluate(sim, gaits)
        print(
            f"| {label} | {rho(values, pybullet):.3f} | {values[0]:.3f} | "
            f"{np.median(values[1:]):.3f} |",
            flush=True,
        )
    values, _ = evaluate(replace(MUJOCO, friction=0.7), gaits)
    print(
        f"| friction 0.7 | {rho(values, pybullet):.3f} | {values[0]:.3f} | "
        f"{np.median(values[1:]):.3f} |"
    )


if __name__ == "__main__":
    main()
