"""Every file a run folder or a piece holds, tried broken at every door that reads it.

The campaign: each file (:data:`READERS`) of real folders (``support.campaign``: a smoke run,
replayed and tested; a run stopped after its first checkpoint; a piece's summaries), each way of
breaking it that applies (``support.broken_files.KINDS``), each door that reads it.
Every case must end the same way: one line on stderr naming the file and what is wrong
(``PROGRAM: error: ... FILE is unreadable (...)``), exit code 2, not one byte changed anywhere in
the tree (the folders, the files links point to, the door's output folder) and no code from the
folder run. The doors are called in-process, as their command lines call them; one subprocess
per door (slow) shows the command line's own answer. ``docs/guarantees.md`` gives the matrix.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from support.broken_files import HARMED, break_file
from support.campaign import (
    BY_TARGET,
    CASES,
    CATALOG_CASES,
    CATALOG_KNOWN,
    PROGRAMS,
    READERS,
    SUBPROCESS_CASES,
    Folders,
    command_lines,
    doors,
    make_folders,
)
from support.run_folders import files_and_hashes

pytestmark = pytest.mark.sim  # the folders are made with the real engine, once


@pytest.fixture(scope="module")
def folders(tmp_path_factory) -> Folders:
    return make_folders(tmp_path_factory.mktemp("campaign"))


def _tree(root: Path) -> dict[str, str]:
    """Every file under ``root`` and its sha256, every folder and every link's target."""
    entries = {
        path.relative_to(root).as_posix(): (
            f"-> {path.readlink()}" if path.is_symlink() else "folder"
        )
        for path in root.rglob("*")
        if path.is_symlink() or path.is_dir()
    }
    return entries | files_and_hashes(root)


@pytest.mark.parametrize(
    ("folder", "target", "door", "kind"),
    CASES,
    ids=[f"{door} {target.name.strip()} {kind}" for _, target, door, kind in CASES],
)
def test_a_broken_file_is_one_line_exit_2_and_nothing_changed(
    folders, tmp_path, monkeypatch, capsys, folder, target, door, kind
):
    tree = folders.copy(tmp_path / "tree")
    out = tmp_path / "tree" / "out"
    out.mkdir()
    path = tree.file(folder, target.name)
    break_file(path, kind, target, tmp_path / "tree" / "outside")
    monkeypatch.chdir(out)
    monkeypatch.setattr(sys, "argv", list(sys.argv))  # the run's main reads it
    before = _tree(tmp_path)
    capsys.readouterr()
    with pytest.raises(SystemExit) as exit_:
        doors()[door](command_lines(tree, out)[door])
    err = capsys.readouterr().err
    assert exit_.value.code == 2, err
    assert err.count("\n") == 1 and err.startswith(f"{PROGRAMS.get(door, door)}: error: "), err
    assert f"{path} is unreadable (" in err, err
    assert _tree(tmp_path) == before
    assert not (tmp_path / "tree" / HARMED).exists()


@pytest.mark.slow
@pytest.mark.parametrize("door", list(SUBPROCESS_CASES))
def test_each_door_s_command_line_answers_a_broken_file_in_one_line(folders, tmp_path, door):
    folder, name, kind = SUBPROCESS_CASES[door]
    _, target = BY_TARGET[(folder, name)]
    assert door in READERS[(folder, target)] and kind in target.kinds
    tree = folders.copy(tmp_path / "tree")
    out = tmp_path / "tree" / "out"
    out.mkdir()
    path = tree.file(folder, name)
    break_file(path, kind, target, tmp_path / "tree" / "outside")
    before = _tree(tmp_path)
    command = [sys.executable, "-m", door, *command_lines(tree, out)[door]]
    answer = subprocess.run(command, cwd=out, capture_output=True, text=True, timeout=300)
    assert answer.returncode == 2, answer.stderr
    lines = [line for line in answer.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith(f"{PROGRAMS.get(door, door)}: error: "), lines
    assert f"{path} is unreadable (" in lines[0]
    assert _tree(tmp_path) == before
    assert not (tmp_path / "tree" / HARMED).exists()


def _catalog_case(folder: str, target, kind: str):
    known = CATALOG_KNOWN.get((folder, target.name, kind))
    marks = [pytest.mark.xfail(reason=known, strict=True)] if known else []
    return pytest.param(folder, target, kind, marks=marks, id=f"{target.name} {kind}")


@pytest.mark.parametrize(
    ("folder", "target", "kind"), [_catalog_case(*case) for case in CATALOG_CASES]
)
def test_the_catalog_lists_a_tree_with_a_broken_file_without_error_changing_nothing(
    folders, tmp_path, capsys, folder, target, kind
):
    runs_command = pytest.importorskip("hexapod_ga.tracking.runs_command")
    tree = folders.copy(tmp_path / "tree")
    break_file(tree.file(folder, target.name), kind, target, tmp_path / "tree" / "outside")
    before = _tree(tmp_path)
    capsys.readouterr()
    assert runs_command.main([str(tmp_path / "tree")]) == 0
    assert capsys.readouterr().err == ""
    assert _tree(tmp_path) == before
    assert not (tmp_path / "tree" / HARMED).exists()
