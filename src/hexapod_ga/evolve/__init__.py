"""Evolution: the operators, the strategies, the run loop and its command line.

==================  ======================================================================
module              what
==================  ======================================================================
``operators``       selection, crossover, mutation, repair on leg chromosomes (pure)
``strategies/``     the ask/tell strategies and their registry (one module each)
``loop``            ask -> evaluate -> tell, logging, checkpoint, resume (``loop.run``)
``run_state``       the run's state between generations and its checkpoint
``memo``            exact reuse: a gait simulated before gets its evaluation again
``watch``           what a run shows a watcher after each generation (the live view's hook)
``compose``         Hydra: the ConfigStore, composing and checking a ``RunConfig``
``command``         ``python -m hexapod_ga``: one run from the command line
``reference_gaits`` the reference tripod and a first population's random gaits, simulated
                    (``python -m hexapod_ga.demo``: a check of the model and the engine)
==================  ======================================================================

May import: ``hexapod_ga.config``, ``hexapod_ga.sim``, ``hexapod_ga.evaluate``,
``hexapod_ga.runfolder``.
"""
