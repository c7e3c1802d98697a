"""S-expressions: exact single-token values, schema-ordered calls, right-nested sequencing, and back."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from program_strategies import STORE, json_values, programs, strict, strict_program

from skillcomposer.program.expand import fill_defaults
from skillcomposer.program.model import Call, ParamRef
from skillcomposer.program.schemas import FunctionSchema, MacroDef
from skillcomposer.program.sexpr import (
    SexprError,
    decode_value,
    encode_value,
    format_sexpr,
    parse_sexpr,
    program_to_sexpr,
    sexpr_to_program,
)

A = Call("grasp_object", {"name": "Cube1", "lift_height": 0.15})
B = Call("release_object", {})
C = Call("get_info", {"name": "Banana 1"})


def test_call_positional_in_schema_order_with_defaults():
    call = Call("move_to_object", {"duration": 3, "name": "Plate"})
    assert program_to_sexpr([call], STORE) == "(move_to_object s:Plate n:0.0 n:0.0 n:0.1 i:3)"


def test_sequencing_is_right_nested():
    assert program_to_sexpr([A, B, C], STORE) == (
        "(then (grasp_object s:Cube1 n:0.15) (then (release_object b:false n:0.1) (get_info s:Banana%201)))")


def test_terminator_ends_the_chain():
    assert program_to_sexpr([A], STORE, terminator="END") == "(then (grasp_object s:Cube1 n:0.15) END)"
    text = program_to_sexpr([A, B], STORE, terminator="END")
    assert text.endswith("(then (release_object b:false n:0.1) END))")
    assert sexpr_to_program(text, STORE, terminator="END") == [A, fill_defaults(B, STORE.get("release_object"))]
    assert program_to_sexpr([], STORE, terminator="END") == "END"
    assert sexpr_to_program("END", STORE, terminator="END") == []


def test_terminator_only_at_the_end():
    with pytest.raises(SexprError, match="only end"):
        sexpr_to_program("(then (then (get_info null) END) (get_info null))", STORE, terminator="END")
    with pytest.raises(SexprError, match="unknown function 'END'"):
        sexpr_to_program("(then (get_info null) END)", STORE)
    with pytest.raises(SexprError, match="also a function name"):
        program_to_sexpr([A], STORE, terminator="get_info")


def test_single_call_program_is_just_the_call():
    assert program_to_sexpr([C], STORE) == "(get_info s:Banana%201)"


def test_left_nested_then_is_accepted():
    text = "(then (then (get_info null) (get_info s:a)) (get_info s:b))"
    assert [c.args["name"] for c in sexpr_to_program(text, STORE)] == [None, "a", "b"]


def _store_with_nullary():
    store = STORE.copy()
    store.add(FunctionSchema("wave", "wave", (), kind="macro", macro=MacroDef((Call("get_info", {}),))))
    return store


def test_nullary_calls_are_bare_symbols_and_parens_are_accepted():
    store = _store_with_nullary()
    assert program_to_sexpr([Call("wave", {}), Call("wave", {})], store) == "(then wave wave)"
    assert sexpr_to_program("(then wave (then (wave) END))", store, terminator="END") == [Call("wave", {})] * 2


def test_long_programs_do_not_recurse():
    program = [Call("get_info", {"name": None})] * 5000
    text = program_to_sexpr(program, STORE, terminator="END")
    assert sexpr_to_program(text, STORE, terminator="END") == program
    assert format_sexpr(parse_sexpr(text)) == text


@pytest.mark.parametrize("value, token", [
    (None, "null"), (True, "b:true"), (False, "b:false"), (1, "i:1"), (1.0, "n:1.0"), (-3, "i:-3"),
    (0.5, "n:0.5"), (-1e-05, "n:-1e-05"), (1e16, "n:1e+16"), (-0.0, "n:-0.0"), (math.inf, "n:inf"),
    ("Banana 1", "s:Banana%201"), ("", "s:"), ("#0", "s:%230"), ("$x", "s:%24x"), ("a:b", "s:a%3Ab"),
    ("(x)", "s:%28x%29"), ('say "hi"', "s:say%20%22hi%22"), ("é", "s:%C3%A9"), ("100%", "s:100%25"),
    ([1, 2.0], "j:%5B1%2C2.0%5D"), ({"k": None}, "j:%7B%22k%22%3Anull%7D"), (ParamRef("obj"), "p:obj"),
])
def test_value_tokens(value, token):
    assert encode_value(value) == token
    assert strict(decode_value(token)) == strict(value)


def test_json_five_tenths_and_half_are_one_token():
    # Parsed JSON keeps values, not spellings: 0.50 and 0.5 are the same float, hence the same Stitch symbol.
    assert encode_value(float("0.50")) == encode_value(0.5) == "n:0.5"


def test_nan_round_trips():
    assert math.isnan(decode_value(encode_value(math.nan)))


@pytest.mark.parametrize("token", [
    "n:0.50", "n:1", "i:01", "i:+1", "i:1.0", "b:True", "s:a b", "s:%2x", "s:%2a", "s:%41", "s:a%3a", "s:%FF",
    "x:1", "plain", "j:%5B", "j:1", "NULL", "s:(",
])
def test_non_canonical_or_bad_tokens_are_refused(token):
    with pytest.raises(SexprError):
        decode_value(token)


def test_unencodable_values():
    for bad in (object(), {1, 2}, 10**400, [object()]):
        with pytest.raises(SexprError):
            encode_value(bad)


def test_parse_and_format():
    assert parse_sexpr(" (a (b  c)\n d) ") == ["a", ["b", "c"], "d"]
    assert parse_sexpr("x") == "x"
    assert format_sexpr(["a", ["b", "c"], "d"]) == "(a (b c) d)"
    for bad in ("(a", "a)", "", "(a) (b)", "()", "(a ())"):
        with pytest.raises(SexprError):
            parse_sexpr(bad)
    for bad in (["a b"], [], "", ["(x"], [1]):
        with pytest.raises(SexprError):
            format_sexpr(bad)


@pytest.mark.parametrize("text, match", [
    ("(move_to_position n:0.1 n:0.2)", "missing argument 'z'"),
    ("(grasp_object s:Cube1 n:0.1 n:0.2)", "takes 2 argument"),
    ("(nope s:x)", "unknown function 'nope'"),
    ("(grasp_object (get_info null) n:0.1)", "is an expression, not a value"),
    ("(grasp_object Cube1 n:0.1)", "not a value token"),
    ("(then (get_info null))", "'then' takes two parts"),
    ("(s:x n:1.0)", "expected a call, got the value"),
    ("((get_info null) n:1.0)", "expected a call"),
])
def test_decoding_errors(text, match):
    with pytest.raises(SexprError, match=match):
        sexpr_to_program(text, STORE)


def test_trailing_arguments_with_defaults_may_be_left_out():
    assert sexpr_to_program("(grasp_object s:Cube1)", STORE) == [Call("grasp_object", {"name": "Cube1",
                                                                                        "lift_height": 0.15})]


def test_encoding_errors():
    with pytest.raises(SexprError, match="unknown argument"):
        program_to_sexpr([Call("get_info", {"nme": "x"})], STORE)
    with pytest.raises(SexprError, match="missing and has no default"):
        program_to_sexpr([Call("grasp_object", {})], STORE)
    with pytest.raises(SexprError, match="unknown function"):
        program_to_sexpr([Call("fly", {})], STORE)
    with pytest.raises(SexprError, match="empty program"):
        program_to_sexpr([], STORE)


def _safe_for_stitch(token: str) -> bool:
    return bool(token) and token[0] not in "#$" and not any(c.isspace() or c in "()" for c in token)


@given(json_values)
@settings(max_examples=200, deadline=None)
def test_every_value_is_one_safe_token_and_decodes_exactly(value):
    token = encode_value(value)
    assert _safe_for_stitch(token)
    assert strict(decode_value(token)) == strict(value)
    assert parse_sexpr(f"(f {token})") == ["f", token]


@given(programs(max_size=10), st.sampled_from([None, "END"]))
@settings(max_examples=120, deadline=None)
def test_program_round_trip_is_exact(program, terminator):
    text = program_to_sexpr(program, STORE, terminator=terminator)
    expected = [fill_defaults(c, STORE.get(c.function)) for c in program]
    assert strict_program(sexpr_to_program(text, STORE, terminator=terminator)) == strict_program(expected)
    assert format_sexpr(parse_sexpr(text)) == text
    # and a fully-specified program comes back as itself
    assert program_to_sexpr(expected, STORE, terminator=terminator) == text


def test_stitch_accepts_our_tokens():
    """Real Stitch compresses a corpus full of hostile values without panicking, and its output decodes."""
    stitch = pytest.importorskip("stitch_core")
    names = ["Banana 1", "#0", "$x", "(odd) name", "é", "lam", "100%"]
    corpus = []
    for name in names:
        program = [Call("move_to_object", {"name": name, "offset_z": -1e-05}), Call("grasp_object", {"name": name}),
                   Call("move_to_position", {"x": 0, "y": 0.25, "z": 1.0, "relative": True})]
        corpus.append(program_to_sexpr(program, STORE, terminator="END"))
    result = stitch.compress(corpus, iterations=1, max_arity=3)
    assert result.abstractions, "the repeated structure should be found"
    for text in result.rewritten:
        for token in str(text).replace("(", " ").replace(")", " ").split():
            if ":" in token or token == "null":
                decode_value(token)
