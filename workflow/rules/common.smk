# Helpers of the workflow: the sweep, the paths of run folders and summaries, job resources.
# Rules call these by name (no lambdas in rules). See docs/pipeline.md.

import hashlib
import math
import os
import sys

import jsonschema
import yaml

from hexapod_ga.config import choices, usage
from hexapod_ga.config.settings import SIX_LEGS, legs_folder
from hexapod_ga.config.usage import shown
from hexapod_ga.evolve.strategies import strategy_names
from hexapod_ga.report.summary_layout import SUMMARY_FILES
from hexapod_ga.runfolder import layout

SWEEP_SCHEMA = os.path.join(workflow.basedir, "workflow", "schemas", "sweep.schema.yaml")
# The names a sweep may take, from the package's registry (hexapod_ga.config.choices and the
# strategies' registry): the one list that Hydra, the report and these checks read.
ENGINE_CHOICES = choices.ENGINES
FITNESS_CHOICES = choices.FITNESSES
LEGS_CHOICES = choices.LEG_COUNTS
STRATEGY_CHOICES = strategy_names()


def refuse(message):
    """A user's mistake in the sweep's config: one line, `snakemake: error: ...`, exit 2, before
    any job is planned (the one formatter of every command, hexapod_ga.config.usage)."""
    usage.refuse("snakemake", message)


def check_sweep(config):
    """The config against the sweep's schema; the first error as one line naming the key, its
    value and what is allowed (the key's description in the schema, and its choices)."""
    with open(SWEEP_SCHEMA) as schema_file:
        schema = yaml.safe_load(schema_file)
    errors = sorted(jsonschema.Draft202012Validator(schema).iter_errors(config), key=str)
    if not errors:
        return
    error = jsonschema.exceptions.best_match(errors)
    keys = list(schema["properties"])
    if error.validator == "additionalProperties" and not error.absolute_path:
        unknown = sorted(set(config) - set(keys))[0]
        refuse(f"{unknown}={shown(config[unknown])} is not allowed: the sweep's keys are {', '.join(keys)}")
    if not error.absolute_path:
        refuse(f"the sweep's config is not allowed: {error.message}")
    key = str(error.absolute_path[0])
    described = " ".join(schema["properties"][key]["description"].split())
    choices = error.schema.get("enum")
    allowed = f"one of {', '.join(map(str, choices))}" if choices else described
    refuse(f"{key}={shown(config.get(key))} is not allowed: {allowed}")


def axis_list(key, value, choices):
    """A name-or-list sweep axis (`engine`, `fitness`) as a list of names: one name, or a list
    of distinct ones, each allowed.

    Raises one line naming the key, the value and what is allowed, before the schema's longer
    report (which, for a name-or-list, could only say "not valid under any of the given schemas").
    """
    names = [value] if isinstance(value, str) else value
    if (
        not isinstance(names, list)
        or not names
        or len(set(names)) != len(names)
        or any(name not in choices for name in names)
    ):
        shown = f"[{','.join(map(str, value))}]" if isinstance(value, list) else value
        refuse(
            f"{key}={'' if shown is None else shown} is not allowed: "
            f"{' or '.join(choices)}, or a list of distinct ones "
            f"such as {key}=[{','.join(choices)}]"
        )
    return names


def legs_list(value):
    """The `legs` sweep axis as a list of leg counts: one count (legs=8) or a list of distinct
    ones (legs=[4,6,8]), each a Mantis the robot module builds; one line naming the key, the
    value and what is allowed otherwise. Snakemake passes `--config` values as YAML: numbers,
    or strings where a list is quoted."""
    counts = value if isinstance(value, list) else [value]
    text = [str(count).strip() for count in counts]
    allowed = [str(n) for n in LEGS_CHOICES]
    if not text or len(set(text)) != len(text) or any(t not in allowed for t in text):
        refuse(
            f"legs={shown(value)} is not allowed: {' or '.join(allowed)}, or a list of distinct "
            f"ones such as legs=[{','.join(allowed)}]"
        )
    return [int(t) for t in text]


