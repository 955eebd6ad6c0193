"""A run's evolution in rerun: its fitness, spread and cost generation by generation, and its best
gait so far walking in 3-D each time it improves. The live view (``viewer=live``) and a finished
run's ``evolution.rrd`` draw through the same :class:`EvolutionLog`.

Timelines: ``evaluations`` (evaluations done, the step of every curve) and ``sim_time`` (the
best gaits one after another: the gait that became best at evaluation k walks from the time the
one before it ended, plus a pause, as its recording's ``sim_time``; each gait's rows are also on
``evaluations`` at k, so scrubbing the evaluations shows the best gait so far where it ended).

A run whose leg fails mid-run (``docs/damage.md``) has its best gaits simulated as the run
simulated them (:class:`RunGaits`): with the leg working before the damage, failed from it on.

==================================  =========================================================
entity                              what
==================================  =========================================================
``/evolution/fitness/{best,mean,    ``Scalars`` (m) on ``evaluations``: the best so far, and
max,min}``                          the generation's mean, best and worst
``/evolution/spread/std``           ``Scalars`` (m): the generation's standard deviation
``/evolution/cost/{cpu_time,        ``Scalars`` (s): the run's simulation CPU and wall
wall_time}``                        seconds so far
``/evolution/improved``             ``TextLog``: each new best, its fitness and evaluation;
                                    the failing of a damaged run's leg
``/mantis``, ``/transforms``, ...   the best gait so far, drawn by
                                    ``hexapod_ga.replay.recording.log_gait``
==================================  =========================================================
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from hexapod_ga.config import robot
from hexapod_ga.config.settings import AblateMode, RunConfig
from hexapod_ga.evaluate.gait_evaluator import GaitEvaluator, evaluation_settings
from hexapod_ga.replay.recording import log_gait
from hexapod_ga.replay.viewer_layout import BODY_FRAME, ROBOT, SIM_TIME, RecordingInfo
from hexapod_ga.sim import Rollout

EVALUATIONS = "evaluations"
PAUSE = 1.0  # s of sim_time between two best gaits
CURVES = (
    ("fitness/best", "best so far", (2, 158, 115)),
    ("fitness/max", "generation's best", (222, 143, 5)),
    ("fitness/mean", "generation's mean", (1, 115, 178)),
    ("fitness/min", "generation's worst", (160, 160, 160)),
    ("spread/std", "standard deviation", (204, 120, 188)),
    ("cost/cpu_time", "simulation CPU s", (120, 120, 120)),
    ("cost/wall_time", "wall s", (40, 40, 40)),
)


@dataclass(frozen=True)
class GenerationPoint:
    """What the curves show of one generation (or effective generation), at its end.

    Attributes:
        evaluations: done so far; fitness values in m (``best``: the run's best so far);
        cpu_time, wall_time: the run's seconds so far (None where not kept).
    """

    evaluations: int
    best: float
    mean: float
    max: float
    min: float
    std: float
    cpu_time: float | None
    wall_time: float | None


def footfall_lanes_name(legs: int) -> str:
    """The footfall view's name. Its lanes are a footfall diagram only on ``sim_time``, where
    the best gaits walk one after another; on ``evaluations`` all of a gait's states fall on
    the evaluation that found it, so each lane holds only each gait's last state."""
    return f"footfall of the best gaits ({legs} legs): on timeline '{SIM_TIME}'"


def evolution_blueprint(title: str, legs: int = robot.SIX_LEGS) -> rrb.Blueprint:
    """The layout: the best gait so far in 3-D on the left; fitness, spread and cost right."""
    view_3d = rrb.Spatial3DView(
        name=f"best gait so far: {title}",
        origin="/",
        contents=["+ /**", f"- /{ROBOT}/collision_geometries/**", "- /evolution/**"],
        eye_controls=rrb.EyeControls3D(
            position=(-5.0, -7.0, 3.5),
            look_target=(0.0, 0.0, 0.4),
            tracking_entity=f"/{ROBOT}/visual_geometries/{BODY_FRAME}/visual_0",
        ),
        line_grid=rrb.LineGrid3D(visible=True, spacing=1.0),
    )
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(
                view_3d,
                rrb.StateTimelineView(name=footfall_lanes_name(legs), origin="/footfall"),
                row_shares=[3, 1],
            ),
            rrb.Vertical(
                rrb.TimeSeriesView(name="fitness (m)", origin="/evolution/fitness"),
                rrb.TimeSeriesView(name="spread of a generation (m)", origin="/evolution/spread"),
                rrb.TimeSeriesView(name="cost so far (s)", origin="/evolution/cost"),
                rrb.TextLogView(name="new bests", origin="/evolution/improved"),
            ),
            column_shares=[3, 2],
        ),
        rrb.TimePanel(timeline=EVALUATIONS, state="collapsed"),
        collapse_panels=True,
    )


