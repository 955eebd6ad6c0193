"""What the report reads of each file of a setting's summary (``summary_layout.SUMMARY_FILES``):
its JSON shape or Parquet table, held as it is read (``hexapod_ga.runfolder.contents``), so that
a piece from elsewhere is refused in one line before it is joined (``hexapod_ga.report.pieces``).

The rows of a summary are those of the run folders' tables (``hexapod_ga.runfolder.schemas``),
with the run's path (a label of the run, never opened: ``contents.RunPath``); the values that
become the report's file names are names (``contents.Name``), which no path can be.
"""

from __future__ import annotations

from dataclasses import replace

from hexapod_ga.runfolder import schemas
from hexapod_ga.runfolder.contents import (
    Fields,
    Integer,
    ListOf,
    Maybe,
    Name,
    Number,
    RunPath,
    Text,
)
from hexapod_ga.runfolder.tables import Column, Table

REMAKE = "make the piece's summaries again (`snakemake ... -- summaries` in its folder)"
# a run in a summary (hexapod_ga.report.summaries.run_order.KEYS)
KEYS = {
    "engine": schemas.NAME,
    "fitness": schemas.NAME,
    "strategy": schemas.NAME,
    "ablate": schemas.NAME,
    "seed": schemas.SEED,
}
RUN = tuple(KEYS)
PATH = Column("path")

CURVES = Table(
    {
        **KEYS,
        "effective_generation": schemas.COUNT,
        "evaluations": schemas.COUNT,
        "fitness_mean": schemas.NUMBER,
        "fitness_max": schemas.NUMBER,
        "best_so_far": schemas.NUMBER,
    },
    numbered="effective_generation",
    within=RUN,
    remedy=REMAKE,
)
FINALS = Table(
    {
        **KEYS,
        "best_fitness_common": schemas.NUMBER,
        "best_fitness": schemas.NUMBER,
        "evaluations": schemas.COUNT,
        "generations": schemas.COUNT,
        "run": PATH,
    },
    remedy=REMAKE,
)
GAIT_RUNS = replace(schemas.GAIT.with_columns(run_dir=PATH), remedy=REMAKE)
CONTACTS = replace(schemas.CONTACTS.with_columns(run=schemas.NAME), within=("run",), remedy=REMAKE)
ROBUSTNESS = replace(schemas.ROBUSTNESS, remedy=REMAKE)

RUN_RECORD = Fields(
    {
        "engine": Name(),
        "fitness": Name(),
        "strategy": Name(),
        "ablate": Name(),
        "seed": Integer(0),
        "run": RunPath(),
        "evaluations": Integer(0),
        "git_commit": Maybe(Text()),
        "code_sha256": Maybe(Text()),
        "environment_lock_sha256": Maybe(Text()),
    }
)
SHARED = {
    "engine": Name(),
    "fitness": Name(),
    "scale": Name(),
    "budget": Integer(1),
    "window": Number(),
    "physics_step": Number(),
    "control_step": Number(),
    "legs": Maybe(Integer(1)),
    "runs": ListOf(RUN_RECORD),
}
META = Fields(
    {
        **SHARED,
        "effective_generation": Integer(1),
        "settings": Fields({}),
        "strategy_settings": Fields({}),
    }
)
ROBUSTNESS_META = Fields(SHARED)