def switch(key, value):
    """A yes/no sweep key: true or false in conf/sweep.yaml, and `--config key=false` (which
    Snakemake passes as a string) on the command line; one line naming the key otherwise."""
    if isinstance(value, bool):
        return value
    if isinstance(value, str) and value.lower() in ("true", "false"):
        return value.lower() == "true"
    refuse(f"{key}={value} is not allowed: true or false")


def seed_list(value):
    """The `seeds` key: conf/sweep.yaml's count per scale, as it is; or a piece's list of seeds
    (`--config 'seeds=[0,1]'`, which Snakemake passes as strings) as distinct integers >= 0,
    one line naming the key otherwise."""
    if isinstance(value, dict):
        return value
    items = value if isinstance(value, list) else [value]
    text = [str(item) for item in items]
    if not text or not all(t.isdigit() for t in text) or len(set(map(int, text))) != len(text):
        shown = f"[{','.join(text)}]" if isinstance(value, list) else value
        refuse(
            f"seeds={shown} is not allowed: a list of distinct seeds >= 0, such as seeds=[0,1] "
            "(or, in conf/sweep.yaml, a count for each scale)"
        )
    return [int(t) for t in text]


def piece_folders(value):
    """The `pieces` key: the folders of a sweep's pieces, each holding its summaries
    (data/summary/...), to join instead of running; none by default. One line naming the key and
    the folder where one is not a folder."""
    folders = [] if value in (None, "", []) else value if isinstance(value, list) else [value]
    for folder in folders:
        if not os.path.isdir(str(folder)):
            refuse(
                f"pieces={folder} is not allowed: each piece is a folder holding a piece's "
                "summaries (data/summary/...), such as pieces=[docs/results/window/pieces/seeds-0]"
            )
    return [str(folder).rstrip("/") for folder in folders]


def names_in(key, values, allowed):
    """Every name of a list-valued sweep key is allowed; one line naming the key, its value and
    the allowed names where one is not."""
    for value in values:
        if value not in allowed:
            shown_value = shown(config[key]) if key in config else value
            refuse(f"{key}={shown_value} is not allowed: one of {', '.join(allowed) or '(none)'}")


config["robustness"] = switch("robustness", config.get("robustness", True))
config["seeds"] = seed_list(config.get("seeds"))
config["pieces"] = piece_folders(config.get("pieces"))
config["engine"] = axis_list("engine", config.get("engine"), ENGINE_CHOICES)
config["fitness"] = axis_list("fitness", config.get("fitness"), FITNESS_CHOICES)
config["legs"] = legs_list(config.get("legs", SIX_LEGS))
check_sweep(config)
names_in("strategies", config["strategies"], STRATEGY_CHOICES)
names_in("conditions", config["conditions"], choices.CONDITIONS)
names_in("scale", [config["scale"]], choices.SCALES)
if isinstance(config["seeds"], dict):
    for scale_name in choices.SCALES:
        if scale_name not in config["seeds"]:
            refuse(
                f"seeds={shown(config['seeds'])} is not allowed: a count for each scale "
                f"({', '.join(choices.SCALES)}), and {scale_name} has none"
            )
# The engines and fitnesses of the sweep in one order (PyBullet, the reference, first; the
# paper's fitness first), however they were listed: the report draws and tabulates them so.
ENGINES = [name for name in ENGINE_CHOICES if name in config["engine"]]
FITNESSES = [name for name in FITNESS_CHOICES if name in config["fitness"]]
# The leg counts, fewest first, and what each adds to a run's and a summary's path after the
# scale (the `legs` wildcard): nothing for six legs, whose paths are those of a sweep from
# before the axis existed; a slash and "legs-8" for eight.
LEGS = sorted(config["legs"])
LEG_FOLDERS = {legs: legs_folder(legs) for legs in LEGS}
def conditions_of(legs):
    """The configured conditions that the Mantis with `legs` legs has: "none" and the legs it
    has (leg 5 disabled is a condition of six and eight legs, not of four)."""
    return [c for c in config["conditions"] if c == "none" or int(c) < legs]


