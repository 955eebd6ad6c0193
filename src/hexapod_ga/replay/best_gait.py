"""Replay a run's best gait: re-simulate it with traces, check it, record it, measure its gait.

    python -m hexapod_ga.replay RUN_DIR [--open] [--no-check]

Reads ``manifest.json`` (the run's resolved config) and ``best.json`` (the best genome and its
fitness), simulates the genome once more with the run's own settings, its engine
(``sim.engine``) included (``record=True``), and checks
that the replayed fitness equals the logged one bit for bit (JSON round-trips floats exactly); if
it does not, nothing is written and the command exits with status 1 (``--no-check`` writes
anyway and says so). Then it writes, atomically, into the run folder:

=====================  ======================================================================
file                   what
=====================  ======================================================================
``best.rrd``           the rerun recording (``hexapod_ga.replay.recording``): the robot
                       walking, joint
                       angles, foot contacts, the run's fitness curve, a blueprint
``gait.json``          the gait's measures (``hexapod_ga.replay.gait_measures``), the run it
                       belongs to and
                       the fitness check (NaN written as null)
``gait.parquet``       the same as one row: ``engine, scale, strategy, ablate, seed,
                       fitness``, then ``GaitMeasures.to_row()`` columns
``contacts.parquet``   the W x 6 foot contacts: ``step``, ``time`` (s, end of the step), one
                       bool column per leg (``RP`` ... ``LA``)
=====================  ======================================================================

``--open`` then starts the rerun viewer on ``best.rrd``; where it cannot show (no display: on
Linux none of ``DISPLAY``, ``WAYLAND_DISPLAY``, ``WAYLAND_SOCKET`` is set, or the viewer stops
at its start), one line says so and points to ``rerun best.rrd`` on a machine with one, and the
command exits with status 1 (the replay's files are written).
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from hexapod_ga.config import robot
from hexapod_ga.config.settings import Engine, FitnessName, RunConfig, parse_ablate
from hexapod_ga.config.usage import CommandParser
from hexapod_ga.evaluate.gait_evaluator import GaitEvaluator
from hexapod_ga.replay import body_measures, gait_measures
from hexapod_ga.replay.finished_run import (
    RunFolderError,
    check_outputs,
    read_generations,
    read_run,
    refusal,
)
from hexapod_ga.replay.recording import write_recording
from hexapod_ga.replay.viewer_layout import recording_info, run_title
from hexapod_ga.runfolder import atomic, layout
from hexapod_ga.sim import Rollout, Traces
from hexapod_ga.sim.simulator import Ending

RECORDING, GAIT_JSON = layout.RECORDING, layout.GAIT_JSON
GAIT_PARQUET, CONTACTS = layout.GAIT_PARQUET, layout.CONTACTS


def same_bits(a: float, b: float) -> bool:
    """Two fitnesses are the same float, bit for bit (JSON round-trips floats exactly)."""
    return np.float64(a).tobytes() == np.float64(b).tobytes()


@dataclass(frozen=True)
class Replay:
    """One replayed best gait.

    Attributes:
        config: the run's configuration.
        logged_fitness: ``best.json``'s fitness.
        fitness: the replayed fitness.
        rollout: the replayed rollout, with traces.
        measures: the gait's measures.
        body: flight, tilt and whether (and why) it fell.
        generations: the run's ``generations.parquet``, if it has one.
    """

    config: RunConfig
    logged_fitness: float
    fitness: float
    rollout: Rollout
    measures: gait_measures.GaitMeasures
    body: body_measures.BodyMeasures
    generations: pd.DataFrame | None = None  # the run's generations.parquet, for the recording

    @property
    def matches(self) -> bool:
        """Replayed and logged fitness are the same float, bit for bit."""
        return same_bits(self.fitness, self.logged_fitness)

    @property
    def disabled(self) -> int | None:
        return parse_ablate(self.config.ablate)

    @property
    def engine(self) -> str:
        """The physics engine that simulated the run, and so the replay."""
        return Engine(self.config.sim.engine).value

    def identity(self) -> dict[str, Any]:
        """The run's identity (``layout.run_identity``): its wildcards, the fitness's name as
        ``fitness_name`` (``fitness`` is the gait's fitness in m)."""
        return layout.run_identity(self.config)


def replay(run_dir: Path | str) -> Replay:
    """Re-simulate the best gait of a complete run folder with its own settings, with traces.

    The settings, the engine among them, are rebuilt from the manifest's resolved config (a
    manifest from before runs named their engine gets the default, PyBullet, the only engine
    then).
    """
    run = read_run(run_dir)  # RunFolderError if it is not a complete run
    generations = read_generations(run_dir)  # read now: an unreadable one stops the replay here
    check_outputs(run_dir, tuple(layout.REPLAY_FILES.values()))
    cfg, settings, genome = run.config, run.settings, run.genome
    with GaitEvaluator(settings) as evaluator:
        fitness, rollout = evaluator.rollout(genome, record=True)
        fall = rollout
        if settings.stop_rule is None:  # the paper's fitness: would the gait fall?
            walking = replace(cfg.fitness, name=FitnessName.walking)
            fall = evaluator.rollout(genome, fitness=walking)[1]
    measures = gait_measures.analyse_gait(
        rollout.traces.foot_contact,
        settings.sim.control_step,
        settings.controller.frequency,
        disabled=settings.ablate,
    )
    fell = fall.ending.fell
    body = body_measures.BodyMeasures(
        airborne_fraction=body_measures.airborne_fraction(rollout.traces.foot_contact),
        max_tilt_deg=float(body_measures.tilt_deg(rollout.traces.base_orientation).max()),
        ended=rollout.ending.value,
        fell=fell,
        fall_time=fall.end_step * settings.sim.control_step if fell else float("nan"),
        fall_reason=fall.detail if fell else "",
    )
    return Replay(cfg, run.own_fitness, float(fitness), rollout, measures, body, generations)


def contacts_frame(traces: Traces) -> pd.DataFrame:
    """The ``contacts.parquet`` table: step, time (s), one bool column per leg."""
    frame = pd.DataFrame({"step": np.arange(len(traces.time), dtype=np.int64), "time": traces.time})
    for leg, name in enumerate(robot.mantis(traces.foot_contact.shape[1]).leg_names):
        frame[name] = np.asarray(traces.foot_contact[:, leg], dtype=bool)
    return frame


def _json_safe(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, np.generic):
        return _json_safe(value.item())
    return value


def gait_record(result: Replay) -> dict[str, Any]:
    """What ``gait.json`` holds. ``tripods`` are the alternating gait's two sets of legs, under
    their six-legged name at every leg count (as the ``tripod_index`` column)."""
    mantis = robot.mantis(result.config.robot.legs)
    return {
        "run": result.identity(),
        "fitness": result.fitness,
        "logged_fitness": result.logged_fitness,
        "fitness_matches": result.matches,
        "leg_order": list(mantis.leg_names),
        "tripods": [[mantis.leg_names[leg] for leg in legs] for legs in mantis.alternating_sets],
        "definitions": "docs/gaits.md",
        "measures": {k: _json_safe(v) for k, v in result.measures.to_row().items()},
        "body": {k: _json_safe(v) for k, v in result.body.to_row().items()},
    }


def gait_frame(
    identity: dict[str, Any],
    fitness: float,
    measures: gait_measures.GaitMeasures,
    body: body_measures.BodyMeasures,
) -> pd.DataFrame:
    """The ``gait.parquet`` row: the run's wildcards, the fitness, the measures, the body's."""
    row = {**identity, "fitness": float(fitness), **measures.to_row(), **body.to_row()}
    frame = pd.DataFrame([row])
    frame["seed"] = frame["seed"].astype(np.int64)
    return frame


def ending_note(rollout: Rollout, control_step: float) -> str:
    """ ", fell (tilt) at 1.25 s" for an evaluation that ended early; "" otherwise."""
    if rollout.ending is Ending.window:
        return ""
    what = "blew up" if rollout.ending is Ending.unstable else f"fell ({rollout.ending})"
    return f", {what} at {rollout.end_step * control_step:.2f} s"


def write_outputs(run_dir: Path | str, result: Replay) -> dict[str, Path]:
    """Write the recording, the gait's measures and its contacts into the run folder."""
    run_dir = Path(run_dir)
    ident = result.identity()
    paths = {
        "recording": run_dir / RECORDING,
        "gait_json": run_dir / GAIT_JSON,
        "gait_parquet": run_dir / GAIT_PARQUET,
        "contacts": run_dir / CONTACTS,
    }
    cfg = result.config
    write_recording(
        paths["recording"],
        result.rollout,
        # a damaged run's best gait is simulated with its leg failed, as the run scored it
        recording_info(
            cfg,
            result.fitness,
            run_title(cfg),
            damaged=True,
            ending_note=ending_note(result.rollout, cfg.sim.control_step),
        ),
        result.generations,
    )
    atomic.atomic_write_json(paths["gait_json"], gait_record(result))
    atomic.atomic_write_parquet(
        paths["gait_parquet"], gait_frame(ident, result.fitness, result.measures, result.body)
    )
    atomic.atomic_write_parquet(paths["contacts"], contacts_frame(result.rollout.traces))
    return paths


# What the viewer's windowing library (winit) looks for on Linux and the other Unixes; macOS and
# Windows always have a display.
DISPLAY_VARIABLES = ("DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET")
VIEWER_START_SECONDS = 2.0  # how long the viewer is watched for a failed start


def open_viewer(
    path: Path,
    environ: Any = os.environ,
    platform: str = sys.platform,
    command: Sequence[str] | None = None,
) -> str | None:
    """Start the rerun viewer on a recording, detached (it outlives this command); what keeps it
    from showing, or None. ``command`` replaces ``python -m rerun PATH`` (tests)."""
    if platform not in ("darwin", "win32") and not any(environ.get(v) for v in DISPLAY_VARIABLES):
        return f"no display for the rerun viewer (none of {', '.join(DISPLAY_VARIABLES)} is set)"
    viewer = subprocess.Popen(
        list(command or [sys.executable, "-m", "rerun", str(path)]), start_new_session=True
    )
    try:
        code = viewer.wait(VIEWER_START_SECONDS)
    except subprocess.TimeoutExpired:
        return None  # still running: showing
    return None if code == 0 else f"the rerun viewer stopped at its start (exit code {code})"


def opened(program: str, recording: Path, *more: Path) -> bool:
    """``--open``: the viewer on the recordings (one viewer, each a recording of its own), or
    one line on stderr saying why it cannot show and how to open them elsewhere."""
    recordings = (recording, *more)
    problem = open_viewer(recording, command=[sys.executable, "-m", "rerun", *map(str, recordings)])
    names = " ".join(map(str, recordings))
    if problem:
        print(
            f"{program}: --open: {problem}; the replay is written: open its"
            f" recording{'s' if more else ''} with `rerun {names}` on a machine with a display",
            file=sys.stderr,
        )
        return False
    print(f"opened the rerun viewer on {names}")
    return True


def main(argv: Sequence[str] | None = None) -> int:
    parser = CommandParser(
        "hexapod_ga.replay",
        prog="python -m hexapod_ga.replay",
        description=__doc__.split("\n\n")[0],
    )
    parser.add_argument("run_dir", type=Path, help="a complete run folder")
    parser.add_argument("--open", action="store_true", help="open best.rrd in the rerun viewer")
    parser.add_argument(
        "--no-check",
        action="store_true",
        help="write the outputs even if the replayed fitness differs from best.json's",
    )
    args = parser.parse_args(argv)
    try:
        result = replay(args.run_dir)
    except RunFolderError as exc:
        parser.refuse(refusal(args.run_dir, exc))
    fitness, logged = result.fitness, result.logged_fitness
    print(f"replayed {args.run_dir}: fitness {fitness!r} m (best.json {logged!r})")
    if result.matches:
        print("replayed fitness matches the logged best bit for bit")
    else:
        message = (
            f"replayed fitness {fitness!r} differs from best.json's {logged!r} "
            f"(by {fitness - logged:.3g} m): this code, model or {result.engine} "
            "does not reproduce the run"
        )
        if not args.no_check:
            print(
                f"{parser.program}: {message}; nothing written (--no-check writes anyway)",
                file=sys.stderr,
            )
            return 1
        print(f"warning: {message}; writing anyway (--no-check)", file=sys.stderr)
    paths = write_outputs(args.run_dir, result)
    m = result.measures
    b = result.body
    print(
        f"gait: alternation index {m.alternation_index:.3f}, "
        f"mean duty factor {m.mean_duty_factor:.3f}, "
        f"stride frequency {m.gait_stride_frequency:.3f} Hz over {m.duration:g} s; "
        f"all feet in the air {b.airborne_fraction:.0%} of the time, largest tilt "
        f"{b.max_tilt_deg:.0f} deg; "
        + (f"fell at {b.fall_time:.2f} s ({b.fall_reason})" if b.fell else "did not fall")
    )
    for path in paths.values():
        print(f"wrote {path}")
    if args.open and not opened(parser.program, paths["recording"]):
        return 1
    return 0
