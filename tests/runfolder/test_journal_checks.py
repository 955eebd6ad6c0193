"""The journal's records each carry the CRC-32 of their bytes: a committed record altered since
it was written, a fitness that is no number, and a journal of the layout before the checks are
named on resume, one line each, and the file is left as it was."""

from __future__ import annotations

import numpy as np
import pytest

from hexapod_ga.runfolder import atomic, layout
from hexapod_ga.runfolder.journal import Journal, journal_dtype, record_checks


def written(path, n: int) -> Journal:
    journal = Journal(path)
    journal.truncate(0)
    rows = np.zeros(n, dtype=journal_dtype())
    rows["evaluation"] = np.arange(n)
    rows["fitness"] = np.arange(n) * 0.5
    journal.append(rows)
    return journal


def test_each_record_carries_the_check_of_its_bytes(tmp_path):
    records = written(tmp_path / layout.JOURNAL, 5).read()
    assert (records["check"] == record_checks(records)).all()
    assert len(set(records["check"].tolist())) == 5


def test_a_record_altered_since_written_is_named(tmp_path):
    journal = written(tmp_path / layout.JOURNAL, 6)
    records = np.fromfile(journal.path, dtype=journal.dtype)
    records["fitness"][3] = 99.0  # its check left as it was: what a stray write does
    records.tofile(journal.path)
    before = journal.path.read_bytes()
    with pytest.raises(atomic.UnreadableRunFile, match="record 3 does not match its check"):
        journal.check(6)
    journal.check(3)  # the records before it are whole: a run counting 3 resumes
    assert journal.path.read_bytes() == before


@pytest.mark.parametrize("value", [np.nan, np.inf])
def test_a_fitness_that_is_no_number_is_named_even_with_its_check(tmp_path, value):
    journal = written(tmp_path / layout.JOURNAL, 4)
    records = np.fromfile(journal.path, dtype=journal.dtype)
    records["fitness"][2] = value
    records["check"] = record_checks(records)
    records.tofile(journal.path)
    with pytest.raises(atomic.UnreadableRunFile, match="record 2's fitness is .*, not a number"):
        journal.check(4)


@pytest.mark.parametrize("beyond", [0, 3])
def test_a_journal_of_the_layout_before_the_checks_is_named_with_what_to_do(tmp_path, beyond):
    dtype = journal_dtype()
    unchecked = np.dtype([(name, dtype[name]) for name in dtype.names if name != "check"])
    records = np.zeros(10 + beyond, dtype=unchecked)
    records["evaluation"] = np.arange(10 + beyond)
    path = tmp_path / layout.JOURNAL
    records.tofile(path)
    with pytest.raises(atomic.UnreadableRunFile) as refused:
        Journal(path).check(10)
    assert str(refused.value) == (
        f"{path} is unreadable (a journal of a version whose records carried no check); finish "
        "the run with the version that made it (its manifest's git.commit), or remove it and "
        f"{layout.CHECKPOINT} to start the run again"
    )
