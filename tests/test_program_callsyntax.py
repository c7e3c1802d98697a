"""Call-line programs (`grasp_object(name='Cube1')`): read exactly, and never out of prose."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from program_strategies import programs, strict_program

from skillcomposer.program.callsyntax import parse_call_lines
from skillcomposer.program.describe import describe_program
from skillcomposer.program.model import Call
from skillcomposer.program.parse import parse_program


def test_lines_numbering_fences_and_literals():
    text = ("Plan:\n```python\n1. get_info()\n2. move_to_position(x=-1e-05, y=1, z=1.0, relative=True);\n"
            "3. release_object(lift_before_release=false, lift_height=0.1)\n```\n")
    assert parse_call_lines(text) == [
        Call("get_info", {}), Call("move_to_position", {"x": -1e-05, "y": 1, "z": 1.0, "relative": True}),
        Call("release_object", {"lift_before_release": False, "lift_height": 0.1})]
    assert parse_program(text).form == "call-lines"


def test_strings_lists_and_dicts():
    (call,) = parse_call_lines(r"""f(a='it\'s "x"', b="é\n", c=[1, {'k': None}], d=-inf, e='\x85\u2028')""")
    assert call.args == {"a": 'it\'s "x"', "b": "é\n", "c": [1, {"k": None}], "d": -math.inf, "e": "\x85\u2028"}


@pytest.mark.parametrize("text", [
    "I could call grasp_object(name='Apple') but there is none.",
    "grasp_object(name='Cube1')\nthen lift it",
    "robot.grasp_object(name='Cube1')",
    "grasp_object('Cube1')",
    "grasp_object(name=Cube1)",
    "grasp_object(name='Cube1', name='Cube2')",
    "grasp_object(name='Cube1'",
    "f(x=1_000)",
    "f(x=0x10)",
    "f(x='\\q')",
    "f(x=" + "[" * 100 + "]" * 100 + ")",
    "",
])
def test_not_call_lines(text):
    assert parse_call_lines(text) is None


def test_json_inside_a_string_argument_is_not_the_program():
    assert parse_program("""get_info(name='[{"function": "release_object"}]')""").program == [
        Call("get_info", {"name": '[{"function": "release_object"}]'})]


@given(programs(max_size=6))
@settings(max_examples=150, deadline=None)
def test_what_users_are_shown_reads_back_exactly(program):
    for numbered in (True, False):
        result = parse_program(describe_program(program, numbered=numbered))
        assert result.error is None and result.form == "call-lines", result
        assert strict_program(result.program) == strict_program(program)
