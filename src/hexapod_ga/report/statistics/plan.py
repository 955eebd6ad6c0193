"""The analysis plan: what each of the paper's claims is tested by, and in which family.

Written down before the runs it judges, as data the report reads (``docs/statistics.md`` states
it for a reader). For each claim (:class:`Claim`): the measure, the test, the family Holm
corrects over (:attr:`Claim.family`, with a family of its own for each value of
:attr:`Claim.separate`), and the words a verdict may use (:class:`Words`: a direction only where
the test at the family's Holm-corrected level says so, "cannot tell" otherwise, never "equal").
For each committed study (:class:`Study`): its planned seeds, conditions, opponents and
checkpoints, hence the size of each of its families and the smallest effect they can detect
(``power``), and the runs it shares with another study (:class:`SharedRuns`: a run supports a
claim once).

Plain frozen dataclasses rather than a YAML file: the plan is read by code that needs its
types (a family's axes, a verdict's words), a typo in a field name fails at import instead of
at the end of a report, and nothing has to be parsed or validated.
"""

from __future__ import annotations

from dataclasses import dataclass

ALPHA = 0.05
# the early checkpoints: these fractions of the common count (and of each anchor count below it)
EARLY_FRACTIONS = (0.25, 0.5)
DECENTRALIZED = "decentralized"
UNDECIDED = "cannot tell"

# the tests (what ``docs/statistics.md`` names each)
MANN_WHITNEY = "two-sided exact Mann-Whitney U"
BROWN_FORSYTHE = "Brown-Forsythe (Levene's test about the median)"
SHARED_RUNS_PERMUTATION = "slope of the log ratio of mean fitness, permuting whole runs' histories"
INDEPENDENT_PERMUTATION = "slope of the log ratio of mean fitness, permuting within each level"

# the axes a family spans or is split by
CONDITION = "condition"
CHECKPOINT = "checkpoint"
OPPONENT = "opponent"
LEG_COUNT = "leg count"
ROBUSTNESS_TEST = "robustness test"
RECOVERY_MEASURE = "recovery measure"


@dataclass(frozen=True)
class Words:
    """The words a verdict may use: ``positive`` and ``negative`` name a direction (``{a}`` is
    decentralized, ``{b}`` the opponent), ``undecided`` is every other outcome."""

    positive: str
    negative: str
    undecided: str = UNDECIDED

    def verdict(self, direction: float, p_holm: float, opponent: str, alpha: float = ALPHA) -> str:
        """The direction's words where ``p_holm < alpha`` and ``direction`` is not 0 (positive:
        decentralized's way), :attr:`undecided` otherwise (NaN ``p_holm``: not tested)."""
        if not p_holm < alpha or not direction or direction != direction:
            return self.undecided
        words = self.positive if direction > 0 else self.negative
        return words.format(a=DECENTRALIZED, b=opponent)


@dataclass(frozen=True)
class Claim:
    """One of the paper's claims as the report tests it.

    Attributes:
        key: the report's name for it.
        paper: the paper's words.
        measure: what is compared, one value a run.
        test: the test (one of the module's test names).
        family: the axes whose comparisons Holm corrects over together.
        separate: the axes of which each value has a family of its own.
        words: what a verdict may say.
    """

    key: str
    paper: str
    measure: str
    test: str
    family: tuple[str, ...]
    separate: tuple[str, ...]
    words: Words


