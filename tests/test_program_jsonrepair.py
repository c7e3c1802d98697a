import json

from hypothesis import given, settings
from program_strategies import json_values

from skillcomposer.program.jsonrepair import repair


def test_repairs():
    assert repair('[1, 2,]') == ("[1, 2]", ["trailing comma"])
    assert repair('{"a": True, "b": None, "c": False}')[0] == '{"a": true, "b": null, "c": false}'
    assert repair('[1, // one\n 2 /* two */]')[0] == "[1, \n 2 ]"
    assert repair('["True,]", TrueX]') == ('["True,]", TrueX]', [])
    assert repair('[1 /* open') == ('[1 /* open', [])


@given(json_values)
@settings(max_examples=100, deadline=None)
def test_valid_json_is_left_alone(value):
    text = json.dumps(value, ensure_ascii=False)
    fixed, notes = repair(text)
    assert json.loads(fixed) == json.loads(text) and (notes == [] or fixed != text)
