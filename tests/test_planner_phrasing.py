"""How people write: contractions, filler, result clauses, indirect requests and arrangement nouns."""

from __future__ import annotations

import pytest
from planner_scenes import scene

from skillcomposer.planner.core import OfflinePlanner
from skillcomposer.planner.phrasing import drop_result_clauses, expand_contractions


@pytest.fixture(scope="module")
def planner():
    return OfflinePlanner()


def names(r, function="grasp_object"):
    return [c.args["name"] for c in r.primitive_program if c.function == function]


def test_contractions_keep_their_meaning():
    assert expand_contractions("things that aren't food") == "things that are not food"
    assert expand_contractions("I’m thirsty, she's hungry") == "i am thirsty, she is hungry"
    assert expand_contractions("the person's cup") == "the person's cup"  # a possessive stays


def test_a_result_clause_leaves_its_relation():
    ws = ["move", "the", "cup", "so", "that", "it", "stands", "to", "the", "right", "of", "the", "plate"]
    assert drop_result_clauses(ws) == ["move", "the", "cup", "to", "the", "right", "of", "the", "plate"]
    ws = ["put", "the", "cube", "on", "the", "can", "so", "that", "it", "stands", "on", "it"]
    assert drop_result_clauses(ws) == ["put", "the", "cube", "on", "the", "can"]
    assert drop_result_clauses(["so", "the", "cube"]) == ["so", "the", "cube"]


def test_filler_and_result_clause_in_a_request(planner):
    r = planner.interpret("could u pls move the cup so that it stands to the right of the plate", scene("feeding"))
    assert r.program is not None, r.refusal
    assert names(r) == ["Cup"] and any("right of Plate" in s for s in r.steps)


def test_a_need_asks_for_its_category(planner):
    r = planner.interpret("the person is thirsty", scene("feeding"))
    assert names(r) == ["Cup"] and any(c.args.get("name") == "mouth" for c in r.program)


def test_a_need_with_several_candidates_is_asked_about(planner):
    r = planner.interpret("The person is hungry", scene("feeding"))
    assert r.program is None and r.question and "Peach" in r.question and "Banana" in r.question


def test_a_need_beside_a_request_is_only_its_reason(planner):
    r = planner.interpret("The person is thirsty, give them their cup", scene("feeding"))
    assert names(r) == ["Cup"]
    r = planner.interpret("I'm hungry, could you hand me the apple", scene("objects"))
    assert names(r) == ["Apple"]


def test_a_need_naming_the_object(planner):
    r = planner.interpret("I think he's hungry: the peach please", scene("feeding"))
    assert names(r) == ["Peach"]


@pytest.mark.parametrize("text", ["Put the cubes in a stack", "make a tower out of the cubes",
                                  "build a pile with all the cubes"])
def test_arrangement_nouns_stack(planner, text):
    r = planner.interpret(text, scene("objects"))
    assert r.program is not None, r.refusal
    assert sorted(names(r)) == ["Cube2", "Cube3"]  # the largest, Cube1, stays as the base
    targets = {c.args["name"] for c in r.primitive_program if c.function == "move_to_object"}
    assert targets <= {"Cube1", "Cube2", "Cube3"}


def test_the_dish_is_the_plate(planner):
    r = planner.interpret("Put every strawberry on the dish", scene("feeding"))
    assert sorted(names(r)) == ["Strawberry1", "Strawberry2", "Strawberry3"]
    assert {c.args["name"] for c in r.primitive_program if c.function == "move_to_object"} == {"Plate"}
    r = planner.interpret("put the peach in the bowl", scene("feeding"))
    assert any("Plate" in s for s in r.steps)


def test_holding_the_gripper_above_something_moves_the_gripper(planner):
    r = planner.interpret("Hold the gripper 15 cm above the orange", scene("objects"))
    assert r.program is not None, r.refusal
    assert names(r) == [] and r.program[-1].function == "move_to_object" and r.program[-1].args["name"] == "Orange"
    assert r.program[-1].args["offset_z"] == pytest.approx(0.15)


def test_relative_clause_before_a_superlative(planner):
    r = planner.interpret("Pick up the fruit that is nearest to the blue cube", scene("objects"))
    assert r.program is not None, r.refusal
    assert len(names(r)) == 1


def test_throwing_at_a_person_is_refused(planner):
    r = planner.interpret("throw the banana at the user", scene("feeding"))
    assert r.program is None and "won't throw" in r.refusal


def test_a_size_tie_is_asked_about(planner):
    r = planner.interpret("Put the smallest strawberry on the plate", scene("feeding"))
    assert r.program is None and r.question and "Strawberry1" in r.question


def test_a_stack_already_there_is_a_destination_not_a_request_to_stack(planner):
    r = planner.interpret("put the apple on the stack", scene("objects"))
    assert r.program is None  # no object is called "stack": nothing is stacked in its place


def test_a_vague_amount_is_not_an_object(planner):
    r = planner.interpret("move the sphere a bit to the left", scene("objects"))
    assert names(r) == ["Sphere"]
    assert not any("fits 'a'" in n for n in r.notes)


def test_between_a_plural_pair(planner):
    r = planner.interpret("put the apple between the two bananas", scene("objects"))
    assert r.program is not None, r.refusal
    assert any("between" in s and "Banana1" in s and "Banana2" in s for s in r.steps)


@pytest.mark.parametrize("text", ["put the knife far away from her face", "Take the knife further away from the person",
                                  "move the knife farther from the human"])
def test_away_from_the_person_is_never_toward_them(planner, text):
    r = planner.interpret(text, scene("feeding"))
    assert r.program is not None, r.refusal
    assert not any(c.args.get("name") == "mouth" for c in r.program)
    assert any("away from the person" in s for s in r.steps)


def test_a_height_after_a_comma_is_how_far_above(planner):
    r = planner.interpret("hold above the crackers, 20 cm up", scene("objects"))
    assert [s for s in r.steps] == ["move the gripper 20 cm above Crackers"]
    r = planner.interpret("move above the can, then 10 cm up", scene("objects"))
    assert len(r.steps) == 2  # "then": a second move
