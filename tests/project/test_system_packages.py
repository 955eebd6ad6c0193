"""``.ci/system-packages.sh``: which Debian packages it finds missing, and what it does then.

The script runs for real, with a PATH that holds only stand-ins for what it asks the system:
``dpkg-query`` (which packages are installed, from a file), ``id`` (the user), ``sudo`` and
``apt-get`` (which record their calls; the stand-in apt-get "installs" by adding to that file).
No root needed, nothing installed.
"""

from __future__ import annotations

import os
import re
import stat
import subprocess
from pathlib import Path

import pytest

from hexapod_ga.config import robot

SCRIPT = robot.REPO_ROOT / ".ci" / "system-packages.sh"
PACKAGES = re.search(r"^PACKAGES=\((.*?)\)", SCRIPT.read_text(), re.M | re.S)[1].split()
TOOLS = ("awk", "grep", "mktemp", "cat", "rm", "true")  # what the script uses besides bash builtins

FAKE_DPKG_QUERY = """#!/bin/bash
# dpkg-query -W -f=FORMAT PACKAGE...: "PACKAGE ii " for each installed one (listed in $INSTALLED)
rc=0
for package in "${@:3}"; do
    if grep -qxF "$package" "$INSTALLED"; then echo "$package ii "
    else echo "dpkg-query: no packages found matching $package" >&2; rc=1; fi
done
exit $rc
"""
FAKE_ID = '#!/bin/bash\necho "$FAKE_UID"\n'
FAKE_APT_GET = """#!/bin/bash
echo "apt-get $*" >> "$CALLS"
if [ "$1" = install ]; then
    for arg in "$@"; do case $arg in -*|install) ;; *) echo "$arg" >> "$INSTALLED" ;; esac; done
fi
"""
FAKE_SUDO_REFUSES = '#!/bin/bash\necho "sudo $*" >> "$CALLS"\nexit 1\n'
FAKE_SUDO_ALLOWS = '#!/bin/bash\necho "sudo $*" >> "$CALLS"\n[ "$1" = -n ] && shift\nexec "$@"\n'


