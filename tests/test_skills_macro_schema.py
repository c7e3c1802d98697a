"""Macro schemas: parameters traced to primitive arguments; the documentation step and its fallbacks."""

from skillcomposer.core.roles import MacroDoc
from skillcomposer.program.model import Call
from skillcomposer.program.schemas import SchemaStore
from skillcomposer.skills.learner import learn
from skillcomposer.skills.macro_schema import Known, draft_schema, name_macros

STORE = SchemaStore()


def corpus():
    out = []
    for i, (obj, dest) in enumerate([("Cube1", "Plate"), ("Cube2", "Bowl"), ("Cube3", "Bowl"), ("Can", "Plate")]):
        out.append([Call("move_to_object", {"name": obj}), Call("grasp_object", {"name": obj, "lift_height": 0.1 * i}),
                    Call("move_to_object", {"name": dest, "offset_z": 0.05}), Call("release_object", {})])
    return out


class FakeDocumenter:
    """A stand-in for an LLM documenter: returns scripted answers and counts calls."""

    label = "fake"

    def __init__(self, answers):
        self.answers = list(answers)
        self.requests = []

    def document(self, request):
        self.requests.append(request)
        a = self.answers.pop(0)
        if isinstance(a, Exception):
            raise a
        return a


def test_params_trace_to_primitive_arguments_with_types_defaults_and_descriptions():
    m = learn(corpus(), STORE, "sequence").macros[0]
    s = draft_schema(m, STORE, "skill")
    assert s.kind == "macro" and s.macro.body == m.body
    p = {x.name: x for x in s.params}
    assert set(p) == {"name", "lift_height", "name_2"}
    assert p["name"].required and p["name"].type == "string"
    assert p["name"].description == STORE.get("move_to_object").param("name").description
    assert not p["lift_height"].required and p["lift_height"].default == 0.15  # inherited default: optional
    assert s.macro.source["slots"]["name"] == [[0, "name"], [1, "name"]]
    # required first (a signature then reads as a call can be written), each group in the body's order
    assert [x.name for x in s.params] == ["name", "name_2", "lift_height"]


def test_documenter_answer_is_used_and_gets_examples_and_taken_names():
    r = learn(corpus(), STORE, "sequence")
    doc = FakeDocumenter([MacroDoc("carry_item", "Carry an item somewhere.", {"name": "What to carry."})])
    [(s, origin)] = name_macros(r.macros[:1], STORE, doc, {}, {"other"}, ["p0", "p1", "p2", "p3"], r.originals)
    assert (s.name, origin, s.description) == ("carry_item", "documenter", "Carry an item somewhere.")
    assert s.param("name").description == "What to carry."
    req = doc.requests[0]
    assert "other" in req.taken_names and "grasp_object" in req.taken_names
    assert req.examples and req.examples[0].prompt.startswith("p")


def test_bad_or_failing_documentation_falls_back_to_derived_names():
    r = learn(corpus(), STORE, "sequence")
    bad = [MacroDoc("Not Snake", "", {}), RuntimeError("model down"), MacroDoc("grasp_object", "x", {}), "junk"]
    for answer in bad:
        [(s, origin)] = name_macros(r.macros[:1], STORE, FakeDocumenter([answer]), {}, set(), [], r.originals)
        assert origin == "fallback"
        assert s.name == "pick_and_place_object" and s.description
    [(s, _)] = name_macros(r.macros[:1], STORE, FakeDocumenter([MacroDoc("Bad!", "Kept text.", {})]), {}, set(),
                           [], r.originals)
    assert s.name == "pick_and_place_object" and s.description == "Kept text."


def two_macro_corpus():
    def pp(obj, dest):
        return [Call("move_to_object", {"name": obj}), Call("grasp_object", {"name": obj}),
                Call("move_to_object", {"name": dest}), Call("release_object", {})]
    return [pp("Cube1", "Plate"), pp("Cube2", "Bowl"), [Call("get_info")] + pp("Cube3", "Plate") +
            [Call("move_to_position", {"x": 0, "y": 0, "z": 0.2, "relative": True})], pp("Banana1", "Plate")]


def test_names_never_collide_and_known_bodies_keep_their_docs_without_a_call():
    r = learn(two_macro_corpus(), STORE, "sequence")
    assert len(r.macros) >= 2
    doc = FakeDocumenter([MacroDoc("same", "a", {}), MacroDoc("same", "b", {})] * 3)
    named = name_macros(r.macros, STORE, doc, {}, set(), [], r.originals)
    names = [s.name for s, _ in named]
    assert len(set(names)) == len(names) and not set(names) & set(STORE.names)
    known = {r.macros[0].key: Known("my_name", "My docs.", {"name": "Thing."})}
    doc2 = FakeDocumenter([MacroDoc("fresh", "f", {})] * 5)
    named2 = name_macros(r.macros, STORE, doc2, known, set(), [], r.originals)
    assert named2[0][0].name == "my_name" and named2[0][1] == "known"
    assert named2[0][0].param("name").description == "Thing."
    assert len(doc2.requests) == len(r.macros) - 1
