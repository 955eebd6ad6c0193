"""The files of a sweep's jobs (hexapod_ga.config.sweep.targets): the rules' input and params
functions on a job's wildcards, the report's targets, and the code the robustness tests hash.

The same plans through Snakemake's dry runs: tests/workflow/test_workflow.py."""

from __future__ import annotations

from types import SimpleNamespace

from hexapod_ga.config import robot
from hexapod_ga.config.sweep import checks, targets
from hexapod_ga.report.summaries.summary_layout import SUMMARY_FILES
from hexapod_ga.runfolder import layout, manifest

NAMES = targets.FileNames(
    run=layout.RUN_FILES,
    replay=layout.REPLAY_FILES,
    robustness=layout.ROBUSTNESS_FILE,
    summary=SUMMARY_FILES,
)


def plan(**axes) -> targets.Targets:
    given = {
        "engines": ("pybullet",),
        "fitnesses": ("paper",),
        "legs": (6,),
        "scale": "smoke",
        "strategies": ("decentralized", "coev"),
        "conditions": ("none", "5"),
        "robustness": True,
        "seeds": (0, 1),
    }
    return targets.Targets(checks.Sweep(**{**given, **axes}), NAMES)


class Files(list):
    """A job's input or output as Snakemake gives it: every file in order, and each kind's."""

    def __init__(self, **kinds: list[str]) -> None:
        super().__init__(path for paths in kinds.values() for path in paths)
        for kind, paths in kinds.items():
            setattr(self, kind, paths)


SIX = SimpleNamespace(engine="pybullet", fitness="paper", scale="smoke", legs="", damage="")
FOUR = SimpleNamespace(engine="pybullet", fitness="paper", scale="smoke", legs="/legs-4", damage="")
LOSING_1 = SimpleNamespace(**{**SIX.__dict__, "damage": "/damage-1-locked-at-300"})


def test_a_settings_runs_are_its_strategies_conditions_and_seeds():
    runs = plan().runs_of_setting(SIX)
    assert list(runs) == ["evaluations", "generations", "best"]
    assert runs["best"] == [
        f"data/runs/pybullet/paper/smoke/{s}/ablate-{c}/seed-{seed}/best.json"
        for s in ("decentralized", "coev")
        for c in ("none", "5")
        for seed in (0, 1)
    ]
    # four legs have no leg 5
    four = plan().runs_of_setting(FOUR)["best"]
    assert len(four) == 4 and all("/legs-4/" in path and "ablate-5" not in path for path in four)


def test_the_run_folders_behind_a_jobs_input_each_once_in_order():
    runs = plan().runs_of_setting(SIX)
    folders = targets.Targets.folders_of_input(SIX, Files(**runs))
    assert folders == [path.removesuffix("/best.json") for path in runs["best"]]
    assert targets.Targets.folder_of_output(SIX, ["data/x/a.json", "data/x/b.json"]) == "data/x"


def test_other_leg_counts_pass_their_count_and_six_legs_nothing():
    assert (
        targets.Targets.robot_override(SIX) == "" and targets.Targets.setting_arguments(SIX) == ""
    )
    assert targets.Targets.robot_override(FOUR) == " robot.legs=4"
    assert targets.Targets.setting_arguments(FOUR) == " --legs 4"


def test_a_damage_passes_its_keys_to_the_run_and_its_text_to_the_summaries():
    assert targets.Targets.damage_override(SIX) == ""
    assert targets.Targets.damage_override(LOSING_1) == (
        " damage.leg=1 damage.at=300 damage.mode=locked"
    )
    assert targets.Targets.setting_arguments(LOSING_1) == " --damage 1@300"
    damaged = plan(damages=("none", "1@300"))
    runs = damaged.runs_of_setting(LOSING_1)["best"]
    assert runs[0] == (
        "data/runs/pybullet/paper/smoke/decentralized/ablate-none/damage-1-locked-at-300/seed-0/"
        "best.json"
    )
    assert damaged.summaries()["meta"] == [
        "data/summary/pybullet/paper/smoke/meta.json",
        "data/summary/pybullet/paper/smoke/damage-1-locked-at-300/meta.json",
    ]
    assert "reports/recovery.tex" in damaged.report_targets()
    assert "reports/recovery.tex" not in plan().report_targets()
    files = Files(curves=["a/c", "b/c"], finals=["a/f", "b/f"], meta=["a/m", "b/m"])
    assert damaged.recovery_figures_command(SIX, files, "reports/figures") == (
        " && python -m hexapod_ga.report.figures.recovery_figure --curves a/c b/c"
        " --finals a/f b/f --meta a/m b/m --figures reports/figures"
    )
    assert plan().recovery_figures_command(SIX, files, "reports/figures") == ""