FINAL = Claim(
    key="final",
    paper="decentralized ends ahead of coevolution, even with a disabled leg",
    measure="best fitness after the common evaluation count (m)",
    test=MANN_WHITNEY,
    family=(CONDITION,),
    separate=(OPPONENT,),
    words=Words("{a} ahead", "{b} ahead"),
)
EARLY = Claim(
    key="early",
    paper="ahead even in early stages of training",
    measure="best fitness found after each checkpoint below the common count (m), beside each "
    "strategy's generations",
    test=MANN_WHITNEY,
    family=(CHECKPOINT, CONDITION),
    separate=(OPPONENT,),
    words=Words("{a} ahead", "{b} ahead"),
)
VARIANCE = Claim(
    key="variance",
    paper="reduced performance variance",
    measure="s.d. over seeds of the best fitness after the common evaluation count",
    test=BROWN_FORSYTHE,
    family=(CONDITION,),
    separate=(OPPONENT,),
    words=Words("{a} varies less", "{a} varies more"),
)
ROBUSTNESS = Claim(
    key="robustness",
    paper="inherently more resilient to disruptions",
    measure="fraction of its fitness a best gait keeps under each robustness test (its runs "
    "pooled over the conditions)",
    test=MANN_WHITNEY,
    family=(ROBUSTNESS_TEST,),
    separate=(),
    words=Words("{a} keeps more", "{b} keeps more"),
)
BUDGET_TREND = Claim(
    key="budget trend",
    paper="(the lead grows with the budget: not the paper's words, a question of this project)",
    measure="log ratio of mean best fitness, decentralized / opponent, at every checkpoint; "
    "slope per doubling of the evaluations",
    test=SHARED_RUNS_PERMUTATION,
    family=(OPPONENT,),
    separate=(CONDITION,),
    words=Words("grows", "shrinks"),
)
LEGS_FINAL = Claim(
    key="legs final",
    paper="the potential of decentralized strategies for scalable robotic systems",
    measure="best fitness after each leg count's common evaluation count, all legs working (m)",
    test=MANN_WHITNEY,
    family=(LEG_COUNT,),
    separate=(OPPONENT,),
    words=Words("{a} ahead", "{b} ahead"),
)
LEGS_TREND = Claim(
    key="legs trend",
    paper="the potential of decentralized strategies for scalable robotic systems",
    measure="log ratio of mean best fitness, decentralized / opponent, at each leg count, all "
    "legs working; slope per leg pair",
    test=INDEPENDENT_PERMUTATION,
    family=(OPPONENT,),
    separate=(),
    words=Words("grows", "shrinks"),
)
RECOVERY = Claim(
    key="recovery",
    paper="inherently more resilient to disruptions, and adaptive",
    measure="after a leg fails mid-run: the evaluations until the best so far regains 90 % of "
    "the fitness before the damage (runs that never do ranked above every run that does: one "
    "common censoring point), and the fraction of that fitness the best so far holds 900 "
    "evaluations after the damage",
    test=MANN_WHITNEY,
    family=(RECOVERY_MEASURE, OPPONENT),
    separate=(),
    words=Words("{a} recovers faster", "{b} recovers faster"),
)
CLAIMS = {
    c.key: c
    for c in (FINAL, EARLY, VARIANCE, ROBUSTNESS, BUDGET_TREND, LEGS_FINAL, LEGS_TREND, RECOVERY)
}
RECOVERY_MEASURES = 2  # evaluations to 90 %, the fraction held 900 evaluations after
# what any sweep's findings test, planned or not (the demo's, a new scale's)
DEFAULT_CLAIMS = ("final", "early", "variance", "robustness")


@dataclass(frozen=True)
class SharedRuns:
    """Runs of a study that another study made first: they support that study's claims, once.

    Attributes:
        study: the study whose runs they are (a :class:`Study` name).
        runs: which runs, in words.
        up_to_evaluations: where the shared runs are bit for bit the other study's: up to this
            many evaluations (None: whole).
    """

    study: str
    runs: str
    up_to_evaluations: int | None = None


@dataclass(frozen=True)
class Study:
    """A committed study as planned.

    Attributes:
        name: its folder in ``docs/results/``.
        scale: its runs' scale.
        legs: the leg counts reported together.
        fitness: its fitness (the one its claims are judged under).
        seeds: seeds per strategy and condition, as planned.
        conditions: the conditions, as ``ablate`` values.
        opponents: the strategies decentralized is compared with.
        checkpoints: the early checkpoints in the family (evaluations), or None: every
            checkpoint below the common count (:data:`EARLY_FRACTIONS` of it). Checkpoints the
            report shows beyond these are descriptive: no test, no verdict.
        common: the common evaluation count (of the six-legged robot).
        claims: the keys of :data:`CLAIMS` it tests.
        shares: the runs it shares with an earlier study.
        damage: the leg that fails mid-run and when (``"1@600"``: leg 1 at evaluation 600),
            or None for a study whose legs do not fail while it runs.
    """

    name: str
    scale: str
    legs: tuple[int, ...]
    fitness: str
    seeds: int
    conditions: tuple[str, ...]
    opponents: tuple[str, ...]
    checkpoints: tuple[int, ...] | None
    common: int
    claims: tuple[str, ...]
    shares: tuple[SharedRuns, ...] = ()
    damage: str | None = None

    def shared_runs_sentences(self) -> list[str]:
        """A sentence for each :class:`SharedRuns`, naming the runs and whose they are."""
        sentences = []
        for shared in self.shares:
            until = (
                f" up to {shared.up_to_evaluations:,} evaluations"
                if shared.up_to_evaluations is not None
                else ""
            )
            sentences.append(
                f"**Shared runs.** Here {shared.runs} are bit for bit the runs of the study "
                f'"{shared.study}" (docs/results/{shared.study}/){until}: what they show there '
                "supports that study's findings, and is not a second support here."
            )
        return sentences

    def family_size(self, key: str) -> int:
        """How many comparisons each family of claim ``key`` holds in this study."""
        sizes = {
            CONDITION: len(self.conditions),
            CHECKPOINT: len(self.checkpoints or EARLY_FRACTIONS),
            OPPONENT: len(self.opponents),
            LEG_COUNT: len(self.legs),
            ROBUSTNESS_TEST: ROBUSTNESS_TESTS,
            RECOVERY_MEASURE: RECOVERY_MEASURES,
        }
        size = 1
        for axis in CLAIMS[key].family:
            size *= sizes[axis]
        return size