for condition in config["conditions"]:
    if condition != "none" and int(condition) >= max(LEGS):
        refuse(
            f"conditions={shown(config['conditions'])} is not allowed with "
            f"legs={shown(LEGS if len(LEGS) > 1 else LEGS[0])}: none or a leg index "
            f"0-{max(LEGS) - 1} "
            f"(leg {condition} is a leg of no configured Mantis)"
        )


def legs_of_folder(folder):
    """The leg count of a `legs` wildcard's value: 6 for "", 8 for a slash and "legs-8"."""
    return next(n for n in LEGS_CHOICES if legs_folder(n) == folder)


def robot_override(wildcards):
    """` robot.legs=N` for a run of the Mantis with other than six legs; nothing for six, whose
    run command is that of a sweep from before the axis existed."""
    legs = legs_of_folder(wildcards.legs)
    return "" if legs == SIX_LEGS else f" robot.legs={legs}"


def legs_argument(wildcards):
    """` --legs N` of a summary command for other than six legs; nothing for six."""
    legs = legs_of_folder(wildcards.legs)
    return "" if legs == SIX_LEGS else f" --legs {legs}"


def check_pieces():
    """A sweep in pieces: every configured setting's pieces join (hexapod_ga.report.pieces), or
    one line saying what keeps them apart, before anything is planned."""
    from hexapod_ga.report import pieces as sweep_pieces  # only for pieces: pandas and plotting

    for engine in ENGINES:
        for fitness in FITNESSES:
            for folder in LEG_FOLDERS.values():
                setting = SETTING.format(
                    engine=engine, fitness=fitness, scale=config["scale"], legs=folder
                )
                try:
                    sweep_pieces.check_pieces(
                        [
                            sweep_pieces.read_piece(
                                f"{piece}/data/summary/{setting}", config["robustness"]
                            )
                            for piece in config["pieces"]
                        ]
                    )
                except sweep_pieces.JoinError as error:
                    refuse(f"pieces={shown(config['pieces'])} is not allowed: {error}")

# Rules run `python -m ...`: make `python` the interpreter that runs Snakemake (the project's
# environment), whether or not that environment is activated in the calling shell. With
# `--sdm conda`, conda's activation puts its own environment first again.
os.environ.update(PATH=os.pathsep.join([os.path.dirname(sys.executable), os.environ.get("PATH", "")]))


wildcard_constraints:
    engine="|".join(ENGINE_CHOICES),
    fitness="|".join(FITNESS_CHOICES),
    scale="|".join(choices.SCALES),
    strategy="|".join(STRATEGY_CHOICES),
    ablate="|".join(choices.CONDITIONS),
    seed=r"\d+",
    legs="|".join(legs_folder(n) for n in LEGS_CHOICES),


