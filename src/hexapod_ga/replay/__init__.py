"""After evolution: a run's best gait simulated again, recorded, measured and tested.

======================  ==================================================================
module                  what
======================  ==================================================================
``best_gait``           re-simulate the best gait with traces, check it, write its files
                        (``python -m hexapod_ga.replay``, this folder's ``__main__``)
``recording``           the rerun recording of one gait (``best.rrd``)
``gait_measures``       duty factor, stride frequency, phases, tripod index, tilt (pure)
``robustness_tests``    the best gait under changed conditions (``python -m
                        hexapod_ga.robustness``)
======================  ==================================================================

May import: every stage below the report (``config``, ``sim``, ``evaluate``, ``runfolder``,
``evolve``: a run's config is rebuilt with its strategy's config type).
"""
