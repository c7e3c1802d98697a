"""Golden tests for the outer learning loop: exact macro bodies on small hand-made corpora."""

import pytest

from skillcomposer.program.model import Call, ParamRef
from skillcomposer.program.schemas import FunctionSchema, Param, SchemaStore
from skillcomposer.skills.learner import _inline, body_key, learn, verify

P = ParamRef
STORE = SchemaStore()


def mto(name, **kw):
    return Call("move_to_object", {"name": name, **kw})


def pick_place(obj, dest):
    return [mto(obj), Call("grasp_object", {"name": obj}), mto(dest), Call("release_object", {})]


def full_mto(name):
    return Call("move_to_object", {"name": name, "offset_x": 0.0, "offset_y": 0.0, "offset_z": 0.1, "duration": 2.0})


GRASP = lambda n: Call("grasp_object", {"name": n, "lift_height": 0.15})
RELEASE = Call("release_object", {"lift_before_release": False, "lift_height": 0.1})

CORPUS = [
    pick_place("Cube1", "Plate"),
    pick_place("Cube2", "Bowl"),
    [Call("get_info")] + pick_place("Cube3", "Plate") + [Call("move_to_position", {"x": 0, "y": 0, "z": 0.2,
                                                                                   "relative": True})],
    pick_place("Banana1", "Plate"),
]


def test_sequence_mode_golden_bodies():
    r = learn(CORPUS, STORE, "sequence")
    assert [m.body for m in r.macros] == [
        (full_mto(P("name")), GRASP(P("name")), full_mto(P("name_2")), RELEASE),
        (full_mto(P("name")), GRASP(P("name")), full_mto("Plate"), RELEASE),
    ]
    first, second = r.macros
    assert first.continuation is not None and second.continuation is None  # the second ends in the terminator
    assert [p.name for p in first.params] == ["name", "name_2"]
    assert first.params[0].slots == ((0, "name"), (1, "name"))
    names = [[c.function for c in p] for p in r.programs]
    assert names == [["fn_1"], ["fn_0"], ["get_info", "fn_0", "move_to_position"], ["fn_1"]]
    assert r.programs[2][1].args == {"name": "Cube3", "name_2": "Plate"}
    assert verify(r) == []
    assert r.ratio > 2.0 and r.calls_before == 18 and r.calls_after == 6


def test_paper_mode_only_admits_macros_that_end_a_program():
    r = learn(CORPUS, STORE, "paper")
    assert [m.body for m in r.macros] == [(full_mto(P("name")), GRASP(P("name")), full_mto(P("name_2")), RELEASE)]
    assert r.macros[0].continuation is None
    assert r.steps[0].chosen_rank > 0 and r.steps[0].rejected.get("variable in a sequence position", 0) >= 1
    assert [len(p) for p in r.programs] == [1, 1, 6, 1]  # the mid-program pick-and-place stays primitive
    assert verify(r) == []


def test_one_variable_tying_unrelated_arguments_becomes_one_parameter_per_position():
    # relative and lift_before_release are equal in every program, so Stitch ties them into one variable.
    corpus = []
    for i, flag in enumerate([True, False, True, False]):
        corpus.append([Call("grasp_object", {"name": f"Cube{i}"}),
                       Call("move_to_position", {"x": 0.1 * i, "y": 0.2, "z": 0.3, "relative": flag}),
                       Call("release_object", {"lift_before_release": flag})])
    r = learn(corpus, STORE, "sequence")
    m = r.macros[0]
    assert m.body[1].args["relative"] == P("relative")
    assert m.body[2].args["lift_before_release"] == P("lift_before_release")
    by_name = {p.name: p for p in m.params}
    assert by_name["relative"].var == by_name["lift_before_release"].var  # one Stitch variable ...
    assert by_name["relative"].slots == ((1, "relative"),)  # ... two parameters, one position each
    assert by_name["lift_before_release"].slots == ((2, "lift_before_release"),)
    assert m.body[1].args["y"] == 0.2 and m.body[1].args["duration"] == 2.0  # constants stay constants
    assert verify(r) == []


