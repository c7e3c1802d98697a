"""What Stitch is given (skills/encoding.py): queries left out of what is learned, numbers in one spelling, and the
paper mode encoding programs as written."""

from skillcomposer.program.model import Call
from skillcomposer.program.schemas import SchemaStore
from skillcomposer.skills.encoding import Encoding, encode_corpus, prepare
from skillcomposer.skills.heldout import evaluate
from skillcomposer.skills.learner import TERMINATOR, encoding_for, learn, learn_with_settings, verify

STORE = SchemaStore()
CHOSEN = Encoding(TERMINATOR, frozenset({"get_info"}), True)


def nudge(obj, x):
    return [Call("grasp_object", {"name": obj}),
            Call("move_to_position", {"x": x, "y": 0.0, "z": 0.1, "relative": True}), Call("release_object", {})]


def test_queries_are_left_out_and_a_program_of_queries_only_is_not_learned_from():
    prog = [Call("get_info", {})] + nudge("Cube1", 0.1)
    assert [c.function for c in prepare(prog, STORE, CHOSEN)] == ["grasp_object", "move_to_position",
                                                                 "release_object"]
    enc = encode_corpus([prog, [Call("get_info", {})]], STORE, CHOSEN)
    assert len(enc.originals[0]) == 3 and enc.originals[1] is None
    assert enc.skipped and "queries only" in enc.skipped[0][1]
    as_written = encode_corpus([prog, [Call("get_info", {})]], STORE, Encoding(TERMINATOR))
    assert len(as_written.originals[0]) == 4 and as_written.originals[1] is not None


def test_an_integer_where_the_schema_says_number_is_the_same_symbol_as_its_float():
    a = prepare(nudge("Cube1", 0), STORE, CHOSEN)
    x = a[1].args["x"]
    assert isinstance(x, float) and x == 0.0 and a[1].args["relative"] is True  # booleans are not numbers here
    ea = encode_corpus([nudge("Cube1", 0), nudge("Cube2", 0.0)], STORE, CHOSEN)
    eb = encode_corpus([nudge("Cube1", 0), nudge("Cube2", 0.0)], STORE, Encoding(TERMINATOR))
    assert ea.texts[0].replace("Cube1", "Cube2") == ea.texts[1]
    assert eb.texts[0].replace("Cube1", "Cube2") != eb.texts[1]  # i:0 against n:0.0


def test_sequence_mode_learns_across_spellings_and_queries_and_expands_back():
    corpus = [nudge("Cube1", 0), [Call("get_info", {})] + nudge("Cube2", 0.0), nudge("Cube3", 0.0) + nudge("Cube1", 0)]
    result = learn_with_settings(corpus, STORE, "sequence")
    assert result.encoding == encoding_for("sequence") == CHOSEN
    names = {m.stitch_name for m in result.macros}
    assert all(any(c.function in names for c in p) for p in result.programs)  # skills serve every program
    assert result.originals[1][0].function == "grasp_object"  # learned from without its query
    assert not verify(result)
    held = evaluate(result, [[Call("get_info", {})] + nudge("Banana1", 0)], STORE)
    assert held.programs_using == 1 and not held.problems


def test_paper_mode_encodes_programs_as_written():
    assert encoding_for("paper") == Encoding(None)
    corpus = [nudge("Cube1", 0), nudge("Cube2", 0.0)]
    assert learn_with_settings(corpus, STORE, "paper").encoding == Encoding(None)
    assert learn(corpus, STORE, "paper").encoding == Encoding(None)


def test_the_cost_as_written_is_the_paper_encodings_cost_and_leaves_the_terminator_out():
    from skillcomposer.skills.encoding import written_cost
    from skillcomposer.skills.terms import stitch_cost

    prog = [Call("get_info", {})] + nudge("Cube1", 0.1)
    corpus = [prog, nudge("Cube2", 0.2), nudge("Cube3", -0.1), [Call("release_object", {})]]
    paper = encode_corpus(corpus, STORE, Encoding(None))
    seq = encode_corpus(corpus, STORE, Encoding(TERMINATOR))
    for i, text in enumerate(paper.texts):  # the paper's form is the program as written
        assert written_cost(paper.originals[paper.where[i]]) == stitch_cost(text)
    for i, text in enumerate(seq.texts):  # the terminator and its `then` cost 202 in every program
        assert written_cost(seq.originals[seq.where[i]]) == stitch_cost(text) - 202
    assert written_cost([Call("release_object", {})]) == 100  # a lone symbol, as Stitch counts it
    result = learn_with_settings(corpus, STORE, "sequence")
    before, after = result.written
    assert before == sum(written_cost(p) for p in result.originals if p is not None)
    assert after < before and result.written_ratio == before / after
    # a macro call costs its function and the arguments it passes
    call = next(c for p in result.programs if p for c in p if result.macro(c.function))
    assert written_cost([call]) == 101 * (1 + len(call.args)) - 1
