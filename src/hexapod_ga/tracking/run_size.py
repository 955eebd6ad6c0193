"""How many evaluations a run makes, from its manifest's config: whole generations of its
budget, a generation's size by the run loop's own rule (the catalog's ``k of n``)."""

from __future__ import annotations

import functools
import json
from typing import Any

from hexapod_ga.runfolder.occupancy import result_config


def run_total(config: dict[str, Any], per_generation: int) -> int | None:
    """The evaluations a run of ``config`` makes: whole generations of its budget."""
    if config.get("budget") is None:
        return None
    return int(config["budget"]) // per_generation * per_generation


def generation_size(config: dict[str, Any]) -> int | None:
    """Evaluations per generation of the run's strategy (the run loop's own rule); None for a
    config that does not name a strategy the package has."""
    shaping = {
        key: config.get(key) for key in ("strategy", "ga", "ablate", "robot", "scale", "budget")
    }
    try:
        return _generation_size(json.dumps(shaping, sort_keys=True))
    except Exception:  # a config this code cannot rebuild: the total is not known
        return None


@functools.cache
def _generation_size(shaping: str) -> int:
    # imported here: the run loop brings the strategies and the evaluator (0.5 s), which a
    # catalog of finished runs does not need
    from hexapod_ga.evolve.compose import run_config_from_dict
    from hexapod_ga.evolve.loop import evaluations_per_generation

    config = {key: value for key, value in json.loads(shaping).items() if value is not None}
    return evaluations_per_generation(run_config_from_dict(result_config(config)))