class EvolutionLog:
    """Logs a run's evolution into a recording stream (the module's table).

    Args:
        rec: the stream (live: connected to a viewer; a recording: into memory).
        title: the run, e.g. ``"pybullet paper smoke coev ablate-none seed-0"``.
        legs: the robot's leg count.
    """

    def __init__(self, rec: rr.RecordingStream, title: str, legs: int = robot.SIX_LEGS) -> None:
        self.rec, self.title, self.legs = rec, title, legs
        self.gait_start = 0.0  # sim_time where the next best gait starts
        self.model_logged = False  # the robot's model (static) is logged with the first gait
        rec.send_blueprint(evolution_blueprint(title, legs))
        for entity, name, colour in CURVES:
            rec.log(
                f"evolution/{entity}", rr.SeriesLines(colors=[colour], names=[name]), static=True
            )

    def generation(self, point: GenerationPoint) -> None:
        """The curves at one generation's end."""
        self.rec.set_time(EVALUATIONS, sequence=point.evaluations)
        values = {
            "fitness/best": point.best,
            "fitness/max": point.max,
            "fitness/mean": point.mean,
            "fitness/min": point.min,
            "spread/std": point.std,
            "cost/cpu_time": point.cpu_time,
            "cost/wall_time": point.wall_time,
        }
        for entity, value in values.items():
            if value is not None and np.isfinite(value):
                self.rec.log(f"evolution/{entity}", rr.Scalars(float(value)))

    def best_gait(
        self, evaluations: int, rollout: Rollout, info: RecordingInfo, text: str | None = None
    ) -> None:
        """The new best gait, found by ``evaluations``, walking (``rollout`` with traces);
        ``text``: the line of ``/evolution/improved``, by default its fitness."""
        if text is None:
            text = f"evaluation {evaluations:,}: best so far {info.fitness:.3f} m"
        self.rec.set_time(EVALUATIONS, sequence=evaluations)
        self.rec.log("evolution/improved", rr.TextLog(text))
        log_gait(_GaitAt(self, evaluations), rollout, info)
        self.model_logged = True
        duration = float(rollout.traces.time[-1]) if len(rollout.traces.time) else 0.0
        self.gait_start += duration + PAUSE


def leg_failed_text(cfg: RunConfig, evaluations: int, fitness: float) -> str:
    """The line of a damaged run's leg failing, at the damage (the recording): ``evaluation 600:
    leg 1 (RM) failed (locked): the best gait so far makes 0.750 m with it``; or at the first
    generation after it (the live view): ``evaluation 650: leg 1 (RM) failed (locked) at
    evaluation 600: best so far 0.750 m``."""
    leg = robot.mantis(cfg.robot.legs).leg_label(int(cfg.damage.leg))
    failed = f"{leg} failed ({AblateMode(cfg.damage.mode).value})"
    at = int(cfg.damage.at)
    if evaluations == at:
        return f"evaluation {at:,}: {failed}: the best gait so far makes {fitness:.3f} m with it"
    return f"evaluation {evaluations:,}: {failed} at evaluation {at:,}: best so far {fitness:.3f} m"


class RunGaits:
    """Simulates a run's gaits again with its settings, the damaged leg working or failed
    (``evaluation_settings``), in one simulator at a time: a run's gaits come in order, those
    before its damage first.

    Args:
        cfg: the run's configuration.
    """

    def __init__(self, cfg: RunConfig) -> None:
        self.cfg = cfg
        self._evaluator: GaitEvaluator | None = None
        self._damaged = False

    def rollout(self, genome: np.ndarray, damaged: bool) -> tuple[float, Rollout]:
        """Fitness (m) and rollout with traces of one gait ``(N, 3, 3)``, with the leg failed
        or not."""
        if self._evaluator is not None and self._damaged != damaged:
            self.close()
        if self._evaluator is None:
            self._evaluator = GaitEvaluator(evaluation_settings(self.cfg, damaged=damaged))
            self._damaged = damaged
        return self._evaluator.rollout(genome, record=True)

    def close(self) -> None:
        if self._evaluator is not None:
            self._evaluator.close()
            self._evaluator = None

    def __enter__(self) -> RunGaits:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


# What a gait's recording has that the evolution's layout does not show: the joint angles, the
# foot contacts as 0/1 and the body's tilt (the footfalls show the contacts)
NOT_SHOWN = ("joints/", "contacts/", "body/")


class _GaitAt:
    """A recording stream that logs one gait where the evolution shows it: its ``sim_time``
    shifted to where the gait starts, and every row also at ``evaluations`` on that timeline;
    what the layout does not show (:data:`NOT_SHOWN`) and the robot's model after the first
    gait are left out. It passes everything else to the stream (``log_gait`` takes it for one).
    """

    def __init__(self, log: EvolutionLog, evaluations: int) -> None:
        self._log, self._rec = log, log.rec
        self._start, self._evaluations = log.gait_start, evaluations

    def send_columns(self, entity_path, indexes, columns, **kwargs) -> None:
        if entity_path.lstrip("/").startswith(NOT_SHOWN):
            return
        shifted, rows = [], 0
        for index in indexes:
            if index.timeline_name() == SIM_TIME:
                times = index.as_arrow_array().to_numpy(zero_copy_only=False)
                seconds = times.astype("timedelta64[ns]").astype(np.int64) / 1e9 + self._start
                index = rr.TimeColumn(SIM_TIME, duration=seconds)
            rows = len(index.as_arrow_array())
            shifted.append(index)
        shifted.append(rr.TimeColumn(EVALUATIONS, sequence=np.full(rows, self._evaluations)))
        self._rec.send_columns(entity_path, indexes=shifted, columns=columns, **kwargs)

    def log(self, entity_path, *args, **kwargs) -> None:
        if not entity_path.lstrip("/").startswith(NOT_SHOWN):
            self._rec.log(entity_path, *args, **kwargs)

    def log_file_from_path(self, *args, **kwargs) -> None:
        if not self._log.model_logged:
            self._rec.log_file_from_path(*args, **kwargs)

    def set_time(self, timeline: str, *, duration: float | None = None, **kwargs) -> None:
        if timeline == SIM_TIME and duration is not None:
            duration = float(duration) + self._start
        self._rec.set_time(timeline, duration=duration, **kwargs)
        self._rec.set_time(EVALUATIONS, sequence=self._evaluations)

    def reset_time(self) -> None:
        self._rec.reset_time()
        self._rec.set_time(EVALUATIONS, sequence=self._evaluations)

    def __getattr__(self, name: str):
        return getattr(self._rec, name)
