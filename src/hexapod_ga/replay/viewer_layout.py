"""What a recording says besides its traces, and the viewer's layout (rerun's blueprint)."""

from __future__ import annotations

from dataclasses import dataclass

import rerun.blueprint as rrb

from hexapod_ga.config import robot

ROBOT = "mantis"  # the URDF loader's entity prefix: the URDF's robot name
BODY_FRAME = "body"  # the URDF's root link
SIM_TIME = "sim_time"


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
    # drawn as bar charts (static: shown whatever the timeline).
    fitness = rrb.Tabs(
        rrb.BarChartView(
            name="fitness (m) per effective generation: max, mean", origin="/fitness_bars"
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
