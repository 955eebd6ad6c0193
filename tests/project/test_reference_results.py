"""The public commands give the recorded outputs (``tests/reference/values.json``).

``tests/reference/record.py`` runs the command lines and digests their outputs' content; these
tests run a subset of its cases against the committed values, and pin down that its digests see
a change of any single value and ignore the provenance they are meant to leave out.
"""

from __future__ import annotations

import importlib.util
import json
import math
import sys
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from hexapod_ga.runfolder import layout

RECORD = Path(__file__).parents[1] / "reference" / "record.py"


def _load_record():
    spec = importlib.util.spec_from_file_location("reference_record", RECORD)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up by name
    spec.loader.exec_module(module)
    return module


record = _load_record()

# Every strategy once in the reference engine under the default fitness; MuJoCo under the walking
# fitness with falls and a disabled leg; both replays (the PyBullet one also runs the PyBullet
# falls run it reads) and the robustness test (17 re-simulations, MuJoCo among them). About 75 s
# of CPU; the 16 runs under both fitnesses are left to `record.py --check`, the walking ones
# giving the paper ones' tables at the smoke scale.
SUBSET = (
    "pybullet-paper-decentralized",
    "pybullet-paper-coev",
    "pybullet-paper-centralized",
    "pybullet-paper-cmaes",
    "mujoco-walking-coev-falls",
    "replay",
    "replay-mujoco",
    "robustness",
)


@pytest.mark.slow
@pytest.mark.sim
def test_subset_of_the_cases_gives_the_recorded_outputs(tmp_path):
    result = record.check(SUBSET, out=tmp_path)
    assert set(SUBSET) <= set(result)
    assert {name: found for name, found in result.items() if found} == {}


def test_values_record_every_case_with_its_command():
    recorded = json.loads(record.VALUES.read_text())["cases"]
    assert list(recorded) == list(record.CASES)
    for name, case in record.CASES.items():
        assert recorded[name]["command"] == case.command
        assert set(recorded[name]["outputs"]) == set(case.outputs)


def _table() -> pa.Table:
    return pa.table(
        {
            "evaluation": pa.array([0, 1, 2], pa.int64()),
            "fitness": pa.array([0.25, math.nan, 0.5], pa.float64()),
            "ended": pa.array(["window", "tilt", "window"], pa.large_string()),
            "reused": pa.array([False, False, True]),
        }
    )


def _with_value(table: pa.Table, column: str, row: int, value) -> pa.Table:
    values = table[column].to_pylist()
    values[row] = value
    index = table.column_names.index(column)
    return table.set_column(index, column, pa.array(values, table.schema.field(column).type))


@pytest.mark.parametrize(
    ("column", "row", "value"),
    [
        ("evaluation", 2, 3),
        ("fitness", 0, math.nextafter(0.25, 1.0)),  # the smallest change a float can make
        ("fitness", 1, 0.0),
        ("ended", 1, "contact"),
        ("reused", 0, True),
    ],
)
def test_table_digest_changes_with_one_value_and_names_its_column(column, row, value):
    before = record.table_digest(_table())
    after = record.table_digest(_with_value(_table(), column, row, value))
    assert after["sha256"] != before["sha256"]
    changed = [c for c in before["columns"] if before["columns"][c] != after["columns"][c]]
    assert changed == [column]


def test_table_digest_sees_types_names_and_order_and_not_the_file_bytes(tmp_path):
    table = _table()
    digest = record.table_digest(table)["sha256"]
    as_float = table.set_column(0, "evaluation", table["evaluation"].cast(pa.float64()))
    renamed = table.rename_columns(["evaluation", "fitness", "end", "reused"])
    reordered = table.select(["fitness", "evaluation", "ended", "reused"])
    shorter = table.slice(0, 2)
    for other in (as_float, renamed, reordered, shorter):
        assert record.table_digest(other)["sha256"] != digest
    # the same values, written with other parquet settings (other bytes), give the same digest
    pq.write_table(table, tmp_path / "a.parquet", compression="snappy")
    pq.write_table(table, tmp_path / "b.parquet", compression="none", use_dictionary=False)
    assert (tmp_path / "a.parquet").read_bytes() != (tmp_path / "b.parquet").read_bytes()
    assert record.parquet_digest(tmp_path / "a.parquet")["sha256"] == digest
    assert record.parquet_digest(tmp_path / "b.parquet")["sha256"] == digest


