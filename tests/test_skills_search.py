"""The candidate search (skills/search.py): a corpus's Stitch list is searched once and widened only when needed."""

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
