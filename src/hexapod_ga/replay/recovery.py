"""A damaged run's recovery as three gaits to look at side by side: before, just after, recovered.

    python -m hexapod_ga.replay.recovery RUN_DIR [--open]

For a complete run whose leg failed mid-run (``docs/damage.md``) it simulates, with traces and
the run's own settings:

===============  =================================================================  ==============
gait             what                                                               its fitness
===============  =================================================================  ==============
``before``       the best gait when the leg failed, with the leg working            ``before``
``at_damage``    the same gait with the leg failed: what the robot had just after   ``rescored``
``recovered``    the run's best gait at its end, with the leg failed                ``fitness``
===============  =================================================================  ==============

and checks each replayed fitness against ``best.json``'s (the last column: its ``damage`` entry's
and its own) bit for bit; if one differs nothing is written and the command exits with status 1.
Then it writes into the run folder, atomically, a recording of each (``recovery-1-before.rrd``,
``recovery-2-at-damage.rrd``, ``recovery-3-recovered.rrd``: open them together with ``rerun
RUN_DIR/recovery-*.rrd`` and switch between them in the viewer's recordings panel) and
``recovery.json``: each gait's fitness, how its evaluation ended and its gait measures (duty factor,
touchdowns and stride frequency per leg, the tripod index), and which legs changed: per leg, the
largest change of its nine numbers from ``before`` to ``recovered``, as a fraction of the largest
change that number can have (its range; for a phase, pi, the farthest two phases lie apart).
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from hexapod_ga.config import robot
from hexapod_ga.config.settings import AblateMode, RunConfig, parse_ablate
from hexapod_ga.config.usage import CommandParser, UsageError
from hexapod_ga.evaluate.gait_evaluator import GaitEvaluator, evaluation_settings, validate_genome
from hexapod_ga.replay import gait_measures
from hexapod_ga.replay.best_gait import ending_note, opened, same_bits
from hexapod_ga.replay.finished_run import (
    RunFolderError,
    check_outputs,
    read_generations,
    read_run,
    refusal,
)
from hexapod_ga.replay.recording import write_recording
from hexapod_ga.replay.viewer_layout import recording_info, run_title
from hexapod_ga.runfolder import atomic, contents, layout, schemas
from hexapod_ga.sim import Rollout

GAITS = ("before", "at_damage", "recovered")
RECORDINGS, RECORD = layout.RECOVERY_RECORDINGS, layout.RECOVERY
ALLOWED = "a complete run folder whose leg failed mid-run"
TITLES = {
    "before": "before the damage",
    "at_damage": "just after the damage",
    "recovered": "recovered",
}


class NoDamage(RunFolderError):
    """The run folder is a complete run whose leg did not fail."""


@dataclass(frozen=True)
class RecoveryGait:
    """One of the three gaits: its genome, whether the leg was failed, its fitness, its rollout."""

    name: str
    genome: np.ndarray
    damaged: bool
    logged_fitness: float
    fitness: float
    rollout: Rollout

    @property
    def matches(self) -> bool:
        return same_bits(self.fitness, self.logged_fitness)


@dataclass(frozen=True)
class Recovery:
    """A damaged run's three gaits; where its leg failed is its config's ``damage``."""

    config: RunConfig
    gaits: dict[str, RecoveryGait]
    generations: pd.DataFrame | None = None  # the run's, for the recordings' fitness curve

    @property
    def leg(self) -> int:
        return int(self.config.damage.leg)

    @property
    def at(self) -> int:
        return int(self.config.damage.at)

    @property
    def mode(self) -> str:
        return AblateMode(self.config.damage.mode).value


def recovery(run_dir: Path | str) -> Recovery:
    """Simulate a complete damaged run's three gaits; RunFolderError for a folder that is not
    one."""
    run = read_run(run_dir)
    cfg = run.config
    if str(cfg.damage.leg) == "none":
        raise NoDamage("its damage.leg is none")
    try:
        best = contents.read_json(Path(run_dir) / layout.BEST, schemas.DAMAGED_BEST)
        before = np.asarray(best["damage"]["before"]["genome"], dtype=float)
        before = validate_genome(before, run.settings.mantis)
    except (atomic.UnreadableRunFile, ValueError) as exc:
        raise RunFolderError(str(exc).splitlines()[0]) from None
    generations = read_generations(run_dir)
    check_outputs(run_dir, (*RECORDINGS.values(), RECORD))
    damage = best["damage"]
    asked = {
        "before": (before, False, damage["before"]["fitness"]),
        "at_damage": (before, True, damage["rescored"]["fitness"]),
        "recovered": (run.genome, True, run.own_fitness),
    }
    gaits = {}
    for damaged in (False, True):
        with GaitEvaluator(evaluation_settings(cfg, damaged)) as evaluator:
            for name, (genome, failed, logged) in asked.items():
                if failed is damaged:
                    fitness, rollout = evaluator.rollout(genome, record=True)
                    gaits[name] = RecoveryGait(
                        name, genome, damaged, float(logged), float(fitness), rollout
                    )
    return Recovery(cfg, gaits, generations)


def leg_changes(before: np.ndarray, after: np.ndarray) -> np.ndarray:
    """Per leg, the largest change of its nine numbers from ``before`` to ``after`` (both
    ``(legs, 3, 3)``), as a fraction of the largest change each can have: its range, and for a
    phase pi (its circular difference)."""
    low, high = robot.chromosome_bounds()
    largest = high - low
    largest[:, robot.PHASE] = np.pi
    change = np.abs(np.asarray(after, dtype=float) - np.asarray(before, dtype=float))
    phase = change[..., robot.PHASE]
    change[..., robot.PHASE] = np.minimum(phase, robot.TWO_PI - phase)
    return (change / largest).reshape(len(change), -1).max(axis=1)


def gait_entry(gait: RecoveryGait, cfg: RunConfig) -> dict[str, Any]:
    """What ``recovery.json`` says of one gait."""
    mantis = robot.mantis(cfg.robot.legs)
    traces, step = gait.rollout.traces, cfg.sim.control_step
    measures = gait_measures.analyse_gait(
        traces.foot_contact, step, cfg.controller.frequency, disabled=parse_ablate(cfg.ablate)
    )

    def per_leg(values: np.ndarray) -> dict[str, float | None]:
        return {
            name: (float(value) if np.isfinite(value) else None)
            for name, value in zip(mantis.leg_names, values, strict=True)
        }

    index = measures.alternation_index
    return {
        "leg_failed": gait.damaged,
        "fitness": gait.fitness,
        "logged_fitness": gait.logged_fitness,
        "fitness_matches": gait.matches,
        "ended": gait.rollout.ending.value,
        "seconds": gait.rollout.end_step * step,
        "tripod_index": float(index) if np.isfinite(index) else None,
        "duty_factor": per_leg(measures.duty_factor),
        "touchdowns": per_leg(measures.touchdowns.astype(float)),
        "stride_frequency": per_leg(measures.stride_frequency),
    }


def recovery_record(result: Recovery) -> dict[str, Any]:
    """``recovery.json``: the run, the damage, the three gaits, each leg's change."""
    cfg = result.config
    mantis = robot.mantis(cfg.robot.legs)
    before, recovered = result.gaits["before"], result.gaits["recovered"]
    changes = leg_changes(before.genome, recovered.genome)
    return {
        "run": layout.run_identity(cfg),
        "damage": {"leg": result.leg, "at": result.at, "mode": result.mode},
        "gaits": {name: gait_entry(result.gaits[name], cfg) for name in GAITS},
        "leg_change": {
            name: float(value) for name, value in zip(mantis.leg_names, changes, strict=True)
        },
        "definitions": "docs/damage.md",
    }


