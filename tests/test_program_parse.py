"""The forgiving program reader: every form models write, precise errors, and no crash on hostile input."""

from __future__ import annotations

import csv
import json
from pathlib import Path
from types import SimpleNamespace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from program_strategies import json_values, programs, strict_program

from skillcomposer.program.model import Call
from skillcomposer.program.parse import MAX_DEPTH, MAX_TEXT_CHARS, parse_program, program_to_text

REFERENCE = Path(__file__).resolve().parents[2] / "shared" / "reference"
GRASP = Call("grasp_object", {"name": "Cube1", "lift_height": 0.2})
INFO = Call("get_info", {})


def ok(raw):
    result = parse_program(raw)
    assert result.error is None, result.error
    return result.program


def err(raw) -> str:
    result = parse_program(raw)
    assert result.program is None and result.error, result
    return result.error


# ------------------------------------------------------------------ forms


def test_json_array():
    assert ok('[{"function": "grasp_object", "args": {"name": "Cube1", "lift_height": 0.2}}]') == [GRASP]


@pytest.mark.parametrize("key", ["steps", "program", "calls", "plan"])
def test_wrapper_objects(key):
    text = json.dumps({key: [{"function": "get_info", "args": {}}, GRASP.to_json()]})
    assert ok(text) == [INFO, GRASP]


def test_single_call_object():
    assert ok('{"function": "get_info"}') == [INFO]


def test_json_lines_with_blank_lines_and_calls_spread_over_lines():
    text = ('{"function": "grasp_object", "args": {\n  "name": "Cube1",\n  "lift_height": 0.2\n}}\n\n'
            '{"function": "get_info", "args": {}}\n')
    result = parse_program(text)
    assert result.program == [GRASP, INFO] and result.form == "json-lines"


def test_fenced_block_with_prose_around_and_prose_brackets():
    text = ("Sure. The cube is at [-0.1, 0.2, 0.8] (see [x, y, z]).\n```json\n"
            '[{"function": "get_info"}, {"function": "grasp_object", "args": {"name": "Cube1", "lift_height": 0.2}}]'
            "\n```\nThat picks {the cube} up.")
    assert ok(text) == [INFO, GRASP]


def test_scene_data_echoed_before_the_program_is_ignored():
    text = ('Objects: [{"name": "Cube1", "position": [0, 0, 1]}]\nPlan:\n'
            '[{"function": "grasp_object", "args": {"name": "Cube1", "lift_height": 0.2}}]')
    assert ok(text) == [GRASP]


@pytest.mark.parametrize("call", [
    {"name": "grasp_object", "arguments": {"name": "Cube1", "lift_height": 0.2}},
    {"name": "grasp_object", "arguments": '{"name": "Cube1", "lift_height": 0.2}'},
    {"function": "grasp_object", "parameters": {"name": "Cube1", "lift_height": 0.2}},
    {"tool": "grasp_object", "params": {"name": "Cube1", "lift_height": 0.2}},
    {"function": "grasp_object", "name": "Cube1", "lift_height": 0.2},  # arguments inline
    {"function": "grasp_object", "name": "Cube1", "lift_height": 0.2, "comment": "pick it"},
    {"grasp_object": {"name": "Cube1", "lift_height": 0.2}},
    {"type": "function", "function": {"name": "grasp_object", "arguments": '{"name": "Cube1", "lift_height": 0.2}'}},
])
def test_key_spellings(call):
    assert ok(json.dumps([call])) == [GRASP]
    assert ok([call]) == [GRASP]  # as a decoded value too


def test_null_or_empty_arguments_mean_none():
    assert ok('[{"function": "get_info", "args": null}, {"name": "get_info", "arguments": ""}]') == [INFO, INFO]


def test_nested_argument_values_are_kept():
    value = {"points": [[0, 1.5], {"a": None}], "flag": True}
    assert ok(json.dumps([{"function": "f", "args": {"v": value}}])) == [Call("f", {"v": value})]


def test_openai_tool_call_objects():
    tool_calls = [
        SimpleNamespace(id="c1", type="function",
                        function=SimpleNamespace(name="grasp_object", arguments='{"name": "Cube1", "lift_height": 0.2}')),
        SimpleNamespace(id="c2", type="function", function=SimpleNamespace(name="get_info", arguments="{}")),
    ]
    result = parse_program(tool_calls)
    assert result.program == [GRASP, INFO] and result.form == "tool_calls"


