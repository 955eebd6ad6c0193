"""What a recording says of a run besides its traces: its title, and which leg is out and why."""

from __future__ import annotations

from hexapod_ga.evolve.compose import compose_config, to_run_config
from hexapod_ga.replay import viewer_layout


def config(*overrides: str):
    return to_run_config(compose_config(["scale=smoke", *overrides]))[0]


def view_names(blueprint) -> list[str]:
    """The names of every view in a blueprint, depth first."""
    names, todo = [], [blueprint.root_container]
    while todo:
        item = todo.pop()
        name = getattr(item, "name", None)
        if name is not None:
            names.append(str(name))
        todo.extend(getattr(item, "contents", None) or [])
    return names


def test_the_title_names_the_leg_count_and_the_damage_only_where_a_run_has_them():
    assert viewer_layout.run_title(config("strategy=coev")) == (
        "pybullet paper smoke coev ablate-none seed-0"
    )
    eight = config("strategy=coev", "robot.legs=8", "ablate=3", "seed=2")
    assert viewer_layout.run_title(eight) == "pybullet paper smoke legs-8 coev ablate-3 seed-2"
    damaged = config("strategy=coev", "damage.leg=1", "damage.at=300")
    assert viewer_layout.run_title(damaged) == (
        "pybullet paper smoke coev ablate-none damage-1@300 seed-0"
    )


def test_a_failed_leg_is_named_only_in_a_gait_simulated_with_it_failed():
    cfg = config("strategy=decentralized", "ablate=4", "damage.leg=1", "damage.at=300")
    intact = viewer_layout.recording_info(cfg, 1.0, "t")
    damaged = viewer_layout.recording_info(cfg, 1.0, "t", damaged=True)
    assert (intact.disabled, intact.failed) == (4, None)
    assert (damaged.disabled, damaged.failed) == (4, 1)
    assert [damaged.leg_state(leg) for leg in range(6)] == [
        "",
        "failed",
        "",
        "",
        "disabled",
        "",
    ]
    names = view_names(viewer_layout.blueprint(damaged))
    assert "leg 1 (RM) (failed)" in names
    assert "leg 4 (LM) (disabled)" in names
    assert "leg 1 (RM)" in view_names(viewer_layout.blueprint(intact))
    undamaged = viewer_layout.recording_info(config("strategy=coev"), 1.0, "t", damaged=True)
    assert undamaged.failed is None  # a run without a damage has no failed leg
