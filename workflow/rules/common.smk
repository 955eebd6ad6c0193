# The sweep, the paths of run folders and summaries, job resources: declared here, computed by
# the package (hexapod_ga.config.sweep, unit-tested there). Rules call these by name (no
# lambdas in rules). See docs/pipeline.md.

import os
import sys

from hexapod_ga.config import choices, damage, usage
from hexapod_ga.config.settings import legs_folder
from hexapod_ga.config.sweep import checks, scale_jobs, targets
from hexapod_ga.evolve.strategies import strategy_names
from hexapod_ga.report.summaries.summary_layout import SUMMARY_FILES
from hexapod_ga.runfolder import layout, manifest

# The sweep checked (its schema, and the names of the package's registries: the one list that
# Hydra, the report and these checks read), and what a job of its scale asks for
# (workflow/scales/<scale>.yaml, which Hydra never reads); a mistake is one line,
# `snakemake: error: ...`, and exit 2, before any job is planned.
SCALE_JOBS = scale_jobs.ScaleJobFiles(workflow.basedir)
try:
    SWEEP = checks.read_sweep(
        config,
        os.path.join(workflow.basedir, "workflow", "schemas", "sweep.schema.yaml"),
        strategy_names(),
    )
    FINDINGS_ANCHORS = SCALE_JOBS.of(SWEEP.scale).anchors_option()
    if SWEEP.damages != (damage.NONE,):  # composes runs (Hydra): only for a sweep with a damage
        from hexapod_ga.evolve.sweep_runs import check_damages

        check_damages(SWEEP)
except usage.UsageError as error:
    usage.refuse("snakemake", error)

TARGETS = targets.Targets(
    SWEEP,
    targets.FileNames(
        run=layout.RUN_FILES,
        replay=layout.REPLAY_FILES,
        robustness=layout.ROBUSTNESS_FILE,
        summary=SUMMARY_FILES,
    ),
)

# Rules run `python -m ...`: make `python` the interpreter that runs Snakemake (the project's
# environment), whether or not that environment is activated in the calling shell. With
# `--sdm conda`, conda's activation puts its own environment first again.
os.environ.update(PATH=os.pathsep.join([os.path.dirname(sys.executable), os.environ.get("PATH", "")]))


wildcard_constraints:
    engine="|".join(choices.ENGINES),
    fitness="|".join(choices.FITNESSES),
    scale="|".join(choices.SCALES),
    strategy="|".join(strategy_names()),
    ablate="|".join(choices.CONDITIONS),
    seed=r"\d+",
    legs="|".join(legs_folder(n) for n in choices.LEG_COUNTS),
    damage=damage.FOLDER_PATTERN,


# A run's folder is fixed by its wildcards; the default `out` of `python -m hexapod_ga` is the
# same path (hexapod_ga.runfolder.layout), so runs of every engine and fitness live side by side.
# Its part below data/runs/ names the run's logs and benchmarks.
RUN_DIR = layout.RUN_DIR
RUN_WILDCARDS = layout.RUN_WILDCARDS
# What a complete run leaves, as `evolve`'s declared outputs. Not declared: the checkpoint, so
# that it survives an interrupted job and the rerun resumes from it; and manifest.json, which
# exists from the run's start (status "running"), so that a killed job leaves no declared
# output behind for Snakemake to call incomplete. The engine writes best.json last.
RUN_FILES = layout.RUN_FILES
# What `python -m hexapod_ga.replay` and `python -m hexapod_ga.robustness` add to a run's folder.
REPLAY_FILES = layout.REPLAY_FILES
ROBUSTNESS_FILE = layout.ROBUSTNESS_FILE
# A setting: the sweep's axes but strategy, condition and seed; one summary folder each.
SETTING = targets.SETTING
SUMMARY = TARGETS.summary
GAITS_SUMMARY = TARGETS.gaits_summary
ROBUSTNESS_SUMMARY = TARGETS.robustness_summary
GAITS_PARQUET = TARGETS.gaits_parquet
FIGURES = targets.FIGURES
TABLE = targets.TABLE
GAITS_TABLE = targets.GAITS_TABLE
ROBUSTNESS_TABLE = targets.ROBUSTNESS_TABLE
RECOVERY_TABLE = targets.RECOVERY_TABLE
FINDINGS = targets.FINDINGS
LOGS = "data/logs"
# Snakemake's measure of each run, replay and robustness job: wall and CPU seconds, memory.
BENCHMARKS = "data/benchmarks"
# A `params:` value of the robustness rule: when the code that decides a test's result changes,
# Snakemake's params rerun trigger tests every best gait again.
ROBUSTNESS_CODE = manifest.source_hash(
    workflow.basedir, targets.robustness_sources(workflow.basedir)
)


# A sweep in pieces: refused before anything is planned if its pieces do not join.
if SWEEP.pieces:
    from hexapod_ga.report import pieces  # only for pieces: pandas and plotting

    for setting in SWEEP.settings():
        try:
            pieces.check_pieces(
                [
                    pieces.read_piece(folder, SWEEP.robustness)
                    for folder in TARGETS.piece_summary_folders(setting)
                ]
            )
        except pieces.JoinError as error:
            usage.refuse("snakemake", usage.UsageError("pieces", list(SWEEP.pieces), str(error)))
