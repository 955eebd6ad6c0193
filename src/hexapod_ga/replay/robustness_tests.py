"""Is a best gait real? Re-simulate a run's best gait after evolution under changed conditions.

    python -m hexapod_ga.robustness RUN_DIR

Evolved gaits exploit their simulator. This test takes a complete run's best gait (``best.json``'s
genome) and simulates it again with the run's own settings (rebuilt from ``manifest.json`` as
``hexapod_ga.replay.best_gait`` does, its fitness included), each time changing one thing:

==================  =======================  =================================================
family              test                     what changes
==================  =======================  =================================================
``own settings``    ``own``                  nothing: a check that best.json's fitness is
                                             reproduced (fraction kept 1 exactly)
``finer step``      ``physics-1ms``          the physics step of the settings studies'
                                             reference, 1 ms, same engine (PyBullet
                                             ``sim.physics_step``; MuJoCo ``sim.mujoco.timestep``)
``other engine``    ``engine-mujoco`` or     the other engine at its defaults: its physics
                    ``engine-pybullet``      settings from ``SimConfig``/``MujocoConfig``; the
                                             run's window, control step, settling and friction
``leg failed``      ``fail-RM-locked``, ...  each leg but the run's disabled one failed after
                                             evolution, one at a time, ``locked`` and ``limp``;
                                             the run's disabled leg stays disabled in its mode,
                                             and a leg that failed mid-run stays failed
``friction``        ``friction-0.7``,        ground (and foot) friction ``sim.friction``
                    ``friction-1.3``         instead of the run's (1.0)
==================  =======================  =================================================

It writes ``robustness.parquet`` into the run folder (atomically, ``hexapod_ga.runfolder``): one
row per test, in the order above (17 rows for a run with all legs working, 15 with a leg
disabled):

=================  ===========================================================================
column             what
=================  ===========================================================================
``engine``         the run's engine (the test's may differ: ``setting``)
``fitness_name``   the run's fitness (``fitness.name``: ``paper``, ``walking``), used by every
                   test
``scale``,         the run's wildcards (``ablate``: ``"none"`` or the disabled leg, ``"0"``-
``strategy``,      ``"5"``)
``ablate``,
``seed``
``test``           the test's name (table above)
``family``         its family
``setting``        what it changed, as config overrides (``sim.physics_step=0.001``;
                   ``failed=RM:limp``); empty for ``own``
``fitness``        the test's fitness (m)
``own_fitness``    the gait's own fitness, best.json's (m)
``fraction_kept``  ``fitness / own_fitness``; NaN when the own fitness is not positive
=================  ===========================================================================

The tests and their settings are pure functions of the run's ``EvaluationSettings``
(:func:`robustness_tests`); :func:`evaluate_tests` simulates them, one simulator per distinct
physics set-up (the leg tests share the run's own), and logs each test as it goes. Everything
is deterministic: the same run folder and code give the same bytes.

The command is one short job per run, so its start counts: it imports neither pandas (0.3 s;
the table is built from Arrow buffers, ``atomic.arrow_table``) nor Hydra.
"""

from __future__ import annotations

import logging
import math
import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa

from hexapod_ga.config.settings import AblateMode, Engine, MujocoConfig, SimConfig
from hexapod_ga.evaluate.gait_evaluator import (
    EvaluationSettings,
    GaitEvaluator,
    validate_genome,
)
from hexapod_ga.replay.finished_run import check_outputs, read_run
from hexapod_ga.runfolder import atomic, layout

log = logging.getLogger("hexapod_ga.replay.robustness_tests")

OUTPUT = layout.ROBUSTNESS
OWN, FINER_STEP, OTHER_ENGINE, LEG_FAILED, FRICTION = (
    "own settings",
    "finer step",
    "other engine",
    "leg failed",
    "friction",
)
FAMILIES: tuple[str, ...] = (FINER_STEP, OTHER_ENGINE, LEG_FAILED, FRICTION)  # the report's
REFERENCE_STEP = 0.001  # s: the physics step both settings studies compare against
FAILED_MODES: tuple[AblateMode, ...] = (AblateMode.locked, AblateMode.limp)
FRICTIONS: tuple[float, ...] = (0.7, 1.3)
# robustness.parquet's columns and their types (the strings large_string, as pandas wrote them)
SCHEMA = pa.schema(
    [
        ("engine", pa.large_string()),
        ("fitness_name", pa.large_string()),
        ("scale", pa.large_string()),
        ("strategy", pa.large_string()),
        ("ablate", pa.large_string()),
        ("seed", pa.int64()),
        ("test", pa.large_string()),
        ("family", pa.large_string()),
        ("setting", pa.large_string()),
        ("fitness", pa.float64()),
        ("own_fitness", pa.float64()),
        ("fraction_kept", pa.float64()),
    ]
)
COLUMNS = tuple(SCHEMA.names)
IDENTITY = COLUMNS[:6]  # the run's: the same in every row (layout.IDENTITY_COLUMNS)