def test_openai_tool_call_dicts_and_message_wrapper():
    calls = [{"id": "c1", "type": "function", "function": {"name": "get_info", "arguments": "{}"}}]
    assert ok(calls) == [INFO]
    assert ok({"role": "assistant", "tool_calls": calls}) == [INFO]


def test_double_encoded_program_string():
    assert ok(json.dumps(json.dumps([GRASP.to_json()]))) == [GRASP]


def test_bytes_are_read_as_utf8():
    assert ok(b'[{"function": "grasp_object", "args": {"name": "Cube1", "lift_height": 0.2}}]') == [GRASP]


def test_empty_list_is_an_empty_program_for_the_validator_to_reject():
    assert ok("[]") == []


# ------------------------------------------------------------------ errors


def test_prose_only():
    assert err("I cannot see a red cube. Which one do you mean?") == \
        "expected a list of calls; found prose with no JSON"


def test_empty_output():
    assert "empty" in err("   \n")


def test_truncated_json_names_where_it_stops():
    text = '[{"function": "grasp_object", "args": {"name": "Cube1"}},\n {"function": "move_to_object",\n "args": {"na'
    message = err(text)
    assert message.startswith("JSON truncated at line 3 column 13"), message


def test_truncated_output_is_not_salvaged_into_a_shorter_program():
    text = '{"steps": [{"function": "get_info"}, {"function": "grasp_object", "args": {"name": "Cu'
    assert "truncated" in err(text)


def test_truncated_output_after_a_comment_is_not_salvaged_either():
    assert "truncated" in err('[ // the plan\n {"function": "get_info"}, {"function": "get_info"}, {"function": "gr')


def test_call_without_function_name_is_named():
    assert err('[{"function": "get_info"}, {"args": {"name": "Cube1"}}]').startswith("call 2 has no 'function' name")


def test_function_name_of_wrong_type():
    assert "call 1: 'function' must be the function name as a string" in err('[{"function": 3, "args": {}}]')


def test_arguments_not_an_object():
    assert "call 1 (get_info): arguments must be an object" in err('[{"function": "get_info", "args": [1, 2]}]')


def test_arguments_string_not_json():
    message = err([{"name": "grasp_object", "arguments": '{"name": Cube1}'}])
    assert message.startswith("call 1 (grasp_object): its arguments string is not valid JSON (line 1 column 10")


@pytest.mark.parametrize("text, hint", [
    ("[{'function': 'get_info'}]", "double quotes"),
    ('[{"function": "get_info", "args": {"name": "Cube1"}}, {"function": "get_info" "args": {}}]', "delimiter"),
    ('Plan: [{"function": "get_info"}, {"function": grasp_object}]', "Expecting value"),
])
def test_invalid_json_gets_position_and_hint(text, hint):
    message = err(text)
    assert message.startswith("invalid JSON at line 1 column") and hint in message, message


@pytest.mark.parametrize("text, mended", [
    ('[{"function": "get_info", "args": {},},]', "trailing comma"),
    ('[{"function": "release_object", "args": {"lift_before_release": True, "lift_height": 0.1}}]',
     "True written as true"),
    ('[\n  // look first\n  {"function": "get_info"}, /* then */ {"function": "get_info"}\n]', "comment"),
])
def test_unambiguous_json_slips_are_mended(text, mended):
    result = parse_program(text)
    assert result.error is None and mended in result.form, result
    assert all(c.function in ("get_info", "release_object") for c in result.program)


def test_mending_never_touches_strings():
    text = '[{"function": "get_info", "args": {"name": "a,] // True /* x */"},}]'
    assert ok(text) == [Call("get_info", {"name": "a,] // True /* x */"})]


def test_two_programs_are_refused_not_guessed():
    assert "2 separate programs" in err('[{"function": "get_info"}]\nor maybe\n[{"function": "get_info"}]')


