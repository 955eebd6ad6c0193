# The robustness step: test every run's best gait after its evolution (a 1 ms physics step, the
# other engine, each leg failed, other ground friction), then summarise an engine and scale.
# run folder (best.json) -> robustness -> robustness.parquet -> robustness_summary
#   -> data/summary/{engine}/{fitness}/{scale}/robustness.parquet, robustness.json
#   -> robustness_table (every configured setting), figures
#      (reports/figures/{engine}/{fitness}/robustness.*)


localrules:
    robustness_summary,
    robustness_table,


rule robustness:
    """Re-simulate a run's best gait under each changed condition (hexapod_ga.replay.robustness_tests).

    Runs again when best.json changes (input) or the code that decides the result does
    (params.code, a hash of those sources); the settings come from the run's manifest, which
    the run writes before best.json.
    """
    input:
        best=f"{RUN_DIR}/{RUN_FILES['best']}",
    output:
        robustness=f"{RUN_DIR}/{ROBUSTNESS_FILE}",
    log:
        f"{LOGS}/robustness/{RUN_WILDCARDS}.log",
    benchmark:
        f"{BENCHMARKS}/robustness/{RUN_WILDCARDS}.tsv"
    params:
        run=TARGETS.folder_of_output,
        code=ROBUSTNESS_CODE,
    resources:
        runtime=10,
        mem_mb=1024,
    conda:
        "../envs/hexapod_ga.yaml"
    shell:
        "python -m hexapod_ga.robustness {params.run} > {log} 2>&1"


rule robustness_summary:
    """Every run's robustness tests of a setting (engine, fitness) and scale, read once."""
    input:
        unpack(TARGETS.robustness_of_setting),
    output:
        robustness_runs=ROBUSTNESS_SUMMARY["robustness_runs"],
        robustness_meta=ROBUSTNESS_SUMMARY["robustness_meta"],
    log:
        f"{LOGS}/robustness_summary/{SETTING}.log",
    params:
        runs=TARGETS.folders_of_input,
        legs=TARGETS.setting_arguments,
    conda:
        "../envs/hexapod_ga.yaml"
    shell:
        "python -m hexapod_ga.report.tables.robustness_summary --engine {wildcards.engine}"
        " --fitness {wildcards.fitness} --scale {wildcards.scale}{params.legs}"
        " --summary-out {output.robustness_runs} {output.robustness_meta}"
        " {params.runs} > {log} 2>&1"


rule robustness_table:
    """reports/robustness.tex: the median fraction kept per strategy and test family,
    decentralized vs coev (Mann-Whitney U, Holm-corrected; A12); a block per setting."""
    input:
        unpack(TARGETS.robustness_summaries),
    output:
        report(ROBUSTNESS_TABLE, caption="../report/robustness.rst", category="Robustness"),
    log:
        f"{LOGS}/robustness_table.log",
    params:
        summaries=TARGETS.robustness_summary_args,
    conda:
        "../envs/hexapod_ga.yaml"
    shell:
        "python -m hexapod_ga.report.tables.robustness_summary {params.summaries} --table {output} > {log} 2>&1"
