"""The manifest of a run: its resolved config, git state, lock hash, versions, BLAS kernel, host,
times."""

from __future__ import annotations

import datetime as dt
import hashlib
import importlib.metadata
import platform
import socket
import subprocess
import sys
from pathlib import Path
from typing import Any

from hexapod_ga import blas
from hexapod_ga.config import robot

PACKAGES = (
    "hexapod_ga",
    "pybullet",
    "mujoco",
    "cma",
    "numpy",
    "scipy",
    "pandas",
    "pyarrow",
    "hydra-core",
    "omegaconf",
    "snakemake",
    "seaborn",
    "matplotlib",
    "rerun-sdk",
)


def now() -> str:
    return dt.datetime.now(dt.UTC).isoformat(timespec="seconds")


def git_state(repo: Path = robot.REPO_ROOT) -> dict[str, Any]:
    """The commit the code ran from and whether it was dirty; for a package installed without
    its git checkout (``pip install .``), whose commit is None, the package's version instead
    (``version``), so that the manifest still names the code."""

    def git(*args: str) -> str | None:
        try:
            out = subprocess.run(
                ["git", "-C", str(repo), *args], capture_output=True, text=True, timeout=10
            )
        except (OSError, subprocess.TimeoutExpired):
            return None
        return out.stdout.strip() if out.returncode == 0 else None

    commit = git("rev-parse", "HEAD")
    status = git("status", "--porcelain", "--untracked-files=no")
    state: dict[str, Any] = {"commit": commit, "dirty": None if status is None else bool(status)}
    if commit is None:
        state["version"] = package_version()
    return state


def package_version(name: str = "hexapod_ga") -> str | None:
    """An installed distribution's version (its metadata), or None if it is not installed."""
    try:
        return importlib.metadata.version(name)
    except importlib.metadata.PackageNotFoundError:
        return None


def environment_lock_hash(repo: Path = robot.REPO_ROOT) -> str | None:
    lock = repo / "environment.lock"
    return hashlib.sha256(lock.read_bytes()).hexdigest() if lock.exists() else None


# The package's code that does not decide a run's result, as paths in the package: the report
# (it reads finished runs) and the sweep's planning (hexapod_ga.config.sweep: it plans runs).
NOT_RESULT_CODE = ("report", "config/sweep")


def is_result_code(path: Path) -> bool:
    """Whether a module of the package (its path in the package) can decide a run's result."""
    return not any(path.parts[: len(Path(p).parts)] == Path(p).parts for p in NOT_RESULT_CODE)


def code_hash() -> str:
    """SHA-256 of the code that decides a run's result: every ``.py`` file of the package (its
    path in the package and its bytes, in path order) but ``NOT_RESULT_CODE``, and the robot's
    URDFs (the six-legged Mantis's, then the other leg counts').
    Runs with the same code hash, config and environment lock give the same numbers; joining
    pieces of a sweep (``hexapod_ga.report.pieces``) compares it."""
    package = Path(__file__).resolve().parents[1]
    files = sorted(
        path.relative_to(package)
        for path in package.rglob("*.py")
        if is_result_code(path.relative_to(package))
    )
    digest = hashlib.sha256()
    add_files(digest, package, [path.as_posix() for path in files])
    for legs in sorted(robot.LEG_COUNTS, key=lambda n: n != robot.SIX_LEGS):
        urdf = robot.mantis(legs).urdf_path
        digest.update(b"urdf\0" + hashlib.sha256(urdf.read_bytes()).digest())
    return digest.hexdigest()


def source_hash(root: Path, paths: list[str]) -> str:
    """SHA-256 of the named files (relative to ``root``), names and contents in order."""
    digest = hashlib.sha256()
    add_files(digest, root, paths)
    return digest.hexdigest()


def add_files(digest: Any, root: Path, paths: list[str]) -> None:
    """Each file's name (relative to ``root``), a zero byte and the SHA-256 of its bytes."""
    for path in paths:
        digest.update(path.encode() + b"\0")
        digest.update(hashlib.sha256((Path(root) / path).read_bytes()).digest())


def package_versions() -> dict[str, str | None]:
    return {name: package_version(name) for name in PACKAGES}


def new_manifest(config: dict[str, Any]) -> dict[str, Any]:
    return {
        "status": "running",
        "config": config,
        "command": [sys.executable, "-m", "hexapod_ga", *sys.argv[1:]],
        "git": git_state(),
        "environment_lock_sha256": environment_lock_hash(),
        "code_sha256": code_hash(),
        "packages": package_versions(),
        "blas": blas.kernel_record(),
        "python": sys.version.split()[0],
        "host": {"name": socket.gethostname(), "platform": platform.platform()},
        "started": now(),
        "resumed": [],
        "finished": None,
        "evaluations": 0,
    }
