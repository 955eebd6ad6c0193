"""The report's statistics: the analysis plan, the tests and their power.

Everything here is a pure function of arrays or a frozen dataclass: no file is read or written,
nothing is drawn. The tables and the findings (the rest of ``hexapod_ga.report``) read the plan's
families and verdict words from here and call the tests; ``docs/statistics.md`` states the plan.

=====================  ======================================================================
module                 what
=====================  ======================================================================
``plan``               the analysis plan as data: for each of the paper's claims the measure,
                       the test, the family Holm corrects over, the words a verdict may use;
                       for each study its planned seeds, conditions, checkpoints and the runs
                       it shares with another study
``u_distribution``     the exact null distribution of the Mann-Whitney U given the pooled
                       values (ties as midranks), and the two-sided p-value it gives
``trend``              whether a lead grows with a level (the budget, the legs): the slope of
                       the log ratio of mean fitness over every level, with a permutation test
                       that moves whole runs
``power``              the smallest effect the planned seeds can detect in a family: the
                       smallest A12 that can reach p_Holm < 0.05, and by simulation from the
                       committed studies' spreads; the vectorised Brown-Forsythe test
=====================  ======================================================================

Imports: numpy, scipy and the standard library; no other module of ``hexapod_ga`` (the rooms of
the report above may import this one, not the other way round).
"""
