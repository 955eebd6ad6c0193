"""The damage axis of the sweep, through real Snakemake runs: ``damage=[none,1@300]`` fans every
strategy and seed out without damage and with leg 1 (RM) failing at evaluation 300; each is a
setting of its own, summarised, tabulated, drawn and tested apart from its undamaged twin, and
the recovery table and figures set them side by side. The same sweep made in two pieces, seed by
seed, joins to the same summaries and report.

The recovery table, figure and findings are read back against the runs' own best.json and
curves. Smoke scale, decentralized and coev, 2 seeds, all legs working, no robustness step (the
robustness tests of a damaged run: tests/evolve/test_damage.py): 8 runs of 1,500 gaits.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pandas as pd
import pytest
from support.workflow import snakemake as run_snakemake

from hexapod_ga.report import pieces
from hexapod_ga.report.summaries import damaged_settings, recovery

pytestmark = [pytest.mark.slow, pytest.mark.pipeline]

CONFIG = (
    "scale=smoke",
    "conditions=[none]",
    "strategies=[decentralized,coev]",
    "damage=[none,1@300]",
    "robustness=false",
)
TWIN = "data/summary/pybullet/paper/smoke"
DAMAGED = f"{TWIN}/damage-1-locked-at-300"
RUNS = "data/runs/pybullet/paper/smoke"
REPORTS = (
    "reports/results.tex",
    "reports/gaits.tex",
    "reports/recovery.tex",
    "reports/findings.md",
)


def snakemake(*targets: str, cwd: Path, config: tuple[str, ...] = ("seeds=[0,1]",)):
    out = run_snakemake(
        "--cores", "2", "--config", *CONFIG, *config, "--", *targets, cwd=cwd, timeout=1800
    )
    assert out.returncode == 0, out.stderr[-3000:]
    return out


@pytest.fixture(scope="module")
def sweep(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("damage-sweep")
    snakemake("reports/figures", cwd=folder)
    return folder


def test_each_run_of_the_damaged_setting_loses_its_leg_in_its_own_folder(sweep):
    for strategy in ("decentralized", "coev"):
        for seed in (0, 1):
            twin = sweep / RUNS / strategy / "ablate-none" / f"seed-{seed}"
            damaged = (
                sweep / RUNS / strategy / "ablate-none/damage-1-locked-at-300" / f"seed-{seed}"
            )
            assert "damage" not in json.loads((twin / "manifest.json").read_text())["config"]
            config = json.loads((damaged / "manifest.json").read_text())["config"]
            assert config["damage"] == {"leg": "1", "at": 300, "mode": "locked"}
            # before the damage the damaged run is its twin, gait for gait
            before = pd.read_parquet(damaged / "evaluations.parquet").iloc[:300]
            same = pd.read_parquet(twin / "evaluations.parquet").iloc[:300]
            assert before["fitness"].tolist() == same["fitness"].tolist()


def test_the_damaged_setting_is_summarised_apart_with_its_damage(sweep):
    twin_meta = json.loads((sweep / TWIN / "meta.json").read_text())
    meta = json.loads((sweep / DAMAGED / "meta.json").read_text())
    assert "damage" not in twin_meta and meta["damage"] == {"leg": "1", "mode": "locked", "at": 300}
    finals = pd.read_parquet(sweep / DAMAGED / "finals.parquet")
    assert "damage_at" not in pd.read_parquet(sweep / TWIN / "finals.parquet")
    for _, row in finals.iterrows():
        best = json.loads((sweep / row["run"] / "best.json").read_text())
        assert row["best_fitness"] == best["fitness"]
        assert row["damage_at"] == 300 and row["at_damage"] == best["damage"]["rescored"]["fitness"]
        assert row["before_damage"] == best["damage"]["before"]["fitness"]
        assert row["generation_size"] == {"decentralized": 50, "coev": 300}[row["strategy"]]
        # the best so far after the damage is that of the gaits since, or the rescored gait's
        evaluations = pd.read_parquet(sweep / row["run"] / "evaluations.parquet")
        since = evaluations.loc[evaluations["evaluation"] >= 300, "fitness"].max()
        assert row["best_fitness"] == max(since, row["at_damage"])
    gaits = pd.read_parquet(sweep / DAMAGED / "gait_runs.parquet")
    assert set(gaits["damage"]) == {"1@300"}


def test_the_report_sets_each_damaged_setting_beside_its_twin(sweep):
    recovery = (sweep / "reports/recovery.tex").read_text()
    assert "decentralized" in recovery and "coev" in recovery
    figures = sweep / "reports/figures/pybullet/paper"
    assert (figures / "damage-1-locked-at-300/recovery.png").stat().st_size > 10_000
    assert (figures / "damage-1-locked-at-300/summary-grid.png").exists()
    assert (figures / "summary-grid.png").exists()  # the twin's figures keep their folder
    label = "leg 1 (RM) locked at evaluation 300"
    for table in ("results.tex", "gaits.tex"):  # a block each, headed by the damage
        text = (sweep / "reports" / table).read_text()
        assert label in text and "no damage" in text, table
        assert "all legs working to evaluation 300" in text, table  # the damaged block's row
    assert "recovers faster" in (sweep / "reports/findings.md").read_text() or (
        "too few seeds" in (sweep / "reports/findings.md").read_text()
    )


def test_a_recovery_baseline_folder_is_passed_to_the_recovery_table_and_redraws_it(sweep):
    """``recovery_baseline`` names a summary folder of runs with the leg disabled from the start
    (the sweep has none): the recovery table is planned again, reading it with --baseline."""
    out = run_snakemake(
        "-n", "-p", "--config", *CONFIG, "seeds=[0,1]", f"recovery_baseline={TWIN}", "--",
        "reports/figures", cwd=sweep, timeout=600,
    )  # fmt: skip
    assert out.returncode == 0, out.stderr[-3000:]
    planned = [line for line in out.stdout.splitlines() if "recovery_table --curves" in line]
    assert len(planned) == 1 and f" --baseline {TWIN} --out reports/recovery.tex" in planned[0]
    assert "rule evolve" not in out.stdout  # no run is made again for it


def test_the_recovery_outputs_read_the_runs_own_numbers(sweep):
    measures = recovery.recovery_runs(*damaged_settings.read_baseline(sweep / DAMAGED))
    table = (sweep / "reports/recovery.tex").read_text()
    for strategy in ("decentralized", "coev"):
        rows = measures[measures["strategy"] == strategy]
        for _, row in rows.iterrows():
            run = (
                sweep / RUNS / strategy / "ablate-none/damage-1-locked-at-300" / f"seed-{row.seed}"
            )
            best = json.loads((run / "best.json").read_text())
            assert row["before"] == best["damage"]["before"]["fitness"]
            assert row["after"] == best["damage"]["rescored"]["fitness"]
            curve = pd.read_parquet(run / "generations.parquet")
            assert row["best_after_900"] == curve.set_index("evaluations").loc[1200, "best_so_far"]
        before = rows["before"]
        assert f"{strategy} & ${before.mean():.2f} \\pm {before.std():.2f}$" in table
    # coev's generations are 300 evaluations, decentralized's 50
    assert set(zip(measures["strategy"], measures["generations_after_300"], strict=True)) == {
        ("decentralized", 6),
        ("coev", 1),
    }
    section = (sweep / "reports/findings.md").read_text().split("# Recovery: a leg fails mid-run")
    assert section[1].count("too few seeds") == 2  # two seeds each: no test can pass


def make_piece(whole: Path, folder: Path, seed: int) -> Path:
    """A piece of the sweep: its run folders of one seed (damaged and not), and its summaries."""
    for run in (whole / RUNS).glob(f"**/seed-{seed}"):
        shutil.copytree(run, folder / run.relative_to(whole), copy_function=shutil.copy2)
    snakemake("summaries", cwd=folder, config=(f"seeds=[{seed}]",))
    return folder


def test_a_damage_sweep_in_pieces_joins_to_the_whole_sweep(sweep, tmp_path):
    made = [make_piece(sweep, tmp_path / f"seed-{seed}", seed) for seed in (0, 1)]
    joined = tmp_path / "joined"
    joined.mkdir()
    listed = f"pieces=[{','.join(map(str, made))}]"
    snakemake(*REPORTS, cwd=joined, config=("seeds=[0,1]", listed))
    for summary in (TWIN, DAMAGED):
        for name in pieces.SUMMARY_FILES.values():
            if name.startswith("robustness"):
                continue
            assert (joined / summary / name).read_bytes() == (sweep / summary / name).read_bytes()
    for report in REPORTS:
        assert (joined / report).read_bytes() == (sweep / report).read_bytes(), report
    assert not (joined / "data" / "runs").exists()
