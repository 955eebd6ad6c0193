"""The checkpoint as data (hexapod_ga.runfolder.checkpoint): every strategy's state read back
resumes it bit for bit; a damaged or harmful file is refused, naming it, and nothing in it runs."""

from __future__ import annotations

import io
import json
import zipfile

import numpy as np
import pytest
from support.harm import harmful_pickle

from hexapod_ga.config.settings import GAConfig
from hexapod_ga.evolve.run_state import RunState, read_state, write_state
from hexapod_ga.evolve.strategies import STRATEGIES
from hexapod_ga.evolve.strategies.cmaes import CMA_VERSION
from hexapod_ga.runfolder import atomic, layout
from hexapod_ga.runfolder.checkpoint import (
    FORMAT,
    NOTHING,
    Allowed,
    read_checkpoint,
    refuse_old_checkpoint,
    write_checkpoint,
)

CONFIG = {"seed": 3, "strategy": {"name": "coev"}}
RUN = {"evaluations": 150, "wall_time": 1.5, "cpu_time": 1.25}
REMEDY = "remove it and evaluations.journal to start the run again, or restore it from a backup"


def advanced(name: str, seed: int = 3):
    """A strategy of ``name`` after 3 generations of made-up fitness, a batch pending."""
    cls = STRATEGIES[name]
    strategy = cls(cls.config_type(), GAConfig(), None, np.random.default_rng(seed))
    for i in range(3):
        batch = strategy.ask()
        strategy.tell(np.random.default_rng(i).random(len(batch)))
    strategy.ask()
    return strategy


@pytest.mark.parametrize("name", list(STRATEGIES))
def test_every_strategy_read_back_goes_on_as_the_one_that_was_written(tmp_path, name):
    strategy = advanced(name)
    path = tmp_path / layout.CHECKPOINT
    write_checkpoint(path, CONFIG, RUN, strategy.state(), strategy.checkpoint_types)
    saved = read_checkpoint(path, strategy.checkpoint_types)
    assert (saved.config, saved.run) == (CONFIG, RUN)
    restored = advanced(name, seed=99)  # another state, overwritten by the restore
    restored.restore(saved.tree)
    for i in range(3):
        ours, theirs = strategy.ask(), restored.ask()
        assert ours.genomes.tobytes() == theirs.genomes.tobytes()
        fitness = np.random.default_rng(10 + i).random(len(ours))
        strategy.tell(fitness)
        restored.tell(fitness)


def test_a_run_state_goes_through_the_loops_checkpoint_unchanged(tmp_path):
    strategy = advanced("decentralized")
    state = RunState(
        strategy=strategy.state(),
        evaluations=150,
        best_fitness=1.5,
        best_genome=np.arange(54.0).reshape(6, 3, 3),
        best_evaluation=17,
        best_generation=0,
        wall_time=2.0,
        cpu_time=1.0,
    )
    write_state(tmp_path / layout.CHECKPOINT, CONFIG, state, strategy.checkpoint_types)
    back = read_state(tmp_path / layout.CHECKPOINT, strategy.checkpoint_types)
    assert back.best_genome.tobytes() == state.best_genome.tobytes()
    assert (back.evaluations, back.best_fitness, back.cpu_time) == (150, 1.5, 1.0)
    assert back.strategy["rng"] == state.strategy["rng"]


def test_shared_objects_stay_shared_and_cycles_are_kept(tmp_path):
    shared = np.zeros(3)
    looped: list = [1]
    looped.append(looped)
    tree = {"a": shared, "b": shared, "loop": looped, (1, 2.5): -0.0, "t": (np.float32(0.1),)}
    write_checkpoint(tmp_path / "c.npz", {}, {"evaluations": 0}, tree, NOTHING)
    back = read_checkpoint(tmp_path / "c.npz", NOTHING).tree
    assert back["a"] is back["b"]
    assert back["loop"][1] is back["loop"]
    assert np.signbit(back[(1, 2.5)])
    assert type(back["t"][0]) is np.float32 and back["t"][0] == np.float32(0.1)


def test_a_value_the_allow_list_does_not_name_is_not_written(tmp_path):
    with pytest.raises(TypeError, match=r"\['f'\] is the function json:dumps, not allowed"):
        write_checkpoint(tmp_path / "c.npz", {}, {"evaluations": 0}, {"f": json.dumps}, NOTHING)
    assert not (tmp_path / "c.npz").exists()


def test_cmaes_allow_list_is_made_for_the_cma_of_the_lock():
    from support.workflow import REPO

    pins = [
        line.split("==")[1].split()[0]
        for line in (REPO / "environment.lock").read_text().splitlines()
        if line.startswith("cma==")
    ]
    assert pins == [CMA_VERSION]


def document(tree, arrays=None) -> bytes:
    """A checkpoint file holding ``tree`` as its JSON tree, written by hand."""
    body = {"format": FORMAT, "config": CONFIG, "run": RUN, "tree": tree}
    members = {"json": np.frombuffer(json.dumps(body).encode(), dtype=np.uint8)}
    buffer = io.BytesIO()
    np.savez(buffer, **members, **(arrays or {}))
    return buffer.getvalue()


def flip(data: bytes, at: float) -> bytes:
    i = int(len(data) * at)
    return data[:i] + bytes([data[i] ^ 0x40]) + data[i + 1 :]


def written(tmp_path) -> bytes:
    strategy = advanced("coev")
    path = tmp_path / "made.npz"
    write_checkpoint(path, CONFIG, RUN, strategy.state(), NOTHING)
    return path.read_bytes()


