"""Shared fixtures: a simulator costs a URDF load and 3 s of settling to build; tests share them."""

from __future__ import annotations

import numpy as np
import pytest
from support.workflow import ENGINES, SMOKE_PIPELINE, snakemake

from hexapod_ga.config import robot
from hexapod_ga.config.settings import InitConfig, SimConfig
from hexapod_ga.evaluate.gait_evaluator import EvaluationSettings, GaitEvaluator
from hexapod_ga.evolve.operators import random_chromosomes

# fixtures of tests/support/ that test modules of several folders share
pytest_plugins = ["support.report_sweep"]


@pytest.fixture(scope="session", params=ENGINES)
def evaluator(request):
    """The default simulator of each engine (paper window, default physics), all legs working.

    Every test that takes it runs once per engine: the physical tests hold under both.
    """
    with GaitEvaluator(EvaluationSettings(sim=SimConfig(engine=request.param))) as ev:
        yield ev


@pytest.fixture(scope="session")
def random_genomes() -> np.ndarray:
    """20 seeded random genomes, drawn as the GA's initial population is."""
    return random_chromosomes((20, robot.mantis().legs), InitConfig(), np.random.default_rng(7))


@pytest.fixture(scope="session")
def smoke_pipeline(tmp_path_factory):
    """`snakemake --cores 2 --config scale=smoke 'conditions=[2]'
    'fitness=[paper,walking]' -- reports/figures` in an empty folder."""

    workdir = tmp_path_factory.mktemp("smoke")
    out = snakemake(*SMOKE_PIPELINE, cwd=workdir, timeout=3600)
    assert out.returncode == 0, out.stderr[-5000:]
    return workdir


# -- the tiers: unit (no simulator), sim (simulators and the commands that run them),
# pipeline (Snakemake, and the report's commands drawing every figure of a made-up sweep). A
# test is in the unit tier unless marked; a unit test that builds a
# simulator fails, saying so.
SIMULATOR_FIXTURES = {"evaluator", "reference_tripod"}
# the report's commands over whole made-up sweeps of a second engine or fitness
# (tests/report/test_two_engines.py, test_two_fitnesses.py)
REPORT_PIPELINE_FIXTURES = {"engine_summaries", "engines_tex", "fitness_report"}


def pytest_collection_modifyitems(config, items):
    for item in items:
        group = worker_group(item)
        if group is not None:
            item.add_marker(pytest.mark.xdist_group(group))
        if SIMULATOR_FIXTURES & set(item.fixturenames):
            item.add_marker(pytest.mark.sim)
        if REPORT_PIPELINE_FIXTURES & set(item.fixturenames):
            item.add_marker(pytest.mark.pipeline)
        if not any(item.get_closest_marker(tier) for tier in ("sim", "pipeline")):
            item.add_marker(pytest.mark.unit)


# -- workers: `make test` runs the suite on the Makefile's TEST_WORKERS pytest-xdist workers (3
# unless set; `--dist loadgroup`). A session or module fixture is built once in every worker
# that runs a test asking for it, so the tests that share a costly one (a pipeline, a cluster,
# a made-up sweep) go to the same worker.
SHARED_BY_MODULES = "smoke_pipeline"  # a session fixture that tests of several modules share


def worker_group(item) -> str | None:
    """The worker group of a test: the shared smoke pipeline's; that of a plugin of
    ``pytest_plugins`` if it uses a module or session fixture of one (``support.report_sweep``);
    its module's if it uses one of its own module; or none (any worker)."""
    if SHARED_BY_MODULES in item.fixturenames:
        return SHARED_BY_MODULES
    module = getattr(item, "module", None)
    owners = {
        definitions[-1].func.__module__
        for definitions in item._fixtureinfo.name2fixturedefs.values()
        if definitions[-1].scope != "function"
    }
    for owner in (*sorted(owners & set(pytest_plugins)), module.__name__):
        if owner in owners:
            return owner
    return None


class SimulatorInUnitTest(AssertionError):
    """A test of the unit tier built a simulator: mark it ``sim``."""


@pytest.fixture(autouse=True)
def _unit_tests_build_no_simulator(request, monkeypatch):
    if request.node.get_closest_marker("unit") is None:
        return

    def refuse(*args, **kwargs):
        raise SimulatorInUnitTest(f"{request.node.nodeid} builds a simulator: mark it sim")

    from hexapod_ga.evaluate import gait_evaluator
    from hexapod_ga.sim import mujoco_sim, pybullet_sim

    monkeypatch.setattr(gait_evaluator, "open_simulator", refuse)
    monkeypatch.setattr(pybullet_sim.PyBulletSimulator, "__init__", refuse)
    monkeypatch.setattr(mujoco_sim.MujocoSimulator, "__init__", refuse)
