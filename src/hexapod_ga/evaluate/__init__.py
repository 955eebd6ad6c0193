"""Evaluating one gait: genome -> motor plan (controller) -> simulator -> fitness.

==================  ======================================================================
module              what
==================  ======================================================================
``controller``      the CPG: a genome's motor plan, clipped and rate-limited; disabled legs
``fitness``         fitness terms, pure functions of a GPS trace
``gait_evaluator``  one simulator, one gait at a time: ``GaitEvaluator``, its settings
``pool``            worker processes, each with its own ``GaitEvaluator``: batches in order
==================  ======================================================================

May import: ``hexapod_ga.config``, ``hexapod_ga.sim``.
"""
