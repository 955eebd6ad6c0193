"""The export to MLflow, read back through MLflow's own client: every number is the run folder's
(``generations.parquet``, a checkpoint's rows, a summary's curves), and exporting again logs
only what is new."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest
from support.catalog_folders import Manifests, finished, make_folders, stopped

from hexapod_ga.config import robot
from hexapod_ga.runfolder import layout
from hexapod_ga.runfolder.checkpoint import read_checkpoint
from hexapod_ga.tracking import listing, mlflow_export

pytest.importorskip("mlflow")
pytestmark = pytest.mark.slow  # MLflow makes its SQLite store's tables: seconds each


def client_of(uri):
    from mlflow.tracking import MlflowClient

    return MlflowClient(tracking_uri=uri)


def mlflow_runs(uri):
    client = client_of(uri)
    experiment = client.get_experiment_by_name(mlflow_export.EXPERIMENT)
    runs = client.search_runs([experiment.experiment_id])
    return {run.data.tags["hexapod_ga.path"]: run for run in runs}


def history(uri, run, name):
    metrics = client_of(uri).get_metric_history(run.info.run_id, name)
    return sorted((m.step, m.value) for m in metrics)


def assert_steps_are(uri, run, rows: pd.DataFrame):
    """Every metric of the MLflow run is the rows' column, at steps = their evaluations."""
    steps = rows["evaluations"].astype(int).tolist()
    for name in mlflow_export.METRICS:
        if name in rows:
            assert history(uri, run, name) == list(
                zip(steps, rows[name].astype(float), strict=True)
            ), name


@pytest.fixture
def store(tmp_path):
    return f"sqlite:///{tmp_path}/mlflow.db"


def test_the_store_read_back_holds_every_number_of_the_records(tmp_path, store):
    made = make_folders(tmp_path, {"finished": 2, "stopped": 1, "empty": 1})
    entries = listing.catalog(tmp_path / "data/runs")
    lines = mlflow_export.export(entries, store)
    assert sum(line.startswith("new run") for line in lines) == 3
    assert sum(line.startswith("skipped") for line in lines) == 1  # the empty folder
    runs = mlflow_runs(store)
    assert set(runs) == {str(p.resolve()) for p in [*made["finished"], *made["stopped"]]}
    for folder in made["finished"]:
        run = runs[str(folder.resolve())]
        manifest = json.loads((folder / layout.MANIFEST).read_text())
        assert run.data.params == mlflow_export.flat_params(manifest["config"])
        assert_steps_are(store, run, pd.read_parquet(folder / layout.GENERATIONS))
        tags = run.data.tags
        assert tags.get("git_commit") == manifest["git"]["commit"]  # no tag where none is known
        assert tags["code_sha256"] == manifest["code_sha256"]
        assert tags["version.pybullet"] == manifest["packages"]["pybullet"]
        assert tags["hexapod_ga.state"] == "finished" and run.info.status == "FINISHED"
        artifacts = client_of(store).download_artifacts(run.info.run_id, layout.BEST, tmp_path)
        assert Path(artifacts).read_bytes() == (folder / layout.BEST).read_bytes()
    (folder,) = made["stopped"]
    run = runs[str(folder.resolve())]
    rows = pd.DataFrame(read_checkpoint(folder / layout.CHECKPOINT).run["generation_rows"])
    assert_steps_are(store, run, rows)
    assert run.data.tags["hexapod_ga.status"] == "stopped at 250 of 1500"


def test_exporting_again_logs_only_the_new_steps_and_never_a_parameter_twice(tmp_path, store):
    manifests = Manifests()
    made = make_folders(tmp_path, {"stopped": 1}, manifests)
    (folder,) = made["stopped"]
    manifest = manifests.of("decentralized", 0, folder)
    root = tmp_path / "data/runs"
    mlflow_export.export(listing.catalog(root), store)
    first = mlflow_runs(store)[str(folder.resolve())]
    (line,) = mlflow_export.export(listing.catalog(root), store)
    assert line.startswith("up to date") and "(0 steps logged, 5 in all)" in line
    stopped(folder, manifest, evaluations=600)  # the run went on to its next checkpoint
    (line,) = mlflow_export.export(listing.catalog(root), store)
    assert line.startswith("steps added") and "(7 steps logged, 12 in all)" in line
    finished(folder, manifest)  # and to its end
    (line,) = mlflow_export.export(listing.catalog(root), store)
    assert "(18 steps logged, 30 in all)" in line
    (run,) = mlflow_runs(store).values()
    assert run.info.run_id == first.info.run_id and run.info.status == "FINISHED"
    assert run.data.params == first.data.params
    assert_steps_are(store, run, pd.read_parquet(folder / layout.GENERATIONS))  # none twice
    (again,) = mlflow_export.export(listing.catalog(root), store)
    assert again.startswith("up to date")


def test_a_studys_pieces_are_exported_from_their_summaries(store):
    piece = robot.REPO_ROOT / "docs/results/budget/pieces/seeds-0"
    summary = piece / "data/summary/pybullet/walking/budget"
    entries = listing.catalog(piece)
    assert len(entries) == 3
    mlflow_export.export(entries, store)
    runs = mlflow_runs(store)
    curves = pd.read_parquet(summary / "curves.parquet")
    for entry in entries:
        run = runs[entry.path]
        rows = curves[(curves["strategy"] == entry.strategy) & (curves["seed"] == entry.seed)]
        assert_steps_are(store, run, rows)
        assert run.data.params["budget"] == "15000"
        assert run.data.params["strategy.name"] == entry.strategy
