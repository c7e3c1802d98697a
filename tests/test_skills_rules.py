"""The learner's rules for general macros: vector completion, no-parameter macros that serve one request, the
generalisation of varying constants, and the documenter's names that must not bake in a parameter's value."""

from skillcomposer.core.roles import DocExample, MacroDoc
from skillcomposer.program.model import Call, ParamRef
from skillcomposer.program.schemas import SchemaStore
from skillcomposer.skills import stitch_backend
from skillcomposer.skills.generalize import _with_variable
from skillcomposer.skills.learner import Rules, learn, learn_with_settings, settings_for, verify
from skillcomposer.skills.macro_schema import document, draft_schema, names_a_parameter_value
from skillcomposer.skills.terms import format_term, parse_term

STORE = SchemaStore()


def place(obj, dx, dz=0.12):
    return [Call("grasp_object", {"name": obj}),
            Call("move_to_object", {"name": "Plate", "offset_x": dx, "offset_y": 0.0, "offset_z": dz}),
            Call("release_object", {})]


def test_vector_components_become_optional_parameters_with_the_constant_as_default():
    corpus = [place("Peach", 0.0, 0.13), place("Banana", -0.06, 0.129)]
    plain = learn(corpus, STORE, "sequence")
    done = learn(corpus, STORE, "sequence", rules=Rules(complete_vectors=True))
    assert plain.ratio == done.ratio  # Stitch's abstraction, and so the figure, is the same
    m = done.macros[0]
    move = next(c for c in m.body if c.function == "move_to_object")
    assert move.args["name"] == "Plate"  # only the vector is completed, not the object
    assert isinstance(move.args["offset_y"], ParamRef)
    opt = next(p for p in m.params if p.name == move.args["offset_y"].name)
    assert opt.optional and opt.default == 0.0
    assert not verify(done)  # calls leave it out and still expand to the original programs
    schema = draft_schema(m, STORE, "skill")
    p = {x.name: x for x in schema.params}[opt.name]
    assert not p.required and p.default == 0.0


def _stack(base="Cube1", second="Cube2", third="Cube3"):
    return [Call("grasp_object", {"name": second}), Call("move_to_object", {"name": base, "offset_z": 0.1}),
            Call("release_object", {}), Call("grasp_object", {"name": third}),
            Call("move_to_object", {"name": second, "offset_z": 0.1}), Call("release_object", {})]


def test_a_macro_without_parameters_must_serve_two_requests():
    corpus, prompts = [_stack(), _stack()], ["Stack all the cubes", "Stack all the cubes"]
    replay = learn(corpus, STORE, "sequence", sources=prompts)
    assert any(not m.params for m in replay.macros)
    general = learn(corpus, STORE, "sequence", rules=Rules(min_sources=2), sources=prompts)
    assert general.macros and all(m.params for m in general.macros)
    assert not verify(general)
    # judged by prompt text, the same program asked for in two wordings counts as two requests
    two = learn(corpus, STORE, "sequence", rules=Rules(min_sources=2), sources=["Stack the cubes", "Build a tower"])
    assert any(not m.params for m in two.macros)


def test_two_wordings_of_one_request_are_one_request_when_judged_by_the_objects():
    rules = Rules(min_sources=2, distinct="objects")
    prompts = ["Stack all the cubes", "Stack all the cubes again"]
    one = learn([_stack(), _stack()], STORE, "sequence", rules=rules, sources=prompts)
    assert one.macros and all(m.params for m in one.macros)
    # programs that touch different objects are different requests, whatever their wording: a macro without
    # parameters (here the first placement, the same in both) may serve them
    tail = [Call("grasp_object", {"name": "Sphere"}), Call("move_to_object", {"name": "Cube3", "offset_z": 0.1}),
            Call("release_object", {})]
    other = learn([_stack(), _stack() + tail], STORE, "sequence", rules=rules, sources=prompts)
    shared = [m for m in other.macros if not m.params]
    assert shared and all(len(m.used_in) == 2 for m in shared)
    assert settings_for("sequence").rules.distinct == "objects"


def test_paper_mode_keeps_the_papers_settings():
    s = settings_for("paper")
    assert s.rules == Rules() and s.max_arity == 5 and s.lookahead == 1
    seq = settings_for("sequence")
    assert seq.rules.min_sources >= 2 and seq.rules.complete_vectors
    corpus = [place("Peach", 0.0), place("Banana", -0.06)]
    assert [m.body for m in learn_with_settings(corpus, STORE, "paper").macros] == \
        [m.body for m in learn(corpus, STORE, "paper").macros]


def test_new_variables_are_numbered_as_stitch_expects():
    body = parse_term("(then (grasp_object Cube3 0.15) (then (move_to_object Plate #0 0 0.1 2) #1))")
    out, new = _with_variable(body, [(1, 1)], 2)
    # pre-order, children right to left: the continuation first, then offset_x, then the new object variable
    assert format_term(out) == "(then (grasp_object #2 0.15) (then (move_to_object Plate #1 0 0.1 2) #0))"
    assert new == 2
    progs = ["(then (grasp_object A 0.15) (then (move_to_object Plate 1 0 0.1 2) END))",
             "(then (grasp_object B 0.15) (then (move_to_object Plate 2 0 0.1 2) END))"]
    cand = stitch_backend.Candidate(0, "fn_0", 3, format_term(out), 0, 0, 0)
    rewritten = stitch_backend.rewrite(progs, cand)  # Stitch follows it (it panics on any other numbering)
    assert all(p.startswith("(fn_0") for p in rewritten.programs)


def test_documenter_name_that_bakes_in_a_parameters_value_is_refused():
    corpus = [place("Peach", 0.0, 0.13), place("Banana", -0.06, 0.129)]
    m = learn(corpus, STORE, "sequence").macros[0]
    draft = draft_schema(m, STORE, "skill")
    examples = [DocExample("Put the peach on the plate", corpus[0]), DocExample("Place the banana", corpus[1])]
    assert names_a_parameter_value("place_peach_on_plate", draft, examples)
    assert not names_a_parameter_value("place_object_on_plate", draft, examples)  # the plate is in the body

    class FakeDocumenter:
        label = "fake"

        def document(self, request):
            return MacroDoc("place_peach_on_plate", "Put the peach on the plate.", {})

    schema, origin = document(draft, examples, set(), FakeDocumenter())
    assert origin == "fallback" and "peach" not in schema.name
