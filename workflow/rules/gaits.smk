# The gaits step: a place kept for it, no rules yet.
#
# To come (its own issue): for every run, replay best.json with traces (hexapod_ga.replay) into
# data/runs/.../best.rrd and foot-contact traces; footfall diagrams under reports/figures/gaits/;
# and a gaits table (duty factor, phases, tripod index) in reports/gaits.tex.
#
# How it fits the rest:
# - reports/figures/ is one directory output of rule `figures`, so Snakemake lets no other rule
#   write inside it. Add the gaits step's traces (or a gaits summary) to `figures_input` in
#   common.smk, and let the figures job draw reports/figures/gaits/ from them.
# - The replay reads only a complete run's best.json, so its rule takes `evolve`'s outputs as
#   input, like `aggregate` does, through a helper in common.smk.
# - The gaits table is its own rule and target, added to `rule all` in the Snakefile.
