"""A run's progress: a bar on a terminal, plain log lines elsewhere."""

from __future__ import annotations

import logging
import sys
import time

log = logging.getLogger("hexapod_ga")


class Progress:
    """A progress bar on a terminal; plain log lines, at most every 10 s, elsewhere."""

    def __init__(self, total: int, done: int, enabled: bool) -> None:
        self.total, self.start_done = total, done
        self.t0 = self.last = time.monotonic()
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
        self.last = t
        rate = (done - self.start_done) / max(t - self.t0, 1e-9)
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
