"""The figures: fitness over the evaluations, final best, the settings side by side, the footfall
diagrams, the robustness tests' fractions kept.
"""
