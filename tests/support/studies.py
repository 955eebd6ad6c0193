"""Checking a committed study (docs/results/<name>/): its page's sections, numbers and commands,
and what a command plans."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

from hexapod_ga.config import damage as damages
from hexapod_ga.config import robot
from hexapod_ga.report import pieces
from hexapod_ga.report.summaries.summary_layout import SUMMARY_FILES
from support.workflow import REPO, snakemake

# A number with decimals, as the pages and tables print them (not a part of a word or a path)
DECIMAL = re.compile(r"(?<![\w.])\d+\.\d+(?![\w.])")
# The planned run commands of `snakemake -n -p`: the run's overrides and its folder
PLANNED_RUN = re.compile(r"python -m hexapod_ga (\w[\w.]*=.*) out=(\S+) >")
# The two summary files of a setting that a table reads after each ``--summary-in``
SUMMARY_IN = {
    "robustness.tex": ("robustness_runs", "robustness_meta"),
    "gaits.tex": ("gaits_runs", "gaits_contacts"),
}
# A Markdown code block of shell commands
SH_BLOCK = re.compile(r"```sh\n(.*?)```", re.S)


def section(path: Path, heading: str) -> str:
    """The text of a Markdown file's ``## heading`` section."""
    text = path.read_text()
    return text.split(f"\n## {heading}\n", 1)[1].split("\n## ", 1)[0]


def numbers_in_no_table(text: str, tables: list[Path]) -> list[str]:
    """The decimal numbers of ``text`` that none of the ``tables`` prints."""
    printed = set(DECIMAL.findall("\n".join(table.read_text() for table in tables)))
    return sorted(set(DECIMAL.findall(text)) - printed)


def page_commands(page: Path, program: str = "snakemake") -> list[list[str]]:
    """The ``program`` lines of the ``sh`` blocks of the page's "Make it again" section (a line
    ending in a backslash goes on on the next)."""
    blocks = SH_BLOCK.findall(section(page, "Make it again"))
    lines = [line for block in blocks for line in block.replace("\\\n", " ").splitlines()]
    return [shlex.split(line) for line in lines if line.startswith(f"{program} ")]


def planned_runs(command: list[str], cwd: Path) -> list[tuple[list[str], str]]:
    """What a page's ``snakemake`` command plans in ``cwd``: each run's overrides and folder."""
    out = snakemake("-n", "-p", *command[1:], cwd=cwd, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    return [(overrides.split(), folder) for overrides, folder in PLANNED_RUN.findall(out.stdout)]


def composed(overrides: list[str]):
    """The Hydra config a run's overrides compose."""
    from hydra import compose, initialize_config_dir

    from hexapod_ga.evolve.compose import register_configs

    register_configs()
    with initialize_config_dir(str(REPO / "conf"), version_base=None):
        return compose("config", overrides)


def assert_plans_exactly_its_runs(command: list[str], metas: list[dict], cwd: Path) -> None:
    """A piece's command plans exactly the runs of its summaries' ``metas`` (one per setting:
    leg count and damage), each with its setting's damage, scale, fitness, budget, window,
    physics and control step."""
    planned = planned_runs(command, cwd=cwd)
    runs = [run["run"] for meta in metas for run in meta["runs"]]
    assert sorted(folder for _, folder in planned) == sorted(runs)
    by_setting = {
        (meta.get("legs", robot.SIX_LEGS), damages.of_mapping(meta.get("damage"))): meta
        for meta in metas
    }
    assert len(by_setting) == len(metas), "two summaries of one setting"
    # the seed decides none of the settings checked: one composition per run but its seed
    seedless = {
        tuple(o for o in overrides if not o.startswith("seed=")) for overrides, _ in planned
    }
    for overrides in sorted(seedless):
        cfg = composed(list(overrides))
        meta = by_setting[(cfg.robot.legs, damages.of_mapping(cfg.damage))]
        settings = (cfg.scale, cfg.fitness.name, cfg.budget, cfg.sim.window)
        assert settings == (meta["scale"], meta["fitness"], meta["budget"], meta["window"])
        steps = (cfg.sim.physics_step, cfg.sim.control_step)
        assert steps == (meta["physics_step"], meta["control_step"])


def assert_joined_from_pieces(study: Path, setting: Path, piece_folders: list[Path], out: Path):
    """The study's summaries of ``setting`` are its pieces' joined, byte for byte."""
    read = [pieces.read_piece(piece / setting, with_robustness=True) for piece in piece_folders]
    pieces.write(out / setting, *pieces.join(read))
    for name in SUMMARY_FILES.values():
        joined = (out / setting / name).read_bytes()
        assert joined == (study / setting / name).read_bytes(), f"{setting}/{name}"


def fitness_arguments(folders: list[Path]) -> list[str]:
    """``--curves C... --finals F... --meta M...`` of the summary ``folders``, one file of each
    per setting in the sweep's order, as the report's rules pass them."""
    return [
        arg
        for kind in ("curves", "finals", "meta")
        for arg in (f"--{kind}", *(str(folder / SUMMARY_FILES[kind]) for folder in folders))
    ]


def draw_table(name: str, folders: list[Path], out: Path) -> None:
    """Write ``out``, the report's table ``name`` (results.tex, findings.md, robustness.tex or
    gaits.tex), from the summary ``folders`` (one per setting, in the sweep's order) by the
    command its rule runs (the findings without a scale's extra anchors)."""
    from hexapod_ga.report import findings
    from hexapod_ga.report.tables import gait_summary, robustness_summary, table

    if name in SUMMARY_IN:
        main = {"robustness.tex": robustness_summary.main, "gaits.tex": gait_summary.main}[name]
        pairs = [
            [str(folder / SUMMARY_FILES[kind]) for kind in SUMMARY_IN[name]] for folder in folders
        ]
        main([arg for pair in pairs for arg in ("--summary-in", *pair)] + ["--table", str(out)])
        return
    main = {"results.tex": table.main, "findings.md": findings.main}[name]
    main([*fitness_arguments(folders), "--out", str(out)])


def assert_tables_drawn_again(page: Path, piece_folders: list[Path], tables, cwd: Path) -> None:
    """The page's join command, given the committed pieces, draws each of ``tables`` again
    through the pipeline, byte for byte the study's ``reports/`` copy."""
    (join,) = [c for c in page_commands(page) if any(a.startswith("pieces=") for a in c)]
    pieces_arg = "pieces=[" + ",".join(str(piece) for piece in piece_folders) + "]"
    config = [pieces_arg if arg.startswith("pieces=") else arg for arg in join[: join.index("--")]]
    out = snakemake(*config[1:], "--", *(f"reports/{name}" for name in tables), cwd=cwd)
    assert out.returncode == 0, out.stderr[-3000:]
    for name in tables:
        drawn = (cwd / "reports" / name).read_bytes()
        assert drawn == (page.parent / "reports" / name).read_bytes(), name
