"""The documentation stays true to the repository: its links and paths resolve, the README stays
short, every Hydra key is documented (and every documented key exists), and the sweep's keys are
those of conf/sweep.yaml. Fast: nothing is simulated."""

from __future__ import annotations

import fnmatch
import importlib
import re
import subprocess
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[2]
README = REPO / "README.md"
PACKAGE = "src/hexapod_ga/"  # a module's path in the package, as docs/architecture.md names it
DOCS = sorted((REPO / "docs").glob("*.md"))  # not docs/results/: a study's page is its record
PAGES = [README, *DOCS]
CONFIGURATION = REPO / "docs" / "configuration.md"
PIPELINE = REPO / "docs" / "pipeline.md"
README_MAX_LINES = 150

# What the pipeline, the commands and `make setup` write, so a path to them need not exist in a
# clone: fnmatch patterns, matched against the whole path and against its first component.
OUTPUT_PATTERNS = (
    "data/*",  # run folders, summaries, logs, Snakemake's benchmarks
    "reports/*",  # tables, findings, figures
    "*.rrd",  # rerun recordings
    "*.pdf",  # figures (reports/figures/)
    "*.png",
    ".venv/*",  # made by `make setup`
    ".snakemake/*",  # Snakemake's own state
    "report.html",  # `snakemake --report`
    "multirun/*",  # Hydra's record of a `-m` sweep (docs/configuration.md)
)
# The file names inside a run folder, a summary folder and reports/ (docs/pipeline.md).
OUTPUT_FILE_NAMES = {
    "evaluations.parquet",
    "generations.parquet",
    "best.json",
    "manifest.json",
    ".hydra/",
    "evolve.log",
    "multirun.yaml",
    ".lock",
    "checkpoint.npz",
    "checkpoint.pkl",  # an older version's checkpoint, never read (docs/guarantees.md)
    "evaluations.journal",
    "gait.json",
    "gait.parquet",
    "contacts.parquet",
    "robustness.parquet",
    "curves.parquet",
    "finals.parquet",
    "meta.json",
    "gait_runs.parquet",
    "gaits.parquet",
    "robustness.json",
    "results.tex",
    "gaits.tex",
    "robustness.tex",
    "findings.md",
    "recovery.json",  # python -m hexapod_ga.replay.recovery, in a damaged run's folder
}
FILE_SUFFIXES = (
    ".py", ".md", ".yaml", ".yml", ".smk", ".sh", ".toml", ".lock", ".cff", ".urdf", ".json",
    ".parquet", ".tex", ".rrd", ".pdf", ".png", ".log", ".pkl", ".journal", ".html", ".rst",
)  # fmt: skip

INLINE_CODE = re.compile(r"(?<!`)`([^`\n]+)`(?!`)")
FENCED = re.compile(r"^```(?:bash|sh|console)?\n(.*?)^```", re.M | re.S)
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")


def tracked_files() -> list[str]:
    """The repository's files: tracked, and new ones not ignored (a page may name a file in the
    same commit that adds it)."""
    out = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard"],
        cwd=REPO,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    return out.splitlines()


def path_like(token: str) -> bool:
    """Whether a word of code names a file or folder (not a flag, an override, a URL, a rerun
    entity path, a Python module or a formula)."""
    token = token.strip("'\",;:()")
    if not token or token.startswith(("-", "/", "$", "~", "http")) or "=" in token:
        return False
    if "://" in token or token.startswith("tf#"):
        return False
    return "/" in token or token.endswith(FILE_SUFFIXES) or token == "Snakefile"


def code_paths(text: str) -> set[str]:
    """Every path-like word in inline code and in shell code blocks (comments left out)."""
    words = []
    for span in INLINE_CODE.findall(FENCED.sub("", text)):
        words += span.split()
    for block in FENCED.findall(text):
        for line in block.splitlines():
            words += line.split("#", 1)[0].split()
    return {w.strip("'\",;:()") for w in words if path_like(w)}


def is_output(path: str) -> bool:
    """A path the pipeline or a command writes: a run folder's (or a summary's, or reports/')
    file name on its own, or a path under one of OUTPUT_PATTERNS."""
    bare = path.rstrip("/")
    if "/" not in bare:
        names = OUTPUT_FILE_NAMES
        if bare in names or f"{bare}/" in names:
            return True
    return any(fnmatch.fnmatch(bare, p) or fnmatch.fnmatch(f"{bare}/", p) for p in OUTPUT_PATTERNS)


def resolves(path: str, files: list[str], base: Path) -> bool:
    """A path exists in the repository: relative to the repository, to the page's folder or to
    the package (``evolve/loop.py``), as a file or a folder, with ``{...}``, ``…`` and ``*`` as
    wildcards; a bare name is found anywhere in the tree."""
    pattern = re.sub(r"\{[^}]*\}|<[^>]*>|…", "*", path.rstrip("/"))
    prefixes = ["", f"{base.relative_to(REPO).as_posix()}/" if base != REPO else "", PACKAGE]
    for prefix in prefixes:
        full = prefix + pattern
        for file in files:
            if fnmatch.fnmatch(file, full) or fnmatch.fnmatch(file, full + "/*"):
                return True
    if "/" not in pattern:
        return any(fnmatch.fnmatch(file.rsplit("/", 1)[-1], pattern) for file in files)
    return False


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(REPO).as_posix())
def test_every_path_in_code_resolves_or_is_a_documented_output(page):
    files = tracked_files()
    missing = sorted(
        path
        for path in code_paths(page.read_text())
        if not is_output(path) and not resolves(path, files, page.parent)
    )
    assert not missing, f"{page.name} names paths that are neither in the repository nor outputs"


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(REPO).as_posix())
def test_every_relative_link_resolves(page):
    broken = []
    for target in LINK.findall(page.read_text()):
        if target.startswith(("http://", "https://", "mailto:", "#")):
            continue
        path = (page.parent / target.split("#", 1)[0]).resolve()
        if not path.exists():
            broken.append(target)
    assert not broken, f"{page.name} links to missing files: {broken}"


