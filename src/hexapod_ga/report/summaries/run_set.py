"""The runs of one setting, read and checked before they are summarised together.

A run folder's manifest says what run it holds (its resolved config); the runs of one summary
must be complete, each once, and agree on every setting that makes their numbers comparable
(:data:`SHARED_SETTINGS`, the robot's leg count, and the leg that fails mid-run if any:
``hexapod_ga.config.damage``). :func:`check_runs` refuses them otherwise, naming the runs, and
returns what they share: the summary's ``meta.json`` starts from it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hexapod_ga import runfolder
from hexapod_ga.config import damage as damages
from hexapod_ga.config.settings import SIX_LEGS, Engine, FitnessName
from hexapod_ga.runfolder import schemas

# The settings all runs of one scale must share for their numbers to be comparable.
SHARED_SETTINGS = {
    "engine": ("sim", "engine"),
    "fitness": ("fitness", "name"),
    "scale": ("scale",),
    "budget": ("budget",),
    "window": ("sim", "window"),
    "physics_step": ("sim", "physics_step"),
    "control_step": ("sim", "control_step"),
}
MUJOCO_STEP = ("sim", "mujoco", "timestep")  # a MuJoCo run's physics step
# A manifest from before runs named their engine is PyBullet's, from before the fitness group the
# paper's fitness: the only ones then (the replay, rebuilding the config, takes the same).
MANIFEST_DEFAULTS = {
    ("sim", "engine"): Engine.pybullet.value,
    ("fitness", "name"): FitnessName.paper.value,
    # a six-legged run's manifest names no robot (hexapod_ga.evolve.compose.to_run_config)
    ("robot", "legs"): SIX_LEGS,
}
LEGS = ("robot", "legs")


class AggregationError(RuntimeError):
    """The run folders cannot be summarised together; the message says which and why."""


@dataclass(frozen=True)
class RunFolder:
    """What is known of a run before its logs are read."""

    path: Path
    manifest: dict[str, Any]
    evaluations: int  # rows of evaluations.parquet, read from the file's footer

    @property
    def config(self) -> dict[str, Any]:
        return self.manifest.get("config", {})

    def setting(self, keys: tuple[str, ...]) -> Any:
        """A value of the run's resolved config (``("robot", "legs")``), or its default where a
        manifest written before the key existed names none (:data:`MANIFEST_DEFAULTS`)."""
        return _lookup(self, keys)

    @property
    def damage(self) -> damages.Damage | None:
        """The leg that fails mid-run, from the manifest's config (None: none; a manifest from
        before the key existed names none)."""
        return damages.of_mapping(self.config.get("damage"))

    @property
    def key(self) -> tuple[str, str, str, str, int]:
        """(engine, fitness, strategy, ablate, seed), from the manifest's resolved config."""
        return (
            str(_lookup(self, ("sim", "engine"))),
            str(_lookup(self, ("fitness", "name"))),
            str(_lookup(self, ("strategy", "name"))),
            str(_lookup(self, ("ablate",))),
            int(_lookup(self, ("seed",))),
        )


def open_run(path: Path) -> RunFolder:
    """Read a run's manifest and its number of evaluations (from the parquet footer only)."""
    path = Path(path)
    manifest_path = path / runfolder.MANIFEST
    if not manifest_path.exists():
        raise AggregationError(f"{path}: no {runfolder.MANIFEST}; is this a run folder?")
    manifest = runfolder.read_manifest(path, schemas.RESULTS_MANIFEST)
    evaluations_path = path / runfolder.EVALUATIONS
    n = runfolder.parquet_rows(evaluations_path) if evaluations_path.exists() else 0
    return RunFolder(path=path, manifest=manifest, evaluations=n)


