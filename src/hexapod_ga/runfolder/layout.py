"""The run folder's layout: the name of every file in it, its path, and the run it holds.

=========================  ==================================================================
file                        what
=========================  ==================================================================
``evaluations.parquet``     one row per simulated gait (written when the run completes)
``generations.parquet``     one row per effective generation (50 evaluations)
``best.json``               the best gait found: genome, fitness, where it was found
``manifest.json``           resolved config, git commit and dirtiness, lock hash, versions,
                            host, times, status (running, complete, failed)
``checkpoint.npz``          the run's state after its last generation (while running): JSON
                            and arrays, data only (``hexapod_ga.runfolder.checkpoint``)
``evaluations.journal``     evaluations so far, fixed-size binary records (while running)
``.lock``                   the pid of the process that runs (or last ran) the folder; a run
                            holds an exclusive ``flock`` on it for its lifetime
``.hydra/``                 Hydra's record of how the run was composed
``robustness.parquet``      the best gait re-simulated under changed conditions, one row per
                            test (``python -m hexapod_ga.robustness``)
``evolution.rrd``           the run's evolution for the rerun viewer, on request
                            (``hexapod-ga runs --evolution``)
=========================  ==================================================================

Every file is written atomically (a temporary file in the same folder, flushed, fsynced, then
renamed over the old one: ``hexapod_ga.runfolder.atomic``), so a kill leaves the old file or the
new one, never half of one.

Every other module and the workflow (``workflow/rules/common.smk``) take these names from here.
"""

from __future__ import annotations

from dataclasses import asdict
from typing import Any

from hexapod_ga.config import damage, settings
from hexapod_ga.config.settings import SIX_LEGS, Engine, FitnessName, RunConfig

EVALUATIONS = "evaluations.parquet"
GENERATIONS = "generations.parquet"
# generations.parquet's clocks, which go on over a resumed run's sessions: not results, so not
# the same from one run of a seed to the next
CLOCK_COLUMNS = ("wall_time", "cpu_time")
BEST = "best.json"
MANIFEST = "manifest.json"
CHECKPOINT = "checkpoint.npz"
# the checkpoint of versions before 0.2, a pickle: named, never loaded (runfolder.checkpoint)
OLD_CHECKPOINT = "checkpoint.pkl"
JOURNAL = "evaluations.journal"
LOCK = ".lock"
# written by `python -m hexapod_ga.replay` (hexapod_ga.replay.best_gait)
RECORDING = "best.rrd"
GAIT_JSON = "gait.json"
GAIT_PARQUET = "gait.parquet"
CONTACTS = "contacts.parquet"
# written by `python -m hexapod_ga.robustness` (hexapod_ga.replay.robustness_tests)
ROBUSTNESS = "robustness.parquet"
# written on request by `hexapod-ga runs --evolution` (hexapod_ga.tracking.evolution_recording)
EVOLUTION = "evolution.rrd"
# written on request for a damaged run by `python -m hexapod_ga.replay.recovery`
# (hexapod_ga.replay.recovery): a recording of each of three gaits, and what they measure
RECOVERY_RECORDINGS = {
    "before": "recovery-1-before.rrd",
    "at_damage": "recovery-2-at-damage.rrd",
    "recovered": "recovery-3-recovered.rrd",
}
RECOVERY = "recovery.json"

# The folder of a run, fixed by its identity (``RunConfig.out``'s default, the workflow's path);
# its part below data/runs/ names the run's logs and benchmarks in the workflow
RUN_DIR = settings.RUN_DIR
RUN_WILDCARDS = RUN_DIR.removeprefix("data/runs/")
# What a complete run leaves, what a replay adds, what the robustness tests add
RUN_FILES = {"evaluations": EVALUATIONS, "generations": GENERATIONS, "best": BEST}
REPLAY_FILES = {
    "recording": RECORDING,
    "gait_json": GAIT_JSON,
    "gait": GAIT_PARQUET,
    "contacts": CONTACTS,
}
ROBUSTNESS_FILE = ROBUSTNESS

# A run's identity as the run folder's own tables (gait.parquet, robustness.parquet) store it:
# the fitness's name is ``fitness_name`` there, because ``fitness`` is a gait's fitness in m.
# The summaries (hexapod_ga.report) name the same value ``fitness``.
FITNESS_NAME = "fitness_name"
IDENTITY_COLUMNS: tuple[str, ...] = ("engine", FITNESS_NAME, "scale", "strategy", "ablate", "seed")


def run_identity(cfg: RunConfig) -> dict[str, Any]:
    """engine, fitness_name, scale, strategy, ablate, seed of a run, as its tables store them;
    and ``legs`` after them for a robot other than the six-legged Mantis (a row without it is
    six-legged, so a six-legged run's tables are those it had before the leg count was a key),
    and ``damage`` (``"1@600"``) for a run that loses a leg mid-run."""
    identity: dict[str, Any] = {
        "engine": Engine(cfg.sim.engine).value,
        FITNESS_NAME: FitnessName(cfg.fitness.name).value,
        "scale": str(cfg.scale),
        "strategy": str(cfg.strategy.name),
        "ablate": str(cfg.ablate),
        "seed": int(cfg.seed),
    }
    if cfg.robot.legs != SIX_LEGS:
        identity["legs"] = int(cfg.robot.legs)
    failing = damage.of_mapping(asdict(cfg.damage))
    if failing is not None:
        identity["damage"] = failing.text
    return identity