ROBUSTNESS_TESTS = 4  # finer step, other engine, a leg failed, friction
_THREE = ("coev", "centralized")
STUDIES = (
    Study(
        name="study",
        scale="study",
        legs=(6,),
        fitness="walking",
        seeds=5,
        conditions=("none", "1"),
        opponents=_THREE,
        checkpoints=None,
        common=1500,
        claims=DEFAULT_CLAIMS,
    ),
    Study(
        name="window",
        scale="window",
        legs=(6,),
        fitness="walking",
        seeds=10,
        conditions=("none", "0", "1", "2"),
        opponents=_THREE,
        checkpoints=None,
        common=1500,
        claims=DEFAULT_CLAIMS,
    ),
    Study(
        name="budget",
        scale="budget",
        legs=(6,),
        fitness="walking",
        seeds=5,
        conditions=("none",),
        opponents=_THREE,
        checkpoints=(1500, 5000),
        common=15000,
        claims=(*DEFAULT_CLAIMS, "budget trend"),
        shares=(
            SharedRuns(
                study="study",
                runs="its runs (all legs working, the walking fitness)",
                up_to_evaluations=1500,
            ),
        ),
    ),
    Study(
        name="legs",
        scale="study",
        legs=(4, 6, 8),
        fitness="walking",
        seeds=5,
        conditions=("none",),
        opponents=(*_THREE, "cmaes"),
        checkpoints=None,
        common=1500,
        claims=(*DEFAULT_CLAIMS, "legs final", "legs trend"),
        shares=(
            SharedRuns(
                study="study",
                runs="the six-legged decentralized, coev and centralized runs",
            ),
        ),
    ),
    Study(
        name="damage",
        scale="window",
        legs=(6,),
        fitness="walking",
        seeds=10,
        conditions=("none",),
        opponents=(*_THREE, "cmaes"),
        checkpoints=None,
        common=1500,
        claims=("recovery",),
        damage="1@600",
    ),
)


def study_of(scale: str, legs: tuple[int, ...], damage: str | None = None) -> Study | None:
    """The planned study whose runs are of ``scale`` at the leg counts ``legs`` (all the leg
    counts reported together) with ``damage`` (None: no leg fails mid-run), or None (the demo,
    a new scale)."""
    for study in STUDIES:
        if (study.scale, study.legs, study.damage) == (scale, tuple(sorted(legs)), damage):
            return study
    return None


def in_early_family(study: Study | None, evaluations: int, common: int) -> bool:
    """Whether a checkpoint of ``evaluations`` belongs to the early claim's family: below the
    common count, and among ``study``'s planned checkpoints where it names them."""
    if evaluations >= common:
        return False
    return study is None or study.checkpoints is None or evaluations in study.checkpoints


def claims_of(study: Study | None) -> tuple[Claim, ...]:
    """The claims a report of ``study`` tests (the default claims where it is not planned)."""
    keys = study.claims if study is not None else DEFAULT_CLAIMS
    return tuple(CLAIMS[key] for key in keys)


# The paper's comparison: (a, b) for the tables' test and A12
COMPARED = (DECENTRALIZED, "coev")


def opponents(meta: dict) -> list[str]:
    """The strategies decentralized is compared with: every other strategy of the setting (none
    if decentralized is not among them)."""
    if DECENTRALIZED not in meta["strategies"]:
        return []
    return [s for s in meta["strategies"] if s != DECENTRALIZED]