# A run's folder is fixed by its wildcards; the default `out` of `python -m hexapod_ga` is the
# same path (hexapod_ga.runfolder.layout), so runs of every engine and fitness live side by side.
RUN_WILDCARDS = layout.RUN_WILDCARDS
RUN_DIR = layout.RUN_DIR
# A setting: the sweep's axes other than strategy, condition and seed. One summary per setting.
# `{legs}` follows the scale without a slash: it is "" for six legs or a slash and "legs-8".
SETTING = "{engine}/{fitness}/{scale}{legs}"
# What a complete run leaves (hexapod_ga.runfolder.layout), as `evolve`'s declared outputs. Not
# declared: the checkpoint, so that it survives an interrupted job and the rerun resumes from
# it; and manifest.json, which exists from the run's start (status "running"), so that a killed
# job leaves no declared output behind for Snakemake to call incomplete. The engine writes
# best.json last, after the manifest says "complete".
RUN_FILES = layout.RUN_FILES
# What `python -m hexapod_ga.replay` and `python -m hexapod_ga.robustness` add to a complete
# run's folder.
REPLAY_FILES = layout.REPLAY_FILES
ROBUSTNESS_FILE = layout.ROBUSTNESS_FILE
# One summary per setting (engine, fitness, scale); the tables and figures read those of the
# configured engines and fitnesses. Its file names: hexapod_ga.report.summary_layout.SUMMARY_FILES.
SUMMARY_DIR = f"data/summary/{SETTING}"
SUMMARY = {name: f"{SUMMARY_DIR}/{SUMMARY_FILES[name]}" for name in ("curves", "finals", "meta")}
GAITS_SUMMARY = {
    name: f"{SUMMARY_DIR}/{SUMMARY_FILES[name]}" for name in ("gaits_runs", "gaits_contacts")
}
ROBUSTNESS_SUMMARY = {
    name: f"{SUMMARY_DIR}/{SUMMARY_FILES[name]}" for name in ("robustness_runs", "robustness_meta")
}
# The gaits table's numbers, per condition and strategy (written with the gaits summary).
GAITS_PARQUET = f"{SUMMARY_DIR}/{SUMMARY_FILES['gaits_parquet']}"
FIGURES = "reports/figures"
TABLE = "reports/results.tex"
GAITS_TABLE = "reports/gaits.tex"
ROBUSTNESS_TABLE = "reports/robustness.tex"
# The paper's claims (decentralized ahead of coev, early and in the end; smaller variance) put to
# the summaries (hexapod_ga.report.findings).
FINDINGS = "reports/findings.md"
# Evaluation counts a scale's findings compare at besides a quarter, half and all of its own
# (with a quarter and half of each): the budget study at the first study's 1,500 and at 5,000.
FINDINGS_ANCHORS = {"budget": [1500, 5000]}


def findings_anchors(wildcards):
    """`--anchors ...` of the findings for the configured scale, or nothing."""
    anchors = FINDINGS_ANCHORS.get(config["scale"], [])
    return f"--anchors {' '.join(map(str, anchors))}" if anchors else ""


LOGS = "data/logs"
# Snakemake's measure of each run, replay and robustness job: wall and CPU seconds, memory.
BENCHMARKS = "data/benchmarks"

# Core-minutes one run needs, by engine and scale, with room to spare. A cluster job asks for
# these divided by its threads, and more on each retry. PyBullet (conf/scale/*.yaml): smoke 1500
# evaluations of 0.32 s, under a minute; demo 600 of 4.16 s, about a minute; paper 150,000 of
# 20 s at ~0.5 core-s each, ~21 h.
# window: 1,500 evaluations of 20 s at 8 ms, ~0.5 core-s each, ~12 min; budget: 15,000 of
# 4.16 s at 8 ms, ~0.05 core-s each, ~12 min; both doubled and more for room.
PYBULLET_CORE_MINUTES = {
    "smoke": 10,
    "demo": 30,
    "study": 30,
    "window": 60,
    "budget": 60,
    "paper": 2 * 21 * 60,
}
RUN_CORE_MINUTES = {
    "pybullet": PYBULLET_CORE_MINUTES,
    # MuJoCo (benchmarks/engine_throughput.py): 0.32 core-s per 20 s evaluation at its defaults
    # (2 ms), 0.10 at the demo's 8 ms: smoke and demo well under 10 minutes; paper 150,000 x 0.32
    # core-s, ~13.4 h, doubled for room.
    "mujoco": {
        "smoke": 10,
        "demo": 10,
        "study": 10,
        "window": 30,
        "budget": 30,
        "paper": 2 * 14 * 60,
    },
}


# The source files that decide a robustness test's result, relative to the repository: the
# tests (replay/robustness_tests.py), one evaluation and the engines (the config, sim and
# evaluate stages: the defaults the other-engine test takes among them) and the URDF.
def _sources(folder):
    root = os.path.join(workflow.basedir, "src", "hexapod_ga", folder)
    return sorted(f"src/hexapod_ga/{folder}/{name}" for name in os.listdir(root) if name.endswith(".py"))


ROBUSTNESS_SOURCES = [
    "src/hexapod_ga/replay/robustness_tests.py",
    *_sources("config"),
    *_sources("sim"),
    *_sources("evaluate"),
    "urdf/mantis.urdf",
]