def test_json_that_is_not_a_program():
    assert "not one" in err("The cube is at [0.1, 0.2, 0.8].")
    assert err(42) == "expected a list of calls; got the number 42"
    assert err({"x": 1}).startswith("expected a list of calls; got an object")


def test_too_long_and_too_deep_inputs_are_refused_quickly():
    assert "too long" in err(" " * (MAX_TEXT_CHARS + 1))
    assert f"deeper than {MAX_DEPTH}" in err("[" * 200_000)
    assert f"deeper than {MAX_DEPTH}" in err("{" + '"a":[' * 30_000)


def test_many_prose_brackets_stay_linear_and_still_find_the_program():
    text = "[a " * 50_000 + '[{"function": "get_info"}]'
    assert ok(text) == [INFO]


def test_cyclic_and_foreign_values_get_errors():
    cyclic: list = []
    cyclic.append(cyclic)
    assert "nested deeper" in err([{"function": "f", "args": {"x": cyclic}}])
    assert "not a JSON value (set)" in err([{"function": "f", "args": {"x": {1, 2}}}])
    assert "set" in err({1, 2})


@given(st.one_of(st.text(max_size=200), json_values, st.binary(max_size=50)))
@settings(max_examples=300, deadline=None)
def test_never_raises(raw):
    result = parse_program(raw)
    assert (result.program is None) != (result.error is None)


@given(st.text(alphabet='[]{}",:0123456789 \nabcfunctionargs\\', max_size=300))
@settings(max_examples=300, deadline=None)
def test_never_raises_on_bracket_soup(raw):
    result = parse_program(raw)
    assert (result.program is None) != (result.error is None)


# ------------------------------------------------------------------ round trips


def _all_forms(program: list[Call]) -> list:
    items = [c.to_json() for c in program]
    tool_dicts = [{"id": f"c{i}", "type": "function",
                   "function": {"name": c.function, "arguments": json.dumps(c.args)}} for i, c in enumerate(program)]
    tool_objects = [SimpleNamespace(id=f"c{i}", function=SimpleNamespace(name=c.function, arguments=json.dumps(c.args)))
                    for i, c in enumerate(program)]
    return [
        program_to_text(program, "json"),
        program_to_text(program, "json-lines"),
        json.dumps({"steps": items}, indent=2),
        "Here is the program:\n```json\n" + json.dumps(items, indent=2) + "\n```\nDone.",
        items,
        tool_dicts,
        tool_objects,
    ]


@given(programs())
@settings(max_examples=150, deadline=None)
def test_parse_of_serialised_program_is_identity(program):
    for form in _all_forms(program):
        result = parse_program(form)
        assert result.error is None, (result.error, form)
        assert strict_program(result.program) == strict_program(program)


# ------------------------------------------------------------------ the seed's released runs


def _seed_cells():
    runs = REFERENCE / "runs"
    if not runs.is_dir():
        pytest.skip(f"reference runs not found at {runs}")
    cells = []
    for path in sorted(runs.rglob("*.csv")):
        with path.open(newline="", encoding="utf-8") as fh:
            reader = csv.DictReader(fh)
            if "code" not in (reader.fieldnames or []):
                continue
            for row in reader:
                cells.append((path.relative_to(runs), row))
    return cells


def test_every_seed_run_code_cell():
    cells = _seed_cells()
    parsed = failed = 0
    for where, row in cells:
        code = row["code"] or ""
        result = parse_program(code)
        if code.strip().startswith(("{", "[")):
            # JSON lines / a JSON list: must parse, with the number of calls the seed logged.
            assert result.error is None, (where, result.error, code[:200])
            # (the free-form user sessions log a different length for one row, so only eval runs are compared)
            if where.parts[0] != "user" and (row.get("program_length") or "").isdigit():
                assert len(result.program) == int(row["program_length"]), (where, code[:200])
            parsed += 1
        else:  # empty cells and prose answers: a clear error, no program
            assert result.program is None and result.error.startswith("expected a list of calls"), (where, result)
            failed += 1
    assert parsed > 1000 and failed < 100, (parsed, failed)
    print(f"seed code cells: {parsed} parsed, {failed} empty or prose, of {len(cells)}")


def test_a_list_of_calls_passes_through():
    assert ok([GRASP, INFO]) == [GRASP, INFO]
