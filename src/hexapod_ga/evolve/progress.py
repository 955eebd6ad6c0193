"""A run's progress: a bar on a terminal, plain log lines elsewhere."""

from __future__ import annotations

import logging
import sys
import time

log = logging.getLogger("hexapod_ga")


# The log line's rate: each interval's own rate, weighted this much against the rate before it,
# so that a pause (a suspended job, a busy machine) shows in it and then passes, where an
# average since the start would carry it to the end of the run
SMOOTHING = 0.5


class Progress:
    """A progress bar on a terminal; plain log lines, at most every 10 s, elsewhere."""

    def __init__(self, total: int, done: int, enabled: bool) -> None:
        self.total, self.last_done = total, done
        self.last = time.monotonic()
        self.rate: float | None = None
        self.bar = None
        self.enabled = enabled
        if enabled and sys.stderr.isatty():
            from tqdm import tqdm

            self.bar = tqdm(total=total, initial=done, unit="eval", dynamic_ncols=True)

    def update(self, done: int, n: int, best: float) -> None:
        if not self.enabled:
            return
        if self.bar is not None:
            self.bar.set_postfix(best=f"{best:.3f} m", refresh=False)
            self.bar.update(n)
            return
        t = time.monotonic()
        if t - self.last < 10 and done < self.total:
            return
        recent = (done - self.last_done) / max(t - self.last, 1e-9)
        self.last, self.last_done = t, done
        rate = recent if self.rate is None else SMOOTHING * recent + (1 - SMOOTHING) * self.rate
        self.rate = rate
        left = (self.total - done) / rate if rate > 0 else float("nan")
        log.info(
            "%d/%d evaluations (%.0f%%), best %.3f m, %.2f evaluations/s, %.0f s left",
            done,
            self.total,
            100 * done / self.total,
            best,
            rate,
            left,
        )

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
