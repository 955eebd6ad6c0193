"""The files of a sweep's jobs: what each rule reads and writes, as Snakemake asks for them.

A ``Targets`` holds a checked ``Sweep`` and the names of the files (the run folder's, from
``hexapod_ga.runfolder.layout``; the summaries', from
``hexapod_ga.report.summaries.summary_layout``), which the workflow passes in. Its methods are the
rules' input and params functions: each takes the job's ``wildcards`` (and its ``input`` or
``output`` where it reads them), by the names Snakemake passes. A setting is the sweep's axes but
strategy, condition and seed: one summary folder each,
``data/summary/{engine}/{fitness}/{scale}{legs}{damage}``, where ``{legs}`` is "" for six legs or
"/legs-8" and ``{damage}`` "" without damage or "/damage-1-locked-at-600" (so six-legged,
undamaged paths are those of a sweep from before the axes existed).
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hexapod_ga.config import damage as damages
from hexapod_ga.config.settings import SIX_LEGS
from hexapod_ga.config.sweep.checks import BASELINE_FILES, Sweep, legs_of_folder

SETTING = "{engine}/{fitness}/{scale}{legs}{damage}"
SUMMARY_DIR = f"data/summary/{SETTING}"
FIGURES = "reports/figures"
TABLE = "reports/results.tex"
GAITS_TABLE = "reports/gaits.tex"
ROBUSTNESS_TABLE = "reports/robustness.tex"
# How the damaged runs recover, beside their undamaged twins (a sweep with a damage only).
RECOVERY_TABLE = "reports/recovery.tex"
# The paper's claims put to the summaries (hexapod_ga.report.findings).
FINDINGS = "reports/findings.md"
# The summaries of each kind, by the names of the summary files.
FITNESS_PARTS = ("curves", "finals", "meta")
GAITS_PARTS = ("gaits_runs", "gaits_contacts")
ROBUSTNESS_PARTS = ("robustness_runs", "robustness_meta")
GAITS_TABLE_PART = "gaits_parquet"  # the gaits table's numbers, written with the gaits summary


@dataclass(frozen=True)
class FileNames:
    """The names of the files the jobs write.

    Attributes:
        run: what a complete run leaves, by kind (``layout.RUN_FILES``).
        replay: what a replay adds (``layout.REPLAY_FILES``).
        robustness: what the robustness tests add (``layout.ROBUSTNESS_FILE``).
        summary: a setting's summary files (``summary_layout.SUMMARY_FILES``).
    """

    run: Mapping[str, str]
    replay: Mapping[str, str]
    robustness: str
    summary: Mapping[str, str]


class Targets:
    """A sweep's paths and the rules' input and params functions."""

    def __init__(self, sweep: Sweep, names: FileNames) -> None:
        self.sweep = sweep
        self.names = names
        self.summary = self.summary_paths(FITNESS_PARTS)
        self.gaits_summary = self.summary_paths(GAITS_PARTS)
        self.robustness_summary = self.summary_paths(ROBUSTNESS_PARTS)
        self.gaits_parquet = self.summary_paths([GAITS_TABLE_PART])[GAITS_TABLE_PART]
        # what `join` writes: every summary of a setting (the robustness ones if tested)
        self.joined = {
            **self.summary,
            **self.gaits_summary,
            GAITS_TABLE_PART: self.gaits_parquet,
            **(self.robustness_summary if sweep.robustness else {}),
        }
        self.join_option = "" if sweep.robustness else "--no-robustness"

    def summary_paths(self, parts: Iterable[str]) -> dict[str, str]:
        """The path patterns of a setting's summary files, by name."""
        return {name: f"{SUMMARY_DIR}/{self.names.summary[name]}" for name in parts}

    # -- the runs of a setting: inputs of the summaries ------------------------------------
    def run_folders(self, wildcards: Any) -> list[str]:
        """Every run folder of the wildcards' setting."""
        return self.sweep.run_folders(
            wildcards.engine, wildcards.fitness, wildcards.scale, wildcards.legs, wildcards.damage
        )

    def runs_of_setting(self, wildcards: Any) -> dict[str, list[str]]:
        """Input of ``aggregate``: the files of every run of the setting, by kind."""
        folders = self.run_folders(wildcards)
        return {kind: [f"{d}/{name}" for d in folders] for kind, name in self.names.run.items()}

    def replays_of_setting(self, wildcards: Any) -> dict[str, list[str]]:
        """Input of ``gaits_summary``: every run's gait row, contacts and recording."""
        folders = self.run_folders(wildcards)
        kinds = ("gait", "contacts", "recording")
        return {kind: [f"{d}/{self.names.replay[kind]}" for d in folders] for kind in kinds}

    def robustness_of_setting(self, wildcards: Any) -> dict[str, list[str]]:
        """Input of ``robustness_summary``: every run's tests of the setting."""
        return {"robustness": [f"{d}/{self.names.robustness}" for d in self.run_folders(wildcards)]}

    @staticmethod
    def folders_of_input(wildcards: Any, input: Iterable[str]) -> list[str]:
        """The run folders behind a job's input files, each once, in order."""
        return list(dict.fromkeys(os.path.dirname(path) for path in input))

    @staticmethod
    def folder_of_output(wildcards: Any, output: Iterable[str]) -> str:
        """The folder a job writes: that of its first output."""
        return os.path.dirname(next(iter(output)))

    @staticmethod
    def robot_override(wildcards: Any) -> str:
        """`` robot.legs=N`` of a run with other than six legs; nothing for six."""
        legs = legs_of_folder(wildcards.legs)
        return "" if legs == SIX_LEGS else f" robot.legs={legs}"

    @staticmethod
    def damage_override(wildcards: Any) -> str:
        """`` damage.leg=1 damage.at=600 damage.mode=locked`` of a damaged run; nothing for an
        undamaged one."""
        damage = damages.of_folder(wildcards.damage)
        return "" if damage is None else " " + " ".join(damage.overrides())

    @staticmethod
    def setting_arguments(wildcards: Any) -> str:
        """`` --legs N`` of a summary command for other than six legs and `` --damage 1@600``
        for a damage; nothing for six legs without damage."""
        legs = legs_of_folder(wildcards.legs)
        damage = damages.of_folder(wildcards.damage)
        return ("" if legs == SIX_LEGS else f" --legs {legs}") + (
            "" if damage is None else f" --damage {damage.text}"
        )

    # -- the report: every configured setting -----------------------------------------------
    def configured(self, paths: Mapping[str, str]) -> dict[str, list[str]]:
        """For each name, its paths at the sweep's settings, in the report's order: changing
        ``engine``, ``fitness`` or ``legs`` changes them, so Snakemake rebuilds the report."""
        settings = self.sweep.settings()
        return {name: [path.format(**s) for s in settings] for name, path in paths.items()}

    def summaries(self, wildcards: Any = None) -> dict[str, list[str]]:
        """The fitness summaries of the configured settings, by name."""
        return self.configured(self.summary)

    def gaits_summaries(self, wildcards: Any = None) -> dict[str, list[str]]:
        """The gaits summaries of the configured settings, by name."""
        return self.configured(self.gaits_summary)

    def robustness_summaries(self, wildcards: Any = None) -> dict[str, list[str]]:
        """The robustness summaries of the configured settings; none without the step."""
        return self.configured(self.robustness_summary) if self.sweep.robustness else {}

    def summary_targets(self, wildcards: Any = None) -> dict[str, list[str]]:
        """Every summary file of the configured settings: what a piece of a sweep keeps (the
        ``summaries`` target), and what the report is drawn from."""
        return {
            **self.summaries(),
            **self.gaits_summaries(),
            **self.configured({GAITS_TABLE_PART: self.gaits_parquet}),
            **self.robustness_summaries(),
        }

    def report_targets(self) -> list[str]:
        """What the default target builds: the figures, the tables and the findings."""
        tables = [TABLE, GAITS_TABLE, *([ROBUSTNESS_TABLE] if self.sweep.robustness else [])]
        return [FIGURES, *tables, *([RECOVERY_TABLE] if self.damaged else []), FINDINGS]

    @property
    def damaged(self) -> bool:
        """Whether the sweep has a damaged setting (and so a recovery table and figures)."""
        return any(s["damage"] for s in self.sweep.settings())

    def figures_input(self, wildcards: Any = None) -> dict[str, Any]:
        """Input of ``figures``: the summaries, and the tables and findings, so that the main
        command, ``snakemake --cores 2 reports/figures``, builds them too."""
        tables = {"table": TABLE, "gaits_table": GAITS_TABLE}
        if self.sweep.robustness:
            tables["robustness_table"] = ROBUSTNESS_TABLE
        if self.damaged:
            tables["recovery_table"] = RECOVERY_TABLE
        return {
            **self.summaries(),
            **self.gaits_summaries(),
            **self.robustness_summaries(),
            **tables,
            "findings": FINDINGS,
        }

    @staticmethod
    def gaits_summary_args(wildcards: Any, input: Any) -> str:
        """``--summary-in GAITS CONTACTS`` for each setting's gaits summary in the input."""
        pairs = zip(input.gaits_runs, input.gaits_contacts, strict=True)
        return " ".join(f"--summary-in {runs} {contacts}" for runs, contacts in pairs)

    @staticmethod
    def robustness_summary_args(wildcards: Any, input: Any) -> str:
        """``--summary-in TESTS META`` for each setting's robustness summary in the input."""
        pairs = zip(input.robustness_runs, input.robustness_meta, strict=True)
        return " ".join(f"--summary-in {runs} {meta}" for runs, meta in pairs)

    def robustness_figures_command(self, wildcards: Any, input: Any, output: Any) -> str:
        """What ``figures`` runs after its own commands: the robustness figures, or nothing
        without the step."""
        if not self.sweep.robustness:
            return ""
        args = self.robustness_summary_args(wildcards, input)
        return (
            f" && python -m hexapod_ga.report.tables.robustness_summary {args} --figures {output}"
        )

    def recovery_baseline_files(self, wildcards: Any = None) -> list[str]:
        """Input of ``recovery_table``: the baseline summary's files (none without one), so that
        the table is drawn again when they change."""
        folder = self.sweep.recovery_baseline
        return [f"{folder}/{name}" for name in BASELINE_FILES] if folder else []

    def recovery_baseline_argument(self, wildcards: Any = None) -> str:
        """``--baseline DIR`` for the recovery table (the sweep's ``recovery_baseline``), or
        nothing."""
        folder = self.sweep.recovery_baseline
        return f" --baseline {folder}" if folder else ""

    def recovery_figures_command(self, wildcards: Any, input: Any, output: Any) -> str:
        """What ``figures`` runs after its own commands: the recovery figures of a sweep with a
        damage, or nothing."""
        if not self.damaged:
            return ""
        files = " ".join(
            f"--{kind} {' '.join(getattr(input, kind))}" for kind in ("curves", "finals", "meta")
        )
        return f" && python -m hexapod_ga.report.figures.recovery_figure {files} --figures {output}"

    # -- a sweep in pieces -------------------------------------------------------------------
    def piece_summary_folders(self, setting: Mapping[str, str]) -> list[str]:
        """Every piece's summary folder of a setting (its wildcards)."""
        return [f"{piece}/data/summary/{SETTING.format(**setting)}" for piece in self.sweep.pieces]

    def piece_summaries(self, wildcards: Any) -> dict[str, list[str]]:
        """Input of ``join``: every piece's summary files of the wildcards' setting, by kind."""
        keys = ("engine", "fitness", "scale", "legs", "damage")
        setting = {key: getattr(wildcards, key) for key in keys}
        folders = self.piece_summary_folders(setting)
        names = [name for name in self.joined if name != GAITS_TABLE_PART]
        return {name: [f"{d}/{self.names.summary[name]}" for d in folders] for name in names}

    @staticmethod
    def piece_summary_dirs(wildcards: Any, input: Any) -> str:
        """The pieces' summary folders of ``join``'s setting (the folders of their meta.json)."""
        return " ".join(os.path.dirname(path) for path in input.meta)


def robustness_sources(root: Path) -> list[str]:
    """The source files that decide a robustness test's result, relative to the project's root:
    the tests (``replay/robustness_tests.py``), one evaluation and the engines (the modules of
    the config, sim and evaluate stages: the defaults the other-engine test takes among them)
    and the URDF. A ``params:`` value of the robustness rule hashes them: when that code
    changes, Snakemake tests every best gait again (a shell rule's code is not tracked)."""

    def modules(stage: str) -> list[str]:
        folder = Path(root) / "src" / "hexapod_ga" / stage
        return sorted(f"src/hexapod_ga/{stage}/{p.name}" for p in folder.glob("*.py"))

    return [
        "src/hexapod_ga/replay/robustness_tests.py",
        *modules("config"),
        *modules("sim"),
        *modules("evaluate"),
        "urdf/mantis.urdf",
    ]
