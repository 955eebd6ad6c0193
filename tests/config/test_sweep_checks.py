"""The sweep's checks (hexapod_ga.config.sweep.checks): every mistake of a sweep's config is one
line naming the key, the value and what is allowed; a good config is the sweep it plans.

Configs are conf/sweep.yaml under overrides as Snakemake passes ``--config`` values (a quoted
list as strings, ``robustness=false`` as a string). Through Snakemake, the same lines and exit
code 2: tests/workflow/test_sweep_refusals.py."""

from __future__ import annotations

import pytest
import yaml

from hexapod_ga.config import choices, robot
from hexapod_ga.config.sweep import checks
from hexapod_ga.config.usage import UsageError
from hexapod_ga.evolve.strategies import strategy_names

SWEEP_FILE = robot.REPO_ROOT / "conf" / "sweep.yaml"
SCHEMA = robot.REPO_ROOT / "workflow" / "schemas" / "sweep.schema.yaml"


def sweep(**overrides):
    """The sweep of conf/sweep.yaml under ``overrides``."""
    config = yaml.safe_load(SWEEP_FILE.read_text())
    config.update(overrides)
    return checks.read_sweep(config, SCHEMA, strategy_names())


def refusal(**overrides) -> str:
    """The one line a config's first mistake gets."""
    with pytest.raises(UsageError) as refused:
        sweep(**overrides)
    line = str(refused.value)
    assert "\n" not in line
    return line


def test_the_default_sweep_is_conf_sweep_yaml():
    default = sweep()
    assert default.engines == ("pybullet",) and default.fitnesses == ("paper",)
    assert default.legs == (6,) and default.scale == "demo"
    assert default.strategies == ("decentralized", "coev", "centralized")
    assert default.conditions == ("none", "0", "1", "2", "3", "4", "5")
    assert default.robustness is True and default.pieces == ()
    assert default.seeds_of("demo") == [0, 1] and default.seeds_of("paper") == list(range(10))


def test_axes_take_the_packages_order_however_listed_and_command_line_strings():
    given = sweep(
        engine=["mujoco", "pybullet"],
        fitness=["walking", "paper"],
        legs=["8", "4"],
        robustness="false",
        seeds=["3", "1"],
    )
    assert given.engines == ("pybullet", "mujoco") and given.fitnesses == ("paper", "walking")
    assert given.legs == (4, 8) and given.robustness is False
    assert given.seeds_of("demo") == given.seeds_of("paper") == [1, 3]


def test_the_plan_of_three_leg_counts_gives_each_robot_the_conditions_it_has():
    planned = sweep(scale="smoke", legs=["8", "4", "6"], conditions=["none", "2", "5"])
    assert planned.conditions_of(4) == ["none", "2"] and planned.conditions_of(8) == [
        "none",
        "2",
        "5",
    ]
    assert [s["legs"] for s in planned.settings()] == ["/legs-4", "", "/legs-8"]
    four = planned.run_folders("pybullet", "paper", "smoke", "/legs-4")
    assert len(four) == 3 * 2 * 2
    assert four[:3] == [
        "data/runs/pybullet/paper/smoke/legs-4/decentralized/ablate-none/seed-0",
        "data/runs/pybullet/paper/smoke/legs-4/decentralized/ablate-none/seed-1",
        "data/runs/pybullet/paper/smoke/legs-4/decentralized/ablate-2/seed-0",
    ]


def test_settings_go_engine_by_engine_then_fitness_then_legs():
    both = sweep(engine=["mujoco", "pybullet"], fitness="walking", legs=["6", "8"])
    assert [(s["engine"], s["fitness"], s["legs"]) for s in both.settings()] == [
        ("pybullet", "walking", ""),
        ("pybullet", "walking", "/legs-8"),
        ("mujoco", "walking", ""),
        ("mujoco", "walking", "/legs-8"),
    ]


