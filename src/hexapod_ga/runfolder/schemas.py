"""What the doors read of each file of a run folder: its JSON :class:`Shape` or Parquet
:class:`Table` (``hexapod_ga.runfolder.contents`` checks them as they are read).

==========================  ========================================================  =========
file                        what is checked                                           read by
==========================  ========================================================  =========
``manifest.json``           status; the config's identity (names, seed), budget,      every door
                            the settings a summary shares; git, hashes, times; the
                            resumptions (the run command)
``best.json``               fitness, the genome's numbers (legs x 3 x 3); a damaged   replay,
                            run's damage (at, the fitness before and rescored)        robustness,
                                                                                      aggregate
``evaluations.parquet``     evaluation (numbered 0, 1, ...), fitness                  aggregate
``generations.parquet``     effective generation (numbered), evaluations, fitness     replay,
                            statistics                                                aggregate
``gait.parquet``            the run's identity, fitness, the measures tabulated        gaits summary
``contacts.parquet``        step (numbered), time, one flag per leg                   gaits summary
``robustness.parquet``      the run's identity, each test's fitness and fraction kept robustness
                                                                                      summary
==========================  ========================================================  =========

Names (engine, fitness, scale, strategy, condition) are held to ``contents.NAME``: letters,
digits, ``_ . -``, so that no value of a file becomes a path that leaves its folder.
"""

from __future__ import annotations

from hexapod_ga.runfolder.contents import (
    Fields,
    Flag,
    Integer,
    ListOf,
    Maybe,
    Name,
    Number,
    OneOf,
    Shape,
    Text,
)
from hexapod_ga.runfolder.tables import Column, Table

STATUSES = ("running", "complete", "failed")
REPLAY_AGAIN = "run `python -m hexapod_ga.replay` on the run folder again"
ROBUSTNESS_AGAIN = "run `python -m hexapod_ga.robustness` on the run folder again"

# -- JSON ---------------------------------------------------------------------------------
SIM = Fields(
    {
        "engine": Maybe(Name()),  # a manifest from before runs named their engine: PyBullet's
        "window": Number(),
        "physics_step": Number(),
        "control_step": Number(),
        "mujoco": Maybe(Fields({"timestep": Number()})),
    }
)
RUN_CONFIG = Fields(
    {
        "strategy": Fields({"name": Name()}),
        "scale": Name(),
        "ablate": Name(),
        "seed": Integer(0),
        "budget": Integer(1),
        "sim": SIM,
        "fitness": Maybe(Fields({"name": Maybe(Name())})),  # before the fitness group: paper's
        "robot": Maybe(Fields({"legs": Integer(1)})),  # a six-legged run's names no robot
        # a leg failing mid-run: no entry in a run without one (hexapod_ga.config.damage)
        "damage": Maybe(Fields({"leg": Name(), "at": Integer(0), "mode": Name()})),
    }
)
# a manifest as each door reads it: its status first (a run in progress is named as one, before
# what it holds); the replay, the robustness tests and the aggregate (RESULTS_MANIFEST); the run
# command, which resumes it and appends to its ``resumed`` (MANIFEST); the gaits' summary, which
# reads the run's fitness only (FITNESS_OF_RUN)
STATUS = Fields({"status": OneOf(*STATUSES)})
RESULTS_MANIFEST = Fields(
    {
        **STATUS.fields,
        "config": RUN_CONFIG,
        "evaluations": Maybe(Integer(0)),
        "git": Maybe(Fields({"commit": Maybe(Text()), "dirty": Maybe(Flag())})),
        "environment_lock_sha256": Maybe(Text()),
        "code_sha256": Maybe(Text()),
        "started": Maybe(Text()),
        "finished": Maybe(Text()),
    }
)
MANIFEST = Fields({**RESULTS_MANIFEST.fields, "resumed": ListOf(Shape())})
FITNESS_OF_RUN = Fields({"config": Fields({"fitness": RUN_CONFIG.fields["fitness"]})})
GENOME = ListOf(ListOf(ListOf(Number(), 3), 3))  # legs x joints x (A, phi, O)
BEST = Fields({"fitness": Number(), "genome": GENOME})
# a damaged run's best.json: where the leg failed, the best before it and that gait scored again
FITNESS = Fields({"fitness": Number()})
DAMAGED_BEST = Fields(
    {
        **BEST.fields,
        "damage": Fields(
            {
                "at": Integer(0),
                "leg": Integer(0),
                "before": Fields({**FITNESS.fields, "genome": GENOME}),
                "rescored": FITNESS,
            }
        ),
    }
)

# -- Parquet ------------------------------------------------------------------------------
NAME = Column("name")
SEED = Column("int", low=0)
COUNT = Column("int", low=0)
NUMBER = Column("float")
FRACTION = Column("float", empty=True, low=0.0, high=1.0)
MEASURE = Column("float", empty=True)  # a gait's measure: empty where it has none

EVALUATIONS = Table(
    {
        "evaluation": COUNT,
        "generation": COUNT,
        "fitness": NUMBER,
        "strategy": NAME,
        "ablate": NAME,
        "seed": SEED,
    },
    numbered="evaluation",
)
GENERATIONS = Table(
    {
        "effective_generation": COUNT,
        "evaluations": COUNT,
        "generation": COUNT,
        "fitness_mean": NUMBER,
        "fitness_max": NUMBER,
        "fitness_min": NUMBER,
        "fitness_std": NUMBER,
        "best_so_far": NUMBER,
    },
    numbered="effective_generation",
)
# a run's identity in its own tables (layout.IDENTITY_COLUMNS); engine and fitness_name may be
# absent from a replay of a version before them, legs from a six-legged run's, damage from an
# undamaged run's
IDENTITY = {
    "engine": Column("name", optional=True),
    "fitness_name": Column("name", optional=True),
    "scale": NAME,
    "strategy": NAME,
    "ablate": NAME,
    "seed": SEED,
    "legs": Column("int", low=1, optional=True),
    "damage": Column("text", optional=True),
}
GAIT = Table(
    {
        **IDENTITY,
        "fitness": NUMBER,
        "tripod_index": FRACTION,
        "mean_duty_factor": FRACTION,
        "stride_frequency": MEASURE,
        "duration": Column("float", low=0.0),
        "airborne_fraction": Column("float", empty=True, low=0.0, high=1.0, optional=True),
        "max_tilt_deg": Column("float", empty=True, optional=True),
        "fell": Column("bool", optional=True),
    },
    remedy=REPLAY_AGAIN,
)
CONTACTS = Table(
    {"step": COUNT, "time": Column("float", low=0.0)},
    rest=Column("bool"),  # one per leg: the foot on the ground
    numbered="step",
    remedy=REPLAY_AGAIN,
)
ROBUSTNESS = Table(
    {
        **IDENTITY,
        "test": NAME,
        "family": Column("text"),
        "fitness": NUMBER,
        "own_fitness": NUMBER,
        "fraction_kept": MEASURE,  # NaN where the own fitness is not positive
    },
    remedy=ROBUSTNESS_AGAIN,
)