def source_hash(paths):
    """SHA-256 of the named files (relative to the repository), names and contents in order."""
    digest = hashlib.sha256()
    for path in paths:
        digest.update(path.encode() + b"\0")
        with open(os.path.join(workflow.basedir, path), "rb") as source:
            digest.update(hashlib.sha256(source.read()).digest())
    return digest.hexdigest()


# A `params:` value of the robustness rule: when that code changes, Snakemake's params rerun
# trigger tests every best gait again; nothing else (a shell rule's code is not tracked).
ROBUSTNESS_CODE = source_hash(ROBUSTNESS_SOURCES)


def seeds(scale):
    """The seeds of the sweep: those of a piece (`seeds=[0,1]`), or 0 .. n-1 for the scale
    (conf/sweep.yaml)."""
    if isinstance(config["seeds"], list):
        return sorted(config["seeds"])
    return list(range(config["seeds"][scale]))


def run_dirs(engine, fitness, scale, legs):
    """Every run folder of the sweep with an engine, a fitness and a leg count (its folder) at
    a scale."""
    return expand(
        RUN_DIR,
        engine=engine,
        fitness=fitness,
        scale=scale,
        legs=legs,
        strategy=config["strategies"],
        ablate=conditions_of(legs_of_folder(legs)),
        seed=seeds(scale),
    )


def runs_of_scale(wildcards):
    """Input of `aggregate`: the files of every run of the wildcards' setting, by kind."""
    folders = run_dirs(wildcards.engine, wildcards.fitness, wildcards.scale, wildcards.legs)
    return {kind: [f"{d}/{name}" for d in folders] for kind, name in RUN_FILES.items()}


def run_dirs_of_input(wildcards, input):
    """The run folders behind `aggregate`'s input (the folders of their best.json)."""
    return [os.path.dirname(path) for path in input.best]


def run_dir_of_output(wildcards, output):
    """The run folder `evolve` or `replay` writes: the folder of its first output."""
    return os.path.dirname(output[0])


def replays_of_scale(wildcards):
    """Input of `gaits_summary`: every run's gait row and contacts of the wildcards' setting."""
    folders = run_dirs(wildcards.engine, wildcards.fitness, wildcards.scale, wildcards.legs)
    return {
        "gait": [f"{d}/{REPLAY_FILES['gait']}" for d in folders],
        "contacts": [f"{d}/{REPLAY_FILES['contacts']}" for d in folders],
        "recording": [f"{d}/{REPLAY_FILES['recording']}" for d in folders],
    }


def replay_dirs_of_input(wildcards, input):
    """The run folders behind `gaits_summary`'s input."""
    return [os.path.dirname(path) for path in input.gait]


def robustness_of_scale(wildcards):
    """Input of `robustness_summary`: every run's tests of the wildcards' setting."""
    folders = run_dirs(wildcards.engine, wildcards.fitness, wildcards.scale, wildcards.legs)
    return {"robustness": [f"{d}/{ROBUSTNESS_FILE}" for d in folders]}


def robustness_dirs_of_input(wildcards, input):
    """The run folders behind `robustness_summary`'s input."""
    return [os.path.dirname(path) for path in input.robustness]


def configured(paths):
    """For each name, the list of its paths at the configured scale, one per configured setting:
    engine by engine in ENGINES' order, each with the FITNESSES in theirs, each with the LEGS
    in theirs. The report's inputs: changing `engine`, `fitness` or `legs` changes them, so
    Snakemake rebuilds the report (its "input" rerun trigger)."""
    return {
        name: [
            path.format(engine=engine, fitness=fitness, scale=config["scale"], legs=folder)
            for engine in ENGINES
            for fitness in FITNESSES
            for folder in LEG_FOLDERS.values()
        ]
        for name, path in paths.items()
    }


def gaits_summary(wildcards):
    """The gaits summary files of the configured settings and scale, by name."""
    return configured(GAITS_SUMMARY)


