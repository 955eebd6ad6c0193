"""The evolution of a run whose leg fails mid-run, as its recording and the live view show it:
the best gaits before the damage simulated with the leg working, the best gait so far at the
damage with it failed, and the improvements after the damage over that gait's new fitness with
it failed; each drawn with the fitness the run logged for it, bit for bit."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
import rerun as rr
from support.recordings import gait_steps, improved_lines, lane_labels, states_drawn

from hexapod_ga.evaluate.gait_evaluator import with_leg_failed
from hexapod_ga.evolve import loop
from hexapod_ga.evolve.compose import compose_config, to_run_config
from hexapod_ga.replay.recording import APPLICATION_ID
from hexapod_ga.runfolder import layout
from hexapod_ga.runfolder.lock import RunFolderLock
from hexapod_ga.tracking import evolution_recording
from hexapod_ga.tracking.live_view import LiveView

pytestmark = [pytest.mark.slow, pytest.mark.sim]
AT = 600  # the twelfth generation boundary of decentralized, whose generation is an effective one
RUN = ["strategy=decentralized", "scale=smoke", "sim.window=0.064", "seed=6", "progress=false"]
DAMAGE = ["damage.leg=1", f"damage.at={AT}"]
FAILED = "leg 1 (RM) failed (locked)"
FOOTFALL = "/footfall/leg1_RM"
FAILED_STANCE = "failed: stance"


def failed_leg_stances(path) -> dict[int, set[str]]:
    """The failed leg's stance states in each gait drawn (evaluations -> states): ``failed:
    stance`` where it was simulated failed, ``stance`` where it worked."""
    return {step: states - {"swing"} for step, states in states_drawn(path, FOOTFALL).items()}


class WatchedInMemory(LiveView):
    """The live view with its stream into memory, keeping what it drew: (evaluations, the
    drawing's info, its line) for each gait, and each generation as seen."""

    def __init__(self, cfg) -> None:
        rec = rr.RecordingStream(APPLICATION_ID, make_default=False)
        self.memory = rec.memory_recording()
        super().__init__(cfg, rec)
        self.drawn, self.generations, self.stream = [], [], b""
        draw = self.log.best_gait

        def best_gait(evaluations, rollout, info, text=None):
            self.drawn.append((evaluations, info, text))
            draw(evaluations, rollout, info, text)

        self.log.best_gait = best_gait

    def seen(self, generation) -> None:
        self.generations.append(generation)
        super().seen(generation)

    def close(self) -> None:
        self.rec.flush()
        self.stream = self.memory.drain_as_bytes()
        super().close()


@pytest.fixture(scope="module")
def damaged_run(tmp_path_factory):
    """A small run whose leg 1 fails at evaluation 600, watched live into memory."""
    folder = tmp_path_factory.mktemp("damaged")
    cfg, resolved = to_run_config(compose_config([*RUN, *DAMAGE]))
    view = WatchedInMemory(cfg)
    loop.run(cfg, folder, resolved, watcher=view)
    RunFolderLock.hold(folder).release()  # the run's lock, held by this process till it ends
    view.files = sorted(path.name for path in folder.iterdir())
    return cfg, folder, view


def expected_gaits(folder) -> list[tuple[int, float, bool]]:
    """(shown at, fitness, simulated with the leg failed) of each best gait, from the logs: the
    rises of generations.parquet's best so far (one row per effective generation) to the damage,
    best.json's rescored gait at it, and the rises over that gait's fitness after it."""
    generations = pd.read_parquet(folder / layout.GENERATIONS)
    rescored = json.loads((folder / layout.BEST).read_text())["damage"]["rescored"]["fitness"]
    gaits, best = [], -np.inf
    for evaluations, best_so_far in zip(
        generations["evaluations"], generations["best_so_far"], strict=True
    ):
        if evaluations == AT + 50:  # the first generation after the damage
            gaits.append((AT, rescored, True))
            best = rescored
        if best_so_far > best:
            gaits.append((int(evaluations), float(best_so_far), bool(evaluations > AT)))
            best = best_so_far
    return gaits


def test_the_recordings_gaits_are_drawn_as_simulated_with_their_logged_fitness(damaged_run):
    cfg, folder, _ = damaged_run
    path = evolution_recording.write_evolution(folder)
    evaluations = pd.read_parquet(folder / layout.EVALUATIONS)
    damage = json.loads((folder / layout.BEST).read_text())["damage"]
    gaits = evolution_recording.best_gaits(cfg, evaluations, damage)
    expected = expected_gaits(folder)
    assert [(g.shown_at, g.fitness, g.damaged) for g in gaits] == expected
    # this seed's: improvements before the damage and after it
    assert any(not damaged for *_, damaged in expected) and expected[-1][0] > AT
    assert [g.leg_failed for g in gaits].count(True) == 1
    for gait, fitness, _ in evolution_recording.simulated(cfg, gaits):
        assert fitness == gait.fitness, gait.shown_at  # bit for bit
    assert gait_steps(path) == {shown_at for shown_at, *_ in expected}
    stances = failed_leg_stances(path)
    for shown_at, _, damaged in expected:  # working, the leg touches down; locked, it may not
        allowed = {FAILED_STANCE} if damaged else {"stance"}
        assert stances[shown_at] <= allowed and (damaged or stances[shown_at]), shown_at
    shown = lane_labels(path, FOOTFALL)  # the viewer labels every gait with the last one's
    assert {shown[state] for step in stances.values() for state in step} == {"stance"}
    lines = improved_lines(path)
    assert lines == [
        (shown_at, f"evaluation {AT}: {FAILED}: the best gait so far makes {fitness:.3f} m with it")
        if shown_at == AT and damaged
        else (shown_at, f"evaluation {shown_at:,}: best so far {fitness:.3f} m")
        for shown_at, fitness, damaged in expected
    ]


def test_the_live_view_simulates_with_the_leg_failed_only_after_the_damage(damaged_run):
    _, folder, view = damaged_run
    seen = {g.evaluations: g for g in view.generations}
    assert not seen[AT + 50].improved  # this seed's: the gait drawn there is the damage's alone
    shown = {g.evaluations for g in view.generations if g.improved} | {AT + 50}
    assert [evaluations for evaluations, *_ in view.drawn] == sorted(shown)
    for evaluations, info, text in view.drawn:
        assert info.failed == (1 if evaluations > AT else None), evaluations
        assert info.fitness == seen[evaluations].best_fitness, evaluations  # bit for bit
        if evaluations == AT + 50:
            assert text == (
                f"evaluation {AT + 50}: {FAILED} at evaluation {AT}: "
                f"best so far {info.fitness:.3f} m"
            )
        else:
            assert text is None
    stream = folder.parent / "stream.rrd"
    stream.write_bytes(view.stream)
    assert gait_steps(stream) == shown
    stances = failed_leg_stances(stream)
    for evaluations, *_ in view.drawn:
        damaged = evaluations > AT
        allowed = {FAILED_STANCE} if damaged else {"stance"}
        assert stances[evaluations] <= allowed and (damaged or stances[evaluations]), evaluations
    shown = lane_labels(stream, FOOTFALL)
    assert {shown[state] for step in stances.values() for state in step} == {"stance"}
    assert not [name for name in view.files if name.endswith(".rrd")]  # nothing in the run folder


def test_the_evaluations_simulated_with_the_leg_failed_are_those_the_logs_mark(damaged_run):
    cfg, folder, _ = damaged_run
    evaluations = pd.read_parquet(folder / layout.EVALUATIONS)
    generations = pd.read_parquet(folder / layout.GENERATIONS)
    failed = with_leg_failed(cfg, evaluations["evaluation"].to_numpy())
    assert failed.tolist() == evaluations["damaged"].tolist()
    last = generations["evaluations"].to_numpy() - 1  # a generation's last evaluation
    assert with_leg_failed(cfg, last).tolist() == generations["damaged"].tolist()
    assert with_leg_failed(cfg, AT) is True and with_leg_failed(cfg, AT - 1) is False
    whole, _ = to_run_config(compose_config(RUN))
    assert with_leg_failed(whole, AT) is False and not with_leg_failed(whole, last).any()
