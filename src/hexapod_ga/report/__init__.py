"""The report: aggregation of run folders, figures and the results table.

Each step is a module with a command line that a Snakemake rule calls
(``workflow/rules/report.smk``); see ``docs/pipeline.md``.

=================  ==========================================================================
module             what
=================  ==========================================================================
``aggregate``      every run folder of an engine, fitness and scale, read once, into
                   ``data/summary/{engine}/{fitness}/{scale}/``
``figures``        ``reports/figures/``: fitness over time per condition, grid, final best, per
                   engine and fitness; two engines or fitnesses side by side
``table``          ``reports/results.tex``: final best per condition and strategy, tests (a block
                   of rows per engine and fitness)
``gaits``          footfall diagrams, ``reports/gaits.tex``
``robustness``     every run's robustness tests read once; the fraction kept per test family:
                   ``reports/figures/{engine}/robustness.*``, ``reports/robustness.tex``
``stats``          confidence bands, Mann-Whitney U, Holm, Vargha-Delaney A12, convergence
``labels``         names, order and colours of engines, fitnesses, strategies and conditions
``output``         figures as PDF and PNG, booktabs tables, written atomically
=================  ==========================================================================
"""
