"""Where the project's files that are not Python are: ``conf/`` (Hydra's configs) and ``urdf/``
(the robot's model), under one root, ``PROJECT_ROOT``.

=========================  ==================================================================
the package runs from      ``PROJECT_ROOT``
=========================  ==================================================================
a source checkout          the checkout's top folder, which holds ``conf/`` and ``urdf/``
                           (``src/hexapod_ga/`` is two levels below it); an editable install
                           (``make setup``) runs from here
an installed wheel         ``hexapod_ga/project/`` inside the installed package: the build
                           (``setup.py``) copies ``conf/`` and ``urdf/mantis.urdf`` there
=========================  ==================================================================

Nothing else finds these files: ``robot.URDF_DIR`` and ``choices.CONF_DIR`` are built on
``PROJECT_ROOT``.
"""

from __future__ import annotations

from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1]
# where the wheel's build puts conf/ and urdf/ (setup.py's BUNDLED_FOLDER)
BUNDLED = PACKAGE / "project"


def is_project_root(folder: Path) -> bool:
    """Whether ``folder`` holds the project's configs and robot model."""
    return (folder / "conf" / "config.yaml").is_file() and (
        folder / "urdf" / "mantis.urdf"
    ).is_file()


def project_root() -> Path:
    """The source checkout's top folder if the package runs from one, else the installed
    package's bundled copy."""
    checkout = PACKAGE.parents[1]
    return checkout if is_project_root(checkout) else BUNDLED


PROJECT_ROOT = project_root()
