"""The catalog's runs in MLflow, from their records: one MLflow run per run folder, idempotent.

Each run of the catalog (a run folder, or a run of a study's summary) becomes one MLflow run in
the experiment ``hexapod_ga``:

===============  ==========================================================================
what             from
===============  ==========================================================================
parameters       the resolved config, flattened (``sim.window``, ``strategy.name``, ...):
                 the manifest's, or a summary's shared settings and its strategy's
metrics          per effective generation, at step = evaluations done: ``best_so_far``,
                 ``fitness_mean``, ``fitness_max``, ``fitness_min``, ``fitness_std``,
                 ``evaluations``, ``cpu_time``, ``wall_time`` (``generations.parquet``; a
                 summary's ``curves.parquet``; an unfinished run's checkpoint)
tags             the folder's identity (``hexapod_ga.folder``), its path, state, the git
                 commit and dirtiness, the code and lock hashes, the engines' and libraries'
                 versions, the BLAS kernel, the recordings' paths (``best.rrd``,
                 ``evolution.rrd``)
artifacts        ``best.json`` and the best gait's footfall diagram (``footfall.png``, from
                 the replay's ``gait.parquet`` and ``contacts.parquet``), once finished
===============  ==========================================================================

The run folders stay the truth. Exporting again finds each MLflow run by its folder's identity
(the folder's absolute path, the time its run started and its host: a run started again from
nothing is another run) and logs only the steps it does not have (MLflow appends a metric
logged again at a step, so none is logged twice); parameters are logged once, when the MLflow
run is made (MLflow refuses to change one). The export reads what the catalog reads, and the
whole logs of the runs it exports, and writes nothing into a run folder: it may run while a
sweep runs (an unfinished run's steps are those of its last checkpoint).
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pyarrow.parquet as pq

from hexapod_ga.runfolder import layout
from hexapod_ga.runfolder.atomic import read_json
from hexapod_ga.tracking.catalog import Entry, State

EXPERIMENT = "hexapod_ga"
FOLDER_TAG = "hexapod_ga.folder"
METRICS = (
    "best_so_far",
    "fitness_mean",
    "fitness_max",
    "fitness_min",
    "fitness_std",
    "evaluations",
    *layout.CLOCK_COLUMNS,
)
STATUS = {State.finished: "FINISHED", State.running: "RUNNING", State.stopped: "KILLED"}
EXPORTED = (State.finished, State.running, State.stopped)
ARTIFACTS_TAG = "hexapod_ga.artifacts"


class NoMlflow(RuntimeError):
    """MLflow is not installed: the extra ``tracking`` brings it."""


@dataclass(frozen=True)
class Record:
    """What the export logs of one run."""

    identity: str
    params: dict[str, str]
    tags: dict[str, str]
    rows: list[dict[str, Any]]  # one per effective generation, METRICS' columns
    started_ms: int | None
    artifacts: dict[str, Path]  # name in MLflow -> file


def export(entries: list[Entry], uri: str) -> list[str]:
    """Export ``entries`` to the MLflow store at ``uri``; one line per entry saying what was done.

    Raises:
        NoMlflow: MLflow is not installed.
    """
    try:
        from mlflow.tracking import MlflowClient
    except ImportError:
        raise NoMlflow("MLflow is not installed: pip install '.[tracking]'") from None
    _make_sqlite_folder(uri)
    client = MlflowClient(tracking_uri=uri)
    experiment = _experiment(client, uri)
    lines = []
    for entry in entries:
        if entry.state not in EXPORTED:
            lines.append(f"skipped {entry.path}: {entry.status}")
            continue
        lines.append(export_run(client, experiment, entry))
    return lines


def export_run(client, experiment: str, entry: Entry) -> str:
    """One entry into its MLflow run (made if new); what was logged, in one line."""
    from mlflow.entities import Metric, Param, RunTag

    record = run_record(entry)
    found = client.search_runs([experiment], f"tags.`{FOLDER_TAG}` = '{record.identity}'")
    if found:
        run = found[0]
        new = False
    else:
        run = client.create_run(experiment, start_time=record.started_ms, run_name=_name(entry))
        params = [Param(key, value) for key, value in record.params.items()]
        for start in range(0, len(params), 100):  # MLflow takes 100 a batch
            client.log_batch(run.info.run_id, params=params[start : start + 100])
        new = True
    run_id = run.info.run_id
    done = -1 if new else int(run.data.metrics.get("evaluations", -1))
    rows = [row for row in record.rows if int(row["evaluations"]) > done]
    metrics = [
        Metric(name, float(row[name]), _timestamp(record, row), int(row["evaluations"]))
        for row in rows
        for name in METRICS
        if row.get(name) is not None
    ]
    for start in range(0, len(metrics), 1000):  # MLflow takes 1000 a batch
        client.log_batch(run_id, metrics=metrics[start : start + 1000])
    tags = [RunTag(key, value) for key, value in record.tags.items()]
    client.log_batch(run_id, tags=tags)
    _artifacts(client, run, record)
    client.set_terminated(run_id, status=STATUS[entry.state])
    what = "new run" if new else "up to date" if not rows else "steps added"
    return f"{what}: {entry.path} ({len(rows)} steps logged, {len(record.rows)} in all)"


def run_record(entry: Entry) -> Record:
    """What the export logs of an entry: from its run folder, or from its study's summary."""
    if entry.summary is not None:
        return _summary_record(entry)
    folder = Path(entry.path)
    manifest = read_json(folder / layout.MANIFEST)
    host = (manifest.get("host") or {}).get("name", "")
    identity = _identity(str(folder.resolve()), str(manifest.get("started")), host)
    tags = _tags(entry, identity, str(folder.resolve())) | _provenance(manifest)
    for name, tag in ((layout.RECORDING, "recording"), (layout.EVOLUTION, "evolution")):
        if (folder / name).is_file():
            tags[f"hexapod_ga.{tag}"] = str((folder / name).resolve())
    if entry.state is State.finished:
        rows = pq.read_table(folder / layout.GENERATIONS).to_pylist()
        artifacts = _finished_artifacts(folder)
    else:
        rows, artifacts = unfinished_rows(folder), {}
    return Record(identity, flat_params(manifest["config"]), tags, rows, _ms(manifest), artifacts)


