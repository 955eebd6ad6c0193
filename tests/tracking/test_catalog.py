"""The catalog of runs on made-up run folders: every state told apart, every number from the
folder's own records, and nothing written into a folder nor any lock taken while it reads."""

from __future__ import annotations

import builtins
import fcntl
import io
import json
import os

import pandas as pd
import pytest
from support.catalog_folders import LockHolder, make_folders, run_dir
from support.run_folders import files_and_hashes

from hexapod_ga.runfolder import layout
from hexapod_ga.tracking import listing
from hexapod_ga.tracking.catalog import State, read_run_folder
from hexapod_ga.tracking.lock_view import LockTable

COUNTS = {"finished": 3, "stopped": 2, "running": 1, "unreadable": 1, "empty": 1}


@pytest.fixture(scope="module")
def folders(tmp_path_factory):
    root = tmp_path_factory.mktemp("catalog")
    return root, make_folders(root, COUNTS)


def by_path(entries):
    return {entry.path: entry for entry in entries}


def test_every_state_is_told_apart(folders):
    root, made = folders
    with LockHolder(made["running"]) as holder:
        entries = by_path(listing.catalog(root / "data/runs"))
    assert len(entries) == sum(COUNTS.values())
    for state, paths in made.items():
        for path in paths:
            assert entries[str(path)].state is State[state], (path, entries[str(path)].status)
    (running,) = made["running"]
    assert entries[str(running)].status == f"running (pid {holder.pid})"
    stopped = entries[str(made["stopped"][0])]  # decentralized: 5 generations of 50
    assert stopped.status == "stopped at 250 of 1500"
    coev = entries[str(made["stopped"][1])]
    assert coev.strategy == "coev" and coev.status == "stopped at 300 of 1500"
    assert entries[str(made["unreadable"][0])].status == "unreadable: manifest.json"
    assert entries[str(made["empty"][0])].status == "empty"


def test_a_killed_runs_lock_file_left_behind_is_not_a_running_run(folders):
    # the .lock of every made-up folder holds the pid 4242 of a run long gone
    _, made = folders
    (running,) = made["running"]
    assert (running / layout.LOCK).read_text() == "4242\n"
    assert read_run_folder(running, LockTable()).status == "stopped at 250 of 1500"


def test_a_finished_runs_numbers_are_its_records(folders):
    _, made = folders
    folder = made["finished"][0]
    entry = read_run_folder(folder, LockTable())
    generations = pd.read_parquet(folder / layout.GENERATIONS)
    manifest = json.loads((folder / layout.MANIFEST).read_text())
    best = json.loads((folder / layout.BEST).read_text())
    assert (entry.engine, entry.fitness, entry.scale, entry.legs) == (
        "pybullet",
        "paper",
        "smoke",
        6,
    )
    assert (entry.strategy, entry.ablate, entry.seed) == ("decentralized", "none", 0)
    assert entry.evaluations == entry.total == generations["evaluations"].iloc[-1] == 1500
    assert entry.budget == 1500
    assert entry.best_fitness == best["fitness"]
    assert entry.cpu_time == generations["cpu_time"].iloc[-1]
    assert entry.wall_time == generations["wall_time"].iloc[-1]
    assert entry.commit == manifest["git"]["commit"] and entry.dirty == manifest["git"]["dirty"]
    assert (entry.started, entry.finished) == (manifest["started"], manifest["finished"])


def test_a_stopped_runs_progress_and_clocks_are_its_checkpoints(folders):
    from hexapod_ga.runfolder.checkpoint import read_checkpoint

    _, made = folders
    folder = made["stopped"][0]
    run = read_checkpoint(folder / layout.CHECKPOINT).run
    entry = read_run_folder(folder, LockTable())
    assert entry.evaluations == run["evaluations"] == 250
    assert entry.best_fitness == run["best_fitness"]
    assert (entry.cpu_time, entry.wall_time) == (run["cpu_time"], run["wall_time"])
    assert entry.finished is None


def test_a_cut_journal_and_a_pickle_checkpoint_are_unreadable_naming_the_file(tmp_path):
    made = make_folders(tmp_path, {"stopped": 2})
    cut, old = made["stopped"]
    os.truncate(cut / layout.JOURNAL, 100)
    (old / layout.CHECKPOINT).rename(old / layout.OLD_CHECKPOINT)
    assert read_run_folder(cut, LockTable()).status == f"unreadable: {layout.JOURNAL}"
    assert read_run_folder(old, LockTable()).status == f"unreadable: {layout.OLD_CHECKPOINT}"


def test_a_run_of_an_older_version_is_running_while_its_process_holds_it(tmp_path):
    """An older version's run, still going, keeps a pickle checkpoint: never read, the run is
    shown running (its progress not known); once its process is gone, unreadable."""
    made = make_folders(tmp_path, {"stopped": 1})
    (old,) = made["stopped"]
    (old / layout.CHECKPOINT).rename(old / layout.OLD_CHECKPOINT)
    with LockHolder([old]) as holder:
        entry = read_run_folder(old, LockTable())
    assert entry.state is State.running and entry.evaluations is None
    assert (
        entry.status
        == f"running (pid {holder.pid}; its checkpoint.pkl of an older version not read)"
    )
    assert read_run_folder(old, LockTable()).status == f"unreadable: {layout.OLD_CHECKPOINT}"


def test_whether_a_run_is_running_is_unknown_where_the_kernel_cannot_say(folders, tmp_path):
    _, made = folders
    nowhere = LockTable(proc_locks=tmp_path / "no-such-table")
    entry = read_run_folder(made["stopped"][0], nowhere)
    assert entry.state is State.unknown and "/proc/locks" in entry.status
    # a finished run is finished, whoever might hold its lock
    assert read_run_folder(made["finished"][0], nowhere).state is State.finished


