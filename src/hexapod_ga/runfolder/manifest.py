"""The manifest of a run: its resolved config, git state, lock hash, versions, host, times."""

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

from hexapod_ga.config import robot

PACKAGES = (
    "hexapod_ga",
    "pybullet",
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
    return {"commit": commit, "dirty": None if status is None else bool(status)}


def environment_lock_hash(repo: Path = robot.REPO_ROOT) -> str | None:
    lock = repo / "environment.lock"
    return hashlib.sha256(lock.read_bytes()).hexdigest() if lock.exists() else None


def package_versions() -> dict[str, str | None]:
    versions: dict[str, str | None] = {}
    for name in PACKAGES:
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            versions[name] = None
    return versions


def new_manifest(config: dict[str, Any]) -> dict[str, Any]:
    return {
        "status": "running",
        "config": config,
        "command": [sys.executable, "-m", "hexapod_ga", *sys.argv[1:]],
        "git": git_state(),
        "environment_lock_sha256": environment_lock_hash(),
        "packages": package_versions(),
        "python": sys.version.split()[0],
        "host": {"name": socket.gethostname(), "platform": platform.platform()},
        "started": now(),
        "resumed": [],
        "finished": None,
        "evaluations": 0,
    }
