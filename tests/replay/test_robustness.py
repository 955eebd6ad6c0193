"""The post-evolution test of a best gait: its tests and their settings, their fitness (a direct
evaluation's, bit for bit), its command line, and its bad input."""

from __future__ import annotations

import dataclasses
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pytest

from hexapod_ga.config import robot
from hexapod_ga.config.settings import AblateMode, Engine, MujocoConfig, SimConfig
from hexapod_ga.evaluate.gait_evaluator import (
    EvaluationSettings,
    GaitEvaluator,
    evaluation_settings,
)
from hexapod_ga.evolve.compose import compose_config, to_run_config
from hexapod_ga.replay import robustness_command, robustness_tests
from hexapod_ga.runfolder import atomic, layout

LEGS = robot.mantis().leg_names


def run_config(*overrides: str):
    """A run's typed and resolved config, as `python -m hexapod_ga` composes it."""
    return to_run_config(compose_config(["progress=false", *overrides]))


def settings_of(*overrides: str):
    return evaluation_settings(run_config(*overrides)[0])


def by_name(tests) -> dict[str, robustness_tests.RobustnessTest]:
    return {test.name: test for test in tests}


# -- the tests and their settings -------------------------------------------------------------
def test_a_run_with_all_legs_working_gets_17_tests_in_four_families_and_its_own():
    tests = robustness_tests.robustness_tests(settings_of("scale=demo"))
    names = [test.name for test in tests]
    assert names == [
        "own",
        "physics-1ms",
        "engine-mujoco",
        *(f"fail-{leg}-{mode}" for leg in LEGS for mode in ("locked", "limp")),
        "friction-0.7",
        "friction-1.3",
    ]
    families = [test.family for test in tests]
    assert families.count("leg failed") == 12 and families.count("friction") == 2
    assert set(families) == {"own settings", *robustness_tests.FAMILIES}


def test_only_the_named_setting_changes():
    own = settings_of("scale=demo")
    tests = by_name(robustness_tests.robustness_tests(own))
    assert tests["own"].settings == own
    assert tests["physics-1ms"].settings == dataclasses.replace(
        own, sim=dataclasses.replace(own.sim, physics_step=0.001)
    )
    assert tests["physics-1ms"].setting == "sim.physics_step=0.001"
    assert tests["fail-RM-limp"].settings == dataclasses.replace(
        own, failed=((1, AblateMode.limp),)
    )
    assert tests["fail-RM-limp"].setting == "failed=RM:limp"
    for mu in (0.7, 1.3):
        test = tests[f"friction-{mu:g}"]
        assert test.settings == dataclasses.replace(
            own, sim=dataclasses.replace(own.sim, friction=mu)
        )
        assert test.setting == f"sim.friction={mu:g}"


def test_a_run_with_a_disabled_leg_keeps_it_disabled_in_its_mode_and_fails_each_other_leg():
    own = settings_of("scale=demo", "ablate=2", "ablate_mode=limp")
    tests = [t for t in robustness_tests.robustness_tests(own) if t.family == "leg failed"]
    assert [t.name for t in tests] == [
        f"fail-{leg}-{mode}" for leg in LEGS if leg != "RA" for mode in ("locked", "limp")
    ]
    for test in tests:
        assert (test.settings.ablate, test.settings.ablate_mode) == (2, AblateMode.limp)
        ((leg, mode),) = test.settings.failed
        assert test.name == f"fail-{LEGS[leg]}-{mode.value}"
    assert len(robustness_tests.robustness_tests(own)) == 15


def test_the_finer_step_of_a_mujoco_run_is_mujocos_own_timestep():
    own = settings_of("scale=demo", "sim.engine=mujoco")
    test = by_name(robustness_tests.robustness_tests(own))["physics-1ms"]
    assert test.setting == "sim.mujoco.timestep=0.001"
    assert test.settings.sim.mujoco == dataclasses.replace(own.sim.mujoco, timestep=0.001)
    assert test.settings.sim.physics_step == own.sim.physics_step


@pytest.mark.parametrize(("engine", "other"), [("pybullet", "mujoco"), ("mujoco", "pybullet")])
def test_the_other_engine_runs_at_its_defaults_with_the_runs_window_steps_and_friction(
    engine, other
):
    own = settings_of("scale=demo", f"sim.engine={engine}", "sim.friction=0.9")
    test = by_name(robustness_tests.robustness_tests(own))[f"engine-{other}"]
    assert test.family == "other engine" and test.setting == f"sim.engine={other}"
    sim = test.settings.sim
    assert sim == SimConfig(
        engine=Engine(other),
        window=own.sim.window,
        control_step=own.sim.control_step,
        settle_steps=own.sim.settle_steps,
        friction=0.9,
    )
    assert sim.mujoco == MujocoConfig()  # the demo's 8 ms / 40 ms contacts are not kept
    assert test.settings.fitness == own.fitness and test.settings.ablate == own.ablate


