"""The package as ``pip install .`` makes it: a wheel that carries ``conf/`` and the robot's URDF,
and a console command, ``hexapod-ga`` (a run, or ``hexapod-ga runs``, the catalog), that finds
them from any folder.

The wheel is built from a copy of the checkout's files (no build folder is left in the checkout),
without build isolation (the environment's setuptools: no network), then unpacked and put first
on ``PYTHONPATH`` for commands run from an empty folder.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import zipfile

import pytest

from hexapod_ga.config import robot
from hexapod_ga.evolve.strategies import STRATEGIES

SOURCES = (
    "pyproject.toml",
    "setup.py",
    "MANIFEST.in",
    "README.md",
    "LICENSE",
    "src",
    "conf",
    "urdf",
)
BUNDLED = "hexapod_ga/project/"
pytestmark = pytest.mark.slow  # a wheel built and commands started: about 15 s


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    checkout = tmp_path_factory.mktemp("checkout")
    for name in SOURCES:
        source = robot.REPO_ROOT / name
        if source.is_dir():
            ignore = shutil.ignore_patterns("__pycache__", "*.egg-info")
            shutil.copytree(source, checkout / name, ignore=ignore)
        else:
            shutil.copy2(source, checkout / name)
    out = tmp_path_factory.mktemp("wheel")
    built = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "--no-build-isolation",
         "--no-index", "--wheel-dir", str(out), str(checkout)],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert built.returncode == 0, built.stderr
    (path,) = out.glob("hexapod_ga-*.whl")
    return path


def test_the_wheel_carries_conf_and_the_urdf_but_not_the_sweep_config(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    conf = robot.REPO_ROOT / "conf"
    hydra_files = {
        f"{BUNDLED}conf/{p.relative_to(conf).as_posix()}"
        for p in conf.rglob("*.yaml")
        if p.name != "sweep.yaml"
    }
    assert hydra_files and hydra_files <= names
    for legs in robot.LEG_COUNTS:
        assert f"{BUNDLED}urdf/{robot.mantis(legs).urdf_path.name}" in names, legs
    assert f"{BUNDLED}conf/sweep.yaml" not in names
    assert not [name for name in names if name.startswith(BUNDLED) and name.endswith(".py")]
    (entry_points,) = [name for name in names if name.endswith("entry_points.txt")]
    text = zipfile.ZipFile(wheel).read(entry_points).decode()
    assert "hexapod-ga = hexapod_ga.cli:main" in text
    metadata = next(name for name in names if name.endswith(".dist-info/METADATA"))
    assert "Provides-Extra: tracking" in zipfile.ZipFile(wheel).read(metadata).decode()


def test_the_installed_package_finds_its_files_and_answers_help_from_any_folder(wheel, tmp_path):
    installed = tmp_path / "site"
    zipfile.ZipFile(wheel).extractall(installed)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    env = os.environ | {"PYTHONPATH": str(installed)}

    def python(*args):
        return subprocess.run(
            [sys.executable, *args], cwd=elsewhere, env=env, capture_output=True, text=True,
            timeout=120,
        )  # fmt: skip

    found = python(
        "-c",
        "from hexapod_ga.config import choices, project, robot; "
        "print(project.PROJECT_ROOT); "
        "print(all(robot.mantis(n).urdf_path.is_file() for n in robot.LEG_COUNTS)); "
        "print(choices.SCALES)",
    )
    root, urdf, scales = found.stdout.splitlines()
    assert root == str(installed / "hexapod_ga" / "project")
    assert urdf == "True"
    assert "smoke" in scales
    page = python("-m", "hexapod_ga", "--help", "scale=smoke")
    assert page.returncode == 0, page.stderr
    assert "budget=1500" in page.stdout
    assert f"how the legs evolve: {', '.join(STRATEGIES)}" in page.stdout
    assert "_schema" not in page.stdout
    catalog = python("-m", "hexapod_ga", "runs", ".")
    assert catalog.returncode == 0, catalog.stderr
    assert catalog.stdout.splitlines()[-1].split() == ["all", "0", "runs"]
    assert not list(elsewhere.iterdir())
