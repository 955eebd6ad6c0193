"""The forms of a leg that fails mid-run (hexapod_ga.config.damage): the sweep's text, the
folder segment, the run's overrides and a summary's meta name the same damage."""

from __future__ import annotations

import pytest

from hexapod_ga.config import damage as damages


def test_the_damage_text_names_the_folder_and_back():
    damage = damages.parse("1@300")
    assert damage.folder == "/damage-1-locked-at-300" and damage.text == "1@300"
    assert damages.of_folder(damage.folder) == damage
    assert damages.of_mapping(damage.meta()) == damage
    assert damages.parse("4@600:limp").folder == "/damage-4-limp-at-600"
    assert damages.parse("1@600:locked") == damages.parse("1@600")  # locked is the default
    assert damages.parse("none") is None and damages.of_folder("") is None


def test_a_run_config_without_damage_adds_nothing_to_its_folder():
    assert damages.damage_folder("none", "locked", 0) == ""
    assert damages.damage_folder("2", "lifted", 900) == "/damage-2-lifted-at-900"
    assert damages.of_mapping({"leg": "none", "at": 0, "mode": "locked"}) is None
    assert damages.text_of(None) == "none"
    assert damages.parse("2@900:lifted").overrides() == [
        "damage.leg=2",
        "damage.at=900",
        "damage.mode=lifted",
    ]


@pytest.mark.parametrize("text", ["1@", "@600", "1@600:wobbly", "one@600", "1-600"])
def test_anything_else_is_not_a_damage(text):
    with pytest.raises(ValueError, match="is not a damage"):
        damages.parse(text)
