import pytest
from program_strategies import FACTS, STORE

from skillcomposer.program.describe import describe_call, describe_program, kind_of
from skillcomposer.program.model import Call, ParamRef


def test_describe_call():
    assert describe_call(Call("grasp_object", {"name": "Cube1", "lift_height": 0.15})) == \
        "grasp_object(name='Cube1', lift_height=0.15)"
    assert describe_call(Call("move_to_position", {"x": 1e-05, "relative": True, "z": None})) == \
        "move_to_position(x=1e-05, relative=true, z=null)"
    assert describe_call(Call("m", {"obj": ParamRef("obj"), "v": [1, {"k": "a b"}]})) == "m(obj=<obj>, v=[1, {'k': 'a b'}])"


def test_describe_program():
    program = [Call("get_info", {}), Call("release_object", {})]
    assert describe_program(program) == "1. get_info()\n2. release_object()"
    assert describe_program(program, numbered=False) == "get_info()\nrelease_object()"
    assert describe_program([]) == "(empty program)"


@pytest.mark.parametrize("value, words", [
    (None, "null"), (True, "the boolean true"), (42, "the number 42"), (2.5, "the number 2.5"),
    (10**40, "an integer of 133 bits"), ("x" * 50, "the string " + repr("x" * 40)), ([1], "a list of 1 item"),
    ([1, 2], "a list of 2 items"), ({}, "an empty object"), ({"a": 1}, "an object with keys 'a'"),
])
def test_kind_of_words_a_value(value, words):
    assert kind_of(value) == words


def test_the_parser_and_the_validator_word_a_wrong_value_alike():
    from skillcomposer.program.parse import parse_program
    from skillcomposer.program.validate import validate

    parsed = parse_program('[{"function": "get_info", "args": [1, 2]}]')
    checked = validate([Call("get_info", [1, 2])], STORE, FACTS)
    assert "got a list of 2 items" in parsed.error
    assert "got a list of 2 items" in checked[0].message