def test_a_damaged_run_shows_its_damage_in_a_column(tmp_path):
    made = make_folders(tmp_path, {"finished": 1})
    (folder,) = made["finished"]
    manifest = json.loads((folder / layout.MANIFEST).read_text())
    manifest["config"]["damage"] = {"leg": 2, "at": 0.5}
    (folder / layout.MANIFEST).write_text(json.dumps(manifest))
    assert (
        read_run_folder(folder, LockTable()).damage == "leg 2 at 0.5"
    )  # not as the project writes
    manifest["config"]["damage"] = {"leg": "1", "at": 600, "mode": "locked"}
    (folder / layout.MANIFEST).write_text(json.dumps(manifest))
    assert read_run_folder(folder, LockTable()).damage == "1@600"


def test_the_catalog_writes_nothing_into_a_folder_and_takes_no_lock(folders, monkeypatch):
    root, made = folders
    before = files_and_hashes(root)
    stats = {path: os.stat(path) for path in root.rglob("*")}

    def no_lock(*args, **kwargs):
        raise AssertionError("the catalog took a lock")

    real_open, real_os_open = builtins.open, os.open

    def read_only_open(file, mode="r", *args, **kwargs):
        assert set(mode) <= set("rbt"), f"the catalog opened {file} with mode {mode}"
        return real_open(file, mode, *args, **kwargs)

    def read_only_os_open(path, flags, *args, **kwargs):
        assert flags & (os.O_WRONLY | os.O_RDWR | os.O_CREAT) == 0, f"opened {path} to write"
        return real_os_open(path, flags, *args, **kwargs)

    with LockHolder(made["running"]):
        for name in ("flock", "lockf"):
            monkeypatch.setattr(fcntl, name, no_lock)
        monkeypatch.setattr(builtins, "open", read_only_open)
        monkeypatch.setattr(os, "open", read_only_os_open)
        entries = listing.catalog(root / "data/runs")
        listing.table(entries), listing.csv_text(entries), listing.json_text(entries)
        monkeypatch.undo()
    assert files_and_hashes(root) == before
    for path, stat in stats.items():
        assert os.stat(path).st_mtime_ns == stat.st_mtime_ns, path


def test_filters_sorting_and_the_summary_lines(folders):
    root, _ = folders
    entries = listing.catalog(root / "data/runs")
    coev = listing.choose(entries, ["strategy=coev"])
    assert {e.strategy for e in coev} == {"coev"} and len(coev) == 3
    several = listing.choose(entries, ["strategy=coev,centralized"], ["stopped"])
    assert {(e.strategy, e.state) for e in several} == {
        ("coev", State.stopped),
        ("centralized", State.stopped),
    }
    seeds = [e.seed for e in listing.ordered(entries, ["seed"])]
    assert seeds == sorted(seeds)
    by_best = listing.ordered(entries, ["best_fitness"])
    values = [e.best_fitness for e in by_best if e.best_fitness is not None]
    assert values == sorted(values) and by_best[-1].best_fitness is None  # none last
    assert listing.ordered(entries, ["best"]) == by_best  # the table's heading for the field
    assert listing.choose(entries, ["run=" + coev[0].path]) == coev[:1]
    text = listing.table(entries)
    summary = text[text.index("\n\n") + 2 :].splitlines()
    assert [line.split()[:2] for line in summary] == [
        ["finished", "3"],
        ["stopped", "3"],
        ["unreadable", "1"],
        ["empty", "1"],
        ["all", "8"],
    ]
    assert summary[0].endswith("3 runs, 4,500 evaluations, 225 CPU s")
    assert summary[3].endswith("1 run, 0 evaluations")


def test_csv_and_json_hold_every_field_of_every_run(folders):
    root, _ = folders
    entries = listing.catalog(root / "data/runs")
    rows = json.loads(listing.json_text(entries))
    frame = pd.read_csv(io.StringIO(listing.csv_text(entries)))
    assert [row["path"] for row in rows] == [entry.path for entry in entries]
    assert list(frame.columns) == list(rows[0]) == list(listing.FIELDS)
    assert frame["status"].tolist() == [entry.status for entry in entries]


@pytest.mark.parametrize(
    ("where", "state", "sort", "line"),
    [
        (["seed"], [], [], "--where=seed is not allowed: KEY=VALUE with KEY one of path, state"),
        (["colour=red"], [], [], "--where=colour=red is not allowed: KEY=VALUE with KEY one of"),
        ([], ["asleep"], [], "--state=asleep is not allowed: one of finished, running, stopped"),
        ([], [], ["colour"], "--sort=colour is not allowed: one of path, state, status"),
    ],
)
def test_a_wrong_filter_or_sort_key_is_one_line_naming_it(where, state, sort, line):
    from hexapod_ga.config.usage import UsageError

    with pytest.raises(UsageError) as refused:
        listing.ordered(listing.choose([], where, state), sort)
    assert str(refused.value).startswith(line)


def test_run_folders_are_found_by_their_layout_and_not_looked_into(tmp_path):
    from hexapod_ga.tracking.catalog import find_folders

    made = make_folders(tmp_path, {"finished": 1, "empty": 1})
    (tmp_path / "data/runs/notes").mkdir()
    runs, summaries = find_folders(tmp_path)
    assert runs == sorted([*made["finished"], *made["empty"]]) and summaries == []
    assert run_dir(tmp_path, "decentralized", 0) in runs
