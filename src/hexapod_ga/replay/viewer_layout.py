"""What a recording says besides its traces, and the viewer's layout (rerun's blueprint)."""

from __future__ import annotations

from dataclasses import dataclass

import rerun.blueprint as rrb

from hexapod_ga.config import robot

ROBOT = "mantis"  # the URDF loader's entity prefix: the URDF's robot name
BODY_FRAME = "body"  # the URDF's root link
SIM_TIME = "sim_time"
# The run's fitness curve (generations.parquet): its column, name, colour and the colour's name.
# The max and mean are also drawn as bars, max left of mean in each generation's pair.
FITNESS_SERIES = (
    ("fitness_mean", "mean", (1, 115, 178), "blue"),
    ("fitness_max", "max", (222, 143, 5), "orange"),
    ("best_so_far", "best so far", (2, 158, 115), "green"),
)
BAR_SHIFT = {"fitness_max": -0.2, "fitness_mean": 0.2}  # generations apart from the pair's middle


@dataclass(frozen=True)
class RecordingInfo:
    """What the recording says about the gait besides its traces.

    Attributes:
        title: a line naming the run, e.g. ``"smoke decentralized ablate-none seed-0"``.
        fitness: the gait's fitness (m).
        disabled: the disabled leg, or None.
        tilt_limit_deg: the fall limit drawn beside the body's tilt, or None.
        ending_note: appended to the 3D view's name, e.g. ", fell (tilt) at 1.25 s".
        legs: the robot's leg count (``robot.mantis(legs)``).
    """

    title: str
    fitness: float
    disabled: int | None = None
    tilt_limit_deg: float | None = None
    ending_note: str = ""
    legs: int = robot.SIX_LEGS


def footfall_view_name(legs: int) -> str:
    """The footfall view's name: its stance bars take the colours of the two alternating sets,
    which are the tripods on six legs (docs/gaits.md)."""
    sets = "tripod" if legs == robot.SIX_LEGS else "alternating sets'"
    return f"footfall (stance in {sets} colours)"


def fitness_bars_name() -> str:
    """The bar chart's name: the bars' quantity and, for each bar of a generation's pair, its
    colour: ``fitness (m) per effective generation: max (orange, left), mean (blue, right)``."""
    colour = {column: name for column, _, _, name in FITNESS_SERIES}
    bars = sorted(BAR_SHIFT, key=BAR_SHIFT.get)
    sides = ("left", "right")
    named = [
        f"{column.removeprefix('fitness_')} ({colour[column]}, {side})"
        for column, side in zip(bars, sides, strict=True)
    ]
    return f"fitness (m) per effective generation: {', '.join(named)}"


def blueprint(info: RecordingInfo) -> rrb.Blueprint:
    """The viewer's layout: 3D view and footfalls left, joint plots and fitness right."""
    mantis = robot.mantis(info.legs)
    joints = [
        rrb.TimeSeriesView(
            name=mantis.leg_label(leg) + (" (disabled)" if leg == info.disabled else ""),
            origin=f"/joints/{mantis.leg_names[leg]}",
            plot_legend=rrb.PlotLegend(visible=False),
        )
        for leg in range(mantis.legs)
    ]
    view_3d = rrb.Spatial3DView(
        name=f"Mantis: {info.title}, fitness {info.fitness:.3f} m" + info.ending_note,
        origin="/",
        contents=["+ /**", f"- /{ROBOT}/collision_geometries/**"],
        eye_controls=rrb.EyeControls3D(
            position=(-5.0, -7.0, 3.5),
            look_target=(0.0, 0.0, 0.4),
            tracking_entity=f"/{ROBOT}/visual_geometries/{BODY_FRAME}/visual_0",
        ),
        line_grid=rrb.LineGrid3D(visible=True, spacing=1.0),
    )
    contacts = rrb.Tabs(
        rrb.StateTimelineView(name=footfall_view_name(mantis.legs), origin="/footfall"),
        rrb.TimeSeriesView(name="foot contact (0/1)", origin="/contacts"),
        rrb.TimeSeriesView(name="body tilt (deg) and the fall limit", origin="/body"),
        rrb.TextLogView(name="how the evaluation ended", origin="/ending"),
        active_tab=0,
    )
    # A time series follows the active timeline (sim_time here), so the fitness curve is also
    # drawn as bar charts (static: shown whatever the timeline). The bar chart's legend would
    # cover the last generations' bars, usually the highest, wherever it sat: its name says
    # which bar is which instead.
    fitness = rrb.Tabs(
        rrb.BarChartView(
            name=fitness_bars_name(),
            origin="/fitness_bars",
            plot_legend=rrb.PlotLegend(visible=False),
        ),
        rrb.TimeSeriesView(name="fitness (m) on timeline 'generation'", origin="/fitness"),
        active_tab=0,
    )
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(view_3d, contacts, row_shares=[3, 2]),
            rrb.Vertical(
                rrb.Grid(*joints, grid_columns=2, name="joint angles (rad): commanded, measured"),
                fitness,
                row_shares=[3, 1],
            ),
            column_shares=[3, 2],
        ),
        rrb.TimePanel(timeline=SIM_TIME, state="collapsed"),
        collapse_panels=True,
    )