def test_nullary_primitives_over_a_foreign_schema_set():
    store = SchemaStore([
        FunctionSchema("home", "", ()),
        FunctionSchema("pick", "", (Param("obj", "string", required=True),)),
        FunctionSchema("drop", "", ()),
    ])
    corpus = [[Call("home"), Call("pick", {"obj": o}), Call("drop")] for o in ("a", "b", "c")]
    r = learn(corpus, store, "sequence")
    assert [m.body for m in r.macros] == [(Call("home", {}), Call("pick", {"obj": P("obj")}), Call("drop", {}))]
    assert all(p == [Call(r.macros[0].stitch_name, {"obj": o})] for p, o in zip(r.programs, "abc"))
    assert verify(r) == []


def test_excluded_bodies_are_not_learned_and_the_next_valid_candidate_is_taken():
    first = learn(CORPUS, STORE, "sequence")
    r = learn(CORPUS, STORE, "sequence", exclude={first.macros[0].key})
    assert first.macros[0].key not in {m.key for m in r.macros}
    assert r.macros and verify(r) == []


def test_programs_that_cannot_be_encoded_are_skipped_with_a_reason():
    bad = [[Call("fly", {})], [], [Call("grasp_object", {})]]
    r = learn(bad + CORPUS, STORE, "sequence")
    reasons = dict(r.skipped)
    assert set(reasons) == {0, 1, 2}
    assert "fly" in reasons[0] and "empty" in reasons[1] and "name" in reasons[2]
    assert r.programs[:3] == [None, None, None] and verify(r) == []


def test_max_macros_and_unknown_mode():
    assert len(learn(CORPUS, STORE, "sequence", max_macros=1).macros) == 1
    with pytest.raises(ValueError, match="validity mode"):
        learn(CORPUS, STORE, "greedy")


def test_inlining_is_recursive_and_partial_applications_get_fresh_variables():
    inlined = {"fn_0": (2, ["then", ["f", "#1"], "#0"])}
    # fn_1 is defined through fn_0; the learner stores it inlined, so a later body using fn_1 sees primitives.
    inlined["fn_1"] = (1, _inline(["fn_0", "#0", "s:x"], inlined, [1]))
    assert inlined["fn_1"][1] == ["then", ["f", "s:x"], "#0"]
    assert _inline(["then", ["g"], ["fn_1", "END"]], inlined, [0]) == ["then", ["g"], ["then", ["f", "s:x"], "END"]]
    fresh = [1]
    assert _inline(["fn_0", "#0"], inlined, fresh) == ["then", ["f", "#1"], "#0"]
    assert fresh == [2]


def test_body_key_ignores_nothing_but_is_stable():
    a = (Call("grasp_object", {"name": P("name"), "lift_height": 0.15}),)
    b = (Call("grasp_object", {"lift_height": 0.15, "name": P("name")}),)
    assert body_key(a) == body_key(b)
    assert body_key(a) != body_key((Call("grasp_object", {"name": P("name"), "lift_height": 0.2}),))


def test_same_named_numeric_arguments_of_different_primitives_are_not_tied():
    # grasp's lift_height and release's lift_height are equal in every program but mean different things.
    corpus = []
    for i, h in enumerate([0.2, 0.3, 0.2, 0.3]):
        corpus.append([Call("grasp_object", {"name": f"Cube{i}", "lift_height": h}),
                       Call("move_to_position", {"x": 0.1 * i, "y": 0.2, "z": 0.3}),
                       Call("release_object", {"lift_before_release": True, "lift_height": h})])
    m = learn(corpus, STORE, "sequence").macros[0]
    assert m.body[0].args["lift_height"] == P("lift_height")
    assert m.body[2].args["lift_height"] == P("lift_height_2")
    assert m.body[0].args["name"] == P("name")


