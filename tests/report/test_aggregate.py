"""The aggregation of a sweep's run folders into a summary (hexapod_ga.report.summaries.aggregate),
on made-up runs (``support.report_sweep``): its curves, finals and meta, and the runs it refuses."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest
from support import fabricate
from support.report_sweep import BUDGET, ENGINE, FITNESS, SCALE, SEEDS, WINDOW
from support.workflow import SWEEP_STRATEGIES

from hexapod_ga.config import choices
from hexapod_ga.report.summaries import aggregate
from hexapod_ga.runfolder import atomic, layout, tables


def test_curves_hold_one_row_per_run_and_effective_generation(summary):
    curves, finals, _ = summary
    assert list(curves.columns) == [*aggregate.KEYS, *aggregate.CURVE_COLUMNS]
    coev_ablated = (curves["strategy"] == "coev") & (curves["ablate"] != "none")
    # 600 evaluations are 12 effective generations; coev with a leg disabled does 2 x 250
    assert coev_ablated.sum() == 6 * len(SEEDS) * 10
    assert len(curves) == (63 - 6 * len(SEEDS)) * 12 + 6 * len(SEEDS) * 10
    assert curves.groupby(aggregate.KEYS).size().isin([10, 12]).all()
    one = curves[(curves["strategy"] == "coev") & (curves["ablate"] == "3") & (curves["seed"] == 1)]
    assert one["evaluations"].tolist() == list(range(50, 501, 50))
    assert len(finals) == 63


def test_common_evaluation_count_is_the_smallest_count_every_run_reached(summary, sweep):
    _, finals, meta = summary
    assert meta["common_evaluations"] == 500
    assert meta["common_generations"] == 10
    coev = finals[(finals["strategy"] == "coev") & (finals["ablate"] != "none")]
    assert (coev["evaluations"] == 500).all()
    assert (finals.loc[finals["strategy"] != "coev", "evaluations"] == 600).all()
    for row in finals.itertuples():
        logged = pd.read_parquet(Path(row.run) / layout.EVALUATIONS)
        assert row.best_fitness_common == logged.loc[logged["evaluation"] < 500, "fitness"].max()
        assert row.best_fitness == logged["fitness"].max()


def test_finals_name_each_run_folder_and_meta_lists_every_run(summary, sweep):
    _, finals, meta = summary
    assert sorted(finals["run"]) == sorted(map(str, sweep))
    assert meta["seeds"] == list(SEEDS)
    assert meta["strategies"] == list(SWEEP_STRATEGIES)
    assert meta["conditions"] == list(choices.conditions(6))
    assert (meta["budget"], meta["window"], meta["scale"]) == (BUDGET, WINDOW, SCALE)
    assert (meta["engine"], meta["fitness"]) == (ENGINE, FITNESS)
    assert len(meta["runs"]) == 63
    assert {r["engine"] for r in meta["runs"]} == {ENGINE}
    assert {r["fitness"] for r in meta["runs"]} == {FITNESS}
    assert set(finals["fitness"]) == {FITNESS}
    assert {r["status"] for r in meta["runs"]} == {"complete"}
    assert all(r["git_commit"] == "0" * 40 for r in meta["runs"])


def test_aggregation_reads_each_log_once_and_only_the_columns_it_needs(sweep, monkeypatch):
    reads: list[tuple[str, tuple[str, ...]]] = []
    real_read = tables.read_table  # every table of a run folder is read through it

    def recording_read(path, table, columns=None):
        reads.append((Path(path).name, tuple(columns or ())))
        return real_read(path, table, columns)

    monkeypatch.setattr(tables, "read_table", recording_read)
    aggregate.aggregate(sweep, SCALE)
    evaluations = [cols for name, cols in reads if name == layout.EVALUATIONS]
    generations = [cols for name, cols in reads if name == layout.GENERATIONS]
    assert len(evaluations) == len(generations) == len(sweep)
    assert set(evaluations) == {("evaluation", "fitness")}
    assert set(generations) == {tuple(aggregate.CURVE_COLUMNS)}


def test_aggregation_refuses_a_run_that_is_not_complete(tmp_path):
    runs = [
        fabricate.fabricate_run(tmp_path / f"s{seed}", "coev", "none", seed, budget=600)
        for seed in range(2)
    ]
    manifest = atomic.read_json(runs[1] / layout.MANIFEST)
    atomic.atomic_write_json(runs[1] / layout.MANIFEST, dict(manifest, status="running"))
    with pytest.raises(
        aggregate.AggregationError, match=r"not complete(.|\n)*s1 \(status 'running'"
    ):
        aggregate.aggregate(runs, "smoke")


@pytest.mark.parametrize(("field", "value"), [("budget", 900), ("window", 2.0)])
def test_aggregation_refuses_runs_that_disagree_on_budget_or_window(tmp_path, field, value):
    runs = [
        fabricate.fabricate_run(tmp_path / "a", "decentralized", "none", 0, budget=600, window=1.0)
    ]
    other = {"budget": 600, "window": 1.0, field: value}
    runs.append(fabricate.fabricate_run(tmp_path / "b", "decentralized", "none", 1, **other))
    with pytest.raises(aggregate.AggregationError, match=f"disagree on {field}"):
        aggregate.aggregate(runs, "smoke")


def test_aggregation_refuses_runs_of_another_scale(tmp_path):
    runs = [fabricate.fabricate_run(tmp_path / "a", "coev", "2", 0, scale="smoke", budget=600)]
    with pytest.raises(aggregate.AggregationError, match="not 'paper'"):
        aggregate.aggregate(runs, "paper")


def test_aggregation_refuses_runs_of_another_engine_or_of_two(tmp_path):
    pybullet = fabricate.fabricate_run(tmp_path / "a", "coev", "2", 0, budget=600)
    mujoco = fabricate.fabricate_run(tmp_path / "b", "coev", "2", 1, budget=600, engine="mujoco")
    with pytest.raises(aggregate.AggregationError, match="of engine 'pybullet', not 'mujoco'"):
        aggregate.aggregate([pybullet], "smoke", "mujoco")
    with pytest.raises(aggregate.AggregationError, match="disagree on engine"):
        aggregate.aggregate([pybullet, mujoco], "smoke", "mujoco")
    summary = aggregate.aggregate([mujoco], "smoke", "mujoco")
    assert set(summary.finals["engine"]) == set(summary.curves["engine"]) == {"mujoco"}
    assert summary.meta["engine"] == "mujoco"
    # a MuJoCo run's physics step is MuJoCo's own, not PyBullet's sim.physics_step
    manifest = atomic.read_json(mujoco / layout.MANIFEST)
    assert summary.meta["physics_step"] == manifest["config"]["sim"]["mujoco"]["timestep"]
    assert summary.meta["physics_step"] != manifest["config"]["sim"]["physics_step"]


def test_aggregation_refuses_runs_of_another_fitness_or_of_two(tmp_path):
    paper = fabricate.fabricate_run(tmp_path / "a", "coev", "2", 0, budget=600)
    walking = fabricate.fabricate_run(tmp_path / "b", "coev", "2", 1, budget=600, fitness="walking")
    with pytest.raises(aggregate.AggregationError, match="of fitness 'paper', not 'walking'"):
        aggregate.aggregate([paper], "smoke", "pybullet", "walking")
    with pytest.raises(aggregate.AggregationError, match="disagree on fitness"):
        aggregate.aggregate([paper, walking], "smoke", "pybullet", "walking")
    summary = aggregate.aggregate([walking], "smoke", "pybullet", "walking")
    assert set(summary.finals["fitness"]) == set(summary.curves["fitness"]) == {"walking"}
    assert summary.meta["fitness"] == "walking"
    assert list(summary.finals.columns[:5]) == ["engine", "fitness", "strategy", "ablate", "seed"]


def test_a_manifest_from_before_the_fitness_group_is_the_papers_fitness(tmp_path):
    run = fabricate.fabricate_run(tmp_path / "old", "coev", "none", 0, budget=600)
    manifest = atomic.read_json(run / layout.MANIFEST)
    del manifest["config"]["fitness"]
    atomic.atomic_write_json(run / layout.MANIFEST, manifest)
    summary = aggregate.aggregate([run], "smoke", "pybullet", "paper")
    assert summary.meta["fitness"] == "paper"
    assert summary.finals["fitness"].tolist() == ["paper"]


def test_a_manifest_from_before_runs_named_their_engine_is_pybullets(tmp_path):
    run = fabricate.fabricate_run(tmp_path / "old", "coev", "none", 0, budget=600)
    manifest = atomic.read_json(run / layout.MANIFEST)
    del manifest["config"]["sim"]["engine"]
    atomic.atomic_write_json(run / layout.MANIFEST, manifest)
    summary = aggregate.aggregate([run], "smoke", "pybullet")
    assert summary.meta["engine"] == "pybullet"
    assert summary.finals["engine"].tolist() == ["pybullet"]


def test_aggregation_command_line_exits_with_the_reason(tmp_path, capsys):
    run = fabricate.fabricate_run(tmp_path / "a", "coev", "none", 0, budget=600, status="failed")
    with pytest.raises(SystemExit) as stop:
        aggregate.main(
            [
                "--engine",
                "pybullet",
                "--fitness",
                "paper",
                "--scale",
                "smoke",
                "--curves",
                str(tmp_path / "c.parquet"),
                "--finals",
                str(tmp_path / "f.parquet"),
                "--meta",
                str(tmp_path / "m.json"),
                str(run),
            ]
        )
    assert stop.value.code == 1
    assert "status 'failed'" in capsys.readouterr().err
    assert not (tmp_path / "m.json").exists()


def test_summary_files_are_written_without_leftover_temporary_files(summary_files):
    folder = summary_files["meta"].parent
    assert sorted(p.name for p in folder.iterdir()) == [
        "curves.parquet",
        "finals.parquet",
        "meta.json",
    ]