@dataclass(frozen=True)
class RobustnessTest:
    """One re-simulation of the best gait.

    Attributes:
        name: e.g. ``physics-1ms``, ``engine-mujoco``, ``fail-RM-locked``, ``friction-0.7``.
        family: one of ``own settings`` and :data:`FAMILIES`.
        setting: what changed from the run's settings, as ``key=value`` overrides.
        settings: the whole settings of the evaluation.
    """

    name: str
    family: str
    setting: str
    settings: EvaluationSettings


# -- the tests: pure functions of the run's settings ----------------------------------------
def own_test(settings: EvaluationSettings) -> RobustnessTest:
    """The run's own settings, unchanged: reproduces best.json's fitness."""
    return RobustnessTest("own", OWN, "", settings)


def finer_step_test(settings: EvaluationSettings) -> RobustnessTest:
    """The reference physics step, 1 ms, in the run's own engine."""
    sim = settings.sim
    if Engine(sim.engine) is Engine.mujoco:
        sim = replace(sim, mujoco=replace(sim.mujoco, timestep=REFERENCE_STEP))
        key = "sim.mujoco.timestep"
    else:
        sim = replace(sim, physics_step=REFERENCE_STEP)
        key = "sim.physics_step"
    return RobustnessTest(
        "physics-1ms", FINER_STEP, f"{key}={REFERENCE_STEP:g}", _with(settings, sim)
    )


def other_engine_test(settings: EvaluationSettings) -> RobustnessTest:
    """The other engine at its default physics; the run's window, control step, settling and
    friction kept (and, like every test, its controller, fitness and disabled leg)."""
    own = settings.sim
    other = Engine.mujoco if Engine(own.engine) is Engine.pybullet else Engine.pybullet
    sim = SimConfig(
        engine=other,
        control_step=own.control_step,
        window=own.window,
        settle_steps=own.settle_steps,
        friction=own.friction,
        mujoco=MujocoConfig(),
    )
    return RobustnessTest(
        f"engine-{other.value}", OTHER_ENGINE, f"sim.engine={other.value}", _with(settings, sim)
    )


def failed_leg_tests(settings: EvaluationSettings) -> list[RobustnessTest]:
    """Each leg but the disabled one failed, one at a time, in each of :data:`FAILED_MODES`; in
    a run whose leg failed mid-way (``settings.failed``), each other leg on top of it."""
    tests = []
    mantis = settings.mantis
    out = {settings.ablate, *(leg for leg, _ in settings.failed)}
    for leg in range(mantis.legs):
        if leg in out:
            continue
        for mode in FAILED_MODES:
            name = mantis.leg_names[leg]
            tests.append(
                RobustnessTest(
                    f"fail-{name}-{mode.value}",
                    LEG_FAILED,
                    f"failed={name}:{mode.value}",
                    replace(settings, failed=(*settings.failed, (leg, mode))),
                )
            )
    return tests


def friction_tests(settings: EvaluationSettings) -> list[RobustnessTest]:
    """Ground and foot friction at each of :data:`FRICTIONS` instead of the run's."""
    return [
        RobustnessTest(
            f"friction-{mu:g}",
            FRICTION,
            f"sim.friction={mu:g}",
            _with(settings, replace(settings.sim, friction=mu)),
        )
        for mu in FRICTIONS
    ]


def robustness_tests(settings: EvaluationSettings) -> list[RobustnessTest]:
    """Every test of a run with these settings, in the order of the module's table."""
    return [
        own_test(settings),
        finer_step_test(settings),
        other_engine_test(settings),
        *failed_leg_tests(settings),
        *friction_tests(settings),
    ]


def _with(settings: EvaluationSettings, sim: SimConfig) -> EvaluationSettings:
    return replace(settings, sim=sim)


