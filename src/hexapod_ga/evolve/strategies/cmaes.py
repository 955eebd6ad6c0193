"""CMA-ES over whole gaits: the ``cma`` package's ask/tell, in the joint ranges.

One search distribution over the numbers of every working leg (N x 9: 54 on six legs, or 45 with a
leg disabled), each number scaled into [0, 1] by its range: the amplitude in [0, half the joint's
range], the phase in [0, 2 pi], the offset in the joint's range (``robot.JOINT_LOWER`` ..
``JOINT_UPPER``). ``cma`` keeps the samples inside those bounds; the gait is then repaired as
every strategy's is (``operators.repair``: a phase of 2 pi wraps to 0). A generation asks for
``ga.population_size`` gaits (50), so a budget stays whole generations; the fitness is
maximised (``cma`` minimises its negative). A disabled leg keeps its standing chromosome.

``cma`` samples with ``randn``, numpy's global generator by default: here a generator of the
strategy's own, seeded from its ``rng``, that the search distribution holds (and so the
checkpoint, with it). Whatever else ``cma`` draws from numpy's global generator comes from a
state of this strategy's own too: set before each ``ask`` and ``tell`` and kept after them, so
nothing else that uses the global generator changes a run, and the checkpoint holds it
(``state_attributes``): a killed run resumes bit-identically. The first mean is drawn as the GAs'
first gaits are (``random_chromosomes`` with ``ga.init``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hexapod_ga.config.robot import CHROMOSOME_SHAPE, chromosome_bounds
from hexapod_ga.config.settings import StrategyConfig
from hexapod_ga.evolve.operators import random_chromosomes, repair
from hexapod_ga.evolve.strategies.strategy import (
    Batch,
    Strategy,
)
from hexapod_ga.runfolder.checkpoint import RANDOM_STATE, Allowed

# What a CMA-ES checkpoint holds beyond numbers and containers: the objects of ``cma`` 4.6.0 (the
# version environment.lock pins; a test keeps the two equal). Another release may hold others:
# writing a checkpoint then fails, naming the one to add.
CMA_VERSION = "4.6.0"
CHECKPOINT_TYPES = Allowed(
    classes=frozenset(
        {
            "cma.boundary_handler:BoundTransform",
            "cma.evolution_strategy:CMAEvolutionStrategy",
            "cma.evolution_strategy:_CMASolutionDict_empty",
            "cma.evolution_strategy:_CMASolutionDict_functional",
            "cma.evolution_strategy:_CMAStopDict",
            "cma.evolution_strategy:_StopTolXStagnation",
            "cma.logger:CMADataLogger",
            "cma.optimization_tools:BestSolution",
            "cma.options_parameters:CMAOptions",
            "cma.options_parameters:CMAParameters",
            "cma.recombination_weights:RecombinationWeights",
            "cma.sampler:GaussFullSampler",
            "cma.sigma_adaptation:CMAAdaptSigmaCSA",
            "cma.transformations:BoxConstraintsLinQuadTransformation",
            "cma.transformations:DiagonalDecoding",
            "cma.transformations:GenoPheno",
            "cma.transformations:RoundIntegerVariables",
            "cma.utilities.utils:BlancClass",
            "cma.utilities.utils:DictFromTagsInString",
            "cma.utilities.utils:ElapsedWCTime",
            "cma.utilities.utils:MoreToWrite",
            "cma.utilities.utils:SolutionDict",
        }
    ),
    functions=frozenset(
        {
            "cma.evolution_strategy:_cc_from_c1",
            "cma.evolution_strategy:_pass",
            "cma.options_parameters:is_feasible",
            "numpy.linalg:eigh",
        }
    ),
    methods=frozenset({(RANDOM_STATE, "randn")}),
)


@dataclass
class CmaesConfig(StrategyConfig):
    name: str = "cmaes"
    sigma0: float = 0.3  # [choice] initial step size, in units of each number's range


class CMAES(
    Strategy,
    config=CmaesConfig,
    order=3,
    colour="#cc78bc",  # seaborn's colour-blind palette
    state=("es", "_numpy_state", "_asked"),
    checkpoint_types=CHECKPOINT_TYPES,
):
    """CMA-ES over whole gaits, ``population_size`` gaits per generation.

    Attributes:
        es: the ``cma.CMAEvolutionStrategy`` in the scaled coordinates.
        _numpy_state: numpy's global generator state that ``cma`` draws from.
        _asked: ``(n, d)`` the pending batch's scaled samples, as ``cma`` gave them.
    """

    def _start(self) -> None:
        config, ga, rng = self.config, self.ga, self.rng
        low, high = chromosome_bounds()
        legs = list(self.active_legs)
        self._low = np.broadcast_to(low, (len(legs), *CHROMOSOME_SHAPE)).reshape(-1)
        self._span = np.broadcast_to(high - low, (len(legs), *CHROMOSOME_SHAPE)).reshape(-1)
        first = random_chromosomes(self.legs, ga.init, rng)[legs].reshape(-1)
        samples = np.random.RandomState(int(rng.integers(2**32)))
        self._numpy_state = np.random.RandomState(int(rng.integers(2**32))).get_state()
        options = {
            "randn": samples.randn,
            "popsize": self.population_size,
            "bounds": [0.0, 1.0],
            "seed": np.nan,  # cma must not reseed the global generator: its state is ours
            "verbose": -9,
            "verb_disp": 0,
            "verb_log": 0,
        }
        # imported here, not with the module: cma imports scipy.stats and matplotlib, seconds
        # that every run, replay and report job would otherwise pay to load the strategies
        import cma

        self.es = self._drawing(
            lambda: cma.CMAEvolutionStrategy(
                (first - self._low) / self._span, config.sigma0, options
            )
        )
        self._asked: np.ndarray | None = None

    def restore(self, state: dict) -> None:
        """As :meth:`Strategy.restore`; and the restored search's options must be those this
        run's config makes (``cma`` reads files and evaluates strings its options name, so a
        checkpoint may not change them)."""
        made = self.es
        super().restore(state)
        if type(self.es) is not type(made):
            raise ValueError(f"its es is a {type(self.es).__name__}, not a CMA-ES search")
        restored = (self.es.opts, getattr(self.es, "inputargs", {}).get("inopts"))
        for what, mine, theirs in zip(
            ("options", "input options"),
            (made.opts, made.inputargs["inopts"]),
            restored,
            strict=True,
        ):
            if _plain_options(theirs) != _plain_options(mine):
                raise ValueError(f"its CMA-ES {what} are not those of this run's config")
        np.random.RandomState().set_state(self._numpy_state)  # noqa: NPY002 (checked here)

    def _drawing(self, draw):
        """``draw()`` with numpy's global generator in this strategy's state, which it keeps."""
        # the legacy global generator on purpose: it is the one cma draws from
        outside = np.random.get_state()  # noqa: NPY002
        np.random.set_state(self._numpy_state)  # noqa: NPY002
        try:
            return draw()
        finally:
            self._numpy_state = np.random.get_state()  # noqa: NPY002
            np.random.set_state(outside)  # noqa: NPY002

    def _propose(self) -> Batch:
        self._asked = np.array(self._drawing(self.es.ask))
        numbers = self._low + self._asked * self._span
        genomes = np.empty((len(numbers), self.legs, *CHROMOSOME_SHAPE))
        genomes[:, list(self.active_legs)] = numbers.reshape(len(numbers), -1, *CHROMOSOME_SHAPE)
        if self.ablate is not None:
            genomes[:, self.ablate] = self.standing_chromosome(self.ablate)
        return Batch(repair(genomes), np.full(len(genomes), -1), self.generation)

    def _update(self, batch: Batch, fitness: np.ndarray) -> None:
        asked = self._asked
        self._drawing(lambda: self.es.tell(list(asked), list(-fitness)))
        self._asked = None
        self.generation += 1


def _plain_options(options) -> dict | None:
    """The options' names and their plain values (as text: a NaN equals itself)."""
    if not isinstance(options, dict):
        return None
    plain = (str, int, float, bool, type(None))
    return {
        key: repr(value) if isinstance(value, plain) else type(value)
        for key, value in options.items()
    }
