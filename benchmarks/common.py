"""Shared pieces of the benchmark scripts: the fixed set of gaits they all evaluate, and their
command line (one line and exit code 2 for a mistake, as every command of the project).

The benchmarks are scripts (``python benchmarks/NAME.py``), not a package: Python puts a script's
own folder first on ``sys.path``, so they import this module as ``common`` from any directory.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from hexapod_ga.config import robot
from hexapod_ga.config.settings import InitConfig, SimConfig
from hexapod_ga.config.usage import Check, CommandParser
from hexapod_ga.evolve.operators import random_chromosomes


def benchmark_gaits(
    n_random: int = 20, seed: int = 2024, legs: int = robot.SIX_LEGS
) -> list[tuple[str, np.ndarray]]:
    """The reference gait (the tripod on six legs) and ``n_random`` seeded random genomes of the
    Mantis with ``legs`` legs, drawn as the GA draws them."""
    rng = np.random.default_rng(seed)
    mantis = robot.mantis(legs)
    gaits = [("tripod" if legs == robot.SIX_LEGS else "reference", mantis.reference_gait())]
    for i, genome in enumerate(random_chromosomes((n_random, mantis.legs), InitConfig(), rng)):
        gaits.append((f"random-{i:02d}", genome))
    return gaits


def benchmark_parser(script: str, doc: str | None) -> CommandParser:
    """The command line of a benchmark script, whose every mistake is one line and exit code 2
    (``benchmarks/NAME.py: error: --repeats=0 is not allowed: an integer >= 1``)."""
    return CommandParser(
        f"benchmarks/{Path(script).name}",
        description=doc,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )


# An evaluation window (s): at least one control step
WINDOW = Check(
    f"a number of seconds >= one control step ({SimConfig.control_step:g})",
    float,
    lambda seconds: SimConfig.control_step <= seconds < float("inf"),
)


def run_folder(*files: str) -> Check:
    """A run folder holding ``files`` (e.g. ``best.json``)."""
    return Check(
        f"a run folder with {', '.join(files)}",
        Path,
        lambda folder: all((folder / name).is_file() for name in files),
    )
