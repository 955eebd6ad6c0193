"""A leg that fails in the middle of a run, as the sweep, the run folders and the report write it
(``docs/damage.md``).

==================  ==============================  ===========================================
form                example                          where
==================  ==============================  ===========================================
text                ``1@600``, ``1@600:limp``        the sweep's ``damage`` axis, the analysis
                                                     plan's studies, the report's labels
run overrides       ``damage.leg=1 damage.at=600``   Hydra's keys of one run (``DamageConfig``)
folder segment      ``/damage-1-locked-at-600``      after ``ablate-{ablate}`` in a run folder's
                                                     path, after the scale's (and the leg
                                                     count's) in a summary folder's
summary meta        ``{"leg": "1", "mode": ...}``    a damaged setting's ``meta.json``
==================  ==============================  ===========================================

No damage is ``none`` as text and ``""`` as a folder segment, so that the paths of runs and
summaries without damage are those they had before the key existed. The mode left out of the
text is ``locked``, the default of ``damage.mode`` and ``ablate_mode``.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

NONE = "none"
DEFAULT_MODE = "locked"
MODES = ("locked", "limp", "lifted")  # hexapod_ga.config.settings.AblateMode's values
TEXT = re.compile(r"(?P<leg>\d+)@(?P<at>\d+)(?::(?P<mode>[a-z]+))?")
FOLDER = re.compile(r"/?damage-(?P<leg>\d+)-(?P<mode>[a-z]+)-at-(?P<at>\d+)")
# what the sweep's checks and the workflow's wildcard constraint allow as a folder segment
FOLDER_PATTERN = r"|/damage-\d+-(?:" + "|".join(MODES) + r")-at-\d+"
ALLOWED = "none, or LEG@EVALUATION with an optional :MODE (locked, limp, lifted), such as 1@600"


@dataclass(frozen=True)
class Damage:
    """Leg ``leg`` fails at evaluation ``at`` in ``mode``."""

    leg: int
    at: int
    mode: str = DEFAULT_MODE

    @property
    def text(self) -> str:
        """``"1@600"``, or ``"1@600:limp"`` for a mode other than locked."""
        mode = "" if self.mode == DEFAULT_MODE else f":{self.mode}"
        return f"{self.leg}@{self.at}{mode}"

    @property
    def folder(self) -> str:
        """The path segment, ``"/damage-1-locked-at-600"``."""
        return f"/damage-{self.leg}-{self.mode}-at-{self.at}"

    def overrides(self) -> list[str]:
        """The run's Hydra overrides: ``damage.leg=1 damage.at=600 damage.mode=locked``."""
        return [f"damage.leg={self.leg}", f"damage.at={self.at}", f"damage.mode={self.mode}"]

    def meta(self) -> dict[str, Any]:
        """A damaged setting's ``meta.json`` entry: the leg as a condition is written (a
        string), the evaluation, the mode."""
        return {"leg": str(self.leg), "mode": self.mode, "at": self.at}


def parse(text: Any) -> Damage | None:
    """The damage of a sweep's text (``"1@600"``, ``"1@600:limp"``), None for ``"none"``.

    Raises:
        ValueError: any other text (the caller names the key; :data:`ALLOWED` says what is).
    """
    if str(text) == NONE:
        return None
    match = TEXT.fullmatch(str(text).strip())
    if match is None or (match["mode"] or DEFAULT_MODE) not in MODES:
        raise ValueError(f"{text!r} is not a damage: {ALLOWED}")
    return Damage(int(match["leg"]), int(match["at"]), match["mode"] or DEFAULT_MODE)


def of_folder(segment: str) -> Damage | None:
    """The damage of a folder segment (``"/damage-1-locked-at-600"``), None for ``""``."""
    if not segment:
        return None
    match = FOLDER.fullmatch(segment)
    if match is None:
        raise ValueError(f"{segment!r} is not a damage folder")
    return Damage(int(match["leg"]), int(match["at"]), match["mode"])


def of_mapping(value: Any) -> Damage | None:
    """The damage a run's resolved config or a summary's ``meta.json`` records (``leg``, ``at``
    and ``mode``), None where it records none (no entry, or leg ``none``).

    Raises:
        ValueError: a leg or an evaluation that is not a whole number.
    """
    if not isinstance(value, Mapping) or str(value.get("leg", NONE)) == NONE:
        return None
    leg, at = (str(value[key]) for key in ("leg", "at"))
    if not (leg.isdigit() and at.isdigit()):
        raise ValueError(f"{dict(value)!r} is not a damage: a leg index and an evaluation")
    return Damage(int(leg), int(at), str(value.get("mode", DEFAULT_MODE)))


def text_of(value: Any) -> str:
    """The text of what a config or a meta records: ``"1@600"``, or ``"none"``."""
    damage = of_mapping(value)
    return NONE if damage is None else damage.text


def damage_folder(leg: str, mode: str, at: int) -> str:
    """The folder segment of a run's ``damage`` keys (the resolver of ``RunConfig.out``):
    ``""`` for leg none, ``"/damage-1-locked-at-600"`` for leg 1 locked from evaluation 600."""
    return "" if str(leg) == NONE else Damage(int(leg), int(at), str(mode)).folder
