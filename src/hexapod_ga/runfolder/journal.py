"""The evaluation journal: append-only fixed-size records, committed by the checkpoint's count.

The journal is the one file of a run folder that is not written atomically, by design: the
checkpoint records how many of its records are committed, and a resumed run truncates whatever a
crash left beyond that, so a torn last record is harmless. Each record ends with the CRC-32 of
its other bytes (``check``), so that a committed record altered since it was written is named
on resume, not taken into the run.
"""

from __future__ import annotations

import contextlib
import os
import zlib
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from hexapod_ga.config import robot
from hexapod_ga.runfolder.atomic import UnreadableRunFile, writing
from hexapod_ga.runfolder.contents import check_file
from hexapod_ga.runfolder.layout import CHECKPOINT

if TYPE_CHECKING:
    import pandas as pd


def journal_dtype(legs: int = robot.SIX_LEGS) -> np.dtype:
    """One evaluation's record in the journal of a run of the Mantis with ``legs`` legs."""
    return np.dtype(
        [
            ("evaluation", "<i8"),
            ("generation", "<i8"),
            ("scored_leg", "<i8"),
            ("fitness", "<f8"),
            ("genome", "<f8", (robot.mantis(legs).genome_size,)),
            ("ending", "<i1"),  # hexapod_ga.sim.Ending.code
            ("end_step", "<i4"),  # window steps simulated
            ("reused", "?"),  # the fitness of an earlier, bit-identical gait, not simulated
            ("check", "<u4"),  # CRC-32 of the record's bytes before it (record_checks)
        ]
    )


def record_checks(records: np.ndarray) -> np.ndarray:
    """``(n,)`` uint32: the CRC-32 of each record's bytes before its ``check``."""
    if not len(records):
        return np.zeros(0, dtype=np.uint32)
    raw = np.ascontiguousarray(records).view(np.uint8).reshape(len(records), -1)[:, :-4]
    return np.fromiter((zlib.crc32(row) for row in raw), dtype=np.uint32, count=len(records))


class Journal:
    """Append-only fixed-size records of evaluations, committed by the checkpoint's count.

    Args:
        path: the journal's file.
        legs: the leg count of the run's robot, which fixes a record's size.
    """

    def __init__(self, path: Path, legs: int = robot.SIX_LEGS) -> None:
        self.path = Path(path)
        self.dtype = journal_dtype(legs)

    def check(self, n_records: int) -> None:
        """That the journal holds the ``n_records`` the checkpoint counts; reads, writes nothing.

        Raises:
            UnreadableRunFile: the journal is missing (with records counted), is not a file (a
                link, a folder), holds fewer records than ``n_records``, or its first
                ``n_records`` are not evaluations 0 .. n-1 with their checks and finite fitness.
        """
        check_file(self.path)
        if not self.path.exists():
            if n_records:
                raise UnreadableRunFile(
                    self.path, f"missing, and {CHECKPOINT} counts {n_records} evaluations in it"
                )
            return
        size = self.path.stat().st_size
        if size < n_records * self.dtype.itemsize:
            self._refuse_unchecked(n_records)
            raise UnreadableRunFile(
                self.path,
                f"cut short: {size // self.dtype.itemsize} whole records where {CHECKPOINT} "
                f"counts {n_records}",
            )
        committed = np.fromfile(self.path, dtype=self.dtype, count=n_records)
        if not np.array_equal(committed["evaluation"], np.arange(n_records)):
            self._refuse_unchecked(n_records)
            raise UnreadableRunFile(
                self.path, f"its records are not the evaluations 0-{n_records - 1} in order"
            )
        altered = np.flatnonzero(record_checks(committed) != committed["check"])
        if altered.size:
            raise UnreadableRunFile(
                self.path, f"record {altered[0]} does not match its check: altered since written"
            )
        if not np.isfinite(committed["fitness"]).all():
            row = int(np.flatnonzero(~np.isfinite(committed["fitness"]))[0])
            raise UnreadableRunFile(
                self.path, f"record {row}'s fitness is {committed['fitness'][row]}, not a number"
            )

    def _refuse_unchecked(self, n_records: int) -> None:
        """``UnreadableRunFile`` naming the layout of earlier versions (records without their
        ``check``) if the journal's first ``n_records`` are evaluations 0 .. n-1 in it."""
        unchecked = np.dtype([(name, self.dtype[name]) for name in self.dtype.names[:-1]])
        if self.path.stat().st_size < n_records * unchecked.itemsize:
            return
        records = np.fromfile(self.path, dtype=unchecked, count=n_records)
        if np.array_equal(records["evaluation"], np.arange(n_records)):
            raise UnreadableRunFile(
                self.path,
                "a journal of a version whose records carried no check",
                f"finish the run with the version that made it (its manifest's git.commit), or "
                f"remove it and {CHECKPOINT} to start the run again",
            )

    def truncate(self, n_records: int) -> None:
        """Keep the first ``n_records`` (creating the file if needed), drop anything after.

        Raises:
            UnreadableRunFile: as :meth:`check`.
        """
        self.check(n_records)
        if not self.path.exists():
            self.path.touch()
            return
        # whatever a crash left beyond the checkpoint's count was never committed: drop it
        os.truncate(self.path, n_records * self.dtype.itemsize)

    def append(self, records: np.ndarray) -> None:
        """Append records (their ``check`` computed here) and flush them to the disk.

        Raises:
            RunFolderUnwritable: the disk is full, or the folder cannot be written (a record torn
                by it is past the checkpoint's count: :meth:`truncate` drops it on resume).
        """
        records = records.astype(self.dtype, copy=True)
        records["check"] = record_checks(records)
        with writing(self.path), open(self.path, "ab") as f:
            f.write(records.tobytes())
            f.flush()
            os.fsync(f.fileno())

    def read(self) -> np.ndarray:
        return np.fromfile(self.path, dtype=self.dtype)

    def remove(self) -> None:
        with contextlib.suppress(FileNotFoundError):
            self.path.unlink()