def machine(tmp_path: Path, installed: list[str], **fakes: str) -> dict[str, str]:
    """A bin folder of stand-ins, and the environment that makes the script use only it."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    for tool in TOOLS:
        real = next(Path(d) / tool for d in ("/usr/bin", "/bin") if (Path(d) / tool).exists())
        (bin_dir / tool).symlink_to(real)
    for name, text in fakes.items():
        path = bin_dir / name.replace("_", "-")
        path.write_text(text)
        path.chmod(path.stat().st_mode | stat.S_IXUSR)
    (tmp_path / "installed").write_text("".join(f"{p}\n" for p in installed))
    (tmp_path / "calls").touch()
    return {
        "PATH": str(bin_dir),
        "INSTALLED": str(tmp_path / "installed"),
        "CALLS": str(tmp_path / "calls"),
        "TMPDIR": str(tmp_path),
        "FAKE_UID": "1000",
    }


def system_packages(env: dict[str, str]) -> subprocess.CompletedProcess:
    return subprocess.run(
        ["/bin/bash", str(SCRIPT)], env=env, capture_output=True, text=True, timeout=30
    )


def calls(env: dict[str, str]) -> list[str]:
    return Path(env["CALLS"]).read_text().splitlines()


def test_the_list_names_what_the_tests_need():
    assert {"liburdfdom-tools", "texlive-latex-recommended", "poppler-utils", "munge"} <= set(
        PACKAGES
    )
    assert {"slurmctld", "slurmd", "slurm-client"} <= set(PACKAGES)


def test_nothing_to_do_when_everything_is_installed(tmp_path):
    env = machine(
        tmp_path,
        PACKAGES,
        dpkg_query=FAKE_DPKG_QUERY,
        id=FAKE_ID,
        apt_get=FAKE_APT_GET,
        sudo=FAKE_SUDO_REFUSES,
    )
    out = system_packages(env)
    assert out.returncode == 0, out.stderr
    assert out.stderr == "" and out.stdout == ""
    assert calls(env) == []  # no apt-get, not even a sudo check


def test_not_root_and_no_sudo_stops_with_one_line_naming_the_missing_and_the_command(tmp_path):
    missing = ["liburdfdom-tools", "poppler-utils"]
    env = machine(
        tmp_path,
        [p for p in PACKAGES if p not in missing],
        dpkg_query=FAKE_DPKG_QUERY,
        id=FAKE_ID,
        apt_get=FAKE_APT_GET,
        sudo=FAKE_SUDO_REFUSES,
    )
    out = system_packages(env)
    assert out.returncode == 2
    assert out.stdout == ""
    lines = out.stderr.splitlines()
    assert len(lines) == 1, out.stderr
    assert lines[0].startswith("system-packages: missing Debian packages the tests need: ")
    assert "liburdfdom-tools poppler-utils (not root, and no passwordless sudo)" in lines[0]
    assert lines[0].endswith(
        "install them with: sudo apt-get update && sudo apt-get install -y "
        "--no-install-recommends liburdfdom-tools poppler-utils"
    )
    assert [c for c in calls(env) if c.startswith("apt-get")] == []


def test_without_apt_it_probes_commands_and_stops_with_one_line(tmp_path):
    # not Debian: no dpkg-query, no apt-get; only `make` is on PATH of what the tests use
    env = machine(tmp_path, [], id=FAKE_ID, make="#!/bin/bash\n")
    out = system_packages(env)
    assert out.returncode == 2
    lines = out.stderr.splitlines()
    assert len(lines) == 1, out.stderr
    assert "no apt-get here" in lines[0]
    named = lines[0].split("need: ")[1].split(" (")[0].split()
    assert named == [p for p in PACKAGES if p != "make"]
    assert "your system's package manager" in lines[0]


@pytest.mark.parametrize("who", ["root", "passwordless sudo"])
def test_missing_packages_are_installed_with_apt_get_as_root_or_through_sudo(tmp_path, who):
    missing = ["texlive-latex-recommended", "munge"]
    env = machine(
        tmp_path,
        [p for p in PACKAGES if p not in missing],
        dpkg_query=FAKE_DPKG_QUERY,
        id=FAKE_ID,
        apt_get=FAKE_APT_GET,
        sudo=FAKE_SUDO_ALLOWS if who != "root" else FAKE_SUDO_REFUSES,
    )
    env["FAKE_UID"] = "0" if who == "root" else "1000"
    out = system_packages(env)
    assert out.returncode == 0, out.stderr
    apt = [c for c in calls(env) if c.startswith("apt-get")]
    assert apt == [
        "apt-get update -qq",
        "apt-get install -y -qq --no-install-recommends texlive-latex-recommended munge",
    ]
    sudo = [c for c in calls(env) if c.startswith("sudo")]
    if who == "root":
        assert sudo == []
    else:
        assert sudo == ["sudo -n true", "sudo -n apt-get update -qq", sudo[2]]
        assert sudo[2].startswith("sudo -n apt-get install")
    assert not list(tmp_path.glob("system-packages.*.log"))  # its log goes when apt succeeds


def test_the_makefile_runs_it_before_the_tests():
    makefile = (robot.REPO_ROOT / "Makefile").read_text()
    assert re.search(r"^system:\n\t\.ci/system-packages\.sh$", makefile, re.M)
    assert re.search(r"^test: .*\bsystem\b", makefile, re.M)
    # the fast tier needs none of them: it leaves out the tests marked system
    assert re.search(r"^test-fast: setup\n\t.*-m \"not slow and not system\"", makefile, re.M)
    assert ".ci/system-packages.sh" in (robot.REPO_ROOT / ".ci" / "run").read_text()
    assert os.access(SCRIPT, os.X_OK)
