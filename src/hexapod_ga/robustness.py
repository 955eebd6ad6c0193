"""``python -m hexapod_ga.robustness RUN_DIR``: test a run's best gait after evolution
(:mod:`hexapod_ga.replay.robustness_tests`)."""

import sys

from hexapod_ga.replay.robustness_command import main

if __name__ == "__main__":
    sys.exit(main())