def test_the_readme_is_at_most_150_lines():
    lines = README.read_text().splitlines()
    assert len(lines) <= README_MAX_LINES, f"README.md has {len(lines)} lines"


PROCESS_TALK = re.compile(
    r"issue #?\d|this round|the round before|\bsession ended|while I\b|\bI (?:measured|ran|"
    r"worked|changed|added)\b|before this change|shared/reference",
    re.I,
)


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(REPO).as_posix())
def test_the_docs_speak_of_the_project_not_of_how_it_was_made(page):
    found = [m.group(0) for m in PROCESS_TALK.finditer(page.read_text())]
    assert not found, f"{page.name}: {found}"


def register_configs():
    """The function that stores the schemas in Hydra's ConfigStore."""
    return importlib.import_module("hexapod_ga.evolve.compose").register_configs


def leaf_keys(node, prefix="") -> set[str]:
    if isinstance(node, dict):
        keys = set()
        for key, value in node.items():
            keys |= leaf_keys(value, f"{prefix}{key}.")
        return keys
    return {prefix.rstrip(".")}


def composed_keys() -> set[str]:
    """Every leaf key of the composed config, over every option of every group."""
    from hydra import compose, initialize_config_dir
    from omegaconf import OmegaConf

    register_configs()()
    keys: set[str] = set()
    groups = {g: sorted(p.stem for p in (REPO / "conf" / g).glob("*.yaml")) for g in GROUPS}
    with initialize_config_dir(str(REPO / "conf"), version_base=None):
        for group, options in groups.items():
            for option in options:
                cfg = compose("config", [f"{group}={option}"])
                keys |= leaf_keys(OmegaConf.to_container(cfg, resolve=False))
    return keys


GROUPS = ("strategy", "fitness", "scale")
DOCUMENTED_KEY = re.compile(r"^\| `([a-z_][\w.]*)` \|", re.M)


def test_every_config_key_is_documented_and_every_documented_key_exists():
    documented = set(DOCUMENTED_KEY.findall(CONFIGURATION.read_text()))
    keys = composed_keys()
    assert keys - documented == set(), "keys missing from docs/configuration.md"
    assert documented - keys - set(GROUPS) == set(), "documented keys the config does not have"


def test_the_sweep_keys_in_the_pipeline_page_are_those_of_conf_sweep_yaml():
    sweep = yaml.safe_load((REPO / "conf" / "sweep.yaml").read_text())
    text = PIPELINE.read_text().split("## The sweep", 1)[1].split("\n## ", 1)[0]
    documented = set(DOCUMENTED_KEY.findall(text))
    assert documented == set(sweep)


def test_the_license_and_the_citation_agree_with_pyproject():
    import tomllib

    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    assert project["license"] == "MIT"
    assert (REPO / "LICENSE").read_text().startswith("MIT License\n")
    citation = yaml.safe_load((REPO / "CITATION.cff").read_text())
    assert citation["license"] == project["license"]
    assert citation["version"] == project["version"]
    (paper,) = citation["references"]
    assert paper["title"] in README.read_text().replace("\n", " ")
    assert [a["family-names"] for a in paper["authors"]] == ["Parker", "Asaro", "O'Connor"]


def test_make_run_is_the_command_the_development_page_gives_with_the_local_profile():
    makefile = (REPO / "Makefile").read_text()
    recipe = re.search(r"^run: setup\n((?:\t.*\n)+)", makefile, re.M).group(1)
    command = " ".join(recipe.replace("\\\n", " ").split()).replace("$(BIN)/", "")
    assert "--workflow-profile workflow/profiles/default " in command
    assert (REPO / "workflow" / "profiles" / "default" / "config.yaml").is_file()
    assert f"`{command}`" in (REPO / "docs" / "development.md").read_text()


# A dotted name of the package in a page: a module, or a module's attribute after it
PACKAGE_NAME = re.compile(r"\bhexapod_ga(?:\.\w+)+")


def package_name_resolves(name: str) -> bool:
    """``hexapod_ga.report.tables.gait_summary`` or ``hexapod_ga.config.Engine``: the longest module
    prefix imports and the rest are its attributes."""
    parts = name.split(".")
    for i in range(len(parts), 0, -1):
        try:
            found = importlib.import_module(".".join(parts[:i]))
        except ModuleNotFoundError:
            continue
        for attribute in parts[i:]:
            if not hasattr(found, attribute):
                return False
            found = getattr(found, attribute)
        return True
    return False


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(REPO).as_posix())
def test_every_module_of_the_package_a_page_names_exists(page):
    names = {
        name
        for name in PACKAGE_NAME.findall(page.read_text())
        # a file (conf/hexapod_ga.yaml), or a placeholder (hexapod_ga.report.MODULE)
        if not name.endswith(FILE_SUFFIXES) and not name.rsplit(".", 1)[1].isupper()
    }
    stale = sorted(name for name in names if not package_name_resolves(name))
    assert not stale, f"{page.name} names modules or attributes the package does not have: {stale}"
