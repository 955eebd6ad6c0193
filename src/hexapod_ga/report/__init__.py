"""The report: aggregation of run folders (or of a sweep's pieces), statistics, figures, tables.

Each step is a module with a command line that a Snakemake rule calls
(``workflow/rules/report.smk``); see ``docs/pipeline.md``.

========================  ===================================================================
module                    what
========================  ===================================================================
``aggregate``             every run folder of an engine, fitness, scale and leg count, read once,
                          into ``data/summary/{engine}/{fitness}/{scale}/`` (``.../legs-N/``)
``run_order``             the canonical order of runs, in which every summary lists them
``shared_config``         the config a sweep's runs share, and where two configs differ
``pieces``                the summaries of a sweep's pieces, joined into those of one sweep
``summary_layout``        the file names of a setting's summary folder
``command_line``          the table, findings and figures steps' shared command line
``figures``               ``reports/figures/``: fitness over time per condition, grid, final best,
                          per engine and fitness; two engines or fitnesses side by side
``table``                 ``reports/results.tex``: final best per condition and strategy, tests
``findings``              ``reports/findings.md``: the paper's claims put to the summaries
``checkpoints``           the evaluation counts compared, and whether the lead grows over them
``generation_counts``     each strategy's generations after a number of evaluations
``statistics``            the analysis plan, the exact and trend tests, their power (a folder)
``gait_runs``             every run's gait measures and contacts, read once (the gaits summary)
``gait_summary``          ``reports/gaits.tex`` and ``gaits.parquet``
``footfalls``             the footfall diagrams
``robustness_summary``    every run's robustness tests read once; ``reports/robustness.tex``
``robustness_figure``     the fraction kept per test family, ``reports/figures/{engine}/{fitness}/``
``leg_counts``            the strategies as legs are added: best fitness against the number of
                          legs, and whether decentralized's lead grows with them
``stats``                 Mann-Whitney U, Brown-Forsythe, Holm, A12, bands, convergence; each test
                          done only where its seeds can support it
``labels``                names, order and colours of engines, fitnesses, strategies, conditions
``output``                figures as PDF and PNG, booktabs tables, written atomically
========================  ===================================================================
"""