STRATEGIES = ", ".join(strategy_names())
SCALES = ", ".join(choices.SCALES)
KEYS = (
    "engine, fitness, legs, scale, strategies, conditions, robustness, seeds, pieces, damage, "
    "recovery_baseline"
)
SEEDS_ALLOWED = (
    "a list of distinct seeds >= 0, such as seeds=[0,1] (or, in conf/sweep.yaml, a count for "
    "each scale)"
)
PIECES_ALLOWED = (
    "each piece is a folder holding a piece's summaries (data/summary/...), such as "
    "pieces=[docs/results/window/pieces/seeds-0]"
)
DAMAGE_ALLOWED = (
    "none, or LEG@EVALUATION with an optional :MODE (locked, limp, lifted), such as 1@600; or a "
    "list of distinct ones such as damage=[none,1@600]"
)
# one case per check, in the order they run: the overrides and the whole line
REFUSALS = {
    "robustness": ({"robustness": "maybe"}, "robustness=maybe is not allowed: true or false"),
    "seeds, repeated": ({"seeds": ["0", "0"]}, f"seeds=[0,0] is not allowed: {SEEDS_ALLOWED}"),
    "seeds, negative": ({"seeds": ["-1"]}, f"seeds=[-1] is not allowed: {SEEDS_ALLOWED}"),
    "seeds, a word": ({"seeds": "x"}, f"seeds=x is not allowed: {SEEDS_ALLOWED}"),
    "pieces": ({"pieces": ["nowhere"]}, f"pieces=nowhere is not allowed: {PIECES_ALLOWED}"),
    "engine": (
        {"engine": "bullet"},
        "engine=bullet is not allowed: pybullet or mujoco, or a list of distinct ones such as "
        "engine=[pybullet,mujoco]",
    ),
    "engine, repeated": (
        {"engine": ["mujoco", "mujoco"]},
        "engine=[mujoco,mujoco] is not allowed: pybullet or mujoco, or a list of distinct ones "
        "such as engine=[pybullet,mujoco]",
    ),
    "fitness, none": (
        {"fitness": []},
        "fitness=[] is not allowed: paper or walking, or a list of distinct ones such as "
        "fitness=[paper,walking]",
    ),
    "legs": (
        {"legs": 5},
        "legs=5 is not allowed: 4 or 6 or 8, or a list of distinct ones such as legs=[4,6,8]",
    ),
    "legs, repeated": (
        {"legs": ["4", "4"]},
        "legs=[4,4] is not allowed: 4 or 6 or 8, or a list of distinct ones such as legs=[4,6,8]",
    ),
    "damage": (
        {"damage": "1@"},
        f"damage=1@ is not allowed: {DAMAGE_ALLOWED}",
    ),
    "damage, an unknown mode": (
        {"damage": ["none", "1@600:wobbly"]},
        f"damage=[none,1@600:wobbly] is not allowed: {DAMAGE_ALLOWED}",
    ),
    "damage, repeated": (
        {"damage": ["1@600", "1@600:locked"]},
        f"damage=[1@600,1@600:locked] is not allowed: {DAMAGE_ALLOWED}",
    ),
    "schema, unknown key": ({"nope": 1}, f"nope=1 is not allowed: the sweep's keys are {KEYS}"),
    "schema, no strategies": (
        {"strategies": []},
        "strategies=[] is not allowed: strategies to run, each a Hydra `strategy=` choice (the "
        "strategies' registry, hexapod_ga.evolve.strategies, checked by hexapod_ga.config.sweep)",
    ),
    "strategies": (
        {"strategies": ["coev", "nope"]},
        f"strategies=[coev,nope] is not allowed: one of {STRATEGIES}",
    ),
    "conditions": (
        {"conditions": ["none", "9"]},
        "conditions=[none,9] is not allowed: one of none, 0, 1, 2, 3, 4, 5, 6, 7",
    ),
    "scale": ({"scale": "huge"}, f"scale=huge is not allowed: one of {SCALES}"),
    "scale without seeds": (
        {"seeds": {"paper": 10}},
        "seeds={paper: 10} is not allowed: a count for the scale demo (conf/sweep.yaml's seeds), "
        "or a list of seeds such as seeds=[0,1]",
    ),
    "conditions with legs": (
        {"legs": 4, "conditions": ["none", "5"]},
        "conditions=[none,5] is not allowed with legs=4: none or a leg index 0-3 (leg 5 is a "
        "leg of no configured Mantis)",
    ),
    "conditions with two leg counts": (
        {"legs": ["4", "6"], "conditions": ["7"]},
        "conditions=[7] is not allowed with legs=[4,6]: none or a leg index 0-5 (leg 7 is a "
        "leg of no configured Mantis)",
    ),
    "damage with legs": (
        {"legs": 4, "conditions": ["none"], "damage": ["none", "5@600"]},
        "damage=[none,5@600] is not allowed with legs=4: a leg index 0-3 (leg 5 is a leg of no "
        "configured Mantis)",
    ),
}