def unfinished_rows(folder: Path) -> list[dict[str, Any]]:
    """The generations an unfinished run has checkpointed, as ``generations.parquet`` will
    hold them."""
    from hexapod_ga.tracking.catalog import checkpoint_rows

    return checkpoint_rows(folder)


def _summary_record(entry: Entry) -> Record:
    summary = Path(entry.summary)
    meta = read_json(summary / "meta.json")
    run = next(
        r
        for r in meta["runs"]
        if (r["strategy"], str(r["ablate"]), int(r["seed"]))
        == (entry.strategy, entry.ablate, entry.seed)
    )
    identity = _identity(str(summary.resolve()), str(run.get("run")), str(run.get("started")))
    curves = pq.read_table(summary / "curves.parquet").to_pylist()
    rows = [
        row
        for row in curves
        if (row["strategy"], str(row["ablate"]), int(row["seed"]))
        == (entry.strategy, entry.ablate, entry.seed)
    ]
    settings = dict(meta.get("settings") or {})
    settings["strategy"] = (meta.get("strategy_settings") or {}).get(entry.strategy, {})
    settings |= {"ablate": entry.ablate, "seed": entry.seed}
    tags = _tags(entry, identity, entry.path) | {
        "code_sha256": str(run.get("code_sha256")),
        "environment_lock_sha256": str(run.get("environment_lock_sha256")),
        "hexapod_ga.summary": str(summary),
    }
    return Record(identity, flat_params(settings), tags, rows, None, {})


def flat_params(config: dict[str, Any], prefix: str = "") -> dict[str, str]:
    """A nested config as MLflow parameters: ``{"sim.window": "4.16", ...}``."""
    params: dict[str, str] = {}
    for key, value in config.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict) and value:
            params |= flat_params(value, f"{name}.")
        else:
            params[name] = json.dumps(value) if isinstance(value, list | dict) else str(value)
    return params


def _tags(entry: Entry, identity: str, path: str) -> dict[str, str]:
    tags = {
        FOLDER_TAG: identity,
        "hexapod_ga.path": path,
        "hexapod_ga.state": entry.state.value,
        "hexapod_ga.status": entry.status,
    }
    # a run of a package installed without its git checkout has no commit: no tag, not "None"
    if entry.commit is not None:
        tags["git_commit"] = str(entry.commit)
        tags["git_dirty"] = str(entry.dirty)
    for name in ("engine", "fitness", "scale", "legs", "strategy", "ablate", "damage", "seed"):
        tags[name] = str(getattr(entry, name))
    return tags


