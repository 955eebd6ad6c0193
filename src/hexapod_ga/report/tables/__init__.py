"""The LaTeX tables: the results, the gaits and the robustness tests (their commands write the
tables and the figures that go with them).
"""
