"""``python -m hexapod_ga [key=value ...]``: evolve gaits of the Mantis, one run
(:mod:`hexapod_ga.evolve.command`)."""

from hexapod_ga.evolve.command import main

if __name__ == "__main__":
    main()
