# From run folders to the report: aggregate -> table -> figures.
# The figures and the table read only the summary that `aggregate` writes.


# Small, quick jobs: on a cluster they run where Snakemake runs, not in the queue.
localrules:
    aggregate,
    table,
    figures,
    gaits_summary,
    gaits_table,


rule aggregate:
    """Read every run of a scale once into data/summary/{scale}/."""
    input:
        unpack(runs_of_scale),
    output:
        curves=SUMMARY["curves"],
        finals=SUMMARY["finals"],
        meta=SUMMARY["meta"],
    log:
        f"{LOGS}/aggregate/{{scale}}.log",
    params:
        runs=run_dirs_of_input,
    conda:
        "../envs/hexapod_ga.yaml"
    shell:
        "python -m hexapod_ga.report.aggregate --scale {wildcards.scale}"
        " --curves {output.curves} --finals {output.finals} --meta {output.meta}"
        " {params.runs} > {log} 2>&1"


rule table:
    """reports/results.tex: final best fitness per condition and strategy, tests, convergence."""
    input:
        unpack(summary),
    output:
        report(TABLE, caption="../report/table.rst", category="Results"),
    log:
        f"{LOGS}/table.log",
    conda:
        "../envs/hexapod_ga.yaml"
    shell:
        "python -m hexapod_ga.report.table --curves {input.curves} --finals {input.finals}"
        " --meta {input.meta} --out {output} > {log} 2>&1"


rule figures:
    """reports/figures/: fitness over time per condition, the grid, final best per seed, and
    the footfall diagram of every run's best gait in reports/figures/gaits/."""
    input:
        unpack(figures_input),
    output:
        report(
            directory(FIGURES),
            patterns=["{name}.png"],
            caption="../report/figures.rst",
            category="Figures",
        ),
    log:
        f"{LOGS}/figures.log",
    conda:
        "../envs/hexapod_ga.yaml"
    shell:
        "(python -m hexapod_ga.report.figures --curves {input.curves} --finals {input.finals}"
        " --meta {input.meta} --out {output}"
        " && python -m hexapod_ga.report.gaits"
        " --summary-in {input.gaits_runs} {input.gaits_contacts} --figures {output}/gaits)"
        " > {log} 2>&1"