def test_every_test_uses_the_runs_own_fitness():
    own = settings_of("scale=smoke", "fitness=walking")
    assert all(t.settings.fitness == own.fitness for t in robustness_tests.robustness_tests(own))


def test_fraction_kept_is_the_ratio_and_nan_without_a_positive_own_fitness():
    assert robustness_tests.fraction_kept(1.5, 2.0) == 0.75
    assert np.isnan(robustness_tests.fraction_kept(1.0, 0.0))


IDENTITY = {
    "engine": "pybullet",
    "fitness_name": "paper",
    "scale": "smoke",
    "strategy": "coev",
    "ablate": "2",
    "seed": 3,
}


@pytest.mark.parametrize("own_fitness", [2.0, 0.0], ids=["kept", "nothing-to-keep"])
def test_the_table_is_the_one_pandas_made_and_its_median_is_pandass(own_fitness):
    """robustness.parquet's columns, types and values as when the table was a DataFrame (a NaN
    fraction kept stored as null), and the command's median fraction kept as pandas's."""
    tests = robustness_tests.robustness_tests(EvaluationSettings(ablate=2))
    fitnesses = np.linspace(-0.5, 2.5, len(tests))
    table = robustness_tests.robustness_table(IDENTITY, own_fitness, tests, fitnesses)
    rows = [
        {
            **IDENTITY,
            "test": test.name,
            "family": test.family,
            "setting": test.setting,
            "fitness": fitness,
            "own_fitness": own_fitness,
            "fraction_kept": robustness_tests.fraction_kept(fitness, own_fitness),
        }
        for test, fitness in zip(tests, fitnesses.tolist(), strict=True)
    ]
    frame = pd.DataFrame(rows, columns=list(robustness_tests.COLUMNS)).astype({"seed": "int64"})
    assert table.equals(pa.Table.from_pandas(frame, preserve_index=False))
    assert table.schema == robustness_tests.SCHEMA
    median = frame[frame["family"] != robustness_tests.OWN]["fraction_kept"].median()
    got = robustness_tests.median_kept(table)
    assert got == median or (math.isnan(got) and math.isnan(median))


# -- the fitness of a test is a direct evaluation's ------------------------------------------
@pytest.mark.slow  # real simulations
@pytest.mark.parametrize("engine", [e.value for e in Engine])
@pytest.mark.sim
def test_each_tests_fitness_equals_a_direct_evaluation_bit_for_bit(engine, random_genomes):
    """At the smoke scale (0.32 s window), a run with leg 2 disabled: every family."""
    own = settings_of("scale=smoke", f"sim.engine={engine}", "ablate=2")
    tests = robustness_tests.robustness_tests(own)
    genome = random_genomes[3]
    got = robustness_tests.evaluate_tests(genome, tests)
    for test, fitness in zip(tests, got, strict=True):
        with GaitEvaluator(test.settings) as evaluator:
            direct = evaluator.fitness(genome)
        assert np.float64(fitness).tobytes() == np.float64(direct).tobytes(), test.name
    # the tests do change the gait's fitness
    assert len(set(got)) > len(tests) // 2


# -- the command line on a run folder ---------------------------------------------------------
def make_run_folder(folder: Path, genome: np.ndarray, *overrides: str) -> Path:
    """A complete run folder as far as the test needs: manifest (resolved config) and best.json
    whose fitness is the genome's under the run's settings."""
    cfg, resolved = run_config(*overrides)
    with GaitEvaluator(evaluation_settings(cfg)) as evaluator:
        fitness = evaluator.fitness(genome)
    folder.mkdir(parents=True)
    atomic.atomic_write_json(folder / layout.MANIFEST, {"status": "complete", "config": resolved})
    atomic.atomic_write_json(folder / layout.BEST, {"fitness": fitness, "genome": genome.tolist()})
    return folder


@pytest.fixture(scope="module")
def tested_run(tmp_path_factory, random_genomes) -> Path:
    folder = tmp_path_factory.mktemp("run") / "run"
    make_run_folder(folder, random_genomes[5], "scale=smoke", "strategy=coev", "ablate=4", "seed=3")
    assert robustness_command.main([str(folder)]) == 0
    return folder


