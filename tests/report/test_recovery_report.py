"""The report's recovery outputs from the summaries of a sweep with a damaged setting: the runs'
measures (hexapod_ga.report.summaries.recovery.recovery_runs), the findings' test of the plan's
claim (report.statistics.recovery_tests), the table (report.tables.recovery_table) and the
figure (report.figures.recovery_figure), on made-up summaries whose answers are planted."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from support.report import compile_together

from hexapod_ga.config.usage import UsageError
from hexapod_ga.report import findings
from hexapod_ga.report.figures import recovery_figure
from hexapod_ga.report.statistics import recovery_tests
from hexapod_ga.report.summaries import damaged_settings, recovery
from hexapod_ga.report.tables import recovery_table

STRATEGIES = ("decentralized", "coev", "centralized", "cmaes")
GENERATION = {"decentralized": 50, "coev": 300, "centralized": 50, "cmaes": 50}
BUDGET, AT, STEP = 1500, 600, 50
DAMAGE = {"leg": "1", "mode": "locked", "at": AT}
SETTING = Path("pybullet/walking/window")


def meta(seeds, conditions=("none",), damage=None, strategies=STRATEGIES) -> dict:
    out = {
        "engine": "pybullet",
        "fitness": "walking",
        "scale": "window",
        "budget": BUDGET,
        "window": 20.0,
        "effective_generation": STEP,
        "common_evaluations": BUDGET,
        "common_generations": BUDGET // STEP,
        "strategies": list(strategies),
        "conditions": list(conditions),
        "seeds": list(seeds),
    }
    return out | ({"damage": damage} if damage else {})


def rows(strategy, ablate, seed, best) -> list[dict]:
    """A run's curve rows: ``best(evaluations)`` at every effective generation."""
    return [
        {"strategy": strategy, "ablate": ablate, "seed": seed, "evaluations": e, "best_so_far": b}
        for e in range(STEP, BUDGET + 1, STEP)
        for b in [best(e)]
    ]


def damaged(regain: dict[str, list[int]], before=1.0, after=0.4):
    """A damaged setting: run ``i`` of a strategy climbs linearly to ``before`` at the damage,
    restarts at ``after``, and climbs back to ``before`` ``regain[strategy][i]`` evaluations
    after the damage (then on at the same slope)."""
    curves, finals = [], []
    for strategy, times in regain.items():
        for seed, time in enumerate(times):
            slope = (before - after) / time

            def best(e, slope=slope):
                return before * e / AT if e <= AT else after + slope * (e - AT)

            curves += rows(strategy, "none", seed, best)
            finals.append(
                {
                    "strategy": strategy,
                    "ablate": "none",
                    "seed": seed,
                    "damage_at": AT,
                    "before_damage": before,
                    "at_damage": after,
                    "generation_size": GENERATION[strategy],
                    "best_fitness": best(BUDGET),
                    "best_fitness_common": best(BUDGET),
                }
            )
    seeds = range(max(len(t) for t in regain.values()))
    return pd.DataFrame(curves), pd.DataFrame(finals), meta(seeds, damage=DAMAGE, strategies=regain)


def twin(seeds: int, baselines=("decentralized", "coev")):
    """The undamaged twin: runs climbing to 2.0 at the budget, and runs with leg 1 disabled from
    the start (reaching 1.2 at the budget) for the ``baselines`` strategies."""
    curves, finals = [], []
    for strategy in STRATEGIES:
        for ablate, top in (("none", 2.0), ("1", 1.2)):
            if ablate == "1" and strategy not in baselines:
                continue
            for seed in range(seeds):
                curves += rows(strategy, ablate, seed, lambda e, t=top: t * e / BUDGET)
                finals.append(
                    {"strategy": strategy, "ablate": ablate, "seed": seed}
                    | {"best_fitness": top, "best_fitness_common": top}
                )
    conditions = ("none", "1") if baselines else ("none",)
    return pd.DataFrame(curves), pd.DataFrame(finals), meta(range(seeds), conditions)


FAST = [100 + 10 * i for i in range(10)]  # regains 90 % well within the budget
NEVER = [2000 + 100 * i for i in range(10)]  # 90 % needs 0.9 * 2000: censored
INTERLEAVED = ([100, 300, 500, 700, 900] * 2, [200, 400, 600, 800, 1000] * 2)


def write(folder: Path, summary) -> dict[str, Path]:
    folder.mkdir(parents=True, exist_ok=True)
    curves, finals, m = summary
    paths = {k: folder / f for k, f in (("curves", "curves.parquet"), ("finals", "finals.parquet"))}
    for frame, key in ((curves, "curves"), (finals, "finals")):
        frame.assign(engine="pybullet", fitness="walking").to_parquet(paths[key])
    paths["meta"] = folder / "meta.json"
    paths["meta"].write_text(json.dumps(m))
    return paths


def arguments(*summaries: dict[str, Path]) -> list[str]:
    args = []
    for key in ("curves", "finals", "meta"):
        args += [f"--{key}", *(str(s[key]) for s in summaries)]
    return args