def test_generations_digest_leaves_out_the_clocks_only(tmp_path):
    assert record.EXCLUDED_COLUMNS["generations.parquet"] == layout.CLOCK_COLUMNS
    table = pa.table({"fitness_max": [0.3, 0.4], "wall_time": [1.5, 3.0], "cpu_time": [1.4, 2.9]})
    path = tmp_path / "generations.parquet"
    pq.write_table(table, path)
    digest = record.parquet_digest(path)
    for clock in ("wall_time", "cpu_time"):
        pq.write_table(_with_value(table, clock, 1, 9.0), path)
        assert record.parquet_digest(path) == digest
    pq.write_table(_with_value(table, "fitness_max", 1, 0.41), path)
    assert record.parquet_digest(path)["sha256"] != digest["sha256"]


def _manifest(tmp: str) -> dict:
    return {
        "status": "complete",
        "config": {"strategy": {"name": "coev"}, "seed": 0, "out": f"{tmp}/run"},
        "command": ["/a/python", "-m", "hexapod_ga", "seed=0", f"out={tmp}/run"],
        "git": {"commit": "fcd59ae0d58853698cb20fe7973b531016c03709", "dirty": False},
        "environment_lock_sha256": "8e4b",
        "packages": {"numpy": "2.4.6"},
        "python": "3.11.7",
        "host": {"name": "vm", "platform": "Linux"},
        "started": "2026-12-17T03:32:17+00:00",
        "resumed": [],
        "finished": "2026-12-17T03:32:34+00:00",
        "evaluations": 1500,
    }


def _digest(tmp_path: Path, name: str, obj: dict, tmp: str) -> dict:
    path = tmp_path / name
    path.write_text(json.dumps(obj, indent=2))
    return record.output_digest(path, tmp)


def test_manifest_digest_ignores_provenance_and_sees_results(tmp_path):
    digest = _digest(tmp_path, "manifest.json", _manifest("/tmp/x1"), "/tmp/x1")
    elsewhere = _manifest("/tmp/x2")
    elsewhere.update(
        command=["/b/python", *elsewhere["command"][1:]],
        git={"commit": "0" * 40, "dirty": True},
        environment_lock_sha256="ffff",
        packages={"numpy": "9.9"},
        python="3.11.9",
        host={"name": "node7", "platform": "other"},
        started="2030-01-01T00:00:00+00:00",
        resumed=["2030-01-01T00:00:05+00:00"],
        finished="2030-01-01T00:00:09+00:00",
    )
    assert _digest(tmp_path, "manifest.json", elsewhere, "/tmp/x2") == digest
    for key, value in [("evaluations", 1450), ("status", "failed"), ("config", {"seed": 1})]:
        changed = {**_manifest("/tmp/x1"), key: value}
        other = _digest(tmp_path, "manifest.json", changed, "/tmp/x1")
        assert other["sha256"] != digest["sha256"]
        assert [k for k in digest["fields"] if digest["fields"][k] != other["fields"][k]] == [key]


def test_best_json_digest_sees_every_field(tmp_path):
    best = {
        "fitness": 0.7282745192304726,
        "genome": [[[0.17, 4.43, -0.49]]],
        "evaluation": 1415,
        "generation": 4,
        "strategy": "coev",
        "seed": 0,
    }
    digest = _digest(tmp_path, "best.json", best, "/tmp/x")
    changes = {
        "fitness": math.nextafter(best["fitness"], 1.0),
        "genome": [[[0.17, 4.43, -0.48]]],
        "evaluation": 1416,
        "generation": 5,
        "strategy": "centralized",
        "seed": 1,
    }
    for key, value in changes.items():
        other = _digest(tmp_path, "best.json", {**best, key: value}, "/tmp/x")
        assert other["sha256"] != digest["sha256"], key


def test_differences_name_the_file_and_column_that_changed():
    table = _table()
    entry = {"command": "c", "outputs": {"e.parquet": record.table_digest(table)}, "headline": {}}
    changed = _with_value(table, "fitness", 2, 0.75)
    other = {**entry, "outputs": {"e.parquet": record.table_digest(changed)}}
    assert record.differences(entry, entry) == []
    assert record.differences(entry, other) == ["e.parquet: column fitness"]
