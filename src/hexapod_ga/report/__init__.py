"""The report: the runs' summaries, their statistics, and the tables, figures and findings drawn
from them. Each step is a module with a command line that a Snakemake rule calls
(``workflow/rules/report.smk``); see ``docs/pipeline.md``.

The rooms, each importing only the rooms below it (the import contract ``report-rooms`` in
``pyproject.toml``):

===============  ===========================================================================
room             what it holds
===============  ===========================================================================
``pieces``       the summaries of a sweep's pieces, joined into those of one sweep
``tables``       ``table`` (``reports/results.tex``), ``gait_summary`` (``reports/gaits.tex``
                 and ``gaits.parquet``), ``robustness_summary`` (``reports/robustness.tex``),
                 ``recovery_table`` (``reports/recovery.tex``): each command writes its table
                 (the first three also the figures that go with it)
``figures``      ``fitness_figures`` (fitness over time per condition, grid, final best, the
                 settings side by side, every figure of a setting), ``lead`` (decentralized
                 against each other strategy over the evaluations), ``legs`` (final best by leg
                 count), ``footfalls``, ``robustness_figure``, ``recovery_figure`` (a damaged
                 setting's best so far), ``provenance`` (the footer)
``findings``     ``reports/findings.md``: the paper's claims put to the summaries, as the plan
                 says
``statistics``   the analysis plan (``plan``), the tests and effect sizes (``stats``), the exact
                 U distribution, the trend test and the power; the evaluation counts compared
                 (``checkpoints``, ``generation_counts``), the strategies by leg count
                 (``leg_counts``) and the recovery claim's tests (``recovery_tests``)
``summaries``    every run folder read once: ``aggregate`` (curves, finals, meta),
                 ``gait_runs``, ``robustness_runs``, ``recovery`` (how a run whose leg fails
                 recovers), ``damaged_settings`` (each with its twin and baselines); the runs'
                 order (``run_order``), the config they share
                 (``shared_config``), the summary folder's files (``summary_layout``,
                 ``summary_contents``)
``labels``,      names, order and colours of engines, fitnesses, strategies and conditions;
``output``,      figures as PDF and PNG and booktabs tables, written atomically; the command
``command_line`` line the table, findings and figures steps share
===============  ===========================================================================
"""
