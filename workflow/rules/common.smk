# Helpers of the workflow: the sweep, the paths of run folders and summaries, job resources.
# Rules call these by name (no lambdas in rules). See docs/pipeline.md.

import math
import os
import sys

from snakemake.utils import validate

validate(config, os.path.join(workflow.basedir, "workflow", "schemas", "sweep.schema.yaml"))

# Rules run `python -m ...`: make `python` the interpreter that runs Snakemake (the project's
# environment), whether or not that environment is activated in the calling shell. With
# `--sdm conda`, conda's activation puts its own environment first again.
os.environ.update(PATH=os.pathsep.join([os.path.dirname(sys.executable), os.environ.get("PATH", "")]))


wildcard_constraints:
    scale="smoke|demo|paper",
    strategy="decentralized|coev|centralized",
    ablate="none|[0-5]",
    seed=r"\d+",


# A run's folder is fixed by its wildcards; the engine's default `out` is the same path.
RUN_DIR = "data/runs/{scale}/{strategy}/ablate-{ablate}/seed-{seed}"
# What a complete run leaves (hexapod_ga.records), as `evolve`'s declared outputs. Not declared:
# the checkpoint, so that it survives an interrupted job and the rerun resumes from it; and
# manifest.json, which exists from the run's start (status "running"), so that a killed job
# leaves no declared output behind for Snakemake to call incomplete. The engine writes best.json
# last, after the manifest says "complete".
RUN_FILES = {
    "evaluations": "evaluations.parquet",
    "generations": "generations.parquet",
    "best": "best.json",
}
# What `python -m hexapod_ga.replay` adds to a complete run's folder (hexapod_ga.records).
REPLAY_FILES = {
    "recording": "best.rrd",
    "gait_json": "gait.json",
    "gait": "gait.parquet",
    "contacts": "contacts.parquet",
}
SUMMARY = {
    "curves": "data/summary/{scale}/curves.parquet",
    "finals": "data/summary/{scale}/finals.parquet",
    "meta": "data/summary/{scale}/meta.json",
}
GAITS_SUMMARY = {
    "gaits_runs": "data/summary/{scale}/gait_runs.parquet",
    "gaits_contacts": "data/summary/{scale}/contacts.parquet",
}
FIGURES = "reports/figures"
TABLE = "reports/results.tex"
GAITS_TABLE = "reports/gaits.tex"
GAITS_PARQUET = "data/summary/{scale}/gaits.parquet"
LOGS = "data/logs"

# Core-minutes one run needs at each scale, with room to spare (conf/scale/*.yaml: smoke 1500
# evaluations of 0.32 s, under a minute; demo 600 of 4.16 s, about a minute; paper 150,000 of 20 s
# at ~0.5 core-s each, ~21 h). A cluster job asks for these divided by its threads, and more on
# each retry.
RUN_CORE_MINUTES = {"smoke": 10, "demo": 30, "paper": 2 * 21 * 60}


def seeds(scale):
    """The seeds of a scale: 0 .. n-1 (conf/sweep.yaml)."""
    return list(range(config["seeds"][scale]))


def run_dirs(scale):
    """Every run folder of the sweep at a scale."""
    return expand(
        RUN_DIR,
        scale=scale,
        strategy=config["strategies"],
        ablate=config["conditions"],
        seed=seeds(scale),
    )


def runs_of_scale(wildcards):
    """Input of `aggregate`: the four files of every run at the wildcard's scale, by kind."""
    folders = run_dirs(wildcards.scale)
    return {kind: [f"{d}/{name}" for d in folders] for kind, name in RUN_FILES.items()}


def run_dirs_of_input(wildcards, input):
    """The run folders behind `aggregate`'s input (the folders of their best.json)."""
    return [os.path.dirname(path) for path in input.best]


def run_dir_of_output(wildcards, output):
    """The run folder `evolve` or `replay` writes: the folder of its first output."""
    return os.path.dirname(output[0])


def replays_of_scale(wildcards):
    """Input of `gaits_summary`: every run's gait row and contacts at the wildcard's scale."""
    folders = run_dirs(wildcards.scale)
    return {
        "gait": [f"{d}/{REPLAY_FILES['gait']}" for d in folders],
        "contacts": [f"{d}/{REPLAY_FILES['contacts']}" for d in folders],
        "recording": [f"{d}/{REPLAY_FILES['recording']}" for d in folders],
    }


def replay_dirs_of_input(wildcards, input):
    """The run folders behind `gaits_summary`'s input."""
    return [os.path.dirname(path) for path in input.gait]


def gaits_summary(wildcards):
    """The gaits summary files of the configured scale, by name."""
    return {name: path.format(scale=config["scale"]) for name, path in GAITS_SUMMARY.items()}


def summary(wildcards):
    """The summary files of the configured scale, by name."""
    return {name: path.format(scale=config["scale"]) for name, path in SUMMARY.items()}


def figures_input(wildcards):
    """Input of `figures`: the fitness and gaits summaries; and both tables, so that the main
    command, `snakemake --cores 2 reports/figures`, builds them too. reports/figures/ is one
    directory output, so the footfall diagrams (reports/figures/gaits/) are drawn by this job.
    """
    return {
        **summary(wildcards),
        **gaits_summary(wildcards),
        "table": TABLE,
        "gaits_table": GAITS_TABLE,
    }


def evolve_runtime(wildcards, threads, attempt):
    """Minutes of wall time a cluster job asks for (SLURM's --time)."""
    return attempt * max(10, math.ceil(RUN_CORE_MINUTES[wildcards.scale] / threads))


def evolve_mem_mb(wildcards, threads, attempt):
    """Memory of a run: the run loop and its logs, plus a simulator per worker."""
    return attempt * (1024 + 512 * threads)
