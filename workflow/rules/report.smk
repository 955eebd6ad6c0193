# From run folders to the report: aggregate (per setting: engine, fitness, scale) -> table ->
# figures. The figures and the table read only the summaries that `aggregate` writes, one per
# configured setting; with two or more they also compare them side by side.


# Small, quick jobs: on a cluster they run where Snakemake runs, not in the queue.
localrules:
    summaries,
    aggregate,
    table,
    recovery_table,
    findings,
    figures,
    gaits_summary,
    gaits_table,


rule summaries:
    """Every summary of the configured settings, no report: what one piece of a sweep in pieces
    keeps (docs/pipeline.md, "A sweep in pieces")."""
    input:
        unpack(TARGETS.summary_targets),


if SWEEP.pieces:
    # A sweep in pieces: each setting's summaries are joined from the pieces' summaries, and
    # nothing is run (docs/pipeline.md, "A sweep in pieces").
    ruleorder: join > aggregate
    ruleorder: join > gaits_summary
    ruleorder: join > robustness_summary

    rule join:
        """The summaries of a setting from every piece's (hexapod_ga.report.pieces): those one
        uninterrupted sweep of all the pieces' runs would have written."""
        input:
            unpack(TARGETS.piece_summaries),
        output:
            **TARGETS.joined,
        log:
            f"{LOGS}/join/{SETTING}.log",
        params:
            pieces=TARGETS.piece_summary_dirs,
            out=TARGETS.folder_of_output,
            robustness=TARGETS.join_option,
        conda:
            "../envs/hexapod_ga.yaml"
        shell:
            "python -m hexapod_ga.report.pieces --out {params.out} {params.robustness}"
            " {params.pieces} > {log} 2>&1"


rule aggregate:
    """Read every run of an engine, fitness, scale and leg count once into
    data/summary/{engine}/{fitness}/{scale}/ (six legs) or .../{scale}/legs-N/."""
    input:
        unpack(TARGETS.runs_of_setting),
    output:
        curves=SUMMARY["curves"],
        finals=SUMMARY["finals"],
        meta=SUMMARY["meta"],
    log:
        f"{LOGS}/aggregate/{SETTING}.log",
    params:
        runs=TARGETS.folders_of_input,
        legs=TARGETS.setting_arguments,
    conda:
        "../envs/hexapod_ga.yaml"
    shell:
        "python -m hexapod_ga.report.summaries.aggregate --engine {wildcards.engine}"
        " --fitness {wildcards.fitness} --scale {wildcards.scale}{params.legs}"
        " --curves {output.curves} --finals {output.finals} --meta {output.meta}"
        " {params.runs} > {log} 2>&1"


rule table:
    """reports/results.tex: final best fitness per condition and strategy, tests, convergence;
    one block of rows per configured setting (engine and fitness)."""
    input:
        unpack(TARGETS.summaries),
    output:
        report(TABLE, caption="../report/table.rst", category="Results"),
    log:
        f"{LOGS}/table.log",
    conda:
        "../envs/hexapod_ga.yaml"
    shell:
        "python -m hexapod_ga.report.tables.table --curves {input.curves} --finals {input.finals}"
        " --meta {input.meta} --out {output} > {log} 2>&1"


rule recovery_table:
    """reports/recovery.tex (a sweep with a damage only): per damaged setting and strategy, the
    fitness before the damage, at it, 300, 600 and 900 evaluations after, the evaluations to
    regain 90 %, beside the undamaged twins and the runs with the leg disabled from the start
    (the sweep's, or those of the summary folder recovery_baseline; docs/damage.md)."""
    input:
        unpack(TARGETS.summaries),
        baseline=TARGETS.recovery_baseline_files,
    output:
        report(RECOVERY_TABLE, caption="../report/recovery.rst", category="Results"),
    params:
        baseline=TARGETS.recovery_baseline_argument,
    log:
        f"{LOGS}/recovery_table.log",
    conda:
        "../envs/hexapod_ga.yaml"
    shell:
        "python -m hexapod_ga.report.tables.recovery_table --curves {input.curves}"
        " --finals {input.finals} --meta {input.meta}{params.baseline} --out {output}"
        " > {log} 2>&1"


rule findings:
    """reports/findings.md: decentralized against each other strategy at a quarter, half and
    all of the common evaluation count (A12, Mann-Whitney U), and the variance across seeds
    (Brown-Forsythe); one section per configured setting."""
    input:
        unpack(TARGETS.summaries),
    output:
        report(FINDINGS, caption="../report/findings.rst", category="Results"),
    log:
        f"{LOGS}/findings.log",
    params:
        anchors=FINDINGS_ANCHORS,
    conda:
        "../envs/hexapod_ga.yaml"
    shell:
        "python -m hexapod_ga.report.findings --curves {input.curves} --finals {input.finals}"
        " --meta {input.meta} {params.anchors} --out {output} > {log} 2>&1"


rule figures:
    """reports/figures/: per setting (reports/figures/{engine}/{fitness}/) fitness over time
    per condition, the grid, final best per seed, and the fraction of its fitness every best
    gait keeps in the robustness tests (robustness.*); with two settings or more, the
    comparison side by side (reports/figures/engines-*, fitnesses-*); and the footfall diagram
    of every run's best gait in reports/figures/gaits/."""
    input:
        unpack(TARGETS.figures_input),
    output:
        report(
            directory(FIGURES),
            patterns=["{name}.png"],
            caption="../report/figures.rst",
            category="Figures",
        ),
    log:
        f"{LOGS}/figures.log",
    params:
        gaits=TARGETS.gaits_summary_args,
        robustness=TARGETS.robustness_figures_command,
        recovery=TARGETS.recovery_figures_command,
    conda:
        "../envs/hexapod_ga.yaml"
    shell:
        "(python -m hexapod_ga.report.figures.fitness_figures --curves {input.curves} --finals {input.finals}"
        " --meta {input.meta} --out {output}"
        " && python -m hexapod_ga.report.tables.gait_summary {params.gaits} --figures {output}/gaits"
        "{params.robustness}{params.recovery})"
        " > {log} 2>&1"
