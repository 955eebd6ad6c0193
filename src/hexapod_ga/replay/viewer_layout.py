"""What a recording says besides its traces, and the viewer's layout (rerun's blueprint)."""

from __future__ import annotations

from dataclasses import dataclass

import rerun.blueprint as rrb

from hexapod_ga.config import robot
from hexapod_ga.config.settings import RunConfig, parse_ablate
from hexapod_ga.runfolder import layout

ROBOT = "mantis"  # the URDF loader's entity prefix: the URDF's robot name
BODY_FRAME = "body"  # the URDF's root link
SIM_TIME = "sim_time"
DISABLED, FAILED = "disabled", "failed"  # what the legends say of a leg that is out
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
        disabled: the disabled leg (``ablate``), or None.
        failed: the leg that failed mid-run (``damage``), if the gait was simulated with it
            failed; or None.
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
    failed: int | None = None

    def leg_state(self, leg: int) -> str:
        """``"disabled"``, ``"failed"`` or ``""``: what the legends say of a leg that is out."""
        if leg == self.disabled:
            return DISABLED
        return FAILED if leg == self.failed else ""


def run_title(cfg: RunConfig) -> str:
    """``pybullet walking window coev ablate-none damage-1@600 seed-0``: the run's identity, as a
    recording's and the live view's title name it."""
    identity = layout.run_identity(cfg)
    legs = f" legs-{identity['legs']}" if "legs" in identity else ""
    damage = f" damage-{identity['damage']}" if "damage" in identity else ""
    return (
        f"{identity['engine']} {identity[layout.FITNESS_NAME]} {identity['scale']}{legs} "
        f"{identity['strategy']} ablate-{identity['ablate']}{damage} seed-{identity['seed']}"
    )


def recording_info(
    cfg: RunConfig, fitness: float, title: str, damaged: bool = False, ending_note: str = ""
) -> RecordingInfo:
    """What the drawing of one of a run's gaits says besides its traces; ``damaged``: the gait
    was simulated with the run's damaged leg failed (``cfg.damage``)."""
    failed = str(cfg.damage.leg)
    return RecordingInfo(
        title=title,
        fitness=fitness,
        disabled=parse_ablate(cfg.ablate),
        tilt_limit_deg=cfg.fitness.fall.tilt_limit_deg,
        ending_note=ending_note,
        legs=cfg.robot.legs,
        failed=int(failed) if damaged and failed != "none" else None,
    )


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
    out = {leg: info.leg_state(leg) for leg in range(mantis.legs)}
    joints = [
        rrb.TimeSeriesView(
            name=mantis.leg_label(leg) + (f" ({out[leg]})" if out[leg] else ""),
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
