"""The recording's bar chart of fitness per generation hides none of its bars: no legend over
them (rerun draws a plot's legend in a corner of the plot, over whatever is there, and the last
generations' bars, usually the highest, sit at the right); its name says which bar is which.
Read from the blueprint the replay sends (hexapod_ga.replay.viewer_layout); no simulation."""

from __future__ import annotations

import rerun.blueprint as rrb

from hexapod_ga.replay import viewer_layout


def views(container):
    """Every view in a blueprint's container, depth first."""
    for part in container.contents:
        if hasattr(part, "contents") and not hasattr(part, "origin"):
            yield from views(part)
        else:
            yield part


def test_the_fitness_bars_have_no_legend_and_their_name_gives_each_bars_colour_and_side():
    layout = viewer_layout.blueprint(viewer_layout.RecordingInfo(title="t", fitness=1.0))
    (bars,) = [view for view in views(layout.root_container) if isinstance(view, rrb.BarChartView)]
    assert bars.properties["PlotLegend"].visible.as_arrow_array().to_pylist() == [False]
    assert [bars.name] == [
        "fitness (m) per effective generation: max (orange, left), mean (blue, right)"
    ]
    colours = {name: colour for _, name, colour, _ in viewer_layout.FITNESS_SERIES}
    assert colours["max"] == (222, 143, 5) and colours["mean"] == (1, 115, 178)
    assert viewer_layout.BAR_SHIFT["fitness_max"] < 0 < viewer_layout.BAR_SHIFT["fitness_mean"]
