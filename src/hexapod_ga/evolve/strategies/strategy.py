"""The ask/tell interface shared by all evolution strategies, and the batch of gaits they ask for.

A strategy never runs a simulation. The run loop asks it for a :class:`Batch` of whole gaits,
has them evaluated, and tells it their fitness in the same order::

    strategy = make_strategy(config, ga, ablate, rng)
    while evaluations < budget:
        batch = strategy.ask()
        fitness = evaluate(batch.genomes)   # (len(batch),) >= 0
        strategy.tell(fitness)
        evaluations += len(batch)

``ask()`` is idempotent: until ``tell()`` is called it returns the same pending batch (the same
object) and draws no further random numbers, so a run loop may ask again after a crash or a
restore without changing the run.
"""

from __future__ import annotations

import abc
import copy
import dataclasses
import enum
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from hexapod_ga.config import robot
from hexapod_ga.config.settings import GAConfig, StrategyConfig
from hexapod_ga.runfolder.checkpoint import NOTHING, Allowed


def standing_chromosome(leg: int, legs: int = robot.SIX_LEGS) -> np.ndarray:
    """The chromosome ``(3, 3)`` a disabled leg keeps in every genome: the leg's part of the
    standing genome of the Mantis with ``legs`` legs.

    Args:
        leg: the leg index 0 to ``legs`` - 1.
        legs: the robot's leg count.
    """
    return robot.mantis(legs).standing_genome()[leg]


@dataclass(frozen=True, eq=False)
class Batch:
    """Whole gaits to simulate, in this order.

    The arrays are copies, made read-only, so the caller cannot change a strategy's pending batch.

    Attributes:
        genomes: ``(n, N, 3, 3)`` float genomes (rad) of the robot's N legs, see
            ``hexapod_ga.config.robot``.
        scored_leg: ``(n,)`` int8: the leg whose individual the gait scores (coevolution), or -1
            when the fitness goes to every leg or to the whole gait.
        generation: the strategy's own generation (0-based) these gaits belong to.
    """

    genomes: np.ndarray
    scored_leg: np.ndarray
    generation: int

    def __post_init__(self) -> None:
        genomes = np.array(self.genomes, dtype=float, copy=True)
        if (
            genomes.ndim != 4
            or genomes.shape[1] not in robot.LEG_COUNTS
            or genomes.shape[2:] != robot.CHROMOSOME_SHAPE
        ):
            raise ValueError(
                f"genomes must have shape (n, N, 3, 3), N one of "
                f"{', '.join(map(str, robot.LEG_COUNTS))}; got {genomes.shape}"
            )
        scored_leg = np.array(self.scored_leg, dtype=np.int8, copy=True)
        if scored_leg.shape != (genomes.shape[0],):
            raise ValueError(
                f"scored_leg must have shape ({genomes.shape[0]},); got {scored_leg.shape}"
            )
        genomes.setflags(write=False)
        scored_leg.setflags(write=False)
        object.__setattr__(self, "genomes", genomes)
        object.__setattr__(self, "scored_leg", scored_leg)
        object.__setattr__(self, "generation", int(self.generation))

    def __len__(self) -> int:
        return self.genomes.shape[0]


def _plain(value: Any) -> Any:
    """A config value as a plain picklable Python value (enums by their value)."""
    return value.value if isinstance(value, enum.Enum) else value


