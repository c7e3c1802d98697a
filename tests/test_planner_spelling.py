"""Spelling correction: misspelt words become the known word meant, ties are asked about, real words stay."""

from __future__ import annotations

import pytest
from planner_scenes import scene

from skillcomposer.planner.core import OfflinePlanner
from skillcomposer.planner.spelling import Speller

VOCAB = {"the", "green", "grey", "cube", "stack", "one", "right", "no", "not", "now", "non", "orange", "fork"}


@pytest.fixture(scope="module")
def planner():
    return OfflinePlanner()


@pytest.mark.parametrize("typo,word", [("teh", "the"), ("stakc", "stack"), ("rigth", "right"), ("frok", "fork"),
                                       ("oragne", "orange"), ("cubee", "cube")])
def test_one_edit_or_a_swap_is_corrected(typo, word):
    assert Speller(VOCAB, set()).correct(typo).best == word


def test_a_scene_word_wins_a_tie():
    assert Speller(VOCAB, {"green"}).correct("gren").best == "green"
    assert Speller(VOCAB, {"grey"}).correct("gren").best == "grey"
    tie = Speller(VOCAB | {"lift", "left"}, set()).correct("loft")
    assert tie.best is None and set(tie.tied) == {"lift", "left"}


def test_real_words_are_not_bent_into_others():
    from skillcomposer.planner.spelling import common_english
    sp = Speller(VOCAB, set(), real_words=common_english(3_000_000))
    assert sp.correct("once").best is None  # not "one"
    assert Speller(VOCAB | {"other"}, set()).correct("othr").best == "other"  # a dropped letter
    assert sp.correct("nor") == sp.correct("nor") and sp.correct("nor").best is None
    assert sp.correct("nor").tied == ()  # four candidates: no guess and no question
    assert sp.correct("pineapple").best is None
    assert sp.correct("xy").best is None  # too short to correct


def test_corrections_are_announced(planner):
    r = planner.interpret("grab teh big red cube pls", scene("objects"))
    assert r.program is not None and r.program[0].args["name"] == "Cube1"
    assert any("'teh' as 'the'" in n for n in r.notes)


def test_an_ambiguous_correction_is_a_question(planner):
    r = planner.interpret("move the red cube 10 cm loft", scene("objects"))
    assert r.program is None and r.question and "'left'" in r.question and "'lift'" in r.question


def test_common_english_words_are_real_words_not_typos(planner):
    from skillcomposer.planner.spelling import common_english
    real = common_english(3_000_000)
    assert {"mum", "once", "lady", "soda"} <= real and "teh" not in real and "gren" not in real
    sp = Speller(VOCAB | {"mug"}, set(), real_words=real)
    assert sp.correct("mum").best is None and sp.correct("teh").best == "the"
    r = planner.interpret("my mum is hungry, give her a peach", scene("feeding"))
    assert r.program is not None and not any("'mum'" in n for n in r.notes)
