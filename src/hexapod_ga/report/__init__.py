"""The report: aggregation of run folders, figures and the results table.

Each step is a module with a command line that a Snakemake rule calls
(``workflow/rules/report.smk``); see ``docs/pipeline.md``.

=================  ==========================================================================
module             what
=================  ==========================================================================
``aggregate``      every run folder of a scale, read once, into ``data/summary/{scale}/``
``figures``        ``reports/figures/``: fitness over time per condition, grid, final best
``table``          ``reports/results.tex``: final best per condition and strategy, tests
``stats``          confidence bands, Mann-Whitney U, Holm, Vargha-Delaney A12, convergence
``labels``         names, order and colours of strategies and conditions
``testing``        synthetic run folders and a stand-in engine for tests
=================  ==========================================================================
"""