def journal_records(
    first_evaluation: int,
    generation: int,
    scored_leg: np.ndarray,
    fitness,
    genomes,
    ending,
    end_step,
    reused,
) -> np.ndarray:
    """One batch's journal records; ``genomes`` ``(n, N, 3, 3)``, ``ending`` as ``Ending.code``
    integers."""
    n = len(fitness)
    genomes = np.asarray(genomes)
    rec = np.empty(n, dtype=journal_dtype(genomes.shape[1]))
    rec["evaluation"] = np.arange(first_evaluation, first_evaluation + n)
    rec["generation"] = generation
    rec["scored_leg"] = scored_leg
    rec["fitness"] = fitness
    rec["genome"] = genomes.reshape(n, -1)
    rec["ending"] = ending
    rec["end_step"] = end_step
    rec["reused"] = reused
    return rec


def evaluations_frame(
    records: np.ndarray,
    strategy: str,
    ablate: str,
    seed: int,
    effective_generation: int,
    mantis: robot.Mantis | None = None,
) -> pd.DataFrame:
    """The ``evaluations.parquet`` table from journal records.

    The columns of earlier versions come first, unchanged; then ``ended`` (why the evaluation
    ended: ``hexapod_ga.sim.Ending``), ``end_step`` (window steps simulated) and ``reused``
    (True: the gait is bit-identical to an earlier one of the run, whose fitness it was given
    without a new simulation; it still counts against the budget).
    """
    # imported here: python -m hexapod_ga.robustness imports this module, not pandas (0.3 s)
    import pandas as pd

    from hexapod_ga.sim.simulator import Ending

    columns: dict[str, Any] = {
        "evaluation": records["evaluation"],
        "generation": records["generation"],
        "effective_generation": records["evaluation"] // effective_generation,
        "fitness": records["fitness"],
        "scored_leg": records["scored_leg"],
    }
    genome = records["genome"]
    mantis = robot.mantis() if mantis is None else mantis
    for i, name in enumerate(mantis.genome_column_names()):
        columns[name] = genome[:, i]
    frame = pd.DataFrame(columns)
    frame["strategy"] = strategy
    frame["ablate"] = ablate
    frame["seed"] = np.int64(seed)
    frame["ended"] = [Ending.from_code(code).value for code in records["ending"]]
    frame["end_step"] = records["end_step"].astype(np.int64)
    frame["reused"] = records["reused"].astype(bool)
    return frame