# -- simulation -----------------------------------------------------------------------------
def evaluate_tests(
    genome: np.ndarray,
    tests: Sequence[RobustnessTest],
    report: Callable[[int, RobustnessTest, float, float], None] | None = None,
) -> list[float]:
    """The fitness (m) of the genome under each test, in the tests' order.

    Tests that share a physics set-up (``settings.sim``) share one simulator: it is reset to its
    saved standing state before every evaluation, so the result equals that of a fresh
    ``GaitEvaluator(test.settings).fitness(genome)``, bit for bit.

    Args:
        genome: (N, 3, 3) the gait.
        tests: the tests.
        report: called after each test with its index in ``tests``, the test, its fitness (m)
            and the seconds it took (including its simulator's start, if it opened one). Tests
            run grouped by simulator, so not in the order given.
    """
    if tests:
        genome = validate_genome(genome, tests[0].settings.mantis)
    fitnesses: dict[int, float] = {}
    groups: list[tuple[SimConfig, list[int]]] = []  # SimConfig is mutable, so not hashable
    for i, test in enumerate(tests):
        for sim, indices in groups:
            if sim == test.settings.sim:
                indices.append(i)
                break
        else:
            groups.append((test.settings.sim, [i]))
    for _, indices in groups:
        start = time.perf_counter()
        with GaitEvaluator(tests[indices[0]].settings) as evaluator:
            for i in indices:
                # the same physics: only the plan's settings (failed legs) differ
                evaluator.settings = tests[i].settings
                fitnesses[i] = evaluator.fitness(genome)
                now = time.perf_counter()
                if report is not None:
                    report(i, tests[i], fitnesses[i], now - start)
                start = now
    return [fitnesses[i] for i in range(len(tests))]


# -- the run folder ---------------------------------------------------------------------------
def fraction_kept(fitness: float, own_fitness: float) -> float:
    """``fitness / own_fitness``; NaN when the own fitness is not positive (nothing to keep)."""
    if not own_fitness > 0:
        return math.nan
    return fitness / own_fitness


def robustness_table(
    identity: dict[str, Any],
    own_fitness: float,
    tests: Sequence[RobustnessTest],
    fitnesses: Sequence[float],
) -> pa.Table:
    """The ``robustness.parquet`` table: one row per test (columns in the module's table)."""
    rows = [
        {
            **identity,
            "test": test.name,
            "family": test.family,
            "setting": test.setting,
            "fitness": float(fitness),
            "own_fitness": float(own_fitness),
            "fraction_kept": fraction_kept(float(fitness), float(own_fitness)),
        }
        for test, fitness in zip(tests, fitnesses, strict=True)
    ]
    return atomic.arrow_table({name: [row[name] for row in rows] for name in COLUMNS}, SCHEMA)


def median_kept(table: pa.Table) -> float:
    """The median fraction kept of a table's tests but ``own``, NaN ones left out (as pandas's
    ``median``); NaN if none is left."""
    kept = [
        value
        for family, value in zip(
            table["family"].to_pylist(), table["fraction_kept"].to_pylist(), strict=True
        )
        if family != OWN and value is not None and not math.isnan(value)
    ]
    return statistics.median(kept) if kept else math.nan


def robustness_of_run(run_dir: Path | str) -> pa.Table:
    """Every test of a run folder's best gait, logged as it goes; the ``robustness.parquet``
    table (not written)."""
    run = read_run(run_dir)
    check_outputs(run_dir, (OUTPUT,))  # before a test is simulated
    tests = robustness_tests(run.settings)
    log.info("%s: %d tests of the best gait (fitness %r m)", run_dir, len(tests), run.own_fitness)

    done = 0

    def report(i: int, test: RobustnessTest, fitness: float, seconds: float) -> None:
        nonlocal done
        done += 1
        log.info(
            "[%d/%d] %-16s %-28s %8.3f m  kept %.3f  (%.1f s)",
            done,
            len(tests),
            test.name,
            test.setting or "(own settings)",
            fitness,
            fraction_kept(fitness, run.own_fitness),
            seconds,
        )

    fitnesses = evaluate_tests(run.genome, tests, report)
    own = fitnesses[0]
    if np.float64(own).tobytes() != np.float64(run.own_fitness).tobytes():
        log.warning(
            "the own settings give %r m, not best.json's %r: this code, model or engine does "
            "not reproduce the run; fractions are of best.json's fitness",
            own,
            run.own_fitness,
        )
    return robustness_table(layout.run_identity(run.config), run.own_fitness, tests, fitnesses)
