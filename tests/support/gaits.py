"""Made-up gaits and the run folders a replay would leave for them (the gaits report's input)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from hexapod_ga.config import robot
from hexapod_ga.replay import best_gait, body_measures, gait_measures
from hexapod_ga.runfolder import atomic, layout

DT, F = 0.032, 0.5


W = 625  # 20 s: ten CPG cycles


TRIPOD_PHASES = [0.0, 0.5, 0.0, 0.5, 0.0, 0.5]  # legs {0, 2, 4} against {1, 3, 5}


def contacts_of(phases, duty=0.5, frequency=F, steps=W):
    return gait_measures.synthetic_contacts(phases, duty, frequency, DT, steps)


def upright_body(contacts, max_tilt_deg: float = 10.0) -> body_measures.BodyMeasures:
    """The body measures of a gait that ran its whole window upright (for made-up replays)."""
    return body_measures.BodyMeasures(
        airborne_fraction=body_measures.airborne_fraction(contacts),
        max_tilt_deg=max_tilt_deg,
        ended="window",
        fell=False,
        fall_time=float("nan"),
        fall_reason="",
    )


def fake_run_folder(folder, identity, fitness, contacts, dt=DT, frequency=F, falls=None):
    """What replay leaves for the report: gait.parquet and contacts.parquet; with ``falls``
    (column -> value), the body measures the replay adds (made up here); without, the
    gait.parquet of a replay made before replays measured the body."""
    folder.mkdir(parents=True, exist_ok=True)
    disabled = None if identity["ablate"] == "none" else int(identity["ablate"])
    measures = gait_measures.analyse_gait(contacts, dt, frequency, disabled=disabled)
    body = upright_body(contacts)
    frame = best_gait.gait_frame(identity, fitness, measures, body)
    if falls is None:
        frame = frame.drop(columns=list(body.to_row()))
    for column, value in (falls or {}).items():
        frame[column] = value
    atomic.atomic_write_parquet(folder / best_gait.GAIT_PARQUET, frame)
    time = (np.arange(len(contacts)) + 1) * dt
    frame = pd.DataFrame({"step": np.arange(len(contacts)), "time": time})
    for leg, name in enumerate(robot.mantis().leg_names):
        frame[name] = contacts[:, leg]
    atomic.atomic_write_parquet(folder / best_gait.CONTACTS, frame)
    return folder


# -- the table ----------------------------------------------------------------------------
def fall_measures(strategy, ablate, seed):
    """Made-up fall measures of a replay (the columns the replay adds to gait.parquet)."""
    fell = strategy == "coev" and (ablate == "2" or seed == 1)
    return {
        "airborne_fraction": 0.04 * (seed + 1) + (0.1 if strategy == "coev" else 0.0),
        "max_tilt_deg": 20.0 + 10.0 * seed + (40.0 if fell else 0.0),
        "fell": fell,
        "ended": "tilt" if fell else "window",
    }


def fabricate_gaits(root, engine="pybullet", shift=0.0, fitness=None, falls=False):
    """2 strategies x 2 conditions x 2 seeds of synthetic gaits, with a known tripod shift
    (moved by ``shift`` cycles); with ``fitness``, each run's manifest names it; with ``falls``,
    gait.parquet has the fall measures."""
    folders = []
    shifts = {
        ("decentralized", 0): 0.5,
        ("decentralized", 1): 0.4,
        ("coev", 0): 0.3,
        ("coev", 1): 0.2,
    }
    for strategy in ("decentralized", "coev"):
        for ablate in ("none", "2"):
            for seed in (0, 1):
                s = shifts[(strategy, seed)] - shift
                contacts = contacts_of([0.0, s, 0.0, s, 0.0, s])
                identity = {
                    "engine": engine,
                    "scale": "demo",
                    "strategy": strategy,
                    "ablate": ablate,
                    "seed": seed,
                }
                folder = root / "runs" / engine / strategy / f"ablate-{ablate}" / f"seed-{seed}"
                made = fall_measures(strategy, ablate, seed) if falls else None
                folders.append(fake_run_folder(folder, identity, 1.0 + seed, contacts, falls=made))
                if fitness is not None:
                    config = {"config": {"fitness": {"name": fitness}}}
                    atomic.atomic_write_json(folder / layout.MANIFEST, config)
    return folders