def check_runs(
    runs: Sequence[RunFolder],
    scale: str,
    engine: str = Engine.pybullet.value,
    fitness: str = FitnessName.paper.value,
    legs: int = SIX_LEGS,
    damage: str = damages.NONE,
) -> dict[str, Any]:
    """Refuse runs that are unfinished, duplicated, or disagree on a shared setting; return the
    settings they share (:data:`SHARED_SETTINGS`), ``legs`` for a robot other than the
    six-legged Mantis (a summary without it is six-legged), and ``damage`` (a leg failing
    mid-run, as ``Damage.meta`` writes it) for damaged runs: ``damage`` is the one asked for,
    as text (``"1@600"``)."""
    if not runs:
        raise AggregationError(
            f"no run folders given for engine {engine!r}, fitness {fitness!r}, scale {scale!r}"
        )
    unfinished = [
        f"{run.path} (status {run.manifest.get('status')!r})"
        for run in runs
        if run.manifest.get("status") != "complete"
    ]
    if unfinished:
        raise AggregationError(
            f"{len(unfinished)} run(s) are not complete; finish them (rerun the workflow, which "
            "resumes them) before aggregating:\n  " + "\n  ".join(unfinished)
        )
    seen: dict[tuple[str, str, str, str, int], Path] = {}
    for run in runs:
        if run.key in seen:
            raise AggregationError(f"{run.path} and {seen[run.key]} are the same run {run.key}")
        seen[run.key] = run.path

    shared = {name: _shared_value(runs, name, keys) for name, keys in SHARED_SETTINGS.items()}
    if shared["engine"] == Engine.mujoco:  # MuJoCo's own step, not PyBullet's sim.physics_step
        shared["physics_step"] = _shared_value(runs, "physics_step", MUJOCO_STEP)
    shared["legs"] = int(_shared_value(runs, "legs", LEGS))
    for name, asked in (("engine", engine), ("fitness", fitness), ("scale", scale), ("legs", legs)):
        if shared[name] != asked:
            raise AggregationError(
                f"the runs are of {name} {shared[name]!r}, not {asked!r} as asked "
                f"(e.g. {runs[0].path})"
            )
    if shared["legs"] == SIX_LEGS:
        del shared["legs"]
    failing = _shared_damage(runs, damage)
    if failing is not None:
        shared["damage"] = failing.meta()
    return shared


def shared_settings(meta: dict[str, Any]) -> dict[str, Any]:
    """What :func:`check_runs` returned for a summary's runs, read back from its ``meta``."""
    own = {key: meta[key] for key in ("legs", "damage") if key in meta}
    return {key: meta[key] for key in SHARED_SETTINGS} | own


def _shared_damage(runs: list[RunFolder], asked: str) -> damages.Damage | None:
    """The damage all runs share, which must be the one ``asked`` (text); AggregationError if
    they disagree or it is another."""
    texts: dict[str, list[Path]] = {}
    for run in runs:
        texts.setdefault(damages.text_of(run.config.get("damage")), []).append(run.path)
    if len(texts) > 1:
        listing = "\n  ".join(
            f"damage = {text}: {len(paths)} run(s), e.g. {paths[0]}"
            for text, paths in texts.items()
        )
        raise AggregationError(f"the runs disagree on damage:\n  {listing}")
    (text,) = texts
    if text != asked:
        raise AggregationError(
            f"the runs are of damage {text!r}, not {asked!r} as asked (e.g. {runs[0].path})"
        )
    return runs[0].damage


def _shared_value(runs: list[RunFolder], name: str, keys: tuple[str, ...]) -> Any:
    """The one value of a setting that all runs share; AggregationError if they disagree."""
    values: dict[Any, list[Path]] = {}
    for run in runs:
        values.setdefault(_lookup(run, keys), []).append(run.path)
    if len(values) > 1:
        listing = "\n  ".join(
            f"{name} = {value!r}: {len(paths)} run(s), e.g. {paths[0]}"
            for value, paths in values.items()
        )
        raise AggregationError(f"the runs disagree on {name}:\n  {listing}")
    return next(iter(values))


def _lookup(run: RunFolder, keys: tuple[str, ...]) -> Any:
    value: Any = run.config
    for k in keys:
        if not isinstance(value, dict) or k not in value:
            if keys in MANIFEST_DEFAULTS:
                return MANIFEST_DEFAULTS[keys]
            raise AggregationError(f"{run.path}: manifest config has no {'.'.join(keys)}")
        value = value[k]
    return value


def run_record(run: RunFolder) -> dict[str, Any]:
    git = run.manifest.get("git") or {}
    engine, fitness, strategy, ablate, seed = run.key
    return {
        "engine": engine,
        "fitness": fitness,
        "strategy": strategy,
        "ablate": ablate,
        "seed": seed,
        "run": str(run.path),
        "status": run.manifest.get("status"),
        "evaluations": run.evaluations,
        "git_commit": git.get("commit"),
        "git_dirty": git.get("dirty"),
        "environment_lock_sha256": run.manifest.get("environment_lock_sha256"),
        "code_sha256": run.manifest.get("code_sha256"),
        "started": run.manifest.get("started"),
        "finished": run.manifest.get("finished"),
    }
