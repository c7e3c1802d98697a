"""Lexical retrieval of the most relevant macros for a request."""

from skillcomposer.program.model import Call, ParamRef
from skillcomposer.program.schemas import FunctionSchema, MacroDef, Param
from skillcomposer.skills.retrieval import RetrievalConfig, score, select, tokens


def macro(name, description, body, prompts=()):
    return FunctionSchema(name, description, (Param("name", "string", required=True),), "macro",
                          MacroDef(tuple(body), {"prompts": list(prompts)}))


MACROS = [
    macro("place_object_on_plate", "Pick up an object and place it on the plate.",
          [Call("grasp_object", {"name": ParamRef("name")}), Call("move_to_object", {"name": "Plate"})]),
    macro("hand_object_to_user", "Pick up an object and bring it to the user.",
          [Call("grasp_object", {"name": ParamRef("name")}), Call("move_to_object", {"name": "mouth"})],
          ["feed the banana to the person"]),
    macro("move_above_object", "Move the gripper above an object.",
          [Call("move_to_object", {"name": ParamRef("name")})]),
]


def test_tokens_are_lowercase_words_lightly_stemmed():
    assert tokens("Put the Bananas on plates!") == ["put", "the", "banana", "on", "plate"]


def test_within_budget_everything_comes_back_in_library_order():
    assert select("anything", MACROS, RetrievalConfig(budget=3)) == MACROS


def test_beyond_budget_the_best_matches_come_back():
    assert [m.name for m in select("put the cup on the plate", MACROS, RetrievalConfig(budget=1))] == \
        ["place_object_on_plate"]
    assert [m.name for m in select("feed the person", MACROS, RetrievalConfig(budget=1))] == \
        ["hand_object_to_user"]
    assert select("feed the person", MACROS, RetrievalConfig(budget=1, use_prompts=False))[0].name != \
        "place_object_on_plate"


def test_ties_go_to_the_most_used():
    picked = select("zzz", MACROS, RetrievalConfig(budget=1), usage={"move_above_object": 5})
    assert [m.name for m in picked] == ["move_above_object"]
    assert score("zzz", MACROS) == [0.0, 0.0, 0.0]