@pytest.fixture(scope="module")
def sweep(tmp_path_factory) -> dict[str, dict[str, Path]]:
    """A twin and its damaged setting on disk: decentralized regains fast, the others never."""
    root = tmp_path_factory.mktemp("summary")
    regain = {s: FAST if s == "decentralized" else NEVER for s in STRATEGIES}
    return {
        "twin": write(root / SETTING, twin(10)),
        "damaged": write(root / SETTING / "damage-1-locked-at-600", damaged(regain)),
        "baseline": write(root / "baseline", twin(10, baselines=STRATEGIES)),
    }


# -- the runs' measures -------------------------------------------------------------------
def test_recovery_runs_reads_each_run_as_worked_out_by_hand():
    runs = recovery.recovery_runs(*damaged({"coev": [600], "decentralized": [300, 1200]}))
    assert runs[["strategy", "seed"]].values.tolist() == [
        ["decentralized", 0],
        ["decentralized", 1],
        ["coev", 0],
    ]  # canonical order, whatever the finals' order
    fast, slow, coev = (runs.iloc[i] for i in range(3))
    # slope 0.6 / 300: 0.9 (90 % of 1.0) is 0.5 / 0.002 = 250 after, at the point 850
    assert fast["evaluations_to_90"] == 250 and not fast["censored_90"]
    assert fast["best_after_300"] == pytest.approx(1.0) and fast["kept_after_900"] > 1
    # slope 0.6 / 1200: 0.9 needs 1,000 after the damage, past the 900 left: censored at 900
    assert slow["censored_90"] and slow["evaluations_to_90"] == 900
    assert slow["best_after_300"] == pytest.approx(0.4 + 0.15)
    assert slow["kept_after_900"] == pytest.approx(0.85)
    assert slow["regained_after_900"] == pytest.approx(0.45 / 0.6)
    assert coev["generations_after_300"] == 1 and coev["generations_after_900"] == 3
    assert fast["generations_after_900"] == 18
    assert coev["kept_at_damage"] == pytest.approx(0.4)


def test_censored_runs_rank_above_every_observed_one_of_both_strategies():
    runs = recovery.recovery_runs(*damaged({"decentralized": [1200, 1300], "coev": FAST[:2]}))
    a, b = recovery_tests._pair(runs, recovery_tests.MEASURES[0], "none", "coev")
    assert a.min() > b.max() and a[0] == a[1]  # tied above every observed value


# -- the findings' test -------------------------------------------------------------------
def verdicts(regain: dict[str, list[int]]) -> pd.DataFrame:
    summary = damaged(regain)
    return recovery_tests.recovery_tests(recovery.recovery_runs(*summary), summary[2])


def test_decentralized_needing_fewer_evaluations_is_decentralized_recovering_faster():
    tests = verdicts({s: FAST if s == "decentralized" else NEVER for s in STRATEGIES})
    assert len(tests) == 6  # two measures x three opponents, one Holm family
    assert (tests["verdict"] == "decentralized recovers faster").all()
    assert (tests["a12"] == 1.0).all() and (tests["p_holm"] < 0.05).all()
    reverse = verdicts({s: NEVER if s == "decentralized" else FAST for s in STRATEGIES})
    assert reverse["verdict"].tolist()[:3] == [f"{o} recovers faster" for o in STRATEGIES[1:]]


def test_no_difference_cannot_tell_and_two_seeds_are_too_few():
    dec, other = INTERLEAVED
    tests = verdicts({"decentralized": dec, "coev": other})
    assert (tests["verdict"] == "cannot tell").all() and (tests["p_holm"] > 0.05).all()
    few = verdicts({"decentralized": FAST[:2], "coev": NEVER[:2]})
    assert (few["verdict"] == "too few seeds").all() and few["p"].isna().all()


def test_findings_of_a_damaged_sweep_add_the_recovery_section_and_nothing_else(sweep, tmp_path):
    alone, both = tmp_path / "alone.md", tmp_path / "both.md"
    findings.main([*arguments(sweep["twin"]), "--out", str(alone)])
    findings.main([*arguments(sweep["twin"], sweep["damaged"]), "--out", str(both)])
    text, extra = alone.read_text(), both.read_text()
    assert extra.startswith(text)  # the undamaged setting's findings, byte for byte
    section = extra[len(text) :]
    assert "# Recovery: a leg fails mid-run" in section and "leg 1 (RM) locked" in section
    assert section.count("decentralized recovers faster") == 6
    assert "evaluations to 90 %" in section and "0 of 10 never" in section


# -- the table ----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def recovery_tex(sweep, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("table") / "recovery.tex"
    recovery_table.main([*arguments(sweep["twin"], sweep["damaged"]), "--out", str(out)])
    return out


