"""``python -m hexapod_ga.demo``: the reference tripod and 20 random gaits, a check that the model,
the controller and the simulator are sound (:mod:`hexapod_ga.evolve.reference_gaits`)."""

from hexapod_ga.evolve.reference_gaits import main

if __name__ == "__main__":
    main()
