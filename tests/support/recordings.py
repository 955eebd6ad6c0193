"""What the recording of an evolution (``evolution.rrd``, the live stream) holds, for tests."""

from __future__ import annotations

from rerun.chunk import RrdReader


def gait_steps(path) -> set[int]:
    """The evaluations at which a best gait was drawn (its body's pose rows)."""
    steps = set()
    for chunk in RrdReader(path).stream().to_chunks():
        if chunk.entity_path == "/transforms/body" and not chunk.is_static:
            steps |= set(chunk.to_record_batch().to_pydict()["evaluations"])
    return steps


def improved_lines(path) -> list[tuple[int, str]]:
    """The lines of ``/evolution/improved``: (evaluations, text), in the order logged."""
    lines = []
    for chunk in RrdReader(path).stream().to_chunks():
        if chunk.entity_path != "/evolution/improved" or chunk.is_static:
            continue
        columns = chunk.to_record_batch().to_pydict()
        for step, text in zip(columns["evaluations"], columns["TextLog:text"], strict=True):
            lines.append((int(step), text[0]))
    return sorted(lines, key=lambda line: line[0])


def lane_changes(path, entity: str) -> dict[int, list[tuple[float, str]]]:
    """The state changes of ``entity`` (a footfall lane) in each gait drawn: evaluations ->
    (``sim_time`` in s, state) for each."""
    changes: dict[int, list[tuple[float, str]]] = {}
    for chunk in RrdReader(path).stream().to_chunks():
        if chunk.entity_path != entity or chunk.is_static:
            continue
        columns = chunk.to_record_batch().to_pydict()
        steps, times = columns["evaluations"], columns["sim_time"]
        for step, time, (state,) in zip(steps, times, columns["StateChange:state"], strict=True):
            changes.setdefault(int(step), []).append((time.total_seconds(), state))
    return changes


def states_drawn(path, entity: str) -> dict[int, set[str]]:
    """The states ``entity`` (a footfall lane) took in each gait drawn: evaluations -> states."""
    return {
        step: {state for _, state in changes}
        for step, changes in lane_changes(path, entity).items()
    }


def lane_labels(path, entity: str) -> dict[str, str]:
    """What the viewer labels each state of a state timeline lane: the last static
    ``StateConfiguration`` logged to ``entity`` (the one shown), value -> label, the raw value
    where it gives no label."""
    rows = []
    for chunk in RrdReader(path).stream().to_chunks():
        if chunk.entity_path == entity and chunk.is_static:
            columns = chunk.to_record_batch().to_pydict()
            if "StateConfiguration:values" in columns:
                labels = columns.get("StateConfiguration:labels") or [None] * len(
                    columns["StateConfiguration:values"]
                )
                rows += zip(
                    columns["rerun.controls.RowId"],
                    columns["StateConfiguration:values"],
                    labels,
                    strict=True,
                )
    _, values, labels = max(rows, key=lambda row: row[0])
    labels = list(labels or [])
    return {value: labels[i] if i < len(labels) else value for i, value in enumerate(values)}
