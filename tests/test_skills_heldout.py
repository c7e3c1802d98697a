"""Held-out evaluation: macros learned on some programs rewrite programs the learner never saw."""

from pathlib import Path

import pytest

from skillcomposer.program.model import Call
from skillcomposer.program.schemas import SchemaStore
from skillcomposer.skills.heldout import evaluate, runs_of
from skillcomposer.skills.learner import expand_learned, learn

STORE = SchemaStore()


def place(obj, dest, dz=0.1):
    return [Call("grasp_object", {"name": obj}),
            Call("move_to_object", {"name": dest, "offset_z": dz}),
            Call("release_object", {})]


TRAIN = [place("Cube1", "Plate"), place("Apple", "Bowl"), place("Cube2", "Plate") + place("Cube3", "Bowl"),
         place("Peach", "Plate")]


def test_unseen_programs_are_rewritten_and_expand_back():
    result = learn(TRAIN, STORE, "sequence")
    assert result.macros
    unseen = [place("Banana", "Plate"), place("Ham", "Bowl") + [Call("get_info")], [Call("get_info")]]
    ho = evaluate(result, unseen, STORE)
    assert ho.programs == 3 and ho.multi_call == 2 and not ho.problems
    assert ho.programs_using == 2 and sum(ho.uses.values()) >= 2
    assert ho.ratio > 1.0 and ho.calls_after < ho.calls_before
    by_name = {m.stitch_name: m for m in result.macros}
    from skillcomposer.program.expand import fill_defaults

    for prog, orig in zip(ho.rewritten, unseen):
        assert expand_learned(prog, by_name) == [fill_defaults(c, STORE.get(c.function)) for c in orig]


def test_programs_the_macros_do_not_fit_stay_as_they_are():
    result = learn(TRAIN, STORE, "sequence")
    other = [[Call("get_info"), Call("move_to_position", {"x": 0.1, "y": 0.0, "z": 0.2, "relative": True})]]
    ho = evaluate(result, other, STORE)
    assert ho.ratio == pytest.approx(1.0) and ho.programs_using == 0 and ho.macros_used == 0


def test_nothing_learned_means_no_compression():
    result = learn([[Call("get_info")]], STORE, "sequence")
    ho = evaluate(result, [place("A", "B")], STORE)
    assert not result.macros and ho.ratio == pytest.approx(1.0)


def test_runs_are_numbered_within_batches_of_five(tmp_path):
    files = [tmp_path / f"eval_2026060{i}.csv" for i in range(7)]
    runs = runs_of(list(reversed(files)))
    assert runs[1] == [files[0], files[5]] and runs[2] == [files[1], files[6]] and runs[5] == [files[4]]


REFERENCE = Path(__file__).resolve().parents[2] / "shared" / "reference"


def test_held_out_on_the_seed_objects_corpus():
    if not REFERENCE.is_dir():
        pytest.skip(f"the seed's reference data is not at {REFERENCE} (../shared next to the checkout)")
    from skillcomposer.program.schemas import load_primitives
    from skillcomposer.skills.corpus import read_many

    prims = SchemaStore(load_primitives(str(REFERENCE / "primitive_schemas.json")))
    runs = [runs_of(sorted((REFERENCE / "runs" / f).glob("eval_*.csv"))) for f in ("none_objects", "eval_objects")]
    train = read_many([f for r in runs for k in (1, 2, 3) for f in r[k]])
    test = read_many([f for r in runs for k in (4, 5) for f in r[k]])
    result = learn(train.programs, prims, "sequence")
    ho = evaluate(result, test.programs, prims)
    assert not ho.problems and ho.programs == len(test.programs)
    assert ho.ratio > 1.5 and ho.programs_using > ho.multi_call / 2


def test_benchmark_corpus_is_the_planners_programs_per_seed():
    from skillcomposer.skills.bench_corpus import bench_corpus, bench_prompts

    prompts = [p for p in bench_prompts() if p.env == "feeding"]
    assert len(prompts) == 20
    one, other = bench_corpus("feeding", (1,)), bench_corpus("feeding", (2,))
    assert len(one.entries) + len(one.problems) == 20  # every prompt gives a program or says why not
    assert all(c.function in {"get_info", "move_to_object", "grasp_object", "release_object", "move_to_position"}
               for e in one.entries for c in e.program)
    assert {e.prompt for e in one.entries} <= {p.prompt for p in prompts}
    # another seed jitters the poses, so some coordinates the planner writes differ
    assert [e.program for e in one.entries] != [e.program for e in other.entries]