def test_our_cost_is_stitchs_cost():
    from skillcomposer.skills import stitch_backend
    from skillcomposer.skills.terms import encode_program, format_term, stitch_cost

    texts = [format_term(encode_program(p, STORE, "END")[0]) for p in CORPUS]
    step = stitch_backend.candidates(texts, max_arity=2, k=1, previous_abstractions=0)
    assert sum(stitch_cost(t) for t in texts) == step.original_cost
    assert stitch_cost("END") == 100
    r = learn(CORPUS, STORE, "sequence")
    assert r.cost_before == step.original_cost and r.cost_after < r.cost_before


def test_a_search_from_given_first_macros_keeps_them_and_searches_only_the_rest():
    from skillcomposer.skills.learner import LearnError

    scratch = learn(CORPUS, STORE, "sequence")
    first = scratch.macros[0]
    warm = learn(CORPUS, STORE, "sequence", start=((first.stitch_name, first.stitch_body, first.arity),))
    assert warm.macros[0].body == first.body and len(warm.steps) == len(scratch.steps) - 1  # one search fewer
    assert [m.body for m in warm.macros] == [m.body for m in scratch.macros]  # the search went on as before
    assert warm.ratio == scratch.ratio and verify(warm) == []
    # a given body that is no valid macro (a variable in a sequence position) is refused, not used
    with pytest.raises(LearnError, match="does not hold"):
        learn(CORPUS, STORE, "sequence", start=(("fn_0", "(then #0 (then #1 END))", 2),))


def test_a_beam_starts_from_the_first_macro_whose_whole_run_compresses_most():
    from pathlib import Path

    from skillcomposer.program.schemas import load_primitives
    from skillcomposer.skills.corpus import read_many
    from skillcomposer.skills.heldout import runs_of
    from skillcomposer.skills.learner import learn_with_settings

    reference = Path(__file__).resolve().parents[2] / "shared" / "reference"
    if not reference.is_dir():
        pytest.skip(f"the seed's reference data is not at {reference} (../shared next to the checkout)")
    prims = SchemaStore(load_primitives(str(reference / "primitive_schemas.json")))
    runs = [runs_of(sorted((reference / "runs" / f).glob("eval_*.csv"))) for f in ("none_feeding", "eval_feeding")]
    train = read_many([f for r in runs for k in (1, 2, 3) for f in r[k]]).programs
    greedy = learn_with_settings(train, prims, "sequence", max_arity=7, beam=1)
    beamed = learn_with_settings(train, prims, "sequence", max_arity=7, beam=3)
    # on this corpus Stitch's best valid first candidate is not the best start (measured: 2.47x against 2.52x)
    assert beamed.macros[0].stitch_body != greedy.macros[0].stitch_body and beamed.cost_after < greedy.cost_after
    assert verify(beamed) == [] and len(beamed.macros) == 10
    # the beam's run from its first macro is what a greedy run given that macro finds
    first = beamed.macros[0]
    again = learn_with_settings(train, prims, "sequence", max_arity=7, beam=1,
                                start=((first.stitch_name, first.stitch_body, first.arity),))
    assert [m.stitch_body for m in again.macros] == [m.stitch_body for m in beamed.macros]


def test_a_progress_callback_is_told_which_of_the_beams_runs_a_step_belongs_to():
    from skillcomposer.skills.learner import learn_with_settings

    seen = []
    beamed = learn_with_settings(CORPUS * 3, STORE, "sequence", beam=3, on_step=seen.append)
    starts = [s.start for s in seen]
    assert all(s is not None for s in starts) and len({s[1] for s in starts}) == 1
    width = starts[0][1]
    assert width >= 2 and [s[0] for s in starts] == sorted(s[0] for s in starts)  # run by run, in order
    assert {s[0] for s in starts} == set(range(1, width + 1))
    assert all(s.start is None for s in beamed.steps)  # the result's own log is the kept run's, unmarked
    plain = []
    learn_with_settings(CORPUS * 3, STORE, "sequence", beam=1, on_step=plain.append)
    assert plain and all(s.start is None for s in plain)


