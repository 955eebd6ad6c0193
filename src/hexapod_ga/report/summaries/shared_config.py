"""The config a sweep's runs share, as ``meta.json`` records it (``settings``,
``strategy_settings``), and where two configs differ: what aggregation and the join of a sweep's
pieces compare."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from hexapod_ga.report.summaries.run_order import sorted_runs

# The config keys that name a run within its sweep (the strategy's settings are shared by that
# strategy's runs only), and those that do not decide its numbers (workers: a run is
# bit-identical whatever their number; viewer: watched live or not).
RUN_IDENTITY_KEYS = ("strategy", "ablate", "seed", "out")
NOT_RESULT_KEYS = ("workers", "progress", "reuse", "viewer")


class ConfigMismatch(ValueError):
    """Two runs' configs differ; the message names the first key and the runs."""


def result_config(run: Any) -> dict[str, Any]:
    """The run's resolved config without the keys that name the run or do not decide its
    numbers (:data:`RUN_IDENTITY_KEYS`, :data:`NOT_RESULT_KEYS`)."""
    dropped = (*RUN_IDENTITY_KEYS, *NOT_RESULT_KEYS)
    return {key: value for key, value in run.config.items() if key not in dropped}


def shared_config(runs: Sequence[Any]) -> dict[str, Any]:
    """The config every run shares (:func:`result_config`); AggregationError naming the first
    key on which two runs differ."""
    first = result_config(runs[0])
    for run in runs[1:]:
        key = first_difference(first, result_config(run))
        if key is not None:
            raise ConfigMismatch(f"the runs disagree on {key}: {runs[0].path} and {run.path}")
    return first


def strategy_configs(runs: Sequence[Any]) -> dict[str, Any]:
    """Each strategy's settings (its config group), shared by its runs; AggregationError naming
    the first key on which two runs of a strategy differ."""
    by_strategy: dict[str, tuple[Any, dict[str, Any]]] = {}
    for run in sorted_runs(runs):
        settings = run.config.get("strategy", {})
        name = run.key[2]
        if name in by_strategy:
            first, shared = by_strategy[name]
            key = first_difference(shared, settings)
            if key is not None:
                raise ConfigMismatch(
                    f"the {name} runs disagree on strategy.{key}: {first.path} and {run.path}"
                )
        else:
            by_strategy[name] = (run, settings)
    return {name: settings for name, (_, settings) in by_strategy.items()}


def first_difference(a: Any, b: Any, prefix: str = "") -> str | None:
    """The dotted path of the first key at which two configs (nested dicts) differ, or None."""
    if isinstance(a, dict) and isinstance(b, dict):
        for key in [*a, *(k for k in b if k not in a)]:
            if key not in a or key not in b:
                return f"{prefix}{key}"
            found = first_difference(a[key], b[key], f"{prefix}{key}.")
            if found is not None:
                return found
        return None
    return None if a == b else prefix.rstrip(".") or "(the whole config)"
