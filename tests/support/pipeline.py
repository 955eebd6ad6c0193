"""The pipeline tests' run folders and summaries in a pipeline's working folder."""

from __future__ import annotations

from pathlib import Path

TIMEOUT = 3600  # s, for one pipeline


def run_folders(workdir: Path, engine: str = "pybullet", fitness: str = "*") -> list[Path]:
    pattern = f"data/runs/{engine}/{fitness}/smoke/*/*/*/manifest.json"
    return sorted(p.parent for p in workdir.glob(pattern))


def summary_dir(workdir: Path, engine: str, fitness: str) -> Path:
    return workdir / "data" / "summary" / engine / fitness / "smoke"
