"""What a scale's jobs ask for, beside its runs' config: ``workflow/scales/<scale>.yaml``.

A scale's Hydra file (``conf/scale/<scale>.yaml``, ``@package _global_``) is its runs' config:
every key in it enters each run's resolved config, and so the manifest, the checkpoint's check
and the summaries' settings, which the pieces of a sweep must share to join. What only the
workflow needs of a scale lives apart, in a file Hydra never reads; and that file is optional:
a new scale is its one Hydra file, and its jobs ask for the defaults below until a file of its
own says otherwise.

======================  =======================================================  ==========
key                     what                                                     default
======================  =======================================================  ==========
``core_minutes``        core-minutes one run needs, by engine, with room         60 each
                        to spare
``mem_mb``              ``run``: MB of the run loop and its logs;                1024, 512
                        ``per_worker``: MB of each evaluation worker
``findings_anchors``    evaluation counts the findings compare at, besides a     none
                        quarter, half and all of the scale's own
======================  =======================================================  ==========

A cluster job of ``evolve`` asks for its core-minutes divided by its threads (at least 10
minutes), and for the run's memory and its workers', each times its attempt: a retry asks for
more, and resumes the run from its checkpoint.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from hexapod_ga.config import choices
from hexapod_ga.config.usage import UsageError

FOLDER = "workflow/scales"  # relative to the project's root
DEFAULT_CORE_MINUTES = 60
DEFAULT_MEM_MB = {"run": 1024, "per_worker": 512}
FEWEST_MINUTES = 10  # a cluster job's shortest time limit


@dataclass(frozen=True)
class ScaleJobs:
    """What the jobs of one scale ask for.

    Attributes:
        core_minutes: core-minutes of one run, by engine.
        mem_mb: MB of the run (``run``) and of each of its workers (``per_worker``).
        findings_anchors: evaluation counts the findings compare at besides the scale's own.
    """

    core_minutes: Mapping[str, int] = field(
        default_factory=lambda: dict.fromkeys(choices.ENGINES, DEFAULT_CORE_MINUTES)
    )
    mem_mb: Mapping[str, int] = field(default_factory=lambda: dict(DEFAULT_MEM_MB))
    findings_anchors: tuple[int, ...] = ()

    def runtime(self, engine: str, threads: int, attempt: int) -> int:
        """Minutes of wall time a run's job asks for (SLURM's ``--time``)."""
        return attempt * max(FEWEST_MINUTES, math.ceil(self.core_minutes[engine] / threads))

    def memory(self, threads: int, attempt: int) -> int:
        """MB a run's job asks for: the run loop and its logs, plus a simulator per worker."""
        return attempt * (self.mem_mb["run"] + self.mem_mb["per_worker"] * threads)

    def anchors_option(self) -> str:
        """``--anchors ...`` of the findings' command, or nothing."""
        return (
            f"--anchors {' '.join(map(str, self.findings_anchors))}"
            if self.findings_anchors
            else ""
        )


def read_scale_jobs(root: Path, scale: str) -> ScaleJobs:
    """The jobs of ``scale`` from ``root/workflow/scales/<scale>.yaml``; the defaults where it
    has no file or a key is not given.

    Raises:
        UsageError: a key of the file that is not one of the module's table, or a value that
            is not what the key takes; the line names the file.
    """
    shown_path = f"{FOLDER}/{scale}.yaml"
    path = Path(root) / shown_path
    if not path.is_file():
        return ScaleJobs()
    given = yaml.safe_load(path.read_text()) or {}
    keys = ("core_minutes", "mem_mb", "findings_anchors")
    if not isinstance(given, dict):
        raise UsageError(shown_path, given, f"a mapping of some of {', '.join(keys)}")
    for key in given:
        if key not in keys:
            raise UsageError(key, given[key], f"one of the keys {', '.join(keys)} ({shown_path})")
    defaults = ScaleJobs()
    minutes = _counts(given, "core_minutes", choices.ENGINES, shown_path)
    memory = _counts(given, "mem_mb", tuple(DEFAULT_MEM_MB), shown_path)
    anchors = given.get("findings_anchors", [])
    if not isinstance(anchors, list) or not all(_is_count(n) for n in anchors):
        raise UsageError(
            "findings_anchors", anchors, f"a list of evaluation counts >= 1 ({shown_path})"
        )
    return ScaleJobs(
        core_minutes={**defaults.core_minutes, **minutes},
        mem_mb={**defaults.mem_mb, **memory},
        findings_anchors=tuple(anchors),
    )


def _counts(given: dict[str, Any], key: str, names: tuple[str, ...], path: str) -> dict[str, int]:
    """A mapping of some of ``names`` to integers >= 1, or one line naming what is not."""
    value = given.get(key, {})
    if not isinstance(value, dict):
        raise UsageError(key, value, f"a mapping of {' or '.join(names)} to an integer ({path})")
    for name, count in value.items():
        if name not in names:
            raise UsageError(f"{key}.{name}", count, f"one of {', '.join(names)} ({path})")
        if not _is_count(count):
            raise UsageError(f"{key}.{name}", count, f"an integer >= 1 ({path})")
    return value


def _is_count(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and value >= 1


class ScaleJobFiles:
    """The scale files of a project, each read once: Snakemake's resource functions of
    ``evolve``, by the job's ``scale`` wildcard."""

    def __init__(self, root: Path) -> None:
        self.root = Path(root)
        self._read: dict[str, ScaleJobs] = {}

    def of(self, scale: str) -> ScaleJobs:
        """The jobs of ``scale`` (UsageError: its file's mistake)."""
        if scale not in self._read:
            self._read[scale] = read_scale_jobs(self.root, scale)
        return self._read[scale]

    def evolve_runtime(self, wildcards: Any, threads: int, attempt: int) -> int:
        """Minutes of wall time of a run's job."""
        return self.of(wildcards.scale).runtime(wildcards.engine, threads, attempt)

    def evolve_mem_mb(self, wildcards: Any, threads: int, attempt: int) -> int:
        """MB of memory of a run's job."""
        return self.of(wildcards.scale).memory(threads, attempt)
