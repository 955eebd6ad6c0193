"""``python -m hexapod_ga [key=value ...]``: evolve gaits of the Mantis, one run.

Examples::

    python -m hexapod_ga strategy=coev ablate=2          # the demo scale, a few minutes
    python -m hexapod_ga strategy=decentralized seed=3 workers=2 scale=paper
    python -m hexapod_ga --cfg job                       # print the composed config

The configuration lives in ``conf/`` (Hydra); its schema in ``hexapod_ga.config.settings``. A wrong
key or
value gets one line naming the key, the value and what is allowed, and exit code 2; so does a
run folder that another process is running, or whose checkpoint or journal is damaged.
"""

from __future__ import annotations

import logging
import sys

import hydra
from omegaconf import DictConfig

from hexapod_ga.config import robot
from hexapod_ga.config.settings import EFFECTIVE_GENERATION, RunConfig
from hexapod_ga.evolve.compose import (
    CONF_DIR,
    ConfigError,
    check_out_dir,
    compose_config,
    register_configs,
    to_run_config,
)
from hexapod_ga.runfolder import atomic, lock

log = logging.getLogger("hexapod_ga")
USAGE_ERROR = 2
# Hydra flags after which the pre-check must not second-guess Hydra (help, multirun, info, ...)
HYDRA_FLAGS = {
    "-h",
    "--help",
    "--hydra-help",
    "-c",
    "--cfg",
    "-m",
    "--multirun",
    "-i",
    "--info",
    "--shell-completion",
    "-sc",
    "-p",
    "--package",
    "--version",
    "-cp",
    "-cn",
    "--config-path",
    "--config-name",
    "-cd",
    "--config-dir",
    "--resolve",
}


def _fail(error: ConfigError | lock.RunFolderBusy | atomic.DamagedRunFile) -> None:
    print(f"hexapod_ga: error: {error}", file=sys.stderr)
    sys.exit(USAGE_ERROR)


def describe(cfg: RunConfig) -> str:
    """The first line a run prints: what it will run."""
    from hexapod_ga.evolve.loop import evaluations_per_generation

    mantis = robot.mantis(cfg.robot.legs)
    ablate = (
        "none"
        if cfg.ablate == "none"
        else (f"{mantis.leg_label(int(cfg.ablate))}, {cfg.ablate_mode.value}")
    )
    per_generation = evaluations_per_generation(cfg)
    generations = cfg.budget // per_generation
    return (
        f"hexapod_ga: strategy={cfg.strategy.name} ablate={cfg.ablate} ({ablate}) seed={cfg.seed} "
        f"scale={cfg.scale} budget={cfg.budget} evaluations ({generations} generations x "
        f"{per_generation} = {generations * per_generation}, "
        f"{generations * per_generation // EFFECTIVE_GENERATION} effective generations) "
        f"legs={mantis.legs} engine={cfg.sim.engine} fitness={cfg.fitness.name} "
        f"window={cfg.sim.window:g} s "
        f"workers={cfg.workers} out={cfg.out}"
    )


def _checked(cfg: DictConfig) -> tuple[RunConfig, dict]:
    from hexapod_ga.evolve.loop import evaluations_per_generation

    run_cfg, resolved = to_run_config(cfg)
    per_generation = evaluations_per_generation(run_cfg)
    if run_cfg.budget < per_generation:
        raise ConfigError(
            "budget",
            run_cfg.budget,
            f"at least one {run_cfg.strategy.name} generation ({per_generation} evaluations)",
        )
    check_out_dir(run_cfg.out)
    return run_cfg, resolved


register_configs()


@hydra.main(version_base="1.3", config_path=str(CONF_DIR), config_name="config")
def _evolve(cfg: DictConfig) -> None:
    from hexapod_ga.evolve.loop import run

    try:
        run_cfg, resolved = _checked(cfg)
    except ConfigError as error:
        _fail(error)
    log.info(describe(run_cfg))
    try:
        run_dir = run(run_cfg, run_cfg.out, resolved)
    except (lock.RunFolderBusy, atomic.DamagedRunFile) as error:
        _fail(error)
    log.info(
        "hexapod_ga: outputs in %s/ (evaluations.parquet, generations.parquet, best.json, "
        "manifest.json)",
        run_dir,
    )


def main() -> None:
    argv = sys.argv[1:]
    if not HYDRA_FLAGS.intersection(argv):
        try:
            run_cfg, _ = _checked(compose_config(argv))
            # before Hydra writes .hydra/ and evolve.log into a folder another process may own
            lock.RunFolderLock.hold(run_cfg.out)
        except (ConfigError, lock.RunFolderBusy) as error:
            _fail(error)
    _evolve()
