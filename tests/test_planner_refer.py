"""Referring expressions resolved against hand-written get_info fixtures."""

from __future__ import annotations

import pytest
from planner_scenes import scene

from skillcomposer.planner.core import OfflinePlanner


@pytest.fixture(scope="module")
def planner():
    return OfflinePlanner()


def grasped(planner, text, env="objects"):
    r = planner.interpret(text, scene(env))
    assert r.refusal is None, r.refusal
    return [c.args["name"] for c in r.program if c.function == "grasp_object"], r


@pytest.mark.parametrize("text,name", [
    ("Grab the green cube", "Cube3"),
    ("Grab the medium-sized cube", "Cube2"),
    ("Grab the cylindrical object", "Can"),
    ("Pick up the biggest cube", "Cube1"),
    ("pick up the smallest cube", "Cube3"),
    ("take the leftmost fruit", "Orange"),
    ("grab the rightmost banana", "Banana1"),
    ("grab the banana farthest from me", "Banana1"),
    ("grab the banana closest to me", "Banana2"),
    ("Pick up closest food item to the red cube", "Apple"),
    ("pick up Cube2", "Cube2"),
    ("grab banana 1", "Banana1"),
    ("grab the blue cylinder", "Can"),
    ("grab the red ball", "Apple"),
])
def test_single_referents(planner, text, name):
    assert grasped(planner, text)[0] == [name]


def test_plural_all(planner):
    names, _ = grasped(planner, "Put all yellow fruits onto the plate", "feeding")
    assert sorted(names) == ["Banana", "Peach"]


def test_category_and_filter(planner):
    names, _ = grasped(planner, "Remove the non-food items on the table")
    assert sorted(names) == ["Can", "Cube1", "Cube2", "Cube3", "Sphere"]


@pytest.mark.parametrize("text", [
    "Take everything that is not food off the table",
    "Get rid of all the objects that aren't food",
    "Remove the things which are not food",
    "Remove everything except food",
    "Remove all items other than the food",
])
def test_a_negated_relative_clause_leaves_its_objects_out(planner, text):
    names, _ = grasped(planner, text)
    assert sorted(names) == ["Can", "Cube1", "Cube2", "Cube3", "Sphere"]


def test_an_exception_list_leaves_out_each_named_object(planner):
    names, _ = grasped(planner, "Put everything except the banana and the strawberries on the plate", "feeding")
    everything, _ = grasped(planner, "Put everything on the plate", "feeding")
    assert names and "Banana" in everything and any(n.startswith("Strawberry") for n in everything)
    assert sorted(names) == sorted(n for n in everything if n != "Banana" and not n.startswith("Strawberry"))


def test_a_negated_colour_after_the_head(planner):
    names, _ = grasped(planner, "Remove the cubes which are not red")
    assert names and "Cube1" not in names and all(n.startswith("Cube") for n in names)


def test_an_exception_naming_nothing_here_is_refused(planner):
    r = planner.interpret("Remove everything except the torch", scene("objects"))
    assert r.program is None and "torch" in (r.refusal or r.question or "")


def test_an_ambiguous_definite_phrase_is_asked_about(planner):
    r = planner.interpret("Grab the banana", scene("bananas"))
    assert r.program is None and r.question
    assert all(n in r.question for n in ("Banana 1", "Banana 2", "Banana 3")) and "grab the banana" in r.question


def test_indefinite_says_any_would_do(planner):
    names, r = grasped(planner, "Grab a yellow fruit")
    assert names == ["Banana2"] and any(n.startswith("Any of") for n in r.notes)


def test_near_synonym_is_announced(planner):
    _, r = grasped(planner, "Move the glass to the left of the plate", "feeding")
    assert any("no glass" in n and "Cup" in n for n in r.notes)


def test_dangerous_is_the_knife(planner):
    assert grasped(planner, "Move the dangerous item away from the human", "feeding")[0] == ["Knife"]


def test_pronoun_follows_last_mention(planner):
    r = planner.interpret("Pick up the apple and throw it on the ground", scene("objects"))
    assert r.refusal is None and [c.args.get("name") for c in r.program if "name" in c.args] == ["Apple"]


def test_unknown_object_names_what_is_there(planner):
    r = planner.interpret("Pick up the torch", scene("objects"))
    assert r.program is None
    assert r.refusal.startswith("I don't know an object called 'torch'; objects here: Banana1")


def test_unmatched_colour_lists_candidates(planner):
    r = planner.interpret("Grab the purple cube", scene("objects"))
    assert r.program is None and "There is no purple cube here" in r.refusal and "Cube3 (small, green)" in r.refusal


def test_medium_needs_three(planner):
    info = scene("objects")
    info["objects"] = [o for o in info["objects"] if o["name"] != "Cube2"]
    for o in info["objects"]:
        o["size_class"] = None
    r = planner.interpret("Grab the medium-sized cube", info)
    assert r.program is None and "only 2" in r.refusal
