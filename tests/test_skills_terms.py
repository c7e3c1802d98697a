"""Programs as Stitch terms: the shared s-expression format plus the learner's terminator and costs."""

import pytest

from skillcomposer.program.model import Call
from skillcomposer.program.schemas import FunctionSchema, SchemaStore
from skillcomposer.skills.terms import EncodingError, encode_program, format_term, is_var, stitch_cost

STORE = SchemaStore()


def test_programs_end_in_the_terminator_and_come_back_with_defaults_filled():
    term, filled = encode_program([Call("grasp_object", {"name": "Cube1"}), Call("release_object", {})], STORE, "END")
    assert format_term(term) == "(then (grasp_object s:Cube1 n:0.15) (then (release_object b:false n:0.1) END))"
    assert filled == [Call("grasp_object", {"name": "Cube1", "lift_height": 0.15}),
                      Call("release_object", {"lift_before_release": False, "lift_height": 0.1})]
    term, _ = encode_program([Call("grasp_object", {"name": "Cube1"})], STORE, None)
    assert format_term(term) == "(grasp_object s:Cube1 n:0.15)"


def test_nullary_calls_are_bare_symbols_as_stitch_prints_them():
    store = SchemaStore([FunctionSchema("home", "", ())])
    term, _ = encode_program([Call("home"), Call("home")], store, "END")
    assert format_term(term) == "(then home (then home END))"


@pytest.mark.parametrize("program, message", [
    ([], "empty"),
    ([Call("fly", {})], "fly"),
    ([Call("grasp_object", {})], "name"),
    ([Call("grasp_object", {"name": "a", "speed": 1})], "speed"),
])
def test_programs_that_cannot_be_terms_say_why(program, message):
    with pytest.raises(EncodingError, match=message):
        encode_program(program, STORE, "END")


def test_macros_must_be_expanded_first():
    from skillcomposer.program.model import ParamRef
    from skillcomposer.program.schemas import MacroDef

    m = FunctionSchema("m", "", (), "macro", MacroDef((Call("grasp_object", {"name": ParamRef("n")}),)))
    with pytest.raises(EncodingError, match="macro"):
        encode_program([Call("m", {})], STORE.with_macros([m]), "END")


def test_variables_and_costs():
    assert is_var("#0") and is_var("#12") and not is_var("#") and not is_var("s:#1")
    assert stitch_cost("x") == 100 and stitch_cost("(f a b)") == 302
