"""Tagging and clause frames: sentence structure, not scene grounding."""

from __future__ import annotations

import pytest
from planner_scenes import scene

from skillcomposer.planner.frames import parse
from skillcomposer.planner.lexicon import Lexicon, words
from skillcomposer.planner.scene import Scene
from skillcomposer.planner.tokens import tag


@pytest.fixture(scope="module")
def lex():
    return Lexicon.load()


def clauses(lex, text, env="objects"):
    return parse(tag(text, lex, Scene.from_info(scene(env))))


def test_words_split_units_and_possessives():
    assert words("Move it 20cm, then the user's mouth") == ["move", "it", "20", "cm", ",", "then", "the", "user",
                                                           "'s", "mouth"]


def test_yaml_booleans_do_not_leak_into_the_lexicon(lex):
    # YAML 1.1 reads a bare `on` as true; the lexicon must keep it a word
    assert any(r.kind == "rel" and r.value == "on" for r in lex.phrases[("on",)])


def test_sequence_markers_split_clauses(lex):
    cs = clauses(lex, "Pick up the sphere, move it to the right 50cm, then release it")
    assert [c.verb for c in cs] == ["pick", "move", "release"]
    assert cs[1].dirs == ["right"] and cs[1].distance == pytest.approx(0.5)
    assert cs[1].objects[0].head == ("pron", "singular")


def test_and_between_nouns_is_not_a_clause_break(lex):
    cs = clauses(lex, "Put the peach and banana on the plate, then feed the banana to the user", "feeding")
    assert len(cs) == 2
    assert [np.head[1].lower() for np in cs[0].objects] == ["peach", "banana"]
    assert cs[0].dests[0].rel == "on"


def test_verbless_clause_inherits_verb_and_destination_flows_back(lex):
    cs = clauses(lex, "Feed the peach first and then the banana to the user", "feeding")
    assert [c.verb for c in cs] == ["feed", "feed"]
    assert cs[0].dests and cs[0].dests[0].place == "user"


def test_comma_separated_gripper_moves_inherit_the_gripper(lex):
    cs = clauses(lex, "Move the gripper down and to the right by 20cm, down and to the left by 20cm")
    assert all(c.gripper for c in cs)
    assert cs[0].dirs == ["down", "right"] and cs[1].dirs == ["down", "left"]
    assert cs[1].distance == pytest.approx(0.2)


@pytest.mark.parametrize("text,value", [("move it 5 inches left", 0.127), ("move it 1.5 m left", 1.5),
                                        ("move it 30 mm left", 0.03), ("move it ten centimetres left", 0.10)])
def test_units(lex, text, value):
    assert clauses(lex, text)[0].distance == pytest.approx(value)


def test_superlative_landmark_after_the_head(lex):
    c = clauses(lex, "Pick up closest food item to the red cube")[0]
    key, landmark = c.objects[0].supers[0]
    assert key == "closest" and landmark.colors == ["red"] and not c.dests


def test_post_head_superlative(lex):
    c = clauses(lex, "Feed the strawberry closest to the ham to the user", "feeding")[0]
    np = c.objects[0]
    assert np.supers[0][0] == "closest" and np.supers[0][1].head[1].lower() == "ham"
    assert c.dests[0].place == "user"


def test_location_phrase_becomes_a_filter(lex):
    c = clauses(lex, "Feed all the food on the table to the user", "feeding")[0]
    assert c.objects[0].filters == [("on", "table")] and c.dests[0].place == "user"


def test_negated_category(lex):
    c = clauses(lex, "Remove the non-food items on the table")[0]
    assert c.objects[0].neg_categories == ["food"] and c.verb == "clear"


def test_goal_before_by_clause_is_dropped(lex):
    cs = clauses(lex, "Make a small snack by placing bread, ham, and a strawberry on the plate", "feeding")
    assert len(cs) == 1 and cs[0].verb == "place" and cs[0].goal
    assert [np.head[1].lower() for np in cs[0].objects] == ["bread", "ham", "strawberry"]


def test_partitive_counts(lex):
    np = clauses(lex, "take one of the yellow fruits")[0].objects[0]
    assert np.count == 1 and np.colors == ["yellow"]


def test_unsupported_verb_is_recorded(lex):
    cs = clauses(lex, "Put the peach on the plate and use the knife to cut it", "feeding")
    assert "cut" in cs[-1].unsupported