def write_recovery(run_dir: Path | str, result: Recovery) -> dict[str, Path]:
    """The three recordings and ``recovery.json``, written atomically into the run folder."""
    run_dir, cfg = Path(run_dir), result.config
    leg = robot.mantis(cfg.robot.legs).leg_label(result.leg)
    paths = {}
    for name in GAITS:
        gait = result.gaits[name]
        title = f"{run_title(cfg)}, {TITLES[name]} ({leg} {result.mode} at {result.at})"
        note = ending_note(gait.rollout, cfg.sim.control_step)
        info = recording_info(cfg, gait.fitness, title, gait.damaged, note)
        paths[name] = write_recording(
            run_dir / RECORDINGS[name], gait.rollout, info, result.generations
        )
    paths["record"] = run_dir / RECORD
    atomic.atomic_write_json(paths["record"], recovery_record(result))
    return paths


def main(argv: Sequence[str] | None = None) -> int:
    parser = CommandParser(
        "hexapod_ga.replay.recovery",
        prog="python -m hexapod_ga.replay.recovery",
        description=__doc__.split("\n\n")[0],
    )
    parser.add_argument("run_dir", type=Path, help="a complete run folder whose leg failed")
    parser.add_argument("--open", action="store_true", help="open the recordings in rerun")
    args = parser.parse_args(argv)
    try:
        result = recovery(args.run_dir)
    except NoDamage as exc:
        parser.refuse(UsageError("RUN_DIR", args.run_dir, f"{ALLOWED} ({exc})"))
    except RunFolderError as exc:
        parser.refuse(refusal(args.run_dir, exc))
    for name in GAITS:
        gait = result.gaits[name]
        print(
            f"{TITLES[name]}: {gait.fitness!r} m (best.json {gait.logged_fitness!r})"
            + ending_note(gait.rollout, result.config.sim.control_step)
        )
    wrong = [TITLES[name] for name in GAITS if not result.gaits[name].matches]
    if wrong:
        print(
            f"{parser.program}: the replayed fitness differs from best.json's for "
            f"{', '.join(wrong)}: this code, model or engine does not reproduce the run; "
            "nothing written",
            file=sys.stderr,
        )
        return 1
    paths = write_recovery(args.run_dir, result)
    for path in paths.values():
        print(f"wrote {path}")
    if args.open and not opened(parser.program, *(paths[name] for name in GAITS)):
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
