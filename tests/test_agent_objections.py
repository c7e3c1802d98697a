"""The evaluator policy's reading of objections: a premise the checks disproved is recognised, a complaint about
meaning (wrong object, wrong place, missing step) is not."""

import pytest

from skillcomposer.agent.objections import Progress, contradiction, load_policy, program_key
from skillcomposer.program.model import Call
from skillcomposer.program.schemas import SchemaStore

INFO = {"objects": [
    {"name": "Cube3", "color": "green", "shape": "cube"},
    {"name": "Can", "color": "blue", "shape": "cylinder"},
    {"name": "Plate", "color": "white", "shape": "plate"},
], "gripper": {"holding": None}}
GRASP = [Call("grasp_object", {"name": "Cube3"})]
PLACE = [Call("grasp_object", {"name": "Cube3"}), Call("move_to_object", {"name": "Plate"}),
         Call("release_object", {})]
STORE = SchemaStore()


@pytest.mark.parametrize("text", [
    "There is no object with the name Cube3.",
    "cube3 does not exist in the scene",
    "The green cube is not in the scene, so the program is wrong.",
    "grasp_object is not a valid function.",
    "Unknown object 'Cube3'.",
])
def test_false_claims_about_names_are_recognised(text):
    c = contradiction(text, GRASP, INFO, STORE, dry_run_ok=True)
    assert c is not None and c.kind == "names"


@pytest.mark.parametrize("text", [
    "there is no object with that name",  # issue 16's Qwen2.5-Coder-1.5B evaluator, word for word
    "That name does not exist.",
])
def test_false_claims_about_the_programs_own_names_are_recognised(text):
    assert contradiction(text, GRASP, INFO, STORE, dry_run_ok=None).kind == "program_names"


@pytest.mark.parametrize("text", [
    "The cube is out of reach of the arm.",
    "The robot cannot reach the plate.",
])
def test_reach_claims_need_a_dry_run_that_passed(text):
    assert contradiction(text, PLACE, INFO, STORE, dry_run_ok=True).kind == "reach"
    assert contradiction(text, PLACE, INFO, STORE, dry_run_ok=None) is None  # no dry run: nothing settled it


def test_held_claims_only_for_a_program_that_makes_the_call():
    assert contradiction("It releases the object without grasping it first.", PLACE, INFO, STORE, True) is not None
    assert contradiction("The gripper is already holding something.", GRASP, INFO, STORE, True).kind == "held_full"
    moves = [Call("move_to_object", {"name": "Cube3"})]
    assert contradiction("It releases nothing; the gripper is already holding something.", moves, INFO, STORE,
                         True) is None


@pytest.mark.parametrize("text", [
    "The user asked for the blue ball, which is not in the scene.",  # true: no ball here
    "The program grasps Cube3 but the user wanted it placed on the Plate.",
    "It moves the cube too far to the right.",
    "The program does not release the cube on the plate; add release_object.",
    "The can should go to the left, not the right.",  # 'can' the verb/noun is not the object Can
    "It should stack them more gently.",
])
def test_complaints_about_meaning_are_not_dismissed(text):
    assert contradiction(text, PLACE, INFO, STORE, dry_run_ok=True) is None


def test_policies_from_the_data_file():
    strict, lenient = load_policy("strict"), load_policy("lenient")
    assert strict.strict and not strict.dismiss_contradicted and not strict.stop_on_repeat
    assert not lenient.strict and lenient.objection_rounds == 1 and lenient.stop_on_repeat
    with pytest.raises(ValueError, match="unknown evaluator policy"):
        load_policy("sloppy")


def test_rounds_are_bounded_under_lenient_only():
    lenient, strict = Progress(load_policy("lenient")), Progress(load_policy("strict"))
    picky = "It should be done more gently."
    assert [lenient.judge(picky, GRASP, INFO, STORE, True)[0] for _ in range(3)] == [
        "sent_back", "overruled", "overruled"]
    assert {strict.judge("There is no Cube3 in the scene.", GRASP, INFO, STORE, True)[0] for _ in range(3)} == {
        "sent_back"}


def test_program_key_ignores_argument_order_and_spacing():
    a = [Call("move_to_position", {"x": 0.1, "y": 0.2, "z": 0.9})]
    b = [Call("move_to_position", {"z": 0.9, "x": 0.1, "y": 0.2})]
    assert program_key(a, "") == program_key(b, "x") != program_key(GRASP, "")
    assert program_key(None, "a  b\n") == program_key(None, "a b")
