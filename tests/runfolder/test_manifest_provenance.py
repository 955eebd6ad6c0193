"""The manifest names the code a run ran: the git commit of the checkout, or, for a package
installed without its checkout (``pip install .``), the package's version; neither enters a
run's identity (the reference results leave ``git`` out of their digests)."""

from __future__ import annotations

import importlib.metadata

from hexapod_ga.config import robot
from hexapod_ga.runfolder import manifest


def test_a_package_without_git_records_its_version(tmp_path):
    state = manifest.git_state(tmp_path)  # a folder outside any git checkout
    assert state == {
        "commit": None,
        "dirty": None,
        "version": importlib.metadata.version("hexapod_ga"),
    }


def test_a_checkout_records_its_commit_and_no_version():
    state = manifest.git_state(robot.REPO_ROOT)
    assert len(state["commit"]) == 40 and isinstance(state["dirty"], bool)
    assert "version" not in state


def test_a_distribution_not_installed_has_no_version():
    assert manifest.package_version("no-such-distribution-of-hexapod-ga") is None
    assert manifest.package_versions()["hexapod_ga"] == manifest.package_version()