def test_the_report_reads_every_setting_and_leaves_robustness_out_without_the_step():
    both = plan(engines=("pybullet", "mujoco"))
    assert both.summaries()["meta"] == [
        "data/summary/pybullet/paper/smoke/meta.json",
        "data/summary/mujoco/paper/smoke/meta.json",
    ]
    assert both.report_targets() == [
        "reports/figures",
        "reports/results.tex",
        "reports/gaits.tex",
        "reports/robustness.tex",
        "reports/findings.md",
    ]
    assert "robustness_runs" in both.figures_input() and "robustness_table" in both.figures_input()
    untested = plan(robustness=False)
    assert "reports/robustness.tex" not in untested.report_targets()
    assert untested.robustness_summaries() == {} and "robustness_meta" not in untested.joined
    assert untested.join_option == "--no-robustness"
    assert untested.robustness_figures_command(SIX, Files(), "reports/figures") == ""
    assert set(untested.summary_targets()) == {
        "curves",
        "finals",
        "meta",
        "gaits_runs",
        "gaits_contacts",
        "gaits_parquet",
    }


def test_summary_arguments_pair_each_settings_files():
    given = Files(robustness_runs=["a/r.parquet", "b/r.parquet"], robustness_meta=["a/m", "b/m"])
    assert (
        plan().robustness_figures_command(SIX, given, "reports/figures")
        == " && python -m hexapod_ga.report.tables.robustness_summary --summary-in a/r.parquet a/m"
        " --summary-in b/r.parquet b/m --figures reports/figures"
    )
    gaits = Files(gaits_runs=["a/g"], gaits_contacts=["a/c"])
    assert targets.Targets.gaits_summary_args(SIX, gaits) == "--summary-in a/g a/c"


def test_a_join_reads_each_pieces_summaries_of_its_setting():
    pieces = plan(pieces=("pieces/a", "pieces/b"))
    inputs = pieces.piece_summaries(FOUR)
    assert "gaits_parquet" not in inputs and list(inputs)[:3] == ["curves", "finals", "meta"]
    assert inputs["meta"] == [
        "pieces/a/data/summary/pybullet/paper/smoke/legs-4/meta.json",
        "pieces/b/data/summary/pybullet/paper/smoke/legs-4/meta.json",
    ]
    assert targets.Targets.piece_summary_dirs(FOUR, Files(**inputs)) == (
        "pieces/a/data/summary/pybullet/paper/smoke/legs-4"
        " pieces/b/data/summary/pybullet/paper/smoke/legs-4"
    )


def test_the_robustness_code_is_the_tests_the_lower_stages_and_the_urdf_not_the_sweep():
    sources = targets.robustness_sources(robot.REPO_ROOT)
    assert sources[0] == "src/hexapod_ga/replay/robustness_tests.py"
    assert sources[-1] == "urdf/mantis.urdf"
    assert "src/hexapod_ga/config/robot.py" in sources
    assert "src/hexapod_ga/sim/pybullet_sim.py" in sources
    assert not any("/sweep/" in path or "/report/" in path for path in sources)
    assert len(manifest.source_hash(robot.REPO_ROOT, sources)) == 64


def test_the_recovery_table_reads_the_baseline_folder_only_where_the_sweep_names_one():
    none = plan(damages=("none", "1@600"))
    assert none.recovery_baseline_files() == [] and none.recovery_baseline_argument() == ""
    folder = "docs/results/window/data/summary/pybullet/walking/window"
    given = plan(damages=("none", "1@600"), recovery_baseline=folder)
    assert given.recovery_baseline_argument() == f" --baseline {folder}"
    assert given.recovery_baseline_files() == [
        f"{folder}/curves.parquet",
        f"{folder}/finals.parquet",
        f"{folder}/meta.json",
    ]
