"""The legs that do not walk, named: a footfall diagram hatches the condition's disabled leg and the
leg a damaged run lost mid-run, its title names no working condition a damaged run did not have,
and a damaged setting's tables say all legs work only until the damage."""

from __future__ import annotations

import numpy as np
import pandas as pd

from hexapod_ga.replay import gait_measures
from hexapod_ga.report.figures import footfalls


def gait_row(ablate: str, damage: str | None) -> pd.Series:
    row = {
        "engine": "pybullet",
        "fitness_name": "walking",
        "scale": "window",
        "strategy": "coev",
        "ablate": ablate,
        "seed": 3,
        "fitness": 18.74,
        "control_step": 0.032,
        gait_measures.ALTERNATION_COLUMN: 0.0,
        "mean_duty_factor": 0.34,
        "ended": "tilt",
    }
    if damage is not None:
        row["damage"] = damage
    return pd.Series(row)


def contacts() -> pd.DataFrame:
    steps = np.arange(40)
    frame = pd.DataFrame({"step": steps, "time": (steps + 1) * 0.032})
    for i, leg in enumerate(("RP", "RM", "RA", "LP", "LM", "LA")):
        frame[leg] = (steps + 7 * i) % 10 < 5
    return frame


def test_the_disabled_and_the_failed_leg_are_named_and_hatched():
    assert footfalls.out_legs(gait_row("none", None)) == {}
    assert footfalls.out_legs(gait_row("2", None)) == {2: "disabled"}
    assert footfalls.out_legs(gait_row("none", "1@600")) == {1: "failed"}
    assert footfalls.out_legs(gait_row("4", "1@600:limp")) == {4: "disabled", 1: "failed"}
    fig = footfalls.footfall_figure(gait_row("4", "1@600"), contacts())
    ticks = [label.get_text() for label in fig.axes[0].get_yticklabels()][::-1]
    assert ticks[1] == "leg 1 (RM) failed" and ticks[4] == "leg 4 (LM) disabled"
    assert ticks[0] == "leg 0 (RP)"
    legend = [text.get_text() for text in fig.legends[0].get_texts()]
    assert legend[-2:] == ["disabled leg", "failed leg"]


def test_a_damaged_runs_title_names_its_damage_not_all_legs_working():
    fig = footfalls.footfall_figure(gait_row("none", "1@600"), contacts())
    title = fig._suptitle.get_text()
    assert "leg 1 (RM) locked at evaluation 600" in title
    assert "all legs working" not in title
    assert ", coev, seed 3\n" in title
    whole = footfalls.footfall_figure(gait_row("none", None), contacts())._suptitle.get_text()
    assert ", coev, all legs working, seed 3\n" in whole
    ablated = footfalls.footfall_figure(gait_row("2", "1@600"), contacts())._suptitle.get_text()
    assert "leg 2 (RA) disabled, seed 3" in ablated


def test_a_damaged_settings_condition_says_its_legs_work_only_until_the_damage():
    from hexapod_ga.report import labels

    assert labels.condition_label("none") == "all legs working"
    assert labels.condition_label("none", 6, "1@600") == "all legs working to evaluation 600"
    assert labels.condition_label("2", 6, "1@600") == "leg 2 (RA) disabled"
    damaged = {"engine": "pybullet", "fitness": "walking", "damage": {"leg": "1", "at": 600}}
    damaged["damage"]["mode"] = "locked"
    assert labels.condition_of(damaged, "none") == "all legs working to evaluation 600"
    assert labels.condition_of({"legs": 8}, "7") == "leg 7 (LA) disabled"
    assert labels.condition_of({}, "none") == "all legs working"
