"""The candidate search (skills/search.py): a corpus's Stitch list is searched once and widened only when needed."""

import pytest

from skillcomposer.program.model import Call
from skillcomposer.program.schemas import SchemaStore
from skillcomposer.skills import search as S
from skillcomposer.skills.encoding import encode_corpus
from skillcomposer.skills.judge import Judge
from skillcomposer.skills.learner import encoding_for

STORE = SchemaStore()


def _place(obj, dest, dz):
    return [Call("move_to_object", {"name": obj}), Call("grasp_object", {"name": obj}),
            Call("move_to_object", {"name": dest, "offset_z": dz}), Call("release_object", {})]


def _texts():
    corpus = [_place(o, d, dz) for o, d, dz in [("Cube1", "Plate", 0.05), ("Cube2", "Bowl", 0.1),
                                                ("Apple", "Plate", 0.05), ("Peach", "Bowl", 0.15)]]
    return list(encode_corpus(corpus, STORE, encoding_for("sequence")).texts)


def _counting(monkeypatch):
    asked = []
    real = S.stitch_backend.candidates

    def counted(texts, **kw):
        asked.append(kw["k"])
        return real(texts, **kw)

    monkeypatch.setattr(S.stitch_backend, "candidates", counted)
    return asked


def test_a_list_searched_already_is_read_before_a_wider_one_is_asked_for(monkeypatch):
    asked = _counting(monkeypatch)
    texts, judge = _texts(), Judge.over(STORE, "sequence", "END", frozenset(), True)
    search = S.Search(8, 12, 1600)
    _, first, _ = search.valid(texts, judge, [], {}, 1)
    assert first and asked == [12]
    search.last_rank = 20  # a later step chose deep: its own start would ask for 28 candidates
    _, again, _ = search.valid(texts, judge, [], {}, 1)
    assert asked == [12]  # the 12 already searched hold a valid one: Stitch is not asked again
    assert [c.body for c, _ in again] == [c.body for c, _ in first]


def test_a_list_with_too_few_valid_candidates_is_widened(monkeypatch):
    asked = _counting(monkeypatch)
    texts, judge = _texts(), Judge.over(STORE, "sequence", "END", frozenset(), True)
    search = S.Search(8, 2, 1600)
    step, _, _ = search.valid(texts, judge, [], {}, 50, fill=True)  # more valid ones than the first list holds
    assert asked[0] == 8  # the first list: 8 beyond the rank the last step chose (0)
    assert len(asked) > 1 and asked == sorted(asked) and len(step.candidates) > 8


def _repeating():
    # programs that repeat a few calls: without a grammar Stitch's best bodies stand variables for whole calls
    moves = [Call("move_to_position", {"x": 0.1 * i, "y": 0.2, "z": 0.3}) for i in range(3)]
    corpus = []
    for k, objs in enumerate([("Cube1", "Cube2", "Cube3"), ("Apple", "Peach", "Cube1"), ("Cube2", "Apple", "Bowl")]):
        prog = []
        for j, o in enumerate(objs):
            prog += [Call("grasp_object", {"name": o}), moves[(j + k) % 3], Call("release_object", {})]
        corpus.append(prog)
    return list(encode_corpus(corpus * 2, STORE, encoding_for("sequence")).texts)


def _no_grammar(monkeypatch):
    real = S.stitch_backend.candidates

    def plain(texts, **kw):
        kw.pop("grammar", None)
        return real(texts, **kw)

    monkeypatch.setattr(S.stitch_backend, "candidates", plain)


def test_with_the_grammar_no_body_stands_a_variable_for_a_call_and_the_valid_ones_are_the_same(monkeypatch):
    texts, judge = _repeating(), Judge.over(STORE, "sequence", "END", frozenset(), True)
    ours = S.Search(6, 40, 40, "END").valid(texts, judge, [], {}, 40, fill=True)
    # the fake: the same search with the grammar dropped on its way to Stitch
    _no_grammar(monkeypatch)
    plain = S.Search(6, 40, 40, "END").valid(texts, judge, [], {}, 40, fill=True)
    assert plain[2].get("calls something other than a primitive", 0) > 0  # the corpus shows the difference
    assert "calls something other than a primitive" not in ours[2]
    assert len(ours[1]) >= 5
    # every body the judge takes, in the same order and with the same utility, on the ranks both lists hold
    shared = min(len(ours[1]), len(plain[1]))
    assert [(c.body, c.utility) for c, _ in ours[1][:shared]] == [(c.body, c.utility) for c, _ in plain[1][:shared]]


def test_a_grammar_stitch_refuses_gives_the_search_without_one():
    from dataclasses import replace

    texts, judge = _repeating(), Judge.over(STORE, "sequence", "END", frozenset(), True)
    lacking = replace(judge, prim_arity={k: v for k, v in judge.prim_arity.items() if k != "release_object"})
    with pytest.raises(S.stitch_backend.StitchError, match="No transition"):
        S.stitch_backend.candidates(texts, max_arity=4, k=8, previous_abstractions=0,
                                    grammar=S.stitch_backend.sequence_grammar(lacking.prim_arity, {}))
    step, _, _ = S.Search(4, 8, 8, "END").valid(texts, lacking, [], {}, 1)
    plain = S.stitch_backend.candidates(texts, max_arity=4, k=8, previous_abstractions=0)
    assert [c.body for c in step.candidates] == [c.body for c in plain.candidates]
