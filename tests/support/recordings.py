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


def static_rows(path, entity: str, column: str) -> list:
    """The values of a static component of ``entity``, every time it was logged, in order (the
    viewer shows the last)."""
    rows = []
    for chunk in RrdReader(path).stream().to_chunks():
        if chunk.entity_path == entity and chunk.is_static:
            columns = chunk.to_record_batch().to_pydict()
            if column in columns:
                rows += zip(columns["rerun.controls.RowId"], columns[column], strict=True)
    return [value for _, value in sorted(rows, key=lambda row: row[0])]
