"""The run folder: its layout and file names, and the only code that writes it.

==============  ==========================================================================
module          what
==============  ==========================================================================
``layout``      every file's name, the folder's path, the run's identity (its columns)
``atomic``      atomic writes, checked Parquet and JSON, ``UnreadableRunFile``
``checkpoint``  the checkpoint as data (JSON and arrays), read without running code
``journal``     the append-only evaluation journal and ``evaluations.parquet`` from it
``lock``        one process per folder: ``flock`` on ``.lock``
``manifest``    resolved config, git state, lock hash, versions, host, times
``occupancy``   what a folder holds and whether a configuration may run in it (read only)
==============  ==========================================================================

May import: ``hexapod_ga.config`` (its ``usage``: a folder a command refuses),
``hexapod_ga.sim`` (the ``Ending`` names of the journal's codes). The run loop
(``hexapod_ga.evolve``) writes through it; the replay and the report read and write through it.
"""

from hexapod_ga.runfolder.atomic import (
    UnreadableRunFile,
    arrow_table,
    atomic_write_bytes,
    atomic_write_json,
    atomic_write_parquet,
    atomic_write_table,
    check_writable,
    parquet_rows,
    read_json,
    read_parquet,
)
from hexapod_ga.runfolder.checkpoint import Allowed, Checkpoint, read_checkpoint, write_checkpoint
from hexapod_ga.runfolder.journal import Journal, evaluations_frame, journal_dtype, journal_records
from hexapod_ga.runfolder.layout import (
    BEST,
    CHECKPOINT,
    CLOCK_COLUMNS,
    CONTACTS,
    EVALUATIONS,
    GAIT_JSON,
    GAIT_PARQUET,
    GENERATIONS,
    JOURNAL,
    LOCK,
    MANIFEST,
    OLD_CHECKPOINT,
    RECORDING,
    ROBUSTNESS,
    run_identity,
)
from hexapod_ga.runfolder.lock import RunFolderBusy, RunFolderLock
from hexapod_ga.runfolder.manifest import new_manifest, now
from hexapod_ga.runfolder.occupancy import Occupancy, check_occupancy, read_manifest

__all__ = [
    "BEST",
    "CHECKPOINT",
    "CLOCK_COLUMNS",
    "CONTACTS",
    "EVALUATIONS",
    "GAIT_JSON",
    "GAIT_PARQUET",
    "GENERATIONS",
    "JOURNAL",
    "LOCK",
    "MANIFEST",
    "Occupancy",
    "OLD_CHECKPOINT",
    "RECORDING",
    "ROBUSTNESS",
    "Allowed",
    "Checkpoint",
    "UnreadableRunFile",
    "Journal",
    "RunFolderBusy",
    "RunFolderLock",
    "arrow_table",
    "atomic_write_bytes",
    "atomic_write_json",
    "atomic_write_parquet",
    "atomic_write_table",
    "check_occupancy",
    "check_writable",
    "evaluations_frame",
    "journal_dtype",
    "journal_records",
    "new_manifest",
    "now",
    "parquet_rows",
    "read_checkpoint",
    "read_json",
    "read_parquet",
    "read_manifest",
    "run_identity",
    "write_checkpoint",
]