class Strategy(abc.ABC):
    """An evolution strategy behind the ask/tell interface.

    A subclass is declared once, by its class keywords, which register it in
    :data:`STRATEGIES` under its config's ``name``::

        class CooperativeCoevolution(Strategy, config=CoevConfig, order=1, colour="#de8f05",
                                     state=("populations", "collaborators", "_leg_cursor")):

    It builds its populations in :meth:`_start` (every strategy takes the same five arguments,
    kept by the one constructor here), implements :meth:`_propose` and :meth:`_update`, and says
    how many gaits a generation simulates in :meth:`generation_size` if that is not
    ``ga.population_size``. Everything that changes during a run must live in the attributes
    named by ``state`` (numpy arrays, ints, None), in ``generation`` or in the generator, so that
    :meth:`state` and :meth:`restore` capture it.

    Attributes:
        name: the registry key, equal to the ``name`` of the strategy's config.
        report_order: the strategy's place in the report's legends and columns (lowest first).
        colour: its colour in every figure.
        config_type: the config dataclass the strategy accepts.
        state_attributes: names of the instance attributes saved by :meth:`state`.
        config: the strategy's settings.
        ga: the GA settings.
        mantis: the robot whose gaits evolve (``robot.mantis(legs)``).
        ablate: the disabled leg, or None.
        active_legs: the legs that evolve, in order 0 to N-1.
        rng: the generator; the strategy owns it and its state is part of :meth:`state`.
        generation: the number of completed generations.
    """

    name: ClassVar[str]
    config_type: ClassVar[type] = StrategyConfig
    state_attributes: ClassVar[tuple[str, ...]] = ()
    # what its state may hold beyond numbers, strings, arrays and containers, by name: the
    # checkpoint's allow-list (hexapod_ga.runfolder.checkpoint)
    checkpoint_types: ClassVar[Allowed] = NOTHING
    # where the report shows it among the strategies (legends, columns), and its colour there
    report_order: ClassVar[int] = 100
    colour: ClassVar[str] = "grey"

    def __init_subclass__(
        cls,
        config: type | None = None,
        order: int = 100,
        colour: str = "grey",
        state: tuple[str, ...] = (),
        checkpoint_types: Allowed = NOTHING,
        **kwargs: Any,
    ) -> None:
        """Declares and registers a strategy (``config`` None: an abstract helper class)."""
        super().__init_subclass__(**kwargs)
        if config is None:
            return
        cls.name = config().name
        cls.config_type = config
        cls.report_order, cls.colour = order, colour
        cls.state_attributes = tuple(state)
        cls.checkpoint_types = checkpoint_types
        register_strategy(cls)

    def __init__(
        self,
        config: StrategyConfig,
        ga: GAConfig,
        ablate: int | None,
        rng: np.random.Generator,
        legs: int = robot.SIX_LEGS,
    ) -> None:
        if not isinstance(config, self.config_type):
            raise TypeError(
                f"{type(self).__name__} needs a {self.config_type.__name__}; "
                f"got {type(config).__name__}"
            )
        if not isinstance(rng, np.random.Generator):
            raise TypeError(f"rng must be a numpy.random.Generator; got {type(rng).__name__}")
        if ga.population_size < 1:
            raise ValueError(f"ga.population_size must be >= 1; got {ga.population_size}")
        self.config = config
        self.ga = ga
        self.mantis = robot.mantis(legs)
        self.ablate = self.mantis.check_leg(ablate, "ablate", optional=True)
        self.active_legs: tuple[int, ...] = tuple(
            leg for leg in range(self.mantis.legs) if leg != self.ablate
        )
        self.rng = rng
        self.generation = 0
        self._pending: Batch | None = None
        self._start()

    def _start(self) -> None:  # noqa: B027 (a hook: a strategy without populations has none)
        """Builds the strategy's populations, drawing from ``self.rng``; nothing by default."""

    @classmethod
    def generation_size(cls, ga: GAConfig, legs: int, ablate: int | None) -> int:
        """Gaits simulated in one generation, for these settings, without building a strategy."""
        return int(ga.population_size)

    @property
    def legs(self) -> int:
        """The robot's leg count, N."""
        return self.mantis.legs

    def standing_chromosome(self, leg: int) -> np.ndarray:
        """The chromosome ``(3, 3)`` a disabled leg keeps in every genome."""
        return standing_chromosome(leg, self.legs)

    @property
    def population_size(self) -> int:
        """Individuals per population (per leg, or of whole gaits)."""
        return int(self.ga.population_size)

    @property
    def evaluations_per_generation(self) -> int:
        """Gaits simulated in one generation of this strategy."""
        return type(self).generation_size(self.ga, self.legs, self.ablate)

    def ask(self) -> Batch:
        """The next gaits to evaluate; the same pending batch until :meth:`tell` is called."""
        if self._pending is None:
            self._pending = self._propose()
        return self._pending

    def tell(self, fitness: np.ndarray) -> None:
        """Reports the fitness of the pending batch's gaits and advances the strategy.

        Args:
            fitness: ``(len(batch),)`` non-negative finite fitness, in the order of
                ``ask().genomes``.

        Raises:
            RuntimeError: if there is no pending batch (no ``ask()`` since the last ``tell()``).
            ValueError: on a wrong shape or a negative or non-finite fitness; the strategy is
                then unchanged and the batch still pending.
        """
        batch = self._pending
        if batch is None:
            raise RuntimeError("tell() called without a pending ask()")
        fitness = np.array(fitness, dtype=float, copy=True)
        if fitness.shape != (len(batch),):
            raise ValueError(
                f"fitness must have shape ({len(batch)},), one value per asked gait; "
                f"got shape {fitness.shape}"
            )
        if not np.all(np.isfinite(fitness)):
            raise ValueError(
                "fitness must be finite; non-finite values at indices "
                f"{np.flatnonzero(~np.isfinite(fitness)).tolist()}"
            )
        if np.any(fitness < 0):
            raise ValueError(
                "fitness must be >= 0 (roulette selection); negative values at indices "
                f"{np.flatnonzero(fitness < 0).tolist()}"
            )
        self._update(batch, fitness)
        self._pending = None

    @abc.abstractmethod
    def _propose(self) -> Batch:
        """Builds a new batch; may draw random numbers and record what :meth:`_update` needs."""

    @abc.abstractmethod
    def _update(self, batch: Batch, fitness: np.ndarray) -> None:
        """Uses the checked fitness ``(len(batch),)`` of ``batch``; increments ``generation``."""

    def _settings(self) -> dict[str, Any]:
        """What a restored state must agree with: the shapes and the meaning of the arrays."""
        settings: dict[str, Any] = {
            "strategy": self.name,
            "legs": self.legs,
            "ablate": self.ablate,
            "population_size": self.population_size,
        }
        if dataclasses.is_dataclass(self.config):
            for config_field in dataclasses.fields(self.config):
                settings[f"config.{config_field.name}"] = _plain(
                    getattr(self.config, config_field.name)
                )
        return settings

    def state(self) -> dict[str, Any]:
        """Everything needed to resume bit-identically, as data a checkpoint holds.

        Holds copies (later steps do not change it): the settings it was made with, the
        generation, the generator's ``bit_generator.state``, the pending batch (or None) and
        every attribute in ``state_attributes``.
        """
        pending = self._pending
        state: dict[str, Any] = {
            "settings": self._settings(),
            "generation": self.generation,
            "rng": copy.deepcopy(self.rng.bit_generator.state),
            "pending": None
            if pending is None
            else {
                "genomes": np.array(pending.genomes),
                "scored_leg": np.array(pending.scored_leg),
                "generation": pending.generation,
            },
        }
        for key in self.state_attributes:
            state[key] = copy.deepcopy(getattr(self, key))
        return state

    def restore(self, state: dict[str, Any]) -> None:
        """Resumes from a :meth:`state` of a strategy built with the same settings.

        Sets this strategy's generator to the saved generator state.

        Raises:
            ValueError: if the state comes from another strategy, leg ablation, population size
                or strategy config, or lacks a key.
        """
        settings = self._settings()
        saved = state.get("settings", {})
        for key, value in settings.items():
            if saved.get(key) != value:
                raise ValueError(
                    f"cannot restore: the state has {key}={saved.get(key)!r}, "
                    f"this strategy has {key}={value!r}"
                )
        missing = [
            key
            for key in ("generation", "rng", "pending", *self.state_attributes)
            if key not in state
        ]
        if missing:
            raise ValueError(f"cannot restore: the state lacks {missing}")
        for key in self.state_attributes:
            if not _same_layout(getattr(self, key), state[key]):
                raise ValueError(f"cannot restore: the state's {key} is not laid out as this one's")
        self.rng.bit_generator.state = copy.deepcopy(state["rng"])
        self.generation = int(state["generation"])
        pending = state["pending"]
        self._pending = None if pending is None else Batch(**pending)
        for key in self.state_attributes:
            setattr(self, key, copy.deepcopy(state[key]))


