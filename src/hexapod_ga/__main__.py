"""``python -m hexapod_ga [key=value ...]``: evolve gaits of the Mantis, one run; ``python -m
hexapod_ga runs``: the catalog of runs (the command family, :mod:`hexapod_ga.cli`)."""

from hexapod_ga.cli import main

if __name__ == "__main__":
    main()
