"""The plain progress lines of a run (no terminal): the rate follows the run's recent speed, so
that a pause shows and then passes instead of lowering the rate to the end of the run."""

from __future__ import annotations

import logging
import re

import pytest

from hexapod_ga.evolve import progress

LINE = re.compile(r"(\d+)/(\d+) evaluations .* ([\d.]+) evaluations/s, (\S+) s left")


def rates(caplog) -> list[tuple[int, float, float]]:
    found = [LINE.search(r.getMessage()) for r in caplog.records]
    return [(int(m[1]), float(m[3]), float(m[4])) for m in found if m]


def test_the_rate_recovers_after_a_pause_and_the_time_left_follows_it(monkeypatch, caplog):
    clock = [0.0]
    monkeypatch.setattr(progress.time, "monotonic", lambda: clock[0])
    caplog.set_level(logging.INFO, logger="hexapod_ga")
    bar = progress.Progress(total=10_000, done=1_000, enabled=True)  # resumed at 1,000
    done = 1_000
    for step in range(12):
        # 10 evaluations per second, but a 600 s pause (a suspended job) after the fourth line
        clock[0] += 10 + (600 if step == 4 else 0)
        done += 100
        bar.update(done, 100, best=1.0)
    lines = rates(caplog)
    assert len(lines) == 12
    assert [rate for _, rate, _ in lines[:4]] == pytest.approx([10.0] * 4)
    assert lines[4][1] < 6.0  # the pause shows in the line after it (the rate halved)
    assert lines[-1][1] == pytest.approx(10.0, rel=0.01)  # and has passed within 7 lines
    done_last, rate_last, left_last = lines[-1]
    assert left_last == pytest.approx((10_000 - done_last) / rate_last, rel=1e-3)


def test_no_line_more_often_than_every_10_s_but_always_the_last(monkeypatch, caplog):
    clock = [0.0]
    monkeypatch.setattr(progress.time, "monotonic", lambda: clock[0])
    caplog.set_level(logging.INFO, logger="hexapod_ga")
    bar = progress.Progress(total=500, done=0, enabled=True)
    for done in range(50, 501, 50):
        clock[0] += 3
        bar.update(done, 50, best=1.0)
    assert [d for d, _, _ in rates(caplog)] == [200, 400, 500]