def _same_layout(made: Any, saved: Any) -> bool:
    """Whether a saved state attribute has the type and shape of a new strategy's (an attribute
    that is None when a strategy is made may hold anything later)."""
    if made is None:
        return True
    if type(saved) is not type(made):
        return False
    if isinstance(made, np.ndarray):
        return saved.shape == made.shape and saved.dtype == made.dtype
    if isinstance(made, list | tuple):
        return len(saved) == len(made) and all(map(_same_layout, made, saved))
    return True


STRATEGIES: dict[str, type[Strategy]] = {}
"""Strategy classes by name; add one with :func:`register_strategy`."""


def register_strategy(cls: type[Strategy]) -> type[Strategy]:
    """Adds a :class:`Strategy` subclass to :data:`STRATEGIES` under ``cls.name``.

    Usable as a class decorator. Registering the same class twice is harmless.

    Raises:
        TypeError: if ``cls`` is not a Strategy subclass with a string ``name``.
        ValueError: if another class is already registered under that name.
    """
    if not (isinstance(cls, type) and issubclass(cls, Strategy)):
        raise TypeError(f"only Strategy subclasses can be registered; got {cls!r}")
    name = getattr(cls, "name", None)
    if not isinstance(name, str) or not name:
        raise TypeError(f"{cls.__name__} needs a class attribute `name: ClassVar[str]`")
    registered = STRATEGIES.get(name)
    if registered is not None and registered is not cls:
        raise ValueError(
            f"strategy name {name!r} is already taken by {registered.__module__}."
            f"{registered.__qualname__}"
        )
    STRATEGIES[name] = cls
    return cls