@pytest.mark.parametrize(
    ("damage", "problem"),
    [
        (lambda data: data[: len(data) // 2], "not a checkpoint hexapod_ga wrote"),
        (lambda data: b"", "not a checkpoint hexapod_ga wrote"),
        (lambda data: b"\x00" * 4096, "not a checkpoint hexapod_ga wrote"),
        (lambda data: flip(data, 0.01), "not a checkpoint hexapod_ga wrote"),
        (lambda data: flip(data, 0.5), "not a checkpoint hexapod_ga wrote"),
        (lambda data: flip(data, 0.99), "not a checkpoint hexapod_ga wrote"),
        (lambda data: document({"t": "object", "id": 0, "class": "subprocess:Popen"}), "the class"),
        (lambda data: document({"t": "function", "name": "os:system"}), "the function os:system"),
        (lambda data: document({"t": "ref", "id": 7}), "a reference to id 7 before"),
        (lambda data: document({"t": "code", "v": "print(1)"}), "a node tagged 'code'"),
        (lambda data: document({"t": "array", "id": 0, "name": "a9"}), "an array 'a9'"),
        (
            lambda data: document(
                {"t": "array", "id": 0, "name": "a0"}, {"a0": np.array([object()])}
            ),
            "not a checkpoint",
        ),
        (lambda data: document({"t": "scalar", "dtype": "|O", "v": 1}), "a scalar of dtype"),
    ],
    ids=[
        "cut-in-half",
        "empty",
        "zeros",
        "flipped-head",
        "flipped-middle",
        "flipped-tail",
        "class-not-allowed",
        "function-not-allowed",
        "dangling-ref",
        "unknown-node",
        "missing-array",
        "object-array",
        "object-scalar",
    ],
)
def test_a_damaged_checkpoint_is_named_with_its_problem_and_remedy(tmp_path, damage, problem):
    path = tmp_path / layout.CHECKPOINT
    path.write_bytes(damage(written(tmp_path)))
    with pytest.raises(atomic.UnreadableRunFile) as caught:
        read_checkpoint(path, Allowed())
    message = str(caught.value)
    assert caught.value.path == path
    assert message.startswith(f"{path} is unreadable (") and problem in message, message
    assert message.endswith(REMEDY)


@pytest.mark.parametrize(
    ("run", "problem"),
    [
        ({"evaluations": -1}, "its evaluations are -1, not a count"),
        ({"evaluations": "150"}, "its evaluations are '150', not a count"),
        ({"evaluations": 5, "wall_time": float("nan")}, "its wall_time is nan, not seconds"),
        ({"evaluations": 5, "cpu_time": -1.0}, "its cpu_time is -1.0, not seconds"),
    ],
)
def test_counters_that_are_no_counters_are_refused(tmp_path, run, problem):
    path = tmp_path / layout.CHECKPOINT
    write_checkpoint(path, CONFIG, run, None, NOTHING)
    with pytest.raises(atomic.UnreadableRunFile, match="unreadable") as caught:
        read_checkpoint(path)
    assert problem in str(caught.value)


def test_a_pickle_in_its_place_is_refused_and_never_loaded(tmp_path):
    marker = tmp_path / "ran"
    path = tmp_path / layout.CHECKPOINT
    for data in (harmful_pickle(marker), harmful_pickle(marker)[60:]):  # with and without header
        path.write_bytes(data)
        with pytest.raises(atomic.UnreadableRunFile, match="not a checkpoint hexapod_ga wrote"):
            read_checkpoint(path, Allowed())
    assert not marker.exists()


def test_a_checkpoint_of_the_pickle_format_is_named_and_never_loaded(tmp_path):
    marker = tmp_path / "ran"
    (tmp_path / layout.OLD_CHECKPOINT).write_bytes(harmful_pickle(marker))
    with pytest.raises(atomic.UnreadableRunFile) as caught:
        refuse_old_checkpoint(tmp_path)
    assert "a checkpoint of a version before 0.2, a pickle, which this version never" in str(
        caught.value
    )
    assert "remove checkpoint.pkl and evaluations.journal to start the run again" in str(
        caught.value
    )
    assert not marker.exists()


def test_a_symlink_or_a_folder_in_its_place_is_refused(tmp_path):
    outside = tmp_path / "elsewhere.npz"
    outside.write_bytes(written(tmp_path))
    link = tmp_path / "link" / layout.CHECKPOINT
    link.parent.mkdir()
    link.symlink_to(outside)
    with pytest.raises(atomic.UnreadableRunFile, match="a symbolic link"):
        read_checkpoint(link)
    folder = tmp_path / "folder" / layout.CHECKPOINT
    folder.mkdir(parents=True)
    with pytest.raises(atomic.UnreadableRunFile, match="not a checkpoint hexapod_ga wrote"):
        read_checkpoint(folder)


def test_a_cmaes_state_with_other_options_is_refused(tmp_path):
    strategy = advanced("cmaes")
    strategy.es.opts["signals_filename"] = "run/commands.in"  # cma reads and evaluates it
    path = tmp_path / layout.CHECKPOINT
    write_checkpoint(path, CONFIG, RUN, strategy.state(), strategy.checkpoint_types)
    fresh = advanced("cmaes", seed=3)
    with pytest.raises(ValueError, match="its CMA-ES options are not those of this run's config"):
        fresh.restore(read_checkpoint(path, fresh.checkpoint_types).tree)


def test_the_zip_holds_only_json_and_arrays(tmp_path):
    data = written(tmp_path)
    with zipfile.ZipFile(io.BytesIO(data)) as archive:
        names = archive.namelist()
    assert names[0] == "json.npy" and all(n.startswith("a") for n in names[1:])