def _without_grammar(monkeypatch):
    # the fake: every Stitch step run as before the grammar (it is dropped on its way to Stitch)
    from skillcomposer.skills import search

    real = search.stitch_backend.candidates
    monkeypatch.setattr(search.stitch_backend, "candidates",
                        lambda texts, **kw: real(texts, **{k: v for k, v in kw.items() if k != "grammar"}))


@pytest.mark.parametrize("scene", ["objects", None])
def test_the_grammar_changes_how_fast_stitch_searches_not_what_is_learned(monkeypatch, scene):
    from pathlib import Path

    from skillcomposer.program.schemas import load_primitives
    from skillcomposer.skills.corpus import read_many
    from skillcomposer.skills.learner import learn_with_settings
    from skillcomposer.skills.report import corpus_files

    corpus, prims = CORPUS * 3, STORE
    if scene is not None:  # the seed's corpus of one scene: its programs repeat calls, which the grammar prunes
        reference = Path(__file__).resolve().parents[2] / "shared" / "reference"
        if not reference.is_dir():
            pytest.skip(f"the seed's reference data is not at {reference} (../shared next to the checkout)")
        prims = SchemaStore(load_primitives(str(reference / "primitive_schemas.json")))
        corpus = read_many(corpus_files(reference, scene)).programs
    ours = learn_with_settings(corpus, prims, "sequence")
    _without_grammar(monkeypatch)
    plain = learn_with_settings(corpus, prims, "sequence")
    assert [m.stitch_body for m in ours.macros] == [m.stitch_body for m in plain.macros]
    assert ours.cost_after == plain.cost_after and len(ours.macros) >= 2


def test_the_grammar_holds_for_primitives_of_any_shape_without_falling_back(monkeypatch):
    import random

    from skillcomposer.skills import search
    from skillcomposer.skills.learner import learn_with_settings

    # a user's own primitives: nullary ones (a bare symbol in a call's place), defaults, a string with a space
    prims = SchemaStore([
        FunctionSchema("open_gripper", "", ()), FunctionSchema("close_gripper", "", ()),
        FunctionSchema("goto", "", (Param("x", "number", required=True), Param("y", "number", required=True),
                                    Param("speed", "number", default=1.0))),
        FunctionSchema("say", "", (Param("text", "string", required=True),))])
    rng = random.Random(1)
    corpus = []
    for _ in range(60):
        prog = []
        for _ in range(rng.choice([1, 2, 3])):
            x, y = rng.choice([0.1, 0.2, 0.3]), rng.choice([0.0, 0.5])
            prog += [Call("open_gripper", {}), Call("goto", {"x": x, "y": y}), Call("close_gripper", {}),
                     Call("goto", {"x": y, "y": x, "speed": 2.0})]
            if rng.random() < 0.3:
                prog.append(Call("say", {"text": rng.choice(["done", "ok now"])}))
        corpus.append(prog)
    refused = []
    real = search.stitch_backend.candidates

    def watched(texts, **kw):
        try:
            return real(texts, **kw)
        except search.stitch_backend.StitchError as exc:
            refused.append(str(exc))
            raise

    monkeypatch.setattr(search.stitch_backend, "candidates", watched)
    ours = learn_with_settings(corpus, prims, "sequence")
    assert refused == [] and len(ours.macros) >= 5 and verify(ours) == []
    assert any(m.continuation is not None for m in ours.macros)
    _without_grammar(monkeypatch)
    plain = learn_with_settings(corpus, prims, "sequence")
    assert [m.stitch_body for m in ours.macros] == [m.stitch_body for m in plain.macros]
