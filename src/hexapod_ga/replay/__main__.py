"""``python -m hexapod_ga.replay RUN_DIR [--open] [--no-check]``: replay a run's best gait
(:mod:`hexapod_ga.replay.best_gait`)."""

import sys

from hexapod_ga.replay.best_gait import main

if __name__ == "__main__":
    sys.exit(main())
