"""Bad input gets an error that names the problem: the simulator's, and a user's mistake at every
command (one line, exit code 2, nothing written)."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from omegaconf import OmegaConf
from support.run_folders import files_and_hashes, load_benchmark, make_run_folders

from hexapod_ga.config import robot
from hexapod_ga.config.settings import RunConfig, SimConfig
from hexapod_ga.evaluate.gait_evaluator import EvaluationSettings, GaitEvaluator
from hexapod_ga.sim import open_simulator


def test_genome_of_the_wrong_shape(evaluator):
    with pytest.raises(ValueError, match=r"genome has shape \(6, 9\); expected \(6, 3, 3\)"):
        evaluator.fitness(np.zeros((6, 9)))


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_genome_with_a_non_finite_value(evaluator, bad):
    genome = robot.mantis().standing_genome()
    genome[2, 1, robot.PHASE] = bad
    with pytest.raises(ValueError, match=r"non-finite value .* at RA femur phi"):
        evaluator.fitness(genome)


@pytest.mark.parametrize("leg", [6, -1, 17])
def test_ablated_leg_outside_0_to_5(leg):
    with pytest.raises(ValueError, match=rf"ablate={leg} is not a leg; allowed: none or 0-5"):
        EvaluationSettings(ablate=leg)


def test_ablated_leg_that_is_not_an_integer():
    with pytest.raises(ValueError, match=r"ablate='2' is not a leg; allowed: none or 0-5"):
        EvaluationSettings(ablate="2")


def test_unknown_ablation_mode():
    with pytest.raises(
        ValueError, match=r"ablate_mode='broken' is not known; allowed: locked, limp, lifted"
    ):
        EvaluationSettings(ablate=1, ablate_mode="broken")


@pytest.mark.sim
def test_missing_urdf(tmp_path):
    missing = tmp_path / "nowhere" / "mantis.urdf"
    with pytest.raises(FileNotFoundError, match=r"robot model not found: .*nowhere/mantis.urdf"):
        GaitEvaluator(EvaluationSettings(), urdf_path=missing)


@pytest.mark.sim
def test_physics_step_that_does_not_divide_the_control_step():
    with pytest.raises(ValueError, match=r"sim.physics_step=0.005 must divide"):
        open_simulator(SimConfig(physics_step=0.005))


# -- a user's mistake at every command: one line, KEY=VALUE is not allowed: WHAT IS, exit 2 -----
# Each command is called in-process (its main, with the argv a user would type); what it prints on
# stderr must be exactly one line, its exit code 2, and nothing may be written. The run folders
# the rows name are made without a simulation (support.run_folders).


@pytest.fixture(scope="module")
def run_folders(tmp_path_factory):
    return make_run_folders(tmp_path_factory.mktemp("run-folders"))


def _run(argv):
    from hexapod_ga.evolve import command

    sys.argv = ["hexapod_ga", *argv]
    command.main()


def _benchmark(name):
    def main(argv):
        return load_benchmark(name).main(argv)

    return main


def _doors():
    from hexapod_ga.evolve import reference_gaits
    from hexapod_ga.replay import best_gait, robustness_command
    from hexapod_ga.report.summaries import aggregate
    from hexapod_ga.report.tables import robustness_summary

    return {
        "hexapod_ga": _run,
        "hexapod_ga.replay": best_gait.main,
        "hexapod_ga.robustness": robustness_command.main,
        "hexapod_ga.demo": reference_gaits.main,
        "hexapod_ga.report.summaries.aggregate": aggregate.main,
        "hexapod_ga.report.tables.robustness_summary": robustness_summary.main,
        **{f"benchmarks/{name}.py": _benchmark(name) for name in BENCHMARK_NAMES},
    }


BENCHMARK_NAMES = (
    "throughput",
    "engine_throughput",
    "engine_agreement",
    "parallel",
    "physics_study",
    "walking_cost",
    "reuse",
    "robustness_cost",
    "suite_cost",
    "sweep_cost",
)
TOP_KEYS = ", ".join(OmegaConf.structured(RunConfig).keys())
SIM_KEYS = ", ".join(OmegaConf.structured(SimConfig).keys())
AGGREGATE = [
    "--engine=pybullet",
    "--fitness=paper",
    "--scale=smoke",
    "--curves=c.parquet",
    "--finals=f.parquet",
    "--meta=m.json",
]
ROBUSTNESS_SUMMARY = ["--engine=pybullet", "--scale=smoke", "--summary-out", "r.parquet", "r.json"]
DAMAGED = (
    "{cut}/manifest.json is unreadable (not valid JSON, cut short or overwritten: {damage}); "
    "restore it from a backup, or remove the run folder and run the run again"
)
# (program, argv, the line after "PROGRAM: error: "); {complete}, {half}, {cut} and {empty}
# are run folders: a complete coev run (whose tables are placeholders, not Parquet), a decentralized run killed after its first checkpoint,
# a complete run whose manifest.json is cut short, and an empty folder.
BAD_INPUTS = [
    ("hexapod_ga", ["+foo=1"], f"+foo=1 is not allowed: not a key of the configuration; the keys are {TOP_KEYS}"),
    ("hexapod_ga", ["foo=1"], f"foo=1 is not allowed: not a key of the configuration; the keys are {TOP_KEYS}"),
    ("hexapod_ga", ["sim.foo=1"], f"sim.foo=1 is not allowed: not a key of the configuration; sim's keys are {SIM_KEYS}"),
    ("hexapod_ga", ["hydra.foo=1"], "hydra.foo=1 is not allowed: a key of Hydra's own configuration (Key 'foo' not in 'HydraConf')"),
    ("hexapod_ga", ["+seed=3"], "+seed=3 is not allowed: seed is already a key: set it with seed=3"),
    ("hexapod_ga", ["seed=abc"], "seed=abc is not allowed: an integer >= 0"),
    ("hexapod_ga", ["seed=-1"], "seed=-1 is not allowed: an integer >= 0"),
    ("hexapod_ga", ["reuse=maybe"], "reuse=maybe is not allowed: true or false"),
    ("hexapod_ga", ["ablate=[1,2]"], "ablate=[1,2] is not allowed: none or a leg index 0-5"),
    ("hexapod_ga", ["ablate=6"], "ablate=6 is not allowed: none or a leg index 0-5"),
    ("hexapod_ga", ["ablate_mode=broken"], "ablate_mode=broken is not allowed: one of locked, limp, lifted"),
    ("hexapod_ga", ["strategy=coev_schema"], "strategy=coev_schema is not allowed: one of centralized, cmaes, coev, decentralized"),
    ("hexapod_ga", ["fitness=fitness_schema"], "fitness=fitness_schema is not allowed: one of paper, walking"),
    ("hexapod_ga", ["scale=huge"], "scale=huge is not allowed: one of budget, demo, paper, smoke, study, window"),
    ("hexapod_ga", ["sim.engine=bullet"], "sim.engine=bullet is not allowed: one of pybullet, mujoco"),
    ("hexapod_ga", ["strategy=coev", "strategy.pairing=rank"], "strategy.pairing=rank is not allowed: not a key of the configuration; strategy's keys are name, collaborators"),
    ("hexapod_ga", ["workers=0"], "workers=0 is not allowed: an integer >= 1"),
    ("hexapod_ga", ["budget=20"], "budget=20 is not allowed: at least one decentralized generation (50 evaluations)"),
    ("hexapod_ga", ["~seed"], "~seed= is not allowed: a key of the run's configuration cannot be removed"),
    ("hexapod_ga", ["seed=[1,"], "seed=[1, is not allowed: KEY=VALUE in Hydra's syntax (no viable alternative at input '[1,')"),
    ("hexapod_ga", ["scale=smoke", "out={complete}"], "out={complete} is not allowed: it holds a complete run (manifest.json) of another configuration (strategy.name is coev there, decentralized here); choose another out= or remove the folder"),
    ("hexapod_ga", ["scale=smoke", "seed=4", "out={half}"], "out={half} is not allowed: it holds a run in progress (checkpoint.npz) of another configuration (seed is 0 there, 4 here); choose another out= or remove the folder"),
    ("hexapod_ga", ["scale=smoke", "out={cut}"], "out={cut} is not allowed: " + DAMAGED),
    ("hexapod_ga", ["scale=smoke", "out={cut_journal}"], "out={cut_journal} is not allowed: {cut_journal}/evaluations.journal is unreadable (cut short: 10 whole records where checkpoint.npz counts 50); remove it and checkpoint.npz to start the run again"),
    ("hexapod_ga", ["-m", "scale=smoke", "seed=0,4", "out={half}"], "out={half} is not allowed: it holds a run in progress (checkpoint.npz) of another configuration (seed is 0 there, 4 here); choose another out= or remove the folder"),
    ("hexapod_ga", ["-m", "scale=smoke", "seed=7,8", "out={empty}/sweep"], "out={empty}/sweep is not allowed: one folder for each run of the sweep, not for 2 (scale=smoke seed=7 out={empty}/sweep; scale=smoke seed=8 out={empty}/sweep); the default out= gives each its own"),
    ("hexapod_ga.replay", [], "RUN_DIR= is not allowed: a complete run folder (required)"),
    ("hexapod_ga.replay", ["{empty}"], "RUN_DIR={empty} is not allowed: a complete run folder (it has no manifest.json)"),
    ("hexapod_ga.replay", ["{cut}"], "RUN_DIR={cut} is not allowed: a complete run folder (" + DAMAGED + ")"),
    ("hexapod_ga.replay", ["{complete}", "{half}"], "argument={half} is not allowed: it takes RUN_DIR and the options --open, --no-check (--help says what each does)"),
    ("hexapod_ga.robustness", ["{cut}"], "RUN_DIR={cut} is not allowed: a complete run folder (" + DAMAGED + ")"),
    ("hexapod_ga.robustness", ["{half}"], "RUN_DIR={half} is not allowed: a complete run folder (it has no best.json)"),
    ("hexapod_ga.robustness", ["--repeats", "3", "{complete}"], "argument=--repeats is not allowed: it takes RUN_DIR (--help says what each does)"),
    ("hexapod_ga.demo", ["--random", "-3"], "--random=-3 is not allowed: an integer >= 1"),
    ("hexapod_ga.demo", ["--seed", "x"], "--seed=x is not allowed: an integer >= 0"),
    ("hexapod_ga.demo", ["--random"], "--random= is not allowed: an integer >= 1 (expected one argument)"),
    ("hexapod_ga.report.summaries.aggregate", [*AGGREGATE, "{cut}"], "RUN_DIR={cut} is not allowed: " + DAMAGED),
    ("hexapod_ga.report.summaries.aggregate", [*AGGREGATE, "{complete}"], "RUN_DIR={complete} is not allowed: {complete}/evaluations.parquet is unreadable (not a Parquet table hexapod_ga wrote (Parquet file size is 17 bytes, smaller than the size reported by footer's (543517794bytes))); restore it from a backup"),
    ("hexapod_ga.report.tables.robustness_summary", [*ROBUSTNESS_SUMMARY, "{cut}"], "RUN_DIR={cut} is not allowed: " + DAMAGED),
    ("benchmarks/throughput.py", ["--repeats", "0"], "--repeats=0 is not allowed: an integer >= 1"),
    ("benchmarks/throughput.py", ["--window", "0.01"], "--window=0.01 is not allowed: a number of seconds >= one control step (0.032)"),
    ("benchmarks/engine_throughput.py", ["--gaits", "0"], "--gaits=0 is not allowed: an integer >= 1"),
    ("benchmarks/engine_agreement.py", ["--random", "1"], "--random=1 is not allowed: an integer >= 2"),
    ("benchmarks/parallel.py", ["--workers", "1"], "--workers=1 is not allowed: an integer >= 2"),
    ("benchmarks/physics_study.py", ["--engine", "ode"], "--engine=ode is not allowed: one of pybullet, mujoco"),
    ("benchmarks/walking_cost.py", ["--scale", "huge"], "--scale=huge is not allowed: one of demo, paper"),
    ("benchmarks/walking_cost.py", ["--runs", "{empty}"], "--runs={empty} is not allowed: a run folder with best.json"),
    ("benchmarks/reuse.py", ["seed=abc"], "seed=abc is not allowed: an integer >= 0"),
    ("benchmarks/reuse.py", ["--rounds", "0"], "--rounds=0 is not allowed: an integer >= 1"),
    ("benchmarks/robustness_cost.py", ["--run", "{empty}"], "--run={empty} is not allowed: a complete run folder (with manifest.json, best.json)"),
    ("benchmarks/robustness_cost.py", [], "--run= is not allowed: a complete run folder (with manifest.json, best.json) (required)"),
    ("benchmarks/suite_cost.py", ["--workers", "-1"], "--workers=-1 is not allowed: an integer >= 0"),
    ("benchmarks/sweep_cost.py", ["{empty}"], "FOLDER={empty} is not allowed: a folder with data/runs/ in it"),
]  # fmt: skip


def test_the_table_holds_every_command():
    assert len(BAD_INPUTS) >= 25
    assert {program for program, _, _ in BAD_INPUTS} == set(_doors())


@pytest.mark.parametrize(
    ("program", "argv", "line"),
    BAD_INPUTS,
    ids=[f"{program} {' '.join(argv)}" for program, argv, _ in BAD_INPUTS],
)
def test_a_mistake_is_one_line_and_exit_2_with_nothing_written(
    run_folders, tmp_path, monkeypatch, capsys, program, argv, line
):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "argv", list(sys.argv))  # the run's main reads it
    before = files_and_hashes(run_folders.root) | files_and_hashes(tmp_path)
    with pytest.raises(SystemExit) as exit_:
        _doors()[program]([arg.format(**run_folders.paths) for arg in argv])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert err == f"{program}: error: {line.format(**run_folders.paths)}\n"
    assert files_and_hashes(run_folders.root) | files_and_hashes(tmp_path) == before


def test_a_folder_of_another_run_is_left_byte_for_byte_as_it_was(run_folders, monkeypatch):
    """A complete run and a run killed after its checkpoint, asked for with another
    configuration: refused, and the sha256 of every file in the folder unchanged."""
    for name, other in (("complete", "strategy=decentralized"), ("half", "seed=4")):
        folder = run_folders.paths[name]
        monkeypatch.setattr(sys, "argv", list(sys.argv))
        before = files_and_hashes(folder)
        assert {".hydra/config.yaml", ".hydra/overrides.yaml", "evolve.log"} <= set(before)
        with pytest.raises(SystemExit) as exit_:
            _run(["scale=smoke", other, f"out={folder}"])
        assert exit_.value.code == 2
        assert files_and_hashes(folder) == before


@pytest.mark.parametrize("program", ["hexapod_ga", "hexapod_ga.replay", "hexapod_ga.robustness",
                                     "hexapod_ga.report.summaries.aggregate",
                                     "hexapod_ga.report.tables.robustness_summary"])  # fmt: skip
def test_a_cut_manifest_is_named_with_what_to_do_at_every_command_that_reads_it(
    run_folders, tmp_path, monkeypatch, capsys, program
):
    monkeypatch.chdir(tmp_path)
    cut = run_folders.paths["cut"]
    argv = {
        "hexapod_ga": ["scale=smoke", f"out={cut}"],
        "hexapod_ga.report.summaries.aggregate": [*AGGREGATE, cut],
        "hexapod_ga.report.tables.robustness_summary": [*ROBUSTNESS_SUMMARY, cut],
    }.get(program, [cut])
    with pytest.raises(SystemExit) as exit_:
        _doors()[program](argv)
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert f"{cut}/manifest.json is unreadable" in err and "restore it from a backup" in err


# one row of each command, started as a user starts it: what a process prints outside Python's
# own stderr (PyBullet's banner, imported too early) would be a second line
STARTED = {
    "hexapod_ga": ["-m", "hexapod_ga", "seed=abc"],
    "hexapod_ga.replay": ["-m", "hexapod_ga.replay", "{cut}"],
    "hexapod_ga.robustness": ["-m", "hexapod_ga.robustness", "{cut}"],
    "hexapod_ga.demo": ["-m", "hexapod_ga.demo", "--random", "-3"],
    "hexapod_ga.report.summaries.aggregate": ["-m", "hexapod_ga.report.summaries.aggregate", *AGGREGATE, "{cut}"],
    "hexapod_ga.report.tables.robustness_summary": [
        "-m", "hexapod_ga.report.tables.robustness_summary", *ROBUSTNESS_SUMMARY, "{cut}",
    ],
    **{
        f"benchmarks/{name}.py": [str(robot.REPO_ROOT / "benchmarks" / f"{name}.py"), "--bogus"]
        for name in BENCHMARK_NAMES
    },
}  # fmt: skip


def test_every_command_is_started_in_the_table():
    assert set(STARTED) == set(_doors())


@pytest.mark.slow  # a process a command, 14 of them: about 40 s
@pytest.mark.parametrize("program", sorted(STARTED))
def test_a_command_started_as_a_user_does_prints_one_line_and_exits_2(
    run_folders, tmp_path, program
):
    argv = [arg.format(**run_folders.paths) for arg in STARTED[program]]
    out = subprocess.run(
        [sys.executable, *argv], cwd=tmp_path, capture_output=True, text=True, timeout=120
    )
    assert out.returncode == 2
    assert len(out.stderr.splitlines()) == 1, out.stderr
    assert out.stderr.startswith(f"{program}: error: ")
    assert " is not allowed: " in out.stderr
    assert not list(tmp_path.iterdir())
