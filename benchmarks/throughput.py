"""What one evaluation costs, next to a bare PyBullet loop doing the same physics.

The project's evaluation (``GaitEvaluator.fitness``: controller, rate limit, simulation, GPS every
step, fitness) against a bare loop over the same URDF and world (the same simulator object, the
same ``restoreState``, the same number of ``stepSimulation`` calls, one
``setJointMotorControlArray`` per control step with the same targets, nothing else). The two are
measured interleaved, gait by gait, in one process, so that machine noise hits both alike; the
ratio is what the project adds. Prints wall and CPU seconds per evaluation and evaluations per
core-second of each loop, as a markdown table, and the ratio project / bare.

Run: ``python benchmarks/throughput.py [--repeats 3] [sim.window overrides as --window S]``.
"""

from __future__ import annotations

import time
from dataclasses import replace

from common import WINDOW, benchmark_gaits, benchmark_parser

from hexapod_ga.config.settings import SimConfig
from hexapod_ga.config.usage import integer
from hexapod_ga.evaluate.gait_evaluator import EvaluationSettings, GaitEvaluator


def bare_loop(evaluator: GaitEvaluator, targets: list[list[float]], forces: list[float]) -> None:
    # imported here, once the command line is checked: PyBullet prints its banner on stderr
    import pybullet as p

    sim = evaluator.simulator
    cid, body, joints = sim.client, sim.robot, sim.joint_ids
    kp, kd = sim._position_gains, sim._velocity_gains
    p.restoreState(stateId=sim.state, physicsClientId=cid)
    for target in targets:
        p.setJointMotorControlArray(
            body,
            joints,
            p.POSITION_CONTROL,
            targetPositions=target,
            forces=forces,
            positionGains=kp,
            velocityGains=kd,
            physicsClientId=cid,
        )
        for _ in range(sim.substeps):
            p.stepSimulation(physicsClientId=cid)


def main(argv: list[str] | None = None) -> None:
    parser = benchmark_parser(__file__, __doc__)
    parser.add_argument("--repeats", type=integer(1), default=3, help="rounds over the gaits")
    parser.add_argument(
        "--random", type=integer(0), default=10, help="random gaits besides the tripod"
    )
    parser.add_argument("--window", type=WINDOW, default=20.0, help="evaluation window (s)")
    args = parser.parse_args(argv)
    sim = replace(SimConfig(), window=args.window)
    gaits = benchmark_gaits(args.random)
    totals = {"project": [0.0, 0.0], "bare": [0.0, 0.0]}
    n = 0
    with GaitEvaluator(EvaluationSettings(sim=sim)) as evaluator:
        plans = [evaluator.plan(genome) for _, genome in gaits]
        for _ in range(args.repeats):
            for (_, genome), plan in zip(gaits, plans, strict=True):
                targets, forces = plan.targets.tolist(), plan.max_torque.tolist()
                w, c = time.perf_counter(), time.process_time()
                evaluator.fitness(genome)
                totals["project"][0] += time.perf_counter() - w
                totals["project"][1] += time.process_time() - c
                w, c = time.perf_counter(), time.process_time()
                bare_loop(evaluator, targets, forces)
                totals["bare"][0] += time.perf_counter() - w
                totals["bare"][1] += time.process_time() - c
                n += 1
    print(
        f"{n} evaluations of {args.window:g} s ({sim.physics_step * 1000:g} ms physics step, "
        f"{sim.solver_iterations} solver iterations), interleaved with as many bare loops"
    )
    print("| loop | wall s / evaluation | CPU s / evaluation | evaluations / s / core |")
    print("|---|---|---|---|")
    for name, (wall, cpu) in totals.items():
        print(f"| {name} | {wall / n:.4f} | {cpu / n:.4f} | {n / cpu:.2f} |")
    ratio_cpu = totals["project"][1] / totals["bare"][1]
    ratio_wall = totals["project"][0] / totals["bare"][0]
    print(f"ratio project / bare: CPU {ratio_cpu:.3f}, wall {ratio_wall:.3f}")


if __name__ == "__main__":
    main()