@pytest.mark.slow  # real simulations
@pytest.mark.sim
def test_the_command_writes_one_row_per_test_with_the_runs_identity(tested_run, random_genomes):
    frame = pd.read_parquet(tested_run / layout.ROBUSTNESS)
    assert list(frame.columns) == list(robustness_tests.COLUMNS)
    assert len(frame) == 15
    ident = frame[list(robustness_tests.IDENTITY)].drop_duplicates().to_dict("records")
    assert ident == [
        {
            "engine": "pybullet",
            "fitness_name": "paper",
            "scale": "smoke",
            "strategy": "coev",
            "ablate": "4",
            "seed": 3,
        }
    ]
    best = atomic.read_json(tested_run / layout.BEST)
    assert (frame["own_fitness"] == best["fitness"]).all()
    own = frame[frame["test"] == "own"].iloc[0]
    assert own["fitness"] == best["fitness"] and own["fraction_kept"] == 1.0
    np.testing.assert_array_equal(frame["fraction_kept"], frame["fitness"] / best["fitness"])
    settings = settings_of("scale=smoke", "strategy=coev", "ablate=4", "seed=3")
    direct = robustness_tests.evaluate_tests(
        random_genomes[5], robustness_tests.robustness_tests(settings)
    )
    np.testing.assert_array_equal(frame["fitness"], direct)


@pytest.mark.slow  # real simulations
@pytest.mark.sim
def test_the_command_is_deterministic_and_leaves_no_temporary_file(tested_run, tmp_path):
    first = (tested_run / layout.ROBUSTNESS).read_bytes()
    assert robustness_command.main([str(tested_run)]) == 0
    assert (tested_run / layout.ROBUSTNESS).read_bytes() == first
    assert not [p for p in tested_run.iterdir() if p.name.endswith(".tmp")]


@pytest.mark.slow  # real simulations
@pytest.mark.sim
def test_the_command_logs_each_test_as_it_goes(tested_run, capsys):
    robustness_command.main([str(tested_run)])
    out = capsys.readouterr().out
    assert len(re.findall(r"^\[\d+/15\] ", out, re.M)) == 15
    assert "fail-RM-limp" in out and "wrote " in out


@pytest.mark.sim
def test_the_command_imports_neither_pandas_nor_hydra(tmp_path, random_genomes):
    """pandas took 0.3-0.5 s of a robustness job of 4 s at the demo scale (pyarrow's ``pa.array``
    imports it too): the command reads the run and writes its table without it, and rebuilds the
    run's config without Hydra."""
    folder = make_run_folder(tmp_path / "run", random_genomes[0], "scale=smoke", "ablate=1")
    out = subprocess.run(
        [
            sys.executable,
            "-X",
            "importtime",
            "-m",
            "hexapod_ga.robustness",
            str(folder),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr[-2000:]
    imported = {
        line.rsplit("|", 1)[1].strip()
        for line in out.stderr.splitlines()
        if line.startswith("import time:") and "|" in line
    }
    assert {"hexapod_ga.runfolder", "pyarrow", "mujoco"} <= imported  # the log is read
    assert not {name for name in imported if name.split(".")[0] in ("pandas", "hydra")}
    assert (folder / layout.ROBUSTNESS).is_file()


def _bad(tmp_path: Path, case: str) -> Path:
    folder = tmp_path / "run"
    if case == "missing":
        return folder
    folder.mkdir()
    if case == "no best":
        atomic.atomic_write_json(folder / layout.MANIFEST, {"status": "complete", "config": {}})
    elif case == "running":
        atomic.atomic_write_json(folder / layout.MANIFEST, {"status": "running", "config": {}})
        atomic.atomic_write_json(folder / layout.BEST, {"fitness": 1.0, "genome": []})
    elif case == "bad genome":
        _, resolved = run_config("scale=smoke")
        atomic.atomic_write_json(
            folder / layout.MANIFEST, {"status": "complete", "config": resolved}
        )
        atomic.atomic_write_json(folder / layout.BEST, {"fitness": 1.0, "genome": [[0.0]]})
    return folder


@pytest.mark.parametrize(
    ("case", "reason"),
    [
        ("missing", "no such folder"),
        ("no best", "it has no best.json"),
        ("running", "its manifest's status is 'running', not 'complete'"),
        ("bad genome", "{folder}/best.json is unreadable (genome[0] is [0.0], not a list of 3)"),
    ],
)
def test_bad_input_is_one_line_naming_the_folder_and_exit_2(tmp_path, capsys, case, reason):
    folder = _bad(tmp_path, case)
    with pytest.raises(SystemExit) as exit_:
        robustness_command.main([str(folder)])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith(f"hexapod_ga.robustness: error: RUN_DIR={folder} ")
    assert f"is not allowed: a complete run folder ({reason.format(folder=folder)}" in err
    assert not (folder / layout.ROBUSTNESS).exists()


def test_a_usage_mistake_is_one_line_and_exit_2(capsys):
    with pytest.raises(SystemExit) as exit_:
        robustness_command.main(["a", "b"])
    assert exit_.value.code == 2
    assert capsys.readouterr().err.count("\n") == 1