@pytest.mark.parametrize(("overrides", "line"), REFUSALS.values(), ids=REFUSALS)
def test_every_check_refuses_in_one_line_naming_the_key_the_value_and_what_is_allowed(
    overrides, line
):
    assert refusal(**overrides) == line


def test_a_key_missing_from_the_sweep_file_is_named_with_what_it_takes():
    config = yaml.safe_load(SWEEP_FILE.read_text())
    del config["conditions"]
    with pytest.raises(
        UsageError, match=r"^conditions= is not allowed: leg-ablation .*\(required\)$"
    ):
        checks.read_sweep(config, SCHEMA, strategy_names())


def test_the_first_mistake_is_the_one_said():
    assert refusal(robustness="maybe", engine="bullet").startswith("robustness=maybe ")
    assert refusal(engine="bullet", scale="huge").startswith("engine=bullet ")


def test_a_piece_is_a_folder_and_keeps_its_name_without_a_trailing_slash(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "pieces" / "a").mkdir(parents=True)
    assert sweep(pieces=["pieces/a/"]).pieces == ("pieces/a",)
    assert sweep(pieces="pieces/a").pieces == ("pieces/a",)


def test_a_scale_with_a_count_of_seeds_needs_no_count_for_the_others():
    only = sweep(scale="smoke", seeds={"smoke": 1})
    assert only.seeds_of("smoke") == [0]


def test_a_damage_is_a_setting_of_its_own_after_the_undamaged_twin_without_its_failing_leg():
    planned = sweep(
        scale="window", legs=["4", "6"], conditions=["none", "1", "5"], damage=["5@600", "none"]
    )
    assert planned.damages == ("none", "5@600")
    assert [(s["legs"], s["damage"]) for s in planned.settings()] == [
        ("/legs-4", ""),  # a four-legged Mantis has no leg 5 to lose
        ("", ""),
        ("", "/damage-5-locked-at-600"),
    ]
    assert planned.conditions_of(6, "/damage-5-locked-at-600") == ["none", "1"]
    damaged = planned.run_folders("pybullet", "paper", "window", "", "/damage-5-locked-at-600")
    assert damaged[0] == (
        "data/runs/pybullet/paper/window/decentralized/ablate-none/damage-5-locked-at-600/seed-0"
    )
    assert len(damaged) == 3 * 2 * 5
    # without the axis, the paths of every run and summary are those they always had
    assert sweep().damages == ("none",) and {s["damage"] for s in sweep().settings()} == {""}


@pytest.mark.parametrize(
    ("damage", "line"),
    [
        (["none", "1@600"], None),
        (
            ["none", "1@500"],
            "damage=[none,1@500] is not allowed with strategy coev, ablate none: a generation "
            "boundary of coev inside the budget: a multiple of 300 from 300 to 1200",
        ),
        (
            ["1@1500"],
            "damage=[1@1500] is not allowed with strategy decentralized, ablate none: a "
            "generation boundary of decentralized inside the budget: a multiple of 50 from 50 to "
            "1450",
        ),
    ],
)
def test_a_damage_off_a_generation_boundary_of_a_swept_run_is_refused_naming_the_run(damage, line):
    from hexapod_ga.evolve.sweep_runs import check_damages

    planned = sweep(scale="window", conditions=["none"], strategies=["decentralized", "coev"])
    planned = checks.Sweep(**{**planned.__dict__, "damages": tuple(damage)})
    if line is None:
        check_damages(planned)
        return
    with pytest.raises(UsageError) as refused:
        check_damages(planned)
    assert str(refused.value) == line


def test_a_recovery_baseline_is_a_summary_folder_or_nothing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert sweep().recovery_baseline == ""
    folder = tmp_path / "baseline"
    folder.mkdir()
    for name in ("curves.parquet", "finals.parquet"):
        (folder / name).write_bytes(b"")
    assert refusal(recovery_baseline="baseline/") == (
        "recovery_baseline=baseline/ is not allowed: a summary folder holding curves.parquet, "
        "finals.parquet, meta.json, such as "
        "recovery_baseline=docs/results/window/data/summary/pybullet/walking/window"
    )
    (folder / "meta.json").write_text("{}")
    assert sweep(recovery_baseline="baseline/").recovery_baseline == "baseline"
