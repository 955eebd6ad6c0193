"""The one build step that ``pyproject.toml`` cannot say: ship ``conf/`` and the robots' URDFs in
the wheel.

The project keeps ``conf/`` (Hydra's configs) and ``urdf/`` at the top of the checkout. A wheel
(``pip install .``) carries a copy of them in ``hexapod_ga/project/``, where an installed package
finds them (``hexapod_ga.config.project``). An editable install (``make setup``) copies nothing:
it reads the checkout's own. The sweep's config (``conf/sweep.yaml``) is Snakemake's, read only
from a checkout, and is left out.
"""

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = Path(__file__).resolve().parent
BUNDLED_FOLDER = Path("hexapod_ga") / "project"  # hexapod_ga.config.project.BUNDLED
BUNDLED = {"conf": "**/*.yaml", "urdf": "mantis*.urdf"}  # every leg count's Mantis
LEFT_OUT = {Path("conf") / "sweep.yaml"}


def project_files() -> list[Path]:
    """The files the wheel carries, relative to the checkout."""
    files = []
    for folder, pattern in BUNDLED.items():
        files += [p.relative_to(HERE) for p in sorted((HERE / folder).glob(pattern))]
    return [path for path in files if path not in LEFT_OUT]


class BuildWithProjectFiles(build_py):
    def run(self):
        super().run()
        if self.editable_mode:
            return
        # a build folder left by an earlier build would keep files since removed from conf/
        shutil.rmtree(Path(self.build_lib) / BUNDLED_FOLDER, ignore_errors=True)
        for path in project_files():
            target = Path(self.build_lib) / BUNDLED_FOLDER / path
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(HERE / path, target)


setup(cmdclass={"build_py": BuildWithProjectFiles})