def summary(wildcards):
    """The summary files of the configured settings and scale, by name."""
    return configured(SUMMARY)


def robustness_summary(wildcards):
    """The robustness summary files of the configured settings, by name; none when the sweep
    leaves the robustness step out (`robustness: false`)."""
    return configured(ROBUSTNESS_SUMMARY) if config["robustness"] else {}


def robustness_summary_args(wildcards, input):
    """`--summary-in TESTS META` for each setting's robustness summary in the input."""
    pairs = zip(input.robustness_runs, input.robustness_meta, strict=True)
    return " ".join(f"--summary-in {runs} {meta}" for runs, meta in pairs)


def robustness_figures_command(wildcards, input, output):
    """What `figures` runs after its own command to draw the robustness figures: nothing when
    the sweep leaves the robustness step out."""
    if not config["robustness"]:
        return ""
    args = robustness_summary_args(wildcards, input)
    return f" && python -m hexapod_ga.report.robustness_summary {args} --figures {output}"


def summary_targets(wildcards):
    """Every summary file of the configured settings: what a piece of a sweep keeps (the
    `summaries` target), and what the report is drawn from."""
    return {
        **summary(wildcards),
        **gaits_summary(wildcards),
        **configured({"gaits_parquet": GAITS_PARQUET}),
        **robustness_summary(wildcards),
    }


def piece_summaries(wildcards):
    """Input of `join`: every piece's summary files of the wildcards' setting, by kind."""
    setting = SETTING.format(**wildcards)
    names = [n for n in SUMMARY_FILES if n != "gaits_parquet"]
    if not config["robustness"]:
        names = [n for n in names if not n.startswith("robustness")]
    return {
        name: [f"{piece}/data/summary/{setting}/{SUMMARY_FILES[name]}" for piece in config["pieces"]]
        for name in names
    }


def piece_summary_dirs(wildcards, input):
    """The pieces' summary folders of `join`'s setting (the folders of their meta.json)."""
    return " ".join(os.path.dirname(path) for path in input.meta)


def joined_summary_dir(wildcards, output):
    """The summary folder `join` writes (the folder of its meta.json)."""
    return os.path.dirname(output.meta)


def report_targets():
    """What the default target builds: the figures, the tables and the findings (without
    robustness.tex when the sweep leaves the robustness step out)."""
    tables = [TABLE, GAITS_TABLE, *([ROBUSTNESS_TABLE] if config["robustness"] else [])]
    return [FIGURES, *tables, FINDINGS]


def gaits_summary_args(wildcards, input):
    """`--summary-in GAITS CONTACTS` for each setting's gaits summary in the input."""
    pairs = zip(input.gaits_runs, input.gaits_contacts, strict=True)
    return " ".join(f"--summary-in {runs} {contacts}" for runs, contacts in pairs)


def figures_input(wildcards):
    """Input of `figures`: the fitness, gaits and robustness summaries; and the tables and the
    findings, so that the main command, `snakemake --cores 2 reports/figures`, builds them too.
    reports/figures/ is one directory output, so the footfall diagrams (reports/figures/gaits/)
    and the robustness figures (reports/figures/{engine}/robustness.*) are drawn by this job.
    """
    return {
        **summary(wildcards),
        **gaits_summary(wildcards),
        **robustness_summary(wildcards),
        "table": TABLE,
        "gaits_table": GAITS_TABLE,
        **({"robustness_table": ROBUSTNESS_TABLE} if config["robustness"] else {}),
        "findings": FINDINGS,
    }


def evolve_runtime(wildcards, threads, attempt):
    """Minutes of wall time a cluster job asks for (SLURM's --time)."""
    minutes = RUN_CORE_MINUTES[wildcards.engine][wildcards.scale]
    return attempt * max(10, math.ceil(minutes / threads))


def evolve_mem_mb(wildcards, threads, attempt):
    """Memory of a run: the run loop and its logs, plus a simulator per worker."""
    return attempt * (1024 + 512 * threads)


# A sweep in pieces: refused before anything is planned if its pieces do not join.
if config["pieces"]:
    check_pieces()