def test_the_table_has_each_strategy_with_its_numbers(recovery_tex, sweep):
    tex = recovery_tex.read_text()
    table = recovery_table.results(
        damaged_settings.damaged_settings(
            [
                damaged_settings.read_baseline(Path(sweep[k]["meta"]).parent)
                for k in ("twin", "damaged")
            ]
        )[0]
    )
    assert table["strategy"].tolist() == list(STRATEGIES)
    dec = table.iloc[0]
    assert dec["before_mean"] == 1.0 and dec["after_mean"] == pytest.approx(0.4)
    assert dec["twin_mean"] == pytest.approx(2.0) and dec["baseline_budget_mean"] == pytest.approx(
        1.2
    )
    assert dec["baseline_after_mean"] == pytest.approx(1.2 * 900 / 1500)
    assert table.iloc[2]["baseline_n"] == 0  # centralized has no baseline in the twin
    assert table.iloc[1]["censored_90"] == 10 and dec["censored_90"] == 0
    assert "decentralized & 6, 12, 18 &" in tex and "coev & 1, 2, 3 &" in tex
    assert r"$0.40 \pm 0.00$ & 40\,\%" in tex and "10 of 10" in tex
    assert r"$^\dagger$Untested" in tex


def test_a_baseline_summary_fills_in_where_the_twin_has_none(sweep, tmp_path):
    out = tmp_path / "recovery.tex"
    baseline = str(Path(sweep["baseline"]["meta"]).parent)
    recovery_table.main(
        [*arguments(sweep["twin"], sweep["damaged"]), "--baseline", baseline, "--out", str(out)]
    )
    tex = out.read_text()
    assert "for centralized, cmaes from another summary" in tex  # the twin has the others'
    assert "centralized & 900 & 10 of 10 & $2.00 \\pm 0.00$ & $0.72 \\pm 0.00$" in tex


@pytest.mark.system  # pdflatex
def test_the_recovery_table_compiles_with_pdflatex(recovery_tex, tmp_path):
    out = compile_together({"recovery.tex": recovery_tex}, tmp_path)
    assert out.returncode == 0, out.stdout[-3000:]
    assert (tmp_path / "doc.pdf").read_bytes().startswith(b"%PDF")
    assert "Overfull \\hbox" not in out.stdout


# -- the figure ---------------------------------------------------------------------------
def test_the_figure_draws_each_strategy_its_twin_and_the_drop(sweep, tmp_path):
    args = [*arguments(sweep["twin"], sweep["damaged"]), "--figures", str(tmp_path)]
    recovery_figure.main(args)
    folder = tmp_path / "pybullet" / "walking" / "damage-1-locked-at-600"
    assert (folder / "recovery.png").read_bytes().startswith(b"\x89PNG")
    assert (folder / "recovery.pdf").is_file()
    summaries = [
        damaged_settings.read_baseline(Path(sweep[k]["meta"]).parent) for k in ("twin", "damaged")
    ]
    (setting,) = damaged_settings.damaged_settings(summaries)
    fig = recovery_figure.recovery_figure(setting)
    (ax,) = fig.axes
    lines = {line.get_label(): line for line in ax.get_lines()}
    assert set(STRATEGIES) | {f"{s}, undamaged" for s in STRATEGIES} <= set(lines)
    assert lines["coev, undamaged"].get_linestyle() == "--"
    x, y = lines["coev"].get_data()
    drop = np.flatnonzero(x == AT)
    assert y[drop].tolist() == pytest.approx([1.0, 0.4])  # before, then at the damage
    (legend,) = fig.legends
    assert "lowest to highest" in legend.get_title().get_text()
    assert [t.get_text() for t in legend.get_texts()][: len(STRATEGIES)] == list(STRATEGIES)


# -- bad inputs ---------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("given", "extra", "says"),
    [
        (("twin",), [], "--meta=[PyBullet, walking fitness] is not allowed: at least one damaged"),
        (
            ("damaged",),
            [],
            "damage-1-locked-at-600 is not allowed: a damaged setting with its twin",
        ),
        (("twin", "damaged"), ["--baseline", "/nowhere"], "--baseline=/nowhere is not allowed"),
    ],
)
def test_bad_inputs_are_one_line_and_exit_2(sweep, tmp_path, capsys, given, extra, says):
    for command, out in ((recovery_table, "--out"), (recovery_figure, "--figures")):
        if command is recovery_figure and extra:
            continue
        args = [*arguments(*(sweep[k] for k in given)), *extra, out, str(tmp_path / "x")]
        with pytest.raises(SystemExit) as stopped:
            command.main(args)
        assert stopped.value.code == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and says in err, err
    assert not (tmp_path / "x").exists()


def test_a_damaged_setting_whose_finals_lack_the_damage_columns_is_refused():
    curves, finals, meta = damaged({"decentralized": FAST, "coev": NEVER})
    with pytest.raises(UsageError, match="it has no at_damage"):
        damaged_settings.damaged_settings(
            [twin(10), (curves, finals.drop(columns="at_damage"), meta)]
        )


def test_findings_of_a_damaged_setting_without_its_twin_are_one_line_and_exit_2(
    sweep, tmp_path, capsys
):
    with pytest.raises(SystemExit) as stopped:
        findings.main([*arguments(sweep["damaged"]), "--out", str(tmp_path / "f.md")])
    assert stopped.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "a damaged setting with its twin" in err
    assert not (tmp_path / "f.md").exists()
