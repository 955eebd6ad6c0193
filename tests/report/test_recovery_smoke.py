"""The report's recovery outputs on real summaries: a tiny smoke sweep (decentralized and coev,
one seed, leg 1 locked at evaluation 600, and the undamaged twin), aggregated as the workflow
does, then the recovery table, the figure and the findings, whose numbers are read back against
the runs' own best.json."""

from __future__ import annotations

import json

import pytest
from support.commands import evolve

from hexapod_ga.report import findings
from hexapod_ga.report.figures import recovery_figure
from hexapod_ga.report.summaries import aggregate, damaged_settings, recovery
from hexapod_ga.report.summaries.summary_layout import SUMMARY_FILES
from hexapod_ga.report.tables import recovery_table

pytestmark = [pytest.mark.sim, pytest.mark.slow]
STRATEGIES = ("decentralized", "coev")
DAMAGE = ("damage.leg=1", "damage.at=600")


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    """The runs' folders and the two summaries' files (twin, damaged)."""
    root = tmp_path_factory.mktemp("smoke")
    runs = {}
    for strategy in STRATEGIES:
        for damaged in (False, True):
            out = root / "runs" / f"{strategy}-{'damaged' if damaged else 'intact'}"
            overrides = ["scale=smoke", "fitness=walking", f"strategy={strategy}", f"out={out}"]
            evolve(*overrides, *(DAMAGE if damaged else ()), cwd=root)
            runs[strategy, damaged] = out
    summaries = []
    for damaged, folder in ((False, ""), (True, "damage-1-locked-at-600")):
        target = root / "summary" / "pybullet" / "walking" / "smoke" / folder
        target.mkdir(parents=True, exist_ok=True)
        files = {k: target / SUMMARY_FILES[k] for k in ("curves", "finals", "meta")}
        arguments = ["--engine", "pybullet", "--fitness", "walking", "--scale", "smoke"]
        arguments += ["--damage", "1@600"] if damaged else []
        arguments += [x for k, path in files.items() for x in (f"--{k}", str(path))]
        aggregate.main([*arguments, *(str(runs[s, damaged]) for s in STRATEGIES)])
        summaries.append(files)
    return root, runs, summaries


def arguments(summaries) -> list[str]:
    return [
        word
        for key in ("curves", "finals", "meta")
        for word in (f"--{key}", *(str(summary[key]) for summary in summaries))
    ]


def test_the_recovery_outputs_read_the_real_runs_numbers(sweep):
    root, runs, summaries = sweep
    tex, md = root / "recovery.tex", root / "findings.md"
    recovery_table.main([*arguments(summaries), "--out", str(tex)])
    findings.main([*arguments(summaries), "--out", str(md)])
    recovery_figure.main([*arguments(summaries), "--figures", str(root / "figures")])
    summary = damaged_settings.read_baseline(summaries[1]["meta"].parent)
    measures = recovery.recovery_runs(*summary)
    for strategy in STRATEGIES:
        best = json.loads((runs[strategy, True] / "best.json").read_text())
        row = measures[measures["strategy"] == strategy].iloc[0]
        assert row["before"] == best["damage"]["before"]["fitness"]
        assert row["after"] == best["damage"]["rescored"]["fitness"]
        assert row["best_after_900"] == best["fitness"]  # the best since the damage, at the end
        assert f"{strategy} & ${row['before']:.2f}$ & ${row['after']:.2f}$" in tex.read_text()
    assert measures["generations_after_300"].tolist() == [6, 1]  # coev's generations are 300
    section = md.read_text().split("# Recovery: a leg fails mid-run")[1]
    assert section.count("too few seeds") == 2  # one seed each: no test
    figure = root / "figures" / "pybullet" / "walking" / "damage-1-locked-at-600" / "recovery.png"
    assert figure.read_bytes().startswith(b"\x89PNG")