def _provenance(manifest: dict[str, Any]) -> dict[str, str]:
    known = {
        "code_sha256": manifest.get("code_sha256"),
        "environment_lock_sha256": manifest.get("environment_lock_sha256"),
        "python": manifest.get("python"),
        "host": (manifest.get("host") or {}).get("name"),
        "git_version": (manifest.get("git") or {}).get("version"),
    }
    tags = {name: str(value) for name, value in known.items() if value is not None}
    for package, version in (manifest.get("packages") or {}).items():
        tags[f"version.{package}"] = str(version)
    blas = manifest.get("blas")
    if blas is not None:
        tags["blas"] = json.dumps(blas, sort_keys=True)
    return tags


def _finished_artifacts(folder: Path) -> dict[str, Path]:
    artifacts = {layout.BEST: folder / layout.BEST}
    gait, contacts = folder / layout.GAIT_PARQUET, folder / layout.CONTACTS
    if gait.is_file() and contacts.is_file():
        artifacts["footfall.png"] = gait  # drawn when logged (_artifacts)
    return artifacts


def _artifacts(client, run, record: Record) -> None:
    """The artifacts not logged yet (a tag lists those that are)."""
    logged = set(filter(None, run.data.tags.get(ARTIFACTS_TAG, "").split(",")))
    missing = [name for name in record.artifacts if name not in logged]
    if not missing:
        return
    with tempfile.TemporaryDirectory() as scratch:
        for name in missing:
            path = record.artifacts[name]
            if name == "footfall.png":
                path = _footfall_png(path.parent, Path(scratch) / name)
            client.log_artifact(run.info.run_id, str(path))
    client.set_tag(run.info.run_id, ARTIFACTS_TAG, ",".join(sorted(logged | set(missing))))


def _footfall_png(folder: Path, out: Path) -> Path:
    """The best gait's footfall diagram (``hexapod_ga.report.figures.footfalls``), as a PNG."""
    import pandas as pd

    from hexapod_ga.report import output
    from hexapod_ga.report.figures import footfalls

    row = pd.read_parquet(folder / layout.GAIT_PARQUET).iloc[0]
    figure = footfalls.footfall_figure(row, pd.read_parquet(folder / layout.CONTACTS))
    figure.savefig(out, dpi=100)
    output.pyplot().close(figure)
    return out


def _identity(*parts: str) -> str:
    return hashlib.sha256("\0".join(parts).encode()).hexdigest()[:32]


def _name(entry: Entry) -> str:
    """``coev seed-3 budget``, ``coev ablate-2 seed-0 demo``: the run, shortly."""
    ablate = "" if entry.ablate == "none" else f" ablate-{entry.ablate}"
    damage = "" if entry.damage == "none" else f" damage {entry.damage}"
    return f"{entry.strategy}{ablate}{damage} seed-{entry.seed} {entry.scale}"


def _ms(manifest: dict[str, Any]) -> int | None:
    import datetime as dt

    started = manifest.get("started")
    try:
        return int(dt.datetime.fromisoformat(started).timestamp() * 1000)
    except (TypeError, ValueError):
        return None


def _timestamp(record: Record, row: dict[str, Any]) -> int:
    """A step's time: the run's start and its wall clock then (0 where neither is kept)."""
    wall = row.get("wall_time")
    if record.started_ms is None or wall is None:
        return 0
    return record.started_ms + int(float(wall) * 1000)


def _experiment(client, uri: str) -> str:
    found = client.get_experiment_by_name(EXPERIMENT)
    if found is not None:
        return found.experiment_id
    location = None
    if uri.startswith("sqlite:///"):
        # the artifacts beside the database, not in ./mlruns of whatever folder runs the export
        location = (Path(uri.removeprefix("sqlite:///")).parent / "mlflow-artifacts").resolve()
        location = location.as_uri()
    # MLflow's UI shows an experiment of this kind as training runs, with their metric charts
    kind = {"mlflow.experimentKind": "custom_model_development"}
    return client.create_experiment(EXPERIMENT, artifact_location=location, tags=kind)


def _make_sqlite_folder(uri: str) -> None:
    if uri.startswith("sqlite:///"):
        os.makedirs(Path(uri.removeprefix("sqlite:///")).parent, exist_ok=True)
