from skillcomposer.program.describe import describe_call, describe_program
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
